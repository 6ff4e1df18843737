"""Grounding, GroundedGoal, the benchmark reader, QSVO, and the dev-set check."""
import json
import subprocess
import sys

import pytest

from conftest import ROOT, needs_dev
from symbolic_fiser.logic import (GoalSyntaxError, Subgoal, format_subgoal, goal_key, ground, ground_all,
                                  load_domain, parse_formula, read_benchmark_goal, read_benchmark_subgoal)
from symbolic_fiser.logic.shapes import pattern_of
from symbolic_fiser.world import Obj, World

LOCS = {"floor": "ontop", "table": "ontop", "countertop": "ontop", "sofa": "ontop", "shelf": "ontop",
        "cabinet": "inside", "sink": "inside", "refrigerator": "inside"}
TAX = {"knife": ("TOOL", "cutlery"), "fork": ("TOOL", "cutlery"), "spoon": ("TOOL", "cutlery"),
       "bucket": ("RECEPTACLE", "bucket"), "box": ("RECEPTACLE", "box"), "sugar": ("FOOD", "flavorer"),
       "sauce": ("FOOD", "flavorer"), "cube": ("THING", "plaything"), "book": ("THING", "paper_product"),
       "alarm": ("TOOL", "electrical_device"), "mouse": ("TOOL", "electrical_device")}


def scene(placements: dict[str, tuple[str, str]], states=None) -> World:
    """name -> (relation, container); locations are added."""
    objs = {n: Obj(n, "LOCATION", rel, n, ("has-" + rel,)) for n, rel in LOCS.items()}
    for name, (rel, cont) in placements.items():
        t = name.partition("#")[0]
        cls, sub = TAX[t]
        abil = ("has-inside", "openable") if cls == "RECEPTACLE" else ()
        st = dict((states or {}).get(name, {}))
        if cls == "RECEPTACLE":
            st.setdefault("open", True)
        objs[name] = Obj(name, cls, sub, t, abil, rel, cont, st)
    return World(objs)


@pytest.fixture(scope="module")
def domain():
    return load_domain()


@pytest.fixture
def world():
    return scene({"knife#0": ("ontop", "table"), "fork#0": ("ontop", "table"), "fork#1": ("inside", "cabinet"),
                  "bucket#0": ("ontop", "floor"), "bucket#1": ("ontop", "floor"), "sugar#0": ("ontop", "table"),
                  "box#0": ("ontop", "floor"), "cube#0": ("inside", "box#0"), "alarm#0": ("ontop", "table"),
                  "book#0": ("ontop", "shelf")})


def test_ground_template_24_obeys_slot_rules(domain, world):
    goals = ground(domain.template(24), world, domain)
    # cutlery types present: fork, knife (spoon absent); buckets 0 and 1; flavorer: sugar only
    # {cutlery0 -> bucket#a, cutlery1 -> bucket#b}: 2 type orders x 2 bucket orders = 4 fillings, 2 distinct goals
    assert len(goals) == 2
    for g in goals:
        subj = [s.subject_type for s in g.subgoals]
        tgts = [s.target for s in g.subgoals]
        assert subj[0] != subj[1] and set(subj[:2]) == {"fork", "knife"}  # different indices, different types
        assert tgts[0] != tgts[1] and set(tgts[:2]) == {"bucket#0", "bucket#1"}  # different letters, objects
        assert g.subgoals[2] == Subgoal("forall", "sugar", "inside", None, "bucket")
        assert g.key == goal_key(24, g.subgoals)
    assert len({g.key for g in goals}) == 2


