"""`check_engine`: the engine's contract, runnable on any episode (like Gymnasium's ``check_env``). Each broken rule
raises `EngineContractError` naming the rule, the episode and the step.

Rules checked, over a list of actions (the expert's, then a seeded walk over the valid list with a few made-up
actions, or the actions given):

1. *determinism*: two fresh games given the same actions give the same texts, rewards, ends and infos; the pure
   `Rules.transition` leaves its input state as it was and gives equal states for equal inputs;
2. *terminated exactly at the goal*: after each step the game has ended by itself exactly when the task's goal
   holds on the engine's state (or the action was "stop"), and the reward carries the goal's +100 exactly then;
3. *one-shot = game*: `evaluation.loop.simulate` on the same actions finds the goal at the same step as the game
   (or neither does), within the same step limit;
4. *the valid list agrees with the rules*: every action of the benchmark's valid-action list is carried out by
   the rules, apart from the benchmark's documented divergences (`DIVERGENCES`: the list is printed from the
   shown states and checks less than the preconditions).
"""
from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path

from . import engine as E


class EngineContractError(AssertionError):
    """A broken rule of the engine's contract."""

    def __init__(self, rule: str, episode: str, step: int | None, detail: str):
        self.rule, self.episode, self.step = rule, episode, step
        where = f"{episode}" + (f", step {step}" if step is not None else "")
        super().__init__(f"engine contract, {rule}: {where}: {detail}")


def _diverged(rules: E.Rules, s: E.State, action: str) -> bool:
    """The action names (or is done at) a thing whose planning state differs from its shown one."""
    named = _names_in(rules, action) | {s.at}
    return any(o in named for o, _ in s.diverged)


def _names_in(rules: E.Rules, action: str) -> set[str]:
    words = action.replace(" 0", "#0").replace(" 1", "#1").replace(" 2", "#2").replace(" 3", "#3").split()
    return {rules.names.abbr(w) if "#" not in w else w for w in words}


def _clean_unready(rules: E.Rules, s: E.State, action: str) -> bool:
    """"clean X with T" is listed for any cleaning tool held, soaked or not, whether it cleans X or not (the
    rules want a soaked tool if it soaks, and the pair "X is T-cleanable")."""
    if not action.startswith("clean ") or " with " not in action:
        return False
    target, tool = (_names_in(rules, part).pop() if len(_names_in(rules, part)) == 1 else None
                    for part in (action[6:].split(" with ")[0], action.split(" with ")[1]))
    return target in rules.abil and tool in rules.abil and not rules.tool_ready(s, target, tool)


def _slice_inside(rules: E.Rules, s: E.State, action: str) -> bool:
    """"slice X with K" is listed for what is in or on the place; the rules slice only what is on top of it."""
    return action.startswith("slice ") and s.at in rules.cls and "has-inside" in rules.abil[s.at]


#: the valid list's documented divergences from the rules: (name, test of a listed action that the rules refuse)
DIVERGENCES = (
    ("two states (the list reads the shown states; the rules the planning state)", _diverged),
    ("clean with any cleaning tool held", _clean_unready),
    ("slice at a place things go inside", _slice_inside),
)


@dataclass
class CheckReport:
    episode: str
    steps: int
    valid_checked: int
    divergences: dict[str, int]
    goal_step: int | None


def walk(env, seed: int, length: int) -> list[str]:
    """The expert's actions are not known here: a seeded walk over the game's valid list (with a look, a made-up
    action and a question now and then), played on `env` (reset first)."""
    rng = random.Random(seed)
    env.reset()
    out = []
    for _ in range(length):
        r = rng.random()
        if r < 0.05:
            a = "look"
        elif r < 0.1:
            a = "pick up nothing 7"
        elif r < 0.12:
            a = "question: which type do you mean"
        else:
            a = rng.choice(sorted(env.valid_actions))
        out.append(a)
        _, _, done, _ = env.step(a)
        if done:
            break
    return out


def check_engine(path: str | Path, actions: list[str] | None = None, seed: int = 0, length: int = 40,
                 step_limit: int = 40) -> CheckReport:
    """Check the contract on one episode file (see the module's doc). `actions`: the ones to run (default: a
    seeded walk over the valid list). Raises EngineContractError; returns what was checked."""
    from .episode import load_episode
    from .evaluation.loop import simulate
    from .game.env import GameEnv

    name = Path(path).name
    episode = load_episode(path)
    env = GameEnv(path, fully=True, step_limit=step_limit)
    if actions is None:
        actions = walk(env, seed, length)
    task, rules = env.task, env.rules

    # 1. determinism, and 2. terminated exactly at the goal, and 4. the valid list
    runs = []
    counts = {n: 0 for n, _ in DIVERGENCES}
    valid_checked = 0
    goal_step = None
    for run in range(2):
        game = GameEnv(path, fully=True, step_limit=step_limit)
        ob, info = game.reset()
        trace = [(ob, info)]
        for i, a in enumerate(actions, 1):
            if run == 0:
                before = game.state.key()
                s2, st2 = rules.transition(game.state, a) if E.meta_of(a) is None else (None, None)
                if game.state.key() != before:
                    raise EngineContractError("determinism", name, i, f"transition({a!r}) changed its input state")
                if s2 is not None:
                    s3, st3 = rules.transition(game.state, a)
                    if s3.key() != s2.key() or st3 != st2:
                        raise EngineContractError("determinism", name, i, f"transition({a!r}) gave two results")
                valid_checked += _check_valid(rules, game.state, info["valid"], name, i, counts)
            ob, reward, done, info = game.step(a)
            trace.append((ob, reward, done, info))
            if run == 0:
                goal = task.achieved(game.state) and E.meta_of(a) is None
                if game.terminated != (goal or a == "stop"):
                    raise EngineContractError("terminated exactly at the goal", name, i,
                                              f"terminated={game.terminated} but the goal holds={goal} after {a!r}")
                if (reward > 0) != goal:
                    raise EngineContractError("terminated exactly at the goal", name, i,
                                              f"reward {reward} but the goal holds={goal}")
                if goal:
                    goal_step = i
            if done:
                break
        runs.append(trace)
    if runs[0] != runs[1]:
        at = next(i for i, (x, y) in enumerate(zip(runs[0], runs[1])) if x != y)
        raise EngineContractError("determinism", name, at, "two games on the same actions differ")

    # 3. one-shot = game
    outcome = simulate(episode, list(actions), limit=step_limit)
    if outcome.success_step != goal_step:
        raise EngineContractError("one-shot = game", name, None,
                                  f"one-shot success at step {outcome.success_step}, the game's at {goal_step}")
    return CheckReport(name, len(runs[0]) - 1, valid_checked, counts, goal_step)


def _check_valid(rules: E.Rules, s: E.State, valid, name: str, step: int, counts: dict) -> int:
    n = 0
    for a in valid:
        if a in ("wait", "yes", "no"):  # the list of a game that is over
            continue
        n += 1
        _, st = rules.transition(s, a)
        if st.applied:
            continue
        why = next((d for d, test in DIVERGENCES if test(rules, s, a)), None)
        if why is None:
            raise EngineContractError("the valid list agrees with the rules", name, step,
                                      f"{a!r} is listed but the rules refuse it ({st.text!r})")
        counts[why] += 1
    return n
