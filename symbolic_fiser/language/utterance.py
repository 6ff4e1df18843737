"""The structured form of a description: `Utterance`, and the `Taxonomy` that category words are checked against.

A description (what the human said, or a meaning the human had in mind) is a set of constraints, exactly as the
benchmark writes them in an episode's ``utterance`` / ``_meaning`` dict:

- a category at one level: ``class`` (``FOOD``), ``subclass`` (``fruit``) or ``type`` (``apple``), or none;
- a position: ``inside`` / ``ontop`` a container (an object name: ``cabinet``, ``box#1``), or none;
- state constraints: ``dusty``, ``open``, ``cooked`` ... → bool, ``color`` / ``size`` → word.

One pseudo-state is not the benchmark's: ``clean``. The benchmark writes both ``dusty: False`` and
``stained: False`` as the word "clean", so a parsed "clean" is kept as ``("clean", True)``: *not dusty or not
stained*. `Utterance.readings()` expands it into the concrete readings; `Utterance.to_dict()` picks
``dusty: False``, the only one a non-location object can have (``stained`` is a location-only state).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping

from ..world import CLASSES, World

LEVELS = ("class", "subclass", "type")
LEVEL_COST = {None: 0, "class": 0, "subclass": 1, "type": 2}
RELATIONS = ("inside", "ontop")
CLEAN = "clean"
BOOL_STATES = ("open", "toggled", "soaked", "cooked", "frozen", "sliced", "dusty", "stained")
#: canonical order of state keys: the order the benchmark's objects list them in (so also its sentence order).
STATE_ORDER = ("open", "toggled", "soaked", "cooked", "frozen", "sliced", "dusty", "stained", CLEAN, "color", "size")
COLORS = ("red", "green", "blue")
SIZES = ("large", "small")
_STATE_RANK = {k: i for i, k in enumerate(STATE_ORDER)}


class UtteranceError(ValueError):
    """A structured description that is not well formed (unknown key, bad value)."""


@dataclass(frozen=True)
class Utterance:
    """A description: category (at a level), position, states. The empty one is "that".

    ``states`` is kept in the canonical order (`STATE_ORDER`), so two utterances with the same constraints are
    equal. ``other_levels`` lists further levels the category *word* names in the taxonomy (the word "box" is
    both a subclass and a type); the parser picks the coarsest level, the cheapest the benchmark's speaker has.
    """

    category: str | None = None
    level: str | None = None  # 'class' | 'subclass' | 'type' | None (category absent, or not resolved yet)
    relation: str | None = None  # 'inside' | 'ontop'
    container: str | None = None  # object name: 'cabinet', 'box#1'
    states: tuple[tuple[str, bool | str], ...] = ()
    other_levels: tuple[str, ...] = ()

    def __post_init__(self):
        if self.level is not None and self.level not in LEVELS:
            raise UtteranceError(f"unknown category level {self.level!r}")
        if (self.level is not None or self.other_levels) and self.category is None:
            raise UtteranceError("a category level without a category")
        if self.level == "class" and self.category not in CLASSES:
            raise UtteranceError(f"unknown class {self.category!r} (one of {', '.join(CLASSES)})")
        if (self.relation is None) != (self.container is None):
            raise UtteranceError("a position needs both a relation and a container")
        if self.relation is not None and self.relation not in RELATIONS:
            raise UtteranceError(f"unknown relation {self.relation!r}")
        seen = set()
        for item in self.states:
            if not (isinstance(item, tuple) and len(item) == 2):
                raise UtteranceError(f"a state must be a (key, value) pair, got {item!r}")
            key, value = item
            if key not in _STATE_RANK:
                raise UtteranceError(f"unknown state {key!r}")
            if key in seen:
                raise UtteranceError(f"state {key!r} given twice")
            seen.add(key)
            if key == "color" and value not in COLORS or key == "size" and value not in SIZES:
                raise UtteranceError(f"bad {key} {value!r}")
            if key in BOOL_STATES and not isinstance(value, bool):
                raise UtteranceError(f"state {key!r} must be true or false, got {value!r}")
            if key == CLEAN and value is not True:
                raise UtteranceError("the pseudo-state 'clean' is always True (not dusty or not stained)")
        ordered = tuple(sorted(self.states, key=lambda kv: _STATE_RANK[kv[0]]))
        if ordered != self.states:
            object.__setattr__(self, "states", ordered)

    # -- reading ---------------------------------------------------------------------------------------------
    @property
    def is_that(self) -> bool:
        return self.category is None and self.relation is None and not self.states

    @property
    def n_keys(self) -> int:
        return (self.category is not None) + (self.relation is not None) + len(self.states)

    @property
    def cost(self) -> float:
        """The benchmark's utterance cost: (keys − 1) + {class 0, subclass 1, type 2}; "that" costs −1."""
        return (self.n_keys - 1) + LEVEL_COST[self.level]

    @property
    def state_dict(self) -> dict[str, bool | str]:
        return dict(self.states)

    @property
    def ambiguous(self) -> bool:
        return bool(self.other_levels) or CLEAN in self.state_dict

    def readings(self) -> list["Utterance"]:
        """The concrete utterances this one may stand for: "clean" as not dusty / not stained, and every level
        the category word names. The first reading is the one `to_dict` gives."""
        levels = [self.level] + [lv for lv in self.other_levels if lv != self.level]
        state_sets: list[tuple] = [self.states]
        if CLEAN in self.state_dict:
            rest = tuple(kv for kv in self.states if kv[0] != CLEAN)
            state_sets = [rest + (("dusty", False),), rest + (("stained", False),)]
        out = []
        for lv in levels:
            for st in state_sets:
                out.append(Utterance(self.category, lv, self.relation, self.container, st))
        return out

    def to_dict(self) -> dict[str, bool | str]:
        """The benchmark's dict (its key order: category, position, states). "clean" becomes ``dusty: False``."""
        if self.category is not None and self.level is None:
            raise UtteranceError(f"category word {self.category!r} is not resolved to a level (parse with a world)")
        d: dict[str, bool | str] = {}
        if self.category is not None:
            d[self.level] = self.category
        if self.relation is not None:
            d[self.relation] = self.container
        for key, value in self.states:
            if key == CLEAN:
                d["dusty"] = False
            else:
                d[key] = value
        return d

    def features(self) -> frozenset[tuple[str, bool | str]]:
        """The constraints as (key, value) pairs of the benchmark's dict."""
        return frozenset(self.to_dict().items())

    @classmethod
    def from_dict(cls, d: Mapping[str, bool | str] | list | tuple) -> "Utterance":
        """From the benchmark's dict, or its ``["bring_me", {...}, null]`` triple. A triple is read as a task
        (`task.Reading.from_benchmark`); only a bring-me one is a description alone (a move_to or change_state
        triple has an argument this type does not keep: read it as a `Reading`)."""
        if isinstance(d, (list, tuple)):
            from .task import Reading
            reading = Reading.from_benchmark(d)
            if reading.kind.argument != "none":
                raise UtteranceError(f"a {reading.kind} triple is a task, not a description: read it with "
                                     f"Reading.from_benchmark, got {d!r}")
            return reading.description
        category = level = relation = container = None
        states = []
        for key, value in d.items():
            if key in LEVELS:
                if category is not None:
                    raise UtteranceError("more than one category key")
                category, level = value, key
            elif key in RELATIONS:
                if relation is not None:
                    raise UtteranceError("more than one position key")
                relation, container = key, value
            else:
                states.append((key, value))
        return cls(category, level, relation, container, tuple(states))

    def __str__(self) -> str:
        if self.is_that:
            return "that"
        parts = []
        if self.category is not None:
            parts.append(f"{self.level or '?'}={self.category}")
        if self.relation is not None:
            parts.append(f"{self.relation}={self.container}")
        parts += [f"{k}={v}" for k, v in self.states]
        return "{" + ", ".join(parts) + "}"


