import json

import pytest

from symbolic_fiser.cli import main
from symbolic_fiser.demo import embedded_episodes
from symbolic_fiser.evaluation.paired import PairedRow, compare, read_predictions, sign_test


def test_sign_test_exact_values():
    assert sign_test(0, 0) == 1.0
    assert sign_test(3, 3) == 1.0
    assert sign_test(5, 0) == pytest.approx(2 / 32)  # 2 * (1/2)^5
    assert sign_test(0, 5) == sign_test(5, 0)
    assert sign_test(1, 6) == pytest.approx(2 * (1 + 7) / 128)
    assert sign_test(10, 0) < 0.01 < sign_test(4, 0)
    assert sign_test(600, 600) == 1.0 and sign_test(1000, 1200) < 1e-4  # thousands of pairs: no overflow


def test_compare_counts_discordant_pairs_per_level():
    a = {"e1": ("4", True), "e2": ("4", False), "e3": ("4", True), "e4": ("2", True), "only-a": ("2", True)}
    b = {"e1": ("4", True), "e2": ("4", True), "e3": ("4", False), "e4": ("2", False), "only-b": ("1", False)}
    rows = {r.level: r for r in compare(a, b)}
    assert rows["4"] == PairedRow("4", 3, 2, 2, 1, 1)
    assert rows["2"] == PairedRow("2", 1, 1, 0, 1, 0)
    assert rows["1"].n == 0 and rows["3"].n == 0
    assert rows["all"] == PairedRow("all", 4, 3, 2, 2, 1)  # episodes in one file only are left out


def test_read_predictions_names_file_and_line_of_an_old_file(tmp_path):
    f = tmp_path / "old.jsonl"
    f.write_text(json.dumps({"episode": "x.json", "actions": [], "target": None, "level": 2}) + "\n")
    with pytest.raises(ValueError, match=r"old\.jsonl:1: no metric 'success_at_demo'"):
        read_predictions(f, "success_at_demo")


def test_compare_cli_on_two_agents(tmp_path, capsys):
    files = [str(p) for p in embedded_episodes()]
    oracle, rnd = tmp_path / "oracle.jsonl", tmp_path / "random.jsonl"
    assert main(["eval", *files, "--agent", "oracle", "--out", str(oracle)]) == 0
    assert main(["eval", *files, "--agent", "random", "--out", str(rnd)]) == 0
    row = json.loads(oracle.read_text().splitlines()[0])
    assert row["metrics"]["success_at_demo"] == 1.0 and row["level"] in (1, 2, 3, 4)
    capsys.readouterr()
    assert main(["compare", str(oracle), str(rnd), "--names", "oracle", "random"]) == 0
    out = capsys.readouterr().out
    all_row = [l.split() for l in out.splitlines() if l.split()[:1] == ["all"]][0]
    n = len(files)
    solved_by_random = round(float(all_row[3]) * n / 100)
    assert all_row[:3] == ["all", str(n), "100.0"]
    assert int(all_row[4]) == n - solved_by_random and int(all_row[5]) == 0
    assert main(["compare", str(oracle), str(tmp_path / "missing.jsonl")]) == 2
