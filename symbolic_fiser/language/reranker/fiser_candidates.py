"""The fiser agent's top candidates as reranker input: plan recognition → pragmatic listener → `Candidate`s.

`FiserCandidates()(observation)` runs ``inference.infer_goals`` (P(goal | actions), P(useful)), the listener
``language.listen_observation`` on that posterior (goals under `min_goal_prob` = 1e-3 left out of the mixture:
0.6 s → 9 ms per episode here, same choice on the 20 generated episodes checked) (a sentence it cannot read is taken as "that", and the
candidates say so in `parse_failed`), the breadth-first planner's plan lengths, and hands the listener's top `k`
objects to `data.candidates_from_listener` (the listener's choice first). When the listener has no referent at
all, the most probably useful objects are the candidates.

Plan recognition does not depend on the sentence, so the posterior of the last episode seen is kept (keyed by
episode id and actions): paraphrased variants of one episode reuse it. One instance per process; not shared.
"""
from __future__ import annotations

import numpy as np

from ...inference import infer_goals
from ...planning.bfs import plan_lengths
from ..listener import listen_observation, mixture_from_posterior
from .data import Candidate, candidates_for, candidates_from_listener


class FiserCandidates:
    def __init__(self, k: int = 8, min_goal_prob: float = 1e-3, **infer_config):
        self.k = k
        self.min_goal_prob = min_goal_prob
        self.infer_config = infer_config
        self._key = None
        self._posterior = None

    def posterior(self, observation):
        key = (observation.episode_id, observation.actions)
        if key != self._key:
            self._posterior = infer_goals(observation, **self.infer_config)
            self._key = key
        return self._posterior

    def __call__(self, observation) -> list[Candidate]:
        post = self.posterior(observation)
        useful = post.useful_objects()
        result = listen_observation(observation, mixture_from_posterior(post, self.min_goal_prob))
        failed = getattr(result, "sentence_error", None) is not None or result.mode != "pragmatic"
        prag, lit, prior = (np.asarray(a, dtype=float) for a in (result.pragmatic, result.literal, result.prior))
        order = np.lexsort((-prior, -lit, -prag))
        names = [result.names[i] for i in order if prag[i] > 0 or lit[i] > 0 or prior[i] > 0][:self.k]
        world = observation.world
        if not names:  # no referent: fall back to plan recognition's useful objects
            ranked = sorted(useful, key=lambda n: (-useful[n], n))[:self.k]
            return candidates_for(observation, ranked, parse_failed=True, p_useful=useful,
                                  plan_length=plan_lengths(world, ranked))
        return candidates_from_listener(observation, result, p_useful=useful, plan_lengths=plan_lengths(world, names),
                                        k=self.k, parse_failed=failed)
