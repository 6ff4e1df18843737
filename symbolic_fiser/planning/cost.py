"""The human's cost to go: how many actions a goal still needs from a world.

Two estimates, both built from per-object "fetch" facts (where the object rests, which closed containers stand
between the human and it) that are computed once per world and shared by every goal:

* `relaxed_cost` — a delete-relaxation count in the spirit of the benchmark's FF heuristic (spec section 5,
  step 4): one pick and one put per object still to place, one move per distinct location to visit (the human
  never "leaves" a location in the relaxation), one open per distinct closed container on the way. It scores
  hand-overs: an object is *useful* when handing it to the human does not raise this cost, and its reward is
  ``1 - cost after the hand-over`` (the benchmark's scale: about -2 to -15 for useful objects).
* `plan_cost` — a sequential estimate of the real plan (each object a round trip from the target: walk to it,
  pick, walk back, put; plus one open per closed container), sub-goals one after another. It sizes the whole
  plan for the cut-off rule; it does not depend on where the human stands, so it is shared along a trajectory.

A goal is anything with ``.subgoals`` (a tuple of `Subgoal`); per-sub-goal facts are cached in a `CostModel`,
one per world, so the hundreds of groundings of a scene, which share most of their sub-goals, cost little.
"""
from __future__ import annotations

from functools import cached_property
from typing import NamedTuple

from ..logic.subgoal import Subgoal
from ..world import World
from .state_needs import StateNeed, load_state_means


class Fetch(NamedTuple):
    """What reaching one object takes in a world. (Named tuples, not frozen dataclasses: these are made by the
    hundred thousand, and a frozen dataclass is about five times slower to build.)"""

    name: str
    location: str | None  # None when held
    closed: frozenset[str]  # closed openable containers on its chain (receptacle, location)


class SubgoalCost(NamedTuple):
    """One sub-goal's remaining work in one world (targets already chosen for ∃y / ∃x shapes)."""

    satisfied: bool
    target: str | None  # the (chosen) target container
    target_location: str | None
    needed: tuple[str, ...]  # objects still to place
    target_closed: frozenset[str]  # closed containers to open to put into the target
    extra: int  # actions beyond pick/put/move/open (closing a box for goal 54)
    plan: int  # sequential plan estimate for this sub-goal alone (each fetch from the target's location)
    candidates: tuple[str, ...] = ()  # objects the human may fetch next for it (∃x: any of the type)
    exists_type: str | None = None  # for an unfinished ∃x sub-goal: the subject type (any one object will do)
    states: tuple[StateNeed, ...] = ()  # objects still to bring to a state (sliced, soaked, not dusty, ...)


def state_spec(sub) -> tuple[tuple, tuple, str | None]:
    """(states every subject must have, states the target must have, the concrete subject or None) of a
    sub-goal: ((state, value), ...) pairs. A sub-goal without `relation` (None) asks for states only. The one
    place that reads the goal language's state fields, so a sub-goal without them is pick-and-place."""
    return (tuple(getattr(sub, "subject_states", ()) or ()), tuple(getattr(sub, "target_states", ()) or ()),
            getattr(sub, "subject", None))


def has_states(sub) -> bool:
    """Does the sub-goal need more than v2's pick-and-place facts (states, a concrete subject, a target per
    subject)? Those sub-goals are costed by `CostModel._state_subgoal`."""
    s, t, x = state_spec(sub)
    return bool(s or t) or sub.relation is None or x is not None or bool(getattr(sub, "target_each", False))


