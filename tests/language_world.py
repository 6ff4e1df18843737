"""A small hand-made scene for the language tests (no shared data)."""
from symbolic_fiser.world import world_from_dict

LOC_ONTOP = ["has-ontop", "dustyable", "stainable"]
LOC_INSIDE = ["has-inside", "openable", "dustyable", "stainable"]


def kitchen():
    return world_from_dict(kitchen_objects())


def kitchen_objects() -> dict:
    """The kitchen's objects as the benchmark writes them (a test may add to them)."""
    return {
        "floor": {"class": "LOCATION", "subclass": "ontop", "type": "floor", "ability": LOC_ONTOP,
                  "states": {"dusty": True, "stained": False}},
        "table": {"class": "LOCATION", "subclass": "ontop", "type": "table", "ability": LOC_ONTOP,
                  "states": {"dusty": False, "stained": True}},
        "countertop": {"class": "LOCATION", "subclass": "ontop", "type": "countertop", "ability": LOC_ONTOP,
                       "states": {"dusty": True, "stained": True}},
        "cabinet": {"class": "LOCATION", "subclass": "inside", "type": "cabinet", "ability": LOC_INSIDE,
                    "states": {"open": True, "dusty": True, "stained": True}},
        "box#0": {"class": "RECEPTACLE", "subclass": "box", "type": "box",
                  "ability": ["has-inside", "openable", "dustyable"], "ontop": "floor",
                  "states": {"open": False, "dusty": True, "color": "red", "size": "large"}},
        "box#1": {"class": "RECEPTACLE", "subclass": "box", "type": "box",
                  "ability": ["has-inside", "openable", "dustyable"], "ontop": "table",
                  "states": {"open": True, "dusty": False, "color": "blue", "size": "small"}},
        "tray#0": {"class": "RECEPTACLE", "subclass": "tray", "type": "tray", "ability": ["has-ontop", "dustyable"],
                   "ontop": "countertop", "states": {"dusty": False, "color": "green", "size": "small"}},
        "book#0": {"class": "THING", "subclass": "paper_product", "type": "book", "ability": ["soakable"],
                   "inside": "box#0", "states": {"soaked": False, "dusty": True}},
        "book#1": {"class": "THING", "subclass": "paper_product", "type": "book", "ability": ["soakable"],
                   "ontop": "table", "states": {"soaked": False, "dusty": False}},
        "apple#0": {"class": "FOOD", "subclass": "fruit", "type": "apple", "ability": ["cookable"],
                    "ontop": "tray#0", "states": {"cooked": False, "frozen": False, "sliced": False}},
        "carrot#0": {"class": "FOOD", "subclass": "vegetable", "type": "carrot", "ability": ["cookable"],
                     "inside": "cabinet", "states": {"cooked": True, "frozen": False, "sliced": False}},
        "lamp#0": {"class": "TOOL", "subclass": "illumination_tool", "type": "lamp", "ability": ["toggleable"],
                   "inside": "cabinet", "states": {"toggled": True}},
        "sponge#0": {"class": "TOOL", "subclass": "cleaning_tool", "type": "sponge", "ability": ["soakable"],
                     "ontop": "countertop", "states": {"soaked": True}},
        "knife#0": {"class": "TOOL", "subclass": "cutlery", "type": "knife", "ability": [],
                    "inside": "cabinet", "states": {}},
    }
