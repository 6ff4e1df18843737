"""A task reading: what a sentence asks for, ``(kind, description, argument)`` (spec section 10).

The benchmark writes a meaning or an utterance as ``[kind, {attribute: value}, argument]``:

- ``bring_me``: argument None;
- ``move_to``: argument the destination (a location or receptacle name), None when the sentence leaves it
  unsaid ("put it over there");
- ``change_state``: argument a verb, one of the domain's (``toggle heat cool slice soak clean``).

`Reading` is that triple with the description as an `Utterance` (the description keeps its own type: category,
position, states). The kinds and verbs are the domain's data (``tasks.json`` in the domain folder), a `Kind` is a
value of the one registry (`symbolic_fiser.kinds`): code asks a kind what its argument is, never compares kind
names.

Costs, as the benchmark's generator computes them (pragmatic_reasoning/rsa_utils.py):

- `Reading.cost` is the speaker's utterance cost (``utterance_cost``): the description's cost (keys − 1 +
  {class 0, subclass 1, type 2}) + 1 when an argument is said. The benchmark counts the change_state verb as
  said (it is always in the sentence), and a move_to destination only when given.
- `Reading.meaning_cost` is the cost in the meaning prior P(m | g) (``meaning_cost``): keys − 1, no level cost,
  + the kind's cost (0 bring_me, 2 move_to, 4 change_state).
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Mapping

from ..kinds import Kind, KindError, kind_of
from .utterance import Utterance, UtteranceError

FILE = "tasks.json"


class TaskError(UtteranceError):
    """A task reading that is not well formed (unknown kind, an argument the kind does not take)."""


@dataclass(frozen=True)
class Verb:
    """A change_state verb: the particle of the benchmark's template, the abilities that allow it, its goal."""

    name: str
    particle: str
    abilities: tuple[str, ...]
    goal: tuple[tuple[str, bool], ...]


@dataclass(frozen=True)
class TaskDomain:
    """The change_state verbs of a domain folder (the kinds are the registry's, `symbolic_fiser.kinds`)."""

    verbs: Mapping[str, Verb]


def _kind(value) -> Kind:
    """The registry's kind of a name, a TaskError for one it does not know."""
    try:
        return kind_of(value)
    except KindError as e:
        raise TaskError(str(e)) from None


@lru_cache(maxsize=4)
def task_domain(folder: str | None = None) -> TaskDomain:
    """The verbs of a domain folder (default: the HandMeThat domain)."""
    if folder is None:
        from ..logic.domain import default_domain_path
        folder = str(default_domain_path())
    path = Path(folder) / FILE
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise TaskError(f"{path}: cannot read the task verbs: {e}") from None
    verbs = {name: Verb(name, v.get("particle", ""), tuple(v.get("abilities", ())),
                        tuple((s, bool(x)) for s, x in v.get("goal", {}).items()))
             for name, v in raw.get("verbs", {}).items()}
    return TaskDomain(verbs)


_DOMAIN = task_domain()
VERBS = tuple(_DOMAIN.verbs)


@dataclass(frozen=True)
class Reading:
    """What a sentence asks: the kind, the object's description and the argument (None, destination, verb).

    ``kind`` may be given by name (``Reading("move_to", u, "sink")``); it is stored as the domain's `Kind`."""

    kind: Kind
    description: Utterance = Utterance()
    argument: str | None = None

    def __post_init__(self):
        if isinstance(self.kind, str):
            object.__setattr__(self, "kind", _kind(self.kind))
        if not isinstance(self.kind, Kind):
            raise TaskError(f"a task kind is a Kind or its name, got {self.kind!r}")
        if not isinstance(self.description, Utterance):
            raise TaskError(f"a description is an Utterance, got {type(self.description).__name__}")
        arg, shape = self.argument, self.kind.argument
        if shape == "none" and arg is not None:
            raise TaskError(f"{self.kind} takes no argument, got {arg!r}")
        if shape == "verb" and arg not in _DOMAIN.verbs:
            raise TaskError(f"{self.kind} needs a verb (one of {', '.join(_DOMAIN.verbs)}), got {arg!r}")
        if shape == "destination" and arg is not None and not (isinstance(arg, str) and arg):
            raise TaskError(f"{self.kind}'s destination is an object name or None (unsaid), got {arg!r}")

    # -- costs -----------------------------------------------------------------------------------------------
    @property
    def cost(self) -> float:
        """The benchmark's utterance cost: the description's + 1 when an argument is said."""
        return self.description.cost + (self.argument is not None)

    @property
    def meaning_cost(self) -> float:
        """The benchmark's meaning cost in P(m | g): keys − 1 + the kind's cost (no level cost)."""
        return self.description.n_keys - 1 + self.kind.meaning_cost

    # -- expansion -------------------------------------------------------------------------------------------
    @property
    def ambiguous(self) -> bool:
        return self.description.ambiguous

    def readings(self) -> list["Reading"]:
        """The concrete readings: the description's ("clean" as not dusty / not stained, every level of the
        category word), each with this kind and argument. The first is the one `to_benchmark` gives."""
        return [Reading(self.kind, d, self.argument) for d in self.description.readings()]

    # -- the benchmark's triple ------------------------------------------------------------------------------
    def to_benchmark(self) -> list:
        """``[kind, {attribute: value}, argument]`` as in an episode file ("clean" as ``dusty: False``)."""
        return [self.kind.name, self.description.to_dict(), self.argument]

    @classmethod
    def from_benchmark(cls, triple) -> "Reading":
        """From an episode's ``utterance`` / ``_meaning`` triple ``[kind, {...}, argument]``."""
        if not (isinstance(triple, (list, tuple)) and len(triple) == 3 and isinstance(triple[0], str)
                and isinstance(triple[1], Mapping)):
            raise TaskError(f"expected [kind, {{attribute: value}}, argument], got {triple!r}")
        return cls(_kind(triple[0]), Utterance.from_dict(triple[1]), triple[2])

    def __str__(self) -> str:
        shape = self.kind.argument
        arg = ("" if shape == "none" else f" [{self.argument}]" if shape == "verb"
               else f" -> {self.argument if self.argument is not None else '(unsaid)'}")
        return f"{self.kind.name} {self.description}{arg}"
