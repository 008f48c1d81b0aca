"""Simulate the quantized closed loop under DoS (zoom-out, then zoom-in), Section V.

Schemes: estimate-general = thm:state_conv, estimate-contractive =
coro:simle_case, origin-general = thm:state_conv_origin, origin-contractive =
coro:simle_case_origin.  The growth constants come from model.conditions with
the Section V choice of R (override with --R).  The zoom-out stage
(Section IV-A; --zoom-out consecutive|general|redundant, or none for a
zoom-in-only run with |x0| <= E0) needs an odd N.

A run "converged" when it did not diverge, reached the zoom-in stage, ended with
E_R below its value at the start of zoom-in, and the least-squares slope of
log E_R over the zoom-in steps is negative.  Exit 0 converged, 1 not converged
(or diverged), 2 bad input (nothing written).

--R FILE with a design file (dosbench design -o) uses its [design] K and L
with its R (never the default gains); --L FILE gives L explicitly (a design
file's [design].L or a file with key L); a --L that differs from the design
file's L is refused (exit 2).  A - LC must be Schur (decided exactly).

JSON keys: system, scheme, theorem, N, dos, attacker, steps, steps_simulated
(shorter than steps after a divergence), x0, E0, kappa,
zoom_out, seed, constants, coder (where R, K, L came from: R, K, L,
design_file, certificate), eta, T1, E_T1, bound_times, sigma, stage, x, xhat, u,
q, index, E_R, e_R_norm, attacks, converged, diverged, diverged_step, final_E_R.
"""

from __future__ import annotations

import math
from pathlib import Path

from model.conditions import SCHEMES
from verify.commands._common import (add_json_argument, add_system_argument, parse_rational_pair,
                                     print_json)
from verify.io import write_atomic
from verify.errors import InputError
from verify.numbers import parse_rational

__all__ = ["add_arguments", "run", "ATTACKER_CHOICES"]

ATTACKER_CHOICES = ("greedy", "periodic", "random", "rule18", "lookahead", "pattern", "none")


def add_arguments(parser) -> None:
    add_system_argument(parser)
    parser.add_argument("--scheme", required=True, choices=SCHEMES,
                        help="encoding scheme (zoom-in update rule)")
    parser.add_argument("--N", type=int, required=True, help="quantization level N (odd with zoom-out)")
    parser.add_argument("--dos", action="append", default=[], metavar="KIND=VALUES",
                        help="DoS constraint: duration=PI,NU (assump:duration), frequency=PI,NU "
                             "(assump:freq) or varpi=K (assump:consecutiveDOS); repeatable")
    parser.add_argument("--frequency", metavar="PI,NU", help="same as --dos frequency=PI,NU")
    parser.add_argument("--varpi", metavar="K", help="same as --dos varpi=K")
    parser.add_argument("--attacker", default="rule18", choices=ATTACKER_CHOICES,
                        help="attacker (default rule18 = eq:DoS_rule, greedy in zoom-out)")
    parser.add_argument("--pattern", metavar="BITS",
                        help="explicit attack pattern for --attacker pattern, e.g. 0010011 (1 = DoS)")
    parser.add_argument("--p", default="0.5", help="attack probability of --attacker random")
    parser.add_argument("--period", type=int, default=10, help="period of --attacker periodic")
    parser.add_argument("--width", type=int, default=1, help="attacks per period (periodic)")
    parser.add_argument("--horizon", type=int, default=8, help="look-ahead horizon h <= 12")
    parser.add_argument("--steps", type=int, default=150, help="time steps (default 150)")
    parser.add_argument("--x0", default="0,0.5,0.5,1", help="initial state, comma-separated")
    parser.add_argument("--E0", default="0.01", help="E^x_0 of the zoom-out (or |x0| bound)")
    parser.add_argument("--kappa", default="0.01", help="kappa of eq:E_zoomout_update")
    parser.add_argument("--zoom-out", dest="zoom_out", default="consecutive",
                        choices=("consecutive", "general", "redundant", "none"),
                        help="how the state bound is obtained (Section IV); none = zoom-in only")
    parser.add_argument("--R", default=None,
                        help="R choice (eig-A, eig-ALC, eig-Acl, jordan-..., or a file); "
                             "default the Section V choice of the scheme; a design file "
                             "(dosbench design -o) brings its [design] K and L")
    parser.add_argument("--L", dest="L_file", default=None, metavar="FILE",
                        help="observer gain L from FILE (a design file's [design].L or a file "
                             "with key L); must agree with the L of a design file given to --R")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random attacker")
    parser.add_argument("--plot", metavar="PNG", help="write a plot like fig:stable")
    parser.add_argument("--csv", metavar="CSV", help="write the per-step records as CSV")
    add_json_argument(parser)


