"""One generated episode, end to end (spec sections 5 and 10): scene, goal, the human's plan and cut-off, useful
objects and rewards, P(m | g), the true meaning, the RSA speaker's utterance and its text, A(m), A(u), A(r), the
level, the expert demonstration; written as an episode dict with the benchmark's keys and key order.

The instruction kind is a value (the registry's `symbolic_fiser.kinds.Kind`): bring_me runs the v2 path (hand-over rewards, `language.speak`'s
pieces); a kind with an argument (move_to, change_state) scores (object, argument) pairs by the robot's operators
(`operators.py`) and speaks with `speech.speak_kind`. A run cycles through its (kind, goal) pairs.

Every random choice of episode `index` comes from one generator seeded by ``(seed, index)``, so an episode does
not depend on which process made it or on the others. A failed attempt (goal not fillable, plan empty or too
short, no possible meaning, ...) resamples the scene with the same generator, as the benchmark does.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ..kinds import CHANGE_STATE, Kind, kind_of
from ..language import MeaningSpace, Pragmatics, literal_objects, meaning_prior, sample_meaning, speaker, surface_text
from ..language.speaking import hardness_level
from ..logic import Domain, load_domain
from ..planning.human_strips import Budget, BudgetSpent
from ..world import World
from .general import EPISODE_BUDGET, attempt_general, cut_plan, kind_episode, speak_pair
from .goals import GoalNotFillable, fill_goal, goal_ids
from .human_planner import NoPlan, plan_goal, plan_subgoal
from .kinds import DEFAULT_KINDS, Tasks, kind_possible, load_tasks
from .operators import pair_usefulness
from .relaxed import location_order
from .placement import Placement, load_placement
from .scene import sample_scene
from .record import episode_record
from .text import expert_demo
from .useful import handed_over, relevant_objects, usefulness

QUEST = "bring_me"  # the default kind
MAX_ATTEMPTS = 1000


class NoEpisode(RuntimeError):
    """No episode for this index: every try failed, or the episode's search budget ran out. A run leaves the
    index out and goes on (run.py)."""

    def __init__(self, message: str, kind: str, goal: int, index: int):
        super().__init__(message)
        self.kind, self.goal, self.index = kind, goal, index


@dataclass(frozen=True)
class Generator:
    """What the generator needs of a domain: the placement facts and the goal templates."""

    placement: Placement
    domain: Domain
    goals: tuple[int, ...]
    quirks: bool = True  # model the benchmark's heuristic quirks (relaxed.py); False: plain relaxed cost
    order_key: int | None = None  # the quirks' location order: None = drawn per episode; a key = one per run
    kinds: tuple[str, ...] = DEFAULT_KINDS
    tasks: Tasks | None = None
    full_domain: Domain | None = None  # every template (the goals outside v2 are filled from it)
    v2_goals: frozenset = frozenset()  # the goals the v2 path serves (bring_me, move_to)
    impossible: tuple = ()  # (kind, goal) pairs of kinds × goals the benchmark can never pose: left out

    @staticmethod
    def load(domain_dir: str | Path | None = None, goals=None, quirks: bool = True,
             order_key: int | None = None, kinds=None) -> "Generator":
        kinds = tuple(kinds) if kinds else DEFAULT_KINDS
        gen = _load(str(domain_dir) if domain_dir is not None else None, tuple(goals) if goals else None, kinds)
        if quirks and order_key is None:
            return gen
        return Generator(gen.placement, gen.domain, gen.goals, quirks=quirks, order_key=order_key,
                         kinds=gen.kinds, tasks=gen.tasks, full_domain=gen.full_domain, v2_goals=gen.v2_goals,
                         impossible=gen.impossible)

    @property
    def pairs(self) -> tuple[tuple[str, int], ...]:
        """The (kind, goal) pairs a run cycles through: every goal of the first kind, then of the next (without
        the `impossible` ones)."""
        skip = set(self.impossible)
        return tuple((k, g) for k in self.kinds for g in self.goals if (k, g) not in skip)

    def slot(self, index: int) -> tuple[int, int]:
        """(goal id, task index) of episode `index`: (kind, goal) pairs cycle, as in the benchmark's own
        generator (one kind: the goals cycle)."""
        _, goal, task = self.kind_slot(index)
        return goal, task

    def kind_slot(self, index: int) -> tuple[str, int, int]:
        """(kind, goal id, task index) of episode `index`."""
        pairs = self.pairs
        kind, goal = pairs[index % len(pairs)]
        return kind, goal, index // len(pairs)


@lru_cache(maxsize=8)
def _load(domain_dir: str | None, goals: tuple[int, ...] | None, kinds: tuple[str, ...] = DEFAULT_KINDS
          ) -> Generator:
    placement = load_placement(domain_dir)
    domain = load_domain(domain_dir) if domain_dir is not None else load_domain()
    tasks = load_tasks(domain_dir)
    for k in kinds:
        kind_of(k)  # raises on an unknown kind
    full = domain.goal_space("full")
    default = goal_ids(domain)
    known = goal_ids(full)
    if goals:
        unknown = [g for g in goals if g not in known]
        if unknown:
            raise ValueError(f"unknown goal ids {unknown}; known: {', '.join(map(str, known))}")
    goals = goals or default
    impossible = tuple((k, g) for k in kinds for g in goals
                       if not kind_possible(kind_of(k), full.patterns[g], placement, tasks))
    if len(impossible) == len(kinds) * len(goals):
        raise ValueError(f"no goal of {', '.join(map(str, goals))} can pose {', '.join(kinds)} (change_state needs "
                         "a state a robot verb sets on a movable object: goals "
                         + ", ".join(str(t.id) for t in full.templates
                                     if kind_possible(CHANGE_STATE, full.patterns[t.id], placement,
                                                      tasks)) + ")")
    return Generator(placement, domain, goals, kinds=kinds, tasks=tasks, full_domain=full,
                     v2_goals=frozenset(default), impossible=impossible)


def episode_rng(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(index)]))


def file_name(episode: dict) -> str:
    return f"task-{episode['_meaning'][0]}-{episode['goal_idx']}-{episode['task_idx']}-{episode['level']}.json"


def _pairs(names) -> list:
    """Bring-me objects as (object, argument) pairs."""
    return [(n, None) for n in names]


def _choose_subgoal(world: World, obj: str, order, sub_plans, done_per_sub, rng, loc_order=None,
                    after: World | None = None) -> int:
    """The sub-goal the meant object serves: the one whose remaining plan it shortens most (-1 if none).
    `after`: the world after the robot's operator on it (default: its hand-over)."""
    after = handed_over(world, obj) if after is None else after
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


