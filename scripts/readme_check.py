#!/usr/bin/env python3
"""Re-run the commands and snippets pasted in README.md and compare what they print with what is pasted (#20).

    python3 scripts/readme_check.py              # every block, the slow ones too (eval over dev, kill-and-resume)
    python3 scripts/readme_check.py --fast       # only the blocks not marked slow (CI: tests/test_readme_check.py)
    python3 scripts/readme_check.py --list       # the blocks found and how each is treated
    python3 scripts/readme_check.py --only 150   # the block(s) whose fence or `$` line is on README line 150

Exit status: 0 when every block that ran matches, 1 when one does not, 2 when the README cannot be read as
below (a marker the checker does not know, a `# killed part-way` line without its `cut=`).

WHAT IS CHECKED
- A command block: a fenced block whose first non-blank line starts with "$ ". Each "$ " line is a command (a
  line ending in "\\" goes on with the next line); the lines after it, up to the next "$ " line, are what it
  printed. The commands of one block run in order in one bash shell, stdout and stderr together as a terminal
  shows them. A command with nothing pasted after it (another "$ " line follows) is run, its output not
  compared, and it must exit 0. The exit status of a command whose output is pasted is not checked (an error
  message is output like any other).
- A snippet: a ```python block followed by a line "Output:" and a fenced block. The snippet runs with `python`;
  what it prints is compared with that block.
- Anything else is text: a block of plain commands without "$" (the install line, the test command), a
  transcript with no command, a markdown table.

WHERE IT RUNS
Every block runs in its own fresh folder laid out as the README assumes: TMP/symbolic-fiser, a copy of the
repository's tracked files as they are on disk (what a clone would hold, with uncommitted edits), and TMP/shared
beside it, a symlink to the real shared folder ($SYMBOLIC_FISER_SHARED, else ../shared of the repository);
the working folder is TMP/symbolic-fiser. On PATH, `symbolic-fiser` runs the copy's `symbolic_fiser.cli:main`,
and `python`, `python3` are the interpreter running this checker (PYTHONPATH is the copy).
$SYMBOLIC_FISER_SHARED is unset inside, so commands find `../shared` as a user's would.

HOW OUTPUT IS COMPARED
Line by line, after dropping trailing whitespace and leading and trailing blank lines, and after ONE masking
rule applied to both sides (`mask`):
    a number followed by a time unit (`74.31 ms`, `0.2 s`, `1.5s`, `3 min`) becomes `<time>`, and an absolute
    path under the temporary folder (`/tmp/...` up to a space, quote, colon or bracket) becomes `<tmp>`.
Nothing else is masked: every other figure must be printed as pasted. A pasted line that is just `...` stands
for any run of lines (none included): "lines left out".

MARKERS
An HTML comment on the nearest non-blank line before a block's opening fence (for a snippet: before its
```python fence) says how to treat the block; it does not show on the rendered page:
    <!-- readme-check: skip (why) -->        not run (a command that needs a hand edit first); listed as skipped
    <!-- readme-check: slow -->              run in the full mode only (minutes: eval over the dev set)
    <!-- readme-check: slow cut=FILE:N -->   ... and the block's `# killed part-way` command is a run interrupted
                                             by hand: the checker runs it to the end, then keeps only the first
                                             N lines of FILE (what a kill after N finished episodes leaves)
Words in parentheses are a note for the reader. An unmarked block runs in both modes. A `$` line with a
comment `# killed ...` in a block without `cut=` is an error, and so is a marker word the checker does not
know or a marker that no block follows. A killed command's output is never compared.
"""
from __future__ import annotations

import argparse
import difflib
import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPO_DIR = "symbolic-fiser"          # the copy's folder name inside the temporary folder
SENTINEL = "@@readme-check-end@@"    # printed by the shell after each command: SENTINEL <index> <status>
ELLIPSIS = "..."

_FENCE = re.compile(r"^( {0,3})(`{3,}|~{3,})\s*([^`\s]*)[^`]*$")
_MARKER = re.compile(r"^\s*<!--\s*readme-check:(.*?)-->\s*$")
_OUTPUT = re.compile(r"^\s*\**\s*Output:?\s*\**\s*$", re.I)
_KILLED = re.compile(r"\s#\s*killed\b", re.I)

