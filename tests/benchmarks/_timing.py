"""Timing helpers shared by the benchmark scripts (not a test module).

Benchmarks compare against baselines measured in the same run; these helpers only
measure.  Import as ``from _timing import ...`` (the scripts run with this folder on
``sys.path``).
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import time
from typing import Callable, Sequence

__all__ = ["median_seconds", "process_seconds", "heavy_imports"]

HEAVY = ("control", "matplotlib", "scipy")


def median_seconds(fn: Callable[[], object], repeat: int) -> float:
    """Median wall time of ``repeat`` calls of ``fn``."""
    times = []
    for _ in range(max(1, repeat)):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def process_seconds(args: Sequence[str], repeat: int) -> float:
    """Median wall time of ``python ARGS...`` as a whole process."""
    cmd = [sys.executable, *args]
    return median_seconds(lambda: subprocess.run(cmd, capture_output=True, check=False), repeat)


def heavy_imports(args: Sequence[str]) -> list[str]:
    """Which of python-control, matplotlib, scipy ``python ARGS...`` imports (``-X importtime``)."""
    trace = subprocess.run([sys.executable, "-X", "importtime", *args], capture_output=True, text=True)
    imported = {line.split("|")[-1].strip().split(".")[0] for line in trace.stderr.splitlines()
                if line.startswith("import time:")}
    return sorted(m for m in HEAVY if m in imported)
