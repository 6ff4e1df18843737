"""The robot's operators for a kind (the benchmark's `domain.pddl` robot-*) and the rewards of (object, argument)
pairs (spec sections 5 step 4 and 10), for move_to and change_state; bring_me keeps `useful.usefulness`.

- move_to: ``robot-move-obj-from-rec-into|onto-rec``: any scored object that rests somewhere goes directly into or
  onto one of the goal's positions (its target objects and locations), whatever is open; a receptacle only onto a
  location. The argument is the destination.
- bring_me (for goals the v2 path does not serve): ``robot-move-obj-to-human``, the human then holds it.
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
from functools import partial
from typing import Callable

from ..kinds import Kind
from ..world import World
from .kinds import Tasks
from .relaxed import WorldView, relaxed_cost
from .useful import INF, handed_over


class RobotOp:
    """One robot operator: its object, argument and the world after it (`after`: a World, or a function that
    makes it, called when `after` is first read: most of a move_to's operators are never scored, so their worlds
    are never needed)."""

    __slots__ = ("obj", "argument", "_after")

    def __init__(self, obj: str, argument: str | None, after: "World | Callable[[], World]"):
        self.obj = obj
        self.argument = argument
        self._after = after

    @property
    def after(self) -> World:
        a = self._after
        if not isinstance(a, World):
            a = self._after = a()
        return a

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, RobotOp) and (self.obj, self.argument) == (other.obj, other.argument)
                and self.after == other.after)

    __hash__ = None  # (as the frozen dataclass it was: a World is not hashable)

    def __repr__(self) -> str:
        return f"RobotOp(obj={self.obj!r}, argument={self.argument!r}, after={self.after!r})"


def _placed_world(world: World, o, rel: str, d: str) -> World:
    return world.with_object(o.placed(rel, d))


def _applied_world(world: World, v, o) -> World:
    return world.with_object(v.apply(o))


@dataclass(frozen=True)
class PairUsefulness:
    h_now: int
    rewards: dict  # (name, argument) -> reward
    useful: tuple  # A(g): (name, argument) pairs, in the world's order, then the arguments' order
    ops: dict  # (name, argument) -> RobotOp, for the scored pairs

    def useful_rewards(self, argument) -> dict:
        """name -> reward of the useful pairs with this argument."""
        return {n: self.rewards[(n, a)] for n, a in self.useful if a == argument}


@dataclass(frozen=True)
class Relevance:
    """What the benchmark grounds its robot operators on for a goal (goal_sampling.py, goal_utils.py):
    `names` (``rel_types``: the objects of each sub-goal's subject and target, by type or name, those of the same
    subclass as a type's first object, their containers two levels up, and what the goal's state words add),
    `places` (the locations and receptacles among them, and the floor), `movable` (``rel_targets['MOVABLE']``:
    the objects scored when the robot acts on them) and `positions` (``rel_targets['POSITION']``: the targets,
    and the places a state word adds), all in the world's order."""

    names: frozenset
    places: tuple
    movable: frozenset
    positions: tuple


def _terms(sg) -> tuple[str, str]:
    x = sg.subject if sg.quantifier == "the" and sg.subject is not None else sg.subject_type
    y = sg.target if sg.target is not None else (sg.target_type or "")
    return x, y


def _state_words(subgoals) -> set[str]:
    words = set()
    for sg in subgoals:
        words.update(k for k, _ in sg.subject_states)
        words.update(k for k, _ in sg.target_states)
        if sg.target_closed:
            words.add("open")
    return words


