"""A small progress display for campaigns: a redrawn bar with ETA on a terminal, one line
per finished trial otherwise (logs and CI keep a readable record)."""
from __future__ import annotations

import sys
import time
from typing import Any, Callable, TextIO


def format_duration(seconds: float) -> str:
    """Seconds as "1h02m", "3m05s" or "42s"."""
    s = int(round(max(seconds, 0.0)))
    if s >= 3600:
        return f"{s // 3600}h{s % 3600 // 60:02d}m"
    if s >= 60:
        return f"{s // 60}m{s % 60:02d}s"
    return f"{s}s"


def eta_seconds(elapsed_s: float, done_here: int, remaining: int) -> float | None:
    """Remaining time from the rate of the trials finished in this run (None before the first)."""
    if done_here <= 0:
        return None
    return elapsed_s / done_here * remaining


def trial_line(record: dict[str, Any]) -> str:
    """One line describing a finished trial."""
    outcome = "success" if record.get("success") else "failure"
    reason = record.get("failure_reason") or ""
    tail = f" ({reason})" if reason and not record.get("success") else ""
    return (f"{record.get('scene')} {record.get('variant')} fault={record.get('fault')} "
            f"seed={record.get('seed')}: {outcome} TP={float(record.get('task_progress') or 0.0):.1f}%"
            f" wall={float(record.get('wall_time_s') or 0.0):.1f}s{tail}")


class Progress:
    """Progress of `total` trials, of which `skipped` were already done before this run;
    `describe` turns a finished record into its line when the stream is not a terminal."""

    BAR_WIDTH = 24

    def __init__(self, total: int, skipped: int = 0, stream: TextIO | None = None, enabled: bool = True,
                 describe: Callable[[dict[str, Any]], str] = trial_line):
        self.describe = describe
        self.total = total
        self.done = skipped
        self.done_here = 0
        self.failures = 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.start = time.monotonic()
        if self.tty:
            self._draw()

    def update(self, record: dict[str, Any]) -> None:
        """Count one finished trial and show it."""
        self.done += 1
        self.done_here += 1
        self.failures += 0 if record.get("success") else 1
        if not self.enabled:
            return
        if self.tty:
            self._draw()
        else:
            print(f"[{self.done}/{self.total}] {self.describe(record)}", file=self.stream, flush=True)

    def advance(self, n: int = 1) -> None:
        """Count n finished items that are not trials (a benchmark's scenes or cases): the
        bar moves on a terminal; nothing is printed otherwise."""
        self.done += n
        self.done_here += n
        if self.tty:
            self._draw()

    def close(self) -> None:
        """End the bar's line on a terminal."""
        if self.tty:
            print(file=self.stream, flush=True)

    def status(self) -> str:
        """The bar's text: bar, count, percent, failures, elapsed and ETA."""
        frac = self.done / self.total if self.total else 1.0
        filled = int(round(frac * self.BAR_WIDTH))
        elapsed = time.monotonic() - self.start
        eta = eta_seconds(elapsed, self.done_here, self.total - self.done)
        eta_text = "--" if eta is None else format_duration(eta)
        return (f"[{'#' * filled}{'.' * (self.BAR_WIDTH - filled)}] {self.done}/{self.total} "
                f"{100 * frac:3.0f}% failed={self.failures} elapsed {format_duration(elapsed)} ETA {eta_text}")

    def _draw(self) -> None:
        # \r plus clear-to-end-of-line redraws in place without leaving stale characters.
        self.stream.write("\r" + self.status() + "\x1b[K")
        self.stream.flush()


def terminal_bar(total: int, stream: TextIO | None = None) -> Progress:
    """A bar for long non-campaign work (benchmarks, calibration): drawn on a terminal,
    silent otherwise (a log or a pipe keeps only the result). Move it with `advance()`."""
    out = stream if stream is not None else sys.stderr
    return Progress(total, stream=out, enabled=hasattr(out, "isatty") and out.isatty())
