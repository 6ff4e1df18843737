"""The benchmark's text game, in the project (spec section 9): `GameEnv`, with the contract of the benchmark's
`HMTJerichoEnv` (its ``jericho_env.py``, ``env.py``, ``robot_actions.py``, ``robot_domain.pddl``).

``env = GameEnv(path, fully=True, step_limit=40)``; ``ob, info = env.reset()``; ``ob, reward, done, info =
env.step(action)``; ``info`` = look, inv, valid, score, moves, question_cost. The texts are the benchmark's own,
byte for byte (tests replay every dev episode's expert; scripts/game_fidelity.py plays random actions in both).

The benchmark keeps two states that can disagree, and so does this environment:
- the *planning* state (its STRIPS state: here the shown states plus ``_diverged``, and where things are): the actions' preconditions and
  the goal are read from it;
- the *object dictionary* (here ``_shown``): the looks and the valid-action list are printed from it.
They part where the benchmark's effects differ: heating un-toggles the appliance and soaking un-toggles the
sink in the planning state only; cleaning an object clears ``stained`` there only (the looks keep "toggled-on"
and "stained", and the valid list keeps offering "heat X").

The environment holds the episode's truth (the meaning, for answers; A(m), for the goal: the human holds any
object of it) and gives the robot only texts. ``info['valid']`` is the benchmark's list (as a set; this one is in
a fixed order), leak included: with empty hands "open R" is listed for a closed receptacle R only when something
is inside it. A robot must not read it (docs/game.md).
"""
from __future__ import annotations

import copy
import os
from bisect import insort
from collections import Counter
from pathlib import Path

from ..episode import EpisodeError, episode_from_dict, read_episode_json
from . import texts as T
from .answers import answer

