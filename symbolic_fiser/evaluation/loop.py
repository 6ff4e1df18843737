"""The evaluation loop: episodes → agent → engine → metrics → per-level summary.

Each episode is loaded, given to the agent (the `Observation` only; privileged agents also get the `GroundTruth`),
and the agent's actions are replayed through the engine (`engine.replay`: the game's rules, stopping where the game
would) against the episode's task (`tasks.task_of`): success is the first step at which the task's goal holds,
within the demo length (the primary metric) and within 40 steps. A file that cannot be loaded is recorded in ``failures`` and the run goes on; an agent that
raises is recorded there too and its episode counts as not solved. With ``jobs > 1`` episodes are spread over
processes; results come back in input order, so the output does not depend on ``jobs``.
"""
from __future__ import annotations

import multiprocessing as mp
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Iterable, Sequence

import numpy as np

from .. import engine
from ..engine import Replay
from ..agents import registry
from ..agents.registry import Decision
from ..episode import Episode, EpisodeError, load_episode
from ..tasks import task_of
from . import metrics as metrics_mod
from .progress import Progress

STEP_LIMIT = 40
LEVELS = ("1", "2", "3", "4")


@dataclass
class Outcome:
    """What the agent's actions did in the engine."""

    demo_length: int
    steps_run: int  # actions executed (at most STEP_LIMIT; the run ends at the goal or at "stop", as the game)
    success_step: int | None  # 1-based step at which the task's goal first held
    wasted_steps: int  # unreadable or not applicable (also look, questions and the like)
    handed: list[str]  # what the robot gave the human and the human still holds at the end
    rollout: Replay | None = field(repr=False, default=None)  # every step (`engine.Step`) and the final state

    @property
    def success_at_demo(self) -> bool:
        return self.success_step is not None and self.success_step <= self.demo_length

    @property
    def success_at_40(self) -> bool:
        return self.success_step is not None and self.success_step <= STEP_LIMIT


@dataclass
class EpisodeRecord:
    episode: str  # file name
    level: int | None
    actions: list[str]
    target: str | None
    metrics: dict[str, float | None]
    ms: float | None  # None: read back from a predictions file (`predictions.record_from_line`)
    errors: list[str]
    decision_info: dict = field(default_factory=dict)
    dialogue: dict | None = None  # a game's turns (`game.Dialogue.to_dict`), for `eval --game`
    kind: str | None = None  # the task's kind (`tasks.Task.kind`), from the ground truth
    argument: str | None = None  # the agent's `Decision.argument`

    def prediction(self) -> dict:
        """The agent's output for this episode, with the scores eval gave it (`kind`, `level` and `metrics` come
        from the ground truth: they are for `compare` and analysis, never an agent's input)."""
        row = {"episode": self.episode, "actions": self.actions, "target": self.target}
        if self.argument is not None:
            row["argument"] = self.argument
        row.update({"kind": self.kind, "level": self.level, "metrics": self.metrics, "errors": self.errors})
        if self.dialogue is not None:
            row["dialogue"] = self.dialogue
        return row


def simulate(episode: Episode, actions: list[str], limit: int = STEP_LIMIT, rules: engine.Rules | None = None,
             task=None) -> Outcome:
    """Replay `actions` through the engine from the episode's start; the outcome of the episode's task."""
    rules = rules if rules is not None else engine.Rules(episode.observation.world)
    task = task if task is not None else task_of(episode.truth)
    run = engine.replay(rules, task, actions, limit=limit)
    return Outcome(demo_length=len(episode.truth.demo_actions), steps_run=len(run.steps),
                   success_step=run.success_step, wasted_steps=sum(not s.applied for s in run.steps),
                   handed=list(run.final.human), rollout=run)


def decide(agent, episode: Episode) -> Decision:
    truth = episode.truth if getattr(agent, "privileged", False) else None
    decision = agent.act(episode.observation, truth)
    if not isinstance(decision, Decision):
        raise TypeError(f"agent {agent.name!r} returned {type(decision).__name__}, not a Decision")
    return decision


def paraphrased(episode: Episode, seed: int) -> Episode:
    """The episode with its sentence paraphrased (other verbs, synonyms, word orders, small typos), the same for
    the same (seed, file name) whatever the order or process the episode is evaluated in."""
    import dataclasses
    import random

    from ..language.reranker.paraphrase import paraphrase
    rng = random.Random(f"{seed}:{Path(episode.path).name}")
    obs = dataclasses.replace(episode.observation, sentence=paraphrase(episode.observation.sentence, rng))
    return dataclasses.replace(episode, observation=obs)


