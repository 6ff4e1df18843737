"""The human's actions, as the benchmark logs them, typed and applicable forwards and backwards.

Benchmark names (``action_list``):
``human-move(h, from, to)``, ``human-pick-up-at-location(h, x, loc)``,
``human-pick-up-from-receptacle-at-location(h, x, r, loc)``, ``human-put-inside-location(h, x, loc)``,
``human-put-ontop-location(h, x, loc)``, ``human-put-inside-receptacle-at-location(h, x, r, loc)``,
``human-put-ontop-receptacle-at-location(h, x, r, loc)``, ``human-open-location(h, loc)``,
``human-open-receptacle-at-location(h, r, loc)`` (and the matching ``close`` forms); the state changes of the
whole benchmark (spec section 10, its ``domain.pddl``): ``human-toggle-on|off-location(h, loc)``,
``human-toggle-on|off-movable-at-location(h, x, loc)``, ``human-heat-obj(h, x, loc)``, ``human-cool-obj(h, x, loc)``,
``human-slice-obj(h, x, knife, loc)``, ``human-soak-obj(h, x, sink)``, ``human-clean-obj-at-location(h, x, tool,
loc)``, ``human-clean-location(h, tool, loc)``.

A state change is a table row (`STATE_EFFECTS`): which states of the target it sets, and which of the place where
the human stands (heating and soaking switch the appliance or sink off). Undoing one restores what its
preconditions say held before (a toggle flips back, the appliance was on); a state the preconditions leave open
is restored to the value that made the action worth doing (not yet sliced, soaked, frozen, cooked; dusty or
stained where the object has that state): a rational human does not slice what is sliced.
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
    "human-toggle-on-location": ("toggle_on", None, 1),
    "human-toggle-off-location": ("toggle_off", None, 1),
    "human-toggle-on-movable-at-location": ("toggle_on", None, 2),
    "human-toggle-off-movable-at-location": ("toggle_off", None, 2),
    "human-heat-obj": ("heat", None, 2),
    "human-cool-obj": ("cool", None, 2),
    "human-slice-obj": ("slice", None, 3),
    "human-soak-obj": ("soak", None, 2),
    "human-clean-obj-at-location": ("clean", None, 3),
    "human-clean-location": ("clean", None, 2),
}
#: the state-changing verbs: (states set on the target, states set on the place the human stands at). A value
#: is the state after the action; undo puts back ``not value`` (see the module's note).
STATE_EFFECTS: dict[str, tuple[tuple[tuple[str, bool], ...], tuple[tuple[str, bool], ...]]] = {
    "toggle_on": ((("toggled", True),), ()),
    "toggle_off": ((("toggled", False),), ()),
    "heat": ((("cooked", True), ("frozen", False)), (("toggled", False),)),
    "cool": ((("frozen", True), ("cooked", False)), ()),
    "slice": ((("sliced", True),), ()),
    "soak": ((("soaked", True),), (("toggled", False),)),
    "clean": ((("dusty", False), ("stained", False)), ()),
}
#: states an undo leaves as they are: the action's effect on them is a side effect that need not have changed
#: anything (heating a food that was not frozen)
_UNDO_KEEPS = {("heat", "frozen"), ("cool", "cooked")}
STATE_VERBS = tuple(STATE_EFFECTS)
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
    tool: str | None = None  # for slice / clean: the knife or cleaning tool the human holds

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
        if verb in STATE_EFFECTS:
            if name == "human-clean-location":  # (h, tool, loc)
                return HumanAction(name, verb, target=a[1], location=a[1], tool=a[0])
            if n == 1:  # toggle a location
                return HumanAction(name, verb, target=a[0], location=a[0])
            if n == 2:
                return HumanAction(name, verb, target=a[0], location=a[1])
            return HumanAction(name, verb, target=a[0], location=a[2], tool=a[1])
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
        if self.verb in STATE_EFFECTS:
            if self.name == "human-clean-location":
                args = ["h", self.tool, self.location]
            elif _SIGNATURES[self.name][2] == 1:
                args = ["h", self.target]
            elif self.tool is not None:
                args = ["h", self.target, self.tool, self.location]
            else:
                args = ["h", self.target, self.location]
        elif self.verb == "move":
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
        if self.tool is not None:
            names.append(self.tool)
        return tuple(dict.fromkeys(names))

    @property
    def changes_state(self) -> bool:
        return self.verb in STATE_EFFECTS

    # -- semantics ------------------------------------------------------------------------------------------
    def apply(self, world: World) -> World:
        """The world after this action. Raises ActionError if it does not apply."""
        self._check_objects(world)
        if self.verb in STATE_EFFECTS:
            return self._set_states(world, undo=False)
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
        if self.verb in STATE_EFFECTS:
            return self._set_states(world, undo=True)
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

    def _set_states(self, world: World, undo: bool) -> World:
        """A state change's effects (or, with `undo`, what held before it): the target's main state is always
        written; every other state only where the object has it (a food has no ``dusty``)."""
        on_target, on_place = STATE_EFFECTS[self.verb]
        changed = []
        for name, effects in ((self.target, on_target), (self.location, on_place)):
            if not effects or (name == self.location and name == self.target and effects is on_place):
                continue
            obj = world[name]
            for i, (key, value) in enumerate(effects):
                if key not in obj.states and not (i == 0 and self.verb != "clean"):
                    continue
                if undo and (self.verb, key) in _UNDO_KEEPS:
                    continue
                obj = obj.with_state(key, (not value) if undo else value)
            changed.append(obj)
        return world.with_objects(changed)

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

        if self.verb in STATE_EFFECTS:
            return _STATE_NARRATION[self.name].format(*map(h, self.to_dict()["arguments"][1:]))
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
        if self.verb in STATE_EFFECTS:
            verb = self.verb.replace("_", " ")
            return f"{verb} {disp(self.target)}" + (f" with {disp(self.tool)}" if self.tool else "")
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


#: the benchmark's narration of a state change (its ``text_utils.print_action``), by action name, formatted with
#: the action's arguments after "h" (so "cleans up the broom 0 with the oven" is its wording, arguments in order)
_STATE_NARRATION = {
    "human-toggle-on-location": "Human toggles the {} on.",
    "human-toggle-off-location": "Human toggles the {} off.",
    "human-toggle-on-movable-at-location": "Human toggles the {} on at the {}.",
    "human-toggle-off-movable-at-location": "Human toggles the {} off at the {}.",
    "human-heat-obj": "Human heats the {} up with the {}.",
    "human-cool-obj": "Human cools the {} down in the {}.",
    "human-slice-obj": "Human slices up the {} with the {} at the {}.",
    "human-soak-obj": "Human makes the {} soaked in the {}.",
    "human-clean-obj-at-location": "Human cleans up the {} with the {} at the {}.",
    "human-clean-location": "Human cleans up the {} with the {}.",
}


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
