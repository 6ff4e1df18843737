"""Episodes → `RerankExample`s, with a pluggable candidate function.

`examples_from_episodes(paths, candidate_fn)` loads each episode, asks ``candidate_fn(observation)`` for the
candidates (it sees only the public `Observation`), and labels them from the episode's A(m)
(``_objects_in_meaning``): the positives are the candidates in A(m). This is for the project's own generated
episodes (training data); never train on ../shared data.

`literal_candidates` is a PLACEHOLDER candidate function, built from the world and the sentence alone: the
movable objects whose description shares a content word with the sentence (most shared first), topped up with
objects of the types the human picked up; features are the generic ones (word overlap, handled type, touched)
and the breadth-first planner's plan length; the listener features keep their neutral values. The lead replaces it with the fiser agent's top candidates (listener probability,
P(useful), plan length from the real stages): see docs/reranker.md, "Wiring the fiser agent".
"""
from __future__ import annotations

import dataclasses
import os
import random
from pathlib import Path
from typing import Callable, Iterable, Sequence

from ...episode import Observation, load_episode
from ...planning.bfs import plan_lengths
from .data import Candidate, RerankExample, candidates_for, content_words, describe_object, handled

CandidateFn = Callable[[Observation], list[Candidate]]


def episode_files(paths: Iterable[str | os.PathLike]) -> list[Path]:
    """Files given, and every *.json in folders given (sorted); a missing path is an error naming it."""
    out: list[Path] = []
    for p in paths:
        p = Path(p)
        if p.is_dir():
            out.extend(sorted(p.glob("*.json")))
        elif p.is_file():
            out.append(p)
        else:
            raise FileNotFoundError(f"{p}: no such episode file or folder")
    return out


def literal_candidates(observation: Observation, max_candidates: int = 10) -> list[Candidate]:
    """PLACEHOLDER candidate function (see module doc): literal word overlap + the human's handled types."""
    world = observation.world
    cw = set(content_words(observation.sentence))
    types, touched = handled(observation)
    rows = []
    for o in world:
        if not o.movable or o.name == world.human_holding:
            continue
        overlap = len(cw & set(describe_object(world, o.name))) if cw else 0
        rows.append((overlap, o.type in types, o.name in touched, o.name))
    pool = sorted((r for r in rows if r[0] > 0), key=lambda r: (-r[0], not r[1], r[2], r[3]))
    if len(pool) < max_candidates:
        chosen = {r[3] for r in pool}
        pool += sorted((r for r in rows if r[1] and r[3] not in chosen), key=lambda r: (r[2], r[3]))
    pool = pool[:max_candidates]
    names = [r[3] for r in pool]
    literal = {r[3]: float(bool(cw) and r[0] == len(cw)) for r in pool}
    return candidates_for(observation, names, literal_match=literal, plan_length=plan_lengths(world, names))


def _episode_examples(path: Path, candidate_fn: CandidateFn, paraphrases: int, seed: int,
                      keep_unlabelled: bool) -> tuple[list[RerankExample], dict[str, int]]:
    from .paraphrase import paraphrase

    counts = {"episodes": 1, "examples": 0, "unlabelled": 0, "no_candidates": 0}
    out: list[RerankExample] = []
    ep = load_episode(path)
    meant = set(ep.truth.meant)
    obs = ep.observation
    variants = [obs]
    for k in range(paraphrases):
        rng = random.Random(f"{seed}:{path.name}:{k}")
        variants.append(dataclasses.replace(obs, sentence=paraphrase(obs.sentence, rng)))
    for o in variants:
        cands = candidate_fn(o)
        if not cands:
            counts["no_candidates"] += 1
            continue
        pos = tuple(i for i, c in enumerate(cands) if c.name in meant)
        if not pos:
            counts["unlabelled"] += 1
            if not keep_unlabelled:
                continue
        out.append(RerankExample(o.sentence, list(cands), pos[0] if pos else None, pos, episode=path.name,
                                 level=ep.truth.level))
        counts["examples"] += 1
    return out, counts


_worker: dict = {}


def _worker_init(candidate_fn, paraphrases, seed, keep_unlabelled):
    _worker.update(args=(candidate_fn, paraphrases, seed, keep_unlabelled))


def _worker_one(path):
    return _episode_examples(path, *_worker["args"])


def examples_from_episodes(paths: Iterable[str | os.PathLike], candidate_fn: CandidateFn = literal_candidates, *,
                           paraphrases: int = 0, seed: int = 0, keep_unlabelled: bool = False,
                           stats: dict | None = None, on_episode: Callable[[], None] | None = None,
                           jobs: int = 1) -> list[RerankExample]:
    """One example per episode (plus `paraphrases` more with paraphrased sentences, the candidates recomputed
    from the paraphrased observation). Label: the first candidate in A(m); positives: all candidates in A(m).
    Episodes where no candidate is in A(m) are dropped unless `keep_unlabelled` (then label None). `stats`, if
    given, receives counts: episodes, examples, unlabelled, no_candidates. `on_episode` is called after each
    episode (a progress bar's update). `jobs` > 1: that many forked worker processes, each with its own copy
    of `candidate_fn`; the examples come back in file order, the same as with one job."""
    counts = {"episodes": 0, "examples": 0, "unlabelled": 0, "no_candidates": 0}
    out: list[RerankExample] = []
    files = episode_files(paths)

    def take(result):
        exs, c = result
        out.extend(exs)
        for key, v in c.items():
            counts[key] += v
        if on_episode is not None:
            on_episode()

    if jobs > 1 and len(files) > 1:
        import multiprocessing as mp
        with mp.get_context("fork").Pool(jobs, initializer=_worker_init,
                                         initargs=(candidate_fn, paraphrases, seed, keep_unlabelled)) as pool:
            for result in pool.imap(_worker_one, files, chunksize=8):
                take(result)
    else:
        for path in files:
            take(_episode_examples(path, candidate_fn, paraphrases, seed, keep_unlabelled))
    if stats is not None:
        stats.update(counts)
    return out


def recall_at(examples: Sequence[RerankExample]) -> float:
    """Share of examples whose candidates contain a right one (the reranker's ceiling)."""
    return sum(1 for e in examples if e.positives) / len(examples) if examples else float("nan")
