"""The human's answers to questions (symbolic_fiser.game.answers): every kind, on hand-made meanings and on real
dev `_meaning`s. The expected texts of the dev cases were checked against the benchmark's own environment
(its `HMTJerichoEnv`, 124 dev episodes × 18 questions, after its text cleaning: all equal)."""
import pytest

from symbolic_fiser.game.answers import (CLEARLY, COLOR, PLACE, QUESTIONS, SIZE, STATE_QUESTION_KEYS, TYPE, WHERE,
                                         answer, describe, display_name, is_question, question_cost,
                                         state_question)

from conftest import DEV, needs_dev
from language_world import kitchen


@pytest.fixture(scope="module")
def world():
    return kitchen()


def test_questions_and_costs():
    assert QUESTIONS[CLEARLY] == 30
    assert all(c == 10 for q, c in QUESTIONS.items() if q != CLEARLY)
    assert len(QUESTIONS) == 6 + len(STATE_QUESTION_KEYS)
    assert all(is_question(q) for q in QUESTIONS)
    assert not is_question("give book 0 to human") and not is_question("look")
    assert is_question("Question: anything") and question_cost("question: what") == 10
    assert question_cost("question: CAN YOU SAY IT CLEARLY please") == 30


def test_type_subclass_class_none(world):
    assert answer(TYPE, {"inside": "box#0", "type": "book"}, world) == "I mean the book."
    assert answer(TYPE, {"subclass": "paper_product"}, world) == "I just want a paper_product."
    assert answer(TYPE, {"class": "FOOD", "cooked": True}, world) == "I just want a food."
    assert answer(TYPE, {"ontop": "table"}, world) == "Not any specific type."
    # the most specific level answers
    assert answer(TYPE, {"class": "THING", "subclass": "paper_product", "type": "book"}, world) == "I mean the book."


def test_colour_and_size(world):
    assert answer(COLOR, {"color": "red", "type": "box"}, world) == "The red one."
    assert answer(COLOR, {"type": "box"}, world) == "Not any specific color."
    assert answer(SIZE, {"size": "small", "subclass": "box"}, world) == "The small one."
    assert answer(SIZE, {"color": "red"}, world) == "Not any specific size."


def test_position(world):
    # a receptacle is named as the texts name it: size and colour first, "type (type#k)" when not unique
    assert answer(WHERE, {"inside": "box#0", "type": "book"}, world) == "Inside the large red box (box#0)."
    assert answer(WHERE, {"ontop": "tray#0"}, world) == "On top of the small green tray."  # the only tray
    assert answer(WHERE, {"inside": "cabinet"}, world) == "Inside the cabinet."
    assert answer(WHERE, {"ontop": "table", "type": "book"}, world) == "On top of the table."
    assert answer(WHERE, {"type": "book"}, world) == "Not any specific position."


@pytest.mark.parametrize("state", STATE_QUESTION_KEYS)
def test_state_questions(world, state):
    q = state_question(state)
    assert answer(q, {state: True, "type": "book"}, world) == f"Yes, I mean the {state} one."
    assert answer(q, {state: False}, world) == f"No, I mean the not {state} one."
    assert answer(q, {"type": "book"}, world) == "I don't care."


def test_state_question_benchmark_quirk(world):
    # the benchmark reads the state as the fifth word: the help text's wording has "a" there
    assert answer("question: do you want a dusty one", {"dusty": True}, world) == "I cannot understand."
    assert answer("question:do you want a stained one", {"stained": True}, world) == "I cannot understand."
    assert answer("question:do you want a", {"dusty": True}, world) == "I cannot understand."


def test_say_it_clearly(world):
    m = {"inside": "box#0", "dusty": True, "soaked": False, "type": "book"}
    assert answer(CLEARLY, m, world) == "I mean the dusty, not soaked book in the large red box (box#0)."
    m = {"ontop": "table", "cooked": False, "frozen": True, "stained": False, "subclass": "fruit"}
    assert answer(CLEARLY, m, world) == "I mean the uncooked, frozen, clean fruit on the table."
    assert answer(CLEARLY, {"open": False, "size": "large", "class": "RECEPTACLE"}, world) == \
        "I mean the closed, large RECEPTACLE."
    # the benchmark's wording of toggled, kept: True reads toggled-off
    assert describe({"toggled": True, "type": "lamp"}, world) == "the toggled-off lamp"
    assert describe({"toggled": False}, world) == "the toggled-on one"
    assert answer(CLEARLY, {}, world) == "I mean the one."


def test_place_and_unknown(world):
    assert answer(PLACE, {"type": "book"}, world) == "I cannot understand."
    assert answer(PLACE, ["move_to", {"type": "book"}, "box#1"], world) == "Put it at the small blue box (box#1)."
    assert answer("question: what is the meaning of life", {"type": "book"}, world) == "I cannot understand."
    # the full `_meaning` triple is read as its dict for a bring-me task
    assert answer(TYPE, ["bring_me", {"type": "book"}, None], world) == "I mean the book."


def test_display_name(world):
    assert display_name("book#0", world) == "book (book#0)"
    assert display_name("knife#0", world) == "knife"
    assert display_name("table", world) == "table"
    assert display_name("paper_product", world) == "paper_product"


DEV_CASES = [  # (file, question, answer): checked in the benchmark's environment
    ("task-bring_me-2-10011-3.json", CLEARLY, "I mean the paper_product in the large red package (package#1)."),
    ("task-bring_me-2-10011-3.json", TYPE, "I just want a paper_product."),
    ("task-bring_me-2-10011-3.json", WHERE, "Inside the large red package (package#1)."),
    ("task-bring_me-33-10003-2.json", CLEARLY, "I mean the dusty, red, small box."),
    ("task-bring_me-33-10003-2.json", COLOR, "The red one."),
    ("task-bring_me-33-10003-2.json", SIZE, "The small one."),
    ("task-bring_me-33-10003-2.json", WHERE, "Not any specific position."),
    ("task-bring_me-33-10003-2.json", state_question("dusty"), "Yes, I mean the dusty one."),
    ("task-bring_me-56-12-2.json", CLEARLY, "I mean the cooked, unfrozen soup in the microwave."),
    ("task-bring_me-56-12-2.json", state_question("frozen"), "No, I mean the not frozen one."),
    ("task-bring_me-56-12-2.json", state_question("open"), "I don't care."),
    ("task-bring_me-24-0-3.json", TYPE, "I just want a tool."),
    ("task-bring_me-24-0-3.json", CLEARLY, "I mean the TOOL in the dishwasher."),
    ("task-bring_me-63-4-1.json", TYPE, "Not any specific type."),
    ("task-bring_me-63-4-1.json", WHERE, "On top of the small tray (tray#0)."),
    ("task-bring_me-35-10006-1.json", CLEARLY, "I mean the open, large one on the table."),
    ("task-bring_me-2-0-2.json", TYPE, "I mean the notebook."),
    ("task-bring_me-2-0-2.json", COLOR, "Not any specific color."),
    ("task-bring_me-2-0-2.json", PLACE, "I cannot understand."),
]


@needs_dev
@pytest.mark.parametrize("name,question,expected", DEV_CASES)
def test_dev_meanings(name, question, expected):
    from symbolic_fiser.episode import load_episode
    ep = load_episode(DEV / name)
    assert answer(question, ep.truth.meaning[1], ep.observation.world) == expected
    assert answer(question, ep.truth.meaning, ep.observation.world) == expected
