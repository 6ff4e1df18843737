"""Episodes → RerankExamples (placeholder candidate function, labels from A(m)) and the train-reranker CLI."""
import json

import numpy as np
import pytest

from symbolic_fiser.language.reranker.data import (F_LITERAL, F_PLAN_LENGTH, F_TOUCHED, F_TYPE_HANDLED,
                                                   F_WORD_OVERLAP, describe_object)
from symbolic_fiser.language.reranker.episodes import examples_from_episodes, literal_candidates


def _obj(cls, sub, typ, where=None, states=None, ability=()):
    d = {"class": cls, "subclass": sub, "type": typ, "ability": list(ability)}
    if where:
        d[where[0]] = where[1]
    d["states"] = states or {}
    return d


def episode_dict(sentence="Please give me the dusty book.", meant=("book#0",)):
    objects = {
        "floor": _obj("LOCATION", "ontop", "floor"),
        "table": _obj("LOCATION", "ontop", "table"),
        "cabinet": _obj("LOCATION", "inside", "cabinet", states={"open": False}, ability=["openable"]),
        "book#0": _obj("THING", "paper_product", "book", ("inside", "cabinet"), {"dusty": True}),
        "book#1": _obj("THING", "paper_product", "book", ("ontop", "table"), {"dusty": False}),
        "book#2": _obj("THING", "paper_product", "book", ("ontop", "floor"), {"dusty": False}),
        "box#1": _obj("RECEPTACLE", "box", "box", ("ontop", "floor"), {"open": True, "color": "red", "size": "large",
                                                                       "dusty": True}, ["has-inside", "openable"]),
        "apple#0": _obj("FOOD", "fruit", "apple", ("inside", "box#1"), {"cooked": False}),
    }
    actions = [{"name": "human-move", "arguments": ["h", "floor", "table"]},
               {"name": "human-pick-up-at-location", "arguments": ["h", "book#2", "table"]},
               {"name": "human-move", "arguments": ["h", "table", "floor"]},
               {"name": "human-put-ontop-location", "arguments": ["h", "book#2", "floor"]}]
    return {"current_object_dict": objects, "action_list": actions,
            "task_description": f"Human moves to table. Human stops and says, '{sentence}'",
            "_objects_in_meaning": [[m, None] for m in meant], "level": 2}


def write(tmp_path, name, **kw):
    p = tmp_path / name
    p.write_text(json.dumps(episode_dict(**kw)))
    return p


def test_describe_object_words():
    from symbolic_fiser.episode import episode_from_dict
    w = episode_from_dict(episode_dict()).observation.world
    assert describe_object(w, "apple#0") == ["food", "fruit", "apple", "uncooked", "in", "large", "red", "box", "1"]
    assert describe_object(w, "book#0") == ["thing", "paper_product", "book", "dusty", "in", "cabinet"]


def test_examples_from_episodes_labels_from_meaning(tmp_path):
    write(tmp_path, "a.json")
    write(tmp_path, "b.json", sentence="Give me that.", meant=("book#1", "book#0"))
    write(tmp_path, "c.json", sentence="Give me the apple.", meant=("box#1",))  # A(m) not among the candidates
    stats = {}
    ex = examples_from_episodes([tmp_path], stats=stats)
    assert stats == {"episodes": 3, "examples": 2, "unlabelled": 1, "no_candidates": 0}
    a, b = ex
    assert a.episode == "a.json" and a.names[0] == "book#0" and a.label == 0
    f = a.candidates[0].features
    assert f[F_WORD_OVERLAP] == 2 and f[F_LITERAL] == 1 and f[F_TYPE_HANDLED] == 1 and f[F_TOUCHED] == 0
    assert f[F_PLAN_LENGTH] == 5  # the cabinet is closed: move, open, pick, move, give
    touched = a.candidates[a.names.index("book#2")].features
    assert touched[F_TOUCHED] == 1
    assert "apple#0" not in a.names  # no shared word, not a handled type
    # a bare "that": only the handled type's objects; both members of A(m) are positives
    assert set(b.names) == {"book#0", "book#1", "book#2"}
    assert {b.names[i] for i in b.positives} == {"book#0", "book#1"}
    kept = examples_from_episodes([tmp_path / "c.json"], keep_unlabelled=True)
    assert kept[0].label is None and kept[0].positives == ()


