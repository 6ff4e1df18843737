"""Useful objects A(g) and their rewards (spec section 5, step 4), the benchmark's way.

The robot's bring-me operator hands any object to the human, wherever it is. For every object the goal can
involve (objects of a sub-goal's subject type or of its subclass, and the objects a target may be), the reward is
``1 - h`` where h is the relaxed cost of the whole goal after the hand-over (the human then holds it, where it
stands); as in the benchmark a cost of 0 earns 0 if the goal really holds then, else -1000. An object
is useful when its reward beats ``-h_now``: its hand-over does not raise the cost of the rest of the goal.
The receptacles that hold such objects are part of the goal's world too but not targets: they get
``-remaining steps`` (useful only in the odd case that beats ``-h_now``). Objects the goal does not involve at
all have no hand-over operator in the benchmark's relevance-pruned model: no reward, never useful."""
from __future__ import annotations

from dataclasses import dataclass

from ..world import World
from .human_planner import goal_cost
from .relaxed import HandoverMemo, WorldView, relaxed_cost

INF = 1000


@dataclass(frozen=True)
class Usefulness:
    h_now: int
    rewards: dict  # name -> reward, for the objects the goal involves
    useful: tuple[str, ...]  # A(g), in the world's order

    def useful_rewards(self) -> dict:
        return {n: self.rewards[n] for n in self.useful}


def handed_over(world: World, name: str) -> World:
    """The world after the robot gives `name` to the (empty-handed) human."""
    return world.with_object(world[name].placed(None, None)).with_human(holding=name)


def relevant_objects(world: World, subgoals) -> tuple[set[str], set[str]]:
    """(targets, holders): objects whose hand-over is scored, and the receptacles holding them."""
    targets: set[str] = set()
    for sg in subgoals:
        names = world.of_type(sg.subject_type)
        targets.update(names)
        if names:
            targets.update(world.of_subclass(world[names[0]].subclass))
        if sg.target is None:
            targets.update(world.of_type(sg.target_type))
        elif not world[sg.target].is_location:
            targets.add(sg.target)
    holders = set()
    for n in targets:
        c = world[n].container
        if c is not None and not world[c].is_location and c not in targets:
            holders.add(c)
    return targets, holders


def usefulness(world: World, subgoals, remaining_steps: int, order=None,
               memo: HandoverMemo | None = None) -> Usefulness:
    """`memo` (a `HandoverMemo` of `world`, optional): the hand-over worlds and the sub-goal parts they share,
    reused across calls on the same world (other goals, other orders); the result is the same without it."""
    if memo is not None and memo.world is not world:
        raise ValueError("the hand-over memo belongs to another world")
    h_now = goal_cost(world, subgoals, order=order)
    targets, holders = relevant_objects(world, subgoals) if memo is None else memo.relevant(subgoals)
    rewards: dict = {}
    for o in world:
        if o.is_location or o.container is None:
            continue
        if o.name in holders:
            rewards[o.name] = -remaining_steps
        elif o.name in targets:
            if memo is None:
                after = handed_over(world, o.name)
                h = goal_cost(after, subgoals, order=order)
            else:
                after = memo.handed_over(o.name)
                h = relaxed_cost(WorldView(after), after, subgoals, order, memo)
            if h:
                rewards[o.name] = 1 - h
            else:  # as the benchmark: a zero cost earns 0 if the goal really holds, else -INF
                rewards[o.name] = 0 if all(sg.satisfied(after) for sg in subgoals) else -INF
    useful = tuple(n for n, r in rewards.items() if r > -h_now)
    return Usefulness(h_now, rewards, useful)
