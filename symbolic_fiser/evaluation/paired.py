"""Paired comparison of two agents on the same episodes: which episodes only one of them solves, and is the
difference more than chance (an exact two-sided sign test on those discordant episodes, McNemar's test)?

Success rates of two agents on a few dozen episodes (the benchmark's level 4) differ by an episode or two
often by chance alone; the discordant pairs say how much the data can tell. Reads two `eval --out` files.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from .loop import LEVELS, text_table


@dataclass(frozen=True)
class PairedRow:
    level: str
    n: int
    a: int  # episodes A solves
    b: int
    only_a: int
    only_b: int

    @property
    def p_value(self) -> float:
        return sign_test(self.only_a, self.only_b)


def sign_test(k: int, m: int) -> float:
    """Exact two-sided binomial test of k against m discordant pairs under p = 1/2 (1.0 when there are none)."""
    n = k + m
    if n == 0:
        return 1.0
    lo = min(k, m)
    tail = sum(math.comb(n, i) for i in range(lo + 1)) / (1 << n)  # exact integers: no overflow for large n
    return min(1.0, 2.0 * tail)


def read_predictions(path: str | Path, metric: str) -> dict[str, tuple[str, bool]]:
    """episode → (level, solved) from an `eval --out` file. Raises ValueError naming the file and line when a
    line lacks the level or the metric (files written before eval recorded them)."""
    out: dict[str, tuple[str, bool]] = {}
    with open(path) as fh:
        for i, line in enumerate(fh, 1):
            if not line.strip():
                continue
            row = json.loads(line)
            if row.get("level") is None:  # an episode that failed to load has no level: not scored
                continue
            value = row.get("metrics", {}).get(metric)
            if value is None:
                raise ValueError(f"{path}:{i}: no metric {metric!r} (re-run `eval --out` to record it)")
            out[row["episode"]] = (str(row["level"]), bool(value))
    return out


def compare(a: dict[str, tuple[str, bool]], b: dict[str, tuple[str, bool]]) -> list[PairedRow]:
    """One row per level and one for all, over the episodes both files scored."""
    common = sorted(set(a) & set(b))
    rows = []
    for level in (*LEVELS, "all"):
        eps = [e for e in common if level == "all" or a[e][0] == level]
        sa = [a[e][1] for e in eps]
        sb = [b[e][1] for e in eps]
        rows.append(PairedRow(level, len(eps), sum(sa), sum(sb),
                              sum(x and not y for x, y in zip(sa, sb)), sum(y and not x for x, y in zip(sa, sb))))
    return rows


def format_rows(rows: list[PairedRow], name_a: str = "A", name_b: str = "B") -> str:
    head = ["level", "n", name_a, name_b, f"only {name_a}", f"only {name_b}", "p (sign test)"]
    table = [head]
    for r in rows:
        pct = (lambda k: f"{100.0 * k / r.n:.1f}" if r.n else "-")
        table.append([r.level, str(r.n), pct(r.a), pct(r.b), str(r.only_a), str(r.only_b), f"{r.p_value:.3f}"])
    return text_table(table)
