"""The generated demo set: a few episodes per level, made by the project's own generator, shipped in the package
(``symbolic_fiser/demo/generated/``) as the demo's embedded default-to-be.

    python3 -m symbolic_fiser.generation.demo_set [--out DIR]

rebuilds it (byte-identical: fixed seed, deterministic generator). To make it the `demo` command's default,
point ``symbolic_fiser.demo.EPISODES_DIR`` at this folder.
"""
from __future__ import annotations

import argparse
from pathlib import Path

from .run import generate, write

DEMO_DIR = Path(__file__).resolve().parent.parent / "demo" / "generated"
SEED = 2026
PER_LEVEL = 3


def build(out: str | Path = DEMO_DIR, seed: int = SEED, per_level: int = PER_LEVEL) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    for old in out.glob("task-*.json"):
        old.unlink()
    paths = []
    for level in (1, 2, 3, 4):
        paths += write(generate(None, per_level, seed, levels=[level]), out)
    return sorted(paths)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default=str(DEMO_DIR))
    args = ap.parse_args(argv)
    paths = build(args.out)
    print(f"wrote {len(paths)} episodes to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
