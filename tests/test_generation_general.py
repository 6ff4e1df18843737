"""The generator on the whole benchmark's goals (spec section 10): the human's STRIPS domain with state actions and
FF, the benchmark's text of every sub-goal shape, the relevance of state words, and episodes of every kind on
goals outside v2 (they load, the game replays their expert to the goal)."""
import json

import numpy as np
import pytest

from conftest import full_dev_files, needs_full_dev
from symbolic_fiser.generation.goals import goal_pddl, subgoal_pddl
from symbolic_fiser.generation.human_planner import apply_plan
from symbolic_fiser.planning.human_strips import INF, HumanDomain, NoPlan
from symbolic_fiser.generation.kinds import load_tasks
from symbolic_fiser.kinds import CHANGE_STATE
from symbolic_fiser.generation.operators import relevance
from symbolic_fiser.generation.pipeline import Generator, generate_episode
from symbolic_fiser.logic import read_benchmark_goal, read_benchmark_subgoal
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.world import Obj

from gen_worlds import loc, thing, world
from helpers_generation import assert_demo_reaches_goal, generated_across_hash_seeds

TASKS = load_tasks()


def sink(**st):
    return Obj("sink", "LOCATION", "inside", "sink", ("has-inside", "dustyable", "stainable", "toggleable",
                                                      "rag-cleanable"), None, None,
               {"toggled": False, "dusty": False, "stained": False, **st})


def rag(name, where, rel="ontop"):
    return Obj(name, "TOOL", "cleaning_tool", "rag", ("soakable",), rel, where, {"soaked": False})


def shirt(name, where, dusty=True):
    return Obj(name, "THING", "clothing", "shirt", ("dustyable", "rag-cleanable"), "ontop", where, {"dusty": dusty})


def laundry_world():
    return world(loc("floor"), loc("table"), loc("bed"), sink(), rag("rag#0", "table"),
                 shirt("shirt#0", "table"), shirt("shirt#1", "bed", dusty=False), thing("book#0", "book", "table"))


def test_ff_counts_the_relaxed_plan():
    w = laundry_world()
    sg = Subgoal("forall", "shirt", "ontop", "bed", "bed")
    d = HumanDomain(w, [sg])
    s = d.state_of(w)
    # move to table, pick shirt 0, move to bed, put it on the bed (shirt 1 is there already)
    assert d.ff(s, d.clauses()) == 4
    ops = d.plan(s, d.clauses(), np.random.default_rng(0))
    assert len(ops) == 4
    assert d.ff(d.state_of(apply_plan(w, [op.action() for op in ops])), d.clauses()) == 0
    unreachable = [[frozenset({("at", "shirt#0", "sink"), ("s", "shirt#0", "dusty", True), ("hold", "book#0")})]]
    assert d.ff(s, unreachable) == INF


def test_ff_final_branch_reads_the_goal_at_the_last_level_as_the_benchmark():
    """The benchmark's h_FF reads the goal only at the level where all of it first holds: an "exists" clause
    already met (book#1 is on the bed) may still send the relaxed plan after another book reached by then, the
    first in the episode's order (its proposition set's order); "earliest" always takes the book already there.
    Checked against the benchmark's own logged h_FF on real move_to episodes (docs/generator.md)."""
    w = world(loc("floor"), loc("table"), loc("bed"), loc("shelf"), thing("book#0", "book", "table"),
              thing("book#1", "book", "bed"), thing("book#2", "book", "shelf"),
              thing("pen#0", "pen", "shelf", subclass="office"))
    books = Subgoal("exists", "book", "ontop", "bed", "bed")
    pen = Subgoal("the", "pen", "ontop", "bed", "bed", subject="pen#0")  # move, pick, move, put: level 3
    names = [o.name for o in w]

    def h(branch, first):
        rank = {n: 0 if n == first else i + 1 for i, n in enumerate(names)}
        d = HumanDomain(w, [books, pen], rank=rank, branch=branch)
        return d.ff(d.state_of(w), d.clauses())

    assert [h("earliest", b) for b in ("book#0", "book#1", "book#2")] == [4, 4, 4]
    # book#0 (table): move there, pick, put; book#2 shares the shelf with the pen: pick, put
    assert [h("final", b) for b in ("book#0", "book#1", "book#2")] == [7, 4, 6]
    d = HumanDomain(w, [books], branch="final")
    assert d.ff(d.state_of(w), d.clauses()) == 0  # met now: nothing to plan
    with pytest.raises(ValueError):
        HumanDomain(w, [books], branch="first")


