"""The meaning space of a scene and the prior P(m | g) (spec section 5, step 5).

A meaning is a constraint set, like a description: for one non-location object, any subset of {category,
position (its direct container), each of its state keys}, the category at the class, subclass or type level.
Meanings are deduplicated by content, so two objects that share a description share the meaning. Its extension
A(m) is the set of non-location objects it matches; the benchmark's usefulness check also looks at locations
(``dusty: True`` matches a dusty floor, which can never be handed over), so `MeaningSpace.touches_location`
records whether a location matches too.

Everything is vectorised: a constraint is a *feature* ``(key, value)`` with an id; each object has a packed bit
row over features; a meaning is a short row of feature ids; its extension is the AND of its features' object
masks. P(m | g) > 0 needs every matched object useful, and a meaning matches the object it was made from, so
meanings made from objects without a reward always get 0: `MeaningSpace(world, generators=useful names)`
enumerates only those, which is exact for the prior and much smaller than the full space.
"""
from __future__ import annotations

from functools import cached_property, lru_cache
from typing import Iterable, Mapping, Sequence

import numpy as np

from ..kinds import kind_of
from ..world import World
from .utterance import Utterance

BETA = 3.0  # rationality of the meaning choice (benchmark: BETA_query1)
KEY_COST = 0.5  # cost per extra key in P(m | g) (benchmark: C1)
THRESHOLD = 1e-3  # meanings under this after normalising are dropped

# feature kinds
CLASS, SUBCLASS, TYPE, POSITION, STATE = 1, 2, 3, 4, 5
_KIND = {"class": CLASS, "subclass": SUBCLASS, "type": TYPE, "inside": POSITION, "ontop": POSITION}
LEVEL_NAMES = (None, "class", "subclass", "type")
MAX_STATES = 4  # a benchmark receptacle has at most open, dusty, colour, size (more are allowed, just slower)


