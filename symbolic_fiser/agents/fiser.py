"""The full agent and its ablations: plan recognition → pragmatic listener → decision → breadth-first plan.

* `fiser`: P(goal | actions) from plan recognition; per-goal speakers (each goal's own P(m | g)) inverted by the
  depth-10 RSA listener over the sentence, which also updates P(goal); hand over the object most likely to
  succeed within the step limit (`choose_expected`: in A(m), and no farther than the expert's plan for a random
  member of A(m)). Each kept goal's reward tables are the generator's for its template (`goal_tables`, the
  source goal-oracle also uses); `fiser-relaxed-tables` keeps the tables before (relaxed cost, world-order h_FF,
  serving mask on every goal).
* `fiser-mixture`: one RSA recursion over the mixture prior Σ_g P(g | obs) · P(m | g).
* `fiser-literal`: the same goal prior, literal listener (L_0) instead of the pragmatic one.
* `fiser-nogoal`: RSA with an uninformative context (every object possible, equal reward): no plan recognition.
* `goal-oracle` (privileged): the same listener given the true goal instead of the posterior: how far the
  listener alone can go once the goal is known. Its reward tables are the generator's for the goal's template
  (`inference.pair_rewards.table_mixture`: on a template outside v2, h_FF over the operator orders the
  generator draws per episode, and no serving mask; on a v2 template the relaxed cost over location orders).
* `tied-goal-oracle` (privileged, diagnostic): the true goal together with every goal the actions cannot tell
  from it (equal prior and likelihood under the plan-recognition model), then the sentence as in `fiser`: the
  most an agent that reads only the actions and the sentence can reach if plan recognition were exact.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from ..evaluation.plan_metrics import plan_digest
from ..inference import infer_goals
from ..inference.kind_prior import condition_on_kind
from ..inference.pair_rewards import TABLE_SAMPLES, ff_scored, table_mixture
from ..inference.rewards import ORDER_SAMPLES
from ..kinds import kind_of
from ..language import listen_observation
from ..language.task_listener import listen_task
from ..language.task_reading import read_task
from ..planning.bfs import plan_lengths, plan_handover
from ..planning.tasks import plan_task
from ..planning.cost import CostModel
from ..ranking import at_least, order, snap
from .registry import Decision, register

#: The listener's context keeps the most probable goals holding this much posterior mass (at most MAX_GOALS).
CONTEXT_MASS = 0.999
MAX_GOALS = 64
#: Goals lighter than this in the context get their reward tables from 2 location orders, not ORDER_SAMPLES
FEW_ORDERS_BELOW = 0.05
#: Goals lighter than FEW_ORDERS_BELOW whose template is scored with h_FF get their tables from this many operator
#: orders (TABLE_SAMPLES for the others): h_FF per order is most of the cost of their tables
LIGHT_FF_ORDERS = 1
#: Weight a template's sampled operator orders by the human's actions (`inference.order_evidence.RankEvidence`:
#: the generator plans the human under the order it scores the robot's operators with), at this rationality
#: (per unit of h_FF), when the config's order evidence is on
RANK_EVIDENCE = False
RANK_BETA = 2.0
#: Which alternative of a clause h_FF extracts on the tables of a template scored with h_FF
#: (`planning.human_strips.HumanDomain`'s `branch`): "earliest". The benchmark's rule, "final" (its
#: StripsHFFHeuristic reads the goal at the last planning-graph level; our generator does the same), reproduces
#: the generator's own table given its order, but by the rule fixed before the test (gains >= losses on 109
#: generated episodes of every goal and kind, seed 5203) it lost 1 / 2 and was not adopted; it is the variant
#: `fiser-final-tables` (docs/language.md, "Session 10")
TABLE_BRANCH = "earliest"
#: On a template scored with h_FF, the generator's remaining steps (the rest of its human plan, which prices and
#: may make useful the pairs it does not score) as the cost model's estimate + offset: (offset, probability),
#: the distribution of (remaining − estimate) measured on generated episodes (seeds 5201-5202, 199 episodes on
#: h_FF templates; tails folded into ±4). None: the estimate alone.
REMAINING_OFFSETS = None
MEASURED_OFFSETS = ((-4, 0.16), (-3, 0.035), (-2, 0.06), (-1, 0.126), (0, 0.322), (1, 0.101), (2, 0.146),
                    (3, 0.025), (4, 0.025))
#: At most this many (goal, reward table) components get their own RSA speaker in the per-goal listener.
LISTENER_MAX_GOALS = 32
#: The goal space the command line's agents recognise plans in unless told another (`--goal-space`): the whole
#: benchmark's 69 templates. "v2" is the v2 benchmark's declared space (its 25 pick-and-place goals): the v2
#: figures are measured with it, as the v2 data set poses only those goals. A library caller names the space
#: (`registry.get(name, goal_space="full")`, `FiserAgent(goal_space="full")`); without one an agent uses its
#: domain's default space (the packaged domain's: v2).
GOAL_SPACE = "full"
#: Objects whose listener score is within this fraction of the best count as tied; the shortest plan wins.
NEAR_TIE = 0.05


@dataclass(frozen=True)
class GoalHypothesis:
    """A goal given from outside plan recognition (the goal-oracle's true goal)."""

    subgoals: tuple
    key: str = "given"
    template_id: int | None = None  # the goal's template (the episode's goal_idx), when known


def choose(names: Sequence[str], scores: np.ndarray, world, near_tie: float = NEAR_TIE) -> tuple[str | None, dict]:
    """The object to hand over: the highest score; among objects within `near_tie` of it, the shortest
    hand-over plan (then the higher score, then the object's name). Scores are compared through
    `ranking` (tolerance `ranking.TOL`), never by their last bits."""
    scores = np.asarray(scores, dtype=np.float64)
    if scores.size == 0 or not scores.max() > 0:
        return None, {"near_ties": []}
    best = scores.max()
    near = [int(i) for i in np.flatnonzero(at_least(scores, best * (1 - near_tie)))]
    lengths = plan_lengths(world, [names[i] for i in near])
    L = [lengths.get(names[i], 10**6) for i in near]
    ranked = [near[k] for k in order(-np.asarray(L, dtype=np.float64), [names[i] for i in near],
                                     -snap(scores[near]))]
    pick = names[ranked[0]]
    return pick, {"near_ties": [{"object": names[i], "score": float(scores[i]),
                                 "plan_length": lengths.get(names[i])} for i in ranked[:8]]}


def choose_expected(result, world, which: str = "pragmatic", near_tie: float = NEAR_TIE,
                    min_share: float = 1e-4) -> tuple[str | None, dict]:
    """The object most likely to succeed within the step limit, which is the expert's plan length for a random
    member of A(m): E(o) = Σ_m L(m | u) · [o ∈ A(m)] · |{x ∈ A(m): len(x) ≥ len(o)}| / |A(m)|, over the meanings
    holding the listener's mass (`min_share` of the best). Falls back to `choose` without a meaning posterior."""
    scores = getattr(result, which)
    pr = result.meaning_weights
    if which != "pragmatic" or pr is None or result.extension is None or not np.sum(pr) > 0:
        return choose(result.names, scores, world, near_tie)
    pr = np.asarray(pr, dtype=np.float64)
    rows = np.flatnonzero(at_least(pr, pr.max() * min_share))
    ext = np.asarray(result.extension[rows], dtype=bool)
    cols = np.flatnonzero(ext.any(axis=0))
    if cols.size == 0:
        return choose(result.names, scores, world, near_tie)
    names = [result.names[j] for j in cols]
    lengths = plan_lengths(world, names)
    big = 10**6
    L = np.array([lengths.get(n, big) for n in names], dtype=np.float64)
    E_ = ext[:, cols].astype(np.float64)
    ge = (L[:, None] >= L[None, :]).astype(np.float64)  # x × o: len(x) ≥ len(o)
    frac = (E_ @ ge) / np.maximum(E_.sum(axis=1, keepdims=True), 1)
    w = pr[rows] / pr[rows].sum()
    value = (w[:, None] * E_ * frac).sum(axis=0)
    value[L >= big] = 0.0
    if not value.max() > 0:
        return choose(result.names, scores, world, near_tie)
    sc = np.asarray(scores, dtype=np.float64)[cols]
    # highest value, then the shortest plan, then the higher listener score, then the name: values and scores
    # compared through `ranking` (one tolerance), so the last bits of a float never decide
    ranked = order(value, names, L, -snap(sc))
    pick = names[ranked[0]]
    return pick, {"rule": "expected-success", "near_ties": [
        {"object": names[k], "value": float(value[k]), "score": float(sc[k]),
         "plan_length": lengths.get(names[k])} for k in ranked[:8]]}


def context_goals(posterior, mass: float = CONTEXT_MASS, max_goals: int = MAX_GOALS) -> list[int]:
    """Indices of the most probable goals holding `mass` of the posterior (at most `max_goals`)."""
    return posterior.most_probable(mass, max_goals)


def context_mixture(posterior, keep: Sequence[int]) -> list:
    """[(P(g | obs), rewards_g)] for the goals `keep` (weights renormalised over them)."""
    total = float(np.sum(posterior.probs[list(keep)])) or 1.0
    return [(float(posterior.probs[i]) / total, posterior.rewards(posterior.goals[i])) for i in keep]


def context_components(posterior, keep: Sequence[int]) -> tuple[list, list[int]]:
    """[(P(g | obs) · P(table | g), rewards)] over the goals `keep` and each goal's generator reward tables
    (`GoalPosterior.reward_mixture`: one per distinct outcome of the unknown location order), and for each
    component the index (into `keep`) of its goal."""
    total = float(np.sum(posterior.probs[list(keep)])) or 1.0
    mixture, owner = [], []
    for k, i in enumerate(keep):
        wg = float(posterior.probs[i]) / total
        heavy = wg >= FEW_ORDERS_BELOW
        samples = ORDER_SAMPLES if heavy else 2  # light goals: fewer location orders (and no order evidence)
        for wc, rewards in posterior.reward_mixture(posterior.goals[i], samples, evidence=heavy).components:
            mixture.append((wg * wc, {x: float(v) for x, v in rewards.items()}))
            owner.append(k)
    return mixture, owner


def serving_objects(model: CostModel, goal) -> set[str]:
    """Objects whose hand-over can serve one of `goal`'s unfinished sub-goals (the generator keeps an episode
    only when the meant meaning's first object shortens some sub-goal's plan): the objects a sub-goal still
    needs, and its movable target candidates."""
    out: set[str] = set()
    for sub, p in zip(goal.subgoals, model.parts(goal)):
        if p.satisfied:
            continue
        out.update(p.candidates)
        out.update(t for t in model.candidate_targets(sub) if model.world[t].movable)
    return out


def goal_tables(post, goal, kind: str, ff: bool, samples: int = TABLE_SAMPLES, relaxed_samples: int = ORDER_SAMPLES,
                evidence: bool = True, branch: str = TABLE_BRANCH) -> list:
    """[(weight, {(object, argument): reward})]: one goal's useful pairs for a task kind as the generator scores
    its template (`ff`: `inference.pair_rewards.ff_scored`), the one table source of `goal-oracle` (the true
    goal) and `fiser` (each goal it keeps). With `ff` (a template outside v2): h_FF over the human's STRIPS
    domain (extraction `branch`, default TABLE_BRANCH), mixed over `samples` operator orders (`table_mixture`;
    weighted by the human's actions with RANK_EVIDENCE, each spread over REMAINING_OFFSETS when set: both off);
    move_to on a v2 template: over `samples` location orders, weighted by the human's actions when `evidence`
    and the config say so; bring_me on a v2 template: the relaxed cost's tables (`GoalPosterior.reward_mixture`
    over `relaxed_samples` orders). A v2 template poses no change_state: scored with h_FF as the rest. Orders
    under which no pair is useful are dropped (the episode exists, so its goal had one); when none is left a
    hand-over falls back to the cost model's tables and a task gets none (its listener falls back to the
    words)."""
    def relaxed():
        mix = post.reward_mixture(goal, relaxed_samples, evidence=evidence)  # (the defaults: one cache entry)
        return [(w, {(x, None): float(r) for x, r in t.items()}) for w, t in mix.components]
    k = kind_of(kind)
    if not k.has_argument and not ff:  # a hand-over on a v2 template: the relaxed cost's tables
        return relaxed()
    if k.argument != "destination" and not ff:  # v2 templates pose only bring_me and move_to
        ff = True
    order_ev = None
    if evidence and post.config.order_evidence and post.trajectory is not None:
        from ..inference.order_evidence import OrderEvidence, RankEvidence
        if not ff:
            order_ev = OrderEvidence(post.trajectory, goal.subgoals, beta=post.config.order_beta)
        elif RANK_EVIDENCE:
            order_ev = RankEvidence(post.trajectory, goal.subgoals, beta=RANK_BETA, branch=branch)
    mix = table_mixture(kind, post.model.world, post.initial_world, goal.subgoals,
                        int(post.model.plan_cost(goal)), ff, samples, evidence=order_ev, branch=branch,
                        remaining_offsets=REMAINING_OFFSETS if ff else None)
    mix = [(w, t) for w, t in mix if t]
    total = sum(w for w, _ in mix)
    if total > 0:
        return [(w / total, t) for w, t in mix]
    # none is useful under any order drawn (our h_FF is not the benchmark's FF: e.g. it can charge a hand-over
    # the put-down the benchmark's does not)
    return relaxed() if not k.has_argument else []


def goal_serving(post, goal, ff: bool, mask: bool = True):
    """The objects a meaning's first object must be among for `goal` (None: no mask): `serving_objects`, the
    generator's rejection of meanings that serve no sub-goal, on a v2 template; none on the others (`ff`), where
    the generator's test (its human planner's sub-goal plan shortens) keeps tools and state operators that
    `serving_objects` (pick-and-place) would drop."""
    if not mask or ff:
        return None
    return serving_objects(post.model, goal)


def generator_components(posterior, keep: Sequence[int], kind: str, domain, mask: bool = True,
                         branch: str = TABLE_BRANCH) -> tuple:
    """The context of the goals `keep` from each goal's generator tables (`goal_tables`): [(P(g | obs) ·
    P(table | g), {(object, argument): reward})], the index (into `keep`) of each component's goal, and per
    component the objects serving its goal (`goal_serving`; None: no mask). Goals lighter than
    FEW_ORDERS_BELOW get fewer orders and no order evidence: LIGHT_FF_ORDERS on a template scored with h_FF,
    2 on a v2 template (as in `context_components`); a goal with no useful task pair gets no component."""
    total = float(np.sum(posterior.probs[list(keep)])) or 1.0
    hand_over = not kind_of(kind).has_argument
    mixture, owner, serving = [], [], []
    for k, i in enumerate(keep):
        goal = posterior.goals[i]
        wg = float(posterior.probs[i]) / total
        heavy = wg >= FEW_ORDERS_BELOW
        ff = ff_scored(domain, goal.template_id)
        samples = TABLE_SAMPLES if heavy else LIGHT_FF_ORDERS if ff else 2
        tables = goal_tables(posterior, goal, kind, ff, samples, ORDER_SAMPLES if heavy else 2, evidence=heavy,
                             branch=branch)
        serve = goal_serving(posterior, goal, ff, mask)
        for wc, t in tables:
            if t or hand_over:  # (an empty hand-over table stays, as in `context_components`)
                mixture.append((wg * wc, t))
                owner.append(k)
                serving.append(serve)
    if not mask or all(s is None for s in serving):
        serving = None
    return mixture, owner, serving


def per_goal(weights, owner: Sequence[int], n: int) -> list[float]:
    """Sum component weights back to their goals."""
    out = [0.0] * n
    for w, k in zip(weights, owner):
        out[k] += float(w)
    return out


def sentence_subgoals(posterior, keep: Sequence[int], goal_weights, names, scores, k: int = 5) -> dict:
    """The goal and remaining-sub-goal posteriors once the sentence is heard: P(g | actions, sentence) from the
    per-goal listener (`goal_weights`, over the goals `keep`), and the meant object's sub-goal from
    `GoalPosterior.qsvo(meant=...)` with the listener's P(object meant) (`names`, `scores`)."""
    probs = np.zeros(len(posterior.goals))
    total = float(np.sum(goal_weights)) or 1.0
    probs[list(keep)] = np.asarray(goal_weights, dtype=np.float64) / total
    heard = posterior.reweighted(probs)
    meant = {x: float(s) for x, s in zip(names, np.asarray(scores, dtype=np.float64)) if s > 0}
    qsvo = heard.qsvo(meant=meant) if meant else heard.qsvo()
    from ..evaluation.plan_metrics import subgoal_row
    return {"qsvo": [{"qsvo": list(q), "p": p} for q, p in list(qsvo.items())[:k]],
            "top_goals": [{"key": g.key, "name": getattr(g, "name", g.key), "p": p,
                           "subgoals": [subgoal_row(s) for s in g.subgoals]} for g, p in heard.top(k) if p > 0]}


def task_components(posterior, keep: Sequence[int], kind: str, mask_serving: bool = True):
    """[(P(g | obs), {(object, argument): reward})] over the goals `keep`, from plan recognition's useful pairs
    of the kind (`GoalPosterior.pair_rewards`), and per component the objects serving its goal (None: no
    mask), and the posterior index of each component's goal. Goals with no useful pair are left out (their
    P(m | g) is 0 everywhere)."""
    total = float(np.sum(posterior.probs[list(keep)])) or 1.0
    mixture, goals = [], []
    for i in keep:
        rewards = posterior.pair_rewards(posterior.goals[i], kind).rewards
        if rewards:
            mixture.append((float(posterior.probs[i]) / total, {p: float(r) for p, r in rewards.items()}))
            goals.append(i)
    serving = None
    if mask_serving and mixture:
        serving = [serving_objects(posterior.model, posterior.goals[i]) for i in goals]
    return mixture, serving, goals


def _task_actions(world, kind: str, pair) -> list[str] | None:
    plan = plan_task(world, kind, [pair])
    return None if plan is None else plan.actions


def choose_task(result, world, which: str = "pragmatic", min_share: float = 1e-4):
    """The (object, argument) pair most likely to succeed within the step limit (the expert's plan for a random
    member of A(m)), as `choose_expected` for hand-overs: E(p) = Σ_m L(m | u) · [p ∈ A(m)] · |{x ∈ A(m):
    len(x) ≥ len(p)}| / |A(m)|; ties: the shorter plan, the higher listener score, the pair's name. Returns
    ((object, argument), actions) or None, and the decision's info."""
    pr = result.meaning_weights if which == "pragmatic" else result.literal_weights
    by_meaning = pr is not None and result.extension is not None and np.sum(pr) > 0
    if by_meaning:  # the pairs of the meanings holding the listener's mass
        pr = np.asarray(pr, dtype=np.float64)
        rows = np.flatnonzero(at_least(pr, pr.max() * min_share))
        cols = np.flatnonzero(np.asarray(result.extension[rows], dtype=bool).any(axis=0))
    else:
        cols = np.flatnonzero(np.asarray(getattr(result, which)) > 0)
    pairs = [result.pairs[j] for j in cols]
    if not pairs:
        return None, {"rule": "expected-success", "near_ties": []}
    plans = {p: _task_actions(world, result.kind.name, p) for p in pairs}
    big = 10**6
    L = np.array([len(plans[p]) if plans[p] is not None else big for p in pairs], dtype=np.float64)
    score = np.asarray(getattr(result, which), dtype=np.float64)[cols]
    if by_meaning:
        E_ = np.asarray(result.extension[rows][:, cols], dtype=np.float64)
        ge = (L[:, None] >= L[None, :]).astype(np.float64)
        frac = (E_ @ ge) / np.maximum(E_.sum(axis=1, keepdims=True), 1)
        w = pr[rows] / pr[rows].sum()
        value = (w[:, None] * E_ * frac).sum(axis=0)
    else:
        value = score.copy()
    value[L >= big] = 0.0
    if not value.max() > 0:
        return None, {"rule": "expected-success", "near_ties": []}
    keys = [f"{o}|{a}" for o, a in pairs]
    ranked = order(value, keys, L, -snap(score))
    best = pairs[ranked[0]]
    return (best, plans[best]), {"rule": "expected-success", "near_ties": [
        {"object": pairs[k][0], "argument": pairs[k][1], "value": float(value[k]),
         "score": float(score[k]), "plan_length": None if L[k] >= big else int(L[k])}
        for k in ranked[:8]]}


def _finish(world, target: str | None, info: dict, t0: float) -> Decision:
    info["ms"] = round((time.perf_counter() - t0) * 1000, 2)
    if target is None:
        return Decision([], None, dict(info, reason="no candidate object"))
    plan = plan_handover(world, [target])
    if plan is None:
        return Decision([], target, dict(info, reason="no plan"))
    return Decision(plan.actions, target, info)


class ListenerAgent:
    """Shared body of the listener agents: a context mixture, the listener, the decision."""

    name = "fiser"
    privileged = False
    which = "pragmatic"  # which listener's scores decide
    speakers = "per-goal"  # the speaker model the listener inverts: "per-goal" or "mixture"
    mask_serving = True  # drop meanings whose first object serves no sub-goal (the generator's rejection)
    lenient: bool | None = None  # read unparsable sentences with the fallback reader (None: LENIENT_DEFAULT)
    #: where each kept goal's reward tables come from: "generator" (`goal_tables`, as goal-oracle's: h_FF over
    #: operator orders outside v2) or "relaxed" (the tables before: `context_components`, `task_components`)
    tables_from = "generator"
    table_branch = TABLE_BRANCH  # the h_FF extraction of those tables (`goal_tables`' branch)

    plan_defaults: dict = {}  # plan-recognition options an ablation turns off (the caller's options win)

    def __init__(self, near_tie: float = NEAR_TIE, domain=None, goal_space: str | None = None,
                 **plan_config: Any):
        """`domain`: the domain (default: the packaged HandMeThat one); `goal_space`: the space of its goal
        templates to recognise plans in ("full", "v2"; default: the domain's own space)."""
        self.near_tie = near_tie
        self.plan_config = {**self.plan_defaults, **plan_config}
        self._domain = domain
        self.goal_space = goal_space

    @property
    def domain(self):
        if self._domain is None or (self.goal_space is not None and self._domain.space != self.goal_space):
            from ..logic import load_domain  # parsed once per agent, not once per episode
            domain = self._domain or load_domain()
            self._domain = domain if self.goal_space is None else domain.goal_space(self.goal_space)
        return self._domain

    def context(self, observation, truth) -> tuple[list, dict, Any]:
        """The listener's context: [(weight, rewards)], the info it adds, (posterior, goals kept, owner of each
        component) or None, and per component the objects serving its goal (None: no mask)."""
        post = self.posterior(observation)
        keep, info = self.select_goals(post, truth)
        mixture, owner, serving = self.components(post, keep)
        return mixture, info, (post, keep, owner), serving

    def components(self, posterior, keep: Sequence[int]) -> tuple[list, list[int], list | None]:
        """The context mixture of the goals `keep`: [(weight, rewards)], the goal (index into `keep`) of each
        component, and per component the objects serving its goal (None: no mask)."""
        if self.tables_from == "generator":
            mixture, owner, serving = generator_components(posterior, keep, "bring_me", self.domain,
                                                           self.mask_serving, self.table_branch)
            return [(w, {x: r for (x, _), r in t.items()}) for w, t in mixture], owner, serving
        mixture, owner = context_components(posterior, keep)
        serving = None
        if self.mask_serving:
            serve = [serving_objects(posterior.model, posterior.goals[i]) for i in keep]
            serving = [serve[k] for k in owner]
        return mixture, owner, serving

    def listen(self, observation, mixture, serving):
        """The listener on the observation in a context mixture (`components`), with this agent's speakers,
        reader and serving mask."""
        extra = {"serving": serving} if serving is not None and self.speakers == "per-goal" else {}
        return listen_observation(observation, mixture, speakers=self.speakers, max_goals=LISTENER_MAX_GOALS,
                                  lenient=self.lenient, **extra)

    def posterior(self, observation, domain=None):
        """P(goal | the human's actions): plan recognition (`inference.infer_goals`) over `domain`'s goal space
        (None: the agent's domain); an agent may replace it."""
        return infer_goals(observation, self.domain if domain is None else domain, **self.plan_config)

    def select_goals(self, posterior, truth) -> tuple[list[int], dict]:
        """The goals (indices into the posterior) the listener's context keeps, and the info they add."""
        return context_goals(posterior), {"plan": plan_digest(posterior)}

    def act(self, observation, truth=None) -> Decision:
        t0 = time.perf_counter()
        task = read_task(observation.sentence, observation.world, self.lenient)
        if task is not None:  # a move_to or change_state sentence; bring-me sentences take the path below
            return self.act_task(observation, truth, task, t0)
        result, info = self.hear(observation, truth)
        target, why = choose_expected(result, observation.world, self.which, self.near_tie)
        info["decision"] = why
        return _finish(observation.world, target, info, t0)

    def task_context(self, observation, truth, kind: str):
        """The listener's context for a task kind, from plan recognition's posterior given the kind
        (`condition_on_kind`: no mass on a goal the benchmark cannot pose the kind on): [(weight, {(object,
        argument): reward})], the info it adds, per component the objects serving its goal (None: no mask), and
        (posterior, goals kept, the posterior index of each component's goal) or None."""
        post = condition_on_kind(self.posterior(observation), kind, getattr(self.domain, "path", None))
        keep, info = self.select_goals(post, truth)
        if self.tables_from == "generator":
            mixture, owner, serving = generator_components(post, keep, kind, self.domain, self.mask_serving,
                                                           self.table_branch)
            return mixture, info, serving, (post, keep, [keep[k] for k in owner])
        mixture, serving, goals = task_components(post, keep, kind, self.mask_serving)
        return mixture, info, serving, (post, keep, goals)

    def act_task(self, observation, truth, task, t0: float) -> Decision:
        """Decide a move_to / change_state task: the listener over (description, argument) meanings in the goal
        context, the (object, argument) pair most likely to succeed, its plan."""
        world = observation.world
        mixture, info, serving, context = self.task_context(observation, truth, task.kind.name)
        extra = {"serving": serving} if self.speakers == "per-goal" else {}
        result = listen_task(task, world, mixture, max_goals=LISTENER_MAX_GOALS, speakers=self.speakers, **extra)
        info["listener"] = result.to_info()
        info["listener"]["decided_by"] = self.which
        if context is not None and mixture:
            post, keep, goals = context
            weights = result.goal_posterior if result.goal_posterior is not None else [w for w, _ in mixture]
            at = {g: k for k, g in enumerate(keep)}
            per = per_goal(weights, [at[g] for g in goals], len(keep))
            meant: dict = {}
            for (o, _), sc in zip(result.pairs, getattr(result, self.which)):
                meant[o] = meant.get(o, 0.0) + float(sc)
            info["task"] = sentence_subgoals(post, keep, per, list(meant), list(meant.values()))
        pick, why = choose_task(result, world, self.which)
        info["decision"] = why
        info["ms"] = round((time.perf_counter() - t0) * 1000, 2)
        if pick is None:
            return Decision([], None, dict(info, reason="no candidate object"))
        (obj, arg), actions = pick
        return Decision(actions, obj, info, argument=arg)

    def hear(self, observation, truth=None):
        """The listener's reading of the observation in its context: (`ListenerResult`, the decision's info so
        far). `act` decides from it; the asking agent (agents/ask.py) takes its meaning posterior as its belief."""
        mixture, info, context, serving = self.context(observation, truth)
        result = self.listen(observation, mixture, serving)
        scores = getattr(result, self.which)
        info["listener"] = result.to_info()
        info["listener"]["decided_by"] = self.which
        if result.sentence_error:
            info["sentence_error"] = result.sentence_error
        if context is not None:
            post, keep, owner = context
            weights = result.goal_posterior if result.goal_posterior is not None else [w for w, _ in mixture]
            weights = per_goal(weights, owner, len(keep))
            info["task"] = sentence_subgoals(post, keep, weights, result.names, scores)
        return result, info


@register("fiser", description="plan recognition + pragmatic (RSA) listener + the object most likely to succeed")
class FiserAgent(ListenerAgent):
    name = "fiser"


@register("fiser-relaxed-tables", description="ablation: fiser with the reward tables before goal-oracle's (the "
          "relaxed cost's hand-overs, world-order h_FF pairs, the serving mask on every goal)")
class FiserRelaxedTablesAgent(ListenerAgent):
    name = "fiser-relaxed-tables"
    tables_from = "relaxed"


@register("fiser-final-tables", description="variant: fiser whose h_FF tables extract the benchmark's last-level "
          "alternative of each clause (the generator's rule) instead of the earliest one")
class FiserFinalTablesAgent(ListenerAgent):
    name = "fiser-final-tables"
    table_branch = "final"


@register("fiser-lenient", description="fiser with the lenient fallback reader on (= fiser since issue #14, "
          "whose default reading path has it; kept for old command lines)")
class FiserLenientAgent(ListenerAgent):
    name = "fiser-lenient"
    lenient = True


@register("fiser-strict", description="ablation: fiser reading sentences with the grammar only (the reading "
          "path before issue #14: a sentence the grammar cannot read is \"that\")")
class FiserStrictAgent(ListenerAgent):
    name = "fiser-strict"
    lenient = False


# Agents that differ from fiser only in plan-recognition options (`inference.ModelConfig` fields): the ablation
# of each replaced piece, and variants kept after a decision rule turned them down. name -> (options, description)
PLAN_VARIANTS = {
    "fiser-equal-orders": ({"order_evidence": False}, "ablation: fiser with ModelConfig.order_evidence off (the "
                           "reward tables' location orders weighted equally, not by the human's actions)"),
    "fiser-no-trailing": ({"end_evidence": False}, "ablation: fiser with ModelConfig.end_evidence off (a carried "
                          "target receptacle may be set down anywhere; opens after the last put say nothing)"),
    "fiser-fixed-carry": ({"carry_rule": False}, "ablation: fiser with ModelConfig.carry_rule off (a carry of a "
                          "target receptacle has a fixed share wherever the objects lie)"),
    "fiser-opens-next": ({"trailing_opens": "next"}, "ablation: fiser with ModelConfig.trailing_opens = 'next' (a "
                         "trailing walk may open only what lies on the way to the object it fetches)"),
    "fiser-walked-rest": ({"walked_rest": True}, "variant: fiser with ModelConfig.walked_rest on"),
}


def _plan_variant(name: str, options: dict, description: str) -> type:
    cls = type("".join(w.capitalize() for w in name.split("-")) + "Agent", (ListenerAgent,),
               {"name": name, "plan_defaults": dict(options), "__doc__": description,
                "__module__": __name__})
    return register(name, description=description)(cls)


for _name, (_options, _description) in PLAN_VARIANTS.items():
    _cls = _plan_variant(_name, _options, _description)
    globals()[_cls.__name__] = _cls  # e.g. FiserNoTrailingAgent, importable like the other agents


@register("fiser-mixture", description="ablation: one RSA recursion over the mixture prior Σ_g P(g|obs) P(m|g)")
class FiserMixtureAgent(ListenerAgent):
    name = "fiser-mixture"
    speakers = "mixture"


@register("fiser-literal", description="ablation: goal prior + literal listener (no RSA)")
class FiserLiteralAgent(ListenerAgent):
    name = "fiser-literal"
    which = "literal"


@register("fiser-nogoal", description="ablation: RSA listener with a uniform context (no plan recognition)")
class FiserNoGoalAgent(ListenerAgent):
    name = "fiser-nogoal"

    def context(self, observation, truth):
        world = observation.world
        return [(1.0, {n: 0.0 for n in world.movables})], {}, None, None

    def task_context(self, observation, truth, kind):
        return [], {}, None, None  # no goal: the listener falls back to the words


@register("goal-oracle", privileged=True,
          description="the fiser listener given the TRUE goal instead of the posterior (measures the listener)")
class GoalOracleAgent(ListenerAgent):
    name = "goal-oracle"
    privileged = True
    table_samples = 8  # the operator / location orders drawn for the true goal's tables (`table_mixture`)

    def _true_goal(self, observation, truth):
        if truth is None or truth.goal is None:
            raise ValueError("the goal-oracle agent needs the episode's true goal")
        from ..logic import read_benchmark_goal
        goal = GoalHypothesis(tuple(read_benchmark_goal(truth.goal)), template_id=truth.goal_idx)
        # a posterior over that one goal: the cost facts of the world where the human stopped, and the true
        # goal's location orders weighted by the human's actions when the config says so
        return goal, infer_goals(observation, goals=[goal], **self.plan_config)

    def tables(self, post, goal, kind: str) -> list:
        """[(weight, {(object, argument): reward})]: the true goal's tables as the generator scores its template
        (`goal_tables`, over `table_samples` orders)."""
        return goal_tables(post, goal, kind, ff_scored(self.domain, goal.template_id), self.table_samples,
                           branch=self.table_branch)

    def serving(self, post, goal):
        """The objects a meaning's first object must be among (None: no mask): `goal_serving`."""
        return goal_serving(post, goal, ff_scored(self.domain, goal.template_id), self.mask_serving)

    def context(self, observation, truth):
        goal, post = self._true_goal(observation, truth)
        mixture = [(w, {x: r for (x, _), r in t.items()}) for w, t in self.tables(post, goal, "bring_me")]
        serve = self.serving(post, goal)
        return mixture, {}, None, None if serve is None else [serve] * len(mixture)

    def task_context(self, observation, truth, kind):
        goal, post = self._true_goal(observation, truth)
        mixture = [(w, t) for w, t in self.tables(post, goal, kind) if t]
        serve = self.serving(post, goal) if mixture else None
        return mixture, {}, None if serve is None else [serve] * len(mixture), None


@register("goal-oracle-equal-orders", privileged=True,
          description="ablation: goal-oracle with ModelConfig.order_evidence off (the true goal's orders weighted "
          "equally)")
class GoalOracleEqualOrdersAgent(GoalOracleAgent):
    name = "goal-oracle-equal-orders"
    plan_defaults = {"order_evidence": False}


#: Two goals are "tied" when their prior + log-likelihood of the actions differ by less than this (nats).
TIE_NATS = 1e-6


def true_goal_index(posterior, truth) -> int:
    """Index of the episode's true goal (`truth.goal`) among the posterior's grounded goals (privileged use:
    oracles and evaluation). ValueError when the truth has no goal or it is not among the groundings."""
    if truth is None or truth.goal is None:
        raise ValueError("the episode's true goal is needed")
    from ..logic import read_benchmark_goal
    true = frozenset(read_benchmark_goal(truth.goal))
    for i, g in enumerate(posterior.goals):
        if frozenset(g.subgoals) == true:
            return i
    raise ValueError("the true goal is not among the grounded goals")


def tied_goals(posterior, index: int, tol: float = TIE_NATS) -> list[int]:
    """Indices of the goals the actions cannot tell apart from goal `index`: the same log prior plus
    log-likelihood under the plan-recognition model (most often the same template with another filling of a
    sub-goal the human has not started). Includes `index`."""
    score = np.asarray(posterior.log_prior, dtype=np.float64) + np.asarray(posterior.log_likelihood,
                                                                            dtype=np.float64)
    return [int(i) for i in np.flatnonzero(np.abs(score - score[index]) < tol)]


@register("tied-goal-oracle", privileged=True,
          description="the fiser listener given the true goal AND every goal the actions cannot tell from it")
class TiedGoalOracleAgent(ListenerAgent):
    """Privileged, a diagnostic between `fiser` and `goal-oracle`: plan recognition made exact up to what the
    actions carry. Its context is the true goal together with the goals tied with it under the model (equal
    prior and likelihood), equally weighted; the sentence then updates them as in `fiser`. The gap
    goal-oracle − tied-goal-oracle is information that is not in the actions; tied-goal-oracle − fiser is
    what plan recognition loses on goals it could tell apart."""

    name = "tied-goal-oracle"
    privileged = True

    def select_goals(self, posterior, truth):
        true = true_goal_index(posterior, truth)
        keep = [true] + [i for i in tied_goals(posterior, true) if i != true]
        return keep, {"tied_goals": len(keep)}
