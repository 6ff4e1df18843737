"""What the partially observable looks show of a world: for measuring the belief and for tests.

`partial_view(world, visited, opened)` gives what a robot that stood at each of `visited` (the floor always: it
starts there), after opening `opened`, has read from the looks: the world of what it saw and `seen`, the
containers whose whole contents it saw (spec section 9: at a location the look lists what rests there, and the
contents of each receptacle there that is open or not openable; a closed location shows nothing). It reads the
world it is given, so it is for measurement on generated or dev episodes only; a game agent gets the same two
things from the text reader (`symbolic_fiser.game.reader`).
"""
from __future__ import annotations

from typing import Iterable

from ..world import World

START = "floor"


def partial_view(world: World, visited: Iterable[str] = (), opened: Iterable[str] = ()) -> tuple[World, frozenset]:
    """(world of what was seen, seen containers). Every location is in the returned world (the opening lists
    them); objects elsewhere are left out. Objects in `opened` are shown open."""
    opened = set(opened)
    places = [START] + [v for v in visited if v != START]
    keep: dict[str, object] = {}
    seen: set[str] = set()

    def shown(name: str):
        o = world[name]
        if name in opened and o.openable and not o.is_open:
            o = o.with_state("open", True)
        keep[name] = o
        return o

    for o in world:
        if o.is_location:
            keep[o.name] = o
    human_holding = None
    for place in dict.fromkeys(places):
        loc = shown(place)
        if world.human_at == place:
            human_holding = world.human_holding
            if human_holding is not None:
                shown(human_holding)
        if loc.openable and not loc.is_open:
            continue
        seen.add(place)
        for name in world.contents(place):
            r = shown(name)
            if r.is_receptacle and (not r.openable or r.is_open):
                seen.add(name)
                for inner in world.contents(name):
                    shown(inner)
    ordered = {o.name: keep[o.name] for o in world if o.name in keep}
    return World(ordered, human_at=world.human_at, human_holding=human_holding), frozenset(seen)