# The masking rule (see the module's docstring): timings, and paths under the temporary folder.
_TIME = re.compile(r"(?<![\w.])\d+(?:\.\d+)?\s?(?:ms|s|sec|min)\b")
_TMP_ROOTS = sorted({"/tmp", tempfile.gettempdir(), os.path.realpath(tempfile.gettempdir())}, key=len,
                    reverse=True)
_TMP_PATH = re.compile("(?:" + "|".join(re.escape(r) for r in _TMP_ROOTS) + r")(?:/[^\s:'\"()\[\]<>,;]*)?")


class ReadmeError(ValueError):
    """The README's blocks or markers cannot be read as the checker's conventions say (file:line)."""


@dataclass
class Command:
    text: str                      # the command as pasted (continuation lines joined with newlines)
    line: int                      # README line of its "$ "
    expected: list[str] | None     # the pasted output; None when nothing is pasted after it
    killed: bool = False           # its "$" line says "# killed part-way"


@dataclass
class Block:
    kind: str                      # "commands" or "snippet"
    line: int                      # README line of the opening fence
    mode: str                      # "fast", "slow" or "skip"
    commands: list[Command]        # a snippet: one Command whose text is the code
    note: str = ""                 # the marker's words in parentheses
    cut: tuple[str, int] | None = None

    @property
    def lines(self) -> set[int]:
        return {self.line, *(c.line for c in self.commands)}

    @property
    def title(self) -> str:
        if self.kind == "snippet":
            return "python snippet"
        first = self.commands[0].text.splitlines()[0]
        more = f"  (+{len(self.commands) - 1} more)" if len(self.commands) > 1 else ""
        return f"$ {first[:70]}{'…' if len(first) > 70 else ''}{more}"


@dataclass
class Result:
    block: Block
    status: str                    # "ok", "FAIL", "skip", "slow" (not run: --fast)
    seconds: float = 0.0
    problems: list[str] = field(default_factory=list)


# ---------------------------------------------------------------- reading the README

def _fences(lines: list[str], name: str):
    """(open index, close index, info word) of every fenced block."""
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        fence = m.group(2)
        j = i + 1
        while j < len(lines):
            s = lines[j].strip()
            if s.startswith(fence[0] * len(fence)) and set(s) <= {fence[0]}:
                break
            j += 1
        if j == len(lines):
            raise ReadmeError(f"{name}:{i + 1}: code fence not closed")
        yield i, j, m.group(3).lower()
        i = j + 1


def _marker(lines: list[str], fence_at: int, name: str) -> tuple[int | None, str, str, tuple[str, int] | None]:
    """The marker before the fence at index fence_at: (its index, mode, note, cut)."""
    k = fence_at - 1
    while k >= 0 and not lines[k].strip():
        k -= 1
    m = _MARKER.match(lines[k]) if k >= 0 else None
    if not m:
        return None, "fast", "", None
    words = m.group(1)
    notes = re.findall(r"\(([^)]*)\)", words)
    words = re.sub(r"\([^)]*\)", " ", words).split()
    mode, cut = None, None
    for w in words:
        if w in ("skip", "slow") and mode is None:
            mode = w
        elif w.startswith("cut="):
            path, _, n = w[4:].rpartition(":")
            if not path or not n.isdigit():
                raise ReadmeError(f"{name}:{k + 1}: readme-check marker: cut= wants FILE:N, got {w!r}")
            cut = (path, int(n))
        else:
            raise ReadmeError(f"{name}:{k + 1}: readme-check marker: unknown word {w!r} "
                              "(known: skip, slow, cut=FILE:N, a note in parentheses)")
    if mode is None:
        raise ReadmeError(f"{name}:{k + 1}: readme-check marker says neither skip nor slow")
    return k, mode, "; ".join(n.strip() for n in notes), cut


def _commands(body: list[str], first_line: int) -> list[Command]:
    cmds: list[Command] = []
    going_on = False
    for off, text in enumerate(body):
        if going_on:
            cmds[-1].text += "\n" + text
            going_on = text.endswith("\\")
        elif text.startswith("$ ") or text.rstrip() == "$":
            cmds.append(Command(text[2:], first_line + off, []))
            going_on = text.endswith("\\")
        else:
            cmds[-1].expected.append(text)
    for c in cmds:
        c.killed = bool(_KILLED.search(c.text))
        if not any(s.strip() for s in c.expected):
            c.expected = None
    return cmds


