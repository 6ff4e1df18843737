"""`play(agent, env)`: the robot sees only the game's texts; one-shot agents play their plan unchanged; the
Dialogue's score, questions, success and first hand-over; `eval --game` and `play` on the command line."""
from __future__ import annotations

import json

import pytest

from conftest import dev_files, needs_dev
from symbolic_fiser.agents.registry import Decision, get
from symbolic_fiser.cli import main
from symbolic_fiser.episode import load_episode
from symbolic_fiser.evaluation.loop import evaluate_episode
from symbolic_fiser.game import Dialogue, GameEnv, Move, OneShotPlayer, play
from symbolic_fiser.game.play import explicit_names

SECRET = "open the-box-that-hides-the-apple"


class LeakyEnv:
    """A GameEnv whose info carries a secret everywhere but in the two texts a robot may read."""

    def __init__(self, env):
        self.env = env

    def _leak(self, info):
        info = dict(info)
        info["valid"] = [SECRET]
        info["truth"] = SECRET
        return info

    def reset(self):
        ob, info = self.env.reset()
        return ob, self._leak(info)

    def step(self, action):
        ob, r, d, info = self.env.step(action)
        return ob, r, d, self._leak(info)


class Spy:
    """A step-wise agent that records every argument it is given."""

    name, privileged = "spy", False

    def __init__(self, actions):
        self.actions = list(actions)
        self.got = []

    def begin(self, opening, look, inv):
        self.got.append(("begin", opening, look, inv))

    def next_action(self):
        return Move(self.actions.pop(0) if self.actions else "stop", {"left": len(self.actions)})

    def observe(self, action, ob, reward, done, look, inv):
        self.got.append(("observe", action, ob, reward, done, look, inv))


@needs_dev
def test_the_agent_gets_only_the_texts():
    f = dev_files()[0]
    spy = Spy(["look", "move to human", "inventory"])
    play(spy, LeakyEnv(GameEnv(f, fully=False)))
    args = [a for call in spy.got for a in call[1:]]
    assert all(isinstance(a, (str, float, bool)) for a in args)  # plain texts and numbers: no env, no info dict
    assert not any(SECRET in a for a in args if isinstance(a, str))
    assert [c[0] for c in spy.got] == ["begin", "observe", "observe", "observe", "observe"]


@needs_dev
def test_a_one_shot_agent_decides_on_what_the_texts_say():
    """The agent's Observation is the reader's: change the sentence in the opening text and the agent hears the
    changed sentence (it never reads the episode file)."""
    f = dev_files()[0]
    heard = []

    class Ear:
        name, privileged = "ear", False

        def act(self, observation, truth=None):
            heard.append((observation.sentence, truth))
            return Decision([], None, {})

    class Reworded(GameEnv):
        def reset(self):
            ob, info = super().reset()
            i = ob.index("Human stops and says '")
            j = ob.index("'", i + len("Human stops and says '"))
            return ob[:i] + "Human stops and says 'Bring me the apple.'" + ob[j + 1:], info

    d = play(OneShotPlayer(Ear(), truth="the truth"), Reworded(f))
    assert heard == [("Bring me the apple.", None)]  # and a non-privileged agent is never given the truth
    assert [t.action for t in d.turns] == ["stop"]


@needs_dev
@pytest.mark.parametrize("name", ["fiser", "heuristic", "random", "oracle", "plan-useful"])
def test_one_shot_agents_play_their_plan(name):
    """On episodes whose fully observable opening shows everything the file does (nothing in a closed receptacle
    on the floor: elsewhere an agent such as `random` may choose among objects the robot cannot see)."""
    agent = get(name)
    for f in dev_files()[::40]:
        ep = load_episode(f)
        w = ep.observation.world
        if any(w[o.container].is_receptacle and w[w[o.container].container].name == "floor"
               and w[o.container].states.get("open") is False for o in w if o.container in w):
            continue
        truth = ep.truth if agent.privileged else None
        decision = agent.act(ep.observation, truth)
        d = play(OneShotPlayer(agent, truth, ep.id), GameEnv(f, fully=True))
        plan = [explicit_names(a, ep.observation.world) for a in decision.actions]
        sent = [t.action for t in d.turns]
        assert sent[:len(plan)] == plan[:len(sent)]
        assert sent == plan if d.success else sent == plan + ["stop"]
        # the game's success is the one-shot simulator's (within 40 steps)
        assert d.success == bool(evaluate_episode(agent, f).metrics["success_at_40"]), (name, f.name)


