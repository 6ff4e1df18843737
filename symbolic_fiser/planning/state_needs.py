"""What a goal state asks of the human: the action that sets it, the tool to hold, the appliance to use.

The facts are data (``domains/handmethat/state_means.json``, read from the benchmark's domain.pddl): which
human verb sets a state to a value (``sliced`` True: ``slice``; ``dusty`` False: ``clean``), the robot's
change_state argument for it (meaning.py's ability-to-verb table), the tool types a verb needs (slice: a knife),
the appliance a verb happens in (soak: inside a sink switched on; heat: in or on a microwave, oven or stove
switched on; cool: inside a refrigerator), and that slicing needs the object on a location. Which tool cleans
what is read from the object itself: its ``<tool type>-cleanable`` abilities (the benchmark's valid-clean-pair);
a soakable tool must be soaked before it cleans.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Mapping, NamedTuple

from ..world import Obj

MEANS_FILE = "state_means.json"


class StateNeed(NamedTuple):
    """One object that must still reach a state: `verb` is the human action that gives it (`STATE_EFFECTS`'s
    verbs, or open / close)."""

    obj: str
    key: str
    value: bool
    verb: str


@dataclass(frozen=True)
class Appliance:
    types: tuple[str, ...]
    relation: str  # inside | ontop | any
    switch_on: bool  # must be toggled on before the verb
    switches_off: bool = False  # the verb switches it off again (heating, soaking)


@dataclass(frozen=True)
class StateMeans:
    verbs: Mapping[tuple[str, bool], tuple[str, str | None]]  # (state, value) -> (human verb, robot verb)
    tools: Mapping[str, tuple[str, ...]]  # human verb -> tool types to hold
    cleaning_suffix: str
    appliances: Mapping[str, Appliance]  # human verb -> where it happens
    on_location: frozenset[str]  # verbs that need the object directly on a location
    robot_abilities: Mapping[str, tuple[str, ...]] = None  # robot change_state verb -> abilities allowing it
    robot_effects: Mapping[str, tuple[tuple[str, bool], ...]] = None  # robot verb -> states it sets
    relevant: Mapping[str, tuple[tuple[str, ...], tuple[str, ...]]] = None  # state -> (movable types, places)

    def human_verb(self, key: str, value: bool) -> str | None:
        v = self.verbs.get((key, bool(value)))
        return v[0] if v else None

    def robot_verb(self, key: str, value: bool) -> str | None:
        """The change_state argument (toggle heat cool slice soak clean) that gives `key` = `value`."""
        v = self.verbs.get((key, bool(value)))
        return v[1] if v else None

    def robot_verb_of(self, human_verb: str) -> str | None:
        for hv, rv in self.verbs.values():
            if hv == human_verb:
                return rv
        return None

    def effects_of(self, human_verb: str) -> tuple[tuple[str, bool], ...]:
        """The (state, value) pairs a human verb is the means of."""
        return tuple(k for k, (hv, _) in self.verbs.items() if hv == human_verb)

    def tool_types(self, verb: str, obj: Obj) -> tuple[str, ...] | None:
        """The tool types `verb` on `obj` needs in the hand (None: no tool). For clean: the object's own
        ``<type>-cleanable`` abilities."""
        if verb == "clean":
            return _cleaning_tools(obj.abilities, self.cleaning_suffix)
        return self.tools.get(verb)


@lru_cache(maxsize=4096)
def _cleaning_tools(abilities: tuple[str, ...], suffix: str) -> tuple[str, ...]:
    return tuple(a[: -len(suffix)] for a in abilities if a.endswith(suffix))


def _bool(word: str) -> bool:
    if word not in ("true", "false"):
        raise ValueError(f"{MEANS_FILE}: a state value is 'true' or 'false', got {word!r}")
    return word == "true"


@lru_cache(maxsize=None)
def load_state_means(path: str | None = None) -> StateMeans:
    """The state means of the HandMeThat domain (or of the file at `path`)."""
    if path is None:
        from ..logic.domain import default_domain_path

        p = default_domain_path() / MEANS_FILE
    else:
        p = Path(path)
    try:
        raw = json.loads(p.read_text())
    except (OSError, json.JSONDecodeError) as e:
        raise ValueError(f"{p}: cannot read the state means: {e}") from None
    try:
        verbs = {(state, _bool(val)): (hv, rv) for state, by in raw["verbs"].items() for val, (hv, rv) in by.items()}
        appliances = {v: Appliance(tuple(a["types"]), a["relation"], bool(a["switch_on"]), bool(a["switches_off"]))
                      for v, a in raw["appliances"].items()}
        return StateMeans(verbs, {v: tuple(t) for v, t in raw["tools"].items()}, raw["cleaning_tool_suffix"],
                          appliances, frozenset(raw["on_location"]),
                          {v: tuple(a) for v, a in raw["robot_abilities"].items()},
                          {v: tuple((k, bool(x)) for k, x in e) for v, e in raw["robot_effects"].items()},
                          {k: (tuple(r["movable"]), tuple(r["position"])) for k, r in raw["relevant"].items()})
    except (KeyError, TypeError, ValueError) as e:
        raise ValueError(f"{p}: malformed state means ({e.__class__.__name__}: {e})") from None
