"""Reranker model: numpy forward == torch forward, deterministic training on a separable toy task, weights files."""
import numpy as np
import pytest

from symbolic_fiser.language.reranker import (FEATURE_NAMES, N_FEATURES, Candidate, NumpyReranker, RerankExample,
                                              WeightsError)
from symbolic_fiser.language.reranker.model import (DEFAULT_CONFIG, count_parameters, encode, forward,
                                                    param_shapes, save_weights)
from symbolic_fiser.language.reranker.tokenizer import Tokenizer
from symbolic_fiser.language.reranker.toy import colour_task


def _random_params(config, vocab_size, seed):
    rng = np.random.default_rng(seed)
    out = {}
    for n, s in param_shapes(config, vocab_size).items():
        if n == "feat_std":
            out[n] = rng.uniform(0.5, 2.0, size=s).astype(np.float32)
        else:
            out[n] = (rng.normal(size=s) * (0.3 if len(s) >= 2 else 0.5)).astype(np.float32)
    return out


def _random_examples(seed, n=5):
    rng = np.random.default_rng(seed)
    pool = ["dusty", "red", "box", "book", "on", "table", "in", "cabinet", "clean", "zzq", "bk", "paper_product",
            "thing", "food", "apple", "1", "large"]
    out = []
    for i in range(n):
        sent = " ".join(rng.choice(pool, size=rng.integers(1, 9))) + "."
        cands = [Candidate(f"o{j}", list(rng.choice(pool, size=rng.integers(1, 10))), rng.normal(size=N_FEATURES) * 3)
                 for j in range(rng.integers(1, 9))]
        out.append(RerankExample(sent, cands, None))
    return out


def test_parameter_budget():
    assert count_parameters(DEFAULT_CONFIG, 400) <= 1_000_000


def test_numpy_forward_equals_torch_forward():
    torch = pytest.importorskip("torch")
    from symbolic_fiser.language.reranker.torch_model import TorchReranker

    tok = Tokenizer.build(["box", "book", "cabinet", "apple", "paper_product"])
    cfg = dict(DEFAULT_CONFIG)
    for seed in range(3):
        params = _random_params(cfg, len(tok), seed)
        model = TorchReranker(cfg, len(tok))
        model.load_numpy(params)
        model.eval()
        batch = encode(_random_examples(seed), tok, cfg)
        with torch.no_grad():
            t = model(batch).numpy()
        n = forward(params, batch, cfg)
        m = batch.cand_mask
        assert np.isfinite(n[m]).all() and np.abs(n[m]).max() > 1e-2  # not a trivial zero output
        np.testing.assert_allclose(n[m], t[m], atol=1e-5, rtol=1e-5)
        assert (n[~m] == -1e9).all()
        # the loaded NumpyReranker scores each example alone the same as in a padded batch
        rr = NumpyReranker(params, tok.vocab, cfg)
        for b, ex in enumerate(_random_examples(seed)):
            np.testing.assert_allclose(rr.score(ex), n[b, :len(ex.candidates)], atol=1e-5, rtol=1e-5)


def test_training_learns_separable_toy_task_deterministically(tmp_path):
    pytest.importorskip("torch")
    from symbolic_fiser.language.reranker.train import card_path, top1_accuracy, train

    ex = colour_task(200, seed=1)
    kw = dict(epochs=3, seed=3, lr=3e-3, batch_size=16, dropout=0.0, progress=False)
    a = train(ex, out=tmp_path / "a.npz", **kw)
    b = train(ex, **kw)
    assert a.params.keys() == b.params.keys()
    for k in a.params:
        assert np.array_equal(a.params[k], b.params[k]), k  # same seed -> same weights, bit for bit
    assert a.metrics["train_top1"] >= 0.97
    held_out = colour_task(100, seed=99)
    rr = NumpyReranker.load(tmp_path / "a.npz")
    assert top1_accuracy(held_out, rr.score) >= 0.95
    for e in held_out[:10]:
        np.testing.assert_allclose(rr.score(e), a.reranker().score(e), atol=1e-6)
    card = __import__("json").loads(card_path(tmp_path / "a.npz").read_text())
    assert card["seed"] == 3 and card["features"] == list(FEATURE_NAMES) and card["parameters"] > 0
    c = train(ex, **{**kw, "seed": 4, "epochs": 1})
    assert not np.array_equal(c.params["word_emb"], a.params["word_emb"])


def test_weights_file_round_trip_and_errors(tmp_path):
    tok = Tokenizer.build(["box"])
    params = _random_params(DEFAULT_CONFIG, len(tok), 0)
    p = save_weights(tmp_path / "w.npz", params, tok.vocab, DEFAULT_CONFIG)
    rr = NumpyReranker.load(p)
    ex = _random_examples(1, n=1)[0]
    np.testing.assert_allclose(rr.score(ex), NumpyReranker(params, tok.vocab, DEFAULT_CONFIG).score(ex))
    assert rr.probabilities(ex).sum() == pytest.approx(1.0)
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a zip")
    with pytest.raises(WeightsError, match="bad.npz"):
        NumpyReranker.load(bad)
    other = tmp_path / "other.npz"
    np.savez(other, x=np.zeros(3))
    with pytest.raises(WeightsError, match="not a reranker weights file"):
        NumpyReranker.load(other)
    broken = dict(params)
    broken["word_emb"] = broken["word_emb"][:-1]
    save_weights(tmp_path / "shape.npz", broken, tok.vocab, DEFAULT_CONFIG)
    with pytest.raises(WeightsError, match="word_emb"):
        NumpyReranker.load(tmp_path / "shape.npz")


def test_candidate_and_example_validation():
    with pytest.raises(ValueError, match="features must have shape"):
        Candidate("x", ["box"], np.zeros(3))
    c = Candidate("x", ["box"], np.zeros(N_FEATURES))
    with pytest.raises(ValueError, match="out of range"):
        RerankExample("give me that", [c], 2)
    with pytest.raises(ValueError, match="no candidates"):
        RerankExample("give me that", [], None)
    assert RerankExample("s", [c, c], 1).positives == (1,)
    assert RerankExample("s", [c, c], 0, positives=(0, 1)).positives == (0, 1)


def test_shipped_weights_load_and_score():
    import json
    from symbolic_fiser.language.reranker.agent import DEFAULT_WEIGHTS, load_default
    from symbolic_fiser.language.reranker.train import card_path
    from symbolic_fiser.language.reranker.toy import colour_task

    if not DEFAULT_WEIGHTS.is_file():
        pytest.fail(f"{DEFAULT_WEIGHTS} is missing: the package ships trained weights")
    rr = load_default()
    assert rr.n_parameters <= 1_000_000 and DEFAULT_WEIGHTS.stat().st_size < 5_000_000
    card = json.loads(card_path(DEFAULT_WEIGHTS).read_text())
    for key in ("data", "seed", "command", "metrics", "parameters"):
        assert key in card, key
    assert card["parameters"] == rr.n_parameters
    s = rr.score(colour_task(1, seed=0, n_candidates=7)[0])
    assert s.shape == (7,) and np.isfinite(s).all()
