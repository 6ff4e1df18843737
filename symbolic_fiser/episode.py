"""Episode files (HandMeThat v2 JSON) → a public `Observation` and a private `GroundTruth`.

An agent receives only the `Observation`: the current world, the human's actions and the sentence. It is built
from copies of those three fields and holds no reference to the raw file or to the truth. Everything else of the
file (keys starting with ``_``, ``utterance``, ``goal_idx``, ``level``, ``demo_*``, ``initial_object_dict``) goes
to `GroundTruth`, which only evaluation and analysis read.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any, Mapping

from .actions.human import ActionError, HumanAction, rewind
from .kinds import KIND_NAMES
from .world import CLASSES, World, make_obj, world_from_dict

SENTENCE_MARK = "Human stops and says, '"

#: Fields an agent may read. Everything else of an episode file is ground truth.
PUBLIC_FIELDS = ("current_object_dict", "action_list", "task_description")


class EpisodeError(ValueError):
    """A malformed episode file: names the file and the field."""

    def __init__(self, path: str | os.PathLike | None, field: str, message: str):
        self.path = str(path) if path is not None else "<episode>"
        self.field = field
        self.message = message
        super().__init__(f"{self.path}: field {field!r}: {message}")


@dataclass(frozen=True)
class Observation:
    """What a robot sees. The only input an agent gets."""

    episode_id: str
    world: World  # the current world; the human stands where its last move took it, hands empty
    actions: tuple[HumanAction, ...]
    sentence: str

    @cached_property
    def initial_world(self) -> World:
        """The world before the human acted, rebuilt from the current world and the actions (no truth read)."""
        return rewind(self.world, self.actions)


@dataclass(frozen=True)
class GroundTruth:
    """The episode's hidden fields: for evaluation only."""

    goal_idx: int | None
    task_idx: int | None
    level: int | None
    goal: str | None  # PDDL-style `_goal`
    subgoal: str | None  # `_subgoal`
    meaning: Any  # `_meaning`: [kind, {attr: value}, argument]  (kind: bring_me | move_to | change_state)
    utterance: Any  # structured form of the sentence
    rsa_meaning: Any
    meant: tuple[str, ...]  # A(m): the success set
    in_utterance: tuple[str, ...]  # A(u)
    useful: tuple[str, ...]  # A(g)
    in_rsa_meaning: tuple[str, ...]  # A(r)
    demo_actions: tuple[str, ...]
    possible_solution: tuple[HumanAction, ...]
    initial_objects: Mapping[str, Mapping] = field(repr=False, default_factory=dict)
    #: A(m) as (object, argument) pairs: the argument is None (bring_me), the destination (move_to) or the verb
    #: (change_state)
    meant_pairs: tuple[tuple[str, str | None], ...] = ()

    @cached_property
    def initial_world(self) -> World:
        return world_from_dict(self.initial_objects)

    @property
    def kind(self) -> str | None:
        """The meant task's kind (``bring_me``, ``move_to``, ``change_state``), None if the file has no meaning."""
        return self.meaning[0] if isinstance(self.meaning, list) and self.meaning else None

    @property
    def argument(self) -> str | None:
        """The meant task's argument: None, the destination or the verb."""
        return self.meaning[2] if isinstance(self.meaning, list) and len(self.meaning) > 2 else None


@dataclass(frozen=True)
class Episode:
    path: str
    observation: Observation
    truth: GroundTruth

    @property
    def id(self) -> str:
        return self.observation.episode_id


