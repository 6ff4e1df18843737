"""The listener over the task kinds (spec section 10): (kind, description, argument) meanings, P(m | g) over
(object, argument) rewards, said and unsaid arguments, the kind-aware decision of fiser and goal-oracle."""
import json

import numpy as np
import pytest

from symbolic_fiser.kinds import CHANGE_STATE, MOVE_TO
from symbolic_fiser.language.meanings import SUBCLASS, TaskMeanings, task_prior_pairs
from symbolic_fiser.language.rsa import TaskPragmatics
from symbolic_fiser.language.task_listener import listen_task
from symbolic_fiser.language.task_reading import TaskReading, read_task
from symbolic_fiser.language.utterance import Utterance

from conftest import FULL_DEV, dev_files, full_dev_files, needs_dev, needs_full_dev
from language_world import kitchen


def _prior(tm, rewards):
    gi, mi, p = task_prior_pairs(tm, [rewards])
    out = np.zeros(len(tm))
    out[mi] = p
    return out


def test_task_prior_is_one_softmax_over_every_argument():
    w = kitchen()
    rewards = {("book#1", "box#1"): -2.0, ("book#1", "tray#0"): -3.0}
    tm = TaskMeanings(w, MOVE_TO, rewards)
    p = _prior(tm, rewards)
    assert p.sum() == pytest.approx(1.0)
    best = {a: p[[k for k in range(len(tm)) if tm.argument(k) == a]].max() for a in tm.arguments}
    # the same descriptions for both destinations, rewards 1 apart: the best one with box#1 weighs exp(3 * 1)
    # times the best with tray#0 (one normalisation over both destinations)
    assert best["box#1"] / best["tray#0"] == pytest.approx(np.exp(3.0), rel=1e-6)
    held = np.flatnonzero(p > 0)
    assert all(set(tm.space.objects(int(tm.row(k)))) == {"book#1"} for k in held)  # every match useful


def test_task_meanings_have_no_subclass_level_description_but_bring_me_does():
    w = kitchen()
    rewards = {("book#1", "box#1"): -1.0, ("book#0", "box#1"): -1.0}
    tm = TaskMeanings(w, MOVE_TO, rewards)
    p = _prior(tm, rewards)
    levels = tm.space.level[tm.row(np.flatnonzero(p > 0))]
    assert SUBCLASS not in set(levels.tolist())
    assert set(levels.tolist()) >= {0, 1, 3}


def test_unsaid_destination_is_true_of_every_destination_and_said_one_of_its_own():
    w = kitchen()
    rewards = {("book#1", "box#1"): -1.0, ("book#1", "tray#0"): -1.0}
    tm = TaskMeanings(w, MOVE_TO, rewards)
    prag = TaskPragmatics(tm, _prior(tm, rewards))
    unsaid = prag.columns([Utterance()])
    said = prag.columns([Utterance()], "tray#0")
    assert len(unsaid) == 1 and len(said) == 1
    args = [tm.arguments[a] for a in prag.args]
    assert prag.truth[:, unsaid[0]].all()
    assert [a for a, t in zip(args, prag.truth[:, said[0]]) if t] == ["tray#0"] * int(prag.truth[:, said[0]].sum())
    assert prag.costs[said[0]] == prag.costs[unsaid[0]] + 1
    # change_state always says its verb: no unsaid column
    cs = TaskMeanings(w, CHANGE_STATE, {("book#1", "soak"): -1.0})
    assert TaskPragmatics(cs, _prior(cs, {("book#1", "soak"): -1.0})).columns([Utterance()]) == []


def test_unsaid_destination_follows_the_goals():
    """'Put it over there.': the destination is the goals' own; a goal context that puts 9 to 1 on tray#0
    sends the book there, and the other way round sends it to box#1."""
    w = kitchen()
    to_box = {("book#1", "box#1"): -1.0}
    to_tray = {("book#1", "tray#0"): -1.0}
    reading = TaskReading(MOVE_TO, Utterance(), None)
    for heavy, light, dest in ((to_tray, to_box, "tray#0"), (to_box, to_tray, "box#1")):
        r = listen_task(reading, w, [(0.9, heavy), (0.1, light)])
        assert r.mode == "pragmatic"
        best = r.ranked()[0][0]
        assert best == ("book#1", dest)
        assert r.goal_posterior[0] == pytest.approx(0.9)


