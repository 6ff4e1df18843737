"""The reranker's gate: it overrides the symbolic choice only where the symbolic side is unsure."""
import json

import numpy as np
import pytest

from symbolic_fiser.agents.registry import Decision
from symbolic_fiser.episode import episode_from_dict
from symbolic_fiser.language.reranker import NumpyReranker, Tokenizer
from symbolic_fiser.language.reranker.agent import RerankAgent
from symbolic_fiser.language.reranker.data import F_LISTENER_PROB, candidates_for
from symbolic_fiser.language.reranker.gate import Gate, SymbolicConfidence, confidence
from symbolic_fiser.language.reranker.model import DEFAULT_CONFIG, param_shapes

from test_reranker_episodes import episode_dict


def _info(values, goal_posterior=(0.5, 0.5)):
    """A fiser-like Decision.info: the expected-success table and the listener's goal posterior."""
    return {"decision": {"rule": "expected-success",
                         "near_ties": [{"object": n, "value": v, "score": v, "plan_length": 4}
                                       for n, v in values.items()]},
            "listener": {"mode": "pragmatic", "goal_posterior": list(goal_posterior)}}


def _cands(obs, parse_failed=False):
    # fiser's choice book#1 first; the hand-set model below prefers book#0 (higher listener probability)
    return candidates_for(obs, ["book#1", "book#0"], parse_failed=parse_failed,
                          listener_prob={"book#1": 0.2, "book#0": 0.8})


def _model(weight=5.0):
    tok = Tokenizer.build([])
    params = {k: np.zeros(s, np.float32) for k, s in param_shapes(DEFAULT_CONFIG, len(tok)).items()}
    params["feat_std"][:] = 1
    params["lin_w"][F_LISTENER_PROB] = weight  # score = weight x listener probability
    return NumpyReranker(params, tok.vocab, DEFAULT_CONFIG)


class _Proposer:
    """A candidate function with fiser's `propose` interface: candidates + the symbolic decision."""

    def __init__(self, info, parse_failed=False):
        self.info, self.parse_failed = info, parse_failed

    def __call__(self, obs):
        return _cands(obs, self.parse_failed)

    def propose(self, obs):
        return _cands(obs, self.parse_failed), Decision([], "book#1", self.info)


@pytest.fixture(scope="module")
def obs():
    return episode_from_dict(episode_dict()).observation


def test_confidence_reads_the_symbolic_decision(obs):
    c = confidence(_cands(obs), _info({"book#1": 0.9, "book#0": 0.3}, goal_posterior=(0.75, 0.25)))
    assert c.listener_prob == pytest.approx(0.2) and not c.parse_failed
    assert c.expected_success == pytest.approx(0.9) and c.expected_gap == pytest.approx(0.6)
    assert c.goal_top == pytest.approx(0.75)
    assert c.goal_entropy == pytest.approx(-(0.75 * np.log(0.75) + 0.25 * np.log(0.25)))
    bare = confidence(_cands(obs, parse_failed=True))
    assert bare.parse_failed and bare.expected_success is None and bare.goal_top is None
    # fiser's fall-back rule reports listener scores, not values: no expected success then
    assert confidence(_cands(obs), {"decision": {"near_ties": [{"object": "book#1", "score": 0.2}]}}
                      ).expected_success is None
    json.dumps(c.to_info())
    with pytest.raises(ValueError):
        confidence([])


def test_gate_blocks_when_confident_and_allows_when_unsure():
    g = Gate(0.2, (("expected_success", 0.4),), parse_failed_unsure=True)
    sure = SymbolicConfidence(0.2, 0.25, False, expected_success=0.9)
    unsure = SymbolicConfidence(0.2, 0.25, False, expected_success=0.3)
    not_parsed = SymbolicConfidence(0.2, 0.25, True, expected_success=0.9)
    probs = [0.1, 0.9]
    assert g.choose(probs, sure) == (0, "symbolic side confident: expected_success 0.900 >= 0.4")
    pick, why = g.choose(probs, unsure)
    assert pick == 1 and why.startswith("override") and "expected_success 0.300 < 0.4" in why
    assert g.choose(probs, not_parsed)[0] == 1
    assert Gate(0.2, (("expected_success", 0.4),)).choose(probs, not_parsed)[0] == 0  # without parse_failed_unsure
    assert g.choose([0.45, 0.55], unsure)[0] == 0  # lead 0.1 <= margin
    assert g.choose([0.6, 0.4], unsure) == (0, "reranker agrees with the symbolic choice")
    assert Gate(0.2).choose(probs, sure)[0] == 1  # the margin alone ignores confidence
    assert Gate(0.2, {"listener_prob": 0.5}).choose(probs, sure)[0] == 1  # 0.2 < 0.5: unsure by that signal
    assert Gate(0.2, {"listener_prob": 0.1}).choose(probs, sure)[0] == 0
    with pytest.raises(ValueError, match="unknown signal"):
        Gate(0.2, {"colour": 0.5})


