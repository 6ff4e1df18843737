"""The generator end to end: episodes the project's loader and simulator read, determinism across --jobs,
meanings / speaker / text on small cases, the fidelity table."""
import json

import numpy as np
import pytest

from symbolic_fiser.actions.human import HumanAction
from symbolic_fiser.generation.text import action_line, expert_demo, task_description

from gen_worlds import books_world
from helpers_generation import generated_across_hash_seeds

language = pytest.importorskip("symbolic_fiser.language")
if not hasattr(language, "MeaningSpace"):
    pytest.skip("the language part (meanings, RSA, surface text) is not merged yet", allow_module_level=True)

from symbolic_fiser.actions.robot import Simulator  # noqa: E402
from symbolic_fiser.episode import episode_from_dict, load_episode  # noqa: E402
from symbolic_fiser.generation.pipeline import Generator, generate_episode  # noqa: E402
from symbolic_fiser.language.speaking import hardness_level  # noqa: E402
from symbolic_fiser.generation.run import dumps, generate, write  # noqa: E402
from symbolic_fiser.generation.useful import usefulness  # noqa: E402
from symbolic_fiser.language import (MeaningSpace, Pragmatics, Utterance, literal_objects,  # noqa: E402
                                     meaning_prior, speaker, surface_text)
from symbolic_fiser.logic import read_benchmark_goal, read_benchmark_subgoal  # noqa: E402
from symbolic_fiser.logic.subgoal import Subgoal  # noqa: E402


@pytest.fixture(scope="module")
def gen():
    return Generator.load()


@pytest.fixture(scope="module")
def episodes(gen):
    return [generate_episode(gen, 11, i) for i in range(25)]  # one per goal


# -- texts ------------------------------------------------------------------------------------------------------
def test_action_lines_in_the_benchmarks_wording():
    cases = [
        ({"name": "human-move", "arguments": ["h", "floor", "shelf"]}, "Human moves to the shelf."),
        ({"name": "human-open-receptacle-at-location", "arguments": ["h", "package#0", "shelf"]},
         "Human opens the package 0 at the shelf."),
        ({"name": "human-pick-up-from-receptacle-at-location", "arguments": ["h", "notebook#1", "package#0", "shelf"]},
         "Human picks up the notebook 1 from the package 0 at the shelf."),
        ({"name": "human-put-inside-receptacle-at-location", "arguments": ["h", "notebook#1", "box#0", "table"]},
         "Human puts the notebook 1 into the box 0."),
        ({"name": "human-pick-up-at-location", "arguments": ["h", "dish#0", "cabinet"]},
         "Human picks up the dish 0 at the cabinet."),
        ({"name": "human-open-location", "arguments": ["h", "dishwasher"]}, "Human opens the dishwasher."),
        ({"name": "human-put-ontop-location", "arguments": ["h", "lettuce#2", "table"]},
         "Human puts the lettuce 2 on the table."),
        ({"name": "human-put-inside-location", "arguments": ["h", "jar#1", "sink"]}, "Human puts the jar 1 into the sink."),
    ]
    for d, text in cases:
        assert action_line(HumanAction.from_dict(d)) == text
    acts = [HumanAction.from_dict(cases[0][0])]
    assert task_description(acts, "Give me that.") == (
        "\nThe human agent has taken a list of actions towards a goal, which includes:\n"
        "Human moves to the shelf.\nHuman stops and says, 'Give me that.'\n")


def test_expert_demo_opens_what_is_closed_and_names_unique_types_bare():
    w = books_world()
    assert expert_demo(w, "book#2") == ["move to cabinet", "open cabinet", "pick up book 2", "move to human",
                                        "give book 2 to human"]
    assert expert_demo(w, "notebook#0") == ["move to table", "pick up notebook", "move to human",
                                            "give notebook to human"]
    w2 = w.with_object(w["book#0"].placed("inside", "box#0"))
    assert expert_demo(w2, "book#0") == ["move to table", "open box 0", "pick up book 0 from box 0",
                                         "move to human", "give book 0 to human"]


def test_sentence_text_small_cases():
    w = books_world()
    assert surface_text(Utterance(), w) == "Give me that."
    u = Utterance.from_dict({"type": "book", "dusty": True})
    assert surface_text(u, w) == "Give me the dusty book."
    u = Utterance.from_dict({"class": "THING", "ontop": "bed"})
    assert surface_text(u, w) == "Give me the thing on the bed."
    u = Utterance.from_dict({"inside": "box#0", "dusty": False})
    assert surface_text(u, w) == "Give me the clean one in the large red box (box 0)."


