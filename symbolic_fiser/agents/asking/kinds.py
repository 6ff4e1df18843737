"""The asking robot on a task of any kind (move_to, change_state): a belief over (object, argument) pairs.

What was meant is a pair (m, a): the object's meaning m (the `fiser` listener's posterior over descriptions, as
for bring-me, heard on the sentence's description: `game.request`) and the argument a (move_to: the destination,
said, or unsaid with a prior from the human's own puts; change_state: the verb, always said). The pair belief's
rows are (m, a), its columns (o, a) pairs, o ∈ A(m): the table `asking.value.evaluate` weighs, so acting (the
task's plan for the best column, `task_plan.plan_task`) and asking (the object questions, and for an unsaid
destination "where do you want to place it") are weighed by expected score as for bring-me.

What rules pairs out, each exact:
* an answer (object questions narrow m; the place question fixes a);
* a finished attempt: the plan for (o, a) ran to its end and the game did not end, so (o, a) is no goal, and no
  meaning holding o with that argument was meant;
* the game has not ended: no pair whose goal holds now (o is in / on a, o has the state) was meant;
* no plan: a meaning none of whose pairs the robot can plan for is not one the benchmark poses.

When nothing the listener held possible is left, the object belief falls back to every meaning the description
literally fits (`belief.fallback_belief`), and an unsaid destination to every place.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from ...actions.human import STATE_EFFECTS
from ...actions.robot import HUMAN
from ...game.answers import PLACE
from ...world import World
from .belief import ASKABLE, Belief, MeaningTable, answer_key, clean
from .task_plan import RobotState, plan_task, satisfied, with_off

INF = float("inf")


def destinations(world: World, exclude=()) -> list[str]:
    """Every place a thing can be put into or onto: the locations and the receptacles (scene order)."""
    return [n for n, o in world.objects.items()
            if n not in exclude and n != HUMAN and (o.is_location or o.is_receptacle)]


def destination_prior(world: World, actions, candidates=None) -> dict[str, float]:
    """P(destination) for an unsaid move_to: every place one pseudo-count, and one more for each time the human
    itself put something into / onto it (it was doing the goal the request serves)."""
    places = candidates if candidates is not None else destinations(world)
    puts = Counter(a.container for a in actions if a.verb == "put" and a.container in places)
    total = len(places) + sum(puts.values())
    return {p: (1 + puts[p]) / total for p in places}


#: the unsaid destination's top prior mass at which the robot acts without asking where to put the thing: a
#: wrong place costs a whole attempt (4 steps or more) and the place question 10, so below this it asks first
SURE = 0.9


def sure_destination(prior: dict[str, float]) -> str | None:
    """The destination the robot takes as said (its prior mass at least `SURE`), or None: ask first."""
    if not prior:
        return None
    top = max(prior, key=lambda d: (prior[d], d))
    return top if prior[top] >= SURE else None


class PairTable(MeaningTable):
    """(meaning, argument) rows × (object, argument) columns; the object questions' answers are the object
    meaning's (from the object table), the place question's the argument's."""

    def __init__(self, base: MeaningTable, rows: list[tuple[int, str]], kind: str, args: list[str],
                 ask_place: bool):
        self.base, self.rows, self.kind, self.args = base, rows, kind, args
        index = {(o, a): j for j, (o, a) in enumerate((o, a) for a in args for o in base.names)}
        names = tuple(f"{o}|{a}" for a in args for o in base.names)
        ext = np.zeros((len(rows), len(names)), dtype=bool)
        for r, (i, a) in enumerate(rows):
            k = args.index(a)
            ext[r, k * len(base.names):(k + 1) * len(base.names)] = base.extension[i]
        self.index = index
        questions = tuple(ASKABLE) + ((PLACE,) if ask_place else ())
        super().__init__(names, ext, [[kind, base.meanings[i], a] for i, a in rows], base.world, questions)

    def __post_init__(self):
        for q in self.questions:
            if q == PLACE:
                keys = [answer_key(q, place_answer(a, self.world)) for _, a in self.rows]
                uniq = list(dict.fromkeys(keys))
                pos = {k: i for i, k in enumerate(uniq)}
                self.codes[q] = np.array([pos[k] for k in keys], dtype=np.int64)
                self.texts[q] = uniq
            else:
                base_codes = self.base.codes[q]
                self.codes[q] = np.array([base_codes[i] for i, _ in self.rows], dtype=np.int64)
                self.texts[q] = list(self.base.texts[q])


