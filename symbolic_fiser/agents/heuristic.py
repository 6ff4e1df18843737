"""`heuristic`: the benchmark's heuristic baseline (spec section 7), computed from our own parse of the sentence.

Take the types of the objects the human picked up; the candidates are the other objects of those types that the
human has not touched, intersected with A(u) (or A(u) alone if that is empty); pick one at random (seeded by the
episode id) and hand it over. The benchmark's version reads A(u) from the file; ours parses the sentence.
"""
from __future__ import annotations

import random
import zlib

from ..language import SentenceError, literal_objects, parse_sentence
from ..planning.bfs import plan_handover
from .registry import Decision, register


def heuristic_candidates(observation) -> tuple[list[str], dict]:
    world = observation.world
    touched = {a.target for a in observation.actions if a.verb in ("pick", "put")}
    types = {world[x].type for x in touched}
    by_type = sorted(n for n in world.movables if world[n].type in types and n not in touched)
    info: dict = {"picked_types": sorted(types)}
    try:
        in_u = set(literal_objects(parse_sentence(observation.sentence, world), world))
    except SentenceError as e:
        in_u, info["sentence_error"] = set(), str(e)
    both = [n for n in by_type if n in in_u]
    candidates = both or sorted(in_u) or by_type or sorted(world.movables)
    return candidates, info


@register("heuristic", description="the benchmark's heuristic baseline: picked-up types ∩ A(u), at random")
class HeuristicAgent:
    name = "heuristic"
    privileged = False

    def __init__(self, seed: int = 0):
        self.seed = seed

    def act(self, observation, truth=None) -> Decision:
        candidates, info = heuristic_candidates(observation)
        rng = random.Random(zlib.crc32(f"{self.seed}:{observation.episode_id}".encode()))
        target = rng.choice(candidates) if candidates else None
        info["candidates"] = len(candidates)
        plan = plan_handover(observation.world, [target]) if target else None
        return Decision(plan.actions if plan else [], target, info)
