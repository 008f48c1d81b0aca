"""List the embedded example systems (name, time, dimensions, description).

Every command that takes SYSTEM accepts these names as well as file paths.
"""

from __future__ import annotations

from verify.commands._common import add_json_argument, print_json
from verify.systems import embedded_systems, load_system

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    add_json_argument(parser)


def run(args) -> int:
    rows = []
    for name in embedded_systems():
        s = load_system(name, allow_parameters=True)
        rows.append({"name": name, "time": s.time, "n": s.n, "inputs": s.inputs,
                     "outputs": s.outputs, "description": s.description})
    if args.json:
        print_json({"systems": rows})
        return 0
    width = max(len(r["name"]) for r in rows)
    for r in rows:
        print(f"{r['name']:<{width}}  {r['time']:<10}  n={r['n']} m={r['inputs']} p={r['outputs']}  "
              f"{r['description']}")
    return 0
