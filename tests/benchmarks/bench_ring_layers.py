"""Why the exact worst-time search explodes on rings, and what the certified lower bound gives.

For ring consensus ``A = I - 2/7 Lap(C_n)`` measured at agents 0, 1, 3 under ϖ = 2:

* the post-reception exploration modulo p (:class:`verify.worsttime.explore_modp.RunsModP`, the
  search ``worst-time --varpi`` runs): states per depth (the layers: the states first reached
  after a reception at that time, by paths of the explored graph), the total, and the growth
  factor of the total per ``--step`` agents;
* on a sample of the largest layer (``--sample`` states), every pair compared by containment
  modulo p (``W ⊆ W'`` iff ``rank [W; W'] = dim W'``): the number of comparable pairs;
* the certified lower bound (:func:`verify.decision.periodic_bound.periodic_lower_bound`) beside
  the exact worst time, and its cost alone on the rings out of the search's reach
  (``--bound-rings``, e.g. 96:3,256:2).

Run ``python tests/benchmarks/bench_ring_layers.py [--rings 24,32,40,48] [--limit S] [--json]``.
Not a test: nothing asserts a time; the bound is compared with the exact worst time.
"""

from __future__ import annotations

import argparse
import json
import random
import time

import verify.runtime.budget  # noqa: F401 - the package, before tests/ is on the path
from verify.decision.periodic_bound import periodic_lower_bound
from verify.runtime.budget import time_limit
from verify.runtime.errors import BudgetExhausted
from verify.systems.examples import ring_consensus
from verify.worsttime.explore_modp import PRIMES, RunsModP
from verify.worsttime.explore_state import RESOLVED


def layers_of(ex: RunsModP) -> dict[int, set[int]]:
    """Time -> the states reached right after a reception at that time (edges of length j + 1)."""
    layers: dict[int, set[int]] = {0: {0}}
    t = 0
    while t <= max(layers):
        for i in layers.get(t, ()):
            for j, child in ex.succ[i] or ():
                if child != RESOLVED:
                    layers.setdefault(t + j + 1, set()).add(child)
        t += 1
    return layers


def comparable_pairs(ex: RunsModP, states: list[int]) -> tuple[int, int]:
    """(pairs compared, pairs where one subspace contains the other), modulo p."""
    import flint

    pairs = comparable = 0
    for x in range(len(states)):
        for y in range(x + 1, len(states)):
            a, b = states[x], states[y]
            if ex.dims[a] > ex.dims[b]:
                a, b = b, a
            Wa, Wb = ex.mats[a], ex.mats[b]
            both = flint.nmod_mat(Wa.nrows() + Wb.nrows(), ex.n,
                                  [int(v) for v in Wa.entries() + Wb.entries()], ex.p)
            pairs += 1
            comparable += both.rank() == ex.dims[b]
    return pairs, comparable


def ring_row(n: int, varpi: int, limit: float, sample: int) -> dict:
    s = ring_consensus(n, "2/7", [0, 1, 3])
    t0 = time.monotonic()
    bound = periodic_lower_bound(s.A, s.C, varpi)
    t_bound = time.monotonic() - t0
    ex = RunsModP(s.A, s.C, varpi, PRIMES[0], max_states=None, progress=None)
    t0 = time.monotonic()
    worst = None
    try:
        with time_limit(limit):
            out = ex.run()
        worst = None if out is None else out[0]
    except BudgetExhausted:
        pass
    seconds = time.monotonic() - t0
    layers = layers_of(ex)
    sizes = {t: len(v) for t, v in sorted(layers.items()) if v}
    largest = max(layers, key=lambda t: len(layers[t]))
    rng = random.Random(n)
    chosen = sorted(layers[largest])
    chosen = rng.sample(chosen, min(sample, len(chosen)))
    pairs, comparable = comparable_pairs(ex, chosen)
    return {"n": n, "varpi": varpi, "states": len(ex.mats), "finished": worst is not None,
            "seconds": round(seconds, 3), "worst_time": worst, "lower_bound": bound.lower_bound,
            "lower_bound_pattern": bound.pattern_text(), "bound_seconds": round(t_bound, 4),
            "layer_sizes": sizes, "largest_layer": [largest, len(layers[largest])],
            "pairs_compared": pairs, "comparable_pairs": comparable}


def bound_row(n: int, varpi: int) -> dict:
    s = ring_consensus(n, "2/7", [0, 1, 3])
    t0 = time.monotonic()
    b = periodic_lower_bound(s.A, s.C, varpi)
    return {"n": n, "varpi": varpi, "lower_bound": b.lower_bound, "pattern": b.pattern_text(),
            "certified_by": b.certified_by, "seconds": round(time.monotonic() - t0, 3),
            "rank_count": (varpi + 1) * -(-n // 3)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rings", default="24,32,40,48", help="ring sizes for the exploration")
    parser.add_argument("--varpi", type=int, default=2)
    parser.add_argument("--limit", type=float, default=50.0, help="seconds per exploration")
    parser.add_argument("--sample", type=int, default=120, help="states of the largest layer compared")
    parser.add_argument("--bound-rings", default="96:3,256:2", help="n:varpi for the bound alone")
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    rows = [ring_row(int(n), args.varpi, args.limit, args.sample) for n in args.rings.split(",") if n]
    bounds = [bound_row(int(x.split(":")[0]), int(x.split(":")[1]))
              for x in args.bound_rings.split(",") if x]
    if args.json:
        print(json.dumps({"rings": rows, "bounds": bounds}, indent=2))
        return 0
    print(f"{'n':>4} {'states':>8} {'growth':>7} {'time s':>7} {'worst':>6} {'bound':>6} "
          f"{'largest layer':>14} {'comparable/pairs':>17}")
    previous = None
    for r in rows:
        growth = "" if previous is None else f"x{r['states'] / previous:.1f}"
        previous = r["states"]
        worst = r["worst_time"] if r["finished"] else "-"
        print(f"{r['n']:>4} {r['states']:>8} {growth:>7} {r['seconds']:>7} {worst!s:>6} "
              f"{r['lower_bound']:>6} {'t=%d: %d' % tuple(r['largest_layer']):>14} "
              f"{'%d/%d' % (r['comparable_pairs'], r['pairs_compared']):>17}")
        print("      layers:", " ".join(f"{t}:{k}" for t, k in r["layer_sizes"].items()))
    for b in bounds:
        print(f"bound ring {b['n']} varpi {b['varpi']}: at least {b['lower_bound']} by {b['pattern']} "
              f"({b['certified_by']}; rank count {b['rank_count']}), {b['seconds']} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
