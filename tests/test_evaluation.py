import re
import json
import shutil

import pytest

from symbolic_fiser.cli import main
from symbolic_fiser.demo import DEFAULT_AGENT, demo_episodes, embedded_episodes
from symbolic_fiser.evaluation import metrics as metrics_mod
from symbolic_fiser.evaluation import run_eval, summarize
from conftest import DEV, needs_dev


@pytest.fixture
def folder(tmp_path):
    d = tmp_path / "episodes"
    d.mkdir()
    for p in embedded_episodes():
        shutil.copy(p, d / p.name)
    (d / "zz-broken.json").write_text("{oops")
    return d


def test_eval_summary_shape_and_failures(folder, tmp_path, capsys):
    out, summ = tmp_path / "pred.jsonl", tmp_path / "s.json"
    assert main(["eval", str(folder), "--agent", "oracle", "--out", str(out), "--json", str(summ)]) == 0
    s = json.loads(summ.read_text())
    assert set(s) == {"agent", "n", "levels", "kinds", "ms_per_episode", "failures"}
    assert s["agent"] == "oracle" and s["n"] == 3
    assert set(s["levels"]) == {"1", "2", "3", "4", "all"}
    assert s["levels"]["all"] == {"n": 3, "success_at_demo": 1.0, "success_at_40": 1.0, "object_accuracy": 1.0,
                                  "fail_sentence": 0.0, "fail_goal": 0.0, "fail_object": 0.0, "fail_plan": 0.0}
    empty = {"n": 0, "success_at_demo": None, "success_at_40": None, "object_accuracy": None,
             "fail_sentence": None, "fail_goal": None, "fail_object": None, "fail_plan": None}
    assert s["levels"]["4"] == empty
    assert list(s["kinds"]) == ["bring_me"] and s["kinds"]["bring_me"]["levels"] == s["levels"]
    assert s["ms_per_episode"].keys() == {"median", "p95", "timed"} and s["ms_per_episode"]["timed"] == 3
    assert len(s["failures"]) == 1 and s["failures"][0]["episode"] == "zz-broken.json"
    assert "<json>" in s["failures"][0]["error"]
    lines = [json.loads(l) for l in out.read_text().splitlines()]
    assert [l["episode"] for l in lines] == sorted(p.name for p in folder.glob("*.json"))
    assert all(set(l) == {"agent", "episode", "actions", "target", "kind", "level", "metrics", "errors"}
               for l in lines)
    assert all(l["agent"] == "oracle" for l in lines)
    broken = [l for l in lines if l["episode"] == "zz-broken.json"][0]
    assert broken["level"] is None and broken["metrics"] == {} and "<json>" in broken["errors"][0]
    table = capsys.readouterr().out
    assert "success_at_demo" in table and "  all" in table


def test_jobs_and_limit_do_not_change_results(folder):
    one = run_eval([folder], "random", jobs=1, progress=False)
    two = run_eval([folder], "random", jobs=2, progress=False)
    assert [r.prediction() for r in one] == [r.prediction() for r in two]
    assert len(run_eval([folder], "random", limit=2, progress=False)) == 2


def test_extra_registered_metric_is_averaged_per_level(folder):
    @metric_named("plan_steps")
    def plan_steps(episode, decision, outcome):
        return {"plan_steps": float(len(decision.actions)), "never": None}

    try:
        s = summarize(run_eval([folder], "oracle", progress=False), "oracle")
    finally:
        metrics_mod.METRICS.pop("plan_steps")
    assert s["levels"]["all"]["plan_steps"] == pytest.approx(5.0)
    assert s["levels"]["all"]["never"] is None


def metric_named(name):
    return metrics_mod.metric(name=name)


def test_broken_metric_and_agent_are_recorded_not_raised(folder):
    @metric_named("broken")
    def broken(episode, decision, outcome):
        raise RuntimeError("boom")

    try:
        s = summarize(run_eval([folder], "oracle", progress=False), "oracle")
    finally:
        metrics_mod.METRICS.pop("broken")
    assert s["levels"]["all"]["success_at_demo"] == 1.0
    assert sum("metric broken: RuntimeError: boom" in f["error"] for f in s["failures"]) == 3


