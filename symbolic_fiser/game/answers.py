"""The human's answers to the robot's questions (pure: no game state).

The benchmark's environment answers a question from what the human *meant* (`_meaning`), never from the goal
(spec section 9; its `HMTEnv.question`). `answer` gives exactly its text, before the environment's cleaning
(`#` → space, commas removed), so the same function serves the game (with the true meaning) and the asking
robot (with each meaning it holds possible: the observation model).

One quirk of the benchmark is kept, because the game must answer as the benchmark does: the state question is
read as ``question.split()[4]``, so the help text's own wording, "question: do you want a dusty one", has the
word "a" at that place and is answered "I cannot understand." (measured in the benchmark's environment). The
wording the benchmark does answer has no space after the colon: "question:do you want a dusty one". `QUESTIONS`
lists that one.
"""
from __future__ import annotations

from typing import Mapping, Sequence

from ..tasks import destination
from ..world import World

#: the state keys the benchmark's "do you want a S one" question accepts
STATE_QUESTION_KEYS = ("dusty", "cooked", "frozen", "sliced", "toggled", "soaked", "open")
CLEARLY = "question: can you say it clearly"
TYPE = "question: which type do you mean"
COLOR = "question: which color do you like"
SIZE = "question: which size do you like"
WHERE = "question: where is the object you want"
PLACE = "question: where do you want to place it"
CANNOT = "I cannot understand."


def state_question(state: str) -> str:
    """The wording of "do you want a S one" that the benchmark answers (see the module's note)."""
    return f"question:do you want a {state} one"


#: every question the benchmark's environment answers for a bring-me task, as the robot sends it → its cost
QUESTIONS: dict[str, int] = {
    CLEARLY: 30,
    TYPE: 10,
    COLOR: 10,
    SIZE: 10,
    WHERE: 10,
    **{state_question(s): 10 for s in STATE_QUESTION_KEYS},
    PLACE: 10,
}


def is_question(action: str) -> bool:
    """Whether the game treats `action` as a question (any text with "question:"; the benchmark checks "help",
    "stop", "look" and "examine" first, which contain no colon)."""
    return "question:" in action.lower()


def question_cost(question: str) -> int:
    """What a question costs (its reward is minus this): 30 for "can you say it clearly", else 10, whatever
    it asks (an unanswerable question costs 10 too)."""
    return 30 if "can you say it clearly" in question.lower() else 10


def display_name(name: str, world: World) -> str:
    """The benchmark's `name_wrap` of one value: an object's name as its texts print it (the bare type when no
    other object's name has the same part before `#`, else "type (type#k)"; a receptacle's size and colour
    first); a value that names no object (a type, a subclass, a class) unchanged."""
    obj = world.get(name) if isinstance(name, str) else None
    if obj is None:
        return name
    stem = name.split("#")[0]
    unique = sum(1 for other in world.objects if other.split("#")[0] == stem) == 1
    shown = stem if unique else f"{stem} ({name})"
    if obj.is_receptacle:
        static = "".join(f"{obj.states[k]} " for k in ("size", "color") if k in obj.states)
        shown = static + shown
    return shown


def describe(meaning: Mapping[str, object], world: World) -> str:
    """The benchmark's `get_object_description`: "the [states] category [in/on the container]", the states in
    the meaning's own key order. Its wording of `toggled` is kept as the benchmark has it (True reads
    "toggled-off", False "toggled-on")."""
    states = []
    for key, value in meaning.items():
        if key in ("inside", "ontop", "class", "subclass", "type"):
            continue
        if key in ("color", "size"):
            states.append(str(value))
        elif value:
            states.append("toggled-off" if key == "toggled" else key)
        elif key in ("cooked", "frozen", "sliced"):
            states.append("un" + key)
        elif key == "toggled":
            states.append("toggled-on")
        elif key == "open":
            states.append("closed")
        elif key in ("dusty", "stained"):
            states.append("clean")
        else:
            states.append("not " + key)
    out = "the "
    if states:
        out += ", ".join(states) + " "
    for key in ("type", "subclass", "class"):
        if key in meaning:
            out += display_name(meaning[key], world)
            break
    else:
        out += "one"
    if "inside" in meaning:
        out += f" in the {display_name(meaning['inside'], world)}"
    elif "ontop" in meaning:
        out += f" on the {display_name(meaning['ontop'], world)}"
    return out


def answer(question: str, meaning: Mapping[str, object] | Sequence, world: World) -> str:
    """The benchmark's answer to `question` when the human meant `meaning`, exactly (before the environment's
    text cleaning). `meaning` is the {attr: value} dict of `_meaning[1]` (a bring-me task), or the whole
    `_meaning` triple ``[task, {attr: value}, argument]`` (only a task with a destination, `tasks.MoveTo`, says
    where to place it)."""
    target = None
    if not isinstance(meaning, Mapping):
        target, meaning = destination(meaning), meaning[1]
    q = question.lower()
    if "can you say it clearly" in q:
        return f"I mean {describe(meaning, world)}."
    if "which type do you mean" in q:
        if "type" in meaning:
            return f"I mean the {meaning['type']}."
        if "subclass" in meaning:
            return f"I just want a {meaning['subclass']}."
        if "class" in meaning:
            return f"I just want a {str(meaning['class']).lower()}."
        return "Not any specific type."
    for key, asked in (("color", "which color do you like"), ("size", "which size do you like")):
        if asked in q:
            return f"The {meaning[key]} one." if key in meaning else f"Not any specific {key}."
    if "where is the object you want" in q:
        if "inside" in meaning:
            return f"Inside the {display_name(meaning['inside'], world)}."
        if "ontop" in meaning:
            return f"On top of the {display_name(meaning['ontop'], world)}."
        return "Not any specific position."
    if "do you want a " in q:
        words = question.split()
        attr = words[4] if len(words) > 4 else None
        if attr in STATE_QUESTION_KEYS:
            if attr not in meaning:
                return "I don't care."
            return f"Yes, I mean the {attr} one." if meaning[attr] else f"No, I mean the not {attr} one."
        return CANNOT
    if "where do you want to place it" in q:
        if target is None:
            return CANNOT
        return f"Put it at the {display_name(target, world)}."
    return CANNOT
