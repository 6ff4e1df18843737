"""A tiny STRIPS representation, pyperplan-style: facts are tuples, a state is a frozenset of facts.

`Operator` has a name (here: the benchmark's action text), preconditions, add and delete lists; a `Task` has an
initial state, goal facts and the grounded operators. Search functions (planning/bfs.py) only see a `Task`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

Fact = tuple
State = frozenset


@dataclass(frozen=True, slots=True)
class Operator:
    name: str
    preconditions: frozenset
    add_effects: frozenset = frozenset()
    del_effects: frozenset = frozenset()

    def applicable(self, state: State) -> bool:
        return self.preconditions <= state

    def apply(self, state: State) -> State:
        return (state - self.del_effects) | self.add_effects

    def __str__(self) -> str:
        return self.name


@dataclass(frozen=True)
class Task:
    name: str
    initial_state: State
    goals: frozenset
    operators: tuple[Operator, ...]

    def goal_reached(self, state: State) -> bool:
        return self.goals <= state

    def successors(self, state: State) -> Iterator[tuple[Operator, State]]:
        """Applicable operators in their fixed order (which makes search deterministic) and their results."""
        for op in self.operators:
            if op.preconditions <= state:
                yield op, op.apply(state)
