"""Breadth-first grounded planner for the robot: the shortest action list after which the human holds a target.

Three small steps, pyperplan-style:

1. `handover_task(world, target, ...)` grounds a STRIPS `Task` over the robot's abstract state for one target:
   where the robot is, what it holds, which of the target's containers are open, whether the human holds the
   target. Only operators that can matter are grounded (moves to the target's location and to the human, opening
   the target's location and receptacle, picking the target, giving it), so the state space is tiny.
2. A search function from `SEARCHES` (breadth-first by default) returns the shortest operator sequence.
3. `plan_handover(world, targets)` plans for each target and keeps the shortest plan (ties: the first target in
   the given order). A shortest plan for "the human holds one of T" is a shortest plan for one member of T, so
   planning per target is exact and keeps each search small.

Operator names are the benchmark's action texts (`move to cabinet`, `open package 1`, `pick up hardback 0 from
package 1`, `move to human`, `give hardback 0 to human`), with objects named as `World.display_name` writes them.
"""
from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Callable, Iterable

from ..actions.robot import EXPERT_START, HUMAN, ROBOT_START
from ..world import World
from .strips import Operator, State, Task


@dataclass(frozen=True)
class Plan:
    actions: list[str]
    target: str

    def __len__(self) -> int:
        return len(self.actions)


# -- search functions -------------------------------------------------------------------------------------------
def breadth_first_search(task: Task) -> list[Operator] | None:
    """Shortest operator sequence from the initial state to a goal state (None if there is none)."""
    start = task.initial_state
    if task.goal_reached(start):
        return []
    parents: dict[State, tuple[State, Operator] | None] = {start: None}
    queue = deque([start])
    while queue:
        state = queue.popleft()
        for op, succ in task.successors(state):
            if succ in parents:
                continue
            parents[succ] = (state, op)
            if task.goal_reached(succ):
                plan = []
                while parents[succ] is not None:
                    succ, op = parents[succ]
                    plan.append(op)
                return plan[::-1]
            queue.append(succ)
    return None


#: Search functions by name; each takes a Task and returns a list of operators or None.
SEARCHES: dict[str, Callable[[Task], list[Operator] | None]] = {"bfs": breadth_first_search}


def search(task: Task, algorithm: str = "bfs") -> list[Operator] | None:
    try:
        fn = SEARCHES[algorithm]
    except KeyError:
        raise ValueError(f"unknown search {algorithm!r}; known: {', '.join(sorted(SEARCHES))}") from None
    return fn(task)


# -- grounding ---------------------------------------------------------------------------------------------------
def _at(place: str) -> tuple:
    return ("robot-at", place)


def handover_task(world: World, target: str, robot_at: str | None = ROBOT_START,
                  holding: str | None = None) -> Task | None:
    """The STRIPS task "the human holds `target`" from the robot at `robot_at` holding `holding`.
    None if no plan can exist (the target is a location)."""
    if target not in world:
        raise ValueError(f"unknown object {target!r}")
    obj = world[target]
    goal = frozenset({("human-holds", target)})
    if world.human_holding == target:
        return Task(f"give {target}", goal, goal, ())
    if not obj.movable:
        return None
    name = world.display_name
    init: set = {("hand-empty",)} if holding is None else {("holding", holding)}
    if robot_at is not None:
        init.add(_at(robot_at))
    for c in world.chain(target):
        if world[c].is_open:
            init.add(("open", c))

    ops: list[Operator] = []
    places: list[str] = []
    loc = None if holding == target else world.location_of(target)
    if loc is not None:
        places.append(loc)
    places.append(HUMAN)
    for p in places:  # a move is always possible and leaves every other place
        others = frozenset(_at(q) for q in places if q != p)
        ops.append(Operator(f"move to {p}", frozenset(), frozenset({_at(p)}), others))

    if loc is not None:
        lo = world[loc]
        here = {_at(loc)}
        if lo.openable:
            if not lo.is_open:
                ops.append(Operator(f"open {loc}", frozenset(here), frozenset({("open", loc)})))
            here.add(("open", loc))
        if holding is not None:  # put the held object down first (only if it is not the target)
            rel = lo.child_relation
            ops.append(Operator(f"put {name(holding)} {'into' if rel == 'inside' else 'onto'} {loc}",
                                frozenset(here | {("holding", holding)}), frozenset({("hand-empty",)}),
                                frozenset({("holding", holding)})))
        pre = set(here) | {("hand-empty",)}
        text = f"pick up {name(target)}"
        if obj.container != loc:  # inside/on a receptacle
            r = world[obj.container]
            if r.openable:
                if not r.is_open:
                    ops.append(Operator(f"open {name(r.name)}", frozenset(here), frozenset({("open", r.name)})))
                pre.add(("open", r.name))
            text += f" from {name(r.name)}"
        ops.append(Operator(text, frozenset(pre), frozenset({("holding", target)}), frozenset({("hand-empty",)})))

    ops.append(Operator(f"give {name(target)} to human", frozenset({_at(HUMAN), ("holding", target)}),
                        frozenset({("human-holds", target), ("hand-empty",)}), frozenset({("holding", target)})))
    return Task(f"give {target}", frozenset(init), goal, tuple(ops))


