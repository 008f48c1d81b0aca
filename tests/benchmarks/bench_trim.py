"""Benchmark of the trim of DoS automata (issue 11): linear sink removal against the replaced
quadratic trim (``tests/oracles/trim.py``: ancestors of every node on a cycle), same run.

Inputs: ``periodic("1" * p)`` (one cycle of p nodes: the quadratic trim walks it p times) and
``sliding_window(d, w)``.  Same node sets are checked.  Run
``python tests/benchmarks/bench_trim.py [--json]``.  Not a test: nothing asserts a time.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))          # tests/ (for oracles.trim)
sys.path.insert(0, HERE)

from _timing import median_seconds  # noqa: E402
from oracles.trim import live_nodes  # noqa: E402
from verify.dos.models import periodic, sliding_window, trim  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args()
    rows = []
    for name, G in [("periodic(1^500)", periodic("1" * 500)), ("periodic(1^1000)", periodic("1" * 1000)),
                    ("sliding_window(3, 10)", sliding_window(3, 10)),
                    ("sliding_window(4, 12)", sliding_window(4, 12))]:
        assert set(trim(G).nodes) == live_nodes(G), name
        new = median_seconds(lambda: trim(G), 3)
        old = median_seconds(lambda: live_nodes(G), 1)
        rows.append({"model": name, "nodes": G.number_of_nodes(), "linear_s": round(new, 4),
                     "quadratic_s": round(old, 4), "speedup": round(old / new, 1)})
    if args.json:
        print(json.dumps(rows, indent=2))
    else:
        for r in rows:
            print(f"{r['model']:<24} {r['nodes']:>7} nodes  linear {r['linear_s']:.4f} s  "
                  f"quadratic {r['quadratic_s']:.4f} s  ratio {r['speedup']}x")


if __name__ == "__main__":
    main()