def parse_blocks(text: str, name: str = "README.md") -> list[Block]:
    """Every block the checker runs (or skips by its marker), in README order. Raises ReadmeError."""
    lines = text.splitlines()
    fences = list(_fences(lines, name))
    blocks: list[Block] = []
    used_markers: set[int] = set()
    taken: set[int] = set()        # fences that are a snippet's output
    for n, (i, j, info) in enumerate(fences):
        if i in taken:
            continue
        body = lines[i + 1:j]
        nonblank = [s for s in body if s.strip()]
        block = None
        if info in ("python", "py", "python3"):
            k = j + 1
            while k < len(lines) and not lines[k].strip():
                k += 1
            if k < len(lines) and _OUTPUT.match(lines[k]) and n + 1 < len(fences):
                oi, oj, _ = fences[n + 1]
                if all(not s.strip() for s in lines[k + 1:oi]):
                    taken.add(oi)
                    block = Block("snippet", i + 1, "fast",
                                  [Command("\n".join(body), i + 2, lines[oi + 1:oj])])
        elif nonblank and (nonblank[0].startswith("$ ") or nonblank[0].rstrip() == "$"):
            start = next(o for o, s in enumerate(body) if s.strip())
            block = Block("commands", i + 1, "fast", _commands(body[start:], i + 2 + start))
        if block is None:
            continue
        k, block.mode, block.note, block.cut = _marker(lines, i, name)
        if k is not None:
            used_markers.add(k)
        killed = [c for c in block.commands if c.killed]
        if killed and block.cut is None and block.mode != "skip":
            raise ReadmeError(f"{name}:{killed[0].line}: a '# killed' command needs the marker "
                              "'<!-- readme-check: slow cut=FILE:N -->' before its block (see the checker's "
                              "docstring)")
        if block.cut is not None and not killed:
            raise ReadmeError(f"{name}:{block.line}: marker cut= but no '# killed part-way' command in the block")
        blocks.append(block)
    for k, s in enumerate(lines):
        if _MARKER.match(s) and k not in used_markers:
            raise ReadmeError(f"{name}:{k + 1}: readme-check marker with no command block or snippet after it")
    return blocks


# ---------------------------------------------------------------- comparing

def mask(line: str) -> str:
    """THE masking rule: timings become <time>, paths under the temporary folder become <tmp>."""
    return _TIME.sub("<time>", _TMP_PATH.sub("<tmp>", line))


def normalise(lines: list[str]) -> list[str]:
    out = [mask(s.rstrip()) for s in lines]
    while out and not out[0]:
        out.pop(0)
    while out and not out[-1]:
        out.pop()
    return out


def matches(expected: list[str], actual: list[str]) -> bool:
    """Whether the printed lines match the pasted ones (both normalised); a pasted `...` line matches any run."""
    return _match_states(expected, actual)[1]


def _match_states(expected, actual):
    states = {0}
    for i, p in enumerate(expected):
        if p.strip() == ELLIPSIS:
            states = set(range(min(states), len(actual) + 1))
        else:
            nxt = {j + 1 for j in states if j < len(actual) and actual[j] == p}
            if not nxt:
                return (i, min(states)), False
            states = nxt
    return (len(expected), min(states)), len(actual) in states


def explain_mismatch(expected: list[str], actual: list[str], limit: int = 40) -> list[str]:
    (i, j), _ = _match_states(expected, actual)
    if i < len(expected):
        head = [f"pasted line {i + 1} not printed there: {expected[i]!r}",
                f"printed instead (line {j + 1}): {actual[j]!r}" if j < len(actual) else "printed: nothing more"]
    else:
        head = [f"printed {len(actual) - j} line(s) more than pasted, from: {actual[j]!r}"]
    diff = list(difflib.unified_diff(expected, actual, "pasted (masked)", "printed (masked)", n=1, lineterm=""))
    if len(diff) > limit:
        diff = diff[:limit] + [f"... ({len(diff) - limit} more diff lines)"]
    return head + diff


# ---------------------------------------------------------------- running

def default_shared(root: Path) -> Path:
    env = os.environ.get("SYMBOLIC_FISER_SHARED")
    return Path(env) if env else root.parent / "shared"


