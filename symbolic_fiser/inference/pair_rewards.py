"""Useful (object, argument) pairs and their rewards for each task kind, as the benchmark's generator scores them.

The benchmark (data_generation/pragmatic_reasoning/meaning.py, `get_robot_operators_upon_goal`) takes every robot
operator of the asked kind that applies in the world where the human stopped (domain.pddl):

* bring_me ``robot-move-obj-to-human(obj)``: the pair (obj, None);
* move_to ``robot-move-obj-from-rec-into|onto-rec(obj, to)``: (obj, to), `to` any container that holds things
  in or on it, not the object itself, and a receptacle never into a movable receptacle;
* change_state ``robot-<verb>-obj(obj)``: (obj, verb) for each verb its abilities allow (toggle: toggleable and
  off, switched on; heat: cookable; cool: freezable; slice: sliceable; soak: soakable; clean: stainable or
  dustyable), applied at once (no tool, no appliance).

An operator on an object outside the goal's relevant objects (`relevant`: the objects of the goal's types, of
the subjects' subclass, the targets, and for states the knives, cleaning tools, sink, appliances; a move_to
whose destination is not among the relevant places) gets reward −remaining steps. Otherwise its reward is
−hFF(world after the operator) (plus 1 for bring_me, whose hand-over still needs a put), 0 if the goal then
holds. A pair is **useful** (in A(g)) when its reward is above −hFF(world now): for bring_me when the hand-over
does not raise the cost, for move_to and change_state when the operator lowers it. P(m | g) averages the
rewards of the pairs a meaning matches, a pair not listed counting −remaining steps (the `default`).

hFF here is the cost model's delete-relaxed count (planning/cost.py, states included); bring_me keeps the
generator's own tables where they apply (`GoalPosterior.reward_mixture`).

Which scoring the project's generator uses depends on the goal's template (generation/pipeline.py
`generate_episode`): on the v2 benchmark's templates (the domain's goal space `RELAXED_SPACE`) a hand-over is
scored with the relaxed cost and its location-order quirks (generation/useful.py; the listener's
`GoalPosterior.reward_mixture`), on every other template with h_FF over the human's STRIPS domain
(generation/general.py: `benchmark_pairs` here), whose results also depend on the operator order the generator
draws per episode (`table_mixture`). `ff_scored` tells which.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable, Iterator

import numpy as np

from ..generation.kinds import load_tasks
from ..generation.operators import pair_usefulness, relevance, scored_ops, usefulness_of
from ..generation.relaxed import location_order
from ..kinds import kind_of
from ..planning.cost import CostModel, state_spec
from ..planning.human_strips import Grounding, HumanDomain
from ..planning.state_needs import load_state_means
from ..world import World

Pair = tuple[str, "str | None"]


@dataclass(frozen=True)
class PairRewards:
    """The useful pairs of one goal and kind: ``rewards[(object, argument)]``; any other pair's reward is
    `default` (−the human's remaining steps)."""

    kind: str
    rewards: dict
    default: float

    def useful(self) -> list[Pair]:
        return list(self.rewards)

    def reward(self, pair: Pair) -> float:
        return self.rewards.get(pair, self.default)


def relevant(world: World, goal) -> tuple[set, set]:
    """(relevant movable objects, relevant places) of a goal, as the benchmark's `rel_targets` (goal_sampling.py,
    update_rel_targets): every object of a subject's type (a location subject is a place), of the subject's
    subclass, every object of a target's type or the target itself (movable ones also count as movable), and
    the state extras of the data (knives for sliced, cleaning tools and the sink for dusty or stained, the
    appliances for cooked, the refrigerator for frozen)."""
    means = load_state_means()
    movable, places = set(), set()
    states = set()
    for sub in goal.subgoals:
        s_states, t_states, concrete = state_spec(sub)
        states |= {k for k, _ in s_states} | {k for k, _ in t_states}
        if getattr(sub, "target_closed", False):
            states.add("open")
        xs = [concrete] if concrete is not None else world.of_type(sub.subject_type)
        for x in xs:
            (places if world[x].is_location else movable).add(x)
        if xs and not world[xs[0]].is_location:
            movable.update(world.of_subclass(world[xs[0]].subclass))
        ys = [sub.target] if sub.target is not None else (world.of_type(sub.target_type) if sub.target_type else [])
        for y in ys:
            if y in world:
                places.add(y)
                if not world[y].is_location:
                    movable.add(y)
    for k in states:
        mov, pos = means.relevant.get(k, ((), ()))
        for t in mov:
            movable.update(world.of_type(t))
        places.update(p for p in pos if p in world)
    return movable, places


def _move_to(world: World, movable, places) -> Iterator[tuple[Pair, World]]:
    for x in sorted(movable):
        o = world[x]
        if o.container is None or not o.movable:
            continue
        for d in sorted(places):
            t = world[d]
            rel = t.child_relation
            if rel is None or d == x or d == o.container or (t.movable and o.is_receptacle):
                continue
            yield (x, d), world.with_object(o.placed(rel, d))


def _change_state(world: World, movable, places) -> Iterator[tuple[Pair, World]]:
    means = load_state_means()
    for x in sorted(movable | {p for p in places if world[p].is_location}):
        o = world[x]
        for verb, abilities in means.robot_abilities.items():
            if not any(a in o.abilities for a in abilities):
                continue
            effects = means.robot_effects[verb]
            if verb == "toggle" and o.states.get("toggled", False):
                continue  # the robot only switches on
            new = o
            for i, (k, v) in enumerate(effects):
                if k in o.states or i == 0:
                    new = new.with_state(k, v)
            if new.states == o.states:
                continue
            yield (x, verb), world.with_object(new)


#: each kind's operators: (world, relevant movables, relevant places) -> ((object, argument), world after)
OPERATORS: dict[str, Callable] = {"move_to": _move_to, "change_state": _change_state}


def benchmark_pairs(world: World, subgoals, kind: str, remaining: int) -> PairRewards:
    """The benchmark's A(g) and rewards for a task of any kind (meaning.py
    `get_robot_operators_upon_goal`), computed as the project's generator computes them
    (generation/operators.py `pair_usefulness`, with its h_FF over the human's STRIPS domain,
    planning/human_strips.py): the robot operators grounded on the goal's `rel_types`; a scored pair earns
    −h_FF(after) (1 − h_FF(after) for a hand-over; 0 / −1000 when h_FF is 0), an unscored one −`remaining`; a pair is useful when its reward is
    above −h_FF(now). `remaining` is the listener's estimate of the human's remaining steps (the benchmark's is
    the rest of its own plan, which a listener does not see). Only the useful pairs are kept: the benchmark's
    P(m | g) is 0 for a meaning with an object outside A(g), so the other rewards never count."""
    use = _ff_scoring(kind_of(kind), world, subgoals, _tasks()).usefulness(None, remaining)
    return PairRewards(kind, {p: float(use.rewards[p]) for p in use.useful}, float(-remaining))


#: The goal space whose templates the generator scores hand-overs on with the relaxed cost (its v2 path).
RELAXED_SPACE = "v2"


def ff_scored(domain, template_id: int | None) -> bool:
    """Whether the generator scores a hand-over for a goal of template `template_id` with h_FF (True: a template
    outside the domain's `RELAXED_SPACE`) or with the relaxed cost of the v2 path (False; also for an unknown
    template, or a domain that declares no such space)."""
    if template_id is None or domain is None:
        return False
    root = getattr(domain, "root", None) or domain
    ids = getattr(root, "spaces", {}).get(RELAXED_SPACE)
    return ids is not None and int(template_id) not in set(ids)


#: operator orders (ranks) drawn for a goal scored with h_FF, location orders for a v2 template's move_to
TABLE_SAMPLES = 8


def _scored(kind: str, world: World, subgoals, remaining: int, rank=None, order=None, branch: str = "earliest"
            ) -> dict:
    """{(object, argument): reward} of the useful pairs, scored as the generator scores them: with h_FF over
    the human's STRIPS domain in operator order `rank` (generation/general.py), or, with a location `order`,
    the relaxed cost and its quirks (the v2 path, generation/pipeline.py `attempt_kind`)."""
    tasks = _tasks()
    k = kind_of(kind)
    if order is not None:
        ops = _kept(world, ("ops", k.name, tuple(subgoals)), lambda: scored_ops(k, world, subgoals, tasks))
        use = pair_usefulness(k, world, subgoals, remaining, tasks, order, prepared=ops)
    else:
        use = _usefulness(k, world, subgoals, remaining, rank, branch)
    return {p: float(use.rewards[p]) for p in use.useful}


_NOW = object()


class FFScoring:
    """The h_FF scoring of one goal's pairs for a kind on one world, in any operator order: what the orders share
    made once (the human's grounded domain, `planning.human_strips.Grounding`; the kind's operators and which are
    scored, `generation.operators.scored_ops`; the state after each; each state's relaxed planning graph), so an
    order costs only its FF extractions. `usefulness(rank, remaining)` is `generation.operators.pair_usefulness`
    with the cost `HumanDomain(world, subgoals, extra, rank).ff_from(world)`, as `benchmark_pairs` and the
    generator (generation/general.py) score."""

    def __init__(self, kind, world: World, subgoals, tasks):
        # a hand-over leaves the human holding the object: FF then tracks every object the robot may hand over
        extra = relevance(world, subgoals, tasks).movable if kind.argument == "none" else ()
        self.world = world
        self.subgoals = tuple(subgoals)
        self.grounding = g = Grounding(world, self.subgoals, extra=extra)
        self.prepared = scored_ops(kind, world, self.subgoals, tasks)
        plain = HumanDomain(world, self.subgoals, grounding=g)
        used = plain.used_facts(plain.clauses())  # (the same facts in every order)
        self.now = g.state_of(world)
        self.after = []  # per operator: None (unscored), _NOW (changes nothing FF reads) or the state after it
        for op, scored in zip(self.prepared.ops, self.prepared.scored):
            if not scored:
                self.after.append(None)
                continue
            s = g.state_of(op.after)
            self.after.append(s if (s ^ self.now) & used else _NOW)
        self._levels: dict = {}

    def _graph(self, state):
        lv = self._levels.get(state)
        if lv is None:
            lv = self._levels[state] = self.grounding.levels(state)
        return lv

    def usefulness(self, rank, remaining: int, branch: str = "earliest"):
        d = HumanDomain(self.world, self.subgoals, rank=rank, branch=branch, grounding=self.grounding)
        clauses = d.clauses()
        h_now = d.ff(self.now, clauses, self._graph(self.now))
        costs = [None if s is None else h_now if s is _NOW else d.ff(s, clauses, self._graph(s))
                 for s in self.after]
        return usefulness_of(self.prepared, self.subgoals, remaining, h_now, costs)


#: how many goals' scorings (`FFScoring`, `scored_ops`) a world keeps (`table_mixture` scores one goal's orders
#: in a row)
FF_SCORINGS_KEPT = 4


class _Kept(dict):
    """A world's kept scorings (oldest first); not pickled (made again when needed)."""

    def __reduce__(self):
        return (_Kept, ())


def _kept(world: World, key, make):
    """What `make()` derives from `world` for `key`, kept with the world (a World is immutable, so what is
    derived from it stays right as long as it lives; World keeps its own derived indexes in its instance dict
    the same way) for the last FF_SCORINGS_KEPT keys: no state outside the objects the listener already holds."""
    kept = world.__dict__.get("_ff_scorings")
    if kept is None:
        kept = world.__dict__["_ff_scorings"] = _Kept()
    out = kept.get(key)
    if out is None:
        out = kept[key] = make()
        while len(kept) > FF_SCORINGS_KEPT:
            kept.pop(next(iter(kept)))
    return out


def _ff_scoring(kind, world: World, subgoals, tasks) -> FFScoring:
    """`world`'s FFScoring of this goal and kind (`_kept`)."""
    return _kept(world, ("ff", kind.name, tuple(subgoals)), lambda: FFScoring(kind, world, subgoals, tasks))


def _usefulness(kind, world: World, subgoals, remaining: int, rank=None, branch: str = "earliest"):
    """The generator's `PairUsefulness` (every pair's reward, h_FF now, the scored pairs' operators) under the
    operator order `rank` (the h_FF scoring of `_scored`, all pairs kept)."""
    return _ff_scoring(kind_of(kind), world, subgoals, _tasks()).usefulness(rank, remaining, branch)


def over_remaining(use, estimate: int, offsets) -> list[tuple[float, dict]]:
    """[(P(offset), {pair: reward} of the useful pairs)]: one h_FF scoring `use` (`_usefulness`) read under the
    generator's remaining steps `estimate` + offset, for each (offset, probability) of `offsets`. The remaining
    steps only price the pairs the generator does not score (−remaining each); they are useful when the rest of
    the human's plan is shorter than h_FF now (h_FF is no lower bound), which the listener, who does not see that
    plan, cannot tell for sure."""
    scored = {p: float(r) for p, r in use.rewards.items() if p in use.ops and r > -use.h_now}
    unscored = [p for p in use.rewards if p not in use.ops]
    out = []
    for d, pr in offsets:
        left = max(1, int(estimate) + int(d))
        t = dict(scored)
        if -left > -use.h_now:
            t.update({p: float(-left) for p in unscored})
        out.append((float(pr), t))
    return out


def table_mixture(kind: str, world: World, initial_world: World, subgoals, remaining: int, ff: bool,
                  samples: int = TABLE_SAMPLES, seed: int = 0, evidence=None, branch: str = "earliest",
                  remaining_offsets=None) -> list[tuple[float, dict]]:
    """[(weight, {(object, argument): reward})]: the useful pairs and rewards of a goal for a task kind as the
    generator scores them, over what it draws per episode and the listener does not see: with `ff` (a template
    the generator scores with h_FF, `ff_scored`) the operator order, a uniform permutation of the scene's
    objects (generation/general.py's ``rank``); otherwise (move_to on a v2 template) the relaxed cost's
    location order (`generation.relaxed.location_order` over `initial_world`). `samples` orders from a fixed
    seed (the agent stays deterministic), equally weighted or, with `evidence` (order -> log P(the human's
    actions | order): `inference.order_evidence.RankEvidence` for an operator order, `OrderEvidence` for a
    location order) by how well each explains the human's actions (the generator plans the human and scores the
    robot's operators under the same order); identical tables merged (in first-drawn order)."""
    rng = np.random.default_rng(seed)
    names = [o.name for o in initial_world]
    drawn, logw = [], []
    for _ in range(samples):
        if ff:
            rank = {names[i]: r for r, i in enumerate(rng.permutation(len(names)))}
            ev = float(evidence(rank)) if evidence is not None else 0.0
            if remaining_offsets:
                use = _usefulness(kind, world, subgoals, remaining, rank=rank, branch=branch)
                for pr, t in over_remaining(use, remaining, remaining_offsets):
                    if pr > 0:
                        drawn.append(t)
                        logw.append(ev + float(np.log(pr)))
                continue
            drawn.append(_scored(kind, world, subgoals, remaining, rank=rank, branch=branch))
            logw.append(ev)
        else:
            order = location_order(initial_world, subgoals, rng)
            drawn.append(_scored(kind, world, subgoals, remaining, order=order))
            logw.append(float(evidence(order)) if evidence is not None else 0.0)
    w = np.exp(np.asarray(logw) - max(logw))
    w /= w.sum()
    tables: dict[tuple, list] = {}
    for t, wk in zip(drawn, w.tolist()):
        key = tuple(sorted(t.items(), key=lambda kv: (kv[0][0], str(kv[0][1]))))
        if key in tables:
            tables[key][0] += wk
        else:
            tables[key] = [wk, t]
    return [(wk, t) for wk, t in tables.values()]


@lru_cache(maxsize=None)
def _tasks():
    return load_tasks()


def pair_rewards(model: CostModel, goal, kind: str) -> PairRewards:
    """The useful pairs of `goal` for `kind` in `model`'s world (where the human stopped), with their rewards.
    bring_me: the cost model's hand-overs ((object, None), reward 1 − cost after); move_to and change_state: the
    benchmark's scoring (`benchmark_pairs`), the human's remaining steps estimated by the cost model's
    sequential plan cost."""
    remaining = float(model.plan_cost(goal))
    if not kind_of(kind).has_argument:  # a hand-over
        return PairRewards(kind, {(x, None): float(r) for x, r in model.handover(goal).items()}, -remaining)
    if kind not in OPERATORS:
        raise ValueError(f"unknown task kind {kind!r}: one of bring_me, {', '.join(OPERATORS)}")
    return benchmark_pairs(model.world, goal.subgoals, kind, int(remaining))


def relaxed_pair_rewards(model: CostModel, goal, kind: str) -> PairRewards:
    """The earlier approximation (kept for comparison in benchmarks/pair_rewards_check.py): the robot operators
    on `relevant` objects that lower the cost model's relaxed cost, reward −cost after."""
    remaining = float(model.plan_cost(goal))
    ops = OPERATORS[kind]
    before = model.relaxed_cost(goal)
    movable, places = relevant(model.world, goal)
    out = {}
    for pair, after_world in ops(model.world, movable, places):
        after = CostModel(after_world).relaxed_cost(goal)
        if after < before:
            out[pair] = float(-after)
    return PairRewards(kind, out, -remaining)
