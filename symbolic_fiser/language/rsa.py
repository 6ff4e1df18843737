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

from functools import cached_property

import numpy as np

from .meanings import CLASS, SUBCLASS, TYPE, MeaningSpace
from .utterance import Utterance

ALPHA = 2.0  # speaker rationality (benchmark: BETA_query2)
DEPTH = 10
LEVEL_COSTS = np.array([0.0, 0.0, 1.0, 2.0])  # none, class, subclass, type

_SUBSETS = np.array([[mask >> j & 1 for j in range(5)] for mask in range(32)], dtype=bool)  # of ≤ 5 other keys


class RSATables:
    """The recursion's results, all (meanings × utterances): ``speaker`` = S_depth; ``literal`` = L_0 and
    ``pragmatic`` = L_depth are formed on first use (`listener_at` gives a few columns only)."""

    def __init__(self, prior: np.ndarray, truth: np.ndarray, speaker: np.ndarray, depth: int):
        self.prior = prior
        self.truth = truth
        self.speaker = speaker
        self.depth = depth

    def _listener(self, S: np.ndarray) -> np.ndarray:
        L = self.prior[:, None] * S
        col = L.sum(axis=0)
        return L / np.where(col > 0, col, 1.0)[None, :]

    @cached_property
    def literal(self) -> np.ndarray:
        return self._listener(self.truth)

    @cached_property
    def pragmatic(self) -> np.ndarray:
        return self._listener(self.speaker) if self.depth else self.literal

    def listener_at(self, columns, pragmatic: bool = True) -> np.ndarray:
        """L(m | said) for a said text whose readings are `columns`: ∝ P(m) · Σ_readings S(u | m)."""
        S = self.speaker if pragmatic and self.depth else self.truth
        v = self.prior * S[:, list(columns)].sum(axis=1)
        total = v.sum()
        return v / total if total > 0 else v


def rsa_tables(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
               depth: int = DEPTH) -> RSATables:
    """The RSA recursion. `prior_m` (M,), `truth` (M × U, truth[m, u] = u ⊨ m), `costs` (U,).

    Meanings with prior 0 get zero rows; an utterance true of no meaning with prior gets a zero column.
    Computed without forming every L_k: with c_k(u) = Σ_m P(m) S_k(u | m),
    S_{k+1}(u | m) ∝ (P(m) S_k(u | m) / c_k(u))^α e^{−α Cost(u)} ∝ S_k(u | m)^α · e^{−α Cost(u)} / c_k(u)^α
    (P(m)^α is constant along a row and goes with the row normalisation)."""
    P = np.asarray(prior_m, dtype=np.float64)
    live = P > 0
    S0 = np.asarray(truth, dtype=np.float64) * live[:, None]
    S = S0
    weight = np.exp(-alpha * np.asarray(costs, dtype=np.float64))
    square = alpha == 2.0
    for k in range(depth):
        c = P @ S
        scale = np.where(c > 0, weight / np.where(c > 0, c, 1.0) ** alpha, 0.0)
        S = (S * S if square else S ** alpha) * scale[None, :]
        row = S.sum(axis=1)
        S /= np.where(row > 0, row, 1.0)[:, None]
    if depth == 0:  # the literal speaker, normalised for sampling
        row = S.sum(axis=1)
        S = S / np.where(row > 0, row, 1.0)[:, None]
    return RSATables(P, S0, S, depth)


def rsa_listener(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
                 depth: int = DEPTH) -> np.ndarray:
    """L_depth(m | u), (M × U): each column a distribution over meanings."""
    return rsa_tables(prior_m, truth, costs, alpha, depth).pragmatic


def rsa_speaker(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
                depth: int = DEPTH) -> np.ndarray:
    """S_depth(u | m), (M × U): each row (of a meaning with prior) a distribution over utterances."""
    return rsa_tables(prior_m, truth, costs, alpha, depth).speaker


