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

Sub-goals with states (the whole benchmark: sliced, soaked, not dusty, ...), a concrete subject or a target per
subject are costed by the `StateCosts` part (planning/state_cost.py): both counts then include the states'
steps (`SubgoalCost.states`).

A goal is anything with ``.subgoals`` (a tuple of `Subgoal`); per-sub-goal facts are cached in a `CostModel`,
one per world, so the hundreds of groundings of a scene, which share most of their sub-goals, cost little.
"""
from __future__ import annotations

from functools import cached_property

from ..logic.subgoal import Subgoal
from ..world import World
from .facts import Fetch, SubgoalCost, has_states, state_spec
from .state_cost import StateCosts

__all__ = ["CostModel", "Fetch", "SubgoalCost", "has_states", "state_spec", "type_index", "plan_cost",
           "relaxed_cost"]


class CostModel(StateCosts):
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
        self._fetch_lists: dict[str, list[Fetch]] = {}  # type -> its objects' fetch facts in name order
        self._parent = parent if changed is not None else None
        # the types a sub-goal with states reads (static along a trajectory: shared with the parent)
        self._reads: dict = parent._reads if parent is not None else {}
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
        if self._parent is None:
            return False
        if has_states(sub):
            return not (self.state_reads(sub) & self._changed_types)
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

    def fetches_by_name(self, type_: str) -> list[Fetch]:
        """The fetch facts of the objects of `type_`, in name order (cached)."""
        out = self._fetch_lists.get(type_)
        if out is None:
            out = self._fetch_lists[type_] = sorted((self.fetch(x) for x in self.of_type(type_)),
                                                    key=lambda f: f.name)
        return out

    def candidate_targets(self, sub: Subgoal) -> list[str]:
        return [sub.target] if sub.target is not None else self.of_type(sub.target_type)

    def _subgoal(self, sub: Subgoal) -> SubgoalCost:
        if has_states(sub):
            return self._state_subgoal(sub)
        subjects = self.of_type(sub.subject_type)
        targets = self.candidate_targets(sub)
        if not subjects and sub.quantifier == "forall":  # ∀ over a type the scene lacks holds, as the benchmark's
            return SubgoalCost(True, None, None, (), frozenset(), 0, 0)  # (forall (?x) (or (not (type-t ?x)) ..))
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

    # -- goals -----------------------------------------------------------------------------------------------
    def parts(self, goal) -> list[SubgoalCost]:
        return [self.subgoal(s) for s in goal.subgoals]

    def relaxed_cost(self, goal, holding: str | None = None) -> int:
        """Delete-relaxed cost of the whole goal; `holding`: an object the human holds (a hand-over)."""
        parts = [p for p in self.parts(goal) if not p.satisfied]
        return _relaxed(self, parts, holding)

    def plan_cost(self, goal) -> int:
        """Sequential estimate of the human's whole remaining plan: the sub-goals' plans, a tool that several
        sub-goals use fetched (and soaked) once (`shared_tool_saving`)."""
        subs = [s for s, p in zip(goal.subgoals, self.parts(goal)) if not p.satisfied]
        parts = [p for p in self.parts(goal) if not p.satisfied]
        implied = implied_slots(subs)
        total = sum(p.plan for k, p in enumerate(parts) if k not in implied)
        return max(0, total - self.shared_tool_saving(parts) - self.state_here(parts))

    def state_here(self, parts) -> int:
        """1 when the human stands at a place a sub-goal's remaining states are acted on (a needed object, a
        usable tool, the appliance): the state part counts a walk to every place, and the human's plan starts
        where it stands."""
        at = self.human_at
        if at is None:
            return 0
        return int(any(p.states and at in self.state_here_places(p) for p in parts))

    def shared_tool_saving(self, parts) -> int:
        """What the sub-goals' separate plans count more than once for a tool they share: the human plans the
        sub-goals one after another and keeps the tool (soaked) in the hand, so it is fetched once per goal."""
        seen: dict[str, int] = {}
        saving = 0
        for p in parts:
            if not p.states:
                continue
            for t, c in self.state_tools_used(p.states):
                if t is None:
                    continue
                if t in seen:
                    saving += c
                else:
                    seen[t] = c
        return saving

    def handover(self, goal) -> dict[str, int]:
        """name → reward (1 − relaxed cost after handing it to the human) for every useful object of `goal`:
        the objects whose hand-over does not raise the goal's relaxed cost."""
        parts = [p for p in self.parts(goal) if not p.satisfied]
        if not parts:
            return {}
        if all(p.exists_type is None and not p.states for p in parts):
            return _handover_plain(self, parts)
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
        best = _exists_choice(model, t, locations, opens)
        acts += 1
        if best.location is not None:
            locations.add(best.location)
        opens |= best.closed
    needs = [n for p in parts for n in p.states]
    if needs:
        carried = {x: p.target for p in parts if p.states for x in p.needed}  # placed by the placement part
        extra, used_s = model.state_relaxed(needs, holding, locations, opens, carried)
        acts += extra
        used = used or used_s
    if holding is not None and not used:
        acts += 1  # the human must put the handed object down first
    locations.discard(at)
    return acts + len(locations) + len(opens)