def test_same_index_same_type_and_no_duplicates(domain, world):
    goals = ground(domain.template(30), world, domain)  # [electrical_device]0 three times
    assert [tuple(s.subject_type for s in g.subgoals) for g in goals] == [("alarm",) * 3]
    assert goals[0].qsvos == (("exists", "alarm", "ontop", "table"), ("exists", "alarm", "ontop", "countertop"),
                              ("exists", "alarm", "ontop", "sofa"))
    # 52 needs three different decoration types: none in the scene -> no goal
    assert ground(domain.template(52), world, domain) == []
    # 62: two different paper_product types, only book present -> none
    assert ground(domain.template(62), world, domain) == []
    # 63 and 64: symmetric slots are not enumerated twice; keys unique across everything
    goals = ground_all(domain, world)
    assert len({g.key for g in goals}) == len(goals)


def test_existential_target_must_exist(domain, world):
    (g,) = ground(domain.template(54), world, domain)
    assert g.subgoals == (Subgoal("forall", "cube", "inside", None, "box", True),)
    no_box = scene({"cube#0": ("ontop", "table")})
    assert ground(domain.template(54), no_box, domain) == []
    assert ground(domain.template(66), world, domain) == []  # no ashcan, no snack


def test_satisfied_and_unsatisfied_subgoals(domain, world):
    (g,) = ground(domain.template(54), world, domain)
    assert not g.satisfied(world)  # the box is open
    closed = world.with_object(world["box#0"].with_state("open", False))
    assert g.satisfied(closed) and g.unsatisfied_subgoals(closed) == ()
    (g3,) = [g for g in ground(domain.template(58), world, domain)]
    assert g3.satisfied(world)  # the one book is on the shelf already
    (g36,) = ground(domain.template(36), scene({"book#0": ("ontop", "table"), "knife#0": ("ontop", "table")}),
                    domain) or [None]
    assert g36 is None  # no writing_tool in that scene
    w = scene({"fork#0": ("ontop", "table"), "fork#1": ("inside", "sink")})
    (g55,) = ground(domain.template(55), scene({"box#0": ("ontop", "floor")}), domain) or [None]
    assert g55 is None  # no tableware
    (g3,) = ground(domain.template(3), scene({"knife#0": ("ontop", "table")}), domain) or [None]
    assert g3 is None  # no building_materials
    sg = Subgoal("forall", "fork", "inside", "sink", "sink")
    assert not sg.satisfied(w) and sg.satisfied(w.with_object(w["fork#0"].placed("inside", "sink")))


def test_exclude_satisfied(domain, world):
    all_goals = ground_all(domain, world)
    open_goals = ground_all(domain, world, exclude_satisfied=True)
    assert {g.key for g in open_goals} == {g.key for g in all_goals if not g.satisfied(world)}
    assert len(open_goals) < len(all_goals)


def test_grounded_goal_text_is_the_goal_language(domain, world):
    for g in ground_all(domain, world):
        f = parse_formula(g.text(), domain)
        parts = f.parts if hasattr(f, "parts") else (f,)
        assert tuple(pattern_of(p) is not None for p in parts) == (True,) * len(g.subgoals)
        from symbolic_fiser.logic.benchmark import _to_subgoals
        assert _to_subgoals(f, "t", g.text()) == g.subgoals


SPEC_EXAMPLE = "(and (forall (?x - phyobj) (or (not (type-tile ?x)) (and (ontop ?x floor)))))"


def test_read_benchmark_goal_three_shapes():
    assert read_benchmark_goal(SPEC_EXAMPLE) == (Subgoal("forall", "tile", "ontop", "floor", "floor"),)
    two = ("(and (forall (?x - phyobj) (or (not (type-knife ?x)) (and (inside ?x bucket#2))))"
           "(exists (?x - phyobj) (and (type-alarm ?x) (ontop ?x sofa)))"
           "(exists (?y - phyobj) (and (type-box ?y) (forall (?x - phyobj) (or (not (type-cube ?x))"
           " (and (inside ?x ?y)(not (open ?y)) ))))))")
    a, b, c = read_benchmark_goal(two)
    assert a == Subgoal("forall", "knife", "inside", "bucket#2", "bucket")
    assert b == Subgoal("exists", "alarm", "ontop", "sofa", "sofa")
    assert c == Subgoal("forall", "cube", "inside", None, "box", True)
    assert (a.qsvo, b.qsvo, c.qsvo) == (("forall", "knife", "inside", "bucket"),
                                        ("exists", "alarm", "ontop", "sofa"), ("forall", "cube", "inside", "box"))
    sub = read_benchmark_subgoal("(exists (?y - phyobj) (and (type-ashcan ?y) (forall (?x - phyobj) "
                                 "(or (not (type-chip ?x)) (and (inside ?x ?y))))))")
    assert sub == Subgoal("forall", "chip", "inside", None, "ashcan")


