"""Grounded planning for every task kind: bring me X, put X into/onto D, change X's state.

Pyperplan-style, like planning/bfs.py (which keeps the v2 hand-over planner, byte for byte): a task is grounded
into a STRIPS `Task` (planning/strips.py) over a small abstract state, and a search function of `bfs.SEARCHES`
returns its shortest operator sequence.

**One job** is one (object, argument) pair of a task: the human holds X (bring_me), X rests directly in/on D
(move_to), or X has the states the verb asks for (change_state, from ``robot_actions.txt``: "clean" is neither
dusty nor stained). `plan_task(world, kind, pairs)` plans every job (and, for a job that needs a tool, every
tool: each knife for slicing, each valid cleaning tool for cleaning) and keeps the shortest plan; ties go to the
canonical key (ranking.order: object name, then argument, then tool name).

The grounding (the abstract state, the places, the operators) is planning/grounding.py; the job and
the plan are planning/jobs.py, the kinds the registry's (symbolic_fiser/kinds.py).
"""
from __future__ import annotations

from typing import Iterable, Sequence

from ..actions.robot import EXPERT_START, ROBOT_START
from ..kinds import Kind, kind_of
from ..ranking import order
from ..world import World
from .bfs import search
from .grounding import job_task, tools_for
from .jobs import Job, TaskPlan
from .robot_domain import RobotDomain

__all__ = ["Job", "TaskPlan", "expert_plan", "job_task", "pair_lengths", "pairs_of", "plan_job",
           "plan_task", "tools_for"]


def plan_job(world: World, job: Job, robot_at: str | None = ROBOT_START, holding: str | None = None,
             algorithm: str = "bfs", domain: RobotDomain | None = None) -> TaskPlan | None:
    """The shortest plan for one job (over its tools; ties: the first tool by name), or None."""
    best: TaskPlan | None = None
    for tool in tools_for(world, job, domain) or [None]:  # no tool: only a goal that already holds
        task = job_task(world, job, tool, robot_at, holding, domain)
        if task is None:
            continue
        ops = search(task, algorithm)
        if ops is not None and (best is None or len(ops) < len(best)):
            best = TaskPlan([op.name for op in ops], job.obj, job.argument, tool)
    return best


def plan_task(world: World, kind: Kind | str, pairs: Iterable[tuple[str, str | None]],
              robot_at: str | None = ROBOT_START, holding: str | None = None, algorithm: str = "bfs",
              domain: RobotDomain | None = None) -> TaskPlan | None:
    """The shortest plan for a task: of its candidate (object, argument) pairs, the one with the shortest plan
    (ties: the canonical key, object name then argument). None if no pair has a plan."""
    kind = kind_of(kind)
    plans = [p for pair in dict.fromkeys((o, a) for o, a in pairs)
             if (p := plan_job(world, Job(kind, pair[0], pair[1]), robot_at, holding, algorithm, domain)) is not None]
    if not plans:
        return None
    names = [f"{p.target}\t{p.argument or ''}" for p in plans]
    best = order([0.0] * len(plans), names, [len(p) for p in plans])[0]
    return plans[best]


def pair_lengths(world: World, kind: Kind | str, pairs: Iterable[tuple[str, str | None]],
                 robot_at: str | None = ROBOT_START, holding: str | None = None,
                 domain: RobotDomain | None = None) -> dict[tuple[str, str | None], int]:
    """Shortest plan length per (object, argument) pair; pairs with no plan are left out (the task-level
    counterpart of `bfs.plan_lengths`, one search per pair and tool)."""
    kind = kind_of(kind)
    out: dict[tuple[str, str | None], int] = {}
    for pair in dict.fromkeys((o, a) for o, a in pairs):
        p = plan_job(world, Job(kind, *pair), robot_at, holding, domain=domain)
        if p is not None:
            out[pair] = len(p)
    return out


def expert_plan(world: World, kind: Kind | str, obj: str, argument: str | None = None) -> TaskPlan | None:
    """The shortest plan for one pair from no location (where the benchmark's expert starts)."""
    return plan_job(world, Job(kind_of(kind), obj, argument), robot_at=EXPERT_START)


def pairs_of(truth) -> Sequence[tuple[str, str | None]]:
    """A ground truth's A(m) as (object, argument) pairs (v2 files: every meant object, no argument)."""
    return truth.meant_pairs or tuple((m, None) for m in truth.meant)
