"""The reranker model: encoding of examples into arrays, and the forward pass in pure numpy.

Architecture (a cross-encoder; the torch twin in `torch_model.py` computes exactly the same function):
for each candidate, the sequence ``[CLS] sentence words [SEP] description words`` is embedded (word row + mean of
hashed n-gram rows + position + segment + match, then LayerNorm; "match" says whether the word also occurs on the
other side of [SEP], exactly or a typo apart) and run through `n_layers` pre-LayerNorm Transformer
encoder layers (multi-head self-attention over the candidate's sequence, GELU feed-forward), ending in a
LayerNorm. The ``[CLS]`` vector and a small MLP of the candidate's standardised features are concatenated and
mapped by a two-layer head to one score; a linear term of the features is added. Scores of one example are
compared by a softmax over its candidates.

Weights file (.npz, no pickles): ``p/<name>`` float32 parameter arrays, ``vocab`` (str array), ``config``
(JSON string), ``feature_names``. `NumpyReranker.load(path).score(example)` gives one score per candidate.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from .data import FEATURE_NAMES, N_FEATURES, RerankExample, words
from .tokenizer import CLS, PAD, SEP, Tokenizer

#: Default architecture. `max_sentence`/`max_description` words are kept (the rest is cut).
DEFAULT_CONFIG: dict = {
    "d_model": 64, "n_heads": 4, "n_layers": 2, "d_ff": 128, "feat_hidden": 32, "head_hidden": 64,
    "n_buckets": 4096, "ngram_sizes": [2, 3], "max_ngrams": 32,
    "max_sentence": 32, "max_description": 24, "n_features": N_FEATURES, "ln_eps": 1e-5,
}


def max_len(config: Mapping) -> int:
    return 2 + int(config["max_sentence"]) + int(config["max_description"])


def param_shapes(config: Mapping, vocab_size: int) -> dict[str, tuple[int, ...]]:
    """Every parameter's name and shape, in a fixed order."""
    d, ff, F = config["d_model"], config["d_ff"], config["n_features"]
    hf, hh = config["feat_hidden"], config["head_hidden"]
    shapes: dict[str, tuple[int, ...]] = {
        "word_emb": (vocab_size, d), "ngram_emb": (config["n_buckets"], d), "pos_emb": (max_len(config), d),
        "seg_emb": (2, d), "match_emb": (3, d), "emb_ln_g": (d,), "emb_ln_b": (d,),
    }
    for i in range(config["n_layers"]):
        shapes.update({
            f"l{i}_ln1_g": (d,), f"l{i}_ln1_b": (d,), f"l{i}_wqkv": (d, 3 * d), f"l{i}_bqkv": (3 * d,),
            f"l{i}_wo": (d, d), f"l{i}_bo": (d,), f"l{i}_ln2_g": (d,), f"l{i}_ln2_b": (d,),
            f"l{i}_w1": (d, ff), f"l{i}_b1": (ff,), f"l{i}_w2": (ff, d), f"l{i}_b2": (d,),
        })
    shapes.update({
        "final_ln_g": (d,), "final_ln_b": (d,),
        "feat_mean": (F,), "feat_std": (F,),  # standardisation (fixed from the training data, not trained)
        "feat_w1": (F, hf), "feat_b1": (hf,),
        "head_w1": (d + hf, hh), "head_b1": (hh,), "head_w2": (hh,), "head_b2": (),
        "lin_w": (F,),
    })
    return shapes


NOT_TRAINED = ("feat_mean", "feat_std")


def count_parameters(config: Mapping, vocab_size: int) -> int:
    return sum(int(np.prod(s)) for n, s in param_shapes(config, vocab_size).items() if n not in NOT_TRAINED)


