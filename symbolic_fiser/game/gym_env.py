"""The game as a Gymnasium environment (optional extra ``game``: ``pip install symbolic-fiser[game]``).

    import gymnasium
    env = gymnasium.make("symbolic_fiser.game.gym_env:HandMeThat-v0", episodes="../shared/data/hmt-v2-dev",
                         fully=True, step_limit=40)
    ob, info = env.reset(seed=0)                 # a random episode of the folder (or options={"episode": path})
    ob, reward, terminated, truncated, info = env.step("move to table")

Observations and actions are text (`gymnasium.spaces.Text`); ``info`` is `GameEnv`'s (look, inv, valid, score,
moves, question_cost). ``terminated``: the game ended by itself (the goal, or "stop"); ``truncated``: the step limit
ended it. A robot must decide from ob, info['look'] and info['inv'] only: info['valid'] gives away hidden contents
(docs/game.md).
"""
from __future__ import annotations

import os
import string
from pathlib import Path
from typing import Iterable

import gymnasium
from gymnasium import spaces

from .env import GameEnv

ENV_ID = "HandMeThat-v0"
#: every character the game's texts can hold (object names, the fixed sentences, the human's sentence)
CHARSET = frozenset(string.printable)
MAX_TEXT = 1_000_000
MAX_ACTION = 1_000


class HandMeThatEnv(gymnasium.Env):
    """`episodes`: one episode file, a folder of them, or a list of files; `reset` picks one at random (seeded)
    unless ``options={"episode": path}``."""

    metadata = {"render_modes": ["ansi"]}

    def __init__(self, episodes: str | os.PathLike | Iterable[str | os.PathLike], fully: bool = True,
                 step_limit: int | None = 40, render_mode: str | None = None):
        self.files = _episode_files(episodes)
        self.fully = fully
        self.step_limit = step_limit
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode {render_mode!r}: expected one of {self.metadata['render_modes']} or None")
        self.render_mode = render_mode
        self.observation_space = spaces.Text(MAX_TEXT, min_length=0, charset=CHARSET)
        self.action_space = spaces.Text(MAX_ACTION, min_length=0, charset=CHARSET)
        self.game: GameEnv | None = None
        self._last = ""

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        path = (options or {}).get("episode")
        if path is None:
            path = self.files[int(self.np_random.integers(len(self.files)))]
        path = str(path)
        if self.game is None or self.game.path != path:
            self.game = GameEnv(path, fully=self.fully, step_limit=self.step_limit)
        ob, info = self.game.reset()
        self._last = ob
        return ob, info

    def step(self, action: str):
        if self.game is None:
            raise RuntimeError("call reset() before step()")
        ob, reward, _, info = self.game.step(str(action))
        self._last = ob
        return ob, float(reward), self.game.terminated, self.game.truncated, info

    def render(self):
        if self.render_mode == "ansi":
            return self._last
        return None

    def close(self):
        self.game = None


def _episode_files(episodes) -> list[str]:
    if isinstance(episodes, (str, os.PathLike)):
        p = Path(episodes)
        files = sorted(str(f) for f in p.glob("*.json")) if p.is_dir() else [str(p)]
    else:
        files = [str(f) for f in episodes]
    if not files:
        raise ValueError(f"no episode files in {episodes!r}")
    return files


def register() -> None:
    """Register ``HandMeThat-v0`` (idempotent; done when this module is imported)."""
    if ENV_ID not in gymnasium.envs.registry:
        gymnasium.register(id=ENV_ID, entry_point=f"{__name__}:HandMeThatEnv")


register()