def evaluate_episode(agent, path: str | Path, paraphrase_seed: int | None = None) -> EpisodeRecord:
    """Load, decide, simulate and score one episode file; errors are recorded, never raised. With
    `paraphrase_seed`, the agent hears a paraphrase of the sentence instead (see `paraphrased`)."""
    t0 = time.perf_counter()
    name = Path(path).name
    try:
        episode = load_episode(path)
    except EpisodeError as e:
        return EpisodeRecord(name, None, [], None, {}, (time.perf_counter() - t0) * 1000, [str(e)])
    if paraphrase_seed is not None:
        episode = paraphrased(episode, paraphrase_seed)
    errors: list[str] = []
    try:
        decision = decide(agent, episode)
    except Exception as e:  # the agent's failure is this episode's failure, not the run's
        errors.append(f"agent {getattr(agent, 'name', '?')}: {type(e).__name__}: {e}")
        decision = Decision([], None, {})
    outcome = simulate(episode, list(decision.actions))
    values, metric_errors = metrics_mod.compute_all(episode, decision, outcome)
    errors.extend(metric_errors)
    ms = (time.perf_counter() - t0) * 1000
    return EpisodeRecord(name, episode.truth.level, list(decision.actions), decision.target, values, ms, errors,
                         decision.info, kind=episode.truth.kind, argument=decision.argument)


def collect_paths(paths: Iterable[str | Path]) -> list[Path]:
    """Files as given, folders expanded to their *.json files (sorted). A missing path is an error."""
    out: list[Path] = []
    for p in map(Path, paths):
        if p.is_dir():
            out.extend(sorted(f for f in p.glob("*.json") if f.is_file()))
        elif p.exists():
            out.append(p)
        else:
            raise FileNotFoundError(f"no such file or folder: {p}")
    return out


# -- running many ------------------------------------------------------------------------------------------------
_worker_agent = None  # one agent per worker process, built by the pool initializer
_worker_paraphrase: int | None = None
_worker_episode_fn = None


def _init_worker(agent_name: str, paraphrase_seed: int | None = None, episode_fn=None,
                 goal_space: str | None = None) -> None:
    global _worker_agent, _worker_paraphrase, _worker_episode_fn
    _worker_agent = registry.get(agent_name, goal_space=goal_space)
    _worker_paraphrase = paraphrase_seed
    _worker_episode_fn = episode_fn


def _work(path: str) -> EpisodeRecord:
    if _worker_episode_fn is not None:
        return _worker_episode_fn(_worker_agent, path)
    return evaluate_episode(_worker_agent, path, _worker_paraphrase)


def run_eval(paths: Iterable[str | Path], agent_name: str, jobs: int = 1, limit: int | None = None,
             progress: bool | None = None, paraphrase_seed: int | None = None, skip: Iterable[str] = (),
             on_record: Callable[[EpisodeRecord], None] | None = None,
             episode_fn: Callable[..., EpisodeRecord] | None = None,
             goal_space: str | None = None) -> list[EpisodeRecord]:
    """Evaluate `agent_name` on the episode files of `paths` (the first `limit`), in input order, leaving out
    those whose file name is in `skip` (already done: `eval --resume`). `on_record` is called with each record
    as soon as it is ready, in input order (the predictions file is written that way, so a killed run keeps what
    it finished). `episode_fn(agent, path) -> EpisodeRecord` replaces the one-shot `evaluate_episode` (the game:
    `evaluation.game.GameEpisode`; picklable, for ``jobs > 1``). `goal_space`: the goal templates the agent
    recognises plans in (`agents.registry.get`; None: the agent's default, the whole benchmark's)."""
    files = collect_paths(paths)
    if limit is not None:
        files = files[:limit]
    skip = set(skip)
    files = [f for f in files if f.name not in skip]
    registry.entry(agent_name)  # fail early on an unknown agent
    bar = Progress(len(files), f"eval {agent_name}", enabled=progress)
    records: list[EpisodeRecord] = []

    def done(rec: EpisodeRecord) -> None:
        records.append(rec)
        if on_record is not None:
            on_record(rec)
        bar.update()

    if jobs <= 1 or len(files) < 2:
        agent = registry.get(agent_name, goal_space=goal_space)
        for f in files:
            done(episode_fn(agent, f) if episode_fn is not None else evaluate_episode(agent, f, paraphrase_seed))
    else:
        ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
        with ctx.Pool(jobs, initializer=_init_worker, initargs=(agent_name, paraphrase_seed, episode_fn, goal_space)) as pool:
            for rec in pool.imap(_work, [str(f) for f in files], chunksize=4):
                done(rec)
    bar.close()
    return records


# -- summary -----------------------------------------------------------------------------------------------------
def _mean(values: list) -> float | None:
    vals = [v for v in values if v is not None]
    return float(np.mean(vals)) if vals else None