_LOC, _REC = "LOCATION", "RECEPTACLE"
#: the state a task's verb asks for (the benchmark's MAPPING; "clean" is neither stained nor dusty)
GOAL_STATES = {"slice": "sliced", "open": "open", "toggle": "toggled", "heat": "cooked", "cool": "frozen",
               "soak": "soaked", "clean": None}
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
        self._meant = tuple(episode.truth.meant)
        self._meant_set = frozenset(self._meant)
        self._task_kind = meaning[0]
        if self._task_kind not in ("bring_me", "move_to") and (len(meaning) < 3 or meaning[2] not in GOAL_STATES):
            raise EpisodeError(path, "_meaning", f"task {meaning[0]!r} with verb {meaning[2:3]!r}: expected "
                                                 f"bring_me, move_to or a verb of {sorted(GOAL_STATES)}")
        task = raw.get("task_description")
        self._task = task  # the file's wording of the human's actions and sentence (episode.py checked it)

        # -- the episode's tables (fixed for the game; a reset copies only the few mutable ones) ----------------
        objs = list(world)
        names = [o.name for o in objs]
        self._order = {n: i for i, n in enumerate(names)}
        self._cls = {o.name: o.cls for o in objs}
        self._type = {o.name: o.type for o in objs}
        self._abil = {o.name: o.abilities for o in objs}  # tuples of a few abilities
        self._cls[H], self._type[H], self._abil[H] = "HUMAN", "human", ()
        self._names = _Names(objs)
        self._locations = [H] + [o.name for o in objs if o.cls == _LOC]
        self._scene = T.scene_message(self._locations[1:])
        self._states0 = {o.name: o.states for o in objs}  # read-only: copied on first change
        self._where0 = {o.name: (o.relation, o.container) for o in objs if o.relation is not None}
        kids0: dict[tuple[str, str], list[str]] = {}
        for n, w in self._where0.items():
            kids0.setdefault(w, []).append(n)  # in scene order
        self._kids0 = kids0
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
        if action == "help":
            result = T.HELP
        elif action == "stop":
            result, done = T.STOP, True
        elif action == "look" or action == "examine":
            result, reward = self._look_raw(self.fully), 0
        elif action == "inventory":
            result = self._inventory_raw()
        elif "question:" in action.lower():
            result = answer(action, self._meaning, self._world)  # the whole meaning (the place question)
            reward = -10
            self._question_cost += 10
            if "can you say it clearly" in action.lower():
                reward = -30
                self._question_cost += 20
        else:
            result = self._interact(action)
            if self._goal_reached():
                result += T.GOAL
                done = True
                reward += 100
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
        self._shown = dict(self._states0)  # the object dictionary's states (shared until changed)
        self._own: set[str] = set()  # objects whose states dict is this game's own copy
        self._diverged: dict[tuple[str, str], bool] = {}  # planning-state values that differ from the shown ones
        self._where = dict(self._where0)
        self._kids = {k: list(v) for k, v in self._kids0.items()}
        self._at = "floor"
        self._holding: str | None = None
        self._human: list[str] = []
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
        cache = self._expr if name in self._own else self._expr0
        e = cache.get(name)
        if e is None:
            e = cache[name] = T.states_expr(self._shown[name])
        return e

    def _entry(self, name: str) -> str:
        return f"{self._states_text(name)} {name}"

    def _block(self, loc: str, fully: bool) -> str:
        key = (loc, fully)
        cache = self._blocks if loc in self._touched else self._blocks0
        b = cache.get(key)
        if b is not None:
            return b
        st = self._shown[loc]
        closed = "open" in st and not st["open"]
        inside = "has-inside" in self._abil[loc]
        expr = self._states_text(loc)
        if closed and not fully:
            b = T.location_block(loc, expr, True, inside, (), (), False)
        else:
            kids = self._kids.get(("inside" if inside else "ontop", loc), ())
            recs = [self._receptacle(k, fully) for k in kids if self._cls[k] == _REC]
            b = T.location_block(loc, expr, closed, inside, [self._entry(k) for k in kids], recs, fully)
        cache[key] = b
        return b

    def _receptacle(self, rec: str, fully: bool) -> str:
        st = self._shown[rec]
        if not fully and "open" in st and not st["open"]:
            return ""
        inside = "has-inside" in self._abil[rec]
        kids = self._kids.get(("inside" if inside else "ontop", rec), ())
        return T.receptacle_sentence(rec, inside, [self._entry(k) for k in kids])

    def _human_holding(self) -> str:
        return T.holding_list([self._names.wrap[o] for o in self._human])

    def _look_raw(self, fully: bool) -> str:
        at = self._at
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
        held = self._holding
        return T.inventory(None if held is None else self._entry(held), self._task)

    def _changed(self, *names: str):
        """Forget cached texts after an action applied at the robot's place (every state change happens there, or
        to what the robot holds)."""
        for n in names:
            self._expr.pop(n, None)
        at = self._at
        self._touched.add(at)
        self._blocks.pop((at, False), None)
        self._blocks.pop((at, True), None)

    # -- the valid-action list (the benchmark's `get_valid_actions`, read from the object dictionary) ---------
    def _valid(self) -> list[str]:
        out = ["move to human" if loc == H else f"move to {loc}" for loc in self._locations]
        at, held, shown, abil, lab, kids = self._at, self._holding, self._shown, self._abil, self._names.label, self._kids
        if at == H:
            if held is not None:
                out.append(f"give {lab[held]} to human")
            else:
                out.extend(f"take {lab[o]} from human" for o in self._human)
            return _valid_text(out)
        a = abil[at]
        if "has-inside" in a:
            if "openable" in a:
                if not shown[at]["open"]:
                    out.append(f"open {at}")
                    prep = None
                else:
                    out.append(f"close {at}")
                    prep = "inside"
            else:
                prep = "inside"
        else:
            prep = "ontop"
        if "toggleable" in a:
            out.append(f"toggle off {at}" if shown[at]["toggled"] else f"toggle on {at}")
        if held is not None:
            st = T.stem(held)
            knife, cleaner = st == "knife", st in T.CLEANING_TOOLS
            h = lab[held]
            held_rec = self._cls[held] == _REC
            if cleaner and "stainable" in a:
                out.append(f"clean {at} with {h}")
            if prep:
                out.append(f"put {h} {'into' if prep == 'inside' else 'onto'} {at}")
                for rec in kids.get((prep, at), ()):
                    ra = abil[rec]
                    if "toggleable" in ra:
                        out.append(f"toggle off {lab[rec]}" if shown[rec]["toggled"] else f"toggle on {lab[rec]}")
                    if knife and "sliceable" in ra:
                        out.append(f"slice {lab[rec]} with {h}")
                    if cleaner and "dustyable" in ra:
                        out.append(f"clean {lab[rec]} with {h}")
                    if "has-inside" in ra:
                        if "openable" in ra:
                            if not shown[rec]["open"]:
                                out.append(f"open {rec}")
                            else:
                                out.append(f"close {rec}")
                                if not held_rec:
                                    out.append(f"put {h} into {lab[rec]}")
                        elif not held_rec:
                            out.append(f"put {h} into {lab[rec]}")
                    elif "has-ontop" in ra and not held_rec:
                        out.append(f"put {h} onto {lab[rec]}")
            return _valid_text(out)
        if prep:
            for rec in kids.get((prep, at), ()):
                ra = abil[rec]
                if "toggleable" in ra:
                    out.append(f"toggle off {lab[rec]}" if shown[rec]["toggled"] else f"toggle on {lab[rec]}")
                out.append(f"pick up {lab[rec]}")
                if "has-inside" in ra:
                    inner = kids.get(("inside", rec), ())
                    if "openable" in ra:
                        if inner:
                            if not shown[rec]["open"]:
                                out.append(f"open {rec}")
                            else:
                                out.append(f"close {rec}")
                                out.extend(f"pick up {lab[o]} from {lab[rec]}" for o in inner)
                    else:
                        out.extend(f"pick up {lab[o]} from {lab[rec]}" for o in inner)
                elif "has-ontop" in ra:
                    out.extend(f"pick up {lab[o]} from {lab[rec]}" for o in kids.get(("ontop", rec), ()))
        if shown[at].get("toggled"):
            if at in ("microwave", "oven"):
                out.extend(f"heat {lab[o]}" for o in kids.get(("inside", at), ()) if "cookable" in abil[o])
            if at == "stove":
                out.extend(f"heat {lab[o]}" for o in kids.get(("ontop", at), ()) if "cookable" in abil[o])
            if at == "refrigerator":
                out.extend(f"cool {lab[o]}" for o in kids.get(("inside", at), ()) if "freezable" in abil[o])
            if at == "sink":
                out.extend(f"soak {lab[o]}" for o in kids.get(("inside", at), ()) if "soakable" in abil[o])
        return _valid_text(out)

    # -- actions (the benchmark's `HMTEnv.interact` and `Interaction`) ----------------------------------------
    def _interact(self, action: str) -> str:
        for a, b in ((".", " "), (",", " "), (" # ", "#"), (" 0", "#0"), (" 1", "#1"), (" 2", "#2"),
                     (" 3", "#3"), (" _ ", "_")):
            action = action.replace(a, b)
        words = action.lower().split()
        if not words:
            return T.CANNOT
        abbr = self._names.abbr
        words = [abbr(w) if "#" not in w else w for w in words]
        known = self._order
        verb, last = words[0], words[-1]
        if verb == "move":
            if len(words) >= 3:
                if last in known:
                    return self._move(last)
                if last == "human":
                    return self._move(H)
            return T.CANNOT
        if verb == "pick" and "from" not in words:
            if len(words) >= 3 and last in known:
                return self._pick(last)
            return T.CANNOT
        if verb == "pick":
            i = words.index("from")
            former, latter = words[:i], words[i:]
            if len(former) >= 3 and len(latter) >= 2 and former[-1] in known and latter[-1] in known:
                return self._pick_from(former[-1], latter[-1])
            return T.CANNOT
        if verb == "put" and ("into" in words or "onto" in words):
            rel = "inside" if "into" in words else "ontop"
            i = words.index("into" if rel == "inside" else "onto")
            obj, dest = words[:i][-1], words[-1]
            if len(words[i:]) >= 2 and obj in known and dest in known:
                if self._cls[dest] == _LOC:
                    return self._put_loc(obj, dest, rel)
                if self._cls[dest] == _REC:
                    return self._put_rec(obj, dest, rel)
            return T.CANNOT
        if verb == "take" and "from" in words:
            former = words[:words.index("from")]
            if len(former) >= 2 and former[-1] in known:
                return self._take(former[-1])
            return T.CANNOT
        if verb == "give" and "to" in words:
            former = words[:words.index("to")]
            if len(former) >= 2 and former[-1] in known:
                return self._give(former[-1])
            return T.CANNOT
        if verb in ("open", "close"):
            if len(words) >= 2 and last in known and self._cls[last] in (_LOC, _REC):
                return self._open(last, verb == "open")
            return T.CANNOT
        if verb == "toggle" and ("on" in words or "off" in words):
            if len(words) >= 3 and last in known:
                return self._toggle(last, "on" in words)
            return T.CANNOT
        if verb in ("heat", "cool", "soak"):
            if len(words) >= 2 and last in known:
                return getattr(self, "_" + verb)(last)
            return T.CANNOT
        if verb in ("clean", "slice") and "with" in words:
            i = words.index("with")
            former, latter = words[:i], words[i:]
            if len(former) >= 2 and len(latter) >= 2 and former[-1] in known and latter[-1] in known:
                if verb == "slice":
                    return self._slice(former[-1], latter[-1])
                if self._cls[former[-1]] == _LOC:
                    return self._clean_loc(former[-1], latter[-1])
                return self._clean_obj(former[-1], latter[-1])
        return T.CANNOT

    def _goal_reached(self) -> bool:
        """The benchmark's goal (`get_meaning_goal`), on the planning state, for any object of A(m): bring-me, the
        human holds it; move-to, it is in or on the target; a state task, it has the state ("clean": neither
        stained nor dusty)."""
        kind = self._task_kind
        if kind == "bring_me":
            return not self._meant_set.isdisjoint(self._human)
        if kind == "move_to":
            target = self._meaning[2]
            return any(self._where.get(o) in (("inside", target), ("ontop", target)) for o in self._meant)
        verb = self._meaning[2]
        if verb == "clean":
            return any(not self._state(o, "stained") and not self._state(o, "dusty") for o in self._meant)
        return any(self._state(o, GOAL_STATES[verb]) for o in self._meant)

    # preconditions: the benchmark's robot domain, on the planning state
    def _movable(self, o: str) -> bool:
        return self._cls[o] not in (_LOC, "HUMAN")

    def _receptacle_kind(self, o: str) -> bool:
        return self._cls[o] in (_LOC, _REC)

    def _is_open(self, o: str) -> bool:
        return self._state(o, "open")

    def _reachable(self, o: str, loc: str) -> bool:
        """(inside o loc and (not openable loc or open loc)) or ontop o loc."""
        w = self._where.get(o)
        if w is None or w[1] != loc:
            return False
        return w[0] == "ontop" or "openable" not in self._abil[loc] or self._is_open(loc)

    def _state(self, o: str, key: str) -> bool:
        """A state in the planning state (false for the human, and for states an object does not have)."""
        if o == H:
            return False
        v = self._diverged.get((o, key))
        return bool(self._shown[o].get(key)) if v is None else v

    def _set(self, o: str, key: str, value: bool, shown: bool = True):
        """Set a state in both states, or (`shown` false) in the planning state only."""
        if not shown:
            self._diverged[(o, key)] = value
            return
        self._diverged.pop((o, key), None)
        if o not in self._own:
            self._shown[o] = dict(self._shown[o])
            self._own.add(o)
        self._shown[o][key] = value

    def _w(self, o: str) -> str:
        return self._names.wrap[o]

    def _move(self, to: str) -> str:
        frm = self._at
        if self._movable(to):
            return T.NOT_ABLE
        self._at = to
        return T.RESULTS["move"].format(f=self._w(frm), to=self._w(to))

    def _detach(self, o: str):
        rel = self._where.pop(o, None)
        if rel is not None:
            self._kids[rel].remove(o)

    def _attach(self, o: str, rel: str, container: str):
        self._where[o] = (rel, container)
        insort(self._kids.setdefault((rel, container), []), o, key=self._order.__getitem__)

    def _pick(self, o: str) -> str:
        loc = self._at
        if not (self._holding is None and self._reachable(o, loc) and loc != H and not self._movable(loc)
                and self._receptacle_kind(loc) and self._movable(o)):
            return T.NOT_ABLE
        self._detach(o)
        self._holding = o
        self._changed()
        return T.RESULTS["pick_loc"].format(x=self._w(o), l=self._w(loc))

    def _pick_from(self, o: str, rec: str) -> str:
        loc = self._at
        if not (self._holding is None and self._reachable(o, rec) and self._reachable(rec, loc)
                and loc != H and not self._movable(loc) and self._movable(rec) and self._movable(o)
                and self._receptacle_kind(loc) and self._receptacle_kind(rec) and not self._receptacle_kind(o)):
            return T.NOT_ABLE
        self._detach(o)
        self._holding = o
        self._changed()
        return T.RESULTS["pick_rec"].format(x=self._w(o), r=self._w(rec), l=self._w(loc))

    def _accepts(self, container: str, rel: str) -> bool:
        """Whether a thing can be put `rel` (inside / onto) `container`: it has that side, and an inside is open
        if it opens."""
        a = self._abil[container]
        if rel == "inside":
            return "has-inside" in a and ("openable" not in a or self._is_open(container))
        return "has-ontop" in a

    def _put_loc(self, o: str, loc: str, rel: str) -> str:
        ok = self._at == loc and self._holding == o and self._movable(o) and self._accepts(loc, rel)
        if not ok:
            return T.NOT_ABLE
        self._holding = None
        self._attach(o, rel, loc)
        self._changed()
        return T.RESULTS["put_in_loc" if rel == "inside" else "put_on_loc"].format(x=self._w(o), l=self._w(loc))

    def _put_rec(self, o: str, rec: str, rel: str) -> str:
        loc = self._at
        ok = (self._holding == o and self._reachable(rec, loc) and loc != H and not self._movable(loc)
              and self._movable(rec) and self._movable(o) and self._receptacle_kind(loc)
              and self._receptacle_kind(rec) and not self._receptacle_kind(o) and self._accepts(rec, rel))
        if not ok:
            return T.NOT_ABLE
        self._holding = None
        self._attach(o, rel, rec)
        self._changed()
        return T.RESULTS["put_in_rec" if rel == "inside" else "put_on_rec"].format(
            x=self._w(o), r=self._w(rec), l=self._w(loc))

    def _give(self, o: str) -> str:
        if not (self._at == H and self._holding == o and self._movable(o)):
            return T.NOT_ABLE
        self._holding = None
        self._human.append(o)
        return T.RESULTS["give"].format(x=self._w(o))

    def _take(self, o: str) -> str:
        if not (self._at == H and self._holding is None and o in self._human and self._movable(o)):
            return T.NOT_ABLE
        self._human.remove(o)
        self._holding = o
        return T.RESULTS["take"].format(x=self._w(o))

    def _switch(self, o: str, ability: str, state: str, want: bool, result: str) -> str:
        """Open/close or toggle on/off: `o` has the ability, is not already so, and is where the robot stands (a
        location) or within its reach."""
        loc = self._at
        current = self._is_open(o) if state == "open" else self._state(o, state)
        if ability not in self._abil[o] or current == want:
            return T.NOT_ABLE
        if self._cls[o] == _LOC:
            if loc != o:
                return T.NOT_ABLE
        elif not self._reachable(o, loc):
            return T.NOT_ABLE
        self._set(o, state, want)
        self._changed(o)
        return T.RESULTS[result].format(x=self._w(o))

    def _open(self, o: str, want: bool) -> str:
        return self._switch(o, "openable", "open", want, "open" if want else "close")

    def _toggle(self, o: str, on: bool) -> str:
        return self._switch(o, "toggleable", "toggled", on, "toggle_on" if on else "toggle_off")

    def _heat(self, o: str) -> str:
        loc = self._at
        w = self._where.get(o)
        if not (self._holding is None and "cookable" in self._abil[o]
                and self._type[loc] in ("microwave", "stove", "oven") and self._state(loc, "toggled")
                and w is not None and w[1] == loc and not self._receptacle_kind(o) and not self._movable(loc)):
            return T.NOT_ABLE
        self._set(o, "cooked", True)
        self._set(o, "frozen", False)
        self._set(loc, "toggled", False, shown=False)
        self._changed(o)
        return T.RESULTS["heat"].format(x=self._w(o), l=self._w(loc))

    def _cool(self, o: str) -> str:
        loc = self._at
        if not (self._holding is None and self._where.get(o) == ("inside", loc) and "freezable" in self._abil[o]
                and self._type[loc] == "refrigerator" and self._state(loc, "toggled")
                and not self._receptacle_kind(o) and not self._movable(loc)):
            return T.NOT_ABLE
        self._set(o, "cooked", False)
        self._set(o, "frozen", True)
        self._changed(o)
        return T.RESULTS["cool"].format(x=self._w(o), l=self._w(loc))

    def _slice(self, o: str, tool: str) -> str:
        loc = self._at
        if not (self._holding == tool and self._type[tool] == "knife" and "sliceable" in self._abil[o]
                and self._where.get(o) == ("ontop", loc) and not self._receptacle_kind(o)
                and not self._movable(loc)):
            return T.NOT_ABLE
        self._set(o, "sliced", True)
        self._changed(o)
        return T.RESULTS["slice"].format(x=self._w(o), t=self._w(tool))

    def _soak(self, o: str) -> str:
        loc = self._at
        if not (self._where.get(o) == ("inside", loc) and "soakable" in self._abil[o]
                and self._type[loc] == "sink" and self._state(loc, "toggled")
                and not self._receptacle_kind(o) and not self._movable(loc)):
            return T.NOT_ABLE
        self._set(o, "soaked", True)
        self._set(loc, "toggled", False, shown=False)
        self._changed(o)
        return T.RESULTS["soak"].format(x=self._w(o), l=self._w(loc))

    def _tool_ready(self, target: str, tool: str) -> bool:
        return (self._holding == tool and ("dustyable" in self._abil[target] or "stainable" in self._abil[target])
                and ("soakable" not in self._abil[tool] or self._state(tool, "soaked"))
                and _cleans(self._abil[target], tool))

    def _clean_obj(self, o: str, tool: str) -> str:
        loc = self._at
        if not (self._tool_ready(o, tool) and self._movable(o) and not self._movable(loc)
                and self._reachable(o, loc)):
            return T.NOT_ABLE
        self._set(o, "dusty", False)
        self._set(o, "stained", False, shown=False)
        self._changed(o)
        return T.RESULTS["clean"].format(x=self._w(o), t=self._w(tool))

    def _clean_loc(self, loc: str, tool: str) -> str:
        if not (self._tool_ready(loc, tool) and self._at == loc):
            return T.NOT_ABLE
        self._set(loc, "dusty", False)
        self._set(loc, "stained", False)
        self._changed(loc)
        return T.RESULTS["clean"].format(x=self._w(loc), t=self._w(tool))


