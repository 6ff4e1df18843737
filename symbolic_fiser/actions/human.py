"""The human's actions, as the benchmark logs them, typed and applicable forwards and backwards.

Benchmark names (``action_list``):
``human-move(h, from, to)``, ``human-pick-up-at-location(h, x, loc)``,
``human-pick-up-from-receptacle-at-location(h, x, r, loc)``, ``human-put-inside-location(h, x, loc)``,
``human-put-ontop-location(h, x, loc)``, ``human-put-inside-receptacle-at-location(h, x, r, loc)``,
``human-put-ontop-receptacle-at-location(h, x, r, loc)``, ``human-open-location(h, loc)``,
``human-open-receptacle-at-location(h, r, loc)`` (and the matching ``close`` forms).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..world import World


class ActionError(ValueError):
    """A human action that cannot be read or does not apply to the world."""


# name -> (verb, relation or None, number of arguments after "h")
_SIGNATURES: dict[str, tuple[str, str | None, int]] = {
    "human-move": ("move", None, 2),
    "human-pick-up-at-location": ("pick", None, 2),
    "human-pick-up-from-receptacle-at-location": ("pick", None, 3),
    "human-put-inside-location": ("put", "inside", 2),
    "human-put-ontop-location": ("put", "ontop", 2),
    "human-put-inside-receptacle-at-location": ("put", "inside", 3),
    "human-put-ontop-receptacle-at-location": ("put", "ontop", 3),
    "human-open-location": ("open", None, 1),
    "human-open-receptacle-at-location": ("open", None, 2),
    "human-close-location": ("close", None, 1),
    "human-close-receptacle-at-location": ("close", None, 2),
}
ACTION_NAMES = tuple(_SIGNATURES)


@dataclass(frozen=True, slots=True)
class HumanAction:
    """One human action. `target` is the object acted on (or the destination of a move); `container` is the
    receptacle or location the object comes from or goes to; `location` is where the human stands."""

    name: str
    verb: str  # move | pick | put | open | close
    target: str  # object picked/put/opened, or the destination of a move
    location: str  # where the human stands while acting (for a move: where it came from)
    container: str | None = None  # receptacle or location the object leaves or enters
    relation: str | None = None  # for put: inside | ontop

    @staticmethod
    def from_dict(d) -> "HumanAction":
        if not isinstance(d, dict) or not isinstance(d.get("name"), str) or not isinstance(d.get("arguments"), list):
            raise ActionError(f"an action is an object with 'name' and 'arguments', got {d!r}")
        name, args = d["name"], d["arguments"]
        if name not in _SIGNATURES:
            raise ActionError(f"unknown human action {name!r}")
        verb, relation, n = _SIGNATURES[name]
        if len(args) != n + 1 or not all(isinstance(a, str) for a in args):
            raise ActionError(f"{name} takes {n + 1} string arguments, got {args!r}")
        a = args[1:]
        if verb == "move":
            return HumanAction(name, verb, target=a[1], location=a[0])
        if verb in ("open", "close"):
            if n == 1:
                return HumanAction(name, verb, target=a[0], location=a[0])
            return HumanAction(name, verb, target=a[0], location=a[1])
        # pick / put
        if n == 2:
            return HumanAction(name, verb, target=a[0], location=a[1], container=a[1], relation=relation)
        return HumanAction(name, verb, target=a[0], location=a[2], container=a[1], relation=relation)

    def to_dict(self) -> dict:
        if self.verb == "move":
            args = ["h", self.location, self.target]
        elif self.verb in ("open", "close"):
            args = ["h", self.target] if self.target == self.location else ["h", self.target, self.location]
        elif self.container == self.location:
            args = ["h", self.target, self.location]
        else:
            args = ["h", self.target, self.container, self.location]
        return {"name": self.name, "arguments": args}

    @property
    def objects(self) -> tuple[str, ...]:
        """Every object name this action mentions."""
        names = [self.location, self.target]
        if self.container is not None:
            names.append(self.container)
        return tuple(dict.fromkeys(names))

    # -- semantics ------------------------------------------------------------------------------------------
    def apply(self, world: World) -> World:
        """The world after this action. Raises ActionError if it does not apply."""
        self._check_objects(world)
        if self.verb == "move":
            return world.with_human(at=self.target)
        if self.verb in ("open", "close"):
            obj = world[self.target]
            return world.with_object(obj.with_state("open", self.verb == "open"))
        if self.verb == "pick":
            if world.human_holding is not None:
                raise ActionError(f"human picks {self.target} while holding {world.human_holding}")
            obj = world[self.target]
            if obj.container != self.container:
                raise ActionError(f"{self.target} is not in/on {self.container}")
            return world.with_object(obj.placed(None, None)).with_human(holding=self.target)
        # put
        if world.human_holding != self.target:
            raise ActionError(f"human puts {self.target} but holds {world.human_holding}")
        obj = world[self.target]
        return world.with_object(obj.placed(self.relation, self.container)).with_human(holding=None)

    def undo(self, world: World) -> World:
        """The world before this action, given the world after it."""
        self._check_objects(world)
        if self.verb == "move":
            return world.with_human(at=self.location)
        if self.verb in ("open", "close"):
            obj = world[self.target]
            return world.with_object(obj.with_state("open", self.verb != "open"))
        obj = world[self.target]
        if self.verb == "pick":
            rel = world[self.container].child_relation
            return world.with_object(obj.placed(rel, self.container)).with_human(holding=None)
        return world.with_object(obj.placed(None, None)).with_human(holding=self.target)

    def _check_objects(self, world: World) -> None:
        for n in self.objects:
            if n not in world:
                raise ActionError(f"{self.name} mentions unknown object {n!r}")

    def narration(self) -> str:
        """The benchmark's sentence for this action in ``task_description`` ("Human picks up the notebook 1 at
        the sofa."); objects are always written ``type k``."""
        def h(n: str) -> str:
            t, sep, k = n.partition("#")
            return f"{t} {k}" if sep else n

        if self.verb == "move":
            return f"Human moves to the {self.target}."
        if self.verb in ("open", "close"):
            where = "" if self.target == self.location else f" at the {self.location}"
            return f"Human {self.verb}s the {h(self.target)}{where}."
        if self.verb == "pick":
            if self.container == self.location:
                return f"Human picks up the {h(self.target)} at the {self.location}."
            return f"Human picks up the {h(self.target)} from the {h(self.container)} at the {self.location}."
        prep = "into" if self.relation == "inside" else "on"
        return f"Human puts the {h(self.target)} {prep} the {h(self.container)}."

    def text(self, world: World | None = None) -> str:
        """A short English rendering, for explanations."""
        disp = (lambda n: world.display_name(n)) if world is not None else (lambda n: n)
        if self.verb == "move":
            return f"move to {self.target}"
        if self.verb in ("open", "close"):
            return f"{self.verb} {disp(self.target)}"
        if self.verb == "pick":
            if self.container == self.location:
                return f"pick up {disp(self.target)} at {self.location}"
            return f"pick up {disp(self.target)} from {disp(self.container)}"
        prep = "into" if self.relation == "inside" else "onto"
        return f"put {disp(self.target)} {prep} {disp(self.container)}"


def replay(world: World, actions) -> list[World]:
    """Worlds before each action and after the last: ``len(actions) + 1`` states."""
    states = [world]
    for a in actions:
        world = a.apply(world)
        states.append(world)
    return states


def rewind(world: World, actions) -> World:
    """The world before all of `actions`, given the world after them."""
    for a in reversed(actions):
        world = a.undo(world)
    return world
