"""Exact rank of the generalized observability matrix O({s_m}) (eq:Obs_matrix_DoS).

O({s_m}) stacks C A^(s_m - s_0) for the received times s_0 < s_1 < ... given by
--times; condition (C2) of Section IV-A asks for full column rank. Exit 0 when
O({s_m}) has full column rank, 1 when it does not, 2 on bad input.

JSON keys: system, n, times, rank, full_column_rank.
"""

from __future__ import annotations

from verify.commands._common import add_json_argument, add_system_argument, parse_int_list, print_json
from verify.matrices import rank
from verify.observability import generalized_observability_matrix, parse_times
from verify.systems import load_system

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    add_system_argument(parser)
    parser.add_argument("--times", required=True, metavar="S0,S1,...",
                        help="received time steps, strictly increasing, e.g. 0,2,3,7")
    add_json_argument(parser)


def run(args) -> int:
    times = parse_times(parse_int_list(args.times, "argument --times"))
    system = load_system(args.system)
    r = rank(generalized_observability_matrix(system.A, system.C, times))
    full = r == system.n
    if args.json:
        print_json({"system": system.name, "n": system.n, "times": times, "rank": r,
                    "full_column_rank": full})
    else:
        print(f"{system.name}: rank O({{{', '.join(map(str, times))}}}) = {r} of n = {system.n}: "
              f"{'full column rank' if full else 'NOT full column rank'}")
    return 0 if full else 1