# -- the planner's API ------------------------------------------------------------------------------------------
def plan_for(world: World, target: str, robot_at: str | None = ROBOT_START, holding: str | None = None,
             algorithm: str = "bfs") -> Plan | None:
    task = handover_task(world, target, robot_at, holding)
    if task is None:
        return None
    ops = search(task, algorithm)
    return None if ops is None else Plan([op.name for op in ops], target)


def plan_handover(world: World, targets: Iterable[str], robot_at: str | None = ROBOT_START,
                  holding: str | None = None, algorithm: str = "bfs") -> Plan | None:
    """The shortest plan after which the human holds one of `targets` (ties: first target in order), or None."""
    best: Plan | None = None
    for t in dict.fromkeys(targets):
        plan = plan_for(world, t, robot_at, holding, algorithm)
        if plan is not None and (best is None or len(plan) < len(best)):
            best = plan
    return best


def expert_actions(world: World, target: str) -> list[str] | None:
    """The benchmark expert's demonstration for handing over `target`: ``move to L``, ``open L`` if closed,
    ``open R`` if the target is in a closed receptacle, ``pick up X [from R]``, ``move to human``, ``give X to
    human``. That is the shortest plan from no location; it equals ``demo_actions`` on every dev episode."""
    plan = plan_for(world, target, robot_at=EXPERT_START)
    return None if plan is None else plan.actions


def _situation(world: World, target: str, robot_at: str | None, holding: str | None) -> tuple:
    """What a hand-over plan's length depends on: two targets with the same situation have grounded tasks that
    differ only in names, so their shortest plans have the same length."""
    obj = world[target]
    if world.human_holding == target or not obj.movable or holding == target:
        return (target,)  # rare cases: plan them one by one
    loc = world.location_of(target)
    if loc is None:
        return (target,)
    lo = world[loc]
    rec = world[obj.container] if obj.container != loc else None
    return (loc == robot_at, lo.openable and not lo.is_open, rec is not None,
            rec is not None and rec.openable and not rec.is_open, holding is not None)


def plan_lengths(world: World, candidates: Iterable[str], robot_at: str | None = ROBOT_START,
                 holding: str | None = None) -> dict[str, int]:
    """Shortest hand-over plan length per candidate; candidates with no plan are left out. One search per
    distinct situation (see `_situation`), so scoring every object of a scene stays cheap."""
    out: dict[str, int] = {}
    known: dict[tuple, int | None] = {}
    for c in dict.fromkeys(candidates):
        if c not in world:
            raise ValueError(f"unknown object {c!r}")
        key = _situation(world, c, robot_at, holding)
        if key not in known:
            plan = plan_for(world, c, robot_at, holding)
            known[key] = None if plan is None else len(plan)
        if known[key] is not None:
            out[c] = known[key]
    return out
