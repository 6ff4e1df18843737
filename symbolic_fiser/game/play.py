"""Playing an agent in the game: `play(agent, env) -> Dialogue`, and `OneShotPlayer`, which lets every one-shot agent
(``act(observation) -> Decision``) play unchanged.

A *step-wise agent* has ``name``, ``privileged`` and three methods::

    begin(opening, look, inv)                        # reset's ob, info['look'], info['inv']
    next_action() -> Move                            # the next action text, and why (JSON-able, or None)
    observe(action, ob, reward, done, look, inv)     # what the step showed

`play` gives it those strings and nothing else: never ``info['valid']`` (it leaks what the robot has not seen),
never the environment or its episode. Any environment with the benchmark's contract works (``reset() -> (ob,
info)``, ``step(action) -> (ob, reward, done, info)``, ``info['look']``, ``info['inv']``): the project's
`GameEnv`, or the benchmark's own ``HMTJerichoEnv``.
"""
from __future__ import annotations

import re
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Callable

from .answers import is_question
from .reader import TextReader, clean

STOP = "stop"
#: The most steps `play` takes when the environment has no step limit of its own (the benchmark's is 40).
MAX_STEPS = 1000


@dataclass(frozen=True)
class Move:
    """An agent's next action and, optionally, why (JSON-able: e.g. a question's expected score against acting
    now)."""

    action: str
    why: dict | None = None


@dataclass(frozen=True)
class Turn:
    action: str
    ob: str
    reward: float
    done: bool
    why: dict | None = None

    def to_dict(self) -> dict:
        d = asdict(self)
        if d["why"] is None:
            del d["why"]
        return d


def reached(turn: Turn) -> bool:
    """The step reached the goal: the environment's own goal check held (its reward carries the +100 the
    benchmark's environment, and `GameEnv` from the task's goal, give exactly then; every other step costs)."""
    return turn.done and turn.reward > 0


def is_handover(turn: Turn) -> bool:
    """A step that handed something to the human (its result says so; a refused `give` is not one)."""
    return turn.action.split()[:1] == ["give"] and clean(turn.ob).startswith("You give the ")


@dataclass
class Dialogue:
    """One game played: every step's action, result text, reward and why; the score (sum of rewards), steps
    (`moves`), questions asked, `success` (a step reached the goal) and `first_handover` (True/False: the first
    hand-over ended the game; None: nothing was handed over)."""

    episode: str
    agent: str
    fully: bool | None
    opening: str = ""
    turns: list[Turn] = field(default_factory=list)

    @property
    def score(self) -> float:
        return float(sum(t.reward for t in self.turns))

    @property
    def moves(self) -> int:
        return len(self.turns)

    @property
    def questions(self) -> int:
        return sum(is_question(t.action) for t in self.turns)

    @property
    def success(self) -> bool:
        return any(reached(t) for t in self.turns)

    @property
    def first_handover(self) -> bool | None:
        for t in self.turns:
            if is_handover(t):
                return reached(t)
        return None

    def to_dict(self) -> dict:
        return {"episode": self.episode, "agent": self.agent, "fully": self.fully, "score": self.score,
                "moves": self.moves, "questions": self.questions, "success": self.success,
                "first_handover": self.first_handover, "opening": self.opening,
                "turns": [t.to_dict() for t in self.turns]}

    @staticmethod
    def from_dict(d: dict) -> "Dialogue":
        return Dialogue(d["episode"], d["agent"], d.get("fully"), d.get("opening", ""),
                        [Turn(t["action"], t["ob"], t["reward"], t["done"], t.get("why")) for t in d["turns"]])


def _env_episode(env) -> str:
    for attr in ("path", "episode_path", "json_path"):  # ours, or the benchmark's HMTJerichoEnv
        p = getattr(env, attr, None)
        if isinstance(p, (str, Path)):
            return Path(p).name
    return ""


