"""Section V of the paper, recomputed: the printed numbers, the statements, the runs.

Layer: ``model`` (float side), top; uses :mod:`model.conditions`,
:mod:`model.plant`, :mod:`model.simulate`, :mod:`model.tightness` and the exact
side (:mod:`verify.observability`, :mod:`verify.decide`, :mod:`verify.explore`).
``dosbench reproduce`` (:mod:`verify.commands.reproduce`) orchestrates it,
:mod:`model.plotting` draws and :mod:`model.report` renders the results.

Setup (DESIGN.md, "Facts measured for Section V"): ``A_c[4,3] = +1.343`` (the
paper's ``-1.343`` is a typo), ZOH ``h = 0.2``, ``K = dlqr(A, B, I, I)``, ``L``
the predictor-form Kalman gain (noise ``I``, ``0.1 I``), ``R = V^-1`` with
unit-2-norm eigenvector columns of ``A - LC`` (``coro:simle_case``), ``A``
(``thm:state_conv``), ``A_cl`` (``coro:simle_case_origin``), ``ρ = ϱ(A - LC)``,
``M_0`` and ``M`` the sups of ``eq:normcond_all``.

A row of :func:`paper_rows` is ok when ``|ours - paper| <= 2 %`` of ``|paper|``
(:data:`TOLERANCE`); a row that is not carries ``MISMATCH`` and its reason.

References
----------
Section V (``eq:nu_d_cond_example``, ``eq:nu_df_cond_example``, ``fig:Nnud``,
``fig:Nnudf``, ``fig:Nnud_origin``, ``fig:stable``, ``fig:unstable``,
``fig:stable_freq``, ``fig:unstable_freq``), ``thm:DoS_duration``,
``thm:DoS_frequency_duration``.
"""

from __future__ import annotations

import math
from typing import Callable

__all__ = ["TOLERANCE", "N_PAPER", "X0", "E0", "KAPPA", "SIM_STEPS", "PAPER_VALUES", "SIMULATIONS",
           "section_v_constants", "paper_rows", "paper_claims", "simulate_case",
           "section_v_simulations", "section_v_tightness", "decision_facts"]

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


def _rel(ours: float, paper: float) -> float:
    return abs(ours - paper) / abs(paper)


def section_v_constants() -> dict:
    """Design and the three schemes of Section V: ``{system, design, coro, thm, origin, eta}``."""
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


