"""Reranker v5 inputs: the symbolic side's confidence as features, and weights trained on fewer features."""
import math

import numpy as np
import pytest

from symbolic_fiser.language.reranker import NumpyReranker, Tokenizer, WeightsError
from symbolic_fiser.language.reranker.data import (EPISODE_FEATURES, F_EXPECTED, F_EXPECTED_GAP, F_EXPECTED_KNOWN,
                                                   F_GOAL_ENTROPY, F_GOAL_TOP, F_HEARD_GOAL_TOP, F_PICK_EXPECTED,
                                                   FEATURE_NAMES, N_FEATURES, candidates_for, decision_features)
from symbolic_fiser.language.reranker.episodes import examples_from_episodes
from symbolic_fiser.language.reranker.model import DEFAULT_CONFIG, param_shapes, save_weights

from test_reranker_episodes import episode_dict, write


def _info(values=None, plan=(0.6, 0.3), heard=(0.9, 0.1)):
    info = {"plan": {"top_goals": [{"key": f"g{i}", "p": p} for i, p in enumerate(plan)]},
            "task": {"top_goals": [{"key": f"g{i}", "p": p} for i, p in enumerate(heard)]}}
    if values is not None:
        info["decision"] = {"rule": "expected-success", "near_ties": [
            {"object": n, "value": v, "score": v, "plan_length": 4} for n, v in values.items()]}
    else:  # fiser's fall-back rule: listener scores, no values
        info["decision"] = {"near_ties": [{"object": "book#1", "score": 0.7, "plan_length": 4}]}
    return info


def test_decision_features_read_fisers_certainty():
    expected, ctx = decision_features(_info({"book#1": 0.7, "book#0": 0.2, "book#2": 0.1}), "book#1")
    assert expected == {"book#1": 0.7, "book#0": 0.2, "book#2": 0.1}
    assert set(ctx) == set(EPISODE_FEATURES)
    assert ctx["pick_expected"] == 0.7 and ctx["expected_gap"] == pytest.approx(0.5)
    assert ctx["expected_known"] == 1.0
    assert ctx["goal_top"] == 0.6 and ctx["heard_goal_top"] == 0.9
    # entropy of (0.6, 0.3) and the remaining 0.1 as one more outcome
    assert ctx["goal_entropy"] == pytest.approx(-sum(p * math.log(p) for p in (0.6, 0.3, 0.1)))
    # the only object: the gap is its own value; fall-back rule: nothing known
    assert decision_features(_info({"book#1": 0.4}), "book#1")[1]["expected_gap"] == pytest.approx(0.4)
    expected, ctx = decision_features(_info(None), "book#1")
    assert expected == {} and ctx["expected_known"] == 0 and ctx["pick_expected"] == 0
    assert decision_features(None, None)[1] == {k: 0.0 for k in EPISODE_FEATURES}


def test_candidates_carry_per_object_and_episode_level_values(tmp_path):
    from symbolic_fiser.episode import episode_from_dict
    obs = episode_from_dict(episode_dict()).observation
    expected, ctx = decision_features(_info({"book#1": 0.7, "book#0": 0.2}), "book#1")
    cands = candidates_for(obs, ["book#1", "book#0", "book#2"], expected_success=expected, context=ctx)
    f = np.stack([c.features for c in cands])
    assert f[:, F_EXPECTED].tolist() == pytest.approx([0.7, 0.2, 0.0])  # book#2 not reported: 0
    for col in (F_PICK_EXPECTED, F_EXPECTED_GAP, F_EXPECTED_KNOWN, F_GOAL_TOP, F_GOAL_ENTROPY, F_HEARD_GOAL_TOP):
        assert len(set(f[:, col].tolist())) == 1  # the same for every candidate
    assert f[0, F_PICK_EXPECTED] == pytest.approx(0.7) and f[0, F_HEARD_GOAL_TOP] == pytest.approx(0.9)
    with pytest.raises(ValueError, match="episode-level"):
        candidates_for(obs, ["book#1"], context={"listener_prob": 1.0})


