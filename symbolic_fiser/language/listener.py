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

from ..ranking import at_least, order, snap
from ..world import World
from .meanings import MeaningSpace, WorldFeatures, mixture_from_pairs, prior_pairs, priors_from_pairs
from .parser import SentenceError, parse_sentence
from .rsa import ALPHA, DEPTH, Pragmatics
from .semantics import literal_objects
from .utterance import Utterance

TIE_TOL = 1e-9  # scores this close (relatively) are a tie
MIN_WEIGHT = 1e-9  # goals lighter than this (relative to the heaviest) are left out of the mixture
MIN_PRIOR = 1e-6  # meanings under this mixed prior are left out of the RSA recursion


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
    lenient: dict | None = None  # set by `listen_observation` when the fallback reader read it (see lenient.py)
    unread: str | None = None  # set by `listen_observation` when no reader read it (then it is read as "that")
    goal_posterior: np.ndarray | None = None  # P(g | obs, sentence), with speakers="per-goal"
    meaning_weights: np.ndarray | None = field(default=None, repr=False)  # L_depth(m | u) over the meaning space
    extension: np.ndarray | None = field(default=None, repr=False)  # meanings × names: o ∈ A(m)
    space: MeaningSpace | None = field(default=None, repr=False)  # the meaning space (its rows' descriptions)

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
        return [(self.names[i], float(scores[i])) for i in order(scores, self.names) if scores[i] > 0]

    def table(self, k: int = 10) -> list[dict]:
        """The listener's table: the top-k candidates (by pragmatic, then literal, then prior, compared through
        `ranking`; exact ties by name)."""
        rows = []
        for i in order(self.pragmatic, self.names, -snap(self.literal), -snap(self.prior))[:k]:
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
                "reading": str(self.utterance),  # as printed: "that", "{ontop=tray#0}", ("clean" kept as such)
                "mode": self.mode, "utterance_index": self.utterance_index,
                "n_meanings": self.n_meanings, "n_utterances": self.n_utterances,
                "sentence_error": self.sentence_error,
                "goal_posterior": None if self.goal_posterior is None else [float(x) for x in self.goal_posterior],
                "table": self.table(k), "meanings": self.meaning_posterior[:k],
                **({"lenient": self.lenient} if self.lenient is not None else {}),
                **({"unread": self.unread} if self.unread is not None else {})}


def _readings_found(utterance: Utterance, us) -> list[int]:
    found: list[int] = []
    if utterance.category is not None and utterance.level is None:
        return found
    for reading in utterance.readings():
        i = us.index(reading)
        if i is not None and i not in found:
            found.append(i)
    return found


