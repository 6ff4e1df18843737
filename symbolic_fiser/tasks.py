"""The engine's goal test of each task kind (spec section 4; the benchmark's `get_meaning_goal`).

A task kind is a value of the one registry (`kinds.Kind`); what the engine hangs off it is its goal test, a type
here (`GOAL_TESTS`). `task_for(meaning, meant_pairs)` builds, once per episode, one of

* `BringMe`: the human holds any object of A(m);
* `MoveTo`: any object of A(m) is inside or on top of the destination (`argument`);
* `ChangeState`: any object of A(m) has the states the verb asks for (`argument`; the table is the domain's
  ``task_states.txt``: "slice" → sliced, "clean" → neither stained nor dusty).

Each has `kind` (the registry's `Kind`), `argument` (None, the destination or the verb), `meant` (A(m), the
success set, in the file's order) and `achieved(state)`, read on any state with the engine's three questions
(`engine.State`): ``human`` (what the human holds), ``where(o)`` ((relation, container) or None) and ``has(o,
state)`` (a boolean state of the planning state). Callers ask a task what it can do, never which string it is.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import ClassVar, Iterable, Mapping, Protocol, Sequence

from .kinds import BRING_ME, CHANGE_STATE, KIND_NAMES, MOVE_TO, Kind, kind_of


class TaskError(ValueError):
    """A meaning that names no task kind, or a verb with no goal states."""


class GoalState(Protocol):
    human: Sequence[str]

    def where(self, o: str) -> tuple[str, str] | None: ...

    def has(self, o: str, state: str) -> bool: ...


@dataclass(frozen=True)
class Task:
    """What every task kind has: the success set and its argument."""

    kind: ClassVar[Kind]
    meant: tuple[str, ...]
    argument: str | None = None

    @property
    def has_destination(self) -> bool:
        """The argument is where the object goes (the human's answer to "where do you want to place it")."""
        return self.kind.argument == "destination"

    @property
    def success_set(self) -> frozenset[str]:
        return frozenset(self.meant)

    def achieved(self, state: GoalState) -> bool:  # pragma: no cover - every kind overrides it
        raise NotImplementedError

    def pairs(self) -> tuple[tuple[str, str | None], ...]:
        """A(m) as (object, argument) pairs, as `GroundTruth.meant_pairs` holds them."""
        return tuple((o, self.argument) for o in self.meant)


@dataclass(frozen=True)
class BringMe(Task):
    kind: ClassVar[Kind] = BRING_ME

    def achieved(self, state: GoalState) -> bool:
        return not self.success_set.isdisjoint(state.human)


@dataclass(frozen=True)
class MoveTo(Task):
    kind: ClassVar[Kind] = MOVE_TO

    def achieved(self, state: GoalState) -> bool:
        places = (("inside", self.argument), ("ontop", self.argument))
        return any(state.where(o) in places for o in self.meant)


@dataclass(frozen=True)
class ChangeState(Task):
    """`wanted`: the (state, value) pairs the verb asks for, every one of them on the same object."""

    kind: ClassVar[Kind] = CHANGE_STATE
    wanted: tuple[tuple[str, bool], ...] = ()

    def achieved(self, state: GoalState) -> bool:
        return any(all(state.has(o, s) == v for s, v in self.wanted) for o in self.meant)


#: the engine's goal test of each kind
GOAL_TESTS: dict[Kind, type[Task]] = {k.kind: k for k in (BringMe, MoveTo, ChangeState)}


def destination(meaning) -> str | None:
    """Where the meant task puts its object (a `MoveTo`'s argument), None for the other kinds (and for a meaning
    that names no kind)."""
    named = isinstance(meaning, (list, tuple)) and meaning and meaning[0] in KIND_NAMES
    if not named or kind_of(meaning[0]).argument != "destination" or len(meaning) < 3:
        return None
    return meaning[2]


def task_states(path: str | Path | None = None) -> Mapping[str, tuple[tuple[str, bool], ...]]:
    """The domain's verb → wanted states table (``task_states.txt``)."""
    return _read_task_states(str(path) if path is not None else str(_domain_file("task_states.txt")))


def _domain_file(name: str) -> Path:
    from .logic.domain import default_domain_path
    return default_domain_path() / name


@lru_cache(maxsize=4)
def _read_task_states(path: str) -> Mapping[str, tuple[tuple[str, bool], ...]]:
    table: dict[str, tuple[tuple[str, bool], ...]] = {}
    for i, line in enumerate(Path(path).read_text().splitlines(), 1):
        words = line.split("#", 1)[0].split()
        if not words:
            continue
        if len(words) < 2:
            raise TaskError(f"{path}:{i}:1: expected: verb state [state ...] (-state: must be false)")
        table[words[0]] = tuple((w.lstrip("-"), not w.startswith("-")) for w in words[1:])
    return table


def task_for(meaning, meant: Iterable[str] | Iterable[tuple[str, str | None]], states=None) -> Task:
    """The task of an episode's `_meaning` ([kind, {attr: value}, argument]) and A(m) (names, or
    `GroundTruth.meant_pairs`). Raises TaskError for a kind or verb it does not know."""
    if not (isinstance(meaning, (list, tuple)) and meaning and meaning[0] in KIND_NAMES):
        raise TaskError(f"task {meaning[:1]!r}: expected one of {sorted(KIND_NAMES)}")
    kind = GOAL_TESTS[kind_of(meaning[0])]
    argument = meaning[2] if len(meaning) > 2 else None
    names = tuple(m[0] if isinstance(m, (list, tuple)) else m for m in meant)
    if kind is BringMe:
        return BringMe(names, None)
    if argument is None:
        raise TaskError(f"task {meaning[0]!r} without its argument (a destination or a verb)")
    if kind is MoveTo:
        return MoveTo(names, argument)
    table = task_states() if states is None else states
    if argument not in table:
        raise TaskError(f"task {meaning[0]!r} with verb {argument!r}: expected a verb of {sorted(table)}")
    return ChangeState(names, argument, table[argument])


def task_of(truth) -> Task:
    """The task of an episode's `GroundTruth`."""
    return task_for(truth.meaning, truth.meant_pairs or truth.meant)
