"""The lenient fallback reader (language/lenient.py): exact readings of hand-made sentences on a hand-made scene,
typos, reading less when unsure, and that a templated sentence never reaches the fallback."""
import json
from pathlib import Path

import pytest

from symbolic_fiser.episode import Observation
from symbolic_fiser.language import Utterance, listen_observation, parse_sentence, surface_text
from symbolic_fiser.language import lenient as lenient_mod
from symbolic_fiser.language.lenient import read_leniently
from tests.language_world import kitchen

HAND = Path(__file__).parent / "data" / "hand_paraphrases.json"


def U(category=None, level=None, relation=None, container=None, states=(), other=()):
    return Utterance(category, level, relation, container, tuple(states), tuple(other))


EXACT = [
    ("Could you pass me the small blue box that is open?",
     U("box", "subclass", states=[("open", True), ("color", "blue"), ("size", "small")], other=["type"])),
    ("I need the dusty book inside the large red box (box 0), please",
     U("book", "type", "inside", "box#0", [("dusty", True)])),
    ("the one on top of the counter top", U(relation="ontop", container="countertop")),
    ("Fetch the cooked carrot from the cabinet", U("carrot", "type", "inside", "cabinet", [("cooked", True)])),
    ("Hand it over", U()),
    ("Get me that apple", U("apple", "type")),  # what follows a demonstrative still describes it
    ("Get me that", U()),  # a bare demonstrative is "that", as the benchmark's "that"
    ("the apples on the small green tray", U("apple", "type", "ontop", "tray#0")),
    ("the book that is not dusty", U("book", "type", states=[("dusty", False)])),
    ("the toggled off lamp", U("lamp", "type", states=[("toggled", True)])),
    ("the one on the table that is clean", U(relation="ontop", container="table", states=[("clean", True)])),
    ("Would you mind getting me a tool from the cabinet?", U("TOOL", "class", "inside", "cabinet")),
    ("In the cabinet, the cooked one please", U(relation="inside", container="cabinet", states=[("cooked", True)])),
    ("Can you get me the sponges?", U("sponge", "type")),  # a scene type the domain file does not list
]


@pytest.mark.parametrize("text,want", EXACT)
def test_exact_readings(text, want):
    r = read_leniently(text, kitchen())
    assert r is not None and r.utterance == want
    assert r.utterance.other_levels == want.other_levels


def test_typos_are_corrected_only_when_unique():
    w = kitchen()
    r = read_leniently("the dsuty book", w)
    assert r.utterance == U("book", "type", states=[("dusty", True)])
    assert r.corrected == (("dsuty", "dusty"),)
    r = read_leniently("the one in the cabnet", w)
    assert r.utterance == U(relation="inside", container="cabinet") and r.corrected == (("cabnet", "cabinet"),)
    r = read_leniently("the sooked one", w)  # one edit from both "soaked" and "cooked": not read
    assert r.utterance == U() and r.skipped == ("sooked",) and r.corrected == ()


def test_short_words_and_other_roles_are_never_corrected():
    w = kitchen()
    r = read_leniently("the bgg box", w)  # "bgg" is one letter from the subclass "bag"
    assert r.utterance == U("box", "subclass", other=["type"]) and r.skipped == ("bgg",)
    r = read_leniently("the one on the range", w)  # "range" is one letter from "orange", not a container
    assert r.utterance == U() and r.skipped == ("range",)


def test_reads_less_when_unsure():
    w = kitchen()
    assert read_leniently("the grubby book", w).utterance == U("book", "type")
    r = read_leniently("the one in the fridge", w)  # the lexicon's refrigerator: none in this scene
    assert r.utterance == U() and r.translated == (("fridge", "refrigerator"),) and r.dropped
    r = read_leniently("the one in the zorbox", w)
    assert r.utterance == U() and r.skipped == ("zorbox",) and r.dropped
    r = read_leniently("the fish", w)  # a domain type that is not in the scene
    assert r.utterance == U() and "fish" in r.dropped[0]
    assert read_leniently("the food and the tool", w).utterance == U()
    assert read_leniently("the large blue box", w) is None  # no such box: nothing is read
    # size/colour that fit no container of that type: the position is dropped, nothing invented
    r = read_leniently("the book in the small red box", w)
    assert r.utterance == U("book", "type") and r.dropped


