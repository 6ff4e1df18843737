"""The human's plan (spec section 5, step 3): the sub-goals in a random order, each planned from the state the
previous one left by a weighted A* search, f = h + 0.7 g, over the human's pick-and-place actions, with the
relaxed-plan cost of `relaxed.py` as h. Specialised to pick-and-place: a search state holds only what the
sub-goal can change (where the human is, what it holds, where the sub-goal's objects are, which containers are
open), and only actions that can serve the sub-goal are generated (moves to where a subject or a target is,
opening a needed container, picking a subject, putting it into a target, carrying a movable target receptacle to
where the subjects are, closing a target that must end closed).
Ties in f are broken by a random key, so equally good plans are drawn at random, as the benchmark's own search
does through its queue order.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np

from ..actions.human import HumanAction
from ..logic.subgoal import Subgoal
from ..world import World
from .relaxed import WorldView, relaxed_cost

G_WEIGHT = 0.7
MAX_EXPANSIONS = 20000


class NoPlan(RuntimeError):
    """The sub-goal cannot be reached from this world (or the search ran out of expansions)."""


@dataclass(frozen=True)
class HumanPlan:
    """A plan split by sub-goal, in the order the human works on them."""

    order: tuple[Subgoal, ...]
    sub_plans: tuple[tuple[HumanAction, ...], ...]

    @property
    def actions(self) -> list[HumanAction]:
        return [a for p in self.sub_plans for a in p]

    def __len__(self) -> int:
        return sum(len(p) for p in self.sub_plans)


class _SearchView:
    """The relaxed-cost view of a search state: subjects' positions and open containers from the state."""

    __slots__ = ("p", "at", "holding", "pos", "opened")

    def __init__(self, problem: "_Problem", state):
        at, hold, pos, opened = state
        self.p = problem
        self.at = at
        self.holding = problem.movers[hold] if hold >= 0 else None
        self.pos = pos
        self.opened = opened

    def container(self, name: str) -> str | None:
        i = self.p.index.get(name)
        if i is not None:
            return self.pos[i]
        return self.p.world[name].container

    def is_open(self, name: str) -> bool:
        if name in self.p.tracked:
            return name in self.opened
        return self.p.world[name].is_open

    def subjects(self, type_: str) -> list[str]:
        return self.p.subjects

    def candidates(self, sg: Subgoal) -> list[str]:
        return self.p.targets


