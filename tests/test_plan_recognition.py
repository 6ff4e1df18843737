import numpy as np
import pytest

from symbolic_fiser.inference import infer_goals
from symbolic_fiser.planning.cost import CostModel

from inference_helpers import allin, goal, house, move, observe, pick, put_on


def books_to_shelf_obs():
    w = house()
    acts = [move("table", "floor"), pick("book#0", "floor"), move("floor", "shelf"), put_on("book#0", "shelf"),
            move("shelf", "floor")]
    return observe(w, acts)


def test_cost_to_go_counts_pick_place_and_moves():
    w = house().with_human(at="floor")
    m = CostModel(w)
    g = goal(1, allin("book", "shelf"))
    # three books on the floor, human at the floor: relaxed = 3 picks + 3 puts + move to shelf
    assert m.relaxed_cost(g) == 7
    # sequential: each book a round trip from the target (move, pick, move, put)
    assert m.plan_cost(g) == 3 * 4
    g2 = goal(2, allin("cup", "cabinet", "inside"))
    # cups on the table, cabinet closed: move table, 2 picks, move cabinet, open, 2 puts
    assert m.relaxed_cost(g2) == 1 + 2 + 1 + 1 + 2


def test_obvious_goal_wins():
    obs = books_to_shelf_obs()
    goals = [goal(1, allin("book", "shelf")), goal(2, allin("book", "table")), goal(3, allin("cup", "shelf")),
             goal(4, allin("pen", "cabinet", "inside"))]
    post = infer_goals(obs, goals=goals)
    (best, p), *_ = post.top(4)
    assert best.key == goals[0].key and p > 0.9
    assert max(post.qsvo(), key=post.qsvo().get) == ("forall", "book", "ontop", "shelf")
    useful = post.useful_objects()
    assert useful["book#1"] > 0.9 and useful["book#2"] > 0.9
    assert useful.get("book#0", 0) < 0.1  # already on the shelf
    assert useful.get("cup#0", 0) < 0.1
    # rewards are on the benchmark's scale: 1 - remaining relaxed cost after the hand-over
    r = post.rewards(best)
    assert set(r) == {"book#1", "book#2"} and all(v < 0 for v in r.values())


def test_history_has_a_step_per_action_and_moves_towards_the_goal():
    obs = books_to_shelf_obs()
    goals = [goal(1, allin("book", "shelf")), goal(2, allin("book", "table")), goal(3, allin("cup", "shelf"))]
    seen = []
    post = infer_goals(obs, goals=goals, callback=lambda step, gs: seen.append(step.index))
    assert len(post.history) == len(obs.actions) + 1 and seen == list(range(len(obs.actions)))
    p_true = [np.exp(s.log_probs[0]) for s in post.history]
    assert p_true[-1] > p_true[0]
    assert np.allclose(np.exp(post.history[-1].log_probs), post.probs)


def test_two_goals_that_fit_equally_split_evenly():
    # books go to the shelf; the other sub-goal (cups or pens into the cabinet) has not started and the cups
    # and pens sit symmetrically on the table: the two groundings explain the actions equally well.
    obs = books_to_shelf_obs()
    a = goal(7, allin("book", "shelf"), allin("cup", "cabinet", "inside"))
    b = goal(7, allin("book", "shelf"), allin("pen", "cabinet", "inside"))
    c = goal(8, allin("cup", "shelf"))
    post = infer_goals(obs, goals=[a, b, c])
    pa, pb, pc = post.probs
    assert pa == pytest.approx(pb, rel=1e-9)
    assert pa > 0.45 and pc < 0.1


def test_noise_floor_keeps_every_goal_alive():
    obs = books_to_shelf_obs()
    goals = [goal(1, allin("cup", "table")), goal(2, allin("pen", "shelf"))]
    post = infer_goals(obs, goals=goals)
    assert np.all(post.probs > 0) and np.isclose(post.probs.sum(), 1.0)


