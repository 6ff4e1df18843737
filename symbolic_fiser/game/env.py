"""The benchmark's text game, in the project (spec section 9): `GameEnv`, with the contract of the benchmark's
`HMTJerichoEnv` (its ``jericho_env.py``, ``env.py``, ``robot_actions.py``, ``robot_domain.pddl``).

``env = GameEnv(path, fully=True, step_limit=40)``; ``ob, info = env.reset()``; ``ob, reward, done, info =
env.step(action)``; ``info`` = look, inv, valid, score, moves, question_cost. The texts are the benchmark's own,
byte for byte (tests replay every dev episode's expert; scripts/game_fidelity.py plays random actions in both).

The rules (the parser, preconditions and effects, and the benchmark's two states, planning and shown) are the
engine's (`symbolic_fiser.engine`: `Rules`, `State`); the goal is the episode's task (`symbolic_fiser.tasks`). This
module is the game around them: rewards, the end conditions, the looks and the valid-action list (printed from
the shown states), the transcript, and the answers to questions.

The environment holds the episode's truth (the meaning, for answers; its task, for the goal) and gives the robot
only texts. ``info['valid']`` is the benchmark's list (as a set; this one is in a fixed order), leak included:
with empty hands "open R" is listed for a closed receptacle R only when something is inside it. A robot must not
read it (docs/game.md).
"""
from __future__ import annotations

import copy
import os
from pathlib import Path

from .. import engine as E
from .. import tasks
from ..episode import EpisodeError, episode_from_dict, read_episode_json
from . import texts as T
from .answers import answer
from .valid import valid_actions

_REC = "RECEPTACLE"
H = T.HUMAN


