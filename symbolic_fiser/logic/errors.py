"""`GoalSyntaxError`: a syntax or name error in goal text, with file, line, column, the line and a caret."""
from __future__ import annotations

from typing import Iterable


class GoalSyntaxError(ValueError):
    """A goal text that cannot be read: where (file:line:column), the line with a caret, and what was expected."""

    def __init__(self, message: str, *, source: str | None = None, text: str | None = None,
                 line: int | None = None, column: int | None = None, expected: Iterable[str] | str | None = None):
        self.message = message
        self.source = source or "<goal text>"
        self.line = line
        self.column = column
        if expected is None:
            self.expected: tuple[str, ...] = ()
        elif isinstance(expected, str):
            self.expected = (expected,)
        else:
            self.expected = tuple(expected)
        self.line_text = None
        if text is not None and line is not None:
            lines = text.splitlines()
            if 1 <= line <= len(lines):
                self.line_text = lines[line - 1]
            elif line == len(lines) + 1 or not lines:
                self.line_text = ""
        super().__init__(self._render())

    def _render(self) -> str:
        where = self.source
        if self.line is not None:
            where += f":{self.line}"
            if self.column is not None:
                where += f":{self.column}"
        out = [f"{where}: {self.message}"]
        if self.line_text is not None:
            out.append("    " + self.line_text.replace("\t", " "))
            col = max(1, self.column or 1)
            out.append("    " + " " * (col - 1) + "^")
        if self.expected:
            shown = list(self.expected)
            more = ""
            if len(shown) > 12:
                more = f", ... ({len(shown) - 12} more)"
                shown = shown[:12]
            out.append("expected " + (shown[0] if len(shown) == 1 else "one of: " + ", ".join(shown)) + more)
        return "\n".join(out)