def test_undoing_progress_counts_against_a_goal():
    w = house()
    acts = [move("table", "floor"), pick("book#0", "floor"), move("floor", "shelf"), put_on("book#0", "shelf"),
            pick("book#0", "shelf"), move("shelf", "table"), put_on("book#0", "table")]
    obs = observe(w, acts)
    shelf, table = goal(1, allin("book", "shelf")), goal(2, allin("book", "table"))
    post = infer_goals(obs, goals=[shelf, table])
    assert post.probs[1] > post.probs[0]


def test_unknown_option_is_an_error():
    with pytest.raises(TypeError, match="unknown plan-recognition option"):
        infer_goals(books_to_shelf_obs(), goals=[goal(1, allin("book", "shelf"))], betta=2)


def test_vectorised_likelihood_equals_the_goal_by_goal_reference():
    from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, loglik_matrix, loglik_matrix_fast
    w = house()
    acts = [move("table", "floor"), pick("book#0", "floor"), move("floor", "shelf"), put_on("book#0", "shelf"),
            move("shelf", "table"), pick("cup#0", "table"), move("table", "shelf"), put_on("cup#0", "shelf"),
            move("shelf", "floor")]
    obs = observe(w, acts)
    goals = [goal(1, allin("book", "shelf")), goal(2, allin("book", "shelf"), allin("cup", "shelf")),
             goal(3, allin("cup", "cabinet", "inside")), goal(4, allin("pen", "table"), allin("book", "shelf"))]
    cfg = ModelConfig()
    a = loglik_matrix(goals, Trajectory(obs), cfg)
    b = loglik_matrix_fast(goals, Trajectory(obs), cfg)
    assert np.allclose(a, b)
    assert a.sum(axis=0).argmin() == 2  # cups into the cabinet explains nothing


def test_qsvo_follows_the_meant_object_when_the_listener_gives_one():
    # books to the shelf started; cups into the cabinet not started: from the actions alone the book sub-goal
    # is the more likely, but if the listener says a cup is meant, the cup sub-goal is the remaining one.
    obs = books_to_shelf_obs()
    g = goal(7, allin("book", "shelf"), allin("cup", "cabinet", "inside"))
    post = infer_goals(obs, goals=[g])
    cup = ("forall", "cup", "inside", "cabinet")
    assert next(iter(post.qsvo(meant={"cup#0": 0.5, "cup#1": 0.5}))) == cup
    assert next(iter(post.qsvo(meant={"book#1": 1.0}))) == ("forall", "book", "ontop", "shelf")


def test_carry_detour_makes_relevant_objects_half_useful():
    from symbolic_fiser.world import Obj
    from inference_helpers import loc, scene, thing, act
    w = scene(loc("floor"), loc("table"), loc("sofa"),
              Obj("ashcan#0", "RECEPTACLE", "ashcan", "ashcan", ("has-inside",), "ontop", "table", {}),
              thing("pop#0", "floor", cls="FOOD", subclass="drink"), thing("pop#1", "floor", cls="FOOD", subclass="drink"),
              thing("juice#0", "sofa", cls="FOOD", subclass="drink"), thing("book#0", "sofa"))
    acts = [move("table", "floor"), pick("pop#0", "floor"), move("floor", "table"),
            act("human-put-inside-receptacle-at-location", "pop#0", "ashcan#0", "table")]
    obs = observe(w, acts)
    g = goal(26, allin("pop", "ashcan#0", "inside"))
    post = infer_goals(obs, goals=[g])
    u = post.useful_given(g)
    assert u["pop#1"] == 1.0
    assert u["juice#0"] == 0.5 and u["pop#0"] == 0.5 and u["ashcan#0"] == 0.5
    assert "book#0" not in u  # another subclass: the benchmark's planner has no operators for it
    assert infer_goals(obs, goals=[g], ff_carry_tie=0.0).useful_given(g) == {"pop#1": 1.0}


