"""P(goal | actions, kind): a change_state sentence rules out the templates the benchmark never poses it on."""
from dataclasses import dataclass, replace

import numpy as np

from symbolic_fiser.inference.kind_prior import condition_on_kind, kind_mask, posable_templates

from conftest import FULL_DEV, needs_full_dev

# spec section 10: "change_state can be generated only for goals whose states sit on movable objects"
SPEC_CHANGE_STATE = {1, 4, 5, 6, 11, 15, 16, 21, 22, 23, 29, 48, 50, 51, 67, 68}


@dataclass(frozen=True)
class _Goal:
    template_id: int | None


@dataclass(frozen=True)
class _Posterior:
    goals: tuple
    probs: np.ndarray

    def reweighted(self, probs):
        return replace(self, probs=np.asarray(probs))


def test_change_state_is_posable_on_the_spec_templates_only():
    assert posable_templates(None, "change_state") == SPEC_CHANGE_STATE


def test_bring_me_and_move_to_are_posable_on_every_template():
    assert posable_templates(None, "bring_me") is None
    assert posable_templates(None, "move_to") is None
    assert kind_mask([_Goal(9)], "move_to") is None


def test_conditioning_zeroes_the_templates_that_cannot_pose_the_kind():
    post = _Posterior((_Goal(9), _Goal(11), _Goal(1), _Goal(None)), np.array([0.5, 0.3, 0.1, 0.1]))
    out = condition_on_kind(post, "change_state")
    # goal 9 (the floor, a location: no robot verb sets its states) is out; the rest renormalised
    assert np.allclose(out.probs, [0.0, 0.6, 0.2, 0.2])
    assert condition_on_kind(post, "move_to") is post


def test_conditioning_keeps_the_posterior_when_no_posable_goal_has_mass():
    post = _Posterior((_Goal(9), _Goal(11)), np.array([1.0, 0.0]))
    assert condition_on_kind(post, "change_state") is post


@needs_full_dev
def test_fiser_change_state_context_has_no_unposable_goal():
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.episode import load_episode
    ep = load_episode(FULL_DEV / "task-change_state-29-0-2.json")
    agent = get("fiser", goal_space="full")
    raw = agent.posterior(ep.observation)
    mask = kind_mask(raw.goals, "change_state")
    assert raw.probs[~mask].sum() > 0  # plan recognition alone leaves mass on goals it cannot be
    _, _, _, (post, keep, _) = agent.task_context(ep.observation, None, "change_state")
    tids = post.goals.template_ids() if hasattr(post.goals, "template_ids") else [g.template_id for g in post.goals]
    assert all(tids[i] in SPEC_CHANGE_STATE for i in keep)
    assert abs(float(post.probs.sum()) - 1.0) < 1e-9
