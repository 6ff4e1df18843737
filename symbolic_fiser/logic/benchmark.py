"""Reading the benchmark's PDDL-style goal strings (`_goal`, `_subgoal`) into `Subgoal`s.

The string is parsed by benchmark.lark into the goal language's own formula tree (``type-box ?y`` becomes
``type(y, box)``, ``bucket#2`` a concrete object, ``floor`` a location), then the same shape recogniser that
compiles templates (shapes.py) maps each conjunct to one `Subgoal`; its `.qsvo` is FISER's
⟨quantifier, subject type, relation, object type⟩.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from lark import Lark, Transformer
from lark.exceptions import UnexpectedInput

from .errors import GoalSyntaxError
from .formula import AnyObject, And, Cat, Loc, Member, Not, ObjConst, Or, Place, Quant, State, Var
from .parser import _lark_error
from .shapes import EXPECTED, Pattern, pattern_of, subgoal_patterns
from .subgoal import Subgoal

GRAMMAR = Path(__file__).with_name("benchmark.lark")
SORTS = ("phyobj", "object", "item", "location")
BOOLEAN_STATES = ("open", "dusty", "stained", "toggled", "cooked", "frozen", "sliced", "soaked")


@lru_cache(maxsize=None)
def _lark() -> Lark:
    return Lark(GRAMMAR.read_text(), start="formula", parser="lalr", lexer="contextual")


class _ToFormula(Transformer):
    def __init__(self, source, text):
        super().__init__()
        self.source, self.text = source, text

    def _err(self, msg, tok, expected=None):
        return GoalSyntaxError(msg, source=self.source, text=self.text, line=tok.line, column=tok.column,
                               expected=expected)

    def and_(self, items):
        return And(tuple(items))

    def or_(self, items):
        return Or(tuple(items))

    def not_(self, items):
        return Not(items[0])

    def _quant(self, kind, items):
        var, sort, body = items
        if str(sort) not in SORTS:
            raise self._err(f"unknown sort {str(sort)!r}", sort, SORTS)
        return Quant(kind, str(var)[1:], AnyObject(), body, pos=(var.line, var.column))

    def forall_(self, items):
        return self._quant("forall", items)

    def exists_(self, items):
        return self._quant("exists", items)

    def _term(self, tok):
        s = str(tok)
        if s.startswith("?"):
            return Var(s[1:])
        return ObjConst(s) if "#" in s else Loc(s)

    def atom(self, items):
        pred, *args = items
        p = str(pred)
        pos = (pred.line, pred.column)
        if p.startswith("type-"):
            if len(args) != 1:
                raise self._err(f"{p} takes one argument", pred, f"({p} ?x)")
            return Member("type", self._term(args[0]), Cat("type", p[5:]), pos=pos)
        if p in ("inside", "ontop"):
            if len(args) != 2:
                raise self._err(f"{p} takes two arguments", pred, f"({p} ?x target)")
            return Place(p, self._term(args[0]), self._term(args[1]), pos=pos)
        if p in BOOLEAN_STATES:
            if len(args) != 1:
                raise self._err(f"{p} takes one argument", pred, f"({p} ?x)")
            return State(p, self._term(args[0]), pos=pos)
        raise self._err(f"unknown predicate {p!r}", pred, ["type-<type>", "inside", "ontop", *BOOLEAN_STATES])


def read_benchmark_formula(text: str, source: str = "<benchmark goal>"):
    """The formula tree of a benchmark goal string."""
    try:
        tree = _lark().parse(text)
    except UnexpectedInput as e:
        raise _lark_error(e, source, text) from None
    from lark.exceptions import VisitError
    try:
        return _ToFormula(source, text).transform(tree)
    except VisitError as e:
        if isinstance(e.orig_exc, GoalSyntaxError):
            raise e.orig_exc from None
        raise  # pragma: no cover


def concrete_subgoal(p: Pattern, source=None, text=None) -> Subgoal:
    """The `Subgoal` of a pattern without slots (a benchmark goal's)."""
    if isinstance(p.target, (Loc, ObjConst)):
        target, ttype = p.target.name, p.target.name.partition("#")[0]
    elif p.target is None and isinstance(p.target_type, (str, type(None))):
        target, ttype = None, p.target_type
    else:  # pragma: no cover - benchmark strings have no slots
        raise GoalSyntaxError("a benchmark goal cannot have slots", source=source, text=text)
    if p.quantifier == "the":
        if not isinstance(p.subject, (Loc, ObjConst)):  # pragma: no cover
            raise GoalSyntaxError("a benchmark goal cannot have slots", source=source, text=text)
        subject, stype = p.subject.name, p.subject.name.partition("#")[0]
    elif isinstance(p.subject, str):
        subject, stype = None, p.subject
    else:  # pragma: no cover
        raise GoalSyntaxError("a benchmark goal cannot have slots", source=source, text=text)
    return Subgoal(p.quantifier, stype, p.relation, target, ttype, p.target_closed, subject, p.subject_states,
                   p.target_states, p.target_each)


def _to_subgoals(formula, source, text) -> tuple[Subgoal, ...]:
    return tuple(concrete_subgoal(p, source, text) for p in subgoal_patterns(formula, source=source, text=text))


def read_benchmark_goal(text: str, source: str = "<_goal>") -> tuple[Subgoal, ...]:
    """`_goal` → its sub-goals, in the order written. (Results are cached: the same string, the same tuple.)"""
    return _read_goal_cached(text, source)


@lru_cache(maxsize=4096)
def _read_goal_cached(text: str, source: str) -> tuple[Subgoal, ...]:
    return _to_subgoals(read_benchmark_formula(text, source), source, text)


def read_benchmark_subgoal(text: str, source: str = "<_subgoal>") -> Subgoal:
    """`_subgoal` → the one `Subgoal` it states (the whole string is one sub-goal: the benchmark writes a
    concrete one as ``(and (not (dusty stove)) (not (stained stove)) )``)."""
    return _read_subgoal_cached(text, source)


@lru_cache(maxsize=4096)
def _read_subgoal_cached(text: str, source: str) -> Subgoal:
    formula = read_benchmark_formula(text, source)
    p = pattern_of(formula)
    if p is None:
        raise GoalSyntaxError("this is not a sub-goal of a known shape", source=source, text=text, line=1,
                              column=1, expected=EXPECTED)
    return concrete_subgoal(p, source, text)
