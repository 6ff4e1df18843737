"""Reading goal-template text (goals.lark) into checked `Template`s and formulas.

Two passes: lark (LALR) builds a raw tree with source positions; the resolver then walks it top down with the
bound variables in scope and the domain's vocabulary, turning every name into what it denotes (variable,
location, class/subclass/type, state value) and raising `GoalSyntaxError` for an unknown predicate, type,
subclass, class, location or unbound variable. Lark's own errors are turned into `GoalSyntaxError` too, so a
caller sees one kind of error for any text it hands in.
"""
from __future__ import annotations

import difflib
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping, Protocol

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from .errors import GoalSyntaxError
from .formula import (AnyObject, And, Cat, Implies, Loc, Member, Not, ObjConst, ObjSlot, Or, Place, Quant,
                      Slot, SlotObj, State, Template, Value, Var)

GRAMMAR = Path(__file__).with_name("goals.lark")
MEMBERSHIP = ("class", "subclass", "type")
ANY = "object"


class Vocabulary(Protocol):
    """What the resolver needs to know about a domain (a `Domain` is one)."""

    classes: tuple[str, ...]
    subclass_class: Mapping[str, str]  # subclass -> class
    type_subclass: Mapping[str, str]  # type -> subclass
    locations: Mapping[str, str]  # location -> relation
    states: Mapping[str, tuple[str, ...]]  # state -> values (() for a boolean state)


@lru_cache(maxsize=None)
def _lark() -> Lark:
    return Lark(GRAMMAR.read_text(), start=["file", "formula"], parser="lalr", lexer="contextual",
                maybe_placeholders=True, propagate_positions=False)


# -- pass 1: raw tree ---------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Name:
    text: str
    pos: tuple[int, int]


@dataclass(frozen=True)
class _Obj:
    text: str
    pos: tuple[int, int]


@dataclass(frozen=True)
class _Atom:
    pred: str
    args: tuple
    pos: tuple[int, int]


@dataclass(frozen=True)
class _Slot:
    subclass: str
    index: int | None
    pos: tuple[int, int]
    name_pos: tuple[int, int]


def _tpos(tok: Token) -> tuple[int, int]:
    return (tok.line, tok.column)


def _first_pos(node) -> tuple[int, int] | None:
    return getattr(node, "pos", None)


@dataclass(frozen=True)
class _Group:
    """A parenthesised formula (kept so that a template made of one parenthesised conjunction is one sub-goal)."""
    body: Any
    pos: tuple[int, int] | None


@dataclass(frozen=True)
class _SlotObj:
    text: str
    pos: tuple[int, int]


class _Raw(Transformer):
    def file(self, items):
        return list(items)

    def space(self, items):
        name, *ids = items
        return ("space", str(name), tuple((int(t), _tpos(t)) for t in ids), _tpos(name))

    def template(self, items):
        tid, name, formula = items
        return ("template", int(tid), name[1:-1], formula, _tpos(tid))

    def implies(self, items):
        left, right = items
        return Implies(left, right, pos=_first_pos(left))

    def or_(self, items):
        return Or(tuple(items), pos=_first_pos(items[0]))

    def and_(self, items):
        return And(tuple(items), pos=_first_pos(items[0]))

    def not_(self, items):
        (body,) = items
        return Not(body, pos=_first_pos(body))

    def group(self, items):
        (body,) = items
        return _Group(body, _first_pos(body))

    def forall_(self, items):
        var, cat, body = items
        return Quant("forall", var, cat, body, pos=_tpos(var))

    def exists_(self, items):
        var, cat, body = items
        return Quant("exists", var, cat, body, pos=_tpos(var))

    def atom(self, items):
        pred, *args = items
        args = tuple(a for a in args if a is not None)
        return _Atom(str(pred), args, _tpos(pred))

    def name(self, items):
        (tok,) = items
        return _Name(str(tok), _tpos(tok))

    def objref(self, items):
        (tok,) = items
        return _Obj(str(tok), _tpos(tok))

    def slotobj(self, items):
        (tok,) = items
        return _SlotObj(str(tok), _tpos(tok))

    def slot(self, items):
        name, index = items
        if index is not None:
            index = "*" if str(index) == "*" else int(index)
        return _Slot(str(name), index, (name.line, name.column - 1), _tpos(name))


