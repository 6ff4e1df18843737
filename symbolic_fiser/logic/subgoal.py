"""A grounded pick-and-place sub-goal: the shape every HandMeThat sub-goal has, and its QSVO.

Three shapes occur (spec section 4):
  forall x: type(x)=T -> rel(x, Y)                       quantifier="forall", target=Y
  exists x: type(x)=T and rel(x, Y)                      quantifier="exists", target=Y
  exists y: type(y)=B and forall x: type(x)=T -> rel(x,y) quantifier="forall", target=None, target_type=B
(`target_closed`: y must also be closed, as in goal 54.)
"""
from __future__ import annotations

from dataclasses import dataclass

from ..world import World


@dataclass(frozen=True, slots=True)
class Subgoal:
    quantifier: str  # "forall" | "exists"  (over the subject x)
    subject_type: str  # T
    relation: str  # "inside" | "ontop"
    target: str | None  # a location or a concrete object name; None when the target is "some y of type B"
    target_type: str  # the target's type (B for an existential target)
    target_closed: bool = False  # the (existential) target must be closed

    @property
    def qsvo(self) -> tuple[str, str, str, str]:
        """FISER's <quantifier, subject type, relation, object type>."""
        return (self.quantifier, self.subject_type, self.relation, self.target_type)

    @property
    def existential_target(self) -> bool:
        return self.target is None

    def candidate_targets(self, world: World) -> list[str]:
        """The containers that can serve as the target on this world."""
        if self.target is not None:
            return [self.target]
        return world.of_type(self.target_type)

    def satisfied_with(self, world: World, target: str) -> bool:
        if self.target_closed and world[target].is_open:
            return False
        subjects = world.of_type(self.subject_type)
        placed = [world[x].container == target and world[x].relation == self.relation for x in subjects]
        if self.quantifier == "exists":
            return any(placed)
        return all(placed)

    def satisfied(self, world: World) -> bool:
        return any(self.satisfied_with(world, t) for t in self.candidate_targets(world))
