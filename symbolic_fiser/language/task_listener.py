"""`listen_task`: the pragmatic listener over a task kind's (description, argument) meanings (spec section 10).

As `listener.listen` does for bring-me, with meanings m = (kind, description, argument) and extensions A(m) =
(object, argument) pairs. The context is a mixture ``[(w_g, {(object, argument): reward})]``; each goal's
speaker reasons with its own P(m | g) (`meanings.task_prior_pairs`: one softmax over all the kind's meanings,
every argument) and the listener inverts the whole model:
L(m | u) ∝ Σ_g w_g · P(m | g) · S^g_depth(u | m), which also gives P(g | u). A destination left unsaid ("over
there") is true of every destination, so its posterior is the goals' own: Σ_g P(g | u) P(argument | g, u).

The result is over (object, argument) pairs (`pairs`), per pair P(pair ∈ A(m)) under the prior, the literal
and the pragmatic listener, with the meanings' posterior (`meaning_weights` over the kept meanings, `extension`
their pair sets) for the decision.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping, Sequence

import numpy as np

from ..kinds import Kind
from ..ranking import at_least, order, snap
from ..world import World
from .meanings import (TaskMeanings, WorldFeatures, mixture_from_pairs, priors_from_pairs, task_prior_pairs)
from .rsa import ALPHA, DEPTH, TaskPragmatics
from .semantics import literal_objects
from .task_reading import TaskReading

MIN_WEIGHT = 1e-9
MIN_PRIOR = 1e-6


@dataclass
class TaskListenerResult:
    kind: Kind
    reading: TaskReading
    pairs: tuple[tuple[str, str | None], ...]  # the candidate (object, argument) pairs
    prior: np.ndarray
    literal: np.ndarray
    pragmatic: np.ndarray
    mode: str  # 'pragmatic' | 'literal-fallback' | 'no-referent'
    n_meanings: int = 0
    n_utterances: int = 0
    meaning_posterior: list[tuple[str, float]] = field(default_factory=list)
    goal_posterior: np.ndarray | None = None
    meaning_weights: np.ndarray | None = field(default=None, repr=False)  # L_depth(m | u), rows of `extension`
    literal_weights: np.ndarray | None = field(default=None, repr=False)  # L_0(m | u), rows of `extension`
    extension: np.ndarray | None = field(default=None, repr=False)  # meanings × pairs
    meanings: list | None = field(default=None, repr=False)  # the rows' ({attr: value}, argument)
    sentence_error: str | None = None
    in_utterance: np.ndarray | None = field(default=None, repr=False)  # per pair: in A(u)

    def ranked(self, which: str = "pragmatic") -> list[tuple[tuple[str, str | None], float]]:
        scores = getattr(self, which)
        keys = [f"{o}|{a}" for o, a in self.pairs]
        return [(self.pairs[i], float(scores[i])) for i in order(scores, keys) if scores[i] > 0]

    def table(self, k: int = 10) -> list[dict]:
        """The top-k (object, argument) pairs by the pragmatic listener (then literal, prior; ties by the pair's
        name), with their prior, literal and pragmatic P(pair ∈ A(m)) and whether the pair is in A(u)."""
        keys = [f"{o}|{a}" for o, a in self.pairs]
        rows = []
        for i in order(self.pragmatic, keys, -snap(self.literal), -snap(self.prior))[:k]:
            if self.pragmatic[i] <= 0 and self.literal[i] <= 0 and self.prior[i] <= 0:
                break
            o, a = self.pairs[i]
            rows.append({"object": o, "argument": a, "prior": float(self.prior[i]),
                         "literal": float(self.literal[i]), "pragmatic": float(self.pragmatic[i]),
                         "in_utterance": bool(self.in_utterance[i]) if self.in_utterance is not None else False})
        return rows

    def to_info(self, k: int = 10) -> dict:
        return {"kind": self.kind.name, "reading": str(self.reading.utterance),
                "argument": self.reading.argument, "mode": self.mode, "n_meanings": self.n_meanings,
                "n_utterances": self.n_utterances, "sentence_error": self.sentence_error,
                "goal_posterior": None if self.goal_posterior is None else [float(x) for x in self.goal_posterior],
                "table": self.table(k),
                "meanings": self.meaning_posterior[:k]}


def _pairs_of(tm: TaskMeanings, meanings: np.ndarray):
    """The (object, argument) pairs of the given meanings and their membership matrix (meanings × pairs)."""
    ext = tm.space.extension
    names = tm.space.names
    M = len(tm.space)
    index: dict[tuple[str, str | None], int] = {}
    rows, cols = [], []
    for r, k in enumerate(meanings.tolist()):
        a = tm.arguments[k // M]
        for j in np.flatnonzero(ext[k % M]).tolist():
            c = index.setdefault((names[j], a), len(index))
            rows.append(r)
            cols.append(c)
    E = np.zeros((len(meanings), len(index)), dtype=bool)
    E[rows, cols] = True
    return tuple(index), E


def listen_task(reading: TaskReading, world: World,
                mixture: Sequence[tuple[float, Mapping[tuple[str, str | None], float]]], alpha: float = ALPHA,
                depth: int = DEPTH, features: WorldFeatures | None = None, max_goals: int = 32,
                min_prior: float = MIN_PRIOR, serving=None, speakers: str = "per-goal") -> TaskListenerResult:
    """The per-goal pragmatic listener's reading of a task sentence in `world` with the context mixture.
    `serving` (aligned with `mixture`, optional): per goal the objects a meaning's first object must be among
    (the generator's rejection of meanings that shorten no sub-goal), applied to the listener's joint.
    ``speakers="mixture"``: one RSA recursion over the mixture prior instead (the fiser-mixture ablation; no
    goal posterior, no mask)."""
    if speakers not in ("mixture", "per-goal"):
        raise ValueError(f"speakers must be 'mixture' or 'per-goal', got {speakers!r}")
    kind = reading.kind
    fx = features if features is not None else WorldFeatures(world)
    weights = np.array([float(w) for w, _ in mixture])
    wmax = weights.max(initial=0.0)
    live = [i for i, w in enumerate(weights) if wmax > 0 and w > MIN_WEIGHT * wmax]
    used = [mixture[i] for i in live]
    generators = [p for _, r in used for p in r]
    tm = TaskMeanings(world, kind, generators, features=fx)
    K = len(tm)
    pairs = task_prior_pairs(tm, [r for _, r in used]) if K and used else None
    prior_m = mixture_from_pairs([w for w, _ in used], pairs, K) if pairs is not None else np.zeros(K)
    if min_prior > 0 and prior_m.sum() > 0:
        prior_m = np.where(at_least(prior_m, min_prior), prior_m, 0.0)
        prior_m /= prior_m.sum()
    readings = reading.utterance.readings() if not (reading.utterance.category is not None
                                                     and reading.utterance.level is None) else []
    argument = ... if reading.argument is None else reading.argument
    known: dict = {}
    mix = TaskPragmatics(tm, prior_m, alpha, depth, known)
    cols = mix.columns(readings, argument)
    held_all = mix.kept
    if not cols:
        return _fallback(reading, world, tm, prior_m, mix)
    lit = np.zeros(K)
    lit[mix.kept] = mix.literal_at(cols)
    P = priors_from_pairs(pairs, len(used), K)
    w = np.array([wt for wt, _ in used])
    heaviest = [g for g in order(w, np.arange(len(w))) if P[g].sum() > 0][:max_goals]
    if speakers == "mixture":
        heaviest = []
    joint = np.zeros(K)
    evidence = np.zeros(len(mixture))
    first = None
    if serving is not None:
        ext = tm.space.extension
        first_obj = ext.argmax(axis=1)  # a description's first object, in world order
        sindex = tm.space.features.index
    contexts: dict[bytes, TaskPragmatics] = {}
    for g in heaviest:
        key = P[g].tobytes()
        if key not in contexts:
            contexts[key] = TaskPragmatics(tm, P[g], alpha, depth, known)
        prag = contexts[key]
        c = prag.columns(readings, argument)
        if not c:
            continue
        v = prag.prior * prag.tables.speaker_columns(c)
        if serving is not None and serving[live[g]] is not None:
            serves = np.zeros(len(tm.space.names))
            serves[[sindex[n] for n in serving[live[g]] if n in sindex]] = 1.0
            v = v * serves[first_obj[prag.kept % len(tm.space)]]
        joint[prag.kept] += w[g] * v
        evidence[live[g]] = w[g] * v.sum()
    goal_posterior = evidence / evidence.sum() if evidence.sum() > 0 else None
    if speakers == "mixture":
        joint[mix.kept] = mix.tables.listener_at(cols, pragmatic=True)
    pr = joint / joint.sum() if joint.sum() > 0 else lit
    held = np.flatnonzero((pr > 0) | (lit > 0) | (prior_m > 0))
    pair_keys, E = _pairs_of(tm, held)
    Ef = E.astype(np.float64).T  # pairs × meanings
    top = np.flatnonzero(pr > 0)
    meanings = [(tm.describe(int(k)), float(pr[k])) for k in top[order(pr[top], top)][:10]]
    return TaskListenerResult(kind, reading, pair_keys, Ef @ prior_m[held], Ef @ lit[held], Ef @ pr[held],
                              "pragmatic", in_utterance=_in_utterance(reading, world, pair_keys), n_meanings=len(held_all), n_utterances=len(mix.costs),
                              meaning_posterior=meanings, goal_posterior=goal_posterior,
                              meaning_weights=pr[held], literal_weights=lit[held], extension=E,
                              sentence_error=reading.sentence_error,
                              meanings=[(tm.space.attributes(int(tm.row(k))), tm.argument(int(k))) for k in held])


def _in_utterance(reading: TaskReading, world: World, pairs) -> np.ndarray:
    """Per pair: in A(u), the description's objects × the said argument (every argument when unsaid)."""
    objs = set(literal_objects(reading.utterance, world))
    return np.array([o in objs and (reading.argument is None or a == reading.argument) for o, a in pairs],
                    dtype=bool)


def _fallback(reading: TaskReading, world: World, tm: TaskMeanings, prior_m: np.ndarray, mix) -> TaskListenerResult:
    """No meaning with prior mass is literally compatible with the sentence: the objects of A(u), with the said
    argument or (unsaid) every argument with prior mass, weighted by their prior membership (uniform where the
    prior gives them nothing)."""
    held = np.flatnonzero(prior_m > 0)
    pair_keys, E = _pairs_of(tm, held)
    prior_p = E.astype(np.float64).T @ prior_m[held] if len(held) else np.zeros(len(pair_keys))
    in_u = set(literal_objects(reading.utterance, world))
    args = [reading.argument] if reading.argument is not None else [a for a in tm.arguments]
    keys = list(pair_keys) + [(o, a) for o in sorted(in_u) for a in args if (o, a) not in set(pair_keys)]
    p = np.concatenate([prior_p, np.zeros(len(keys) - len(pair_keys))])
    mask = np.array([o in in_u and a in args for o, a in keys], dtype=bool)
    if mask.any():
        mass = np.where(mask, p, 0.0)
        scores = mass / mass.sum() if mass.sum() > 0 else mask / mask.sum()
        mode = "literal-fallback"
    else:
        scores, mode = np.zeros(len(keys)), "no-referent"
    return TaskListenerResult(reading.kind, reading, tuple(keys), p, scores.copy(), scores.copy(), mode,
                              in_utterance=mask,
                              n_meanings=len(mix.kept), n_utterances=len(mix.costs),
                              sentence_error=reading.sentence_error)
