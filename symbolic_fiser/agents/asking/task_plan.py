"""The robot's plan for one (object, argument) pair of a task of any kind, as the game's action texts, from what it
knows now: `planning.tasks.plan_task` (the grounded BFS of every kind) on the robot's world, with two things the
robot's own knowledge adds:

* the places it switched off by using them (heating and soaking switch the appliance or sink off in the game's
  planning state while its looks still print it toggled-on: `actions.human.STATE_EFFECTS`): planned as off;
* objects written ``type k`` always: the game reads a bare type only when the whole scene has one object of that
  type, and the robot's world may lack some (partially observable, or hidden in a closed receptacle).
"""
from __future__ import annotations

from dataclasses import dataclass

from ...planning.tasks import plan_task as _plan_task
from ...tasks import task_states
from ...kinds import Kind, kind_of
from ...world import World


@dataclass(frozen=True)
class RobotState:
    """What the robot knows of the game now: the world, where it stands, what it holds, and which places it
    switched off by using them."""

    world: World
    at: str | None
    holding: str | None
    off: frozenset = frozenset()


class _Named(World):
    """A world that writes every object ``type k`` in action texts (a location by its name)."""

    __slots__ = ()

    def display_name(self, name: str) -> str:
        obj = self[name]
        if obj.is_location or obj.index is None:
            return obj.name if obj.is_location else obj.type
        return f"{obj.type} {obj.index}"


def with_off(world: World, off) -> World:
    """The world with the places the robot switched off by using them shown off (the game's planning state)."""
    changed = [world[n].with_state("toggled", False) for n in off if n in world and "toggled" in world[n].states]
    return world.with_objects(changed) if changed else world


def satisfied(world: World, kind: Kind | str, obj: str, argument: str | None) -> bool:
    """Whether the pair's goal holds in `world`: the object rests in / on the destination, or has the states the
    verb asks for (``task_states.txt``). A bring-me pair never holds before a hand-over."""
    if obj not in world:
        return False
    o = world[obj]
    kind = kind_of(kind)
    if kind.argument == "destination":
        return argument is not None and o.container == argument
    if kind.argument == "verb":
        wanted = task_states().get(argument or "")
        return bool(wanted) and all(bool(o.states.get(k)) == v for k, v in wanted)
    return False


def plan_task(state: RobotState, kind: Kind | str, obj: str, argument: str | None) -> list[str] | None:
    """The shortest plan for the pair (obj, argument) of a task of `kind` from `state` (None: no plan)."""
    w = with_off(state.world, state.off)
    kind = kind_of(kind)
    if obj not in w or (kind.argument == "destination" and argument not in w):  # not known, or not where a text placed it
        return None
    named = _Named(w.objects, w.human_at, w.human_holding)
    plan = _plan_task(named, kind, [(obj, argument)], state.at, state.holding)
    return None if plan is None else list(plan.actions)
