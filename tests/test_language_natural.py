"""Natural wording (issue #14): the default reading path (grammar, then the fallback reader with the domain's
lexicon, then "that"), one tiny exact case per phenomenon on the language tests' kitchen scene, the lexicon as
data, and the agents' reading paths."""
import json
from pathlib import Path

import pytest

from symbolic_fiser.episode import Observation
from symbolic_fiser.language import Utterance, listen_observation, literal_objects
from symbolic_fiser.language.lenient import read_leniently
from symbolic_fiser.language.lexicon import lexicon
from symbolic_fiser.language.listener import read_sentence
from tests.language_world import kitchen

ROOT = Path(__file__).resolve().parent.parent


def U(category=None, level=None, relation=None, container=None, states=(), other=()):
    return Utterance(category, level, relation, container, tuple(states), tuple(other))


BOX = dict(other=["type"])
PHENOMENA = [
    # everyday words (the lexicon)
    ("lexicon", "Could you pass me the big box?", U("box", "subclass", states=[("size", "large")], **BOX)),
    ("lexicon", "the little container", U("RECEPTACLE", "class", states=[("size", "small")])),
    ("lexicon", "Pass me the raw one", U(states=[("cooked", False)])),
    ("lexicon", "the one on the kitchen counter", U(relation="ontop", container="countertop")),
    ("lexicon", "Get me the one out of the cupboard", U(relation="inside", container="cabinet")),
    ("lexicon", "Could you toss me the spotless book?", U("book", "type", states=[("clean", True)])),
    ("lexicon", "the dirty book", U("book", "type", states=[("dusty", True)])),
    ("lexicon", "the item on the table", U(relation="ontop", container="table")),  # any object: widens
    ("lexicon", "the lamp that is switched off", U("lamp", "type", states=[("toggled", True)])),
    # negation in other forms
    ("negation", "the one that hasn't been cooked", U(states=[("cooked", False)])),
    ("negation", "the apple that is not frozen", U("apple", "type", states=[("frozen", False)])),
    ("negation", "the book that isn't dusty", U("book", "type", states=[("dusty", False)])),
    ("negation", "the one that's neither cooked nor frozen", U(states=[("cooked", False), ("frozen", False)])),
    ("negation", "the one that isn't frozen or sliced", U(states=[("frozen", False), ("sliced", False)])),
    ("negation", "the unopened box", U("box", "subclass", states=[("open", False)], **BOX)),
    # relative clauses and fillers
    ("relative", "I need the one that's in the cabinet", U(relation="inside", container="cabinet")),
    ("filler", "Fetch the dusty book for me, would you?", U("book", "type", states=[("dusty", True)])),
    ("filler", "pass that over", U()),
    # fronted phrases
    ("fronted", "That one on the table, please", U(relation="ontop", container="table")),
    ("fronted", "From the cabinet, the cooked one", U(relation="inside", container="cabinet",
                                                       states=[("cooked", True)])),
    ("fronted", "that thing over there", U()),  # the everyday "thing": no class
    # plurals
    ("plural", "the knives", U("knife", "type")),
    ("plural", "the couches' books", U("book", "type")),  # "couches" = sofa but no preposition: no position
    # modifier order
    ("order", "the open blue small box", U("box", "subclass", states=[("open", True), ("color", "blue"),
                                                                      ("size", "small")], **BOX)),
    # questions and politeness
    ("question", "Hey, could I maybe have the cooked carrot, please?", U("carrot", "type",
                                                                        states=[("cooked", True)])),
]


@pytest.mark.parametrize("label,text,want", PHENOMENA, ids=[f"{p[0]}:{p[1]}" for p in PHENOMENA])
def test_phenomenon_reads_exactly(label, text, want):
    u, error, reading = read_sentence(text, kitchen())
    assert error is not None and reading is not None  # the grammar cannot read it; the fallback does
    assert u == want and u.other_levels == want.other_levels


def test_lexicon_translations_and_unknown_words_are_reported():
    r = read_leniently("Could you grab the zorbly book from the fridge?", kitchen())
    assert r.skipped == ("zorbly",)  # not understood: listed, and it constrains nothing
    assert ("fridge", "refrigerator") in r.translated
    info = r.to_info()
    assert info["skipped"] == ["zorbly"] and ["fridge", "refrigerator"] in info["lexicon"]


def test_unknown_word_widens_never_narrows():
    w = kitchen()
    base = set(literal_objects(read_sentence("the dusty book on the table", w)[0], w))
    for extra in ("shiny", "wobbly old", "grandmother's"):
        got = set(literal_objects(read_sentence(f"the {extra} dusty book on the table", w)[0], w))
        assert got == base
    assert set(literal_objects(read_sentence("the glorp", w)[0], w)) >= base


