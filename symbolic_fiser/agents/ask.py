"""`fiser-ask`, the asking robot of the game (docs/game.md, "The asking robot"), and its ablation.

A step-wise agent (`symbolic_fiser.game.play`): `begin` reads the opening texts into an `Observation`, the
`fiser` listener gives the posterior over what was meant (`asking.belief`), and at each decision point (the
start, after each answer, after each wrong hand-over) the robot weighs acting now against every question by
expected score (`asking.value.evaluate`): it asks the best question while that beats acting now, else hands
over the first object of the best order (the plan's actions, one per step), or stops when nothing is worth a
step. Each answer and each wrong hand-over narrows the belief. It reads only the texts it is given and the
domain's data. In the partially observable game (the opening look shows only where the robot stands) a bring-me
request is searched for over the scene belief instead: in v2's goal space by `fiser-explore`
(agents/fiser_explore.py), which does not ask (by `benchmarks/asking_bound.py` no question strategy could add
more than 1.7 points on any v2 level, docs/game.md); in any other space by the task search every kind plays
(`asking.explore.TaskExploreAgent`, below), which asks the type of a description that names none
(`bring_me_search_class`).

A move_to or change_state request (`game.request`) is played over (object, argument) pairs: fully observable by
`asking.kinds.TaskAsker` (the task listener's posterior, the same weighing of acting and asking, the place
question among the questions), partially observable by `asking.explore.TaskExploreAgent` (fiser-explore's search
with the task's plan; docs/game.md, "Every kind").

* `fiser-ask`: the rule above (questions weighed `value.DEPTH` deep).
* `fiser-ask-never`: the same robot that never asks: it hands over in the best order and tries again after a
  wrong hand-over (the value of asking apart from retrying).
"""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from ..actions.robot import HUMAN, ROBOT_START, Simulator
from ..game.play import Move
from ..game.answers import is_question
from ..game.reader import TextError, TextReader
from ..game.request import RequestError, read_request
from ..kinds import BRING_ME
from ..language.listener import read_sentence
from ..planning.bfs import plan_for, plan_lengths
from .asking.belief import Belief, fallback_belief, listener_belief, sentence_readings
from .asking.explore import TaskExploreAgent
from .asking.kinds import TaskAsker
from .asking.value import DEPTH, INF, evaluate
from .fiser import FiserRelaxedTablesAgent
from .fiser_explore import FETCH, FiserExploreAgent
from .registry import Decision, register

#: the benchmark's own evaluation plays 40 steps
STEP_LIMIT = 40
#: the shortest hand-over from beside the human: move there, then pick up, move to the human, give
SHORTEST_FETCH = 1 + FETCH


def _full_look(look: str) -> bool:
    """Whether a look is the fully observable one: only it says what the human holds from afar."""
    return "Human is currently holding " in " ".join(look.split())