def test_plan_digest_is_json_and_reads_the_qsvo_given_the_sentence_when_told():
    import json
    from symbolic_fiser.evaluation.plan_metrics import plan_digest
    obs = books_to_shelf_obs()
    g = goal(7, allin("book", "shelf"), allin("cup", "cabinet", "inside"))
    post = infer_goals(obs, goals=[g])
    d = json.loads(json.dumps(plan_digest(post)))
    assert d["qsvo_from"] == "actions" and d["top_goals"][0]["subgoals"][0][1] == "book"
    d2 = plan_digest(post, meant={"cup#0": 1.0})
    assert d2["qsvo_from"] == "actions+sentence" and d2["qsvo"][0]["qsvo"] == ["forall", "cup", "inside", "cabinet"]


def test_stopping_right_after_finishing_a_forall_subgoal_needs_an_exists_next():
    # all three books go to the shelf and the human stops with the last put: under "books, then cups (∀)" the
    # human would have gone on to the first step of the cup sub-goal; under "books, then one pen (∃)" stopping
    # is allowed.
    from symbolic_fiser.logic.subgoal import Subgoal
    w = house()
    acts = [move("table", "floor")]
    for i, b in enumerate(["book#0", "book#1", "book#2"]):
        if i:
            acts.append(move("shelf", "floor"))
        acts += [pick(b, "floor"), move("floor", "shelf"), put_on(b, "shelf")]
    obs = observe(w, acts)
    forall_next = goal(9, allin("book", "shelf"), allin("cup", "shelf"))
    exists_next = goal(9, allin("book", "shelf"), Subgoal("exists", "pen", "ontop", "shelf", "shelf"))
    post = infer_goals(obs, goals=[forall_next, exists_next], cutoff=False)
    assert post.probs[1] > 10 * post.probs[0]


def test_cutoff_rule_disfavours_goals_far_too_big_for_the_trajectory():
    # one book placed, then a walk: a goal with a huge remaining plan makes a stop this early unlikely
    from inference_helpers import loc, scene, thing
    objs = [loc("floor"), loc("table"), loc("shelf"), loc("sofa"), thing("book#0", "floor"), thing("book#1", "floor")]
    objs += [thing(f"cup#{i}", "sofa") for i in range(3)] + [thing(f"pen#{i}", "sofa") for i in range(3)]
    objs += [thing(f"hat#{i}", "sofa") for i in range(3)]
    w = scene(*objs)
    acts = [move("table", "floor"), pick("book#0", "floor"), move("floor", "shelf"), put_on("book#0", "shelf"),
            move("shelf", "floor")]
    obs = observe(w, acts)
    small = goal(1, allin("book", "shelf"))
    big = goal(1, allin("book", "shelf"), allin("cup", "table"), allin("pen", "table"), allin("hat", "table"))
    with_cut = infer_goals(obs, goals=[small, big])
    without = infer_goals(obs, goals=[small, big], cutoff=False)
    assert with_cut.probs[0] > without.probs[0]
    assert with_cut.probs[0] > 0.9


def test_reweighted_posterior_moves_the_qsvo_with_the_new_goal_weights():
    # the two equally likely groundings of test_two_goals_that_fit_equally_split_evenly; if the sentence makes
    # the pen goal certain, the remaining sub-goal read with "a pen is meant" is the pen one, and the shape of
    # the distribution is checked
    obs = books_to_shelf_obs()
    a = goal(7, allin("book", "shelf"), allin("cup", "cabinet", "inside"))
    b = goal(7, allin("book", "shelf"), allin("pen", "cabinet", "inside"))
    post = infer_goals(obs, goals=[a, b])
    heard = post.reweighted(np.array([0.0, 1.0]))
    assert heard.top(1)[0][0] is b and post.probs[0] > 0.4  # the original is untouched
    q = heard.qsvo(meant={"pen#0": 1.0})
    assert next(iter(q)) == ("forall", "pen", "inside", "cabinet")
    with pytest.raises(ValueError):
        post.reweighted(np.array([1.0]))


