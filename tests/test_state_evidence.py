"""The human's state actions as plan-recognition evidence, on tiny hand-made worlds.

A sub-goal that asks for states (sliced, soaked, not dusty, ...) is the goal language's own `Subgoal` with
`subject_states` (the benchmark's scorer, planning/human_strips.py, reads its `subjects`)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from symbolic_fiser.inference import infer_goals
from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, loglik_matrix, loglik_matrix_fast
from symbolic_fiser.planning.cost import CostModel
from symbolic_fiser.logic.subgoal import Subgoal
from symbolic_fiser.world import Obj

from inference_helpers import act, goal, loc, move, observe, pick, put_in, scene


def sliced(t):
    return Subgoal("forall", t, None, None, None, subject_states=(("sliced", True),))


def soaked(t):
    return Subgoal("forall", t, None, None, None, subject_states=(("soaked", True),))


def onto(t, where):
    return Subgoal("forall", t, "ontop", where, where)


def _food(name, where):
    return Obj(name, "FOOD", "fruit", name.split("#")[0], ("cookable", "freezable", "sliceable"), relation="ontop",
               container=where, states={"cooked": False, "frozen": False, "sliced": False})


def _tool(name, where, abilities=()):
    states = {"soaked": False} if "soakable" in abilities else {}
    return Obj(name, "TOOL", "misc", name.split("#")[0], abilities, relation="ontop", container=where,
               states=states)


def _kitchen():
    sink = Obj("sink", "LOCATION", "inside", "sink", ("has-inside", "toggleable"), states={"toggled": False})
    return scene(loc("table"), loc("countertop"), sink,
                 _food("melon#0", "table"), _food("melon#1", "table"), _food("apple#0", "table"),
                 _food("apple#1", "countertop"), _tool("knife#0", "countertop"),
                 _tool("rag#0", "countertop", ("soakable",)), _tool("pen#0", "countertop"))


GOALS = [goal(1, sliced("melon")), goal(2, sliced("apple")), goal(3, onto("melon", "countertop")),
         goal(4, soaked("rag")), goal(5, onto("pen", "table"))]


def _posterior(actions):
    obs = observe(_kitchen().with_human(at=actions[0].location), actions)
    return infer_goals(obs, goals=GOALS), obs


def _p(post, tid):
    return float(sum(p for g, p in zip(post.goals, post.probs) if g.template_id == tid))


def _slice(x, knife, at):
    return act("human-slice-obj", x, knife, at)


def test_slicing_a_melon_moves_the_posterior_to_the_goal_that_needs_it():
    base = [pick("knife#0", "countertop"), move("countertop", "table")]
    before, _ = _posterior(base)
    after, _ = _posterior(base + [_slice("melon#0", "knife#0", "table")])
    assert _p(after, 1) > _p(before, 1)
    assert _p(after, 1) > 0.8 and _p(after, 1) > 20 * _p(after, 2)
    # picking up the knife already points at the slicing goals, not at the placement goals
    assert _p(before, 1) + _p(before, 2) > 0.8


def test_switching_the_sink_on_points_at_soaking():
    actions = [pick("rag#0", "countertop"), move("countertop", "sink"), act("human-toggle-on-location", "sink")]
    post, _ = _posterior(actions)
    assert post.top(1)[0][0].template_id == 4
    # the same walk without the toggle does not single the soaking goal out as strongly
    post2, _ = _posterior(actions[:2])
    assert _p(post, 4) > _p(post2, 4)


def test_a_state_action_no_goal_needs_gets_the_noise_floor_under_every_goal():
    actions = [pick("knife#0", "countertop"), move("countertop", "table"), _slice("melon#0", "knife#0", "table"),
               move("table", "countertop")]
    obs = observe(_kitchen().with_human(at="countertop"), actions)
    traj = Trajectory(obs)
    m = loglik_matrix_fast(GOALS, traj, ModelConfig())
    slice_row = m[2]  # not the last row (that one carries the end-of-trajectory terms)
    assert slice_row[0] > slice_row[1] + 3  # sliced(melon) explains it, sliced(apple) does not
    assert slice_row[1] == slice_row[2] == slice_row[3] == slice_row[4]  # the floor, the same for all others


def test_the_fast_likelihood_equals_the_reference_on_state_actions():
    runs = [
        [pick("knife#0", "countertop"), move("countertop", "table"), _slice("melon#0", "knife#0", "table"),
         _slice("melon#1", "knife#0", "table"), act("human-put-ontop-location", "knife#0", "table")],
        [pick("rag#0", "countertop"), move("countertop", "sink"), act("human-toggle-on-location", "sink"),
         put_in("rag#0", "sink"), act("human-soak-obj", "rag#0", "sink"), move("sink", "table")],
    ]
    for actions in runs:
        obs = observe(_kitchen().with_human(at=actions[0].location), actions)
        traj = Trajectory(obs)
        cfg = ModelConfig()
        np.testing.assert_allclose(loglik_matrix_fast(GOALS, traj, cfg), loglik_matrix(GOALS, traj, cfg),
                                   rtol=0, atol=1e-9)


def test_cost_to_go_of_a_state_sub_goal_falls_with_progress_and_is_zero_when_done():
    w = _kitchen().with_human(at="countertop")
    g = goal(1, sliced("melon"))
    plans = [CostModel(w).plan_cost(g)]
    for a in [pick("knife#0", "countertop"), move("countertop", "table"), _slice("melon#0", "knife#0", "table"),
              _slice("melon#1", "knife#0", "table")]:
        w = a.apply(w)
        plans.append(CostModel(w).plan_cost(g))
    assert plans[0] > plans[1] > plans[3] > plans[4] == 0, plans
    assert CostModel(w).parts(g)[0].satisfied
    # the knife is useful to hand over while slices are still to do; the relaxed cost counts its fetch
    m0 = CostModel(_kitchen().with_human(at="table"))
    assert "knife#0" in m0.handover(g)
    # two slices, the knife's pick, the walk to the countertop (delete-relaxed: the human never leaves the table)
    assert m0.relaxed_cost(g) == 2 + 1 + 1


def _sub(t, relation=None, target=None, **states):
    from symbolic_fiser.logic.subgoal import Subgoal

    lits = tuple(sorted(states.items()))
    return Subgoal("forall", t, relation, target, target, subject_states=lits)


def test_useful_pairs_per_kind():
    from symbolic_fiser.inference.pair_rewards import pair_rewards

    m = CostModel(_kitchen().with_human(at="table"))
    cs = pair_rewards(m, goal(1, _sub("melon", sliced=True)), "change_state")
    # slicing a melon saves the knife's fetch and a slice; an apple (same subclass: scored) saves nothing
    assert set(cs.rewards) == {("melon#0", "slice"), ("melon#1", "slice")}
    assert all(r > cs.default for r in cs.rewards.values())
    mv = pair_rewards(m, goal(3, _sub("melon", "ontop", "countertop")), "move_to")
    assert set(mv.rewards) == {("melon#0", "countertop"), ("melon#1", "countertop")}
    # moving a melon to where the goal does not want it, or an apple anywhere, is not useful
    assert mv.reward(("apple#0", "countertop")) == mv.default
    assert mv.reward(("melon#0", "table")) == mv.default
    bm = pair_rewards(m, goal(1, sliced("melon")), "bring_me")
    assert ("knife#0", None) in bm.rewards
    soak = pair_rewards(CostModel(_kitchen().with_human(at="table")), goal(4, _sub("rag", soaked=True)),
                        "change_state")
    assert set(soak.rewards) == {("rag#0", "soak")}


def test_move_to_rewards_are_the_benchmarks_ff_after_the_robots_move():
    from symbolic_fiser.inference.pair_rewards import benchmark_pairs

    w = _kitchen().with_human(at="table")
    subs = (_sub("melon", "ontop", "countertop"),)
    # relaxed plan now: pick both melons, walk to the countertop, put both = 5; after the robot puts melon#0
    # there: pick melon#1, walk, put = 3
    far = benchmark_pairs(w, subs, "move_to", remaining=10)
    assert far.rewards == {("melon#0", "countertop"): -3.0, ("melon#1", "countertop"): -3.0}
    assert far.default == -10.0
    # a pair the benchmark grounds but does not score (a melon onto the table: not one of the goal's positions)
    # earns -remaining steps; it is useful exactly when that beats -h_FF(now), i.e. a remaining plan shorter than
    # FF's count (meaning.py: reward > -hff)
    near = benchmark_pairs(w, subs, "move_to", remaining=4)
    assert near.rewards[("melon#0", "table")] == -4.0
    assert ("melon#0", "table") not in far.rewards
    # objects the goal does not involve are not grounded at all: never useful
    assert not any(x == "pen#0" for x, _ in near.rewards)


def test_change_state_rewards_on_a_state_goal():
    from symbolic_fiser.inference.pair_rewards import benchmark_pairs

    w = _kitchen().with_human(at="table")
    subs = (_sub("melon", sliced=True),)
    got = benchmark_pairs(w, subs, "change_state", remaining=10)
    # now: pick the knife at the countertop, walk there and back, slice twice; the robot's slice saves one slice
    h_after = -got.rewards[("melon#0", "slice")]
    assert got.rewards[("melon#1", "slice")] == -h_after
    both = w.with_object(w["melon#0"].with_state("sliced", True))
    last = benchmark_pairs(both, subs, "change_state", remaining=10)
    # with one melon left, the robot's slice finishes the goal: reward 0
    assert last.rewards == {("melon#1", "slice"): 0.0}
    assert h_after > 0


def test_a_trajectory_with_state_actions_keeps_order_evidence_and_exact_replay_sound():
    from symbolic_fiser.inference.exact_replay import exact_posterior
    from symbolic_fiser.inference.order_evidence import OrderEvidence

    actions = [pick("knife#0", "countertop"), move("countertop", "table"), _slice("melon#0", "knife#0", "table"),
               act("human-put-ontop-location", "knife#0", "table")]
    post, _ = _posterior(actions)
    ex = exact_posterior(post)
    assert ex.fallback and np.allclose(ex.probs, post.probs)  # not replayable: the fast posterior, no false zero
    for g in post.goals:  # the reward mixture of a goal with states comes from the cost model (no crash)
        post.reward_mixture(g)
    from symbolic_fiser.logic.subgoal import Subgoal

    # a pick-and-place goal on this trajectory: the chunk with the slice is scored up to its first step that
    # is not the planner's (the walk), and nothing crashes
    ev = OrderEvidence(post.trajectory, (Subgoal("forall", "melon", "ontop", "countertop", "countertop"),))
    assert np.isfinite(ev({}))


# -- the real episodes of the whole benchmark ---------------------------------------------------------------------
from conftest import full_dev_files, needs_full_dev  # noqa: E402


def _full_domain():
    from symbolic_fiser import logic

    return logic.load_domain().goal_space("full")


def _state_episodes(k):
    from symbolic_fiser.actions.human import STATE_EFFECTS
    from symbolic_fiser.episode import load_episode

    out = []
    for f in full_dev_files():
        ep = load_episode(f)
        if any(a.verb in STATE_EFFECTS for a in ep.observation.actions):
            out.append(ep)
    return out[:: max(1, len(out) // k)][:k]


@needs_full_dev
def test_fast_equals_reference_on_real_state_episodes():
    """On real episodes with state actions, over the truth's template's groundings and a spread of others."""
    from symbolic_fiser import logic

    domain = _full_domain()
    for ep in _state_episodes(4):
        goals = logic.ground_all(domain, ep.observation.world)
        tid = next(g.template_id for g in goals
                   if frozenset(g.subgoals) == frozenset(logic.read_benchmark_goal(ep.truth.goal)))
        chosen = [g for g in goals if g.template_id == tid][:60] + goals[:: max(1, len(goals) // 60)]
        traj = Trajectory(ep.observation)
        cfg = ModelConfig()
        np.testing.assert_allclose(loglik_matrix_fast(chosen, traj, cfg), loglik_matrix(chosen, traj, cfg),
                                   rtol=0, atol=1e-9, err_msg=ep.observation.name if hasattr(ep.observation, "name")
                                   else "")


@needs_full_dev
def test_incremental_state_subgoal_facts_equal_fresh_cost_models():
    """The cost facts of sub-goals with states, inherited along a real trajectory with state actions
    (`CostModel.state_reads`), equal those of a fresh cost model at every state."""
    from symbolic_fiser import logic
    from symbolic_fiser.inference.likelihood import GoalIndex, SubgoalStates

    domain = _full_domain()
    checked = 0
    for ep in _state_episodes(5):
        goals = logic.ground_all(domain, ep.observation.world)[::40]
        traj = Trajectory(ep.observation)
        idx = GoalIndex(goals, reads=traj.models[0].state_reads)
        assert idx.stateful
        states = SubgoalStates(traj, idx)
        for k in reversed(range(traj.n + 1)):
            fresh = CostModel(traj.states[k])
            assert states.costs(k) == [fresh.subgoal(s) for s in idx.subgoals], (k, traj.actions[k - 1])
            checked += 1
    assert checked >= 20


def test_posterior_exposes_useful_pairs_and_subgoal_arguments():
    actions = [pick("knife#0", "countertop"), move("countertop", "table"), _slice("melon#0", "knife#0", "table"),
               move("table", "countertop")]
    post, _ = _posterior(actions)
    pairs = post.useful_pairs("change_state")
    assert next(iter(pairs)) == ("melon#1", "slice") and pairs[("melon#1", "slice")] > 0.8
    top = post.top(1)[0][0]
    (sub, arg, w), = post.subgoal_arguments(top, "change_state")
    assert arg == "slice" and w == 1.0
    g3 = next(g for g in post.goals if g.template_id == 3)
    assert [a for _, a, _ in post.subgoal_arguments(g3, "move_to")] == ["countertop"]


#: templates grounded beside the truth's in the every-file test: states on things (4, 48, 67), on a location and a
#: concrete object (15), toggles (29), sliced fruit (1), and a v2 pick-and-place goal (3)
_RIVALS = (1, 3, 4, 15, 29, 48, 67)


@needs_full_dev
def test_the_posterior_runs_on_every_full_dev_file():
    """Every hmt-full-dev episode (all kinds): the posterior over its truth's template and a fixed set of other
    templates is a distribution, holds the truth, and the kind's useful pairs and the sub-goals' arguments come
    out. (The whole 69-template space on every file is benchmarks/plan_recognition_full.py: minutes.)"""
    from symbolic_fiser import logic
    from symbolic_fiser.episode import load_episode

    domain = _full_domain()
    ranks = []
    files = full_dev_files()
    assert len(files) == 121
    for f in files:
        ep = load_episode(f)
        world = ep.observation.world
        made: dict = {}
        goals = [g for tid in sorted({ep.truth.goal_idx, *_RIVALS})
                 for g in logic.ground(domain.template(tid), world, domain, made)]
        post = infer_goals(ep.observation, goals=goals)
        assert np.isfinite(post.probs).all() and abs(post.probs.sum() - 1) < 1e-9, f.name
        truth = frozenset(logic.read_benchmark_goal(ep.truth.goal))
        order = post._ranked()
        rank = next(r for r, i in enumerate(order) if frozenset(goals[i].subgoals) == truth)
        ranks.append(rank)
        top = post.top(1)[0][0]
        post.summary()
        assert abs(sum(w for w, _ in post.reward_mixture(top).components) - 1) < 1e-9
        assert post.subgoal_arguments(top, ep.truth.kind)
        post.pair_rewards(top, ep.truth.kind)
    # not a tuned figure, a floor far below what the model reaches (benchmarks/plan_recognition_full.py)
    assert sum(r < 5 for r in ranks) >= 0.8 * len(ranks)


def test_a_state_action_after_the_finishing_put_lifts_the_stop_rule():
    # the pen shelved finishes a ∀ sub-goal; the human then switches the sink on and soaks the rag lying in it (the
    # next ∀ sub-goal begun, a second rag still dry): the stop is not "right after finishing a ∀ sub-goal"
    sink = Obj("sink", "LOCATION", "inside", "sink", ("has-inside", "toggleable"), states={"toggled": False})
    rag0 = Obj("rag#0", "TOOL", "misc", "rag", ("soakable",), relation="inside", container="sink",
               states={"soaked": False})
    world = scene(loc("table"), loc("countertop"), sink, _tool("pen#0", "countertop"), rag0,
                  _tool("rag#1", "table", ("soakable",)))
    both = goal(6, onto("pen", "table"), soaked("rag"))
    actions = [pick("pen#0", "countertop"), move("countertop", "table"), act("human-put-ontop-location", "pen#0",
               "table"), move("table", "sink"), act("human-toggle-on-location", "sink"),
               act("human-soak-obj", "rag#0", "sink")]
    traj = Trajectory(observe(world.with_human(at="countertop"), actions))
    cfg = ModelConfig(cutoff=False)
    last = loglik_matrix([both], traj, cfg)[-1, 0]
    assert last > np.log(0.5)  # the soak is explained, and no stop-rule floor (log η ≈ −3.9) is added
    for c in (cfg, ModelConfig()):
        np.testing.assert_allclose(loglik_matrix_fast([both] + GOALS, traj, c), loglik_matrix([both] + GOALS, traj, c),
                                   rtol=0, atol=1e-9)
