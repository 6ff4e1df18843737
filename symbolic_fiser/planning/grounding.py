"""Grounding one job (planning/jobs.py) into a STRIPS task (planning/strips.py) for the search of planning/bfs.py.

**The abstract state.** Facts are tuples:
``("robot-at", p)``, ``("hand-empty",)``, ``("holding", o)``, ``("human-holds", o)``, ``("at", o, c)`` (o rests
directly in or on c, in the way c holds things: inside or on top), ``("is", o, state, value)`` (a boolean state,
one literal of the two kept). Only the objects the job can need are *tracked* (can move): the job's object, the
tool, what the robot holds at the start, and a receptacle around them that does not rest at a location (in the
human's hands). Everything else stays where it is; its containers' open states are facts.

**Places** the robot may go: where each tracked object rests, the destination, the locations of the types the
verb's action needs (every microwave, stove and oven to heat; every sink to soak; the refrigerator to cool), the
robot's own place, the human when someone holds something or the job is a hand-over, and, when an object must be
put down somewhere (a surface to slice or clean on, a receptacle taken from the human, a thing the robot holds),
the first location in scene order that holds things on top. That last one is the only choice the planner makes
for the robot among places with nothing of the job on them; any other such location would give a plan of the
same length (the same steps, with its name), so the restriction keeps plans shortest.

**Operators** are the benchmark's robot actions with its preconditions (text_interface/robot_domain.pddl, the
same as game/env.py's): move, open, toggle on, pick up [from], put into/onto, give to / take from the human, and
the state actions of ``robot_actions.txt`` (heat, cool, soak, slice X with K, clean X with T). ``close`` and
``toggle off`` are never grounded: no precondition or goal of these tasks asks for a closed or switched-off
thing, so they never shorten a plan. Operator names are the action texts the game parses, with objects named as
`World.display_name` writes them.
"""
from __future__ import annotations

from ..actions.robot import HUMAN, ROBOT_START
from ..kinds import BRING_ME, CHANGE_STATE, MOVE_TO
from ..world import World
from .jobs import Job
from .robot_domain import RobotDomain, StateAction, load_robot_domain
from .strips import Operator, Task


# -- facts -------------------------------------------------------------------------------------------------------
def _at(p: str) -> tuple:
    return ("robot-at", p)


def _is(o: str, state: str, value: bool) -> tuple:
    return ("is", o, state, value)


HAND_EMPTY = ("hand-empty",)