def read_episode_json(path: str | os.PathLike) -> Any:
    """The parsed JSON of an episode file. Raises EpisodeError naming the file when it cannot be read or parsed."""
    path = Path(path)
    try:
        with open(path, "rb") as fh:
            return json.loads(fh.read())
    except OSError as e:
        raise EpisodeError(path, "<file>", f"cannot read: {e.strerror or e}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise EpisodeError(path, "<json>", f"not valid JSON: {e}") from None


def load_episode(path: str | os.PathLike) -> Episode:
    """Read one episode file (v2, or any kind of the whole benchmark). Raises EpisodeError naming the file and the field."""
    return episode_from_dict(read_episode_json(path), path=Path(path))


def episode_from_dict(raw: Any, path: str | os.PathLike | None = None, episode_id: str | None = None) -> Episode:
    if episode_id is None:
        episode_id = Path(path).name if path is not None else "<episode>"
    if not isinstance(raw, dict):
        raise EpisodeError(path, "<root>", f"expected a JSON object, got {type(raw).__name__}")
    observation = _observation(raw, path, episode_id)
    truth = _truth(raw, path)
    return Episode(str(path) if path is not None else episode_id, observation, truth)


def public_view(raw: Mapping) -> dict:
    """The public fields of an episode dict, nothing else (for tools that pass episodes on to agents)."""
    return {k: raw[k] for k in PUBLIC_FIELDS if k in raw}


# -- parsing and validation ------------------------------------------------------------------------------------
def _require(raw: Mapping, key: str, typ, path) -> Any:
    if key not in raw:
        raise EpisodeError(path, key, "missing")
    value = raw[key]
    if not isinstance(value, typ) or isinstance(value, bool) and typ is not bool:
        names = typ.__name__ if isinstance(typ, type) else "/".join(t.__name__ for t in typ)
        raise EpisodeError(path, key, f"expected {names}, got {type(value).__name__}")
    return value


_CLASS_SET = frozenset(CLASSES)
_CONTAINER_CLASSES = frozenset(("LOCATION", "RECEPTACLE"))
_NO_ABILITIES: list = []  # defaults for absent keys; only read, never stored (tuple() / dict() copy them)
_NO_STATES: dict = {}


def parse_objects(objects: Any, path, field_name: str) -> World:
    """Validate a name → object dict and build a World (human position not set).

    One pass builds and checks each object (the common, valid case costs a few type checks); a second pass checks
    containers; a third, over receptacles only, looks for cycles (locations have no container, and only locations
    and receptacles can contain, so a cycle can only run through receptacles)."""
    if not isinstance(objects, dict):
        raise EpisodeError(path, field_name, f"expected an object, got {type(objects).__name__}")
    built = {}
    for name, d in objects.items():
        if not isinstance(d, dict):
            raise EpisodeError(path, f"{field_name}.{name}", f"expected an object, got {type(d).__name__}")
        cls, sub, typ = d.get("class"), d.get("subclass"), d.get("type")
        ability, states = d.get("ability", _NO_ABILITIES), d.get("states", _NO_STATES)
        if not (type(cls) is str and type(sub) is str and type(typ) is str and cls in _CLASS_SET
                and isinstance(ability, list) and isinstance(states, dict)):
            _object_error(path, f"{field_name}.{name}", d)
        if "inside" in d:
            relation, container = "inside", d["inside"]
            if "ontop" in d:
                raise EpisodeError(path, f"{field_name}.{name}", "both 'inside' and 'ontop'")
        elif "ontop" in d:
            relation, container = "ontop", d["ontop"]
        else:
            relation = container = None
        if relation is not None and type(container) is not str:
            raise EpisodeError(path, f"{field_name}.{name}.{relation}", "expected a container name")
        built[name] = make_obj(name, cls, sub, typ, tuple(ability), relation, container, dict(states))
    receptacles_inside = []
    for obj in built.values():
        if obj.container is None:
            continue
        container = built.get(obj.container)
        if container is None or container.cls not in _CONTAINER_CLASSES or obj.cls == "LOCATION":
            where = f"{field_name}.{obj.name}.{obj.relation}"
            if obj.cls == "LOCATION":
                raise EpisodeError(path, where, "a location cannot be inside or on another object")
            if container is None:
                raise EpisodeError(path, where, f"unknown container {obj.container!r}")
            raise EpisodeError(path, where, f"container {obj.container!r} is a {container.cls}, not a receptacle")
        if obj.cls == "RECEPTACLE" and container.cls == "RECEPTACLE":
            receptacles_inside.append(obj)
    for obj in receptacles_inside:  # cycles
        seen = [obj.name]
        cur = obj
        while cur.container is not None:
            cur = built[cur.container]
            if cur.name in seen:
                raise EpisodeError(path, f"{field_name}.{obj.name}",
                                   "containment cycle: " + " -> ".join(seen + [cur.name]))
            seen.append(cur.name)
    return World(built)


def _object_error(path, where: str, d: dict):
    for key in ("class", "subclass", "type"):
        if not isinstance(d.get(key), str):
            raise EpisodeError(path, f"{where}.{key}", "missing or not a string")
    if d["class"] not in CLASSES:
        raise EpisodeError(path, f"{where}.class", f"unknown class {d['class']!r}")
    if not isinstance(d.get("ability", []), list):
        raise EpisodeError(path, f"{where}.ability", "expected a list")
    raise EpisodeError(path, f"{where}.states", "expected an object")


def _sentence(description: str, path) -> str:
    i = description.rfind(SENTENCE_MARK)
    if i < 0:
        raise EpisodeError(path, "task_description", f"no sentence: expected {SENTENCE_MARK!r}")
    rest = description[i + len(SENTENCE_MARK):]
    j = rest.rfind("'")
    if j < 0:
        raise EpisodeError(path, "task_description", "the sentence has no closing quote")
    return rest[:j]


def _actions(raw_actions: list, path, field_name: str) -> tuple[HumanAction, ...]:
    out = []
    for i, a in enumerate(raw_actions):
        try:
            out.append(HumanAction.from_dict(a))
        except ActionError as e:
            raise EpisodeError(path, f"{field_name}[{i}]", str(e)) from None
    return tuple(out)


def _observation(raw: Mapping, path, episode_id: str) -> Observation:
    world = parse_objects(_require(raw, "current_object_dict", dict, path), path, "current_object_dict")
    actions = _actions(_require(raw, "action_list", list, path), path, "action_list")
    for i, a in enumerate(actions):
        for n in a.objects:
            if n not in world:
                raise EpisodeError(path, f"action_list[{i}]", f"unknown object {n!r}")
    moves = [a for a in actions if a.verb == "move"]
    human_at = moves[-1].target if moves else (actions[0].location if actions else None)
    world = world.with_human(at=human_at, holding=None)
    sentence = _sentence(_require(raw, "task_description", str, path), path)
    return Observation(episode_id, world, actions, sentence)


def _names(raw: Mapping, key: str, path) -> tuple[str, ...]:
    value = raw.get(key)
    if value is None:
        return ()
    if not isinstance(value, list):
        raise EpisodeError(path, key, "expected a list of [name, null] pairs")
    out = []
    for i, item in enumerate(value):
        name = item[0] if isinstance(item, list) and item else item
        if not isinstance(name, str):
            raise EpisodeError(path, f"{key}[{i}]", "expected [name, null]")
        out.append(name)
    return tuple(out)


def _pairs(raw: Mapping, key: str, path) -> tuple[tuple[str, str | None], ...]:
    out = []
    for i, item in enumerate(raw.get(key) or ()):
        if isinstance(item, list) and len(item) >= 2 and isinstance(item[0], str) and (
                item[1] is None or isinstance(item[1], str)):
            out.append((item[0], item[1]))
        elif isinstance(item, str):
            out.append((item, None))
        else:
            raise EpisodeError(path, f"{key}[{i}]", "expected [name, argument]")
    return tuple(out)


def _meaning(raw: Mapping, key: str, path):
    value = raw.get(key)
    if value is None:
        return None
    if not (isinstance(value, list) and len(value) in (2, 3) and isinstance(value[1], dict)):
        raise EpisodeError(path, key, "expected [kind, {attribute: value}, argument]")
    if value[0] not in KIND_NAMES:
        raise EpisodeError(path, key, f"unknown task kind {value[0]!r} (one of {', '.join(KIND_NAMES)})")
    if len(value) == 3 and value[2] is not None and not isinstance(value[2], str):
        raise EpisodeError(path, key, f"the argument is a name or a verb, got {value[2]!r}")
    return value


def _opt(raw: Mapping, key: str, typ, path):
    if key not in raw or raw[key] is None:
        return None
    return _require(raw, key, typ, path)


def _truth(raw: Mapping, path) -> GroundTruth:
    demo = raw.get("demo_actions") or []
    if not isinstance(demo, list) or not all(isinstance(a, str) for a in demo):
        raise EpisodeError(path, "demo_actions", "expected a list of strings")
    initial = raw.get("initial_object_dict") or {}
    if not isinstance(initial, dict):
        raise EpisodeError(path, "initial_object_dict", "expected an object")
    solution = raw.get("_possible_solution") or []
    if not isinstance(solution, list):
        raise EpisodeError(path, "_possible_solution", "expected a list")
    return GroundTruth(
        goal_idx=_opt(raw, "goal_idx", int, path),
        task_idx=_opt(raw, "task_idx", int, path),
        level=_opt(raw, "level", int, path),
        goal=_opt(raw, "_goal", str, path),
        subgoal=_opt(raw, "_subgoal", str, path),
        meaning=_meaning(raw, "_meaning", path),
        utterance=_meaning(raw, "utterance", path),
        rsa_meaning=_meaning(raw, "_rsa_meaning", path),
        meant=_names(raw, "_objects_in_meaning", path),
        in_utterance=_names(raw, "_objects_in_utterance", path),
        useful=_names(raw, "_useful_objects", path),
        in_rsa_meaning=_names(raw, "_objects_in_rsa_meaning", path),
        demo_actions=tuple(demo),
        possible_solution=_actions(solution, path, "_possible_solution"),
        initial_objects=initial,
        meant_pairs=_pairs(raw, "_objects_in_meaning", path),
    )
