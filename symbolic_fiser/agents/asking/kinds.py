"""The asking robot on a task of any kind (move_to, change_state): a belief over (object, argument) pairs.

What was meant is m = (description, argument) (the argument: the destination for move_to, said or unsaid; the
verb for change_state, always said), with extension A(m): (object, argument) pairs. The belief is a table of
such meanings (rows) over pairs (columns, named ``object|argument``), with a weight per row: the table
`asking.value.evaluate` weighs, so acting (the task's plan for the best pair, `task_plan.plan_task`) and asking
(the object questions and, when the rows hold more than one destination, "where do you want to place it") are
weighed by expected score as for bring-me. Its sources, in order:

1. the task listener (`language.task_listener.listen_task`: plan recognition over the whole benchmark's goals,
   the per-goal RSA listener over the kind's (description, argument) meanings): its posterior rows;
2. when nothing it held possible is left (or it has no posterior): every meaning the description literally
   fits (`belief.fallback_belief`) with the argument known (said, answered or the verb), equally weighted; an
   unsaid destination not yet answered is asked first (there is then no prior over places to weigh it by).

What rules pairs out, each exact:
* an answer: an object question keeps the rows whose answer it is; the place question the rows with that place;
* a finished attempt: the plan for (o, a) ran to its end and the game did not end, so (o, a) is no goal, and no
  meaning holding it was meant;
* the game has not ended: no meaning holding a pair whose goal holds now (o in / on a, o has the states);
* no plan: a meaning none of whose pairs the robot can plan for is not one the benchmark poses.
"""
from __future__ import annotations

import re
from collections import Counter
from dataclasses import replace

import numpy as np

from ...actions.human import STATE_EFFECTS
from ...actions.robot import HUMAN
from ...game.answers import PLACE, is_question
from ...kinds import Kind, kind_of
from ...world import World
from .belief import ASKABLE, Belief, MeaningTable, clean, fallback_belief, sentence_readings
from .task_plan import RobotState, plan_task, satisfied, with_off

INF = float("inf")
#: an unsaid destination's top prior mass at which the partially observable robot acts without asking where
#: to put the thing (a wrong place costs a whole attempt, 4 steps or more; the place question 10)
SURE = 0.9


def destinations(world: World, exclude=()) -> list[str]:
    """Every place a thing can be put into or onto: the locations and the receptacles (scene order)."""
    return [n for n, o in world.objects.items()
            if n not in exclude and n != HUMAN and (o.is_location or o.is_receptacle)]


def destination_prior(world: World, actions, candidates=None) -> dict[str, float]:
    """P(destination) for an unsaid move_to without a listener's posterior: every place one pseudo-count, and one
    more for each time the human itself put something into / onto it (it was doing the goal the request serves)."""
    places = candidates if candidates is not None else destinations(world)
    puts = Counter(a.container for a in actions if a.verb == "put" and a.container in places)
    total = len(places) + sum(puts.values())
    return {p: (1 + puts[p]) / total for p in places}


def sure_destination(prior: dict[str, float]) -> str | None:
    """The destination taken as said (its prior mass at least `SURE`), or None: ask first."""
    if not prior:
        return None
    top = max(prior, key=lambda d: (prior[d], d))
    return top if prior[top] >= SURE else None


def heard_place(text: str, reader) -> str | None:
    """The destination an answer to the place question names ("Put it at the X."), or None."""
    from ...game.reader import TextError
    m = re.fullmatch(r"Put it at the (?P<x>.+?)\.?", clean(text))
    if not m:
        return None
    try:
        return reader.name_in(m.group("x"))
    except TextError:
        return None


def pair_name(obj: str, argument) -> str:
    return f"{obj}|{argument}"


def split_pair(name: str) -> tuple[str, str]:
    o, _, a = name.partition("|")
    return o, a


def listener_table(result, world: World, kind: Kind | str) -> Belief | None:
    """The belief from the task listener's posterior: its rows with mass, their pairs (None: no posterior)."""
    pr, E, rows = result.meaning_weights, result.extension, getattr(result, "meanings", None)
    if pr is None or E is None or rows is None or not np.sum(pr) > 0:
        return None
    pr = np.asarray(pr, dtype=np.float64)
    keep = np.flatnonzero(pr > 0)
    ext = np.asarray(E[keep], dtype=bool)
    cols = np.flatnonzero(ext.any(axis=0))
    names = tuple(pair_name(*result.pairs[j]) for j in cols)
    args = {rows[i][1] for i in keep}
    kind = kind_of(kind)
    questions = tuple(ASKABLE) + ((PLACE,) if kind.argument == "destination" and len(args) > 1 else ())
    table = MeaningTable(names, ext[:, cols], [[kind.name, dict(rows[i][0]), rows[i][1]] for i in keep], world, questions)
    w = pr[keep]
    return Belief(table, w / w.sum())


