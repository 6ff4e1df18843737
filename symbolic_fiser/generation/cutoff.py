"""The cut-off rule (spec section 5, step 3): where the human stops.

With plan length L, a stop step s is drawn uniformly from [floor((L-4)/2), L-5] (s = 0 when L < 5). The human
then executes its plan until it has done at least s actions *and* its hand is empty, except that it never stops
just before the first action of a ∀ sub-goal (it carries on into that sub-goal). An episode is dropped when the
human would do fewer than 3 actions or leave fewer than 2 (`Cutoff.keep`).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MIN_DONE = 3
MIN_LEFT = 2


@dataclass(frozen=True)
class Cutoff:
    stop_step: int  # the drawn s
    done: int  # actions the human executed
    total: int  # L
    subgoal_done: tuple[int, ...]  # per sub-goal (plan order): actions executed

    @property
    def left(self) -> int:
        return self.total - self.done

    @property
    def keep(self) -> bool:
        return self.done >= MIN_DONE and self.left >= MIN_LEFT


def draw_stop_step(total: int, rng: np.random.Generator) -> int:
    if total < 5:
        return 0
    return int(rng.integers((total - 4) // 2, total - 4))


def cut_off(sub_plans, is_forall, rng: np.random.Generator | None = None, stop_step: int | None = None) -> Cutoff:
    """Apply the rule to a plan split by sub-goal. `is_forall[k]`: sub-goal k (plan order) is quantified by ∀
    (the benchmark tests the text of the sub-goal, so ∃y∀x counts as ∀). Give `rng` or a fixed `stop_step`."""
    total = sum(len(p) for p in sub_plans)
    if stop_step is None:
        stop_step = draw_stop_step(total, rng)
    done = 0
    holding = False
    per = [0] * len(sub_plans)
    for k, plan in enumerate(sub_plans):
        for idx, action in enumerate(plan):
            if done >= stop_step and not holding and not (idx == 0 and is_forall[k]):
                return Cutoff(stop_step, done, total, tuple(per))
            if action.verb == "pick":
                holding = True
            elif action.verb == "put":
                holding = False
            done += 1
            per[k] += 1
    return Cutoff(stop_step, done, total, tuple(per))
