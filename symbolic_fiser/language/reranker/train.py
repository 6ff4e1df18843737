"""Training (torch, optional extra: ``pip install torch==2.13.0``), deterministic for a seed, exported to .npz.

`train(examples, epochs, seed, out)`: builds the vocabulary from the examples' candidate descriptions, fixes the
feature standardisation from the training candidates, holds out a deterministic share of the episodes, trains with
Adam on the success set's log-probability, prints a progress bar with the loss on stderr, and writes the weights
(.npz, numpy only to read) and a model card (``<out stem>.card.json``). Determinism: ``torch.manual_seed(seed)``,
``torch.use_deterministic_algorithms(True)``, a fixed number of threads (1 by default), numpy's seeded generator
for the split and the batch order, no data-dependent branching.
"""
from __future__ import annotations

import json
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np

from .data import FEATURE_NAMES, RerankExample
from .evaluate import baseline_scorers, evaluate, top1_accuracy
from .model import DEFAULT_CONFIG, NumpyReranker, count_parameters, encode, feature_columns, prepare, save_weights
from .tokenizer import Tokenizer

TORCH_HINT = "training the reranker needs torch: pip install torch==2.13.0 (exactly that version)"


def _import_torch():
    try:
        import torch  # noqa: F401
    except ImportError:
        raise RuntimeError(TORCH_HINT) from None
    return torch


class Progress:
    """A one-line progress bar on a stream (stderr): ``epoch 2/10 |####      | 40% loss 0.4123``."""

    def __init__(self, total: int, stream=None, width: int = 24, every: float = 0.2):
        self.total, self.width, self.every = max(1, total), width, every
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0
        self._last = 0.0

    def update(self, n: int, text: str, force: bool = False) -> None:
        self.done += n
        now = time.monotonic()
        if not force and now - self._last < self.every and self.done < self.total:
            return
        self._last = now
        frac = self.done / self.total
        bar = "#" * int(round(frac * self.width))
        self.stream.write(f"\r{text} |{bar:<{self.width}}| {frac:4.0%}")
        self.stream.flush()

    def close(self) -> None:
        self.stream.write("\n")
        self.stream.flush()


@dataclass
class TrainResult:
    params: dict[str, np.ndarray]
    vocab: list[str]
    config: dict
    metrics: dict
    history: list[dict] = field(default_factory=list)
    card: dict = field(default_factory=dict)
    feature_names: tuple[str, ...] = FEATURE_NAMES

    def reranker(self) -> NumpyReranker:
        return NumpyReranker(self.params, self.vocab, self.config, self.feature_names)


def card_path(out: str | Path) -> Path:
    out = Path(out)
    return out.with_name(out.stem + ".card.json")


def _split(examples: Sequence[RerankExample], val_fraction: float, seed: int) -> tuple[list[int], list[int]]:
    """Hold out a share of the *episodes* (an episode's paraphrases stay on one side), deterministic for seed."""
    groups: dict[str, list[int]] = {}
    for i, e in enumerate(examples):
        groups.setdefault(e.episode or f"#{i}", []).append(i)
    keys = sorted(groups)
    perm = np.random.default_rng([seed, 1]).permutation(len(keys))
    n_val = int(round(len(keys) * val_fraction)) if len(keys) >= 20 and val_fraction > 0 else 0
    val = sorted(i for k in perm[:n_val] for i in groups[keys[k]])
    train = sorted(i for k in perm[n_val:] for i in groups[keys[k]])
    return train, val


