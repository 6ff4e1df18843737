"""The fiser agent's top candidates as reranker input: `fiser`'s own decision → `Candidate`s.

`FiserCandidates()(observation)` runs the registered `fiser-strict` agent itself (fiser with the grammar-only
reading path it was trained with; `fiser` itself also reads natural wording since issue #14) (`symbolic_fiser/agents/fiser.py`:
plan recognition, listener context, pragmatic listener, its choice) and reads what it reports: the target, and
the listener's table in ``Decision.info["listener"]`` (per object: prior, literal, pragmatic probability, in
A(u); ``mode``; ``sentence_error`` when the sentence could not be read). The candidates are fiser's target first,
then the table's next objects, at most `k`, with every feature (`data.candidates_from_listener`; P(useful) from
plan recognition, plan lengths from the planner; fiser's own expected success per object and its certainty,
`data.decision_features`, from ``Decision.info``). Going through the agent's public output keeps this in step
with whatever `fiser` decides, whatever its internals. When the listener has no referent at all, the most
probably useful objects are the candidates.

Plan recognition's P(useful) does not depend on the sentence, so it is kept for the last episode seen (keyed
by episode id and actions): paraphrased variants of one episode reuse it. One instance per process.
"""
from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ...agents.registry import Decision
from ...inference import infer_goals
from ...planning.bfs import plan_lengths
from .data import Candidate, candidates_for, candidates_from_listener, decision_features


class FiserCandidates:
    #: does a sentence the lenient fallback reader read count as parsed (`parse_failed` 0)? False: only the
    #: grammar's reading counts, as the shipped v4 weights were trained
    lenient_counts_as_parsed = False

    def __init__(self, k: int = 8, agent=None):
        from ...agents.registry import get
        self.k = k
        # the v4 weights were trained on fiser's candidates when it read with the grammar only: fiser-strict
        self.agent = agent if agent is not None else get("fiser-strict")
        self._key = None
        self._useful: dict[str, float] = {}

    def useful(self, observation) -> dict[str, float]:
        key = (observation.episode_id, observation.actions)
        if key != self._key:
            domain = getattr(self.agent, "domain", None)
            self._useful = infer_goals(observation, domain).useful_objects()
            self._key = key
        return self._useful

    def __call__(self, observation) -> list[Candidate]:
        return self.propose(observation)[0]

    def propose(self, observation) -> tuple[list[Candidate], Decision]:
        """The candidates and the `fiser` decision they were read from (its info feeds `gate.confidence`)."""
        decision = self.agent.act(observation)
        return self._candidates(observation, decision), decision

    def _candidates(self, observation, decision) -> list[Candidate]:
        listener = decision.info.get("listener", {})
        rows = listener.get("table", [])
        useful = self.useful(observation)
        world = observation.world
        expected, context = decision_features(decision.info, decision.target)
        if not rows:  # no referent: plan recognition's useful objects
            ranked = sorted(useful, key=lambda n: (-useful[n], n))[:self.k]
            return candidates_for(observation, ranked, parse_failed=True, p_useful=useful,
                                  plan_length=plan_lengths(world, ranked), context=context,
                                  expected_success=expected)
        if decision.target is not None and all(r["object"] != decision.target for r in rows):
            rows = [{"object": decision.target, "prior": 0.0, "literal": 0.0, "pragmatic": 0.0,
                     "in_utterance": False}] + list(rows)  # fiser's pick outside the table: still first
        result = SimpleNamespace(
            names=tuple(r["object"] for r in rows),
            pragmatic=np.array([r["pragmatic"] for r in rows], dtype=float),
            literal=np.array([r["literal"] for r in rows], dtype=float),
            prior=np.array([r["prior"] for r in rows], dtype=float),
            in_utterance=np.array([bool(r["in_utterance"]) for r in rows]),
            mode=listener.get("mode", "pragmatic"))
        unread = bool(decision.info.get("sentence_error"))
        if unread and self.lenient_counts_as_parsed and listener.get("lenient"):
            unread = False
        failed = unread or result.mode != "pragmatic"
        first = decision.target
        probe = candidates_from_listener(observation, result, k=self.k, first=first)
        names = [c.name for c in probe]
        return candidates_from_listener(observation, result, p_useful=useful, plan_lengths=plan_lengths(world, names),
                                        k=self.k, parse_failed=failed, first=first, expected=expected,
                                        context=context)


class LenientFiserCandidates(FiserCandidates):
    """`fiser-lenient`'s candidates, a sentence read by the lenient fallback counting as parsed (for training a
    reranker on the fallback's readings: `train-reranker --candidates
    symbolic_fiser.language.reranker.fiser_candidates:LenientFiserCandidates`)."""

    lenient_counts_as_parsed = True

    def __init__(self, k: int = 8, agent=None):
        from ...agents.registry import get
        super().__init__(k, agent if agent is not None else get("fiser-lenient"))


class V4LenientCandidates(LenientFiserCandidates):
    """`fiser-lenient`'s candidates with `parse_failed` meaning "the grammar failed", as the v4 weights were
    trained (what `fiser-rerank-lenient` reranks)."""

    lenient_counts_as_parsed = False
