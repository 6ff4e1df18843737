import json

import pytest

from conftest import DEV, needs_dev

logic = pytest.importorskip("symbolic_fiser.logic")
needs_goals = pytest.mark.skipif(not hasattr(logic, "ground_all"), reason="the goal language is not merged yet")

EPISODE = DEV / "task-bring_me-26-0-2.json"


@needs_dev
@needs_goals
def test_explain_text_on_a_real_episode(capsys):
    from symbolic_fiser.cli import main
    assert main(["explain", str(EPISODE)]) == 0
    out = capsys.readouterr().out
    assert "Human actions and the belief after each" in out
    assert "The belief moved most at action" in out
    assert "Remaining sub-goal (QSVO)" in out and "Useful objects" in out


@needs_dev
@needs_goals
def test_explain_json_on_a_real_episode(capsys):
    from symbolic_fiser.cli import main
    from symbolic_fiser.episode import load_episode
    assert main(["explain", str(EPISODE), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    ep = load_episode(EPISODE)
    assert len(rep["steps"]["steps"]) == len(ep.observation.actions)
    assert len(rep["goals"]["top_goals"]) == 5
    assert abs(sum(g["p"] for g in rep["goals"]["top_goals"]) - 1) < 0.5 or rep["goals"]["top_goals"][0]["p"] > 0
    assert rep["useful"]["useful"]


@needs_dev
@needs_goals
def test_explain_plot_needs_matplotlib_or_draws(tmp_path):
    from symbolic_fiser.cli import main
    out = tmp_path / "p.png"
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        with pytest.raises(SystemExit, match="matplotlib"):
            main(["explain", str(EPISODE), "--plot", str(out)])
    else:
        assert main(["explain", str(EPISODE), "--plot", str(out)]) == 0 and out.stat().st_size > 0


def test_explain_sections_are_extensible():
    from symbolic_fiser.commands import explain
    names = [n for n, _ in explain.SECTIONS]
    assert names[:3] == ["steps", "goals", "useful"]


def test_explain_bad_file_is_a_clear_error(tmp_path, capsys):
    from symbolic_fiser.cli import main
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    assert main(["explain", str(bad)]) == 2
    assert "bad.json" in capsys.readouterr().err


@needs_dev
@needs_goals
def test_explain_shows_the_agents_own_decision(capsys):
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.cli import main
    from symbolic_fiser.episode import load_episode
    assert main(["explain", str(EPISODE), "--json", "--goal-space", "v2"]) == 0
    rep = json.loads(capsys.readouterr().out)
    decision = get("fiser", goal_space="v2").act(load_episode(EPISODE).observation)
    assert rep["decision"]["target"] == decision.target and rep["decision"]["actions"] == decision.actions
    assert rep["listener"]["table"] == decision.info["listener"]["table"]  # the listener fiser decided with
    assert rep["sentence"]["qsvo"] and rep["sentence"]["top_goals"]
    assert main(["explain", str(EPISODE), "--goal-space", "v2"]) == 0
    out = capsys.readouterr().out
    assert "After the sentence" in out and "hand over: " + decision.target in out


@needs_dev
@needs_goals
def test_explain_with_a_privileged_or_goalless_agent_and_a_bad_name(capsys):
    from symbolic_fiser.cli import main
    assert main(["explain", str(EPISODE), "--agent", "goal-oracle", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["decision"]["target"] and rep["listener"]["table"] and rep["sentence"] is None
    assert main(["explain", str(EPISODE), "--agent", "heuristic", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["listener"] is None and rep["decision"]["target"]
    assert main(["explain", str(EPISODE), "--agent", "nosuch"]) == 2
    assert "unknown agent 'nosuch'" in capsys.readouterr().err


@needs_dev
@needs_goals
def test_explain_shows_the_rerankers_gate_and_the_symbolic_side(capsys):
    pytest.importorskip("symbolic_fiser.language.reranker")
    from symbolic_fiser.cli import main
    assert main(["explain", str(EPISODE), "--agent", "fiser-rerank", "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    rr = rep["decision"]["reranker"]
    assert rr["reason"] and rr["table"]
    assert rep["listener"]["table"], "fiser's listener table travels with the reranker's decision"
    assert rep["sentence"]["qsvo"]
    assert main(["explain", str(EPISODE), "--agent", "fiser-rerank"]) == 0
    assert "the symbolic choice" in capsys.readouterr().out


def test_plot_labels_tell_goals_of_one_template_apart():
    from symbolic_fiser.commands.plot_labels import goal_labels

    keys = ["37: exists alarm inside backpack#1 & exists notebook inside backpack#1 & exists pen inside backpack#1",
            "37: exists marker inside backpack#1 & exists notebook inside backpack#1 & exists pen inside backpack#1",
            "3: forall book inside box#1"]
    labels, shared = goal_labels(keys[:2])
    assert labels == ["37: exists alarm inside backpack#1", "37: exists marker inside backpack#1"]
    assert shared == "exists notebook inside backpack#1 & exists pen inside backpack#1"
    labels, shared = goal_labels(keys)
    assert shared == "" and len(set(labels)) == 3 and labels[2] == "3: forall book inside box#1"


def test_plot_labels_stay_unique_when_cut():
    from symbolic_fiser.commands.plot_labels import goal_labels

    keys = ["5: " + "x" * 100 + "a", "5: " + "x" * 100 + "b"]  # one sub-goal each, alike for 100 characters
    labels, _ = goal_labels(keys, width=40)
    assert len(set(labels)) == 2 and all(len(lab) <= 40 for lab in labels)


@needs_dev
def test_plot_labels_name_each_human_action():
    from symbolic_fiser.commands.explain import build
    from symbolic_fiser.commands.plot_labels import plot_labels

    ctx = build(EPISODE)
    labels = plot_labels(ctx.posterior, [0])
    acts = ctx.episode.observation.actions
    assert len(labels.xticks) == len(acts) + 1 and labels.xticks[0] == "prior"
    assert labels.xticks[1].startswith("1. ") and len(labels.xticks[1]) > 4
