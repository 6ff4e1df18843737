"""The generator's instruction kinds (spec section 10): choosing (kind, goal) pairs, the robot's operators and the
rewards of (object, argument) pairs, meanings and utterances with their argument, the sentences per kind, and
move_to episodes end to end (they load, and the game replays their expert to the goal)."""
import json

import numpy as np
import pytest

from symbolic_fiser.generation.kinds import load_tasks, parse_goals, parse_kinds
from symbolic_fiser.kinds import KINDS, kind_of
from symbolic_fiser.generation.operators import (PairUsefulness, pair_usefulness, positions, relevant_world,
                                                 robot_ops)
from symbolic_fiser.generation.run import dumps, generate, generate_to
from symbolic_fiser.generation.speech import kind_prior, kind_rsa, speak_kind
from symbolic_fiser.generation.text import kind_sentence
from symbolic_fiser.language import Utterance, literal_objects
from symbolic_fiser.language.speaking import hardness_level
from symbolic_fiser.logic import read_benchmark_goal
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.world import Obj

from gen_worlds import books_world, loc, thing, world
from helpers_generation import assert_demo_reaches_goal

TASKS = load_tasks()
KNOWN = (2, 3, 24, 25, 26, 30, 31, 32, 33, 35, 36, 46, 52, 53, 54, 55, 56, 57, 58, 60, 62, 63, 64, 65, 66)
PARTICLES = {v.name: v.particle for v in TASKS.verbs.values()}


# -- choosing pairs -----------------------------------------------------------------------------------------------
def test_goal_and_kind_specs():
    assert parse_goals(None, KNOWN, TASKS) is None
    assert parse_goals("0,4,15", KNOWN, TASKS) == (0, 4, 15)
    assert parse_goals("30-33,2,31", KNOWN, TASKS) == (30, 31, 32, 33, 2)
    assert parse_goals("all", KNOWN, TASKS) == KNOWN
    assert parse_goals("v2", KNOWN, TASKS) == KNOWN
    assert parse_goals("benchmark", KNOWN, TASKS) == tuple(range(69))
    for bad in ("4-x", "9-3", "a", ","):
        with pytest.raises(ValueError):
            parse_goals(bad, KNOWN, TASKS)
    assert parse_kinds(None) == ("bring_me",)
    assert parse_kinds("move_to,bring_me,move_to") == ("move_to", "bring_me")
    assert parse_kinds("all") == ("bring_me", "move_to", "change_state")
    with pytest.raises(ValueError, match="unknown task kind 'give'"):
        parse_kinds("give")


def test_kinds_as_data():
    k = {k.name: k for k in KINDS}
    assert (k["bring_me"].meaning_cost, k["move_to"].meaning_cost, k["change_state"].meaning_cost) == (0, 2, 4)
    assert k["move_to"].unsaid_argument and not k["change_state"].unsaid_argument
    assert k["bring_me"].subclass_meanings and not k["move_to"].subclass_meanings
    assert PARTICLES == {"toggle": " on", "heat": " up", "cool": " down", "slice": " up", "soak": "", "clean": " up"}


def test_the_run_cycles_kind_goal_pairs():
    eps = generate(None, 5, 3, goals=[30, 54], kinds=["bring_me", "move_to"])
    assert [(e["_meaning"][0], e["goal_idx"], e["task_idx"]) for e in eps] == [
        ("bring_me", 30, 0), ("bring_me", 54, 0), ("move_to", 30, 0), ("move_to", 54, 0), ("bring_me", 30, 1)]
    # bring_me episodes do not depend on whether other kinds are in the run at the same index
    alone = generate(None, 2, 3, goals=[30, 54])
    assert [dumps(e) for e in eps[:2]] == [dumps(e) for e in alone]


