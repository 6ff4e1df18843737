"""Plan recognition and the listener over the scene belief: P(handing over x succeeds) when part of the world is
unknown.

`listen_over_belief(agent, observation, belief, n_worlds, rng)` draws complete worlds from the belief, runs the
agent's own plan recognition and listener (`ListenerAgent.components`, `ListenerAgent.listen`: the same code as in
the fully observable game) on each, and averages, each world weighted by how well it explains the human's actions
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
    unseen_in: dict = field(default_factory=dict)  # container -> P(a meant object not yet seen rests in/on it)
    draws: int = 0  # worlds drawn (those with nothing left to mean are dropped)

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


def _referent_left(sentence: str, world: World, excluded: set, lenient) -> bool:
    """The sentence fits something in `world` that is not ruled out (A(u) minus `excluded` is not empty)."""
    from ..language import literal_objects
    from ..language.listener import read_sentence
    utterance, _, _ = read_sentence(sentence, world, lenient)
    return any(n not in excluded for n in literal_objects(utterance, world))


def _possible(res, excluded: set, which: str) -> bool:
    """Whether a world's listener leaves something to mean: a referent, and meanings without excluded objects."""
    if res.mode == "no-referent":
        return False
    mw, ext = res.meaning_weights, res.extension
    if mw is None or ext is None or not np.sum(mw) > 0:
        scores = np.asarray(getattr(res, which), dtype=np.float64)
        return bool(any(s > 0 and n not in excluded for n, s in zip(res.names, scores)))
    mw = np.asarray(mw, dtype=np.float64)
    if excluded:
        cols = [j for j, n in enumerate(res.names) if n in excluded]
        if cols:
            mw = np.where(np.asarray(ext, dtype=bool)[:, cols].any(axis=1), 0.0, mw)
    return bool(mw.sum() > 0)


def _context(agent, obs):
    """The agent's listener context on one world: (mixture, (posterior, goals kept, owner) or None, serving).
    For a `ListenerAgent` that keeps fiser's own goal selection, its pieces without the plan digest `act` adds to
    its info (a sixth of the time); any other agent through its own `context`."""
    from ..agents.fiser import ListenerAgent, context_goals
    cls = type(agent)
    if cls.context is ListenerAgent.context and cls.select_goals is ListenerAgent.select_goals:
        post = agent.posterior(obs)
        keep = context_goals(post)
        mixture, owner, serving = agent.components(post, keep)
        return mixture, (post, keep, owner), serving
    mixture, _info, context, serving = agent.context(obs, None)
    return mixture, context, serving


def _log_evidence(post) -> float:
    s = np.asarray(post.log_prior, dtype=np.float64) + np.asarray(post.log_likelihood, dtype=np.float64)
    if s.size == 0:
        return -np.inf
    m = s.max()
    return float(m + np.log(np.exp(s - m).sum())) if np.isfinite(m) else -np.inf


