"""A progress line on stderr for long work (states, depth, candidates, rate).

Layer: bottom of ``verify`` (standard library only).  Drawn only when enabled
(``--progress`` or stderr is a terminal, see :func:`progress_enabled`) and at most
ten times a second, so a disabled or idle bar costs a clock read.  A bar with a
``total`` shows ``done/total`` and a percentage, like tqdm; every bar shows the
rate of ``done`` per second and any named counters given to :meth:`ProgressBar.update`.

Examples
--------
>>> from verify.runtime.progress import ProgressBar
>>> bar = ProgressBar("candidates", enabled=False, total=10)
>>> for _ in range(10):
...     bar.update(1, states=5)
>>> bar.done
10
>>> bar.close()
"""

from __future__ import annotations

import sys
import time
from typing import Any

__all__ = ["ProgressBar", "progress_enabled"]


def progress_enabled(requested: bool) -> bool:
    """Draw a bar when asked to (``--progress``) or when stderr is a terminal."""
    return bool(requested) or sys.stderr.isatty()


class ProgressBar:
    """One self-overwriting line on stderr.

    Parameters
    ----------
    label : str
        Printed first (e.g. ``"dosbench decide"``).
    enabled : bool
        Draw nothing when false (counting still works).
    total : int, optional
        Number of units of work, for ``done/total`` and a percentage.

    Notes
    -----
    ``bar(depth, states, layer)`` (the callback signature of
    :func:`verify.worsttime.explore.worst_case_time`) is the same as
    ``bar.update(0, depth=depth, states=states, layer=layer)``.
    """

    def __init__(self, label: str, enabled: bool, total: int | None = None):
        self.label, self.enabled, self.total = label, enabled, total
        self.done = 0
        self.fields: dict[str, Any] = {}
        self.started = time.monotonic()
        self.last = 0.0
        self.drawn = False

    def update(self, advance: int = 1, **fields: Any) -> None:
        """Add ``advance`` units of work done and set the named counters."""
        self.done += advance
        self.fields.update(fields)
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self.last < 0.1 and not (self.total is not None and self.done >= self.total):
            return
        self.last = now
        self._draw(now)

    def stage(self, stats: dict) -> None:
        """Show the stage a long computation is in (a :func:`verify.runtime.budget.stage_listener`).

        A new stage is drawn at once (not held back by the ten-a-second limit), so that the line
        never names a stage that a later one replaced.
        """
        if stats.get("stage") != self.fields.get("stage"):
            self.last = 0.0
        self.update(0, stage=stats.get("stage"))

    def __call__(self, depth: int, states: int, layer: int) -> None:
        self.update(0, depth=depth, states=states, layer=layer)

    def _draw(self, now: float) -> None:
        parts = [f"{self.label}:"]
        if self.total is not None:
            pct = 100.0 * self.done / self.total if self.total else 100.0
            parts.append(f"{self.done}/{self.total} ({pct:.0f}%)")
        parts.extend(f"{k} {v}" for k, v in self.fields.items())
        elapsed = max(now - self.started, 1e-9)
        rate_of = self.done if self.done else self.fields.get("states", 0)
        if isinstance(rate_of, (int, float)) and rate_of:
            parts.append(f"{rate_of / elapsed:.1f}/s")
        parts.append(f"{elapsed:.1f} s")
        sys.stderr.write("\r" + "  ".join(parts) + "   ")
        sys.stderr.flush()
        self.drawn = True

    def close(self) -> None:
        """End the line (only if something was drawn)."""
        if self.drawn:
            sys.stderr.write("\n")
            sys.stderr.flush()
            self.drawn = False
