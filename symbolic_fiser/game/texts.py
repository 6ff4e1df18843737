"""The benchmark's game texts (spec section 9; its `text_utils.py`, `robot_actions.py`, `env.py`): the opening,
the looks (fully and partially observable), the action results, `name_wrap`, and the text cleaning.

Everything here builds the *raw* text, as the benchmark's environment writes it before its wrapper cleans it
(object names keep their ``#``, lists keep their commas). The wrapper's cleaning is `clean` (``#`` → space,
commas removed) and, for ``ob`` only, `collapse` (whitespace runs → one space). The episode files' transcripts
clean less (`clean_hash`: the looks after a step keep their commas).

A look at a location has one *block* per location (`location_block`): "You see [states] L." then what is in or on
it, then what is in or on each open (or not openable) receptacle there. The fully observable look joins the
block of the robot's place, printed the partial way (the benchmark's quirk: a closed receptacle there shows no
contents), with the fully printed blocks of every other place.
"""
from __future__ import annotations

from typing import Iterable, Mapping, Sequence

WELCOME = "Welcome to the world!\n"
STANDING = "Now you are standing on the floor.\n"
YOUR_TURN = "Now it is your turn to help human to achieve the goal!\n"
RECALL = "Recall your task:\n"
GOAL = "\nYou reach the goal!\n"
STOP = "You stop the game.\n"
CANNOT = "I cannot understand."          # the action does not parse
CANNOT_MEAN = "I can't understand what you mean!"  # the benchmark's planner could not ground the action
NOT_ABLE = "You are not able to do so."  # parses, but its preconditions do not hold
#: the wrapper's `valid` when the list would be empty, and everything it reports once the game is over
DONE_VALID = ("wait", "yes", "no")
DONE_TEXT = "unknown"

HELP = ("The valid actions you can perform:\n"
        "move to [LOCATION];\n"
        "pick up [MOVABLE];\n"
        "pick up [MOVABLE] from [RECEPTACLE];\n"
        "put [MOVABLE] into [RECEPTACLE/LOCATION];\n"
        "put [MOVABLE] onto [RECEPTACLE/LOCATION];\n"
        "take [MOVABLE] from human;\n"
        "give [MOVABLE] to human;\n"
        "open [RECEPTACLE/LOCATION];\n"
        "close [RECEPTACLE/LOCATION];\n"
        "toggle on [TOGGLEABLE];\n"
        "toggle off [TOGGLEABLE];\n"
        "heat [COOKABLE];\n"
        "cool [FREEZABLE];\n"
        "soak [SOAKABLE];\n"
        "slice [SLICEABLE] with [TOOL];\n"
        "clean [CLEANABLE] with [TOOL].\n"
        "\nThe valid questions you can ask:\n"
        "question: can you say it clearly;\n"
        "question: which type do you mean;\n"
        "question: which [color/size] do you like;\n"
        "question: where is the object you want;\n"
        "question: do you want a [dusty/cooked/frozen/sliced/toggled/soaked/open] one;\n"
        "question: where do you want to place it.\n")

#: result texts of the robot's actions that apply, by the benchmark's action; ``{x}``, ``{r}``, ``{l}``, ``{t}``
#: are `name_wrap`ed names (object, receptacle, location, tool), ``{f}``/``{to}`` a move's ends
RESULTS = {
    "move": "You move from the {f} to the {to}.",
    "pick_loc": "You pick up the {x} from the {l}.",
    "pick_rec": "You pick up the {x} from the {r} at the {l}.",
    "put_in_loc": "You put the {x} into the {l}.",
    "put_on_loc": "You put the {x} on the {l}.",
    "put_in_rec": "You put the {x} into the {r} at the {l}.",
    "put_on_rec": "You put the {x} on the {r} at the {l}.",
    "give": "You give the {x} to human.",
    "take": "You take the {x} from human.",
    "open": "You open the {x}.",
    "close": "You close the {x}.",
    "toggle_on": "You toggle the {x} on.",
    "toggle_off": "You toggle the {x} off.",
    "heat": "You heat the {x} up with the {l}.",
    "cool": "You cool the {x} down with the {l}.",
    "slice": "You slice up the {x} with the {t}.",
    "soak": "You make the {x} soaked in the {l}.",
    "clean": "You clean up the {x} with the {t}.",
}

ARTICLE_AN = frozenset(("oven", "apparel", "earphone"))
HUMAN = "h"  # the human's name in the benchmark's state (the robot's place when it stands before the human)


# -- cleaning --------------------------------------------------------------------------------------------------
def clean(text: str) -> str:
    """The wrapper's cleaning of every text the robot gets: ``#`` → space, commas removed."""
    return text.replace("#", " ").replace(",", "")


def clean_hash(text: str) -> str:
    """The transcripts' cleaning of a look after a step: ``#`` → space only."""
    return text.replace("#", " ")


def collapse(text: str) -> str:
    """``ob``'s extra cleaning: whitespace runs → one space, no leading or trailing space."""
    return " ".join(text.split())