# -- pass 2: resolve names ----------------------------------------------------------------------------------
class _Resolver:
    def __init__(self, vocab: Vocabulary, source: str, text: str):
        self.v = vocab
        self.source = source
        self.text = text
        self.predicates = sorted(set(MEMBERSHIP) | {"inside", "ontop"} | set(vocab.states))

    def error(self, message: str, pos, expected=None):
        line, col = pos if pos else (None, None)
        return GoalSyntaxError(message, source=self.source, text=self.text, line=line, column=col,
                               expected=expected)

    def _suggest(self, word: str, choices, what: str):
        close = difflib.get_close_matches(word, list(choices), n=5, cutoff=0.6)
        return close if close else [what]

    # formulas
    def formula(self, node, scope: frozenset):
        if isinstance(node, _Group):
            return self.formula(node.body, scope)
        if isinstance(node, _Atom):
            return self.atom(node, scope)
        if isinstance(node, Not):
            return Not(self.formula(node.body, scope), pos=node.pos)
        if isinstance(node, And):
            # a parenthesised conjunction stays one part: "(a and b) and c" is And((And((a, b)), c)), so a
            # template can group the states of one sub-goal (goal 9: "(not stained(floor) and not dusty(floor))")
            return And(tuple(self.formula(p, scope) for p in node.parts), pos=node.pos)
        if isinstance(node, Or):
            parts = []
            for p in node.parts:
                r = self.formula(p, scope)
                parts.extend(r.parts if isinstance(r, Or) else (r,))
            return Or(tuple(parts), pos=node.pos)
        if isinstance(node, Implies):
            return Implies(self.formula(node.left, scope), self.formula(node.right, scope), pos=node.pos)
        if isinstance(node, Quant):
            var = str(node.var)
            if var == ANY or var in self.v.locations:
                raise self.error(f"{var!r} cannot be a variable name: it names "
                                 f"{'every object' if var == ANY else 'a location'}", node.pos,
                                 "a fresh variable name such as x or y")
            cat = self.category(node.category)
            return Quant(node.kind, var, cat, self.formula(node.body, scope | {var}), pos=node.pos)
        raise TypeError(f"unexpected node {node!r}")  # pragma: no cover - the grammar makes no other nodes

    def category(self, node):
        if isinstance(node, _Slot):
            return self.slot(node)
        if isinstance(node, _Name):
            w = node.text
            if w == ANY:
                return AnyObject(pos=node.pos)
            if w in self.v.type_subclass:
                return Cat("type", w, pos=node.pos)
            if w in self.v.subclass_class:
                return Cat("subclass", w, pos=node.pos)
            if w in self.v.classes:
                return Cat("class", w, pos=node.pos)
            choices = [ANY, *self.v.classes, *self.v.subclass_class, *self.v.type_subclass]
            raise self.error(f"unknown type, subclass or class {w!r}", node.pos,
                             self._suggest(w, choices, "object, a class, a subclass, a type or a [subclass] slot"))
        raise self.error("expected a category here", _first_pos(node),
                         "object, a class, a subclass, a type or a [subclass] slot")

    def slot(self, node: _Slot) -> Slot:
        if node.subclass not in self.v.subclass_class:
            raise self.error(f"unknown subclass {node.subclass!r} in a slot", node.name_pos,
                             self._suggest(node.subclass, self.v.subclass_class, "a subclass"))
        return Slot(node.subclass, node.index, pos=node.pos)

    def term(self, node, scope, role: str):
        if isinstance(node, _Name):
            w = node.text
            if w in scope:
                return Var(w, pos=node.pos)
            if w in self.v.locations:
                return Loc(w, pos=node.pos)
            raise self.error(f"unknown name {w!r} as {role}: not a bound variable or a location", node.pos,
                             self._suggest(w, [*sorted(scope), *self.v.locations],
                                           "a variable bound by forall/exists, a location or an object type#k"))
        if isinstance(node, _SlotObj):
            head, _, letter = node.text.rpartition("#")
            sub, _, index = head[1:].partition("]")
            if sub not in self.v.subclass_class:
                raise self.error(f"unknown subclass {sub!r} in {node.text!r}", (node.pos[0], node.pos[1] + 1),
                                 self._suggest(sub, self.v.subclass_class, "a subclass"))
            if not index:
                raise self.error(f"object {node.text!r}: give the type slot an index, as in [{sub}]0#{letter}",
                                 node.pos, f"[{sub}]0#{letter}")
            return SlotObj(Slot(sub, int(index), pos=node.pos), letter, pos=node.pos)
        if isinstance(node, _Obj):
            typ, _, k = node.text.partition("#")
            if typ not in self.v.type_subclass or typ in self.v.locations:
                raise self.error(f"unknown object type {typ!r} in {node.text!r}", node.pos,
                                 self._suggest(typ, [t for t in self.v.type_subclass if t not in self.v.locations],
                                               "a movable type"))
            if k.isdigit():
                return ObjConst(node.text, pos=node.pos)
            if k.isalpha():
                return ObjSlot(typ, k, pos=node.pos)
            raise self.error(f"object {node.text!r}: after '#' write letters (a slot) or digits (one object)",
                             node.pos, ["type#a (a concrete-object slot)", "type#0 (a concrete object)"])
        raise self.error(f"a slot cannot be {role}", _first_pos(node),
                         "a variable, a location or an object type#k")

    def atom(self, node: _Atom, scope):
        p, args = node.pred, node.args

        def arity(n: int):
            if len(args) != n:
                raise self.error(f"predicate {p!r} takes {n} argument{'s' if n > 1 else ''}, got {len(args)}",
                                 node.pos, f"{p}({', '.join(['_'] * n)})")

        if p in MEMBERSHIP:
            arity(2)
            term = self.term(args[0], scope, f"the object of {p}(...)")
            c = args[1]
            if isinstance(c, _Slot):
                if p != "type":
                    raise self.error(f"a [subclass] slot is filled with a type: write type(_, [{c.subclass}])",
                                     c.pos, f"type(_, [{c.subclass}])")
                return Member("type", term, self.slot(c), pos=node.pos)
            if not isinstance(c, _Name):
                raise self.error(f"{p}(...) needs a {p} name as its second argument", _first_pos(c), f"a {p}")
            known = {"type": self.v.type_subclass, "subclass": self.v.subclass_class,
                     "class": self.v.classes}[p]
            if c.text not in known:
                raise self.error(f"unknown {p} {c.text!r}", c.pos, self._suggest(c.text, known, f"a {p}"))
            return Member(p, term, Cat(p, c.text, pos=c.pos), pos=node.pos)
        if p in ("inside", "ontop"):
            arity(2)
            return Place(p, self.term(args[0], scope, f"the subject of {p}(...)"),
                         self.term(args[1], scope, f"the target of {p}(...)"), pos=node.pos)
        if p in self.v.states:
            values = self.v.states[p]
            if not values:
                arity(1)
                return State(p, self.term(args[0], scope, f"the object of {p}(...)"), pos=node.pos)
            arity(2)
            term = self.term(args[0], scope, f"the object of {p}(...)")
            val = args[1]
            if not isinstance(val, _Name) or val.text not in values:
                raise self.error(f"{p}(...) takes one of the values {', '.join(values)}", _first_pos(val),
                                 list(values))
            return State(p, term, Value(val.text, pos=val.pos), pos=node.pos)
        raise self.error(f"unknown predicate {p!r}", node.pos, self._suggest(p, self.predicates, "a predicate: "
                                                                              + ", ".join(self.predicates)))


