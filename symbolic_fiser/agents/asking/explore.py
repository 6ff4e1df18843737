"""The partially observable game on a task of any kind: `fiser-explore`'s search with the task's plan (fiser-ask's
search for every kind outside v2's goal space, where bring-me keeps `fiser-explore`; `fiser-ask-full`'s in every
space).

The search is fiser-explore's (agents/fiser_explore.py: the scene belief, the listener over it, options weighed
by P(meant here) / steps), with these changes:

* the listener hears the request's description as a bring-me sentence (`game.request.Request.listener_sentence`);
* acting on a known thing x is the task's plan for (x, argument) (`task_plan.plan_task`), not a hand-over, and a
  thing whose goal already holds is no option (the game would have ended);
* an unsaid destination: the robot asks "where do you want to place it" first unless the prior over
  destinations (the task listener's on what the robot knows; without one, `kinds.destination_prior`) gives one
  place at least `kinds.SURE` (a wrong place costs a whole attempt, and this view cannot weigh its options
  across places);
* a description that names no type: the robot asks "which type do you mean" first and hears the description
  with the type it is told (a wrong thing costs a whole attempt here too); when the meaning has no type ("Not any
  specific type."), it asks "can you say it clearly" once and hears the description it is given;
* when no option of the belief pays for its steps, it searches: it tries each known thing the description
  literally fits (the shortest plan first), then opens what is closed where it stands and goes where it has not
  looked; an empty listening (the listener gives nothing left any mass) is heard again only when the
  description changes or a new thing it fits is seen.

Once a meant thing is found, the steps left to finish (the open / look options' cost) are the shortest plan
among the known candidates' less its first move, at least fiser-explore's.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ...game.answers import CLEARLY, PLACE, TYPE
from ...kinds import MOVE_TO
from ..fiser_explore import FETCH, FiserExploreAgent
from .kinds import destination_prior, heard_place, place_effects, sure_destination
from .task_plan import RobotState, plan_task, satisfied, with_off


class TaskExploreAgent(FiserExploreAgent):
    """`asks`: whether it asks its questions (fiser-ask-never's search does not: an unsaid destination is then
    the prior's most likely place)."""

    name = "fiser-explore-task"

    def __init__(self, *args, asks: bool = True, **kwargs):
        super().__init__(*args, **kwargs)
        self.asks = asks

    def _start(self, opening: str) -> None:
        super()._start(opening)
        self.request = self.reader.request
        self.kind = self.request.kind
        self.dest = self.reader.destination
        self.off: set[str] = set()
        self.asked_place = False
        self.asked_type = False
        self.no_type = False  # the answer to the type question: the meaning names no type
        self.asked_clearly = False
        self.guessed = False  # the destination is the prior's, not said or answered
        self.tried_with: dict[str | None, list[str]] = {}  # destination -> the things tried with it
        self.sentence = self.request.listener_sentence
        self._empty_fits: frozenset[str] = frozenset()  # the known fits when the listening was last empty

    def heard_observation(self):
        return replace(self.reader.observation(), sentence=self.sentence)

    def known_fits(self) -> frozenset[str]:
        """The known things the description (as heard now) literally fits: none while the sentence does not read
        on the known world (it names a type or place the robot has not seen; read leniently it would fit
        anything)."""
        from ...language.listener import read_sentence
        from ...language.semantics import literal_objects
        world = self.reader.observation().world
        u, error, _ = read_sentence(self.sentence, world, lenient=False)
        return frozenset() if error is not None else frozenset(literal_objects(u, world))

    def listening(self):
        """fiser-explore's listening, except that an empty one (no drawn world left anything to mean: the
        listener gives no mass to what is left) is heard again only once the description changed or the robot
        knows a thing it fits that it did not know then. Seeing other things, opening and handing over cannot
        give a meaning mass where none had it, and an empty listening costs `max_draws` times a full one."""
        last = self._listening
        if last is not None and not last.worlds and self._key is not None and self.known_fits() <= self._empty_fits:
            return last
        result = super().listening()
        if not result.worlds:
            self._empty_fits = self.known_fits()
        return result

    def description(self) -> dict:
        """The description as an {attr: value} dict (its first reading; {} for "it")."""
        from ...language.listener import read_sentence
        u, _, _ = read_sentence(self.sentence, self.reader.observation().world)
        for r in (u.readings() if not u.is_that else [u]):
            try:
                return r.to_dict()
            except ValueError:
                continue
        return {}

    def _heard_type(self, text: str) -> None:
        """Fold the answer to "which type do you mean" into the description the listener hears."""
        import re
        from ...game.answers import describe
        from .belief import clean
        t = clean(text)
        m = re.fullmatch(r"I mean the (?P<t>[a-z_]+)\.", t) or re.fullmatch(r"I just want a (?P<s>[a-z_]+)\.", t)
        self.no_type = t == "Not any specific type."
        if not m:
            return
        d = {k: v for k, v in self.description().items() if k not in ("type", "subclass", "class")}
        if m.groupdict().get("t"):
            d["type"] = m.group("t")
        elif m.group("s") in {c.lower() for c in self.reader.vocab.classes}:
            d["class"] = m.group("s").upper()
        else:
            d["subclass"] = m.group("s")
        self.sentence = f"Bring me {describe(d, self.reader.observation().world)}."
        self._key = None  # hear again

    def _heard_clearly(self, text: str) -> None:
        """The answer to "can you say it clearly" ("I mean the ... .") is the description the listener hears."""
        import re
        from .belief import clean
        m = re.fullmatch(r"I mean (?P<d>the .+)\.", clean(text))
        if m:
            self.sentence = f"Bring me {m.group('d')}."
            self._key = None

    @property
    def argument(self) -> str | None:
        return self.dest if self.kind.argument == "destination" else self.request.argument

    def robot_state(self, world) -> RobotState:
        return RobotState(world, self.here(), self.holding(), frozenset(self.off))

    def _plan(self, world, name: str) -> list[str] | None:
        if self.kind.argument == "destination" and self.argument is None:
            return None
        if satisfied(with_off(world, self.off), self.kind, name, self.argument):
            return None
        return plan_task(self.robot_state(world), self.kind, name, self.argument)

    def _fetch_steps(self, world, name: str) -> list[str]:
        return self._plan(world, name) or []

    def _reachable(self, world, name: str) -> bool:
        obj = world[name]
        return obj.container is not None and bool(self._plan(world, name))

    def next_action(self):
        from ...game.play import Move
        if not self.asks:
            if not self.queue and self.kind.argument == "destination" and self.dest is None and not self.asked_place:
                prior = self.destination_prior()
                self.asked_place = True  # not asked: the most likely place
                self.dest = max(prior, key=lambda d: (prior[d], d)) if prior else None
            return self._explore_step()
        if (not self.queue and self.kind.argument == "destination" and self.guessed and not self.asked_place
                and self.tried_with.get(self.dest)):
            # an attempt with the guessed place failed: the thing or the place was wrong; ask which
            self.asked_place = True
            return Move(PLACE, {"rule": "an attempt with the guessed destination did not reach the goal"})
        if not self.queue and self.kind.argument == "destination" and self.dest is None and not self.asked_place:
            prior = self.destination_prior()
            self.dest = sure_destination(prior)
            self.guessed = self.dest is not None
            if self.dest is None:
                self.asked_place = True
                return Move(PLACE, {"rule": "the destination is unsaid and uncertain",
                                    "prior": {d: round(p, 4) for d, p in sorted(prior.items())[:8]}})
        if not self.queue and not self.asked_type and "type" not in self.description():
            self.asked_type = True
            return Move(TYPE, {"rule": "the description names no type: a wrong thing costs a whole attempt"})
        if not self.queue and self.no_type and not self.asked_clearly:
            self.asked_clearly = True
            return Move(CLEARLY, {"rule": "the meaning has no type: its whole description, once"})
        return self._explore_step()

    def _explore_step(self):
        if not self.queue:
            self.finish = self._finish_steps()
        move = super().next_action()
        if move.action == "stop":
            move = self._search(move.why)
        if len(self.handed) > sum(map(len, self.tried_with.values())):  # an attempt began: note its place
            self.tried_with.setdefault(self.dest, []).append(self.handed[-1])
        return move

    def _search(self, why) -> "Move":
        """When no option of the belief pays: try the known things the description literally fits (the shortest
        plan first; each is as likely meant as one not yet found, and needs no look), then look everywhere not
        yet seen (the nearest first: where it stands, then the room's order)."""
        from ...game.play import Move
        from ..game_baselines import _say
        world = self.world()
        left = self.step_limit - self.steps
        at, seen = self.here(), self.reader.seen
        tries = []
        for name in sorted(self.known_fits()):
            if name in self.handed or name not in world or not self._reachable(world, name):
                continue
            steps = self._fetch_steps(world, name)
            if 0 < len(steps) <= left:
                tries.append((len(steps), name, steps))
        if tries:  # a known thing it fits is as likely meant as one not yet found, and needs no look first
            _, name, steps = min(tries)
            self.handed.append(name)
            self.queue = [(a, None) for a in steps[1:]]
            return Move(steps[0], {"rule": "search: a known thing the description fits", "what": name,
                                   "after": why})
        if at in world and world[at].is_location:
            o = world[at]
            if o.openable and not o.is_open:
                return Move(f"open {at}", {"rule": "search: open where it stands", "after": why})
            for c in world.contents(at):
                r = world[c]
                if r.is_receptacle and r.openable and not r.is_open and c not in self.robot_opened:
                    return Move(f"open {_say(c)}", {"rule": "search: open a receptacle here", "after": why})
        for loc in self.reader.locations:
            if loc != at and loc not in seen and left > 1:
                return Move(f"move to {loc}", {"rule": "search: look where it has not", "after": why})
        return Move("stop", {"rule": "searched everywhere", "after": why})

    def destination_prior(self) -> dict[str, float]:
        """P(destination) on what the robot knows: the task listener's (`listen_task`, the goals behind the
        human's actions) when it has a posterior, else `kinds.destination_prior` (the human's own puts)."""
        from ...language.task_listener import listen_task
        from ...language.task_reading import read_task
        from ..fiser import LISTENER_MAX_GOALS
        obs = self.reader.observation()
        try:
            task = read_task(obs.sentence, obs.world, getattr(self.fiser, "lenient", None))
            if task is not None and task.kind is MOVE_TO:
                mixture, _, serving = self.fiser.task_context(obs, None, MOVE_TO.name)
                result = listen_task(task, obs.world, mixture, max_goals=LISTENER_MAX_GOALS, serving=serving)
                w, rows = result.meaning_weights, result.meanings
                if w is not None and rows is not None and np.sum(w) > 0:
                    p: dict[str, float] = {}
                    for (_, a), x in zip(rows, np.asarray(w, dtype=np.float64)):
                        p[a] = p.get(a, 0.0) + float(x)
                    total = sum(p.values())
                    return {a: x / total for a, x in p.items() if x > 0}
        except (ValueError, KeyError):
            pass
        return destination_prior(obs.world, obs.actions)

    def _finish_steps(self) -> int:
        world = self.world()
        lens = [len(p) for n in world.objects if n not in self.handed and world[n].movable
                for p in [self._plan(world, n)] if p]
        return max(FETCH, min(lens) - 1) if lens else FETCH

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str, inv: str) -> None:
        from ...game import texts
        from ...game.reader import name_of
        at = self.here()
        super().observe(action, ob, reward, done, look, inv)
        if action == PLACE:
            heard = heard_place(ob, self.reader)
            if heard is not None and heard != self.dest:  # what was tried with another place may be meant
                self.handed = [n for n in self.handed if n not in self.tried_with.get(self.dest, [])]
                self._key = None
            self.dest, self.guessed = heard or self.dest, heard is None and self.guessed
            return
        if action == TYPE:
            self._heard_type(ob)
            return
        if action == CLEARLY:
            self._heard_clearly(ob)
            return
        carried = not any(ob.startswith(t) for t in (texts.CANNOT, texts.CANNOT_MEAN, texts.NOT_ABLE))
        if carried and place_effects(action) and at is not None:
            self.off.add(at)
        if carried and action.startswith("toggle on "):
            self.off.discard(name_of(action[len("toggle on "):]))
