"""Benchmark of ``dosbench reproduce`` end to end (issue 7; target 60 s on 2 cores).

Runs, in one process each and in the same run:

* ``dosbench reproduce --out TMP`` (the full run: constants, figures, the four
  time responses, the tightness bisection, decision facts) and reads the split
  it records in ``report.json`` (``timing``);
* ``dosbench reproduce --quick`` (the test configuration);
* baseline: ``dosbench thresholds batch_reactor --scheme estimate-general --N 71``
  (start-up, gains and one scheme's constants), so each run is also reported as
  a ratio to the baseline.

Run ``python tests/benchmarks/bench_reproduce.py [--json] [--repeat K]``.
Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["main"]

TARGET_SECONDS = 60.0


def _run(argv: list[str]) -> float:
    t = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "verify.cli", *argv], capture_output=True, text=True)
    elapsed = time.perf_counter() - t
    if proc.returncode not in (0, 1):
        raise SystemExit(f"{' '.join(argv)} failed ({proc.returncode}): {proc.stderr.strip()}")
    return elapsed


def _reproduce(quick: bool) -> tuple[float, dict, bool]:
    with tempfile.TemporaryDirectory() as tmp:
        argv = ["reproduce", "--out", tmp] + (["--quick"] if quick else [])
        wall = _run(argv)
        report = json.loads((Path(tmp) / "report.json").read_text())
    return wall, report["timing"], report["all_ok"]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print the results as JSON")
    parser.add_argument("--repeat", type=int, default=1, help="repetitions of each run (median)")
    args = parser.parse_args(argv)
    base = statistics.median(_run(["thresholds", "batch_reactor", "--scheme", "estimate-general",
                                   "--N", "71"]) for _ in range(args.repeat))
    rows = []
    for quick in (False, True):
        runs = [_reproduce(quick) for _ in range(args.repeat)]
        wall = statistics.median(r[0] for r in runs)
        timing = {k: statistics.median(r[1][k] for r in runs) for k in runs[0][1]}
        rows.append({"run": "reproduce --quick" if quick else "reproduce", "wall_s": wall,
                     "ratio_to_baseline": wall / base, "all_rows_ok": all(r[2] for r in runs),
                     **{f"{k}_s": v for k, v in timing.items()}})
    result = {"baseline": "thresholds batch_reactor --scheme estimate-general --N 71",
              "baseline_s": base, "target_s": TARGET_SECONDS, "runs": rows}
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"baseline ({result['baseline']}): {base:.2f} s")
    cols = ("wall_s", "ratio_to_baseline", "constants_s", "figures_s", "simulations_s",
            "tightness_s", "decision_s", "total_s")
    print(f"{'run':20s} " + " ".join(f"{c:>17s}" for c in cols) + "  rows ok")
    for r in rows:
        print(f"{r['run']:20s} " + " ".join(f"{r[c]:>17.2f}" for c in cols) + f"  {r['all_rows_ok']}")
    full = rows[0]["wall_s"]
    print(f"full run {full:.1f} s vs target {TARGET_SECONDS:.0f} s: "
          f"{'within' if full <= TARGET_SECONDS else 'OVER'} target")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