def listen(utterance: Utterance | str, world: World,
           mixture: Sequence[tuple[float, Mapping[str, float]]], alpha: float = ALPHA, depth: int = DEPTH,
           features: WorldFeatures | None = None, speakers: str = "mixture",
           max_goals: int = 32, min_prior: float = MIN_PRIOR, serving=None) -> ListenerResult:
    """The pragmatic listener's reading of `utterance` (or a sentence, parsed against `world`) in `world`, with
    the context prior Σ_g w_g · P(m | g) given as ``[(w_g, rewards_g), ...]``.

    ``speakers="mixture"`` (default, the issue's model): one RSA recursion whose prior is the mixture.
    ``speakers="per-goal"``: the speaker of each goal reasons with that goal's own P(m | g), as in the
    benchmark's generator, and the listener inverts the whole model:
    L(m | u) ∝ Σ_g w_g · P(m | g) · S_depth^g(u | m) (the `max_goals` heaviest goals; exact for one goal).
    Then ``goal_posterior`` is P(g | obs, u) ∝ w_g · Σ_m P(m | g) S^g(u | m), the goal posterior updated by
    the sentence (in the order of `mixture`).

    ``serving`` (per-goal speakers only; aligned with `mixture`): for each goal the objects whose hand-over
    serves one of its sub-goals. The generator drops an episode whose meaning's first object serves none
    (`generation.pipeline`: no sub-goal shortened), after the speaker has reasoned with the full P(m | g), so
    such meanings are masked out of the listener's joint (not out of the speakers' recursion).

    Meanings whose mixed prior is under `min_prior` (1e-6: a thousand times below the benchmark's own cut of
    0.001 per goal) are dropped before the recursion: a posterior spread over hundreds of goals would otherwise
    bring thousands of nearly impossible meanings and utterances into it."""
    if speakers not in ("mixture", "per-goal"):
        raise ValueError(f"speakers must be 'mixture' or 'per-goal', got {speakers!r}")
    if isinstance(utterance, str):
        utterance = parse_sentence(utterance, world)
    fx = features if features is not None else WorldFeatures(world)
    names = fx.names
    n = len(names)
    in_u = np.zeros(n, dtype=bool)
    in_u[[fx.index[o] for o in literal_objects(utterance, world)]] = True

    weights = np.array([float(w) for w, _ in mixture])
    wmax = weights.max(initial=0.0)
    live = [i for i, w in enumerate(weights) if wmax > 0 and w > MIN_WEIGHT * wmax]
    used = [mixture[i] for i in live]
    generators = set().union(*(r.keys() for _, r in used)) if used else set()
    space = MeaningSpace(world, generators=generators, features=fx)
    # P(m | g) of the goals, sparse: made once, for the mixture prior and the per-goal speakers
    pairs = prior_pairs(space, [r for _, r in used]) if len(space) and used else None
    if pairs is not None:
        prior_m = mixture_from_pairs([w for w, _ in used], pairs, len(space))
    else:
        prior_m = np.zeros(len(space))
    if min_prior > 0 and prior_m.sum() > 0:
        prior_m = np.where(at_least(prior_m, min_prior), prior_m, 0.0)
        prior_m /= prior_m.sum()
    prior_o = space.extension.T.astype(np.float64) @ prior_m if len(space) else np.zeros(n)

    known: dict = {}  # utterance sets by kept meanings: shared with the per-goal speakers that keep the same
    prag = Pragmatics(space, prior_m, alpha, depth, known)
    us = prag.utterances
    found = _readings_found(utterance, us)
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
    lit = np.zeros(len(space))
    lit[prag.kept] = prag.literal_at(cols)  # L_0(m | readings), mixture prior
    goal_posterior = None
    if speakers == "mixture":
        pr = np.zeros(len(space))
        pr[prag.kept] = prag.tables.listener_at(cols, pragmatic=True)  # L_depth(m | readings)
    else:
        serve = None if serving is None else [serving[i] for i in live]
        pr, goal_posterior = _per_goal(space, used, live, len(mixture), utterance, alpha, depth, max_goals,
                                       serve, pairs, known)
    if pr.sum() <= 0:
        pr = lit
    ext = space.extension.T.astype(np.float64)  # N × M
    held = np.flatnonzero(pr > 0)  # the meanings with mass; exact ties: meaning-space order
    meanings = [(str(space.description(int(j))), float(pr[j])) for j in held[order(pr[held], held)][:10]]
    return ListenerResult(utterance, names, prior_o, ext @ lit, ext @ pr, in_u, "pragmatic",
                          utterance_index=int(cols[0]), utterance_indices=tuple(int(c) for c in cols),
                          n_meanings=len(prag.kept), n_utterances=len(us), meaning_posterior=meanings,
                          goal_posterior=goal_posterior, meaning_weights=pr, extension=space.extension,
                          space=space)


