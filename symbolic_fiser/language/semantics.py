"""Literal semantics: A(u), the objects a description is literally true of.

An object satisfies a description when it has every constraint: its class / subclass / type equals the category
at the description's level (so "food" is true of an apple: hierarchy-aware), it rests directly ``inside`` /
``ontop`` the named container, and each state has the given value (an object without that state fails).
"clean" holds of an object that is not dusty or not stained. As in the benchmark, A(u) never holds a location:
a description is about objects that can be handed over.

The benchmark computes A(u) on the world at the time the human speaks, which is the robot's current world
(`Observation.world`); the tests check this against ``_objects_in_utterance`` on every dev episode.
"""
from __future__ import annotations

from ..world import Obj, World
from .parser import resolve
from .utterance import CLEAN, Utterance


def satisfies(obj: Obj, utterance: Utterance) -> bool:
    """Is the (resolved) description literally true of this object?"""
    if utterance.category is not None:
        level = utterance.level
        have = obj.cls if level == "class" else obj.subclass if level == "subclass" else obj.type
        if have != utterance.category:
            return False
    if utterance.relation is not None:
        if obj.relation != utterance.relation or obj.container != utterance.container:
            return False
    states = obj.states
    for key, value in utterance.states:
        if key == CLEAN:
            if not (states.get("dusty") is False or states.get("stained") is False):
                return False
        elif key not in states or states[key] != value:
            return False
    return True


def literal_objects(utterance: Utterance, world: World) -> list[str]:
    """A(u): the non-location objects of `world` the description is true of, in the world's order."""
    if (utterance.category is not None and utterance.level is None) or (
            utterance.container is not None and utterance.container not in world):
        utterance = resolve(utterance, world)
    return [o.name for o in world if not o.is_location and satisfies(o, utterance)]