@dataclass(frozen=True)
class Taxonomy:
    """Which category words exist, at which level, and their ancestors (type → subclass → class)."""

    subclass_of_type: Mapping[str, str]
    class_of_subclass: Mapping[str, str]

    @classmethod
    def from_world(cls, world: World, include_locations: bool = False) -> "Taxonomy":
        """The classes, subclasses and types of the objects in a scene (locations left out by default: a
        description is only ever about movable objects)."""
        sub_of, cls_of = {}, {}
        for o in world:
            if o.is_location and not include_locations:
                continue
            sub_of.setdefault(o.type, o.subclass)
            cls_of.setdefault(o.subclass, o.cls)
        return cls(sub_of, cls_of)

    @classmethod
    def from_hierarchy(cls, hierarchy: Mapping[str, Mapping[str, Iterable[str]]]) -> "Taxonomy":
        """From a class → subclass → types mapping (the benchmark's ``hierarchy.json`` shape)."""
        sub_of, cls_of = {}, {}
        for c, subs in hierarchy.items():
            for s, types in subs.items():
                cls_of[s] = c
                for t in types:
                    sub_of[t] = s
        return cls(sub_of, cls_of)

    def levels(self, word: str) -> tuple[tuple[str, str], ...]:
        """Every (level, canonical name) a lower-case category word names, coarsest first."""
        out = []
        if word.upper() in CLASSES:
            out.append(("class", word.upper()))
        if word in self.class_of_subclass:
            out.append(("subclass", word))
        if word in self.subclass_of_type:
            out.append(("type", word))
        return tuple(out)

    def ancestors(self, level: str, value: str) -> list[tuple[str, str]]:
        """The (level, value) pairs a category implies, coarsest first, itself last."""
        if level == "class":
            return [("class", value)]
        if level == "subclass":
            c = self.class_of_subclass.get(value)
            return ([("class", c)] if c else []) + [("subclass", value)]
        s = self.subclass_of_type.get(value)
        c = self.class_of_subclass.get(s) if s else None
        return ([("class", c)] if c else []) + ([("subclass", s)] if s else []) + [("type", value)]
