"""`surface_text`: an utterance as the benchmark writes it (spec section 5, step 7).

``("" | "please " | "can you ") + ("hand me " | "bring me " | "give me ") + description + "."``, then only the
first letter upper-case. The description is ``that`` for the empty utterance, else ``the`` + state words (joined
by ", ") + category word (``one`` if none) + `` in the X`` / `` on the X``; a receptacle container is named with
its size and colour and, when its type is not unique in the scene, its id: ``the large red box (box 1)``.
"""
from __future__ import annotations

import random

import numpy as np

from ..world import World
from .utterance import CLEAN, Utterance

POLITENESS = ("", "please ", "can you ")
VERBS = ("hand me ", "bring me ", "give me ")


def state_word(key: str, value) -> str:
    if key in ("color", "size"):
        return str(value)
    if key == CLEAN:
        return "clean"
    if value is True:
        return "toggled-off" if key == "toggled" else key  # the benchmark's own (inverted) word
    if key in ("cooked", "frozen", "sliced"):
        return "un" + key
    return {"toggled": "toggled-on", "open": "closed", "dusty": "clean", "stained": "clean"}.get(key, "not " + key)


def container_text(world: World, name: str) -> str:
    obj = world[name]
    if obj.is_location:
        return obj.type
    words = [obj.states[k] for k in ("size", "color") if k in obj.states]
    label = obj.type if world.type_is_unique(obj.type) else f"{obj.type} ({obj.type} {obj.index})"
    return " ".join([*map(str, words), label])


def description_text(utterance: Utterance, world: World) -> str:
    if utterance.is_that:
        return "that"
    out = "the "
    if utterance.states:
        out += ", ".join(state_word(k, v) for k, v in utterance.states) + " "
    out += utterance.category.lower() if utterance.category is not None else "one"
    if utterance.relation is not None:
        prep = "in" if utterance.relation == "inside" else "on"
        out += f" {prep} the {container_text(world, utterance.container)}"
    return out


def _pick(rng, options):
    if isinstance(rng, np.random.Generator):
        return options[int(rng.integers(len(options)))]
    if isinstance(rng, random.Random):
        return options[rng.randrange(len(options))]
    raise TypeError("rng must be a numpy Generator or a random.Random")


def surface_text(utterance: Utterance, world: World, rng=None) -> str:
    """The sentence for `utterance` in `world`. The opening words are drawn with `rng` (a numpy Generator or
    random.Random); without one, "Give me ..." is used."""
    opening = "give me " if rng is None else _pick(rng, POLITENESS) + _pick(rng, VERBS)
    return (opening + description_text(utterance, world) + ".").capitalize()
