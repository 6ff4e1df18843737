"""The world: objects with a class/subclass/type taxonomy, containment and states.

A `World` is immutable. Stepping it (``world.with_object(...)``, ``world.with_human(...)``) returns a new world
that shares every unchanged `Obj`, so plan recognition can walk through many states cheaply. Derived indexes
(children of a container, objects of a type) are built lazily, once per world.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Iterable, Iterator, Mapping

CLASSES = ("LOCATION", "RECEPTACLE", "FOOD", "TOOL", "THING")
RELATIONS = ("inside", "ontop")
BOOLEAN_STATES = ("dusty", "stained", "open", "toggled", "cooked", "frozen", "sliced", "soaked")
STATIC_STATES = ("color", "size")


def type_of(name: str) -> str:
    """The type of a ``type#k`` name (a location's name is its type)."""
    return name.partition("#")[0]


def index_of(name: str) -> int | None:
    """The k of a ``type#k`` name (None for a location's name)."""
    _, sep, k = name.partition("#")
    return int(k) if sep and k.isdigit() else None


@dataclass(frozen=True, slots=True)
class Obj:
    """One object of the scene. Locations have no container; a held object has none either."""

    name: str
    cls: str
    subclass: str
    type: str
    abilities: tuple[str, ...]
    relation: str | None = None  # "inside" | "ontop" | None
    container: str | None = None
    states: Mapping[str, bool | str] = field(default_factory=dict)  # treat as read-only

    @property
    def is_location(self) -> bool:
        return self.cls == "LOCATION"

    @property
    def is_receptacle(self) -> bool:
        return self.cls == "RECEPTACLE"

    @property
    def movable(self) -> bool:
        return self.cls != "LOCATION"

    @property
    def openable(self) -> bool:
        return "openable" in self.abilities or "open" in self.states

    @property
    def is_open(self) -> bool:
        return bool(self.states.get("open", False))

    @property
    def child_relation(self) -> str | None:
        """How things rest in/on this object: 'inside', 'ontop', or None if it holds nothing."""
        if self.is_location:
            return "inside" if self.subclass == "inside" else "ontop"
        if "has-inside" in self.abilities:
            return "inside"
        if "has-ontop" in self.abilities:
            return "ontop"
        return None

    @property
    def index(self) -> int | None:
        """The k of a ``type#k`` name (None for locations)."""
        return index_of(self.name)

    def with_state(self, key: str, value: bool | str) -> "Obj":
        states = dict(self.states)
        states[key] = value
        return replace(self, states=states)

    def placed(self, relation: str | None, container: str | None) -> "Obj":
        return replace(self, relation=relation, container=container)


