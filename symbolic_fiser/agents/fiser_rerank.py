"""`fiser-rerank`: `fiser` with the learned reranker (numpy inference, shipped weights) over its top candidates.

The reranker overrides fiser's choice only where fiser is unsure (the gate `RerankAgent` applies by default: its
pick must beat fiser's by more than 0.2 in probability, and the sentence must be unparsed or fiser's expected
success of its own choice below 0.4), chosen on generated validation episodes; see docs/reranker.md "Gate"."""
from __future__ import annotations

from ..language.reranker.agent import RerankAgent, load_default
from ..language.reranker.fiser_candidates import FiserCandidates
from .registry import register


@register("fiser-rerank", description="fiser with the learned Transformer reranker over its top candidates")
def fiser_rerank():
    return RerankAgent(FiserCandidates(), load_default(), name="fiser-rerank")


@register("fiser-rerank-lenient", description="variant: fiser-rerank over fiser-lenient's candidates (the symbolic "
          "fallback reader on; the reranker was trained without it)")
def fiser_rerank_lenient():
    from ..language.reranker.fiser_candidates import V4LenientCandidates
    return RerankAgent(V4LenientCandidates(), load_default(), name="fiser-rerank-lenient")