class WorldFeatures:
    """Features of one world: ids for (key, value) constraints and, per feature, the packed set of objects
    that have it. Objects are ordered non-locations first (``names``), then locations."""

    def __init__(self, world: World):
        movables = [o for o in world if not o.is_location]
        locations = [o for o in world if o.is_location]
        self.world = world
        self.names: tuple[str, ...] = tuple(o.name for o in movables)
        self.n_movable = len(movables)
        self.n_objects = len(movables) + len(locations)
        # per object its (key, value) constraints: class, subclass, type, [position], states
        keys_per = []
        for o in movables + locations:
            ks = [("class", o.cls), ("subclass", o.subclass), ("type", o.type)]
            if o.relation is not None:
                ks.append((o.relation, o.container))
            ks += o.states.items()
            keys_per.append(ks)
        flat = [k for ks in keys_per for k in ks]
        ids: dict[tuple[str, object], int] = {k: i for i, k in enumerate(dict.fromkeys(flat))}  # first-use order
        # (feature, object) pairs of the membership matrix
        feat_of = np.fromiter(map(ids.__getitem__, flat), dtype=np.int64, count=len(flat))
        lens = np.fromiter(map(len, keys_per), dtype=np.int64, count=len(keys_per))
        obj_of = np.repeat(np.arange(len(keys_per)), lens)
        starts = np.cumsum(lens) - lens
        cls_f, sub_f, type_f = feat_of[starts], feat_of[starts + 1], feat_of[starts + 2]
        self.parent: dict[int, int] = dict(zip(type_f.tolist(), sub_f.tolist()))  # type -> subclass,
        self.parent.update(zip(sub_f.tolist(), cls_f.tolist()))  # subclass -> class
        # per movable object: [class, subclass, type, position, state1..state4] feature ids (PAD = none)
        n_states = max((len(o.states) for o in movables), default=0)
        self.max_states = max(n_states, MAX_STATES)
        width = 4 + self.max_states
        has_pos = np.array([o.relation is not None for o in movables + locations] or [False])
        slot = np.arange(len(flat)) - starts[obj_of]
        slot = slot + ((slot >= 3) & ~has_pos[obj_of])  # no position: states start one column later
        kinds = [_KIND.get(k, STATE) for k, _ in ids]
        member = np.zeros((len(ids) + 1, self.n_objects), dtype=bool)
        member[feat_of, obj_of] = True
        self.ids = ids
        self.keys: list[tuple[str, object]] = list(ids)
        self.n_features = len(kinds)
        self.pad = self.n_features  # the "no constraint" feature: every object has it
        self.kind = np.array(kinds + [0], dtype=np.int8)
        member[self.pad] = True
        self.member = member
        self.packed = np.packbits(member, axis=1, bitorder="little")
        attrs = np.full((self.n_movable, width), self.pad, dtype=np.int64)
        mov = obj_of < self.n_movable
        attrs[obj_of[mov], slot[mov]] = feat_of[mov]
        self.attrs = attrs
        self.index = {n: i for i, n in enumerate(self.names)}
        anc = np.full((self.n_features + 1, 2), self.pad, dtype=np.int64)  # (subclass, class) above a feature
        parent = self.parent
        types = [f for f in parent if kinds[f] == TYPE]
        subclasses = [f for f in parent if kinds[f] == SUBCLASS]
        anc[types, 0] = [parent[f] for f in types]
        anc[types, 1] = [parent[parent[f]] for f in types]
        anc[subclasses, 1] = [parent[f] for f in subclasses]
        self.ancestors = anc

    def extension_packed(self, rows: np.ndarray) -> np.ndarray:
        """Packed object sets (rows × bytes) of feature-id rows (PAD = no constraint)."""
        return np.bitwise_and.reduce(self.packed[rows], axis=1)

    def unpack(self, packed: np.ndarray) -> np.ndarray:
        return np.unpackbits(packed, axis=1, count=self.n_objects, bitorder="little").astype(bool)

    def row_of(self, description: Mapping[str, object] | Utterance) -> np.ndarray | None:
        """Sorted feature-id row of a concrete description, or None if a constraint is not in this world."""
        d = description.to_dict() if isinstance(description, Utterance) else description
        out = []
        for k, v in d.items():
            i = self.ids.get((k, v))
            if i is None:
                return None
            out.append(i)
        return np.array(sorted(out), dtype=np.int64)

    def describe(self, row: Iterable[int]) -> Utterance:
        return Utterance.from_dict({self.keys[i][0]: self.keys[i][1] for i in row if i != self.pad})


@lru_cache(maxsize=8)
def _template(n_cat: int, n_rest: int) -> np.ndarray:
    """Index rows into [PAD, cat1..cat_n_cat, rest1..rest_n_rest]: one category option (or none) and any
    subset of the rest."""
    rows = []
    for c in range(n_cat + 1):
        for mask in range(1 << n_rest):
            r = [c]
            r += [1 + n_cat + j if mask >> j & 1 else 0 for j in range(n_rest)]
            rows.append(r)
    out = np.array(rows, dtype=np.int64)
    out.setflags(write=False)
    return out




def _unique_rows(rows: np.ndarray) -> np.ndarray:
    """Sort each row (PAD, the largest id, goes last) and drop repeated rows; order: lexicographic."""
    rows = np.sort(rows, axis=1)
    if len(rows) == 0:
        return rows
    bits = max(int(rows.max()).bit_length(), 1)
    if bits * rows.shape[1] <= 63:  # pack a row into one integer: 1-D unique is much faster
        shifts = np.arange(rows.shape[1] - 1, -1, -1, dtype=np.int64) * bits
        codes = np.unique((rows << shifts).sum(axis=1))
        return (codes[:, None] >> shifts) & ((1 << bits) - 1)
    return np.unique(rows, axis=0)


