"""`bayes-oracle`: the fiser listener and decision on the exact-replay posterior (a diagnostic, slow).

Plan recognition by replaying the project's own generator (`inference.exact_replay`): P(actions | goal) is the
probability that the generator's human (location order, sub-goal order, A* with its tie-breaking, cut-off rule)
does exactly the observed actions. It reads only the observation (not privileged), but it is the Bayes limit
only on episodes made by this project's generator, and it takes seconds per episode. The fast posterior is
used for its prior and, when more than `MAX_GOALS` goals pass the sound pruning rule, to choose which to replay
(the fast mass of the rest is reported as `info["exact"]["dropped_mass"]`); when no candidate can be replayed
(likelihood 0 for all, e.g. a human that is not this generator's) the fast posterior is kept.
"""
from __future__ import annotations

import time

from ..inference.exact_replay import ReplayConfig, exact_posterior
from .fiser import ListenerAgent
from .registry import register

#: At most this many sound candidates are replayed (the most probable under the fast posterior).
MAX_GOALS = 12


@register("bayes-oracle", description="diagnostic, slow (seconds per episode): the fiser listener on the "
          "exact-replay posterior (P(actions | goal) by replaying this project's generator; reads only the "
          "observation)")
class BayesOracleAgent(ListenerAgent):
    name = "bayes-oracle"

    def __init__(self, *args, replay: ReplayConfig | None = None, max_goals: int | None = MAX_GOALS, **kwargs):
        super().__init__(*args, **kwargs)
        self.replay = replay or ReplayConfig()
        self.max_goals = max_goals
        self._exact_info: dict = {}

    def posterior(self, observation, domain=None):
        fast = super().posterior(observation, domain)
        t0 = time.perf_counter()
        ex = exact_posterior(fast, self.replay, self.max_goals)
        self._exact_info = {"candidates": len(ex.candidates), "dropped_mass": round(ex.dropped_mass, 6),
                            "fallback": ex.fallback, "astar_runs": ex.stats.astar_runs, "walks": ex.stats.walks,
                            "ms": round((time.perf_counter() - t0) * 1000, 1)}
        return fast.reweighted(ex.probs)

    def select_goals(self, posterior, truth):
        keep, info = super().select_goals(posterior, truth)
        info["exact"] = self._exact_info
        return keep, info