def _positive(text: str, name: str) -> float:
    value = float(parse_rational(text, name))
    if not (math.isfinite(value) and value > 0):
        raise InputError(f"{name} must be a number > 0, got {text!r}")
    return value


def _constraints(args):
    from verify.dos import DosConstraints

    duration = frequency = varpi = None
    items = list(args.dos)
    if args.frequency is not None:
        items.append(f"frequency={args.frequency}")
    if args.varpi is not None:
        items.append(f"varpi={args.varpi}")
    for item in items:
        kind, sep, value = item.partition("=")
        if not sep:
            raise InputError(f"--dos expects KIND=VALUES (duration=PI,NU, frequency=PI,NU or "
                             f"varpi=K), got {item!r}")
        if kind == "duration":
            duration = parse_rational_pair(value, "--dos duration")
        elif kind == "frequency":
            frequency = parse_rational_pair(value, "--dos frequency")
        elif kind == "varpi":
            if not value.strip().isdigit():
                raise InputError(f"varpi must be a non-negative integer, got {value!r}")
            varpi = int(value)
        else:
            raise InputError(f"unknown DoS constraint {kind!r} (duration, frequency, varpi)")
    return DosConstraints(duration=duration, frequency=frequency, varpi=varpi)


def _check_output(path: str | None, flag: str) -> None:
    if path is None:
        return
    directory = Path(path).parent if str(Path(path).parent) else Path(".")
    if not directory.is_dir():
        raise InputError(f"{flag} {path}: directory {directory} does not exist")


def _clean(values):
    """Nested lists with NaN/inf replaced by None (JSON has no NaN)."""
    import numpy as np

    arr = np.asarray(values, dtype=float)
    out = arr.tolist()

    def fix(v):
        if isinstance(v, list):
            return [fix(w) for w in v]
        return v if math.isfinite(v) else None
    return fix(out)


def _csv_text(result) -> str:
    import numpy as np

    n, m, p = result.x.shape[1], result.u.shape[1], result.q.shape[1]
    head = (["k", "sigma", "stage"] + [f"x{i+1}" for i in range(n)] + [f"xhat{i+1}" for i in range(n)]
            + [f"u{i+1}" for i in range(m)] + [f"q{i+1}" for i in range(p)]
            + ["index", "E_R", "e_R_norm"])
    lines = [",".join(head)]
    fmt = lambda v: "" if not np.isfinite(v) else repr(float(v))
    for k in range(result.steps):
        row = [str(k), str(int(result.sigma[k])), result.stage[k] or "diverged"]
        row += [fmt(v) for v in result.x[k]] + [fmt(v) for v in result.xhat[k]]
        row += [fmt(v) for v in result.u[k]] + [fmt(v) for v in result.q[k]]
        row += [str(int(result.index[k])), fmt(result.E_R[k]), fmt(result.e_R_norm[k])]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