# -- the robot's operators and the pairs' rewards -----------------------------------------------------------------
def test_move_to_operators_and_useful_pairs():
    w = books_world()
    sg = Subgoal("forall", "book", "inside", "box#0", "box")
    assert positions(w, [sg]) == ["box#0"]
    names, places = relevant_world(w, [sg])
    # the books and the notebook (same subclass), the box, their containers; places: those that hold things
    assert names == {"book#0", "book#1", "book#2", "notebook#0", "box#0", "bed", "cabinet", "table"}
    assert places == ["floor", "table", "bed", "cabinet", "box#0"]
    ops = robot_ops(kind_of("move_to"), w, [sg], TASKS)
    pairs = {(o.obj, o.argument) for o in ops}
    assert ("book#2", "box#0") in pairs and ("book#0", "floor") in pairs and ("notebook#0", "box#0") in pairs
    assert ("box#0", "box#0") not in pairs and ("box#0", "floor") in pairs
    op = next(o for o in ops if (o.obj, o.argument) == ("book#2", "box#0"))
    assert op.after["book#2"].container == "box#0" and op.after["book#2"].relation == "inside"
    use = pair_usefulness(kind_of("move_to"), w, [sg], 14, TASKS)
    assert set(use.useful) == {("book#0", "box#0"), ("book#1", "box#0"), ("book#2", "box#0")}
    for p in use.useful:  # moving a book into the box saves its pick, put and the moves it needed
        assert -use.h_now < use.rewards[p] < 0
    assert use.rewards[("book#0", "floor")] == -14  # not a position of the goal: pruned, -remaining steps
    assert set(use.ops) == {p for p in pairs if p[1] == "box#0" and p[0] != "box#0"}
    # with fewer remaining steps than the relaxed cost, every pruned pair beats -h_now (the benchmark's quirk)
    short = pair_usefulness(kind_of("move_to"), w, [sg], use.h_now - 1, TASKS)
    assert ("book#0", "floor") in short.useful and ("notebook#0", "box#0") not in short.useful


def test_a_receptacle_goes_only_onto_a_location():
    w = books_world()
    sg = Subgoal("forall", "box", "ontop", "shelf", "shelf")
    sg2 = Subgoal("forall", "book", "inside", "box#1", "box")
    pairs = {(o.obj, o.argument) for o in robot_ops(kind_of("move_to"), w, [sg, sg2], TASKS)}
    assert ("box#0", "shelf") in pairs and ("box#0", "box#1") not in pairs
    assert ("book#0", "box#1") in pairs and ("book#0", "shelf") in pairs


def test_change_state_operators_follow_the_verbs_data():
    apple = Obj("apple#0", "FOOD", "fruit", "apple", ("sliceable", "cookable", "freezable"), "ontop", "table",
                {"sliced": False, "cooked": False, "frozen": True})
    w = world(loc("floor"), loc("table"), apple)
    ops = robot_ops(kind_of("change_state"), w, [Subgoal("forall", "apple", "ontop", "table", "table")], TASKS)
    by = {o.argument: o.after["apple#0"].states for o in ops if o.obj == "apple#0"}
    assert set(by) == {"heat", "cool", "slice"}
    assert by["heat"] == {"sliced": False, "cooked": True, "frozen": False}
    assert by["slice"]["sliced"] and by["cool"]["frozen"] and not by["cool"]["cooked"]
    # locations among the positions get the verbs their abilities allow ("clean": dusty/stainable)
    assert any(o.obj == "table" and o.argument == "clean" for o in ops)


# -- meanings, utterances, the speaker ----------------------------------------------------------------------------
def _use(pairs_rewards, h_now=10):
    return PairUsefulness(h_now, dict(pairs_rewards), tuple(pairs_rewards), {})


