"""Top-1 accuracy of a scorer on labelled examples, overall and by level, beside the symbolic baselines.
numpy only (no torch)."""
from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from .data import F_LISTENER_PROB, RerankExample

Scorer = Callable[[RerankExample], np.ndarray]


def top1_accuracy(examples: Sequence[RerankExample], scores: Scorer) -> float:
    """Share of labelled examples whose highest-scoring candidate (first on ties) is a right one."""
    ex = [e for e in examples if e.positives]
    if not ex:
        return float("nan")
    return float(np.mean([int(np.argmax(scores(e))) in e.positives for e in ex]))


def baseline_scorers() -> dict[str, Scorer]:
    """Symbolic baselines the reranker is compared with: the candidates' own order (the listener's choice
    first, for `candidates_from_listener`), and the listener-probability feature."""
    return {
        "first_candidate": lambda e: -np.arange(len(e.candidates), dtype=float),
        "listener_prob": lambda e: e.feature_matrix()[:, F_LISTENER_PROB],
    }


def evaluate(examples: Sequence[RerankExample], scorers: dict[str, Scorer]) -> dict:
    """``{"n": ..., "recall": share with a right candidate, "<scorer>": {"all": acc, "1".."4": acc}}``; accuracy
    is over all examples (an example without a right candidate counts as a miss), so it is comparable with an
    agent's object accuracy."""
    levels = sorted({e.level for e in examples if e.level is not None})
    out: dict = {"n": len(examples),
                 "recall": float(np.mean([bool(e.positives) for e in examples])) if examples else float("nan")}
    groups = {"all": list(examples), **{str(lv): [e for e in examples if e.level == lv] for lv in levels}}
    for name, fn in scorers.items():
        out[name] = {}
        for g, ex in groups.items():
            hits = [bool(e.positives) and int(np.argmax(fn(e))) in e.positives for e in ex]
            out[name][g] = float(np.mean(hits)) if hits else None
        out[name]["n_by_level"] = {g: len(ex) for g, ex in groups.items()}
    return out