class _Problem:
    def __init__(self, world: World, sg: Subgoal, order=None):
        self.world = world
        self.sg = sg
        self.order = order
        self.subjects = world.of_type(sg.subject_type)
        self.targets = sg.candidate_targets(world)
        if not self.subjects or not self.targets:
            raise NoPlan(f"no {sg.subject_type} or no target for {sg}")
        # movable target receptacles resting on a location can be carried to the subjects
        self.carriable = [t for t in self.targets if not world[t].is_location and t not in self.subjects
                          and world[t].container is not None and world[world[t].container].is_location]
        self.movers = self.subjects + self.carriable
        self.n_subjects = len(self.subjects)
        self.index = {x: i for i, x in enumerate(self.movers)}
        tracked = set(self.targets) | {o.name for o in world if o.is_location}
        for x in self.subjects:
            c = world[x].container
            if c is not None:
                tracked.add(c)
        for t in list(tracked):
            c = world[t].container
            if c is not None:
                tracked.add(c)
        self.tracked = frozenset(t for t in tracked if world[t].openable)

    def start(self):
        w = self.world
        hold = self.index.get(w.human_holding, -1) if w.human_holding else -1
        pos = tuple(w[x].container for x in self.movers)
        opened = frozenset(t for t in self.tracked if w[t].is_open)
        return (w.human_at, hold, pos, opened)

    def h(self, state) -> int:
        return relaxed_cost(_SearchView(self, state), self.world, (self.sg,), self.order)

    # -- helpers over a state ---------------------------------------------------------------------------------
    def _loc(self, view: _SearchView, c: str) -> str | None:
        return c if self.world[c].is_location else view.container(c)

    def _closed(self, view: _SearchView, c: str) -> bool:
        o = self.world[c]
        return o.child_relation == "inside" and "openable" in o.abilities and not view.is_open(c)

    def _reach(self, view: _SearchView, c: str, out: list, moves: set) -> bool:
        """Is container `c` reachable from where the human stands? If not, add the opening or the move it needs."""
        loc = self._loc(view, c)
        if loc is None:
            return False
        if view.at != loc:
            moves.add(loc)
            return False
        ok = True
        if loc != c and self._closed(view, loc):
            out.append(("open", loc, loc))
            ok = False
        elif self._closed(view, c):
            out.append(("open", c, loc))
            ok = False
        return ok

    def successors(self, state):
        at, hold, pos, opened = state
        view = _SearchView(self, state)
        out: list = []
        moves: set = set()
        sg = self.sg
        ns = self.n_subjects
        pending_locs = set()
        for i in range(ns):
            c = pos[i]
            if c is None or (sg.target is not None and c == sg.target and sg.quantifier == "forall"):
                continue
            loc = self._loc(view, c)
            if loc is not None:
                pending_locs.add(loc)
        if hold < 0:
            for i in range(ns):
                c = pos[i]
                if c is None:
                    continue
                if sg.target is not None and c == sg.target and sg.quantifier == "forall":
                    continue  # already in place
                if self._reach(view, c, out, moves):
                    out.append(("pick", i, c))
            for j in range(ns, len(self.movers)):  # pick up a target receptacle to carry it
                c = pos[j]
                if c is not None and c == at and pending_locs - {at} and self._reach(view, c, out, set()):
                    out.append(("pick", j, c))
            if sg.target_closed:
                for t in self.targets:
                    if view.is_open(t) and all(p == t for p in pos[:ns]) and self._loc(view, t) == at:
                        out.append(("close", t, at))
        elif hold < ns:
            for t in self.targets:
                if self._reach(view, t, out, moves):
                    out.append(("put", hold, t))
        else:  # carrying a target receptacle: set it down where subjects wait (or here)
            for loc in pending_locs:
                if loc != at:
                    moves.add(loc)
            if not self._closed(view, at):
                out.append(("put", hold, at))
            elif self.world[at].openable:
                out.append(("open", at, at))
        for loc in sorted(moves):
            out.append(("move", loc, None))
        seen = set()
        for act in out:
            if act in seen:
                continue
            seen.add(act)
            yield act, self.apply(state, act)

    def apply(self, state, act):
        at, hold, pos, opened = state
        kind, a, b = act
        if kind == "move":
            return (a, hold, pos, opened)
        if kind == "open":
            return (at, hold, pos, opened | {a})
        if kind == "close":
            return (at, hold, pos, opened - {a})
        if kind == "pick":
            pos = pos[:a] + (None,) + pos[a + 1:]
            return (at, a, pos, opened)
        # put
        pos = pos[:a] + (b,) + pos[a + 1:]
        return (at, -1, pos, opened)

    def to_action(self, state, act) -> HumanAction:
        at = state[0]
        kind, a, b = act
        w = self.world
        if kind == "move":
            return HumanAction("human-move", "move", target=a, location=at)
        if kind in ("open", "close"):
            if w[a].is_location:
                return HumanAction(f"human-{kind}-location", kind, target=a, location=a)
            return HumanAction(f"human-{kind}-receptacle-at-location", kind, target=a, location=at)
        if kind == "pick":
            x, c = self.movers[a], b
            if w[c].is_location:
                return HumanAction("human-pick-up-at-location", "pick", target=x, location=at, container=c)
            return HumanAction("human-pick-up-from-receptacle-at-location", "pick", target=x, location=at, container=c)
        x, t = self.movers[a], b
        rel = w[t].child_relation
        where = "location" if w[t].is_location else "receptacle-at-location"
        return HumanAction(f"human-put-{rel}-{where}", "put", target=x, location=at, container=t, relation=rel)