# -- names -----------------------------------------------------------------------------------------------------
def stem(name: str) -> str:
    return name.split("#")[0]


def wrapped_name(name: str, cls: str, states: Mapping, unique: bool) -> str:
    """The benchmark's `name_wrap` of an object: the bare stem when no other name shares the part before ``#``,
    else "stem (name)"; a receptacle's size and colour (in that order) first: "large red box (box#0)"."""
    s = stem(name)
    shown = s if unique else f"{s} ({name})"
    if cls == "RECEPTACLE":
        shown = "".join(f"{states[k]} " for k in ("size", "color") if k in states) + shown
    return shown


def label(wrapped: str) -> str:
    """`name_wrap(..., label=True)`: the last word of the wrapped name, without its parentheses (how the valid
    actions name an object: "chair", "box#0")."""
    parts = wrapped.split()
    if len(parts) > 1:
        last = parts[-1]
        return last[1:-1] if last[0] == "(" and last[-1] == ")" else last
    return wrapped


def article(name: str) -> str:
    return "an" if stem(name) in ARTICLE_AN else "a"


def scene_message(locations: Iterable[str]) -> str:
    """ "In the room, there is the human, a countertop, ...": every location but the floor (the human first)."""
    parts = ["the human"] + [f"{article(loc)} {loc}" for loc in locations if loc != "floor"]
    return "In the room, there is " + ", ".join(parts) + ".\n"


# -- states and looks ------------------------------------------------------------------------------------------
def states_expr(states: Mapping[str, object]) -> str:
    """" large red closed dusty": size/colour first (in the states' order), then each true state by name
    (``toggled`` → "toggled-on"), "closed" for open = false, "toggled-off" for toggled = false; each with a
    leading space ("" for none)."""
    out = [f" {v}" for k, v in states.items() if k in ("size", "color")]
    for k, v in states.items():
        if k in ("size", "color"):
            continue
        if v:
            out.append(" toggled-on" if k == "toggled" else f" {k}")
        elif k == "open":
            out.append(" closed")
        elif k == "toggled":
            out.append(" toggled-off")
    return "".join(out)


def listing(entries: Sequence[str]) -> str:
    """Objects in a sentence: each entry is ``"{states_expr} {name}"``, joined by ", "."""
    return ", ".join(entries)


def location_block(loc: str, expr: str, closed: bool, inside: bool, entries: Sequence[str],
                   receptacles: Sequence[str], fully: bool) -> str:
    """One location as the benchmark prints it (`print_obj_at_loc`): `expr` its states, `closed` whether it is
    openable and closed, `inside` whether things are in (not on) it, `entries` its contents, `receptacles` the
    receptacle sentences (`receptacle_sentence`) of what is there. A closed location shows no contents unless
    `fully`."""
    head = f"\nYou see{expr} {loc}.\n"
    if closed and not fully:
        return head
    prep = "In" if inside else "On"
    return (f"{head}{prep} {loc} you can see {listing(entries) if entries else 'nothing'}. "
            + "".join(receptacles))


def receptacle_sentence(rec: str, inside: bool, entries: Sequence[str]) -> str:
    """ "In box#0 you can see  notebook#1. " (`print_obj_at_rec`); empty receptacles say nothing."""
    if not entries:
        return ""
    return f"{'In' if inside else 'On'} {rec} you can see {listing(entries)}. "


def at_location(loc: str) -> str:
    return f"\nYou are at the {loc}.\n"


def before_human(holding: str) -> str:
    return f"\nYou are in front of the human, who is currently holding {holding}.\n"


def human_line(holding: str) -> str:
    return f"\nHuman is currently holding {holding}.\n"


def holding_list(wrapped: Sequence[str]) -> str:
    """What the human holds: "the notebook (notebook#0), the box" or "nothing"."""
    return ", ".join(f"the {w}" for w in wrapped) if wrapped else "nothing"


def inventory(held_entry: str | None, task: str) -> str:
    """`get_inventory`: "You are holding  notebook#0." (the entry "{states_expr} {name}") or nothing, then the
    task."""
    head = f"You are holding {held_entry}.\n" if held_entry is not None else "You are holding nothing.\n"
    return head + RECALL + task


def opening(scene: str, task: str, look: str) -> str:
    """The raw text of `reset`'s ``ob``."""
    return WELCOME + scene + task + STANDING + look + YOUR_TURN


def transcript_opening(scene: str, look: str) -> str:
    """The first part of the episode files' transcripts: the opening without the task (`clean`ed)."""
    return clean(WELCOME + scene + "\n" + STANDING + look + YOUR_TURN)


def transcript_step(action: str, result: str, look: str | None) -> str:
    """One step of a transcript: " [SEP] action [SEP] result" (result `clean`ed), then, partially observable, the
    new look (`clean_hash`ed)."""
    part = f" [SEP] {action} [SEP] {clean(result)}"
    return part if look is None else part + clean_hash(look)
