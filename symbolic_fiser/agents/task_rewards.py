"""Rewards of the robot's move_to operators under a pick-and-place goal: {(object, destination): reward} for the
useful pairs, as the benchmark's `get_robot_operators_upon_goal` scores them (spec section 10).

Interim, in the agents' package until plan recognition (branch `infer`) gives rewards per (object, argument)
for every kind and the goals with states (branch `goals`); written from the benchmark's code:

* The operators are ``robot-move-obj-from-rec-into-rec`` / ``-onto-rec``: a movable object resting in or on
  something goes into / onto a receptacle or location ``to`` (has-inside / has-ontop; not a movable ``to`` for
  an object that is itself a receptacle). Only the objects the goal involves (`generation.useful.
  relevant_objects`: its subjects, their subclass, movable targets) and the goal's target positions (a
  sub-goal's target, or every object of an existential target's type) are scored.
* The reward is −h, h the relaxed cost of the goal after the move (no +1: that is bring-me's); a cost of 0
  earns 0 if the goal then holds, else −1000. A pair is useful when its reward beats −h_now.
* Goals whose relaxed cost depends on the unknown location order get a mixture over sampled orders, weighted
  by the order evidence when the posterior's config says so, as `inference.rewards.generator_rewards`.
"""
from __future__ import annotations

import numpy as np

from ..generation.human_planner import goal_cost
from ..generation.relaxed import location_order
from ..generation.useful import INF, relevant_objects
from ..inference.order_evidence import OrderEvidence
from ..inference.rewards import ORDER_SAMPLES, RewardMixture, _merge, _per_order, order_sensitive
from ..world import World


def destinations(world: World, subgoals) -> list[str]:
    """The goal's target positions (the benchmark's ``rel_targets['POSITION']``), in world order."""
    out: set[str] = set()
    for sg in subgoals:
        out.update(sg.candidate_targets(world))
    return [o.name for o in world if o.name in out]


def _relation(dest) -> str | None:
    if "has-inside" in dest.abilities:
        return "inside"
    if "has-ontop" in dest.abilities:
        return "ontop"
    return dest.child_relation


def move_operators(world: World, subgoals) -> list[tuple[str, str, str, bool]]:
    """(object, destination, relation, scored) of the applicable robot move operators over the goal's relevant
    objects (its movers, their holders, movable targets) and places (where those rest, the floor, the goal's
    target positions, the relevant receptacles). `scored`: a mover going to a target position; the benchmark
    gives every other operator the reward −remaining steps."""
    movers, holders = relevant_objects(world, subgoals)
    dests = destinations(world, subgoals)
    objs = movers | holders | {d for d in dests if world[d].movable}
    places = set(dests) | {"floor"} & set(world.locations)
    for x in objs:
        places.update(world.chain(x))
        if world[x].is_receptacle:
            places.add(x)
    targets = set(dests)
    ordered = [p.name for p in world if p.name in places]
    out = []
    for o in world:
        if o.name not in objs or o.is_location or o.container is None:
            continue
        for d in ordered:
            D = world[d]
            rel = _relation(D)
            if d == o.name or rel is None or not (D.is_location or D.is_receptacle):
                continue
            if D.movable and o.is_receptacle:
                continue
            out.append((o.name, d, rel, o.name in movers and d in targets))
    return out


def _can_matter(world: World, subgoals) -> set[str]:
    """The objects whose place the goal's relaxed cost reads: the sub-goals' subjects, their containers, and
    the candidate targets."""
    out: set[str] = set()
    for sg in subgoals:
        for x in world.of_type(sg.subject_type):
            out.add(x)
            out.update(world.chain(x))
        out.update(sg.candidate_targets(world))
    return out


def move_rewards(world: World, subgoals, remaining: int, order=None) -> dict[tuple[str, str], float]:
    """{(object, destination): reward} of the useful move_to pairs under one location order; `remaining`: the
    human's remaining plan length (the reward of the operators the benchmark does not score)."""
    h_now = goal_cost(world, subgoals, order=order)
    out: dict[tuple[str, str], float] = {}
    moving = _can_matter(world, subgoals)
    for o, d, rel, scored in move_operators(world, subgoals):
        if not scored:
            r = -remaining
        elif o not in moving:
            continue  # the goal's relaxed cost does not read where it rests: it stays h_now, not useful
        else:
            after = world.with_object(world[o].placed(rel, d))
            h = goal_cost(after, subgoals, order=order)
            r = -h if h else (0 if all(sg.satisfied(after) for sg in subgoals) else -INF)
        if r > -h_now:
            out[(o, d)] = float(r)
    return out


def move_reward_mixture(posterior, goal, samples: int = ORDER_SAMPLES, evidence: bool = True,
                        seed: int = 0) -> RewardMixture:
    """The move_to rewards of `goal` on the posterior's world: one table, or a mixture over location orders."""
    key = ("move_to", id(goal), samples, evidence)
    cache = posterior._cache
    if key in cache:
        return cache[key]
    world, subgoals = posterior.model.world, tuple(goal.subgoals)
    remaining = posterior.model.plan_cost(goal)
    if posterior.initial_world is None or not order_sensitive(world, subgoals):
        out = RewardMixture(((1.0, move_rewards(world, subgoals, remaining)),))
    else:
        rng = np.random.default_rng(seed)
        orders = [location_order(posterior.initial_world, subgoals, rng) for _ in range(samples)]
        drawn = _per_order(orders, lambda traced: move_rewards(world, subgoals, remaining, traced))
        keys = [tuple(sorted(r.items())) for r in drawn]
        use_ev = bool(evidence and posterior.config.order_evidence and posterior.trajectory is not None)
        if not use_ev:
            out = _merge(keys, drawn, [1.0 / samples] * samples)
        elif len(set(keys)) == 1:
            out = RewardMixture(((1.0, drawn[0]),))
        else:
            ev = OrderEvidence(posterior.trajectory, subgoals, beta=posterior.config.order_beta)
            ll = np.array(_per_order(orders, lambda traced: float(ev(traced))))
            w = np.exp(ll - ll.max())
            out = _merge(keys, drawn, (w / w.sum()).tolist())
    cache[key] = out
    return out


#: reward mixtures per kind: (posterior, goal, samples, evidence) -> RewardMixture over (object, argument)
TASK_REWARDS = {"move_to": move_reward_mixture}
