"""A grounded sub-goal: one conjunct of a HandMeThat goal, and its QSVO.

The v2 shapes (spec section 4), all pick-and-place:
  forall x: type(x)=T -> rel(x, Y)                       quantifier="forall", target=Y
  exists x: type(x)=T and rel(x, Y)                      quantifier="exists", target=Y
  exists y: type(y)=B and forall x: type(x)=T -> rel(x,y) quantifier="forall", target=None, target_type=B
(`target_closed`: the target must also be closed, as in goal 54.)

The whole benchmark (spec section 10) adds, with the fields that default to the v2 values:
  * states: `subject_states` / `target_states`, sorted ``(state, value)`` pairs that must hold on every subject
    placed / on the target (``(("sliced", True),)``, ``(("dusty", False),)``); "not open" on the target stays
    `target_closed` (it is never in `target_states`);
  * a concrete subject (quantifier ``"the"``, `subject` its name, `subject_type` its type): one object or
    location, as in ``inside(candle#2, basket#0)`` (goal 0), ``exists y: bucket. inside(rag#1, y)`` (goal 6);
  * state-only sub-goals (`relation` None, `target` and `target_type` None): ``forall x: sock. not dusty(x)``
    (quantifier "forall"), ``soaked(rag#0)``, ``not stained(oven)`` (quantifier "the");
  * `target_each` (goal 5, ``forall x: T. exists y: B. rel(x, y)``): every subject in some B, each its own.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..world import World

StateLits = tuple[tuple[str, bool], ...]


def _holds(obj, lits: StateLits) -> bool:
    """Every (state, value) literal holds on `obj` (a state the object does not have counts as False)."""
    states = obj.states
    return all((states.get(name) is True) == value for name, value in lits)


def state_text(lits: StateLits) -> str:
    """``(("dusty", False), ("stained", False))`` → ``"not dusty,not stained"``."""
    return ",".join(name if value else f"not {name}" for name, value in lits)


@dataclass(frozen=True, slots=True)
class Subgoal:
    quantifier: str  # "forall" | "exists" (over the subject x) | "the" (one concrete subject: `subject`)
    subject_type: str  # T (the subject's type when it is concrete)
    relation: str | None  # "inside" | "ontop"; None: a state-only sub-goal
    target: str | None  # a location or a concrete object name; None: "some y of type B", or no target
    target_type: str | None  # the target's type (B for an existential target); None for a state-only sub-goal
    target_closed: bool = False  # the target must be closed
    subject: str | None = None  # the concrete subject (quantifier "the"), else None
    subject_states: StateLits = ()  # states every placed subject must have, sorted
    target_states: StateLits = ()  # states the target must have (besides target_closed), sorted
    target_each: bool = False  # forall x exists y: each subject in a target of type B of its own

    @property
    def qsvo(self) -> tuple[str, str, str, str]:
        """FISER's <quantifier, subject type, relation, object type>. A state-only sub-goal's relation is its
        state text and its object type is "": ``("forall", "sock", "not dusty", "")``,
        ``("the", "oven", "not stained", "")``."""
        if self.relation is None:
            return (self.quantifier, self.subject_type, state_text(self.subject_states), "")
        return (self.quantifier, self.subject_type, self.relation, self.target_type)

    @property
    def existential_target(self) -> bool:
        return self.target is None and self.relation is not None

    @property
    def state_only(self) -> bool:
        return self.relation is None

    def subjects(self, world: World) -> list[str]:
        """The objects the sub-goal is about on this world."""
        if self.subject is not None:
            return [self.subject] if self.subject in world else []
        return world.of_type(self.subject_type)

    def candidate_targets(self, world: World) -> list[str]:
        """The containers that can serve as the target on this world (none for a state-only sub-goal)."""
        if self.target is not None:
            return [self.target]
        if self.relation is None:
            return []
        return world.of_type(self.target_type)

    def _target_ok(self, world: World, target: str) -> bool:
        t = world[target]
        if self.target_closed and t.is_open:
            return False
        return not self.target_states or _holds(t, self.target_states)

    def _placed(self, world: World, x: str, target: str) -> bool:
        o = world[x]
        return o.container == target and o.relation == self.relation and \
            (not self.subject_states or _holds(o, self.subject_states))

    def satisfied_with(self, world: World, target: str) -> bool:
        if self.target_each:
            raise ValueError("a forall-exists sub-goal has a target per subject: use satisfied()")
        if self.target_closed and world[target].is_open:  # v2: checked first, whatever the subjects
            return False
        if self.target_states and not _holds(world[target], self.target_states):
            # the benchmark puts the target's states inside the quantifier: a forall over no subject holds
            return self.quantifier == "forall" and not self.subjects(world)
        subjects = self.subjects(world)
        placed = [self._placed(world, x, target) for x in subjects]
        if self.quantifier == "exists":
            return any(placed)
        if self.quantifier == "the":
            return bool(placed) and placed[0]
        return all(placed)

    def satisfied(self, world: World) -> bool:
        if self.relation is None:
            subjects = self.subjects(world)
            if self.quantifier == "the" and not subjects:
                return False
            test = (_holds(world[x], self.subject_states) for x in subjects)
            return any(test) if self.quantifier == "exists" else all(test)
        if self.target_each:
            targets = [t for t in world.of_type(self.target_type) if self._target_ok(world, t)]
            return all(any(self._placed(world, x, t) for t in targets) for x in self.subjects(world))
        return any(self.satisfied_with(world, t) for t in self.candidate_targets(world))
