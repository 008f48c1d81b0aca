"""Rerun the paper's numerical example (Section V) on the embedded batch reactor.

Prints the table  quantity | paper | ours | relative difference  for every
number Section V prints (theta_a, vartheta_a, the N -> infinity limits, the
bounds at N = 71, the nu_f bounds, the zooming-out conditions), writes the
figures fig:Nnud, fig:Nnudf (3-D surface and contour), fig:Nnud_origin and the
four time responses fig:stable, fig:unstable, fig:stable_freq,
fig:unstable_freq as PNG, a self-contained report.html (table and figures
embedded) and report.json.  It also searches (bisection) the DoS duration
(coro:simle_case, N = 71) and frequency (thm:state_conv, nu_d = 0.15) at which
the closed loop under the rule eq:DoS_rule, and under the look-ahead attacker,
stops converging, and reports the decision-procedure facts of the plant
(max_varpi, worst time for varpi = 1..3) when verify/decide.py and
verify/explore.py provide them ("not available" otherwise).

Setup (DESIGN.md, "Facts measured for Section V"): A_c[4,3] = +1.343 (the
paper's -1.343 is a typo), ZOH h = 0.2, K = dlqr(A, B, I, I), L the
predictor-form Kalman gain (noise I, 0.1 I), R = V^-1 with unit-2-norm
eigenvector columns of A - LC (coro:simle_case), A (thm:state_conv), A_cl
(coro:simle_case_origin), rho = varrho(A - LC), M0 and M the sups of
eq:normcond_all.

A row is ok when |ours - paper| <= 2 % of |paper|; a row that is not is shown
as a MISMATCH with its reason.  Exit codes: 0 = every row within 2 %, 1 = some
row is not, 2 = bad input (e.g. --out is a file).

--quick limits the tightness search (fewer bisection steps, shorter horizon)
for tests.  Progress lines go to stderr.

report.json keys: system, setup, rows (list of {quantity, label, paper, ours,
rel_diff, ok, note}), claims, constants, figures, simulations, tightness,
decision, timing ({constants, figures, simulations, tightness, decision,
total} in seconds), all_ok.
"""

from __future__ import annotations

import base64
import html
import json
import math
import sys
import time
from fractions import Fraction
from pathlib import Path

from verify.commands._common import add_json_argument, print_json
from verify.io import write_atomic
from verify.errors import InputError

__all__ = ["add_arguments", "run", "paper_rows", "TOLERANCE", "PAPER_VALUES"]

TOLERANCE = 0.02
N_PAPER = 71
X0 = (0.0, 0.5, 0.5, 1.0)
E0 = 0.01
KAPPA = 0.01
SIM_STEPS = 1000

#: (key, quantity, label, paper value) for every number Section V prints.
PAPER_VALUES = (
    ("theta_a", "theta_a = ||R A R^-1|| (R = V^-1 of A)", "thm:state_conv", 1.489),
    ("vartheta_a", "vartheta_a = ||R A R^-1|| (R = V^-1 of A-LC)", "coro:simle_case", 2.901),
    ("limit_coro", "nu_d limit as N -> inf", "coro:simle_case", 0.1405),
    ("limit_thm_intercept", "nu_d limit as N -> inf: intercept", "thm:state_conv", 0.3042),
    ("limit_thm_slope", "nu_d limit as N -> inf: slope in nu_f", "thm:state_conv", -1.9080),
    ("limit_origin", "nu_d limit as N -> inf", "coro:simle_case_origin", 0.0736),
    ("N71_coro", "nu_d bound at N = 71 (eq:nu_d_cond_example)", "coro:simle_case", 0.106),
    ("N71_thm_intercept", "nu_d bound at N = 71: intercept (eq:nu_df_cond_example)",
     "thm:state_conv", 0.230),
    ("N71_thm_slope", "nu_d bound at N = 71: slope in nu_f (eq:nu_df_cond_example)",
     "thm:state_conv", -2.041),
    ("nu_f_at_015", "nu_f bound at nu_d = 0.15, N = 71", "thm:state_conv", 0.0392),
    ("nu_f_at_010", "nu_f bound at nu_d = 0.1, N = 71", "thm:state_conv", 0.063),
    ("zoom_duration", "zoom-out: nu_d < 1/eta", "thm:DoS_duration", 0.5),
    ("zoom_freq_intercept", "zoom-out: nu_d < 1 - (eta-1) nu_f: intercept",
     "thm:DoS_frequency_duration", 1.0),
    ("zoom_freq_slope", "zoom-out: nu_d < 1 - (eta-1) nu_f: slope", "thm:DoS_frequency_duration",
     -1.0),
)

