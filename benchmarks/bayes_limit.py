"""Plan recognition at the Bayes limit: agents side by side by level, and the exact replay's Monte Carlo error.

    python3 benchmarks/bayes_limit.py table fiser=F.jsonl bayes-oracle=B.jsonl ...   # eval --out files
    python3 benchmarks/bayes_limit.py mc DIR [--limit N] [--seeds 0,1]               # reads the truth
    python3 benchmarks/bayes_limit.py gap OLD.jsonl NEW.jsonl LIMIT.jsonl [--levels 2,4]

`table`: per level and agent, success within the demo length, goal top-1 and QSVO accuracy (from the actions
alone) with 95 % Wilson intervals. `mc`: the exact-replay posterior (`inference.exact_replay`, as `bayes-oracle`
computes it) with independent seeds (tie keys and location orders): seconds per episode, the spread of
P(true goal) between seeds and how often the top goal agrees (a diagnostic: it reads the true goal). `gap`: how
much of the gap between an old agent and the limit (`bayes-oracle`) a new agent closes, per level, on the
episodes all three files scored: successes, the gap limit − old and the part new − old closes, with the paired
counts and exact sign tests (old vs limit: is there a gap beyond noise; new vs old; new vs limit) and a paired
bootstrap 95 % interval for the closed fraction. Generated episodes only for any choice (never choose on
../shared).
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.agents.bayes_oracle import MAX_GOALS  # noqa: E402
from symbolic_fiser.agents.fiser import true_goal_index  # noqa: E402
from symbolic_fiser.episode import load_episode  # noqa: E402
from symbolic_fiser.inference import infer_goals  # noqa: E402
from symbolic_fiser.inference.exact_replay import ReplayConfig, exact_posterior  # noqa: E402

METRICS = ("success_at_demo", "goal_top1", "qsvo_accuracy")


def wilson(k: float, n: int, z: float = 1.96) -> tuple[float, float]:
    if n == 0:
        return (float("nan"), float("nan"))
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return c - h, c + h


def read(path: str) -> dict[str, dict]:
    out = {}
    with open(path) as f:
        for line in f:
            r = json.loads(line)
            out[r["episode"]] = r
    return out


def table(specs: list[str]) -> int:
    runs = []
    for s in specs:
        name, _, path = s.partition("=")
        runs.append((name, read(path)))
    common = sorted(set.intersection(*(set(r) for _, r in runs)))
    levels = sorted({runs[0][1][e]["level"] for e in common})
    print(f"{len(common)} episodes in every file")
    head = f"{'level':>5} {'n':>4} {'agent':<18}" + "".join(f" {m:>24}" for m in METRICS)
    print(head)
    print("-" * len(head))
    for lv in levels + ["all"]:
        eps = [e for e in common if lv == "all" or runs[0][1][e]["level"] == lv]
        for name, r in runs:
            cells = []
            for m in METRICS:
                vals = [r[e]["metrics"].get(m) for e in eps]
                vals = [v for v in vals if v is not None]
                if not vals:
                    cells.append(f"{'-':>24}")
                    continue
                k, n = float(sum(vals)), len(vals)
                lo, hi = wilson(k, n)
                cells.append(f" {100 * k / n:6.1f} [{100 * lo:5.1f}, {100 * hi:5.1f}] n={n:<4}")
            print(f"{lv:>5} {len(eps):>4} {name:<18}" + "".join(cells))
    return 0


def mc(folder: str, limit: int, seeds: list[int], orders: int, ties: int) -> int:
    files = sorted(Path(folder).glob("*.json"))
    step = max(1, len(files) // limit) if limit else 1
    files = files[::step][:limit] if limit else files
    secs = {s: [] for s in seeds}
    p_true = {s: [] for s in seeds}
    top = {s: [] for s in seeds}
    dropped, fallback = [], 0
    for f in files:
        ep = load_episode(f)
        post = infer_goals(ep.observation)
        ti = true_goal_index(post, ep.truth)
        for s in seeds:
            t0 = time.perf_counter()
            ex = exact_posterior(post, ReplayConfig(orders=orders, ties=ties, seed=s), MAX_GOALS)
            secs[s].append(time.perf_counter() - t0)
            p_true[s].append(float(ex.probs[ti]))
            top[s].append(int(np.argmax(ex.probs)))
            if s == seeds[0]:
                dropped.append(ex.dropped_mass)
                fallback += ex.fallback
    n = len(files)
    print(f"{n} episodes of {folder} (every {step}th), orders={orders}, ties={ties}, seeds {seeds}, "
          f"at most {MAX_GOALS} goals replayed")
    for s in seeds:
        t = np.array(secs[s])
        print(f"seed {s}: seconds per episode median {np.median(t):.2f}, mean {t.mean():.2f}, p95 "
              f"{np.quantile(t, 0.95):.2f}, max {t.max():.2f}; mean P(true goal) {np.mean(p_true[s]):.3f}")
    if len(seeds) > 1:
        a, b = np.array(p_true[seeds[0]]), np.array(p_true[seeds[1]])
        d = np.abs(a - b)
        agree = np.mean([x == y for x, y in zip(top[seeds[0]], top[seeds[1]])])
        print(f"between seeds {seeds[0]} and {seeds[1]}: |ΔP(true goal)| mean {d.mean():.4f}, median "
              f"{np.median(d):.4f}, p95 {np.quantile(d, 0.95):.4f}, max {d.max():.4f}; top goal the same in "
              f"{100 * agree:.1f} %")
    dr = np.array(dropped)
    print(f"fast-posterior mass on sound candidates not replayed (cap {MAX_GOALS}): mean {dr.mean():.4f}, "
          f"max {dr.max():.4f}, > 0 in {int((dr > 0).sum())} episodes; fallback to the fast posterior: {fallback}")
    return 0


def sign_p(a: int, b: int) -> float:
    """Exact two-sided sign test on a vs b discordant pairs."""
    n = a + b
    if n == 0:
        return 1.0
    k = min(a, b)
    tail = sum(math.comb(n, i) for i in range(k + 1)) / 2 ** n
    return min(1.0, 2 * tail)


def gap(old_path: str, new_path: str, limit_path: str, levels: list[int] | None, boot: int, seed: int) -> int:
    old, new, lim = read(old_path), read(new_path), read(limit_path)
    common = sorted(set(old) & set(new) & set(lim))
    have = sorted({old[e]["level"] for e in common})
    levels = [lv for lv in (levels or have) if lv in have]
    print(f"{len(common)} episodes in all three files; success within the demo length")
    head = (f"{'level':>5} {'n':>5} {'old':>6} {'new':>6} {'limit':>6} {'gap':>5} {'closed':>6} {'fraction':>9} "
            f"{'95% (bootstrap)':>16} {'old|lim':>9} {'p':>6} {'old|new':>9} {'p':>6} {'new|lim':>9} {'p':>6}")
    print(head)
    print("-" * len(head))
    rng = np.random.default_rng(seed)
    for lv in levels + ["all"]:
        eps = [e for e in common if (lv == "all" and old[e]["level"] in levels) or old[e]["level"] == lv]
        o = np.array([old[e]["metrics"]["success_at_demo"] for e in eps])
        w = np.array([new[e]["metrics"]["success_at_demo"] for e in eps])
        m = np.array([lim[e]["metrics"]["success_at_demo"] for e in eps])
        g, c = m.sum() - o.sum(), w.sum() - o.sum()
        frac = c / g if g else float("nan")
        lo = hi = float("nan")
        if g and boot:
            idx = rng.integers(0, len(eps), size=(boot, len(eps)))
            gb, cb = (m[idx] - o[idx]).sum(1), (w[idx] - o[idx]).sum(1)
            ok = gb > 0
            if ok.mean() > 0.5:
                fb = cb[ok] / gb[ok]
                lo, hi = np.quantile(fb, [0.025, 0.975])
        def pair(a, b):
            x, y = int(((a == 1) & (b == 0)).sum()), int(((a == 0) & (b == 1)).sum())
            return f"{x:>4}|{y:<4}", sign_p(x, y)
        ol, p1 = pair(o, m)
        on, p2 = pair(o, w)
        nl, p3 = pair(w, m)
        print(f"{lv:>5} {len(eps):>5} {100 * o.mean():6.2f} {100 * w.mean():6.2f} {100 * m.mean():6.2f} {int(g):>5} "
              f"{int(c):>6} {frac:9.2f} {'[' + f'{lo:.2f}, {hi:.2f}' + ']':>16} {ol:>9} {p1:6.3f} {on:>9} {p2:6.3f} "
              f"{nl:>9} {p3:6.3f}")
    print("gap = limit − old successes, closed = new − old; a|b = episodes only a / only b solves; p: exact sign test;"
          " the interval is over resampled episodes where the resampled gap is > 0 (blank if that is under half)")
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("table")
    t.add_argument("runs", nargs="+", help="NAME=eval --out file")
    m = sub.add_parser("mc")
    m.add_argument("dir")
    m.add_argument("--limit", type=int, default=60)
    m.add_argument("--seeds", default="0,1")
    m.add_argument("--orders", type=int, default=ReplayConfig.orders)
    m.add_argument("--ties", type=int, default=ReplayConfig.ties)
    gp = sub.add_parser("gap")
    gp.add_argument("old")
    gp.add_argument("new")
    gp.add_argument("limit")
    gp.add_argument("--levels", default=None, help="comma-separated levels (default: all in the files)")
    gp.add_argument("--bootstrap", type=int, default=2000)
    gp.add_argument("--seed", type=int, default=0)
    a = ap.parse_args(argv)
    if a.cmd == "table":
        return table(a.runs)
    if a.cmd == "gap":
        lv = [int(x) for x in a.levels.split(",")] if a.levels else None
        return gap(a.old, a.new, a.limit, lv, a.bootstrap, a.seed)
    return mc(a.dir, a.limit, [int(s) for s in a.seeds.split(",")], a.orders, a.ties)


if __name__ == "__main__":
    raise SystemExit(main())