# -- encoding ------------------------------------------------------------------------------------------------------
@dataclass
class Batch:
    """Examples as arrays. U unique words in the batch (row 0 is [PAD]); B examples, C candidates, T tokens."""

    table_vid: np.ndarray  # (U,) int64 vocabulary id of each unique word
    table_ng: np.ndarray  # (U, G) int64 n-gram buckets (0 where padded)
    table_ngw: np.ndarray  # (U, G) float32 1/count for real n-grams, 0 for padding
    tokens: np.ndarray  # (B, C, T) int64 index into the table
    segments: np.ndarray  # (B, C, T) int64 0 = [CLS] sentence [SEP], 1 = description
    matches: np.ndarray  # (B, C, T) int64 0 = word not on the other side, 1 = same word there, 2 = a typo apart
    token_mask: np.ndarray  # (B, C, T) bool
    cand_mask: np.ndarray  # (B, C) bool
    features: np.ndarray  # (B, C, F) float32 raw (standardised inside the model)
    positives: np.ndarray  # (B, C) bool


Prepared = list  # per candidate: (words, segments, match flags)


def prepare(ex: RerankExample, tok: Tokenizer, config: Mapping) -> Prepared:
    """The example's token sequences (the Python-heavy part of encoding; training caches it per example)."""
    ms, md = int(config["max_sentence"]), int(config["max_description"])
    sw = words(ex.sentence)[:ms]
    head = [CLS] + sw + [SEP]
    per = []
    for c in ex.candidates:
        dw = [w.lower() for w in c.description_tokens][:md]
        match = [0] + [_match(w, dw, tok) for w in sw] + [0] + [_match(w, sw, tok) for w in dw]
        per.append((head + dw, [0] * len(head) + [1] * len(dw), match))
    return per


def encode(examples: Sequence[RerankExample], tok: Tokenizer, config: Mapping,
           prepared: Sequence[Prepared] | None = None) -> Batch:
    """Examples as one padded batch (`prepared`: their `prepare` results, if already computed)."""
    table: dict[str, int] = {PAD: 0}
    seqs = list(prepared) if prepared is not None else [prepare(ex, tok, config) for ex in examples]
    B = len(examples)
    C = max(len(ex.candidates) for ex in examples)
    T = max(len(t[0]) for per in seqs for t in per)
    tokens = np.zeros((B, C, T), np.int64)
    segments = np.zeros((B, C, T), np.int64)
    matches = np.zeros((B, C, T), np.int64)
    token_mask = np.zeros((B, C, T), bool)
    cand_mask = np.zeros((B, C), bool)
    feats = np.zeros((B, C, N_FEATURES), np.float32)
    positives = np.zeros((B, C), bool)
    for b, (ex, per) in enumerate(zip(examples, seqs)):
        for c, (toks, segs, match) in enumerate(per):
            ids = []
            for w in toks:
                u = table.get(w)
                if u is None:
                    u = table[w] = len(table)
                ids.append(u)
            n = len(ids)
            tokens[b, c, :n] = ids
            segments[b, c, :n] = segs
            matches[b, c, :n] = match
            token_mask[b, c, :n] = True
            cand_mask[b, c] = True
            feats[b, c] = ex.candidates[c].features
        for i in ex.positives:
            positives[b, i] = True
    U = len(table)
    looked = [tok.lookup(w) for w in table]
    G = max(1, max(len(g) for _, g in looked))
    table_vid = np.array([v for v, _ in looked], np.int64)
    table_ng = np.zeros((U, G), np.int64)
    table_ngw = np.zeros((U, G), np.float32)
    for u, (_, grams) in enumerate(looked):
        if grams:
            table_ng[u, :len(grams)] = grams
            table_ngw[u, :len(grams)] = 1.0 / len(grams)
    return Batch(table_vid, table_ng, table_ngw, tokens, segments, matches, token_mask, cand_mask, feats, positives)


def _match(w: str, other: Sequence[str], tok: Tokenizer) -> int:
    if w in other:
        return 1
    return 2 if any(tok.similar(w, o) for o in other) else 0


# -- numpy forward -------------------------------------------------------------------------------------------------
def _ln(x, g, b, eps):
    mu = x.mean(-1, keepdims=True)
    var = ((x - mu) ** 2).mean(-1, keepdims=True)
    return (x - mu) / np.sqrt(var + eps) * g + b