def place_answer(dest: str, world: World) -> str:
    from ...game.answers import answer
    return answer(PLACE, ["move_to", {}, dest], world)


def heard_place(text: str, reader) -> str | None:
    """The destination an answer to the place question names ("Put it at the X."), or None."""
    import re
    from ...game.reader import TextError
    m = re.fullmatch(r"Put it at the (?P<x>.+?)\.?", clean(text))
    if not m:
        return None
    try:
        return reader.name_in(m.group("x"))
    except TextError:
        return None


@dataclass
class PairState:
    """The robot's knowledge of what was meant, apart from the object belief: the arguments with their prior,
    the pairs tried without ending the game."""

    kind: str
    args: dict[str, float]
    wrong: set = field(default_factory=set)  # (object, argument) pairs tried


def pair_belief(base: Belief, pairs: PairState, state: RobotState, ask_place: bool) \
        -> tuple[Belief, np.ndarray]:
    """The pair belief now, and the plan length of each of its columns from `state` (inf: no plan)."""
    table = base.table
    live = np.flatnonzero(base.weights > 0)
    args = [a for a, p in pairs.args.items() if p > 0]
    now = with_off(state.world, state.off)
    lengths: dict[tuple[str, str], float] = {}
    cols_needed = {table.names[j] for j in np.flatnonzero(table.extension[live].any(axis=0))} if len(live) else set()
    for a in args:
        for o in cols_needed:
            if (o, a) in pairs.wrong or satisfied(now, pairs.kind, o, a):
                lengths[(o, a)] = -1.0  # ruled out
                continue
            plan = plan_task(state, pairs.kind, o, a)
            lengths[(o, a)] = INF if plan is None else float(len(plan))
    rows, weights = [], []
    for i in live:
        objs = [table.names[j] for j in np.flatnonzero(table.extension[i])]
        for a in args:
            ls = [lengths.get((o, a), INF) for o in objs]
            if any(x < 0 for x in ls) or not any(np.isfinite(x) for x in ls):
                continue  # a pair of it was tried or holds already; or none can be planned
            rows.append((int(i), a))
            weights.append(base.weights[i] * pairs.args[a])
    pt = PairTable(table, rows, pairs.kind, args, ask_place and len(args) > 1)
    w = np.array(weights, dtype=np.float64)
    if w.sum() > 0:
        w = w / w.sum()
    first = np.array([max(lengths.get((o, a), INF), 0.0) if lengths.get((o, a), INF) >= 0 else INF
                      for a in args for o in table.names], dtype=np.float64)
    return Belief(pt, w, base.heard, (), base.fallback), first


def place_effects(action: str) -> bool:
    """Whether an action text is a state action that switches its place off (heat, soak: `STATE_EFFECTS`)."""
    verb = action.split()[:1]
    return bool(verb) and verb[0] in STATE_EFFECTS and bool(STATE_EFFECTS[verb[0]][1])


