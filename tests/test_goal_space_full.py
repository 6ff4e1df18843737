"""The whole benchmark's goal space: 69 templates, state sub-goals, the benchmark reader on hmt-full-dev."""
import pytest

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser.logic import (GoalSyntaxError, Subgoal, evaluate, format_subgoal, format_templates, ground,
                                  load_domain, parse_formula, read_benchmark_formula, read_benchmark_goal,
                                  read_benchmark_subgoal)
from symbolic_fiser.logic.parser import parse_goal_file
from symbolic_fiser.logic.shapes import conjuncts, subgoal_formula
from symbolic_fiser.world import Obj, World

V2 = (2, 3, 24, 25, 26, 30, 31, 32, 33, 35, 36, 46, 52, 53, 54, 55, 56, 57, 58, 60, 62, 63, 64, 65, 66)
WITH_STATES = {1, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 15, 16, 17, 18, 19, 20, 21, 22, 23, 29, 34, 45, 47, 48, 49,
               50, 51, 54, 67, 68}  # spec section 10: the 31 goals with states


@pytest.fixture(scope="module")
def domain():
    return load_domain()


@pytest.fixture(scope="module")
def full():
    return load_domain(space="full")


def test_goal_spaces(domain, full):
    assert domain.space == "v2" and tuple(t.id for t in domain.templates) == V2
    assert tuple(t.id for t in full.templates) == tuple(range(69))
    assert full is domain.goal_space("full") and full.goal_space("v2") is domain.goal_space("v2")
    assert load_domain(space="v2").templates == domain.templates
    with pytest.raises(KeyError, match="no goal space 'v3'"):
        domain.goal_space("v3")
    with pytest.raises(KeyError, match="goal space 'v2'"):
        domain.template(0)  # not in v2
    assert full.template(0).name == "assembling gift baskets"
    # the states: exactly the 31 goals of the spec have a state literal (54's "not open" is its closed target)
    stated = {t.id for t in full.templates if any(p.subject_states or p.target_states or p.target_closed
                                                     for p in full.patterns[t.id])}
    assert stated == WITH_STATES


def test_every_template_round_trips_and_has_its_shapes(full):
    text = format_templates(full.templates, full.spaces)
    templates, spaces = parse_goal_file(text, full, source="printed")
    assert templates == list(full.templates) and spaces == dict(full.spaces)
    pats = full.patterns
    assert [p.quantifier for p in pats[0]] == ["the"] * 8  # concrete objects: inside([...]0#a, basket#a)
    assert pats[9][0].subject_states == (("dusty", False), ("stained", False)) and len(pats[9]) == 1
    assert len(pats[10]) == 5  # not dusty(cabinet) and not stained(cabinet) are two sub-goals there
    assert all(p.target_each for p in pats[5])
    p51 = pats[51][0]
    assert p51.target_closed and p51.subject_states == (("cooked", True), ("sliced", True))
    assert pats[22][2].target_states == (("stained", False),) and pats[22][2].subject_states == (("dusty", False),)


