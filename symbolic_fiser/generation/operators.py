"""The robot's operators for a kind (the benchmark's `domain.pddl` robot-*) and the rewards of (object, argument)
pairs (spec sections 5 step 4 and 10), for move_to and change_state; bring_me keeps `useful.usefulness`.

- move_to: ``robot-move-obj-from-rec-into|onto-rec``: any scored object that rests somewhere goes directly into or
  onto one of the goal's positions (its target objects and locations), whatever is open; a receptacle only onto a
  location. The argument is the destination.
- change_state: ``robot-<verb>``: a scored object, or a location among the positions, with the verb's ability
  (and the states it needs) gets the states the verb sets. The argument is the verb.

The operators are grounded on the goal's relevant objects and places (`relevant_world`). A pair is *scored*
when its object is one the goal involves (`useful.relevant_objects`' targets; a location: one of the goal's
positions) and, for move_to, its destination is one of the goal's positions; its reward is then ``-h`` with h
the relaxed cost of the whole goal after the operator (no "+1" as for a hand-over); a zero cost earns 0 if the
goal then holds, else -1000. Every other operator's pair gets ``-remaining steps``, as in the benchmark. A pair
is useful when its reward beats ``-h_now`` (so the unscored ones are useful exactly when the remaining plan is
shorter than the relaxed cost, which happens: the benchmark's FF cost is not a lower bound).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..world import World
from .kinds import Kind, Tasks
from .relaxed import WorldView, relaxed_cost
from .useful import INF, relevant_objects


@dataclass(frozen=True)
class RobotOp:
    obj: str
    argument: str | None
    after: World


@dataclass(frozen=True)
class PairUsefulness:
    h_now: int
    rewards: dict  # (name, argument) -> reward
    useful: tuple  # A(g): (name, argument) pairs, in the world's order, then the arguments' order
    ops: dict  # (name, argument) -> RobotOp, for the scored pairs

    def useful_rewards(self, argument) -> dict:
        """name -> reward of the useful pairs with this argument."""
        return {n: self.rewards[(n, a)] for n, a in self.useful if a == argument}


def positions(world: World, subgoals) -> list[str]:
    """The goal's positions (the benchmark's ``rel_targets['POSITION']``): every object or location a sub-goal's
    target may be, in the world's order."""
    names = {t for sg in subgoals for t in sg.candidate_targets(world)}
    return [o.name for o in world if o.name in names]


def _with_containers(world: World, names: set[str]) -> set[str]:
    out = set(names)
    for n in names:
        c = world[n].container
        if c is not None:
            out.add(c)
            cc = world[c].container
            if cc is not None:
                out.add(cc)
    return out


def relevant_world(world: World, subgoals) -> tuple[set[str], list[str]]:
    """(objects, places) of the benchmark's relevance-pruned operators (``rel_types``, goal_utils.update_rel_types):
    for a sub-goal's subject type and its target (a type, an object or a location): the objects of that type or
    name, those of the same subclass as the type's first object, and their containers (two levels up); places:
    the locations and receptacles among them, and the floor, in the world's order."""
    names: set[str] = set()
    for sg in subgoals:
        for t in (sg.subject_type, sg.target if sg.target is not None else sg.target_type):
            first = world[f"{t}#0"] if f"{t}#0" in world else None
            sub = first.subclass if first is not None else None
            for o in world:
                if o.type == t and not o.is_location or o.name == t or (sub is not None and o.subclass == sub):
                    names.add(o.name)
    names = _with_containers(world, names)
    places = [o.name for o in world if (o.is_location or o.is_receptacle) and (o.name in names or o.name == "floor")]
    return names, places


def arguments(kind: Kind, world: World, subgoals, tasks: Tasks) -> list:
    if kind.argument == "destination":
        return positions(world, subgoals)
    if kind.argument == "verb":
        return list(tasks.verbs)
    return [None]


def robot_ops(kind: Kind, world: World, subgoals, tasks: Tasks) -> list[RobotOp]:
    """The robot's applicable operators of a kind over the goal's relevant objects and places (`relevant_world`):
    move_to, every movable relevant object that rests somewhere into/onto every relevant place that holds things
    (a receptacle only onto a location; its own container too: the operator then changes nothing);
    change_state, every relevant object or location with each verb its abilities (and states) allow."""
    names, places = relevant_world(world, subgoals)
    out: list[RobotOp] = []
    if kind.argument == "destination":
        for o in world:
            if o.name not in names or o.is_location or o.container is None:
                continue
            for d in places:
                t = world[d]
                rel = t.child_relation
                if d == o.name or rel is None or (o.is_receptacle and not t.is_location):
                    continue
                out.append(RobotOp(o.name, d, world.with_object(o.placed(rel, d))))
    elif kind.argument == "verb":
        for o in world:
            if o.name not in names and o.name != "floor":
                continue
            for v in tasks.verbs.values():
                if v.applies_to(o):
                    out.append(RobotOp(o.name, v.name, world.with_object(v.apply(o))))
    else:
        raise ValueError(f"kind {kind.name}: no robot operators here (bring_me: generation.useful)")
    return out


def pair_usefulness(kind: Kind, world: World, subgoals, remaining_steps: int, tasks: Tasks,
                    order=None) -> PairUsefulness:
    h_now = relaxed_cost(WorldView(world), world, subgoals, order)
    targets, _ = relevant_objects(world, subgoals)
    ops = robot_ops(kind, world, subgoals, tasks)
    args = arguments(kind, world, subgoals, tasks)
    places = set(positions(world, subgoals))
    rewards: dict = {}
    by_pair = {}
    for op in ops:
        w = world[op.obj]
        scored = op.obj in places if w.is_location else op.obj in targets
        if kind.argument == "destination":
            scored = scored and op.argument in places
        if not scored:  # the benchmark prunes it before scoring: -remaining steps
            rewards[(op.obj, op.argument)] = -remaining_steps
            continue
        h = relaxed_cost(WorldView(op.after), op.after, subgoals, order)
        if h:
            r = -h
        else:
            r = 0 if all(sg.satisfied(op.after) for sg in subgoals) else -INF
        rewards[(op.obj, op.argument)] = r
        by_pair[(op.obj, op.argument)] = op
    rank = {o.name: i for i, o in enumerate(world)}
    arg_rank = {a: i for i, a in enumerate(args)}
    useful = tuple(sorted((p for p, r in rewards.items() if r > -h_now),
                          key=lambda p: (rank[p[0]], arg_rank.get(p[1], len(arg_rank)))))
    return PairUsefulness(h_now, rewards, useful, by_pair)
