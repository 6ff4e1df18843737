"""Grounding, GroundedGoal, the benchmark reader, QSVO, and the dev-set check."""
import json
import subprocess
import sys

import pytest

from conftest import ROOT, SHARED, needs_dev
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
    ("(and (or (open floor) (dusty floor)))", "open")])  # (open floor) alone is a state sub-goal now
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
    # membership needs only the true template's groundings (ground_all = the concatenation, tested below and by
    # `goals check`); this keeps the test fast
    missed = []
    for ep in dev_episodes:
        truth = frozenset(read_benchmark_goal(ep.truth.goal))
        goals = ground(domain.template(ep.truth.goal_idx), ep.observation.world, domain)
        if not any(g.subgoal_set == truth for g in goals):
            missed.append(ep.id)
    assert missed == []
    for ep in dev_episodes[::50]:
        all_goals = ground_all(domain, ep.observation.world)
        assert [g.key for g in all_goals] == [g.key for t in domain.templates
                                              for g in ground(t, ep.observation.world, domain)]
        # the initial world rebuilt from the actions gives the same groundings (same objects)
        assert [g.key for g in ground_all(domain, ep.observation.initial_world)] == [g.key for g in all_goals]
        # without the domain's taxonomy the scene's own objects give the same slot candidates
        assert {g.key for t in domain.templates for g in ground(t, ep.observation.world)} == \
            {g.key for g in all_goals}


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


def test_default_domain_is_found_in_a_checkout_and_ships_in_the_package():
    from symbolic_fiser.logic.domain import PACKAGE_DIR, default_domain_path
    assert default_domain_path() == ROOT / "domains" / "handmethat"
    # the package carries the domain as symbolic_fiser/_domains -> ../domains (a symlink that setuptools'
    # package discovery follows), so an installed package finds it without the checkout
    shipped = PACKAGE_DIR / "_domains" / "handmethat" / "templates.goals"
    assert shipped.is_file() and shipped.resolve() == (ROOT / "domains" / "handmethat" / "templates.goals").resolve()
    assert load_domain(PACKAGE_DIR / "_domains" / "handmethat").templates == load_domain().templates


def test_bad_domain_folder_errors(tmp_path):
    from symbolic_fiser.logic import DomainError
    with pytest.raises(DomainError, match="missing domain file"):
        load_domain(tmp_path)
    src = ROOT / "domains" / "handmethat"
    for name in ("taxonomy.txt", "locations.txt", "states.txt", "templates.goals"):
        (tmp_path / name).write_text((src / name).read_text())
    (tmp_path / "locations.txt").write_text("floor ontop\nmoon ontop\n")
    with pytest.raises(DomainError) as ei:
        load_domain(tmp_path)
    assert ei.value.line == 2 and "moon" in str(ei.value)
    (tmp_path / "locations.txt").write_text((src / "locations.txt").read_text())
    (tmp_path / "templates.goals").write_text('template 1 "x":\n    forall x: [fruits]. inside(x, sink)\n')
    with pytest.raises(GoalSyntaxError) as ei:
        load_domain(tmp_path)
    assert ei.value.source.endswith("templates.goals") and (ei.value.line, ei.value.column) == (2, 16)
    assert "fruit" in str(ei.value)


def test_reference_semantics_agrees_with_subgoal_check(domain, world):
    from symbolic_fiser.logic import evaluate
    closed = world.with_object(world["box#0"].with_state("open", False))
    moved = closed.with_object(closed["knife#0"].placed("inside", "bucket#0"))
    for w in (world, closed, moved):
        for g in ground_all(domain, w):
            assert evaluate(parse_formula(g.text(), domain), w) == g.satisfied(w), g.key
    f = parse_formula("forall x: object. (class(x, TOOL) implies not inside(x, sink)) and "
                      "(exists x: fruit. dusty(x) or not color(box#0, red))", domain)
    assert evaluate(f, world) is True  # no tool in the sink, and the box is not red (it has no colour)
    g = parse_formula("open(box#0) and exists x: fruit. dusty(x) or color(box#0, red)", domain)
    assert evaluate(g, world) is False  # (open and no dusty fruit) or red: and binds tighter than or
    with pytest.raises(ValueError):
        evaluate(domain.template(24).formula, world)  # slots must be filled first


@needs_dev
def test_dev_benchmark_formula_semantics_agrees_with_subgoals(dev_episodes):
    from symbolic_fiser.logic import evaluate, read_benchmark_formula
    for ep in dev_episodes[::7]:
        f = read_benchmark_formula(ep.truth.goal)
        subgoals = read_benchmark_goal(ep.truth.goal)
        for w in (ep.observation.world, ep.observation.initial_world):
            assert evaluate(f, w) == all(s.satisfied(w) for s in subgoals), ep.id
        for part, sg in zip(f.parts, subgoals):
            assert evaluate(part, ep.observation.world) == sg.satisfied(ep.observation.world), ep.id


