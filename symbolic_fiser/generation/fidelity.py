"""Fidelity of generated episodes: the statistics of a folder side by side with a reference folder (the dev set).

Reads the episodes' analysis fields (level, goal, utterance, A(g), A(m), demo): this is an analysis tool, not an
agent. Statistics: level mix, goal mix, share of bare "that", human trajectory length, |A(g)|, |A(m)|, expert
demo length, scene size.
"""
from __future__ import annotations

import json
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def _episodes(folder):
    for p in sorted(Path(folder).glob("*.json")):
        with open(p) as fh:
            yield json.load(fh)


def folder_stats(folder) -> dict:
    levels, goals = Counter(), Counter()
    bare, traj, ag, am, demo, objs = [], [], [], [], [], []
    for ep in _episodes(folder):
        levels[ep["level"]] += 1
        goals[ep["goal_idx"]] += 1
        bare.append(ep["utterance"][1] == {})
        traj.append(len(ep["action_list"]))
        ag.append(len(ep["_useful_objects"]))
        am.append(len(ep["_objects_in_meaning"]))
        demo.append(len(ep["demo_actions"]))
        objs.append(len(ep["current_object_dict"]))
    n = len(traj)
    if n == 0:
        raise ValueError(f"{folder}: no episode files (*.json)")
    return {"n": n, "levels": levels, "goals": goals, "bare": float(np.mean(bare)),
            "traj": np.array(traj), "ag": np.array(ag), "am": np.array(am), "demo": np.array(demo),
            "objects": np.array(objs)}


def _row(name, a, b, fmt="{:.1f}"):
    return (name, fmt.format(a), fmt.format(b), fmt.format(a - b))


def compare(gen: dict, ref: dict, gen_name="generated", ref_name="dev") -> str:
    rows = [("episodes", str(gen["n"]), str(ref["n"]), "")]
    for lv in (1, 2, 3, 4):
        rows.append(_row(f"level {lv} %", 100 * gen["levels"][lv] / gen["n"], 100 * ref["levels"][lv] / ref["n"]))
    rows.append(_row('bare "that" %', 100 * gen["bare"], 100 * ref["bare"]))
    for key, name in (("traj", "human actions"), ("ag", "|A(g)|"), ("am", "|A(m)|"), ("demo", "demo length"),
                      ("objects", "objects per scene")):
        rows.append(_row(f"{name} mean", gen[key].mean(), ref[key].mean(), "{:.2f}"))
        rows.append(_row(f"{name} median", float(np.median(gen[key])), float(np.median(ref[key])), "{:.1f}"))
    for d in (4, 5, 6):
        rows.append(_row(f"demo = {d} %", 100 * np.mean(gen["demo"] == d), 100 * np.mean(ref["demo"] == d)))
    goals = sorted(set(gen["goals"]) | set(ref["goals"]))
    tv = 0.5 * sum(abs(gen["goals"][g] / gen["n"] - ref["goals"][g] / ref["n"]) for g in goals)
    rows.append(("goal mix: total variation %", f"{100 * tv:.1f}", "", ""))
    for g in goals:
        rows.append(_row(f"  goal {g} %", 100 * gen["goals"][g] / gen["n"], 100 * ref["goals"][g] / ref["n"]))
    head = ("statistic", gen_name, ref_name, "diff")
    widths = [max(len(r[i]) for r in rows + [head]) for i in range(4)]
    fmt = lambda r: "  ".join(c.ljust(widths[0]) if i == 0 else c.rjust(widths[i]) for i, c in enumerate(r))
    lines = [fmt(head), "  ".join("-" * w for w in widths)] + [fmt(r) for r in rows]
    return "\n".join(lines)


def compare_folders(generated, reference) -> str:
    return compare(folder_stats(generated), folder_stats(reference))


# -- per kind, with a test ----------------------------------------------------------------------------------------
def kind_of(ep: dict) -> str:
    return ep["_meaning"][0]


@dataclass(frozen=True)
class FidelityTest:
    """One statistic of a kind, generated against reference, with a stratified permutation p-value."""

    name: str
    generated: str  # the statistic's value on each side, as text (a level mix: percentages of levels 1-4)
    reference: str
    distance: float  # the test statistic: how far apart the two sides are
    p: float


def _log_mean(x: np.ndarray) -> float:
    return float(np.mean(np.log1p(x)))


