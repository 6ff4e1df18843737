"""Goal filling (spec section 5, step 2): a goal template's slots filled on a scene, and the benchmark's
PDDL-style text of a filled goal (`_goal`, `_subgoal`).

The goal language and its templates belong to `symbolic_fiser.logic` (``load_domain``, ``ground``): when that
package provides them, `fill_goal` samples uniformly among the template's groundings on the scene, which is the
benchmark's slot-by-slot sampling (each slot uniform over the present types, indexed slots distinct). Until then
(or for a domain without a goal file) the small table `FALLBACK_TEMPLATES` below (the 25 v2 templates of spec
section 4, as slot tuples) is used with the same sampling rule.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
def subgoal_pddl(s: Subgoal) -> str:
    if s.target is None:  # exists y of type B: forall x of type T: rel(x, y)
        closed = "(not (open ?y)) " if s.target_closed else ""
        return (f"(exists (?y - phyobj) (and (type-{s.target_type} ?y) (forall (?x - phyobj) "
                f"(or (not (type-{s.subject_type} ?x)) (and ({s.relation} ?x ?y){closed})))))")
    if s.quantifier == "exists":
        return f"(exists (?x - phyobj) (and (type-{s.subject_type} ?x) ({s.relation} ?x {s.target})))"
    return f"(forall (?x - phyobj) (or (not (type-{s.subject_type} ?x)) (and ({s.relation} ?x {s.target}))))"


def goal_pddl(subgoals) -> str:
    return "(and " + "".join(subgoal_pddl(s) for s in subgoals) + ")"


# -- the fallback template table -------------------------------------------------------------------------------
# A slot: ("sub", subclass, key) -> a type of that subclass present in the scene; same key = same type, and an
# indexed key ("0", "1", ...) differs from every other filled slot. ("loc", name) a location. ("obj", type, key)
# one concrete object of that type (distinct keys = distinct objects). ("some", type) an existential target.
# A sub-goal: (quantifier, subject slot, relation, target slot, target must be closed).
def _s(sub, key="*"):
    return ("sub", sub, key)


FALLBACK_TEMPLATES: dict[int, tuple[str, tuple]] = {
    2: ("boxing books up for storage", (("forall", _s("paper_product"), "inside", ("some", "box"), False),)),
    3: ("bringing in wood", (("forall", _s("building_materials"), "ontop", ("loc", "floor"), False),)),
    24: ("clearing the table after dinner", (
        ("forall", _s("cutlery", "0"), "inside", ("obj", "bucket", "0"), False),
        ("forall", _s("cutlery", "1"), "inside", ("obj", "bucket", "1"), False),
        ("forall", _s("flavorer"), "inside", ("some", "bucket"), False))),
    25: ("collect misplaced items", tuple(("forall", _s(c), "ontop", ("loc", "table"), False)
                                          for c in ("footwear", "decoration", "paper_product"))),
    26: ("collecting aluminum cans", (("forall", _s("drink"), "inside", ("obj", "ashcan", "0"), False),)),
    30: ("installing alarms", tuple(("exists", _s("electrical_device", "0"), "ontop", ("loc", l), False)
                                    for l in ("table", "countertop", "sofa"))),
    31: ("laying tile floors", (("forall", _s("building_materials"), "ontop", ("loc", "floor"), False),)),
    32: ("loading the dishwasher", (
        ("forall", _s("tableware", "0"), "inside", ("loc", "sink"), False),
        ("forall", _s("tableware", "1"), "inside", ("loc", "sink"), False),
        ("forall", _s("vessel"), "inside", ("loc", "sink"), False))),
    33: ("moving boxes to storage", (("forall", _s("box"), "ontop", ("loc", "floor"), False),)),
    35: ("organizing boxes in garage", (
        ("forall", _s("plaything"), "inside", ("obj", "box", "0"), False),
        ("forall", _s("cutlery"), "inside", ("obj", "box", "1"), False),
        ("forall", _s("cleansing"), "inside", ("obj", "box", "2"), False),
        ("forall", _s("box"), "ontop", ("loc", "floor"), False))),
    36: ("organizing file cabinet", (
        ("forall", _s("writing_tool"), "ontop", ("loc", "table"), False),
        ("forall", _s("paper_product"), "inside", ("loc", "cabinet"), False))),
    46: ("picking up trash", (
        ("forall", _s("paper_product"), "inside", ("some", "ashcan"), False),
        ("forall", _s("drink"), "inside", ("some", "ashcan"), False))),
    52: ("putting away Christmas decorations", tuple(
        ("forall", _s("decoration", k), "inside", ("loc", "cabinet"), False) for k in "012")),
    53: ("putting away Halloween decorations", (
        ("forall", _s("vegetable"), "inside", ("loc", "cabinet"), False),
        ("forall", _s("illumination_tool"), "inside", ("loc", "cabinet"), False),
        ("forall", _s("vessel"), "ontop", ("loc", "table"), False))),
    54: ("putting away toys", (("forall", _s("plaything"), "inside", ("some", "box"), True),)),
    55: ("putting dishes away after cleaning", (("forall", _s("tableware"), "inside", ("loc", "cabinet"), False),)),
    56: ("putting leftovers away", tuple(("forall", _s(c), "inside", ("loc", "refrigerator"), False)
                                        for c in ("prepared_food", "flavorer"))),
    57: ("putting up Christmas decorations inside", (
        ("forall", _s("illumination_tool"), "ontop", ("loc", "table"), False),
        ("forall", _s("decoration", "0"), "ontop", ("loc", "table"), False),
        ("forall", _s("decoration", "1"), "ontop", ("loc", "table"), False),
        ("forall", _s("decoration", "2"), "ontop", ("loc", "sofa"), False))),
    58: ("re-shelving library books", (("forall", _s("paper_product"), "ontop", ("loc", "shelf"), False),)),
    60: ("serving hors d'oeuvres", tuple(("forall", _s(c), "ontop", ("loc", "table"), False)
                                         for c in ("tray", "baked_food", "vegetable", "prepared_food"))),
    62: ("sorting books", tuple(("forall", _s("paper_product", k), "ontop", ("loc", "shelf"), False) for k in "01")),
    63: ("storing food", (
        ("forall", _s("prepared_food"), "inside", ("loc", "cabinet"), False),
        ("forall", _s("snack"), "inside", ("loc", "cabinet"), False),
        ("forall", _s("flavorer", "0"), "inside", ("loc", "cabinet"), False),
        ("forall", _s("flavorer", "1"), "inside", ("loc", "cabinet"), False))),
    64: ("storing the groceries", (
        ("forall", _s("vegetable", "0"), "inside", ("loc", "refrigerator"), False),
        ("forall", _s("vegetable", "1"), "inside", ("loc", "refrigerator"), False),
        ("forall", _s("fruit"), "inside", ("loc", "refrigerator"), False),
        ("forall", _s("protein"), "inside", ("loc", "refrigerator"), False))),
    65: ("thawing frozen food", tuple(("forall", _s(c), "inside", ("loc", "sink"), False)
                                      for c in ("vegetable", "fruit", "protein"))),
    66: ("throwing away leftovers", (("forall", _s("snack"), "inside", ("some", "ashcan"), False),)),
}
GOAL_IDS: tuple[int, ...] = tuple(sorted(FALLBACK_TEMPLATES))


class GoalNotFillable(ValueError):
    """The scene lacks what the template needs (e.g. three decoration types); resample the scene."""


def _fill_fallback(template_id: int, world: World, rng: np.random.Generator) -> FilledGoal:
    name, subgoals = FALLBACK_TEMPLATES[template_id]
    chosen: dict[tuple, str] = {}
    used: set[str] = set()

    def fill(slot) -> str:
        kind = slot[0]
        if kind == "loc":
            return slot[1]
        if slot in chosen:
            return chosen[slot]
        if kind == "sub":
            _, sub, key = slot
            options = sorted({world[n].type for n in world.of_subclass(sub)})
            if key != "*":
                options = [t for t in options if t not in used]
        elif kind == "obj":
            options = [n for n in world.of_type(slot[1]) if n not in used]
        else:
            raise ValueError(slot)
        if not options:
            raise GoalNotFillable(f"goal {template_id}: nothing left to fill slot {slot}")
        value = options[int(rng.integers(len(options)))]
        chosen[slot] = value
        used.add(value)
        return value

    out = []
    for quant, subj, rel, target, closed in subgoals:
        t = fill(subj)
        if target[0] == "some":
            if not world.of_type(target[1]):
                raise GoalNotFillable(f"goal {template_id}: no {target[1]} in the scene")
            out.append(Subgoal("forall", t, rel, None, target[1], closed))
        else:
            y = fill(target)
            out.append(Subgoal(quant, t, rel, y, world[y].type, closed))
    return FilledGoal(template_id, name, tuple(out))


def fill_goal(template_id: int, world: World, rng: np.random.Generator) -> FilledGoal:
    """A random filling of goal `template_id` on `world` (GoalNotFillable if the scene cannot host it)."""
    if template_id not in FALLBACK_TEMPLATES:
        raise KeyError(f"unknown goal template {template_id}; known: {', '.join(map(str, GOAL_IDS))}")
    return _fill_fallback(template_id, world, rng)
