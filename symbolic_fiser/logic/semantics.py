"""The meaning of a concrete formula on a world: `evaluate(formula, world)`.

Quantifiers range over every object of the world (locations included) that is in the quantifier's category;
``type``/``subclass``/``class`` compare the object's taxonomy; ``inside``/``ontop`` its direct container and
relation; a boolean state is true when the object has it set to True, a valued state when it has that value.
Slots have no meaning until grounding has filled them: evaluating one is a ValueError.

This is the reference semantics: `GroundedGoal.satisfied` uses the faster per-`Subgoal` check, and the tests
check on real scenes that the two agree.
"""
from __future__ import annotations

from typing import Mapping

from ..world import World
from .formula import (AnyObject, And, Cat, Implies, Loc, Member, Not, ObjConst, ObjSlot, Or, Place, Quant, Slot,
                      State, Var)


def _name(term, env: Mapping[str, str]) -> str:
    if isinstance(term, Var):
        return env[term.name]
    if isinstance(term, (Loc, ObjConst)):
        return term.name
    raise ValueError(f"cannot evaluate an unfilled slot {term!r}")


def _in_category(obj, cat) -> bool:
    if isinstance(cat, AnyObject):
        return True
    if isinstance(cat, Cat):
        return {"type": obj.type, "subclass": obj.subclass, "class": obj.cls}[cat.level] == cat.name
    raise ValueError(f"cannot evaluate an unfilled slot {cat!r}")


def evaluate(f, world: World, env: Mapping[str, str] | None = None) -> bool:
    env = {} if env is None else env
    if isinstance(f, And):
        return all(evaluate(p, world, env) for p in f.parts)
    if isinstance(f, Or):
        return any(evaluate(p, world, env) for p in f.parts)
    if isinstance(f, Not):
        return not evaluate(f.body, world, env)
    if isinstance(f, Implies):
        return (not evaluate(f.left, world, env)) or evaluate(f.right, world, env)
    if isinstance(f, Quant):
        members = (o.name for o in world if _in_category(o, f.category))
        test = (evaluate(f.body, world, {**env, f.var: m}) for m in members)
        return all(test) if f.kind == "forall" else any(test)
    if isinstance(f, Member):
        obj = world.get(_name(f.term, env))
        return obj is not None and _in_category(obj, f.category)
    if isinstance(f, Place):
        obj = world.get(_name(f.subject, env))
        return obj is not None and obj.container == _name(f.target, env) and obj.relation == f.relation
    if isinstance(f, State):
        obj = world.get(_name(f.term, env))
        if obj is None:
            return False
        value = obj.states.get(f.name)
        return value is True if f.value is None else value == f.value.word
    if isinstance(f, (Slot, ObjSlot)):  # pragma: no cover - not formulas
        raise ValueError(f"cannot evaluate an unfilled slot {f!r}")
    raise TypeError(f"not a formula: {f!r}")
