"""Benchmark of the cyclotomic rank test and the eigenvalue structure analysis (issue 5).

Measures, in one run, with ratios against baselines measured in the same run:

* rank of the 12x12 generalized Vandermonde [w^(a b)], a = b = 0..11, over Q(w_13):
  the modular certificate (``cyclotomic_rank``, target 1 ms) against the exact
  elimination in Q[x]/Phi_13 (``exact_rank``, target 50 ms), which is also reported as a
  measurement of its own;
* the first (cold) modular call, which includes finding the prime q = 1 (mod 13) and an
  element of order 13 (cached afterwards);
* ``eigenvalue_structure_at`` at ``k = √2`` (n = 6 over ``Q(√2)``) against
  ``eigenvalue_structure`` of its 12 × 12 rational realization (which answers another
  question: the period of all Galois conjugates);
* ``eigenvalue_structure`` at n = 10 (target 200 ms) on a unimodularly conjugated block
  plant (P_5 + 2 companion(Phi_5) + 3) and on a random integer matrix, against
  ``eigenvalue_ratio_period`` alone (the shared exact part it builds on) and against
  ``numpy.linalg.eigvals`` (floats: no verdict, only a speed reference).

Run ``python tests/benchmarks/bench_structure.py [--json] [--repeat K]``.  Not a test:
nothing here asserts a time.
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import flint  # noqa: E402
from _timing import median_seconds  # noqa: E402

from verify.exact.cyclotomic import cyclotomic_rank, exact_rank, generalized_vandermonde  # noqa: E402
from verify.exact.matrices import exact_matrix, matrix_to_numpy  # noqa: E402
from verify.exact.periods import eigenvalue_ratio_period  # noqa: E402
from verify.observability.structure import eigenvalue_structure  # noqa: E402

__all__ = ["main"]


def bench_vandermonde(repeat):
    V = generalized_vandermonde(13, list(range(12)), list(range(12)))
    t0 = time.perf_counter()
    first = cyclotomic_rank(V, 13)
    cold = time.perf_counter() - t0
    exact = exact_rank(V, 13)
    assert first.method == "modular" and first.rank == exact.rank == 12
    t_mod = median_seconds(lambda: cyclotomic_rank(V, 13), repeat * 10)
    t_exact = median_seconds(lambda: exact_rank(V, 13), repeat)
    return [
        {"name": "vandermonde 12x12 Q(w13) modular", "ours_ms": 1e3 * t_mod, "target_ms": 1.0,
         "baseline": "exact Q[x]/Phi_13", "baseline_ms": 1e3 * t_exact, "speedup": t_exact / t_mod,
         "rank": first.rank, "prime": first.prime},
        {"name": "vandermonde 12x12 Q(w13) exact", "ours_ms": 1e3 * t_exact, "target_ms": 50.0,
         "baseline": "modular certificate", "baseline_ms": 1e3 * t_mod, "speedup": t_mod / t_exact,
         "rank": exact.rank},
        {"name": "vandermonde modular, cold call", "ours_ms": 1e3 * cold, "target_ms": None,
         "baseline": "warm modular call", "baseline_ms": 1e3 * t_mod, "speedup": t_mod / cold},
    ]


def _block_plant(rng):
    P5 = [[1 if j == (i + 1) % 5 else 0 for j in range(5)] for i in range(5)]
    phi5 = [[0, 0, 0, -2], [2, 0, 0, -2], [0, 2, 0, -2], [0, 0, 2, -2]]      # 2 companion(Phi_5)
    n = 10
    M = flint.fmpq_mat(n, n)
    for i in range(5):
        for j in range(5):
            M[i, j] = P5[i][j]
    for i in range(4):
        for j in range(4):
            M[5 + i, 5 + j] = phi5[i][j]
    M[9, 9] = 3
    U = _unimodular(rng, n)
    return U * M * U.inv()


def bench_structure(rng, repeat):
    import numpy as np

    rows = []
    plants = {
        "block plant": _block_plant(rng),
        "random integer": exact_matrix([[rng.randint(-3, 3) for _ in range(10)] for _ in range(10)]),
    }
    for label, A in plants.items():
        s = eigenvalue_structure(A)
        An = matrix_to_numpy(A)
        t_struct = median_seconds(lambda: eigenvalue_structure(A), repeat)
        t_period = median_seconds(lambda: eigenvalue_ratio_period(A), repeat)
        t_numpy = median_seconds(lambda: np.linalg.eigvals(An), repeat * 10)
        rows.append({"name": f"structure n=10, {label}", "ours_ms": 1e3 * t_struct, "target_ms": 200.0,
                     "baseline": "eigenvalue_ratio_period", "baseline_ms": 1e3 * t_period,
                     "speedup": t_period / t_struct, "numpy_eigvals_ms": 1e3 * t_numpy,
                     "classes": len(s.classes), "period": s.period,
                     "assumption_diagonal": s.assumption_diagonal})
    return rows


def _unimodular(rng, n):
    U = flint.fmpq_mat(n, n)
    for i in range(n):
        U[i, i] = 1
    for _ in range(12):
        i, j = rng.randrange(n), rng.randrange(n)
        if i != j:
            E = flint.fmpq_mat(n, n)
            for t in range(n):
                E[t, t] = 1
            E[i, j] = rng.choice([-1, 1])
            U = U * E
    return U


def bench_structure_at(rng, repeat):
    """``eigenvalue_structure_at`` at k = sqrt 2 (n = 6) against the structure of the realization."""
    from verify.exact.algebraic import real_roots, restrict_scalars
    from verify.observability.structure import eigenvalue_structure_at

    sqrt2 = real_roots(flint.fmpz_poly([-2, 0, 1]))[1]
    mu = flint.fmpq_poly(sqrt2.minimal_polynomial)
    x, zero = flint.fmpq_poly([0, 1]), flint.fmpq_poly(0)
    n = 6
    # sqrt2 P_3 (+) (1 + sqrt2) P_2 (+) [1], unimodular conjugate
    K = [[zero] * n for _ in range(n)]
    for i in range(3):
        K[i][(i + 1) % 3] = x
    K[3][4] = K[4][3] = 1 + x
    K[5][5] = flint.fmpq_poly(1)
    U = _unimodular(rng, n)
    Ui = U.inv()
    rows = [[sum((flint.fmpq(U[i, a]) * K[a][b] * flint.fmpq(Ui[b, j]) for a in range(n) for b in range(n)),
                 zero) % mu for j in range(n)] for i in range(n)]
    realization = restrict_scalars(rows, mu)
    s = eigenvalue_structure_at(rows, sqrt2)
    r = eigenvalue_structure(realization)
    t_at = median_seconds(lambda: eigenvalue_structure_at(rows, sqrt2), repeat)
    t_real = median_seconds(lambda: eigenvalue_structure(realization), repeat)
    return [{"name": "structure at k=sqrt2, n=6 (d=2)", "ours_ms": 1e3 * t_at, "target_ms": None,
             "baseline": "structure of realization", "baseline_ms": 1e3 * t_real,
             "speedup": t_real / t_at, "period": s.period, "realization_period": r.period,
             "classes": len(s.classes), "realization_classes": len(r.classes)}]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--repeat", type=int, default=15, help="repetitions per measurement (median)")
    parser.add_argument("--seed", type=int, default=2026)
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    rows = bench_vandermonde(args.repeat) + bench_structure(rng, args.repeat) + bench_structure_at(rng, args.repeat)
    for row in rows:
        row["within_target"] = None if row["target_ms"] is None else row["ours_ms"] <= row["target_ms"]
    if args.json:
        print(json.dumps({"benchmark": "cyclotomic rank and eigenvalue structure", "rows": rows}, indent=2))
        return 0
    print(f"{'measurement':<36} {'ours ms':>9} {'target':>7} {'baseline':<24} {'base ms':>9} {'ratio':>8}")
    for r in rows:
        target = "-" if r["target_ms"] is None else f"{r['target_ms']:.1f}"
        print(f"{r['name']:<36} {r['ours_ms']:>9.3f} {target:>7} {r['baseline']:<24} "
              f"{r['baseline_ms']:>9.3f} {r['speedup']:>7.2f}x")
    for r in rows:
        if "realization_period" in r:
            print(f"  {r['name']}: period {r['period']} with {r['classes']} classes (the realization: period "
                  f"{r['realization_period']}, {r['realization_classes']} classes)")
        if "numpy_eigvals_ms" in r:
            print(f"  {r['name']}: numpy.linalg.eigvals (floats, no verdict) {r['numpy_eigvals_ms']:.3f} ms; "
                  f"{r['classes']} classes, L = {r['period']}, assump:diagonal {r['assumption_diagonal']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
