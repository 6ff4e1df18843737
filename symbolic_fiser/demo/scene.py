"""Small helpers to write scenes by hand (for the demo episodes and for tests), in the benchmark's object-dict
form. Only facts stated in the spec are used: the 16 locations, which are inside/ontop, which are openable."""
from __future__ import annotations

ONTOP_LOCATIONS = ("floor", "countertop", "sofa", "bed", "stove", "table", "shelf", "toilet")
INSIDE_LOCATIONS = ("cabinet", "bathtub", "microwave", "oven", "dishwasher", "refrigerator", "sink", "pool")
OPENABLE_LOCATIONS = ("cabinet", "microwave", "oven", "dishwasher", "refrigerator")


def location(name: str, open: bool = False, dusty: bool = False, stained: bool = False) -> dict:
    inside = name in INSIDE_LOCATIONS
    ability = ["has-inside" if inside else "has-ontop"]
    states: dict = {}
    if name in OPENABLE_LOCATIONS:
        ability.append("openable")
        states["open"] = open
    ability += ["dustyable", "stainable"]
    states.update(dusty=dusty, stained=stained)
    return {"class": "LOCATION", "subclass": "inside" if inside else "ontop", "type": name, "ability": ability,
            "states": states}


def receptacle(type_: str, where: str, relation: str = "ontop", inside: bool = True, openable: bool = True,
               open: bool = False, color: str = "red", size: str = "small", dusty: bool = False) -> dict:
    ability = ["has-inside" if inside else "has-ontop"] + (["openable"] if openable else []) + ["dustyable"]
    states: dict = {"open": open} if openable else {}
    states.update(dusty=dusty, color=color, size=size)
    return {"class": "RECEPTACLE", "subclass": type_, "type": type_, "ability": ability, relation: where,
            "states": states}


def thing(cls: str, subclass: str, type_: str, where: str, relation: str = "ontop", **states) -> dict:
    defaults = {"FOOD": {"cooked": False, "frozen": False, "sliced": False},
                "TOOL": {"soaked": False}, "THING": {"dusty": False, "soaked": False}}[cls]
    st = {**defaults, **states}
    return {"class": cls, "subclass": subclass, "type": type_, "ability": [], relation: where, "states": st}


def all_locations(**overrides: dict) -> dict:
    """The 16 locations; ``overrides`` maps a location to keyword arguments of `location` (e.g. open=True)."""
    return {n: location(n, **overrides.get(n, {})) for n in ONTOP_LOCATIONS + INSIDE_LOCATIONS}
