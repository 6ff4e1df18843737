"""The game for every kind: the reader inverts every human action's narration and reads every kind's sentence;
the task planner's plan for a meant pair reaches the goal; fiser-ask plays move_to and change_state in both views."""
import json

import numpy as np
import pytest

from symbolic_fiser.actions.human import STATE_VERBS, HumanAction, _STATE_NARRATION
from symbolic_fiser.agents.asking.kinds import (destination_prior, destinations, listener_table, narrowed,
                                                sure_destination)
from symbolic_fiser.agents.asking.task_plan import RobotState, plan_task, satisfied
from symbolic_fiser.agents.registry import get
from symbolic_fiser.episode import load_episode
from symbolic_fiser.game import GameEnv
from symbolic_fiser.game.answers import PLACE
from symbolic_fiser.game.play import play
from symbolic_fiser.game.reader import TextError, TextReader
from symbolic_fiser.game.request import Request, RequestError, read_request

from conftest import FULL_DEV, full_dev_files, needs_full_dev

#: one action of every state-changing name, with arguments of the right kinds (objects "type#k", locations)
STATE_ACTIONS = [
    {"name": "human-toggle-on-location", "arguments": ["h", "sink"]},
    {"name": "human-toggle-off-location", "arguments": ["h", "stove"]},
    {"name": "human-toggle-on-movable-at-location", "arguments": ["h", "scanner#1", "shelf"]},
    {"name": "human-toggle-off-movable-at-location", "arguments": ["h", "modem#0", "table"]},
    {"name": "human-heat-obj", "arguments": ["h", "apple#2", "microwave"]},
    {"name": "human-cool-obj", "arguments": ["h", "banana#0", "refrigerator"]},
    {"name": "human-slice-obj", "arguments": ["h", "melon#1", "knife#0", "countertop"]},
    {"name": "human-soak-obj", "arguments": ["h", "rag#0", "sink"]},
    {"name": "human-clean-obj-at-location", "arguments": ["h", "shirt#2", "rag#0", "bed"]},
    {"name": "human-clean-location", "arguments": ["h", "broom#0", "floor"]},
]


def _task_text(actions, said="Soak it."):
    narration = " ".join(HumanAction.from_dict(a).narration() for a in actions)
    return (f"The human agent has taken a list of actions towards a goal, which includes: {narration} "
            f"Human stops and says, '{said}'")


def test_every_state_action_name_has_a_case():
    assert {a["name"] for a in STATE_ACTIONS} == set(_STATE_NARRATION)
    assert {HumanAction.from_dict(a).verb for a in STATE_ACTIONS} == set(STATE_VERBS)


@pytest.mark.parametrize("action", STATE_ACTIONS, ids=lambda a: a["name"])
def test_reader_inverts_every_state_action_narration(action):
    r = TextReader()
    r.read_task(_task_text([{"name": "human-move", "arguments": ["h", "floor", "bed"]}, action]))
    assert [a.to_dict() for a in r.actions] == [{"name": "human-move", "arguments": ["h", "floor", "bed"]}, action]


def test_reader_places_and_sets_what_the_human_changed():
    acts = [{"name": "human-move", "arguments": ["h", "floor", "sink"]},
            {"name": "human-toggle-on-location", "arguments": ["h", "sink"]},
            {"name": "human-soak-obj", "arguments": ["h", "rag#0", "sink"]}]
    r = TextReader()
    r.read_task(_task_text(acts))  # the partially observable case: nothing seen, only the human's sentences
    w = r.observation().world
    assert w["rag#0"].container == "sink" and w["rag#0"].relation == "inside"
    assert w["rag#0"].states == {"soaked": True}
    assert w["sink"].states == {"toggled": False}  # soaking switches the sink off (STATE_EFFECTS)
    assert r.request == Request("change_state", "soak", "it")


def test_reader_rejects_an_unknown_human_sentence():
    with pytest.raises(TextError, match="not a human action sentence"):
        TextReader().read_task("The human agent has taken a list of actions towards a goal, which includes: "
                               "Human juggles the rag 0. Human stops and says, 'Soak it.'")


