"""The three instruction kinds of the whole benchmark (spec section 10) as values: what a kind's meanings and
utterances look like (the benchmark's `pragmatic_reasoning/meaning.py`, `utterance.py`, `rsa_utils.py`).

* `bring_me`: argument None; meanings at every category level.
* `move_to`: argument = a destination among the goal's targets; the sentence may leave it unsaid ("over
  there"), which is true of every destination; saying it costs 1 more.
* `change_state`: argument = the verb; the sentence always says it (cost 1 more).

The benchmark's meaning list of `move_to` and `change_state` never holds a subclass-level description (its
`generate_reasonable_meaning` checks for the class-level one, just added, before adding the subclass one), so
`subclass_meanings` is False for them; utterances still relax a type to its subclass.
The meaning cost's constant (+2 move_to, +4 change_state) is the same for every meaning of a kind and cancels
in P(m | g), which is normalised within the kind; `meaning_cost` records it.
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


BRING_ME = TaskKind("bring_me", 0.0, True, unsaid_argument=True, said_argument=False, argument_cost=0.0)
MOVE_TO = TaskKind("move_to", 2.0, False, unsaid_argument=True, said_argument=True)
CHANGE_STATE = TaskKind("change_state", 4.0, False, unsaid_argument=False, said_argument=True)

#: the kinds by name (the episode's ``_meaning[0]``)
KINDS: dict[str, TaskKind] = {k.name: k for k in (BRING_ME, MOVE_TO, CHANGE_STATE)}


def kind_of(name: "str | TaskKind") -> TaskKind:
    if isinstance(name, TaskKind):
        return name
    try:
        return KINDS[name]
    except KeyError:
        raise ValueError(f"unknown task kind {name!r} (one of {', '.join(KINDS)})") from None
