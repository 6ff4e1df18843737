"""One episode of any kind on a goal outside v2 (spec section 10): the human plans with the grounded STRIPS domain
and FF (`planning/human_strips.py`, states and tools included), the robot's operators of the kind are scored with FF's
cost of the rest of the goal, and the meaning, the utterance and the reading come from `speech.speak_kind` (with
bring_me as the kind without an argument). The 25 v2 goals keep the v2 path (pipeline.attempt, byte-identical
output; move_to there scores with relaxed.py's cost and its heuristic quirks).
"""
from __future__ import annotations

import numpy as np

from ..kinds import Kind
from ..language import surface_text
from ..planning.expert import expert_demo as benchmark_expert
from ..planning.human_strips import HumanDomain, NoPlan
from ..planning.tasks import expert_plan
from ..world import World
from .cutoff import cut_off
from .goals import GoalNotFillable, fill_goal, subgoal_pddl
from .human_planner import HumanPlan, apply_plan
from .operators import PairUsefulness, RobotOp, arguments, pair_usefulness, relevance
from .record import episode_record
from .scene import sample_scene
from .speech import KindSpoken, speak_kind
from .text import kind_sentence

MAX_EXPANSIONS = 3000  # per sub-goal search: a scene whose plan needs more is resampled
EPISODE_BUDGET = 60000  # search expansions per episode over all its tries (tens of seconds at most)


class KindNotPossible(ValueError):
    """The kind can never be posed on this goal (as the benchmark's generator, which then loops forever)."""


def _state_on_movables(world: World, subgoals) -> bool:
    for sg in subgoals:
        if sg.subject_states and any(not world[x].is_location for x in sg.subjects(world)):
            return True
        if sg.target_states and any(not world[t].is_location for t in sg.candidate_targets(world)):
            return True
    return False


def _plan(domain: HumanDomain, world: World, subgoals, rng, budget=None) -> HumanPlan:
    order = [subgoals[i] for i in rng.permutation(len(subgoals))]
    plans = []
    for sg in order:
        ops = domain.plan(domain.state_of(world), domain.clauses([sg]), rng, MAX_EXPANSIONS, budget)
        acts = tuple(op.action() for op in ops)
        world = apply_plan(world, acts)
        plans.append(acts)
    return HumanPlan(tuple(order), tuple(plans))


def _choose_subgoal(domain: HumanDomain, after: World, plan: HumanPlan, done_per_sub, rng, budget=None) -> int:
    """The sub-goal whose remaining plan the robot's operator shortens most (-1 if none), each re-planned from
    the world after the operator (trajectory_generator.get_subgoal)."""
    best, gain = -1, 0
    for k, sg in enumerate(plan.order):
        left = len(plan.sub_plans[k]) - done_per_sub[k]
        try:
            new = len(domain.plan(domain.state_of(after), domain.clauses([sg]), rng, MAX_EXPANSIONS, budget))
        except NoPlan:
            continue
        if left - new > gain:
            best, gain = k, left - new
    return best


def kind_expert(world: World, kind: Kind, target: str, argument) -> list[str] | None:
    """The robot's expert demonstration for one meant pair: the benchmark's recipe (planning.expert, its places
    and tools as data), or, where the recipe does not apply (a tool or place the scene lacks), the robot
    planner's shortest plan (planning.tasks.expert_plan); None if neither has one."""
    demo = benchmark_expert(world, kind.name, target, argument)
    if demo is not None:
        return list(demo)
    p = expert_plan(world, kind.name, target, argument)
    return list(p.actions) if p is not None else None


def speak_pair(gen, kind: Kind, world: World, subgoals, use: PairUsefulness, rng: np.random.Generator
               ) -> tuple[KindSpoken, RobotOp] | None:
    """What the human means and says of the kind's useful pairs (`speech.speak_kind`), with the robot's operator
    on the first meant pair; None when no pair is useful, nothing is said, or the meant pair has no operator
    (the benchmark's "object in meaning not correct")."""
    if not use.useful:
        return None
    args = arguments(kind, world, subgoals, gen.tasks)
    spoken = speak_kind(kind, world, use, args, rng)
    if spoken is None:
        return None
    op = use.ops.get(spoken.meant[0])
    if op is None:
        return None
    return spoken, op