def _cleans(abilities, tool: str) -> bool:
    """valid-clean-pair: an object with the ability "<t>-cleanable" is cleaned by the object named "<t>#0" (only
    that one: the benchmark's state defines the pair with "#0")."""
    return any(a.endswith("-cleanable") and a.split("-")[0] + "#0" == tool for a in abilities)


class _Names:
    """How the benchmark names the scene's objects (`get_obj_name_and_article`), computed per name when first
    needed: `wrap[name]` (results, the human's hands), `label[name]` (the valid actions, cleaned), `abbr(word)`
    (a bare stem → the only object with it)."""

    def __init__(self, objs):
        self._objs = {o.name: o for o in objs}
        stems = [n.split("#")[0] for n in self._objs]
        self._count = Counter(stems)
        self._by_stem = dict(zip(stems, self._objs))
        self.wrap = _Lazy(self._wrap)
        self.label = _Lazy(lambda n: T.clean(T.label(self.wrap[n])))

    def _wrap(self, name: str) -> str:
        if name == H:
            return "human"
        o = self._objs[name]
        return T.wrapped_name(name, o.cls, o.states, self._count[T.stem(name)] == 1)

    def abbr(self, word: str) -> str:
        return self._by_stem[word] if self._count.get(word) == 1 else word


class _Lazy(dict):
    def __init__(self, fn):
        super().__init__()
        self._fn = fn

    def __missing__(self, key):
        v = self[key] = self._fn(key)
        return v


def _valid_text(actions: list[str]) -> list[str]:
    """The wrapper's cleaning of the valid list, duplicates dropped (the benchmark's list is a set)."""
    return list(dict.fromkeys(T.clean(a) for a in actions))
