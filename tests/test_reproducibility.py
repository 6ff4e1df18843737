"""The same predictions on every machine (issue #12): byte-identical prediction files under every OpenBLAS kernel
this CPU runs, and decisions unchanged when every score the decisions read is moved by 1e-12."""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import ROOT, dev_files
from symbolic_fiser.demo import demo_episodes
from symbolic_fiser.evaluation.reproducibility import (CORE_TYPES, environment, predictions_in_subprocess,
                                                       usable_core_types)

AGENTS = ("fiser", "goal-oracle", "fiser-rerank")


def episodes() -> list:
    """The demo's 12 generated episodes, and dev's level-4 episodes when ../shared is there (among them
    task-bring_me-58-3-4, whose hand-over was decided by the last bits of a listener score before #12)."""
    return list(demo_episodes()) + [f for f in dev_files() if f.stem.endswith("-4")]


def test_predictions_identical_under_every_blas_kernel(tmp_path):
    kernels = usable_core_types(CORE_TYPES)
    if len(kernels) < 2:
        pytest.skip(f"only {len(kernels)} OpenBLAS kernel runs here: nothing to compare")
    paths = episodes()
    files = {t: predictions_in_subprocess(paths, AGENTS, tmp_path / t, environment(t), cwd=ROOT)
             for t in kernels}
    first = next(iter(kernels))
    for agent in AGENTS:
        ref = files[first][agent].read_bytes()
        assert ref.count(b"\n") == len(paths)
        for t in kernels:
            assert files[t][agent].read_bytes() == ref, f"{agent}: {t} ({kernels[t]}) differs from {first}"


# -- noise ------------------------------------------------------------------------------------------------------
NOISE = 1e-12


def _noisy(a, rng):
    if a is None:
        return None
    a = np.asarray(a, dtype=np.float64)
    return a + rng.uniform(-NOISE, NOISE, a.shape) * (a != 0)  # zeros stay zeros: noise moves values, not support


def _decisions(agent_name: str, files, monkeypatch=None, seed: int | None = None):
    from symbolic_fiser.agents import fiser as fiser_mod
    from symbolic_fiser.agents import registry
    from symbolic_fiser.episode import load_episode
    from symbolic_fiser.language.reranker.model import NumpyReranker

    if monkeypatch is not None:
        rng = np.random.default_rng(seed)
        listen, infer, probs = fiser_mod.listen_observation, fiser_mod.infer_goals, NumpyReranker.probabilities

        def noisy_listen(*a, **k):
            r = listen(*a, **k)
            return dataclasses.replace(r, prior=_noisy(r.prior, rng), literal=_noisy(r.literal, rng),
                                       pragmatic=_noisy(r.pragmatic, rng),
                                       meaning_weights=_noisy(r.meaning_weights, rng),
                                       goal_posterior=_noisy(r.goal_posterior, rng))

        def noisy_infer(*a, **k):
            post = infer(*a, **k)
            post.probs = _noisy(post.probs, rng)
            return post

        def noisy_probs(self, ex):
            return _noisy(probs(self, ex), rng)

        monkeypatch.setattr(fiser_mod, "listen_observation", noisy_listen)
        monkeypatch.setattr(fiser_mod, "infer_goals", noisy_infer)
        monkeypatch.setattr(NumpyReranker, "probabilities", noisy_probs)
    agent = registry.get(agent_name)
    out = []
    for f in files:
        ep = load_episode(f)
        d = agent.act(ep.observation, ep.truth if agent.privileged else None)
        out.append((f.name, d.target, tuple(d.actions)))
    return out


@pytest.mark.parametrize("agent", AGENTS)
def test_noise_of_1e_12_on_every_score_changes_no_decision(agent, monkeypatch):
    files = episodes()
    clean = _decisions(agent, files)
    assert any(t is not None for _, t, _ in clean)
    for seed in (1, 2):
        with monkeypatch.context() as m:
            assert _decisions(agent, files, m, seed) == clean, f"seed {seed}"


def test_noise_reaches_the_decision(monkeypatch):
    """The noise hook is live: noise far above the tolerance (1e-3 instead of 1e-12) does move decisions."""
    global NOISE
    files = episodes()
    clean = _decisions("fiser", files)
    old, NOISE = NOISE, 0.3
    try:
        with monkeypatch.context() as m:
            assert _decisions("fiser", files, m, 3) != clean
    finally:
        NOISE = old
