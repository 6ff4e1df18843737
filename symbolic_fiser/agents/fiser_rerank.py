"""`fiser-rerank`: `fiser` with the learned reranker (numpy inference, shipped weights) over its top candidates.

The reranker overrides fiser's choice only when its own pick is more probable by more than the model's margin
(chosen on generated validation episodes; see docs/reranker.md)."""
from __future__ import annotations

from ..language.reranker.agent import RerankAgent, load_default
from ..language.reranker.fiser_candidates import FiserCandidates
from .registry import register


@register("fiser-rerank", description="fiser with the learned Transformer reranker over its top candidates")
def fiser_rerank():
    return RerankAgent(FiserCandidates(), load_default(), name="fiser-rerank")