# Why a row differs from the printed number by more than rounding (checked by the tests).
_NOTES = {
    "limit_thm_slope": "paper's slope -1.9080 vs ours from the same formula; the printed slopes "
                       "differ by about 0.3 % (DESIGN.md); intercepts agree to 4 digits",
    "N71_thm_slope": "as for the limit slope: about 0.3 % from the printed value",
    "nu_f_at_015": "the paper divides its rounded line: (0.230 - 0.15)/2.041 = 0.0392; ours "
                   "uses the unrounded line",
    "nu_f_at_010": "the paper divides its rounded line: (0.230 - 0.1)/2.041 = 0.0637, printed "
                   "as 0.063; ours uses the unrounded line",
}

FIGURES = ("fig_Nnud.png", "fig_Nnudf_3d.png", "fig_Nnudf_contour.png", "fig_Nnud_origin.png",
           "fig_stable.png", "fig_unstable.png", "fig_stable_freq.png", "fig_unstable_freq.png")

SIMULATIONS = (
    # (figure file, label, scheme, duration, frequency, caption)
    ("fig_stable.png", "fig:stable", "estimate-contractive", (2, "0.10"), None,
     "Stable case without frequency condition (nu_d = 0.1), coro:simle_case"),
    ("fig_unstable.png", "fig:unstable", "estimate-contractive", (2, "0.11"), None,
     "Unstable case without frequency condition (nu_d = 0.11), coro:simle_case"),
    ("fig_stable_freq.png", "fig:stable_freq", "estimate-general", (2, "0.15"), (1, "0.035"),
     "Stable case with frequency condition (nu_d = 0.15, nu_f = 0.035), thm:state_conv"),
    ("fig_unstable_freq.png", "fig:unstable_freq", "estimate-general", (2, "0.15"), (1, "0.045"),
     "Unstable case with frequency condition (nu_d = 0.15, nu_f = 0.045), thm:state_conv"),
)


def add_arguments(parser) -> None:
    parser.add_argument("--out", default="dosbench-report", metavar="DIR",
                        help="output directory (created; default ./dosbench-report)")
    parser.add_argument("--quick", action="store_true",
                        help="limit the tightness search (fewer bisection steps, shorter runs)")
    add_json_argument(parser)


def _progress(message: str) -> None:
    sys.stderr.write(f"dosbench reproduce: {message}\n")
    sys.stderr.flush()


def _rel(ours: float, paper: float) -> float:
    return abs(ours - paper) / abs(paper)


def section_v_constants():
    """Design and the three schemes of Section V; returns a dict of objects."""
    from model.conditions import scheme_constants
    from model.plant import design_gains
    from verify.observability import observability_index
    from verify.systems import load_system

    system = load_system("batch_reactor")
    d = design_gains(system)
    kw = dict(A=d.A, B=d.B, C=d.C, K=d.K, L=d.L)
    return {
        "system": system, "design": d,
        "coro": scheme_constants("estimate-contractive", R="eig-ALC", **kw),
        "thm": scheme_constants("estimate-general", R="eig-A", **kw),
        "origin": scheme_constants("origin-contractive", R="eig-Acl", **kw),
        "eta": observability_index(system.A, system.C),
    }