def _bin_scene():
    """An ashcan on the floor, a book on the sofa, both waters on the table, one pop on the table and one on the
    countertop."""
    from symbolic_fiser.world import Obj
    from inference_helpers import loc, scene, thing
    return scene(loc("floor"), loc("table"), loc("countertop"), loc("sofa"),
                 Obj("ashcan#0", "RECEPTACLE", "ashcan", "ashcan", ("has-inside",), "ontop", "floor", {}),
                 thing("book#0", "sofa"), thing("water#0", "table", cls="FOOD", subclass="drink"),
                 thing("water#1", "table", cls="FOOD", subclass="drink"),
                 thing("pop#0", "table", cls="FOOD", subclass="drink"),
                 thing("pop#1", "countertop", cls="FOOD", subclass="drink"))


def test_an_empty_handed_walk_argues_against_the_goal_whose_objects_the_planner_would_carry_the_bin_to():
    # Books went into the ashcan on the floor; the human now walks to the table with an empty hand. Both waters
    # are on the table: the generator's planner would carry the ashcan there (carry_rule: 0.67); the pops lie at
    # two places, so a pop goal fetches and the walk fits it. Without the rule the waters, all at the table,
    # explained the walk best.
    from inference_helpers import act
    w = _bin_scene()
    acts = [move("floor", "sofa"), pick("book#0", "sofa"), move("sofa", "floor"),
            act("human-put-inside-receptacle-at-location", "book#0", "ashcan#0", "floor"), move("floor", "table")]
    obs = observe(w, acts)
    water = goal(1, allin("book", "ashcan#0", "inside"), allin("water", "ashcan#0", "inside"))
    pop = goal(2, allin("book", "ashcan#0", "inside"), allin("pop", "ashcan#0", "inside"))
    new = infer_goals(obs, goals=[water, pop])
    old = infer_goals(obs, goals=[water, pop], carry_rule=False)
    assert new.probs[1] > new.probs[0]
    assert old.probs[0] > old.probs[1]


@pytest.mark.parametrize("carry_rule,walked_rest", [(True, False), (False, False), (True, True)])
def test_carry_rule_fast_likelihood_equals_the_reference(carry_rule, walked_rest):
    from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, loglik_matrix, loglik_matrix_fast
    from inference_helpers import act
    w = _bin_scene()
    acts = [move("floor", "sofa"), pick("book#0", "sofa"), move("sofa", "floor"),
            act("human-put-inside-receptacle-at-location", "book#0", "ashcan#0", "floor"),
            pick("ashcan#0", "floor"), move("floor", "table"), put_on("ashcan#0", "table"),
            pick("water#0", "table"), act("human-put-inside-receptacle-at-location", "water#0", "ashcan#0", "table"),
            move("table", "countertop")]
    obs = observe(w, acts)
    goals = [goal(1, allin("book", "ashcan#0", "inside"), allin("water", "ashcan#0", "inside")),
             goal(2, allin("book", "ashcan#0", "inside"), allin("pop", "ashcan#0", "inside")),
             goal(3, allin("water", "ashcan#0", "inside"))]
    cfg = ModelConfig(carry_rule=carry_rule, walked_rest=walked_rest)
    a = loglik_matrix(goals, Trajectory(obs), cfg)
    b = loglik_matrix_fast(goals, Trajectory(obs), cfg)
    assert np.allclose(a, b, rtol=0, atol=1e-12)
    if carry_rule:  # the carry to the waters (both at the table) is the likely chunk under the water goal
        assert a[4, 0] > a[4, 1]


