"""Recognising pick-and-place sub-goals in a formula.

Every HandMeThat goal is a conjunction of sub-goals of three shapes (spec section 4). `subgoal_patterns` maps a
formula (a template's, with slots, or a benchmark goal's, fully concrete) onto a tuple of `Pattern`s, one per
conjunct; a conjunct of another shape is a `GoalSyntaxError` at its position. Accepted spellings of each shape:

  forall x: T. rel(x, Y)          forall x: object. (type(x, T) implies rel(x, Y))   (or: not type(x,T) or ...)
  exists x: T. rel(x, Y)          exists x: object. (type(x, T) and rel(x, Y))
  exists y: B. forall x: T. rel(x, y)      optionally with "not open(y)" beside the forall or inside its body

T is a type or a [subclass] slot; Y a location, a concrete-object slot (bucket#a) or a concrete object (bucket#0);
B a type. Conjunctions may be nested (the benchmark's ``(and (and ...))``).
"""
from __future__ import annotations

from dataclasses import dataclass

from .errors import GoalSyntaxError
from .formula import (AnyObject, And, Cat, Implies, Loc, Member, Not, ObjConst, ObjSlot, Or, Place, Quant, Slot,
                      State, Var, walk)

SubjectRef = Slot | str  # a slot or a concrete type
TargetRef = Loc | ObjSlot | ObjConst | None


@dataclass(frozen=True)
class Pattern:
    """One sub-goal before (or after) slot filling."""
    quantifier: str  # forall | exists
    subject: SubjectRef
    relation: str
    target: TargetRef  # None: some object of target_type (existential target)
    target_type: str | None  # the type of an existential target
    target_closed: bool = False


EXPECTED = ("forall x: T. inside|ontop(x, Y)", "exists x: T. inside|ontop(x, Y)",
            "exists y: B. forall x: T. inside|ontop(x, y)")


def conjuncts(f):
    if isinstance(f, And):
        for p in f.parts:
            yield from conjuncts(p)
    else:
        yield f


def _subject_of(var: str, cat, guard) -> SubjectRef | None:
    """The subject category of ``Q var: cat`` with an optional membership guard: a type name or a slot."""
    if guard is not None:
        if not isinstance(cat, AnyObject):
            return None
        if not (isinstance(guard, Member) and guard.level == "type" and guard.term == Var(var)):
            return None
        cat = guard.category
    if isinstance(cat, Slot):
        return cat
    if isinstance(cat, Cat) and cat.level == "type":
        return cat.name
    return None


def _is_place(f, var: str) -> bool:
    return isinstance(f, Place) and f.subject == Var(var) and not isinstance(f.target, Var)


def _is_not_open(f, var: str) -> bool:
    return (isinstance(f, Not) and isinstance(f.body, State) and f.body.name == "open" and f.body.value is None
            and f.body.term == Var(var))


def _split_guard(kind: str, body):
    """(guard, rest) of a quantifier body: the membership test and the remaining formula."""
    if kind == "forall":
        if isinstance(body, Implies):
            return body.left, body.right
        if isinstance(body, Or) and len(body.parts) == 2 and isinstance(body.parts[0], Not):
            return body.parts[0].body, body.parts[1]
    else:
        if isinstance(body, And) and len(body.parts) >= 2:
            rest = body.parts[1:]
            return body.parts[0], rest[0] if len(rest) == 1 else And(tuple(rest))
    return None, body


def _single(f):
    """A one-part conjunction is the part itself (the benchmark writes ``(and (inside ?x ?y))``)."""
    while isinstance(f, And) and len(f.parts) == 1:
        f = f.parts[0]
    return f


def pattern_of(f, closed_var: str | None = None) -> Pattern | None:
    """The pattern of one conjunct, or None if it has none of the three shapes."""
    f = _single(f)
    if not isinstance(f, Quant):
        return None
    guard, body = (None, f.body) if not isinstance(f.category, AnyObject) else _split_guard(f.kind, f.body)
    body = _single(body)
    subject = _subject_of(f.var, f.category, guard)
    if subject is not None and _is_place(body, f.var):
        return Pattern(f.kind, subject, body.relation, body.target, None)
    # exists y: B. <forall x: T. rel(x, y)>  (with "not open(y)" beside it or inside)
    if f.kind != "exists":
        return None
    if isinstance(f.category, Cat) and f.category.level == "type" and guard is None:
        btype, rest = f.category.name, [body]
    elif isinstance(f.category, AnyObject) and isinstance(guard, Member) and guard.level == "type" \
            and guard.term == Var(f.var) and isinstance(guard.category, Cat):
        btype, rest = guard.category.name, [body]
    else:
        return None
    parts = list(conjuncts(rest[0])) if isinstance(rest[0], And) else rest
    closed = False
    inner = None
    for p in parts:
        if _is_not_open(p, f.var) and not closed:
            closed = True
        elif inner is None:
            inner = _single(p)
        else:
            return None
    if not isinstance(inner, Quant) or inner.kind != "forall":
        return None
    iguard, ibody = (None, inner.body) if not isinstance(inner.category, AnyObject) \
        else _split_guard("forall", inner.body)
    isubject = _subject_of(inner.var, inner.category, iguard)
    if isubject is None:
        return None
    ibody = _single(ibody)
    iparts = list(conjuncts(ibody))
    place = None
    for p in iparts:
        if _is_not_open(p, f.var) and not closed:
            closed = True
        elif place is None and isinstance(p, Place) and p.subject == Var(inner.var) and p.target == Var(f.var):
            place = p
        else:
            return None
    if place is None:
        return None
    return Pattern("forall", isubject, place.relation, None, btype, closed)


def subgoal_patterns(formula, *, source: str | None = None, text: str | None = None) -> tuple[Pattern, ...]:
    out = []
    for c in conjuncts(formula):
        p = pattern_of(c)
        if p is None:
            pos = next((n.pos for n in walk(c) if getattr(n, "pos", None)), None) or (None, None)
            raise GoalSyntaxError("this conjunct is not a pick-and-place sub-goal", source=source, text=text,
                                  line=pos[0], column=pos[1], expected=EXPECTED)
        out.append(p)
    return tuple(out)


def subgoal_formula(s) -> Quant:
    """The goal-language formula of a concrete `Subgoal` (the inverse of `pattern_of`)."""
    target = s.target
    if target is None:
        inner = Quant("forall", "x", Cat("type", s.subject_type), Place(s.relation, Var("x"), Var("y")))
        body = And((Not(State("open", Var("y"))), inner)) if s.target_closed else inner
        return Quant("exists", "y", Cat("type", s.target_type), body)
    term = ObjConst(target) if "#" in target else Loc(target)
    return Quant(s.quantifier, "x", Cat("type", s.subject_type), Place(s.relation, Var("x"), term))