def paper_rows(consts: dict) -> list[dict]:
    """The table rows: ``{key, quantity, label, paper, ours, rel_diff, ok, note}``."""
    from model.conditions import duration_condition, frequency_duration_condition

    coro, thm, origin, eta = consts["coro"], consts["thm"], consts["origin"], consts["eta"]
    b, s = thm.dos_line(N_PAPER)
    li, ls = thm.limit_line()
    zd, zf = duration_condition(eta), frequency_duration_condition(eta)
    ours = {
        "theta_a": thm.attack_rate,
        "vartheta_a": coro.attack_rate,
        "limit_coro": coro.limit_line()[0],
        "limit_thm_intercept": li,
        "limit_thm_slope": ls,
        "limit_origin": origin.limit_line()[0],
        "N71_coro": coro.dos_line(N_PAPER)[0],
        "N71_thm_intercept": b,
        "N71_thm_slope": s,
        "nu_f_at_015": (b - 0.15) / -s,
        "nu_f_at_010": (b - 0.10) / -s,
        "zoom_duration": float(zd.nu_d_intercept),
        "zoom_freq_intercept": float(zf.nu_d_intercept),
        "zoom_freq_slope": float(zf.nu_d_slope),
    }
    rows = []
    for key, quantity, label, paper in PAPER_VALUES:
        value = ours[key]
        rel = _rel(value, paper)
        ok = bool(rel <= TOLERANCE)
        note = _NOTES.get(key, "")
        if not ok:
            note = (note + "; " if note else "") + f"MISMATCH: {rel:.2%} > {TOLERANCE:.0%}"
        rows.append({"key": key, "quantity": quantity, "label": label, "paper": paper,
                     "ours": value, "rel_diff": rel, "ok": ok, "note": note})
    return rows


def paper_claims(consts: dict) -> list[dict]:
    """Qualitative statements of Section V checked on our constants."""
    coro, thm = consts["coro"], consts["thm"]
    out = []

    def claim(text, label, paper, ours):
        out.append({"claim": text, "label": label, "paper": paper, "ours": ours,
                    "ok": paper == ours})

    # attacks at k = 10, 20, 30, ...: nu_d = nu_f = 0.1
    claim("DoS at k = 10, 20, 30, ... (nu_d = nu_f = 0.1) allowed at N = 71", "coro:simle_case",
          True, coro.holds(N_PAPER, 0.1))
    claim("DoS at k = 10, 20, 30, ... (nu_d = nu_f = 0.1) allowed at N = 71", "thm:state_conv",
          False, thm.holds(N_PAPER, 0.1, 0.1))
    claim("(Pi_d, nu_d) = (2, 0.10) satisfies eq:nu_d_cond_example", "coro:simle_case", True,
          coro.holds(N_PAPER, 0.10))
    claim("(Pi_d, nu_d) = (2, 0.11) violates eq:nu_d_cond_example", "coro:simle_case", False,
          coro.holds(N_PAPER, 0.11))
    claim("nu_d = 0.15, nu_f = 0.035 satisfies eq:nu_df_cond_example", "thm:state_conv", True,
          thm.holds(N_PAPER, 0.15, 0.035))
    claim("nu_d = 0.15, nu_f = 0.045 violates eq:nu_df_cond_example", "thm:state_conv", False,
          thm.holds(N_PAPER, 0.15, 0.045))
    claim("with small nu_f, thm:state_conv tolerates longer DoS than coro:simle_case (N = 71, "
          "nu_f = 0)", "Section V", True, thm.dos_line(N_PAPER)[0] > coro.dos_line(N_PAPER)[0])
    claim("the origin scheme needs more data rate (larger N) than the estimate scheme "
          "(nu_d = 0.05)", "coro:simle_case_origin", True,
          (consts["origin"].min_N(0.05) or math.inf) > (coro.min_N(0.05) or math.inf))
    return out


# -- figures ---------------------------------------------------------------

def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def _png(fig) -> bytes:
    import io

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    _pyplot().close(fig)
    return buf.getvalue()