def play(agent, env, callback: Callable[[Turn, float], Any] | None = None, *, episode: str | None = None,
         max_steps: int = MAX_STEPS) -> Dialogue:
    """Play one game: `env.reset()`, then the agent's `next_action` / `env.step` / the agent's `observe` until the
    environment says done (or `max_steps`, for an environment without a step limit). The agent gets only the
    texts. `callback(turn, running_score)` after each step (e.g. to print the dialogue as it goes). A one-shot
    agent (``act``, no ``next_action``) is wrapped in `OneShotPlayer`."""
    if not hasattr(agent, "next_action"):
        agent = OneShotPlayer(agent)
    ob, info = env.reset()
    look, inv = _texts(info)
    dialogue = Dialogue(episode if episode is not None else _env_episode(env), getattr(agent, "name", "?"),
                        getattr(env, "fully", None), opening=ob)
    agent.begin(str(ob), look, inv)
    running = 0.0
    for _ in range(max_steps):
        move = agent.next_action()
        if isinstance(move, str):
            move = Move(move)
        action = str(move.action)
        ob, reward, done, info = env.step(action)
        turn = Turn(action, str(ob), float(reward), bool(done), move.why)
        dialogue.turns.append(turn)
        running += turn.reward
        if callback is not None:
            callback(turn, running)
        look, inv = _texts(info)
        agent.observe(action, turn.ob, turn.reward, turn.done, look, inv)
        if done:
            break
    return dialogue


def _texts(info) -> tuple[str, str]:
    """The two texts of `info` a robot may read (copied as plain strings: nothing else of `info` goes on)."""
    return str(info.get("look", "")), str(info.get("inv", ""))


# -- one-shot agents ------------------------------------------------------------------------------------------------
_BARE = re.compile(r"\b([a-z][a-z_]*)\b(?!\s+\d)")


def explicit_names(action: str, world) -> str:
    """`action` with every object named ``type k``: a bare type (the planner writes one when the type is unique
    in the world it planned on) is ambiguous to the game when the robot's world lacks an unseen object of that
    type, while ``type k`` always reads the same."""
    def sub(m):
        word = m.group(1)
        names = world.of_type(word)
        if len(names) == 1 and not world[names[0]].is_location:
            obj = world[names[0]]
            return f"{obj.type} {obj.index}" if obj.index is not None else word
        return word
    return _BARE.sub(sub, action)


class OneShotPlayer:
    """A one-shot agent as a step-wise one: at `begin` it reads the texts with `TextReader` into an
    `episode.Observation`, calls ``agent.act`` once, then sends the plan's actions one per step (objects written
    ``type k``: `explicit_names`), then "stop" if the game has not ended. A privileged agent gets `truth` (given
    here by the caller, never by `play`)."""

    def __init__(self, agent, truth=None, episode_id: str = "", domain=None):
        self.agent = agent
        self.name = getattr(agent, "name", "?")
        self.privileged = bool(getattr(agent, "privileged", False))
        self.truth = truth if self.privileged else None
        self.episode_id = episode_id
        self.domain = domain
        self.reader: TextReader | None = None
        self.decision = None
        self._plan: list[str] = []
        self._sent = 0

    def begin(self, opening: str, look: str, inv: str) -> None:
        self.reader = TextReader(self.domain)
        self.reader.read_opening(opening)
        self.reader.read_look(look)
        self.reader.read_inventory(inv)
        observation = self.reader.observation(self.episode_id)
        self.decision = self.agent.act(observation, self.truth)
        self._plan = [explicit_names(a, observation.world) for a in self.decision.actions]
        self._sent = 0

    def next_action(self) -> Move:
        if self._sent >= len(self._plan):
            self._sent += 1
            return Move(STOP)
        action = self._plan[self._sent]
        why = None
        if self._sent == 0:
            why = {"one_shot": True, "target": self.decision.target, "plan": list(self._plan)}
        self._sent += 1
        return Move(action, why)

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str, inv: str) -> None:
        pass  # the plan was fixed at `begin`