@dataclass(frozen=True)
class _Cut:
    """What every kind shares of an attempt: the scene, the goal, the plan, the cut-off and the world then."""

    w0: World
    goal: object
    order: object
    plan: object
    cut: object
    done: list
    cur: World


def _plan_and_cut(gen: Generator, goal_id: int, rng: np.random.Generator) -> _Cut | None:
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
    c = cut_plan(w0, plan, [s.quantifier == "forall" for s in plan.order], rng)
    if c is None:
        return None
    return _Cut(w0, goal, order, plan, *c)


def attempt_kind(gen: Generator, kind: Kind, goal_id: int, rng: np.random.Generator) -> dict | None:
    """One try at an episode of a kind with an argument (move_to, change_state); None when this scene does not
    give one (as the benchmark, which then samples another scene)."""
    c = _plan_and_cut(gen, goal_id, rng)
    if c is None:
        return None
    cur, goal, plan, cut = c.cur, c.goal, c.plan, c.cut
    use = pair_usefulness(kind, cur, goal.subgoals, cut.left, gen.tasks, c.order)
    said = speak_pair(gen, kind, cur, goal.subgoals, use, rng)
    if said is None:
        return None
    spoken, op = said
    k = _choose_subgoal(cur, op.obj, plan.order, plan.sub_plans, cut.subgoal_done, rng, c.order, after=op.after)
    if k < 0:
        return None
    return kind_episode(gen, kind, goal_id, c.w0, cur, goal, plan, c.done, plan.order[k], spoken, use, rng)


def attempt(gen: Generator, goal_id: int, rng: np.random.Generator) -> dict | None:
    """One try at a bring_me episode of goal `goal_id`; None when this scene does not give one."""
    c = _plan_and_cut(gen, goal_id, rng)
    if c is None:
        return None
    w0, goal, order, plan, cut, done, cur = c.w0, c.goal, c.order, c.plan, c.cut, c.done, c.cur
    actions = plan.actions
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
    return episode_record(goal_id, w0, cur, goal.pddl, done, actions,
                          meaning=[QUEST, space.description(m).to_dict(), None],
                          utterance=[QUEST, utt.to_dict(), None],
                          rsa_meaning=[QUEST, space.description(r).to_dict(), None], in_utterance=_pairs(au),
                          meant=_pairs(am), useful=_pairs(use.useful), in_rsa_meaning=_pairs(ar), level=level,
                          subgoal=plan.order[k], demo=expert_demo(cur, target), sentence=sentence)


def generate_episode(gen: Generator, seed: int, index: int, max_attempts: int = MAX_ATTEMPTS) -> dict:
    """Episode number `index` of the run with base `seed`. Raises RuntimeError if no attempt succeeds."""
    kind_name, goal_id, task_idx = gen.kind_slot(index)
    kind = kind_of(kind_name)
    rng = episode_rng(seed, index)
    if goal_id in gen.v2_goals and kind.argument in ("none", "destination"):
        def one():
            return attempt(gen, goal_id, rng) if not kind.has_argument else attempt_kind(gen, kind, goal_id, rng)
    else:
        budget = Budget(EPISODE_BUDGET)

        def one():
            return attempt_general(gen, kind, goal_id, rng, budget)
    try:
        for _ in range(max_attempts):
            ep = one()
            if ep is not None:
                ep["task_idx"] = task_idx
                return ep
    except BudgetSpent:
        raise NoEpisode(f"{kind_name} on goal {goal_id}: no episode within the search budget of "
                        f"{EPISODE_BUDGET} expansions (seed {seed}, index {index})", kind_name, goal_id, index) from None
    raise NoEpisode(f"{kind_name} on goal {goal_id}: no episode after {max_attempts} attempts "
                    f"(seed {seed}, index {index})", kind_name, goal_id, index)
