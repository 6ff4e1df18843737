import random

import pytest
from conftest import needs_dev
from language_world import kitchen

from symbolic_fiser.language import (CLEAN, SentenceError, Taxonomy, Utterance, literal_objects, parse_sentence,
                                     surface_text)

W = kitchen()


def p(text, world=W):
    return parse_sentence(text, world)


# -- every shape of the surface language ----------------------------------------------------------------------
def test_that_and_openings():
    for opening in ("", "please ", "can you "):
        for verb in ("hand me ", "bring me ", "give me "):
            assert p((opening + verb + "that.").capitalize()) == Utterance()
    assert p("GIVE ME THAT") == Utterance()  # case and the final period are not required


def test_states_each_word():
    expect = {
        "dusty": ("dusty", True), "stained": ("stained", True), "open": ("open", True), "closed": ("open", False),
        "cooked": ("cooked", True), "uncooked": ("cooked", False), "frozen": ("frozen", True),
        "unfrozen": ("frozen", False), "sliced": ("sliced", True), "unsliced": ("sliced", False),
        "soaked": ("soaked", True), "not soaked": ("soaked", False),
        "toggled-off": ("toggled", True), "toggled-on": ("toggled", False),  # as the benchmark writes them
        "red": ("color", "red"), "blue": ("color", "blue"), "green": ("color", "green"),
        "large": ("size", "large"), "small": ("size", "small"),
    }
    for word, kv in expect.items():
        assert p(f"Give me the {word} one.") == Utterance(states=(kv,)), word


def test_clean_is_ambiguous_and_explicit():
    u = p("Hand me the clean one.")
    assert u.states == ((CLEAN, True),) and u.ambiguous
    assert [r.to_dict() for r in u.readings()] == [{"dusty": False}, {"stained": False}]
    assert u.to_dict() == {"dusty": False}  # the only reading a non-location object can have


def test_several_states_commas_canonical_order():
    u = p("Give me the dusty, red, large one.")
    assert u.states == (("dusty", True), ("color", "red"), ("size", "large"))
    assert p("Give me the large, red, dusty one.") == u  # order does not matter to the structure
    assert p("Give me the large red dusty one.") == u  # a missing comma is forgiven
    assert p("Can you give me the closed, large receptacle on the countertop.").to_dict() == \
        {"class": "RECEPTACLE", "ontop": "countertop", "open": False, "size": "large"}


def test_category_levels():
    assert p("Give me the food.") == Utterance("FOOD", "class")
    assert p("Give me the thing.").to_dict() == {"class": "THING"}
    assert p("Give me the tool.").level == "class" and p("Give me the receptacle.").level == "class"
    assert p("Give me the paper_product.") == Utterance("paper_product", "subclass")
    assert p("Give me the illumination_tool.").level == "subclass"
    assert p("Give me the book.") == Utterance("book", "type")
    box = p("Please bring me the box.")  # "box" is a subclass and a type: the cheaper subclass, the other kept
    assert box.to_dict() == {"subclass": "box"} and box.other_levels == ("type",)
    assert {"type": "box"} in [r.to_dict() for r in box.readings()]
    assert p("Give me the uncooked, unfrozen food.").to_dict() == {"class": "FOOD", "cooked": False,
                                                                    "frozen": False}


def test_positions():
    assert p("Give me the one in the cabinet.").to_dict() == {"inside": "cabinet"}
    assert p("Give me the one on the table.").to_dict() == {"ontop": "table"}
    assert p("Give me the dusty thing in the large red box (box 0).").to_dict() == \
        {"class": "THING", "inside": "box#0", "dusty": True}
    assert p("Give me the one in the small blue box (box 1).").container == "box#1"
    assert p("Give me the one in the box (box 1).").container == "box#1"  # size/colour may be left out
    assert p("Bring me the one on the small tray.").container == "tray#0"  # unique type: no id
    assert p("Bring me the one on the small green tray.").container == "tray#0"
    assert p("Give me the one in the small box.").container == "box#1"  # the only small box


def test_without_world():
    u = parse_sentence("Give me the dusty book in the large red box (box 0).")
    assert u.category == "book" and u.level is None and u.container == "box#0"
    assert literal_objects(u, W) == ["book#0"]
    assert parse_sentence("Give me the food.").level == "class"
    tax = Taxonomy.from_hierarchy({"THING": {"paper_product": ["book"]}})
    assert parse_sentence("Give me the book.", taxonomy=tax).level == "type"


# -- errors ---------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, column, words", [
    ("Give me the.", 12, ('"one"', "a category word")),
    ("Give me that one.", 14, ("end of sentence",)),
    ("Please", 7, ('"give"',)),
    ("Give me the dusty one in.", 25, ('"the"',)),
    ("Give me the one in the box (box 1", 34, ('")"',)),
    ("Throw me that.", 1, ('"give"', '"please"')),
    ("Give me the dusty one!", 22, ('"."',)),
])
def test_syntax_errors_name_column_and_expected(text, column, words):
    with pytest.raises(SentenceError) as e:
        p(text)
    assert e.value.position + 1 == column, str(e.value)
    for w in words:
        assert w in e.value.expected, e.value.expected
    assert f"column {column}" in str(e.value)


