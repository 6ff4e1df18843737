"""The predictions file of `eval --out F`: one JSON line per episode, written as each episode finishes, so a long
run that is killed keeps every episode it finished, and `eval --out F --resume` goes on from there.

* **Whole lines.** Each line goes out in one ``write`` of its bytes, newline included, on a file opened for
  appending, then is flushed and synced; a killed run leaves at most one partial line, the last. `read_lines`
  drops such a line (one that does not end in a newline or does not parse) and says so; `PredictionWriter`
  with ``resume=True`` cuts it off the file before it appends.
* **Resume.** The episodes already in F are skipped (matched by file name); the run, and so F, goes on in the
  input order. Lines for the same episodes are the same bytes whether a run was interrupted or not, so the
  resumed file equals an uninterrupted run's, and so does its summary (`record_from_line` gives the skipped
  episodes back to `summarize`; only timings are of this run's episodes alone).
* **One run per file.** Every line names its agent (and the paraphrase seed, if any); resuming F with another
  agent or seed is an error, not a silent mix.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path


class PredictionsError(ValueError):
    """A predictions file that cannot be resumed (another agent's, or not a predictions file)."""


@dataclass(frozen=True)
class ReadResult:
    rows: list[dict]
    good_bytes: int  # length of the file's prefix of whole, readable lines
    dropped: str | None  # what was dropped at the end, if anything (for the user)


def read_lines(path: str | Path) -> ReadResult:
    """The whole lines of a predictions file. A last line that is not whole (no newline, or not JSON) is
    dropped and reported; a bad line before the last is an error naming the file and the line."""
    data = Path(path).read_bytes()
    complete = data.split(b"\n")
    tail = complete.pop()  # what follows the last newline: b"" when the file ends with one
    rows: list[dict] = []
    pos = 0
    for i, raw in enumerate(complete, 1):
        if not raw.strip():
            pos += len(raw) + 1
            continue
        try:
            row = json.loads(raw)
        except ValueError:
            row = None
        if not isinstance(row, dict) or "episode" not in row:
            if i == len(complete) and not tail:
                return ReadResult(rows, pos, _dropped(path, raw))
            raise PredictionsError(f"{path}:{i}: not a predictions line")
        rows.append(row)
        pos += len(raw) + 1
    return ReadResult(rows, pos, _dropped(path, tail) if tail else None)


def _dropped(path, raw: bytes) -> str:
    return f"{path}: dropped an incomplete last line ({len(raw)} bytes: a run was stopped while writing it)"


class PredictionWriter:
    """Appends one whole line per record to `path` (truncated first unless `resume`). With `resume`, the
    episodes already there are in `done`, and an incomplete last line is cut off (`dropped` says so)."""

    def __init__(self, path: str | Path, agent: str, paraphrase_seed: int | None = None, resume: bool = False,
                 game: dict | None = None):
        self.path = Path(path)
        self.agent = agent
        self.paraphrase_seed = paraphrase_seed
        self.game = game  # eval --game: the game's settings ({"fully": ..., "steps": ...}), on every line
        self.done: dict[str, dict] = {}
        self.dropped: str | None = None
        if resume and self.path.exists():
            got = read_lines(self.path)
            for row in got.rows:
                self._check(row)
                self.done[row["episode"]] = row
            self.dropped = got.dropped
            if got.dropped:
                with open(self.path, "r+b") as fh:
                    fh.truncate(got.good_bytes)
        elif not resume or not self.path.exists():
            self.path.write_bytes(b"")
        self._fd = os.open(self.path, os.O_WRONLY | os.O_APPEND)

    def _check(self, row: dict) -> None:
        agent, seed, game = row.get("agent"), row.get("paraphrase"), row.get("game")
        if agent != self.agent or seed != self.paraphrase_seed or game != self.game:
            modes = game is not None or self.game is not None  # name the mode only where games are involved
            what = (f"agent {agent!r}" + (f", paraphrase seed {seed}" if seed is not None else "")
                    + ((f", game {game}" if game is not None else ", one-shot") if modes else ""))
            want = (f"agent {self.agent!r}" + (f", paraphrase seed {self.paraphrase_seed}"
                                               if self.paraphrase_seed is not None else "")
                    + ((f", game {self.game}" if self.game is not None else ", one-shot") if modes else ""))
            raise PredictionsError(f"{self.path}: episode {row.get('episode')!r} was run with {what}, not {want}; "
                                   "resume with the same agent and seed, or write to another file")

    def line(self, record) -> bytes:
        row = record.prediction()
        row = {"agent": self.agent, **({"paraphrase": self.paraphrase_seed}
                                        if self.paraphrase_seed is not None else {}),
               **({"game": self.game} if self.game is not None else {}), **row}
        return (json.dumps(row) + "\n").encode()

    def write(self, record) -> None:
        data = self.line(record)
        n = os.write(self._fd, data)
        while n < len(data):  # a regular file takes it all at once; go on if it did not
            n += os.write(self._fd, data[n:])
        os.fsync(self._fd)

    def close(self) -> None:
        if self._fd is not None:
            os.close(self._fd)
            self._fd = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def record_from_line(row: dict):
    """An `EpisodeRecord` back from a predictions line (for the summary of a resumed run: no timing, no
    decision info)."""
    from .loop import EpisodeRecord
    return EpisodeRecord(row["episode"], row.get("level"), list(row.get("actions") or []), row.get("target"),
                         dict(row.get("metrics") or {}), None, list(row.get("errors") or []),
                         dialogue=row.get("dialogue"), kind=row.get("kind"), argument=row.get("argument"))


def run_eval_into(files, agent: str, path: str | Path, resume: bool = False, jobs: int = 1,
                  progress: bool | None = None, paraphrase_seed: int | None = None,
                  on_start=None, episode_fn=None, game: dict | None = None) -> tuple[list, int]:
    """`run_eval` on `files` (a list of paths, in order) writing each record to the predictions file `path` as it
    is done; with `resume`, the episodes already in the file are not run again. `episode_fn` and `game`: the
    game's episode runner (`run_eval`) and its settings (written on every line, checked on resume). Returns (the records of every
    file in input order, those read back from the file included; how many were read back).
    `on_start(done, dropped)` is called before any episode runs (`dropped`: `PredictionWriter.dropped`)."""
    from .loop import run_eval
    with PredictionWriter(path, agent, paraphrase_seed, resume=resume, game=game) as writer:
        wanted = {Path(f).name for f in files}
        done = {name: row for name, row in writer.done.items() if name in wanted}
        if on_start is not None:
            on_start(len(done), writer.dropped)
        records = run_eval(files, agent, jobs=jobs, progress=progress, paraphrase_seed=paraphrase_seed,
                           skip=done, on_record=writer.write, episode_fn=episode_fn)
    by_name = {r.episode: r for r in records}
    by_name.update({name: record_from_line(row) for name, row in done.items()})
    return [by_name[Path(f).name] for f in files if Path(f).name in by_name], len(done)
