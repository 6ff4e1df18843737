"""fiser-ask on a partially observable bring-me request: the task search outside v2's goal space (fiser-explore in
v2's, whose figures are its), and the task search's fallback search when the listener gives nothing left mass."""
import numpy as np
import pytest

from symbolic_fiser.agents.asking.explore import TaskExploreAgent
from symbolic_fiser.agents.fiser_explore import FiserExploreAgent
from symbolic_fiser.agents.registry import get
from symbolic_fiser.game import GameEnv
from symbolic_fiser.game.answers import TYPE
from symbolic_fiser.game.play import play

from conftest import FULL_DEV, needs_full_dev


def test_the_bring_me_search_follows_the_goal_space():
    assert get("fiser-ask", goal_space="full").bring_me_search_class() is TaskExploreAgent
    assert get("fiser-ask-never", goal_space="full").bring_me_search_class() is TaskExploreAgent
    assert get("fiser-ask", goal_space="v2").bring_me_search_class() is FiserExploreAgent
    assert get("fiser-ask").bring_me_search_class() is FiserExploreAgent  # the packaged domain's default: v2
    assert get("fiser-ask-full", goal_space="v2").bring_me_search_class() is TaskExploreAgent


@needs_full_dev
def test_a_that_request_of_a_new_goal_asks_the_type_first():
    # "Can you give me that?" (goal 37, level 4; meant: the alarm in the cabinet): fiser-explore handed over nine
    # wrong things and ran out of steps; the task search asks the type first (a wrong thing costs a whole try)
    env = GameEnv(FULL_DEV / "task-bring_me-37-0-4.json", fully=False, step_limit=40)
    ob, info = env.reset()
    agent = get("fiser-ask", goal_space="full")
    agent.begin(ob, info["look"], info["inv"])
    assert isinstance(agent.searcher, TaskExploreAgent)
    assert agent.next_action().action == TYPE
    v2 = get("fiser-ask", goal_space="v2")
    v2.begin(ob, info["look"], info["inv"])
    assert type(v2.searcher) is FiserExploreAgent


@needs_full_dev
def test_with_nothing_held_possible_it_tries_known_fits_first_and_listens_only_on_news(monkeypatch):
    # goal 39, "that" (meant: the soap on the toilet). With a listener that never leaves anything mass, the
    # robot searches: it hands over a soap as soon as it knows one (before looking further), and hears the
    # sentence again only when the description changed or a new soap was seen
    import symbolic_fiser.belief as belief
    from symbolic_fiser.belief.listener import BeliefListening
    agent = get("fiser-ask", goal_space="full")
    calls = []

    def empty(_agent, _obs, scene, *args, **kwargs):
        s = agent.searcher
        calls.append((s.sentence, s.known_fits()))
        n = len(scene.locations)
        return BeliefListening((), np.zeros(0), frozenset(), scene.locations, np.zeros(n), np.zeros(n),
                               np.zeros(0), [], [], [], False, draws=32)

    monkeypatch.setattr(belief, "listen_over_belief", empty)
    d = play(agent, GameEnv(FULL_DEV / "task-bring_me-39-10000-3.json", fully=False, step_limit=40))
    assert d.turns[0].action == TYPE and "soap" in d.turns[0].ob
    assert calls == [("Bring me the soap.", frozenset()), ("Bring me the soap.", frozenset({"soap#1"})),
                     ("Bring me the soap.", frozenset({"soap#0", "soap#1"}))]
    tries = [t for t in d.turns if (t.why or {}).get("rule") == "search: a known thing the description fits"]
    assert [t.why["what"] for t in tries] == ["soap#1", "soap#0"]
    # each try is the step right after the look that showed its soap
    assert [(d.turns[d.turns.index(t) - 1].action, t.action) for t in tries] == [
        ("move to table", "pick up soap 1 from bucket 1"), ("move to toilet", "pick up soap 0")]
    assert d.success and d.turns[-1].action == "give soap 0 to human"