def test_state_subgoal_satisfied_on_a_tiny_world():
    objs = {n: Obj(n, "LOCATION", "inside" if n in ("oven", "sink", "cabinet") else "ontop", n, ())
            for n in ("floor", "bed", "oven", "sink", "cabinet")}
    objs["oven"] = Obj("oven", "LOCATION", "inside", "oven", (), states={"stained": True, "open": False})
    objs["cabinet"] = Obj("cabinet", "LOCATION", "inside", "cabinet", (), states={"dusty": True, "open": True})
    objs["rag#0"] = Obj("rag#0", "TOOL", "piece_of_cloth", "rag", ("soakable",), "inside", "sink",
                        {"soaked": False})
    objs["sock#0"] = Obj("sock#0", "THING", "footwear", "sock", (), "ontop", "bed", {"dusty": True})
    objs["sock#1"] = Obj("sock#1", "THING", "footwear", "sock", (), "ontop", "floor", {"dusty": False})
    objs["bucket#0"] = Obj("bucket#0", "RECEPTACLE", "bucket", "bucket", (), "ontop", "floor", {"open": True})
    w = World(objs)
    soaked = read_benchmark_subgoal("(and (soaked rag#0) )")
    assert soaked == Subgoal("the", "rag", None, None, None, subject="rag#0", subject_states=(("soaked", True),))
    assert soaked.qsvo == ("the", "rag", "soaked", "")
    clean_oven = read_benchmark_subgoal("(and (not (stained oven)) )")
    socks = read_benchmark_subgoal("(forall (?x - phyobj) (or (not (type-sock ?x)) (and (not (dusty ?x)) )))")
    socks_on_bed = read_benchmark_subgoal("(forall (?x - phyobj) (or (not (type-sock ?x)) "
                                          "(and (ontop ?x bed)(not (dusty ?x)) )))")
    in_cabinet = read_benchmark_subgoal("(forall (?x - phyobj) (or (not (type-sock ?x)) "
                                        "(and (inside ?x cabinet)(not (dusty cabinet)) )))")
    rag_in_bucket = read_benchmark_subgoal("(exists (?y - phyobj) (and (type-bucket ?y) (inside rag#0 ?y)"
                                           "(soaked rag#0) ))")
    cases = [soaked, clean_oven, socks, socks_on_bed, in_cabinet, rag_in_bucket]
    for s in cases:
        assert not s.satisfied(w), s
    w2 = (w.with_object(w["rag#0"].with_state("soaked", True))
          .with_object(w["oven"].with_state("stained", False))
          .with_object(w["sock#0"].with_state("dusty", False))
          .with_object(w["sock#1"].placed("ontop", "bed")))
    assert soaked.satisfied(w2) and clean_oven.satisfied(w2) and socks.satisfied(w2) and socks_on_bed.satisfied(w2)
    assert not rag_in_bucket.satisfied(w2)  # soaked, but in the sink
    w3 = w2.with_object(w2["rag#0"].placed("inside", "bucket#0"))
    assert rag_in_bucket.satisfied(w3)
    w4 = (w3.with_object(w3["sock#0"].placed("inside", "cabinet"))
          .with_object(w3["sock#1"].placed("inside", "cabinet")))
    assert not in_cabinet.satisfied(w4)  # the socks are in, the cabinet is still dusty
    assert in_cabinet.satisfied(w4.with_object(w4["cabinet"].with_state("dusty", False)))
    # a subject state fails one sock: not every sock is both on the bed and clean
    assert not socks_on_bed.satisfied(w2.with_object(w2["sock#1"].with_state("dusty", True)))
    # the reference semantics agrees on every world, through the goal language text too
    for world in (w, w2, w3, w4):
        for s in cases:
            assert evaluate(subgoal_formula(s), world) == s.satisfied(world), (s, world)
            assert evaluate(parse_formula(format_subgoal(s), load_domain()), world) == s.satisfied(world)


def test_forall_exists_and_concrete_placement():
    objs = {"table": Obj("table", "LOCATION", "ontop", "table", ())}
    for n in ("plate#0", "plate#1"):
        objs[n] = Obj(n, "RECEPTACLE", "tableware", "plate", (), "ontop", "table", {})
    objs["apple#0"] = Obj("apple#0", "FOOD", "fruit", "apple", (), "inside", "plate#0", {"sliced": True})
    objs["apple#1"] = Obj("apple#1", "FOOD", "fruit", "apple", (), "inside", "plate#1", {"sliced": True})
    w = World(objs)
    each = read_benchmark_subgoal("(forall (?x - phyobj) (or (not (type-apple ?x)) (exists (?y - phyobj) "
                                  "(and (type-plate ?y) (inside ?x ?y)(sliced ?x) ))))")
    one = read_benchmark_subgoal("(exists (?y - phyobj) (and (type-plate ?y) (forall (?x - phyobj) "
                                 "(or (not (type-apple ?x)) (and (inside ?x ?y)(sliced ?x) )))))")
    assert each.target_each and not one.target_each
    assert each.satisfied(w) and not one.satisfied(w)  # each apple in a plate of its own, not all in one
    assert not each.satisfied(w.with_object(w["apple#1"].with_state("sliced", False)))
    concrete = read_benchmark_subgoal("(and (inside apple#0 plate#0))")
    assert concrete.quantifier == "the" and concrete.subject == "apple#0" and concrete.satisfied(w)
    assert not concrete.satisfied(w.with_object(w["apple#0"].placed("inside", "plate#1")))
    for s in (each, one, concrete):
        assert evaluate(subgoal_formula(s), w) == s.satisfied(w)


