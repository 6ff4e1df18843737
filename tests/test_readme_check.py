"""Issue 20: README.md's pasted commands and snippets are re-run and compared (scripts/readme_check.py).

The fast blocks run here (CI); the slow ones (eval over dev, kill-and-resume) run with
`python3 scripts/readme_check.py` (no --fast)."""
import importlib.util
import re
import sys

import pytest

from conftest import ROOT, needs_dev

_spec = importlib.util.spec_from_file_location("readme_check", ROOT / "scripts" / "readme_check.py")
rc = importlib.util.module_from_spec(_spec)
sys.modules["readme_check"] = rc
_spec.loader.exec_module(rc)

README = (ROOT / "README.md").read_text()


# ---------------------------------------------------------------- the rules, without running anything

def test_the_mask_hides_timings_and_temporary_paths_and_nothing_else():
    assert rc.mask("wrote 20 episodes to a in 0.2 s (0.011 s per episode, 2 job(s))") == \
        "wrote 20 episodes to a in <time> (<time> per episode, 2 job(s))"
    assert rc.mask("agent fiser: 668 episodes, 74.31 ms median, 178.76 ms p95 per episode") == \
        "agent fiser: 668 episodes, <time> median, <time> p95 per episode"
    assert rc.mask("took 1.5s, then 3 min") == "took <time>, then <time>"
    assert rc.mask("error: /tmp/readme-check-x1/baddom/templates.goals:16:16: unknown") == \
        "error: <tmp>:16:16: unknown"
    for kept in ("result: success in 4 steps (limit 4)", "0.957  26: forall pop inside ashcan#2",
                 "    2  438            0.938", "10/12 episodes solved", "groundings per episode: median 565.0"):
        assert rc.mask(kept) == kept


def test_pasted_ellipsis_stands_for_any_run_of_lines_and_the_rest_must_be_equal():
    m = rc.matches
    assert m(["a", "...", "d"], ["a", "b", "c", "d"])
    assert m(["a", "...", "d"], ["a", "d"])
    assert m(["a", "...", "c", "...", "e"], ["a", "b", "c", "d", "c", "e"])
    assert not m(["a", "...", "d"], ["a", "b", "c"])
    assert not m(["a"], ["a", "b"])                      # a line printed more than pasted
    assert not m(["a", "b"], ["a"])
    assert not m(["0.957  x"], ["0.958  x"])
    n = rc.normalise
    assert m(n(["", "in 0.2 s  ", ""]), n(["in 12.5 s"]))   # timings, trailing spaces, blank ends
    assert not m(n(["wrote 20 episodes in 0.2 s"]), n(["wrote 21 episodes in 0.2 s"]))


_DOC = """text
<!-- readme-check: slow cut=p.jsonl:3 (why) -->
```
$ cmd --out p.jsonl   # killed part-way
$ cmd --out p.jsonl --resume
resume: 3 of 5
```

<!-- readme-check: skip (a hand edit) -->
```
$ cp x y
$ edit y
error
```

```
$ echo a \\
  b
a b

$ true
$ echo c
c
```

```python
print(1)
```

Output:

```
1
```

```bash
pip install -e .
```
"""


def test_blocks_and_markers_are_read_as_documented():
    b = rc.parse_blocks(_DOC)
    assert [(x.kind, x.mode) for x in b] == [("commands", "slow"), ("commands", "skip"), ("commands", "fast"),
                                             ("snippet", "fast")]
    assert b[0].cut == ("p.jsonl", 3) and b[0].commands[0].killed and not b[0].commands[1].killed
    assert b[0].commands[0].expected is None and b[0].commands[1].expected == ["resume: 3 of 5"]
    assert b[1].note == "a hand edit"
    cmds = b[2].commands
    assert [c.text for c in cmds] == ["echo a \\\n  b", "true", "echo c"]
    assert [c.expected for c in cmds] == [["a b", ""], None, ["c"]]
    assert b[3].commands[0].text == "print(1)" and b[3].commands[0].expected == ["1"]


