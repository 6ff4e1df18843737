"""The posterior over grounded goals, and what follows from it: sub-goal QSVO, useful objects, rewards."""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, fields, replace
from typing import Any, Callable, Sequence

import numpy as np

from ..generation.relaxed import HandoverMemo
from ..kinds import kind_of
from ..planning.cost import CostModel, has_states
from ..ranking import at_least, order, snap
from .likelihood import ModelConfig, Trajectory, loglik_matrix_fast
from .order_evidence import OrderEvidence
from .pair_rewards import pair_rewards
from .rewards import ORDER_SAMPLES, RewardMixture, generator_rewards


def ranked_goals(probs, goals, key_rank: np.ndarray | None = None) -> list[int]:
    """Goal indices from the most probable down: probabilities compared through `ranking` (one tolerance),
    exact ties broken by the goal's key (its template and sub-goals, a canonical string). `key_rank`: each
    goal's position in key order (`key_ranks(goals)`), when the caller keeps it."""
    return order(probs, key_ranks(goals) if key_rank is None else key_rank)


def key_ranks(goals) -> np.ndarray:
    """Each goal's position among the goals sorted by key (an integer tie key, cheaper to sort than strings)."""
    if hasattr(goals, "key_ranks"):  # a `logic.goal_list.GoalList`: ranks without making every goal's key
        return goals.key_ranks()
    ranks = np.empty(len(goals), dtype=np.int64)
    keys = [g.key for g in goals]
    ranks[sorted(range(len(goals)), key=keys.__getitem__)] = np.arange(len(goals))
    return ranks


def _ranked_dict(values: dict) -> dict:
    """`values` from the highest down, compared through `ranking`; exact ties keep the dict's own order, which
    is canonical here (built goal by goal in `ranked_goals` order, each goal's sub-goals in their fixed order)."""
    keys = list(values)
    return {keys[i]: values[keys[i]] for i in order([values[k] for k in keys], np.arange(len(keys)))}


#: `GoalPosterior._head` sorts at most this many tied goals by their keys; more, and it ranks every goal's key.
HEAD_KEYS = 256


@dataclass
class Step:
    """The belief after one human action (index −1: the prior, before any action)."""

    index: int
    action: str
    log_probs: np.ndarray  # normalised log posterior over goals

    def top(self, goals, k: int = 3) -> list[tuple[str, float]]:
        p = np.exp(self.log_probs)
        return [(goals[i].key, float(p[i])) for i in ranked_goals(p, goals)[:k]]


