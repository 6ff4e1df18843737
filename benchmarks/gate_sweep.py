"""Sweep reranker gates over a `gate_cache.py` cache of generated validation episodes.

    python3 benchmarks/gate_sweep.py cache.jsonl [--json out.json]
    python3 benchmarks/gate_sweep.py v4.jsonl v5.jsonl --names v4,v5 [--json out.json]   # compare models

With several caches (one per reranker weights file, made by gate_cache.py on the same episodes), each model's
gates are swept in turn and a summary compares each model's best feasible gate and the shipped gate
(`agent.DEFAULT_MARGIN`, `DEFAULT_BELOW`, `DEFAULT_PARSE_FAILED_UNSURE`); fiser's figures must agree between
the caches (same episodes, same fiser), or the comparison is refused.

Every gate (`language.reranker.gate.Gate`: a margin, optionally a threshold on one symbolic confidence signal,
optionally "a sentence that did not parse counts as unsure") is scored by success within the demo length,
clean and paraphrased, by level. Selection objective: the mean of clean and paraphrased success, among the gates
whose clean success is at least fiser's on every level 1-4 (fiser = always candidate 0). Ties: the gate that
overrides least often (clean + paraphrased). Run it on generated episodes only, never on ../shared.
"""
from __future__ import annotations

import argparse
import itertools
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from symbolic_fiser.language.reranker.agent import (DEFAULT_BELOW, DEFAULT_MARGIN,  # noqa: E402
                                                    DEFAULT_PARSE_FAILED_UNSURE)
from symbolic_fiser.language.reranker.gate import Gate, SymbolicConfidence  # noqa: E402

SHIPPED = Gate(DEFAULT_MARGIN, DEFAULT_BELOW, DEFAULT_PARSE_FAILED_UNSURE)

LEVELS = ("1", "2", "3", "4")
MARGINS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)
THRESHOLDS = {
    "listener_prob": (0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.99),
    "listener_ratio": (0.99, 1.0001),  # < 1: the first candidate is not the listener's own top object
    "expected_success": (0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95),
    "expected_gap": (0.05, 0.1, 0.2, 0.3, 0.5),
    "goal_top": (0.5, 0.7, 0.8, 0.9, 0.95, 0.99),
}


def gates():
    for m in MARGINS:
        yield Gate(m)
        yield Gate(m, parse_failed_unsure=True, below=(("listener_prob", 0.0),))  # parse failure only
        for sig, taus in THRESHOLDS.items():
            for tau, pf in itertools.product(taus, (False, True)):
                yield Gate(m, below=((sig, tau),), parse_failed_unsure=pf)


def label(g: Gate) -> str:
    parts = [f"margin {g.margin:g}"]
    if g.below == (("listener_prob", 0.0),) and g.parse_failed_unsure:
        return parts[0] + " + only if not parsed"
    parts += [f"{n} < {t:g}" for n, t in g.below]
    if g.parse_failed_unsure:
        parts.append("or not parsed")
    return " + ".join(parts)


def score(rows, g: Gate | None):
    """{variant: {level: (successes, n)}}, and the number of overrides; g None = fiser alone."""
    acc: dict = {}
    changed = 0
    for r in rows:
        if not r["names"]:
            ok = r["fiser_success"]
        elif g is None:
            ok = r["success"][0]
        else:
            conf = SymbolicConfidence(**r["confidence"])
            pick, _ = g.choose(r["probs"], conf)
            changed += pick != 0
            ok = r["success"][pick]
        for lv in (str(r["level"]), "all"):
            s, n = acc.setdefault(r["variant"], {}).setdefault(lv, (0, 0))
            acc[r["variant"]][lv] = (s + bool(ok), n + 1)
    return acc, changed


def rate(acc, variant, lv):
    s, n = acc[variant][lv]
    return s / n


def sweep(rows):
    """(fiser's figures, every gate's result sorted best first)."""
    base, _ = score(rows, None)
    results = []
    for g in gates():
        acc, ch = score(rows, g)
        ok = all(acc["clean"][lv][0] >= base["clean"][lv][0] for lv in LEVELS)
        obj = (rate(acc, "clean", "all") + rate(acc, "para", "all")) / 2
        results.append({"gate": label(g), "margin": g.margin, "below": g.below,
                        "parse_failed_unsure": g.parse_failed_unsure, "feasible": ok, "objective": obj,
                        "changed": ch, "acc": acc, "shipped": g == SHIPPED})
    results.sort(key=lambda r: (not r["feasible"], -round(r["objective"], 9), r["changed"]))
    return base, results