def train(examples: Sequence[RerankExample], epochs: int = 10, seed: int = 0, out: str | Path | None = None, *,
          config: Mapping | None = None, lr: float = 2e-3, batch_size: int = 32, dropout: float = 0.1,
          weight_decay: float = 0.01, val_fraction: float = 0.1, threads: int = 1, progress: bool = True,
          card: Mapping | None = None, vocab_words: Iterable[str] = (), stream=None,
          feature_names: Sequence[str] | None = None) -> TrainResult:
    """Train a reranker on labelled examples (those without positives are ignored); deterministic for `seed`.
    With `out`, writes the weights (.npz) and the model card next to it; `card` adds fields to the card (data,
    command...). The vocabulary: `BASE_WORDS`, `vocab_words` (e.g. `tokenizer.domain_words()`) and every word of
    the candidates' descriptions. `feature_names`: the features the model reads (default: all of
    `FEATURE_NAMES`); the config's ``n_features`` follows."""
    torch = _import_torch()
    from .torch_model import TorchReranker, set_of_positives_loss

    t0 = time.time()
    labelled = [e for e in examples if e.positives]
    if not labelled:
        raise ValueError("no labelled examples to train on (every example has label None)")
    names = tuple(feature_names) if feature_names is not None else FEATURE_NAMES
    cols = feature_columns(names)
    cfg = {**DEFAULT_CONFIG, **dict(config or {}), "n_features": len(names)}
    tr_idx, va_idx = _split(labelled, val_fraction, seed)
    train_ex = [labelled[i] for i in tr_idx]
    val_ex = [labelled[i] for i in va_idx]
    desc_words = {w.lower() for e in labelled for c in e.candidates for w in c.description_tokens}
    tok = Tokenizer.build(desc_words | {w.lower() for w in vocab_words},
                          n_buckets=cfg["n_buckets"], ngram_sizes=cfg["ngram_sizes"], max_ngrams=cfg["max_ngrams"])
    feats = np.concatenate([e.feature_matrix() for e in train_ex]).astype(np.float64)[:, cols]
    mean = feats.mean(0)
    std = feats.std(0)
    std = np.where(std < 1e-6, 1.0, std)

    old_threads = torch.get_num_threads()
    old_det = torch.are_deterministic_algorithms_enabled()
    torch.set_num_threads(int(threads))
    torch.use_deterministic_algorithms(True)
    try:
        torch.manual_seed(seed)
        model = TorchReranker(cfg, len(tok), dropout=dropout)
        with torch.no_grad():
            model.set_feature_stats(mean, std)
        opt = torch.optim.AdamW(model.p.parameters(), lr=lr, weight_decay=weight_decay)
        steps_per_epoch = math.ceil(len(train_ex) / batch_size)
        total = max(1, steps_per_epoch * int(epochs))
        warm = max(1, total // 20)

        def lr_at(step: int) -> float:
            if step < warm:
                return lr * (step + 1) / warm
            return lr * 0.5 * (1 + math.cos(math.pi * (step - warm) / max(1, total - warm)))

        prepared = [prepare(e, tok, cfg) for e in train_ex]
        rng = np.random.default_rng([seed, 2])
        bar = Progress(total, stream=stream) if progress else None
        history: list[dict] = []
        step = 0
        for epoch in range(int(epochs)):
            model.train()
            order = rng.permutation(len(train_ex))
            losses = []
            for s in range(0, len(order), batch_size):
                idx = order[s:s + batch_size]
                batch = _select(encode([train_ex[i] for i in idx], tok, cfg, [prepared[i] for i in idx]), cols)
                for g in opt.param_groups:
                    g["lr"] = lr_at(step)
                loss = set_of_positives_loss(model(batch), batch)
                opt.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(model.p.parameters(), 1.0)
                opt.step()
                step += 1
                losses.append(loss.item())
                if bar:
                    bar.update(1, f"train-reranker epoch {epoch + 1}/{epochs} loss {np.mean(losses[-50:]):.4f}")
            rec = {"epoch": epoch + 1, "train_loss": float(np.mean(losses)) if losses else float("nan")}
            if val_ex:
                rec["val_loss"], rec["val_top1"] = _evaluate_torch(model, val_ex, tok, cfg, batch_size, cols=cols)
            history.append(rec)
        if bar:
            bar.close()
        train_loss, train_top1 = _evaluate_torch(model, train_ex, tok, cfg, 128, prepared, cols=cols)
        params = model.export()
    finally:
        torch.set_num_threads(old_threads)
        torch.use_deterministic_algorithms(old_det)

    result = TrainResult(params, list(tok.vocab), cfg, {}, history, feature_names=names)
    rr = result.reranker()
    metrics: dict = {"n_train": len(train_ex), "n_val": len(val_ex),
                     "train_top1": train_top1, "train_loss_eval": train_loss}
    if val_ex:
        metrics["val_top1"] = top1_accuracy(val_ex, rr.score)
        for name, fn in baseline_scorers().items():
            metrics[f"val_top1_{name}"] = top1_accuracy(val_ex, fn)
        metrics["val_by_level"] = evaluate(val_ex, {"reranker": rr.score, **baseline_scorers()})
    metrics["final_train_loss"] = history[-1]["train_loss"] if history else None
    result.metrics = metrics
    result.card = {
        "model": "symbolic-fiser language reranker (cross-encoder Transformer, numpy inference)",
        "parameters": count_parameters(cfg, len(tok)), "vocab_size": len(tok), "config": cfg,
        "features": list(names), "seed": seed, "epochs": int(epochs),
        "optimiser": {"name": "AdamW", "lr": lr, "weight_decay": weight_decay, "batch_size": batch_size,
                      "dropout": dropout, "schedule": "linear warm-up 5 %, cosine decay", "clip": 1.0},
        "torch_version": torch.__version__, "threads": int(threads),
        "train_seconds": round(time.time() - t0, 1), "metrics": metrics, "history": history,
        **dict(card or {}),
    }
    if out is not None:
        out = save_weights(out, params, tok.vocab, cfg, names)
        card_path(out).write_text(json.dumps(result.card, indent=2, sort_keys=False) + "\n")
    return result


def _select(batch, cols):
    if cols != list(range(batch.features.shape[-1])):
        batch.features = batch.features[..., cols]
    return batch


def _evaluate_torch(model, examples, tok, cfg, batch_size, prepared=None, cols=None) -> tuple[float, float]:
    import torch
    from .torch_model import set_of_positives_loss

    model.eval()
    total, correct = 0.0, 0
    with torch.no_grad():
        for s in range(0, len(examples), batch_size):
            chunk = examples[s:s + batch_size]
            batch = encode(chunk, tok, cfg, prepared[s:s + batch_size] if prepared is not None else None)
            if cols is not None:
                batch = _select(batch, cols)
            scores = model(batch)
            total += float(set_of_positives_loss(scores, batch)) * len(chunk)
            best = scores.argmax(dim=1).numpy()
            correct += int(sum(batch.positives[i, b] for i, b in enumerate(best)))
    model.train()
    return total / len(examples), correct / len(examples)