_GELU_C = math.sqrt(2.0 / math.pi)


def _gelu(x):  # tanh approximation (torch: gelu(approximate="tanh"))
    return 0.5 * x * (1.0 + np.tanh(_GELU_C * (x + 0.044715 * (x * x * x))))


def forward(params: Mapping[str, np.ndarray], batch: Batch, config: Mapping) -> np.ndarray:
    """Scores (B, C); padded candidates get -1e9."""
    d, H, eps = int(config["d_model"]), int(config["n_heads"]), float(config["ln_eps"])
    dh = d // H
    p = params
    table = p["word_emb"][batch.table_vid] + np.einsum("ug,ugd->ud", batch.table_ngw, p["ngram_emb"][batch.table_ng])
    B, C, T = batch.tokens.shape
    N = B * C
    tokens = batch.tokens.reshape(N, T)
    x = table[tokens] + p["pos_emb"][:T][None] + p["seg_emb"][batch.segments.reshape(N, T)]
    x = x + p["match_emb"][batch.matches.reshape(N, T)]
    x = _ln(x, p["emb_ln_g"], p["emb_ln_b"], eps)
    key_bias = np.where(batch.token_mask.reshape(N, 1, 1, T), 0.0, -1e9).astype(x.dtype)
    scale = 1.0 / math.sqrt(dh)
    for i in range(int(config["n_layers"])):
        h = _ln(x, p[f"l{i}_ln1_g"], p[f"l{i}_ln1_b"], eps)
        qkv = h @ p[f"l{i}_wqkv"] + p[f"l{i}_bqkv"]  # (N, T, 3d)
        qkv = qkv.reshape(N, T, 3, H, dh).transpose(2, 0, 3, 1, 4)  # (3, N, H, T, dh)
        q, k, v = qkv[0], qkv[1], qkv[2]
        s = (q @ k.transpose(0, 1, 3, 2)) * scale + key_bias
        s = s - s.max(-1, keepdims=True)
        a = np.exp(s)
        a /= a.sum(-1, keepdims=True)
        o = (a @ v).transpose(0, 2, 1, 3).reshape(N, T, d)
        x = x + o @ p[f"l{i}_wo"] + p[f"l{i}_bo"]
        h = _ln(x, p[f"l{i}_ln2_g"], p[f"l{i}_ln2_b"], eps)
        x = x + _gelu(h @ p[f"l{i}_w1"] + p[f"l{i}_b1"]) @ p[f"l{i}_w2"] + p[f"l{i}_b2"]
    cls = _ln(x[:, 0], p["final_ln_g"], p["final_ln_b"], eps)  # (N, d)
    f = (batch.features.reshape(N, -1) - p["feat_mean"]) / p["feat_std"]
    hf = _gelu(f @ p["feat_w1"] + p["feat_b1"])
    z = _gelu(np.concatenate([cls, hf], axis=1) @ p["head_w1"] + p["head_b1"])
    score = z @ p["head_w2"] + p["head_b2"] + f @ p["lin_w"]
    score = score.reshape(B, C)
    return np.where(batch.cand_mask, score, -1e9)


# -- weights files -------------------------------------------------------------------------------------------------
class WeightsError(ValueError):
    """A weights file that cannot be used: names the file and what is wrong."""

    def __init__(self, path, message):
        super().__init__(f"{path}: {message}")


