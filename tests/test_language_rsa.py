import itertools
import math

import numpy as np
import pytest
from language_world import kitchen

from symbolic_fiser.language import (MeaningSpace, Pragmatics, Utterance, UtteranceSet, listen, meaning_prior,
                                     parse_sentence, rsa_listener, rsa_speaker, rsa_tables, speaker)

W = kitchen()
E2 = math.exp(2)


# -- a case small enough to check by hand -------------------------------------------------------------------
# Two objects: m1 = "the red one" (only object a), m2 = "the blue one" (only b)... said abstractly:
# meanings m1, m2 with prior (0.5, 0.5); utterances u0 = "that" (true of both, cost −1) and u1 (true of m1
# only, cost 0). truth[m, u]:
TRUTH = np.array([[1, 1], [1, 0]], dtype=bool)
COSTS = np.array([-1.0, 0.0])
PRIOR = np.array([0.5, 0.5])


def test_rsa_by_hand_depth_1():
    t = rsa_tables(PRIOR, TRUTH, COSTS, alpha=2.0, depth=1)
    # L0(m | u) ∝ P(m)·[u ⊨ m]: "that" → (1/2, 1/2); u1 → (1, 0)
    assert np.allclose(t.literal, [[0.5, 1.0], [0.5, 0.0]])
    # S1(u | m) ∝ L0(m|u)^2 · e^{−2·cost}: m1: (0.25·e², 1) → (0.648786, 0.351214); m2: (0.25·e², 0) → (1, 0)
    s = 0.25 * E2 / (0.25 * E2 + 1)
    assert np.isclose(s, 0.648786, atol=1e-6)
    assert np.allclose(t.speaker, [[s, 1 - s], [1.0, 0.0]])
    # L1(m | "that") ∝ (0.5·0.648786, 0.5·1) → (0.393493, 0.606507): "that" now suggests m2
    assert np.allclose(t.pragmatic[:, 0], [0.393493, 0.606507], atol=1e-6)
    assert np.allclose(t.pragmatic[:, 1], [1.0, 0.0])


def test_rsa_by_hand_depth_2():
    # S2(u0 | m1) ∝ L1(m1|u0)^2·e² vs L1(m1|u1)^2·1 = 0.154837·e² = 1.144108 vs 1 → 0.533605
    # L2(m1 | u0) = 0.533605 / (0.533605 + 1) = 0.347942
    L = rsa_listener(PRIOR, TRUTH, COSTS, alpha=2.0, depth=2)
    S = rsa_speaker(PRIOR, TRUTH, COSTS, alpha=2.0, depth=2)
    assert np.isclose(S[0, 0], 0.533605, atol=1e-6)
    assert np.isclose(L[0, 0], 0.347942, atol=1e-6)
    assert np.allclose(L.sum(axis=0), 1) and np.allclose(S.sum(axis=1), 1)


def test_rsa_depth_0_is_literal():
    t = rsa_tables(PRIOR, TRUTH, COSTS, depth=0)
    assert np.allclose(t.literal, t.pragmatic)
    assert np.allclose(t.speaker, [[0.5, 0.5], [1, 0]])  # the truth row, normalised for sampling


def test_rsa_zero_prior_and_deep_recursion_stay_finite():
    truth = np.array([[1, 1, 0], [1, 0, 1], [1, 1, 1]], dtype=bool)
    t = rsa_tables(np.array([0.7, 0.3, 0.0]), truth, np.array([-1.0, 2.0, 3.0]), depth=50)
    assert np.isfinite(t.pragmatic).all() and np.isfinite(t.speaker).all()
    assert np.all(t.pragmatic[2] == 0)


# -- utterances, costs, truth -------------------------------------------------------------------------------
def test_utterance_set_relaxations_costs_truth():
    space = MeaningSpace(W)
    m = space.index({"type": "book", "inside": "box#0", "dusty": True})
    us = UtteranceSet(space, np.array([m]))
    got = {frozenset(us.utterance(i).to_dict().items()): us.costs[i] for i in range(len(us))}
    # category ∈ {none, THING, paper_product, book} × any subset of {inside box#0, dusty}: 16 utterances
    assert len(got) == 16
    assert got[frozenset()] == -1  # "that"
    assert got[frozenset({("type", "book")})] == 2
    assert got[frozenset({("subclass", "paper_product"), ("dusty", True)})] == 2
    assert got[frozenset({("class", "THING"), ("inside", "box#0"), ("dusty", True)})] == 2
    assert got[frozenset({("type", "book"), ("inside", "box#0"), ("dusty", True)})] == 4
    assert us.truth.all()  # every relaxation is true of the meaning it came from
    # truth against other meanings: hierarchy-aware implication
    ms = [space.index(d) for d in ({"type": "book"}, {"subclass": "paper_product"}, {"class": "THING"},
                                   {"type": "apple"})]
    us2 = UtteranceSet(space, np.array(ms))
    u_sub = us2.index(Utterance("paper_product", "subclass"))
    assert list(us2.truth[:, u_sub]) == [True, True, False, False]  # a class does not imply a subclass
    u_cls = us2.index(Utterance("THING", "class"))
    assert list(us2.truth[:, u_cls]) == [True, True, True, False]