def test_the_human_soaks_the_rag_then_cleans_and_places():
    w = laundry_world()
    sg = Subgoal("forall", "shirt", "ontop", "bed", "bed", subject_states=(("dusty", False),))
    d = HumanDomain(w, [sg])
    assert "rag#0" in d.tracked and "sink" in d.places
    for seed in range(3):
        ops = d.plan(d.state_of(w), d.clauses(), np.random.default_rng(seed))
        acts = [op.action() for op in ops]
        end = apply_plan(w, acts)  # every action applies to the world (HumanAction checks it)
        assert sg.satisfied(end)
        names = [a.name for a in acts]
        assert "human-toggle-on-location" in names and "human-soak-obj" in names
        assert names.index("human-soak-obj") < names.index("human-clean-obj-at-location")
        assert len(acts) <= 14
    # without a sink to soak the rag in there is no plan
    dry = world(loc("floor"), loc("table"), loc("bed"), rag("rag#0", "table"), shirt("shirt#0", "table"))
    dd = HumanDomain(dry, [sg])
    with pytest.raises(NoPlan):
        dd.plan(dd.state_of(dry), dd.clauses(), np.random.default_rng(0))


def test_state_words_add_what_the_benchmark_adds():
    w = laundry_world()
    plain = relevance(w, [Subgoal("forall", "shirt", "ontop", "bed", "bed")], TASKS)
    clean = relevance(w, [Subgoal("forall", "shirt", "ontop", "bed", "bed", subject_states=(("dusty", False),))],
                      TASKS)
    assert "rag#0" not in plain.movable and "rag#0" in clean.movable
    assert "sink" not in plain.positions and "sink" in clean.positions
    assert set(plain.positions) == {"bed"}


@needs_full_dev
def test_every_dev_goal_and_subgoal_is_written_as_the_benchmark_writes_it():
    for p in full_dev_files():
        d = json.loads(p.read_text())
        assert subgoal_pddl(read_benchmark_subgoal(d["_subgoal"])) == d["_subgoal"], p.name
        assert goal_pddl(read_benchmark_goal(d["_goal"])) == d["_goal"], p.name


CASES = [("bring_me", 0), ("bring_me", 29), ("move_to", 4), ("move_to", 61), ("change_state", 29),
         ("change_state", 6), ("change_state", 67)]


@pytest.fixture(scope="module")
def general_episodes():
    out = []
    for kind, goal in CASES:
        gen = Generator.load(None, [goal], kinds=[kind])
        out.append(generate_episode(gen, 21, 0))
    return out


def test_general_episodes_load_replay_and_follow_the_level_rule(general_episodes, tmp_path):
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.generation.run import write
    from symbolic_fiser.language.speaking import hardness_level
    for path, raw, (kind, goal) in zip(write(general_episodes, tmp_path), general_episodes, CASES):
        assert path.name.startswith(f"task-{kind}-{goal}-")
        ep = load_episode(path)
        t = ep.truth
        assert t.kind == kind and t.goal_idx == goal
        assert [a.to_dict() for a in t.possible_solution[:len(ep.observation.actions)]] == raw["action_list"]
        assert read_benchmark_subgoal(t.subgoal) in read_benchmark_goal(t.goal)
        pairs = {k: {tuple(x) for x in raw[k]} for k in ("_useful_objects", "_objects_in_meaning",
                                                         "_objects_in_utterance", "_objects_in_rsa_meaning")}
        assert pairs["_objects_in_meaning"] <= pairs["_useful_objects"] & pairs["_objects_in_utterance"]
        assert raw["level"] == hardness_level(pairs["_useful_objects"], pairs["_objects_in_meaning"],
                                              pairs["_objects_in_utterance"], pairs["_objects_in_rsa_meaning"])
        if kind == "change_state":
            assert raw["utterance"][2] == raw["_meaning"][2] in TASKS.verbs
        assert_demo_reaches_goal(path, t.demo_actions)


def test_change_state_only_on_goals_with_states_a_robot_verb_sets_on_movables():
    from symbolic_fiser.generation.kinds import kind_possible
    from symbolic_fiser.generation.placement import load_placement
    gen = Generator.load(None, list(range(69)), kinds=["change_state"])
    possible = [t.id for t in gen.full_domain.templates
                if kind_possible(CHANGE_STATE, gen.full_domain.patterns[t.id], load_placement(), TASKS)]
    # the spec's list (section 10): not 34/45 (open: no robot verb), not 49 (cutlery takes no verb), no location
    # states (9, 13, 18, 47)
    assert possible == [1, 4, 5, 6, 11, 15, 16, 21, 22, 23, 29, 48, 50, 51, 67, 68]
    assert [g for _, g in gen.pairs] == possible
    assert Generator.load(None, [2, 29], kinds=["bring_me", "change_state"]).pairs == (
        ("bring_me", 2), ("bring_me", 29), ("change_state", 29))
    with pytest.raises(ValueError, match="can pose change_state"):
        Generator.load(None, [2], kinds=["change_state"])


