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


def read_values(path: str | Path, metric: str) -> dict[str, tuple[str, float]]:
    """episode → (level, value of `metric`) from an `eval --out` file. Raises ValueError naming the file and line
    when a line lacks the level or the metric (files written before eval recorded them)."""
    out: dict[str, tuple[str, float]] = {}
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
            out[row["episode"]] = (str(row["level"]), float(value))
    return out


def read_predictions(path: str | Path, metric: str) -> dict[str, tuple[str, bool]]:
    """episode → (level, solved) from an `eval --out` file (a 0/1 metric)."""
    return {e: (lv, bool(v)) for e, (lv, v) in read_values(path, metric).items()}


def is_binary(*files: dict[str, tuple[str, float]]) -> bool:
    """Whether every value is 0 or 1 (a success metric: compared by McNemar's test on the discordant episodes)."""
    return all(v in (0.0, 1.0) for f in files for _, v in f.values())


@dataclass(frozen=True)
class ValueRow:
    """A metric with any values (the game's score), paired per episode: the means, how often each agent got the
    higher value, and the sign test on those episodes (ties left out)."""

    level: str
    n: int
    mean_a: float | None
    mean_b: float | None
    a_higher: int
    b_higher: int

    @property
    def p_value(self) -> float:
        return sign_test(self.a_higher, self.b_higher)


def _by_level(a: dict[str, tuple], b: dict[str, tuple]):
    """Per level, then for all, over the episodes both files scored (in name order): (level, a's values, b's)."""
    common = sorted(set(a) & set(b))
    for level in (*LEVELS, "all"):
        eps = [e for e in common if level == "all" or a[e][0] == level]
        yield level, [a[e][1] for e in eps], [b[e][1] for e in eps]


def compare_values(a: dict[str, tuple[str, float]], b: dict[str, tuple[str, float]]) -> list[ValueRow]:
    """One row per level and one for all, over the episodes both files scored: the paired sign test on the
    per-episode difference of the values."""
    return [ValueRow(level, len(va), sum(va) / len(va) if va else None, sum(vb) / len(vb) if vb else None,
                     sum(x > y for x, y in zip(va, vb)), sum(y > x for x, y in zip(va, vb)))
            for level, va, vb in _by_level(a, b)]


def format_value_rows(rows: list[ValueRow], name_a: str = "A", name_b: str = "B") -> str:
    head = ["level", "n", f"mean {name_a}", f"mean {name_b}", "difference", f"{name_a} higher",
            f"{name_b} higher", "p (sign test)"]
    table = [head]
    for r in rows:
        f = (lambda v: "-" if v is None else f"{v:.2f}")
        diff = None if r.mean_a is None else r.mean_a - r.mean_b
        table.append([r.level, str(r.n), f(r.mean_a), f(r.mean_b), "-" if diff is None else f"{diff:+.2f}",
                      str(r.a_higher), str(r.b_higher), f"{r.p_value:.3f}"])
    return text_table(table)


def compare(a: dict[str, tuple[str, bool]], b: dict[str, tuple[str, bool]]) -> list[PairedRow]:
    """One row per level and one for all, over the episodes both files scored."""
    return [PairedRow(level, len(sa), sum(sa), sum(sb),
                      sum(x and not y for x, y in zip(sa, sb)), sum(y and not x for x, y in zip(sa, sb)))
            for level, sa, sb in _by_level(a, b)]


def format_rows(rows: list[PairedRow], name_a: str = "A", name_b: str = "B") -> str:
    head = ["level", "n", name_a, name_b, f"only {name_a}", f"only {name_b}", "p (sign test)"]
    table = [head]
    for r in rows:
        pct = (lambda k: f"{100.0 * k / r.n:.1f}" if r.n else "-")
        table.append([r.level, str(r.n), pct(r.a), pct(r.b), str(r.only_a), str(r.only_b), f"{r.p_value:.3f}"])
    return text_table(table)
