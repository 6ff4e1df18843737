"""Recognising sub-goals in a formula.

A HandMeThat goal is a conjunction of sub-goals (spec sections 4 and 10). `subgoal_patterns` maps a formula (a
template's, with slots, or a benchmark goal's, fully concrete) onto a tuple of `Pattern`s, one per conjunct of its
top-level conjunction (a parenthesised conjunction is one conjunct: one sub-goal); a conjunct of no known shape is
a `GoalSyntaxError` at its position. The shapes, each with optional state literals (``sliced(x)``,
``not dusty(x)``) on its subject and on its target inside the body:

  forall x: T. rel(x, Y)                 every T is in/on Y                      (forall_x_x_at_y)
  exists x: T. rel(x, Y)                 some T is                               (exists_x_x_at_y)
  exists y: B. forall x: T. rel(x, y)    every T in one B; "not open(y)" beside the forall or inside its body
                                                                                 (exists_y_forall_x_x_at_y)
  forall x: T. exists y: B. rel(x, y)    every T in some B, each its own         (forall_x_exists_y_x_at_y)
  exists y: B. rel(X, y)                 one concrete object in some B           (exists_y_x_at_y)
  rel(X, Y)                              one concrete object in/on another       (x_at_y)
  forall x: T. not dusty(x)              a state on every T, no placement        (forall_x_state_x)
  not stained(X)                         a state of one object or location       (x_state_x)

The guarded spellings ``forall x: object. (type(x, T) implies ...)`` (or ``not type(x, T) or ...``) and
``exists x: object. (type(x, T) and ...)`` are the same shapes (the benchmark writes them). T and B are types or
[subclass] slots; Y a location, a concrete-object slot (bucket#a, [fruit]0#a) or a concrete object (bucket#0);
X a concrete object, an object slot or a location. Several states of one concrete object in one sub-goal are a
parenthesised group: ``(not stained(floor) and not dusty(floor))``.
"""
from __future__ import annotations

from dataclasses import dataclass

from .errors import GoalSyntaxError
from .formula import (AnyObject, And, Cat, Implies, Loc, Member, Not, ObjConst, ObjSlot, Or, Place, Quant, Slot,
                      SlotObj, State, Var, walk)

SubjectRef = Slot | str | Loc | ObjConst | ObjSlot | SlotObj  # a slot or a type; a term for quantifier "the"
TargetRef = Loc | ObjSlot | ObjConst | SlotObj | None
StateLits = tuple[tuple[str, bool], ...]


@dataclass(frozen=True)
class Pattern:
    """One sub-goal before (or after) slot filling (the fields mirror `Subgoal`'s)."""
    quantifier: str  # forall | exists | the (one concrete subject: `subject` is a term)
    subject: SubjectRef
    relation: str | None  # inside | ontop; None: a state-only sub-goal
    target: TargetRef  # None: some object of target_type (existential target), or no target (state-only)
    target_type: str | Slot | None  # the type of an existential target
    target_closed: bool = False  # the target must be closed ("not open(y)")
    subject_states: StateLits = ()  # (state, value) literals on the subject, sorted
    target_states: StateLits = ()  # on the target, besides "not open" (target_closed), sorted
    target_each: bool = False  # forall x. exists y: each subject in a target of its own


EXPECTED = ("forall x: T. inside|ontop(x, Y)", "exists x: T. inside|ontop(x, Y)",
            "exists y: B. forall x: T. inside|ontop(x, y)", "forall x: T. exists y: B. inside|ontop(x, y)",
            "exists y: B. inside|ontop(X, y)", "inside|ontop(X, Y)", "forall x: T. [not] state(x)",
            "[not] state(X)")
_TERMS = (Loc, ObjConst, ObjSlot, SlotObj)


def conjuncts(f):
    """The sub-goal conjuncts of a goal: the parts of its top-level conjunction (one level: a nested conjunction,
    as the benchmark's ``(and (and (not (stained floor)) (not (dusty floor))) ...)``, is one sub-goal)."""
    if isinstance(f, And):
        yield from f.parts
    else:
        yield f


def _flat(f) -> list:
    """The conjuncts of a sub-goal's body, nested conjunctions flattened."""
    if isinstance(f, And):
        return [q for p in f.parts for q in _flat(p)]
    return [f]