class AskingAgent:
    """The asking robot. `start(observation)` is `begin` for a robot given its `Observation` directly (the
    texts' reading is the only difference)."""

    name = "fiser-ask"
    privileged = False
    ask = True
    depth = DEPTH

    #: the listener (fully observable) and the partially observable search of a bring-me request (None: by the
    #: listener's goal space, `bring_me_search_class`)
    #: the game hears with the relaxed reward tables (`fiser-relaxed-tables`; on v2's templates the same as
    #: fiser's): the generator's h_FF tables per kept goal, heard again on every world the partially observable
    #: search draws, made those games minutes long (docs/game.md, "The game's listener")
    listener_class = FiserRelaxedTablesAgent
    bring_me_search: type | None = None
    goal_space: str | None = None  # the listener's and the search's goal space (None: the domain's default)

    def __init__(self, step_limit: int = STEP_LIMIT, domain=None, **plan_config):
        self.step_limit = step_limit
        plan_config.setdefault("goal_space", self.goal_space)
        self.goal_space = plan_config["goal_space"]
        self.listener = self.listener_class(domain=domain, **plan_config)
        self.sim = Simulator()
        self.searcher = None  # the partially observable game's search (`fiser-explore`), made in `begin`

    # -- the step-wise protocol ---------------------------------------------------------------------------------
    def begin(self, opening: str, look: str, inv: str) -> None:
        self.searcher = None
        self.tasker = None
        if not _full_look(look):
            # Partially observable: the robot must look for what it cannot see. It plays `fiser-explore`'s
            # search over the scene belief (docs/game.md, "Where to look"); questions are not among its
            # options (docs/game.md, "Would questions pay here?").
            domain = getattr(self.listener, "_domain", None)
            peek = TextReader(domain)
            peek.read_opening(opening)
            kind = peek.request.kind if peek.request is not None else BRING_ME
            if kind is BRING_ME and self.bring_me_search_class() is FiserExploreAgent:
                self.searcher = FiserExploreAgent(domain=domain, step_limit=self.step_limit,
                                                  goal_space=self.goal_space)
            else:
                self.searcher = TaskExploreAgent(domain=domain, step_limit=self.step_limit, asks=self.ask,
                                                 goal_space=self.goal_space)
                self.searcher.listener_name = self.listener_class.name
            self.searcher.begin(opening, look, inv)
            return
        reader = TextReader(getattr(self.listener, "_domain", None))
        reader.read_opening(opening)
        reader.read_look(look)
        reader.read_inventory(inv)
        if reader.request is not None and reader.request.kind is not BRING_ME:
            # move_to / change_state: the belief over (object, argument) pairs (asking/kinds.py)
            self.tasker = TaskAsker(self.listener, reader, self.step_limit, self.depth if self.ask else 0)
            return
        self.start(reader.observation())
        self.reader = reader
        self.fully = True

    def bring_me_search_class(self) -> type:
        """The partially observable search of a bring-me request: the class's own when it names one; else
        `fiser-explore` in v2's goal space (its 25 pick-and-place goals, for which it was built and measured: the
        v2 figures are its), and the task search (`TaskExploreAgent`, the one every other kind plays, with its
        questions and its exhaustive search) in any other space."""
        if self.bring_me_search is not None:
            return self.bring_me_search
        space = getattr(getattr(self.listener, "domain", None), "space", None)
        return FiserExploreAgent if space == "v2" else TaskExploreAgent

    def start(self, observation) -> None:
        t0 = time.perf_counter()
        self.tasker = None
        self.reader: TextReader | None = None  # `begin` keeps its reader: later looks may show more
        self.fully = False
        self.observation = observation
        world = observation.world
        result, _ = self.listener.hear(observation)
        self.readings = sentence_readings(observation.sentence, observation.world)
        belief = listener_belief(result, world)
        self.belief: Belief = belief if belief is not None else fallback_belief(world, self.readings)
        self.state = self.sim.start(world, ROBOT_START)
        self.moves = 0
        self.queue: list[str] = []
        self.target: str | None = None
        self.done = False
        self.refreshed = 0
        self.listen_ms = round((time.perf_counter() - t0) * 1000, 2)

    def next_action(self) -> Move:
        if self.searcher is not None:
            return self.searcher.next_action()
        if self.tasker is not None:
            return self.tasker.next_action()
        if self.queue:
            return Move(self.queue[0], None)
        return self._decide()

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str = "", inv: str = "") -> None:
        if self.searcher is not None:
            self.searcher.observe(action, ob, reward, done, look, inv)
            return
        if self.tasker is not None:
            self.tasker.observe(action, ob, reward, done, look, inv)
            return
        self.moves += 1
        self.done = done
        if self.reader is not None and not done:
            self._read(action, ob, look, inv)
        if is_question(action):
            self._narrow(self.belief.hear(action, ob))
            return
        planned = bool(self.queue) and self.queue[0] == action
        if planned:
            self.queue.pop(0)
        # The robot's model is the game's own engine (`Simulator` steps `engine.Rules`) on the world it has read,
        # and in the fully observable game that world holds everything an action's preconditions read: the model
        # carries out exactly what the game carries out (measured: no step of 223 dev games differs).
        step = self.sim.step(self.state, action)
        if step.applied:
            self.state = step.state
        if action.startswith("give ") and step.applied and not done:
            given = self.target if planned and self.target is not None else None
            if given is not None:
                self._narrow(self.belief.handed_wrong(given))
            self.target = None
            self.queue = []

    def act(self, observation, truth=None) -> Decision:
        """The one-shot interface (no game to ask in): the first hand-over the robot would make without asking."""
        t0 = time.perf_counter()
        try:
            kind = read_request(observation.sentence).kind
        except RequestError:
            kind = BRING_ME
        if kind is not BRING_ME:  # a move_to / change_state request: fiser's own decision over pairs
            return self.listener.act(observation, truth)
        self.start(observation)
        v = evaluate(self.belief, *self.lengths(), self.step_limit - self.moves, 0)
        info = {"act": round(v.act, 3), "one_shot": "no questions: the first hand-over of the best order",
                "belief": [{"meaning": m, "p": round(p, 4)} for m, p in self.belief.top_meanings(5)]}
        target = self.belief.table.names[v.first] if v.first >= 0 else None
        plan = plan_for(observation.world, target, ROBOT_START) if target is not None else None
        info["ms"] = round((time.perf_counter() - t0) * 1000, 2)
        return Decision(plan.actions if plan is not None else [], target, info)

    def _hidden_here(self) -> list[str]:
        """Fully observable, the receptacles at the robot's own location that the look left unseen (closed ones:
        the benchmark prints the robot's place the partial way); standing elsewhere shows them."""
        r = self.reader
        if r is None or not self.fully or self.state.robot_at in (None, HUMAN):
            return []
        seen = r.observation(self.observation.episode_id).world
        return sorted(n for n in r.unseen if n in seen and seen[n].container == self.state.robot_at)

    def _read(self, action: str, ob: str, look: str, inv: str) -> None:
        """Read the step's texts; when they show objects the robot had not seen (fully observable, the contents
        of a closed receptacle where the robot stood at the start are printed once it stands elsewhere), hear
        the sentence again on the world with them and apply again what was heard and handed over."""
        try:
            self.reader.read_result(action, ob)
            self.reader.read_look(look)
            self.reader.read_inventory(inv)
            seen = self.reader.observation(self.observation.episode_id).world
        except TextError:
            return
        known = self.observation.world
        new = [seen[n] for n in seen.objects if n not in known]
        new = [o for o in new if o.container is not None and (o.container in known or o.container in seen)]
        if not new:
            return
        self.observation = replace(self.observation, world=known.with_objects(new))
        self.state = replace(self.state, world=self.state.world.with_objects(new))
        result, _ = self.listener.hear(self.observation)
        belief = listener_belief(result, self.observation.world)
        old = self.belief
        if belief is None:
            belief = fallback_belief(self.observation.world, self.readings, old.heard, old.wrong)
        else:
            for q, a in old.heard:
                belief = belief.hear(q, a)
            for o in old.wrong:
                belief = belief.handed_wrong(o)
        self._narrow(belief)
        self.refreshed = len(new)

    # -- deciding -----------------------------------------------------------------------------------------------
    def _narrow(self, belief: Belief) -> None:
        if belief.empty and not belief.fallback:  # nothing the listener held possible fits: every meaning
            belief = fallback_belief(self.observation.world, self.readings, belief.heard, belief.wrong)
        self.belief = belief

    def lengths(self) -> tuple[np.ndarray, np.ndarray]:
        """Plan lengths per object of the belief's table: from where the robot is, and from the human."""
        names = self.belief.table.names
        w = self.state.world
        held = set(self.state.human_holds)
        live = [n for n in names if n in w and n not in held and w[n].container is not None]
        first = plan_lengths(w, live, self.state.robot_at, self.state.holding)
        nxt = plan_lengths(w, live, HUMAN, None)
        return (np.array([first.get(n, INF) for n in names], dtype=np.float64),
                np.array([nxt.get(n, INF) for n in names], dtype=np.float64))

    def _reachable_mass(self) -> float:
        """P(some object of A(m) can still be handed over): the belief's mass on meanings with a planned object."""
        first, _ = self.lengths()
        ok = self.belief.table.extension[:, np.isfinite(first)].any(axis=1)
        return float(self.belief.weights[ok].sum())

    def valuation(self):
        first, nxt = self.lengths()
        budget = self.step_limit - self.moves
        return evaluate(self.belief, first, nxt, budget, self.depth if self.ask else 0)

    def _decide(self) -> Move:
        t0 = time.perf_counter()
        if not self.belief.fallback and not self._reachable_mass() > 0:
            # every meaning still held possible is out of reach (handed over inside a receptacle): every meaning
            b = self.belief
            self.belief = fallback_belief(self.observation.world, self.readings, b.heard, b.wrong)
        v = self.valuation()
        names = self.belief.table.names
        why = {"act": round(v.act, 3), "questions": {q: round(x, 3) for q, x in sorted(v.questions.items())},
               "belief": [{"meaning": m, "p": round(p, 4)} for m, p in self.belief.top_meanings(5)],
               "fallback": self.belief.fallback}
        if v.choice is not None:
            why["ms"] = round((time.perf_counter() - t0) * 1000, 2)
            return Move(v.choice, dict(why, chose="ask"))
        if v.first < 0:
            why["ms"] = round((time.perf_counter() - t0) * 1000, 2)
            hidden = self._hidden_here()
            if hidden and self.step_limit - self.moves >= 1 + SHORTEST_FETCH:
                # nothing worth trying among what it has seen: first look at what it has not (when a hand-over
                # can still follow the look)
                return Move(f"move to {HUMAN}", dict(why, chose="look", unseen=hidden))
            return Move("stop", dict(why, chose="stop"))
        target = names[v.first]
        plan = plan_for(self.state.world, target, self.state.robot_at, self.state.holding)
        why["ms"] = round((time.perf_counter() - t0) * 1000, 2)
        if plan is None or not plan.actions:
            return Move("stop", dict(why, chose="stop", reason=f"no plan for {target}"))
        self.target = target
        self.queue = list(plan.actions)
        p = float(self.belief.object_probs()[v.first])
        return Move(self.queue[0], dict(why, chose="act", target=target, p_target=round(p, 4),
                                        plan_length=len(plan.actions)))


@register("fiser-ask", description="the game's default agent, the asking robot: the fiser posterior over meanings; "
          "asks the question whose expected score beats acting now, hands over in the best order, retries; "
          "partially observable, the task search (fiser-explore's in v2's goal space)")
class FiserAskAgent(AskingAgent):
    name = "fiser-ask"


@register("fiser-ask-never", description="ablation of fiser-ask: never asks (hands over in the best order and "
          "retries after a wrong hand-over)")
class FiserAskNeverAgent(AskingAgent):
    name = "fiser-ask-never"
    ask = False


@register("fiser-ask-full", description="variant of fiser-ask: partially observable, a bring-me request is searched "
          "for with the task search and its questions in every goal space (fiser-ask uses fiser-explore's search "
          "in v2's)")
class FiserAskFullAgent(AskingAgent):
    name = "fiser-ask-full"
    bring_me_search = TaskExploreAgent