def test_paraphrased_examples_are_deterministic_and_recomputed(tmp_path):
    write(tmp_path, "a.json")
    one = examples_from_episodes([tmp_path], paraphrases=4, seed=5)
    two = examples_from_episodes([tmp_path], paraphrases=4, seed=5)
    assert [e.sentence for e in one] == [e.sentence for e in two]
    assert one[0].sentence == "Please give me the dusty book."
    assert len({e.sentence for e in one}) >= 3
    other = examples_from_episodes([tmp_path], paraphrases=4, seed=6)
    assert [e.sentence for e in other] != [e.sentence for e in one]


def test_pluggable_candidate_fn(tmp_path):
    from symbolic_fiser.language.reranker.data import candidates_for
    write(tmp_path, "a.json")
    seen = []

    def fn(observation):
        seen.append(observation)
        assert not hasattr(observation, "truth")
        return candidates_for(observation, ["book#1", "book#0"], listener_prob={"book#0": 0.9, "book#1": 0.1})

    ex = examples_from_episodes([tmp_path], fn)
    assert len(seen) == 1 and ex[0].names == ["book#1", "book#0"] and ex[0].label == 1
    assert ex[0].candidates[1].features[0] == pytest.approx(0.9)
    assert ex[0].candidates[1].features[1] == pytest.approx(np.log(0.9))


def test_missing_path_is_named(tmp_path):
    with pytest.raises(FileNotFoundError, match="nope"):
        examples_from_episodes([tmp_path / "nope"])


def test_literal_candidates_cap(tmp_path):
    from symbolic_fiser.episode import episode_from_dict
    obs = episode_from_dict(episode_dict(sentence="Give me the clean one.")).observation
    c = literal_candidates(obs, max_candidates=2)
    assert len(c) == 2


def test_train_reranker_cli(tmp_path, capsys):
    pytest.importorskip("torch")
    from symbolic_fiser.cli import main
    from symbolic_fiser.language.reranker import NumpyReranker

    data = tmp_path / "eps"
    data.mkdir()
    for i, (s, m) in enumerate([("Please give me the dusty book.", ("book#0",)),
                                ("Give me the book on the table.", ("book#1",)),
                                ("Bring me the one on the floor.", ("book#2", "box#1")),
                                ("Hand me the red box.", ("box#1",))] * 3):
        write(data, f"e{i:02d}.json", sentence=s, meant=m)
    out = tmp_path / "w.npz"
    assert main(["train-reranker", "--data", str(data), "--out", str(out), "--epochs", "1", "--no-progress",
                 "--candidates", "symbolic_fiser.language.reranker.episodes:literal_candidates",
                 "--paraphrases", "1"]) == 0
    assert "wrote" in capsys.readouterr().out
    card = json.loads((tmp_path / "w.card.json").read_text())
    assert card["data"]["episodes"] == 12 and card["data"]["examples"] == 24 and card["seed"] == 0
    assert "train-reranker" in card["command"]
    rr = NumpyReranker.load(out)
    ex = examples_from_episodes([data / "e00.json"])[0]
    assert rr.score(ex).shape == (len(ex.candidates),)


def test_train_reranker_cli_errors(tmp_path, capsys):
    from symbolic_fiser.cli import main
    from symbolic_fiser.commands.train_reranker import SHARED

    assert main(["train-reranker", "--data", str(SHARED / "data" / "hmt-v2-dev"), "--out", str(tmp_path / "w.npz")]) == 2
    assert "shared test data" in capsys.readouterr().err
    assert main(["train-reranker", "--data", str(tmp_path / "none"), "--out", str(tmp_path / "w.npz")]) == 2
    assert "none" in capsys.readouterr().err
    assert main(["train-reranker", "--data", str(tmp_path), "--out", "w.npz", "--candidates", "nope"]) == 2
    assert "MODULE:FUNC" in capsys.readouterr().err