def _single(f):
    """A one-part conjunction is the part itself (the benchmark writes ``(and (inside ?x ?y))``)."""
    while isinstance(f, And) and len(f.parts) == 1:
        f = f.parts[0]
    return f


def _subject_of(var: str, cat, guard) -> Slot | str | None:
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


def _guarded(f: Quant):
    """(subject type or slot, body) of a quantifier, or None when it ranges over no single type."""
    if isinstance(f.category, AnyObject):
        guard, body = _split_guard(f.kind, f.body)
        if guard is None:
            return None
    else:
        guard, body = None, f.body
    subject = _subject_of(f.var, f.category, guard)
    return None if subject is None else (subject, body)


def _literal(f):
    """(term, state, value) of ``state(t)`` / ``not state(t)`` (boolean states only), else None."""
    value = True
    if isinstance(f, Not):
        f, value = f.body, False
    if isinstance(f, State) and f.value is None:
        return f.term, f.name, value
    return None


def _sorted(lits) -> StateLits:
    return tuple(sorted(set(lits)))


def _target_lits(lits) -> tuple[bool, StateLits]:
    """(closed, other states) of the literals on a target: "not open" is `target_closed`."""
    closed = ("open", False) in lits
    return closed, _sorted(lit for lit in lits if lit != ("open", False))


def _placement(parts, subject, target_ok):
    """Split a body's parts into (the one Place of `subject`, its states, its target's states); None if any part
    is something else. `target_ok(term)`: may the place's target be this term."""
    place = None
    lits = []
    for p in parts:
        if isinstance(p, Place) and p.subject == subject and target_ok(p.target):
            if place is not None:
                return None
            place = p
            continue
        lit = _literal(p)
        if lit is None:
            return None
        lits.append(lit)
    s_lits, t_lits = [], []
    for term, name, value in lits:
        if term == subject:
            s_lits.append((name, value))
        elif place is not None and term == place.target:
            t_lits.append((name, value))
        else:
            return None
    return place, s_lits, t_lits


def _quant_pattern(f: Quant) -> Pattern | None:
    split = _guarded(f)
    if split is None:
        return None
    subject, body = split
    x = Var(f.var)
    parts = _flat(_single(body))
    # forall/exists x: T. rel(x, Y) [and states], or forall x: T. states(x)
    got = _placement(parts, x, lambda t: isinstance(t, _TERMS))
    if got is not None:
        place, s_lits, t_lits = got
        if place is not None:
            closed, t_states = _target_lits(t_lits)
            return Pattern(f.kind, subject, place.relation, place.target, None, closed, _sorted(s_lits), t_states)
        if s_lits and f.kind == "forall":
            return Pattern("forall", subject, None, None, None, subject_states=_sorted(s_lits))
        return None
    # forall x: T. exists y: B. rel(x, y) [and states]
    if f.kind == "forall" and len(parts) == 1 and isinstance(parts[0], Quant) and parts[0].kind == "exists":
        inner = _guarded(parts[0])
        if inner is None:
            return None
        btype, ibody = inner
        y = Var(parts[0].var)
        got = _placement(_flat(_single(ibody)), x, lambda t: t == y)
        if got is None or got[0] is None:
            return None
        place, s_lits, t_lits = got
        closed, t_states = _target_lits(t_lits)
        return Pattern("forall", subject, place.relation, None, btype, closed, _sorted(s_lits), t_states, True)
    if f.kind != "exists":
        return None
    # exists y: B. <forall x: T. rel(x, y)> or <rel(X, y)>, with states of y beside or inside, of X beside
    y, btype = x, subject
    y_lits, rest = [], []
    for p in parts:
        lit = _literal(p)
        if lit is not None and lit[0] == y:
            y_lits.append(lit[1:])
        else:
            rest.append(p)
    quants = [p for p in rest if isinstance(p, Quant)]
    if quants:
        if len(quants) != 1 or len(rest) != 1 or quants[0].kind != "forall":
            return None
        inner = _guarded(quants[0])
        if inner is None:
            return None
        isubject, ibody = inner
        got = _placement(_flat(_single(ibody)), Var(quants[0].var), lambda t: t == y)
        if got is None or got[0] is None:
            return None
        place, s_lits, t_lits = got
        closed, t_states = _target_lits(y_lits + t_lits)
        return Pattern("forall", isubject, place.relation, None, btype, closed, _sorted(s_lits), t_states)
    places = [p for p in rest if isinstance(p, Place) and p.target == y and isinstance(p.subject, _TERMS)]
    if len(places) != 1:
        return None
    got = _placement(rest, places[0].subject, lambda t: t == y)
    if got is None:
        return None
    place, s_lits, t_lits = got
    closed, t_states = _target_lits(y_lits + t_lits)
    return Pattern("the", place.subject, place.relation, None, btype, closed, _sorted(s_lits), t_states)


