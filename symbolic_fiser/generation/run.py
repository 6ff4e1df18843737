"""Many episodes: in order, in parallel, byte-identical whatever the number of processes.

Episode `index` depends only on ``(seed, index)`` (see pipeline.py). With a level filter the run walks the
indices in order and keeps the first `n` episodes of those levels, so the kept set does not depend on how the
indices were spread over processes either.
"""
from __future__ import annotations

import json
import multiprocessing as mp
import os
from pathlib import Path
from typing import Callable, Iterable, Iterator

from .pipeline import Generator, file_name, generate_episode

_WORKER: dict = {}


def _init(domain_dir, goals, seed, quirks=True, order_key=None):
    _WORKER["gen"] = Generator.load(domain_dir, goals, quirks, order_key)
    _WORKER["seed"] = seed


def _one(index: int) -> tuple[int, dict]:
    return index, generate_episode(_WORKER["gen"], _WORKER["seed"], index)


def dumps(episode: dict) -> str:
    """The file text of an episode (deterministic: dicts keep their construction order)."""
    return json.dumps(episode)


def _indices(start: int, batch: int) -> Iterator[list[int]]:
    while True:
        yield list(range(start, start + batch))
        start += batch


def generate(domain_dir, n: int, seed: int, goals: Iterable[int] | None = None,
             levels: Iterable[int] | None = None, jobs: int = 1,
             progress: Callable[[int, int], None] | None = None, max_index: int | None = None,
             quirks: bool = True, order_key: int | None = None) -> list[dict]:
    """`n` episodes (of the given levels, if any), in index order. `quirks=False`: the plain relaxed cost instead
    of the benchmark's heuristic quirks (relaxed.py). `order_key`: the quirks' location order fixed for the whole
    run (as in one process of the benchmark's generator) instead of drawn per episode."""
    goals = tuple(goals) if goals else None
    levels = set(levels) if levels else None
    domain = str(domain_dir) if domain_dir is not None else None
    limit = max_index if max_index is not None else (n if levels is None else 200 * n + 1000)
    kept: list[dict] = []
    jobs = max(1, int(jobs))
    batch = n if levels is None else max(16, 8 * jobs)
    pool = None
    if jobs > 1:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        pool = ctx.Pool(jobs, initializer=_init, initargs=(domain, goals, seed, quirks, order_key))
    else:
        _init(domain, goals, seed, quirks, order_key)
    try:
        start = 0
        while len(kept) < n and start < limit:
            idx = list(range(start, min(start + batch, limit)))
            start += len(idx)
            results = pool.imap(_one, idx, chunksize=1) if pool else map(_one, idx)
            for _, ep in results:
                if len(kept) < n and (levels is None or ep["level"] in levels):
                    kept.append(ep)
                    if progress:
                        progress(len(kept), n)
    finally:
        if pool:
            pool.close()
            pool.join()
    if len(kept) < n:
        raise RuntimeError(f"only {len(kept)} of {n} episodes of levels {sorted(levels or [])} "
                           f"in the first {limit} indices")
    return kept


def write(episodes: Iterable[dict], out: str | os.PathLike) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ep in episodes:
        p = out / file_name(ep)
        p.write_text(dumps(ep))
        paths.append(p)
    return paths
