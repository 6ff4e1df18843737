"""benchmarks/plan_recognition_misses.py's gap bound: the miss categories and the gap if misfits and pairs were won."""
import importlib.util
from pathlib import Path

import pytest

_path = Path(__file__).resolve().parent.parent / "benchmarks" / "plan_recognition_misses.py"
_spec = importlib.util.spec_from_file_location("plan_recognition_misses", _path)
misses = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(misses)


def _row(bucket, dlik=None, dprior=0.0):
    r = {"bucket": bucket}
    if dlik is not None:
        r.update(dlik=dlik, dprior=dprior)
    return r


def test_categories():
    assert misses.category(_row("right goal, wrong pair")) == "pair"
    assert misses.category(_row("wrong goal (top 5, same template): tie", 0.0)) == "tie"
    assert misses.category(_row("wrong goal (top 5, other template): prior", 0.01, 0.7)) == "tie"
    assert misses.category(_row("wrong goal (top 5, same template): end", 0.5)) == "flip"  # e^-0.5 = 0.61
    assert misses.category(_row("wrong goal (top 5, same template): end", 0.8)) == "misfit"  # e^-0.8 = 0.45
    assert misses.category(_row("wrong goal (top 5, same template): action", 0.3, 0.6)) == "misfit"


def _ep(name, kind, level, ok):
    return {"episode": name, "kind": kind, "level": level, "metrics": {"success_at_demo": float(ok)}}


def test_weighted_rate_counts_won_episodes_and_weights_levels():
    res = {e["episode"]: e for e in [_ep("a", "move_to", 2, 0), _ep("b", "move_to", 2, 1), _ep("c", "move_to", 3, 0)]}
    # level 2: 50 %, level 3: 0 %, weighted 438 / 170 over the levels the kind has
    assert misses._weighted(res, "move_to") == pytest.approx(50.0 * 438 / (438 + 170))
    assert misses._weighted(res, "move_to", frozenset({"a", "c"})) == pytest.approx(100.0)
