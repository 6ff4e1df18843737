"""`listen`: P(object ∈ A(m) | sentence, context), with the context a mixture prior over meanings.

The context is Σ_g P(g | obs) · P(m | g), given as a list of ``(weight, rewards)`` pairs (rewards: object name →
hand-over reward for goal g; an object without an entry is not useful for g). The listener

1. builds the meaning space from the objects that are useful for some goal of the mixture (exact: a meaning that
   matches a useless object has prior 0),
2. mixes the per-goal priors P(m | g) (each thresholded at 0.001 as in the benchmark),
3. enumerates the utterances (relaxations of the kept meanings) and runs RSA (α = 2, depth 10),
4. reads the column(s) of the said utterance: a sentence may have several readings ("clean" is not dusty *or*
   not stained; "box" is a subclass and a type), so L(m | sentence) ∝ P(m) · Σ_readings S(u | m),
5. gives per object P(o ∈ A(m)) under the prior, the literal listener L_0 and the pragmatic listener L_depth.

If the said utterance is not among the enumerated ones, no meaning with prior mass is literally compatible with
it (u ⊨ m is exactly "u is a relaxation of m"); the listener then falls back to the words: the objects of A(u),
weighted by their prior membership (uniform over A(u) where the prior gives them nothing), mode
``"literal-fallback"``. With A(u) empty too, mode ``"no-referent"`` and all probabilities 0.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..world import World
from .meanings import MeaningSpace, WorldFeatures, mixture_prior
from .parser import SentenceError, parse_sentence
from .rsa import ALPHA, DEPTH, Pragmatics
from .semantics import literal_objects
from .utterance import Utterance

TIE_TOL = 1e-9  # scores this close (relatively) are a tie
MIN_WEIGHT = 1e-9  # goals lighter than this (relative to the heaviest) are left out of the mixture


@dataclass
class ListenerResult:
    """Per candidate object (``names``: the non-location objects): P(o ∈ A(m)) under the prior, the literal
    listener and the pragmatic listener; whether o ∈ A(u); which enumerated utterance(s) the sentence is."""

    utterance: Utterance
    names: tuple[str, ...]
    prior: np.ndarray
    literal: np.ndarray
    pragmatic: np.ndarray
    in_utterance: np.ndarray
    mode: str  # 'pragmatic' | 'literal-fallback' | 'no-referent'
    utterance_index: int | None = None  # first reading found among the enumerated utterances
    utterance_indices: tuple[int, ...] = ()
    n_meanings: int = 0
    n_utterances: int = 0
    meaning_posterior: list[tuple[str, float]] = field(default_factory=list)  # top meanings under L_depth
    sentence_error: str | None = None  # set by `listen_observation` when the sentence could not be read

    def top(self, which: str = "pragmatic", rel_tol: float = TIE_TOL) -> list[str]:
        """The objects tied for the highest score (within `rel_tol`, so rounding does not break a tie), in
        world order; empty if every score is 0."""
        scores = getattr(self, which)
        if len(scores) == 0 or scores.max() <= 0:
            return []
        return [self.names[i] for i in np.flatnonzero(scores >= scores.max() * (1 - rel_tol))]

    def best(self, which: str = "pragmatic") -> str | None:
        """The object most likely in A(m) (ties: the first in world order); None if every score is 0."""
        top = self.top(which)
        return top[0] if top else None

    def ranked(self, which: str = "pragmatic") -> list[tuple[str, float]]:
        scores = getattr(self, which)
        order = np.argsort(-scores, kind="stable")
        return [(self.names[i], float(scores[i])) for i in order if scores[i] > 0]

    def table(self, k: int = 10) -> list[dict]:
        """The listener's table: the top-k candidates (by pragmatic, then literal, then prior)."""
        order = np.lexsort((-self.prior, -self.literal, -self.pragmatic))
        rows = []
        for i in order[:k]:
            if self.pragmatic[i] <= 0 and self.literal[i] <= 0 and self.prior[i] <= 0:
                break
            rows.append({"object": self.names[i], "prior": float(self.prior[i]),
                         "literal": float(self.literal[i]), "pragmatic": float(self.pragmatic[i]),
                         "in_utterance": bool(self.in_utterance[i])})
        return rows

    def to_info(self, k: int = 10) -> dict:
        """JSON-serialisable summary, for `Decision.info`."""
        return {"utterance": self.utterance.to_dict() if self.utterance.level is not None
                or self.utterance.category is None else str(self.utterance),
                "mode": self.mode, "utterance_index": self.utterance_index,
                "n_meanings": self.n_meanings, "n_utterances": self.n_utterances,
                "sentence_error": self.sentence_error,
                "table": self.table(k), "meanings": self.meaning_posterior[:k]}