@pytest.mark.parametrize("text, fragment", [
    ("Give me the spaceship.", "unknown category word 'spaceship'"),
    ("Give me the dusty, dusty one.", "given twice"),
    ("Give me the open, closed one.", "contradicts"),
    ("Give me the one in the table.", "things are on the table"),
    ("Give me the one in the sofa.", "no sofa in the scene"),
    ("Give me the one in the box (box 7).", "no container 'box#7'"),
    ("Give me the one in the box.", "an id like '(box 0)' is needed"),
    ("Give me the one in the small red box (box 0).", "box#0 is not small"),
    ("Give me the one in the large box (tray 0).", "does not name a box"),
    ("Give me the one in the book (book 1).", "not a container"),
    ("Give me the the.", "'the' cannot be a category word"),
    ("Give me the one in the one.", "'one' cannot be a container"),
])
def test_semantic_errors(text, fragment):
    with pytest.raises(SentenceError) as e:
        p(text)
    assert fragment in str(e.value)


@pytest.mark.parametrize("text, fragment", [
    ("Give me the the.", "'the' cannot be a category word"),
    ("Give me the that.", "'that' cannot be a category word"),
    ("Give me the one on the tray (the 0).", "'the' cannot be a container"),
])
def test_keywords_are_not_words_without_a_world(text, fragment):
    with pytest.raises(SentenceError) as e:
        parse_sentence(text)
    assert fragment in str(e.value)


def test_fuzz_never_another_exception():
    rng = random.Random(7)
    good = ["Please give me the dusty, red, large one in the cabinet.", "Can you hand me that.",
            "Give me the one on the small tray.", "Bring me the toggled-off tool in the cabinet.",
            "Hand me the not soaked paper_product in the large red box (box 0)."]
    alphabet = "abcdefghijklmnopqrstuvwxyz _-,.()#0123456789'\"!?\n\tÄé中"
    words = ["the", "one", "that", "in", "on", "not", "clean", ",", "(", ")", "box", "0", "give", "me", "-", "#"]
    texts = ["", " ", ".", "()", "give me the the one.", "x" * 5000, "give me " + "dusty, " * 200 + "one."]
    for _ in range(1500):
        s = list(rng.choice(good))
        for _ in range(rng.randint(1, 4)):
            op = rng.randrange(4)
            i = rng.randrange(len(s) + 1)
            if op == 0 and s:
                del s[min(i, len(s) - 1)]
            elif op == 1:
                s.insert(i, rng.choice(alphabet))
            elif op == 2:
                s[i:i] = " " + rng.choice(words) + " "
            else:
                s = s[:i]
        texts.append("".join(s))
    texts += ["".join(rng.choice(alphabet) for _ in range(rng.randint(0, 40))) for _ in range(500)]
    parsed = 0
    for t in texts:
        try:
            u = p(t)
        except SentenceError as e:
            assert e.message and (e.position is None or 0 <= e.position <= len(t))
            continue
        assert isinstance(u, Utterance)
        parsed += 1
        literal_objects(u, W)  # a parsed sentence is always usable
    assert 0 < parsed < len(texts)


def test_not_a_string():
    with pytest.raises(TypeError):
        parse_sentence(None)


# -- round trip -----------------------------------------------------------------------------------------------
def test_surface_text_round_trip_on_hand_made_world():
    from symbolic_fiser.language import MeaningSpace
    space = MeaningSpace(W)
    rng = random.Random(0)
    assert len(space) > 100
    for i in range(len(space)):
        u = space.description(i)
        text = surface_text(u, W, rng)
        back = p(text)
        assert u.to_dict() in [r.to_dict() for r in back.readings()], (u, text)
        if not (u.level == "type" and u.category in ("box", "tray")):  # "box": subclass and type, same word
            assert back.to_dict() == u.to_dict(), (u, text)


@needs_dev
def test_parse_equals_utterance_on_every_dev_episode(dev_episodes):
    for ep in dev_episodes:
        u = parse_sentence(ep.observation.sentence, ep.observation.world)
        assert u.to_dict() == ep.truth.utterance[1], ep.id
        if u.ambiguous:
            assert ep.truth.utterance[1] in [r.to_dict() for r in u.readings()]


@needs_dev
def test_surface_text_is_the_benchmarks_on_dev(dev_episodes):
    import re
    rng = random.Random(1)
    body = re.compile(r"^(please |can you )?(hand|bring|give) me ")
    for ep in dev_episodes:
        w = ep.observation.world
        u = Utterance.from_dict(ep.truth.utterance)
        text = surface_text(u, w, rng)
        assert body.sub("", text.lower()) == body.sub("", ep.observation.sentence.lower()), ep.id
        assert parse_sentence(text, w).to_dict() == u.to_dict()


def test_cli_parse(capsys):
    import json

    from symbolic_fiser.cli import main
    assert main(["parse", "Can you give me the clean, small receptacle in the cabinet."]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["readings"][0] == {"class": "RECEPTACLE", "inside": "cabinet", "dusty": False, "size": "small"}
    assert main(["parse", "--strict", "Give me the the."]) == 2  # the grammar alone: an error
    assert "cannot be a category word" in capsys.readouterr().err
    assert main(["parse", "Give me the the."]) == 0  # as the agent reads it: the grammar fails, "that"
    out = json.loads(capsys.readouterr().out)
    assert out["readings"] == [{}] and "cannot be a category word" in out["strict_error"]


@needs_dev
def test_cli_parse_episode(capsys):
    import json

    from conftest import dev_files
    from symbolic_fiser.cli import main
    f = dev_files()[0]
    assert main(["parse", "--episode", str(f)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert isinstance(out["objects"], list)


@needs_dev
def test_explain_has_the_listener_section(capsys):
    import json

    from conftest import dev_files
    from symbolic_fiser.cli import main
    assert main(["explain", str(dev_files()[0]), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["listener"]["mode"] in ("pragmatic", "literal-fallback", "no-referent")
    assert data["listener"]["table"] and {"object", "prior", "literal", "pragmatic"} <= set(data["listener"]["table"][0])