def test_move_to_meanings_have_no_subclass_level_and_unsaid_utterances():
    w = books_world()
    use = _use({("book#0", "box#0"): -3, ("book#1", "box#0"): -3, ("book#2", "box#0"): -5,
                ("book#0", "box#1"): -6})
    kind = kind_of("move_to")
    prior = kind_prior(kind, w, use, ["box#0", "box#1"])
    assert prior.p.sum() == pytest.approx(1.0) and (prior.p > 0).all()
    assert not (prior.space.level[prior.desc] == 2).any()  # no "paper_product" meanings
    for d, a in zip(prior.desc, prior.arg):  # every matched object useful with that destination
        ok = {n for n, x in use.useful if x == ["box#0", "box#1"][a]}
        assert set(prior.space.objects(int(d))) <= ok
    rsa = kind_rsa(kind, prior)
    assert (rsa.u_arg == -1).any() and (rsa.u_arg >= 0).any()
    for c in range(len(rsa.costs)):  # saying the destination costs one more than leaving it out
        base = rsa.utterances.costs[rsa.u_desc[c]]
        assert rsa.costs[c] == base + (1 if rsa.u_arg[c] >= 0 else 0)
    for k in range(len(prior.p)):
        for c in np.flatnonzero(rsa.truth[k]):
            assert rsa.u_arg[c] in (-1, prior.arg[k])
    # the same prior with bring_me's enumeration would have subclass-level meanings too
    spoken = [speak_kind(kind, w, use, ["box#0", "box#1"], np.random.default_rng(s)) for s in range(40)]
    for sp in spoken:
        assert all(a == sp.argument for _, a in sp.meant)
        names = literal_objects(sp.utterance, w)
        if sp.said_argument is None:
            assert sp.in_utterance == tuple((n, a) for a in ("box#0", "box#1") for n in names)
        else:
            assert sp.in_utterance == tuple((n, sp.said_argument) for n in names)
        assert sp.level == hardness_level(use.useful, sp.meant, sp.in_utterance, sp.in_reading)
    assert {sp.said_argument for sp in spoken} >= {None}


def test_change_state_speaker_always_says_the_verb():
    a0 = Obj("apple#0", "FOOD", "fruit", "apple", ("sliceable",), "ontop", "table", {"sliced": False})
    a1 = Obj("apple#1", "FOOD", "fruit", "apple", ("sliceable",), "ontop", "bed", {"sliced": True})
    w = world(loc("floor"), loc("table"), loc("bed"), a0, a1, thing("book#0", "book", "table"))
    use = _use({("apple#0", "slice"): -2})
    kind = kind_of("change_state")
    for s in range(20):
        sp = speak_kind(kind, w, use, list(TASKS.verbs), np.random.default_rng(s))
        assert sp.argument == "slice" and sp.said_argument == "slice"
        assert sp.meant == (("apple#0", "slice"),)
        assert set(sp.in_utterance) >= {("apple#0", "slice")}
        assert all(a == "slice" for _, a in sp.in_utterance)


# -- sentences and the expert -------------------------------------------------------------------------------------
class _Fixed:
    """An rng whose integers() always returns the given choice."""

    def __init__(self, k=0):
        self.k = k

    def integers(self, n):
        return self.k % n


def test_sentences_per_kind():
    w = books_world()
    that, clean = Utterance(), Utterance.from_dict({"dusty": False})
    assert kind_sentence("move_to", that, None, w, _Fixed(0), PARTICLES) == "Put it over there."
    assert kind_sentence("move_to", clean, "box#1", w, _Fixed(1), PARTICLES) == \
        "Please put the clean one to the large blue box (box 1)."
    assert kind_sentence("move_to", that, "shelf", w, _Fixed(2), PARTICLES) == "Can you move it to the shelf."
    assert kind_sentence("change_state", that, "soak", w, _Fixed(1), PARTICLES) == "Please soak it."
    assert kind_sentence("change_state", Utterance.from_dict({"sliced": False}), "slice", w, _Fixed(0),
                         PARTICLES) == "Slice the unsliced one up."  # 16 characters: the particle goes last
    long = Utterance.from_dict({"soaked": False, "dusty": True})
    assert kind_sentence("change_state", long, "clean", w, _Fixed(0), PARTICLES) == \
        "Clean up the not soaked, dusty one."  # 24 characters: the particle follows the verb
    with pytest.raises(ValueError):
        kind_sentence("bring_me", that, None, w, _Fixed(0), PARTICLES)


