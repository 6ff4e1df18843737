"""The true goal's reward tables as the generator scores its template (issue #24): which templates are scored with
h_FF, the mixture over the operator orders the generator draws per episode, and goal-oracle's serving mask."""
from types import SimpleNamespace

from symbolic_fiser.agents.fiser import GoalHypothesis, GoalOracleAgent
from symbolic_fiser.inference.pair_rewards import benchmark_pairs, ff_scored, table_mixture
from symbolic_fiser.logic import load_domain
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.planning.cost import CostModel

from gen_worlds import books_world

FULL = load_domain().goal_space("full")
SOME_BOX = Subgoal("forall", "book", "inside", None, "box")  # every book into one box, either


def test_ff_scored_is_every_template_outside_v2():
    assert not ff_scored(FULL, 2) and not ff_scored(FULL, 66)  # v2 templates: the relaxed cost
    assert ff_scored(FULL, 0) and ff_scored(FULL, 37)
    assert ff_scored(load_domain(), 37)  # the v2 space's domain knows the rest of the file too
    assert not ff_scored(FULL, None) and not ff_scored(None, 37)


def test_table_mixture_covers_the_operator_orders():
    w = books_world()
    mix = table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True)
    assert abs(sum(x for x, _ in mix) - 1) < 1e-12
    tables = [t for _, t in mix]
    assert len({tuple(sorted(t.items())) for t in tables}) == len(tables) == 3  # identical tables merged
    # FF's relaxed plan for "some box" depends on the order it grounds the boxes in: book#0 -> box#0 costs
    # 11, 9 or 12 more steps
    assert sorted(t[("book#0", "box#0")] for t in tables) == [-12.0, -11.0, -9.0]
    assert [x for x, _ in mix] == [0.75, 0.125, 0.125]
    # the world's own order (benchmark_pairs) is one of them, the most frequent here
    assert tables[0] == benchmark_pairs(w, [SOME_BOX], "move_to", 14).rewards
    assert table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True) == mix  # a fixed seed: deterministic


def test_table_mixture_on_location_orders_weights_by_evidence():
    w = books_world()
    flat = table_mixture("move_to", w, w, [SOME_BOX], 14, ff=False)
    assert abs(sum(x for x, _ in flat) - 1) < 1e-12
    # an evidence that only one order explains puts all the weight on that order's table
    first = {}

    def evidence(order):
        key = tuple(sorted(order.items()))
        first.setdefault("key", key)
        return 0.0 if key == first["key"] else -1e6

    sharp = table_mixture("move_to", w, w, [SOME_BOX], 14, ff=False, evidence=evidence)
    assert sharp[0][0] > 1 - 1e-9 and sharp[0][1] == flat[0][1]


def test_goal_oracle_masks_meanings_only_on_v2_templates():
    w = books_world()
    agent = GoalOracleAgent(goal_space="full")
    post = SimpleNamespace(model=CostModel(w))
    v2 = GoalHypothesis((SOME_BOX,), template_id=2)
    new = GoalHypothesis((SOME_BOX,), template_id=37)
    assert agent.serving(post, v2) == {"book#0", "book#1", "book#2", "box#0", "box#1"}
    assert agent.serving(post, new) is None  # the generator keeps tools and state operators there
    agent.mask_serving = False
    assert agent.serving(post, v2) is None


def test_goal_oracle_drops_orders_with_no_useful_pair_and_falls_back_to_the_cost_model(monkeypatch):
    import symbolic_fiser.agents.fiser as fiser
    w = books_world()
    relaxed = SimpleNamespace(components=((1.0, {"book#2": -3.0}),))
    post = SimpleNamespace(model=CostModel(w), initial_world=w, trajectory=None,
                           config=SimpleNamespace(order_evidence=False), reward_mixture=lambda goal, *a, **k: relaxed)
    goal = GoalHypothesis((SOME_BOX,), template_id=37)
    agent = GoalOracleAgent(goal_space="full")
    monkeypatch.setattr(fiser, "table_mixture", lambda *a, **k: [(0.75, {}), (0.25, {("book#0", None): -2.0})])
    assert agent.tables(post, goal, "bring_me") == [(1.0, {("book#0", None): -2.0})]
    monkeypatch.setattr(fiser, "table_mixture", lambda *a, **k: [(1.0, {})])
    assert agent.tables(post, goal, "bring_me") == [(1.0, {("book#2", None): -3.0})]  # the cost model's table
    assert agent.tables(post, goal, "move_to") == []  # no context: the listener falls back to the words


