#!/usr/bin/env python3
"""Print the fidelity table of generated episodes against the dev set.

Usage: python3 scripts/compare_fidelity.py GENERATED_DIR [REFERENCE_DIR]
(REFERENCE_DIR defaults to ../shared/data/hmt-v2-dev). Same as `symbolic-fiser generate ... --compare DIR`.
"""
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from symbolic_fiser.generation.fidelity import compare_folders  # noqa: E402

if __name__ == "__main__":
    if len(sys.argv) < 2:
        print(__doc__)
        sys.exit(2)
    ref = sys.argv[2] if len(sys.argv) > 2 else ROOT.parent / "shared" / "data" / "hmt-v2-dev"
    print(compare_folders(sys.argv[1], ref))
