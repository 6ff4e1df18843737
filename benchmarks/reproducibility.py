"""Prediction files byte-identical under every BLAS kernel this CPU runs (and with numpy's own x86-64-v3 loops
off): `eval --out` for each agent in subprocesses, one per kernel, and the files compared.

    python3 benchmarks/reproducibility.py ../shared/data/hmt-v2-dev --agents fiser goal-oracle fiser-rerank

Prints, per agent, each configuration's kernel, success on all levels and the file's digest, and whether all
are identical; exits 1 if any differ.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symbolic_fiser.evaluation.reproducibility import (CORE_TYPES, digest, environment,  # noqa: E402
                                                       eval_in_subprocess, usable_core_types)


def success(path: Path) -> float:
    rows = [json.loads(l) for l in path.read_text().splitlines() if l.strip()]
    scored = [r for r in rows if r.get("level") is not None]
    return 100.0 * sum(r["metrics"]["success_at_demo"] for r in scored) / max(len(scored), 1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("paths", nargs="+")
    ap.add_argument("--agents", nargs="+", default=["fiser", "goal-oracle", "fiser-rerank"])
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--no-numpy-v2", action="store_true", help="skip the run with numpy's x86-64-v3 loops off")
    args = ap.parse_args(argv)
    kernels = usable_core_types(CORE_TYPES)
    configs = [(f"OPENBLAS_CORETYPE={t}", k, environment(t)) for t, k in kernels.items()]
    if not args.no_numpy_v2:
        configs.append(("NPY_DISABLE_CPU_FEATURES=X86_V3", "default", environment(None, "X86_V3")))
    print(f"core types tried: {', '.join(CORE_TYPES)}")
    print(f"usable here (one per kernel): {', '.join(f'{t} ({k})' for t, k in kernels.items())}")
    same_all = True
    with tempfile.TemporaryDirectory() as tmp:
        for agent in args.agents:
            digests = []
            print(f"\n{agent}")
            for label, kernel, env in configs:
                out = Path(tmp) / f"{agent}-{len(digests)}.jsonl"
                eval_in_subprocess(args.paths, agent, out, env, jobs=args.jobs)
                d = digest(out)
                digests.append(d)
                print(f"  {label:36s} kernel {kernel:12s} success {success(out):5.1f}  sha256 {d}")
            same = len(set(digests)) == 1
            same_all &= same
            print(f"  identical: {'yes' if same else 'NO'} ({len(digests)} runs)")
    return 0 if same_all else 1


if __name__ == "__main__":
    raise SystemExit(main())