class CostModel:
    """Cost facts for one world. Cheap to build; everything is computed lazily and cached."""

    def __init__(self, world: World, by_type: dict[str, list[str]] | None = None,
                 parent: "CostModel | None" = None, changed: frozenset[str] | None = None):
        """`parent`: the model of the world one action earlier, `changed`: every object whose placement, state or
        chain of containers that action changed, i.e. the object moved, opened or closed and everything in or on
        it (None: anything may have changed). Facts that do not involve a changed object are taken from the
        parent."""
        self.world = world
        # objects by type never change along a trajectory: share one index between its worlds
        self._by_type = by_type if by_type is not None else type_index(world)
        self._fetch: dict[str, Fetch] = {}
        self._access: dict[str, tuple[str | None, frozenset[str]]] = {}
        self._sub: dict[Subgoal, SubgoalCost] = {}
        self._parent = parent if changed is not None else None
        self._changed = changed or frozenset()
        self._changed_types = frozenset(world[x].type for x in self._changed)

    @property
    def changes(self) -> tuple[frozenset[str], frozenset[str]] | None:
        """(types, names) whose facts may differ from the parent model's world; None without a parent (anything
        may differ). A sub-goal keeps the parent's facts unless its subject or target type is among those types
        or its target among those names."""
        if self._parent is None:
            return None
        return self._changed_types, self._changed

    def _inherits(self, sub: Subgoal) -> bool:
        if self._parent is None or has_states(sub):
            return False
        ct = self._changed_types
        return not (sub.subject_type in ct or sub.target_type in ct or sub.target in self._changed)

    # -- objects ---------------------------------------------------------------------------------------------
    def fetch(self, name: str) -> Fetch:
        f = self._fetch.get(name)
        if f is None and self._parent is not None and name not in self._changed:
            f = self._fetch[name] = self._parent.fetch(name)
        if f is None:
            w = self.world
            closed = []
            obj = w[name]
            while obj.container is not None:
                c = w[obj.container]
                if c.openable and not c.is_open:
                    closed.append(c.name)
                obj = c
            loc = obj.name if obj.is_location and obj.name != name else None
            f = Fetch(name, loc, frozenset(closed))
            self._fetch[name] = f
        return f

    def access(self, container: str) -> tuple[str | None, frozenset[str]]:
        """Location of a container and the closed containers to open to put something into it."""
        a = self._access.get(container)
        if a is None:
            if self._parent is not None and container not in self._changed:
                a = self._parent.access(container)  # its chain is the parent's (the changed set holds it else)
            else:
                a = self._compute_access(container)
            self._access[container] = a
        return a

    def _compute_access(self, container: str) -> tuple[str | None, frozenset[str]]:
        w = self.world
        obj = w[container]
        closed = [container] if obj.openable and not obj.is_open and obj.child_relation == "inside" else []
        while obj.container is not None:
            c = w[obj.container]
            if c.openable and not c.is_open:
                closed.append(c.name)
            obj = c
        loc = obj.name if obj.is_location else None
        return loc, frozenset(closed)

    def fetch_cost(self, name: str, at: str | None) -> int:
        """Actions to get an object into the hand from location `at` (move if elsewhere, opens, pick)."""
        f = self.fetch(name)
        return int(f.location != at) + len(f.closed) + 1

    @cached_property
    def human_at(self) -> str | None:
        return self.world.human_at

    # -- sub-goals -------------------------------------------------------------------------------------------
    def placed(self, name: str, sub: Subgoal, target: str) -> bool:
        o = self.world[name]
        return o.container == target and o.relation == sub.relation

    def subgoal(self, sub: Subgoal) -> SubgoalCost:
        c = self._sub.get(sub)
        if c is None:
            c = self._parent.subgoal(sub) if self._inherits(sub) else self._subgoal(sub)
            self._sub[sub] = c
        return c

    def _for_target(self, sub: Subgoal, target: str, subjects: list[str]) -> SubgoalCost:
        objects, rel = self.world.objects, sub.relation  # `placed`, inlined: this is the hot loop
        needed = tuple([x for x in subjects
                        if x != target and not ((o := objects[x]).container == target and o.relation == rel)])
        loc, tclosed = self.access(target)
        extra = 0
        if sub.target_closed and (needed or self.world[target].is_open):
            extra = 1  # close the box at the end
        if not needed and not extra:
            return SubgoalCost(True, target, loc, (), frozenset(), 0, 0)
        plan = self._plan(needed, loc, tclosed) + extra
        return SubgoalCost(False, target, loc, needed, tclosed if needed else frozenset(), extra, plan, needed)

    def _plan(self, needed: tuple[str, ...], target_loc: str | None, tclosed: frozenset[str]) -> int:
        if not needed:
            return 0
        opens = set(tclosed)
        away = 0
        cached = self._fetch.get  # `fetch`, its cache hit inlined: this runs per (sub-goal, target, object)
        for x in needed:
            f = cached(x) or self.fetch(x)
            if f.closed:
                opens |= f.closed
            if f.location != target_loc:
                away += 1
        return 2 * len(needed) + 2 * away + len(opens)  # from the target and back, pick, put; opens

    def of_type(self, type_: str) -> list[str]:
        return self._by_type.get(type_, [])

    def candidate_targets(self, sub: Subgoal) -> list[str]:
        return [sub.target] if sub.target is not None else self.of_type(sub.target_type)

    def _subgoal(self, sub: Subgoal) -> SubgoalCost:
        if has_states(sub):
            return self._state_subgoal(sub)
        subjects = self.of_type(sub.subject_type)
        targets = self.candidate_targets(sub)
        if not targets or not subjects:
            return SubgoalCost(False, None, None, (), frozenset(), 0, 10**6)
        if sub.quantifier == "exists":
            # ∃x: one object of the type in/on the target; the cheapest object if none is.
            target = targets[0]
            loc, tclosed = self.access(target)
            if any(self.placed(x, sub, target) for x in subjects):
                return SubgoalCost(True, target, loc, (), frozenset(), 0, 0)
            best = min(subjects, key=lambda x: (self._plan((x,), loc, tclosed), x))
            return SubgoalCost(False, target, loc, (best,), tclosed, 0, self._plan((best,), loc, tclosed),
                               tuple(subjects), sub.subject_type)
        options = [self._for_target(sub, t, subjects) for t in targets if t not in subjects]
        if not options:
            return SubgoalCost(False, None, None, (), frozenset(), 0, 10**6)
        return min(options, key=lambda c: (not c.satisfied, c.plan, len(c.needed)))

    # -- sub-goals with states (sliced, soaked, not dusty, ...) ------------------------------------------------
    def _state_subgoal(self, sub) -> SubgoalCost:
        """A sub-goal that asks for states: its placement part as for pick-and-place (none when `relation` is
        None), plus the objects still to bring to their states (`SubgoalCost.states`, costed in `plan`)."""
        s_states, t_states, concrete = state_spec(sub)
        subjects = [concrete] if concrete is not None else self.of_type(sub.subject_type)
        if not subjects:
            return SubgoalCost(False, None, None, (), frozenset(), 0, 10**6)
        per = {x: self.state_needs(x, s_states) for x in subjects}
        if sub.relation is None:  # states only
            if sub.quantifier == "exists":
                if any(not n for n in per.values()):
                    return SubgoalCost(True, None, None, (), frozenset(), 0, 0)
                best = min(subjects, key=lambda x: (self.state_plan(per[x]), x))
                needs = per[best]
            else:
                needs = tuple(n for x in subjects for n in per[x])
            if not needs:
                return SubgoalCost(True, None, None, (), frozenset(), 0, 0)
            return SubgoalCost(False, None, None, (), frozenset(), 0, self.state_plan(needs), states=needs)
        if getattr(sub, "target_each", False):
            return self._each_target(sub, subjects, per)
        options = []
        for t in self.candidate_targets(sub):
            if t in subjects:
                continue
            tneeds = self.state_needs(t, t_states)
            if sub.quantifier == "exists":
                loc, tclosed = self.access(t)
                done = [x for x in subjects if self.placed(x, sub, t)]
                if any(not per[x] for x in done) and not tneeds:
                    options.append(SubgoalCost(True, t, loc, (), frozenset(), 0, 0))
                    continue

                def cost(x):
                    place = 0 if x in done else self._plan((x,), loc, tclosed)
                    return (place + self.state_plan(per[x]), x)
                best = min(subjects, key=cost)
                needs = per[best] + tneeds
                if best in done:
                    options.append(SubgoalCost(False, t, loc, (), frozenset(), 0, self.state_plan(needs), (),
                                               None, needs))
                else:
                    options.append(SubgoalCost(False, t, loc, (best,), tclosed, 0, cost(best)[0] + self.state_plan(tneeds),
                                               tuple(x for x in subjects if x not in done), sub.subject_type,
                                               needs))
                continue
            c = self._for_target(sub, t, subjects)
            needs = tuple(n for x in subjects for n in per[x]) + tneeds
            if not needs:
                options.append(c)
                continue
            plan = (0 if c.satisfied else c.plan) + self.state_plan(needs)
            options.append(c._replace(satisfied=False, plan=plan, states=needs))
        if not options:
            return SubgoalCost(False, None, None, (), frozenset(), 0, 10**6)
        return min(options, key=lambda c: (not c.satisfied, c.plan, len(c.needed), len(c.states)))

    def _each_target(self, sub, subjects, per) -> SubgoalCost:
        """forall x exists y (goal 5): every subject in or on some target of the type, each its own; the objects
        still to place go to the cheapest target to reach (its states, if any, are asked of that one)."""
        targets = [t for t in self.candidate_targets(sub) if t not in subjects]
        if not targets:
            return SubgoalCost(False, None, None, (), frozenset(), 0, 10**6)
        _, t_states, _ = state_spec(sub)
        ok = [t for t in targets if not self.state_needs(t, t_states)]
        objects, rel = self.world.objects, sub.relation
        needed = tuple(x for x in subjects if not ((o := objects[x]).container in ok and o.relation == rel))
        needs = tuple(n for x in subjects for n in per[x])
        if not needed and not needs:
            return SubgoalCost(True, None, None, (), frozenset(), 0, 0)
        best = min(targets, key=lambda t: (self._plan(needed, *self.access(t)) + self.state_plan(
            self.state_needs(t, t_states)), t))
        loc, tclosed = self.access(best)
        needs = needs + self.state_needs(best, t_states)
        plan = self._plan(needed, loc, tclosed) + self.state_plan(needs)
        return SubgoalCost(False, best, loc, needed, tclosed if needed else frozenset(), 0, plan, needed, None,
                           needs)

    def state_needs(self, name: str, states) -> tuple[StateNeed, ...]:
        """The (state, value) pairs of `states` that object `name` does not have yet, with the verb that gives
        each. A state the object lacks counts as False (``not dusty`` holds of an object that cannot be dusty)."""
        if not states:
            return ()
        means = load_state_means()
        have = self.world[name].states
        return tuple(StateNeed(name, k, v, means.human_verb(k, v) or "")
                     for k, v in states if bool(have.get(k, False)) != bool(v))

    def where(self, name: str) -> tuple[str | None, frozenset[str]]:
        """(location, closed containers in the way) of an object to act on; a location is its own place."""
        o = self.world[name]
        if o.is_location:
            return name, frozenset()
        f = self.fetch(name)
        return f.location, f.closed

    def appliance(self, verb: str) -> str | None:
        """The appliance (a location) the human would use for `verb` (soak, heat, cool): the first present one,
        switched on and open ones first (the data's order otherwise)."""
        app = load_state_means().appliances.get(verb)
        if app is None:
            return None
        w = self.world
        present = [t for t in app.types if t in w]
        if not present:
            return None
        return min(present, key=lambda t: (app.switch_on and not w[t].states.get("toggled", False),
                                           w[t].openable and not w[t].is_open, app.types.index(t)))

    def in_appliance(self, name: str, verb: str) -> bool:
        app = load_state_means().appliances.get(verb)
        o = self.world[name]
        if app is None or o.container is None:
            return False
        if app.relation != "any" and o.relation != app.relation:
            return False
        return self.world[o.container].type in app.types

    def tool_for(self, types: tuple[str, ...], holding: str | None = None) -> str | None:
        """The tool of one of `types` the human would use: the one in `holding` if it fits, else the cheapest to
        fetch (soaked ones first)."""
        w = self.world
        if holding is not None and w[holding].type in types:
            return holding
        tools = [x for t in types for x in self.of_type(t)]
        if not tools:
            return None
        at = self.human_at
        return min(tools, key=lambda x: (self.fetch_cost(x, at) + 4 * _needs_soak(w[x]), x))

    def state_plan(self, needs) -> int:
        """Sequential estimate of the human's actions to reach the states `needs` (each object: walk there, the
        act, and the steps its verb needs; each tool: fetch it, soak it if it must be, put it down at the end)."""
        if not needs:
            return 0
        means = load_state_means()
        w = self.world
        total = 0
        tools = set()
        for n in needs:
            _, closed = self.where(n.obj)
            total += 2 + len(closed)  # walk there, act; opens on the way
            app = means.appliances.get(n.verb)
            if app is not None:
                if not self.in_appliance(n.obj, n.verb):
                    a = self.appliance(n.verb)
                    total += 3 + int(a is not None and w[a].openable and not w[a].is_open)  # pick, walk, put
                total += int(app.switch_on)  # switch it on (heating and soaking switch it off again)
            if n.verb in means.on_location and not _on_location(w, n.obj):
                total += 2  # pick it up and put it on a location first
            tt = means.tool_types(n.verb, w[n.obj])
            if tt:
                tools.add(tt)
        for tt in sorted(tools):
            t = self.tool_for(tt, w.human_holding)
            if t is None:
                total += 10**3  # no tool of the kind in the scene
                continue
            if t != w.human_holding:
                total += 2 + len(self.fetch(t).closed)  # walk, opens, pick
            total += 1 + 5 * _needs_soak(w[t])  # put it down at the end; walk to the sink, switch, put, soak, pick
        return total

    def must_move(self, need: StateNeed) -> bool:
        """Must the object be carried somewhere before its verb (into the sink, the fridge, an appliance, onto
        a location to slice it)?"""
        means = load_state_means()
        if need.verb in means.appliances and not self.in_appliance(need.obj, need.verb):
            return True
        return need.verb in means.on_location and not _on_location(self.world, need.obj)

    def state_tools(self, needs) -> tuple[str, ...]:
        """Every tool in the scene that could serve one of `needs` (knives to slice, the fitting cleaning tools)."""
        means = load_state_means()
        w = self.world
        kinds = {means.tool_types(n.verb, w[n.obj]) for n in needs} - {None, ()}
        return tuple(sorted({x for tt in kinds for t in tt for x in self.of_type(t)}))

    def state_handovers(self, part: SubgoalCost) -> tuple[str, ...]:
        """Movable objects whose hand-over may shorten the states a sub-goal still needs: the objects to carry to
        an appliance or to slice or clean, and the tools."""
        w = self.world
        objs = [n.obj for n in part.states if w[n.obj].movable]
        return tuple(dict.fromkeys(objs + list(self.state_tools(part.states))))

    def state_relaxed(self, needs, holding: str | None, locations: set, opens: set) -> tuple[int, bool]:
        """The delete-relaxed count of the states `needs` (the benchmark's FF heuristic: nothing is undone, so an
        appliance is switched on once and a tool fetched once), adding the places to visit and containers to open
        to `locations` and `opens`. `holding`: an object the human holds (a hand-over). Returns (actions,
        whether `holding` was used)."""
        means = load_state_means()
        w = self.world
        acts = 0
        used = False
        switches: set[str] = set()
        tools = set()
        for n in needs:
            loc, closed = self.where(n.obj)
            acts += 1
            moved = False
            app = means.appliances.get(n.verb)
            if app is not None:
                a = self.appliance(n.verb)
                if not self.in_appliance(n.obj, n.verb):
                    moved = True
                    if a is not None:
                        locations.add(a)
                        if w[a].openable and not w[a].is_open:
                            opens.add(a)
                if a is not None and app.switch_on and not w[a].states.get("toggled", False):
                    switches.add(a)
            if n.verb in means.on_location and not _on_location(w, n.obj):
                moved = True
            if moved:
                if n.obj == holding:
                    used = True
                    acts += 1  # put
                else:
                    acts += 2  # pick, put
                    if loc is not None:
                        locations.add(loc)
                    opens |= closed
            else:
                if n.obj == holding:
                    acts += 1  # put it back where it can be acted on
                    used = True
                if loc is not None:
                    locations.add(loc)
                opens |= closed
            tt = means.tool_types(n.verb, w[n.obj])
            if tt:
                tools.add(tt)
        for tt in sorted(tools):
            t = self.tool_for(tt, holding)
            if t is None:
                acts += 10**3
                continue
            if t == holding:
                used = True
            elif t != w.human_holding:
                acts += 1
                f = self.fetch(t)
                if f.location is not None:
                    locations.add(f.location)
                opens |= f.closed
            if _needs_soak(w[t]):
                acts += 3  # put into the sink, soak, pick up
                sink = self.appliance("soak")
                if sink is not None:
                    locations.add(sink)
                    if not w[sink].states.get("toggled", False):
                        switches.add(sink)
        return acts + len(switches), used

    # -- goals -----------------------------------------------------------------------------------------------
    def parts(self, goal) -> list[SubgoalCost]:
        return [self.subgoal(s) for s in goal.subgoals]

    def relaxed_cost(self, goal, holding: str | None = None) -> int:
        """Delete-relaxed cost of the whole goal; `holding`: an object the human holds (a hand-over)."""
        parts = [p for p in self.parts(goal) if not p.satisfied]
        return _relaxed(self, parts, holding)

    def plan_cost(self, goal) -> int:
        """Sequential estimate of the human's whole remaining plan."""
        return sum(p.plan for p in self.parts(goal) if not p.satisfied)

    def handover(self, goal) -> dict[str, int]:
        """name → reward (1 − relaxed cost after handing it to the human) for every useful object of `goal`:
        the objects whose hand-over does not raise the goal's relaxed cost."""
        parts = [p for p in self.parts(goal) if not p.satisfied]
        if not parts:
            return {}
        before = _relaxed(self, parts, None)
        out: dict[str, int] = {}
        for p in parts:
            for x in p.candidates + (self.state_handovers(p) if p.states else ()):
                if x in out:
                    continue
                after = _relaxed(self, parts, x)
                if after <= before:
                    out[x] = 1 - after
        return out


    def carry_detour(self, goal) -> dict[str, int]:
        """Objects that are useful only if the benchmark's FF count takes the "carry the receptacle" detour.

        When the human stands (empty-handed) where a movable target receptacle R of an unfinished sub-goal is,
        and that sub-goal's objects lie elsewhere, the relaxed planning graph reaches "x in R" equally early by
        carrying R to x (pick R, put R there) as by fetching x; which achiever the FF extraction keeps depends on
        the benchmark's operator order. With the detour the count is 2 higher, and then handing over any object
        of the goal's relevant subclasses (whose hand-over costs one "put it down") does not raise it.
        Returns name → reward (1 − cost after the hand-over) for those extra objects; {} if no detour applies."""
        w = self.world
        at = self.human_at
        parts = [p for p in self.parts(goal) if not p.satisfied]
        detour = False
        for sub, p in zip(goal.subgoals, self.parts(goal)):
            if p.satisfied or not p.needed or p.exists_type is not None:
                continue
            if any(self.fetch(x).location == at for x in p.needed):
                continue
            for r in self.candidate_targets(sub):
                o = w[r]
                if o.movable and o.container == at and (w[at].is_open or not w[at].openable):
                    detour = True
        if not detour:
            return {}
        before = _relaxed(self, parts, None) + 2
        useful = self.handover(goal)
        subclasses = set()
        for sub in goal.subgoals:
            for t in (sub.subject_type, sub.target_type):
                names = self.of_type(t)
                if names and w[names[0]].movable:
                    subclasses.add(w[names[0]].subclass)
        out: dict[str, int] = {}
        for o in w:
            if o.movable and o.subclass in subclasses and o.name not in useful and o.name != w.human_holding:
                after = _relaxed(self, parts, o.name)
                if after <= before:
                    out[o.name] = 1 - after
        return out