def listen_over_belief(agent, observation: Observation, belief: SceneBelief, n_worlds: int = 8,
                       rng: np.random.Generator | None = None, weigh: str = "actions", excluded=(),
                       as_spoken=None, max_draws: int = 8) -> BeliefListening:
    """The agent's (a `fiser`-family `ListenerAgent`) plan recognition and listener on `n_worlds` worlds drawn
    from `belief`, averaged. `observation`: what the robot knows (its world is the seen world; the human's
    actions; the sentence). A point-mass belief uses one world.

    `excluded`: objects known not to be meant (handed over without ending the game): meanings whose objects
    include one of them get no weight. `as_spoken(world) -> world`: the world as the human left it when speaking,
    for plan recognition and the sentence (the robot's own opens and moves undone); the places kept for where to
    look are the sampled world's own (where things are now).

    A drawn world in which the sentence has no referent, or every meaning left includes an excluded object, is
    impossible (the human meant something, and it was not handed over yet): it is dropped and another drawn, up to
    `max_draws` × `n_worlds` draws (`draws` says how many it took)."""
    if weigh not in ("actions", "equal"):
        raise ValueError(f"weigh must be 'actions' or 'equal', not {weigh!r}")
    rng = rng if rng is not None else np.random.default_rng(0)
    excluded = set(excluded)
    certain = belief.is_certain()
    known = frozenset(n for n in observation.world.objects if not observation.world[n].is_location)
    locations = belief.locations
    li = {loc: i for i, loc in enumerate(locations)}
    worlds, results, contexts, logev = [], [], [], []
    draws, limit = 0, (1 if certain else n_worlds * max_draws)
    while len(worlds) < (1 if certain else n_worlds) and draws < limit:
        w = belief.sample_world(rng)
        draws += 1
        spoken = as_spoken(w) if as_spoken is not None else w
        if not certain and not _referent_left(observation.sentence, spoken, excluded, agent.lenient):
            continue  # cheap: the sentence fits nothing here but what was ruled out
        obs = Observation(observation.episode_id, spoken, observation.actions, observation.sentence)
        mixture, context, serving = _context(agent, obs)
        res = agent.listen(obs, mixture, serving)
        if not certain and not _possible(res, excluded, agent.which):
            continue  # the human meant something there that is not ruled out: a world without one is impossible
        worlds.append(w)
        results.append(res)
        contexts.append((mixture, context, serving))
        logev.append(_log_evidence(context[0]) if context is not None else 0.0)
    if not worlds:  # no world drawn had anything left to mean: an empty view
        return BeliefListening((), np.zeros(0), known, locations, np.zeros(len(locations)),
                               np.zeros(len(locations)), np.zeros(0), [], [], [], certain, draws=draws)
    logev = np.asarray(logev)
    if weigh == "equal" or not np.isfinite(logev).any():
        weights = np.full(len(worlds), 1.0 / len(worlds))
    else:
        z = np.where(np.isfinite(logev), logev - logev[np.isfinite(logev)].max(), -np.inf)
        weights = np.exp(z)
        weights /= weights.sum()
    names: dict[str, int] = {}
    containers: dict[str, int] = {loc: i for i, loc in enumerate(locations)}
    for w, res in zip(worlds, results):
        for n in res.names:
            names.setdefault(n, len(names))
            if w[n].is_receptacle:
                containers.setdefault(n, len(containers))
    p_success = np.zeros(len(names))
    p_at = np.zeros(len(locations))
    p_unseen_in = np.zeros(len(containers))
    mass = np.zeros(len(worlds))  # each world's listener mass left once `excluded` is ruled out
    for k, (w, res) in enumerate(zip(worlds, results)):
        scores = np.asarray(getattr(res, agent.which), dtype=np.float64)
        at = np.zeros((len(res.names), len(locations)))
        inside = np.zeros((len(res.names), len(containers)))  # o rests in/on c (any depth), o not yet seen
        for j, n in enumerate(res.names):
            chain = w.chain(n)
            if chain and chain[-1] in li:  # it rests at a location (not held)
                at[j, li[chain[-1]]] = 1.0
                if n not in known:
                    for c in chain:
                        inside[j, containers[c]] = 1.0
        mw = np.asarray(res.meaning_weights, dtype=np.float64) if res.meaning_weights is not None else None
        if mw is not None and res.extension is not None and mw.sum() > 0:
            ext = np.asarray(res.extension, dtype=bool)
            if excluded:
                cols = [j for j, n in enumerate(res.names) if n in excluded]
                if cols:
                    mw = np.where(ext[:, cols].any(axis=1), 0.0, mw)
            total = mw.sum()
            mass[k] = total / max(np.asarray(res.meaning_weights, dtype=np.float64).sum(), 1e-300)
            if total > 0:
                mw = mw / total
                extf = ext.astype(np.float64)
                score_k = mw @ extf
                at_k = mw @ ((extf @ at) > 0)
                in_k = mw @ ((extf @ inside) > 0)
            else:
                score_k, at_k, in_k = np.zeros(len(res.names)), np.zeros(len(locations)), np.zeros(len(containers))
        else:  # no meaning posterior: the objects' scores (capped at 1 per place)
            score_k = np.where([n in excluded for n in res.names], 0.0, scores)
            mass[k] = 1.0 if score_k.sum() > 0 else 0.0
            at_k = np.minimum(score_k @ at, 1.0)
            in_k = np.minimum(score_k @ inside, 1.0)
        results[k] = (res, score_k, at_k, in_k)
    # a world whose meanings the exclusions rule out loses its weight with them
    weights = weights * mass if excluded and (weights * mass).sum() > 0 else weights
    weights = weights / weights.sum()
    for om, (res, score_k, at_k, in_k) in zip(weights, results):
        for n, s in zip(res.names, score_k):
            p_success[names[n]] += om * s
        p_at += om * at_k
        p_unseen_in += om * in_k
    results = [r[0] for r in results]
    return BeliefListening(tuple(names), p_success, known, locations, p_at, p_unseen_in[:len(locations)],
                           weights, worlds, results, contexts, certain,
                           unseen_in={c: float(p_unseen_in[i]) for c, i in containers.items()}, draws=draws)
