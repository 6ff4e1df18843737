"""Per-episode metrics. A metric is a function ``f(episode, decision, outcome) -> dict[str, float | None]``
registered with ``@metric``; the evaluation loop calls every registered metric on every episode and averages each
key per level, skipping None (not applicable). Add a metric by adding a function here, or in a module
``symbolic_fiser/evaluation/<topic>_metrics.py`` (imported automatically); the loop stays as it is.
"""
from __future__ import annotations

from typing import Callable

MetricFn = Callable[..., dict]
METRICS: dict[str, MetricFn] = {}


def metric(fn: MetricFn | None = None, *, name: str | None = None):
    """Register a metric function (usable as ``@metric`` or ``@metric(name=...)``)."""

    def deco(f: MetricFn) -> MetricFn:
        METRICS[name or f.__name__] = f
        return f

    return deco(fn) if fn is not None else deco


def compute_all(episode, decision, outcome) -> tuple[dict[str, float | None], list[str]]:
    """Every registered metric on one episode: (values, errors). A failing metric gives None and an error."""
    values: dict[str, float | None] = {}
    errors: list[str] = []
    for mname, fn in METRICS.items():
        try:
            values.update(fn(episode, decision, outcome))
        except Exception as e:  # a metric's bug must not stop the run; it is reported in `failures`
            errors.append(f"metric {mname}: {type(e).__name__}: {e}")
    return values, errors


@metric
def success(episode, decision, outcome) -> dict[str, float | None]:
    """Did the human hold an object of A(m) within the demo length / within 40 steps."""
    return {"success_at_demo": float(outcome.success_at_demo), "success_at_40": float(outcome.success_at_40)}


def _import_metric_modules() -> None:
    """Import every ``*_metrics.py`` module of this package, so a module of metrics only has to exist."""
    import importlib
    import pkgutil
    from pathlib import Path

    package = __name__.rpartition(".")[0]
    for info in sorted(pkgutil.iter_modules([str(Path(__file__).resolve().parent)]), key=lambda m: m.name):
        if info.name.endswith("_metrics"):
            importlib.import_module(f"{package}.{info.name}")


_import_metric_modules()
