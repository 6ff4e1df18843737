"""The goal language's abstract syntax: plain frozen dataclasses.

Terms name objects (a bound variable, a location, a concrete-object slot ``bucket#a``, a concrete object
``bucket#0``, or a state value such as ``red``). Categories say what a quantified variable ranges over or what a
membership test asks (``object``, a class, a subclass or a type, or a subclass slot ``[cutlery]0`` that grounding
fills with one concrete type). Formulas are the usual first-order connectives over three kinds of atoms:
membership (``type(x, box)``), placement (``inside(x, y)``) and object states (``open(y)``, ``color(x, red)``).

Source positions (``pos``) are kept for error messages and do not take part in equality, so
``parse(print(t)) == t`` compares structure only.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

LEVELS = ("class", "subclass", "type")
PLACEMENTS = ("inside", "ontop")


def _pos():
    return field(default=None, compare=False, repr=False)


# -- terms ---------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Var:
    name: str
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Loc:
    """A location slot: that location (``table``, ``cabinet``)."""
    name: str
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class ObjSlot:
    """A concrete-object slot: one object of `type`; slots of one type with different letters are different
    objects (``bucket#a``, ``bucket#b``)."""
    type: str
    letter: str
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class ObjConst:
    """A concrete object of the scene (``bucket#2``): what an object slot becomes after grounding."""
    name: str
    pos: tuple[int, int] | None = _pos()

    @property
    def type(self) -> str:
        return self.name.partition("#")[0]


@dataclass(frozen=True)
class Value:
    """A state value word (``red``, ``large``)."""
    word: str
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class SlotObj:
    """A concrete-object slot whose type is itself a slot: ``[illumination_tool]0#a`` is one object of the type
    that fills ``[illumination_tool]0``; different letters of one type are different objects (goals 0, 61)."""
    slot: "Slot"
    letter: str
    pos: tuple[int, int] | None = _pos()


Term = Union[Var, Loc, ObjSlot, ObjConst, SlotObj, Value]


# -- categories ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class AnyObject:
    """``object``: every physical object."""
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Cat:
    level: str  # class | subclass | type
    name: str
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Slot:
    """A subclass slot: filled with one concrete type of `subclass` present in the scene. Same index = same type,
    different indices = different types; an unindexed slot (index None) is a slot of its own. The free slot
    ``[S]*`` (index "*") is one type of S that need not differ from the other slots of S (every ``[S]*`` of a
    template is the same type)."""
    subclass: str
    index: int | str | None = None
    pos: tuple[int, int] | None = _pos()


Category = Union[AnyObject, Cat, Slot]


# -- formulas ------------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Member:
    """``type(x, T)`` / ``subclass(x, S)`` / ``class(x, C)``; a slot is a type-level category."""
    level: str
    term: Term
    category: Category
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Place:
    relation: str  # inside | ontop
    subject: Term
    target: Term
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class State:
    """A boolean state ``open(y)`` (value None) or a valued one ``color(x, red)``."""
    name: str
    term: Term
    value: Value | None = None
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Not:
    body: "Formula"
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class And:
    parts: tuple["Formula", ...]
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Or:
    parts: tuple["Formula", ...]
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Implies:
    left: "Formula"
    right: "Formula"
    pos: tuple[int, int] | None = _pos()


@dataclass(frozen=True)
class Quant:
    """``forall x: C. body`` (every x in C satisfies body) / ``exists x: C. body`` (some x in C does)."""
    kind: str  # forall | exists
    var: str
    category: Category
    body: "Formula"
    pos: tuple[int, int] | None = _pos()


Formula = Union[Member, Place, State, Not, And, Or, Implies, Quant]


@dataclass(frozen=True)
class Template:
    id: int
    name: str
    formula: Formula
    source: str | None = field(default=None, compare=False, repr=False)
    pos: tuple[int, int] | None = _pos()


def walk(node):
    """Every node of a formula, depth first, parents before children."""
    yield node
    if isinstance(node, (Not,)):
        yield from walk(node.body)
    elif isinstance(node, (And, Or)):
        for p in node.parts:
            yield from walk(p)
    elif isinstance(node, Implies):
        yield from walk(node.left)
        yield from walk(node.right)
    elif isinstance(node, Quant):
        yield node.category
        yield from walk(node.body)
    elif isinstance(node, SlotObj):
        yield node.slot
    elif isinstance(node, Member):
        yield node.term
        yield node.category
    elif isinstance(node, Place):
        yield from walk(node.subject)
        yield from walk(node.target)
    elif isinstance(node, State):
        yield from walk(node.term)
        if node.value is not None:
            yield node.value