def _repo_files(root: Path) -> list[str]:
    try:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "-z", "--cached"], check=True,
                             capture_output=True).stdout.decode()
        return sorted({n for n in out.split("\0") if n})
    except (OSError, subprocess.CalledProcessError):
        skip = {".git", "__pycache__", ".pytest_cache"}
        return sorted(str(p.relative_to(root)) for p in root.rglob("*")
                      if not (set(p.relative_to(root).parts) & skip) and (p.is_file() or p.is_symlink())
                      and p.suffix != ".pyc")


def copy_repo(root: Path, dest: Path) -> None:
    """The repository's tracked files as they are on disk (symlinks kept as symlinks)."""
    for name in _repo_files(root):
        src, dst = root / name, dest / name
        if not (src.exists() or src.is_symlink()):
            continue                          # deleted in the work tree
        dst.parent.mkdir(parents=True, exist_ok=True)
        if src.is_symlink():
            os.symlink(os.readlink(src), dst)
        elif src.is_file():
            shutil.copy2(src, dst)


def _layout(tmp: Path, root: Path, shared: Path) -> tuple[Path, Path, dict]:
    repo, aux = tmp / REPO_DIR, tmp / ".readme-check"
    copy_repo(root, repo)
    (tmp / "shared").symlink_to(shared.resolve())
    bindir = aux / "bin"
    bindir.mkdir(parents=True)
    py = sys.executable
    (bindir / "symbolic-fiser").write_text(
        f"#!/bin/sh\nexec {shlex.quote(py)} -c 'import sys; sys.argv[0] = \"symbolic-fiser\"; "
        f"from symbolic_fiser.cli import main; sys.exit(main())' \"$@\"\n")
    for name in ("python", "python3"):
        (bindir / name).write_text(f"#!/bin/sh\nexec {shlex.quote(py)} \"$@\"\n")
    for f in bindir.iterdir():
        f.chmod(0o755)
    env = {k: v for k, v in os.environ.items() if k not in ("SYMBOLIC_FISER_SHARED", "PYTHONPATH")}
    env.update(PATH=f"{bindir}{os.pathsep}{env.get('PATH', '')}", PYTHONPATH=str(repo), PYTHONUNBUFFERED="1",
               PYTHONDONTWRITEBYTECODE="1")
    return repo, aux, env


def _script(block: Block, aux: Path) -> str:
    out = []
    for idx, c in enumerate(block.commands):
        if block.kind == "snippet":
            snippet = aux / "snippet.py"
            snippet.write_text(c.text + "\n")
            cmd = f"python {shlex.quote(str(snippet))}"
        else:
            cmd = c.text
        out.append(cmd)
        out.append("rc_status=$?")
        if c.killed:
            path, n = block.cut
            out.append(f"python -c 'import sys; p, n = sys.argv[1], int(sys.argv[2]); lines = open(p).readlines(); "
                       f"assert len(lines) >= n, (p, len(lines)); open(p, \"w\").writelines(lines[:n])' "
                       f"{shlex.quote(path)} {n} || rc_status=97")
        out.append(f"printf '\\n{SENTINEL} {idx} %d\\n' \"$rc_status\"")
    return "\n".join(out) + "\n"