class MeaningSpace:
    """Every meaning of a scene (or those made from `generators` only), with extensions.

    Attributes: ``rows`` (M × K feature ids, PAD-filled), ``n_keys`` (M,), ``level`` (M,: 0 none, 1 class,
    2 subclass, 3 type), ``extension`` (M × N bool over ``names``, the non-location objects),
    ``touches_location`` (M,).
    """

    def __init__(self, world: World, generators: Iterable[str] | None = None,
                 features: WorldFeatures | None = None):
        fx = features if features is not None else WorldFeatures(world)
        self.features = fx
        self.world = world
        self.names = fx.names
        if generators is None:
            gen = np.arange(fx.n_movable)
        else:
            gen = np.array(sorted({fx.index[n] for n in generators if n in fx.index}), dtype=np.int64)
        pad = np.full((len(gen), 1), fx.pad, dtype=np.int64)
        values = np.concatenate([pad, fx.attrs[gen]], axis=1)  # [PAD, class, subclass, type, pos, states...]
        template = _template(3, 1 + fx.max_states)  # category ∈ {none, class, subclass, type}; position; states
        rows = values[:, template].reshape(-1, template.shape[1])
        self.rows = _unique_rows(rows)
        kind = fx.kind[self.rows]
        self.n_keys = (self.rows != fx.pad).sum(axis=1)
        self.level = np.where(kind <= TYPE, kind, 0).max(axis=1).astype(np.int64)
        packed = fx.extension_packed(self.rows)
        full = fx.unpack(packed)
        self.extension = full[:, :fx.n_movable]
        self.touches_location = full[:, fx.n_movable:].any(axis=1)

    def __len__(self) -> int:
        return len(self.rows)

    def description(self, i: int) -> Utterance:
        return self.features.describe(self.rows[i])

    def attributes(self, i: int) -> dict[str, object]:
        """Meaning `i` as the benchmark's ``_meaning[1]``: {attr: value} (keys in feature order)."""
        keys = self.features.keys
        return {keys[f][0]: keys[f][1] for f in self.rows[i].tolist() if f != self.features.pad}

    @cached_property
    def _lookup(self) -> dict[tuple[int, ...], int]:
        pad = self.features.pad
        return {tuple(int(x) for x in r if x != pad): i for i, r in enumerate(self.rows)}

    def index(self, description: Mapping[str, object] | Utterance) -> int | None:
        row = self.features.row_of(description)
        return None if row is None else self._lookup.get(tuple(int(x) for x in row))

    def objects(self, i: int) -> list[str]:
        return [self.names[j] for j in np.flatnonzero(self.extension[i])]


def _reward_matrix(space: MeaningSpace, rewards_list: Sequence[Mapping[str, float]]) -> np.ndarray:
    R = np.full((len(rewards_list), len(space.names)), np.nan)
    index = space.features.index
    for g, rewards in enumerate(rewards_list):
        for name, r in rewards.items():
            j = index.get(name)
            if j is not None:
                R[g, j] = float(r)
    return R


def prior_pairs(space: MeaningSpace, rewards_list: Sequence[Mapping[str, float]], beta: float = BETA,
                key_cost: float = KEY_COST, threshold: float = THRESHOLD):
    """P(m | g) for several goals, sparse: arrays (goal, meaning, p) of the nonzero entries, sorted by goal.

    A meaning is possible for g when every object it matches is useful for g: counting, for each goal, the
    useful objects inside each meaning (through the meanings that contain each object) and comparing with the
    meaning's size needs work only in proportion to the useful objects, not goals × meanings × objects."""
    gi, mi, logit = possible_logits(space, rewards_list, beta, key_cost)
    if len(gi) == 0:
        return gi, mi, logit
    return normalise_pairs(gi, mi, logit, threshold)


