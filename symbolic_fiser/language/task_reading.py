"""A sentence as a task reading (kind, description, argument), for the kinds of the whole benchmark (spec
section 10): the grammar's `parse_task` (language/task.py's `Reading`), and for a sentence it cannot read the
templates' shapes below with the bring-me reading path for the description; the listener needs only
`TaskReading`.

The benchmark's templates (prefix "", "please " or "can you "; capitalised):
  move_to, destination unsaid: "put " + ("it" | description) + " over there."
  move_to, destination said:   ("move " | "put ") + ("it" | description) + " to the " + destination + "."
  change_state: verb (+ particle: toggle on, clean up, cool down, heat up, slice up; soak none) + object, the
                particle after the object when it is short ("Please clean it up.")
The description is read by the bring-me reader (`read_sentence` on "give me <description>."), "it" as "that";
a said destination by the same reader, as the container of "the one in / on the <destination>".
A sentence of none of these shapes is a bring-me sentence (None here): the bring-me path reads it as before.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from .kinds import CHANGE_STATE, MOVE_TO, TaskKind
from .utterance import Utterance

_PREFIX = r"(?:please |can you )?"
_MOVE_UNSAID = re.compile(rf"^{_PREFIX}put (?P<obj>.+?) over there\.?$")
_MOVE_SAID = re.compile(rf"^{_PREFIX}(?:move|put) (?P<obj>.+?) to the (?P<dest>.+?)\.?$")
_VERBS = "toggle|heat|cool|slice|soak|clean"
_STATE = re.compile(rf"^{_PREFIX}(?P<verb>{_VERBS})(?: (?:on|off|up|down))? (?P<obj>.+?)(?: (?:on|off|up|down))?\.?$")


@dataclass(frozen=True)
class TaskReading:
    """What a sentence asks: the kind, the description (an `Utterance`), the argument (a destination name or a
    verb; None when unsaid), and the reader's notes (errors of the description's reading)."""

    kind: TaskKind
    utterance: Utterance
    argument: str | None
    sentence_error: str | None = None


def _description(text: str, world, lenient):
    from .listener import read_sentence
    if text == "it":
        return Utterance(), None
    utterance, error, _ = read_sentence(f"give me {text}.", world, lenient)
    return utterance, error


def _destination(text: str, world) -> str | None:
    from .parser import SentenceError, parse_sentence
    for prep in ("in", "on"):
        try:
            u = parse_sentence(f"give me the one {prep} the {text}.", world)
        except SentenceError:
            continue
        if u.container is not None:
            return u.container
    return None


def read_task(sentence: str, world, lenient: bool | None = None) -> TaskReading | None:
    """The task reading of a move_to or change_state sentence; None for any other sentence (bring-me). The
    grammar of every kind (`parser.parse_task`) first; when it cannot read the sentence, the shapes above with
    the bring-me reading path (and its lenient fallback) for the description."""
    from .kinds import KINDS
    from .parser import SentenceError, parse_task
    try:
        reading = parse_task(sentence, world)
    except SentenceError:
        reading = None
    if reading is not None:
        if reading.kind.argument == "none":
            return None
        return TaskReading(KINDS[reading.kind.name], reading.description, reading.argument)
    return _read_shapes(sentence, world, lenient)


def _read_shapes(sentence: str, world, lenient: bool | None = None) -> TaskReading | None:
    s = " ".join(sentence.strip().lower().split())
    m = _MOVE_UNSAID.match(s)
    if m:
        u, err = _description(m["obj"], world, lenient)
        return TaskReading(MOVE_TO, u, None, err)
    m = _MOVE_SAID.match(s)
    if m:
        dest = _destination(m["dest"], world)
        u, err = _description(m["obj"], world, lenient)
        if dest is None:
            err = (err + "; " if err else "") + f"unknown destination {m['dest']!r} (read as unsaid)"
        return TaskReading(MOVE_TO, u, dest, err)
    m = _STATE.match(s)
    if m:
        u, err = _description(m["obj"], world, lenient)
        return TaskReading(CHANGE_STATE, u, m["verb"], err)
    return None
