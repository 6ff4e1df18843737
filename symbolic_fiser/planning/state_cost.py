"""The human's cost to go for sub-goals with states (sliced, soaked, cooked, frozen, toggled, not dusty, not
stained, open / not open), with a concrete subject, or with a target per subject: the part of `CostModel` that
reads `planning/state_needs.py`'s facts. A mixin: `CostModel` supplies `world`, `fetch`, `access`, `placed`,
`_for_target`, `_plan`, `of_type`, `candidate_targets` and the shared `_reads` cache."""
from __future__ import annotations

from ..world import World
from .facts import SubgoalCost, state_spec
from .state_needs import StateNeed, load_state_means


class StateCosts:
    # -- sub-goals with states (sliced, soaked, not dusty, ...) ------------------------------------------------
    def _state_subgoal(self, sub) -> SubgoalCost:
        """A sub-goal that asks for states: its placement part as for pick-and-place (none when `relation` is
        None), plus the objects still to bring to their states (`SubgoalCost.states`, costed in `plan`)."""
        s_states, t_states, concrete = state_spec(sub)
        subjects = [concrete] if concrete is not None else self.of_type(sub.subject_type)
        if not subjects and sub.quantifier == "forall" and concrete is None:  # vacuously true (see `_subgoal`)
            return SubgoalCost(True, None, None, (), frozenset(), 0, 0)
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
                    return (place + self.state_plan(per[x], {} if x in done else {x: t}), x)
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
            plan = (0 if c.satisfied else c.plan) + self.state_plan(needs, dict.fromkeys(c.needed, t))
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
        plan = self._plan(needed, loc, tclosed) + self.state_plan(needs, dict.fromkeys(needed, best))
        return SubgoalCost(False, best, loc, needed, tclosed if needed else frozenset(), 0, plan, needed, None,
                           needs)

    def state_reads(self, sub) -> frozenset[str]:
        """The types whose objects' facts a sub-goal with states depends on: its subject and target types, the
        tools of its verbs (knives; the cleaning tools its subjects' and target's abilities name), the appliances
        of its verbs, the sink when a tool may need soaking. An action that changes no object of these types
        leaves the sub-goal's cost facts as they were (`CostModel.changes`)."""
        r = self._reads.get(sub)
        if r is None:
            means = load_state_means()
            s_states, t_states, concrete = state_spec(sub)
            types = {sub.subject_type}
            if sub.target_type:
                types.add(sub.target_type)
            if concrete is not None:
                types.add(self.world[concrete].type if concrete in self.world else sub.subject_type)
            verbs = {means.human_verb(k, v) for k, v in s_states + t_states} - {None}
            for v in verbs:
                types.update(means.tools.get(v, ()))
                app = means.appliances.get(v)
                if app is not None:
                    types.update(app.types)
                if v == "clean":
                    for t in (sub.subject_type, sub.target_type):
                        names = self.of_type(t) if t else []
                        if names:
                            types.update(means.tool_types("clean", self.world[names[0]]) or ())
                    soak = means.appliances.get("soak")
                    if soak is not None:
                        types.update(soak.types)
            r = self._reads[sub] = frozenset(types)
        return r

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
        # not by where the human stands: the facts must not change with a walk (see `state_reads`)
        return min(tools, key=lambda x: (len(self.fetch(x).closed) + 4 * _needs_soak(w[x]), x))

    def state_plan(self, needs, carried: dict | None = None) -> int:
        """Sequential estimate of the human's actions to reach the states `needs`: one walk per distinct place
        where objects are acted on; per object the act, the opens on the way, the carry to its appliance (pick,
        walk, put: not when the placement part already brings it there, `carried`: object → its target) or onto
        a location to slice it; one switch-on per use of an appliance that the act switches off again (heat, soak),
        one in all for one that stays on (the refrigerator), less one if it is on now; per tool: fetch it, soak it
        if it must be (`tool_cost`). An object the placement part carries (`carried`) adds no walk to where it
        lies (the placement part walks there), and none to its appliance when that is its target. The human's
        plan keeps the tool in the hand when the sub-goal is done (the generator's planner puts a tool down only
        when the hand is needed again, i.e. in another sub-goal's plan), so no put-down is counted."""
        if not needs:
            return 0
        means = load_state_means()
        w = self.world
        carried = carried or {}
        total = 0
        places = set()
        uses: dict[str, int] = {}
        verb_of: dict[str, str] = {}
        tools = set()
        for n in needs:
            loc, closed = self.where(n.obj)
            total += 1 + len(closed)  # the act; opens on the way
            moved = n.obj in carried  # the placement part walks to the object and to its target
            app = means.appliances.get(n.verb)
            if app is not None:
                a = self.appliance(n.verb)
                if not self.in_appliance(n.obj, n.verb):
                    dest = carried.get(n.obj)
                    if dest is None or w[dest].type not in app.types:
                        total += 2 + int(a is not None and w[a].openable and not w[a].is_open)  # pick, put
                        if loc is not None and not moved:
                            places.add(loc)
                        moved = False  # the appliance is a walk of its own
                    loc = a
                if a is not None and app.switch_on:
                    uses[a] = uses.get(a, 0) + 1
                    verb_of[a] = n.verb
            if n.verb in means.on_location and not _on_location(w, n.obj):
                total += 2  # pick it up and put it on a location first
            if loc is not None and not moved:
                places.add(loc)
            tt = means.tool_types(n.verb, w[n.obj])
            if tt:
                tools.add(tt)
        total += len(places)
        for a, k in uses.items():  # one switch-on per use where the act switches it off (heat, soak), else once
            on = int(bool(w[a].states.get("toggled", False)))
            total += (k if means.appliances[verb_of[a]].switches_off else 1) - on
        return total + sum(c for _, c in self.state_tools_used(needs))

    def state_here_places(self, part) -> set:
        """The places where `part`'s remaining states are acted on or prepared: where its needed objects lie,
        where the tools `state_plan` counts lie, the appliances of its verbs."""
        means = load_state_means()
        out = set()
        for n in part.states:
            loc = self.where(n.obj)[0]
            if loc is not None:
                out.add(loc)
            if n.verb in means.appliances:
                a = self.appliance(n.verb)
                if a is not None:
                    out.add(a)
        for t, _ in self.state_tools_used(part.states):
            if t is not None:
                loc = self.fetch(t).location
                if loc is not None:
                    out.add(loc)
        return out

    def state_tools_used(self, needs) -> tuple[tuple[str | None, int], ...]:
        """The tools `state_plan` counts for `needs`, each with its cost (`tool_cost`); None: no tool of a
        needed kind in the scene (cost 1000)."""
        means = load_state_means()
        w = self.world
        kinds = sorted({tt for n in needs if (tt := means.tool_types(n.verb, w[n.obj]))})
        out = []
        for tt in kinds:
            t = self.tool_for(tt, w.human_holding)
            out.append((t, 10**3 if t is None else self.tool_cost(t)))
        return tuple(out)

    def tool_cost(self, t: str) -> int:
        """Actions to get tool `t` ready in the hand: walk, opens, pick (none if held); if it must be soaked:
        walk to the sink, switch it on (unless on), put, soak, pick, where a tool already inside the sink takes
        the walk, the switch if the sink is off, the soak and the pick."""
        w = self.world
        if not _needs_soak(w[t]):
            return 0 if t == w.human_holding else 2 + len(self.fetch(t).closed)
        sink = self.appliance("soak")
        off = int(sink is None or not w[sink].states.get("toggled", False))
        if sink is not None and self.in_appliance(t, "soak"):
            return 1 + off + 2  # walk, switch, soak, pick
        fetch = 0 if t == w.human_holding else 2 + len(self.fetch(t).closed)
        return fetch + 1 + off + 3  # walk to the sink, switch, put, soak, pick

    def must_move(self, need: StateNeed) -> bool:
        """Must the object be carried somewhere before its verb (into the sink, the fridge, an appliance, onto
        a location to slice it)?"""
        means = load_state_means()
        if need.verb in means.appliances and not self.in_appliance(need.obj, need.verb):
            return True
        return need.verb in means.on_location and not _on_location(self.world, need.obj)

    def state_tools(self, needs) -> tuple[str, ...]:
        """Every tool in the scene that could serve one of `needs` (knives to slice, the fitting cleaning tools)."""
        key = ("tools", needs)
        out = self._reads.get(key)  # the objects of a type never change along a trajectory: shared cache
        if out is None:
            means = load_state_means()
            w = self.world
            kinds = {means.tool_types(n.verb, w[n.obj]) for n in needs} - {None, ()}
            out = self._reads[key] = tuple(sorted({x for tt in kinds for t in tt for x in self.of_type(t)}))
        return out

    def state_handovers(self, part: SubgoalCost) -> tuple[str, ...]:
        """Movable objects whose hand-over may shorten the states a sub-goal still needs: the objects to carry to
        an appliance or to slice or clean, and the tools."""
        w = self.world
        objs = [n.obj for n in part.states if w[n.obj].movable]
        return tuple(dict.fromkeys(objs + list(self.state_tools(part.states))))

    def state_relaxed(self, needs, holding: str | None, locations: set, opens: set,
                      carried: dict | None = None) -> tuple[int, bool]:
        """The delete-relaxed count of the states `needs` (the benchmark's FF heuristic: nothing is undone, so an
        appliance is switched on once and a tool fetched once), adding the places to visit and containers to open
        to `locations` and `opens`. `holding`: an object the human holds (a hand-over). Returns (actions,
        whether `holding` was used)."""
        means = load_state_means()
        w = self.world
        carried = carried or {}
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
                dest = carried.get(n.obj)
                if dest is not None and w[dest].type in app.types:  # the placement part brings it there
                    if a is not None and app.switch_on and not w[a].states.get("toggled", False):
                        switches.add(a)
                    continue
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


def _needs_soak(obj) -> bool:
    """A soakable tool must be soaked before it cleans (domain.pddl: (or (not (soakable ?tool)) (soaked ?tool)))."""
    return "soakable" in obj.abilities and not obj.states.get("soaked", False)


def _on_location(world: World, name: str) -> bool:
    o = world[name]
    return o.is_location or (o.container is not None and world[o.container].is_location and o.relation == "ontop")
