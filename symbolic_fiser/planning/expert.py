"""The benchmark's expert demonstration for one (object, argument) pair of any task kind: a fixed recipe, not a
search (text_interface/expert_demonstration.py; its places and tools are data: ``expert.txt``).

The recipe reads the scene as the episode starts, for every step: it opens a container that was closed at the
start even when an earlier step opened it, moves to a place it already stands at, and always works on the
surface and with the tool the data names. So it is not always shortest (planning/tasks.py is); it is what the
benchmark's files hold in ``demo_actions``, whose length is the step limit of the benchmark's evaluation:

* find and pick up X: move to X's location, open it if closed, open X's receptacle if closed, ``pick up X [from
  R]``;
* bring_me: then ``move to human``, ``give X to human``;
* move_to D: then move to D's location, open it if closed, open D if closed, ``put X into|onto D``;
* soak / heat: then move to the verb's place, put X into/onto it, toggle it on if off, ``soak X`` / ``heat X``;
* cool: then move to the place, open it if closed, put X into it, close it, toggle it on if off, ``cool X``;
* open / toggle: move to X's location (opening it and X's receptacle as above), ``open X`` / ``toggle on X``;
* slice: put X on the surface, find and pick up the knife, move to the surface, ``slice X with K``;
* clean: put X on the surface (a location is cleaned where it is), find and pick up the tool, soak it as above,
  ``pick up T``, move to the surface (or X), ``clean X with T``.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from ..kinds import BRING_ME, MOVE_TO, Kind, kind_of
from ..logic.domain import DomainError, default_domain_path
from ..world import World

FILE = "expert.txt"


@dataclass(frozen=True)
class ExpertData:
    surface: str
    places: dict[str, str]
    #: verb -> (tool name, subclasses it is for; () = any), in file order
    tools: dict[str, tuple[tuple[str, tuple[str, ...]], ...]]

    def tool(self, verb: str, subclass: str) -> str:
        for name, subclasses in self.tools.get(verb, ()):
            if not subclasses or subclass in subclasses:
                return name
        raise KeyError(f"no expert tool for {verb!r} on a {subclass!r}")


def parse_expert(text: str, path: Path | str = FILE) -> ExpertData:
    surface, places, tools = None, {}, {}
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        cols = line.split()
        if cols[0] == "surface" and len(cols) == 2:
            surface = cols[1]
        elif cols[0] == "place" and len(cols) == 3:
            places[cols[1]] = cols[2]
        elif cols[0] == "tool" and len(cols) >= 3:
            tools.setdefault(cols[1], []).append((cols[2], tuple(cols[3:])))
        else:
            raise DomainError("expected 'surface LOCATION', 'place VERB LOCATION' or 'tool VERB NAME [SUBCLASS...]'",
                              source=str(path), line=n)
    if surface is None:
        raise DomainError("no 'surface' line", source=str(path))
    return ExpertData(surface, places, {v: tuple(t) for v, t in tools.items()})


@lru_cache(maxsize=4)
def load_expert(folder: str | None = None) -> ExpertData:
    path = Path(folder) / FILE if folder is not None else default_domain_path() / FILE
    return parse_expert(path.read_text(encoding="utf-8"), path)


class _NoDemo(Exception):
    pass


class _Recipe:
    def __init__(self, world: World):
        self.w = world
        self.name = world.display_name
        self.out: list[str] = []

    def _closed(self, c: str) -> bool:
        o = self.w[c]
        return "openable" in o.abilities and not o.is_open

    def _container(self, o: str) -> str:
        c = self.w[o].container
        if c is None:
            raise _NoDemo(o)
        return c

    def find(self, x: str, pick: bool):
        pos = self._container(x)
        if self.w[pos].is_location:
            self.out.append(f"move to {pos}")
            if self._closed(pos):
                self.out.append(f"open {pos}")
            if pick:
                self.out.append(f"pick up {self.name(x)}")
            return
        loc = self._container(pos)
        if not self.w[loc].is_location:
            raise _NoDemo(pos)
        self.out.append(f"move to {loc}")
        if self._closed(loc):
            self.out.append(f"open {loc}")
        if self._closed(pos):
            self.out.append(f"open {self.name(pos)}")
        if pick:
            self.out.append(f"pick up {self.name(x)} from {self.name(pos)}")

    def put(self, x: str, d: str):
        a = self.w[d].abilities
        prep = "into" if "has-inside" in a else "onto" if "has-ontop" in a else None
        if prep is None:
            raise _NoDemo(d)
        if self.w[d].is_location:
            self.out.append(f"move to {d}")
            if self._closed(d):
                self.out.append(f"open {d}")
        else:
            loc = self._container(d)
            self.out.append(f"move to {loc}")
            if self._closed(loc):
                self.out.append(f"open {loc}")
            if self._closed(d):
                self.out.append(f"open {self.name(d)}")
        self.out.append(f"put {self.name(x)} {prep} {self.name(d)}")

    def switch_on(self, place: str):
        if not self.w[place].states.get("toggled", False):
            self.out.append(f"toggle on {place}")


def expert_demo(world: World, kind: Kind | str, obj: str, argument: str | None = None,
                data: ExpertData | None = None) -> list[str] | None:
    """The benchmark expert's actions for the pair (obj, argument), or None where its recipe does not apply (the
    object held, a place or tool the scene lacks)."""
    data = data or load_expert()
    kind = kind_of(kind)
    r = _Recipe(world)
    n, out = r.name, r.out
    try:
        if obj not in world:
            raise _NoDemo(obj)
        if kind is BRING_ME:
            r.find(obj, True)
            out += ["move to human", f"give {n(obj)} to human"]
        elif kind is MOVE_TO:
            if argument not in world:
                raise _NoDemo(argument)
            r.find(obj, True)
            r.put(obj, argument)
        elif argument in ("open", "toggle"):
            r.find(obj, False)
            out.append(f"open {n(obj)}" if argument == "open" else f"toggle on {n(obj)}")
        elif argument in ("soak", "heat"):
            place = data.places[argument]
            r.find(obj, True)
            r.put(obj, place)
            r.switch_on(place)
            out.append(f"{argument} {n(obj)}")
        elif argument == "cool":
            place = data.places[argument]
            r.find(obj, True)
            r.put(obj, place)
            out.append(f"close {place}")
            r.switch_on(place)
            out.append(f"cool {n(obj)}")
        elif argument in ("slice", "clean"):
            x = world[obj]
            tool = data.tool(argument, x.subclass)
            if tool not in world:
                raise _NoDemo(tool)
            surface = obj if x.is_location else data.surface
            if not x.is_location:
                r.find(obj, True)
                r.put(obj, surface)
            r.find(tool, True)
            if argument == "clean":
                sink = data.places["soak"]
                r.put(tool, sink)
                r.switch_on(sink)
                out += [f"soak {n(tool)}", f"pick up {n(tool)}"]
            out += [f"move to {surface}", f"{argument} {n(obj)} with {n(tool)}"]
        else:
            raise ValueError(f"unknown change_state verb {argument!r}")
    except (_NoDemo, KeyError):
        return None
    return out
