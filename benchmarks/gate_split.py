"""A pre-committed test of whether some reranker gate makes fiser-rerank better than fiser on clean level 4.

    python3 benchmarks/gate_split.py cache.jsonl        # a gate_cache.py cache (with --paraphrase) of generated episodes

The cache's episodes are split by sha1(file name) into a selection half and a check half. On the selection half,
among the gates of `gate_sweep.py` whose clean success is at least fiser's on every level and whose paraphrased
success is within 0.5 points of the shipped gate's, the one with the best clean level 4 is chosen (ties: the
sweep's objective, then fewest overrides). It passes only if, on the check half, its clean level 4 beats fiser's,
its clean levels 1-3 are at least fiser's, and its paraphrased success is within 0.5 of the shipped gate's.
Generated episodes only (never ../shared). Exit code 0 when the chosen gate passes, 1 when it does not.
"""
from __future__ import annotations

import argparse
import hashlib
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import gate_sweep as gs  # noqa: E402

PARA_SLACK = 0.5  # points of paraphrased success a gate may give up against the shipped one


def half(row) -> int:
    return hashlib.sha1(row["episode"].encode()).digest()[-1] % 2


def pct(acc, variant, level) -> float:
    return 100.0 * gs.rate(acc, variant, level)


def line(name, acc, changed) -> str:
    clean = " / ".join(f"{pct(acc, 'clean', lv):.1f}" for lv in gs.LEVELS)
    return (f"{name:60s} clean {clean} | all {pct(acc, 'clean', 'all'):.2f} | para all "
            f"{pct(acc, 'para', 'all'):.2f} | overrides {changed}")


def choose(rows):
    """(fiser's figures, the shipped gate's result, the feasible gates best first) on `rows`."""
    base, results = gs.sweep(rows)
    shipped = next(r for r in results if r["shipped"])
    feasible = [r for r in results
                if all(r["acc"]["clean"][lv][0] >= base["clean"][lv][0] for lv in gs.LEVELS)
                and pct(r["acc"], "para", "all") >= pct(shipped["acc"], "para", "all") - PARA_SLACK]
    feasible.sort(key=lambda r: (-r["acc"]["clean"]["4"][0], -round(r["objective"], 9), r["changed"]))
    return base, shipped, feasible


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cache")
    a = ap.parse_args(argv)
    rows = [json.loads(x) for x in open(a.cache)]
    sel, chk = [r for r in rows if half(r) == 0], [r for r in rows if half(r) == 1]
    base, shipped, feasible = choose(sel)
    print(f"selection half: {base['clean']['all'][1]} episodes")
    print(line("fiser", base, 0))
    print(line("shipped: " + shipped["gate"], shipped["acc"], shipped["changed"]))
    for r in feasible[:5]:
        print(line(r["gate"], r["acc"], r["changed"]))
    print(f"{len(feasible)} feasible of {sum(1 for _ in gs.gates())}")
    if not feasible:
        print("no feasible gate: rule not met")
        return 1
    best = feasible[0]
    gate = gs.Gate(best["margin"], tuple(tuple(x) for x in best["below"]), best["parse_failed_unsure"])
    fiser, _ = gs.score(chk, None)
    chosen, changed = gs.score(chk, gate)
    ship, ship_changed = gs.score(chk, gs.SHIPPED)
    print(f"\ncheck half: {fiser['clean']['all'][1]} episodes")
    print(line("fiser", fiser, 0))
    print(line("shipped", ship, ship_changed))
    print(line("chosen: " + best["gate"], chosen, changed))
    ok = (chosen["clean"]["4"][0] > fiser["clean"]["4"][0]
          and all(chosen["clean"][lv][0] >= fiser["clean"][lv][0] for lv in "123")
          and pct(chosen, "para", "all") >= pct(ship, "para", "all") - PARA_SLACK)
    print("rule met:", ok)
    for name, part in (("selection", sel), ("check", chk)):
        l4 = [r for r in part if r["variant"] == "clean" and r["level"] == 4]
        room = sum(not r["success"][0] and any(r["success"]) for r in l4 if r["names"])
        print(f"{name} half, clean level 4: {len(l4)} episodes; fiser fails but some candidate succeeds: {room}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