def product_table(base: Belief, kind: Kind | str, argument: str) -> Belief:
    """The object belief `base` with one known argument: rows (m, argument), columns (o, argument)."""
    t = base.table
    meanings = [[kind_of(kind).name, m, argument] for m in t.meanings]
    table = MeaningTable(tuple(pair_name(o, argument) for o in t.names), t.extension, meanings, t.world, ASKABLE)
    return Belief(table, base.weights.copy(), base.heard, (), fallback=True)


def row_argument(belief: Belief, r: int):
    return belief.table.meanings[r][2]


def narrowed(belief: Belief, kind: Kind | str, state: RobotState, wrong: set) -> tuple[Belief, np.ndarray]:
    """The belief now: rows holding a tried pair or a pair whose goal holds are out, and rows none of whose pairs
    has a plan; and the plan length of every column from `state` (inf: no plan, or ruled out)."""
    table = belief.table
    live = np.flatnonzero(belief.weights > 0)
    now = with_off(state.world, state.off)
    lengths = np.full(len(table.names), INF)
    out = np.zeros(len(table.names), dtype=bool)
    needed = np.flatnonzero(table.extension[live].any(axis=0)) if len(live) else []
    for j in needed:
        o, a = split_pair(table.names[j])
        if (o, a) in wrong or satisfied(now, kind, o, a):
            out[j] = True
            continue
        plan = plan_task(state, kind, o, a)
        if plan is not None:
            lengths[j] = float(len(plan))
    ext = table.extension
    keep = (belief.weights > 0) & ~(ext & out[None, :]).any(axis=1) & (ext & np.isfinite(lengths)[None, :]).any(axis=1)
    w = np.where(keep, belief.weights, 0.0)
    total = w.sum()
    return Belief(table, w / total if total > 0 else w, belief.heard, belief.wrong, belief.fallback), lengths


def place_effects(action: str) -> bool:
    """Whether an action text is a state action that switches its place off (heat, soak: `STATE_EFFECTS`)."""
    verb = action.split()[:1]
    return bool(verb) and verb[0] in STATE_EFFECTS and bool(STATE_EFFECTS[verb[0]][1])


