"""Interim plans for the robot's move_to and change_state tasks (until the planner, branch `plan`, plans put
into / onto and the state actions): straight-line scripts over the benchmark's robot domain (spec section 10),
the expert demonstration's shape, in action texts the game reads.

* fetch X: move to X's location, open it if closed, open X's receptacle if closed, pick up X [from R].
* move_to X D: fetch X, move to D's location, open what is closed on the way in, put X into / onto D.
* toggle X: reach X where it rests directly (a location: move there), toggle on X.
* soak X: X into the sink, toggle on the sink, soak X.   cool X: X into the refrigerator (toggled), cool X.
* heat X: X into / onto the microwave, stove or oven (the shortest), toggle it on, heat X.
* slice X: X directly on a location (put it on the table if not), fetch a knife, slice X with it.
* clean X: X directly on a location, fetch its tool (the object "<t>#0" of a "<t>-cleanable" ability; soaked
  first in the sink if it soaks), clean X with it.
A plan is None when the script cannot apply (no such appliance or tool, X held by no one reachable).
"""
from __future__ import annotations

from dataclasses import dataclass, field

from ..actions.robot import ROBOT_START
from ..world import World


@dataclass
class _Script:
    world: World
    at: str | None = ROBOT_START
    actions: list[str] = field(default_factory=list)
    opened: set = field(default_factory=set)
    toggled: set = field(default_factory=set)
    where: dict = field(default_factory=dict)  # object -> (relation, container), changed by the script

    def name(self, x: str) -> str:
        return self.world.display_name(x)

    def is_open(self, x: str) -> bool:
        return x in self.opened or self.world[x].is_open

    def is_toggled(self, x: str) -> bool:
        return x in self.toggled or bool(self.world[x].states.get("toggled", False))

    def container(self, x: str) -> tuple[str | None, str | None]:
        if x in self.where:
            return self.where[x]
        o = self.world[x]
        return o.relation, o.container

    def location(self, x: str) -> str | None:
        while not self.world[x].is_location:
            _, c = self.container(x)
            if c is None:
                return None
            x = c
        return x

    def move(self, loc: str):
        if self.at != loc:
            self.actions.append(f"move to {loc}")
            self.at = loc

    def open(self, x: str):
        if self.world[x].openable and not self.is_open(x):
            self.actions.append(f"open {self.name(x)}")
            self.opened.add(x)

    def toggle_on(self, x: str):
        if not self.is_toggled(x):
            self.actions.append(f"toggle on {self.name(x)}")
            self.toggled.add(x)

    def fetch(self, x: str) -> bool:
        rel, c = self.container(x)
        loc = self.location(x)
        if c is None or loc is None:
            return False
        self.move(loc)
        if self.container(c)[1] is not None or rel == "inside" or self.world[loc].child_relation == "inside":
            self.open(loc) if self.world[loc].child_relation == "inside" else None
        if c != loc:
            if rel == "inside":
                self.open(c)
            self.actions.append(f"pick up {self.name(x)} from {self.name(c)}")
        else:
            self.actions.append(f"pick up {self.name(x)}")
        self.where[x] = (None, None)
        return True

    def put(self, x: str, dest: str) -> bool:
        D = self.world[dest]
        rel = "inside" if "has-inside" in D.abilities else "ontop" if "has-ontop" in D.abilities else D.child_relation
        if rel is None:
            return False
        loc = dest if D.is_location else self.location(dest)
        if loc is None:
            return False
        self.move(loc)
        if not D.is_location and self.container(dest)[0] == "inside" or D.is_location and rel == "inside":
            self.open(loc) if self.world[loc].child_relation == "inside" else None
        if rel == "inside" and not D.is_location:
            self.open(dest)
        self.actions.append(f"put {self.name(x)} {'into' if rel == 'inside' else 'onto'} {self.name(dest)}")
        self.where[x] = (rel, dest)
        return True

    def on_location(self, x: str) -> bool:
        """Make X rest directly on a location (the table when it does not)."""
        rel, c = self.container(x)
        if c is not None and self.world[c].is_location and (rel == "ontop" or self.is_open(c)
                                                              or not self.world[c].openable):
            return True
        spot = "table" if "table" in self.world else next(
            (o.name for o in self.world if o.is_location and o.child_relation == "ontop"), None)
        return spot is not None and self.fetch(x) and self.put(x, spot)


