"""The one reading path for a request of any kind: the grammar, then the everyday reader, then "that".

`read_task(sentence, world)` reads as the default agent reads (issue #14's path, for every kind of issue #24):
`parser.parse_task` first (a templated sentence of the benchmark reads exactly); when it fails, the everyday
reader `lenient_task.read_task_leniently` (when `lenient`, the default `lenient.LENIENT_DEFAULT`); when neither
reads, a bring-me request for "that" (no constraint). A bring-me sentence reads exactly as
`listener.read_sentence` reads it (same description, same fallback), so the v2 figures do not move.

With ``world=None`` the words are checked against the domain alone (`domain_taxonomy`: every category word of
the domain at its levels; containers and destinations by name).

`task_readings(sentence, world)` is the list the listener scores: the reading's concrete readings ("clean" as
not dusty / not stained, every level a category word names), each with the kind and argument.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from ..kinds import BRING_ME
from ..world import World
from .lenient_task import LenientTask, read_task_leniently
from .parser import SentenceError, parse_task
from .task import Reading
from .utterance import Taxonomy, Utterance


@dataclass(frozen=True)
class TaskRead:
    """A sentence as read: the reading, the grammar's error (None if it read it), the everyday reader's
    account (None if it was not used or read nothing)."""

    reading: Reading
    error: str | None = None
    lenient: LenientTask | None = None

    @property
    def read_by(self) -> str:
        """'grammar' | 'everyday' | 'none' (read as "that")."""
        return "grammar" if self.error is None else "everyday" if self.lenient is not None else "none"


@lru_cache(maxsize=1)
def domain_taxonomy() -> Taxonomy:
    """The domain's category words (locations left out: a description is about movable objects)."""
    from ..logic import load_domain
    d = load_domain()
    hierarchy: dict[str, dict[str, list[str]]] = {}
    for sub, types in d.subclass_types.items():
        cls = d.subclass_class[sub]
        if cls != "LOCATION":
            hierarchy.setdefault(cls, {})[sub] = list(types)
    return Taxonomy.from_hierarchy(hierarchy)


@lru_cache(maxsize=1)
def domain_containers() -> frozenset[str]:
    """The domain's words for what holds things: its locations and receptacle types."""
    from ..logic import load_domain
    d = load_domain()
    return frozenset(set(d.locations) | {t for s, ts in d.subclass_types.items()
                                         if d.subclass_class[s] == "RECEPTACLE" for t in ts})


def parse_in_domain(sentence: str) -> Reading:
    """The grammar against the domain's words: category words by the domain's taxonomy, container and
    destination words must be the domain's (``fridge`` is not: the everyday reader reads it)."""
    reading = parse_task(sentence, None, domain_taxonomy())
    names = [reading.description.container] + ([reading.argument] if reading.kind.argument == "destination" else [])
    for name in names:
        if name is not None and name.split("#")[0] not in domain_containers():
            raise SentenceError(sentence, None, f"unknown container word {name.split('#')[0]!r}: not a location "
                                "or receptacle of the domain")
    return reading


def read_task(sentence: str, world: World | None = None, lenient: bool | None = None) -> TaskRead:
    """Read a request of any kind against `world` (None: the domain's words): grammar, everyday reader, "that"."""
    from .lenient import LENIENT_DEFAULT
    try:
        return TaskRead(parse_task(sentence, world) if world is not None else parse_in_domain(sentence))
    except SentenceError as e:
        error = str(e)
    if LENIENT_DEFAULT if lenient is None else lenient:
        got = read_task_leniently(sentence, world)
        if got is not None:
            return TaskRead(got.reading, error, got)
    return TaskRead(Reading(BRING_ME, Utterance()), error, None)


def task_readings(sentence: str, world: World | None = None, lenient: bool | None = None) -> list[Reading]:
    """The concrete readings of a request ("clean" and category levels expanded, as `Utterance.readings`)."""
    return read_task(sentence, world, lenient).reading.readings()