# -- a brute-force reference, written straight from the spec's definitions ----------------------------------
def _reference_listen(world, rewards, said: dict, alpha=2.0, depth=10, joint=False):
    objs = {o.name: o for o in world}

    def obj_dict(o):
        d = {"class": o.cls, "subclass": o.subclass, "type": o.type, **dict(o.states)}
        if o.relation:
            d[o.relation] = o.container
        return d

    def match(o, m):
        d = obj_dict(o)
        return all(k in d and d[k] == v for k, v in m.items())

    meanings = []
    for o in objs.values():
        if o.is_location:
            continue
        d = obj_dict(o)
        rest = ([o.relation] if o.relation else []) + list(o.states)
        for cat in (None, "class", "subclass", "type"):
            for r in range(len(rest) + 1):
                for sub in itertools.combinations(rest, r):
                    m = {k: d[k] for k in sub}
                    if cat:
                        m[cat] = d[cat]
                    if m not in meanings:
                        meanings.append(m)
    probs = []
    for m in meanings:
        hits = [n for n, o in objs.items() if match(o, m)]
        if any(n not in rewards for n in hits):
            probs.append(0.0)
            continue
        mean = sum(rewards[n] for n in hits) / len(hits)
        probs.append(math.exp(3.0 * (mean - 0.5 * (len(m) - 1))))
    p = np.array(probs) / sum(probs)
    p[p < 1e-3] = 0
    p /= p.sum()
    kept = [m for m, q in zip(meanings, p) if q > 0]
    pk = p[p > 0]
    anc = {}
    for o in objs.values():
        anc[("type", o.type)] = [("subclass", o.subclass), ("class", o.cls)]
        anc[("subclass", o.subclass)] = [("class", o.cls)]

    def relax(m):
        cat = [(k, v) for k, v in m.items() if k in ("class", "subclass", "type")]
        rest = [(k, v) for k, v in m.items() if k not in ("class", "subclass", "type")]
        cats = [None] + (cat + anc.get(cat[0], []) if cat else [])
        for c in cats:
            for r in range(len(rest) + 1):
                for sub in itertools.combinations(rest, r):
                    yield dict(sub + ((c,) if c else ()))

    utts = []
    for m in kept:
        for u in relax(m):
            if u not in utts:
                utts.append(u)

    def implied(m):
        out = set(m.items())
        for k, v in m.items():
            out |= set(anc.get((k, v), []))
        return out

    T = np.array([[set(u.items()) <= implied(m) for u in utts] for m in kept], dtype=float)
    cost = np.array([(len(u) - 1) + (2 if "type" in u else 1 if "subclass" in u else 0) for u in utts])
    S = T
    for _ in range(depth):
        L = pk[:, None] * S
        L = L / L.sum(axis=0)
        with np.errstate(divide="ignore"):
            S = np.exp(alpha * (np.log(L) - cost)).T
        S = (S / S.sum(axis=0)).T
    if joint:  # P(m | g) · S_depth(u | m), unnormalised; by meaning content
        if said not in utts:
            return {}
        u = utts.index(said)
        return {frozenset(m.items()): pk[i] * S[i, u] for i, m in enumerate(kept)}
    L = pk[:, None] * S
    L = L / L.sum(axis=0)
    u = utts.index(said)
    post = L[:, u]
    names = [o.name for o in world if not o.is_location]
    return {n: sum(q for m, q in zip(kept, post) if match(objs[n], m)) for n in names}


@pytest.mark.parametrize("sentence, rewards", [
    ("Give me that.", {"book#0": 1.0, "book#1": 0.6, "box#0": 0.2}),
    ("Give me the book.", {"book#0": 1.0, "book#1": 0.6, "box#0": 0.2}),
    ("Give me the clean one.", {"book#1": 1.0, "box#1": 0.5, "tray#0": 0.8, "apple#0": 0.3}),
    ("Give me the food.", {"apple#0": 1.0, "carrot#0": 0.9, "knife#0": 0.7}),
])
def test_listen_equals_brute_force_reference(sentence, rewards):
    res = listen(sentence, W, [(1.0, rewards)])
    said = parse_sentence(sentence, W).to_dict()
    ref = _reference_listen(W, rewards, said)
    assert res.mode == "pragmatic"
    for n, prob in zip(res.names, res.pragmatic):
        assert np.isclose(prob, ref[n], atol=1e-9), (n, prob, ref[n])