def run_block(block: Block, root: Path = ROOT, shared: Path | None = None, timeout: float = 3600,
              keep: bool = False) -> Result:
    """Run one block in a fresh folder and compare; a Result with status "ok" or "FAIL"."""
    shared = default_shared(root) if shared is None else shared
    tmp = Path(tempfile.mkdtemp(prefix="readme-check-"))
    t0 = time.perf_counter()
    res = Result(block, "ok")
    try:
        repo, aux, env = _layout(tmp, root, shared)
        script = aux / "block.sh"
        script.write_text(_script(block, aux))
        proc = subprocess.Popen(["bash", str(script)], cwd=repo, env=env, stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            raw, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            raw, _ = proc.communicate()
            res.problems.append(f"timed out after {timeout:.0f} s")
        segments, statuses = _split(raw.decode("utf-8", "replace"))
        for idx, c in enumerate(block.commands):
            where = f"README.md:{c.line}"
            if idx not in segments:
                res.problems.append(f"{where}: did not finish")
                continue
            if c.killed:
                if statuses[idx] != 0:
                    res.problems.append(f"{where}: exit status {statuses[idx]} (97: the cut failed)\n"
                                        + "\n".join(segments[idx].splitlines()[-20:]))
                continue
            if c.expected is None:
                if statuses[idx] != 0:
                    res.problems.append(f"{where}: exit status {statuses[idx]}, output:\n"
                                        + "\n".join(segments[idx].splitlines()[-20:]))
                continue
            exp, act = normalise(c.expected), normalise(segments[idx].split("\n"))
            if not matches(exp, act):
                res.problems.append(f"{where}: output differs\n" + "\n".join(explain_mismatch(exp, act)))
    finally:
        res.seconds = time.perf_counter() - t0
        if keep and res.problems:
            res.problems.append(f"(folder kept: {tmp})")
        else:
            shutil.rmtree(tmp, ignore_errors=True)
    if res.problems:
        res.status = "FAIL"
    return res


def _split(raw: str) -> tuple[dict[int, str], dict[int, int]]:
    segments, statuses, cur = {}, {}, []
    for s in raw.split("\n"):
        if s.startswith(SENTINEL + " "):
            _, idx, st = s.split()
            segments[int(idx)] = "\n".join(cur)
            statuses[int(idx)] = int(st)
            cur = []
        else:
            cur.append(s)
    return segments, statuses


def check(text: str, root: Path = ROOT, shared: Path | None = None, fast: bool = False,
          only: set[int] | None = None, timeout: float = 3600, keep: bool = False, report=None) -> list[Result]:
    """Parse the README text and run its blocks; report(result) is called as each one ends."""
    results = []
    for block in parse_blocks(text):
        if only is not None and not (block.lines & only):
            continue
        if block.mode == "skip":
            res = Result(block, "skip")
        elif block.mode == "slow" and fast:
            res = Result(block, "slow")
        else:
            res = run_block(block, root, shared, timeout, keep)
        results.append(res)
        if report:
            report(res)
    return results


def _print_result(res: Result) -> None:
    b = res.block
    extra = {"skip": f"marked skip{': ' + b.note if b.note else ''}", "slow": "marked slow: not run with --fast"}
    tail = extra.get(res.status, f"{res.seconds:.1f} s")
    print(f"{res.status:4}  README.md:{b.line:<4} {b.title}  ({tail})", flush=True)
    for p in res.problems:
        print("\n".join("      " + s for s in p.splitlines()), flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fast", action="store_true", help="only the blocks not marked slow")
    ap.add_argument("--list", action="store_true", help="list the blocks and how each is treated; run nothing")
    ap.add_argument("--only", type=int, nargs="+", metavar="LINE",
                    help="only the blocks with their fence or a `$` line on these README lines")
    ap.add_argument("--readme", type=Path, default=None, help="the README text to check (default: ROOT/README.md)")
    ap.add_argument("--root", type=Path, default=ROOT, help="the repository copied into each run folder")
    ap.add_argument("--shared", type=Path, default=None, help="the shared folder (default: $SYMBOLIC_FISER_SHARED "
                    "or ROOT/../shared)")
    ap.add_argument("--timeout", type=float, default=3600, help="seconds per block")
    ap.add_argument("--keep", action="store_true", help="keep the run folder of a block that fails")
    args = ap.parse_args(argv)
    readme = args.readme or args.root / "README.md"
    text = readme.read_text()
    try:
        blocks = parse_blocks(text)
    except ReadmeError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if args.list:
        for b in blocks:
            print(f"{b.mode:4}  README.md:{b.line:<4} {b.kind:8} {b.title}" + (f"  ({b.note})" if b.note else ""))
        return 0
    shared = args.shared or default_shared(args.root)
    if not shared.is_dir():
        print(f"error: shared folder {shared} not found (the README's commands read ../shared)", file=sys.stderr)
        return 2
    t0 = time.perf_counter()
    results = check(text, args.root, shared, args.fast, set(args.only) if args.only else None, args.timeout,
                    args.keep, _print_result)
    count = {s: sum(r.status == s for r in results) for s in ("ok", "FAIL", "skip", "slow")}
    print(f"readme-check: {count['ok']} ok, {count['FAIL']} failed, {count['skip']} skipped, "
          f"{count['slow']} slow not run; {time.perf_counter() - t0:.0f} s")
    return 1 if count["FAIL"] or not results else 0


if __name__ == "__main__":
    sys.exit(main())
