"""Learned language reranker (issue 6): a small Transformer cross-encoder over the listener's candidates.

Data seam: `Candidate`, `RerankExample` (data.py, fixed feature order `FEATURE_NAMES`). Inference: numpy only
(`NumpyReranker.load(path).score(example)`). Training: `train(...)` in train.py (needs torch==2.13.0).
Episodes → examples: `examples_from_episodes(paths, candidate_fn)` (episodes.py). Paraphrases: paraphrase.py.
"""
from .data import (FEATURE_NAMES, FEATURE_NEUTRAL, N_FEATURES, Candidate, RerankExample, candidate_from_object,
                   candidates_for, describe_object)
from .model import DEFAULT_CONFIG, NumpyReranker, WeightsError
from .tokenizer import Tokenizer

__all__ = ["FEATURE_NAMES", "FEATURE_NEUTRAL", "N_FEATURES", "Candidate", "RerankExample", "candidate_from_object",
           "candidates_for", "describe_object", "DEFAULT_CONFIG", "NumpyReranker", "WeightsError", "Tokenizer"]
