"""One generated episode, end to end (spec section 5): scene, goal, the human's plan and cut-off, useful objects
and rewards, P(m | g), the true meaning, the RSA speaker's utterance and its text, A(m), A(u), A(r), the level,
the expert demonstration; written as a v2 episode dict with the benchmark's keys and key order.

Every random choice of episode `index` comes from one generator seeded by ``(seed, index)``, so an episode does
not depend on which process made it or on the others. A failed attempt (goal not fillable, plan empty or too
short, no possible meaning, ...) resamples the scene with the same generator, as the benchmark does.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..language import MeaningSpace, Pragmatics, literal_objects, meaning_prior, sample_meaning, speaker, surface_text
from ..language.speaking import hardness_level
from ..logic import Domain, load_domain
from ..world import World, obj_to_dict
from .cutoff import cut_off
from .goals import GoalNotFillable, fill_goal, goal_ids, subgoal_pddl
from .human_planner import NoPlan, apply_plan, plan_goal, plan_subgoal
from .relaxed import location_order
from .placement import Placement, load_placement
from .scene import sample_scene
from .text import expert_demo, task_description
from .useful import handed_over, relevant_objects, usefulness

QUEST = "bring_me"
MAX_ATTEMPTS = 1000


@dataclass(frozen=True)
class Generator:
    """What the generator needs of a domain: the placement facts and the goal templates."""

    placement: Placement
    domain: Domain
    goals: tuple[int, ...]
    quirks: bool = True  # model the benchmark's heuristic quirks (relaxed.py); False: plain relaxed cost
    order_key: int | None = None  # the quirks' location order: None = drawn per episode; a key = one per run

    @staticmethod
    def load(domain_dir: str | Path | None = None, goals=None, quirks: bool = True,
             order_key: int | None = None) -> "Generator":
        gen = _load(str(domain_dir) if domain_dir is not None else None, tuple(goals) if goals else None)
        if quirks and order_key is None:
            return gen
        return Generator(gen.placement, gen.domain, gen.goals, quirks=quirks, order_key=order_key)

    def slot(self, index: int) -> tuple[int, int]:
        """(goal id, task index) of episode `index`: goals cycle, as in the benchmark's own generator."""
        return self.goals[index % len(self.goals)], index // len(self.goals)


@lru_cache(maxsize=4)
def _load(domain_dir: str | None, goals: tuple[int, ...] | None) -> Generator:
    placement = load_placement(domain_dir)
    domain = load_domain(domain_dir) if domain_dir is not None else load_domain()
    known = goal_ids(domain)
    if goals:
        unknown = [g for g in goals if g not in known]
        if unknown:
            raise ValueError(f"unknown goal ids {unknown}; known: {', '.join(map(str, known))}")
    return Generator(placement, domain, goals or known)


def episode_rng(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))


def file_name(episode: dict) -> str:
    return f"task-{QUEST}-{episode['goal_idx']}-{episode['task_idx']}-{episode['level']}.json"


def _pairs(names) -> list:
    return [[n, None] for n in names]


def _choose_subgoal(world: World, obj: str, order, sub_plans, done_per_sub, rng, loc_order=None) -> int:
    """The sub-goal the meant object serves: the one whose remaining plan it shortens most (-1 if none)."""
    after = handed_over(world, obj)
    best, best_gain = -1, 0
    for k, sg in enumerate(order):
        left = len(sub_plans[k]) - done_per_sub[k]
        try:
            new = len(plan_subgoal(after, sg, rng, order=loc_order))
        except NoPlan:
            continue
        if left - new > best_gain:
            best, best_gain = k, left - new
    return best


def attempt(gen: Generator, goal_id: int, rng: np.random.Generator) -> dict | None:
    """One try at an episode of goal `goal_id`; None when this scene does not give one."""
    w0 = sample_scene(gen.placement, rng)
    try:
        goal = fill_goal(goal_id, w0, rng, gen.domain)
    except GoalNotFillable:
        return None
    order = location_order(w0, goal.subgoals, rng, key=gen.order_key) if gen.quirks else None
    try:
        plan, _ = plan_goal(w0, goal.subgoals, rng, order)
    except NoPlan:
        return None
    if len(plan) == 0:
        return None
    cut = cut_off(plan.sub_plans, [s.quantifier == "forall" for s in plan.order], rng)
    if not cut.keep:
        return None
    actions = plan.actions
    done = actions[:cut.done]
    cur = apply_plan(w0, done)
    if cur.human_holding is not None:
        return None
    use = usefulness(cur, goal.subgoals, cut.left, order)
    if not use.useful:
        return None
    space = MeaningSpace(cur, generators=use.useful)
    prior = meaning_prior(space, use.useful_rewards())
    if not prior.sum() > 0:
        return None
    prag = Pragmatics(space, prior)
    m = sample_meaning(space, prior, rng)
    am = space.objects(m)
    scored, _ = relevant_objects(cur, goal.subgoals)
    if am[0] not in scored:
        return None  # the benchmark has no hand-over operator for it: "object in meaning not correct"
    k = _choose_subgoal(cur, am[0], plan.order, plan.sub_plans, cut.subgoal_done, rng, order)
    if k < 0:
        return None
    utt = speaker(prag, m, rng)
    au = literal_objects(utt, cur)
    u = prag.utterances.index(utt)
    col = prag.tables.pragmatic[:, u]
    r = int(prag.kept[int(rng.choice(len(col), p=col / col.sum()))])
    ar = space.objects(r)
    level = hardness_level(use.useful, am, au, ar)
    sentence = surface_text(utt, cur, rng)
    target = am[int(rng.integers(len(am)))]
    return {
        "goal_idx": goal_id,
        "task_idx": None,  # set by the caller
        "initial_object_dict": {o.name: obj_to_dict(o) for o in w0},
        "current_object_dict": {o.name: obj_to_dict(o) for o in cur},
        "_goal": goal.pddl,
        "action_list": [a.to_dict() for a in done],
        "_meaning": [QUEST, space.description(m).to_dict(), None],
        "utterance": [QUEST, utt.to_dict(), None],
        "_possible_solution": [a.to_dict() for a in actions],
        "_objects_in_utterance": _pairs(au),
        "_objects_in_meaning": _pairs(am),
        "_useful_objects": _pairs(use.useful),
        "level": level,
        "_rsa_meaning": [QUEST, space.description(r).to_dict(), None],
        "_objects_in_rsa_meaning": _pairs(ar),
        "_subgoal": subgoal_pddl(plan.order[k]),
        "demo_actions": expert_demo(cur, target),
        "demo_observations_partially": [],
        "demo_observations_fully": [],
        "task_description": task_description(done, sentence),
    }


def generate_episode(gen: Generator, seed: int, index: int, max_attempts: int = MAX_ATTEMPTS) -> dict:
    """Episode number `index` of the run with base `seed`. Raises RuntimeError if no attempt succeeds."""
    goal_id, task_idx = gen.slot(index)
    rng = episode_rng(seed, index)
    for _ in range(max_attempts):
        ep = attempt(gen, goal_id, rng)
        if ep is not None:
            ep["task_idx"] = task_idx
            return ep
    raise RuntimeError(f"goal {goal_id}: no episode after {max_attempts} attempts (seed {seed}, index {index})")