def summarize(records: list[EpisodeRecord], agent_name: str, metrics: Sequence[str] | None = None) -> dict:
    """Per-level means of every metric (or of `metrics`, in that order: the game's), the same per task kind
    (``kinds.<kind>.levels.<level>``, "all" among the levels), timings and failures."""
    scored = [r for r in records if r.level is not None]
    if metrics is not None:
        keys = list(metrics)
    else:
        keys = list(dict.fromkeys(k for r in scored for k in r.metrics))
        for k in ("success_at_demo", "success_at_40"):
            if k not in keys:
                keys.insert(0, k)

    def block(rs: list[EpisodeRecord]) -> dict:
        out: dict = {"n": len(rs)}
        for k in keys:
            out[k] = _mean([r.metrics.get(k) for r in rs]) if rs else None
        return out

    def by_level(rs: list[EpisodeRecord]) -> dict:
        out = {lv: block([r for r in rs if str(r.level) == lv]) for lv in LEVELS}
        out["all"] = block(rs)
        return out

    levels = by_level(scored)
    kinds = {k: {"n": len(rs), "levels": by_level(rs)}
             for k, rs in _by_kind(r for r in scored if r.kind is not None).items()}
    timed = [r.ms for r in scored if r.ms is not None]  # records read back from a file have no timing
    ms = np.array(timed) if timed else np.array([0.0])
    failures = [{"episode": r.episode, "error": e} for r in records for e in r.errors]
    return {"agent": agent_name, "n": len(scored), "levels": levels, "kinds": kinds,
            "ms_per_episode": {"median": round(float(np.median(ms)), 3),
                               "p95": round(float(np.percentile(ms, 95)), 3), "timed": len(timed)},
            "failures": failures}


def _by_kind(records) -> dict[str, list[EpisodeRecord]]:
    """Records grouped by task kind, the kinds in the registry's order (`kinds.KIND_NAMES`), any other after
    them."""
    from ..kinds import KIND_NAMES
    groups: dict[str, list[EpisodeRecord]] = {}
    for r in records:
        groups.setdefault(r.kind, []).append(r)
    order = [k for k in KIND_NAMES if k in groups] + sorted(k for k in groups if k not in KIND_NAMES)
    return {k: groups[k] for k in order}


#: the columns of the per-kind table: the one-shot evaluation's, and the game's
KIND_COLUMNS = ("success_at_demo", "success_at_40", "object_accuracy", "argument_accuracy",
                "success", "score", "steps", "questions")


def kinds_table(summary: dict) -> str | None:
    """Success (and object / argument accuracy; a game's score, steps, questions) per task kind and level, or
    None when the run had fewer than two kinds (the overall table says it all)."""
    kinds = summary.get("kinds") or {}
    if len(kinds) < 2:
        return None
    present = {k for kb in kinds.values() for b in kb["levels"].values() for k in b}
    keys = [k for k in KIND_COLUMNS if k in present]
    rows = [["kind", "level", "n"] + keys]
    for kind, kb in kinds.items():
        for lv in (*LEVELS, "all"):
            b = kb["levels"][lv]
            if b["n"]:
                rows.append([kind, lv, str(b["n"])] + ["-" if b.get(k) is None else f"{b[k]:.3f}" for k in keys])
    return text_table(rows)


def text_table(rows: list[list[str]]) -> str:
    """Rows of cells (the first the header) as right-aligned columns, a dashed line under the header."""
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.rjust(w) for c, w in zip(r, widths)) for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def format_table(summary: dict) -> str:
    levels = summary["levels"]
    keys = [k for k in levels["all"] if k != "n"]
    head = ["level", "n"] + keys
    rows = [head]
    for lv in (*LEVELS, "all"):
        b = levels[lv]
        rows.append([lv, str(b["n"])] + ["-" if b[k] is None else f"{b[k]:.3f}" for k in keys])
    lines = text_table(rows).split("\n")
    per_kind = kinds_table(summary)
    if per_kind is not None:
        lines += ["", "by task kind:", per_kind]
    ms = summary["ms_per_episode"]
    timed = ms.get("timed", summary["n"])
    of = "" if timed == summary["n"] else f" (of the {timed} run now; the rest were resumed from the file)"
    lines.append(f"agent {summary['agent']}: {summary['n']} episodes, {ms['median']:.2f} ms median, "
                 f"{ms['p95']:.2f} ms p95 per episode{of}; {len(summary['failures'])} failure(s)")
    return "\n".join(lines)


def write_predictions(records: list[EpisodeRecord], path: str | Path, agent: str,
                      paraphrase_seed: int | None = None) -> None:
    """All of `records` as a predictions file (what `eval --out` writes as it goes; see predictions.py)."""
    from .predictions import PredictionWriter
    with PredictionWriter(path, agent, paraphrase_seed) as out:
        for r in records:
            out.write(r)