def test_walked_rest_counts_the_trailing_walk_to_the_next_object_once():
    # books shelved; the human walks to the bed where the one pad and one of three books lie. The walk is the
    # first move of the next fetch: with walked_rest the cut-off's remaining plan is one shorter for both goals.
    from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, goal_loglik
    from inference_helpers import loc, scene, thing
    w = scene(loc("floor"), loc("shelf"), loc("bed"), loc("sofa"),
              thing("hardback#0", "sofa"), thing("pad#0", "bed"), thing("book#0", "bed"), thing("book#1", "floor"),
              thing("book#2", "floor"))
    acts = [move("floor", "sofa"), pick("hardback#0", "sofa"), move("sofa", "shelf"), put_on("hardback#0", "shelf"),
            move("shelf", "bed")]
    obs = observe(w, acts)
    traj = Trajectory(obs)
    g = goal(1, allin("hardback", "shelf"), allin("pad", "shelf"))
    far = goal(2, allin("hardback", "shelf"), allin("book", "shelf"))
    for x in (g, far):
        on = goal_loglik(x, traj, ModelConfig(walked_rest=True))[-1]
        off = goal_loglik(x, traj, ModelConfig(walked_rest=False))[-1]
        assert on != off  # the end term changed
    # a walk that ends where nothing of the goal lies leaves the count alone
    obs2 = observe(w, acts[:-1] + [move("shelf", "floor")])
    traj2 = Trajectory(obs2)
    assert goal_loglik(g, traj2, ModelConfig(walked_rest=True))[-1] == goal_loglik(g, traj2, ModelConfig())[-1]


def test_a_trailing_walk_may_open_the_container_of_another_object_it_still_needs():
    # The generator's planner walks to the closed cabinet, opens it (one milk is inside) and then fetches the
    # milk on the table first. With trailing_opens="any" that fits "every milk into the ashcan"; with "next"
    # (only opens on the way to the object fetched) its end term is the noise floor, as for a goal of the
    # table's cup, whose objects are nowhere near the cabinet.
    from symbolic_fiser.world import Obj
    from inference_helpers import loc, scene, thing, act
    w = scene(loc("floor"), loc("table"), Obj("cabinet", "LOCATION", "cabinet", "cabinet", ("openable",), "inside", None,
                                                {"open": False}),
              Obj("ashcan#0", "RECEPTACLE", "ashcan", "ashcan", ("has-inside",), "ontop", "floor", {}),
              thing("milk#0", "table", cls="FOOD", subclass="drink"),
              Obj("milk#1", "FOOD", "drink", "milk", (), "inside", "cabinet", {}),
              thing("cup#0", "table"))
    acts = [move("floor", "cabinet"), act("human-open-location", "cabinet"), move("cabinet", "table")]
    obs = observe(w, acts)
    milk = goal(1, allin("milk", "ashcan#0", "inside"))
    cup = goal(2, allin("cup", "ashcan#0", "inside"))
    from symbolic_fiser.inference.likelihood import ModelConfig, Trajectory, goal_loglik
    traj = Trajectory(obs)
    end = {o: [goal_loglik(g, traj, ModelConfig(trailing_opens=o))[-1] for g in (milk, cup)] for o in ("any", "next")}
    assert end["any"][0] > end["next"][0] + 2  # the walk now fits the milk goal ...
    assert end["any"][1] == end["next"][1]  # ... and the cup goal is unchanged (the cabinet holds no cup)
    any_ = infer_goals(obs, goals=[milk, cup])
    nxt = infer_goals(obs, goals=[milk, cup], trailing_opens="next")
    assert any_.probs[0] > 0.9 and nxt.probs[0] < 0.7


def test_cutoff_kernel_trailing_applies_only_after_a_trailing_walk():
    from types import SimpleNamespace

    from symbolic_fiser.inference.likelihood import ModelConfig, _cutoff_probs
    shifted = ((-1, 1.0),)
    cfg = ModelConfig(cutoff_kernel_trailing=shifted)
    as_main = ModelConfig(cutoff_kernel=shifted)
    shipped = ModelConfig()
    # six actions, the hand empty before each pick and after each put; a trailing walk after the put at index 4
    trailing = SimpleNamespace(n=6, hand_empty=[True, True, False, True, True, True], last_step=3)
    ends_with_put = SimpleNamespace(n=6, hand_empty=[True, True, False, True, True, True], last_step=5)
    rem = [4, 5, 6, 7]
    assert _cutoff_probs(trailing, rem, cfg) == _cutoff_probs(trailing, rem, as_main)
    assert _cutoff_probs(trailing, rem, cfg) != _cutoff_probs(trailing, rem, shipped)
    assert _cutoff_probs(ends_with_put, rem, cfg) == _cutoff_probs(ends_with_put, rem, shipped)