def figure_data(consts: dict, *, quick: bool = False) -> dict:
    """Least-N data of fig:Nnud, fig:Nnudf, fig:Nnud_origin (lists; None = no N)."""
    import numpy as np

    coro, thm, origin = consts["coro"], consts["thm"], consts["origin"]
    nu_d_coro = [round(v, 4) for v in np.arange(0.0, 0.1401, 0.005)]
    nu_d_origin = [round(v, 4) for v in np.arange(0.0, 0.0736, 0.0025)]
    step = 0.01 if quick else 0.005
    nu_d_grid = [round(v, 4) for v in np.arange(0.0, 0.3001, step)]
    nu_f_grid = [round(v, 4) for v in np.arange(0.0, 0.1501, step)]
    surface = [[thm.min_N(d, f) if d + f <= 1 else None for f in nu_f_grid] for d in nu_d_grid]
    return {
        "fig:Nnud": {"nu_d": nu_d_coro, "min_N": [coro.min_N(v) for v in nu_d_coro],
                     "limit": coro.limit_line()[0]},
        "fig:Nnud_origin": {"nu_d": nu_d_origin, "min_N": [origin.min_N(v) for v in nu_d_origin],
                            "limit": origin.limit_line()[0]},
        "fig:Nnudf": {"nu_d": nu_d_grid, "nu_f": nu_f_grid, "min_N": surface,
                      "limit_intercept": thm.limit_line()[0], "limit_slope": thm.limit_line()[1]},
    }


def _fig_nnud(data: dict, title: str, label: str) -> bytes:
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    pts = [(d, n) for d, n in zip(data["nu_d"], data["min_N"]) if n is not None]
    ax.plot([p[0] for p in pts], [p[1] for p in pts], "o", mfc="none", mec="b", ms=6,
            label="least integer N")
    ax.axvline(data["limit"], color="r", ls="--", lw=1,
               label=f"N -> inf limit nu_d = {data['limit']:.4f}")
    ax.set_yscale("log")
    ax.set_xlabel("DoS duration bound $\\nu_d$")
    ax.set_ylabel("quantization level N")
    ax.set_title(f"{label}: {title}", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return _png(fig)


def _fig_nnudf(data: dict) -> tuple[bytes, bytes]:
    import numpy as np

    plt = _pyplot()
    D, F = np.meshgrid(data["nu_d"], data["nu_f"], indexing="ij")
    Z = np.array([[np.nan if v is None else float(v) for v in row] for row in data["min_N"]])
    cap = 300.0
    Zc = np.where(Z <= cap, Z, np.nan)
    fig = plt.figure(figsize=(6.8, 5.2))
    ax = fig.add_subplot(projection="3d")
    ax.plot_surface(F, D, Zc, cmap="viridis", edgecolor="none", vmin=np.nanmin(Zc), vmax=cap)
    ax.set_xlabel("$\\nu_f$")
    ax.set_ylabel("$\\nu_d$")
    ax.set_zlabel("least N")
    ax.set_zlim(0, cap)
    ax.view_init(elev=28, azim=-135)
    ax.set_title(f"fig:3d_plot (thm:state_conv, R = V^-1 of A): least N (shown up to {cap:.0f})",
                 fontsize=9)
    fig.tight_layout()
    surface = _png(fig)
    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    levels = [25, 30, 40, 50, 71, 100, 150, 300, 1000]
    cs = ax.contour(F, D, Z, levels=levels, cmap="viridis")
    ax.clabel(cs, fmt="%d", fontsize=7)
    f = np.linspace(0, max(data["nu_f"]), 50)
    line = data["limit_intercept"] + data["limit_slope"] * f
    ax.plot(f, line, "r--", lw=1.2, label=f"N -> inf: $\\nu_d$ = {data['limit_slope']:.4f} $\\nu_f$"
                                           f" + {data['limit_intercept']:.4f}")
    ax.set_xlim(0, max(data["nu_f"]))
    ax.set_ylim(0, max(data["nu_d"]))
    ax.set_xlabel("DoS frequency bound $\\nu_f$")
    ax.set_ylabel("DoS duration bound $\\nu_d$")
    ax.set_title("fig:cont_plot (thm:state_conv): contours of the least N", fontsize=10)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    return surface, _png(fig)


# -- simulations and tightness ---------------------------------------------

def _slope(values) -> float:
    import numpy as np

    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v) & (v > 0)
    if ok.sum() < 2:
        return math.nan
    k = np.arange(len(v))[ok]
    return float(np.polyfit(k, np.log(v[ok]), 1)[0])


