"""Task readings (issue #24): (kind, description, argument) from the grammar, the everyday reader and `parse`."""
import json

import pytest
from conftest import full_dev_files, needs_full_dev
from language_world import kitchen_objects

from symbolic_fiser.kinds import BRING_ME, CHANGE_STATE, MOVE_TO, kind_of
from symbolic_fiser.language import SentenceError, Utterance, UtteranceError, parse_sentence
from symbolic_fiser.language.lenient_task import read_task_leniently
from symbolic_fiser.language.parser import parse_task
from symbolic_fiser.language.reading import read_task, task_readings
from symbolic_fiser.language.task import VERBS, Reading, TaskError, task_domain
from symbolic_fiser.world import world_from_dict


def house():
    """The hand kitchen with a refrigerator, a sink, a rag and a cup (no shared data)."""
    objects = kitchen_objects()
    objects.update({
        "refrigerator": {"class": "LOCATION", "subclass": "inside", "type": "refrigerator",
                         "ability": ["has-inside", "openable", "toggleable"], "states": {"open": False,
                                                                                        "toggled": True}},
        "sink": {"class": "LOCATION", "subclass": "inside", "type": "sink",
                 "ability": ["has-inside", "toggleable", "dustyable", "stainable"],
                 "states": {"toggled": False, "dusty": False, "stained": True}},
        "rag#0": {"class": "TOOL", "subclass": "piece_of_cloth", "type": "rag", "ability": ["soakable"],
                  "ontop": "countertop", "states": {"soaked": False}},
        "cup#0": {"class": "RECEPTACLE", "subclass": "tableware", "type": "cup",
                  "ability": ["has-inside", "dustyable"], "ontop": "table", "states": {"dusty": True}},
    })
    return world_from_dict(objects)


W = house()


# -- the Reading type -----------------------------------------------------------------------------------------
def test_reading_triple_round_trip_and_checks():
    r = Reading.from_benchmark(["move_to", {"inside": "cabinet", "type": "knife"}, "sink"])
    assert r.kind is MOVE_TO and r.argument == "sink" and r.description == Utterance("knife", "type", "inside",
                                                                                      "cabinet")
    assert r.to_benchmark() == ["move_to", {"type": "knife", "inside": "cabinet"}, "sink"]
    assert Reading("change_state", Utterance(), "soak").kind is CHANGE_STATE  # a kind by its name
    for bad in (["bring_me", {}, "sink"], ["change_state", {}, "fly"], ["change_state", {}, None],
                ["teleport", {}, None], ["move_to", {}], ["move_to", {"colour": "red"}, None]):
        with pytest.raises(UtteranceError):
            Reading.from_benchmark(bad)
    with pytest.raises(TaskError):
        Reading(MOVE_TO, Utterance(), "")


def test_utterance_from_dict_reads_a_triple_through_the_task_type():
    assert Utterance.from_dict(["bring_me", {"type": "apple"}, None]) == Utterance("apple", "type")
    with pytest.raises(UtteranceError, match="Reading.from_benchmark"):
        Utterance.from_dict(["move_to", {"type": "apple"}, "sink"])  # its destination would be lost


def test_costs_are_the_benchmarks():
    # rsa_utils.utterance_cost: keys - 1 + level cost (+1 when the argument is said, the verb always is)
    # rsa_utils.meaning_cost: keys - 1 + 2 (move_to) / 4 (change_state), no level cost
    cases = [(["bring_me", {"type": "rag"}, None], 2, 0), (["move_to", {"type": "rag"}, None], 2, 2),
             (["move_to", {"type": "rag"}, "sink"], 3, 2), (["change_state", {"type": "rag"}, "soak"], 3, 4),
             (["change_state", {}, "soak"], 0, 3), (["move_to", {"subclass": "fruit", "dusty": True}, "sink"], 3, 3)]
    for triple, cost, meaning_cost in cases:
        r = Reading.from_benchmark(triple)
        assert (r.cost, r.meaning_cost) == (cost, meaning_cost), triple