def possible_logits(space: MeaningSpace, rewards_list: Sequence[Mapping[str, float]], beta: float = BETA,
                    key_cost: float = KEY_COST):
    """The possible (goal, meaning) pairs of `prior_pairs`, sorted, with their logits
    β · (mean reward − key_cost · (keys − 1)), not yet normalised."""
    M, G = len(space), len(rewards_list)
    empty = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    if M == 0 or G == 0:
        return empty
    R = _reward_matrix(space, rewards_list)  # G × N, NaN = not useful
    g_of, o_of = np.nonzero(~np.isnan(R))
    if len(g_of) == 0:
        return empty
    r_of = R[g_of, o_of]
    ext = space.extension
    count = ext.sum(axis=1)  # ≥ 1: a meaning matches the object it was made from
    obj, mea = np.nonzero(ext.T)  # (object, meaning) pairs, by object
    start = np.searchsorted(obj, np.arange(ext.shape[1] + 1))
    lens = start[o_of + 1] - start[o_of]
    total = int(lens.sum())
    first = np.repeat(start[o_of] - (np.cumsum(lens) - lens), lens) + np.arange(total)
    key = np.repeat(g_of, lens) * M + mea[first]  # (goal, meaning) of each useful object in each meaning
    hits = np.bincount(key, minlength=G * M)
    reward = np.bincount(key, weights=np.repeat(r_of, lens), minlength=G * M)
    pair = np.flatnonzero((hits == np.tile(count, G)) & np.tile(~space.touches_location, G))
    gi, mi = pair // M, pair % M
    if len(pair) == 0:
        return empty
    logit = beta * (reward[pair] / count[mi] - key_cost * (space.n_keys[mi] - 1))
    return gi, mi, logit


def normalise_pairs(gi: np.ndarray, mi: np.ndarray, logit: np.ndarray, threshold: float = THRESHOLD):
    """Softmax of the logits within each goal (`gi` sorted), the benchmark's cut at `threshold`, renormalised:
    the nonzero (goal, meaning, p)."""
    _, starts, pos = np.unique(gi, return_index=True, return_inverse=True)
    p = np.exp(logit - np.maximum.reduceat(logit, starts)[pos])
    p /= np.add.reduceat(p, starts)[pos]
    p[p < threshold] = 0.0
    p /= np.add.reduceat(p, starts)[pos]  # the best meaning of a goal always survives the cut
    keep = p > 0
    return gi[keep], mi[keep], p[keep]


def meaning_priors(space: MeaningSpace, rewards_list: Sequence[Mapping[str, float]],
                   beta: float = BETA, key_cost: float = KEY_COST, threshold: float = THRESHOLD) -> np.ndarray:
    """P(m | g) for several goals at once: (G × M). A goal with no possible meaning gets a row of zeros."""
    return priors_from_pairs(prior_pairs(space, rewards_list, beta, key_cost, threshold), len(rewards_list),
                             len(space))


def priors_from_pairs(pairs, n_goals: int, n_meanings: int) -> np.ndarray:
    """`prior_pairs`' (goal, meaning, p) as the dense (G × M) table of `meaning_priors`."""
    out = np.zeros((n_goals, n_meanings))
    gi, mi, p = pairs
    out[gi, mi] = p
    return out


def meaning_prior(space: MeaningSpace, rewards: Mapping[str, float], beta: float = BETA,
                  key_cost: float = KEY_COST, threshold: float = THRESHOLD) -> np.ndarray:
    """P(m | g) ∝ exp(β · (mean reward of A(m) − 0.5 · (keys − 1))) for meanings whose every match is useful
    (has a reward), 0 otherwise; under `threshold` after normalising → 0, then renormalised. Shape (M,)."""
    return meaning_priors(space, [rewards], beta, key_cost, threshold)[0]


def mixture_prior(space: MeaningSpace, mixture: Sequence[tuple[float, Mapping[str, float]]],
                  **kw) -> np.ndarray:
    """Σ_g w_g · P(m | g), normalised over the goals that have a possible meaning. Shape (M,)."""
    if not mixture:
        return np.zeros(len(space))
    return mixture_from_pairs([wt for wt, _ in mixture], prior_pairs(space, [r for _, r in mixture], **kw),
                              len(space))


