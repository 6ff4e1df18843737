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

**Orders.** Only the order of the operators depends on the operator order `rank` (the places' order); the
operators, facts and the relaxed planning graph's levels do not. `Grounding` grounds a goal's domain once,
`HumanDomain` is it in one order (the operators as grounding in that order lists them), and `ff` reads the
levels of a state (`Grounding.levels`, numpy over flat precondition / add arrays) that every order shares; per
order only the achievers (the first operator in the order among those reaching a fact first), the alternative a
clause completes with and the extraction are left (tests/test_human_strips_shared.py holds it to the per-order
search it replaced, tests/ff_reference.py).
"""
from __future__ import annotations

import heapq
from collections import defaultdict
from dataclasses import dataclass, field
from functools import cached_property
from itertools import count

import numpy as np

from ..actions.human import HumanAction
from ..logic.subgoal import Subgoal
from .robot_domain import CLEANABLE, RobotDomain, load_robot_domain
from ..world import World

G_WEIGHT = 0.7
MAX_EXPANSIONS = 20000
INF = 10 ** 6
UNREACHED = 10 ** 9  # a fact or operator the relaxed planning graph never reaches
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


class Grounding:
    """The human's domain of one goal on one world grounded once for every operator order: the tracked objects,
    places, operators and facts do not depend on `rank`, only the order of the places (and so of the operators)
    does. `HumanDomain` is this grounding in one order; the relaxed planning graph's levels (`levels`) are shared
    by every order. Facts have integer ids (`fid`), operators their precondition and add ids in the facts' text
    order (`op_pre`, `op_add`), also as flat numpy arrays for the graph."""

    def __init__(self, world: World, subgoals, robot: RobotDomain | None = None, extra=(), places_order=None):
        """`extra`: more objects to track (e.g. every object the robot's operators may hand over or move).
        `places_order` (optional): the order to ground the places in (default: the world's order); `order` gives any
        other order's operators without grounding again."""
        self.world = world
        self.subgoals = tuple(subgoals)
        self.extra = frozenset(extra)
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
        self.places = [o.name for o in w if o.is_location and o.name in places]
        if places_order is not None:
            assert sorted(places_order) == sorted(self.places), "places: another set of places"
            self.places = list(places_order)
        # static receptacles: untracked receptacles holding tracked objects (they stay put; their open state can
        # change)
        self.static_recs = {}
        for n in tracked:
            c = w[n].container
            if c is not None and not w[c].is_location and c not in tracked:
                self.static_recs[c] = w[c].container
        recs = {r for r in tracked | set(self.static_recs) if w[r].child_relation is not None and not w[r].is_location}
        self.recs = [o.name for o in w if o.name in recs]
        self._meta: list[tuple] = []  # per operator (name, arguments, place)
        self._ids: dict = defaultdict(count().__next__)  # fact -> id while grounding (in first-seen order)
        self._pre_ids: list[int] = []
        self._pre_lens: list[int] = []
        self._add_ids: list[int] = []
        self._add_lens: list[int] = []
        self._del_ids: list[int] = []
        self._del_lens: list[int] = []
        self._access_of: dict[str, set] = {}  # memos of the grounding (sets never changed in place)
        self._tools_of: dict[str, list] = {}
        self._ready_of: dict[str, set] = {}
        self._subjects: dict[int, list] = {}  # (the actions are this grounding's own: `self.actions`)
        # per operator where its grounding loop put it (see `order`): (0, place, 0, destination) a move, (0, place,
        # 1, -1) another operator at a place, (1, cleaning action, place, -1) the cleaning of a location; places
        # by their index in `places`
        self._slots: list[tuple] = []
        self._slot: tuple = ()
        self._ground()
        self._index()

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
        objects = world.objects
        for n in self.tracked:
            c = objects[n].container
            if c is not None:
                facts.add(("at", n, c))
        # an object's state facts, kept per name with the object they were read from (a world's objects are
        # never changed in place: the worlds one robot operator apart share all but one)
        memo = self._state_facts
        for n in self._stateful:
            o = objects[n]
            e = memo.get(n)
            if e is None or e[0] is not o:
                e = memo[n] = (o, tuple(_s(n, k, o.states[k]) for k in self._state_keys(o)))
            facts.update(e[1])
        return frozenset(facts)

    @cached_property
    def _stateful(self) -> list[str]:
        return sorted(self.tracked | set(self.places) | set(self.static_recs))

    @cached_property
    def _state_facts(self) -> dict:
        return {}

    # -- grounding ---------------------------------------------------------------------------------------------
    def _add(self, name, args, place, pre, add=(), dele=()):
        # as flat lists of integers (few live objects per operator: the collector's walks stay short); `Op`s are
        # made when `ops` is read
        self._meta.append((name, args, place))
        id_of = self._ids.__getitem__  # (a new fact gets the next id)
        self._pre_ids.extend(map(id_of, pre))
        self._pre_lens.append(len(pre))
        self._add_ids.extend(map(id_of, add))
        self._add_lens.append(len(add))
        self._del_ids.extend(map(id_of, dele))
        self._del_lens.append(len(dele))
        self._slots.append(self._slot)

    def _add_pick_put(self, x, l, at, into, put):
        """`_add` of human-pick-up-at-location (pre (at, empty, here) + into, add held, del here, empty) and the
        put of x at l (pre (at, held) + into, add here, empty, del held): the same lists, ids taken in the same
        order, without `_add`'s per-fact lookups (the hottest loop of the grounding)."""
        id_of = self._ids.__getitem__
        held, here = ("hold", x), ("at", x, l)
        i_at, i_empty, i_here = id_of(at), id_of(("empty",)), id_of(here)
        i_into = [id_of(f) for f in into]
        i_held = id_of(held)
        n = 3 + len(i_into)
        self._meta += (("human-pick-up-at-location", (x, l), l), (put, (x, l), l))
        self._pre_ids += [i_at, i_empty, i_here, *i_into, i_at, i_held, *i_into]
        self._pre_lens += (n, n - 1)
        self._add_ids += (i_held, i_here, i_empty)
        self._add_lens += (1, 2)
        self._del_ids += (i_here, i_empty, i_held)
        self._del_lens += (2, 1)
        self._slots += (self._slot, self._slot)

    def _add_rec_pick_put(self, plain_movers, r, l, reach: tuple, put):
        """`_add` of human-pick-up-from-receptacle-at-location (pre reach + (empty, inside), add held, del
        inside, empty) and the put into r (pre reach + (held,), add inside, empty, del held) for each plain mover
        x other than r, at l: the same lists, ids taken in the same order."""
        id_of = self._ids.__getitem__
        meta, pre_ids, pre_lens = self._meta, self._pre_ids, self._pre_lens
        add_ids, add_lens, del_ids, del_lens, slots = (self._add_ids, self._add_lens, self._del_ids,
                                                       self._del_lens, self._slots)
        i_reach = None
        slot = self._slot
        n = len(reach) + 2
        for x in plain_movers:
            if x == r:
                continue
            if i_reach is None:
                i_reach = [id_of(f) for f in reach]
                i_empty = id_of(("empty",))
            i_inside = id_of(("at", x, r))
            i_held = id_of(("hold", x))
            meta.append(("human-pick-up-from-receptacle-at-location", (x, r, l), l))
            meta.append((put, (x, r, l), l))
            pre_ids += i_reach
            pre_ids += (i_empty, i_inside)
            pre_ids += i_reach
            pre_ids.append(i_held)
            pre_lens += (n, n - 1)
            add_ids += (i_held, i_inside, i_empty)
            add_lens += (1, 2)
            del_ids += (i_inside, i_empty, i_held)
            del_lens += (2, 1)
            slots += (slot, slot)

    def _closed_inside(self, c: str) -> bool:
        o = self.world[c]
        return o.child_relation == "inside" and "openable" in o.abilities

    def _access(self, c: str) -> set:
        """What reaching into c needs: c open, if it opens and holds things inside (one set per c: never
        changed in place)."""
        out = self._access_of.get(c)
        if out is None:
            out = self._access_of[c] = {_s(c, "open", True)} if self._closed_inside(c) else set()
        return out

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
        plain_movers = [x for x in movers if not w[x].is_receptacle]
        ix = {p: i for i, p in enumerate(self.places)}  # (a slot names places by their index)
        want_close = ("open", False) in self.wanted
        want_off = ("toggled", False) in self.wanted
        want_on = ("toggled", True) in self.wanted
        for l in self.places:
            L = w[l]
            at = ("h", l)
            for l2 in self.places:
                if l2 != l:
                    self._slot = (0, ix[l], 0, ix[l2])
                    self._add("human-move", (l, l2), l, {at}, {("h", l2)}, {at})
            self._slot = (0, ix[l], 1, -1)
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
            put = f"human-put-{rel}-location"
            into = tuple(self._access(l))  # (the hot loops list facts in tuples, none twice, not sets)
            for x in movers:
                self._add_pick_put(x, l, at, into, put)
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
                reach = tuple(base | self._access(r))
                put = f"human-put-{rrel}-receptacle-at-location"
                self._add_rec_pick_put(plain_movers, r, l, reach, put)
            for a in self.actions:
                self._ground_state_action(a, l)
        # cleaning a location with a held tool
        for ai, a in enumerate(self.actions):
            if a.verb != "clean":
                continue
            for l in self.places:
                self._slot = (1, ai, ix[l], -1)
                L = w[l]
                if not any(k in L.states for k in ("dusty", "stained")):
                    continue
                for t in self._tools_for(l):
                    eff = [(k, v) for k, v in a.effects if k in L.states]
                    self._add("human-clean-location", (t, l), l, {("h", l), ("hold", t)} | self._ready(t),
                              {_s(l, k, v) for k, v in eff}, {_s(l, k, not v) for k, v in eff})

    def _tools_for(self, o: str) -> list[str]:
        out = self._tools_of.get(o)
        if out is None:
            types = _cleaning_types(self.world[o])
            out = self._tools_of[o] = sorted(t for t in self.tracked if self.world[t].type in types)
        return out

    def _ready(self, tool: str) -> set:
        out = self._ready_of.get(tool)
        if out is None:
            out = self._ready_of[tool] = set()
            for ability, (k, v) in self.robot.ready.get("cleaning", ()):
                if ability in self.world[tool].abilities:
                    out.add(_s(tool, k, v))
        return out

    def _subjects_of(self, a) -> list:
        """(x, effects) of the tracked objects state action `a` applies to, in name order."""
        out = self._subjects.get(id(a))
        if out is None:
            w = self.world
            out = []
            for x in sorted(self.tracked):
                X = w[x]
                if X.is_location or not a.applies_to(X.abilities, X.is_receptacle):
                    continue
                eff = [(k, v) for k, v in a.effects if k in X.states]
                if eff:
                    out.append((x, eff))
            self._subjects[id(a)] = out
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
        for x, eff in self._subjects_of(a):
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

    # -- indexes for FF ----------------------------------------------------------------------------------------
    @cached_property
    def ops(self) -> list[Op]:
        """The operators, in the grounding's order."""
        facts = list(self._ids)
        out = []
        cut = [0, 0, 0]
        for j, (name, args, place) in enumerate(self._meta):
            sets = []
            for k, (ids, lens) in enumerate(((self._pre_ids, self._pre_lens), (self._add_ids, self._add_lens),
                                             (self._del_ids, self._del_lens))):
                sets.append(frozenset(facts[i] for i in ids[cut[k]:cut[k] + lens[j]]))
                cut[k] += lens[j]
            out.append(Op(name, tuple(args), sets[0], sets[1], sets[2], place))
        return out

    def _index(self):
        """Fact ids in the facts' text order (`repr`; the facts the operators need or add), per operator its
        precondition and add ids (in that order: `pre(j)`, `add(j)`, also flat: `pre_flat` with `pre_starts`,
        `add_flat` with `add_op`), per fact the operators adding it (`achievers`), and the operators' grounding
        slots as arrays (for `order`)."""
        if 0 in self._pre_lens:
            raise AssertionError("an operator without preconditions")  # (every one needs the human's place)
        seen = list(self._ids)
        pre_tmp = np.asarray(self._pre_ids, dtype=np.int64)
        add_tmp = np.asarray(self._add_ids, dtype=np.int64)
        used = np.zeros(len(seen), dtype=bool)
        used[pre_tmp] = True
        self.pre_facts = frozenset(seen[i] for i in np.flatnonzero(used).tolist())
        used[add_tmp] = True
        kept = np.flatnonzero(used).tolist()  # (facts only deleted are not FF's)
        by_text = sorted(kept, key=lambda i: repr(seen[i]))
        remap = np.full(len(seen), -1, dtype=np.int64)
        remap[by_text] = np.arange(len(by_text))
        self.facts = [seen[i] for i in by_text]
        fid = self.fid = {f: i for i, f in enumerate(self.facts)}
        n = len(fid)
        n_ops = len(self._meta)

        def flat(tmp, lens):
            lens = np.asarray(lens, dtype=np.int64)
            op = np.repeat(np.arange(n_ops), lens)
            ids = remap[tmp]
            order = np.lexsort((ids, op))  # each operator's facts in text order
            ids = ids[order]
            starts = np.concatenate([[0], np.cumsum(lens)[:-1]]).astype(np.int64)
            at = np.arange(len(ids)) - np.repeat(starts, lens)
            return ids, op, at, starts, lens

        self.pre_flat, self.pre_op, self.pre_at, self.pre_starts, pre_lens = flat(pre_tmp, self._pre_lens)
        self.add_flat, self.add_op, self.add_at, add_starts, add_lens = flat(add_tmp, self._add_lens)
        self.text_rank = list(range(n))  # a fact's place in the text order of every fact: its id

        self._pre_list, self._add_list = self.pre_flat.tolist(), self.add_flat.tolist()
        self._pre_cut = self.pre_starts.tolist() + [len(self._pre_list)]
        self._add_cut = add_starts.tolist() + [len(self._add_list)]
        by_fact = np.lexsort((self.add_op, self.add_flat))
        self._adders = self.add_op[by_fact]  # per fact (cut at `_adders_cut`) the operators adding it, in order
        self._adders_cut = np.searchsorted(self.add_flat[by_fact], np.arange(n + 1)).tolist()
        self._adders_list = self._adders.tolist()
        slots = np.array(self._slots, dtype=np.int64).reshape(-1, 4)
        self._seg, self._first, self._second, self._third = slots.T

    def pre(self, j: int) -> list:
        """Operator j's precondition ids, in text order."""
        return self._pre_list[self._pre_cut[j]:self._pre_cut[j + 1]]

    def add(self, j: int) -> list:
        """Operator j's add ids, in text order."""
        return self._add_list[self._add_cut[j]:self._add_cut[j + 1]]

    def order(self, places) -> np.ndarray:
        """The operators (indices into `ops`) in the order grounding with the places in order `places` gives:
        per place its moves (in the places' order), then its other operators; then the cleaning of locations by
        cleaning action and place."""
        pos = np.empty(len(self.places), dtype=np.int64)
        ix = {p: i for i, p in enumerate(self.places)}
        for r, p in enumerate(places):
            pos[ix[p]] = r
        block = self._seg == 0
        k1 = np.where(block, pos[np.where(block, self._first, 0)], self._first)
        k2 = np.where(block, self._second, pos[np.where(block, 0, self._second)])
        k3 = np.where(self._third >= 0, pos[np.maximum(self._third, 0)], 0)
        return np.lexsort((np.arange(len(self._meta)), k3, k2, k1, self._seg))

    def fact_ids(self, pos: np.ndarray) -> np.ndarray:
        """Per fact its id when the operators come in order `pos` (operator -> place in the order): ids in the
        order facts first appear in the operators' preconditions, then in their adds (`_index` on that order)."""
        pre = self.pre_flat[np.lexsort((self.pre_at, pos[self.pre_op]))]
        add = self.add_flat[np.lexsort((self.add_at, pos[self.add_op]))]
        _, first = np.unique(np.concatenate([pre, add]), return_index=True)
        out = np.empty(len(first), dtype=np.int64)
        out[np.argsort(first, kind="stable")] = np.arange(len(first))
        return out

    def levels(self, state: frozenset) -> "Levels":
        """The relaxed planning graph from `state`, grown until nothing new is reached (the same in every
        operator order)."""
        fact = np.full(len(self.fid), UNREACHED, dtype=np.int64)
        fid = self.fid
        fact[[fid[f] for f in state if f in fid]] = 0
        k = 0
        while True:
            op = np.maximum.reduceat(fact[self.pre_flat], self.pre_starts)
            ready = op == k
            if not ready.any():
                break
            reached = self.add_flat[ready[self.add_op]]
            new = reached[fact[reached] == UNREACHED]
            if not new.size:
                break
            fact[new] = k + 1
            k += 1
        return Levels(fact.tolist(), op.tolist(), op)

    def achievers(self, levels: "Levels", f: int):
        """The operators applicable one level below fact `f` that add it (any of them can be FF's achiever:
        the first in the operator order is): a list, or an array when many."""
        out = levels.ready.get(f)
        if out is None:
            lo, hi = self._adders_cut[f], self._adders_cut[f + 1]
            lv = levels.fact[f] - 1
            if hi - lo > MANY:
                seg = self._adders[lo:hi]
                out = seg[levels.op_array[seg] == lv]
                if len(out) <= MANY:
                    out = out.tolist()
            else:
                op = levels.op
                out = [j for j in self._adders_list[lo:hi] if op[j] == lv]
            levels.ready[f] = out
        return out


#: a list of operators longer than this is filtered and searched with numpy
MANY = 24


@dataclass
class Levels:
    """A relaxed planning graph: each fact's level (UNREACHED if never), each operator's (the level of its last
    precondition, UNREACHED if never applicable; also as an array); `ready` memoises, per fact, the operators
    that first reach it (`Grounding.achievers`)."""

    fact: list
    op: list
    op_array: np.ndarray
    ready: dict = field(default_factory=dict)


class HumanDomain:
    """The grounded human domain of one goal on one world (positions of untracked objects are taken from it), in
    one operator order."""

    def __init__(self, world: World, subgoals, robot: RobotDomain | None = None, extra=(), rank=None,
                 branch: str = "earliest", grounding: Grounding | None = None):
        """`extra`: more objects to track (e.g. every object the robot's operators may hand over or move).
        `rank` (name -> int, optional): the operator order, as the benchmark's grounding order (a set's order in
        its process): places and the alternatives of "some y" in this order, which decides FF's first achievers
        and the alternative it takes among those reached first; default: the world's order.
        `branch`: which alternative of a clause `ff` extracts the relaxed plan of: "earliest", the one reached
        first; "final", the benchmark's (`StripsHFFHeuristic`, see `ff`).
        `grounding`: the `Grounding` of this world, goal and `extra` (made when not given): one grounding serves
        every `rank`."""
        if branch not in ("earliest", "final"):
            raise ValueError(f"branch: expected 'earliest' or 'final', got {branch!r}")
        g = grounding if grounding is not None else Grounding(world, subgoals, robot, extra)
        if g.world is not world or g.subgoals != tuple(subgoals):
            raise ValueError("grounding: made for another world or goal")
        self.grounding = g
        self.world = world
        self.rank = rank
        self.branch = branch
        self.subgoals = g.subgoals
        self.robot = g.robot
        self.actions = g.actions
        self.wanted = g.wanted
        self.tracked = g.tracked
        self.static_recs = g.static_recs
        self.recs = g.recs
        self.places = self._ordered(g.places)
        perm = g.order(self.places)
        pos = np.empty(len(perm), dtype=np.int64)
        pos[perm] = np.arange(len(perm))
        self._perm = perm
        self._pos = pos
        self._pos_list = pos.tolist()
        self._rfid = None

    @cached_property
    def ops(self) -> list[Op]:
        """The operators in this order."""
        ops = self.grounding.ops
        return [ops[i] for i in self._perm.tolist()]

    @cached_property
    def by_place(self) -> dict[str, list[int]]:
        out: dict[str, list[int]] = {}
        for i, op in enumerate(self.ops):
            out.setdefault(op.place, []).append(i)
        return out

    def _ordered(self, names: list[str]) -> list[str]:
        if self.rank is None:
            return list(names)
        return sorted(names, key=lambda n: self.rank.get(n, len(self.rank)))

    def state_of(self, world: World) -> frozenset:
        return self.grounding.state_of(world)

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
    def _fact_ids(self) -> list:
        """Per fact (the grounding's id) its id in this operator order (what orders FF's sets of facts)."""
        if self._rfid is None:
            self._rfid = self.grounding.fact_ids(self._pos).tolist()
        return self._rfid

    def ff(self, state: frozenset, clauses, levels: Levels | None = None) -> int:
        """FF's relaxed plan length for the clauses from `state` (INF if the relaxation cannot reach them).

        The planning graph grows until every clause has a reached alternative (level L). With ``branch="earliest"``
        each clause's plan is that of its alternative reached first. With ``branch="final"``, as the benchmark's
        ``StripsHFFHeuristic``, the goal is read only at level L: a clause takes one of its alternatives true at L,
        even when another was true earlier (an exists clause already met in `state` may still send the plan after
        another object). Which one: for a clause of single changeable facts (the benchmark's simple disjunction,
        ``next(iter(intersection))``, a string set's order in its process) the first by `_fact_rank`; otherwise
        (a disjunction of conjunctions) the first in the clause's order.

        The graph's levels do not depend on the operator order (`Grounding.levels`; pass `levels` of `state`
        to share them between orders); what does: a fact's achiever, the first operator in this order among
        those that first reach it; which alternative of a clause completes first at its level (facts complete
        in the order of their achievers, then of their text); and the order the extraction takes the goals of a
        level in (sets of this order's fact ids)."""
        if self.satisfied(state, clauses):
            return 0
        g = self.grounding
        lv = levels if levels is not None else g.levels(state)
        level = lv.fact
        fid = g.fid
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
        done = [UNREACHED] * len(clauses)  # the level each clause first holds at
        alt_level = []
        for ci, ids in alts:
            m = max([level[i] for i in ids], default=0)
            alt_level.append(m)
            if m < done[ci]:
                done[ci] = m
        if any(d >= UNREACHED for d in done):
            return INF
        pos = self._pos_list
        pos_array = self._pos
        first: dict = {}

        def achiever(f: int) -> int:
            j = first.get(f)
            if j is None:
                c = g.achievers(lv, f)
                if isinstance(c, list):
                    j = min(c, key=pos.__getitem__)
                else:
                    j = int(c[np.argmin(pos_array[c])])
                first[f] = j
            return j

        if self.branch == "final":
            chosen = self._final_branches(clauses, alts, alt_level, max(done, default=0))
        else:
            text = g.text_rank
            best: list = [None] * len(clauses)
            for k, (ci, ids) in enumerate(alts):
                d = done[ci]
                if d == 0 or alt_level[k] != d:
                    continue  # (a clause met in `state` adds nothing to the plan)
                key = max((pos[achiever(f)], text[f]) for f in ids if level[f] == d)
                if best[ci] is None or key < best[ci][0]:
                    best[ci] = (key, k)
            chosen = [b[1] if b is not None else None for b in best]
        rfid = self._fact_ids()
        of_id = {}
        goals: dict[int, set] = {}
        for a in chosen:
            if a is None:
                continue
            for f in alts[a][1]:
                r = rfid[f]
                of_id[r] = f
                goals.setdefault(level[f], set()).add(r)
        plan: set[int] = set()
        true_at: set = set()
        op_pre, op_add = g.pre, g.add
        for lvl in range(max(goals, default=0), 0, -1):
            for r in goals.get(lvl, ()):
                if (r, lvl) in true_at:
                    continue
                j = achiever(of_id[r])
                plan.add(j)
                for p in op_pre(j):
                    pl = level[p]
                    if pl > 0:
                        rp = rfid[p]
                        of_id[rp] = p
                        goals.setdefault(pl, set()).add(rp)
                for e in op_add(j):
                    re = rfid[e]
                    true_at.add((re, lvl))
                    true_at.add((re, lvl - 1))
        return len(plan)

    def _fact_rank(self, f: int) -> tuple:
        """A fact's place in the order a set of the benchmark's proposition strings iterates in: the episode's
        `rank` of the objects it names (default: the world's order), then the fact's text."""
        fact = self.grounding.facts[f]
        names = [x for x in fact[1:] if isinstance(x, str) and x in self.world]
        if self.rank is not None:
            order = self.rank
        else:
            order = self.__dict__.get("_world_rank")
            if order is None:
                order = self._world_rank = {o.name: i for i, o in enumerate(self.world)}
        return tuple(order.get(n, len(order)) for n in names) + (repr(fact),)

    def _final_branches(self, clauses, alts, alt_level, last: int) -> list[int]:
        """Per clause, the alternative (index into `alts`) the benchmark's FF extracts at the last level: among
        the clause's alternatives reached by then, the first by `_fact_rank` when each is a single changeable
        fact, else the first in the clause's order."""
        per: list[list[int]] = [[] for _ in clauses]
        for k, (ci, _) in enumerate(alts):
            if alt_level[k] <= last:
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
        out = set(self.grounding.pre_facts)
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