def test_rerank_agent_gate_on_fiser_like_candidates(obs):
    rr = _model()
    confident = RerankAgent(_Proposer(_info({"book#1": 0.9, "book#0": 0.1})), rr).act(obs)
    assert confident.target == "book#1"
    info = confident.info["reranker"]
    assert info["changed"] is False and "confident" in info["reason"]
    assert info["symbolic"]["expected_success"] == pytest.approx(0.9)
    assert info["table"][0]["object"] == "book#0"  # the reranker did prefer book#0
    unsure = RerankAgent(_Proposer(_info({"book#1": 0.3, "book#0": 0.25})), rr).act(obs)
    assert unsure.target == "book#0" and unsure.info["reranker"]["changed"] is True
    assert unsure.actions[-1] == "give book 0 to human"
    not_parsed = RerankAgent(_Proposer(_info({"book#1": 0.9}), parse_failed=True), rr).act(obs)
    assert not_parsed.target == "book#0" and "not parsed" in not_parsed.info["reranker"]["reason"]
    # the margin alone (the previous rule) overrides even a confident symbolic choice
    old = RerankAgent(_Proposer(_info({"book#1": 0.9})), rr, below=(), parse_failed_unsure=False).act(obs)
    assert old.target == "book#0"
    # a small lead stays within the margin whatever the confidence
    weak = RerankAgent(_Proposer(_info({"book#1": 0.1})), _model(0.5)).act(obs)
    assert weak.target == "book#1" and "margin" in weak.info["reranker"]["reason"]


def test_fiser_rerank_defaults_are_the_chosen_gate():
    from symbolic_fiser.language.reranker import agent
    assert agent.DEFAULT_MARGIN == 0.2
    assert agent.DEFAULT_BELOW == (("expected_success", 0.4),) and agent.DEFAULT_PARSE_FAILED_UNSURE is True
    a = RerankAgent(lambda o: [], _model())
    assert a.gate == Gate(0.2, (("expected_success", 0.4),), True) and a.margin == 0.2


def test_fiser_reports_the_expected_success_the_gate_reads():
    """The gate reads fiser's Decision.info["decision"]["near_ties"] values: fail if that format changes."""
    from pathlib import Path
    import symbolic_fiser
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.language.reranker.fiser_candidates import FiserCandidates

    path = sorted((Path(symbolic_fiser.__file__).parent / "demo" / "episodes").glob("*.json"))[0]
    obs = load_episode(path).observation
    cands, decision = FiserCandidates(k=5).propose(obs)
    assert cands[0].name == decision.target
    c = confidence(cands, decision.info)
    assert not c.parse_failed and c.expected_success is not None and 0 < c.expected_success <= 1
    assert c.goal_top is not None and 0 < c.goal_top <= 1


def test_fiser_rerank_lenient_reranks_fiser_lenients_candidates():
    from symbolic_fiser.agents.registry import get

    plain, lenient = get("fiser-rerank"), get("fiser-rerank-lenient")
    assert lenient.name == "fiser-rerank-lenient"
    assert lenient.candidate_fn.agent.name == "fiser-lenient" and lenient.candidate_fn.agent.lenient is True
    # fiser-rerank keeps the grammar-only reading path its weights were trained with
    assert plain.candidate_fn.agent.name == "fiser-strict" and plain.candidate_fn.agent.lenient is False


def test_lenient_candidates_parse_failed_flag():
    """A sentence only the fallback reader reads: `parse_failed` is 1 for the v4-compatible candidates (the
    grammar failed) and 0 for the candidates a reranker is trained on with the fallback (it was read)."""
    import dataclasses

    from symbolic_fiser.language.reranker.data import F_PARSE_FAILED
    from symbolic_fiser.language.reranker.fiser_candidates import LenientFiserCandidates, V4LenientCandidates

    from symbolic_fiser.demo import embedded_episodes
    from symbolic_fiser.episode import load_episode

    obs = load_episode(embedded_episodes()[0]).observation
    said = dataclasses.replace(obs, sentence="Could you pass me that one, please?")
    v4, v6 = V4LenientCandidates()(said), LenientFiserCandidates()(said)
    assert [c.name for c in v4] == [c.name for c in v6] and v4
    assert all(c.features[F_PARSE_FAILED] == 1 for c in v4)
    assert all(c.features[F_PARSE_FAILED] == 0 for c in v6)