def _concrete_pattern(f) -> Pattern | None:
    parts = _flat(f)
    places = [p for p in parts if isinstance(p, Place)]
    if len(places) > 1:
        return None
    if places:
        place = places[0]
        if not (isinstance(place.subject, _TERMS) and isinstance(place.target, _TERMS)):
            return None
        got = _placement(parts, place.subject, lambda t: t == place.target)
        if got is None:
            return None
        _, s_lits, t_lits = got
        closed, t_states = _target_lits(t_lits)
        return Pattern("the", place.subject, place.relation, place.target, None, closed, _sorted(s_lits), t_states)
    lits = [_literal(p) for p in parts]
    if not lits or any(lit is None for lit in lits):
        return None
    terms = {lit[0] for lit in lits}
    if len(terms) != 1 or not isinstance(next(iter(terms)), _TERMS):
        return None
    return Pattern("the", lits[0][0], None, None, None, subject_states=_sorted(lit[1:] for lit in lits))


def pattern_of(f) -> Pattern | None:
    """The pattern of one sub-goal conjunct, or None if it has none of the shapes."""
    f = _single(f)
    if isinstance(f, Quant):
        return _quant_pattern(f)
    return _concrete_pattern(f)


def subgoal_patterns(formula, *, source: str | None = None, text: str | None = None) -> tuple[Pattern, ...]:
    out = []
    for c in conjuncts(formula):
        p = pattern_of(c)
        if p is None:
            pos = next((n.pos for n in walk(c) if getattr(n, "pos", None)), None) or (None, None)
            raise GoalSyntaxError("this conjunct is not a sub-goal of a known shape", source=source, text=text,
                                  line=pos[0], column=pos[1], expected=EXPECTED)
        out.append(p)
    return tuple(out)


def _lit_formula(term, lits):
    return [State(name, term) if value else Not(State(name, term)) for name, value in lits]


def _obj_term(name: str):
    return ObjConst(name) if "#" in name else Loc(name)


def subgoal_formula(s):
    """The goal-language formula of a concrete `Subgoal` (the inverse of `pattern_of`)."""
    def body(place, subject_term, target_term):
        t_lits = (("open", False),) + s.target_states if s.target_closed else s.target_states
        parts = [place] + _lit_formula(subject_term, s.subject_states) + _lit_formula(target_term, t_lits)
        return parts[0] if len(parts) == 1 else And(tuple(parts))

    if s.relation is None:  # state-only
        if s.quantifier == "the":
            parts = _lit_formula(_obj_term(s.subject), s.subject_states)
            return parts[0] if len(parts) == 1 else And(tuple(parts))
        parts = _lit_formula(Var("x"), s.subject_states)
        return Quant(s.quantifier, "x", Cat("type", s.subject_type), parts[0] if len(parts) == 1 else And(tuple(parts)))
    x = Var("x") if s.quantifier != "the" else _obj_term(s.subject)
    if s.target is None:
        y = Var("y")
        if s.target_each:
            inner = Quant("exists", "y", Cat("type", s.target_type), body(Place(s.relation, x, y), x, y))
            return Quant("forall", "x", Cat("type", s.subject_type), inner)
        if s.quantifier == "the":
            return Quant("exists", "y", Cat("type", s.target_type), body(Place(s.relation, x, y), x, y))
        if s.subject_states or s.target_states:
            inner = Quant("forall", "x", Cat("type", s.subject_type), body(Place(s.relation, x, y), x, y))
            return Quant("exists", "y", Cat("type", s.target_type), inner)
        inner = Quant("forall", "x", Cat("type", s.subject_type), Place(s.relation, x, y))
        b = And((Not(State("open", y)), inner)) if s.target_closed else inner
        return Quant("exists", "y", Cat("type", s.target_type), b)
    target = _obj_term(s.target)
    f = body(Place(s.relation, x, target), x, target)
    if s.quantifier == "the":
        return f
    return Quant(s.quantifier, "x", Cat("type", s.subject_type), f)