@needs_dev
def test_dialogue_counts_score_questions_and_the_first_handover():
    f = next(p for p in dev_files() if load_episode(p).truth.level == 2)
    ep = load_episode(f)
    meant = ep.truth.meant[0]
    wrong = next(o.name for o in ep.observation.world if o.movable and not o.is_receptacle
                 and o.name not in ep.truth.meant and o.container in ep.observation.world.locations
                 and not ep.observation.world[o.container].openable)
    world = ep.observation.world

    def fetch(n):  # the meant object, wherever it is: the planner's hand-over plan
        from symbolic_fiser.planning.bfs import plan_handover
        return [explicit_names(a, world) for a in plan_handover(world, [n]).actions]

    script = ["question: which type do you mean", "look"] + fetch(wrong) + fetch(meant)
    env = GameEnv(f, fully=True)
    d = play(Spy(script), env)
    assert d.success and d.first_handover is False
    assert d.questions == 1
    assert d.score == sum(t.reward for t in d.turns) == env._score  # the env's own running score
    assert d.moves == len(script)
    assert d.turns[-1].ob.endswith("You reach the goal!")
    back = Dialogue.from_dict(json.loads(json.dumps(d.to_dict())))
    assert back.to_dict() == d.to_dict()


@needs_dev
def test_the_step_limit_ends_a_game():
    d = play(Spy(["look"] * 100), GameEnv(dev_files()[0], fully=False, step_limit=7))
    assert d.moves == 7 and not d.success and d.first_handover is None and d.score == 0


def test_explicit_names():
    from symbolic_fiser.world import World, make_obj
    w = World({"floor": make_obj("floor", "LOCATION", "ontop", "floor", ("has-ontop",), None, None, {}),
               "box#0": make_obj("box#0", "RECEPTACLE", "box", "box", ("has-inside",), "ontop", "floor", {}),
               "apple#1": make_obj("apple#1", "FOOD", "fruit", "apple", (), "inside", "box#0", {})})
    assert explicit_names("pick up apple from box", w) == "pick up apple 1 from box 0"
    assert explicit_names("move to floor", w) == "move to floor"
    assert explicit_names("give apple 1 to human", w) == "give apple 1 to human"


@needs_dev
def test_eval_game_table_predictions_and_resume(tmp_path, capsys):
    files = [str(f) for f in dev_files()[:6]]
    out, js = tmp_path / "g.jsonl", tmp_path / "g.json"
    assert main(["eval", *files, "--game", "--agent", "fiser", "--out", str(out), "--json", str(js),
                 "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "game: fully observable, step limit 40" in text
    for col in ("success", "score", "steps", "questions", "first_handover"):
        assert col in text
    rows = [json.loads(x) for x in out.read_text().splitlines()]
    assert [r["episode"] for r in rows] == [f.rsplit("/", 1)[1] for f in files]
    assert all(r["game"] == {"fully": True, "steps": 40} and r["dialogue"]["turns"] for r in rows)
    summary = json.loads(js.read_text())
    # resume: the same lines, the same summary
    part = tmp_path / "p.jsonl"
    part.write_text("".join(x + "\n" for x in out.read_text().splitlines()[:3]))
    assert main(["eval", *files, "--game", "--agent", "fiser", "--out", str(part), "--resume", "--json",
                 str(tmp_path / "p.json"), "--no-progress"]) == 0
    assert part.read_text() == out.read_text()
    again = json.loads((tmp_path / "p.json").read_text())
    for s in (summary, again):
        s.pop("ms_per_episode")
    assert again == summary
    # a one-shot run cannot resume a game file, nor a partial game a full one
    capsys.readouterr()
    assert main(["eval", *files, "--agent", "fiser", "--out", str(part), "--resume", "--no-progress"]) == 2
    assert main(["eval", *files, "--game", "--partial", "--agent", "fiser", "--out", str(part), "--resume",
                 "--no-progress"]) == 2
    assert "game" in capsys.readouterr().err
    # compare: success by default, score by the sign test on per-episode differences
    assert main(["compare", str(out), str(part)]) == 0
    assert main(["compare", str(out), str(part), "--metric", "score"]) == 0
    assert "mean A" in capsys.readouterr().out


@needs_dev
def test_eval_game_records_a_failing_episode_and_goes_on(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{}")
    assert main(["eval", str(bad), str(dev_files()[0]), "--game", "--agent", "fiser", "--no-progress"]) == 0
    captured = capsys.readouterr()
    assert "1 failure(s)" in captured.out and "bad.json" in captured.err


@needs_dev
def test_play_command_prints_the_dialogue(capsys):
    assert main(["play", str(dev_files()[0]), "--agent", "fiser"]) == 0
    text = capsys.readouterr().out
    assert "Human stops and says" in text and "why: one-shot plan for" in text
    assert text.strip().splitlines()[-1].startswith("result: success")


@needs_dev
@pytest.mark.parametrize("fully", [True, False])
def test_the_game_step_limit_reaches_the_asking_robot(fully):
    """`eval --game --steps N`: the robot plans within the game's N steps. Three steps cannot fetch anything (the
    shortest hand-over is move, pick up, move, give), so it stops at once."""
    from symbolic_fiser.evaluation.game import GameEpisode
    agent = get("fiser-ask")
    record = GameEpisode(fully=fully, step_limit=3)(agent, dev_files()[0])
    assert agent.step_limit == 3
    assert record.actions == ["stop"]  # not even a move: nothing could follow it
    record = GameEpisode(fully=fully, step_limit=40)(agent, dev_files()[0])
    assert agent.step_limit == 40 and record.metrics["success"] == 1.0