def test_readings_expand_clean_and_levels_with_kind_and_argument():
    r = parse_task("Can you move the clean box to the sink.", W)
    got = [x.to_benchmark() for x in r.readings()]
    assert ["move_to", {"subclass": "box", "dusty": False}, "sink"] == got[0]
    assert ["move_to", {"type": "box", "stained": False}, "sink"] in got and len(got) == 4


def test_kinds_and_verbs_are_the_domains_data():
    d = task_domain()
    assert set(VERBS) == {"toggle", "heat", "cool", "slice", "soak", "clean"}
    assert [k.argument for k in (BRING_ME, MOVE_TO, CHANGE_STATE)] == ["none", "destination", "verb"]
    assert d.verbs["soak"].particle == "" and d.verbs["cool"].particle == "down"


# -- the grammar: the benchmark's templates -------------------------------------------------------------------
@pytest.mark.parametrize("text, triple", [
    ("Can you put the thing over there.", ["move_to", {"class": "THING"}, None]),
    ("Put it over there.", ["move_to", {}, None]),
    ("Put the not soaked one in the cabinet over there.", ["move_to", {"inside": "cabinet", "soaked": False}, None]),
    ("Please move the book in the large red box (box 0) to the table.",
     ["move_to", {"type": "book", "inside": "box#0"}, "table"]),
    ("Put it to the small blue box (box 1).", ["move_to", {}, "box#1"]),
    ("Move it to the refrigerator.", ["move_to", {}, "refrigerator"]),
    ("Can you toggle on the one on the countertop.", ["change_state", {"ontop": "countertop"}, "toggle"]),
    ("Please toggle the tool on.", ["change_state", {"class": "TOOL"}, "toggle"]),
    ("Toggle the one on the table on.", ["change_state", {"ontop": "table"}, "toggle"]),
    ("Heat up the uncooked apple on the small tray.",
     ["change_state", {"type": "apple", "ontop": "tray#0", "cooked": False}, "heat"]),
    ("Heat the apple up.", ["change_state", {"type": "apple"}, "heat"]),
    ("Can you cool it down.", ["change_state", {}, "cool"]),
    ("Slice up the one on the countertop.", ["change_state", {"ontop": "countertop"}, "slice"]),
    ("Please soak it.", ["change_state", {}, "soak"]),
    ("Soak the not soaked one.", ["change_state", {"soaked": False}, "soak"]),
    ("Clean up the dusty receptacle on the table.",
     ["change_state", {"class": "RECEPTACLE", "ontop": "table", "dusty": True}, "clean"]),
    ("Please clean the clean one up.", ["change_state", {"dusty": False}, "clean"]),
])
def test_grammar_reads_each_kind(text, triple):
    assert parse_task(text, W).to_benchmark() == triple


@pytest.mark.parametrize("verb", VERBS)
def test_every_verb_with_its_particle_before_and_after(verb):
    """The template's two orders (text_utils.print_utterance), the particle taken from the domain's data."""
    particle = task_domain().verbs[verb].particle
    short, long = "the one", "the one in the large red box (box 0)"
    for text in (f"{verb} {particle} {long}.", f"{verb} {short} {particle}.", f"can you {verb} it {particle}."):
        r = parse_task(" ".join(text.split()).capitalize(), W)
        assert r.kind is CHANGE_STATE and r.argument == verb, text


@pytest.mark.parametrize("text, fragment", [
    ("Toggle the tool.", 'expected "on" (the last word)'),  # the particle is part of the template
    ("Put it.", 'expected "over", "to"'),
    ("Move it over there.", "unexpected 'over'"),  # the benchmark's unsaid destination goes with "put"
    ("Move it to the box.", "an id like '(box 0)' is needed"),
    ("Move it to the apple.", "not a container"),
    ("Move it to the oven.", "no oven in the scene"),
])
def test_grammar_errors(text, fragment):
    with pytest.raises(SentenceError, match=fragment.replace("(", r"\(").replace(")", r"\)")):
        parse_task(text, W)


def test_parse_sentence_is_the_bring_me_description():
    assert parse_sentence("Give me the apple.", W) == Utterance("apple", "type")
    with pytest.raises(SentenceError, match="a change_state request"):
        parse_sentence("Soak it.", W)