def test_no_fitting_object_is_no_reading():
    assert read_leniently("the frozen knife", kitchen()) is None


def test_templated_sentences_read_as_the_strict_parser_reads_them():
    w = kitchen()
    for u in [U("book", "type", "ontop", "table"), U(states=[("dusty", True)]), U("TOOL", "class", "inside",
              "cabinet"), U("book", "type", "inside", "box#0", [("dusty", True)]), U()]:
        text = surface_text(u, w)
        assert parse_sentence(text, w) == u
        assert read_leniently(text, w).utterance == u


def _obs(sentence):
    return Observation("t", kitchen(), (), sentence)


MIXTURE = [(1.0, {"book#0": 1.0, "book#1": 1.0, "apple#0": 1.0})]


def test_templated_sentence_never_reaches_the_fallback(monkeypatch):
    calls = []
    monkeypatch.setattr(lenient_mod, "read_leniently", lambda *a: calls.append(a))
    res = listen_observation(_obs("Please give me the book on the table."), MIXTURE, lenient=True)
    assert calls == [] and res.sentence_error is None and res.lenient is None
    assert res.utterance == U("book", "type", "ontop", "table")
    listen_observation(_obs("Could you pass me the book lying on the table?"), MIXTURE, lenient=True)
    assert len(calls) == 1  # the spy does see the fallback when the strict parse fails


def test_listener_uses_the_lenient_reading_only_when_asked():
    said = "Could you pass me the book lying on the table?"
    on = listen_observation(_obs(said), MIXTURE, lenient=True)
    assert on.utterance == U("book", "type", "ontop", "table") and on.sentence_error
    assert on.lenient["reading"] == str(on.utterance) and on.to_info()["lenient"] == on.lenient
    assert on.best() == "book#1"
    off = listen_observation(_obs(said), MIXTURE, lenient=False)
    assert off.utterance == U() and off.lenient is None and "lenient" not in off.to_info()


def test_never_raises_on_odd_strings():
    w = kitchen()
    for text in ["", "the", "(((", "the ( box", "in in in the", "give me the #3 4 5 )", "the not not", "that's",
                 "the one in the box (box 99)", "the box (tray 0)", "on", "a " * 50, "ÄÖÜ the book"]:
        r = read_leniently(text, w)
        assert r is None or isinstance(r.utterance, Utterance)
    with pytest.raises(TypeError):
        read_leniently(None, w)


def test_hand_set_shape():
    doc = json.loads(HAND.read_text(encoding="utf-8"))
    items = doc["items"]
    assert len(items) >= 100
    assert len({(i["episode"], i["paraphrase"]) for i in items}) == len(items)
    for i in items:
        assert set(i) == {"episode", "clean", "paraphrase"} and i["clean"] != i["paraphrase"]
        parse_sentence(i["clean"])  # a clean sentence is a templated one


def test_fuzz_token_soup_terminates_and_never_raises():
    import random
    rng = random.Random(5)
    pieces = ["the", "a", "that", "one", "(", ")", "#", ",", "0", "1", "box", "tray", "in", "on", "top", "of",
              "from", "not", "clean", "dusty", "red", "large", "small", "book", "cabinet", "cabnet", "xyzzy", "and",
              "is", "number", "fridge", "toggled", "off", "food"]
    w = kitchen()
    for _ in range(600):
        text = " ".join(rng.choice(pieces) for _ in range(rng.randrange(1, 12)))
        r = read_leniently(text, w)
        assert r is None or isinstance(r.utterance, Utterance)


@pytest.mark.parametrize("text,want", [
    ("the one that is not in the cabinet", U()),  # a negated position is not read (never inverted into one)
    ("the one that is not a book", U()),
    ("anything but the book", U()),
    ("the other dusty one", U()),  # "other" does not invert a state: it is dropped
    ("the book that isn't dusty", U("book", "type", states=[("dusty", False)])),
    ("the cooked one, not frozen", U(states=[("cooked", True), ("frozen", False)])),
    ("not the apple, the carrot", U("carrot", "type")),
])
def test_negation_never_becomes_a_constraint(text, want):
    assert read_leniently(text, kitchen()).utterance == want


