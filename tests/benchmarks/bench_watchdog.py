"""Benchmark of the hard time limit (verify/runtime/watchdog.py): its cost and how soon it stops.

* **Cost**: ``dosbench decide circulant4 --varpi 1`` as a whole process, watched (the
  default of the console script) against ``DOSBENCH_NO_FORK=1`` (in-process), in the same
  run, interleaved, median of ``--repeat``.
* **Stopping**: ``decide --timeout T`` on a plant whose one long computation has no
  checkpoint inside (the characteristic polynomial of a dense random integer 500 × 500
  matrix, one python-flint call of several seconds) and on the 1024-agent ring file (5 MB:
  its parse, then the rows of the exact matrices, checked between rows): wall time to exit
  3, watched, against the in-process run (which stops only once the call returns), and the
  promised bound ``T + max(0.25, T/100)``.  And, where the checkpoints themselves must stop it,
  a family decided at one algebraic point of degree 36 (``decide FAMILY --mode detectability
  --at k=root:...``: the rational realization has dimension 108 and its rows ``C A^t`` grow
  with every power; a time limit is checked between two products): the in-process run
  exits 3 near ``T`` too, and the watched child stops by itself (``own stop``: its document
  has no ``stopped_by``).

Run ``python tests/benchmarks/bench_watchdog.py [--json] [--repeat K]``.  Not a test:
nothing asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import random
import statistics
import subprocess
import sys
import tempfile
import time

from verify.runtime.watchdog import grace_seconds

CLI = [sys.executable, "-m", "dosbench.cli"]


#: A dense one-parameter family (n = 3) and one of its boundary values of degree 36, near 0.7037.
FAMILY = ('name = "rand1"\nA = [["k - 1/2", "-1", "-1"], ["1/2", "1/2 - k", "-1"], '
          '["-1", "k + 1/2", "k - 1"]]\nC = [["1", "0", "0"]]\n[parameters.k]\nmin = "-2"\nmax = "2"\n')
POINT36 = ("k=root:68719476736*k^36-2473901162496*k^35+56418690400256*k^34-940357319655424*k^33"
           "+11699774382145536*k^32-111981514077503488*k^31+851680792047255552*k^30"
           "-5287728005555159040*k^29+27349311245103661056*k^28-119581864918266150912*k^27"
           "+446478722085825806336*k^26-1432534692404203094016*k^25+3962021934104653594624*k^24"
           "-9445200065529498304512*k^23+19339873241371210940416*k^22-33739035987329826160640*k^21"
           "+49387402697143433035776*k^20-58912265802968115183616*k^19+53678620770656857358336*k^18"
           "-30372564848726868230144*k^17-3380037516449314963456*k^16+31192355530219203985408*k^15"
           "-39006421518880631930880*k^14+26214311689361745182720*k^13-5613705386989463138304*k^12"
           "-8213568617476222361600*k^11+10194905553882395700224*k^10-5264407970112160262144*k^9"
           "+480373393748649321984*k^8+1232438684073862652928*k^7-898659122844578772672*k^6"
           "+256429701839283136768*k^5+20281159143448306240*k^4-43935813560125030176*k^3"
           "+16298889731265082420*k^2-2899968276951633056*k+215113138783699381:0.7:0.71")


def _run(args, no_fork: bool) -> tuple[float, int]:
    return _run_full(args, no_fork)[:2]


def _run_full(args, no_fork: bool) -> tuple[float, int, str]:
    env = dict(os.environ, DOSBENCH_NO_FORK="1" if no_fork else "0")
    t0 = time.perf_counter()
    proc = subprocess.run([*CLI, *args], capture_output=True, env=env, check=False, text=True)
    return time.perf_counter() - t0, proc.returncode, proc.stdout


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()

    small = ["decide", "circulant4", "--varpi", "1"]
    watched, plain = [], []
    for _ in range(args.repeat):
        watched.append(_run(small, False)[0])
        plain.append(_run(small, True)[0])
    cost = {"command": "dosbench " + " ".join(small), "watched_s": statistics.median(watched),
            "in_process_s": statistics.median(plain)}
    cost["overhead_ms"] = 1000 * (cost["watched_s"] - cost["in_process_s"])

    stops = []
    with tempfile.TemporaryDirectory() as tmp:
        ring = os.path.join(tmp, "ring1024.toml")
        subprocess.run([*CLI, "systems", "--ring", "1024,1/3,0", "-o", ring], check=True, capture_output=True)
        dense = os.path.join(tmp, "dense500.json")
        rng = random.Random(1)
        n = 500
        with open(dense, "w") as handle:
            json.dump({"name": "dense500", "time": "discrete",
                       "A": [[str(rng.randint(-9, 9)) for _ in range(n)] for _ in range(n)],
                       "C": [[str(rng.randint(-9, 9)) for _ in range(n)]]}, handle)
        family = os.path.join(tmp, "rand1.toml")
        with open(family, "w") as handle:
            handle.write(FAMILY)
        for label, question in (("dense 500x500 (charpoly)", [dense, "--varpi", "1"]),
                                ("ring 1024 (5 MB file)", [ring, "--varpi", "1"]),
                                ("realization, degree 36", [family, "--mode", "detectability", "--varpi", "1",
                                                            "--at", POINT36])):
            for timeout in (1.0, 3.0):
                big = ["decide", *question, "--timeout", str(timeout), "--json"]
                w, wc, doc = _run_full(big, False)
                p, pc = _run(big, True)
                try:
                    own = "stopped_by" not in json.loads(doc)
                except ValueError:
                    own = None
                stops.append({"plant": label, "timeout_s": timeout, "bound_s": timeout + grace_seconds(timeout),
                              "watched_s": w, "watched_exit": wc, "own_stop": own,
                              "in_process_s": p, "in_process_exit": pc})

    if args.json:
        print(json.dumps({"cost": cost, "stops": stops}, indent=2))
        return
    print(f"cost: {cost['command']} as a process, median of {args.repeat}: watched "
          f"{cost['watched_s'] * 1000:.1f} ms, in-process {cost['in_process_s'] * 1000:.1f} ms "
          f"(overhead {cost['overhead_ms']:.1f} ms)")
    print("stopping: decide --varpi 1 --timeout T, wall time to exit")
    print(f"{'plant':<26} {'timeout':>8} {'bound':>7} {'watched':>9} {'exit':>4} {'own stop':>8} "
          f"{'in-process':>11} {'exit':>4}")
    for s in stops:
        print(f"{s['plant']:<26} {s['timeout_s']:>7.1f}s {s['bound_s']:>6.1f}s {s['watched_s']:>8.2f}s {s['watched_exit']:>4} "
              f"{str(s['own_stop']):>8} {s['in_process_s']:>10.2f}s {s['in_process_exit']:>4}")


if __name__ == "__main__":
    main()