def run(args) -> int:
    import numpy as np

    from model.coders import ZoomOutSettings, make_coders, zoom_in_constants
    from model.conditions import SCHEME_LABELS
    from model.dos import make_attacker
    from model.simulate import simulate
    from verify.systems import load_system

    # ---- validate everything before computing or writing anything
    if args.N < 1:
        raise InputError(f"--N must be an integer >= 1, got {args.N}")
    if args.steps < 1 or args.steps > 10**6:
        raise InputError(f"--steps must lie in 1..1000000, got {args.steps}")
    constraints = _constraints(args)
    x0 = [float(parse_rational(v.strip(), "--x0")) for v in str(args.x0).split(",")]
    E0 = _positive(args.E0, "--E0")
    kappa = _positive(args.kappa, "--kappa")
    _check_output(args.plot, "--plot")
    _check_output(args.csv, "--csv")
    zoom_out = None if args.zoom_out == "none" else ZoomOutSettings(E0x=E0, kappa=kappa,
                                                                   mode=args.zoom_out)
    options: dict = {}
    kind = args.attacker
    if kind == "random":
        options = {"p": float(parse_rational(args.p, "--p")), "seed": args.seed}
    elif kind == "periodic":
        options = {"period": args.period, "width": args.width}
    elif kind == "lookahead":
        options = {"horizon": args.horizon}
    elif kind == "pattern":
        if not args.pattern or set(args.pattern) - {"0", "1"}:
            raise InputError("--attacker pattern needs --pattern BITS of 0 and 1 (1 = DoS)")
        # the documented flag is an attack pattern (1 = DoS); everything inside is sigma
        options = {"sigma": [1 - int(c) for c in args.pattern]}
    elif kind == "none":
        kind, options = "pattern", {"sigma": []}
    elif args.pattern is not None:
        raise InputError("--pattern is only used with --attacker pattern")
    attacker = make_attacker(kind, constraints, **options)

    system = load_system(args.system)
    if len(x0) != system.n:
        raise InputError(f"--x0 has {len(x0)} entries but {system.name} has n = {system.n}")
    if args.N % 2 == 0 and zoom_out is not None:
        raise InputError(f"--N {args.N} is even; the zoom-out/zoom-in scheme needs an odd N "
                         f"(assump:odd); use an odd N or --zoom-out none")
    from model.design import resolve_coder

    coder = resolve_coder(system, args.scheme, R=args.R, L_file=args.L_file)
    design = coder.design
    constants = zoom_in_constants(design, args.scheme, args.N, R=coder.R)
    cfg = make_coders(design, args.scheme, args.N, E0=E0, zoom_out=zoom_out if zoom_out else False,
                      constants=constants)
    result = simulate(cfg, x0, attacker, steps=args.steps)

    if args.csv:
        write_atomic(args.csv, _csv_text(result))
    if args.plot:
        from model.plotting import plot_run

        plot_run(result, args.plot, title=f"{system.name}, {args.scheme}, N = {args.N}")

    c = cfg.constants
    final = result.final_E_R if math.isfinite(result.final_E_R) else None
    if args.json:
        print_json({
            "system": system.name, "scheme": args.scheme, "theorem": SCHEME_LABELS[args.scheme],
            "N": args.N, "dos": constraints.to_json(), "attacker": attacker.name,
            "steps": args.steps, "steps_simulated": result.steps, "x0": x0, "E0": E0, "kappa": kappa,
            "zoom_out": args.zoom_out, "seed": args.seed,
            # documented keys: a = theta_a, first = theta_0, plain = theta
            "constants": {"a": c.theta_a, "first": c.theta_0, "plain": c.theta,
                          "CR_inv_norm": c.CR_inv_norm, "R_norm": c.R_norm},
            "coder": coder.to_json(),
            "eta": cfg.eta, "T1": result.T1, "E_T1": result.E_T1,
            "bound_times": None if result.bound_times is None else list(result.bound_times),
            "sigma": [int(v) for v in result.sigma], "stage": list(result.stage),
            "x": _clean(result.x), "xhat": _clean(result.xhat), "u": _clean(result.u),
            "q": _clean(result.q), "index": [int(v) for v in result.index],
            "E_R": _clean(result.E_R), "e_R_norm": _clean(result.e_R_norm),
            "attacks": int(np.sum(1 - result.sigma[:len(result.stage)])),
            "converged": result.converged, "diverged": result.diverged,
            "diverged_step": result.diverged_step, "final_E_R": final,
        })
    else:
        attacks = int(np.sum(1 - result.sigma))
        verdict = ("converged" if result.converged else
                   f"DIVERGED at step {result.diverged_step}" if result.diverged else "NOT converged")
        print(f"{system.name}: {args.scheme} ({SCHEME_LABELS[args.scheme]}), N = {args.N}, "
              f"attacker {attacker.name}, {attacks} DoS steps in {args.steps}")
        print(f"  growth a = {c.theta_a:.6g}, first = {c.theta_0:.6g}, plain = {c.theta:.6g}")
        if coder.design_file is not None or args.L_file is not None:
            print(f"  coder: R from {coder.sources['R']}; K from {coder.sources['K']}; "
                  f"L from {coder.sources['L']}")
        if result.T1 is None:
            print("  no state bound obtained (still zooming out)")
        else:
            print(f"  zoom-in from T1 = {result.T1}" +
                  (f" (state bound E_T1 = {result.E_T1:.6g} from times {list(result.bound_times)})"
                   if result.E_T1 is not None else ""))
        print(f"  final E_R = {final if final is None else format(final, '.6g')}: {verdict}")
    return 0 if result.converged else 1
