"""`eval --game`: every episode played as the benchmark's game (`game.GameEnv`, `game.play`), scored by its reward.

Per episode: ``success`` (a step reached the goal: the human holds an object of A(m), within the step limit),
``score`` (the sum of the benchmark's rewards: −1 a step, −10 a question, −30 "can you say it clearly", +100 the
goal), ``steps``, ``questions`` and ``first_handover`` (1 when the first hand-over that happened ended the game;
0 when it did not, or when nothing was handed over). The loop, the predictions file, `--resume` and `compare` are
the one-shot evaluation's (`loop.run_eval`, `predictions.run_eval_into`); only the runner of one episode differs.

A one-shot agent plays through `game.OneShotPlayer` (its plan, one action per step, then "stop"); a privileged
agent gets the episode's `GroundTruth` as it does in one-shot evaluation (a step-wise privileged agent as its
``truth`` attribute), never through `play`. An episode whose file cannot be read, or whose agent raises, is a
failure recorded in the summary; the batch goes on.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

from ..episode import EpisodeError, load_episode
from .loop import STEP_LIMIT, EpisodeRecord

#: The per-episode metrics of a game, in the summary table's order.
GAME_METRICS = ("success", "score", "steps", "questions", "first_handover")


def player_for(agent, episode, step_limit: int | None = None):
    """The step-wise player of `agent` for `episode`: the agent itself when it is step-wise, else its one-shot
    adapter. Privileged agents get the truth here (and only here). `step_limit`: the game's, told to a step-wise
    agent that plans within one (its ``step_limit`` attribute: the game's rules, not a hidden fact)."""
    from ..game.play import OneShotPlayer
    privileged = bool(getattr(agent, "privileged", False))
    if hasattr(agent, "next_action"):
        if privileged:
            agent.truth = episode.truth
        if step_limit is not None and hasattr(agent, "step_limit"):
            agent.step_limit = step_limit
        return agent
    return OneShotPlayer(agent, truth=episode.truth if privileged else None, episode_id=episode.id)


def game_metrics(dialogue) -> dict[str, float]:
    return {"success": float(dialogue.success), "score": float(dialogue.score), "steps": float(dialogue.moves),
            "questions": float(dialogue.questions), "first_handover": float(bool(dialogue.first_handover))}


@dataclass(frozen=True)
class GameEpisode:
    """Runs one episode as a game (picklable: `loop.run_eval`'s ``episode_fn`` for ``--jobs N``)."""

    fully: bool = True
    step_limit: int = STEP_LIMIT

    @property
    def settings(self) -> dict:
        """What the predictions file records of the game (a resumed file must match it)."""
        return {"fully": self.fully, "steps": self.step_limit}

    def __call__(self, agent, path) -> EpisodeRecord:
        from ..game.env import GameEnv
        from ..game.play import Dialogue, play
        t0 = time.perf_counter()
        name = Path(path).name
        try:
            episode = load_episode(path)
            env = GameEnv(path, fully=self.fully, step_limit=self.step_limit)
        except EpisodeError as e:
            return EpisodeRecord(name, None, [], None, {}, (time.perf_counter() - t0) * 1000, [str(e)])
        errors: list[str] = []
        turns: list = []
        player = None
        try:
            player = player_for(agent, episode, self.step_limit)
            dialogue = play(player, env, callback=lambda turn, score: turns.append(turn), episode=name)
        except Exception as e:  # the agent's (or its reader's) failure is this episode's, not the run's
            errors.append(f"agent {getattr(agent, 'name', '?')}: {type(e).__name__}: {e}")
            dialogue = Dialogue(name, getattr(agent, "name", "?"), self.fully, turns=turns)
        decision = getattr(player, "decision", None)
        target = decision.target if decision is not None else None
        d = dialogue.to_dict()
        d.pop("opening", None)  # the env's own text for the file: not repeated on every line
        return EpisodeRecord(name, episode.truth.level, [t.action for t in dialogue.turns], target,
                             game_metrics(dialogue), (time.perf_counter() - t0) * 1000, errors, dialogue=d,
                             kind=episode.truth.kind, argument=getattr(decision, "argument", None))
