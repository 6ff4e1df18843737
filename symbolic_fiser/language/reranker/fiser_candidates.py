"""The fiser agent's top candidates as reranker input: plan recognition → pragmatic listener → `Candidate`s.

`FiserCandidates()(observation)` does what the `fiser` agent (`symbolic_fiser/agents/fiser.py`) does up to its
decision: plan recognition (`infer_goals`, the agent's domain and config), the listener's context (the goals
holding 0.999 of the posterior, at most 64: `context_goals` / `context_mixture`), the per-goal-speaker
pragmatic listener (`listen_observation`; a sentence it cannot read is taken as "that", and the candidates say
so in `parse_failed`), and fiser's own choice (`choose`: the nearest of the near-ties). The candidates are that
choice first, then the listener's next objects (pragmatic, literal, prior order), at most `k`, with every
feature (`data.candidates_from_listener`; P(useful) from the posterior, plan lengths from the planner). When the
listener has no referent at all, the most probably useful objects are the candidates.

Plan recognition does not depend on the sentence, so the posterior of the last episode seen is kept (keyed by
episode id and actions): paraphrased variants of one episode reuse it. One instance per process; not shared.
"""
from __future__ import annotations

from ...agents.fiser import FiserAgent, choose, context_goals, context_mixture
from ...inference import infer_goals
from ...planning.bfs import plan_lengths
from ..listener import listen_observation
from .data import Candidate, candidates_for, candidates_from_listener


class FiserCandidates:
    def __init__(self, k: int = 8, agent: FiserAgent | None = None):
        self.k = k
        self.agent = agent if agent is not None else FiserAgent()
        self._key = None
        self._context = None

    def context(self, observation):
        """(posterior, listener mixture) for the observation's actions (cached for the last episode)."""
        key = (observation.episode_id, observation.actions)
        if key != self._key:
            post = infer_goals(observation, self.agent.domain, **self.agent.plan_config)
            self._context = (post, context_mixture(post, context_goals(post)))
            self._key = key
        return self._context

    def posterior(self, observation):
        return self.context(observation)[0]

    def __call__(self, observation) -> list[Candidate]:
        post, mixture = self.context(observation)
        useful = post.useful_objects()
        result = listen_observation(observation, mixture, speakers=self.agent.speakers)
        failed = getattr(result, "sentence_error", None) is not None or result.mode != "pragmatic"
        world = observation.world
        pick, _ = choose(result.names, getattr(result, self.agent.which), world, self.agent.near_tie)
        if pick is None and not (result.literal > 0).any() and not (result.prior > 0).any():
            ranked = sorted(useful, key=lambda n: (-useful[n], n))[:self.k]  # no referent: useful objects
            return candidates_for(observation, ranked, parse_failed=True, p_useful=useful,
                                  plan_length=plan_lengths(world, ranked))
        probe = candidates_from_listener(observation, result, k=self.k, first=pick)  # names only
        names = [c.name for c in probe]
        return candidates_from_listener(observation, result, p_useful=useful, plan_lengths=plan_lengths(world, names),
                                        k=self.k, parse_failed=failed, first=pick)
