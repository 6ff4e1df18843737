"""Fidelity of the project's generator per instruction kind against the benchmark's own episodes of every kind
(../shared/data/hmt-full-dev, spec section 10): for each kind, PER episodes on every goal the reference has for
that kind, then goal-stratified permutation tests of the level mix and of mean log(1 + |A(g)|), |A(m)|, |A(u)|
(generation/fidelity.py kind_fidelity).

    python3 benchmarks/generator_fidelity.py [--kinds bring_me,move_to,change_state] [--per 8] [--seed 31]
                                             [--reference ../shared/data/hmt-full-dev[,MORE_REAL_EPISODES]]
                                             [--save DIR] [--generated DIR]

With --generated, the episodes of that folder (e.g. a whole `generate --kinds all --goals all` run) are tested
instead of generating PER per goal (each kind on the goals the reference has for it).

Slow (minutes: the goals outside v2 plan the human with STRIPS and FF); tests/test_generation_fidelity_kinds.py
runs a fast subset.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.generation.fidelity import kind_fidelity, kind_table, load_folder  # noqa: E402
from symbolic_fiser.generation.run import generate, write  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--kinds", default="bring_me,move_to,change_state")
    ap.add_argument("--per", type=int, default=8, help="episodes per goal")
    ap.add_argument("--seed", type=int, default=31)
    ap.add_argument("--reference", default=str(ROOT.parent / "shared" / "data" / "hmt-full-dev"),
                    help="folders of the benchmark's own episodes, comma-separated (e.g. hmt-full-dev and more made "
                         "with the benchmark's generator)")
    ap.add_argument("--save", default=None, help="also write the generated episodes to this folder")
    ap.add_argument("--perms", type=int, default=1000)
    ap.add_argument("--generated", default=None, help="test this folder of generated episodes instead of generating")
    args = ap.parse_args(argv)
    ref = [e for folder in args.reference.split(",") if folder for e in load_folder(folder)]
    for kind in args.kinds.split(","):
        goals = sorted({e["goal_idx"] for e in ref if e["_meaning"][0] == kind})
        if args.generated:
            gen = [e for e in load_folder(args.generated) if e["_meaning"][0] == kind and e["goal_idx"] in goals]
            print(f"{kind}: {len(gen)} episodes of {args.generated} on the reference's {len(goals)} goals")
            tests, info = kind_fidelity(gen, ref, kind, n_perm=args.perms)
            print(kind_table(tests, info))
            continue
        t = time.perf_counter()
        gen = []
        for g in goals:
            gen += generate(None, args.per, args.seed, goals=[g], kinds=[kind])
        dt = time.perf_counter() - t
        print(f"{kind}: {len(gen)} episodes on {len(goals)} goals in {dt:.0f} s ({dt / max(len(gen), 1):.2f} s each)")
        if args.save:
            write(gen, args.save)
        tests, info = kind_fidelity(gen, ref, kind, n_perm=args.perms)
        print(kind_table(tests, info))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
