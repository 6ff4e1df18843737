"""Utterances, literal truth and the RSA recursion (spec section 5, step 6), vectorised in numpy.

Utterances are every relaxation of a kept meaning (drop keys, coarsen the category), deduplicated by content.
Cost(u) = (keys − 1) + {class 0, subclass 1, type 2} ("that" costs −1). u ⊨ m when every constraint of u is
implied by m (a class or subclass is implied by a finer category under it).

The recursion starts at the *speaker*, as in the benchmark's generator: S_0(u | m) = [u ⊨ m] (the literal truth,
not normalised), then for k = 0, 1, ...

    L_k(m | u) ∝ P(m) · S_k(u | m)                         (normalised over m)
    S_{k+1}(u | m) ∝ exp(α · (log L_k(m | u) − Cost(u)))    (normalised over u)

so L_0 is the literal listener (prior × truth) and the pragmatic listener of depth d is L_d = P · S_d. The
benchmark's speaker samples the said utterance from S_10(· | m); its sampled reader is L_10(· | u). Computed as
S ∝ L^α · e^{−α·Cost}, which needs no logarithm: each step renormalises, so nothing that matters underflows.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from .meanings import CLASS, SUBCLASS, TYPE, MeaningSpace, _template, _unique_rows
from .utterance import Utterance

ALPHA = 2.0  # speaker rationality (benchmark: BETA_query2)
DEPTH = 10
LEVEL_COSTS = np.array([0.0, 0.0, 1.0, 2.0])  # none, class, subclass, type

_RELAX_TEMPLATE = _template(3, 5)  # category ∈ {none, class, subclass, type}; any subset of 5 other keys


@dataclass(frozen=True)
class RSATables:
    """The recursion's results, all (meanings × utterances): L_0, L_depth, S_depth."""

    literal: np.ndarray
    pragmatic: np.ndarray
    speaker: np.ndarray


def rsa_tables(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
               depth: int = DEPTH) -> RSATables:
    """The RSA recursion. `prior_m` (M,), `truth` (M × U, truth[m, u] = u ⊨ m), `costs` (U,).

    Meanings with prior 0 get zero rows; an utterance true of no meaning with prior gets a zero column."""
    P = np.asarray(prior_m, dtype=np.float64)[:, None]
    S = np.asarray(truth, dtype=np.float64)
    weight = np.exp(-alpha * np.asarray(costs, dtype=np.float64))[None, :]
    square = alpha == 2.0
    literal = None
    for _ in range(depth):
        L = P * S
        col = L.sum(axis=0, keepdims=True)
        L = np.divide(L, col, out=np.zeros_like(L), where=col > 0)
        if literal is None:
            literal = L
        S = (L * L if square else L ** alpha) * weight
        row = S.sum(axis=1, keepdims=True)
        S = np.divide(S, row, out=np.zeros_like(S), where=row > 0)
    L = P * S
    col = L.sum(axis=0, keepdims=True)
    L = np.divide(L, col, out=np.zeros_like(L), where=col > 0)
    if literal is None:  # depth 0
        literal = L
        row = S.sum(axis=1, keepdims=True)
        S = np.divide(S, row, out=np.zeros_like(S), where=row > 0)
    return RSATables(literal, L, S)


def rsa_listener(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
                 depth: int = DEPTH) -> np.ndarray:
    """L_depth(m | u), (M × U): each column a distribution over meanings."""
    return rsa_tables(prior_m, truth, costs, alpha, depth).pragmatic


def rsa_speaker(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
                depth: int = DEPTH) -> np.ndarray:
    """S_depth(u | m), (M × U): each row (of a meaning with prior) a distribution over utterances."""
    return rsa_tables(prior_m, truth, costs, alpha, depth).speaker