class TaskAsker:
    """The step-wise asking robot on a move_to or change_state task, fully observable (`AskingAgent` hands the
    game to it when the sentence asks for one of those kinds). It reads the texts with the agent's reader."""

    def __init__(self, listener, reader, step_limit: int, depth: int):
        self.listener, self.reader, self.step_limit, self.depth = listener, reader, step_limit, depth
        self.request = req = reader.request
        self.kind = req.kind
        self.observation = reader.observation()
        self.readings = sentence_readings(req.listener_sentence, self.observation.world)
        self.dest = reader.destination if req.kind.argument == "destination" else req.argument  # None: unsaid (so far)
        self.heard: list[tuple[str, str]] = []  # object questions and their answers
        self.wrong: set[tuple[str, str]] = set()
        self.off: set[str] = set()
        self.moves = 0
        self.queue: list[str] = []
        self.target: tuple[str, str] | None = None
        self.failed: Counter = Counter()
        self.belief = self._listen(self.observation.world)
        self.asked_place = False

    # -- sources ------------------------------------------------------------------------------------------------
    def _listen(self, world: World) -> Belief | None:
        """The task listener's belief on `world` (None: it has none), with what was heard so far."""
        from ...language.task_listener import listen_task
        from ...language.task_reading import read_task
        from ..fiser import LISTENER_MAX_GOALS
        obs = replace(self.observation, world=world)
        try:
            task = read_task(obs.sentence, world, getattr(self.listener, "lenient", None))
            if task is None or task.kind is not self.kind:
                return None
            mixture, _, serving = self.listener.task_context(obs, None, self.kind.name)
            result = listen_task(task, world, mixture, max_goals=LISTENER_MAX_GOALS, serving=serving)
        except (ValueError, KeyError):
            return None
        b = listener_table(result, world, self.kind)
        return None if b is None else self._apply(b)

    def _fallback(self) -> Belief | None:
        """Every meaning the description literally fits, with the known argument (None: the place is unknown)."""
        if self.dest is None:
            return None
        base = fallback_belief(self.observation.world, self.readings)
        return self._apply(product_table(base, self.kind, self.dest))

    def _apply(self, b: Belief) -> Belief:
        """`b` with every answer heard so far."""
        for q, a in self.heard:
            b = b.hear(q, a)
        return self._at_place(b)

    def _at_place(self, b: Belief) -> Belief:
        """`b`'s rows with the known destination (all of them while it is unknown)."""
        if self.dest is None or self.kind.argument != "destination":
            return b
        keep = np.array([row_argument(b, r) == self.dest for r in range(len(b.table))], dtype=bool)
        return b._with(keep, heard=b.heard, wrong=b.wrong)

    # -- the protocol ---------------------------------------------------------------------------------------
    def state(self) -> RobotState:
        r = self.reader
        return RobotState(r.observation(self.observation.episode_id).world, r.robot_at, r.robot_holding,
                          frozenset(self.off))

    def _now(self, state: RobotState):
        if self.belief is not None:
            b, first = narrowed(self.belief, self.kind, state, self.wrong)
            if not b.empty:
                return b, first
        if self.belief is None or not self.belief.fallback:
            self.belief = self._fallback()
            if self.belief is not None:
                b, first = narrowed(self.belief, self.kind, state, self.wrong)
                if not b.empty:
                    return b, first
        return None, None

    def next_action(self):
        from ...game.play import Move
        from .value import evaluate
        if self.queue:
            return Move(self.queue[0], None)
        state = self.state()
        belief, first = self._now(state)
        why = {"kind": self.kind.name, "argument": self.dest}
        if belief is None:
            if self.kind.argument == "destination" and self.dest is None and not self.asked_place and self.depth > 0:
                self.asked_place = True
                return Move(PLACE, dict(why, chose="ask", reason="nothing held possible is left and the place "
                                                                  "is unsaid"))
            return Move("stop", dict(why, chose="stop", reason="no pair left"))
        budget = self.step_limit - self.moves
        v = evaluate(belief, first, first, budget, self.depth)
        why.update(act=round(v.act, 3), questions={q: round(x, 3) for q, x in sorted(v.questions.items())},
                   belief=[{"meaning": m, "p": round(p, 4)} for m, p in belief.top_meanings(5)],
                   fallback=belief.fallback)
        if v.choice is not None:
            return Move(v.choice, dict(why, chose="ask"))
        if v.first < 0:
            return Move("stop", dict(why, chose="stop"))
        o, a = split_pair(belief.table.names[v.first])
        plan = plan_task(state, self.kind, o, a)
        if not plan:
            return Move("stop", dict(why, chose="stop", reason=f"no plan for {o} / {a}"))
        self.queue, self.target = list(plan), (o, a)
        return Move(self.queue[0], dict(why, chose="act", target=o, argument=a, plan_length=len(plan)))

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str = "", inv: str = "") -> None:
        from ...game import texts
        from ...game.reader import TextError, name_of
        self.moves += 1
        try:
            self.reader.read_result(action, ob)
            if not done:
                self.reader.read_look(look)
                self.reader.read_inventory(inv)
        except TextError:
            pass
        if done:
            return
        if is_question(action):
            if action == PLACE:
                self.dest = heard_place(ob, self.reader) or self.dest
                if self.belief is not None:
                    self.belief = self._at_place(self.belief)
            else:
                self.heard.append((action, ob))
                if self.belief is not None:
                    self.belief = self.belief.hear(action, ob)
            return
        carried = not any(ob.startswith(t) for t in (texts.CANNOT, texts.CANNOT_MEAN, texts.NOT_ABLE))
        if carried and place_effects(action):
            self.off.add(self.reader.robot_at)
        if carried and action.startswith("toggle on "):
            self.off.discard(name_of(action[len("toggle on "):]))
        planned = bool(self.queue) and self.queue[0] == action
        if planned:
            self.queue.pop(0)
        if not carried and self.target is not None:  # the plan broke: plan again (twice broken: given up)
            self.failed[self.target] += 1
            if self.failed[self.target] >= 2:
                self.wrong.add(self.target)
            self.queue, self.target = [], None
        elif planned and not self.queue and self.target is not None:  # the attempt ran out: not the goal
            self.wrong.add(self.target)
            self.target = None
        self._refresh()

    def _refresh(self) -> None:
        """Objects shown for the first time (the contents of a closed receptacle where the robot stood): hear the
        sentence again on the world with them (what was heard applied again)."""
        seen = self.reader.observation(self.observation.episode_id).world
        known = self.observation.world
        new = [seen[n] for n in seen.objects if n not in known]
        new = [o for o in new if o.container is not None and (o.container in known or o.container in seen)]
        if not new:
            return
        world = known.with_objects(new)
        self.observation = replace(self.observation, world=world)
        if self.belief is not None and self.belief.fallback:
            self.belief = self._fallback()
        else:
            self.belief = self._listen(world)
