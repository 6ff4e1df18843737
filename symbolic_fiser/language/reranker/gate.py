"""How sure the symbolic side is of its own choice, read from its candidates and decision.

`SymbolicConfidence` gathers the signals a gate can read; `confidence(candidates, info)` builds it from the
candidate list (its first candidate is the symbolic choice) and, when there is one, the `fiser` agent's
``Decision.info`` (the expected-success table of its decision rule, the listener's goal posterior given the
sentence). Nothing here is learned: these are the numbers the symbolic stages already produce.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Mapping, Sequence

import numpy as np

from ...ranking import at_least, order
from .data import F_LISTENER_PROB, F_LISTENER_RATIO, F_PARSE_FAILED, Candidate, entropy, decision_features


@dataclass(frozen=True)
class SymbolicConfidence:
    """Signals of the symbolic side's certainty about its first candidate (None: not available)."""

    listener_prob: float  # the first candidate's pragmatic P(object in A(m) | sentence, actions)
    listener_ratio: float  # that / the largest listener probability among the candidates
    parse_failed: bool  # the sentence was not read (literal fall-back / uninformative reading)
    expected_success: float | None = None  # fiser's expected success E(o) of its choice (its decision rule)
    expected_gap: float | None = None  # E(choice) - E(best other object), 0 when it is the only one
    goal_top: float | None = None  # largest P(g | actions, sentence) among the listener's context goals
    goal_entropy: float | None = None  # entropy (nats) of that goal posterior

    def to_info(self) -> dict:
        return {k: (round(v, 4) if isinstance(v, float) else v) for k, v in asdict(self).items()}


def confidence(candidates: Sequence[Candidate], info: Mapping | None = None) -> SymbolicConfidence:
    """The confidence signals for `candidates[0]` (the symbolic choice); `info` is the symbolic agent's
    ``Decision.info`` (optional: the expected-success and goal signals are None without it)."""
    if not candidates:
        raise ValueError("confidence: no candidates")
    f = candidates[0].features
    exp = gap = top = ent = None
    info = info or {}
    # only fiser's expected-success rule reports values; its fall-back (`choose`) reports listener scores only
    first = candidates[0].name
    expected, context = decision_features(info, first)
    if first in expected:
        exp, gap = expected[first], context["expected_gap"]
    gp = (info.get("listener") or {}).get("goal_posterior")
    if gp:
        top = float(max(gp))
        ent = entropy([float(x) for x in gp])
    return SymbolicConfidence(listener_prob=float(f[F_LISTENER_PROB]), listener_ratio=float(f[F_LISTENER_RATIO]),
                              parse_failed=bool(f[F_PARSE_FAILED] > 0.5), expected_success=exp, expected_gap=gap,
                              goal_top=top, goal_entropy=ent)


#: The signals a `Gate` can threshold: the override is allowed only when the signal is *below* the threshold.
GATE_SIGNALS = ("listener_prob", "listener_ratio", "expected_success", "expected_gap", "goal_top")


@dataclass(frozen=True)
class Gate:
    """When the reranker may override the symbolic choice (candidate 0) with its own top candidate.

    It may when (1) its top candidate is not candidate 0 and beats it by more than `margin` in probability,
    and (2) the symbolic side is unsure: every threshold set in `below` (signal name → τ) has the signal
    < τ; a signal that is None (not reported) counts as unsure. With `parse_failed_unsure`, a sentence the
    parser could not read counts as unsure whatever the thresholds say. `below={}` is the margin alone."""

    margin: float
    below: tuple[tuple[str, float], ...] = ()
    parse_failed_unsure: bool = False

    def __post_init__(self):
        below = tuple(self.below.items()) if isinstance(self.below, Mapping) else tuple(self.below)
        for name, _ in below:
            if name not in GATE_SIGNALS:
                raise ValueError(f"gate: unknown signal {name!r}; known: {', '.join(GATE_SIGNALS)}")
        object.__setattr__(self, "below", tuple((str(n), float(t)) for n, t in below))

    def unsure(self, conf: SymbolicConfidence) -> tuple[bool, str]:
        """Whether the symbolic side counts as unsure, and why."""
        if self.parse_failed_unsure and conf.parse_failed:
            return True, "sentence not parsed"
        for name, tau in self.below:
            v = getattr(conf, name)
            if v is not None and at_least(v, tau):
                return False, f"symbolic side confident: {name} {v:.3f} >= {tau:g}"
        if not self.below:
            return True, "no confidence gate"
        return True, "symbolic side unsure: " + ", ".join(
            f"{n} {'n/a' if getattr(conf, n) is None else format(getattr(conf, n), '.3f')} < {t:g}"
            for n, t in self.below)

    def choose(self, probs: Sequence[float], conf: SymbolicConfidence) -> tuple[int, str]:
        """(index of the candidate to hand over, reason). `probs[0]` is the symbolic choice's probability."""
        best = order(probs, np.arange(len(probs)))[0]  # ranking.TOL; ties: the symbolic order
        if best == 0:
            return 0, "reranker agrees with the symbolic choice"
        lead = float(probs[best]) - float(probs[0])
        if at_least(self.margin, lead):  # the lead must exceed the margin by more than ranking.TOL
            return 0, f"reranker's lead {lead:.3f} <= margin {self.margin:g}"
        ok, why = self.unsure(conf)
        if not ok:
            return 0, why
        return best, f"override: lead {lead:.3f} > margin {self.margin:g}; {why}"