def test_candidates_from_listener_order_and_features(tmp_path):
    from types import SimpleNamespace
    from symbolic_fiser.episode import episode_from_dict
    from symbolic_fiser.language.reranker.data import (F_LISTENER_PROB, F_LITERAL_PROB, F_P_USEFUL,
                                                       F_PARSE_FAILED, F_PRIOR_PROB, candidates_from_listener)
    obs = episode_from_dict(episode_dict()).observation
    res = SimpleNamespace(names=("book#0", "book#1", "book#2", "apple#0"),
                          pragmatic=np.array([0.7, 0.3, 0.0, 0.0]), literal=np.array([0.6, 0.4, 0.0, 0.0]),
                          prior=np.array([0.2, 0.3, 0.5, 0.0]), in_utterance=np.array([True, True, False, False]),
                          mode="pragmatic")
    c = candidates_from_listener(obs, res, p_useful={"book#0": 0.9}, plan_lengths={"book#0": 5}, k=5)
    assert [x.name for x in c] == ["book#0", "book#1", "book#2"]  # apple: all zero, left out
    f = c[0].features
    assert f[F_LISTENER_PROB] == pytest.approx(0.7) and f[F_LITERAL_PROB] == pytest.approx(0.6)
    assert f[F_PRIOR_PROB] == pytest.approx(0.2) and f[F_P_USEFUL] == pytest.approx(0.9) and f[F_PARSE_FAILED] == 0
    assert c[1].features[F_P_USEFUL] == 0.5  # neutral where unknown
    from symbolic_fiser.language.reranker.data import F_LISTENER_RATIO, F_LISTENER_TOP
    assert [x.features[F_LISTENER_TOP] for x in c] == [1, 0, 0]
    assert [round(float(x.features[F_LISTENER_RATIO]), 4) for x in c] == [1.0, round(0.3 / 0.7, 4), 0.0]
    res.mode = "literal-fallback"
    assert candidates_from_listener(obs, res, k=1)[0].features[F_PARSE_FAILED] == 1


def test_rerank_agent_hands_over_the_best_candidate(tmp_path):
    from symbolic_fiser.episode import episode_from_dict
    from symbolic_fiser.language.reranker.agent import RerankAgent, load_default
    from symbolic_fiser.language.reranker.model import DEFAULT_CONFIG, param_shapes
    from symbolic_fiser.language.reranker import NumpyReranker, Tokenizer
    from symbolic_fiser.language.reranker.data import F_LISTENER_PROB

    tok = Tokenizer.build([])
    params = {k: np.zeros(s, np.float32) for k, s in param_shapes(DEFAULT_CONFIG, len(tok)).items()}
    params["feat_std"][:] = 1
    params["lin_w"][F_LISTENER_PROB] = 1.0  # a hand-set model: score = listener probability
    rr = NumpyReranker(params, tok.vocab, DEFAULT_CONFIG)
    obs = episode_from_dict(episode_dict()).observation
    from symbolic_fiser.language.reranker.data import candidates_for
    agent = RerankAgent(lambda o: candidates_for(o, ["book#1", "book#0"], listener_prob={"book#0": .8, "book#1": .2}), rr,
                        margin=0.0)
    d = agent.act(obs)
    assert d.target == "book#0" and d.info["reranker"]["changed"] is True
    assert d.actions[-1] == "give book 0 to human" and "open cabinet" in d.actions
    gated = RerankAgent(agent.candidate_fn, rr, margin=0.99).act(obs)  # softmax(.2, .8): the gap is small
    assert gated.target == "book#1" and gated.info["reranker"]["changed"] is False
    assert RerankAgent(lambda o: [], rr).act(obs).target is None
    with pytest.raises(FileNotFoundError, match="train-reranker"):
        load_default(tmp_path / "missing.npz")


def test_fiser_candidates_on_a_shipped_demo_episode():
    from pathlib import Path
    import symbolic_fiser
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.language.reranker.data import F_LISTENER_PROB, F_P_USEFUL, F_PLAN_LENGTH
    from symbolic_fiser.language.reranker.fiser_candidates import FiserCandidates

    path = sorted((Path(symbolic_fiser.__file__).parent / "demo" / "episodes").glob("*.json"))[0]
    ep = load_episode(path)
    fc = FiserCandidates(k=5)
    cands = fc(ep.observation)
    assert 1 <= len(cands) <= 5
    useful = fc.useful(ep.observation)
    assert fc.useful(ep.observation) is useful  # cached for the same episode (paraphrases reuse it)
    from symbolic_fiser.agents.fiser import FiserAgent
    assert cands[0].name == FiserAgent().act(ep.observation).target  # fiser's own choice comes first
    assert cands[0].features[12] == 1 and all(c.features[12] == 0 for c in cands[1:])  # listener_top
    f = np.stack([c.features for c in cands])
    assert (np.diff(f[1:, F_LISTENER_PROB]) <= 1e-12).all()  # the rest in the listener's order
    assert (f[:, F_PLAN_LENGTH] >= 4).all() and ((0 <= f[:, F_P_USEFUL]) & (f[:, F_P_USEFUL] <= 1)).all()