def run_verdict(result) -> dict:
    """Convergence of one run: the averaged exponential rates over the zoom-in stage.

    ``E_R`` and ``|x_k|_inf`` must both have a negative least-squares slope of
    their logarithm over the zoom-in steps ``k >= T_1`` (and the run must not
    diverge).  An averaged rate is used because DoS bursts make both jump by
    orders of magnitude; near a threshold the rates are of order ``1e-3`` per
    step, so the verdict there is only as good as the horizon is long.
    """
    import numpy as np

    start = result.T1 if result.T1 is not None else result.steps
    er = _slope(result.E_R[start:])
    xs = _slope(np.max(np.abs(result.x[start:]), axis=1)) if not result.diverged else math.nan
    converging = (not result.diverged) and er < 0 and xs < 0
    return {"converging": bool(converging), "E_R_log_slope": er, "x_log_slope": xs,
            "diverged": bool(result.diverged), "T1": result.T1,
            "attacks": int((result.sigma == 0).sum()), "final_E_R": float(result.final_E_R)}


def _simulate(consts, scheme, duration, frequency, attacker, steps):
    from model.coders import ZoomOutSettings, make_coders
    from model.dos import DosConstraints, make_attacker
    from model.simulate import simulate

    cfg = make_coders(consts["design"], scheme, N_PAPER, E0=E0,
                      zoom_out=ZoomOutSettings(E0x=E0, kappa=KAPPA))
    att = make_attacker(attacker, DosConstraints(duration=duration, frequency=frequency))
    return simulate(cfg, list(X0), att, steps=steps)


def _nu_text(nu: float) -> str:
    return str(Fraction(nu).limit_denominator(10**6))


def tightness(consts: dict, *, quick: bool = False) -> list[dict]:
    """Bisection on nu_d (coro:simle_case) and nu_f (thm:state_conv, nu_d = 0.15)."""
    steps = 600 if quick else 2500
    iterations = 5 if quick else 9
    coro, thm = consts["coro"], consts["thm"]
    b, s = thm.dos_line(N_PAPER)
    searches = [
        ("coro:simle_case", "nu_d", "estimate-contractive", coro.dos_line(N_PAPER)[0], 0.106,
         (0.05, 0.2), lambda v: ((2, _nu_text(v)), None)),
        ("thm:state_conv", "nu_f", "estimate-general", (b - 0.15) / -s, 0.0392,
         (0.0, 0.12), lambda v: ((2, "0.15"), (1, _nu_text(v)))),
    ]
    out = []
    for label, var, scheme, bound, paper_bound, (lo, hi), bounds in searches:
        for attacker in ("rule18", "lookahead"):
            lo_v, hi_v, evals = lo, hi, []

            def conv(v):
                dur, fr = bounds(v)
                verdict = run_verdict(_simulate(consts, scheme, dur, fr, attacker, steps))
                evals.append({var: v, **verdict})
                return verdict["converging"]

            ok_lo, ok_hi = conv(lo_v), conv(hi_v)
            bracket = ok_lo and not ok_hi
            if bracket:
                for _ in range(iterations):
                    mid = (lo_v + hi_v) / 2
                    if conv(mid):
                        lo_v = mid
                    else:
                        hi_v = mid
            threshold = (lo_v + hi_v) / 2 if bracket else None
            monotone = bracket and all(e["converging"] == (e[var] <= lo_v) for e in evals)
            out.append({"theorem": label, "variable": var, "attacker": attacker,
                        "steps": steps, "bound_ours": bound, "bound_paper": paper_bound,
                        "bracketed": bracket,
                        "empirical_threshold": threshold, "monotone": monotone,
                        "last_converging": lo_v if bracket else None,
                        "first_not_converging": hi_v if bracket else None,
                        "evaluations": evals,
                        "note": (f"bisection on {var}; verdict = averaged log-rates of E_R "
                                 f"and |x| over the zoom-in part of {steps} steps"
                                 + ("" if monotone else "; the verdicts seen are NOT monotone "
                                    f"in {var} (see evaluations)")) if bracket else
                                ("no bracket: the endpoints "
                                 f"{lo} (converging={ok_lo}) and {hi} (converging={ok_hi}) "
                                 "do not enclose a switch")})
            _progress(f"  tightness {label} {attacker}: "
                      + (f"{var} ~ {(lo_v + hi_v) / 2:.4f} (bound {bound:.4f})" if bracket
                         else "no bracket"))
    return out