@pytest.mark.parametrize("sentence, want", [
    ("Please bring me the dusty one.", Request("bring_me", None, "the dusty one")),
    ("Hand me that.", Request("bring_me", None, "that")),
    ("Can you put the thing over there.", Request("move_to", None, "the thing")),
    ("Put it to the large green box (box 2).", Request("move_to", "large green box (box 2)", "it")),
    ("Please move the piece_of_cloth in the cabinet to the sink.",
     Request("move_to", "sink", "the piece_of_cloth in the cabinet")),
    ("Can you toggle on the one on the shelf.", Request("change_state", "toggle", "the one on the shelf")),
    ("Please toggle the tool on.", Request("change_state", "toggle", "the tool")),
    ("Slice the unsliced one up.", Request("change_state", "slice", "the unsliced one")),
    ("Clean up the not soaked, dusty one.", Request("change_state", "clean", "the not soaked, dusty one")),
    ("Soak it.", Request("change_state", "soak", "it")),
])
def test_read_request(sentence, want):
    assert read_request(sentence) == want


def test_a_request_kind_is_the_registry_value():
    from symbolic_fiser.kinds import CHANGE_STATE, MOVE_TO, KindError
    r = read_request("Put it over there.")
    assert r.kind is MOVE_TO and r.destination_unsaid and r == Request(MOVE_TO, None, "it")
    assert not read_request("Put it to the sink.").destination_unsaid
    assert read_request("Soak it.").kind is CHANGE_STATE and not read_request("Soak it.").destination_unsaid
    with pytest.raises(KindError):
        Request("fetch", None, "it")


def test_request_listener_sentence_and_errors():
    assert read_request("Soak it.").listener_sentence == "Bring me that."
    assert read_request("Put the clean one over there.").listener_sentence == "Bring me the clean one."
    with pytest.raises(RequestError):
        read_request("Dance with me.")


@needs_full_dev
def test_every_full_dev_file_reads_its_actions_and_kind():
    for f in full_dev_files():
        raw = json.loads(f.read_text())
        ep = load_episode(f)
        r = TextReader()
        r.read_task(raw["task_description"])
        assert [a.to_dict() for a in r.actions] == [a.to_dict() for a in ep.observation.actions], f.name
        assert r.request.kind.name == ep.truth.kind, f.name
        if ep.truth.kind == "change_state":
            assert r.request.argument == ep.truth.argument, f.name


@needs_full_dev
def test_the_plan_of_a_meant_pair_reaches_the_goal_in_the_game():
    for f in full_dev_files():
        ep = load_episode(f)
        if ep.truth.kind == "bring_me":
            continue
        o, a = ep.truth.meant_pairs[0]
        plan = plan_task(RobotState(ep.observation.world, "floor", None), ep.truth.kind, o, a)
        assert plan, f.name
        env = GameEnv(f)
        env.reset()
        for action in plan:
            ob, _, done, _ = env.step(action)
            assert not done or action == plan[-1], (f.name, action, ob)
        assert env.terminated and "You reach the goal!" in ob, (f.name, plan, ob)


@needs_full_dev
def test_goals_that_hold_and_pairs_with_no_plan():
    ep = load_episode(FULL_DEV / "task-change_state-48-0-2.json")  # soak a rag
    w = ep.observation.world
    rag = next(o for o, _ in ep.truth.meant_pairs)
    assert not satisfied(w, "change_state", rag, "soak")
    assert satisfied(w.with_object(w[rag].with_state("soaked", True)), "change_state", rag, "soak")
    assert not satisfied(w, "move_to", rag, "sink") and satisfied(w, "move_to", rag, w[rag].container)
    start = RobotState(w, "floor", None)
    assert plan_task(start, "change_state", rag, "soak")[-1] == f"soak {rag.replace('#', ' ')}"
    assert plan_task(start, "change_state", rag, "heat") is None  # a rag is not cookable
    assert plan_task(RobotState(w, "floor", None), "move_to", rag, rag) is None
    from symbolic_fiser.kinds import CHANGE_STATE, MOVE_TO  # the kind as a value: the same answers
    assert plan_task(start, CHANGE_STATE, rag, "soak") == plan_task(start, "change_state", rag, "soak")
    assert satisfied(w, MOVE_TO, rag, w[rag].container) and not satisfied(w, CHANGE_STATE, rag, "soak")


def test_destination_prior_counts_the_humans_puts_and_asks_unless_sure():
    from symbolic_fiser.world import World
    acts = [HumanAction.from_dict({"name": "human-put-inside-location", "arguments": ["h", "rag#0", "sink"]})]
    places = ["sink", "bed", "table"]
    p = destination_prior(World({}), acts, candidates=places)
    assert p == {"sink": 0.5, "bed": 0.25, "table": 0.25}
    assert sure_destination(p) is None
    assert sure_destination({"sink": 0.95, "bed": 0.05}) == "sink"