def test_an_id_label_without_preposition_is_not_a_position():
    r = read_leniently("Can you hand me the large red box (box 0)?", kitchen())
    assert r.utterance == U() and r.dropped  # the box itself, or something in it? neither is read
    assert read_leniently("the book in the large red box (box 0)", kitchen()).utterance == U(
        "book", "type", "inside", "box#0")


def test_cli_parse_lenient(capsys):
    from symbolic_fiser.cli import main
    ep = str(Path(__file__).parent.parent / "symbolic_fiser" / "demo" / "generated" / "task-bring_me-2-0-3.json")
    said = "Could you pass me the frozen one inside the refridgerator?"
    assert main(["parse", said, "--episode", ep, "--strict"]) == 2  # the grammar alone cannot read it
    capsys.readouterr()
    for extra in ([], ["--lenient"]):  # the fallback is the default with a scene; --lenient kept
        assert main(["parse", said, "--episode", ep, *extra]) == 0
        out = json.loads(capsys.readouterr().out)
        assert out["utterance"] == "{inside=refrigerator, frozen=True}" and "strict_error" in out
        assert out["lenient"]["corrected"] == [["refridgerator", "refrigerator"]] and out["objects"]
    assert main(["parse", "Could you pass me the zorblax?", "--episode", ep]) == 0  # an unknown word: "that"
    out = json.loads(capsys.readouterr().out)
    assert out["utterance"] == "that" and out["lenient"]["skipped"] == ["zorblax"]
    assert main(["parse", said]) == 0  # no scene: read against the domain's words
    out = json.loads(capsys.readouterr().out)
    assert out["utterance"] == "{inside=refrigerator, frozen=True}" and "objects" not in out


def test_a_leniently_read_sentence_is_not_a_sentence_failure():
    """fail_sentence is for sentences no reader read; one the fallback read is judged like any other."""
    from types import SimpleNamespace

    from symbolic_fiser.agents.registry import Decision
    from symbolic_fiser.evaluation.task_metrics import task_recognition

    episode = SimpleNamespace(truth=SimpleNamespace(meant=("book#0",), goal=None))
    missed = SimpleNamespace(success_at_demo=False)
    unread = Decision([], "apple#0", {"sentence_error": "cannot read", "listener": {}})
    read = Decision([], "apple#0", {"sentence_error": "cannot read", "listener": {"lenient": {"reading": "x"}}})
    assert task_recognition(episode, unread, missed)["fail_sentence"] == 1.0
    causes = task_recognition(episode, read, missed)
    assert causes["fail_sentence"] == 0.0 and causes["fail_object"] == 1.0


def test_explain_says_what_the_lenient_reader_read():
    from types import SimpleNamespace

    from symbolic_fiser.agents.registry import Decision
    from symbolic_fiser.commands.explain_listener import listener_section

    said = "Could you pass me the shiny book on the tabble?"
    res = listen_observation(_obs(said), MIXTURE, lenient=True)
    info = {"listener": res.to_info(), "sentence_error": res.sentence_error}
    ctx = SimpleNamespace(episode=SimpleNamespace(observation=_obs(said)),
                          extra={"agent": "fiser-lenient", "decision": Decision([], res.best(), info)})
    lines = listener_section(ctx)["lines"]
    assert any("the lenient reader read" in l for l in lines)
    assert not any("UNREADABLE" in l for l in lines)
    assert "  not understood (skipped: the reading widens): shiny" in lines
    assert "  corrected: tabble → table" in lines


def test_unreadable_sentence_is_that_and_said_so():
    from symbolic_fiser.language.listener import UNREAD_NOTE
    res = listen_observation(_obs("Could you pass me the frozen knife?"), MIXTURE)  # no frozen knife: no reading
    assert res.utterance == U() and res.sentence_error and res.lenient is None
    assert res.to_info()["unread"] == UNREAD_NOTE
    ok = listen_observation(_obs("Please give me the book on the table."), MIXTURE)
    assert "unread" not in ok.to_info()
