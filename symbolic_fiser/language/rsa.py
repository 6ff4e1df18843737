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

from functools import cached_property, lru_cache

import numpy as np

from .meanings import CLASS, SUBCLASS, TYPE, MeaningSpace
from .utterance import Utterance

ALPHA = 2.0  # speaker rationality (benchmark: BETA_query2)
DEPTH = 10
LEVEL_COSTS = np.array([0.0, 0.0, 1.0, 2.0])  # none, class, subclass, type
FLOOR = 1e-100  # speaker probabilities below FLOOR × the row's best are set to 0



@lru_cache(maxsize=8)
def _subsets(n: int) -> np.ndarray:
    """Every subset of n items, as a (2^n × n) boolean matrix."""
    out = np.array([[mask >> j & 1 for j in range(n)] for mask in range(1 << n)], dtype=bool).reshape(-1, n)
    out.setflags(write=False)
    return out


class RSATables:
    """The recursion's results, all (meanings × utterances): ``speaker`` = S_depth; ``literal`` = L_0 and
    ``pragmatic`` = L_depth are formed on first use (`listener_at` gives a few columns only). The sparse
    recursion keeps S_depth as (meaning, utterance, value) triples and forms the dense table only if asked."""

    def __init__(self, prior: np.ndarray, truth: np.ndarray, depth: int, speaker: np.ndarray | None = None,
                 triples: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None):
        self.prior = prior
        self.truth = truth
        self.depth = depth
        self._speaker = speaker
        self.triples = triples

    @property
    def speaker(self) -> np.ndarray:
        if self._speaker is None:
            m, u, v = self.triples
            S = np.zeros(self.truth.shape)
            S[m, u] = v
            self._speaker = S
        return self._speaker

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

    def speaker_columns(self, columns) -> np.ndarray:
        """Σ over `columns` of S_depth(u | m), per meaning (M,)."""
        columns = np.asarray(list(columns), dtype=np.int64)
        if self._speaker is None and self.triples is not None:
            m, u, v = self.triples
            keep = np.isin(u, columns)
            return np.bincount(m[keep], weights=v[keep], minlength=len(self.prior))
        return self.speaker[:, columns].sum(axis=1)

    def listener_at(self, columns, pragmatic: bool = True) -> np.ndarray:
        """L(m | said) for a said text whose readings are `columns`: ∝ P(m) · Σ_readings S(u | m)."""
        if pragmatic and self.depth:
            v = self.prior * self.speaker_columns(columns)
        else:
            v = self.prior * self.truth[:, list(columns)].sum(axis=1)
        total = v.sum()
        return v / total if total > 0 else v


def rsa_tables(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
               depth: int = DEPTH, method: str = "auto") -> RSATables:
    """The RSA recursion. `prior_m` (M,), `truth` (M × U, truth[m, u] = u ⊨ m), `costs` (U,).

    Meanings with prior 0 get zero rows; an utterance true of no meaning with prior gets a zero column.
    Computed without forming every L_k: with c_k(u) = Σ_m P(m) S_k(u | m),
    S_{k+1}(u | m) ∝ (P(m) S_k(u | m) / c_k(u))^α e^{−α Cost(u)} ∝ (S_k(u | m) / c_k(u))^α · e^{−α Cost(u)}
    (P(m)^α is constant along a row and goes with the row normalisation).

    S_k is zero wherever u ⊨ m is false, and the truth table is sparse (about 1 % of the entries on a big
    scene), so ``method="sparse"`` runs the recursion on the true (m, u) pairs only; ``"dense"`` on the full
    tables; ``"auto"`` picks sparse when under a quarter of the entries are true and the table is not tiny."""
    P = np.asarray(prior_m, dtype=np.float64)
    live = P > 0
    S0 = np.asarray(truth, dtype=np.float64) * live[:, None]
    weight = np.exp(-alpha * np.asarray(costs, dtype=np.float64))
    if method == "auto":
        method = "sparse" if S0.size > 4096 and np.count_nonzero(S0) < 0.25 * S0.size else "dense"
    if method == "sparse":
        return RSATables(P, S0, depth, triples=_sparse_recursion(P, S0, weight, alpha, depth))
    if method != "dense":
        raise ValueError(f"method must be 'auto', 'dense' or 'sparse', got {method!r}")
    S = S0
    square = alpha == 2.0
    for k in range(depth):
        c = P @ S
        R = S / np.where(c > 0, c, 1.0)[None, :]  # L_k(m | u) / P(m): at most 1 / P(m), no overflow
        S = (R * R if square else R ** alpha) * weight[None, :]
        # Drop what is 1e-100 times below a row's best utterance: doubly-exponential decay would otherwise
        # reach subnormal floats, on which arithmetic is ~100 times slower; the dropped part cannot matter.
        S[S < FLOOR * S.max(axis=1, keepdims=True)] = 0.0
        row = S.sum(axis=1)
        S /= np.where(row > 0, row, 1.0)[:, None]
    if depth == 0:  # the literal speaker, normalised for sampling
        row = S.sum(axis=1)
        S = S / np.where(row > 0, row, 1.0)[:, None]
    return RSATables(P, S0, depth, speaker=S)