def _handover_plain(model: CostModel, parts: list[SubgoalCost]) -> dict[str, int]:
    """`CostModel.handover` for unfinished parts without an ∃x sub-goal or states: `_relaxed` with each
    candidate held, from one pass over the parts. Holding x skips x's picks (one per part that needs it) and the
    moves and opens only x's fetch asked for (counted per object still to place); a held object no part needs
    costs one put-down."""
    at = model.human_at
    base_locs: set = set()
    base_opens: set = set()
    acts = 0
    loc_count: dict = {}
    open_count: dict = {}
    occ: dict = {}
    for p in parts:
        if p.target_location is not None:
            base_locs.add(p.target_location)
        base_opens |= p.target_closed
        acts += p.extra
        for x in p.needed:
            acts += 2  # pick and put
            occ[x] = occ.get(x, 0) + 1
            f = model.fetch(x)
            if f.location is not None:
                loc_count[f.location] = loc_count.get(f.location, 0) + 1
            for c in f.closed:
                open_count[c] = open_count.get(c, 0) + 1
    all_locs = (base_locs | set(loc_count)) - {at}
    all_opens = base_opens | set(open_count)
    before = acts + len(all_locs) + len(all_opens)
    out: dict[str, int] = {}
    for p in parts:
        for x in p.candidates:
            if x in out:
                continue
            k = occ.get(x, 0)
            if k == 0:
                after = before + 1  # put it down first; nothing else changes
            else:
                after = before - k
                f = model.fetch(x)
                loc = f.location
                if loc is not None and loc != at and loc not in base_locs and loc_count[loc] == k:
                    after -= 1
                for c in f.closed:
                    if c not in base_opens and open_count[c] == k:
                        after -= 1
            if after <= before:
                out[x] = 1 - after
    return out


def _exists_choice(model: CostModel, t: str, locations: set, opens: set) -> Fetch:
    """The object of type `t` an ∃x sub-goal's relaxed count fetches: the fewest extra moves (its location not
    yet visited) and opens, ties to the first name. Scanned in name order, so a score of 0 ends the scan."""
    at = model.human_at
    best, best_score = None, 0
    for f in model.fetches_by_name(t):
        score = (f.location != at and f.location not in locations) + (len(f.closed - opens) if f.closed else 0)
        if best is None or score < best_score:
            best, best_score = f, score
            if score == 0:
                break
    if best is None:
        raise ValueError(f"no object of type {t!r} for an exists sub-goal")
    return best


def type_index(world: World) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for o in world:
        out.setdefault(o.type, []).append(o.name)
    return out


def implied_slots(subgoals) -> set[int]:
    """Indices of sub-goals another of `subgoals` implies (the same ∀ placement of the same subjects, with a
    superset of its states; template 16: "forall x (ontop(x, floor) and not dusty(x)) and forall x ontop(x,
    floor)"): the human's plan for the stronger one leaves the weaker one done, so it costs nothing more."""
    out: set[int] = set()
    for b, sb in enumerate(subgoals):
        for a, sa in enumerate(subgoals):
            if a == b or a in out or sa.quantifier != "forall" or sb.quantifier != "forall":
                continue
            if (sa.subject_type, sa.subject, sa.relation, sa.target, sa.target_type) != \
                    (sb.subject_type, sb.subject, sb.relation, sb.target, sb.target_type):
                continue
            if set(sb.subject_states or ()) <= set(sa.subject_states or ()) and \
                    set(sb.target_states or ()) <= set(sa.target_states or ()) and \
                    (sa.subject_states, sa.target_states) != (sb.subject_states, sb.target_states):
                out.add(b)
                break
    return out


def plan_cost(goal, world: World) -> int:
    return CostModel(world).plan_cost(goal)


def relaxed_cost(goal, world: World) -> int:
    return CostModel(world).relaxed_cost(goal)
