"""A sentence as the task listener reads it: `TaskReading(kind, description, argument)`, from the one reading
path of every kind (`reading.read_task`: the grammar, then the everyday reader). A bring-me sentence is None
here: the bring-me listener reads it as before (`listener.read_sentence`), so the v2 figures do not move."""
from __future__ import annotations

from dataclasses import dataclass

from ..kinds import Kind
from .utterance import Utterance


@dataclass(frozen=True)
class TaskReading:
    """What a sentence asks: the kind, the description (an `Utterance`), the argument (a destination name or a
    verb; None when unsaid), and the grammar's error when the everyday reader read it."""

    kind: Kind
    utterance: Utterance
    argument: str | None
    sentence_error: str | None = None


def read_task(sentence: str, world, lenient: bool | None = None) -> TaskReading | None:
    """The task reading of a move_to or change_state sentence; None for a bring-me sentence (or one no reader
    reads, which the bring-me path reads as "that")."""
    from .reading import read_task as read_any
    got = read_any(sentence, world, lenient)
    reading = got.reading
    if reading.kind.argument == "none":
        return None
    return TaskReading(reading.kind, reading.description, reading.argument, got.error)