@pytest.mark.parametrize("text,at", [
    ("(and (forall (?x - phyobj) (or (not (type-tile ?x)) (and (ontop ?x floor))))", None),  # one ')' short
    ("(and (forall (?x - phyobj) (or (not (type-tile ?x)) (and (ontp ?x floor)))))", "ontp"),
    ("(and (forall (?x - thing) (or (not (type-tile ?x)) (and (ontop ?x floor)))))", "thing"),
    ("(and (open floor))", "open")])
def test_benchmark_reader_errors(text, at):
    col = text.index(at) + 1 if at else len(text) + 1
    with pytest.raises(GoalSyntaxError) as ei:
        read_benchmark_goal(text, source="ep.json: _goal")
    assert ei.value.line == 1 and ei.value.column == col, str(ei.value)
    assert str(ei.value).startswith(f"ep.json: _goal:1:{col}:")


@needs_dev
def test_dev_subgoal_is_a_conjunct_of_goal_and_qsvo(dev_episodes):
    for ep in dev_episodes:
        goal = read_benchmark_goal(ep.truth.goal)
        sub = read_benchmark_subgoal(ep.truth.subgoal)
        assert sub in goal, ep.id
        assert len(sub.qsvo) == 4 and sub.qsvo[0] in ("forall", "exists")


@needs_dev
def test_dev_true_goal_is_among_the_groundings(domain, dev_episodes):
    missed = []
    sizes = []
    for ep in dev_episodes:
        truth = frozenset(read_benchmark_goal(ep.truth.goal))
        goals = ground_all(domain, ep.observation.world)
        sizes.append(len(goals))
        if not any(g.template_id == ep.truth.goal_idx and g.subgoal_set == truth for g in goals):
            missed.append(ep.id)
        # the initial world rebuilt from the actions gives the same groundings (same objects)
    assert missed == []
    ep = dev_episodes[0]
    assert [g.key for g in ground_all(domain, ep.observation.initial_world)] == \
        [g.key for g in ground_all(domain, ep.observation.world)]


@needs_dev
def test_cli_goals(tmp_path, dev_episodes):
    from conftest import dev_files
    files = [str(f) for f in dev_files()[::60]]
    out = tmp_path / "g.json"
    run = lambda *a: subprocess.run([sys.executable, "-m", "symbolic_fiser", "goals", *a], cwd=ROOT,
                                    capture_output=True, text=True, timeout=120)
    r = run("check", *files, "--json", str(out))
    assert r.returncode == 0, r.stderr
    summary = json.loads(out.read_text())
    assert summary["overall"] == 1.0 and summary["n"] == len(files)
    assert set(summary["groundings_per_episode"]) >= {"median", "max"}
    assert all(v == 1.0 for v in summary["by_template"].values())
    r = run("list")
    assert r.returncode == 0 and "boxing books up for storage" in r.stdout and "25 templates" in r.stdout
    r = run("show", "54")
    assert r.returncode == 0 and "not open(y)" in r.stdout
    r = run("show", "99")
    assert r.returncode == 1 and "no template 99" in r.stderr
    r = run("ground", files[0], "--template", "2", "--json")
    assert r.returncode == 0
    rows = [json.loads(line) for line in r.stdout.splitlines()]
    assert rows and all(row["template"] == 2 for row in rows)