def _sparse_recursion(P: np.ndarray, S0: np.ndarray, weight: np.ndarray, alpha: float, depth: int):
    """The same recursion on the nonzero (m, u) pairs of S0, in row-major order."""
    M, U = S0.shape
    m, u = np.nonzero(S0)
    v = S0[m, u]
    if len(m) == 0:
        return m, u, v
    _, starts, pos = np.unique(m, return_index=True, return_inverse=True)  # m is sorted: rows are runs
    Pm, w = P[m], weight[u]
    square = alpha == 2.0
    for k in range(depth):
        c = np.bincount(u, weights=Pm * v, minlength=U)
        R = v / np.where(c > 0, c, 1.0)[u]
        v = (R * R if square else R ** alpha) * w
        v[v < FLOOR * np.maximum.reduceat(v, starts)[pos]] = 0.0
        row = np.add.reduceat(v, starts)
        v /= np.where(row > 0, row, 1.0)[pos]
    if depth == 0:
        row = np.add.reduceat(v, starts)
        v = v / np.where(row > 0, row, 1.0)[pos]
    return m, u, v


def rsa_listener(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
                 depth: int = DEPTH) -> np.ndarray:
    """L_depth(m | u), (M × U): each column a distribution over meanings."""
    return rsa_tables(prior_m, truth, costs, alpha, depth).pragmatic


def rsa_speaker(prior_m: np.ndarray, truth: np.ndarray, costs: np.ndarray, alpha: float = ALPHA,
                depth: int = DEPTH) -> np.ndarray:
    """S_depth(u | m), (M × U): each row (of a meaning with prior) a distribution over utterances."""
    return rsa_tables(prior_m, truth, costs, alpha, depth).speaker