def test_progress_bar_goes_to_stderr(folder, capsys):
    assert main(["eval", str(folder), "--agent", "random", "--progress"]) == 0
    err = capsys.readouterr().err
    assert "eval random [" in err and "4/4" in err


def test_eval_unknown_agent_or_path(folder, capsys):
    assert main(["eval", str(folder), "--agent", "nobody"]) == 2
    assert main(["eval", str(folder / "missing.json"), "--agent", "oracle"]) == 2
    assert "no such file" in capsys.readouterr().err


def test_run_command(capsys):
    ep = embedded_episodes()[0]
    assert main(["run", str(ep), "--agent", "oracle"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1].startswith("give ") and len(lines) >= 4
    assert main(["run", str(ep), "--agent", "oracle", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["actions"] == lines and d["outcome"]["success_at_demo"] is True and "info" in d


def test_demo_command(capsys):
    assert main(["demo"]) == 0
    out = capsys.readouterr().out
    assert f"agent: {DEFAULT_AGENT}" in out
    shipped = demo_episodes()
    assert len(shipped) >= 4 and all(p.name.startswith("task-bring_me-") for p in shipped)
    assert out.count("== task-bring_me-") == len(shipped)
    assert "said:" in out and "chose:" in out and "did:" in out
    assert "goals it inferred from the actions" in out and "listener (" in out
    m = re.search(r"(\d+)/(\d+) episodes solved", out)
    assert m and int(m.group(2)) == len(shipped) and int(m.group(1)) >= 1


def test_embedded_episodes_are_rebuilt_identically(tmp_path):
    from symbolic_fiser.demo.build import build
    for p in build(tmp_path):
        shipped = next(e for e in embedded_episodes() if e.name == p.name)
        assert p.read_text() == shipped.read_text(), p.name


def test_embedded_episodes_have_the_v2_keys():
    keys = {"goal_idx", "task_idx", "initial_object_dict", "current_object_dict", "_goal", "action_list",
            "_meaning", "utterance", "_possible_solution", "_objects_in_utterance", "_objects_in_meaning",
            "_useful_objects", "level", "_rsa_meaning", "_objects_in_rsa_meaning", "_subgoal", "demo_actions",
            "demo_observations_partially", "demo_observations_fully", "task_description"}
    for p in embedded_episodes():
        assert set(json.loads(p.read_text())) == keys, p.name


@needs_dev
def test_oracle_solves_every_dev_episode_in_two_jobs():
    s = summarize(run_eval([DEV], "oracle", jobs=2, progress=False), "oracle")
    assert s["n"] == 668 and not s["failures"]
    for lv in ("1", "2", "3", "4", "all"):
        assert s["levels"][lv]["success_at_demo"] == 1.0, lv


def test_metric_modules_are_discovered():
    import pkgutil
    import sys
    from pathlib import Path
    import symbolic_fiser.evaluation as ev
    mods = [m.name for m in pkgutil.iter_modules([str(Path(ev.__file__).parent)]) if m.name.endswith("_metrics")]
    assert all(f"symbolic_fiser.evaluation.{m}" in sys.modules for m in mods)
    assert "success" in metrics_mod.METRICS


def test_paraphrase_option_changes_the_sentence_deterministically(folder):
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.evaluation.loop import paraphrased
    ep = load_episode(embedded_episodes()[0])
    a, b = paraphrased(ep, 3), paraphrased(ep, 3)
    assert a.observation.sentence == b.observation.sentence
    assert a.observation.world is ep.observation.world and a.truth is ep.truth
    sentences = {paraphrased(ep, s).observation.sentence for s in range(8)}
    assert len(sentences - {ep.observation.sentence}) >= 2
    one = run_eval([folder], "oracle", jobs=1, progress=False, paraphrase_seed=5)
    two = run_eval([folder], "oracle", jobs=2, progress=False, paraphrase_seed=5)
    assert [r.prediction() for r in one] == [r.prediction() for r in two]