# -- meanings and the speaker on a small case --------------------------------------------------------------------
def test_meanings_and_speaker_on_a_small_case():
    w = books_world()
    sg = Subgoal("forall", "book", "inside", "box#0", "box")
    use = usefulness(w, [sg], remaining_steps=14)
    assert set(use.useful) == {"book#0", "book#1", "book#2"}  # every book still to move; not the notebook
    space = MeaningSpace(w, generators=use.useful)
    prior = meaning_prior(space, use.useful_rewards())
    assert prior.sum() == pytest.approx(1.0)
    for i in np.flatnonzero(prior):  # a possible meaning matches only useful objects
        assert set(space.objects(i)) <= set(use.useful)
    best = int(np.argmax(prior))
    # all three books are equally useful but book#0/#1 (on the bed, nearer together) save more: the most
    # probable meaning is about books, and "that" is the cheapest thing to say for it
    assert set(space.objects(best)) <= {"book#0", "book#1", "book#2"}
    prag = Pragmatics(space, prior)
    said = [speaker(prag, best, np.random.default_rng(s)) for s in range(30)]
    for u in said:  # the speaker only says what is literally true of every object the meaning picks out
        assert set(space.objects(best)) <= set(literal_objects(u, w))
        assert u.n_keys <= space.description(best).n_keys
    assert speaker(prag, best, np.random.default_rng(1)) == speaker(prag, best, np.random.default_rng(1))


def _level(am, au, ag, ar):
    return hardness_level(useful=ag, meant=am, in_utterance=au, in_reading=ar)


def test_level_rule():
    assert _level(["a"], ["a"], ["a", "b"], ["a"]) == 1
    assert _level(["a"], ["a", "c"], ["a", "b"], ["a"]) == 2
    assert _level(["a"], ["a", "b", "c"], ["a", "b"], ["a"]) == 3
    assert _level(["a"], ["a", "b", "c"], ["a", "b"], ["a", "b"]) == 4


# -- generated episodes ------------------------------------------------------------------------------------------
def test_generated_episodes_load_and_are_consistent(episodes, tmp_path):
    sim = Simulator()
    for ep in episodes:
        text = dumps(ep)
        e = episode_from_dict(json.loads(text), path=tmp_path / "x.json")
        obs, truth = e.observation, e.truth
        assert obs.initial_world.objects == truth.initial_world.objects  # rewinding the actions gives the initial scene
        assert len(obs.actions) >= 3 and obs.world.human_holding is None
        assert 1 <= truth.level <= 4 and truth.meant
        assert set(truth.meant) <= set(truth.useful)
        assert set(truth.meant) <= set(truth.in_utterance)
        if truth.level == 3:
            assert set(truth.meant) == set(truth.useful) & set(truth.in_rsa_meaning)
        assert len(truth.possible_solution) > len(obs.actions)
        assert [a.to_dict() for a in truth.possible_solution[:len(obs.actions)]] == ep["action_list"]
        sub = read_benchmark_subgoal(truth.subgoal)
        assert sub in read_benchmark_goal(truth.goal)
        assert literal_objects(Utterance.from_dict(ep["utterance"]), obs.world) == list(truth.in_utterance)
        # the expert's demo hands over a meant object in our simulator
        run = sim.run(sim.start(obs.world), truth.demo_actions, targets=truth.meant)
        assert run.succeeded_within(len(truth.demo_actions))
        assert obs.sentence.endswith(".") and obs.sentence[0].isupper()


def test_deterministic_whatever_the_jobs(tmp_path):
    a = [dumps(e) for e in generate(None, 6, 5, jobs=1)]
    b = [dumps(e) for e in generate(None, 6, 5, jobs=2)]
    assert a == b
    assert a != [dumps(e) for e in generate(None, 6, 6, jobs=1)]
    paths = write(generate(None, 3, 5, jobs=1), tmp_path)
    assert [p.read_text() for p in paths] == a[:3]
    for p in paths:
        assert p.name.startswith("task-bring_me-") and load_episode(p).truth.level is not None


def test_plain_heuristic_option_changes_the_model_not_the_schema():
    plain = generate(None, 3, 5, quirks=False)
    quirky = generate(None, 3, 5)
    assert [list(e) for e in plain] == [list(e) for e in quirky]
    assert [dumps(e) for e in plain] != [dumps(e) for e in quirky]