def save_weights(path: str | Path, params: Mapping[str, np.ndarray], vocab: Sequence[str], config: Mapping,
                 feature_names: Sequence[str] | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {f"p/{k}": np.asarray(v, np.float32) for k, v in params.items()}
    arrays["vocab"] = np.array(list(vocab), dtype=str)
    arrays["config"] = np.array(json.dumps(dict(config), sort_keys=True))
    names = list(feature_names) if feature_names is not None else list(FEATURE_NAMES[:int(config["n_features"])])
    if len(names) != int(config["n_features"]):
        raise ValueError(f"{len(names)} feature names for n_features {config['n_features']}")
    arrays["feature_names"] = np.array(names, dtype=str)
    with open(path, "wb") as fh:  # a file object: np.savez would append .npz to a bare name
        np.savez_compressed(fh, **arrays)
    return path


def feature_columns(names: Sequence[str]) -> list[int]:
    """Where a model's features (by name, in its order) are in this code's `FEATURE_NAMES`."""
    unknown = [n for n in names if n not in FEATURE_NAMES]
    if unknown:
        raise ValueError(f"features {unknown} are not among this code's {FEATURE_NAMES}")
    return [FEATURE_NAMES.index(n) for n in names]


class NumpyReranker:
    """The trained reranker, numpy only. `score(example)` → one score per candidate (higher = more likely).

    A model reads the features it was trained with (`feature_names`, stored in the weights file), picked by name
    from the candidates' full feature vector: a file trained with fewer features (v4: the first 14) still works.
    """

    def __init__(self, params: Mapping[str, np.ndarray], vocab: Sequence[str], config: Mapping,
                 feature_names: Sequence[str] | None = None):
        self.config = {**DEFAULT_CONFIG, **dict(config)}
        nf = int(self.config["n_features"])
        self.feature_names = tuple(feature_names) if feature_names is not None else FEATURE_NAMES[:nf]
        if len(self.feature_names) != nf:
            raise ValueError(f"config n_features {nf} but {len(self.feature_names)} feature names")
        self.columns = feature_columns(self.feature_names)
        self._all = self.columns == list(range(N_FEATURES))
        self.tokenizer = Tokenizer(vocab, n_buckets=self.config["n_buckets"],
                                   ngram_sizes=self.config["ngram_sizes"], max_ngrams=self.config["max_ngrams"])
        shapes = param_shapes(self.config, len(self.tokenizer))
        missing = [n for n in shapes if n not in params]
        if missing:
            raise ValueError(f"missing parameters: {missing[:5]}")
        for n, s in shapes.items():
            if tuple(np.shape(params[n])) != tuple(s):
                raise ValueError(f"parameter {n}: shape {np.shape(params[n])}, expected {s}")
        self.params = {n: np.asarray(params[n], np.float32) for n in shapes}

    @classmethod
    def load(cls, path: str | Path) -> "NumpyReranker":
        path = Path(path)
        try:
            data = np.load(path, allow_pickle=False)
        except (OSError, ValueError) as e:
            raise WeightsError(path, f"not a readable .npz weights file ({e})") from None
        with data:
            for key in ("vocab", "config", "feature_names"):
                if key not in data.files:
                    raise WeightsError(path, f"no {key!r} entry: not a reranker weights file")
            names = tuple(str(x) for x in data["feature_names"])
            config = json.loads(str(data["config"]))
            vocab = [str(x) for x in data["vocab"]]
            params = {k[2:]: data[k] for k in data.files if k.startswith("p/")}
        try:
            return cls(params, vocab, config, names)
        except ValueError as e:
            raise WeightsError(path, str(e)) from None

    @property
    def n_parameters(self) -> int:
        return count_parameters(self.config, len(self.tokenizer))

    def score_batch(self, examples: Sequence[RerankExample]) -> np.ndarray:
        batch = encode(examples, self.tokenizer, self.config)
        if not self._all:
            batch.features = batch.features[..., self.columns]
        return forward(self.params, batch, self.config)

    def score(self, example: RerankExample) -> np.ndarray:
        return self.score_batch([example])[0, :len(example.candidates)].astype(np.float64)

    def probabilities(self, example: RerankExample) -> np.ndarray:
        s = self.score(example)
        e = np.exp(s - s.max())
        return e / e.sum()

    def best(self, example: RerankExample) -> int:
        """Index of the highest-scoring candidate (first one on exact ties)."""
        return int(np.argmax(self.score(example)))