def relevance(world: World, subgoals, tasks: Tasks | None = None) -> Relevance:
    w = world
    # the world's objects by type and by subclass (locations too), read once: each test below takes the
    # objects an index names instead of walking the world
    by_type: dict = {}
    by_sub: dict = {}
    for o in w:
        by_type.setdefault(o.type, []).append(o)
        by_sub.setdefault(o.subclass, []).append(o)

    def first_subclass(t: str):
        return w[f"{t}#0"].subclass if f"{t}#0" in w else None

    def matching(t: str) -> dict:
        """{name: object} of the objects named t or, t naming no index, of type t."""
        out = {t: w[t]} if t in w else {}
        objs = by_type.get(t)
        if objs and "#" not in t:
            for o in objs:
                out[o.name] = o
        return out

    names: set[str] = set()
    movable: set[str] = set()
    pos: set[str] = set()

    def rel_types(t: str):
        names.update(matching(t))
        sub = first_subclass(t)
        if sub is not None:
            names.update(o.name for o in by_sub.get(sub, ()))

    def rel_targets(x: str, y: str):
        sub = first_subclass(x) if x else None
        xs = matching(x) if x else {}
        for n, o in xs.items():
            (pos if o.is_location else movable).add(n)
        ys = {n: o for n, o in matching(y).items() if n not in xs} if y else {}
        for n, o in ys.items():
            if not o.is_location:
                movable.add(n)
            pos.add(n)
        if sub is not None:
            movable.update(o.name for o in by_sub.get(sub, ()) if o.name not in xs and o.name not in ys)

    for sg in subgoals:
        x, y = _terms(sg)
        rel_types(x)
        if y:
            rel_types(y)
        rel_targets(x, y)
    extra = (tasks.state_relevance or {}) if tasks is not None else {}
    for word in sorted(_state_words(subgoals) & set(extra)):
        for t in extra[word]["movable"]:
            rel_types(t)
            rel_targets(t, "")
        for t in extra[word]["positions"]:
            rel_types(t)
            rel_targets("", t)
    names = _with_containers(w, names)
    places = tuple(o.name for o in w if (o.is_location or o.is_receptacle) and (o.name in names or o.name == "floor"))
    return Relevance(frozenset(names), places, frozenset(movable), tuple(o.name for o in w if o.name in pos))


def positions(world: World, subgoals, tasks: Tasks | None = None) -> list[str]:
    """The goal's positions (the benchmark's ``rel_targets['POSITION']``), in the world's order."""
    return list(relevance(world, subgoals, tasks).positions)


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


def relevant_world(world: World, subgoals, tasks: Tasks | None = None) -> tuple[set[str], list[str]]:
    """(names, places) of `relevance`."""
    r = relevance(world, subgoals, tasks)
    return set(r.names), list(r.places)


def arguments(kind: Kind, world: World, subgoals, tasks: Tasks, rel: Relevance | None = None) -> list:
    """The kind's arguments: the goal's positions (`rel`, the goal's `relevance`, when known), the verbs, or
    [None]."""
    if kind.argument == "destination":
        return list((rel or relevance(world, subgoals, tasks)).positions)
    if kind.argument == "verb":
        return list(tasks.verbs)
    return [None]


def robot_ops(kind: Kind, world: World, subgoals, tasks: Tasks, rel: Relevance | None = None) -> list[RobotOp]:
    """The robot's applicable operators of a kind over the goal's relevant objects and places (`relevance`):
    bring_me, every relevant movable object that rests somewhere handed to the human; move_to, every such object
    into/onto every relevant place that holds things (a receptacle only onto a location; its own container too:
    the operator then changes nothing); change_state, every relevant object or location with each verb its
    abilities (and states) allow. `rel`: the goal's `relevance`, when known."""
    r = rel or relevance(world, subgoals, tasks)
    names, places = set(r.names), list(r.places)
    out: list[RobotOp] = []
    if kind.argument == "none":
        for o in world:
            if o.name in names and not o.is_location and o.container is not None:
                out.append(RobotOp(o.name, None, partial(handed_over, world, o.name)))
    elif kind.argument == "destination":
        for o in world:
            if o.name not in names or o.is_location or o.container is None:
                continue
            for d in places:
                t = world[d]
                rel = t.child_relation
                if d == o.name or rel is None or (o.is_receptacle and not t.is_location):
                    continue
                out.append(RobotOp(o.name, d, partial(_placed_world, world, o, rel, d)))
    elif kind.argument == "verb":
        for o in world:
            if o.name not in names and o.name != "floor":
                continue
            for v in tasks.verbs.values():
                if v.applies_to(o):
                    out.append(RobotOp(o.name, v.name, partial(_applied_world, world, v, o)))
    else:
        raise ValueError(f"kind {kind.name}: unknown argument {kind.argument!r}")
    return out