def permutation_p(values: np.ndarray, is_ref: np.ndarray, strata: np.ndarray, stat, n_perm: int = 2000,
                  seed: int = 0) -> float:
    """P-value of ``stat(values[ref], values[gen])`` (larger = more different) under the null that, within each
    stratum (a goal), reference and generated episodes are exchangeable: the labels are permuted within the
    strata. The observed labelling counts as one permutation, so p >= 1 / (n_perm + 1)."""
    rng = np.random.default_rng(seed)
    values, is_ref, strata = np.asarray(values), np.asarray(is_ref, dtype=bool), np.asarray(strata)
    observed = stat(values[is_ref], values[~is_ref])
    groups = [np.flatnonzero(strata == s) for s in np.unique(strata)]
    labels = is_ref.copy()
    hits = 0
    for _ in range(n_perm):
        for g in groups:
            labels[g] = rng.permutation(is_ref[g])
        if stat(values[labels], values[~labels]) >= observed - 1e-12:
            hits += 1
    return (hits + 1) / (n_perm + 1)


def _level_tv(a: np.ndarray, b: np.ndarray) -> float:
    pa = np.bincount(a, minlength=5)[1:5] / max(len(a), 1)
    pb = np.bincount(b, minlength=5)[1:5] / max(len(b), 1)
    return float(0.5 * np.abs(pa - pb).sum())


def kind_fidelity(generated: list[dict], reference: list[dict], kind: str, n_perm: int = 2000,
                  seed: int = 0) -> tuple[list[FidelityTest], dict]:
    """Tests of `kind`'s episodes, generated against reference, on the goals both have: the level mix (total
    variation distance) and the mean log(1 + |A|) of A(g), A(m), A(u) (absolute difference), each with a
    goal-stratified permutation p-value. Returns the tests and what was compared (episodes and goals)."""
    gen = [e for e in generated if kind_of(e) == kind]
    ref = [e for e in reference if kind_of(e) == kind]
    goals = sorted({e["goal_idx"] for e in ref} & {e["goal_idx"] for e in gen})
    gen = [e for e in gen if e["goal_idx"] in goals]
    ref = [e for e in ref if e["goal_idx"] in goals]
    info = {"kind": kind, "goals": goals, "n_generated": len(gen), "n_reference": len(ref)}
    if not gen or not ref:
        return [], info
    eps = ref + gen
    is_ref = np.arange(len(eps)) < len(ref)
    strata = np.array([e["goal_idx"] for e in eps])
    out = []
    levels = np.array([e["level"] for e in eps])

    def mix(x):
        return "/".join(f"{100 * np.mean(x == lv):.0f}" for lv in (1, 2, 3, 4))

    out.append(FidelityTest("level mix % (1/2/3/4)", mix(levels[~is_ref]), mix(levels[is_ref]),
                            _level_tv(levels[is_ref], levels[~is_ref]),
                            permutation_p(levels, is_ref, strata, _level_tv, n_perm, seed)))

    def gap(a, b):
        return abs(_log_mean(a) - _log_mean(b))

    for key, name in (("_useful_objects", "|A(g)|"), ("_objects_in_meaning", "|A(m)|"),
                      ("_objects_in_utterance", "|A(u)|")):
        x = np.array([len(e[key]) for e in eps])
        out.append(FidelityTest(f"mean log(1+{name})", f"{_log_mean(x[~is_ref]):.3f}", f"{_log_mean(x[is_ref]):.3f}",
                                gap(x[is_ref], x[~is_ref]), permutation_p(x, is_ref, strata, gap, n_perm, seed)))
    return out, info


def kind_table(tests: list[FidelityTest], info: dict) -> str:
    lines = [f"{info['kind']}: {info['n_generated']} generated vs {info['n_reference']} reference episodes on "
             f"{len(info['goals'])} goals (permutation p within goals)"]
    for t in tests:
        lines.append(f"  {t.name:24s} generated {t.generated:>12s}  reference {t.reference:>12s}  "
                     f"distance {t.distance:.3f}  p = {t.p:.3f}")
    return "\n".join(lines)


def load_folder(folder) -> list[dict]:
    return list(_episodes(folder))


def compare_kinds(generated, reference, n_perm: int = 2000) -> str:
    """The per-kind tests (`kind_fidelity`) of two folders, for every kind both have."""
    gen, ref = load_folder(generated), load_folder(reference)
    kinds = [k for k in ("bring_me", "move_to", "change_state")
             if any(kind_of(e) == k for e in gen) and any(kind_of(e) == k for e in ref)]
    out = []
    for k in kinds:
        tests, info = kind_fidelity(gen, ref, k, n_perm)
        out.append(kind_table(tests, info) if tests else f"{k}: no goal in common")
    return "\n".join(out) if out else "no kind in common"