def listen(utterance: Utterance | str, world: World,
           mixture: Sequence[tuple[float, Mapping[str, float]]], alpha: float = ALPHA, depth: int = DEPTH,
           features: WorldFeatures | None = None) -> ListenerResult:
    """The pragmatic listener's reading of `utterance` (or a sentence, parsed against `world`) in `world`, with
    the context prior Σ_g w_g · P(m | g) given as ``[(w_g, rewards_g), ...]``."""
    if isinstance(utterance, str):
        utterance = parse_sentence(utterance, world)
    fx = features if features is not None else WorldFeatures(world)
    names = fx.names
    n = len(names)
    in_u = np.zeros(n, dtype=bool)
    in_u[[fx.index[o] for o in literal_objects(utterance, world)]] = True

    weights = [float(w) for w, _ in mixture]
    wmax = max(weights, default=0.0)
    mixture = [(w, r) for w, r in mixture if wmax > 0 and float(w) > MIN_WEIGHT * wmax]
    generators = set().union(*(r.keys() for _, r in mixture)) if mixture else set()
    space = MeaningSpace(world, generators=generators, features=fx)
    prior_m = mixture_prior(space, mixture) if len(space) else np.zeros(0)
    prior_o = space.extension.T.astype(np.float64) @ prior_m if len(space) else np.zeros(n)

    prag = Pragmatics(space, prior_m, alpha, depth)
    us = prag.utterances
    found = []
    for reading in utterance.readings() if (utterance.category is None or utterance.level is not None) else []:
        i = us.index(reading)
        if i is not None and i not in found:
            found.append(i)
    if not found:
        if in_u.any():
            mass = np.where(in_u, prior_o, 0.0)
            scores = mass / mass.sum() if mass.sum() > 0 else in_u / in_u.sum()
            mode = "literal-fallback"
        else:
            scores = np.zeros(n)
            mode = "no-referent"
        return ListenerResult(utterance, names, prior_o, scores.copy(), scores.copy(), in_u, mode,
                              n_meanings=len(prag.kept), n_utterances=len(us))

    cols = np.array(found)
    lit = prag.tables.listener_at(cols, pragmatic=False)  # L_0(m | readings)
    pr = prag.tables.listener_at(cols, pragmatic=True)  # L_depth(m | readings)
    if pr.sum() <= 0:
        pr = lit
    ext = space.extension[prag.kept].T.astype(np.float64)  # N × Mk
    top = np.argsort(-pr)[:10]
    meanings = [(str(space.description(int(prag.kept[j]))), float(pr[j])) for j in top if pr[j] > 0]
    return ListenerResult(utterance, names, prior_o, ext @ lit, ext @ pr, in_u, "pragmatic",
                          utterance_index=int(cols[0]), utterance_indices=tuple(int(c) for c in cols),
                          n_meanings=len(prag.kept), n_utterances=len(us), meaning_posterior=meanings)


def mixture_from_posterior(posterior, min_prob: float = 0.0) -> list[tuple[float, Mapping[str, float]]]:
    """``[(P(g | obs), rewards_g), ...]`` from a plan-recognition posterior (anything with ``.goals``, ``.probs``
    and ``.rewards(goal)``; duck-typed, so this module does not depend on the inference code)."""
    out = []
    for goal, p in zip(posterior.goals, np.asarray(posterior.probs, dtype=np.float64)):
        if p > min_prob:
            out.append((float(p), posterior.rewards(goal)))
    return out


def listen_observation(observation, context, alpha: float = ALPHA, depth: int = DEPTH) -> ListenerResult:
    """`listen` on an `Observation`'s sentence and current world. `context` is a mixture
    ``[(weight, rewards), ...]`` or a plan-recognition posterior (see `mixture_from_posterior`).

    A sentence that cannot be read is not fatal here: the listener reads it as "that" (the uninformative
    description, so the goal prior decides alone) and says so in ``sentence_error``."""
    mixture = context if isinstance(context, (list, tuple)) else mixture_from_posterior(context)
    error = None
    try:
        utterance = parse_sentence(observation.sentence, observation.world)
    except SentenceError as e:
        utterance, error = Utterance(), str(e)
    result = listen(utterance, observation.world, mixture, alpha, depth)
    result.sentence_error = error
    return result