def test_nothing_readable_is_that_and_said_so():
    obs = Observation("t", kitchen(), (), "Could you hand me the frozen knife?")  # no frozen knife here
    res = listen_observation(obs, [(1.0, {"knife#0": 1.0, "book#0": 1.0})])
    assert res.utterance == U() and res.sentence_error and "unread" in res.to_info()


def test_templated_sentences_never_reach_the_fallback(monkeypatch):
    from symbolic_fiser.language import lenient as lenient_mod

    def boom(*a, **k):
        raise AssertionError("the fallback was called on a templated sentence")

    monkeypatch.setattr(lenient_mod, "read_leniently", boom)
    u, error, reading = read_sentence("Please give me the dusty book on the table.", kitchen())
    assert error is None and reading is None and u == U("book", "type", "ontop", "table", [("dusty", True)])


def test_strict_path_is_the_grammar_only():
    u, error, reading = read_sentence("Could you pass me the big box?", kitchen(), lenient=False)
    assert u == U() and error and reading is None


def test_agents_reading_paths():
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.language.lenient import LENIENT_DEFAULT
    assert LENIENT_DEFAULT is True and get("fiser").lenient is None  # fiser: the default path
    assert get("fiser-strict").lenient is False  # the old path, for paired comparisons


def test_lexicon_is_data_with_domain_targets():
    from symbolic_fiser.logic import load_domain
    d = load_domain()
    from symbolic_fiser.language.parser import STATE_WORDS
    from symbolic_fiser.language.utterance import COLORS, SIZES
    known = (set(d.type_subclass) | set(d.subclass_class) | {c.lower() for c in d.classes} | set(d.locations)
             | set(STATE_WORDS) | set(COLORS) | set(SIZES) | {"not"})
    lex = lexicon()
    assert len(lex) > 1000
    for word, means in lex.items():
        assert all(m in known for m in means), (word, means)
        assert word not in known or word in ("not soaked",), word  # never redefines a domain word
    doc = json.loads((ROOT / "domains" / "handmethat" / "lexicon.json").read_text(encoding="utf-8"))
    assert "WordNet 3.0" in doc["source"] and "build_lexicon.py" in doc["description"]
    # the packaged copy is the same folder (symbolic_fiser/_domains -> ../domains)
    assert (ROOT / "symbolic_fiser" / "_domains" / "handmethat" / "lexicon.json").read_bytes() == \
        (ROOT / "domains" / "handmethat" / "lexicon.json").read_bytes()


def test_lexicon_file_is_what_the_script_builds():
    wordnet = Path("/usr/share/wordnet")
    if not (wordnet / "data.noun").is_file():
        pytest.skip("WordNet database not installed (apt-get install wordnet-base)")
    import importlib.util
    spec = importlib.util.spec_from_file_location("build_lexicon", ROOT / "scripts" / "build_lexicon.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    built = mod.build(mod.WordNet(wordnet))
    on_disk = json.loads((ROOT / "domains" / "handmethat" / "lexicon.json").read_text(encoding="utf-8"))
    assert built == on_disk


def test_hand_set_shape():
    items = json.loads((ROOT / "tests" / "data" / "hand_natural.json").read_text(encoding="utf-8"))["items"]
    old = json.loads((ROOT / "tests" / "data" / "hand_paraphrases.json").read_text(encoding="utf-8"))["items"]
    assert len(items) + len(old) >= 300
    labels = {"lexicon", "negation", "relative", "filler", "fronted", "plural", "order", "question", "multiword",
              "that"}
    for it in items:
        assert it["set"] in ("gen-1414", "dev") and it["paraphrase"] != it.get("clean")
        assert ("clean" in it) == (it["set"] != "dev")  # a dev item's clean sentence is read from its episode
        assert it["phenomena"] and set(it["phenomena"]) <= labels
    assert labels == {p for it in items for p in it["phenomena"]}


def test_dev_hand_rewordings_read_as_the_clean_sentence_or_wider():
    """The hand set's dev rewordings (reported only, never tuned on): the default path's A(u) is never narrower
    than the clean sentence's, and equal on at least 95 % (the issue's bar; docs/language.md has the figure)."""
    from conftest import DEV, needs_dev  # noqa: F401
    if not DEV.is_dir():
        pytest.skip("../shared/data/hmt-v2-dev not present")
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.language import parse_sentence
    items = json.loads((ROOT / "tests" / "data" / "hand_natural.json").read_text(encoding="utf-8"))["items"]
    dev = [it for it in items if it["set"] == "dev"]
    same = 0
    for it in dev:
        obs = load_episode(DEV / it["episode"]).observation
        world = obs.world
        clean = set(literal_objects(parse_sentence(obs.sentence, world), world))
        got = set(literal_objects(read_sentence(it["paraphrase"], world)[0], world))
        assert got >= clean, it["paraphrase"]
        same += got == clean
    assert len(dev) >= 100 and same >= 0.95 * len(dev)