class GameEnv:
    """One episode of the benchmark's game. `fully`: the fully observable look (every place) or only where the
    robot stands; `step_limit`: the game ends when this many steps were taken (None or 0: no limit)."""

    def __init__(self, episode_path: str | os.PathLike | None, fully: bool = True, step_limit: int | None = 40,
                 *, raw: dict | None = None):
        path = Path(episode_path) if episode_path is not None else None
        if raw is None:
            if path is None:
                raise ValueError("GameEnv needs an episode file (or raw=, its parsed JSON)")
            raw = read_episode_json(path)
        episode = episode_from_dict(raw, path=path)
        self.path = str(path) if path is not None else episode.id
        self.episode_id = episode.id
        self.fully = bool(fully)
        self.step_limit = step_limit
        world = episode.observation.world
        self._world = world  # the scene as the episode starts (names for the answers)
        meaning = episode.truth.meaning
        if not (isinstance(meaning, list) and len(meaning) >= 2 and isinstance(meaning[1], dict)):
            raise EpisodeError(path, "_meaning", "expected [task, {attribute: value}, ...]")
        self._meaning = meaning
        try:
            self.task = tasks.task_of(episode.truth)
        except tasks.TaskError as e:
            raise EpisodeError(path, "_meaning", str(e)) from None
        self._task = raw.get("task_description")  # the file's wording of the human's actions and sentence

        # -- the episode's tables (fixed for the game; a reset copies only the few mutable ones) ----------------
        self.rules = E.Rules(world)
        r = self.rules
        self._cls, self._abil, self._names = r.cls, r.abil, r.names
        self._locations = r.locations
        self._scene = T.scene_message(self._locations[1:])
        self._opening_cache: tuple | None = None
        self._expr0: dict[str, str] = {}  # states texts of the objects as the episode starts (shared by games)
        self._blocks0: dict[tuple[str, bool], str] = {}  # location texts as the episode starts (shared by games)
        self.reset_state()

    # -- the contract ----------------------------------------------------------------------------------------
    def reset(self):
        """Start the game: (ob, info). The robot stands on the floor, empty-handed."""
        self.reset_state()
        if self._opening_cache is None:
            look = self._look_raw(self.fully)
            ob = T.collapse(T.clean(T.opening(self._scene, self._task, look)))
            self._opening_cache = (ob, T.clean(look), T.transcript_opening(self._scene, look))
        ob, look, part = self._opening_cache
        self._transcript = [part]
        return ob, self._info(look)

    def step(self, action: str):
        """One action: (ob, reward, done, info). Every step costs 1 (``look``/``examine`` 0, a question 10, "can
        you say it clearly" 30); the step that makes the goal true gets +100; ``stop``, the goal and the step
        limit end the game."""
        if not isinstance(action, str):
            raise TypeError(f"an action is a string, got {type(action).__name__}")
        reward, done = -1, False
        meta = E.meta_of(action)
        if meta == "help":
            result = T.HELP
        elif meta == "stop":
            result, done = T.STOP, True
        elif meta == "look":
            result, reward = self._look_raw(self.fully), 0
        elif meta == "inventory":
            result = self._inventory_raw()
        elif meta == "question":
            result = answer(action, self._meaning, self._world)
            reward = -10
            self._question_cost += 10
            if "can you say it clearly" in action.lower():
                reward = -30
                self._question_cost += 20
        else:
            step = self.rules.apply(self.state, action)
            self._changed(step.changed)
            result = step.text
            if self.task.achieved(self.state):
                result += T.GOAL
                done = True
                reward += E.GOAL_REWARD
        self._moves += 1
        self._score += reward
        ob = T.collapse(T.clean(result))
        if done:
            info = {"look": T.DONE_TEXT, "inv": T.DONE_TEXT, "valid": list(T.DONE_VALID), "score": self._score,
                    "moves": self._moves, "question_cost": self._question_cost}
            self._transcript.append(T.transcript_step(action, result, None))
        else:
            look = self._look_raw(self.fully)
            info = self._info(T.clean(look))
            self._transcript.append(T.transcript_step(action, result, None if self.fully else look))
        self._steps += 1
        self.terminated = done  # the game ended by itself (the goal, or "stop")
        self.truncated = bool(not done and self.step_limit and self._steps >= self.step_limit)
        done = done or self.truncated
        self.done = done
        return ob, reward, done, info

    def transcript(self) -> str:
        """The text so far in the form of the episode file's ``demo_observations_fully`` /
        ``demo_observations_partially`` (the current view): the opening without the task, then " [SEP] action
        [SEP] result" per step and, partially observable, the new look (none after the last step of a game that
        ended by itself)."""
        return "".join(self._transcript)

    def close(self):
        return None

    def view(self, fully: bool) -> "GameEnv":
        """The same episode in the other (or the same) view: a new game sharing this one's episode tables."""
        other = copy.copy(self)
        other.fully = bool(fully)
        other._opening_cache = None
        other.reset_state()
        return other

    @property
    def valid_actions(self) -> list[str]:
        """The benchmark's valid-action list now (what ``info['valid']`` holds while the game runs)."""
        return self._valid()

    # -- state -----------------------------------------------------------------------------------------------
    def reset_state(self):
        """The state as the episode starts: the robot on the floor, empty-handed; the human holds nothing."""
        self.state: E.State = self.rules.start()
        self._moves = self._score = self._question_cost = self._steps = 0
        self.done = self.terminated = self.truncated = False
        self._expr: dict[str, str] = {}  # states texts of the objects this game changed
        self._blocks: dict[tuple[str, bool], str] = {}  # texts of the locations this game changed
        self._touched: set[str] = set()
        self._transcript = []

    def _info(self, look: str) -> dict:
        return {"look": look, "inv": T.clean(self._inventory_raw()), "valid": self._valid(),
                "score": self._score, "moves": self._moves, "question_cost": self._question_cost}

    # -- texts -----------------------------------------------------------------------------------------------
    def _states_text(self, name: str) -> str:
        cache = self._expr if name in self.state.own else self._expr0
        e = cache.get(name)
        if e is None:
            e = cache[name] = T.states_expr(self.state.shown[name])
        return e

    def _entry(self, name: str) -> str:
        return f"{self._states_text(name)} {name}"

    def _block(self, loc: str, fully: bool) -> str:
        key = (loc, fully)
        cache = self._blocks if loc in self._touched else self._blocks0
        b = cache.get(key)
        if b is not None:
            return b
        st = self.state.shown[loc]
        closed = "open" in st and not st["open"]
        inside = "has-inside" in self._abil[loc]
        expr = self._states_text(loc)
        if closed and not fully:
            b = T.location_block(loc, expr, True, inside, (), (), False)
        else:
            kids = self.state.kids.get(("inside" if inside else "ontop", loc), ())
            recs = [self._receptacle(k, fully) for k in kids if self._cls[k] == _REC]
            b = T.location_block(loc, expr, closed, inside, [self._entry(k) for k in kids], recs, fully)
        cache[key] = b
        return b

    def _receptacle(self, rec: str, fully: bool) -> str:
        st = self.state.shown[rec]
        if not fully and "open" in st and not st["open"]:
            return ""
        inside = "has-inside" in self._abil[rec]
        kids = self.state.kids.get(("inside" if inside else "ontop", rec), ())
        return T.receptacle_sentence(rec, inside, [self._entry(k) for k in kids])

    def _human_holding(self) -> str:
        return T.holding_list([self._names.wrap[o] for o in self.state.human])

    def _look_raw(self, fully: bool) -> str:
        at = self.state.at
        if at == H:
            s = T.before_human(self._human_holding())
            if fully:
                s += "".join(self._block(loc, True) for loc in self._locations[1:])
            return s
        s = T.at_location(at) + self._block(at, False)
        if fully:
            s += "".join(self._block(loc, True) for loc in self._locations[1:] if loc != at)
            s += T.human_line(self._human_holding())
        return s

    def _inventory_raw(self) -> str:
        held = self.state.holding
        return T.inventory(None if held is None else self._entry(held), self._task)

    def _changed(self, names: tuple[str, ...] | None):
        """Forget cached texts after an action applied at the robot's place (every state change happens there, or
        to what the robot holds): `names`, a `Step`'s ``changed`` (None: no look changed)."""
        if names is None:
            return
        for n in names:
            self._expr.pop(n, None)
        at = self.state.at
        self._touched.add(at)
        self._blocks.pop((at, False), None)
        self._blocks.pop((at, True), None)

    # -- the valid-action list (the benchmark's `get_valid_actions`, read from the object dictionary) ---------
    def _valid(self) -> list[str]:
        return valid_actions(self.rules, self.state)
