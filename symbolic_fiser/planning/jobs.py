"""The task kinds of the whole benchmark, one (object, argument) job of a task, and a plan for it: plain values
shared by the grounding (planning/grounding.py), the planner (planning/tasks.py) and the expert recipe."""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class TaskKind(Enum):
    BRING_ME = "bring_me"
    MOVE_TO = "move_to"
    CHANGE_STATE = "change_state"

    @classmethod
    def of(cls, value: "TaskKind | str") -> "TaskKind":
        if isinstance(value, TaskKind):
            return value
        try:
            return cls(value)
        except ValueError:
            raise ValueError(f"unknown task kind {value!r}; known: {', '.join(k.value for k in cls)}") from None


@dataclass(frozen=True)
class Job:
    """One (object, argument) pair of a task: the argument is None (bring_me), the destination (move_to) or the
    verb (change_state)."""

    kind: TaskKind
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