def test_templates_without_slots_and_mixed(domain, world):
    d = domain.with_templates(
        'template 1 "fixed":\n    forall x: box. ontop(x, floor) and exists x: alarm. ontop(x, table)\n'
        'template 2 "mixed":\n    forall x: knife. inside(x, bucket#0) and forall x: [cutlery]. inside(x, box#a)\n'
        '    and forall x: object. (type(x, [flavorer]) implies inside(x, sink))\n', source="t.goals")
    (g1,) = ground(d.template(1), world, d)
    assert g1.subgoals == (Subgoal("forall", "box", "ontop", "floor", "floor"),
                           Subgoal("exists", "alarm", "ontop", "table", "table"))
    assert g1.satisfied(world) and g1.bindings == ()
    g2 = ground(d.template(2), world, d)
    assert [(g.subgoals[1].subject_type, g.subgoals[2].subject_type) for g in g2] == [("fork", "sugar"),
                                                                                     ("knife", "sugar")]
    assert all(g.subgoals[0] == Subgoal("forall", "knife", "inside", "bucket#0", "bucket") for g in g2)
    assert dict(g2[0].bindings) == {"[cutlery]": "fork", "box#a": "box#0", "[flavorer]": "sugar"}
    # an exists over an absent literal type: no goal
    d3 = domain.with_templates('template 3 "none":\n    exists x: pumpkin. ontop(x, table)\n')
    assert ground(d3.template(3), world, d3) == []


def test_benchmark_reader_fuzz_gives_goal_syntax_error_or_subgoals():
    import random
    rng = random.Random(7)
    base = ("(and (forall (?x - phyobj) (or (not (type-knife ?x)) (and (inside ?x bucket#2))))"
            "(exists (?x - phyobj) (and (type-alarm ?x) (ontop ?x sofa)))"
            "(exists (?y - phyobj) (and (type-box ?y) (forall (?x - phyobj) (or (not (type-cube ?x))"
            " (and (inside ?x ?y)(not (open ?y)) ))))))")
    alphabet = list("()?-# xyz") + ["and", "or", "not", "forall", "exists", "type-", "inside", "phyobj"]
    outcomes = {"ok": 0, "error": 0}
    for _ in range(800):
        text = base
        for _ in range(rng.randint(1, 3)):
            i = rng.randrange(len(text) + 1)
            if rng.random() < 0.5:
                text = text[:i] + text[i + rng.randint(1, 5):]
            else:
                text = text[:i] + rng.choice(alphabet) + text[i:]
        try:
            subgoals = read_benchmark_goal(text, source="fuzz")
            assert all(isinstance(s, Subgoal) for s in subgoals)
            outcomes["ok"] += 1
        except GoalSyntaxError as e:
            assert e.source == "fuzz" and e.line is not None
            outcomes["error"] += 1
    assert outcomes["ok"] > 10 and outcomes["error"] > 300, outcomes


def test_cli_check_records_bad_files_and_other_domain(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    out = tmp_path / "g.json"
    r = subprocess.run([sys.executable, "-m", "symbolic_fiser", "goals", "check", str(bad), "--json", str(out)],
                       cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    summary = json.loads(out.read_text())
    assert summary["n"] == 0 and summary["failures"][0]["episode"] == "bad.json"
    # --domain: a folder with one template of its own
    src = ROOT / "domains" / "handmethat"
    dom = tmp_path / "dom"
    dom.mkdir()
    for name in ("taxonomy.txt", "locations.txt", "states.txt"):
        (dom / name).write_text((src / name).read_text())
    (dom / "templates.goals").write_text('template 7 "tidy fruit":\n    forall x: [fruit]. inside(x, sink)\n')
    r = subprocess.run([sys.executable, "-m", "symbolic_fiser", "goals", "--domain", str(dom), "list"], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "tidy fruit" in r.stdout and "1 templates" in r.stdout
    (dom / "templates.goals").write_text('template 7 "tidy fruit":\n    forall x: [fruit]. insde(x, sink)\n')
    r = subprocess.run([sys.executable, "-m", "symbolic_fiser", "goals", "--domain", str(dom), "list"], cwd=ROOT,
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 1 and "templates.goals:2:24: unknown predicate 'insde'" in r.stderr


REFERENCE = SHARED / "reference" / "handmethat"


@pytest.mark.skipif(not (REFERENCE / "hierarchy.json").is_file(), reason="reference data not present")
def test_domain_files_are_what_the_conversion_script_derives(tmp_path):
    r = subprocess.run([sys.executable, "scripts/convert_reference.py", "--reference", str(REFERENCE),
                        "--out", str(tmp_path)], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    for name in ("taxonomy.txt", "locations.txt", "states.txt"):
        assert (tmp_path / name).read_text() == (ROOT / "domains" / "handmethat" / name).read_text(), name
    # and the taxonomy agrees with the reference's own
    ref = json.loads((REFERENCE / "hierarchy.json").read_text())
    d = load_domain()
    assert {s: list(t) for s, t in d.subclass_types.items()} == {s: t for subs in ref.values() for s, t in subs.items()}


def test_load_domain_is_cached_until_a_file_changes(tmp_path):
    import os
    src = ROOT / "domains" / "handmethat"
    for name in ("taxonomy.txt", "locations.txt", "states.txt", "templates.goals"):
        (tmp_path / name).write_text((src / name).read_text())
    a = load_domain(tmp_path)
    assert load_domain(tmp_path) is a
    assert load_domain() is load_domain()
    (tmp_path / "templates.goals").write_text('template 7 "tidy fruit":\n    forall x: [fruit]. inside(x, sink)\n')
    st = (tmp_path / "templates.goals").stat()
    os.utime(tmp_path / "templates.goals", ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    b = load_domain(tmp_path)
    assert b is not a and [t.id for t in b.templates] == [7]