def test_levels_filter_keeps_only_those_levels():
    eps = generate(None, 2, 3, levels=[1])
    assert [e["level"] for e in eps] == [1, 1]


def test_goals_option_cycles_the_given_goals():
    eps = generate(None, 4, 3, goals=[30, 54])
    assert [e["goal_idx"] for e in eps] == [30, 54, 30, 54]
    assert [e["task_idx"] for e in eps] == [0, 0, 1, 1]
    with pytest.raises(ValueError):
        generate(None, 1, 3, goals=[999])


def test_shipped_demo_set_is_rebuilt_identically_and_solvable(tmp_path):
    from symbolic_fiser.generation.demo_set import DEMO_DIR, build
    shipped = sorted(DEMO_DIR.glob("task-*.json"))
    assert len(shipped) == 12
    levels = sorted(load_episode(p).truth.level for p in shipped)
    assert levels == [1, 1, 1, 2, 2, 2, 3, 3, 3, 4, 4, 4]
    rebuilt = build(tmp_path)
    assert [p.name for p in rebuilt] == [p.name for p in shipped]
    assert all(a.read_bytes() == b.read_bytes() for a, b in zip(rebuilt, shipped))
    sim = Simulator()
    for p in shipped:
        ep = load_episode(p)
        run = sim.run(sim.start(ep.observation.world), ep.truth.demo_actions, targets=ep.truth.meant)
        assert run.succeeded_within(len(ep.truth.demo_actions))


def test_generate_command(tmp_path, capsys):
    from symbolic_fiser.cli import main
    from symbolic_fiser.generation.placement import DEFAULT_DOMAIN
    out = tmp_path / "gen"
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "2", "--seed", "4", "--out", str(out), "--quiet"]) == 0
    files = sorted(out.glob("task-bring_me-*.json"))
    assert len(files) == 2
    assert main(["generate", str(tmp_path / "nowhere"), "--n", "1", "--out", str(out)]) == 2
    assert "placement.json" in capsys.readouterr().err
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "1", "--out", str(out), "--levels", "5"]) == 2
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "1", "--out", str(out), "--goals", "999"]) == 1
    assert "unknown goal ids" in capsys.readouterr().err
    assert main(["generate", str(DEFAULT_DOMAIN), "--n", "2", "--seed", "4", "--out", str(tmp_path / "c"),
                 "--quiet", "--compare", str(out)]) == 0
    table = capsys.readouterr().out
    assert "level 1 %" in table and "|A(g)| mean" in table


def test_placement_errors_name_the_file_and_field(tmp_path):
    from symbolic_fiser.generation.placement import PlacementError, load_placement
    bad = tmp_path / "placement.json"
    bad.write_text('{"classes": [], "hierarchy": {}, "types": {"x": {"class": "THING"}}, "scene": {}, "states": {}}')
    with pytest.raises(PlacementError, match=r"placement.json: field 'types.x.subclass'"):
        load_placement(tmp_path)
    bad.write_text("{not json")
    with pytest.raises(PlacementError, match="not valid JSON"):
        load_placement(bad)


def test_output_does_not_depend_on_the_hash_seed(tmp_path):
    outs = generated_across_hash_seeds(tmp_path, ["--n", "3", "--seed", "8"])
    assert outs[0] == outs[1] and len(outs[0]) == 3


def test_fixed_order_is_one_order_for_the_whole_run():
    from symbolic_fiser.generation.relaxed import location_order
    w = books_world()
    subs = read_benchmark_goal("(and (forall (?x - phyobj) (or (not (type-book ?x)) (ontop ?x shelf))))")
    a, b = location_order(w, subs, key=1), location_order(w, subs, key=1)
    assert a == b and sorted(a.values()) == list(range(len(a)))
    keys = [location_order(w, subs, key=k) for k in range(1, 9)]
    assert len(a) == 5  # bed, cabinet, floor, shelf, table
    assert len({tuple(sorted(o, key=o.get)) for o in keys}) > 1  # another key, another order
    fixed = [dumps(e) for e in generate(None, 3, 5, order_key=1)]
    assert fixed == [dumps(e) for e in generate(None, 3, 5, order_key=1, jobs=2)]
    assert fixed != [dumps(e) for e in generate(None, 3, 5)]
