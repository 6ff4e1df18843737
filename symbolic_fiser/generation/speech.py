"""What the human means and says for a kind with an argument (move_to, change_state; spec section 10), the
benchmark's way (pragmatic_reasoning/meaning.py, utterance.py, rsa.py):

- a meaning is (description, argument): every description of a useful object (`language.MeaningSpace`; without
  subclass-level categories unless the kind has them) with every argument;
  P(m | g) ∝ exp(3 · (mean reward of A(m) − 0.5 · (keys − 1 + the kind's cost))) when every object the
  description matches is useful with that argument; normalised over all (description, argument), under 0.001
  dropped, renormalised;
- an utterance is (relaxation of a kept description, argument or, if the kind allows, no argument); its cost is
  the description's (`language.rsa.UtteranceSet`) plus the cost of saying the argument; u ⊨ m when the
  description is a relaxation and the argument is m's or unsaid;
- the RSA recursion of `language.rsa.rsa_tables`; m ~ P, u ~ S_10(· | m), r ~ L_10(· | u);
- A(x) are (object, argument) pairs; an unsaid destination pairs each fitting object with every position.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..kinds import Kind
from ..language import MeaningSpace, Utterance, literal_objects
from ..language.meanings import BETA, KEY_COST, THRESHOLD
from ..language.rsa import ALPHA, DEPTH, UtteranceSet, rsa_tables
from ..language.speaking import hardness_level
from ..world import World
from .operators import PairUsefulness

SUBCLASS_LEVEL = 2  # MeaningSpace.level: 0 none, 1 class, 2 subclass, 3 type


@dataclass(frozen=True)
class KindSpoken:
    kind: str
    meaning: Utterance
    argument: object
    utterance: Utterance
    said_argument: object  # None when unsaid (move_to "over there")
    reading: Utterance
    reading_argument: object
    meant: tuple  # A(m): (object, argument) pairs
    in_utterance: tuple  # A(u)
    in_reading: tuple  # A(r)
    level: int


@dataclass(frozen=True)
class KindPrior:
    """The possible meanings of a kind with an argument: (description index, argument index) and P(m | g)."""

    space: MeaningSpace
    arguments: tuple
    desc: np.ndarray  # (K,) meaning indices into space
    arg: np.ndarray  # (K,) argument indices
    p: np.ndarray  # (K,) P(m | g), sums to 1


def kind_prior(kind: Kind, world: World, use: PairUsefulness, arguments, beta: float = BETA,
               key_cost: float = KEY_COST, threshold: float = THRESHOLD) -> KindPrior | None:
    arguments = tuple(arguments)
    gens = sorted({n for n, _ in use.useful if not world[n].is_location})
    if not gens:
        return None
    space = MeaningSpace(world, generators=gens)
    if len(space) == 0:
        return None
    ext = space.extension  # M × N
    count = ext.sum(axis=1)
    allowed = ~space.touches_location & (count > 0)
    if not kind.subclass_meanings:
        allowed &= space.level != SUBCLASS_LEVEL
    index = space.features.index
    logits, descs, args = [], [], []
    for a_i, a in enumerate(arguments):
        rewards = use.useful_rewards(a)
        ok = np.zeros(len(space.names), dtype=bool)
        r = np.zeros(len(space.names))
        for n, v in rewards.items():
            j = index.get(n)
            if j is not None:
                ok[j] = True
                r[j] = float(v)
        possible = allowed & ~(ext & ~ok[None, :]).any(axis=1)
        m = np.flatnonzero(possible)
        if len(m) == 0:
            continue
        mean = (ext[m] * r[None, :]).sum(axis=1) / count[m]
        logits.append(beta * (mean - key_cost * (space.n_keys[m] - 1 + kind.meaning_cost)))
        descs.append(m)
        args.append(np.full(len(m), a_i))
    if not logits:
        return None
    logit = np.concatenate(logits)
    desc, arg = np.concatenate(descs), np.concatenate(args)
    p = np.exp(logit - logit.max())
    p /= p.sum()
    p[p < threshold] = 0.0
    keep = p > 0
    p = p[keep] / p[keep].sum()
    return KindPrior(space, arguments, desc[keep], arg[keep], p)


@dataclass(frozen=True)
class KindRSA:
    prior: KindPrior
    utterances: UtteranceSet
    u_desc: np.ndarray  # (C,) utterance-set index of each utterance column
    u_arg: np.ndarray  # (C,) argument index, -1 = unsaid
    truth: np.ndarray  # K × C
    costs: np.ndarray  # C

    def tables(self, alpha: float = ALPHA, depth: int = DEPTH):
        return rsa_tables(self.prior.p, self.truth, self.costs, alpha, depth)


def kind_rsa(kind: Kind, prior: KindPrior) -> KindRSA:
    uniq, row = np.unique(prior.desc, return_inverse=True)
    us = UtteranceSet(prior.space, uniq)
    T = us.truth[row]  # K × U0
    n_args = len(prior.arguments)
    choices = ([-1] if kind.unsaid_argument else []) + list(range(n_args))
    cols_desc, cols_arg, truths = [], [], []
    for b in choices:
        t = T if b < 0 else T & (prior.arg == b)[:, None]
        live = np.flatnonzero(t.any(axis=0))
        cols_desc.append(live)
        cols_arg.append(np.full(len(live), b))
        truths.append(t[:, live])
    u_desc, u_arg = np.concatenate(cols_desc), np.concatenate(cols_arg)
    truth = np.concatenate(truths, axis=1)
    costs = us.costs[u_desc] + np.where(u_arg >= 0, kind.argument_cost, 0.0)
    return KindRSA(prior, us, u_desc, u_arg, truth, costs)


def _pairs(names, args) -> tuple:
    return tuple((n, a) for a in args for n in names) if len(args) != 1 else tuple((n, args[0]) for n in names)


def speak_kind(kind: Kind, world: World, use: PairUsefulness, arguments, rng: np.random.Generator,
               alpha: float = ALPHA, depth: int = DEPTH) -> KindSpoken | None:
    """Sample the meaning, the utterance and the benchmark's reading for a kind with an argument; None when no
    meaning is possible."""
    prior = kind_prior(kind, world, use, arguments)
    if prior is None:
        return None
    rsa = kind_rsa(kind, prior)
    tables = rsa.tables(alpha, depth)
    k = int(rng.choice(len(prior.p), p=prior.p))
    s = tables.speaker[k]
    u = int(rng.choice(len(s), p=s / s.sum()))
    col = tables.pragmatic[:, u]
    r = int(rng.choice(len(col), p=col / col.sum()))
    space, args = prior.space, prior.arguments
    utt = rsa.utterances.utterance(int(rsa.u_desc[u]))
    said = None if rsa.u_arg[u] < 0 else args[int(rsa.u_arg[u])]
    a_m, a_r = args[int(prior.arg[k])], args[int(prior.arg[r])]
    meant = tuple((n, a_m) for n in space.objects(int(prior.desc[k])))
    in_u_names = literal_objects(utt, world)
    in_u = tuple((n, a) for n in in_u_names for a in ([said] if said is not None else [])) if said is not None \
        else tuple((n, a) for a in args for n in in_u_names)
    in_r = tuple((n, a_r) for n in space.objects(int(prior.desc[r])))
    level = hardness_level(use.useful, meant, in_u, in_r)
    return KindSpoken(kind.name, space.description(int(prior.desc[k])), a_m, utt, said,
                      space.description(int(prior.desc[r])), a_r, meant, in_u, in_r, level)
