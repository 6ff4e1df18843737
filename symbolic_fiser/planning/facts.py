"""The cost model's plain facts: what reaching an object takes (`Fetch`), one sub-goal's remaining work in one
world (`SubgoalCost`), and how a sub-goal says which states it asks for (`state_spec`, `has_states`)."""
from __future__ import annotations

from typing import NamedTuple

from .state_needs import StateNeed


class Fetch(NamedTuple):
    """What reaching one object takes in a world. (Named tuples, not frozen dataclasses: these are made by the
    hundred thousand, and a frozen dataclass is about five times slower to build.)"""

    name: str
    location: str | None  # None when held
    closed: frozenset[str]  # closed openable containers on its chain (receptacle, location)


class SubgoalCost(NamedTuple):
    """One sub-goal's remaining work in one world (targets already chosen for ∃y / ∃x shapes)."""

    satisfied: bool
    target: str | None  # the (chosen) target container
    target_location: str | None
    needed: tuple[str, ...]  # objects still to place
    target_closed: frozenset[str]  # closed containers to open to put into the target
    extra: int  # actions beyond pick/put/move/open (closing a box for goal 54)
    plan: int  # sequential plan estimate for this sub-goal alone (each fetch from the target's location)
    candidates: tuple[str, ...] = ()  # objects the human may fetch next for it (∃x: any of the type)
    exists_type: str | None = None  # for an unfinished ∃x sub-goal: the subject type (any one object will do)
    states: tuple[StateNeed, ...] = ()  # objects still to bring to a state (sliced, soaked, not dusty, ...)


def state_spec(sub) -> tuple[tuple, tuple, str | None]:
    """(states every subject must have, states the target must have, the concrete subject or None) of a
    sub-goal: ((state, value), ...) pairs. A sub-goal without `relation` (None) asks for states only. The one
    place that reads the goal language's state fields, so a sub-goal without them is pick-and-place."""
    return (tuple(getattr(sub, "subject_states", ()) or ()), tuple(getattr(sub, "target_states", ()) or ()),
            getattr(sub, "subject", None))


def has_states(sub) -> bool:
    """Does the sub-goal need more than v2's pick-and-place facts (states, a concrete subject, a target per
    subject)? Those sub-goals are costed by `CostModel._state_subgoal`."""
    s, t, x = state_spec(sub)
    return bool(s or t) or sub.relation is None or x is not None or bool(getattr(sub, "target_each", False))
