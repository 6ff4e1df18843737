"""Grounding of templates beyond pick-and-place (states, concrete subjects, forall-exists, object slots of a
slot's type): a plain backtracking over the template's slots, one `GroundedGoal` per distinct set of sub-goals.

The slot rules are grounding.py's, with two more slot kinds:
  * ``[S]*`` (a free slot): one type of S present in the scene that need not differ from the other slots of S;
  * ``[S]k#a`` (an object slot of a slot's type): one object of the type that fills ``[S]k``.
Every object slot (``T#a`` and ``[S]k#a``) takes an object no other object slot takes.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from ..world import World
from .formula import Loc, ObjConst, ObjSlot, Slot, SlotObj, Template
from .shapes import Pattern, subgoal_patterns
from .subgoal import Subgoal


@dataclass(frozen=True)
class _Var:
    kind: str  # "S" a type slot, "O" an object slot of a type, "SO" an object slot of a type slot
    key: tuple
    label: str
    subclass: str | None = None  # S
    type: str | None = None  # O
    slot_var: int | None = None  # SO: the index of its type slot's variable


@dataclass(frozen=True)
class _GeneralPlan:
    patterns: tuple[Pattern, ...]
    variables: tuple[_Var, ...]
    refs: tuple[tuple, ...]  # per pattern: (subject ref, target ref, target-type ref), each a var index or a value


def _slot_key(slot: Slot, private) -> tuple:
    index = slot.index if slot.index is not None else ("_",) + private
    return ("S", slot.subclass, index)


@lru_cache(maxsize=256)
def _general_plan(template: Template) -> _GeneralPlan:
    patterns = subgoal_patterns(template.formula, source=template.source)
    variables: list[_Var] = []
    keys: dict[tuple, int] = {}

    def var(v: _Var) -> int:
        if v.key not in keys:
            keys[v.key] = len(variables)
            variables.append(v)
        return keys[v.key]

    def slot_var(slot: Slot, private) -> int:
        key = _slot_key(slot, private)
        label = f"[{slot.subclass}]" + ("" if slot.index is None else str(slot.index))
        return var(_Var("S", key, label, subclass=slot.subclass))

    def ref(x, private):
        if isinstance(x, Slot):
            return ("var", slot_var(x, private))
        if isinstance(x, ObjSlot):
            return ("var", var(_Var("O", ("O", x.type, x.letter), f"{x.type}#{x.letter}", type=x.type)))
        if isinstance(x, SlotObj):
            sv = slot_var(x.slot, private)
            return ("var", var(_Var("SO", ("SO", sv, x.letter), f"{variables[sv].label}#{x.letter}", slot_var=sv)))
        if isinstance(x, (Loc, ObjConst)):
            return ("value", x.name)
        return ("value", x)  # a type name, or None

    refs = []
    for k, p in enumerate(patterns):
        refs.append((ref(p.subject, (k, "subject")), ref(p.target, (k, "target")),
                     ref(p.target_type, (k, "target_type"))))
    # type slots first, then object slots, then object slots of type slots (their candidates need the type)
    order = sorted(range(len(variables)), key=lambda i: ("S", "O", "SO").index(variables[i].kind))
    remap = {old: new for new, old in enumerate(order)}
    variables = [variables[i] for i in order]
    variables = [_Var(v.kind, v.key, v.label, v.subclass, v.type, remap[v.slot_var]) if v.kind == "SO" else v
                 for v in variables]
    refs = [tuple(("var", remap[r[1]]) if r[0] == "var" else r for r in rs) for rs in refs]
    return _GeneralPlan(tuple(patterns), tuple(variables), tuple(refs))


def _type_of(name: str) -> str:
    return name.partition("#")[0]


def _name_order(name: str):
    base, _, k = name.partition("#")
    return (base, int(k) if k.isdigit() else -1, name)


def _assignments(variables, world: World, subclass_types, present):
    """Every filling of the variables that respects the slot rules, as tuples of values."""
    n = len(variables)
    values: list = [None] * n
    used_objects: set = set()
    type_candidates = [[t for t in subclass_types.get(v.subclass, ()) if t in present] if v.kind == "S" else None
                       for v in variables]
    object_candidates = {}

    def objects_of(t):
        if t not in object_candidates:
            object_candidates[t] = sorted(world.of_type(t), key=_name_order)
        return object_candidates[t]

    def rec(i):
        if i == n:
            yield tuple(values)
            return
        v = variables[i]
        if v.kind == "S":
            for t in type_candidates[i]:
                # same subclass, different index: different types (a free slot "*" differs from nothing)
                if v.key[2] != "*" and any(variables[j].kind == "S" and variables[j].subclass == v.subclass
                                           and variables[j].key[2] != "*" and values[j] == t for j in range(i)):
                    continue
                values[i] = t
                yield from rec(i + 1)
            return
        t = v.type if v.kind == "O" else values[v.slot_var]
        for o in objects_of(t):
            if o in used_objects:
                continue
            used_objects.add(o)
            values[i] = o
            yield from rec(i + 1)
            used_objects.discard(o)

    yield from rec(0)


def _value(r, values):
    return values[r[1]] if r[0] == "var" else r[1]


def ground_general(template: Template, world: World, subclass_types) -> list:
    from .grounding import _make_goal, subgoal_key
    plan = _general_plan(template)
    present = world.types_present()
    labels = tuple(v.label for v in plan.variables)
    out: dict = {}
    made: dict = {}
    prefix = f"{template.id}: "
    for values in _assignments(plan.variables, world, subclass_types, present):
        sgs = []
        ok = True
        for p, (sr, tr, ttr) in zip(plan.patterns, plan.refs):
            subject = _value(sr, values)
            target = _value(tr, values)
            ttype = _value(ttr, values)
            if target is not None:
                ttype = _type_of(target)
            if p.relation is not None and target is None and ttype not in present:
                ok = False  # an existential target with none in the scene: never met
                break
            if p.quantifier == "the":
                sub_name, stype = subject, _type_of(subject)
                if sub_name not in world:
                    ok = False
                    break
            else:
                sub_name, stype = None, subject
                if p.quantifier == "exists" and stype not in present:
                    ok = False
                    break
            k = (p.quantifier, stype, p.relation, target, ttype, p.target_closed, sub_name, p.subject_states,
                 p.target_states, p.target_each)
            got = made.get(k)
            if got is None:
                sg = Subgoal(*k)
                got = made[k] = (sg, subgoal_key(sg))
            sgs.append(got)
        if not ok:
            continue
        key = prefix + " & ".join(sorted(g[1] for g in sgs))
        if key not in out:
            out[key] = _make_goal(template.id, template.name, tuple(g[0] for g in sgs), key, labels, values)
    return list(out.values())
