"""Eigenvalue root-of-unity structure of a plant: assump:diagonal, assump:single_output, thm:prime bounds.

Prints the classes of eigenvalues whose ratios are roots of unity (size n_j, exponent
zeta_j, residues a_{j,l} relative to lambda_j, the minimal polynomial of lambda_j and an
enclosure), the eigenvalue-ratio period L, whether assump:diagonal and
assump:single_output hold (with the reason when not), and the DoS-duration bounds of
thm:prime (nu_d < 1/zeta) and, for a single class, of lem:one_cycle
(nu_d < (zeta_1 - n_1 + 1)/zeta_1).  The time bound of thm:prime involves a constant
Z(A,C) that the paper does not give; it is reported as unknown.  With --duration PI,NU
the lem:one_cycle time (ell_e + 1) * zeta_1 is computed exactly.

Exit 0 when assump:diagonal holds, 1 when it does not, 2 on bad input, 3 when the
--timeout (default 60 s; it covers reading the system, the factorizations, the period
and the enclosures) runs out; with --json the partial statistics are printed then.

JSON keys: system, n, period, diagonalizable, classes (each: size, zeta, residues,
lambda_minpoly, lambda_minpoly_coeffs, lambda, eigenvalues), assumption_diagonal, reason,
single_output, observable, zeta, bounds (applies, thm_prime, one_cycle, duration, exact).
bounds.exact (numeric plants with n <= 64, or any n with --duration; else null): the exact nu_d*
(as 'dosbench decide --nu-d-threshold' computes it) beside the paper's
conditions ({nu_d_threshold, threshold_included, witness_residues, period, region, duration}: with
--duration the exact verdict, worst time and pattern, or a certificate).

JSON key actuation (numeric plants with n <= 64, else null): max_varpi of detectability and,
with B, of reachability, controllability and stabilizability under lost control packets, the
worst reachability time without losses and with at most 1 in a row, and nu_d* of
reachability (the dual's, invertible A).

A parametric system without --at: the generic structure and the conditions R_m(p) for
parameter values of degree <= --degree D.  With --at at a real
algebraic point (root:...) the structure is that of A(alpha) over Q(alpha) itself, not of
its rational realization (whose eigenvalues are all the Galois conjugates; the proof is on
the explanation page "Deciding at scale, and the eigenvalue structure").
"""

from __future__ import annotations

from fractions import Fraction

from verify.runtime.budget import time_limit
from dosbench.cli.commands._common import (add_json_argument, add_system_argument, add_timeout_argument,
                                     parse_timeout, print_json)
from verify.actuation.structure_document import EXACT_MAX_N, document_of_structure
from verify.exact.numbers import format_rational
from verify.observability.structure import (eigenvalue_structure, eigenvalue_structure_at, format_polynomial,
                              one_cycle_max_varpi)
from dosbench.cli.commands._params import add_at_argument, load_family_arg, load_system_arg
from dosbench.cli.commands._family import add_degree_argument, is_family, run_family_structure

__all__ = ["add_arguments", "run"]


def add_arguments(parser) -> None:
    add_system_argument(parser)
    add_at_argument(parser)
    add_degree_argument(parser)
    parser.add_argument("--duration", metavar="PI,NU",
                        help="DoS duration bound (assump:duration) Pi_d,nu_d, e.g. 2,1/10: "
                             "evaluate the lem:one_cycle time bound")
    add_timeout_argument(parser)
    add_json_argument(parser)


def _fr(x: Fraction) -> str:
    return format_rational(x)


def _structure(args, stats: dict):
    """``(system-like, Structure)``: at an irrational point of a family, over ``Q(α)`` itself.

    At a real algebraic point of degree ``d >= 2`` the rational realization (``nd x nd``)
    has the eigenvalues of every Galois conjugate, so the structure is computed for the
    matrix over ``Q(α)`` (:func:`verify.observability.structure.eigenvalue_structure_at`).
    """
    from types import SimpleNamespace

    family = load_family_arg(args)
    if hasattr(family, "parameters") and args.at is not None:
        from verify.symbolic.points import evaluate_at, point_text

        point = family.point(args.at)
        if any(not v.is_rational for v in point.values()):
            rows_A, alpha, _ = evaluate_at(family.A, point)
            rows_C = evaluate_at(family.C, point)[0]
            stats.update(stage="eigenvalue structure over Q(alpha)", n=family.n, degree=alpha.degree)
            s = eigenvalue_structure_at(rows_A, alpha, rows_C)
            return SimpleNamespace(name=f"{family.name} at {point_text(point)}", outputs=family.C.rows), s
        system = family.at(point)
    else:
        system = load_system_arg(args) if hasattr(family, "parameters") else family
    stats.update(stage="eigenvalue structure", n=system.n)
    return system, eigenvalue_structure(system.A, system.C)


