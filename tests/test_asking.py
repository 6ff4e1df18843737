"""The asking robot's rule on tiny hand-made belief tables (symbolic_fiser.agents.asking)."""
import numpy as np
import pytest

from symbolic_fiser.agents.asking.belief import Belief, MeaningTable, answer_key, clean
from symbolic_fiser.agents.asking.value import act_values, evaluate
from symbolic_fiser.game.answers import CLEARLY, TYPE, WHERE, answer

from language_world import kitchen


@pytest.fixture(scope="module")
def world():
    return kitchen()


NAMES = ("book#0", "book#1", "apple#0", "carrot#0", "lamp#0", "sponge#0", "knife#0", "tray#0")
MEANINGS = {
    "book": {"type": "book"},  # book#0, book#1
    "book-in-box": {"inside": "box#0", "type": "book"},  # book#0
    "apple": {"type": "apple"},
    "carrot": {"type": "carrot"},
    "lamp": {"type": "lamp"},
    "sponge": {"type": "sponge"},
    "knife": {"type": "knife"},
    "tray": {"type": "tray"},
}
EXT = {"book": ("book#0", "book#1"), "book-in-box": ("book#0",), "apple": ("apple#0",),
       "carrot": ("carrot#0",), "lamp": ("lamp#0",), "sponge": ("sponge#0",), "knife": ("knife#0",),
       "tray": ("tray#0",)}


def belief(world, weights: dict) -> Belief:
    keys = list(weights)
    ext = np.array([[n in EXT[k] for n in NAMES] for k in keys], dtype=bool)
    table = MeaningTable(NAMES, ext, [MEANINGS[k] for k in keys], world)
    w = np.array([weights[k] for k in keys], dtype=np.float64)
    return Belief(table, w / w.sum())


def lengths(first=4.0, nxt=4.0):
    return np.full(len(NAMES), first), np.full(len(NAMES), nxt)


def test_act_value_by_hand():
    # two disjoint meanings, 0.6 / 0.4; the first try from where the robot stands, the second from the human
    W = np.array([[0.6, 0.4]])
    E = np.array([[True, False], [False, True]])
    first, nxt = np.array([4.0, 5.0]), np.array([4.0, 4.0])
    v, pick = act_values(W, E, first, nxt, np.array([40]))
    # try object 0 (0.6/4 > 0.4/5): -4 + 60, then with 0.4: -4 + 40
    assert pick[0] == 0 and v[0] == pytest.approx(-4 + 60 - 0.4 * 4 + 40)
    # only one try fits the steps left: no retry
    v, _ = act_values(W, E, first, nxt, np.array([6]))
    assert v[0] == pytest.approx(-4 + 60)
    # nothing fits: stop (value 0, no object)
    v, pick = act_values(W, E, first, nxt, np.array([3]))
    assert v[0] == 0 and pick[0] == -1
    # a try not worth its steps is not made: p = 0.02 for 4 steps
    v, pick = act_values(np.array([[0.02, 0.98]]), np.array([[True], [False]]), np.array([4.0]),
                         np.array([4.0]), np.array([40]))
    assert v[0] == 0 and pick[0] == -1


def test_asks_when_an_answer_splits_a_50_50_choice_and_one_try_is_left(world):
    b = belief(world, {"apple": 0.5, "carrot": 0.5})
    first, nxt = lengths()
    v = evaluate(b, first, nxt, budget=6)  # a question and one hand-over fit, not two hand-overs
    assert v.act == pytest.approx(50 - 4)
    assert v.questions[TYPE] == pytest.approx(-10 + 100 - 4)
    assert v.questions[CLEARLY] == pytest.approx(-30 + 100 - 4)
    assert v.choice == TYPE  # the cheaper of the two that settle it
    assert WHERE in v.uninformative  # neither meaning says where: one answer, "Not any specific position."


def test_retrying_beats_asking_a_50_50_choice(world):
    # with steps enough for a second try, a wrong hand-over costs 4 steps and a question 10: act
    b = belief(world, {"apple": 0.5, "carrot": 0.5})
    first, nxt = lengths()
    v = evaluate(b, first, nxt, budget=40)
    assert v.act == pytest.approx(-4 + 50 - 0.5 * 4 + 50)
    assert v.choice is None and v.questions[TYPE] < v.act


def test_asks_when_many_meanings_are_equally_likely(world):
    keys = ["apple", "carrot", "lamp", "sponge", "knife", "tray"]
    b = belief(world, {k: 1.0 for k in keys})
    first, nxt = lengths(6.0, 6.0)
    v = evaluate(b, first, nxt, budget=40)
    # acting: tries 1..6 each 6 steps, expected 3.5 tries
    assert v.act == pytest.approx(100 - 6 * 3.5)
    assert v.questions[TYPE] == pytest.approx(-10 + 100 - 6)
    assert v.choice == TYPE


def test_does_not_ask_when_sure(world):
    b = belief(world, {"apple": 1.0})
    first, nxt = lengths()
    v = evaluate(b, first, nxt, budget=40)
    assert v.choice is None and v.questions == {} and TYPE in v.uninformative
    assert v.act == pytest.approx(96) and b.table.names[v.first] == "apple#0"


