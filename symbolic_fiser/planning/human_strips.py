"""The human's domain grounded as STRIPS for any goal of the whole benchmark (spec section 10), with the FF
heuristic: what the benchmark's generator plans the human with (data_generation/domain.pddl, the pdsketch
strips planner with h_FF), for goals with states, concrete subjects and the other shapes the v2 planner
(generation/human_planner.py, kept for the 25 v2 goals) does not know. It sits in planning/, below the
generator (which plans the human with it and scores the robot's operators with `HumanDomain.ff_from`) and the
listener's benchmark scoring (inference/pair_rewards.py, the same h_FF), which both import it from here.

**Facts** (tuples): ``("h", place)`` the human stands there; ``("empty",)`` / ``("hold", x)``; ``("at", x, c)``
x rests directly in or on c (the way c holds things); ``("s", o, key, value)`` a boolean state, one of the two
values kept. **Tracked** objects (the only ones that move or change): the sub-goals' subjects and movable
targets, the tools their states need (knives to slice, the valid cleaning tools to clean), the containers and
appliances around them only through their open / toggled states. **Places**: the locations where tracked
objects or targets rest, the appliances the state actions need, the floor and where the human stands.

**Operators** are the human's actions (move, pick up [from a receptacle], put into/onto [a receptacle], open,
close, toggle on/off, heat, cool, slice, soak, clean) with the benchmark's preconditions; the state actions'
places, relations and needs come from the domain's ``robot_actions.txt`` (the same rows as the human's
domain.pddl: heat in or on a toggled microwave/stove/oven with an empty hand, cool inside a toggled refrigerator,
soak inside a toggled sink, slice holding a knife with the object on a location, clean holding a valid (soaked)
tool). Only operators that can matter for the goal are grounded (a state action whose effect the goal or a
tool's readiness asks for; a close or toggle-off only when a goal literal asks for it).

**Goals** are conjunctions of clauses, each clause a list of alternative fact sets ("some y", "some x").
`ff` is FF's relaxed plan length: the relaxed planning graph until every clause has a reached alternative, for
each clause the alternative reached first (first in the list among ties), and the relaxed plan extracted from
the first achievers.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np

from ..actions.human import HumanAction
from ..logic.subgoal import Subgoal
from .robot_domain import CLEANABLE, RobotDomain, load_robot_domain
from ..world import World

G_WEIGHT = 0.7
MAX_EXPANSIONS = 20000
INF = 10 ** 6
H = "h"


class NoPlan(RuntimeError):
    """The goal cannot be reached from this world (or the search ran out of expansions)."""


class BudgetSpent(RuntimeError):
    """The episode's whole search budget (`Budget`) is used up: give up the episode, not just the scene."""


@dataclass
class Budget:
    """Expansions left for one episode's searches, over all its attempts (deterministic, unlike a time limit)."""

    left: int

    def spend(self, n: int = 1):
        self.left -= n
        if self.left < 0:
            raise BudgetSpent("the episode's search budget is spent")


@dataclass(frozen=True, slots=True)
class Op:
    name: str
    args: tuple[str, ...]  # the benchmark's arguments after "h"
    pre: frozenset
    add: frozenset
    dele: frozenset
    place: str  # where the human must stand

    def action(self) -> HumanAction:
        return HumanAction.from_dict({"name": self.name, "arguments": [H, *self.args]})


def _s(o: str, key: str, value: bool) -> tuple:
    return ("s", o, key, bool(value))


def _cleaning_types(obj) -> list[str]:
    return [a[: -len(CLEANABLE)] for a in obj.abilities if a.endswith(CLEANABLE)]