@needs_full_dev
def test_grammar_reads_every_full_dev_sentence():
    from symbolic_fiser.episode import load_episode
    kinds = set()
    for f in full_dev_files():
        ep = load_episode(f)
        r = parse_task(ep.observation.sentence, ep.observation.world)
        want = list(ep.truth.utterance)
        got = [x.to_benchmark() for x in r.readings()]
        assert r.to_benchmark() == want or (r.ambiguous and want in got), (f.name, ep.observation.sentence)
        kinds.add(r.kind.name)
        again = read_task(ep.observation.sentence, ep.observation.world)
        assert again.read_by == "grammar" and again.reading == r
    assert kinds == {"bring_me", "move_to", "change_state"}


# -- the everyday reader --------------------------------------------------------------------------------------
@pytest.mark.parametrize("text, triple", [
    ("Could you cut up the apple?", ["change_state", {"type": "apple"}, "slice"]),
    ("Chop the carrot please", ["change_state", {"type": "carrot"}, "slice"]),
    ("Slice the apple for me.", ["change_state", {"type": "apple"}, "slice"]),
    ("Warm up the apple", ["change_state", {"type": "apple"}, "heat"]),
    ("Can you chill the carrot?", ["change_state", {"type": "carrot"}, "cool"]),
    ("Please wet the rag.", ["change_state", {"type": "rag"}, "soak"]),
    ("Wash the dishes", ["change_state", {"subclass": "tableware"}, "clean"]),
    ("Switch on the lamp", ["change_state", {"type": "lamp"}, "toggle"]),
    ("Could you turn the lamp on, please?", ["change_state", {"type": "lamp"}, "toggle"]),
    ("Could you put the rag over there?", ["move_to", {"type": "rag"}, None]),
    ("Move it to the fridge", ["move_to", {}, "refrigerator"]),
    ("Please place the book into the sink.", ["move_to", {"type": "book"}, "sink"]),
    ("Put the book on the table on top of the counter", ["move_to", {"type": "book", "ontop": "table"},
                                                         "countertop"]),
    ("Set the apple down somewhere", ["move_to", {"type": "apple"}, None]),
])
def test_everyday_wordings(text, triple):
    r = read_task(text, W)
    assert r.read_by == "everyday" and r.reading.to_benchmark() == triple, r


def test_an_unsaid_or_unknown_destination_is_none():
    r = read_task_leniently("Can you put the apple away?", W)
    assert r.reading.kind is MOVE_TO and r.reading.argument is None and not r.dropped
    r = read_task_leniently("Put the apple in the box", W)  # two boxes: which one is not said
    assert r.reading.argument is None and r.reading.description == Utterance("apple", "type")
    assert any("box" in d for d in r.dropped)


def test_a_bring_me_sentence_reads_as_before():
    """No request verb, or a bring-me one: the description is `listener.read_sentence`'s, on the hand-written
    rewordings of the README's natural-wording figures (kinds: all bring_me, with or without a scene)."""
    from pathlib import Path

    from symbolic_fiser.language.listener import read_sentence
    data = Path(__file__).parent / "data"
    items = [it for f in ("hand_paraphrases.json", "hand_natural.json")
             for it in json.loads((data / f).read_text(encoding="utf-8"))["items"]]
    for it in items:
        for world in (W, None):
            r = read_task(it["paraphrase"], world)
            assert r.reading.kind is BRING_ME, it["paraphrase"]
        assert read_task(it["paraphrase"], W).reading.description == read_sentence(it["paraphrase"], W)[0]
    assert read_task("Get me that thing over there.", W).reading == Reading(BRING_ME, Utterance())


def test_task_readings_for_the_listener():
    rs = task_readings("Please clean up the clean one.", W)
    assert [r.to_benchmark() for r in rs] == [["change_state", {"dusty": False}, "clean"],
                                              ["change_state", {"stained": False}, "clean"]]
    assert task_readings("Xyzzy plugh.", W) == [Reading(BRING_ME, Utterance())]  # nothing read: "that"