def _per_goal(space: MeaningSpace, used, live, n_goals: int, utterance: Utterance, alpha: float, depth: int,
              max_goals: int, serving=None, pairs=None, known=None):
    """Σ_g w_g P(m | g) S^g(u | m) over the heaviest goals, normalised; and P(g | obs, u). `serving` (aligned
    with `used`): per goal the objects a meaning's first object must be among (None: no mask). `pairs`: the
    goals' `prior_pairs` if already made; `known`: utterance sets already made (see `Pragmatics`)."""
    first = None
    if serving is not None and len(space):
        ext = np.asarray(space.extension, dtype=bool)
        first = ext.argmax(axis=1)  # a meaning's first object, in world order (the generator's A(m)[0])
        snames = list(space.names)
        sindex = space.features.index  # name -> position in space.names
    w = np.array([float(wt) for wt, _ in used])
    if pairs is None:
        pairs = prior_pairs(space, [r for _, r in used])
    P = priors_from_pairs(pairs, len(used), len(space))
    # the heaviest components (ties up to `ranking.TOL`: the context's own order, goal by goal)
    heaviest = [g for g in order(w, np.arange(len(w))) if P[g].sum() > 0][:max_goals]
    joint = np.zeros(len(space))
    evidence = np.zeros(n_goals)
    contexts: dict[bytes, Pragmatics] = {}  # goals with the same P(m | g) have the same speaker: build it once
    for g in heaviest:
        key = P[g].tobytes()
        if key not in contexts:
            contexts[key] = Pragmatics(space, P[g], alpha, depth, known)
        prag = contexts[key]
        cols = _readings_found(utterance, prag.utterances)
        if not cols:
            continue  # this goal's speaker never says it
        v = prag.prior * prag.tables.speaker_columns(cols)  # P(m | g) S^g(u | m)
        if first is not None and serving[g] is not None:
            serves = np.zeros(len(snames))  # per object: 1.0 if it serves g
            serves[[sindex[n] for n in serving[g] if n in sindex]] = 1.0
            v = v * serves[first[prag.kept]]
        joint[prag.kept] += w[g] * v
        evidence[live[g]] = w[g] * v.sum()
    total = joint.sum()
    goal_posterior = evidence / evidence.sum() if evidence.sum() > 0 else None
    return (joint / total if total > 0 else joint), goal_posterior


def mixture_from_posterior(posterior, min_prob: float = 0.0) -> list[tuple[float, Mapping[str, float]]]:
    """``[(P(g | obs), rewards_g), ...]`` from a plan-recognition posterior (anything with ``.goals``, ``.probs``
    and ``.rewards(goal)``; duck-typed, so this module does not depend on the inference code)."""
    out = []
    for goal, p in zip(posterior.goals, np.asarray(posterior.probs, dtype=np.float64)):
        if p > min_prob:
            out.append((float(p), posterior.rewards(goal)))
    return out


def read_sentence(sentence: str, world, lenient: bool | None = None):
    """The one reading path: the grammar (`parse_sentence`) first; when it fails and `lenient` (None:
    `lenient.LENIENT_DEFAULT`), the fallback reader (`read_leniently`); when neither reads, "that" (no
    constraint). Returns (utterance, the grammar's error or None, the fallback's `LenientReading` or None)."""
    from .lenient import LENIENT_DEFAULT, read_leniently
    try:
        return parse_sentence(sentence, world), None, None
    except SentenceError as e:
        error = str(e)
    if LENIENT_DEFAULT if lenient is None else lenient:
        reading = read_leniently(sentence, world)
        if reading is not None:
            return reading.utterance, error, reading
    return Utterance(), error, None


def listen_observation(observation, context, alpha: float = ALPHA, depth: int = DEPTH,
                       lenient: bool | None = None, **kw) -> ListenerResult:
    """`listen` on an `Observation`'s sentence and current world. `context` is a mixture
    ``[(weight, rewards), ...]`` or a plan-recognition posterior (see `mixture_from_posterior`).

    A sentence that the strict parser cannot read is not fatal here: ``sentence_error`` says why, and, with
    `lenient` (None: `lenient.LENIENT_DEFAULT`), the fallback reader `read_leniently` reads what it can of it
    (``lenient``: its reading, skipped words, corrections, dropped constraints). Without a lenient reading the
    listener reads it as "that" (the uninformative description, so the goal prior decides alone). The
    fallback is only ever tried after the strict parse has failed: a templated sentence reads as before."""
    mixture = context if isinstance(context, (list, tuple)) else mixture_from_posterior(context)
    utterance, error, reading = read_sentence(observation.sentence, observation.world, lenient)
    result = listen(utterance, observation.world, mixture, alpha, depth, **kw)
    result.sentence_error = error
    result.lenient = reading.to_info() if reading is not None else None
    if error is not None and reading is None:
        result.unread = UNREAD_NOTE
    return result


#: what the listener's info says of a sentence no reader could read
UNREAD_NOTE = "no reader could read the sentence: read as 'that' (no constraint; the goal prior decides)"