class UtteranceSet:
    """Every relaxation of the given meanings of a space: ``rows`` (U × K feature ids), ``costs`` (U,),
    ``truth`` (len(meanings) × U): u ⊨ m."""

    def __init__(self, space: MeaningSpace, meanings: np.ndarray):
        fx = space.features
        pad = fx.pad
        self.space = space
        self.meanings = np.asarray(meanings, dtype=np.int64)
        mrows = space.rows[self.meanings]  # Mk × K
        kind = fx.kind[mrows]
        is_cat = (kind >= CLASS) & (kind <= TYPE)
        cat = np.where(is_cat, mrows, pad).min(axis=1)  # the category feature (at most one), else PAD
        rest = np.where(is_cat, pad, mrows)
        rest = np.sort(rest, axis=1)[:, :5]
        anc = fx.ancestors[cat]  # (subclass, class) above the category
        cat_kind = fx.kind[cat]
        cls = np.where(cat_kind == CLASS, cat, anc[:, 1])
        sub = np.where(cat_kind == SUBCLASS, cat, np.where(cat_kind == TYPE, anc[:, 0], pad))
        typ = np.where(cat_kind == TYPE, cat, pad)
        cls = np.where(cat_kind >= CLASS, cls, pad)
        values = np.concatenate([np.full((len(mrows), 1), pad), cls[:, None], sub[:, None], typ[:, None], rest],
                                axis=1)
        rows = values[:, _RELAX_TEMPLATE].reshape(-1, _RELAX_TEMPLATE.shape[1]) if len(mrows) else \
            np.zeros((0, _RELAX_TEMPLATE.shape[1]), dtype=np.int64)
        self.rows = _unique_rows(rows)
        ukind = fx.kind[self.rows]
        n_keys = (self.rows != pad).sum(axis=1)
        level = np.where(ukind <= TYPE, ukind, 0).max(axis=1) if len(self.rows) else np.zeros(0, dtype=np.int64)
        self.n_keys = n_keys
        self.level = level
        self.costs = (n_keys - 1) + LEVEL_COSTS[level]
        # truth: features of u ⊆ features implied by m (its own + the ancestors of its category)
        used = np.unique(self.rows[self.rows != pad])
        col = np.full(pad + 1, -1, dtype=np.int64)
        col[used] = np.arange(len(used))
        U = np.zeros((len(self.rows), len(used)), dtype=np.float32)
        r, c = np.nonzero(self.rows != pad)
        U[r, col[self.rows[r, c]]] = 1.0
        implied = np.zeros((len(mrows), len(used)), dtype=np.float32)
        every = np.concatenate([mrows, cls[:, None], sub[:, None]], axis=1)
        keep = (every != pad) & (col[every] >= 0)
        r, c = np.nonzero(keep)
        implied[r, col[every[r, c]]] = 1.0
        self.truth = ((1.0 - implied) @ U.T) == 0  # Mk × U: no feature of u missing from m
        self._col = col

    def __len__(self) -> int:
        return len(self.rows)

    @cached_property
    def _lookup(self) -> dict[tuple[int, ...], int]:
        pad = self.space.features.pad
        return {tuple(int(x) for x in r if x != pad): i for i, r in enumerate(self.rows)}

    def index(self, utterance: Utterance) -> int | None:
        """Index of a concrete utterance (one reading), or None if it is not among the relaxations."""
        row = self.space.features.row_of(utterance)
        return None if row is None else self._lookup.get(tuple(int(x) for x in row))

    def utterance(self, i: int) -> Utterance:
        return self.space.features.describe(self.rows[i])


class Pragmatics:
    """The RSA context of one prior over a meaning space: kept meanings, their utterances, the tables."""

    def __init__(self, space: MeaningSpace, prior: np.ndarray, alpha: float = ALPHA, depth: int = DEPTH):
        self.space = space
        self.alpha = alpha
        self.depth = depth
        prior = np.asarray(prior, dtype=np.float64)
        self.kept = np.flatnonzero(prior > 0)
        p = prior[self.kept]
        self.prior = p / p.sum() if p.sum() > 0 else p
        self.utterances = UtteranceSet(space, self.kept)

    @cached_property
    def tables(self) -> RSATables:
        return rsa_tables(self.prior, self.utterances.truth, self.utterances.costs, self.alpha, self.depth)

    def speaker_distribution(self, meaning: int) -> np.ndarray:
        """S_depth(· | m) for meaning index `meaning` of the space (must have prior > 0)."""
        k = np.searchsorted(self.kept, meaning)
        if k >= len(self.kept) or self.kept[k] != meaning:
            raise ValueError(f"meaning {meaning} has prior 0: the speaker never has it in mind")
        return self.tables.speaker[k]


def speaker(pragmatics: Pragmatics, meaning: int, rng: np.random.Generator) -> Utterance:
    """Sample what the benchmark's speaker says for meaning index `meaning`: u ~ S_depth(· | m)."""
    dist = pragmatics.speaker_distribution(meaning)
    u = int(rng.choice(len(dist), p=dist / dist.sum()))
    return pragmatics.utterances.utterance(u)


def sample_meaning(space: MeaningSpace, prior: np.ndarray, rng: np.random.Generator) -> int:
    """A meaning index drawn from a prior over the space."""
    p = np.asarray(prior, dtype=np.float64)
    return int(rng.choice(len(p), p=p / p.sum()))
