"""Goal filling (spec section 5, step 2): a goal template's slots filled on a scene, and the benchmark's
PDDL-style text of a filled goal (`_goal`, `_subgoal`).

The goal language and its templates belong to `symbolic_fiser.logic` (``load_domain``, ``ground``): `fill_goal`
samples uniformly among a template's groundings on the scene, which is the benchmark's slot-by-slot sampling (each
slot uniform over the present types, indexed slots distinct).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..logic import Domain, ground, load_domain
from ..logic.subgoal import Subgoal
from ..world import World


@dataclass(frozen=True)
class FilledGoal:
    template_id: int
    name: str
    subgoals: tuple[Subgoal, ...]

    @property
    def pddl(self) -> str:
        return goal_pddl(self.subgoals)

    def satisfied(self, world: World) -> bool:
        return all(s.satisfied(world) for s in self.subgoals)


# -- PDDL text (exactly the benchmark's spacing) ----------------------------------------------------------------
def _lits(lits, var: str) -> str:
    """The benchmark's state text (goal_sampling.get_target_state_expr): ``(sliced ?x) `` / ``(not (dusty ?x)) ``."""
    return "".join(f"({k} {var}) " if v else f"(not ({k} {var})) " for k, v in lits)


def _v2_shaped(s: Subgoal) -> bool:
    return (s.subject is None and s.relation is not None and not s.subject_states and not s.target_states
            and not s.target_each and s.quantifier in ("forall", "exists")
            and (s.target is not None or s.quantifier == "forall"))


def subgoal_pddl(s: Subgoal) -> str:
    """A grounded sub-goal in the benchmark's text (goal_sampling.py's get_expr of each shape, spacing and all)."""
    if _v2_shaped(s):
        if s.target is None:  # exists y of type B: forall x of type T: rel(x, y)
            closed = "(not (open ?y)) " if s.target_closed else ""
            return (f"(exists (?y - phyobj) (and (type-{s.target_type} ?y) (forall (?x - phyobj) "
                    f"(or (not (type-{s.subject_type} ?x)) (and ({s.relation} ?x ?y){closed})))))")
        if s.quantifier == "exists":
            return f"(exists (?x - phyobj) (and (type-{s.subject_type} ?x) ({s.relation} ?x {s.target})))"
        return f"(forall (?x - phyobj) (or (not (type-{s.subject_type} ?x)) (and ({s.relation} ?x {s.target}))))"
    x = s.subject if s.quantifier == "the" else "?x"
    xs = _lits(s.subject_states, x)
    if s.relation is None:  # state-only: x_state_x, forall_x_state_x
        if s.quantifier == "the":
            return f"(and {xs})"
        if s.quantifier == "forall":
            return f"(forall (?x - phyobj) (or (not (type-{s.subject_type} ?x)) (and {xs})))"
        return f"(exists (?x - phyobj) (and (type-{s.subject_type} ?x) {xs}))"
    y = s.target if s.target is not None else "?y"
    ys = _lits(tuple(s.target_states) + ((("open", False),) if s.target_closed else ()), y)
    rel = f"({s.relation} {x} {y}){xs}{ys}"
    if s.target_each:  # forall_x_exists_y_x_at_y
        return (f"(forall (?x - phyobj) (or (not (type-{s.subject_type} ?x)) (exists (?y - phyobj) "
                f"(and (type-{s.target_type} ?y) {rel}))))")
    if s.target is not None:
        if s.quantifier == "the":  # x_at_y
            return f"(and {rel})"
        if s.quantifier == "forall":
            return f"(forall (?x - phyobj) (or (not (type-{s.subject_type} ?x)) (and {rel})))"
        return f"(exists (?x - phyobj) (and (type-{s.subject_type} ?x) {rel}))"
    head = f"(exists (?y - phyobj) (and (type-{s.target_type} ?y) "
    if s.quantifier == "the":  # exists_y_x_at_y
        return f"{head}{rel}))"
    if s.quantifier == "forall":  # exists_y_forall_x_x_at_y
        return f"{head}(forall (?x - phyobj) (or (not (type-{s.subject_type} ?x)) (and {rel})))))"
    # exists_y_exists_x_x_at_y (the benchmark's text lacks one closing parenthesis; written balanced here)
    return f"{head}(exists (?x - phyobj) (and  (type-{s.subject_type} ?x) {rel}))))"


def goal_pddl(subgoals) -> str:
    return "(and " + "".join(subgoal_pddl(s) for s in subgoals) + ")"


class GoalNotFillable(ValueError):
    """The scene lacks what the template needs (e.g. three decoration types); resample the scene."""


@lru_cache(maxsize=1)
def _default_domain() -> Domain:
    return load_domain()


def goal_ids(domain: Domain | None = None) -> tuple[int, ...]:
    domain = domain or _default_domain()
    return tuple(t.id for t in domain.templates)


def fill_goal(template_id: int, world: World, rng: np.random.Generator, domain: Domain | None = None) -> FilledGoal:
    """A random filling of goal `template_id` on `world`: uniform over the template's groundings, which is the
    benchmark's slot-by-slot sampling. GoalNotFillable if the scene cannot host the template."""
    domain = domain or _default_domain()
    try:
        template = domain.template(template_id)
    except (KeyError, ValueError, LookupError):
        raise KeyError(f"unknown goal template {template_id}; known: {', '.join(map(str, goal_ids(domain)))}") from None
    groundings = ground(template, world)
    if not groundings:
        raise GoalNotFillable(f"goal {template_id}: the scene cannot fill its slots")
    g = groundings[int(rng.integers(len(groundings)))]
    return FilledGoal(template_id, template.name, tuple(g.subgoals))