# -- lark errors -> GoalSyntaxError ---------------------------------------------------------------------------
_TERMINAL_WORDS = {"NAME": "a name", "INT": "a number", "STRING": 'a "quoted name"', "OBJREF": "an object type#k",
                   "$END": "the end of the text"}


def _describe_terminals(names) -> list[str]:
    parser = _lark()
    out = []
    for n in sorted(set(names)):
        if n in _TERMINAL_WORDS:
            out.append(_TERMINAL_WORDS[n])
            continue
        try:
            pat = parser.get_terminal(n).pattern
        except KeyError:
            out.append(n)
            continue
        out.append(f"'{pat.value}'" if pat.type == "str" else n)
    return sorted(set(out), key=lambda s: (not s.startswith("'"), s))


def _end_pos(text: str) -> tuple[int, int]:
    """Just after the last non-blank character (where the missing text would go)."""
    body = text.rstrip()
    lines = body.split("\n")
    return len(lines), len(lines[-1]) + 1


def _lark_error(e: UnexpectedInput, source: str, text: str) -> GoalSyntaxError:
    if isinstance(e, UnexpectedCharacters):
        ch = text[e.pos_in_stream] if 0 <= e.pos_in_stream < len(text) else "?"
        return GoalSyntaxError(f"unexpected character {ch!r}", source=source, text=text, line=e.line,
                               column=e.column, expected=_describe_terminals(e.allowed or ()))
    if isinstance(e, UnexpectedToken):
        tok = e.token
        if tok.type == "$END":
            line, col = _end_pos(text)
            what = "end of text"
        else:
            line, col = tok.line, tok.column
            what = repr(str(tok))
        return GoalSyntaxError(f"unexpected {what}", source=source, text=text, line=line, column=col,
                               expected=_describe_terminals(e.expected or ()))
    if isinstance(e, UnexpectedEOF):
        line, col = _end_pos(text)
        return GoalSyntaxError("unexpected end of text", source=source, text=text, line=line, column=col,
                               expected=_describe_terminals(e.expected or ()))
    line, col = getattr(e, "line", None), getattr(e, "column", None)  # pragma: no cover
    return GoalSyntaxError(str(e), source=source, text=text, line=line, column=col)  # pragma: no cover


