"""Formula / template → goal-language text. ``parse(format(t)) == t`` for every formula the parser makes."""
from __future__ import annotations

from .formula import (AnyObject, And, Cat, Implies, Loc, Member, Not, ObjConst, ObjSlot, Or, Place, Quant, Slot,
                      SlotObj, State, Template, Value, Var)

# binding strength: higher binds tighter
_PREC = {Implies: 1, Or: 2, And: 3}
_UNARY = 4


def format_term(t) -> str:
    if isinstance(t, (Var, Loc)):
        return t.name
    if isinstance(t, ObjSlot):
        return f"{t.type}#{t.letter}"
    if isinstance(t, ObjConst):
        return t.name
    if isinstance(t, Value):
        return t.word
    if isinstance(t, SlotObj):
        return f"{format_category(t.slot)}#{t.letter}"
    raise TypeError(f"not a term: {t!r}")


def format_category(c) -> str:
    if isinstance(c, AnyObject):
        return "object"
    if isinstance(c, Cat):
        return c.name
    if isinstance(c, Slot):
        return f"[{c.subclass}]" + ("" if c.index is None else str(c.index))
    raise TypeError(f"not a category: {c!r}")


def _prec(f) -> int:
    return _PREC.get(type(f), _UNARY)


def format_formula(f, _ctx: int = 0) -> str:
    """Text of a formula, with the parentheses its precedence needs (and no more)."""
    if isinstance(f, Member):
        return f"{f.level}({format_term(f.term)}, {format_category(f.category)})"
    if isinstance(f, Place):
        return f"{f.relation}({format_term(f.subject)}, {format_term(f.target)})"
    if isinstance(f, State):
        if f.value is None:
            return f"{f.name}({format_term(f.term)})"
        return f"{f.name}({format_term(f.term)}, {format_term(f.value)})"
    if isinstance(f, Not):
        return "not " + _operand(f.body, _UNARY)
    if isinstance(f, Quant):
        return f"{f.kind} {f.var}: {format_category(f.category)}. " + _operand(f.body, _UNARY)
    if isinstance(f, And):
        return " and ".join(_operand(p, _PREC[And] + 1) for p in f.parts)
    if isinstance(f, Or):
        return " or ".join(_operand(p, _PREC[Or] + 1) for p in f.parts)
    if isinstance(f, Implies):
        # right-associative: a implies (b implies c) needs no parentheses, (a implies b) implies c does
        return _operand(f.left, _PREC[Implies] + 1) + " implies " + _operand(f.right, _PREC[Implies])
    raise TypeError(f"not a formula: {f!r}")


def _operand(f, need: int) -> str:
    text = format_formula(f)
    return f"({text})" if _prec(f) < need else text


def format_template(t: Template, indent: str = "    ") -> str:
    """A template as it is written in a templates file; a top-level conjunction gets one conjunct per line."""
    head = f'template {t.id} "{t.name}":'
    f = t.formula
    if isinstance(f, And):
        parts = [_operand(p, _PREC[And] + 1) for p in f.parts]
        body = ("\n" + indent + "and ").join(parts)
    else:
        body = format_formula(f)
    return f"{head}\n{indent}{body}\n"


def format_templates(templates, spaces=None) -> str:
    """Templates as a templates file; `spaces` (name → ids) are written first, as ``space NAME: id id ...``."""
    head = "".join(f"space {name}: {' '.join(map(str, ids))}\n" for name, ids in (spaces or {}).items())
    return (head + "\n" if head else "") + "\n".join(format_template(t) for t in templates)


def format_subgoal(s) -> str:
    """A concrete `Subgoal` in the goal language (``forall x: knife. inside(x, bucket#2)``)."""
    from .shapes import subgoal_formula
    return format_formula(subgoal_formula(s))
