"""Synthetic examples for tests and benchmarks (not training data for the shipped model).

`colour_task`: the sentence names a colour ("Bring me the red box."); exactly one candidate's description
has that colour; its features are noise. Separable from the tokens alone, so a working model learns it.
"""
from __future__ import annotations

import numpy as np

from .data import COLOUR_WORDS, N_FEATURES, Candidate, RerankExample

_TYPES = ("box", "basket", "bowl", "mug", "plate", "bucket", "tray", "bag", "jar", "bottle")
_OPENINGS = ("bring me", "give me", "hand me", "please bring me", "can you hand me")


def colour_task(n: int, seed: int = 0, n_candidates: int = 6) -> list[RerankExample]:
    rng = np.random.default_rng(seed)
    out = []
    for i in range(n):
        colour = COLOUR_WORDS[rng.integers(len(COLOUR_WORDS))]
        others = [c for c in COLOUR_WORDS if c != colour]
        label = int(rng.integers(n_candidates))
        cands = []
        for j in range(n_candidates):
            col = colour if j == label else others[rng.integers(len(others))]
            typ = _TYPES[rng.integers(len(_TYPES))]
            size = ("large", "small")[rng.integers(2)]
            desc = ["receptacle", typ, typ, size, col, "on", "table"]
            cands.append(Candidate(f"{typ}#{j}", desc, rng.normal(size=N_FEATURES)))
        typ_said = "one" if rng.random() < 0.5 else cands[label].description_tokens[1]
        sentence = f"{_OPENINGS[rng.integers(len(_OPENINGS))]} the {colour} {typ_said}.".capitalize()
        out.append(RerankExample(sentence, cands, label, episode=f"toy-{i}"))
    return out