@dataclass
class GoalPosterior:
    goals: list
    probs: np.ndarray
    log_prior: np.ndarray
    log_likelihood: np.ndarray
    history: list[Step]
    config: ModelConfig
    model: CostModel = field(repr=False)  # cost facts of the current world
    initial_world: Any = field(default=None, repr=False)  # the world before the human acted
    trajectory: Any = field(default=None, repr=False)  # the `Trajectory` of the actions (for order evidence)
    _cache: dict = field(default_factory=dict, repr=False)

    def _parts(self, goal) -> tuple[list, tuple]:
        """The goal's `CostModel.parts` and a key for them: the parts' identities in order. Goals with the same
        parts (many groundings share sub-goals) have the same hand-overs and sub-goal weights, so those are
        computed once per key (the model keeps its parts, so an identity is never reused while it lives)."""
        parts = self.model.parts(goal)
        return parts, tuple(map(id, parts))

    def _handover(self, goal) -> dict[str, int]:
        key = ("h", id(goal))
        out = self._cache.get(key)
        if out is None:
            # `CostModel.handover` reads only the unfinished parts, in order: one result per distinct list
            parts, ids = self._parts(goal)
            pkey = ("hp",) + tuple(i for i, p in zip(ids, parts) if not p.satisfied)
            out = self._cache.get(pkey)
            if out is None:
                out = self._cache[pkey] = self.model.handover(goal)
            self._cache[key] = out
        return out

    def reweighted(self, probs: np.ndarray) -> "GoalPosterior":
        """The same goals and cost facts with another distribution over them (e.g. updated by the sentence);
        shares the per-goal caches."""
        probs = np.asarray(probs, dtype=np.float64)
        if probs.shape != self.probs.shape:
            raise ValueError(f"expected {self.probs.shape[0]} probabilities, got {probs.shape}")
        return replace(self, probs=probs)

    # -- goals -----------------------------------------------------------------------------------------------
    def _ranked(self) -> list[int]:
        """`ranked_goals` of this posterior (the goals' key ranks kept: they do not change with `reweighted`)."""
        if "key_rank" not in self._cache:
            self._cache["key_rank"] = key_ranks(self.goals)
        return list(self._per_probs("ranked", lambda: ranked_goals(self.probs, self.goals, self._cache["key_rank"])))

    def top(self, k: int = 5) -> list[tuple[Any, float]]:
        head = self._head(int(self._tie_groups()[1].searchsorted(k, side="left")) + 1)  # the group of place k
        if head is None or len(head) < min(k, len(self.goals)):
            head = self._ranked()
        return [(self.goals[i], float(self.probs[i])) for i in head[:k]]

    def most_probable(self, mass: float = 1 - 1e-4, limit: int | None = None) -> list[int]:
        """Indices of the most probable goals that together hold `mass` of the posterior (at most `limit`):
        ranked by `ranked_goals`, cut where the running sum first reaches `mass` up to `ranking.TOL`."""
        order = None
        if len(self.goals):
            # where the running sum crosses `mass` in the order without the key tie-break (within a tie group
            # only the summation order differs): rank that far and one tie group more, then cut exactly
            o, ends = self._tie_groups()
            cross = at_least(np.cumsum(self.probs[o]), mass)
            if cross.any():
                head = self._head(int(ends.searchsorted(int(np.argmax(cross)), side="right")) + 1)
                if head is not None:
                    hit = at_least(np.cumsum(self.probs[head]), mass)
                    if hit.any():
                        order = head[:int(np.argmax(hit)) + 1]
        if order is None:  # the whole ranking (the sum never reaches `mass`, or a tie group too large to key)
            order = np.asarray(self._ranked(), dtype=np.int64)
            cum = np.cumsum(self.probs[order])
            k = int(np.argmax(at_least(cum, mass))) + 1 if at_least(cum[-1:], mass).any() else len(order)
            order = order[:k]
        if limit is not None:
            order = order[:limit]
        return [int(i) for i in order]

    def _tie_groups(self) -> tuple[np.ndarray, np.ndarray]:
        """(the goals by snapped probability, highest first, exact ties in index order; the end of each tie
        group in that order, ascending): `ranked_goals` is this order with each group sorted by goal key."""
        def groups():
            v = snap(self.probs)
            o = np.argsort(-v, kind="stable")
            sv = v[o]
            return o, np.append(np.flatnonzero(sv[1:] != sv[:-1]) + 1, len(sv)).astype(np.int64)
        return self._per_probs("groups", groups)

    def _per_probs(self, name: str, make):
        """`make()` kept per distribution: the cache is shared with `reweighted` posteriors, so the entry holds
        its probs array and a reused id never matches another array."""
        hit = self._cache.get((name, id(self.probs)))
        if hit is None or hit[0] is not self.probs:
            hit = self._cache[(name, id(self.probs))] = (self.probs, make())
        return hit[1]

    def _head(self, n_groups: int) -> np.ndarray | None:
        """The first `n_groups` tie groups of `ranked_goals`' order (each group's goals sorted by key, as
        `ranked_goals` sorts them): the head of that order, without ranking every goal's key. None when the
        groups hold more than `HEAD_KEYS` goals to sort by key and the goals' key ranks are not kept yet."""
        o, ends = self._tie_groups()
        n_groups = min(n_groups, len(ends))
        if n_groups == 0:
            return o[:0]
        stop = int(ends[n_groups - 1])
        starts = np.concatenate(([0], ends[:n_groups - 1]))
        multi = np.flatnonzero(ends[:n_groups] - starts > 1)
        if multi.size == 0:
            return o[:stop]
        head = o[:stop].copy()
        kr = self._cache.get("key_rank")
        if kr is None and int((ends[multi] - starts[multi]).sum()) > HEAD_KEYS:
            return None
        for gi in multi.tolist():
            a, b = int(starts[gi]), int(ends[gi])
            members = head[a:b]
            if kr is not None:
                head[a:b] = members[np.argsort(kr[members], kind="stable")]
                continue
            keys = [self.goals[int(i)].key for i in members]
            if len(set(keys)) < len(keys):  # equal keys: only the full key ranks order them as `ranked_goals`
                return None
            head[a:b] = members[sorted(range(len(keys)), key=keys.__getitem__)]
        return head

    def _live(self, mass: float = 1 - 1e-4) -> list[int]:
        return self.most_probable(mass)

    # -- per-goal consequences -------------------------------------------------------------------------------
    def rewards(self, goal) -> dict[str, float]:
        """name → hand-over reward (1 − the goal's relaxed cost after handing it to the human) for each object
        useful for `goal` (its hand-over does not raise that cost). Objects not listed are not useful."""
        return {k: float(v) for k, v in self._handover(goal).items()}

    def reward_mixture(self, goal, samples: int = ORDER_SAMPLES, evidence: bool = True):
        """The generator's own rewards for `goal` (`inference.rewards.generator_rewards`): a mixture over the
        unknown location order of its relaxed-cost quirks, [(weight, {name: reward})]. Falls back to
        `rewards(goal)` when the posterior has no initial world. With `config.order_evidence` (and `evidence`,
        which lets a caller skip the cost for light goals) the orders are weighted by how well each explains
        the human's actions (`inference.order_evidence`); otherwise equally."""
        evidence = bool(evidence and self.config.order_evidence and self.trajectory is not None)
        key = ("m", id(goal), samples, evidence)
        if key not in self._cache:
            if self.initial_world is None or any(has_states(s) for s in goal.subgoals):
                # the generator's relaxed cost (generation/relaxed.py) is pick-and-place only: a goal with
                # states is scored by the cost model's own relaxed count (planning/cost.py)
                self._cache[key] = RewardMixture(((1.0, self.rewards(goal)),))
            else:
                memo = self._cache.get("handover-memo")
                if memo is None:  # hand-over worlds and sub-goal parts, shared by the goals of this world
                    memo = self._cache["handover-memo"] = HandoverMemo(self.model.world)
                ev = None
                if evidence:
                    ev = OrderEvidence(self.trajectory, goal.subgoals, beta=self.config.order_beta)
                self._cache[key] = generator_rewards(self.model.world, self.initial_world, goal.subgoals,
                                                     self.model.plan_cost(goal), samples=samples, memo=memo,
                                                     evidence=ev)
        return self._cache[key]

    def pair_rewards(self, goal, kind: str = "bring_me"):
        """The useful (object, argument) pairs of `goal` for a task kind, with their rewards
        (`inference.pair_rewards.PairRewards`: ``.rewards[(name, argument)]``, ``.default`` for any other pair).
        The argument is None (bring_me), the destination (move_to) or the verb (change_state)."""
        key = ("p", id(goal), kind)
        if key not in self._cache:
            self._cache[key] = pair_rewards(self.model, goal, kind)
        return self._cache[key]

    def subgoal_weights(self, goal) -> list[tuple[Any, float]]:
        """P(the meant object serves sub-goal s | goal) for the goal's unfinished sub-goals: each useful object
        weighted by exp(reward_beta · reward), as the speaker's P(m | g) weights meanings (spec section 5)."""
        return [(goal.subgoals[j], w) for j, w in self._slot_weights(goal)]

    def _slot_weights(self, goal) -> list[tuple[int, float]]:
        """`subgoal_weights` as (slot, weight): a function of the goal's parts alone, computed once per parts key."""
        parts, ids = self._parts(goal)
        key = ("sw",) + ids
        out = self._cache.get(key)
        if out is None:
            out = self._cache[key] = self._slot_weights_of(parts, self._handover(goal))
        return out

    def _slot_weights_of(self, parts, rewards) -> list[tuple[int, float]]:
        serve: dict[str, list[int]] = {}
        for j, p in enumerate(parts):
            if not p.satisfied:
                for x in _served(self.model, p):
                    if x in rewards:
                        serve.setdefault(x, []).append(j)
        if not serve:
            unsat = [j for j, p in enumerate(parts) if not p.satisfied]
            return [(j, 1.0 / len(unsat)) for j in unsat]
        beta = self.config.reward_beta
        top = max(rewards[x] for x in serve)
        weight: dict[int, float] = {}
        for x, js in serve.items():
            w = float(np.exp(beta * (rewards[x] - top))) / len(js)
            for j in js:
                weight[j] = weight.get(j, 0.0) + w
        z = sum(weight.values())
        return [(j, w / z) for j, w in sorted(weight.items())]

    # -- marginals -------------------------------------------------------------------------------------------
    def qsvo(self, meant: dict[str, float] | None = None) -> dict[tuple[str, str, str, str], float]:
        """Posterior over the QSVO of the sub-goal the meant object serves (the remaining sub-goal).

        Without `meant`: from the actions alone (each goal's useful objects weighted as the speaker's P(m | g)
        weights them). With `meant` (name → P(that object is meant), e.g. from the listener, which has read
        the sentence): Σ_g P(g) Σ_x P(x | g, meant) · [x serves s in g], where P(x | g, meant) ∝ P(x meant) ·
        exp(reward_beta · reward_g(x)) over the objects useful for g (the literal listener weighted by P(m | g))."""
        out: Counter = Counter()
        for i in self._live():
            g, pg = self.goals[i], float(self.probs[i])
            if meant is None:
                subs = g.subgoals
                for j, w in self._slot_weights(g):
                    out[subs[j].qsvo] += pg * w
                continue
            rewards = self._handover(g)
            parts = self.model.parts(g)
            xs = [x for x, px in meant.items() if px > 0 and x in rewards]
            if not xs:
                continue
            top = max(rewards[x] for x in xs)
            wx = {x: meant[x] * float(np.exp(self.config.reward_beta * (rewards[x] - top))) for x in xs}
            z = sum(wx.values())
            for x, w in wx.items():
                js = [j for j, p in enumerate(parts) if not p.satisfied and x in _served(self.model, p)]
                for j in js:
                    out[g.subgoals[j].qsvo] += pg * w / z / len(js)
        if meant is not None and not out:
            return self.qsvo()
        z = sum(out.values()) or 1.0
        return _ranked_dict({k: v / z for k, v in out.items()})

    def useful_objects(self) -> dict[str, float]:
        """name → P(useful): posterior mass of the goals under which handing the object over is useful."""
        out: Counter = Counter()
        for i in self._live():
            for x, p in self.useful_given(self.goals[i]).items():
                out[x] += float(self.probs[i]) * p
        return _ranked_dict(out)

    def useful_pairs(self, kind: str = "bring_me", mass: float = 1 - 1e-4) -> dict[tuple, float]:
        """(object, argument) → P(useful) for a task kind: the posterior mass of the goals (those holding `mass`)
        for which the pair is useful (`pair_rewards`). bring_me pairs are (name, None)."""
        out: Counter = Counter()
        for i in self.most_probable(mass):
            for pair in self.pair_rewards(self.goals[i], kind).rewards:
                out[pair] += float(self.probs[i])
        return _ranked_dict(out)

    def subgoal_arguments(self, goal, kind: str) -> list[tuple[Any, Any, float]]:
        """The goal's unfinished sub-goals with the argument a meant task of `kind` would carry for each and
        P(the meant object serves it | goal) (`subgoal_weights`): for move_to the sub-goal's target (for "some
        y", the one the cost model chose on the current world), for change_state the robot verb of each state it
        still needs (None for a sub-goal that needs none), for bring_me None. [(sub-goal, argument, weight)]."""
        from ..planning.state_needs import load_state_means

        means = load_state_means()
        parts = {s: p for s, p in zip(goal.subgoals, self.model.parts(goal))}
        out = []
        argument = kind_of(kind).argument
        for sub, wt in self.subgoal_weights(goal):
            part = parts[sub]
            if argument == "destination":
                out.append((sub, sub.target if sub.target is not None else part.target, wt))
            elif argument == "verb":
                verbs = list(dict.fromkeys(means.robot_verb(n.key, n.value) for n in part.states)) or [None]
                out.extend((sub, v, wt / len(verbs)) for v in verbs)
            else:
                out.append((sub, None, wt))
        return out

    def useful_given(self, goal) -> dict[str, float]:
        """name → P(useful | goal): 1 for the objects whose hand-over lowers the goal's relaxed cost;
        `ff_carry_tie` for those that are useful only when the benchmark's FF count takes the
        carry-the-receptacle detour (see `CostModel.carry_detour`)."""
        out = {x: 1.0 for x in self._handover(goal)}
        if self.config.ff_carry_tie > 0:
            for x in self.model.carry_detour(goal):
                out.setdefault(x, self.config.ff_carry_tie)
        return out

    def summary(self, k: int = 5) -> dict:
        """A JSON-serialisable digest (for Decision.info and explain --json)."""
        q = self.qsvo()
        return {
            "top_goals": [{"key": g.key, "name": getattr(g, "name", g.key), "p": p} for g, p in self.top(k)],
            "qsvo": [{"qsvo": list(s), "p": p} for s, p in list(q.items())[:k]],
            "useful": {x: p for x, p in self.useful_objects().items() if p >= 1e-3},
        }