def _unique_codes(codes: np.ndarray) -> np.ndarray:
    """Distinct rows of a (n × words) uint64 array (lexicographic order)."""
    if codes.shape[1] == 1:
        return np.unique(codes[:, 0])[:, None]
    if len(codes) == 0:
        return codes
    order = np.lexsort(codes.T[::-1])
    ordered = codes[order]
    keep = np.ones(len(ordered), dtype=bool)
    keep[1:] = np.any(ordered[1:] != ordered[:-1], axis=1)
    return ordered[keep]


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
        # Each relaxation is a set of features: a bit code over the features these meanings use (no sorting).
        every = np.concatenate([mrows, cls[:, None], sub[:, None]], axis=1)  # all a meaning implies
        used = np.unique(every[every != pad])
        col = np.full(pad + 1, -1, dtype=np.int64)
        col[used] = np.arange(len(used))
        n_words = max(1, -(-len(used) // 64))

        def code(fids: np.ndarray) -> np.ndarray:  # (..., k) feature ids → (..., n_words) uint64 bit sets
            c = col[fids]
            out = np.zeros(fids.shape[:-1] + (n_words,), dtype=np.uint64)
            for w in range(n_words):
                inw = (c >= 64 * w) & (c < 64 * (w + 1))
                bits = np.left_shift(np.uint64(1), np.where(inw, c - 64 * w, 0).astype(np.uint64))
                out[..., w] = np.bitwise_or.reduce(np.where(inw, bits, np.uint64(0)), axis=-1)
            return out

        cat_codes = code(np.stack([np.full(len(mrows), pad), cls, sub, typ], axis=1)[:, :, None])  # Mk × 4 × W
        rest_bits = code(rest[:, :, None])  # Mk × 5 × W
        rest_codes = np.bitwise_or.reduce(np.where(_SUBSETS[None, :, :, None], rest_bits[:, None, :, :],
                                                   np.uint64(0)), axis=2)  # Mk × 32 × W
        all_codes = (cat_codes[:, :, None, :] | rest_codes[:, None, :, :]).reshape(-1, n_words)
        codes = _unique_codes(all_codes)
        bits = np.unpackbits(np.ascontiguousarray(codes.astype("<u8")).view(np.uint8), axis=1, bitorder="little")
        bits = bits[:, :len(used)].astype(bool)  # U × F: the features of each utterance
        r, c = np.nonzero(bits)
        n_keys = bits.sum(axis=1)
        K = max(int(n_keys.max(initial=0)), 1)
        rows = np.full((len(bits), K), pad, dtype=np.int64)
        slot = np.arange(len(c)) - np.searchsorted(r, r)  # position of each feature within its row
        rows[r, slot] = used[c]
        self.rows = np.sort(rows, axis=1)
        ukind = fx.kind[self.rows]
        level = np.where(ukind <= TYPE, ukind, 0).max(axis=1) if len(self.rows) else np.zeros(0, dtype=np.int64)
        self.n_keys = n_keys
        self.level = level
        self.costs = (n_keys - 1) + LEVEL_COSTS[level]
        # truth: the features of u ⊆ the features implied by m (its own + the ancestors of its category)
        implied = code(every)  # Mk × W
        self.truth = ~np.any((~implied)[:, None, :] & codes[None, :, :], axis=2)  # Mk × U
        self._col = col

    def __len__(self) -> int:
        return len(self.rows)

    def index(self, utterance: Utterance) -> int | None:
        """Index of a concrete utterance (one reading), or None if it is not among the relaxations."""
        row = self.space.features.row_of(utterance)
        if row is None or len(row) > self.rows.shape[1] or len(self.rows) == 0:
            return None
        full = np.full(self.rows.shape[1], self.space.features.pad, dtype=np.int64)
        full[:len(row)] = row
        hit = np.flatnonzero((self.rows == full).all(axis=1))
        return int(hit[0]) if len(hit) else None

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