class SubgoalSearch:
    """The weighted A* for one sub-goal from one world under one location order, reusable: `plan(rng)` runs the
    search with fresh tie keys from `rng`. The relaxed cost and the successors of a state are memoised, since they
    do not depend on the tie keys: repeated runs (the exact replay draws several per sub-goal) revisit the same
    states, and a single run asks h of each expanded state twice (when it is queued and when it is popped)."""

    def __init__(self, world: World, sg: Subgoal, order=None):
        self.prefix: tuple[HumanAction, ...] = ()
        held = world.human_holding
        if held is not None and held not in world.of_type(sg.subject_type) and held not in sg.candidate_targets(world):
            self.prefix = put_down(world)  # hands full of something this sub-goal does not need: set it down here first
            world = apply_plan(world, self.prefix)
        self.problem = _Problem(world, sg, order)  # raises NoPlan when there is no subject or no target
        self._h: dict = {}
        self._succ: dict = {}

    def h(self, state) -> int:
        v = self._h.get(state)
        if v is None:
            v = self._h[state] = self.problem.h(state)
        return v

    def successors(self, state) -> list:
        v = self._succ.get(state)
        if v is None:
            v = self._succ[state] = list(self.problem.successors(state))
        return v

    def plan(self, rng: np.random.Generator, max_expansions: int = MAX_EXPANSIONS) -> tuple[HumanAction, ...]:
        problem = self.problem
        start = problem.start()
        h0 = self.h(start)
        if h0 == 0:
            return self.prefix
        ties = rng.random(4096)
        tick = 0
        # queue entries: (f, tie, g, state, parent entry id); nodes: id -> (state, parent id, action)
        nodes: list = [(start, -1, None)]
        queue = [(float(h0), 0.0, 0, 0)]
        visited = {start}
        expansions = 0
        while queue:
            f, _, g, nid = heapq.heappop(queue)
            state = nodes[nid][0]
            if self.h(state) == 0:  # satisfied
                acts = []
                while nodes[nid][1] >= 0:
                    st, parent, act = nodes[nid]
                    acts.append((nodes[parent][0], act))
                    nid = parent
                return self.prefix + tuple(problem.to_action(s, a) for s, a in reversed(acts))
            expansions += 1
            if expansions > max_expansions:
                break
            for act, child in self.successors(state):
                if child in visited:
                    continue
                visited.add(child)
                nodes.append((child, nid, act))
                h = self.h(child)
                tie = ties[tick % 4096]
                tick += 1
                heapq.heappush(queue, (h + G_WEIGHT * (g + 1), tie, g + 1, len(nodes) - 1))
        raise NoPlan(f"no plan for {problem.sg} within {max_expansions} expansions")


def plan_subgoal(world: World, sg: Subgoal, rng: np.random.Generator,
                 max_expansions: int = MAX_EXPANSIONS, order=None) -> tuple[HumanAction, ...]:
    """A plan for one sub-goal from `world` (empty if it already holds). Raises NoPlan."""
    return SubgoalSearch(world, sg, order).plan(rng, max_expansions)


def put_down(world: World) -> tuple[HumanAction, ...]:
    """Actions that set the held object down where the human stands (opening the location if need be)."""
    at, held = world.human_at, world.human_holding
    loc = world[at]
    out = []
    if loc.child_relation == "inside" and loc.openable and not loc.is_open:
        out.append(HumanAction("human-open-location", "open", target=at, location=at))
    rel = loc.child_relation
    out.append(HumanAction(f"human-put-{rel}-location", "put", target=held, location=at, container=at, relation=rel))
    return tuple(out)


def apply_plan(world: World, actions) -> World:
    for a in actions:
        world = a.apply(world)
    return world


def plan_goal(world: World, subgoals, rng: np.random.Generator, loc_order=None) -> tuple[HumanPlan, World]:
    """Sub-goals in a random order, each planned from the state the previous one left. Raises NoPlan.
    `loc_order`: the episode's location order for the benchmark's heuristic quirks (None: plain relaxed cost)."""
    order = [subgoals[i] for i in rng.permutation(len(subgoals))]
    plans = []
    for sg in order:
        plan = plan_subgoal(world, sg, rng, order=loc_order)
        world = apply_plan(world, plan)
        plans.append(plan)
    return HumanPlan(tuple(order), tuple(plans)), world


def goal_cost(world: World, subgoals, at: str | None = None, holding: str | None = ...,  # type: ignore
              order=None) -> int:
    """The relaxed cost of the whole goal from `world` (optionally with the human elsewhere / holding something)."""
    return relaxed_cost(WorldView(world, at, holding), world, subgoals, order)
