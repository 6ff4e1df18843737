"""Two reference agents: `random` (hand over any movable object) and `oracle` (privileged: plans for the true A(m)
of any task kind: the shortest plan over its (object, argument) pairs, planning/tasks.py)."""
from __future__ import annotations

import random as _random
import zlib

from ..kinds import BRING_ME
from ..planning.bfs import plan_handover
from ..planning.tasks import pairs_of, plan_task
from .registry import Decision, register


@register("random", description="hands over a random movable object (seeded by the episode id)")
class RandomAgent:
    name = "random"
    privileged = False

    def __init__(self, seed: int = 0):
        self.seed = seed

    def act(self, observation, truth=None) -> Decision:
        world = observation.world
        rng = _random.Random(zlib.crc32(f"{self.seed}:{observation.episode_id}".encode()))
        movables = sorted(n for n in world.movables if n != world.human_holding)
        if not movables:
            return Decision([], None, {"reason": "no movable object"})
        choice = rng.choice(movables)
        plan = plan_handover(world, [choice])
        return Decision(plan.actions if plan else [], choice, {"candidates": len(movables)})


@register("oracle", privileged=True, description="plans for the true meant set A(m) (for checking simulator and planner)")
class OracleAgent:
    name = "oracle"
    privileged = True

    def act(self, observation, truth=None) -> Decision:
        if truth is None:
            raise ValueError("the oracle agent needs the episode's ground truth")
        info = {"meant": list(truth.meant)}
        # a file without a meaning: a hand-over of A(m)
        plan = plan_task(observation.world, truth.kind or BRING_ME, pairs_of(truth))
        if plan is None:
            return Decision([], None, {**info, "reason": "no plan"})
        return Decision(plan.actions, plan.target, info, argument=plan.argument)
