"""Many episodes: in order, in parallel, byte-identical whatever the number of processes.

Episode `index` depends only on ``(seed, index)`` (see pipeline.py). With a level filter the run walks the
indices in order and keeps the first `n` episodes of those levels, so the kept set does not depend on how the
indices were spread over processes either. An index that gives no episode (`pipeline.NoEpisode`: a goal whose
tries all fail or whose search budget runs out) is left out and the walk goes on to the next ones.
"""
from __future__ import annotations

import json
import multiprocessing as mp
import os
from pathlib import Path
from typing import Callable, Iterable, Iterator

from .kinds import DEFAULT_KINDS
from .pipeline import Generator, NoEpisode, file_name, generate_episode

_WORKER: dict = {}


def _init(domain_dir, goals, seed, quirks=True, order_key=None, kinds=None):
    _WORKER["gen"] = Generator.load(domain_dir, goals, quirks, order_key, kinds)
    _WORKER["seed"] = seed


def _one(index: int) -> tuple[int, dict | NoEpisode]:
    try:
        return index, generate_episode(_WORKER["gen"], _WORKER["seed"], index)
    except NoEpisode as e:  # left out; the run goes on (returned, not raised: it crosses process boundaries)
        return index, e


def dumps(episode: dict) -> str:
    """The file text of an episode (deterministic: dicts keep their construction order)."""
    return json.dumps(episode)


def _walk(domain_dir, n: int, seed: int, goals, levels, jobs: int, quirks: bool, order_key,
          max_index: int | None, have: Callable[[int], bool] | None,
          kinds=None, failures: list | None = None) -> Iterator[tuple[int, dict | None]]:
    """(index, episode) for the first `n` kept episodes in index order; ``(index, None)`` for an index that
    `have` says is already kept (on disk: `generate_to` with resume), which is not generated again."""
    goals = tuple(goals) if goals else None
    levels = set(levels) if levels else None
    domain = str(domain_dir) if domain_dir is not None else None
    limit = max_index if max_index is not None else 200 * n + 1000
    kept = 0
    jobs = max(1, int(jobs))
    batch = n if levels is None else max(16, 8 * jobs)
    pool = None
    if jobs > 1:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        pool = ctx.Pool(jobs, initializer=_init, initargs=(domain, goals, seed, quirks, order_key, kinds))
    else:
        _init(domain, goals, seed, quirks, order_key, kinds)
    try:
        start = 0
        while kept < n and start < limit:
            idx = list(range(start, min(start + batch, limit)))
            start += len(idx)
            todo = [i for i in idx if have is None or not have(i)]
            results = pool.imap(_one, todo, chunksize=1) if pool else map(_one, todo)  # in order, as made
            for i in idx:
                if kept >= n:
                    break
                ep = None if have is not None and have(i) else next(results)[1]
                if isinstance(ep, NoEpisode):  # no episode for this index: left out, the walk goes on
                    if failures is not None:
                        failures.append(ep)
                    continue
                if ep is None:  # already on disk, and kept when it was written
                    kept += 1
                    yield i, None
                elif levels is None or ep["level"] in levels:
                    kept += 1
                    yield i, ep
    finally:
        if pool:
            pool.close()
            pool.join()
    if kept < n:
        what = f" of levels {sorted(levels)}" if levels else ""
        raise RuntimeError(f"only {kept} of {n} episodes{what} in the first {limit} indices")


def generate(domain_dir, n: int, seed: int, goals: Iterable[int] | None = None,
             levels: Iterable[int] | None = None, jobs: int = 1,
             progress: Callable[[int, int], None] | None = None, max_index: int | None = None,
             quirks: bool = True, order_key: int | None = None, kinds: Iterable[str] | None = None,
             failures: list | None = None) -> list[dict]:
    """`n` episodes (of the given levels, if any), in index order. `quirks=False`: the plain relaxed cost instead
    of the benchmark's heuristic quirks (relaxed.py). `order_key`: the quirks' location order fixed for the whole
    run (as in one process of the benchmark's generator) instead of drawn per episode. `kinds`: the instruction
    kinds (default bring_me); the run cycles through every (kind, goal) pair."""
    kinds = tuple(kinds) if kinds else None
    kept: list[dict] = []
    for _, ep in _walk(domain_dir, n, seed, goals, levels, jobs, quirks, order_key, max_index, None, kinds,
                       failures):
        kept.append(ep)
        if progress:
            progress(len(kept), n)
    return kept


MANIFEST = ".generate-settings"  # in the output folder (JSON; not *.json, which eval reads): the run's settings


def generate_to(domain_dir, n: int, seed: int, out: str | os.PathLike, goals: Iterable[int] | None = None,
                levels: Iterable[int] | None = None, jobs: int = 1,
                progress: Callable[[int, int], None] | None = None, quirks: bool = True,
                order_key: int | None = None, resume: bool = False,
                kinds: Iterable[str] | None = None, failures: list | None = None) -> tuple[int, int]:
    """Generate into folder `out`, each episode written as it is made (to a temporary name, then renamed: a
    killed run leaves only whole files). Files are named by the episode's goal and task index (and level), and
    episode `index` depends only on ``(seed, index)``; so with `resume`, an index whose file is already there is
    not made again and the folder ends as an uninterrupted run's. The run's settings are kept in `MANIFEST`;
    resuming with other settings is a ValueError. Returns (episodes written now, episodes already there)."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    settings = {"domain": Path(domain_dir).name if domain_dir is not None else None, "seed": seed,
                "goals": sorted(goals) if goals else None, "levels": sorted(levels) if levels else None,
                "quirks": quirks, "order_key": order_key}
    kinds = tuple(kinds) if kinds else None
    if kinds and kinds != DEFAULT_KINDS:  # only then: a folder of a run before kinds existed resumes as it was
        settings["kinds"] = list(kinds)
    manifest = out / MANIFEST
    if resume and manifest.exists():
        old = json.loads(manifest.read_text())
        diff = sorted(k for k in settings if old.get(k) != settings[k])
        if diff:
            raise ValueError(f"{out}: made with other settings ({', '.join(f'{k}={old.get(k)!r}' for k in diff)}); "
                             "resume with the same ones, or use another folder")
    manifest.write_text(json.dumps(settings) + "\n")
    gen = Generator.load(domain_dir, tuple(goals) if goals else None, kinds=kinds)
    on_disk: set[tuple[str, int, int]] = set()
    if resume:
        for p in out.glob("task-*.json"):
            parts = p.stem.split("-")
            if len(parts) >= 4 and parts[-3].isdigit() and parts[-2].isdigit():
                on_disk.add((parts[-4], int(parts[-3]), int(parts[-2])))
        for p in out.glob("*.json.part"):  # a file a killed run was writing: made again
            p.unlink()
    have = (lambda i: gen.kind_slot(i) in on_disk) if resume else None
    written = skipped = 0
    for _, ep in _walk(domain_dir, n, seed, goals, levels, jobs, quirks, order_key, None, have, kinds, failures):
        if ep is None:
            skipped += 1
        else:
            path = out / file_name(ep)
            tmp = path.with_name(path.name + ".part")
            tmp.write_text(dumps(ep))
            os.replace(tmp, path)
            written += 1
        if progress:
            progress(written + skipped, n)
    return written, skipped


def write(episodes: Iterable[dict], out: str | os.PathLike) -> list[Path]:
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ep in episodes:
        p = out / file_name(ep)
        p.write_text(dumps(ep))
        paths.append(p)
    return paths