def test_the_answer_filters_the_meanings(world):
    b = belief(world, {"book": 0.5, "book-in-box": 0.3, "apple": 0.2})
    heard = clean(answer(TYPE, {"type": "book"}, world))
    after = b.hear(TYPE, heard)
    assert after.weights.tolist() == pytest.approx([0.5 / 0.8, 0.3 / 0.8, 0.0])
    where = clean(answer(WHERE, {"inside": "box#0"}, world))  # "Inside the large red box (box 0)."
    assert where == "Inside the large red box (box 0)."
    assert after.hear(WHERE, where).weights.tolist() == pytest.approx([0, 1, 0])
    # "say it clearly" lists states in the human's own order: compared as words
    assert answer_key(CLEARLY, "I mean the red large box.") == answer_key(CLEARLY, "I mean the large, red box.")
    # an answer no meaning gives empties the belief (the agent then falls back)
    assert b.hear(TYPE, "I mean the pencil.").empty


def test_a_wrong_hand_over_removes_the_meanings_holding_the_object(world):
    b = belief(world, {"book": 0.5, "book-in-box": 0.3, "apple": 0.2})
    after = b.handed_wrong("book#1")  # only {type: book} holds book#1
    assert after.weights.tolist() == pytest.approx([0, 0.3 / 0.5, 0.2 / 0.5])
    assert after.wrong == ("book#1",)
    after = after.handed_wrong("book#0")
    assert after.weights.tolist() == pytest.approx([0, 0, 1])
    probs = after.object_probs()
    assert probs[NAMES.index("apple#0")] == pytest.approx(1.0) and probs[NAMES.index("book#0")] == 0


def test_the_question_after_a_wrong_hand_over_is_weighed_again(world):
    # after the robot handed over the lamp wrongly, six meanings remain equally likely: it asks
    keys = ["apple", "carrot", "lamp", "sponge", "knife", "tray", "book"]
    b = belief(world, {k: 1.0 for k in keys}).handed_wrong("lamp#0")
    first, nxt = lengths(6.0, 6.0)
    v = evaluate(b, first, nxt, budget=34)
    assert v.choice == TYPE


def test_listener_belief_descriptions_match_their_extensions(world):
    from symbolic_fiser.agents.asking.belief import listener_belief
    from symbolic_fiser.language.listener import listen
    from symbolic_fiser.language.semantics import literal_objects
    from symbolic_fiser.language.utterance import Utterance
    rewards = {"book#0": 1.0, "book#1": 1.0, "apple#0": 0.5}
    result = listen("Hand me that.", world, [(1.0, rewards)], speakers="per-goal")
    assert result.space is not None and len(result.space) == len(result.meaning_weights)
    b = listener_belief(result, world)
    assert b is not None and b.weights.sum() == pytest.approx(1.0)
    for m, row in zip(b.table.meanings, b.table.extension):
        held = {n for n, x in zip(b.table.names, row) if x}
        assert held == set(literal_objects(Utterance.from_dict(m), world)) & set(b.table.names)
    # the answers are the benchmark's for each description
    q = TYPE
    for i, m in enumerate(b.table.meanings):
        assert b.table.texts[q][b.table.codes[q][i]] == clean(answer(q, m, world))


def test_fallback_meanings_fit_the_sentence_through_the_taxonomy(world):
    from symbolic_fiser.agents.asking.belief import fallback_table
    table = fallback_table(world, [{"class": "TOOL", "inside": "cabinet"}])
    meanings = table.meanings
    assert {"type": "lamp"} in meanings and {"inside": "cabinet", "type": "knife"} in meanings
    assert {"class": "TOOL"} not in meanings  # the sponge on the countertop is a tool too
    assert not any(m.get("type") == "carrot" for m in meanings)
    assert set(table.names) == {"lamp#0", "knife#0"}


def test_one_meaning_rows_are_valued_as_the_greedy_order_values_them():
    from symbolic_fiser.agents.asking.value import _act_dense
    rng = np.random.default_rng(3)
    for _ in range(20):
        M, N = 6, 5
        E = rng.random((M, N)) < 0.4
        W = np.where(rng.random((12, M)) < 0.3, rng.random((12, M)), 0.0)
        W[:6] = 0.0
        W[np.arange(6), rng.integers(0, M, 6)] = 0.7  # six rows of one meaning
        first = rng.integers(3, 8, N).astype(float)
        first[rng.random(N) < 0.2] = np.inf
        nxt = rng.integers(3, 6, N).astype(float)
        budget = rng.integers(2, 12, 12).astype(float)
        v, f = act_values(W, E, first, nxt, budget)
        vd, fd = _act_dense(W, E, first, nxt, budget, 100.0)
        assert np.allclose(v, vd) and (f == fd).all()


def test_a_broad_belief_is_searched_one_question_deep(world, monkeypatch):
    import symbolic_fiser.agents.asking.value as V
    keys = ["apple", "carrot", "lamp", "sponge", "knife", "tray", "book", "book-in-box"]
    b = belief(world, {k: 1.0 for k in keys})
    first, nxt = lengths(6.0, 6.0)
    deep = evaluate(b, first, nxt, budget=40)
    monkeypatch.setattr(V, "MAX_NODES", 2)
    shallow = evaluate(b, first, nxt, budget=40)
    assert shallow.choice == deep.choice == TYPE
    assert set(shallow.questions) == set(deep.questions)
    assert all(shallow.questions[q] <= deep.questions[q] + 1e-9 for q in deep.questions)