def decision_facts(consts: dict) -> dict:
    """max_varpi (verify/decide.py) and worst times for varpi = 1..3 (verify/explore.py)."""
    system = consts["system"]
    out: dict = {}
    try:
        from verify.decide import max_varpi
    except ImportError as exc:
        out["max_varpi"] = "not available"
        out["max_varpi_reason"] = f"verify.decide is not available: {exc}"
    else:
        out["max_varpi"] = max_varpi(system.A, system.C)
    try:
        from verify.automata import bounded_runs
        from verify.explore import worst_case_time
    except ImportError as exc:
        out["worst_time"] = "not available"
        out["worst_time_reason"] = f"verify.explore.worst_case_time is not available: {exc}"
    else:
        times, patterns = {}, {}
        for varpi in (1, 2, 3):
            r = worst_case_time(system.A, system.C, bounded_runs(varpi))
            times[str(varpi)] = r.worst_case_time if r.resolved else "unresolved"
            patterns[str(varpi)] = r.worst_case_pattern
        out["worst_time"] = times
        out["worst_time_pattern"] = patterns
    return out


# -- output ------------------------------------------------------------------

def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.4g}" if abs(v) >= 1e-3 or v == 0 else f"{v:.3e}"
    return str(v)


def text_table(rows: list[dict]) -> str:
    head = f"{'quantity':58s} {'label':27s} {'paper':>9s} {'ours':>10s} {'rel.diff':>9s}  ok"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r['quantity'][:58]:58s} {r['label'][:27]:27s} {r['paper']:>9g} "
                     f"{r['ours']:>10.5g} {r['rel_diff']:>8.2%}  {'ok' if r['ok'] else 'MISMATCH'}")
        if not r["ok"]:
            lines.append(f"    reason: {r['note']}")
    return "\n".join(lines)


