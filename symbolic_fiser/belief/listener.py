"""Plan recognition and the listener over the scene belief: P(handing over x succeeds) when part of the world is
unknown.

`listen_over_belief(agent, observation, belief, n_worlds, rng)` draws complete worlds from the belief, runs the
agent's own plan recognition and listener (`ListenerAgent.context`, `listen_observation`: the same code as in the
fully observable game) on each, and averages, each world weighted by how well it explains the human's actions
(its plan-recognition evidence, log Σ_g P(g) P(actions | g, world): the belief takes the actions as facts, the
planner's choices are evidence too) or equally (`weigh="equal"`). Objects keep their names across worlds (a name
is one real object, wherever each world puts it), so P(x) averages by name; what the robot has not seen is summed
by the location it rests at in each world, for where to look.

When the belief is a point mass (every place seen and opened) every world is the seen world and the result is the
agent's own on it (`certain`; a test checks the decision is the fully observable one).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..episode import Observation
from ..language import listen_observation
from ..world import World
from .model import SceneBelief


@dataclass
class BeliefListening:
    """The listener's view over the belief. `names`: every non-location object of any sampled world;
    `p_success[i]`: P(handing over `names[i]` ends the game | what is known) = Σ_w ω_w P(names[i] ∈ A(m) | w);
    `p_at[L]` / `p_unseen_at[L]`: P(some object of A(m) rests at L) / P(some object of A(m) the robot has not
    seen rests at L); `weights`: ω per world; `certain`: the belief was a point mass (one world)."""

    names: tuple[str, ...]
    p_success: np.ndarray
    known: frozenset[str]
    locations: tuple[str, ...]
    p_at: np.ndarray
    p_unseen_at: np.ndarray
    weights: np.ndarray
    worlds: list[World] = field(repr=False)
    results: list = field(repr=False)
    contexts: list = field(repr=False)
    certain: bool = False

    @property
    def ess(self) -> float:
        """Effective number of worlds (Kish) of the weights."""
        w = self.weights
        return float(1.0 / np.sum(w ** 2)) if w.size else 0.0

    def p(self, name: str) -> float:
        try:
            return float(self.p_success[self.names.index(name)])
        except ValueError:
            return 0.0

    def ranked_known(self) -> list[tuple[str, float]]:
        """Known objects with P(success) > 0, best first (ties: by name, through `ranking`)."""
        from ..ranking import order
        idx = [i for i, n in enumerate(self.names) if n in self.known and self.p_success[i] > 0]
        if not idx:
            return []
        ranked = order(self.p_success[idx], [self.names[i] for i in idx])
        return [(self.names[idx[k]], float(self.p_success[idx[k]])) for k in ranked]

    def to_info(self, k: int = 5) -> dict:
        top = self.ranked_known()[:k]
        where = [(loc, float(p)) for loc, p in zip(self.locations, self.p_unseen_at) if p > 1e-3]
        where.sort(key=lambda x: (-x[1], x[0]))
        return {"worlds": len(self.worlds), "ess": round(self.ess, 2), "certain": self.certain,
                "known": [{"object": n, "p": round(p, 4)} for n, p in top],
                "unseen_at": [{"location": loc, "p": round(p, 4)} for loc, p in where[:k]]}


def _log_evidence(post) -> float:
    s = np.asarray(post.log_prior, dtype=np.float64) + np.asarray(post.log_likelihood, dtype=np.float64)
    if s.size == 0:
        return -np.inf
    m = s.max()
    return float(m + np.log(np.exp(s - m).sum())) if np.isfinite(m) else -np.inf


def listen_over_belief(agent, observation: Observation, belief: SceneBelief, n_worlds: int = 8,
                       rng: np.random.Generator | None = None, weigh: str = "actions") -> BeliefListening:
    """The agent's (a `fiser`-family `ListenerAgent`) plan recognition and listener on `n_worlds` worlds drawn
    from `belief`, averaged. `observation`: what the robot knows (its world is the seen world; the human's
    actions; the sentence). A point-mass belief uses one world."""
    if weigh not in ("actions", "equal"):
        raise ValueError(f"weigh must be 'actions' or 'equal', not {weigh!r}")
    rng = rng if rng is not None else np.random.default_rng(0)
    certain = belief.is_certain()
    worlds = [belief.sample_world(rng)] if certain else belief.sample_worlds(n_worlds, rng)
    known = frozenset(n for n in observation.world.objects if not observation.world[n].is_location)
    locations = belief.locations
    li = {loc: i for i, loc in enumerate(locations)}
    results, contexts, logev = [], [], []
    for w in worlds:
        obs = Observation(observation.episode_id, w, observation.actions, observation.sentence)
        mixture, _info, context, serving = agent.context(obs, None)
        extra = {"serving": serving} if serving is not None and agent.speakers == "per-goal" else {}
        from ..agents.fiser import LISTENER_MAX_GOALS
        res = listen_observation(obs, mixture, speakers=agent.speakers, max_goals=LISTENER_MAX_GOALS,
                                 lenient=agent.lenient, **extra)
        results.append(res)
        contexts.append((mixture, context, serving))
        logev.append(_log_evidence(context[0]) if context is not None else 0.0)
    logev = np.asarray(logev)
    if weigh == "equal" or not np.isfinite(logev).any():
        weights = np.full(len(worlds), 1.0 / len(worlds))
    else:
        z = np.where(np.isfinite(logev), logev - logev[np.isfinite(logev)].max(), -np.inf)
        weights = np.exp(z)
        weights /= weights.sum()
    names: dict[str, int] = {}
    for res in results:
        for n in res.names:
            names.setdefault(n, len(names))
    p_success = np.zeros(len(names))
    p_at = np.zeros(len(locations))
    p_unseen = np.zeros(len(locations))
    for w, res, om in zip(worlds, results, weights):
        scores = np.asarray(getattr(res, agent.which), dtype=np.float64)
        for n, s in zip(res.names, scores):
            p_success[names[n]] += om * s
        at = np.zeros((len(res.names), len(locations)))
        unseen = np.zeros_like(at)
        for j, n in enumerate(res.names):
            r = w.location_of(n)
            if r in li:
                at[j, li[r]] = 1.0
                if n not in known:
                    unseen[j, li[r]] = 1.0
        if res.meaning_weights is not None and res.extension is not None and np.sum(res.meaning_weights) > 0:
            mw = np.asarray(res.meaning_weights, dtype=np.float64)
            mw = mw / mw.sum()
            ext = np.asarray(res.extension, dtype=np.float64)
            p_at += om * (mw @ ((ext @ at) > 0))
            p_unseen += om * (mw @ ((ext @ unseen) > 0))
        else:  # no meaning posterior: the objects' scores, capped at 1 per location
            p_at += om * np.minimum(scores @ at, 1.0)
            p_unseen += om * np.minimum(scores @ unseen, 1.0)
    return BeliefListening(tuple(names), p_success, known, locations, p_at, p_unseen, weights, worlds, results,
                           contexts, certain)
