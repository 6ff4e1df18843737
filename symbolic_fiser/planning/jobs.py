"""One (object, argument) job of a task (its kind the registry's `kinds.Kind`) and a plan for it: plain values
shared by the grounding (planning/grounding.py), the planner (planning/tasks.py) and the expert recipe."""
from __future__ import annotations

from dataclasses import dataclass

from ..kinds import Kind


@dataclass(frozen=True)
class Job:
    """One (object, argument) pair of a task: the argument is None (bring_me), the destination (move_to) or the
    verb (change_state)."""

    kind: Kind
    obj: str
    argument: str | None = None


@dataclass(frozen=True)
class TaskPlan:
    actions: list[str]
    target: str
    argument: str | None = None
    tool: str | None = None

    def __len__(self) -> int:
        return len(self.actions)
