"""What the listener needs to know of a task kind (spec section 10), from the kind's argument shape (the
domain's `task.Kind`: ``none`` bring_me, ``destination`` move_to, ``verb`` change_state) and the benchmark's
`pragmatic_reasoning/meaning.py`, `utterance.py`, `rsa_utils.py`:

* argument ``none``: meanings at every category level; the argument is never said.
* ``destination``: the sentence may leave it unsaid ("over there"), which is true of every destination; saying
  it costs 1 more.
* ``verb``: the sentence always says it (cost 1 more).

The benchmark's meaning list for a kind with an argument never holds a subclass-level description (its
`generate_reasonable_meaning` checks for the class-level one, just added, before adding the subclass one), so
`subclass_meanings` is False for them; utterances still relax a type to its subclass. The kind's meaning cost
(+2 move_to, +4 change_state) is the same for every meaning of a kind and cancels in P(m | g), which is
normalised within the kind; `meaning_cost` records it.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TaskKind:
    name: str
    meaning_cost: float  # added to every meaning's cost (cancels within the kind)
    subclass_meanings: bool  # are subclass-level descriptions meanings of this kind
    unsaid_argument: bool  # may an utterance leave the argument out ("over there")
    said_argument: bool  # may an utterance say the argument
    argument_cost: float = 1.0  # the extra cost of saying the argument


#: per argument shape: (subclass meanings, may be unsaid, may be said, cost of saying it)
SHAPES = {"none": (True, True, False, 0.0), "destination": (False, True, True, 1.0),
          "verb": (False, False, True, 1.0)}


def listener_kind(kind) -> TaskKind:
    """The listener's view of a task kind: a `TaskKind`, the domain's `task.Kind`, or a kind's name."""
    if isinstance(kind, TaskKind):
        return kind
    if isinstance(kind, str):
        from .task import task_domain
        kind = task_domain().kind(kind)
    sub, unsaid, said, cost = SHAPES[kind.argument]
    return TaskKind(kind.name, float(kind.cost), sub, unsaid, said, cost)


MOVE_TO = listener_kind("move_to")
CHANGE_STATE = listener_kind("change_state")
