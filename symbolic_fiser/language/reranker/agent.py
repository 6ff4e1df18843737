"""`RerankAgent`: candidates from a candidate function, reranked by the learned model, handed over by the planner.

The lead registers the issue's ``fiser-rerank`` agent as ``RerankAgent(fiser_candidates, NumpyReranker.load(...))``
where ``fiser_candidates(observation) -> list[Candidate]`` runs plan recognition + the listener and calls
`data.candidates_from_listener` (docs/reranker.md, "Wiring the fiser agent"). Nothing is registered here.
"""
from __future__ import annotations

from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

from ...agents.registry import Decision
from ...planning.bfs import plan_handover
from ...ranking import order
from .data import Candidate, RerankExample
from .gate import Gate, confidence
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


#: The gate (`gate.Gate`): the reranker overrides the first (symbolic) candidate only when its own choice is
#: more probable by more than DEFAULT_MARGIN *and* the symbolic side is unsure: the sentence was not parsed, or
#: fiser's expected success of its own choice is below 0.4. Chosen on generated validation episodes (seed 303,
#: `benchmarks/gate_sweep.py`; docs/reranker.md "Gate", model card "selection"), never on the dev set.
DEFAULT_MARGIN = 0.2
DEFAULT_BELOW: tuple[tuple[str, float], ...] = (("expected_success", 0.4),)
DEFAULT_PARSE_FAILED_UNSURE = True


class RerankAgent:
    """Hands over the symbolic choice (the first candidate) unless the gate lets the reranker override it.

    The override needs (1) the reranker's top candidate to beat the first by more than `margin` in
    probability, and (2) the symbolic side to be unsure (`gate.Gate`): every ``(signal, τ)`` in `below` has the
    signal < τ (signals of `gate.SymbolicConfidence`: listener_prob, listener_ratio, expected_success,
    expected_gap, goal_top), or, with `parse_failed_unsure`, the sentence was not parsed. ``below=()`` and
    ``parse_failed_unsure=False`` is the margin alone. When `candidate_fn` has a ``propose(observation) ->
    (candidates, decision)`` method (`FiserCandidates` does), the symbolic decision's info feeds the signals;
    otherwise only the candidates' features do and the other signals count as unsure.
    ``Decision.info["reranker"]`` says whether it overrode and why (``reason``), with the signals and table."""

    privileged = False

    def __init__(self, candidate_fn: Callable[..., list[Candidate]], reranker: NumpyReranker,
                 name: str = "rerank", margin: float = DEFAULT_MARGIN,
                 below: Sequence[tuple[str, float]] | Mapping[str, float] = DEFAULT_BELOW,
                 parse_failed_unsure: bool = DEFAULT_PARSE_FAILED_UNSURE, top_k_info: int = 5):
        self.candidate_fn = candidate_fn
        self.reranker = reranker
        self.name = name
        self.gate = Gate(float(margin), below, bool(parse_failed_unsure))
        self.top_k_info = top_k_info

    @property
    def margin(self) -> float:
        return self.gate.margin

    def act(self, observation, truth=None) -> Decision:
        propose = getattr(self.candidate_fn, "propose", None)
        if propose is not None:
            cands, symbolic = propose(observation)
            sym_info = symbolic.info
        else:
            cands, sym_info = self.candidate_fn(observation), None
        if not cands:
            return Decision([], None, {"reranker": {"candidates": 0, "changed": False,
                                                    "reason": "no candidates"}})
        ex = RerankExample(observation.sentence, list(cands), None)
        probs = self.reranker.probabilities(ex)
        ranked = order(probs, np.arange(len(probs)))  # ties up to ranking.TOL: the symbolic order
        conf = confidence(cands, sym_info)
        pick, reason = self.gate.choose([float(p) for p in probs], conf)
        target = cands[pick].name
        plan = plan_handover(observation.world, [target])
        info = {"reranker": {
            "candidates": len(cands), "changed": pick != 0, "reason": reason, "margin": self.gate.margin,
            "below": [list(b) for b in self.gate.below], "parse_failed_unsure": self.gate.parse_failed_unsure,
            "symbolic": conf.to_info(),
            "table": [{"object": cands[i].name, "p": round(float(probs[i]), 4), "symbolic_rank": int(i)}
                      for i in ranked[:self.top_k_info]]}}
        if sym_info:  # what the symbolic side saw and chose, for explain and the plan metrics
            info.update({k: sym_info[k] for k in ("plan", "listener", "task") if k in sym_info})
            info["symbolic_decision"] = dict(sym_info.get("decision") or {}, target=cands[0].name)
        return Decision(plan.actions if plan else [], target, info)