def _served(model, part) -> tuple:
    """The objects whose hand-over serves a sub-goal: its objects still to place, and for one with states the
    objects to carry or act on and the tools (`CostModel.state_handovers`)."""
    return part.candidates + model.state_handovers(part) if part.states else part.candidates


def template_log_prior(goals: Sequence, kind: str = "template") -> np.ndarray:
    n = len(goals)
    if n == 0:
        return np.zeros(0)
    if kind == "uniform":
        return np.full(n, -np.log(n))
    if kind != "template":
        raise ValueError(f"unknown prior {kind!r}: use 'template' or 'uniform'")
    tids = goals.template_ids() if hasattr(goals, "template_ids") else [getattr(g, "template_id", None)
                                                                         for g in goals]
    code = {t: i for i, t in enumerate(dict.fromkeys(tids))}  # templates in order of first use
    codes = np.fromiter(map(code.__getitem__, tids), dtype=np.int64, count=n)
    counts = np.bincount(codes, minlength=len(code)).tolist()
    n_t = len(code)
    per_template = np.array([-np.log(n_t) - np.log(c) for c in counts])  # one log per template
    return per_template[codes]


def model_config(config: dict) -> ModelConfig:
    """The `ModelConfig` of keyword options (as `infer_goals` takes them); an unknown option is a TypeError
    naming it and the known ones."""
    names = {f.name for f in fields(ModelConfig)}
    unknown = set(config) - names
    if unknown:
        raise TypeError(f"unknown plan-recognition option(s) {sorted(unknown)}; known: {sorted(names)}")
    return ModelConfig(**config)