def test_the_expert_of_a_kind_is_the_benchmarks_recipe_else_the_planner():
    from symbolic_fiser.generation.general import kind_expert
    w = books_world()
    move_to = kind_of("move_to")
    assert kind_expert(w, move_to, "book#2", "box#0") == [
        "move to cabinet", "open cabinet", "pick up book 2", "move to table", "open box 0", "put book 2 into box 0"]
    assert kind_expert(w, move_to, "book#0", "shelf") == ["move to bed", "pick up book 0", "move to shelf",
                                                          "put book 0 onto shelf"]
    # slicing needs a knife: the scene has none, so neither the recipe nor the planner has a demo
    apple = Obj("apple#0", "FOOD", "fruit", "apple", ("sliceable",), "ontop", "table", {"sliced": False})
    assert kind_expert(w.with_object(apple), kind_of("change_state"), "apple#0", "slice") is None


# -- move_to episodes end to end ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def move_to_episodes():
    return generate(None, 25, 11, kinds=["move_to"])  # one per v2 goal


def test_move_to_episodes_load_and_the_game_replays_their_expert(move_to_episodes, tmp_path):
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.generation.run import write
    paths = write(move_to_episodes, tmp_path)
    assert all(p.name.startswith("task-move_to-") for p in paths)
    for p, raw in zip(paths, move_to_episodes):
        ep = load_episode(p)
        t = ep.truth
        dest = t.argument
        assert t.kind == "move_to"
        assert dest in positions(ep.observation.world, read_benchmark_goal(t.goal))
        assert all(a == dest for _, a in t.meant_pairs) and t.meant_pairs
        useful = {tuple(x) for x in raw["_useful_objects"]}
        assert set(t.meant_pairs) <= useful
        au = {tuple(x) for x in raw["_objects_in_utterance"]}
        assert set(t.meant_pairs) <= au
        said = raw["utterance"][2]
        assert ep.observation.sentence.endswith(" over there." if said is None else ".")
        assert raw["level"] == hardness_level(useful, t.meant_pairs, au,
                                              {tuple(x) for x in raw["_objects_in_rsa_meaning"]})
        assert_demo_reaches_goal(p, t.demo_actions)


def test_move_to_level_mix_is_not_degenerate(move_to_episodes):
    levels = {e["level"] for e in move_to_episodes}
    assert 2 in levels and len(levels) >= 2
    assert any(e["utterance"][2] is None for e in move_to_episodes)


def test_generate_command_with_kinds(tmp_path, capsys):
    from symbolic_fiser.cli import main
    from symbolic_fiser.generation.placement import DEFAULT_DOMAIN
    out = tmp_path / "k"
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "3", "--seed", "2", "--kinds", "bring_me,move_to",
                 "--goals", "30-31", "--out", str(out), "--quiet"]) == 0
    names = sorted(p.name.rsplit("-", 1)[0] for p in out.glob("task-*.json"))
    assert names == ["task-bring_me-30-0", "task-bring_me-31-0", "task-move_to-30-0"]
    assert json.loads((out / ".generate-settings").read_text())["kinds"] == ["bring_me", "move_to"]
    # resume: the same settings go on (nothing made twice), other kinds are refused
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "4", "--seed", "2", "--kinds", "bring_me,move_to",
                 "--goals", "30-31", "--out", str(out), "--quiet", "--resume"]) == 0
    assert len(list(out.glob("task-*.json"))) == 4
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "4", "--seed", "2", "--kinds", "move_to",
                 "--goals", "30-31", "--out", str(out), "--quiet", "--resume"]) == 1
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "1", "--kinds", "fetch", "--out", str(out)]) == 2
    assert "unknown task kind" in capsys.readouterr().err
