"""The sweep's progress line on stderr: cases done of the total, how many failed, and an
estimate of the time left (from the rate since the first case came back, so that a
cluster's start does not count as the cases' time). On a terminal the line is
redrawn in place; otherwise a line is printed every tenth of the sweep."""

from __future__ import annotations

import sys
import time
from typing import TextIO


def _clock(seconds: float) -> str:
    seconds = int(round(seconds))
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


class Progress:
    def __init__(self, total: int, skipped: int = 0, stream: TextIO | None = None, enabled: bool = True) -> None:
        self.total = total
        self.done = 0
        self.failed = 0
        self.skipped = skipped
        self.stream = stream or sys.stderr
        self.enabled = enabled and total > 0
        self.tty = self.stream.isatty()
        self.started = time.monotonic()
        self._next_line = 0.0
        self._first: float | None = None

    def line(self) -> str:
        now = time.monotonic()
        elapsed = now - self.started
        fraction = self.done / self.total if self.total else 1.0
        eta = "?"
        if self._first is not None and self.done >= 2:
            eta = _clock((now - self._first) / (self.done - 1) * (self.total - self.done))
        bar = "#" * int(30 * fraction)
        return (f"[{bar:<30}] {self.done}/{self.total} cases, {self.failed} failed, "
                f"{_clock(elapsed)} elapsed, {eta} left")

    def update(self, failed: bool) -> None:
        self.done += 1
        self.failed += int(failed)
        if self._first is None:
            self._first = time.monotonic()
        if not self.enabled:
            return
        if self.tty:
            self.stream.write("\r" + self.line())
            self.stream.flush()
        elif self.done / self.total >= self._next_line or self.done == self.total:
            self.stream.write(self.line() + "\n")
            self._next_line += 0.1

    def finish(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()