class TaskAsker:
    """The step-wise asking robot on a move_to or change_state task, fully observable (`AskingAgent` hands the
    game to it when the sentence asks for one of those kinds). It reads the texts with the agent's reader."""

    def __init__(self, listener, reader, step_limit: int, depth: int):
        from ...language.listener import read_sentence
        from dataclasses import replace
        from .belief import fallback_belief, listener_belief
        self.listener, self.reader, self.step_limit, self.depth = listener, reader, step_limit, depth
        self._fallback_belief, self._listener_belief, self._replace = fallback_belief, listener_belief, replace
        req = reader.request
        self.request = req
        obs = reader.observation()
        self.observation = replace(obs, sentence=req.listener_sentence)
        utterance, _, _ = read_sentence(self.observation.sentence, obs.world)
        readings = []
        for r in utterance.readings() if not utterance.is_that else [utterance]:
            try:
                readings.append(r.to_dict())
            except ValueError:
                continue
        self.readings = readings or [{}]
        self.base = self._hear(obs.world)
        self.place_known = True
        if req.kind == "move_to":
            dest = reader.destination
            if dest is None:
                dest = sure_destination(destination_prior(obs.world, obs.actions))
            self.place_known = dest is not None
            args = {dest: 1.0} if dest is not None else {}
        else:
            args = {req.argument: 1.0}
        self.pairs = PairState(req.kind, args)
        self.off: set[str] = set()
        self.moves = 0
        self.queue: list[str] = []
        self.target: tuple[str, str] | None = None
        self.failed: Counter = Counter()
        self.widened = False

    def _hear(self, world: World, heard=()) -> Belief:
        obs = self._replace(self.observation, world=world)
        result, _ = self.listener.hear(obs)
        b = self._listener_belief(result, world)
        if b is None:
            return self._fallback_belief(world, self.readings, heard)
        for q, a in heard:
            b = b.hear(q, a)
        return b

    def state(self) -> RobotState:
        r = self.reader
        return RobotState(r.observation(self.observation.episode_id).world, r.robot_at, r.robot_holding,
                          frozenset(self.off))

    def _belief(self, state: RobotState):
        ask_place = not self.place_known
        belief, first = pair_belief(self.base, self.pairs, state, ask_place)
        if belief.empty and not self.base.fallback:
            self.base = self._fallback_belief(self.observation.world, self.readings, self.base.heard)
            belief, first = pair_belief(self.base, self.pairs, state, ask_place)
        if belief.empty and self.pairs.kind == "move_to" and not self.widened:
            self.widened = True
            places = destinations(state.world)
            self.pairs.args = {p: 1.0 / len(places) for p in places}
            belief, first = pair_belief(self.base, self.pairs, state, ask_place)
        return belief, first

    def next_action(self):
        from ...game.play import Move
        from .value import evaluate
        if self.queue:
            return Move(self.queue[0], None)
        if not self.place_known:
            self.place_known = True  # asked once: an answer it cannot read leaves every place possible
            return Move(PLACE, {"kind": self.pairs.kind, "chose": "ask",
                                "reason": f"the destination is unsaid and no place has prior {SURE}"})
        state = self.state()
        belief, first = self._belief(state)
        budget = self.step_limit - self.moves
        why = {"kind": self.pairs.kind, "arguments": {a: round(p, 4) for a, p in self.pairs.args.items()},
               "pairs": int((belief.weights > 0).sum()), "fallback": belief.fallback}
        if belief.empty:
            return Move("stop", dict(why, chose="stop", reason="no pair left"))
        v = evaluate(belief, first, first, budget, self.depth)
        why.update(act=round(v.act, 3), questions={q: round(x, 3) for q, x in sorted(v.questions.items())},
                   belief=[{"meaning": m, "p": round(p, 4)} for m, p in belief.top_meanings(5)])
        if v.choice is not None:
            return Move(v.choice, dict(why, chose="ask"))
        if v.first < 0:
            return Move("stop", dict(why, chose="stop"))
        o, a = belief.table.names[v.first].split("|", 1)
        plan = plan_task(state, self.pairs.kind, o, a)
        if not plan:
            return Move("stop", dict(why, chose="stop", reason=f"no plan for {o} / {a}"))
        self.queue, self.target = list(plan), (o, a)
        return Move(self.queue[0], dict(why, chose="act", target=o, argument=a, plan_length=len(plan)))

    def observe(self, action: str, ob: str, reward: float, done: bool, look: str = "", inv: str = "") -> None:
        from ...game.answers import is_question
        from ...game.reader import TextError, name_of
        from ...game import texts
        self.moves += 1
        before = set(self.reader.observation(self.observation.episode_id).world.objects)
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
                d = heard_place(ob, self.reader)
                if d is not None:
                    self.pairs.args, self.widened = {d: 1.0}, True
            else:
                self.base = self.base.hear(action, ob)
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
                self.pairs.wrong.add(self.target)
            self.queue, self.target = [], None
        elif planned and not self.queue and self.target is not None:  # the attempt ran out: not the goal
            self.pairs.wrong.add(self.target)
            self.target = None
        self._refresh(before)

    def _refresh(self, before: set = frozenset()) -> None:
        """Objects shown for the first time (the contents of a closed receptacle where the robot stood): hear the
        sentence again on the world with them, and apply again what was heard."""
        seen = self.reader.observation(self.observation.episode_id).world
        known = self.observation.world
        new = [seen[n] for n in seen.objects if n not in known]
        new = [o for o in new if o.container is not None and (o.container in known or o.container in seen)]
        if not new:
            return
        world = known.with_objects(new)
        self.observation = self._replace(self.observation, world=world)
        heard = self.base.heard
        self.base = self._hear(world, heard)
