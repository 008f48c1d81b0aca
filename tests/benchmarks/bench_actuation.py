"""Benchmark of the actuation-channel decisions against the observability query, in one run.

Measures, on the same random integer plants as ``bench_decide.py`` (``n <= 10``, eigenvalue
cycles, ``B = C^T``), the median time of ``verify.actuation.decide.decide_actuation`` for
reachability, controllability, stabilizability (on ``(A, B)``) and detectability (on
``(C, A)``) beside ``verify.decision.decide.decide`` (observability of ``(C, A)``) on the same
plant and ``ϖ``, as ratios of medians (target: at most 1.5); every call starts cold (the
decision caches are cleared), after one warm-up round over all plants (the shared caches of
the cyclotomic tests).  Then, on the same plants, the duration-bound thresholds: detectability's
and stabilizability's ``ν*`` (:mod:`verify.actuation.duration`) beside the sensor channel's
``ν_d*`` (:func:`verify.worsttime.duration.nu_d_threshold`), as ratios of medians.  Then ring consensus ``n = 32, 64`` (``--ring N``: up to 512)
``max_varpi``: controllability of ``(A, B)`` beside observability of ``(C, A)``.

Run ``python tests/benchmarks/bench_actuation.py [--json] [--plants K] [--seed S] [--ring N ...]``.
Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time
from pathlib import Path

import verify  # noqa: E402,F401  (the package, before tests/ joins the path)

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))   # tests/ (for oracles)
sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_decide import random_cycle_plant  # noqa: E402
from verify.actuation.decide import decide_actuation, max_varpi_actuation  # noqa: E402
from verify.actuation.duration import actuation_nu_d_threshold  # noqa: E402
from verify.worsttime.duration import nu_d_threshold  # noqa: E402
from verify.decision.decide import _prepared_from_key, decide, max_varpi  # noqa: E402
from verify.systems.examples import ring_consensus  # noqa: E402

__all__ = ["main"]

MODES = ("reachability", "controllability", "stabilizability", "detectability")


def _cold(fn):
    _prepared_from_key.cache_clear()
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def plants_table(count: int, seed: int) -> dict:
    rng = random.Random(seed)
    cases = []
    for _ in range(count):
        n = rng.randint(2, 10)
        A, C = random_cycle_plant(rng, n)
        cases.append((A, C, rng.randint(0, 3)))
    times = {m: [] for m in ("observability",) + MODES}
    for rnd in range(2):                # round 0 warms the shared caches (cyclotomic tests)
        for A, C, varpi in cases:
            B = C.transpose()
            t = _cold(lambda: decide(A, C, varpi))
            if rnd:
                times["observability"].append(t)
            for mode in MODES:
                M = C if mode == "detectability" else B
                t = _cold(lambda: decide_actuation(A, M, varpi, mode))
                if rnd:
                    times[mode].append(t)
    base = statistics.median(times["observability"])
    return {m: {"median_ms": round(1e3 * statistics.median(t), 3),
                "ratio_to_observability": round(statistics.median(t) / base, 3)}
            for m, t in times.items()}


def threshold_table(count: int, seed: int) -> dict:
    rng = random.Random(seed)
    cases = []
    for _ in range(count):
        n = rng.randint(2, 10)
        A, C = random_cycle_plant(rng, n)
        rng.randint(0, 3)                 # the varpi draw of plants_table: the same plants
        cases.append((A, C))
    times = {"observability": [], "detectability": [], "stabilizability": []}
    for rnd in range(2):
        for A, C in cases:
            runs = {"observability": lambda: nu_d_threshold(A, C),
                    "detectability": lambda: actuation_nu_d_threshold(A, C, "detectability"),
                    "stabilizability": lambda: actuation_nu_d_threshold(A, C.transpose(), "stabilizability")}
            for mode, fn in runs.items():
                t = _cold(fn)
                if rnd:
                    times[mode].append(t)
    base = statistics.median(times["observability"])
    return {m: {"median_ms": round(1e3 * statistics.median(t), 3),
                "ratio_to_observability": round(statistics.median(t) / base, 3)}
            for m, t in times.items()}


def ring_table(sizes) -> list[dict]:
    rows = []
    for n in sizes:
        s = ring_consensus(n, "1/3", (0, 1))
        B = s.C.transpose()
        obs = _cold(lambda: max_varpi(s.A, s.C))
        con = _cold(lambda: max_varpi_actuation(s.A, B, "controllability"))
        rows.append({"n": n, "observability_s": round(obs, 4), "controllability_s": round(con, 4),
                     "ratio": round(con / obs, 3)})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--plants", type=int, default=40)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--ring", type=int, nargs="*", default=[32, 64])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    result = {"plants": plants_table(args.plants, args.seed),
              "thresholds": threshold_table(args.plants, args.seed), "rings": ring_table(args.ring)}
    if args.json:
        print(json.dumps(result, indent=2))
        return 0
    print(f"{'mode':18} {'median ms':>10} {'ratio to observability':>24}")
    for mode, row in result["plants"].items():
        print(f"{mode:18} {row['median_ms']:>10} {row['ratio_to_observability']:>24}")
    print(f"\n{'duration threshold':18} {'median ms':>10} {'ratio to observability':>24}")
    for mode, row in result["thresholds"].items():
        print(f"{mode:18} {row['median_ms']:>10} {row['ratio_to_observability']:>24}")
    print(f"\n{'ring n':>6} {'observability s':>16} {'controllability s':>18} {'ratio':>7}")
    for row in result["rings"]:
        print(f"{row['n']:>6} {row['observability_s']:>16} {row['controllability_s']:>18} {row['ratio']:>7}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
