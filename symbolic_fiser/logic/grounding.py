"""Grounding: every way to fill a template's slots on one scene, as `GroundedGoal`s of concrete `Subgoal`s.

Slot rules (spec section 4):
  * a subclass slot ``[S]k`` takes one type of subclass S of which the scene has at least one object;
    slots with the same S and the same k take the same type, different k (an unindexed slot counts as its own k)
    different types;
  * a concrete-object slot ``T#a`` takes one object of type T of the scene; different letters, different objects;
  * locations and literal types stay as written.
A grounding whose goal cannot be met on the scene at all is left out: an existential target type (``exists y:
box``) or an existential subject type with no object in the scene. Two fillings that give the same set of
sub-goals are one goal (conjunction is unordered): `GroundedGoal.key` is the template id plus the sorted
sub-goals, and `ground` returns each key once, in a fixed order (slot candidates in taxonomy / name order).

Ground from what the agent sees: the current world or ``observation.initial_world`` (the same objects, so the
same slot candidates). Never from ground truth.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Iterable, Mapping

from ..world import World
from .formula import Loc, ObjConst, ObjSlot, Slot, Template
from .shapes import Pattern, subgoal_patterns
from .subgoal import Subgoal


def subgoal_key(s: Subgoal) -> str:
    target = s.target if s.target is not None else "some " + s.target_type
    return f"{s.quantifier} {s.subject_type} {s.relation} {target}{' closed' if s.target_closed else ''}"


def goal_key(template_id: int | None, subgoals: Iterable[Subgoal]) -> str:
    body = " & ".join(sorted(subgoal_key(s) for s in subgoals))
    return body if template_id is None else f"{template_id}: {body}"


@dataclass(frozen=True)
class GroundedGoal:
    template_id: int
    name: str
    subgoals: tuple[Subgoal, ...]
    key: str
    bindings: tuple[tuple[str, str], ...] = field(default=(), compare=False)  # slot text -> what filled it

    def satisfied(self, world: World) -> bool:
        return all(s.satisfied(world) for s in self.subgoals)

    def unsatisfied_subgoals(self, world: World) -> tuple[Subgoal, ...]:
        return tuple(s for s in self.subgoals if not s.satisfied(world))

    @property
    def qsvos(self) -> tuple[tuple[str, str, str, str], ...]:
        return tuple(s.qsvo for s in self.subgoals)

    @property
    def subgoal_set(self) -> frozenset[Subgoal]:
        return frozenset(self.subgoals)

    def text(self) -> str:
        """The grounded goal in the goal language (one conjunct per sub-goal)."""
        from .printer import format_subgoal
        return " and ".join(format_subgoal(s) for s in self.subgoals)


# -- per-template plan (cached: templates are immutable) -----------------------------------------------------
@dataclass(frozen=True)
class _Plan:
    patterns: tuple[Pattern, ...]
    variables: tuple[tuple, ...]  # ("S", subclass, k) | ("O", type, letter), in first-use order
    groups: tuple[tuple[int, ...], ...]  # indexes into variables that must all differ (one group per S / per T)
    symmetric: tuple[bool, ...]  # per group: its variables are interchangeable (fill with combinations)
    labels: tuple[str, ...]
    subj_var: tuple[int | None, ...]  # per pattern: the variable filling its subject (None: a literal type)
    tgt_var: tuple[int | None, ...]  # per pattern: the variable filling its target (None: not an object slot)


def _const_target(p: Pattern) -> tuple[str | None, str | None]:
    if isinstance(p.target, Loc):
        return p.target.name, p.target.name
    if isinstance(p.target, ObjConst):
        return p.target.name, p.target.type
    if isinstance(p.target, ObjSlot):
        return None, p.target.type
    return None, p.target_type


@lru_cache(maxsize=256)
def _plan(template: Template) -> _Plan:
    patterns = subgoal_patterns(template.formula, source=template.source)
    variables: list[tuple] = []
    subj_var: list[int | None] = []
    tgt_var: list[int | None] = []

    def var(v: tuple) -> int:
        if v not in variables:
            variables.append(v)
        return variables.index(v)

    for k, p in enumerate(patterns):
        if isinstance(p.subject, Slot):  # an unindexed slot is a slot of its own: give it a private index
            idx = p.subject.index if p.subject.index is not None else ("_", k)
            subj_var.append(var(("S", p.subject.subclass, idx)))
        else:
            subj_var.append(None)
        tgt_var.append(var(("O", p.target.type, p.target.letter)) if isinstance(p.target, ObjSlot) else None)
    groups: dict[tuple, list[int]] = {}
    for i, v in enumerate(variables):
        groups.setdefault(v[:2], []).append(i)

    def shape(swap: dict[int, int]):
        """The multiset of patterns with variables renamed by `swap` (to test interchangeability)."""
        out = []
        for k, p in enumerate(patterns):
            sv = swap.get(subj_var[k], subj_var[k])
            tv = swap.get(tgt_var[k], tgt_var[k])
            out.append(repr((p.quantifier, sv if sv is not None else p.subject, p.relation,
                             tv if tv is not None else _const_target(p), p.target_closed)))
        return sorted(out)

    base = shape({})
    symmetric = tuple(all(shape({i: j, j: i}) == base for i, j in itertools.combinations(g, 2))
                      for g in groups.values())
    labels = tuple(f"[{v[1]}]{'' if isinstance(v[2], tuple) else v[2]}" if v[0] == "S" else f"{v[1]}#{v[2]}"
                   for v in variables)
    return _Plan(patterns, tuple(variables), tuple(tuple(g) for g in groups.values()), symmetric, labels,
                 tuple(subj_var), tuple(tgt_var))


def _assignments(plan: _Plan, candidates: list[list[str]]):
    """Every filling of the variables that respects the all-different groups (interchangeable variables are
    filled with combinations, not permutations: the goals would be the same)."""
    per_group = []
    for g, sym in zip(plan.groups, plan.symmetric):
        pick = itertools.combinations if sym else itertools.permutations
        per_group.append((g, list(pick(candidates[g[0]], len(g)))))
    n = len(plan.variables)
    if len(per_group) == 1:
        g, choices = per_group[0]
        if g == tuple(range(n)):
            yield from choices
            return
    for combo in itertools.product(*(choices for _, choices in per_group)):
        values = [None] * n
        for (g, _), chosen in zip(per_group, combo):
            for i, val in zip(g, chosen):
                values[i] = val
        yield values


def ground(template: Template, world: World, domain=None) -> list[GroundedGoal]:
    """Every grounded goal of `template` on `world` that obeys the slot rules, each once.

    `domain` gives the subclass → types table (taxonomy order); without it the scene's own objects say which
    types belong to a subclass (the two agree on HandMeThat scenes)."""
    plan = _plan(template)
    present = world.types_present()
    if domain is not None:
        subclass_types = domain.subclass_types
    else:
        subclass_types = {}
        for o in world:
            types = subclass_types.setdefault(o.subclass, [])
            if o.type not in types:
                types.append(o.type)
    # a goal that can never be met on this scene: an existential over an absent type
    for p in plan.patterns:
        if p.target is None and p.target_type not in present:
            return []
        if p.quantifier == "exists" and isinstance(p.subject, str) and p.subject not in present:
            return []
    candidates: list[list[str]] = []
    for v in plan.variables:
        if v[0] == "S":
            candidates.append([t for t in subclass_types.get(v[1], ()) if t in present])
        else:
            candidates.append(sorted(world.of_type(v[1]), key=_name_order))
    steps = [(k, p, plan.subj_var[k], plan.tgt_var[k], p.subject, *_const_target(p))
             for k, p in enumerate(plan.patterns)]
    prefix = f"{template.id}: "
    cache: dict[tuple, tuple[Subgoal, str]] = {}
    out: dict[str, GroundedGoal] = {}
    tid, tname, labels = template.id, template.name, plan.labels
    for values in _assignments(plan, candidates):
        subgoals = []
        keys = []
        for k, p, sv, tv, csubj, ctarget, ttype in steps:
            subject = values[sv] if sv is not None else csubj
            target = values[tv] if tv is not None else ctarget
            ck = (k, subject, target)
            entry = cache.get(ck)
            if entry is None:
                sg = Subgoal(p.quantifier, subject, p.relation, target, ttype, p.target_closed)
                entry = cache[ck] = (sg, subgoal_key(sg))
            subgoals.append(entry[0])
            keys.append(entry[1])
        keys.sort()
        key = prefix + " & ".join(keys)
        if key not in out:
            out[key] = GroundedGoal(tid, tname, tuple(subgoals), key, tuple(zip(labels, values)))
    return list(out.values())


def ground_all(domain, world: World, *, exclude_satisfied: bool = False) -> list[GroundedGoal]:
    """All groundings of every template of `domain` on `world` (template order, then `ground`'s order).

    With ``exclude_satisfied`` goals already met on `world` are left out: pass the initial world (a goal met before
    the human acted gives the human nothing to do, so it cannot be the human's goal)."""
    goals: list[GroundedGoal] = []
    for t in domain.templates:
        gs = ground(t, world, domain)
        if exclude_satisfied:
            gs = [g for g in gs if not g.satisfied(world)]
        goals.extend(gs)
    return goals


def _name_order(name: str):
    base, _, k = name.partition("#")
    return (base, int(k) if k.isdigit() else -1, name)
