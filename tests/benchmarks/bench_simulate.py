"""Benchmark of the vectorized closed-loop simulator (issue 6).

Workload: the Section V batch reactor, the ``coro:simle_case`` coder
(``estimate-contractive``, ``N = 71``, combined zoom-out/zoom-in scheme with
``E^x_0 = 0.01``, ``kappa = 0.01``), random initial states ``|x_0| <= 1`` and
random admissible DoS patterns with ``(Pi_d, nu_d) = (2, 0.1)`` (attack
probability 1/2 whenever admissible), 10,000 trajectories x 200 steps.

Measured in one run:

* ``simulate_batch`` on the whole workload (target 2 s), including or excluding
  the per-step recording of ``x``, ``xhat``, ``q``;
* the baseline: the per-trajectory Python loop :func:`model.control.simulate.simulate`
  (separate encoder/decoder objects) on a subset of the same trajectories,
  extrapolated linearly to the full count; the ratio loop/batch is the speed-up
  (target >= 30x).  The batch and loop results on the subset are compared bit
  for bit.

Run ``python tests/benchmarks/bench_simulate.py [--json] [--count 10000]
[--steps 200] [--subset 200] [--seed S]``.  Not a test: nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np

from model.control.coders import make_coders
from model.control.attackers import random_admissible_patterns
from verify.dos.models import DosConstraints
from model.control.plant import design_gains
from model.control.simulate import simulate, simulate_batch
from verify.systems.files import load_system

__all__ = ["main"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=10_000)
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--subset", type=int, default=200, help="trajectories run by the Python loop")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    design = design_gains(load_system("batch_reactor"))
    cfg = make_coders(design, "estimate-contractive", 71, E0=0.01)
    setup = time.perf_counter() - t0
    rng = np.random.default_rng(args.seed)
    x0s = rng.uniform(-1, 1, size=(args.count, design.n))
    constraints = DosConstraints(duration=(2, "0.1"))
    t0 = time.perf_counter()
    pats = random_admissible_patterns(constraints, args.steps, args.count, p=0.5, seed=args.seed)
    t_patterns = time.perf_counter() - t0

    t0 = time.perf_counter()
    full = simulate_batch(cfg, x0s, sigma=pats, record_states=True)
    t_batch = time.perf_counter() - t0
    t0 = time.perf_counter()
    lean = simulate_batch(cfg, x0s, sigma=pats, record_states=False)
    t_lean = time.perf_counter() - t0

    sub = min(args.subset, args.count)
    t0 = time.perf_counter()
    loops = [simulate(cfg, x0s[i], sigma=pats[i], steps=args.steps) for i in range(sub)]
    t_loop_sub = time.perf_counter() - t0
    t_loop = t_loop_sub * args.count / sub
    identical = all(np.array_equal(full.x[i], r.x, equal_nan=True)
                    and np.array_equal(full.E_R[i], r.E_R, equal_nan=True)
                    and bool(full.converged[i]) == r.converged for i, r in enumerate(loops))
    assert np.array_equal(full.E_R, lean.E_R, equal_nan=True)

    result = {
        "workload": {"system": "batch_reactor", "scheme": "estimate-contractive", "N": 71,
                     "dos": [2, 0.1], "trajectories": args.count, "steps": args.steps},
        "setup_s": setup,
        "patterns_s": t_patterns,
        "batch_s": t_batch,
        "batch_no_states_s": t_lean,
        "loop_subset": sub,
        "loop_subset_s": t_loop_sub,
        "loop_extrapolated_s": t_loop,
        "speedup": t_loop / t_batch,
        "speedup_no_states": t_loop / t_lean,
        "batch_equals_loop_on_subset": identical,
        "converged_fraction": float(np.mean(full.converged)),
        "diverged": int(np.sum(full.diverged)),
        "targets": {"batch_s": 2.0, "speedup": 30.0},
    }
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"batch reactor, coro:simle_case, N = 71, DoS (2, 0.1) random admissible, "
              f"{args.count} x {args.steps} steps")
        rows = [
            ("design + coders (once)", setup, ""),
            ("random admissible patterns", t_patterns, ""),
            ("simulate_batch (records x, xhat, q)", t_batch, "target 2 s"),
            ("simulate_batch (bounds only)", t_lean, ""),
            (f"Python loop, {sub} trajectories", t_loop_sub, ""),
            (f"Python loop, extrapolated to {args.count}", t_loop, "baseline"),
        ]
        for name, t, note in rows:
            print(f"  {name:<42} {t:9.3f} s  {note}")
        print(f"  speed-up loop/batch: {t_loop / t_batch:.1f}x (bounds only: {t_loop / t_lean:.1f}x), "
              f"target >= 30x")
        print(f"  batch == loop on the subset (bit for bit): {identical}")
        print(f"  converged: {100 * np.mean(full.converged):.1f} % of runs, "
              f"diverged: {int(np.sum(full.diverged))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