def paper_rows(consts: dict, paper_values=PAPER_VALUES) -> list[dict]:
    """The table rows: ``{key, quantity, label, paper, ours, rel_diff, ok, note}``.

    ``paper_values`` defaults to :data:`PAPER_VALUES` (a test passes a wrong table to
    see the ``MISMATCH``).
    """
    from verify.consecutive import zoom_out_bounds

    coro, thm, origin, eta = consts["coro"], consts["thm"], consts["origin"], consts["eta"]
    b, s = thm.dos_line(N_PAPER)
    li, ls = thm.limit_line()
    zf, zd = zoom_out_bounds(eta)
    ours = {
        "theta_a": thm.theta_a,
        "vartheta_a": coro.theta_a,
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
    for key, quantity, label, paper in paper_values:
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


def simulate_case(consts: dict, scheme: str, duration, frequency, attacker: str, steps: int):
    """One Section V run: N = 71, ``x0 = (0, 0.5, 0.5, 1)``, ``E0 = κ = 0.01``, zoom-out first."""
    from model.coders import ZoomOutSettings, make_coders
    from model.dos import make_attacker
    from model.simulate import simulate
    from verify.dos import DosConstraints

    cfg = make_coders(consts["design"], scheme, N_PAPER, E0=E0,
                      zoom_out=ZoomOutSettings(E0x=E0, kappa=KAPPA))
    att = make_attacker(attacker, DosConstraints(duration=duration, frequency=frequency))
    return simulate(cfg, list(X0), att, steps=steps)


def section_v_simulations(consts: dict) -> list[tuple[str, str, object, dict]]:
    """The four time responses of :data:`SIMULATIONS` under ``eq:DoS_rule``, 1000 steps.

    Returns ``(figure file, plot title, SimulationResult, record)`` per run; the record
    is the ``simulations`` entry of report.json (``label``, ``caption``, ``scheme``,
    ``duration``, ``frequency``, ``steps``, ``verdict``, ``paper_says``, ``agrees``).
    """
    from model.tightness import run_verdict

    scheme_label = {"estimate-contractive": "coro:simle_case", "estimate-general": "thm:state_conv"}
    out = []
    for name, label, scheme, dur, fr, caption in SIMULATIONS:
        result = simulate_case(consts, scheme, dur, fr, "rule18", SIM_STEPS)
        verdict = run_verdict(result)
        short = f"nu_d = {dur[1]}" + ("" if fr is None else f", nu_f = {fr[1]}")
        unstable = label.startswith("fig:unstable")
        out.append((name, f"{label} ({scheme_label[scheme]}, {short})", result,
                    {"figure": name, "label": label, "caption": caption, "scheme": scheme,
                     "duration": list(dur), "frequency": None if fr is None else list(fr),
                     "steps": SIM_STEPS, "verdict": verdict,
                     "paper_says": "diverges" if unstable else "converges",
                     "agrees": verdict["converging"] == (not unstable)}))
    return out


def section_v_tightness(consts: dict, *, quick: bool = False,
                        progress: Callable[[str], None] | None = None) -> list[dict]:
    """Bisection (:func:`model.tightness.tightness_threshold`) on ``ν_d`` (``coro:simle_case``,
    ``N = 71``) and on ``ν_f`` (``thm:state_conv``, ``ν_d = 0.15``) under ``eq:DoS_rule`` and
    the look-ahead attacker; one dict per search (the ``tightness`` entries of report.json)."""
    from model.tightness import tightness_threshold

    steps = 600 if quick else 2500
    iterations = 5 if quick else 9
    coro, thm = consts["coro"], consts["thm"]
    b, s = thm.dos_line(N_PAPER)
    searches = [
        ("coro:simle_case", "nu_d", "estimate-contractive", coro.dos_line(N_PAPER)[0], 0.106,
         (0.05, 0.2), dict(Pi_d=2)),
        ("thm:state_conv", "nu_f", "estimate-general", (b - 0.15) / -s, 0.0392,
         (0.0, 0.12), dict(Pi_d=2, nu_d="0.15", Pi_f=1)),
    ]
    out = []
    for label, var, scheme, bound, paper_bound, bracket, fixed in searches:
        for attacker in ("rule18", "lookahead"):
            step = None if progress is None else (
                lambda line, label=label, attacker=attacker: progress(f"  {label} {attacker}: {line}"))
            t = tightness_threshold(consts["design"], scheme, N_PAPER, variable=var, bracket=bracket,
                                    attacker=attacker, x0s=(X0,), steps=steps, iterations=iterations,
                                    E0=E0, kappa=KAPPA, progress=step, **fixed)
            out.append({"theorem": label, "bound_ours": bound, "bound_paper": paper_bound,
                        **t.to_json()})
            if progress is not None:
                progress(f"  tightness {label} {attacker}: "
                         + (f"{var} ~ {t.threshold:.4f} (bound {bound:.4f})" if t.bracketed
                            else "no bracket"))
    return out


def decision_facts(consts: dict) -> dict:
    """``max_varpi`` (:func:`verify.decide.max_varpi`) and the worst detection times for
    ``ϖ = 1..3`` (:func:`verify.explore.worst_case_time`)."""
    from verify.budget import remaining
    from verify.decide import max_varpi
    from verify.dos import bounded_runs
    from verify.explore import worst_case_time

    system = consts["system"]
    times, patterns = {}, {}
    for varpi in (1, 2, 3):
        left = remaining()      # the explorer keeps its own clock: give it what is left
        r = worst_case_time(system.A, system.C, bounded_runs(varpi),
                            timeout=None if left is None else max(left, 1e-3))
        times[str(varpi)] = r.worst_case_time if r.resolved else "unresolved"
        patterns[str(varpi)] = r.worst_case_pattern
    return {"max_varpi": max_varpi(system.A, system.C), "worst_time": times,
            "worst_time_pattern": patterns}