def _parse_raw(text: str, start: str, source: str) -> Any:
    try:
        tree = _lark().parse(text, start=start)
    except UnexpectedInput as e:
        raise _lark_error(e, source, text) from None
    try:
        return _Raw().transform(tree)
    except VisitError as e:  # pragma: no cover - the transformer only builds nodes
        raise GoalSyntaxError(f"cannot read: {e.orig_exc}", source=source, text=text) from None


# -- public entry points --------------------------------------------------------------------------------------
def parse_templates(text: str, vocab: Vocabulary, source: str = "<templates>") -> list[Template]:
    """Every template of a templates file, names checked against `vocab`."""
    return parse_goal_file(text, vocab, source)[0]


def parse_goal_file(text: str, vocab: Vocabulary,
                    source: str = "<templates>") -> tuple[list[Template], dict[str, tuple[int, ...]]]:
    """A templates file: its templates (file order) and its goal spaces (``space NAME: id id ...``: name → ids,
    in declaration order). Every id of a space must be a template of the file; names are unique."""
    raw = _parse_raw(text, "file", source)
    resolver = _Resolver(vocab, source, text)
    out: list[Template] = []
    seen: dict[int, tuple[int, int]] = {}
    space_decls = []
    for item in raw:
        if item[0] == "space":
            space_decls.append(item)
            continue
        _, tid, name, formula, pos = item
        if tid in seen:
            raise resolver.error(f"template id {tid} is used twice (first on line {seen[tid][0]})", pos,
                                 "a new template id")
        seen[tid] = pos
        body = resolver.formula(formula, frozenset())
        if isinstance(formula, _Group) and isinstance(body, And):
            body = And((body,), pos=body.pos)  # one parenthesised conjunction: one sub-goal, not several
        out.append(Template(tid, name, body, source=source, pos=pos))
    spaces: dict[str, tuple[int, ...]] = {}
    for _, sname, ids, pos in space_decls:
        if sname in spaces:
            raise resolver.error(f"goal space {sname!r} is declared twice", pos, "a new space name")
        listed = []
        for tid, tpos in ids:
            if tid not in seen:
                raise resolver.error(f"space {sname!r}: no template {tid} in this file", tpos,
                                     "the id of a template of this file")
            if tid in listed:
                raise resolver.error(f"space {sname!r}: template {tid} is listed twice", tpos, "each id once")
            listed.append(tid)
        spaces[sname] = tuple(listed)
    return out, spaces


def parse_formula(text: str, vocab: Vocabulary, source: str = "<formula>") -> Any:
    """One closed formula (no template header)."""
    raw = _parse_raw(text, "formula", source)
    return _Resolver(vocab, source, text).formula(raw, frozenset())