def test_listener_ceiling_captures_the_generators_own_episodes(tmp_path):
    import json
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    import listener_ceiling as lc
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.generation.goals import goal_ids
    from symbolic_fiser.generation.kinds import load_tasks, parse_goals, parse_kinds
    from symbolic_fiser.generation.pipeline import Generator, file_name, generate_episode
    from symbolic_fiser.generation.run import dumps
    cap = tmp_path / "cap.jsonl"
    lc.main(["generate", "--n", "2", "--seed", "5", "--out", str(tmp_path / "gen"), "--capture", str(cap)])
    tasks = load_tasks(lc.DOMAIN)
    gen = Generator.load(lc.DOMAIN, parse_goals("all", goal_ids(load_domain(lc.DOMAIN).goal_space("full")), tasks),
                         kinds=parse_kinds("all"))
    rows = [json.loads(line) for line in cap.open()]
    assert len(rows) == 2
    for r in rows:
        ep = generate_episode(gen, 5, r["index"])  # the files are the generator's own, byte for byte
        assert r["file"] == file_name(ep) and (tmp_path / "gen" / r["file"]).read_text() == dumps(ep)
        true = [m for m in r["meanings"] if m[3]]  # the meaning it had in mind (or those with its A(m))
        assert true and sum(m[0] for m in true) > 0  # with P(m | g) S(u | m) > 0
        for m in true:
            assert sorted(map(tuple, m[2])) == sorted(map(tuple, ep["_objects_in_meaning"]))
    # the Bayes-optimal pick from hand-made meanings: the heavier meaning's only object
    world = load_episode(tmp_path / "gen" / rows[0]["file"]).observation.world
    a, b = sorted(world.movables)[:2]
    pick = lc.ceiling_decision(world, "bring_me", [[0.7, True, [[a, None]], True], [0.3, True, [[b, None]], False]])
    assert pick[0] == (a, None)
    pick = lc.ceiling_decision(world, "bring_me", [[0.7, False, [[a, None]], True], [0.3, True, [[b, None]], False]])
    assert pick[0] == (b, None)  # a meaning the generator would not have kept is out


def test_table_mixture_scores_with_the_branch_it_is_given():
    """`branch` reaches h_FF (`HumanDomain`): the default is the earlier reading, and "final" (the generator's
    and the benchmark's extraction) is a valid, deterministic alternative."""
    w = books_world()
    assert table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True, branch="earliest") == \
        table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True)
    final = table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True, branch="final")
    assert abs(sum(x for x, _ in final) - 1) < 1e-12
    assert final == table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True, branch="final")
    import pytest
    with pytest.raises(ValueError):
        table_mixture("move_to", w, w, [SOME_BOX], 14, ff=True, branch="latest")


def test_over_remaining_makes_the_unscored_pairs_useful_only_when_the_plan_left_is_shorter_than_h_ff():
    from symbolic_fiser.inference.pair_rewards import over_remaining
    use = SimpleNamespace(h_now=5, rewards={("a", None): -3.0, ("b", None): -6.0, ("c", None): -9.0},
                          ops={("a", None): object(), ("b", None): object()})
    out = over_remaining(use, 6, ((-2, 0.25), (0, 0.5), (3, 0.25)))
    assert [p for p, _ in out] == [0.25, 0.5, 0.25]
    # remaining 4 < h_FF 5: the unscored pair c is useful at -4; 6 and 9: it is not; b (-6 <= -5) never is
    assert out[0][1] == {("a", None): -3.0, ("c", None): -4.0}
    assert out[1][1] == out[2][1] == {("a", None): -3.0}


def test_table_mixture_spreads_each_order_over_the_remaining_offsets(monkeypatch):
    import importlib
    pr = importlib.import_module("symbolic_fiser.inference.pair_rewards")
    use = SimpleNamespace(h_now=5, rewards={("a", None): -3.0, ("c", None): -9.0}, ops={("a", None): object()})
    monkeypatch.setattr(pr, "_usefulness", lambda *a, **k: use)
    w = books_world()
    mix = table_mixture("bring_me", w, w, [SOME_BOX], 6, ff=True, samples=4,
                        remaining_offsets=((-3, 0.2), (0, 0.8)))
    assert [round(x, 9) for x, _ in mix] == [0.2, 0.8]  # the four orders agree: two tables
    assert mix[0][1] == {("a", None): -3.0, ("c", None): -3.0} and mix[1][1] == {("a", None): -3.0}


def test_listener_ceiling_helpers_levels_intervals_and_table_match():
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    import listener_ceiling as lc
    import pytest
    assert lc.parse_levels("3,4") == {3, 4} and lc.parse_levels(None) is None and lc.parse_levels("") is None
    with pytest.raises(ValueError):
        lc.parse_levels("5")
    lo, hi = lc.wilson(50, 100)
    assert lo < 0.5 < hi and abs((0.5 - lo) - (hi - 0.5)) < 1e-12 and 0.40 < lo < 0.41
    assert lc.wilson(0, 10)[0] == 0.0 and lc.wilson(10, 10)[1] == 1.0 and lc.wilson(0, 0) == (0.0, 1.0)
    theirs = {("a", None): -3.0, ("b", None): -4.0}
    ours = [(0.5, {("a", None): -3.0, ("b", None): -4.0}), (0.3, {("a", None): -3.0, ("b", None): -5.0}),
            (0.2, {("a", None): -3.0})]
    assert lc.table_match(ours, theirs) == (0.5, 0.8)


def test_listener_ceiling_generate_keeps_only_the_levels_asked(tmp_path):
    import json
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
    import listener_ceiling as lc
    cap = tmp_path / "cap.jsonl"
    lc.main(["generate", "--n", "1", "--seed", "5", "--levels", "3", "--out", str(tmp_path / "gen"),
             "--capture", str(cap)])
    rows = [json.loads(line) for line in cap.open()]
    assert len(rows) == 1 and rows[0]["level"] == 3
    assert [p.name for p in (tmp_path / "gen").iterdir()] == [rows[0]["file"]]