def test_goal_all_reaches_the_69_templates():
    from symbolic_fiser.generation.goals import goal_ids
    gen = Generator.load(None, None)
    assert gen.goals == tuple(goal_ids())  # the default stays the 25 v2 goals
    assert len(gen.goals) == 25
    full = Generator.load(None, list(range(69)))
    assert full.goals == tuple(range(69))


def test_general_output_does_not_depend_on_the_hash_seed_or_jobs(tmp_path):
    outs = generated_across_hash_seeds(tmp_path, ["--n", "4", "--seed", "4", "--kinds", "bring_me,change_state",
                                                  "--goals", "4,29"])
    assert outs[0] == outs[1] and len(outs[0]) == 4


def test_an_index_without_episode_is_left_out_and_the_run_goes_on(monkeypatch, tmp_path):
    import symbolic_fiser.generation.run as run
    from symbolic_fiser.generation.pipeline import NoEpisode
    real = run.generate_episode

    def flaky(gen, seed, index, *a, **k):
        if index % 3 == 1:
            raise NoEpisode(f"no episode for {index}", "bring_me", gen.slot(index)[0], index)
        return real(gen, seed, index, *a, **k)

    monkeypatch.setattr(run, "generate_episode", flaky)
    failures: list = []
    eps = run.generate(None, 4, 5, goals=[30, 54], failures=failures)
    assert len(eps) == 4 and [f.index for f in failures] == [1, 4]
    # the kept episodes are those of the indices that gave one, unchanged
    monkeypatch.setattr(run, "generate_episode", real)
    every = run.generate(None, 6, 5, goals=[30, 54])
    assert [run.dumps(e) for e in eps] == [run.dumps(every[i]) for i in (0, 2, 3, 5)]


def _appliance(name, rel, *abil, **st):
    return Obj(name, "LOCATION", rel, name, (f"has-{rel}", *abil), None, None, dict(st))


def test_the_human_heats_in_a_switched_on_microwave_and_cools_in_the_refrigerator():
    fish = Obj("fish#0", "FOOD", "protein", "fish", ("cookable", "freezable"), "ontop", "table",
               {"cooked": False, "frozen": False})
    w = world(loc("floor"), loc("table"),
              _appliance("microwave", "inside", "openable", "toggleable", open=False, toggled=False),
              _appliance("refrigerator", "inside", "openable", "toggleable", open=False, toggled=True), fish)
    for states, verb in (((("cooked", True),), "human-heat-obj"), ((("frozen", True),), "human-cool-obj")):
        sg = Subgoal("the", "fish", None, None, None, subject="fish#0", subject_states=states)
        d = HumanDomain(w, [sg])
        acts = [op.action() for op in d.plan(d.state_of(w), d.clauses(), np.random.default_rng(1))]
        end = apply_plan(w, acts)
        assert sg.satisfied(end), [a.name for a in acts]
        names = [a.name for a in acts]
        assert verb in names
        if verb == "human-heat-obj":  # the microwave is opened, switched on; heating switches it off
            assert "human-toggle-on-location" in names and not end["microwave"].states["toggled"]
        else:  # the refrigerator is on already
            assert "human-toggle-on-location" not in names
    # a toggled movable: switched on where it rests
    lamp = Obj("lamp#0", "TOOL", "illumination_tool", "lamp", ("toggleable",), "ontop", "table", {"toggled": False})
    w2 = world(loc("floor"), loc("table"), lamp)
    sg = Subgoal("forall", "lamp", "ontop", "table", "table", subject_states=(("toggled", True),))
    d = HumanDomain(w2, [sg])
    acts = [op.action() for op in d.plan(d.state_of(w2), d.clauses(), np.random.default_rng(0))]
    assert [a.name for a in acts] == ["human-move", "human-toggle-on-movable-at-location"]


def test_cut_plan_is_the_cutoff_rule_and_the_world_then():
    from symbolic_fiser.generation.cutoff import cut_off
    from symbolic_fiser.generation.general import cut_plan
    from symbolic_fiser.generation.human_planner import HumanPlan, plan_goal
    from gen_worlds import books_world
    w = books_world()
    subs = read_benchmark_goal("(and (forall (?x - phyobj) (or (not (type-book ?x)) (ontop ?x shelf))))")
    plan, _ = plan_goal(w, subs, np.random.default_rng(3))
    flags = [s.quantifier == "forall" for s in plan.order]
    kept = 0
    for seed in range(6):
        got = cut_plan(w, plan, flags, np.random.default_rng(seed))
        want = cut_off(plan.sub_plans, flags, np.random.default_rng(seed))
        if not want.keep:
            assert got is None
            continue
        cut, done, cur = got
        kept += 1
        assert cut == want and done == plan.actions[:want.done] and cur.human_holding is None
        assert cur == apply_plan(w, done)
    assert kept
    short = HumanPlan(plan.order[:1], (plan.sub_plans[0][:2],))  # 2 actions: the rule drops it
    assert cut_plan(w, short, flags[:1], np.random.default_rng(0)) is None