def mixture_from_pairs(weights: Sequence[float], pairs, n_meanings: int) -> np.ndarray:
    """`mixture_prior` from the goals' weights and their `prior_pairs`."""
    w = np.array([float(wt) for wt in weights])
    gi, mi, p = pairs
    has = np.zeros(len(w), dtype=bool)
    has[gi] = True
    w = np.where(has, w, 0.0)
    if w.sum() <= 0:
        return np.zeros(n_meanings)
    return np.bincount(mi, weights=(w / w.sum())[gi] * p, minlength=n_meanings)


class TaskMeanings:
    """The meanings of one task kind: (description, argument) pairs over a description space.

    Meaning k is description ``row[k] = k % M`` of `space` (M descriptions) with argument
    ``arguments[arg[k] = k // M]``; its extension A(m) is the description's objects paired with that argument.
    `generators`: the (object, argument) pairs useful for some goal (a meaning with prior mass matches the
    object it was made from, so descriptions made from other objects always get 0)."""

    def __init__(self, world: World, kind, generators: Iterable[tuple[str, str | None]],
                 features: WorldFeatures | None = None):
        self.kind = kind_of(kind)
        pairs = list(dict.fromkeys(generators))
        self.arguments: tuple = tuple(sorted({a for _, a in pairs}, key=lambda a: (a is None, str(a))))
        self.argument_index = {a: j for j, a in enumerate(self.arguments)}
        self.space = MeaningSpace(world, generators={o for o, _ in pairs}, features=features)

    def __len__(self) -> int:
        return len(self.space) * len(self.arguments)

    def row(self, k) -> np.ndarray:
        return np.asarray(k) % max(len(self.space), 1)

    def argument(self, k: int):
        return self.arguments[int(k) // len(self.space)]

    def describe(self, k: int) -> str:
        a = self.argument(k)
        return f"{self.space.description(int(self.row(k)))}" + ("" if a is None else f" -> {a}")


def task_prior_pairs(tm: TaskMeanings, rewards_list: Sequence[Mapping[tuple[str, str | None], float]],
                     beta: float = BETA, key_cost: float = KEY_COST, threshold: float = THRESHOLD):
    """P(m | g) over a kind's (description, argument) meanings for several goals (rewards per (object,
    argument)), as the benchmark's `prob_m_given_g` + `reformat_meanings`: a meaning is possible when every
    object its description matches is useful with its argument; one softmax per goal over all its meanings
    (every argument), cut at `threshold` and renormalised. Sparse (goal, meaning index of `tm`, p), by goal."""
    M, A, G = len(tm.space), len(tm.arguments), len(rewards_list)
    empty = (np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    if M == 0 or A == 0 or G == 0:
        return empty
    per = [dict() for _ in range(G * A)]  # (goal, argument) -> {object: reward}
    for g, rewards in enumerate(rewards_list):
        for (name, arg), r in rewards.items():
            j = tm.argument_index.get(arg)
            if j is not None:
                per[g * A + j][name] = r
    gi, mi, logit = possible_logits(tm.space, per, beta, key_cost)
    if not tm.kind.subclass_meanings and len(gi):
        keep = tm.space.level[mi] != SUBCLASS
        gi, mi, logit = gi[keep], mi[keep], logit[keep]
    if len(gi) == 0:
        return empty
    goal, arg = gi // A, gi % A
    return normalise_pairs(goal, arg * M + mi, logit, threshold)


def task_mixture(weights: Sequence[float], pairs, n_meanings: int) -> np.ndarray:
    """Σ_g w_g · P(m | g) over a kind's meanings, from `task_prior_pairs` (as `mixture_from_pairs`)."""
    return mixture_from_pairs(weights, pairs, n_meanings)
