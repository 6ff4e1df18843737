"""Fidelity of generated episodes: the statistics of a folder side by side with a reference folder (the dev set).

Reads the episodes' analysis fields (level, goal, utterance, A(g), A(m), demo): this is an analysis tool, not an
agent. Statistics: level mix, goal mix, share of bare "that", human trajectory length, |A(g)|, |A(m)|, expert
demo length, scene size.
"""
from __future__ import annotations

import json
from collections import Counter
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