class World:
    """An immutable scene: objects by name, plus where the human is and what the human holds."""

    __slots__ = ("_objects", "human_at", "human_holding", "__dict__")

    def __init__(self, objects: Mapping[str, Obj], human_at: str | None = None,
                 human_holding: str | None = None):
        self._objects = dict(objects)
        self.human_at = human_at
        self.human_holding = human_holding

    # -- access ---------------------------------------------------------------------------------------------
    @property
    def objects(self) -> Mapping[str, Obj]:
        return self._objects

    def __getitem__(self, name: str) -> Obj:
        return self._objects[name]

    def __contains__(self, name: object) -> bool:
        return name in self._objects

    def __iter__(self) -> Iterator[Obj]:
        return iter(self._objects.values())

    def __len__(self) -> int:
        return len(self._objects)

    def get(self, name: str) -> Obj | None:
        return self._objects.get(name)

    def __eq__(self, other: object) -> bool:
        return (isinstance(other, World) and self._objects == other._objects
                and self.human_at == other.human_at and self.human_holding == other.human_holding)

    def __hash__(self):  # worlds are compared, not hashed; keep them out of sets by accident
        raise TypeError("World is not hashable")

    def __repr__(self) -> str:
        return f"World({len(self._objects)} objects, human_at={self.human_at!r}, holding={self.human_holding!r})"

    # -- stepping -------------------------------------------------------------------------------------------
    def with_object(self, obj: Obj) -> "World":
        objects = dict(self._objects)
        objects[obj.name] = obj
        return self._keep_type_index(World(objects, self.human_at, self.human_holding), (obj,))

    def with_objects(self, objs: Iterable[Obj]) -> "World":
        objects = dict(self._objects)
        objs = list(objs)
        for obj in objs:
            objects[obj.name] = obj
        return self._keep_type_index(World(objects, self.human_at, self.human_holding), objs)

    def _keep_type_index(self, new: "World", changed) -> "World":
        """Share the by-type index with `new` when the changed objects keep their names and types (a move)."""
        index = self.__dict__.get("_by_type")
        if index is not None and all(o.name in self._objects and self._objects[o.name].type == o.type
                                     for o in changed):
            new.__dict__["_by_type"] = index
        return new

    def with_human(self, at: str | None = ..., holding: str | None = ...) -> "World":  # type: ignore[assignment]
        w = World.__new__(World)
        w._objects = self._objects  # shared: never mutated
        w.human_at = self.human_at if at is ... else at
        w.human_holding = self.human_holding if holding is ... else holding
        for key in ("_by_type", "_by_subclass", "_children", "locations", "movables"):  # the objects' only
            if key in self.__dict__:
                w.__dict__[key] = self.__dict__[key]
        return w

    # -- queries --------------------------------------------------------------------------------------------
    @cached_property
    def locations(self) -> tuple[str, ...]:
        return tuple(o.name for o in self if o.is_location)

    @cached_property
    def movables(self) -> tuple[str, ...]:
        return tuple(o.name for o in self if o.movable)

    @cached_property
    def _children(self) -> dict[str, list[str]]:
        children: dict[str, list[str]] = {}
        for o in self:
            if o.container is not None:
                children.setdefault(o.container, []).append(o.name)
        return children

    @cached_property
    def _by_type(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for o in self:
            out.setdefault(o.type, []).append(o.name)
        return out

    def contents(self, container: str) -> list[str]:
        """Objects directly in or on `container`."""
        return list(self._children.get(container, ()))

    def location_of(self, name: str) -> str | None:
        """The location an object ultimately rests in/on (itself for a location; None if held)."""
        obj = self._objects[name]
        seen = 0
        while not obj.is_location:
            if obj.container is None:
                return None
            obj = self._objects[obj.container]
            seen += 1
            if seen > len(self._objects):
                raise ValueError(f"containment cycle at {name!r}")
        return obj.name

    def chain(self, name: str) -> list[str]:
        """Containers from the object's direct container up to its location."""
        out = []
        obj = self._objects[name]
        while obj.container is not None:
            out.append(obj.container)
            obj = self._objects[obj.container]
        return out

    def of_type(self, type_: str) -> list[str]:
        return list(self._by_type.get(type_, ()))

    @cached_property
    def _by_subclass(self) -> dict[str, list[str]]:
        out: dict[str, list[str]] = {}
        for o in self:
            if not o.is_location:
                out.setdefault(o.subclass, []).append(o.name)
        return out

    def of_subclass(self, subclass: str) -> list[str]:
        """Non-location objects of a subclass, in world order."""
        return list(self._by_subclass.get(subclass, ()))

    def of_class(self, cls: str) -> list[str]:
        return [o.name for o in self if o.cls == cls]

    def types_present(self) -> set[str]:
        return set(self._by_type)

    def type_is_unique(self, type_: str) -> bool:
        return len(self._by_type.get(type_, ())) == 1

    def display_name(self, name: str) -> str:
        """The benchmark's way of writing an object in an action: bare type if unique, else ``type k``."""
        obj = self._objects[name]
        if obj.is_location or self.type_is_unique(obj.type):
            return obj.type
        return f"{obj.type} {obj.index}" if obj.index is not None else obj.name

    def is_inside(self, name: str, container: str) -> bool:
        o = self._objects[name]
        return o.container == container and o.relation == "inside"

    def is_ontop(self, name: str, container: str) -> bool:
        o = self._objects[name]
        return o.container == container and o.relation == "ontop"


# Fast construction: the frozen dataclass __init__ goes through object.__setattr__ once per field; loading an
# episode builds ~240 objects, so set the slots directly (same result, about 40 % cheaper).
_new_obj = object.__new__
(_set_name, _set_cls, _set_subclass, _set_type, _set_abilities, _set_relation, _set_container,
 _set_states) = (Obj.__dict__[f].__set__ for f in ("name", "cls", "subclass", "type", "abilities", "relation",
                                                    "container", "states"))


def make_obj(name: str, cls: str, subclass: str, type_: str, abilities: tuple, relation: str | None,
             container: str | None, states: dict) -> Obj:
    """``Obj(...)`` without the frozen-dataclass overhead (no copying, no checks: callers pass fresh values)."""
    o = _new_obj(Obj)
    _set_name(o, name)
    _set_cls(o, cls)
    _set_subclass(o, subclass)
    _set_type(o, type_)
    _set_abilities(o, abilities)
    _set_relation(o, relation)
    _set_container(o, container)
    _set_states(o, states)
    return o


def obj_from_dict(name: str, d: Mapping) -> Obj:
    """Build an Obj from the benchmark's object dict (no validation: see episode.py)."""
    if "inside" in d:
        relation, container = "inside", d["inside"]
    elif "ontop" in d:
        relation, container = "ontop", d["ontop"]
    else:
        relation, container = None, None
    return make_obj(name, d["class"], d["subclass"], d["type"], tuple(d.get("ability", ())), relation, container,
                    dict(d.get("states", {})))


def obj_to_dict(obj: Obj) -> dict:
    """The benchmark's object dict for an Obj (key order as in the benchmark's files)."""
    d: dict = {"class": obj.cls, "subclass": obj.subclass, "type": obj.type, "ability": list(obj.abilities)}
    if obj.relation is not None:
        d[obj.relation] = obj.container
    d["states"] = dict(obj.states)
    return d


def world_from_dict(objects: Mapping[str, Mapping], human_at: str | None = None,
                    human_holding: str | None = None) -> World:
    return World({n: obj_from_dict(n, d) for n, d in objects.items()}, human_at, human_holding)
