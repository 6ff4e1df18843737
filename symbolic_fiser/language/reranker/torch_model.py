"""The torch twin of `model.forward`, for training only (torch is an optional extra: `pip install torch==2.13.0`).

Parameters carry the same names and shapes as in the numpy model (`model.param_shapes`), so export is a copy.
Dropout (training only) is the one difference; in eval mode both compute the same function.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from .model import NOT_TRAINED, Batch, param_shapes


class TorchReranker(nn.Module):
    def __init__(self, config: Mapping, vocab_size: int, dropout: float = 0.0):
        super().__init__()
        self.config = dict(config)
        self.dropout = float(dropout)
        self.shapes = param_shapes(self.config, vocab_size)
        self.p = nn.ParameterDict()
        for name, shape in self.shapes.items():
            if name in NOT_TRAINED:
                init = torch.zeros(shape) if name == "feat_mean" else torch.ones(shape)
                self.register_buffer(name, init)
                continue
            if name.endswith("_g"):
                t = torch.ones(shape)
            elif len(shape) >= 2:
                t = torch.randn(shape) * 0.02
            else:
                t = torch.zeros(shape)
            self.p[name] = nn.Parameter(t)

    def param(self, name: str) -> torch.Tensor:
        return getattr(self, name) if name in NOT_TRAINED else self.p[name]

    def set_feature_stats(self, mean: np.ndarray, std: np.ndarray) -> None:
        self.feat_mean.copy_(torch.as_tensor(mean, dtype=torch.float32))
        self.feat_std.copy_(torch.as_tensor(std, dtype=torch.float32))

    def export(self) -> dict[str, np.ndarray]:
        return {n: self.param(n).detach().cpu().numpy().astype(np.float32).copy() for n in self.shapes}

    def load_numpy(self, params: Mapping[str, np.ndarray]) -> None:
        with torch.no_grad():
            for n in self.shapes:
                self.param(n).copy_(torch.as_tensor(np.asarray(params[n]), dtype=torch.float32))

    def _drop(self, x):
        return F.dropout(x, self.dropout, self.training) if self.dropout > 0 else x

    def forward(self, batch: Batch) -> torch.Tensor:
        """Scores (B, C); padded candidates get -1e9."""
        cfg = self.config
        d, H, eps = int(cfg["d_model"]), int(cfg["n_heads"]), float(cfg["ln_eps"])
        dh = d // H
        P = self.param
        vid = torch.as_tensor(batch.table_vid)
        ng = torch.as_tensor(batch.table_ng)
        ngw = torch.as_tensor(batch.table_ngw)
        table = P("word_emb")[vid] + torch.einsum("ug,ugd->ud", ngw, P("ngram_emb")[ng])
        B, C, T = batch.tokens.shape
        N = B * C
        tokens = torch.as_tensor(batch.tokens).reshape(N, T)
        segs = torch.as_tensor(batch.segments).reshape(N, T)
        x = table[tokens] + P("pos_emb")[:T][None] + P("seg_emb")[segs]
        x = x + P("match_emb")[torch.as_tensor(batch.matches).reshape(N, T)]
        x = F.layer_norm(x, (d,), P("emb_ln_g"), P("emb_ln_b"), eps)
        x = self._drop(x)
        mask = torch.as_tensor(batch.token_mask).reshape(N, 1, 1, T)
        key_bias = torch.where(mask, 0.0, -1e9)
        scale = 1.0 / math.sqrt(dh)
        for i in range(int(cfg["n_layers"])):
            h = F.layer_norm(x, (d,), P(f"l{i}_ln1_g"), P(f"l{i}_ln1_b"), eps)
            qkv = h @ P(f"l{i}_wqkv") + P(f"l{i}_bqkv")
            qkv = qkv.reshape(N, T, 3, H, dh).permute(2, 0, 3, 1, 4)
            q, k, v = qkv[0], qkv[1], qkv[2]
            s = (q @ k.transpose(-1, -2)) * scale + key_bias
            a = torch.softmax(s, dim=-1)
            o = (a @ v).permute(0, 2, 1, 3).reshape(N, T, d)
            x = x + self._drop(o @ P(f"l{i}_wo") + P(f"l{i}_bo"))
            h = F.layer_norm(x, (d,), P(f"l{i}_ln2_g"), P(f"l{i}_ln2_b"), eps)
            ffn = F.gelu(h @ P(f"l{i}_w1") + P(f"l{i}_b1"), approximate="tanh") @ P(f"l{i}_w2") + P(f"l{i}_b2")
            x = x + self._drop(ffn)
        cls = F.layer_norm(x[:, 0], (d,), P("final_ln_g"), P("final_ln_b"), eps)
        f = (torch.as_tensor(batch.features).reshape(N, -1) - P("feat_mean")) / P("feat_std")
        hf = F.gelu(f @ P("feat_w1") + P("feat_b1"), approximate="tanh")
        z = F.gelu(torch.cat([cls, hf], dim=1) @ P("head_w1") + P("head_b1"), approximate="tanh")
        score = z @ P("head_w2") + P("head_b2") + f @ P("lin_w")
        score = score.reshape(B, C)
        return torch.where(torch.as_tensor(batch.cand_mask), score, torch.full_like(score, -1e9))


def set_of_positives_loss(scores: torch.Tensor, batch: Batch) -> torch.Tensor:
    """Mean over examples of −log Σ_{c ∈ positives} softmax(scores)_c (the success set's probability)."""
    pos = torch.as_tensor(batch.positives)
    lse_all = torch.logsumexp(scores, dim=1)
    lse_pos = torch.logsumexp(torch.where(pos, scores, torch.full_like(scores, -1e9)), dim=1)
    return (lse_all - lse_pos).mean()