class HumanDomain:
    """The grounded human domain of one goal on one world (positions of untracked objects are taken from it)."""

    def __init__(self, world: World, subgoals, robot: RobotDomain | None = None, extra=(), rank=None,
                 branch: str = "earliest"):
        """`extra`: more objects to track (e.g. every object the robot's operators may hand over or move).
        `rank` (name -> int, optional): the operator order, as the benchmark's grounding order (a set's order in
        its process): places and the alternatives of "some y" in this order, which decides FF's first achievers
        and the alternative it takes among those reached first; default: the world's order.
        `branch`: which alternative of a clause `ff` extracts the relaxed plan of: "earliest", the one reached
        first; "final", the benchmark's (`StripsHFFHeuristic`, see `ff`)."""
        if branch not in ("earliest", "final"):
            raise ValueError(f"branch: expected 'earliest' or 'final', got {branch!r}")
        self.world = world
        self.rank = rank
        self.branch = branch
        self.subgoals = tuple(subgoals)
        self.robot = robot or load_robot_domain()
        w = world
        wanted: set[tuple[str, bool]] = set()  # state literals some sub-goal asks for
        for sg in self.subgoals:
            wanted.update(sg.subject_states)
            wanted.update(sg.target_states)
            if sg.target_closed:
                wanted.add(("open", False))
        tracked: set[str] = set()
        targets: set[str] = set()
        for sg in self.subgoals:
            tracked.update(x for x in sg.subjects(w) if not w[x].is_location)
            for t in sg.candidate_targets(w):
                targets.add(t)
                if not w[t].is_location:
                    tracked.add(t)
        # the state actions the goal can use: those whose effects it asks for, then what their tools need
        actions = [a for a in self.robot.actions.values() if any(e in wanted for e in a.effects)]
        tools: set[str] = set()
        for a in list(actions):
            if a.hand not in ("empty", "any", "cleaning"):
                tools.update(w.of_type(a.hand))
            elif a.hand == "cleaning":
                for x in {x for sg in self.subgoals for x in sg.subjects(w)} | targets:
                    for t in _cleaning_types(w[x]):
                        tools.update(n for n in w.of_type(t))
        for hand, needs in self.robot.ready.items():
            if any(a.hand == hand for a in actions):
                for ability, lit in needs:
                    if any(ability in w[t].abilities for t in tools):
                        wanted.add(lit)
                        actions += [a for a in self.robot.actions.values()
                                    if lit in a.effects and a not in actions]
        tracked |= tools
        tracked |= {n for n in extra if not w[n].is_location}
        self.actions = actions
        self.wanted = wanted
        self.tracked = tracked
        # places: where tracked objects and targets rest, the action places, the floor, the human's place
        places = {"floor", w.human_at} if w.human_at else {"floor"}
        for sg in self.subgoals:
            places.update(x for x in sg.subjects(w) if w[x].is_location)
        for n in tracked | targets:
            loc = w.location_of(n)
            if loc is not None:
                places.add(loc)
        for a in actions:
            for o in w:
                if o.is_location and a.places and o.type in a.places:
                    places.add(o.name)
        self.places = self._ordered([o.name for o in w if o.is_location and o.name in places])
        # static receptacles: untracked receptacles holding tracked objects (they stay put; their open state can
        # change)
        self.static_recs = {}
        for n in tracked:
            c = w[n].container
            if c is not None and not w[c].is_location and c not in tracked:
                self.static_recs[c] = w[c].container
        recs = {r for r in tracked | set(self.static_recs) if w[r].child_relation is not None and not w[r].is_location}
        self.recs = [o.name for o in w if o.name in recs]
        self.ops: list[Op] = []
        self._ground()
        self.by_place: dict[str, list[int]] = {}
        for i, op in enumerate(self.ops):
            self.by_place.setdefault(op.place, []).append(i)
        self._pre_of: dict[tuple, list[int]] = {}
        for i, op in enumerate(self.ops):
            for f in op.pre:
                self._pre_of.setdefault(f, []).append(i)

    def _ordered(self, names: list[str]) -> list[str]:
        if self.rank is None:
            return list(names)
        return sorted(names, key=lambda n: self.rank.get(n, len(self.rank)))

    # -- facts of a world --------------------------------------------------------------------------------------
    def _state_keys(self, o) -> list[str]:
        keys = []
        for k in ("open", "toggled", "cooked", "frozen", "sliced", "soaked", "dusty", "stained"):
            if k in o.states and isinstance(o.states[k], bool):
                keys.append(k)
        return keys

    def state_of(self, world: World) -> frozenset:
        facts = set()
        if world.human_at is not None:
            facts.add(("h", world.human_at))
        facts.add(("hold", world.human_holding) if world.human_holding else ("empty",))
        for n in self.tracked:
            c = world[n].container
            if c is not None:
                facts.add(("at", n, c))
        for n in self._stateful():
            o = world[n]
            for k in self._state_keys(o):
                facts.add(_s(n, k, o.states[k]))
        return frozenset(facts)

    def _stateful(self) -> list[str]:
        return sorted(self.tracked | set(self.places) | set(self.static_recs))

    # -- grounding ---------------------------------------------------------------------------------------------
    def _add(self, name, args, place, pre, add=(), dele=()):
        self.ops.append(Op(name, tuple(args), frozenset(pre), frozenset(add), frozenset(dele), place))

    def _closed_inside(self, c: str) -> bool:
        o = self.world[c]
        return o.child_relation == "inside" and "openable" in o.abilities

    def _access(self, c: str) -> set:
        """What reaching into c needs: c open, if it opens and holds things inside."""
        return {_s(c, "open", True)} if self._closed_inside(c) else set()

    def _rec_at(self, r: str, l: str) -> set | None:
        """Facts for receptacle r resting at place l (and l reachable), None if it cannot be there."""
        if r in self.tracked:
            return {("at", r, l)} | self._access(l)
        if self.static_recs.get(r) != l:
            return None
        return self._access(l)

    def _ground(self):
        w = self.world
        movers = sorted(self.tracked)
        want_close = ("open", False) in self.wanted
        want_off = ("toggled", False) in self.wanted
        want_on = ("toggled", True) in self.wanted
        for l in self.places:
            L = w[l]
            at = ("h", l)
            for l2 in self.places:
                if l2 != l:
                    self._add("human-move", (l, l2), l, {at}, {("h", l2)}, {at})
            if "openable" in L.abilities:
                self._add("human-open-location", (l,), l, {at, _s(l, "open", False)}, {_s(l, "open", True)},
                          {_s(l, "open", False)})
                if want_close:
                    self._add("human-close-location", (l,), l, {at, _s(l, "open", True)}, {_s(l, "open", False)},
                              {_s(l, "open", True)})
            if "toggleable" in L.abilities:
                self._add("human-toggle-on-location", (l,), l, {at, _s(l, "toggled", False)},
                          {_s(l, "toggled", True)}, {_s(l, "toggled", False)})
                if want_off:
                    self._add("human-toggle-off-location", (l,), l, {at, _s(l, "toggled", True)},
                              {_s(l, "toggled", False)}, {_s(l, "toggled", True)})
            rel = L.child_relation
            for x in movers:
                pick_pre = {at, ("empty",), ("at", x, l)} | self._access(l)
                self._add("human-pick-up-at-location", (x, l), l, pick_pre, {("hold", x)}, {("at", x, l), ("empty",)})
                put_pre = {at, ("hold", x)} | self._access(l)
                self._add(f"human-put-{rel}-location", (x, l), l, put_pre, {("at", x, l), ("empty",)},
                          {("hold", x)})
                X = w[x]
                if "toggleable" in X.abilities and (want_on or want_off):
                    reach = {at, ("at", x, l)} | self._access(l)
                    if want_on:
                        self._add("human-toggle-on-movable-at-location", (x, l), l, reach | {_s(x, "toggled", False)},
                                  {_s(x, "toggled", True)}, {_s(x, "toggled", False)})
                    if want_off:
                        self._add("human-toggle-off-movable-at-location", (x, l), l,
                                  reach | {_s(x, "toggled", True)}, {_s(x, "toggled", False)},
                                  {_s(x, "toggled", True)})
            for r in self.recs:
                R = w[r]
                base = self._rec_at(r, l)
                if base is None:
                    continue
                base = base | {at}
                if "openable" in R.abilities:
                    self._add("human-open-receptacle-at-location", (r, l), l, base | {_s(r, "open", False)},
                              {_s(r, "open", True)}, {_s(r, "open", False)})
                    if want_close:
                        self._add("human-close-receptacle-at-location", (r, l), l, base | {_s(r, "open", True)},
                                  {_s(r, "open", False)}, {_s(r, "open", True)})
                rrel = R.child_relation
                for x in movers:
                    if x == r or w[x].is_receptacle:
                        continue
                    inner = self._access(r)
                    self._add("human-pick-up-from-receptacle-at-location", (x, r, l), l,
                              base | inner | {("empty",), ("at", x, r)}, {("hold", x)}, {("at", x, r), ("empty",)})
                    self._add(f"human-put-{rrel}-receptacle-at-location", (x, r, l), l,
                              base | inner | {("hold", x)}, {("at", x, r), ("empty",)}, {("hold", x)})
            for a in self.actions:
                self._ground_state_action(a, l)
        # cleaning a location with a held tool
        for a in self.actions:
            if a.verb != "clean":
                continue
            for l in self.places:
                L = w[l]
                if not any(k in L.states for k in ("dusty", "stained")):
                    continue
                for t in self._tools_for(l):
                    eff = [(k, v) for k, v in a.effects if k in L.states]
                    self._add("human-clean-location", (t, l), l, {("h", l), ("hold", t)} | self._ready(t),
                              {_s(l, k, v) for k, v in eff}, {_s(l, k, not v) for k, v in eff})

    def _tools_for(self, o: str) -> list[str]:
        types = _cleaning_types(self.world[o])
        return sorted(t for t in self.tracked if self.world[t].type in types)

    def _ready(self, tool: str) -> set:
        out = set()
        for ability, (k, v) in self.robot.ready.get("cleaning", ()):
            if ability in self.world[tool].abilities:
                out.add(_s(tool, k, v))
        return out

    def _ground_state_action(self, a, l: str):
        w = self.world
        L = w[l]
        if not a.place_fits(L.type):
            return
        at = ("h", l)
        place_pre = {_s(l, k, v) for k, v in a.place_needs}
        place_add = {_s(l, k, v) for k, v in a.place_effects}
        place_del = {_s(l, k, not v) for k, v in a.place_effects}
        rel = L.child_relation
        if a.relation in ("inside", "ontop") and rel != a.relation:
            return
        names = {"heat": "human-heat-obj", "cool": "human-cool-obj", "soak": "human-soak-obj",
                 "slice": "human-slice-obj", "clean": "human-clean-obj-at-location"}
        for x in sorted(self.tracked):
            X = w[x]
            if X.is_location or not a.applies_to(X.abilities, X.is_receptacle):
                continue
            eff = [(k, v) for k, v in a.effects if k in X.states]
            if not eff:
                continue
            pre = {at, ("at", x, l)} | place_pre
            if a.relation == "reach":
                pre |= self._access(l)
            add = {_s(x, k, v) for k, v in eff} | place_add
            dele = {_s(x, k, not v) for k, v in eff} | place_del
            if a.hand == "empty":
                self._add(names[a.verb], (x, l), l, pre | {("empty",)}, add, dele)
            elif a.hand == "any":
                self._add(names[a.verb], (x, l), l, pre, add, dele)
            elif a.hand == "cleaning":
                for t in self._tools_for(x):
                    if t != x:
                        self._add(names[a.verb], (x, t, l), l, pre | {("hold", t)} | self._ready(t), add, dele)
            else:
                for k in sorted(w.of_type(a.hand)):
                    if k != x and k in self.tracked:
                        self._add(names[a.verb], (x, k, l), l, pre | {("hold", k)}, add, dele)

    # -- goals -------------------------------------------------------------------------------------------------
    def _lits(self, o: str, lits) -> frozenset | None:
        """Facts for state literals on o; None if one cannot hold (a state o does not have asked true)."""
        out = set()
        obj = self.world[o]
        for k, v in lits:
            if k not in obj.states:
                if v:
                    return None
                continue
            out.add(_s(o, k, v))
        return frozenset(out)

    def _placed(self, sg: Subgoal, x: str, t: str) -> frozenset | None:
        xs = self._lits(x, sg.subject_states)
        if xs is None or self.world[x].is_location:
            return None
        return frozenset({("at", x, t)}) | xs

    def _target_ok(self, sg: Subgoal, t: str) -> frozenset | None:
        lits = tuple(sg.target_states) + ((("open", False),) if sg.target_closed else ())
        return self._lits(t, lits)

    def clauses(self, subgoals=None) -> list[list[frozenset]]:
        """The goal as a conjunction of clauses (alternatives of fact sets). An empty clause cannot hold."""
        out: list[list[frozenset]] = []
        w = self.world
        for sg in (self.subgoals if subgoals is None else subgoals):
            xs = sg.subjects(w)
            if sg.relation is None:
                alts = [self._lits(x, sg.subject_states) for x in xs]
                if sg.quantifier == "exists":
                    out.append([a for a in alts if a is not None])
                else:
                    out.extend([[a] if a is not None else [] for a in alts] or ([[]] if sg.quantifier == "the" else []))
                continue
            cands = self._ordered(sg.candidate_targets(w))
            if sg.target_each:
                for x in xs:
                    alts = []
                    for t in cands:
                        p, ok = self._placed(sg, x, t), self._target_ok(sg, t)
                        if p is not None and ok is not None:
                            alts.append(p | ok)
                    out.append(alts)
                continue
            if sg.target is not None:
                t = sg.target
                ok = self._target_ok(sg, t)
                if sg.quantifier == "forall":
                    if not xs:
                        continue
                    for x in xs:
                        p = self._placed(sg, x, t)
                        out.append([p] if p is not None else [])
                    out.append([ok] if ok is not None else [])
                else:
                    alts = []
                    for x in xs:
                        p = self._placed(sg, x, t)
                        if p is not None and ok is not None:
                            alts.append(p | ok)
                    out.append(alts)
                continue
            alts = []
            for t in cands:
                ok = self._target_ok(sg, t)
                if ok is None:
                    continue
                if sg.quantifier == "forall":
                    ps = [self._placed(sg, x, t) for x in xs]
                    if all(p is not None for p in ps):
                        alts.append(frozenset().union(ok, *ps))
                else:
                    for x in xs:
                        p = self._placed(sg, x, t)
                        if p is not None:
                            alts.append(p | ok)
            out.append(alts)
        return out

    # -- FF --------------------------------------------------------------------------------------------------------
    def _index(self):
        """Integer ids of facts, per operator its precondition and add ids, per fact the operators it enables."""
        fid: dict = {}

        def ids(facts):
            return tuple(fid.setdefault(f, len(fid)) for f in sorted(facts, key=repr))

        self._op_pre = [ids(op.pre) for op in self.ops]
        self._op_add = [ids(op.add) for op in self.ops]
        self._fid = fid
        self._enables: list[list[int]] = [[] for _ in range(len(fid))]
        for i, pre in enumerate(self._op_pre):
            for f in pre:
                self._enables[f].append(i)
        self._pre_len = [len(p) for p in self._op_pre]

    def ff(self, state: frozenset, clauses) -> int:
        """FF's relaxed plan length for the clauses from `state` (INF if the relaxation cannot reach them).

        The planning graph grows until every clause has a reached alternative (level L). With ``branch="earliest"``
        each clause's plan is that of its alternative reached first. With ``branch="final"``, as the benchmark's
        ``StripsHFFHeuristic``, the goal is read only at level L: a clause takes one of its alternatives true at L,
        even when another was true earlier (an exists clause already met in `state` may still send the plan after
        another object). Which one: for a clause of single changeable facts (the benchmark's simple disjunction,
        ``next(iter(intersection))``, a string set's order in its process) the first by `_fact_rank`; otherwise
        (a disjunction of conjunctions) the first in the clause's order."""
        if self.satisfied(state, clauses):
            return 0
        if not hasattr(self, "_fid"):
            self._index()
        fid = self._fid
        n = len(fid)
        alts = []  # per alternative: (clause index, fact ids); facts the operators never add nor hold: unreachable
        for ci, c in enumerate(clauses):
            for a in c:
                ids = []
                ok = True
                for f in a:
                    i = fid.get(f)
                    if i is None:
                        if f not in state:
                            ok = False
                            break
                        continue
                    ids.append(i)
                if ok:
                    alts.append((ci, ids))
        level = [-1] * n
        missing = [len(ids) for _, ids in alts]
        alts_of: dict[int, list[int]] = {}
        for k, (_, ids) in enumerate(alts):
            for i in ids:
                alts_of.setdefault(i, []).append(k)
        open_clauses = len(clauses)
        clause_done = [False] * len(clauses)
        chosen: list[int | None] = [None] * len(clauses)
        unmet = list(self._pre_len)
        enables = self._enables
        ready: list[int] = []
        new = [fid[f] for f in state if f in fid]
        for k, (ci, ids) in enumerate(alts):
            if missing[k] == 0 and not clause_done[ci]:
                clause_done[ci] = True
                chosen[ci] = k
                open_clauses -= 1
        achiever = [-1] * n
        k_level = 0
        op_add = self._op_add
        while True:
            for f in new:
                if level[f] >= 0:
                    continue
                level[f] = k_level
                for j in enables[f]:
                    unmet[j] -= 1
                    if unmet[j] == 0:
                        ready.append(j)
                for a in alts_of.get(f, ()):
                    missing[a] -= 1
                    if missing[a] == 0:
                        ci = alts[a][0]
                        if not clause_done[ci]:
                            clause_done[ci] = True
                            chosen[ci] = a
                            open_clauses -= 1
            if open_clauses == 0:
                break
            if not ready:
                return INF
            nxt = []
            for j in sorted(ready):
                for f in op_add[j]:
                    if level[f] < 0 and achiever[f] < 0:
                        achiever[f] = j
                        nxt.append(f)
            ready = []
            new = nxt
            k_level += 1
        if self.branch == "final":
            chosen = self._final_branches(clauses, alts, missing)
        goals: dict[int, set] = {}
        for a in chosen:
            for f in alts[a][1]:
                goals.setdefault(level[f], set()).add(f)
        plan: set[int] = set()
        true_at: set = set()
        op_pre = self._op_pre
        for lv in range(max(goals, default=0), 0, -1):
            for f in goals.get(lv, ()):
                if (f, lv) in true_at:
                    continue
                j = achiever[f]
                plan.add(j)
                for p in op_pre[j]:
                    pl = level[p]
                    if pl > 0:
                        goals.setdefault(pl, set()).add(p)
                for e in op_add[j]:
                    true_at.add((e, lv))
                    true_at.add((e, lv - 1))
        return len(plan)

    def _fact_rank(self, fid_of: int) -> tuple:
        """A fact's place in the order a set of the benchmark's proposition strings iterates in: the episode's
        `rank` of the objects it names (default: the world's order), then the fact's text."""
        f = self._facts[fid_of]
        names = [x for x in f[1:] if isinstance(x, str) and x in self.world]
        order = self.rank if self.rank is not None else self._world_rank
        return tuple(order.get(n, len(order)) for n in names) + (repr(f),)

    def _final_branches(self, clauses, alts, missing) -> list[int]:
        """Per clause, the alternative (index into `alts`) the benchmark's FF extracts at the last level: among
        the clause's alternatives reached by then, the first by `_fact_rank` when each is a single changeable
        fact, else the first in the clause's order."""
        if not hasattr(self, "_facts"):
            self._facts = {i: f for f, i in self._fid.items()}
            self._world_rank = {o.name: i for i, o in enumerate(self.world)}
        per: list[list[int]] = [[] for _ in clauses]
        for k, (ci, _) in enumerate(alts):
            if missing[k] == 0:
                per[ci].append(k)
        out = []
        for ks in per:
            true = [k for k in ks if not alts[k][1]]  # met by facts no operator changes: the clause is true
            if true:
                out.append(true[0])
            elif all(len(alts[k][1]) == 1 for k in ks):
                out.append(min(ks, key=lambda k: self._fact_rank(alts[k][1][0])))
            else:
                out.append(ks[0])
        return out

    def used_facts(self, clauses) -> frozenset:
        """The facts FF can read for these clauses: operators' preconditions and the clauses' facts. A state
        change outside them leaves `ff` as it is."""
        out = set()
        for op in self.ops:
            out |= op.pre
        for c in clauses:
            for a in c:
                out |= a
        return frozenset(out)

    def ff_from(self, world: World):
        """A function world -> h_FF of the domain's goal clauses, for worlds one step from `world`: one that
        changes nothing FF reads (`used_facts`) gets `world`'s h_FF without a new search."""
        clauses = self.clauses()
        used = self.used_facts(clauses)
        now = self.state_of(world)
        h_now = self.ff(now, clauses)

        def cost(w: World) -> int:
            s = self.state_of(w)
            if not (s ^ now) & used:  # nothing FF reads has changed
                return h_now
            return self.ff(s, clauses)

        return cost

    @staticmethod
    def satisfied(state: frozenset, clauses) -> bool:
        return all(any(a <= state for a in c) for c in clauses)

    # -- search ------------------------------------------------------------------------------------------------
    def successors(self, state: frozenset):
        at = next((f[1] for f in state if f[0] == "h"), None)
        for i in self.by_place.get(at, ()):
            op = self.ops[i]
            if op.pre <= state:
                yield i, (state - op.dele) | op.add

    def plan(self, state: frozenset, clauses, rng: np.random.Generator,
             max_expansions: int = MAX_EXPANSIONS, budget: Budget | None = None) -> list[Op]:
        """Weighted A* (f = h_FF + 0.7 g) with deferred evaluation: a state is queued with its parent's h and
        evaluated when it is expanded (FF is the cost of the search: this evaluates one state per expansion,
        not one per successor). Ties by random keys. The human's plan for the clauses; NoPlan if none."""
        if any(not c for c in clauses):
            raise NoPlan("a clause of the goal cannot hold on this world")
        if self.satisfied(state, clauses):
            return []
        h0 = self.ff(state, clauses)
        if h0 >= INF:
            raise NoPlan("the goal is not reachable in the relaxation")
        ties = rng.random(4096)
        tick = 0
        nodes = [(state, -1, -1)]
        queue = [(float(h0), 0.0, 0, 0)]
        seen = {state}
        expansions = 0
        while queue:
            _, _, g, nid = heapq.heappop(queue)
            s = nodes[nid][0]
            if self.satisfied(s, clauses):
                out = []
                while nodes[nid][1] >= 0:
                    out.append(self.ops[nodes[nid][2]])
                    nid = nodes[nid][1]
                return out[::-1]
            hv = h0 if nid == 0 else self.ff(s, clauses)
            if hv >= INF:
                continue
            expansions += 1
            if budget is not None:
                budget.spend()
            if expansions > max_expansions:
                break
            for i, child in self.successors(s):
                if child in seen:
                    continue
                seen.add(child)
                nodes.append((child, nid, i))
                heapq.heappush(queue, (hv + G_WEIGHT * (g + 1), float(ties[tick % 4096]), g + 1, len(nodes) - 1))
                tick += 1
        raise NoPlan(f"no plan within {max_expansions} expansions")
