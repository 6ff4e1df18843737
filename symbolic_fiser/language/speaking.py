"""The benchmark's speaker, end to end (spec section 5 steps 5-7, section 6): for the episode generator.

``speak(world, rewards, rng)`` samples a meaning m ~ P(m | g), an utterance u ~ S_depth(· | m), its surface
text, and the benchmark's sampled reading r ~ L_depth(· | u), with the object sets A(m), A(u), A(r) that
`hardness_level` needs.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping

import numpy as np

from ..world import World
from .meanings import MeaningSpace, WorldFeatures, meaning_prior
from .rsa import ALPHA, DEPTH, Pragmatics, sample_meaning
from .semantics import literal_objects
from .surface import surface_text
from .utterance import Utterance


@dataclass(frozen=True)
class Spoken:
    meaning: Utterance
    utterance: Utterance
    text: str
    reading: Utterance  # the benchmark's sampled pragmatic reading r ~ L_depth(· | u)
    meant: tuple[str, ...]  # A(m)
    in_utterance: tuple[str, ...]  # A(u)
    in_reading: tuple[str, ...]  # A(r)
    level: int  # with A(g) = the objects with a reward


def hardness_level(useful: Iterable[str], meant: Iterable[str], in_utterance: Iterable[str],
                   in_reading: Iterable[str]) -> int:
    """Spec section 6: 1 if A(m) = A(u); 2 if A(m) = A(g) ∩ A(u); 3 if A(m) = A(g) ∩ A(r); else 4."""
    g, m, u, r = set(useful), set(meant), set(in_utterance), set(in_reading)
    if m == u:
        return 1
    if m == g & u:
        return 2
    if m == g & r:
        return 3
    return 4


def speak(world: World, rewards: Mapping[str, float], rng: np.random.Generator, alpha: float = ALPHA,
          depth: int = DEPTH, features: WorldFeatures | None = None) -> Spoken | None:
    """Sample what the human says for a goal whose hand-over rewards are `rewards` (None if no meaning is
    possible: every description of a useful object also matches a useless one)."""
    space = MeaningSpace(world, generators=rewards.keys(), features=features)
    prior = meaning_prior(space, rewards) if len(space) else np.zeros(0)
    if prior.sum() <= 0:
        return None
    prag = Pragmatics(space, prior, alpha, depth)
    m = sample_meaning(space, prior, rng)
    k = int(np.searchsorted(prag.kept, m))
    s = prag.tables.speaker[k]
    u = int(rng.choice(len(s), p=s / s.sum()))
    listener = prag.tables.pragmatic[:, u]
    r = int(prag.kept[int(rng.choice(len(listener), p=listener / listener.sum()))])
    meaning, utterance, reading = space.description(m), prag.utterances.utterance(u), space.description(r)
    meant, in_u, in_r = (tuple(space.objects(m)), tuple(literal_objects(utterance, world)),
                         tuple(space.objects(r)))
    return Spoken(meaning, utterance, surface_text(utterance, world, rng), reading, meant, in_u, in_r,
                  hardness_level(rewards.keys(), meant, in_u, in_r))