def test_said_destination_overrides_the_goal_prior():
    w = kitchen()
    reading = TaskReading(MOVE_TO, Utterance(), "box#1")
    r = listen_task(reading, w, [(0.9, {("book#1", "tray#0"): -1.0}), (0.1, {("book#1", "box#1"): -1.0})])
    assert r.ranked()[0][0] == ("book#1", "box#1")
    assert r.goal_posterior[1] == pytest.approx(1.0)


def test_change_state_picks_the_object_whose_state_the_goal_needs():
    """'Soak it.': of the two soakable objects only book#0's soaking serves the goal."""
    w = kitchen()
    reading = TaskReading(CHANGE_STATE, Utterance(), "soak")
    r = listen_task(reading, w, [(1.0, {("book#0", "soak"): -1.0, ("apple#0", "heat"): -1.0})])
    assert r.ranked()[0][0] == ("book#0", "soak")
    assert all(a == "soak" for (_, a), s in r.ranked() if s > 0)


@needs_full_dev
def test_every_full_dev_sentence_reads_as_its_kind_and_argument():
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.language.semantics import literal_objects
    for f in full_dev_files():
        ep = load_episode(f)
        raw = json.loads(f.read_text())
        reading = read_task(ep.observation.sentence, ep.observation.world)
        if ep.truth.kind == "bring_me":
            assert reading is None, f
            continue
        assert reading is not None and reading.kind.name == ep.truth.kind, f
        assert reading.argument == raw["utterance"][2], f
        assert set(literal_objects(reading.utterance, ep.observation.world)) == {
            o for o, _ in raw["_objects_in_utterance"]}, f


@needs_dev
def test_no_v2_sentence_reads_as_a_task():
    from symbolic_fiser.episode import load_episode
    for f in dev_files()[::20]:
        ep = load_episode(f)
        assert read_task(ep.observation.sentence, ep.observation.world) is None, f


def _judge(path, actions):
    from symbolic_fiser.game import GameEnv
    raw = json.loads(path.read_text())
    env = GameEnv(path, fully=True, step_limit=len(raw["demo_actions"]))
    env.reset()
    for a in actions:
        _, r, done, _ = env.step(a)
        if done:
            return r > 0
    return False


@needs_full_dev
@pytest.mark.parametrize("name", ["task-move_to-2-0-2.json", "task-move_to-14-0-2.json",
                                  "task-move_to-26-0-2.json"])
def test_goal_oracle_move_to_with_unsaid_destination_picks_the_goals_destination(name):
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.episode import load_episode
    path = FULL_DEV / name
    ep = load_episode(path)
    assert read_task(ep.observation.sentence, ep.observation.world).argument is None  # "over there"
    d = get("goal-oracle").act(ep.observation, ep.truth)
    assert d.argument == ep.truth.argument
    assert (d.target, d.argument) in set(ep.truth.meant_pairs)
    assert _judge(path, d.actions)


@needs_full_dev
def test_fiser_decides_a_move_to_with_its_argument():
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.episode import load_episode
    path = FULL_DEV / "task-move_to-25-0-2.json"
    ep = load_episode(path)
    d = get("fiser", goal_space="full").act(ep.observation)
    assert d.argument is not None and d.info["listener"]["kind"] == "move_to"
    assert (d.target, d.argument) in set(ep.truth.meant_pairs)
    assert _judge(path, d.actions)


def test_mixture_speaker_equals_per_goal_for_one_goal_and_literal_weights_are_l0():
    w = kitchen()
    rewards = {("book#1", "box#1"): -1.0, ("book#0", "box#1"): -1.0, ("book#1", "tray#0"): -2.0}
    reading = TaskReading(MOVE_TO, Utterance(), None)
    per = listen_task(reading, w, [(1.0, rewards)])
    mix = listen_task(reading, w, [(1.0, rewards)], speakers="mixture")
    assert per.pairs == mix.pairs
    assert np.allclose(per.pragmatic, mix.pragmatic)
    assert np.allclose(per.literal, mix.literal)
    # "over there" with "that": L_0 is the prior itself
    assert np.allclose(per.literal, per.prior)
    with pytest.raises(ValueError):
        listen_task(reading, w, [(1.0, rewards)], speakers="nobody")


@needs_full_dev
def test_plan_useful_decides_a_change_state_with_its_verb():
    from symbolic_fiser.agents.registry import get
    from symbolic_fiser.episode import load_episode
    path = FULL_DEV / "task-change_state-29-0-2.json"
    ep = load_episode(path)
    d = get("plan-useful", goal_space="full").act(ep.observation)
    assert d.argument == "toggle"
    assert (d.target, d.argument) in set(ep.truth.meant_pairs)
    assert _judge(path, d.actions)
