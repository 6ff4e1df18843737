"""Decisions that never rest on the last bits of a float.

The same episode must give the same decision on every machine. Matrix products (numpy's BLAS picks a kernel by
CPU) and numpy's own SIMD loops sum in different orders on different CPUs, so a probability can come out as
0.5000000000000001 on one machine and 0.4999999999999999 on another. Wherever a ranking or a threshold decides
something (the hand-over choice, the listener's ranking and candidate lists, the posterior's top-k and context
cut, the listener's goal cap, the reranker's gate), values are compared through this module:

* **one tolerance**, `TOL` = 1e-9, absolute, on probability-scale values (in [0, 1]): values closer than that
  are equal. Floating-point noise here is about 1e-15; real differences that decide are far above 1e-9.
* **tie groups**, not rounding: `snap` sorts the values and starts a new group wherever the gap between two
  neighbours exceeds `TOL`; every member takes its group's largest value. Values that are equal up to noise
  always land in one group (rounding to a grid would split a tie that straddles a grid line).
* **one canonical key for exact ties**: after the snapped values (and any keys a caller adds, such as plan
  length), the name: an object's name, a goal's key. Never the raw float, never the position a sort happened
  to leave.
* **thresholds** compare with the same tolerance: `at_least(a, b)` is a ≥ b − TOL.

A value that is the leader of a group moves with noise, but the grouping does not (unless a gap between two
real values lies within noise of `TOL`, which the tests check does not happen on the benchmark's episodes).
"""
from __future__ import annotations

from typing import Sequence

import numpy as np

#: Two probability-scale values closer than this are equal for every decision.
TOL = 1e-9


def snap(values, tol: float = TOL) -> np.ndarray:
    """`values` (any shape) with each replaced by the largest value of its tie group: sorted, the values are
    cut into groups wherever two neighbours differ by more than `tol`. Noise below `tol` changes no group, so
    comparisons of snapped values (==, <, sort order) are the same on every machine."""
    v = np.asarray(values, dtype=np.float64)
    flat = v.ravel()
    if flat.size == 0:
        return v.copy()
    order = np.argsort(-flat, kind="stable")
    s = flat[order]
    new = np.empty(s.size, dtype=bool)
    new[0] = True
    new[1:] = (s[:-1] - s[1:]) > tol
    starts = np.flatnonzero(new)
    leader = s[starts][np.cumsum(new) - 1]
    out = np.empty_like(flat)
    out[order] = leader
    return out.reshape(v.shape)


def order(values, names: Sequence, *keys, descending: bool = True, tol: float = TOL) -> list[int]:
    """Indices of `values` from best to worst: by the snapped value (highest first with `descending`), then by
    each of `keys` (sequences aligned with `values`, ascending; negate a key to rank it highest first; float
    keys are snapped too), then by `names` (the canonical key for exact ties: strings, or integers such as a
    position in a list whose order is itself canonical)."""
    v = snap(values, tol)
    last = np.asarray(names)
    # np.lexsort sorts by its last column first: the least significant key (the name) goes first
    cols = [last if last.dtype.kind in "iu" else last.astype(str)]
    for k in reversed(keys):
        k = np.asarray(k)
        cols.append(snap(k, tol) if k.dtype.kind == "f" else k)
    cols.append(-v if descending else v)
    return np.lexsort(cols).tolist()


def at_least(a, b, tol: float = TOL):
    """a ≥ b up to `tol` (elementwise for arrays)."""
    return np.asarray(a, dtype=np.float64) >= np.asarray(b, dtype=np.float64) - tol


def same(a, b, tol: float = TOL) -> bool:
    """|a − b| ≤ `tol`."""
    return bool(abs(float(a) - float(b)) <= tol)