def test_listen_mixture_and_result():
    ga = {"book#0": 1.0, "book#1": 1.0}
    gb = {"apple#0": 1.0}
    res = listen("Give me that.", W, [(0.9, ga), (0.1, gb), (0.0, {"lamp#0": 1.0})])
    d = dict(zip(res.names, res.prior))
    assert d["book#0"] > d["apple#0"] > 0
    assert d["lamp#0"] == 0  # a goal with weight 0 is left out
    assert res.best() in ("book#0", "book#1")
    assert res.table(3)[0]["object"] in ("book#0", "book#1")
    import json
    json.dumps(res.to_info())
    # the prior is the mixture of the per-goal priors
    space = MeaningSpace(W, generators=["book#0", "book#1", "apple#0"])
    mix = 0.9 * meaning_prior(space, ga) + 0.1 * meaning_prior(space, gb)
    obj = space.extension.T @ mix
    assert np.allclose([d[n] for n in space.names], obj)


def test_listen_falls_back_when_said_utterance_not_enumerated():
    res = listen("Give me the lamp.", W, [(1.0, {"book#0": 1.0, "book#1": 0.5})])
    assert res.mode == "literal-fallback" and res.utterance_index is None
    assert res.best() == "lamp#0"  # the words alone
    res = listen("Give me the cooked fruit.", W, [(1.0, {"book#0": 1.0})])
    assert res.mode == "no-referent" and res.best() is None


def test_listen_readings_of_clean_and_box():
    res = listen("Give me the clean one.", W, [(1.0, {"book#1": 1.0, "box#1": 0.5})])
    assert res.mode == "pragmatic" and len(res.utterance_indices) == 1  # stained=False is not enumerated
    res = listen("Give me the box.", W, [(1.0, {"box#0": 1.0, "box#1": 1.0})])
    assert res.mode == "pragmatic" and len(res.utterance_indices) == 2  # subclass and type readings


def test_speaker_samples_from_s_depth():
    rewards = {"book#0": 1.0, "book#1": 0.6, "box#0": 0.2}
    space = MeaningSpace(W, generators=rewards)
    prior = meaning_prior(space, rewards)
    prag = Pragmatics(space, prior)
    m = space.index({"type": "book", "inside": "box#0"})
    assert prior[m] > 0
    dist = prag.speaker_distribution(m)
    assert np.isclose(dist.sum(), 1)
    rng = np.random.default_rng(0)
    draws = [speaker(prag, m, rng) for _ in range(400)]
    best = prag.utterances.utterance(int(np.argmax(dist)))
    freq = sum(d == best for d in draws) / len(draws)
    assert abs(freq - dist.max()) < 0.08
    for d in draws:  # the speaker only says true things
        assert {"book#0"} & set(_A(d))


def _A(u):
    from symbolic_fiser.language import literal_objects
    return literal_objects(u, W)


def test_listen_observation_and_posterior_adapter():
    from symbolic_fiser.episode import Observation
    from symbolic_fiser.language import listen_observation, mixture_from_posterior

    class Posterior:  # the shape plan recognition will give
        goals = ["g1", "g2"]
        probs = np.array([0.75, 0.25])

        def rewards(self, g):
            return {"g1": {"book#0": 1.0, "book#1": 0.5}, "g2": {"apple#0": 1.0}}[g]

    assert mixture_from_posterior(Posterior()) == [(0.75, {"book#0": 1.0, "book#1": 0.5}), (0.25, {"apple#0": 1.0})]
    obs = Observation("hand-made", W, (), "Please give me the dusty one.")
    res = listen_observation(obs, Posterior())
    assert res.sentence_error is None and res.best() == "book#0"
    bad = Observation("hand-made", W, (), "Please give me the flux capacitor.")
    res = listen_observation(bad, Posterior())
    assert "flux" in res.sentence_error and res.utterance.is_that and res.best() in ("book#0", "book#1")
    assert res.to_info()["sentence_error"] == res.sentence_error


def test_per_goal_speakers_one_goal_equals_mixture():
    rewards = {"book#0": 1.0, "book#1": 0.6, "box#0": 0.2}
    a = listen("Give me that.", W, [(1.0, rewards)])
    b = listen("Give me that.", W, [(1.0, rewards)], speakers="per-goal")
    assert np.allclose(a.pragmatic, b.pragmatic) and np.allclose(b.goal_posterior, [1.0])