def _move_to(s: _Script, x: str, dest: str) -> bool:
    return s.fetch(x) and s.put(x, dest)


def _toggle(s: _Script, x: str, _=None) -> bool:
    o = s.world[x]
    if o.is_location:
        s.move(x)
    else:
        rel, c = s.container(x)
        if c is None or not s.world[c].is_location:
            if not s.on_location(x):
                return False
            rel, c = s.container(x)
        s.move(c)
        if rel == "inside":
            s.open(c)
    s.actions.append(f"toggle on {s.name(x)}")
    return True


def _into_appliance(s: _Script, x: str, types: tuple[str, ...], verb: str) -> bool:
    options = [o.name for o in s.world if o.is_location and o.type in types]
    if not options:
        return False
    if not (s.fetch(x) and s.put(x, options[0])):
        return False
    s.toggle_on(options[0])
    s.actions.append(f"{verb} {s.name(x)}")
    return True


def _soak(s: _Script, x: str, _=None) -> bool:
    return _into_appliance(s, x, ("sink",), "soak")


def _cool(s: _Script, x: str, _=None) -> bool:
    return _into_appliance(s, x, ("refrigerator",), "cool")


def _heat(s: _Script, x: str, _=None) -> bool:
    return _into_appliance(s, x, ("microwave", "stove", "oven"), "heat")


def _with_tool(s: _Script, x: str, tool: str, verb: str) -> bool:
    if not s.on_location(x):
        return False
    if not s.fetch(tool):
        return False
    T = s.world[tool]
    if "soakable" in T.abilities and not T.states.get("soaked", False):
        sinks = [o.name for o in s.world if o.is_location and o.type == "sink"]
        if not sinks or not s.put(tool, sinks[0]):
            return False
        s.toggle_on(sinks[0])
        s.actions.append(f"soak {s.name(tool)}")
        s.toggled.discard(sinks[0])
        s.actions.append(f"pick up {s.name(tool)}")
        s.where[tool] = (None, None)
    _, c = s.container(x)
    s.move(c)
    s.actions.append(f"{verb} {s.name(x)} with {s.name(tool)}")
    return True


def _slice(s: _Script, x: str, _=None) -> bool:
    knives = s.world.of_type("knife")
    return bool(knives) and _with_tool(s, x, knives[0], "slice")


def _clean(s: _Script, x: str, _=None) -> bool:
    tools = [a.split("-")[0] + "#0" for a in s.world[x].abilities if a.endswith("-cleanable")]
    tools = [t for t in tools if t in s.world]
    best = None
    for t in tools:
        trial = _Script(s.world, s.at)
        if _with_tool(trial, x, t, "clean") and (best is None or len(trial.actions) < len(best.actions)):
            best = trial
    if best is None:
        return False
    s.actions[:] = best.actions
    return True


#: per kind (move_to) or verb (change_state): the script
SCRIPTS = {"move_to": _move_to, "toggle": _toggle, "soak": _soak, "cool": _cool, "heat": _heat,
           "slice": _slice, "clean": _clean}


def plan_task(world: World, kind: str, obj: str, argument: str | None,
              robot_at: str | None = ROBOT_START) -> list[str] | None:
    """The robot's actions for the task (kind, object, argument), or None if the script cannot apply."""
    key = "move_to" if kind == "move_to" else argument
    script = SCRIPTS.get(key)
    if script is None or obj not in world:
        return None
    s = _Script(world, robot_at)
    return s.actions if script(s, obj, argument) else None