def _needs_soak(obj) -> bool:
    """A soakable tool must be soaked before it cleans (domain.pddl: (or (not (soakable ?tool)) (soaked ?tool)))."""
    return "soakable" in obj.abilities and not obj.states.get("soaked", False)


def _on_location(world: World, name: str) -> bool:
    o = world[name]
    return o.is_location or (o.container is not None and world[o.container].is_location and o.relation == "ontop")


def _relaxed(model: CostModel, parts: list[SubgoalCost], holding: str | None) -> int:
    """Delete-relaxed count: the human never leaves a location, and one pick of an object serves every ∃x
    sub-goal of its type (the relaxation keeps it "held" while it is put in each place)."""
    at = model.human_at
    locations: set[str] = set()
    opens: set[str] = set()
    acts = 0
    used = False
    exists_groups: dict[str, int] = {}
    for p in parts:
        if p.target_location is not None:
            locations.add(p.target_location)
        opens |= p.target_closed
        acts += p.extra
        if p.exists_type is not None:
            exists_groups[p.exists_type] = exists_groups.get(p.exists_type, 0) + 1
            continue
        for x in p.needed:
            acts += 1  # put
            if x == holding:
                used = True
                continue
            f = model.fetch(x)
            acts += 1  # pick
            if f.location is not None:
                locations.add(f.location)
            opens |= f.closed
    held_type = model.world[holding].type if holding is not None else None
    for t, k in exists_groups.items():
        acts += k  # one put per place
        if t == held_type:
            used = True
            continue
        best = min((model.fetch(x) for x in model.of_type(t)),
                   key=lambda f: (int(f.location != at and f.location not in locations) + len(f.closed - opens),
                                  f.name))
        acts += 1
        if best.location is not None:
            locations.add(best.location)
        opens |= best.closed
    needs = [n for p in parts for n in p.states]
    if needs:
        extra, used_s = model.state_relaxed(needs, holding, locations, opens)
        acts += extra
        used = used or used_s
    if holding is not None and not used:
        acts += 1  # the human must put the handed object down first
    locations.discard(at)
    return acts + len(locations) + len(opens)


def type_index(world: World) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for o in world:
        out.setdefault(o.type, []).append(o.name)
    return out


def plan_cost(goal, world: World) -> int:
    return CostModel(world).plan_cost(goal)


def relaxed_cost(goal, world: World) -> int:
    return CostModel(world).relaxed_cost(goal)