@pytest.mark.parametrize("text,line,col,what", [
    ('template 1 "x":\n    forall x: [fruit]0. (inside(x, jar#a) and sliced(x, x))\n', 2, 47, "takes 1 argument"),
    ('template 1 "x":\n    inside([fruit]#a, basket#a)\n', 2, 12, "give the type slot an index"),
    ('template 1 "x":\n    not stainy(oven)\n', 2, 9, "unknown predicate"),
    ('template 1 "x":\n    not stained(oven)\nspace s: 1 2\n', 3, 12, "no template 2"),
    ('template 1 "x":\n    forall x: [fruit]. (sliced(x) or inside(x, sink))\n', 2, 12, "not a sub-goal"),
])
def test_bad_template_errors_name_line_and_column(domain, text, line, col, what):
    with pytest.raises(GoalSyntaxError) as ei:
        domain.with_templates(text, source="bad.goals")
    e = ei.value
    assert (e.line, e.column) == (line, col) and what in str(e), str(e)
    assert str(e).startswith(f"bad.goals:{line}:{col}:")


@needs_full_dev
def test_every_full_dev_goal_is_a_grounding_of_its_template(full):
    from symbolic_fiser.episode import load_episode
    missed = []
    for f in full_dev_files():
        ep = load_episode(f)
        goal = read_benchmark_goal(ep.truth.goal)
        assert read_benchmark_subgoal(ep.truth.subgoal) in goal, f.name
        world = ep.observation.world  # what the agent sees
        goals = ground(full.template(ep.truth.goal_idx), world, full)
        if not any(g.subgoal_set == frozenset(goal) for g in goals):
            missed.append(f.name)
        # the sub-goal check agrees with the reference semantics of the benchmark's own formula
        for part, s in zip(conjuncts(read_benchmark_formula(ep.truth.goal)), goal):
            for wd in (world, ep.observation.initial_world):
                assert evaluate(part, wd) == s.satisfied(wd), (f.name, s)
    assert missed == []


@needs_full_dev
def test_full_dev_groundings_are_distinct_and_agree_with_the_semantics(full):
    from symbolic_fiser.episode import load_episode
    ep = load_episode(full_dev_files()[0])
    world = ep.observation.world
    for t in full.templates:
        if t.id in (0, 28, 43, 44, 59):  # the big ones: thousands of groundings, checked by the test above
            continue
        goals = ground(t, world, full)
        assert len({g.key for g in goals}) == len(goals), t.id
        for g in goals[:20]:
            assert all(evaluate(subgoal_formula(s), world) == s.satisfied(world) for s in g.subgoals), g.key
            assert parse_formula(g.text(), full) is not None


@needs_full_dev
def test_cli_goals_space(tmp_path):
    import json
    import subprocess
    import sys

    from conftest import ROOT
    files = [str(f) for f in full_dev_files() if f.name.split("-")[2] != "0"][:6]  # goal 0: 20k+ groundings
    run = lambda *a: subprocess.run([sys.executable, "-m", "symbolic_fiser", "goals", *a], cwd=ROOT,
                                    capture_output=True, text=True, timeout=300)
    out = tmp_path / "g.json"
    r = run("--space", "full", "check", *files, "--json", str(out))
    assert r.returncode == 0, r.stderr
    summary = json.loads(out.read_text())
    assert summary["n"] == len(files) and summary["overall"] == 1.0
    r = run("--space", "full", "show", "9")
    assert r.returncode == 0 and "the floor [not dusty,not stained]" in r.stdout
    r = run("show", "9")  # not in the default space
    assert r.returncode == 1 and "goal space 'v2'" in r.stderr
    r = run("--space", "v3", "list")
    assert r.returncode == 1 and "no goal space 'v3'" in r.stderr
    r = run("--space", "full", "list")
    assert r.returncode == 0 and "69 templates" in r.stdout
