"""The fallback reader's typo matcher (rapidfuzz's optimal-string-alignment distance) against a plain
dynamic-programming reference: the same corrections on synthetic typos of every domain word, and the time per
unknown word.

    python3 benchmarks/typo_matcher.py [--n 3000] [--seed 0]
"""
from __future__ import annotations

import argparse
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from symbolic_fiser.language import lenient as L  # noqa: E402


def osa(a: str, b: str) -> int:
    """Optimal-string-alignment distance, the textbook recurrence (a transposition counts 1)."""
    d = [[0] * (len(b) + 1) for _ in range(len(a) + 1)]
    for i in range(len(a) + 1):
        d[i][0] = i
    for j in range(len(b) + 1):
        d[0][j] = j
    for i in range(1, len(a) + 1):
        for j in range(1, len(b) + 1):
            d[i][j] = min(d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1]))
            if i > 1 and j > 1 and a[i - 1] == b[j - 2] and a[i - 2] == b[j - 1]:
                d[i][j] = min(d[i][j], d[i - 2][j - 2] + 1)
    return d[-1][-1]


def reference(word: str, targets) -> str | None:
    k = L._max_edits(word)
    if k == 0 or any(ch.isdigit() for ch in word):
        return None
    dist = {c: osa(word, c) for c in L._typo_candidates(targets)}
    best = min(dist.values())
    found = [c for c, v in dist.items() if v == best]
    return found[0] if best <= k and len(found) == 1 else None


def typos(words, n: int, rng: random.Random) -> list[str]:
    out = []
    abc = "abcdefghijklmnopqrstuvwxyz"
    for _ in range(n):
        w = list(rng.choice(words))
        i = rng.randrange(len(w))
        op = rng.randrange(4)
        if op == 0:
            w[i] = rng.choice(abc)
        elif op == 1 and len(w) > 1:
            del w[i]
        elif op == 2:
            w.insert(i, rng.choice(abc))
        elif i + 1 < len(w):
            w[i], w[i + 1] = w[i + 1], w[i]
        if rng.random() < 0.3:
            w[rng.randrange(len(w))] = rng.choice(abc)
        out.append("".join(w))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=3000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    targets = L._vocab().words
    words = typos(sorted(w for w in targets if "_" not in w), args.n, random.Random(args.seed))
    t0 = time.perf_counter()
    ref = [reference(w, targets) for w in words]
    t_ref = time.perf_counter() - t0
    t0 = time.perf_counter()
    got = [L._correct.__wrapped__(w, targets) for w in words]
    t_got = time.perf_counter() - t0
    same = sum(a == b for a, b in zip(ref, got))
    print(f"{args.n} synthetic typos: the same correction for {same} ({100 * same / args.n:.1f} %); "
          f"corrected {sum(g is not None for g in got)}")
    print(f"per unknown word: rapidfuzz {1e3 * t_got / args.n:.3f} ms, reference {1e3 * t_ref / args.n:.3f} ms")
    return 0 if same == args.n else 1


if __name__ == "__main__":
    raise SystemExit(main())