def infer_goals(observation, domain=None, goals: Sequence | None = None,
                callback: Callable[[Step, list], None] | None = None, **config) -> GoalPosterior:
    """P(goal | the human's actions) over every grounded goal of the domain on the observation's world.

    `goals`: the candidate goals (anything with `.subgoals` and `.key`); by default every grounding of the
    domain's templates (``logic.ground_all``). `callback(step, goals)` is called after each human action, in the
    manner of InversePlanning.jl's callbacks. Options (`**config`): the fields of `ModelConfig`.
    """
    cfg = model_config(config)
    if goals is None:
        from .. import logic  # the goal language; imported lazily so the inference core does not need it

        if domain is None:
            domain = logic.load_domain()
        goals = logic.ground_all_lazy(domain, observation.world)  # goals made only when looked at
    if not hasattr(goals, "flat_subgoals"):
        goals = list(goals)
    traj = Trajectory(observation)
    log_prior = template_log_prior(goals, cfg.prior)
    contrib = loglik_matrix_fast(goals, traj, cfg)
    history: list[Step] = []
    running = log_prior.copy()
    history.append(Step(-1, "(prior)", _normalise(running)))
    for i, a in enumerate(traj.actions):
        running = running + contrib[i]
        step = Step(i, a.text(traj.states[i]), _normalise(running))
        history.append(step)
        if callback is not None:
            callback(step, goals)
    logpost = history[-1].log_probs
    probs = np.exp(logpost) if len(goals) else np.zeros(0)
    return GoalPosterior(goals, probs, log_prior, contrib.sum(axis=0), history, cfg, traj.models[-1],
                         initial_world=traj.states[0], trajectory=traj)


def _normalise(logp: np.ndarray) -> np.ndarray:
    if logp.size == 0:
        return logp
    m = logp.max()
    return logp - (m + np.log(np.exp(logp - m).sum()))