def test_without_a_scene_the_domain_gives_the_words():
    assert read_task("Can you get the knives?").reading == Reading(BRING_ME, Utterance("knife", "type"))
    assert read_task("Move it to the fridge.").reading.to_benchmark() == ["move_to", {}, "refrigerator"]
    assert read_task("Give me the box.").reading.description.other_levels == ("type",)


# -- the parse command ----------------------------------------------------------------------------------------
def test_cli_parse_kinds(capsys):
    from symbolic_fiser.cli import main
    assert main(["parse", "Can you get the knives?"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["kind"], out["description"], out["argument"], out["read_by"]) == ("bring_me", "{type=knife}",
                                                                                   None, "everyday")
    assert main(["parse", "Please toggle the tool on."]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["kind"], out["argument"], out["read_by"]) == ("change_state", "toggle", "grammar")
    assert out["task_readings"] == [["change_state", {"class": "TOOL"}, "toggle"]]
    assert main(["parse", "Put it over there."]) == 0
    out = json.loads(capsys.readouterr().out)
    assert (out["kind"], out["argument"]) == ("move_to", None)
    assert main(["parse", "--strict", "Can you get the knives?"]) == 2
    assert "unexpected 'get'" in capsys.readouterr().err


@needs_full_dev
def test_cli_parse_full_dev_episode(capsys):
    from symbolic_fiser.cli import main
    from symbolic_fiser.episode import load_episode
    f = next(p for p in full_dev_files() if p.name.startswith("task-move_to-"))
    assert main(["parse", "--episode", str(f)]) == 0
    out = json.loads(capsys.readouterr().out)
    ep = load_episode(f)
    assert [out["kind"], out["task_readings"][0][1], out["argument"]] == list(ep.truth.utterance)
    assert isinstance(out["objects"], list) and out["objects"]


def test_fuzz_readers_never_raise_anything_else():
    import random
    rng = random.Random(11)
    good = ["Please move the book in the large red box (box 0) to the table.", "Toggle the one on the table on.",
            "Can you put it over there.", "Clean up the dusty receptacle on the table.", "Soak it.",
            "Could you turn the lamp on, please?", "Put the book on the table on top of the counter"]
    words = ["the", "it", "on", "up", "to", "over", "there", "put", "toggle", "clean", "(", ")", "box", "0", "."]
    texts = ["", ".", "on", "put", "toggle on.", "put it to the.", "turn on", "over there"]
    for _ in range(250):
        s = rng.choice(good).split()
        for _ in range(rng.randint(1, 3)):
            i = rng.randrange(len(s) + 1)
            op = rng.randrange(3)
            if op == 0 and s:
                del s[min(i, len(s) - 1)]
            elif op == 1:
                s.insert(i, rng.choice(words))
            else:
                s = s[:i]
        texts.append(" ".join(s))
    for t in texts:
        try:
            r = parse_task(t, W)
            assert isinstance(r, Reading)
        except SentenceError:
            pass
        for world in (W, None):
            assert isinstance(read_task(t, world).reading, Reading)


def test_resolve_reading_names_a_bare_destination():
    from symbolic_fiser.language import resolve_reading
    r = parse_task("Move the book to the tray.")  # no world: the type as written
    assert r.argument == "tray" and r.description.level is None
    got = resolve_reading(r, W)
    assert got.argument == "tray#0" and got.description == Utterance("book", "type")


def test_lexicon_task_words_are_the_domains_kinds_and_verbs():
    from symbolic_fiser.language.lexicon import destination_words, task_words
    words = task_words()
    for phrase, w in words.items():
        kind = kind_of(w.kind)
        Reading(kind, Utterance(), w.verb if kind.argument == "verb" else None)  # a valid reading
    for verb, v in task_domain().verbs.items():  # the benchmark's own words are there, with their particle
        assert words[(verb + " " + v.particle).strip()].verb == verb
    assert words["cut up"].verb == "slice" and words["switching on"].verb == "toggle"
    assert words["place"].kind == "move_to" and words["grab"].kind == "bring_me"
    dest = destination_words()
    assert dest["into"] is True and dest["over there"] is False
