"""Benchmark of ``dosbench decide FILE --max-varpi`` as a whole command on ring networks, against
the decision alone, and of ``--timeout`` on the same files.

Rows, for each ring ``n`` (``dosbench systems --ring n,2/7,0+1+3 -o ringN.json``, written once
into a temporary folder):

==============  =====================================================================
row             what
==============  =====================================================================
decision        :func:`verify.decision.decide.decide_with_max_varpi` in-process, on the
                loaded system (caches cleared before each call): the baseline
text            ``dosbench decide ringN.json --max-varpi`` as a whole process
json            the same with ``--json`` (the document with both matrices)
limit_decide    ``decide ... --timeout 0.5``: the wall time of the exit 3
limit_worst     ``worst-time ringN.json --varpi 2 --timeout 0.5``: the same
==============  =====================================================================

The ratio of a command row is its median over the decision's median, measured in the same
run: what reading the file, starting the process and writing the answer add.  The
peak resident memory (``ru_maxrss``) of each process is reported (the decision's is that of
its own fresh process).  Every process is started with the interpreter running this script.

Run ``python tests/benchmarks/bench_whole_command.py [--json] [--sizes 512,1024] [--repeat K]``.
Not a test: nothing here asserts a time; the exit codes are checked (0, and 3 for the limits).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

__all__ = ["main", "bench_size"]

_DECISION = r"""
import json, resource, sys, time
from verify.decision.decide import _prepared_from_key, decide_with_max_varpi
from verify.systems.files import load_system
system = load_system(sys.argv[1])
times = []
for _ in range(int(sys.argv[2])):
    _prepared_from_key.cache_clear()
    t0 = time.perf_counter()
    d, best = decide_with_max_varpi(system.A, system.C, None)
    times.append(time.perf_counter() - t0)
print(json.dumps({"seconds": times, "max_varpi": best,
                  "peak_kib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss}))
"""


def _timed_process(args: list[str]) -> tuple[float, int, int]:
    """(wall seconds, exit code, peak KiB) of one process, its output thrown away."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return time.perf_counter() - t0, proc.returncode, usage.ru_maxrss


def _command_row(args: list[str], repeat: int, expect: int) -> dict:
    runs = [_timed_process(args) for _ in range(repeat)]
    codes = sorted({code for _, code, _ in runs})
    return {"median_s": statistics.median(t for t, _, _ in runs), "max_s": max(t for t, _, _ in runs),
            "peak_mib": max(kib for _, _, kib in runs) / 1024, "exit": codes, "ok": codes == [expect]}


def bench_size(n: int, folder: Path, repeat: int) -> dict:
    """Every row for the ring of ``n`` agents."""
    path = folder / f"ring{n}.json"
    dosbench = [sys.executable, "-m", "dosbench.cli"]
    subprocess.run(dosbench + ["systems", "--ring", f"{n},2/7,0+1+3", "-o", str(path)], check=True,
                   capture_output=True)
    out = subprocess.run([sys.executable, "-c", _DECISION, str(path), str(repeat)], check=True,
                         capture_output=True, text=True).stdout
    decision = json.loads(out)
    base = statistics.median(decision["seconds"])
    rows = {"decision": {"median_s": base, "max_s": max(decision["seconds"]),
                         "peak_mib": decision["peak_kib"] / 1024, "max_varpi": decision["max_varpi"]}}
    rows["text"] = _command_row(dosbench + ["decide", str(path), "--max-varpi"], repeat, 0)
    rows["json"] = _command_row(dosbench + ["decide", str(path), "--max-varpi", "--json"], repeat, 0)
    rows["limit_decide"] = _command_row(dosbench + ["decide", str(path), "--max-varpi", "--timeout", "0.5"],
                                        repeat, 3)
    rows["limit_worst"] = _command_row(dosbench + ["worst-time", str(path), "--varpi", "2", "--timeout", "0.5"],
                                       repeat, 3)
    for key in ("text", "json"):
        rows[key]["ratio"] = rows[key]["median_s"] / base
    return {"n": n, "file_bytes": path.stat().st_size, "rows": rows}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--sizes", default="512,1024", help="ring sizes, comma-separated (default 512,1024)")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each row (median)")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        results = [bench_size(int(n), Path(tmp), args.repeat) for n in args.sizes.split(",")]
    if args.json:
        print(json.dumps({"benchmark": "whole_command", "repeat": args.repeat, "sizes": results}, indent=2))
        return 0
    print(f"{'n':>5} {'row':<13} {'median s':>9} {'max s':>7} {'peak MiB':>9} {'ratio':>6}  exit")
    for size in results:
        for name, row in size["rows"].items():
            ratio = f"{row['ratio']:.2f}" if "ratio" in row else ""
            exit_codes = ",".join(map(str, row.get("exit", []))) + ("" if row.get("ok", True) else " (!)")
            print(f"{size['n']:>5} {name:<13} {row['median_s']:>9.3f} {row['max_s']:>7.3f} "
                  f"{row['peak_mib']:>9.1f} {ratio:>6}  {exit_codes}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