def _unique_codes(codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distinct rows of a (n × words) uint64 array (lexicographic order), and each row's index among them."""
    if codes.shape[1] == 1:
        uniq, inverse = np.unique(codes[:, 0], return_inverse=True)
        return uniq[:, None], inverse.reshape(-1)
    if len(codes) == 0:
        return codes, np.zeros(0, dtype=np.int64)
    order = np.lexsort(codes.T[::-1])
    ordered = codes[order]
    keep = np.ones(len(ordered), dtype=bool)
    keep[1:] = np.any(ordered[1:] != ordered[:-1], axis=1)
    inverse = np.empty(len(codes), dtype=np.int64)
    inverse[order] = np.cumsum(keep) - 1
    return ordered[keep], inverse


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
        rest = np.sort(rest, axis=1)[:, :max(mrows.shape[1] - 1, 0)]  # the non-category keys (≤ one per row)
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
        subsets = _subsets(rest.shape[1])[None, :, :, None]
        rest_codes = np.bitwise_or.reduce(np.where(subsets, rest_bits[:, None, :, :], np.uint64(0)),
                                          axis=2)  # Mk × 2^keys × W
        all_codes = (cat_codes[:, :, None, :] | rest_codes[:, None, :, :]).reshape(-1, n_words)
        codes, inverse = _unique_codes(all_codes)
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
        # truth: u ⊨ m exactly when u is one of m's relaxations, which are the codes made from m's own row
        truth = np.zeros((len(mrows), len(codes)), dtype=bool)
        truth[np.repeat(np.arange(len(mrows)), all_codes.shape[0] // max(len(mrows), 1)), inverse] = True
        self.truth = truth  # Mk × U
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


def kept_prior(prior) -> tuple[np.ndarray, np.ndarray]:
    """(the meanings with prior mass, their prior renormalised): what an RSA context keeps of a prior."""
    prior = np.asarray(prior, dtype=np.float64)
    kept = np.flatnonzero(prior > 0)
    p = prior[kept]
    return kept, (p / p.sum() if p.sum() > 0 else p)


def utterance_set(space: MeaningSpace, rows: np.ndarray, known: "dict[bytes, UtteranceSet] | None" = None
                  ) -> UtteranceSet:
    """The utterances of the meanings `rows` of `space`, taken from `known` (utterance sets already made over
    `space`, by their rows' bytes) when it has them; the one made here is added to it."""
    key = rows.tobytes()
    us = known.get(key) if known is not None else None
    if us is None:
        us = UtteranceSet(space, rows)
        if known is not None:
            known[key] = us
    return us


class Pragmatics:
    """The RSA context of one prior over a meaning space: kept meanings, their utterances, the tables."""

    def __init__(self, space: MeaningSpace, prior: np.ndarray, alpha: float = ALPHA, depth: int = DEPTH,
                 known: "dict[bytes, UtteranceSet] | None" = None):
        """`known`: utterance sets already made over `space`, by their meanings' bytes (an utterance set
        depends on the space and the kept meanings only, not on the prior's values); the one made here is
        added to it."""
        self.space = space
        self.alpha = alpha
        self.depth = depth
        self.kept, self.prior = kept_prior(prior)
        self.utterances = utterance_set(space, self.kept, known)

    @cached_property
    def tables(self) -> RSATables:
        return rsa_tables(self.prior, self.utterances.truth, self.utterances.costs, self.alpha, self.depth)

    def literal_at(self, columns) -> np.ndarray:
        """L_0(m | said) over the kept meanings, as ``tables.listener_at(columns, pragmatic=False)``, without
        running the recursion when the tables are not needed otherwise (the literal listener needs only the
        prior and the truth table, built here as `rsa_tables` builds them)."""
        if "tables" in self.__dict__:
            return self.tables.listener_at(columns, pragmatic=False)
        P = np.asarray(self.prior, dtype=np.float64)
        S0 = np.asarray(self.utterances.truth, dtype=np.float64) * (P > 0)[:, None]
        return RSATables(P, S0, 0).listener_at(columns, pragmatic=False)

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


class TaskPragmatics:
    """The RSA context of one prior over a task kind's (description, argument) meanings (`TaskMeanings`).

    Utterances are (relaxation, argument) pairs: each relaxation of a kept meaning's description with the
    meaning's argument said (if the kind says it, cost + `argument_cost`) and unsaid (if the kind may leave it
    out: true of every argument), as the benchmark's `get_utterances_under_meaning`. Columns come in blocks of
    the description utterances (`utterances`, over the kept descriptions): one block per said argument (in the
    order of `said`), then the unsaid block."""

    def __init__(self, tm, prior: np.ndarray, alpha: float = ALPHA, depth: int = DEPTH,
                 known: "dict[bytes, UtteranceSet] | None" = None):
        self.tm = tm
        self.alpha = alpha
        self.depth = depth
        self.kept, self.prior = kept_prior(prior)
        M = max(len(tm.space), 1)
        rows, self.args = self.kept % M, self.kept // M
        urows, pos = np.unique(rows, return_inverse=True)
        self.utterances = us = utterance_set(tm.space, urows, known)
        kind = tm.kind
        self.said = [int(a) for a in np.unique(self.args)] if kind.has_argument else []
        self.blocks: list[int | None] = list(self.said) + ([None] if kind.unsaid_argument else [])
        U0 = len(us)
        T = us.truth[pos]  # kept meanings × description utterances
        truth = np.zeros((len(self.kept), U0 * len(self.blocks)), dtype=bool)
        costs = []
        for b, a in enumerate(self.blocks):
            if a is None:
                truth[:, b * U0:(b + 1) * U0] = T
                costs.append(us.costs)
            else:
                sel = self.args == a
                truth[sel, b * U0:(b + 1) * U0] = T[sel]
                costs.append(us.costs + kind.argument_cost)
        self.truth = truth
        self.costs = np.concatenate(costs) if costs else np.zeros(0)

    @cached_property
    def tables(self) -> RSATables:
        return rsa_tables(self.prior, self.truth, self.costs, self.alpha, self.depth)

    def columns(self, readings, argument=...) -> list[int]:
        """The columns of a said text: its description `readings` (Utterances) with `argument` said (an
        argument value; `...` = unsaid). Empty when the kind never says it so or no reading is a relaxation."""
        if argument is ...:
            block = self.blocks.index(None) if None in self.blocks else None
        else:
            j = self.tm.argument_index.get(argument)
            block = self.blocks.index(j) if j is not None and j in self.said else None
        if block is None:
            return []
        U0 = len(self.utterances)
        out: list[int] = []
        for r in readings:
            u = self.utterances.index(r)
            if u is not None and block * U0 + u not in out:
                out.append(block * U0 + u)
        return out

    def literal_at(self, columns) -> np.ndarray:
        """L_0(m | said) over the kept meanings: ∝ P(m) · Σ_columns [u ⊨ m] (the said columns only)."""
        v = self.prior * self.truth[:, list(columns)].sum(axis=1)
        total = v.sum()
        return v / total if total > 0 else v
