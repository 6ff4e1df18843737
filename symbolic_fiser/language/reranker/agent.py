"""`RerankAgent`: candidates from a candidate function, reranked by the learned model, handed over by the planner.

The lead registers the issue's ``fiser-rerank`` agent as ``RerankAgent(fiser_candidates, NumpyReranker.load(...))``
where ``fiser_candidates(observation) -> list[Candidate]`` runs plan recognition + the listener and calls
`data.candidates_from_listener` (docs/reranker.md, "Wiring the fiser agent"). Nothing is registered here.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable

import numpy as np

from ...agents.registry import Decision
from ...planning.bfs import plan_handover
from .data import Candidate, RerankExample
from .model import NumpyReranker

WEIGHTS_DIR = Path(__file__).resolve().parent / "weights"
DEFAULT_WEIGHTS = WEIGHTS_DIR / "reranker.npz"


def load_default(path: str | Path | None = None) -> NumpyReranker:
    """The shipped weights (or `path`); a clear error says how to train them when the file is absent."""
    p = Path(path) if path is not None else DEFAULT_WEIGHTS
    if not p.is_file():
        raise FileNotFoundError(f"{p}: no reranker weights; train them with `symbolic-fiser train-reranker "
                                f"--data DIR --out {p}` (needs torch==2.13.0)")
    return NumpyReranker.load(p)


#: The reranker overrides the first (symbolic) candidate only when its own choice is more probable by more than
#: this. Chosen on generated validation episodes (docs/reranker.md, model card "selection"), never on the dev set.
DEFAULT_MARGIN = 0.2


class RerankAgent:
    """Hands over the candidate the reranker scores highest, unless that beats the first candidate (the symbolic
    listener's choice) by no more than `margin` in probability: then the first candidate."""

    privileged = False

    def __init__(self, candidate_fn: Callable[..., list[Candidate]], reranker: NumpyReranker,
                 name: str = "rerank", margin: float = DEFAULT_MARGIN, top_k_info: int = 5):
        self.candidate_fn = candidate_fn
        self.reranker = reranker
        self.name = name
        self.margin = float(margin)
        self.top_k_info = top_k_info

    def act(self, observation, truth=None) -> Decision:
        cands = self.candidate_fn(observation)
        if not cands:
            return Decision([], None, {"reranker": {"candidates": 0}})
        ex = RerankExample(observation.sentence, list(cands), None)
        probs = self.reranker.probabilities(ex)
        order = np.argsort(-probs, kind="stable")
        pick = int(order[0]) if probs[order[0]] - probs[0] > self.margin else 0
        target = cands[pick].name
        plan = plan_handover(observation.world, [target])
        info = {"reranker": {
            "candidates": len(cands), "changed": pick != 0, "margin": self.margin,
            "table": [{"object": cands[i].name, "p": round(float(probs[i]), 4), "symbolic_rank": int(i)}
                      for i in order[:self.top_k_info]]}}
        return Decision(plan.actions if plan else [], target, info)
