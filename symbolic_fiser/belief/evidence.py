"""What the robot knows of the scene in the partially observable game, as plain data.

Three sources, all public: the world of what the texts showed (`world_seen`: every location, and each object a
look listed, with its states and container), `seen` (the places and receptacles whose *whole* contents a look
listed) and the human's actions from the opening text. The actions name objects the robot may not have seen
("Human picks up the notebook 1 from the package 0 at the shelf."): each action says where the human stood, so it
places the thing it names (the notebook was in the package, the package at the shelf; after "puts ... into the box
0" the notebook is in the box). `Evidence` merges the three into the objects whose current container is known;
what a look shows wins over what the actions say (the robot's own moves change the world after the human's).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping

from ..actions.human import HumanAction
from ..world import Obj, World, index_of


@dataclass(frozen=True)
class Placed:
    """A known object's place now: its relation and container (both None when someone holds it)."""

    relation: str | None
    container: str | None


@dataclass(frozen=True)
class Evidence:
    """Everything the belief conditions on.

    `objects`: name -> the object as seen (an `Obj` from `world_seen`) or None for an object known only from the
    human's actions; `placed`: name -> its current place, for every known object that is not a location;
    `initial_container`: where the human first picked a thing up from (its container before the human acted);
    `opened`: open state set by the human's actions (name -> bool), for objects the robot has not seen;
    `seen`: containers whose whole contents are known; `human_at`, `human_holding`: the human now."""

    objects: Mapping[str, Obj | None]
    placed: Mapping[str, Placed]
    initial_container: Mapping[str, str]
    opened: Mapping[str, bool]
    seen: frozenset[str]
    locations: tuple[str, ...]
    human_at: str | None
    human_holding: str | None

    @staticmethod
    def build(world_seen: World, seen: Iterable[str], actions: Iterable[HumanAction] = (),
              location_relation: Mapping[str, str] | None = None,
              unknown_states: Iterable[str] = ()) -> "Evidence":
        """`location_relation`: location name -> "inside" / "ontop" (how things rest in it), for the places the
        actions name; read from `world_seen` when it has the location. `unknown_states`: objects of `world_seen`
        whose states no look showed (the text reader's `unknown_states`: known from the human's sentences only):
        their place is known, their states are drawn (an open or closed state the world has is kept)."""
        unknown_states = frozenset(unknown_states)
        actions = tuple(actions)
        placed: dict[str, Placed] = {}
        initial: dict[str, str] = {}
        opened: dict[str, bool] = {}
        rel_of_loc = dict(location_relation or {})
        for o in world_seen:
            if o.is_location:
                rel_of_loc[o.name] = o.child_relation or "ontop"

        def at(container: str, location: str) -> None:
            """`container` stands at `location` (an action names both)."""
            if container != location:
                placed[container] = Placed(rel_of_loc.get(location, "ontop"), location)

        holding: str | None = None
        human_at: str | None = None
        for a in actions:
            if a.verb == "move":
                human_at = a.target
                continue
            if human_at is None:
                human_at = a.location
            if a.verb in ("open", "close"):
                at(a.target, a.location)
                opened[a.target] = a.verb == "open"
            elif a.verb == "pick":
                at(a.container, a.location)
                initial.setdefault(a.target, a.container)
                placed[a.target] = Placed(None, None)
                holding = a.target
            elif a.verb == "put":
                at(a.container, a.location)
                placed[a.target] = Placed(a.relation, a.container)
                if holding == a.target:
                    holding = None
        objects: dict[str, Obj | None] = {o.name: (None if o.name in unknown_states else o)
                                          for o in world_seen}  # what a look showed wins
        for name in unknown_states:
            if name in world_seen and "open" in world_seen[name].states:
                opened[name] = bool(world_seen[name].states["open"])
        for o in world_seen:
            if not o.is_location:
                placed[o.name] = Placed(o.relation, o.container)
        for name in list(placed) + [n for a in actions for n in a.objects]:
            if index_of(name) is not None:  # not a location
                objects.setdefault(name, None)
        for name in list(placed):
            if name in world_seen and world_seen[name].is_location:
                del placed[name]
        if world_seen.human_at is not None:
            human_at = world_seen.human_at
        if world_seen.human_holding is not None:
            holding = world_seen.human_holding
        elif holding is not None and holding in world_seen and world_seen[holding].container is not None:
            holding = None  # the robot has seen it put down since
        locations = tuple(o.name for o in world_seen if o.is_location)
        return Evidence(objects, placed, initial, opened, frozenset(seen), locations, human_at, holding)

    def root(self, name: str) -> str | None:
        """The location a known object rests at now (None if held, or if its container's place is unknown)."""
        cur, steps = name, 0
        while True:
            if cur in self.objects and self.objects[cur] is not None and self.objects[cur].is_location:
                return cur
            if cur in self.locations:
                return cur
            p = self.placed.get(cur)
            if p is None or p.container is None:
                return None
            cur = p.container
            steps += 1
            if steps > len(self.placed) + 1:
                return None