@pytest.mark.parametrize("bad, says", [
    ("<!-- readme-check: slwo -->\n```\n$ x\n```\n", "unknown word 'slwo'"),
    ("<!-- readme-check: slow -->\n\ntext\n```\n$ x\n```\n", "no command block"),
    ("```\n$ x  # killed part-way\n$ x --resume\n```\n", "needs the marker"),
    ("<!-- readme-check: slow cut=f:2 -->\n```\n$ x\n```\n", "no '# killed"),
    ("<!-- readme-check: slow cut=f -->\n```\n$ x  # killed\n```\n", "FILE:N"),
])
def test_a_marker_the_checker_cannot_read_is_an_error_with_its_line(bad, says):
    with pytest.raises(rc.ReadmeError, match=re.escape(says)):
        rc.parse_blocks(bad)


def test_every_command_line_of_the_readme_is_in_a_block_the_checker_knows():
    blocks = rc.parse_blocks(README)
    lines = {c.line for b in blocks for c in b.commands}
    in_fence, dollar = False, []
    for i, s in enumerate(README.splitlines(), 1):
        if s.startswith("```"):
            in_fence = not in_fence
        elif in_fence and s.startswith("$ "):
            dollar.append(i)
    assert dollar and set(dollar) <= lines
    assert any(b.kind == "snippet" for b in blocks)
    assert all(b.mode in ("fast", "slow", "skip") for b in blocks)


# ---------------------------------------------------------------- running the README's blocks

@needs_dev
def test_the_fast_blocks_of_the_readme_print_what_is_pasted():
    results = rc.check(README, fast=True)
    ran = [r for r in results if r.status in ("ok", "FAIL")]
    failed = [r for r in ran if r.status == "FAIL"]
    assert not failed, "\n\n".join(f"README.md:{r.block.line} {r.block.title}\n" + "\n".join(r.problems)
                                   for r in failed)
    assert len(ran) >= 5 and any(r.block.kind == "snippet" for r in ran)


def _figure(line: str) -> int | None:
    """Position of the first digit of `line` that the mask leaves as it is (not in a timing or a tmp path)."""
    masked = [m.span() for rx in (rc._TIME, rc._TMP_PATH) for m in rx.finditer(line)]
    for m in re.finditer(r"\d", line):
        if not any(a <= m.start() < b for a, b in masked):
            return m.start()
    return None


def _one_digit_off(text: str, block) -> tuple[str, int]:
    lines = text.splitlines(keepends=True)
    for c in block.commands:
        for off, s in enumerate(c.expected or []):
            pos = _figure(s)
            if pos is not None:
                at = c.line + c.text.count("\n") + 1 + off if block.kind == "commands" else None
                if at is None:   # a snippet: its output block's line, found below the code
                    at = next(i + 1 for i in range(block.line, len(lines)) if lines[i].rstrip("\n") == s)
                assert lines[at - 1].rstrip("\n") == s
                d = s[pos]
                lines[at - 1] = s[:pos] + str((int(d) + 1) % 10) + s[pos + 1:] + "\n"
                return "".join(lines), at
    raise AssertionError(f"no figure in the block at line {block.line}")


@needs_dev
@pytest.mark.parametrize("which", ["snippet", "generate"])
def test_the_checker_fails_when_a_pasted_figure_is_one_digit_off(which, tmp_path, capsys):
    """On a copy of the README text: the library snippet's first figure (the stale block of #20), and the
    `generate` line's episode count (a figure printed beside timings, which the mask hides)."""
    block = next(b for b in rc.parse_blocks(README) if b.mode == "fast" and (
        b.kind == "snippet" if which == "snippet" else b.commands[0].text.startswith("symbolic-fiser generate")))
    changed, at = _one_digit_off(README, block)
    assert changed != README
    readme = tmp_path / "README.md"
    readme.write_text(changed)
    assert rc.main(["--readme", str(readme), "--only", str(block.line)]) == 1
    out = capsys.readouterr().out
    assert "FAIL" in out and "output differs" in out and "1 failed" in out