def line(name, acc, obj, ok, ch):
    c = " / ".join(f"{100 * rate(acc, 'clean', lv):.1f}" for lv in LEVELS)
    p = " / ".join(f"{100 * rate(acc, 'para', lv):.1f}" for lv in LEVELS)
    return (f"| {name} | {c} | {100 * rate(acc, 'clean', 'all'):.2f} | {p} | {100 * rate(acc, 'para', 'all'):.2f}"
            f" | {100 * obj:.2f} | {ok} | {ch} |")


HEADER = ("| gate | clean L1/L2/L3/L4 | clean all | para L1/L2/L3/L4 | para all | mean | clean ≥ fiser per level "
          "| overrides |\n|---|---|---|---|---|---|---|---|")


def report(rows, top, title=""):
    bad = [r["episode"] for r in rows if r["names"] and r["success"][0] != r["fiser_success"]]
    if bad:
        print(f"warning: {len(bad)} rows where candidate 0 does not reproduce fiser: {bad[:5]}", file=sys.stderr)
    base, results = sweep(rows)
    if title:
        print(f"\n## {title}\n")
    print(HEADER)
    bobj = (rate(base, "clean", "all") + rate(base, "para", "all")) / 2
    print(line("fiser alone", base, bobj, "—", 0))
    for r in results[:top]:
        print(line(r["gate"], r["acc"], r["objective"], "yes" if r["feasible"] else "no", r["changed"]))
    shipped = next(r for r in results if r["shipped"])
    print("\nshipped gate:")
    print(line(shipped["gate"], shipped["acc"], shipped["objective"], "yes" if shipped["feasible"] else "no",
               shipped["changed"]))
    margin_only = [r for r in results if not r["below"] and not r["parse_failed_unsure"]]
    print("\nmargin alone (no gate):")
    for r in sorted(margin_only, key=lambda r: r["margin"]):
        print(line(r["gate"], r["acc"], r["objective"], "yes" if r["feasible"] else "no", r["changed"]))
    print(f"\n{len(results)} gates, {sum(r['feasible'] for r in results)} feasible; chosen: {results[0]['gate']}")
    return base, results


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cache", nargs="+")
    ap.add_argument("--names", help="comma-separated model names, one per cache (default: the file names)")
    ap.add_argument("--json")
    ap.add_argument("--top", type=int, default=25, help="rows of the table to print (best first)")
    a = ap.parse_args()
    names = a.names.split(",") if a.names else [Path(c).stem for c in a.cache]
    if len(names) != len(a.cache):
        print(f"--names: {len(names)} names for {len(a.cache)} caches", file=sys.stderr)
        return 2
    out = {}
    for name, cache in zip(names, a.cache):
        rows = [json.loads(line) for line in open(cache)]
        base, results = report(rows, a.top, name if len(a.cache) > 1 else "")
        out[name] = {"cache": cache, "fiser": base, "gates": results}
    if len(a.cache) > 1:
        first = out[names[0]]["fiser"]
        if any(out[n]["fiser"] != first for n in names[1:]):
            print("refusing to compare: fiser's figures differ between the caches (not the same episodes or "
                  "not the same fiser)", file=sys.stderr)
            return 2
        print("\n## comparison: each model's best feasible gate and the shipped gate\n")
        print(HEADER.replace("| gate |", "| model: gate |", 1))
        for n in names:
            rs = out[n]["gates"]
            best = rs[0]
            shipped = next(r for r in rs if r["shipped"])
            for tag, r in (("best", best), ("shipped gate", shipped)):
                print(line(f"{n} {tag}: {r['gate']}", r["acc"], r["objective"], "yes" if r["feasible"] else "no",
                           r["changed"]))
    if a.json:
        Path(a.json).write_text(json.dumps(out if len(a.cache) > 1 else out[names[0]], indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