def _play(path, fully):
    env = GameEnv(path, fully=fully, step_limit=40)
    dialogue = play(get("fiser-ask"), env)
    return env, dialogue


@needs_full_dev
@pytest.mark.parametrize("fully", [True, False], ids=["fully", "partially"])
def test_solves_a_move_to_with_an_unsaid_destination(fully):
    path = FULL_DEV / "task-move_to-15-10000-2.json"  # "Put it over there.": a rag to the sink, unsaid
    assert read_request(load_episode(path).observation.sentence).destination_unsaid
    env, d = _play(path, fully)
    actions = [t.action for t in d.turns]
    assert env.terminated and "You reach the goal!" in d.turns[-1].ob, actions
    assert actions[-1].startswith("put ") and actions[-1].endswith(" sink")


@needs_full_dev
@pytest.mark.parametrize("fully", [True, False], ids=["fully", "partially"])
def test_solves_a_soak(fully):
    path = FULL_DEV / "task-change_state-48-0-2.json"  # "Soak it.": a rag
    env, d = _play(path, fully)
    actions = [t.action for t in d.turns]
    assert env.terminated and "You reach the goal!" in d.turns[-1].ob, actions
    assert actions[-1].startswith("soak ")
    assert not any(a.startswith("give ") for a in actions)


class _Result:
    """A stand-in for the task listener's result: rows (attributes, argument) with weights and pair columns."""

    def __init__(self, rows, weights, pairs, extension):
        self.meanings, self.meaning_weights, self.pairs = rows, np.asarray(weights, float), pairs
        self.extension = np.asarray(extension, bool)


def _rag_to(places):
    """A belief: the rag, equally likely meant to go to each of `places`."""
    ep = load_episode(FULL_DEV / "task-move_to-15-10000-2.json")
    w = ep.observation.world
    rag = w.of_type("rag")[0]
    res = _Result([({"type": "rag"}, p) for p in places], [1.0] * len(places), [(rag, p) for p in places],
                  np.eye(len(places)))
    return w, rag, listener_table(res, w, "move_to")


@needs_full_dev
def test_the_place_question_is_weighed_by_expected_score():
    from symbolic_fiser.agents.asking.value import evaluate
    for places, asks in ((["sink", "bathtub"], False), (None, True)):
        ep_world = load_episode(FULL_DEV / "task-move_to-15-10000-2.json").observation.world
        places = places or [p for p in destinations(ep_world) if ep_world[p].is_location][:10]
        w, rag, b = _rag_to(places)
        assert PLACE in b.table.questions
        _, first = narrowed(b, "move_to", RobotState(w, "floor", None), set())
        v = evaluate(b, first, first, 40, 2)
        # two places: trying both costs less than the question (10); ten: asking first pays
        assert (v.choice == PLACE) is asks, (len(places), v.act, v.questions.get(PLACE))


@needs_full_dev
def test_a_finished_attempt_and_a_goal_that_holds_rule_pairs_out():
    w, rag, b = _rag_to(["sink", "bed", "table", w0 := "bathtub"])
    assert load_episode(FULL_DEV / "task-move_to-15-10000-2.json").observation.world[rag].container == w0
    state = RobotState(w, "floor", None)
    after, _ = narrowed(b, "move_to", state, {(rag, "sink")})  # tried; and the rag is in the bathtub already
    assert [m[2] for m, p in zip(b.table.meanings, after.weights) if p > 0] == ["bed", "table"]
    moved = RobotState(w.with_object(w[rag].placed("ontop", "bed")), "bed", None)
    after, _ = narrowed(b, "move_to", moved, set())  # the game did not end with the rag on the bed
    assert [m[2] for m, p in zip(b.table.meanings, after.weights) if p > 0] == ["sink", "table", "bathtub"]


@needs_full_dev
def test_partially_observable_asks_where_after_an_attempt_with_a_guessed_place_fails():
    path = FULL_DEV / "task-move_to-19-0-2.json"  # "Can you put it over there.": a scrub brush to the shelf
    env, d = _play(path, fully=False)
    actions = [t.action for t in d.turns]
    assert env.terminated and "You reach the goal!" in d.turns[-1].ob, actions
    first_put = next(i for i, a in enumerate(actions) if a.startswith("put "))
    if not actions[first_put].endswith(" shelf"):  # it guessed a place, and the guess was wrong
        assert actions[first_put + 1] == PLACE, actions
    assert actions[-1].endswith(" shelf")
