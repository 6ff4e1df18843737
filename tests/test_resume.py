"""Long runs that lose nothing (issue #12): `eval --out F --resume` after a killed run gives the same lines and the
same summary as one uninterrupted run; an incomplete last line is dropped and said so; `generate --resume` ends
with the same folder as one run."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT
from symbolic_fiser.cli import main
from symbolic_fiser.demo import demo_episodes
from symbolic_fiser.evaluation.predictions import PredictionWriter, PredictionsError, read_lines

CMD = [sys.executable, "-m", "symbolic_fiser"]


def _summary_without_timing(path: Path) -> dict:
    s = json.loads(path.read_text())
    s.pop("ms_per_episode")
    return s


def _kill_after_lines(cmd: list[str], out: Path, lines: int, timeout: float = 120.0) -> None:
    """Start `cmd`, SIGKILL it once `out` holds at least `lines` lines (it must still be running then)."""
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < timeout:
            if out.exists() and out.read_bytes().count(b"\n") >= lines:
                break
            if proc.poll() is not None:
                pytest.fail("the run ended before it could be killed")
            time.sleep(0.02)
        assert proc.poll() is None, "the run ended before it could be killed"
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()


def test_eval_killed_then_resumed_equals_one_run(tmp_path):
    files = [str(p) for p in demo_episodes()]
    one, part = tmp_path / "one.jsonl", tmp_path / "part.jsonl"
    assert main(["eval", *files, "--agent", "fiser", "--out", str(one), "--json", str(tmp_path / "one.json"),
                 "--no-progress"]) == 0
    _kill_after_lines(CMD + ["eval", *files, "--agent", "fiser", "--out", str(part), "--no-progress"], part, 3)
    done = part.read_bytes().count(b"\n")
    assert 3 <= done < len(files)
    with open(part, "ab") as fh:  # as if killed in the middle of writing a line
        fh.write(b'{"agent": "fiser", "episode": "task-bri')
    r = subprocess.run(CMD + ["eval", *files, "--agent", "fiser", "--out", str(part), "--resume", "--no-progress",
                              "--json", str(tmp_path / "part.json")], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "dropped an incomplete last line" in r.stderr
    assert f"{done} of {len(files)} episodes already in" in r.stderr
    assert part.read_bytes() == one.read_bytes()
    assert _summary_without_timing(tmp_path / "part.json") == _summary_without_timing(tmp_path / "one.json")


def test_resume_refuses_another_agents_file(tmp_path, capsys):
    f = [str(next(iter(demo_episodes())))]
    out = tmp_path / "p.jsonl"
    assert main(["eval", *f, "--agent", "random", "--out", str(out), "--no-progress"]) == 0
    before = out.read_bytes()
    assert main(["eval", *f, "--agent", "fiser", "--out", str(out), "--resume", "--no-progress"]) == 2
    assert "was run with agent 'random', not agent 'fiser'" in capsys.readouterr().err
    assert out.read_bytes() == before
    assert main(["eval", *f, "--agent", "random", "--resume", "--no-progress"]) == 2  # no --out


def test_read_lines_drops_only_an_incomplete_last_line(tmp_path):
    p = tmp_path / "p.jsonl"
    p.write_bytes(b'{"episode": "a"}\n{"episode": "b"}\n{"epis')
    got = read_lines(p)
    assert [r["episode"] for r in got.rows] == ["a", "b"] and got.good_bytes == 34 and "incomplete" in got.dropped
    p.write_bytes(b'{"episode": "a"}\nnot json\n{"episode": "b"}\n')
    with pytest.raises(PredictionsError, match=r"p.jsonl:2"):
        read_lines(p)
    p.write_bytes(b'{"episode": "a"}\n')
    assert read_lines(p).dropped is None


def test_writer_resume_cuts_the_partial_line(tmp_path):
    p = tmp_path / "p.jsonl"
    p.write_bytes(b'{"agent": "x", "episode": "a"}\n{"agent": "x", "epi')
    w = PredictionWriter(p, "x", resume=True)
    w.close()
    assert list(w.done) == ["a"] and w.dropped
    assert p.read_bytes() == b'{"agent": "x", "episode": "a"}\n'


def test_generate_killed_then_resumed_equals_one_run(tmp_path):
    args = ["generate", "domains/handmethat", "--n", "40", "--seed", "3", "--quiet"]
    one, part = tmp_path / "one", tmp_path / "part"
    r = subprocess.run(CMD + args + ["--out", str(one)], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    proc = subprocess.Popen(CMD + args + ["--out", str(part)], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 120 and len(list(part.glob("task-*.json"))) < 5:
        time.sleep(0.01)
    assert proc.poll() is None, "generate ended before it could be killed"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    made = len(list(part.glob("task-*.json")))
    assert 5 <= made < 40
    (part / "task-bring_me-99-0-2.json.part").write_text("{")  # a file being written when it was killed
    r = subprocess.run(CMD + args[:-1] + ["--out", str(part), "--resume"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert f"({made} already there)" in r.stdout
    names = sorted(p.name for p in one.iterdir())
    assert sorted(p.name for p in part.iterdir()) == names
    assert all((one / n).read_bytes() == (part / n).read_bytes() for n in names)
    r = subprocess.run(CMD + ["generate", "domains/handmethat", "--n", "40", "--seed", "4", "--out", str(part),
                              "--resume"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 1 and "other settings (seed=3)" in r.stderr