def test_fiser_candidates_report_fisers_own_values():
    from pathlib import Path
    import symbolic_fiser
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.language.reranker.fiser_candidates import FiserCandidates

    path = sorted((Path(symbolic_fiser.__file__).parent / "demo" / "episodes").glob("*.json"))[0]
    obs = load_episode(path).observation
    cands, decision = FiserCandidates(k=5).propose(obs)
    values = {r["object"]: r["value"] for r in decision.info["decision"]["near_ties"] if "value" in r}
    assert values, "fiser's expected-success rule reports its values"
    f = np.stack([c.features for c in cands])
    for c in cands:
        assert c.features[F_EXPECTED] == pytest.approx(values.get(c.name, 0.0))
    assert f[0, F_PICK_EXPECTED] == pytest.approx(values[decision.target]) and f[0, F_EXPECTED_KNOWN] == 1
    top = max(g["p"] for g in decision.info["plan"]["top_goals"])
    assert (f[:, F_GOAL_TOP] == pytest.approx(top, abs=1e-6))


def _params(config, vocab_size, seed=0):
    rng = np.random.default_rng(seed)
    out = {n: (rng.normal(size=s) * 0.3).astype(np.float32) for n, s in param_shapes(config, vocab_size).items()}
    out["feat_std"] = np.abs(out["feat_std"]) + 0.5
    return out


def test_weights_with_fewer_features_read_their_own_columns(tmp_path):
    """A file trained on the first 14 features (v4) reads those columns of today's candidates, by name."""
    from symbolic_fiser.episode import episode_from_dict
    from symbolic_fiser.language.reranker import RerankExample
    tok = Tokenizer.build(["book"])
    old = FEATURE_NAMES[:14]
    cfg = {**DEFAULT_CONFIG, "n_features": len(old)}
    params = _params(cfg, len(tok))
    path = save_weights(tmp_path / "v4.npz", params, tok.vocab, cfg, old)
    rr = NumpyReranker.load(path)
    assert rr.feature_names == old and rr.config["n_features"] == 14
    obs = episode_from_dict(episode_dict()).observation
    expected, ctx = decision_features(_info({"book#1": 0.7}), "book#1")
    ex = RerankExample(obs.sentence, candidates_for(obs, ["book#1", "book#0"], expected_success=expected,
                                                    context=ctx))
    s = rr.score(ex)
    # changing a feature the old model does not read changes nothing
    ex2 = RerankExample(obs.sentence, candidates_for(obs, ["book#1", "book#0"]))
    np.testing.assert_allclose(rr.score(ex2), s, rtol=1e-6)
    # a full-width model does read them
    full = NumpyReranker(_params(DEFAULT_CONFIG, len(tok)), tok.vocab, DEFAULT_CONFIG)
    assert full.feature_names == FEATURE_NAMES and DEFAULT_CONFIG["n_features"] == N_FEATURES
    assert not np.allclose(full.score(ex), full.score(ex2))
    # a feature this code does not know is an error naming the file
    save_weights(tmp_path / "odd.npz", params, tok.vocab, cfg, old[:-1] + ("no_such_feature",))
    with pytest.raises(WeightsError, match="odd.npz.*no_such_feature"):
        NumpyReranker.load(tmp_path / "odd.npz")


def test_training_on_a_feature_subset(tmp_path):
    pytest.importorskip("torch")
    from symbolic_fiser.language.reranker.toy import colour_task
    from symbolic_fiser.language.reranker.train import train

    names = FEATURE_NAMES[:5]
    res = train(colour_task(40, seed=1), epochs=1, seed=0, out=tmp_path / "s.npz", progress=False,
                feature_names=names)
    rr = NumpyReranker.load(tmp_path / "s.npz")
    assert rr.feature_names == names and res.card["features"] == list(names) and res.config["n_features"] == 5
    ex = colour_task(1, seed=2)[0]
    np.testing.assert_allclose(rr.score(ex), res.reranker().score(ex), rtol=1e-6)


def test_conversion_with_jobs_gives_the_same_examples(tmp_path):
    for i, s in enumerate(["Please give me the dusty book.", "Give me that.", "Bring me the book on the table."]):
        write(tmp_path, f"e{i}.json", sentence=s)
    one = examples_from_episodes([tmp_path], paraphrases=1, seed=3, stats=(a := {}))
    two = examples_from_episodes([tmp_path], paraphrases=1, seed=3, stats=(b := {}), jobs=2)
    assert a == b and [e.sentence for e in one] == [e.sentence for e in two]
    assert all(np.array_equal(x.feature_matrix(), y.feature_matrix()) and x.names == y.names
               for x, y in zip(one, two))
