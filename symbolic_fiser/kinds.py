"""The task kinds of the benchmark (spec section 10): one registry, the domain's data (``tasks.json``, ``kinds``).

A task kind is a value, a `Kind`: its name (what an episode file writes, ``bring_me``, ``move_to``,
``change_state``), what its argument is (``none``; ``destination``, a location or receptacle name; ``verb``, a
change_state verb) and the benchmark's speaker model of it, which the language's listener and the episode
generator share:

* `meaning_cost`: what the kind adds to a meaning's cost in P(m | g) (+2 move_to, +4 change_state);
* `subclass_meanings`: whether the kind's meanings have the category at the subclass level (bring_me only);
* `argument_cost`: what saying the argument adds to an utterance's cost;
* `unsaid_argument`: whether an utterance may leave the argument out (move_to: "put it over there").

Every layer takes its kinds from here (`KINDS`, `kind_of`) and hangs its own data off a kind in its own layer:
the engine's goal test (`tasks.py`), the planner's jobs (`planning/jobs.py`), the language's verbs
(`language/task.py`), the generator's robot operators (`generation/kinds.py`). The registry reads the default
domain's ``tasks.json`` once, so a kind is one object: ``kind is MOVE_TO`` and ``kind == MOVE_TO`` agree.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

FILE = "tasks.json"
#: what a kind's argument is
ARGUMENTS = ("none", "destination", "verb")


class KindError(ValueError):
    """An unknown kind's name, or a tasks file whose kinds cannot be read."""


@dataclass(frozen=True)
class Kind:
    name: str
    argument: str  # "none" | "destination" | "verb"
    meaning_cost: float  # added to every meaning's cost in P(m | g) (cancels within the kind)
    subclass_meanings: bool  # are subclass-level descriptions meanings of this kind
    argument_cost: float  # the extra utterance cost of saying the argument
    unsaid_argument: bool  # may an utterance leave the argument out ("over there")

    @property
    def has_argument(self) -> bool:
        """The kind takes an argument, which an utterance may say."""
        return self.argument != "none"

    def __str__(self) -> str:
        return self.name


def _field(path, raw: dict, where: str, key: str):
    if key not in raw:
        raise KindError(f"{path}: field {where}.{key!r}: missing")
    return raw[key]


@lru_cache(maxsize=1)
def _registry() -> dict[str, Kind]:
    from .logic.domain import default_domain_path
    path = Path(default_domain_path()) / FILE
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise KindError(f"{path}: cannot read the task kinds: {e}") from None
    kinds: dict[str, Kind] = {}
    for name, k in _field(path, raw, "", "kinds").items():
        where = f"kinds.{name}"
        arg = _field(path, k, where, "argument")
        if arg not in ARGUMENTS:
            raise KindError(f"{path}: field {where}.argument: expected one of {', '.join(ARGUMENTS)}, got {arg!r}")
        kinds[name] = Kind(name, arg, _field(path, k, where, "cost"), bool(_field(path, k, where, "subclass_meanings")),
                           _field(path, k, where, "argument_cost"), bool(_field(path, k, where, "unsaid_argument")))
    for name in ("bring_me", "move_to", "change_state"):
        if name not in kinds:
            raise KindError(f"{path}: field kinds.{name}: missing")
    return kinds


def kind_of(value: Kind | str) -> Kind:
    """The registry's kind of a name (or the kind itself). Raises KindError for a name it does not know."""
    if isinstance(value, Kind):
        return value
    kinds = _registry()
    try:
        return kinds[value]
    except (KeyError, TypeError):
        raise KindError(f"unknown task kind {value!r} (one of {', '.join(kinds)})") from None


#: every kind, in the registry's order (bring_me, move_to, change_state)
KINDS: tuple[Kind, ...] = tuple(_registry().values())
KIND_NAMES: tuple[str, ...] = tuple(k.name for k in KINDS)
BRING_ME = kind_of("bring_me")
MOVE_TO = kind_of("move_to")
CHANGE_STATE = kind_of("change_state")
