"""benchmarks/gate_split.py: the pre-committed split-half test of a level-4 gate, on hand-made caches."""
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))

import gate_split  # noqa: E402


def _row(ep, level, variant, reranker_right: bool):
    """Two candidates; fiser picks candidate 0. On level 4 fiser is unsure (E = 0.3) and wrong, and the reranker
    prefers candidate 1 by a wide margin: right (candidate 1 succeeds) or wrong (neither does)."""
    unsure = level == 4
    return {"episode": ep, "level": level, "variant": variant, "names": ["a#0", "b#0"],
            "probs": [0.1, 0.9] if unsure else [0.9, 0.1],
            "success": [False, reranker_right] if unsure else [True, False],
            "fiser_success": not unsure,
            "confidence": {"listener_prob": 0.5 if unsure else 0.99, "listener_ratio": 1.0, "parse_failed": False,
                           "expected_success": 0.3 if unsure else 0.95, "expected_gap": 0.01 if unsure else 0.9,
                           "goal_top": 0.5, "goal_entropy": 1.0}}


def _cache(tmp_path, reranker_right):
    rows = [_row(f"e{i}.json", i % 4 + 1, v, reranker_right) for i in range(80) for v in ("clean", "para")]
    assert {gate_split.half(r) for r in rows if r["level"] == 4} == {0, 1}  # level 4 on both sides
    f = tmp_path / "cache.jsonl"
    f.write_text("".join(json.dumps(r) + "\n" for r in rows))
    return f


def test_a_gate_that_helps_level_4_on_both_halves_passes(tmp_path, capsys):
    assert gate_split.main([str(_cache(tmp_path, True))]) == 0
    assert "rule met: True" in capsys.readouterr().out


def test_a_reranker_that_is_wrong_where_fiser_is_unsure_fails(tmp_path, capsys):
    assert gate_split.main([str(_cache(tmp_path, False))]) == 1
    assert "rule met: False" in capsys.readouterr().out
