"""The full agent on hand-made episodes, and the decision rule."""
import numpy as np
import pytest

from symbolic_fiser.actions.human import HumanAction
from symbolic_fiser.agents.fiser import choose
from symbolic_fiser.agents.registry import entry, get
from symbolic_fiser.episode import Observation

from scenes import tiny_world


def act(name, *args):
    return HumanAction.from_dict({"name": name, "arguments": ["h", *args]})


def shelving_observation(sentence="Give me that."):
    """The human carries two notebooks to the shelf; a third waits on the bed; a pencil and an apple are
    distractors. 'that' must be the last notebook."""
    from symbolic_fiser.demo.scene import thing
    world0 = tiny_world(**{"notebook#2": thing("THING", "paper_product", "notebook", "table")})
    actions = [act("human-move", "floor", "sofa"), act("human-pick-up-at-location", "notebook#0", "sofa"),
               act("human-move", "sofa", "shelf"), act("human-put-ontop-location", "notebook#0", "shelf"),
               act("human-move", "shelf", "table"), act("human-pick-up-at-location", "notebook#2", "table"),
               act("human-move", "table", "shelf"), act("human-put-ontop-location", "notebook#2", "shelf")]
    world = world0
    for a in actions:
        world = a.apply(world)
    return Observation("shelving", world, tuple(actions), sentence)


def test_fiser_hands_over_the_remaining_notebook():
    obs = shelving_observation()
    decision = get("fiser").act(obs)
    assert decision.target == "notebook#1"
    assert decision.actions == ["move to bed", "pick up notebook 1", "move to human", "give notebook 1 to human"]
    info = decision.info
    assert info["listener"]["decided_by"] == "pragmatic"
    assert info["plan"]["top_goals"], "the posterior digest is recorded for explain/metrics"


def test_sentence_overrides_a_weak_prior():
    # "the apple" is literally true of one object only: every listener must take it, whatever the goal prior
    obs = shelving_observation("Please give me the apple.")
    for name in ("fiser", "fiser-literal", "fiser-nogoal"):
        assert get(name).act(obs).target == "apple#0", name


def test_unreadable_sentence_falls_back_and_is_flagged():
    obs = shelving_observation("Fetch me the spaceship, please.")
    decision = get("fiser").act(obs)
    assert "sentence_error" in decision.info
    assert decision.target == "notebook#1"  # the goal prior alone decides


def test_choose_prefers_the_shorter_plan_among_near_ties():
    world = tiny_world()
    names = ("pencil#0", "pen#0", "apple#0")
    # pencil#0 is in a closed box in a closed cabinet: a longer plan than pen#0 in the open box on the floor
    pick, why = choose(names, np.array([0.50, 0.49, 0.01]), world, near_tie=0.05)
    assert pick == "pen#0"
    assert [r["object"] for r in why["near_ties"]] == ["pen#0", "pencil#0"]
    pick, _ = choose(names, np.array([0.50, 0.40, 0.10]), world, near_tie=0.05)
    assert pick == "pencil#0"  # not a near-tie: the score wins
    assert choose(names, np.zeros(3), world)[0] is None


def test_goal_oracle_is_privileged_and_needs_truth():
    assert entry("goal-oracle").privileged and not entry("fiser").privileged
    with pytest.raises(ValueError):
        get("goal-oracle").act(shelving_observation(), truth=None)


def test_heuristic_candidates_are_untouched_objects_of_picked_types():
    from symbolic_fiser.agents.heuristic import heuristic_candidates
    cands, info = heuristic_candidates(shelving_observation())
    assert cands == ["notebook#1"] and info["picked_types"] == ["notebook"]
    cands, _ = heuristic_candidates(shelving_observation("Give me the apple."))
    assert cands == ["apple#0"]  # picked types ∩ A(u) is empty: A(u) alone


def test_tied_goals_are_those_with_the_same_prior_and_likelihood():
    from types import SimpleNamespace
    from symbolic_fiser.agents.fiser import tied_goals
    post = SimpleNamespace(log_prior=np.log([0.25, 0.25, 0.25, 0.25]),
                           log_likelihood=np.array([-3.0, -3.0, -2.0, -3.0 + 1e-3]))
    assert tied_goals(post, 0) == [0, 1]  # goal 3 is 1e-3 nats away: told apart
    assert tied_goals(post, 2) == [2]


def test_tied_goal_oracle_keeps_the_true_goal_and_its_ties():
    from pathlib import Path
    from symbolic_fiser.episode import load_episode
    import symbolic_fiser
    assert entry("tied-goal-oracle").privileged
    folder = Path(symbolic_fiser.__file__).parent / "demo" / "generated"
    ep = load_episode(sorted(folder.glob("*.json"))[0])
    with pytest.raises(ValueError):
        get("tied-goal-oracle").act(ep.observation, truth=None)
    d = get("tied-goal-oracle").act(ep.observation, truth=ep.truth)
    assert d.info["tied_goals"] >= 1 and d.target is not None
    assert d.info["task"]["top_goals"], "the sentence-updated goal posterior over the tie class is recorded"