class _Grounder:
    """Grounds one job (with one tool, or none) into a STRIPS task."""

    def __init__(self, world: World, job: Job, tool: str | None, robot_at: str | None, holding: str | None,
                 domain: RobotDomain, every_place: bool = False):
        self.w, self.job, self.tool, self.robot_at, self.holding, self.domain = (
            world, job, tool, robot_at, holding, domain)
        self.every_place = every_place
        self.name = world.display_name
        self.action: StateAction | None = None
        self.goal_literals: tuple = ()
        if job.kind is CHANGE_STATE:
            self.goal_literals = domain.goal(job.argument)
            self.action = domain.actions.get(job.argument)
        self.ops: list[Operator] = []
        self.slots: dict[str, list[str]] = {}  # tracked object -> the containers it may rest in/on

    # -- where things are -----------------------------------------------------------------------------------
    def _initial_position(self, o: str) -> tuple | None:
        if self.holding == o:
            return ("holding", o)
        if self.w.human_holding == o:
            return ("human-holds", o)
        c = self.w[o].container
        return None if c is None else ("at", o, c)

    def _rests_at_location(self, o: str) -> bool:
        """Whether `o` rests (directly, or in a receptacle) at a location, and not in someone's hands."""
        return self.w.human_holding != o and self.holding != o and self.w.location_of(o) is not None

    def _needs_open(self, c: str) -> bool:
        """Reaching into `c` (a location or receptacle) needs it open."""
        obj = self.w[c]
        return obj.openable and obj.child_relation == "inside"

    def _open_fact(self, c: str) -> set:
        return {_is(c, "open", True)} if self._needs_open(c) else set()

    # -- grounding ----------------------------------------------------------------------------------------------
    def ground(self) -> Task | None:
        w, job = self.w, self.job
        if job.obj not in w:
            raise ValueError(f"unknown object {job.obj!r}")
        x = w[job.obj]
        if job.kind is MOVE_TO:
            if job.argument not in w:
                raise ValueError(f"unknown destination {job.argument!r}")
            d = w[job.argument]
            if (not x.movable or d.child_relation is None or d.name == x.name
                    or (d.is_receptacle and x.is_receptacle)):
                return None
        if job.kind is BRING_ME and not x.movable:
            return None
        if job.kind is CHANGE_STATE and self.action is None and not self._switch_fits(x):
            return None
        if self.action is not None and not self.action.applies_to(x.abilities, x.is_receptacle):
            return None

        # tracked movables, in a canonical order: the object, the tool, what the robot holds, receptacles in hands
        tracked: list[str] = []
        for o in (x.name if x.movable else None, self.tool, self.holding):
            if o is not None and o not in tracked:
                tracked.append(o)
        for o in list(tracked):
            c = w[o].container
            if c is not None and w[c].movable and not self._rests_at_location(c) and c not in tracked:
                tracked.append(c)
        if job.kind is MOVE_TO and w[job.argument].movable and not self._rests_at_location(job.argument):
            tracked.append(job.argument)
        self.tracked = tracked

        init: set = {HAND_EMPTY} if self.holding is None else {("holding", self.holding)}
        if self.robot_at is not None:
            init.add(_at(self.robot_at))
        for o in tracked:
            pos = self._initial_position(o)
            if pos is None:
                return None  # neither placed nor held by anyone: nowhere to plan from
            init.add(pos)

        self.uses = self._uses(x)
        places = self._places(x)
        self.places = places
        locations = [p for p in places if p != HUMAN]
        # containers whose open state matters, and whose toggled state matters
        openables = self._openables(x, locations)
        toggles = self._toggles(x, locations)
        for c in openables:
            init.add(_is(c, "open", w[c].is_open))
        for c in toggles:
            init.add(_is(c, "toggled", bool(w[c].states.get("toggled", False))))
        for o, s in self._object_states(x):
            init.add(_is(o, s, bool(w[o].states.get(s, False))))

        goal = self._goal(x)
        # the order of the operators breaks ties between plans of one length (the search takes the first)
        self._moves(places)
        self._opens(openables)
        for o in tracked:
            self._picks_and_puts(o, locations)
        self._hands()
        self._toggle_ons(x, toggles)
        self._state_actions(x, locations)
        return Task(f"{job.kind.name} {job.obj} {job.argument or ''}".strip(), frozenset(init), goal,
                    tuple(self.ops))

    def _uses(self, x) -> list[tuple[StateAction, str]]:
        """The state actions the job may take, with the object each applies to: the verb's action on the
        object; to clean with a soakable tool that is not soaked, soaking the tool too."""
        uses = [] if self.action is None else [(self.action, x.name)]
        if self.tool is not None and self._tool_ready():
            t = self.w[self.tool]
            for a in self.domain.actions.values():
                if (a.hand in ("empty", "any") and a.applies_to(t.abilities, t.is_receptacle)
                        and self._tool_needs(a)):
                    uses.append((a, self.tool))
        return uses

    def _tool_ready(self) -> set:
        """The states the tool must have before the job's action can use it (a soakable cleaning tool: soaked)."""
        if self.tool is None or self.action is None:
            return set()
        t = self.w[self.tool]
        return {_is(self.tool, s, v) for ability, (s, v) in self.domain.ready.get(self.action.hand, ())
                if ability in t.abilities}

    def _tool_needs(self, a: StateAction) -> bool:
        """Whether action `a` gives the tool a state it must have and lacks."""
        t = self.w[self.tool]
        return any(_is(self.tool, s, v) in self._tool_ready() and bool(t.states.get(s, False)) != v
                   for s, v in a.effects)

    def _switch_state(self) -> str | None:
        """The state a change_state job's switch turns true (open, toggled), None for other jobs."""
        if self.job.kind is not CHANGE_STATE or self.job.argument not in self.domain.switches:
            return None
        return self.domain.switches[self.job.argument][1]

    def _switch_fits(self, x) -> bool:
        """A change_state verb with no state action is a switch (open, toggle on): the object needs its ability."""
        switch = self.domain.switches.get(self.job.argument)
        return switch is not None and switch[0] in x.abilities

    def _places(self, x) -> list[str]:
        w, job = self.w, self.job
        out: list[str] = []

        def add(p):
            if p is not None and p not in out:
                out.append(p)

        add(self.robot_at)
        for o in self.tracked:
            add(w.location_of(o) if self._rests_at_location(o) else None)
        if x.is_location:
            add(x.name)
        if job.kind is MOVE_TO:
            d = w[job.argument]
            add(d.name if d.is_location else w.location_of(d.name))
        need_surface = any(self._initial_position(o)[0] != "at" for o in self.tracked)
        for a, _ in self.uses:
            if a.places:
                for loc in w.locations:
                    if a.place_fits(w[loc].type):
                        add(loc)
            elif not x.is_location:
                need_surface = True
        if need_surface:
            add(next((loc for loc in w.locations if w[loc].child_relation == "ontop"), None))
        if self.every_place:
            for loc in w.locations:
                add(loc)
        if job.kind is BRING_ME or self.robot_at == HUMAN or any(
                self._initial_position(o)[0] == "human-holds" for o in self.tracked):
            add(HUMAN)
        return out

    def _openables(self, x, locations) -> list[str]:
        w = self.w
        out: list[str] = []
        cands = list(locations)
        for o in self.tracked:
            c = w[o].container
            if c is not None:
                cands.append(c)
            if w[o].is_receptacle:
                cands.append(o)
        if self.job.kind is MOVE_TO:
            cands.append(self.job.argument)
        if self._switch_state() == "open":
            cands.append(x.name)
        for c in cands:
            if c not in out and w[c].openable:
                out.append(c)
        return out

    def _toggles(self, x, locations) -> list[str]:
        out: list[str] = []
        for a, _ in self.uses:
            if any(s == "toggled" for s, _ in a.place_needs + a.place_effects):
                out.extend(loc for loc in locations if a.place_fits(self.w[loc].type) and a.places
                           and "toggleable" in self.w[loc].abilities and loc not in out)
        if self._switch_state() == "toggled" and x.name not in out:
            out.append(x.name)
        return out

    def _object_states(self, x) -> list[tuple[str, str]]:
        out = []
        for s, _ in self.goal_literals:
            if s not in ("open", "toggled"):  # switch states come with the openables / toggles
                out.append((x.name, s))
        if self.action is not None:
            out.extend((x.name, s) for s, _ in self.action.effects if (x.name, s) not in out)
        for f in self._tool_ready():
            out.append((f[1], f[2]))
        return out

    def _goal(self, x) -> frozenset:
        job = self.job
        if job.kind is BRING_ME:
            return frozenset({("human-holds", x.name)})
        if job.kind is MOVE_TO:
            return frozenset({("at", x.name, job.argument)})
        return frozenset(_is(x.name, s, v) for s, v in self.goal_literals)

    # -- operators ----------------------------------------------------------------------------------------------
    def _add(self, name: str, pre, add=(), delete=()):
        self.ops.append(Operator(name, frozenset(pre), frozenset(add), frozenset(delete)))

    def _moves(self, places):
        for p in places:
            self._add(f"move to {p}", (), {_at(p)}, {_at(q) for q in places if q != p})

    def _reach(self, c: str) -> list[set]:
        """The ways the robot can reach into/onto a container `c`: for each place where it may stand, the
        preconditions (robot there, the location open if it needs to be, `c` resting there if it is tracked)."""
        w = self.w
        if w[c].is_location:
            return [{_at(c)} | self._open_fact(c)] if c in self.places else []
        if c in self.tracked:
            return [{_at(loc), ("at", c, loc)} | self._open_fact(loc) for loc in self.places
                    if loc != HUMAN and self._accepts(loc, c)]
        loc = w[c].container
        if loc is None or not w[loc].is_location or loc not in self.places:
            return []
        return [{_at(loc)} | self._open_fact(loc)]

    def _accepts(self, c: str, o: str) -> bool:
        """Whether `o` can be put into/onto `c` (open states aside)."""
        co, oo = self.w[c], self.w[o]
        if co.child_relation is None or c == o:
            return False
        return co.is_location or (co.is_receptacle and not oo.is_receptacle)

    def _opens(self, openables):
        for c in openables:
            if self.w[c].is_open:
                continue  # open for good: nothing here closes it
            reaches = ([{_at(c)}] if c in self.places else []) if self.w[c].is_location else self._reach(c)
            for pre in reaches:
                self._add(f"open {self.name(c)}", pre | {_is(c, "open", False)}, {_is(c, "open", True)},
                          {_is(c, "open", False)})

    def _toggle_ons(self, x, toggles):
        w = self.w
        for c in toggles:
            if w[c].is_location:
                reaches = [{_at(c)}] if c in self.places else []
            else:  # a thing directly at a location, within reach
                reaches = [{_at(loc), ("at", c, loc)} | self._open_fact(loc) for loc in self.places
                           if loc != HUMAN and self._accepts(loc, c)]
                if c not in self.tracked:
                    loc = w[c].container
                    reaches = [{_at(loc)} | self._open_fact(loc)] if loc in self.places and w[loc].is_location \
                        else []
            for pre in reaches:
                self._add(f"toggle on {self.name(c)}", pre | {_is(c, "toggled", False)}, {_is(c, "toggled", True)},
                          {_is(c, "toggled", False)})

    def _slots(self, o: str, locations) -> list[str]:
        """The containers `o` may rest in/on during the plan: where it is, the places' locations, the
        destination."""
        out: list[str] = []
        pos = self._initial_position(o)
        if pos[0] == "at":
            out.append(pos[2])
        for loc in locations:
            if loc not in out and self._accepts(loc, o):
                out.append(loc)
        if self.job.kind is MOVE_TO and o == self.job.obj:
            d = self.job.argument
            if d not in out and self._accepts(d, o):
                out.append(d)
        return out

    def _picks_and_puts(self, o: str, locations):
        w, name = self.w, self.name
        slots = self.slots[o] = self._slots(o, locations)
        for c in slots:
            here = ("at", o, c)
            prep = "into" if w[c].child_relation == "inside" else "onto"
            inner = self._open_fact(c) if not w[c].is_location else set()
            for reach in self._reach(c):
                if w[c].is_location:
                    pick, put = f"pick up {name(o)}", f"put {name(o)} {prep} {c}"
                elif w[o].is_receptacle:
                    continue  # a receptacle is never picked from nor put into a receptacle
                else:
                    pick, put = f"pick up {name(o)} from {name(c)}", f"put {name(o)} {prep} {name(c)}"
                self._add(pick, reach | inner | {HAND_EMPTY, here}, {("holding", o)}, {HAND_EMPTY, here})
                self._add(put, reach | inner | {("holding", o)}, {here, HAND_EMPTY}, {("holding", o)})

    def _hands(self):
        if HUMAN not in self.places:
            return
        for o in self.tracked:
            if self.job.kind is BRING_ME and o == self.job.obj:
                self._add(f"give {self.name(o)} to human", {_at(HUMAN), ("holding", o)},
                          {("human-holds", o), HAND_EMPTY}, {("holding", o)})
            if self._initial_position(o)[0] == "human-holds":
                self._add(f"take {self.name(o)} from human", {_at(HUMAN), HAND_EMPTY, ("human-holds", o)},
                          {("holding", o)}, {("human-holds", o), HAND_EMPTY})

    def _state_actions(self, x, locations):
        for a, o in self.uses:
            self._state_action(a, o, locations)

    def _hand_facts(self, a: StateAction) -> set | None:
        if a.hand == "empty":
            return {HAND_EMPTY}
        if a.hand == "any":
            return set()
        if self.tool is None:
            return None
        return {("holding", self.tool)} | self._tool_ready()

    def _state_action(self, a: StateAction, o: str, locations):
        w, name = self.w, self.name
        hand = self._hand_facts(a)
        if hand is None:
            return
        verb = a.verb
        text = f"{verb} {name(o)}" if a.hand in ("empty", "any") else f"{verb} {name(o)} with {name(self.tool)}"
        add = {_is(o, s, v) for s, v in a.effects}
        delete = {_is(o, s, not v) for s, v in a.effects}
        if w[o].is_location:  # cleaning a location: stand at it
            if o in self.places:
                self._add(text, {_at(o)} | hand, add, delete)
            return
        for loc in locations:
            lo = w[loc]
            if not a.place_fits(lo.type) or loc not in self.slots.get(o, ()):
                continue
            rel = lo.child_relation
            if a.relation in ("inside", "ontop") and rel != a.relation:
                continue
            pre = {_at(loc), ("at", o, loc)} | hand
            if a.relation == "reach":
                pre |= self._open_fact(loc)
            pre |= {_is(loc, s, v) for s, v in a.place_needs}
            padd = {_is(loc, s, v) for s, v in a.place_effects}
            pdel = {_is(loc, s, not v) for s, v in a.place_effects}
            self._add(text, pre, add | padd, delete | pdel)


def tools_for(world: World, job: Job, domain: RobotDomain | None = None) -> list[str | None]:
    """The tools a job can be done with, in name order: [None] when it needs none; [] when it needs one and the
    scene has none."""
    domain = domain or load_robot_domain()
    if job.kind is not CHANGE_STATE:
        return [None]
    a = domain.actions.get(job.argument)
    if a is None or a.hand in ("empty", "any"):
        return [None]
    if a.hand == "cleaning":
        names = [t for t in domain.cleaning_tools(world[job.obj].abilities) if t in world]
    else:
        names = world.of_type(a.hand)
    return sorted(n for n in names if n != job.obj)


def job_task(world: World, job: Job, tool: str | None = None, robot_at: str | None = ROBOT_START,
             holding: str | None = None, domain: RobotDomain | None = None, every_place: bool = False) -> Task | None:
    """The STRIPS task of one job (with one tool), or None when no plan can exist. `every_place`: let the robot
    go to (and put things at) every location of the scene, not only the job's places: the same shortest plan
    lengths, a much larger search (the tests check the lengths agree)."""
    return _Grounder(world, job, tool, robot_at, holding, domain or load_robot_domain(), every_place).ground()