def kind_episode(gen, kind: Kind, goal_id: int, w0: World, cur: World, goal, plan, done, subgoal,
                 spoken: KindSpoken, use: PairUsefulness, rng: np.random.Generator) -> dict | None:
    """The episode of a kind's attempt once the meant object's sub-goal is chosen: the sentence, the target
    and the expert's demonstration for it (None without one), the file's fields (`record.episode_record`)."""
    if kind.argument == "none":
        sentence = surface_text(spoken.utterance, cur, rng)
    else:
        particles = {v.name: v.particle for v in gen.tasks.verbs.values()}
        sentence = kind_sentence(kind.name, spoken.utterance, spoken.said_argument, cur, rng, particles)
    target, arg = spoken.meant[int(rng.integers(len(spoken.meant)))]
    demo = kind_expert(cur, kind, target, arg)
    if demo is None:
        return None
    return episode_record(goal_id, w0, cur, goal.pddl, done, plan.actions,
                          meaning=[kind.name, spoken.meaning.to_dict(), spoken.argument],
                          utterance=[kind.name, spoken.utterance.to_dict(), spoken.said_argument],
                          rsa_meaning=[kind.name, spoken.reading.to_dict(), spoken.reading_argument],
                          in_utterance=spoken.in_utterance, meant=spoken.meant, useful=use.useful,
                          in_rsa_meaning=spoken.in_reading, level=spoken.level, subgoal=subgoal, demo=demo,
                          sentence=sentence)


def cut_plan(w0: World, plan: HumanPlan, is_forall, rng: np.random.Generator):
    """The human's cut-off of `plan` from `w0` (`cutoff.cut_off`; `is_forall[k]`: the plan's k-th sub-goal counts
    as ∀): (the cut-off, the actions done, the world then), or None when the rule drops the episode or the
    human would stop holding an object."""
    cut = cut_off(plan.sub_plans, is_forall, rng)
    if not cut.keep:
        return None
    done = plan.actions[:cut.done]
    cur = apply_plan(w0, done)
    if cur.human_holding is not None:
        return None
    return cut, done, cur


def attempt_general(gen, kind: Kind, goal_id: int, rng: np.random.Generator, budget=None) -> dict | None:
    """One try; None when this scene does not give an episode. `budget` (a `human_strips.Budget`): the
    episode's search expansions over all its tries; BudgetSpent when it runs out."""
    w0 = sample_scene(gen.placement, rng)
    try:
        goal = fill_goal(goal_id, w0, rng, gen.full_domain)
    except GoalNotFillable:
        return None
    subgoals = goal.subgoals
    if kind.argument == "verb" and not _state_on_movables(w0, subgoals):
        raise KindNotPossible(f"change_state on goal {goal_id}: the goal has no state on a movable object, so no "
                              "robot state operator is ever useful (the benchmark's generator loops here)")
    names = [o.name for o in w0]
    rank = {names[i]: r for r, i in enumerate(rng.permutation(len(names)))}  # this episode's operator order
    human = HumanDomain(w0, subgoals, rank=rank, branch="final")
    try:
        plan = _plan(human, w0, subgoals, rng, budget)
    except NoPlan:
        return None
    if len(plan) == 0:
        return None
    c = cut_plan(w0, plan, ["forall" in subgoal_pddl(s) for s in plan.order], rng)
    if c is None:
        return None
    cut, done, cur = c
    # the scorer tracks what the robot's scored operators can change: for a hand-over, the object the human then
    # holds (and must set down); the other kinds act on objects the goal involves or on nothing it reads
    extra = relevance(cur, subgoals, gen.tasks).movable if kind.argument == "none" else ()
    scorer = HumanDomain(cur, subgoals, extra=extra, rank=rank, branch="final")
    cost = scorer.ff_from(cur)

    use = pair_usefulness(kind, cur, subgoals, cut.left, gen.tasks, cost=cost)
    said = speak_pair(gen, kind, cur, subgoals, use, rng)
    if said is None:
        return None
    spoken, op = said
    k = _choose_subgoal(human, op.after, plan, cut.subgoal_done, rng, budget)
    if k < 0:
        return None
    return kind_episode(gen, kind, goal_id, w0, cur, goal, plan, done, plan.order[k], spoken, use, rng)