def run(args) -> int:
    if is_family(args):
        return run_family_structure(args)
    duration = None
    if args.duration is not None:
        from verify.dos.parameters import read_bound

        duration = read_bound("duration", args.duration, "argument --duration", text=True)
    timeout = parse_timeout(args.timeout)
    stats = {"stage": "reading the system"}
    with time_limit(timeout, what="structure", stats=lambda: dict(stats)):
        system, s = _structure(args, stats)
        exact_plant = getattr(system, "A", None) is not None and not hasattr(system, "parameters")
        plant = dict(A=system.A, B=system.B, C=system.C) if exact_plant else {}
        data = document_of_structure(s, system.name, duration=duration, stats=stats,
                                     where="argument --duration", **plant)
    if args.json:
        print_json(data)
        return 0 if s.assumption_diagonal else 1

    b = s.bounds
    dur_json, exact, actuation = data["bounds"]["duration"], data["bounds"]["exact"], data["actuation"]
    flags = ["diagonalizable" if s.diagonalizable else "NOT diagonalizable",
             {True: "single output", False: f"{system.outputs} outputs", None: ""}[s.single_output],
             {True: "observable", False: "NOT observable", None: ""}[s.observable]]
    print(f"{system.name}: n = {s.n}, eigenvalue-ratio period L = {s.period}, "
          + ", ".join(f for f in flags if f))
    print(f"classes of nonzero eigenvalues with root-of-unity ratios ({len(s.classes)}):")
    for i, c in enumerate(s.classes, 1):
        poly = format_polynomial(c.lambda_minpoly)
        if len(poly) > 80:
            poly = f"of degree {len(c.lambda_minpoly) - 1}, {len(poly)} characters: see --json"
        print(f"  {i}. size {c.size}, zeta {c.zeta}, residues {{{', '.join(map(str, c.residues))}}}, "
              f"lambda = {c.lambda_enclosure} (minimal polynomial {poly})")
    if s.assumption_diagonal:
        print(f"assump:diagonal: holds, zeta = lcm(zeta_j) = {s.zeta}")
    else:
        print(f"assump:diagonal: FAILS: {s.reason}")
    print(f"assump:single_output: {'holds' if s.single_output else 'FAILS'}")
    if b.thm_prime_nu_d is not None:
        z = s.zeta
        missing = [name for name, ok in (("assump:single_output", s.single_output),
                                         ("assump:observability", s.observable)) if not ok]
        pre = "" if b.applies else f"(not applicable: {' and '.join(missing)} fail) "
        print(f"thm:prime: {pre}(C2) holds in finite time if nu_d < {_fr(b.thm_prime_nu_d)}; by time "
              f"(ell_e + 1)*{z} with ell_e <= (Pi_d + Z(A,C))/(1 - {z}*nu_d), "
              "Z(A,C) unknown (the paper gives no value)")
    if b.one_cycle_nu_d is not None:
        c = s.classes[0]
        print(f"lem:one_cycle (single block): nu_d < {_fr(b.one_cycle_nu_d)}; ell_e <= Pi_d/"
              f"({c.zeta - c.size + 1} - {c.zeta}*nu_d); full column rank by (ell_e + 1)*{c.zeta}")
        if b.applies:
            mv = one_cycle_max_varpi(c.zeta, c.size)
            print(f"lem:one_cycle + thm:evans: observable under at most varpi consecutive losses "
                  f"iff varpi <= {mv}" if mv != "unbounded" else
                  "lem:one_cycle + thm:evans: observable under every finite number of consecutive losses")
    if dur_json is not None:
        line = f"with Pi_d = {dur_json['Pi_d']}, nu_d = {dur_json['nu_d']}:"
        if dur_json["thm_prime_condition"] is not None:
            line += f" thm:prime condition {'holds' if dur_json['thm_prime_condition'] else 'fails'};"
        if b.one_cycle_nu_d is not None:
            oc = dur_json["one_cycle"]
            line += (" lem:one_cycle condition fails" if oc is None else
                     f" lem:one_cycle: ell_e = {oc['ell_e']}, full column rank by k = {oc['time']}")
        print(line)
    if exact is not None:
        from dosbench.cli.commands._duration import exact_lines

        print("\n".join(exact_lines(exact)))
    elif exact_plant:
        print(f"exact nu_d*: not computed for n > {EXACT_MAX_N} without --duration "
              f"(dosbench decide {args.system} --nu-d-threshold)")
    if actuation is not None:
        mv = ", ".join(f"{m} {v}" for m, v in actuation["max_varpi"].items())
        print(f"actuation channel and detectability (max_varpi): {mv}")
        if actuation["worst_time"] is not None:
            wt = actuation["worst_time"]
            th = actuation["nu_d_threshold"]
            print(f"  worst reachability time: {wt['varpi_0']} without losses, "
                  f"{'infinite' if wt['varpi_1'] is None else wt['varpi_1']} with at most 1 in a row"
                  + ("" if th is None else f"; reachable for every Pi_d iff nu_d "
                     f"{'<=' if th['included'] else '<'} {th['value']}"))
    return 0 if s.assumption_diagonal else 1