def test_per_goal_speakers_equal_brute_force():
    goals = [(0.6, {"book#0": 1.0, "book#1": 0.6, "box#0": 0.2}), (0.3, {"apple#0": 1.0, "carrot#0": 0.4}),
             (0.1, {"lamp#0": 1.0})]
    for sentence in ("Give me that.", "Give me the book.", "Give me the food."):
        said = parse_sentence(sentence, W).to_dict()
        joint, evidence = {}, []
        for w, r in goals:
            part = _reference_listen(W, r, said, joint=True)
            evidence.append(w * sum(part.values()))
            for m, v in part.items():
                joint[m] = joint.get(m, 0.0) + w * v
        total = sum(joint.values())
        objs = {o.name: o for o in W}
        expect = {n: sum(v for m, v in joint.items() if _A(Utterance.from_dict(dict(m))).count(n)) / total
                  for n in objs if not objs[n].is_location}
        res = listen(sentence, W, goals, speakers="per-goal")
        for n, p in zip(res.names, res.pragmatic):
            assert np.isclose(p, expect[n], atol=1e-9), (sentence, n, p, expect[n])
        assert np.allclose(res.goal_posterior, np.array(evidence) / sum(evidence))


def test_speak_end_to_end():
    from symbolic_fiser.language import speak
    rewards = {"book#0": 1.0, "book#1": 0.6, "box#0": 0.2}
    a = speak(W, rewards, np.random.default_rng(3))
    b = speak(W, rewards, np.random.default_rng(3))
    assert a == b  # reproducible from the seed
    seen = set()
    for seed in range(40):
        sp = speak(W, rewards, np.random.default_rng(seed))
        assert set(sp.meant) <= set(rewards) and set(sp.meant) <= set(sp.in_utterance)
        assert parse_sentence(sp.text, W).to_dict() == sp.utterance.to_dict() or \
            sp.utterance.to_dict() in [r.to_dict() for r in parse_sentence(sp.text, W).readings()]
        assert 1 <= sp.level <= 4
        seen.add(sp.level)
    assert len(seen) >= 2
    assert speak(W, {"lamp#0": 1.0, "knife#0": 1.0}, np.random.default_rng(0)) is not None
    assert speak(W, {}, np.random.default_rng(0)) is None


def test_more_states_than_the_benchmark_has():
    from symbolic_fiser.world import world_from_dict
    w = world_from_dict({
        "floor": {"class": "LOCATION", "subclass": "ontop", "type": "floor", "ability": [], "states": {}},
        "box#0": {"class": "RECEPTACLE", "subclass": "box", "type": "box", "ability": ["has-inside"],
                  "ontop": "floor", "states": {"open": True, "dusty": False, "color": "red", "size": "large",
                                               "soaked": True}},
        "box#1": {"class": "RECEPTACLE", "subclass": "box", "type": "box", "ability": ["has-inside"],
                  "ontop": "floor", "states": {"open": True, "dusty": True, "color": "red", "size": "large",
                                               "soaked": False}},
    })
    space = MeaningSpace(w)
    assert space.index({"open": True, "dusty": False, "color": "red", "size": "large", "soaked": True,
                        "type": "box", "ontop": "floor"}) is not None
    res = listen("Give me the clean, not soaked box.", w, [(1.0, {"box#0": 1.0, "box#1": 1.0})])
    assert res.mode == "no-referent"  # no object is clean and not soaked
    res = listen("Give me the soaked one.", w, [(1.0, {"box#0": 1.0, "box#1": 1.0})])
    assert res.mode == "pragmatic" and res.best() == "box#0"


@pytest.mark.parametrize("depth", [0, 1, 2, 10])
def test_sparse_and_dense_recursions_agree(depth):
    rng = np.random.default_rng(depth)
    M, U = 60, 90
    truth = rng.random((M, U)) < 0.08
    truth[:, 0] = True  # "that"
    prior = rng.random(M) * (rng.random(M) < 0.8)
    prior /= prior.sum()
    costs = rng.integers(-1, 5, U).astype(float)
    d = rsa_tables(prior, truth, costs, depth=depth, method="dense")
    s = rsa_tables(prior, truth, costs, depth=depth, method="sparse")
    assert np.allclose(d.speaker, s.speaker, atol=1e-12)
    assert np.allclose(d.pragmatic, s.pragmatic, atol=1e-12)
    cols = [0, 5]
    assert np.allclose(d.listener_at(cols), s.listener_at(cols), atol=1e-12)
    assert np.allclose(s.speaker_columns(cols), d.speaker[:, cols].sum(axis=1))


@pytest.mark.parametrize("mixture", [[], [(0.0, {"book#0": 1.0})], [(1.0, {"nonexistent#3": 1.0})], [(1.0, {})]])
def test_listen_without_usable_context_reads_the_words(mixture):
    res = listen("Give me the book.", W, mixture)
    assert res.mode == "literal-fallback" and res.n_meanings == 0
    assert set(res.top()) == {"book#0", "book#1"}  # uniform over A(u)