def _html(report: dict, images: dict[str, bytes]) -> str:
    esc = html.escape
    rows = "".join(
        f"<tr class='{'ok' if r['ok'] else 'bad'}'><td>{esc(r['quantity'])}</td>"
        f"<td><code>{esc(r['label'])}</code></td><td>{r['paper']:g}</td><td>{r['ours']:.5g}</td>"
        f"<td>{r['rel_diff']:.2%}</td><td>{'ok' if r['ok'] else 'MISMATCH'}</td>"
        f"<td>{esc(r['note'])}</td></tr>" for r in report["rows"])
    claims = "".join(
        f"<tr class='{'ok' if c['ok'] else 'bad'}'><td>{esc(c['claim'])}</td>"
        f"<td><code>{esc(c['label'])}</code></td><td>{c['paper']}</td><td>{c['ours']}</td></tr>"
        for c in report["claims"])
    tight = "".join(
        f"<tr><td><code>{esc(t['theorem'])}</code></td><td>{esc(t['attacker'])}</td>"
        f"<td>{esc(t['variable'])}</td><td>{t['bound_paper']:g}</td><td>{t['bound_ours']:.4f}</td>"
        f"<td>{'-' if t['empirical_threshold'] is None else format(t['empirical_threshold'], '.4f')}"
        f"</td><td>{esc(t['note'])}</td></tr>" for t in report["tightness"])
    sims = "".join(
        f"<tr><td><code>{esc(s['label'])}</code></td><td>{esc(s['caption'])}</td>"
        f"<td>{'converging' if s['verdict']['converging'] else 'NOT converging'}</td>"
        f"<td>{s['paper_says']}</td></tr>" for s in report["simulations"])
    dec = esc(json.dumps(report["decision"]))
    timing = esc(json.dumps({k: round(v, 2) for k, v in report["timing"].items()}))
    figs = "".join(
        f"<figure><img alt='{esc(name)}' src='data:image/png;base64,"
        f"{base64.b64encode(data).decode()}'><figcaption>{esc(name)}</figcaption></figure>"
        for name, data in images.items())
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>dosbench reproduce: Section V</title>
<style>body{{font-family:sans-serif;max-width:1100px;margin:2em auto}}table{{border-collapse:collapse}}
td,th{{border:1px solid #bbb;padding:3px 6px;font-size:13px}}tr.bad{{background:#fdd}}
tr.ok td:nth-child(6){{color:#070}}figure{{display:inline-block;margin:6px}}img{{max-width:520px}}</style>
</head><body>
<h1>Section V of Wakaiki, Cetinkaya, Ishii, reproduced</h1>
<p>{esc(report['setup'])}</p>
<h2>Numbers printed in Section V (ok = within {TOLERANCE:.0%})</h2>
<table><tr><th>quantity</th><th>label</th><th>paper</th><th>ours</th><th>relative difference</th>
<th>ok</th><th>note</th></tr>{rows}</table>
<h2>Statements of Section V</h2>
<table><tr><th>claim</th><th>label</th><th>paper</th><th>ours</th></tr>{claims}</table>
<h2>Time responses (N = 71, x0 = (0, 0.5, 0.5, 1), E0 = 0.01, kappa = 0.01, attacker eq:DoS_rule)</h2>
<table><tr><th>figure</th><th>case</th><th>our run</th><th>paper</th></tr>{sims}</table>
<h2>Empirical tightness (bisection on the closed loop)</h2>
<table><tr><th>theorem</th><th>attacker</th><th>variable</th><th>paper bound</th><th>our bound</th>
<th>empirical threshold</th><th>note</th></tr>{tight}</table>
<h2>Decision procedure facts</h2><pre>{dec}</pre>
<h2>Timing (s)</h2><pre>{timing}</pre>
<h2>Figures</h2>{figs}
</body></html>
"""


def run(args) -> int:
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError(f"--out {out} exists and is not a directory")
    timing: dict[str, float] = {}
    t_all = time.perf_counter()
    _progress("[1/5] constants (design, three schemes, eta)")
    t = time.perf_counter()
    consts = section_v_constants()
    rows = paper_rows(consts)
    claims = paper_claims(consts)
    timing["constants"] = time.perf_counter() - t

    _progress("[2/5] figures fig:Nnud, fig:Nnudf, fig:Nnud_origin")
    t = time.perf_counter()
    data = figure_data(consts, quick=args.quick)
    images: dict[str, bytes] = {}
    images["fig_Nnud.png"] = _fig_nnud(
        data["fig:Nnud"], "least N vs nu_d, centre at output estimate (coro:simle_case)", "fig:Nnud")
    images["fig_Nnudf_3d.png"], images["fig_Nnudf_contour.png"] = _fig_nnudf(data["fig:Nnudf"])
    images["fig_Nnud_origin.png"] = _fig_nnud(
        data["fig:Nnud_origin"], "least N vs nu_d, centre at origin (coro:simle_case_origin)",
        "fig:Nnud_origin")
    timing["figures"] = time.perf_counter() - t

    _progress("[3/5] time responses fig:stable, fig:unstable, fig:stable_freq, fig:unstable_freq")
    t = time.perf_counter()
    from model.plotting import plot_run

    sims = []
    scheme_label = {"estimate-contractive": "coro:simle_case", "estimate-general": "thm:state_conv"}
    for name, label, scheme, dur, fr, caption in SIMULATIONS:
        result = _simulate(consts, scheme, dur, fr, "rule18", SIM_STEPS)
        verdict = run_verdict(result)
        short = f"nu_d = {dur[1]}" + ("" if fr is None else f", nu_f = {fr[1]}")
        images[name] = plot_run(result, title=f"{label} ({scheme_label[scheme]}, {short})")
        sims.append({"figure": name, "label": label, "caption": caption, "scheme": scheme,
                     "duration": list(dur), "frequency": None if fr is None else list(fr),
                     "steps": SIM_STEPS, "verdict": verdict,
                     "paper_says": "diverges" if label.startswith("fig:unstable") else "converges",
                     "agrees": verdict["converging"] == (not label.startswith("fig:unstable"))})
    timing["simulations"] = time.perf_counter() - t

    _progress("[4/5] empirical tightness (bisection" + (", quick" if args.quick else "") + ")")
    t = time.perf_counter()
    tight = tightness(consts, quick=args.quick)
    timing["tightness"] = time.perf_counter() - t

    _progress("[5/5] decision-procedure facts and report")
    t = time.perf_counter()
    decision = decision_facts(consts)
    timing["decision"] = time.perf_counter() - t
    timing["total"] = time.perf_counter() - t_all
    coro, thm, origin = consts["coro"], consts["thm"], consts["origin"]
    report = {
        "system": "batch_reactor",
        "setup": ("Batch reactor, A_c[4,3] = +1.343 (the paper's -1.343 is a typo), ZOH h = 0.2; "
                  "K = dlqr(A, B, I4, I2); L = predictor-form Kalman gain (noise I4, 0.1 I2); "
                  "R = V^-1 with unit-2-norm eigenvector columns of A-LC (coro:simle_case), "
                  "A (thm:state_conv), A_cl (coro:simle_case_origin); rho = varrho(A-LC); "
                  "M0, M = sups of eq:normcond_all "
                  f"(M0 = {thm.M0.value:.6g} "
                  + ("approached as l -> inf" if thm.M0.approached else f"attained at l = {thm.M0.ell}")
                  + f", M = {thm.M.value:.6g} "
                  + ("approached as l -> inf" if thm.M.approached else f"attained at l = {thm.M.ell}")
                  + f"); eta = {consts['eta']}."),
        "rows": [{k: r[k] for k in ("quantity", "label", "paper", "ours", "rel_diff", "ok", "note")}
                 for r in rows],
        "claims": claims,
        "constants": {"coro:simle_case": coro.to_json(N_PAPER),
                      "thm:state_conv": thm.to_json(N_PAPER),
                      "coro:simle_case_origin": origin.to_json(N_PAPER), "eta": consts["eta"]},
        "figures": {"files": list(images), "data": data},
        "simulations": sims,
        "tightness": tight,
        "decision": decision,
        "timing": timing,
        "all_ok": all(r["ok"] for r in rows),
    }
    out.mkdir(parents=True, exist_ok=True)
    for name, png in images.items():
        write_atomic(out / name, png)
    write_atomic(out / "report.json", json.dumps(report, indent=2) + "\n")
    write_atomic(out / "report.html", _html(report, images))
    _progress(f"wrote {len(images)} figures, report.html and report.json to {out} "
              f"({timing['total']:.1f} s)")
    if args.json:
        print_json(report)
    else:
        print(text_table(rows))
        bad = sum(not r["ok"] for r in rows)
        print(f"\n{len(rows) - bad} of {len(rows)} rows within {TOLERANCE:.0%} of the paper"
              + ("" if not bad else f"; {bad} MISMATCH(ES)"))
        for s in sims:
            print(f"{s['label']}: our run {'converges' if s['verdict']['converging'] else 'does not converge'}"
                  f" (paper: {s['paper_says']})")
        for tt in tight:
            thr = tt["empirical_threshold"]
            print(f"tightness {tt['theorem']} ({tt['attacker']}): {tt['variable']} bound {tt['bound_ours']:.4f}"
                  f" (paper {tt['bound_paper']}), closed loop stops converging at "
                  + ("no bracket" if thr is None else f"~{thr:.4f}"))
        print(f"decision: max_varpi = {decision['max_varpi']}, worst time varpi=1..3: "
              f"{decision['worst_time']}")
        print(f"report: {out / 'report.html'}")
    return 0 if report["all_ok"] else 1