@dataclass(frozen=True)
class ScoredOps:
    """What `pair_usefulness` reads besides the cost, whatever the cost: the kind's operators (`robot_ops`), which
    of them are scored (their object one the goal involves, for move_to their destination a position), the bonus
    of a hand-over, and the order A(g) is listed in (the world's objects, then the arguments)."""

    ops: tuple  # RobotOp, in `robot_ops` order
    scored: tuple  # bool per operator
    bonus: int
    rank: dict  # object -> place in the world
    arg_rank: dict  # argument -> place in `arguments`


def scored_ops(kind: Kind, world: World, subgoals, tasks: Tasks) -> ScoredOps:
    rel = relevance(world, subgoals, tasks)
    ops = robot_ops(kind, world, subgoals, tasks, rel)
    places = set(rel.positions)
    scored = []
    for op in ops:
        w = world[op.obj]
        s = op.obj in places if w.is_location else op.obj in rel.movable
        if kind.argument == "destination":
            s = s and op.argument in places
        scored.append(s)
    args = arguments(kind, world, subgoals, tasks, rel)
    return ScoredOps(tuple(ops), tuple(scored), 1 if kind.argument == "none" else 0,
                     {o.name: i for i, o in enumerate(world)}, {a: i for i, a in enumerate(args)})


def usefulness_of(prepared: ScoredOps, subgoals, remaining_steps: int, h_now: int, costs) -> PairUsefulness:
    """`pair_usefulness` from the goal's relaxed cost now (`h_now`) and after each scored operator (`costs`:
    one per operator of `prepared`, None for the unscored)."""
    rewards: dict = {}
    by_pair = {}
    for op, scored, h in zip(prepared.ops, prepared.scored, costs):
        if not scored:  # the benchmark prunes it before scoring: -remaining steps
            rewards[(op.obj, op.argument)] = -remaining_steps
            continue
        if h:
            r = prepared.bonus - h
        else:
            r = 0 if all(sg.satisfied(op.after) for sg in subgoals) else -INF
        rewards[(op.obj, op.argument)] = r
        by_pair[(op.obj, op.argument)] = op
    rank, arg_rank = prepared.rank, prepared.arg_rank
    useful = tuple(sorted((p for p, r in rewards.items() if r > -h_now),
                          key=lambda p: (rank[p[0]], arg_rank.get(p[1], len(arg_rank)))))
    return PairUsefulness(h_now, rewards, useful, by_pair)


def pair_usefulness(kind: Kind, world: World, subgoals, remaining_steps: int, tasks: Tasks,
                    order=None, cost=None, prepared: ScoredOps | None = None) -> PairUsefulness:
    """The rewards of the kind's (object, argument) pairs and A(g). `cost(world)`: the goal's relaxed cost
    (default: `relaxed.relaxed_cost` with the location `order`, the v2 cost); a hand-over earns ``1 - h``, the
    other kinds ``-h``. `prepared`: this kind, world and goal's `scored_ops`, when made already."""
    if cost is None:
        def cost(w):
            return relaxed_cost(WorldView(w), w, subgoals, order)
    if prepared is None:
        prepared = scored_ops(kind, world, subgoals, tasks)
    h_now = cost(world)
    costs = [cost(op.after) if s else None for op, s in zip(prepared.ops, prepared.scored)]
    return usefulness_of(prepared, subgoals, remaining_steps, h_now, costs)
