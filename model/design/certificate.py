"""The verdict on a designed coder: the float candidates rounded to rationals and proven.

Layer: ``model``, above :mod:`model.design.search`, :mod:`model.design.objective` and
:mod:`model.design.problem`; the proofs are :mod:`model.design.certified_bounds`' (exact
rationals and ``arb`` balls).

Verdict (:func:`finish_design`)
-------------------------------
The floats are rounded to rationals through their shortest repr (the decimal
``repr(x)`` read exactly, so the float of the rational is the float found), and
:func:`model.design.certified_bounds.certify_constants` proves the constants; the
reported bound is the lower end of an ``arb`` ball (for ``N``: the least ``N``
at which the condition is proven).  With ``free="R,L"``, ``A - LC`` Schur is proven
(spectral-radius enclosure; for the contractive schemes ``||R(A-LC)R^-1|| < 1``
already proves it).  Every candidate (the best of each start, the paper's own ``R``) is
re-ranked by the independent :func:`model.control.conditions.scheme_constants` first, so
the design is never below the paper's choice.  :func:`design_coder` is the search and this
verdict in one call; :func:`certify_design` certifies a given coder without a search.

References
----------
``eq:normcond_all``, ``eq:theta_def_all``, ``thm:state_conv`` (``eq:N_cond``,
``eq:DoS_cond``), ``eq:R_ALC_cond``, ``coro:simle_case``, ``thm:state_conv_origin``,
``coro:simle_case_origin``, ``assump:odd``, ``thm:DoS_duration``.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from model.control.conditions import SchemeConstants
from model.control.plant import Design
from model.design.objective import _INFEASIBLE, _critical_N, _independent, objective_value, paper_constants
from model.design.problem import DataRateLimit, DesignProblem, data_rate_limit, zoom_out_limits
from model.design.search import SearchResult, run_search
from verify.runtime.errors import DesignError, InputError

__all__ = [
    "CoderDesign",
    "NoDesign",
    "finish_design",
    "design_coder",
    "certify_design",
]


@dataclass(frozen=True)
class CoderDesign:
    """A designed coder: exact ``R`` and ``L``, its float and certified constants, the comparison.

    Attributes
    ----------
    problem : DesignProblem
    R : model.design.certified_bounds.GaussianMatrix
        Exact ``R`` (``R_cl`` for the origin schemes).
    L : flint.fmpq_mat
        Exact observer gain (the default one unless ``free="R,L"``).
    R_float, L_float : numpy.ndarray
        Their floats (equal to the floats the search found).
    float_constants : SchemeConstants
        Independent float evaluation (:func:`model.control.conditions.scheme_constants`).
    certified : model.design.certified_bounds.CertifiedConstants
    N : int
        Quantization level (given, or found for ``objective="N"``).
    value : float
        The objective's float value (``nu_d`` bound, ``nu_f`` bound, or ``N``).
    certified_interval : tuple of float
        Proven enclosure of the objective at the rational design (for ``N``: ``(N, N)``).
    nu_d_interval : tuple of float or None
        Enclosure of the ``nu_d`` bound at ``(N, nu_f)``.
    paper : dict
        The paper's choice: ``value`` and ``constants``.
    search : SearchResult
    data_rate : DataRateLimit
    origin : str
        Which candidate won (``"paper"``, ``"random"``, ...).
    schur_proven : bool
        ``varrho(A - LC) < 1`` proven for the design's ``L``.
    seconds : float
    """

    problem: DesignProblem
    R: Any
    L: Any
    R_float: np.ndarray
    L_float: np.ndarray
    float_constants: SchemeConstants
    certified: Any
    N: int
    value: float
    certified_interval: tuple[float, float]
    nu_d_interval: tuple[float, float] | None
    paper: dict
    search: SearchResult
    data_rate: DataRateLimit
    origin: str
    schur_proven: bool
    seconds: float

    @property
    def improvement(self) -> float | None:
        """Designed over paper (``paper / designed`` for ``objective="N"``); None without a paper value."""
        pv = self.paper["bound"]
        if pv is None or pv <= 0:
            return None
        if self.problem.objective == "N":
            return pv / self.value
        return self.value / pv

    def gains(self) -> Design:
        """The plant and gains with the designed ``L`` (for :func:`model.control.coders.make_coders`)."""
        return replace(self.problem.gains, L=self.L_float, gain_source="dosbench design")

    def zoom_in_constants(self, N: int | None = None):
        """:class:`model.control.coders.ZoomInConstants` of the certified coder.

        ``θ_a``, ``M_0``, ``ρ``, ``Δ`` and ``||CR^-1||`` are the certified rationals rounded
        up to floats (every one is used as an upper bound); ``θ_0 = M_0 ρ + Δ`` and
        ``θ = ρ + Δ`` are then formed in floats by ``ZoomInConstants``.
        """
        from model.design.certified_bounds import float_up
        from model.control.coders import ZoomInConstants

        c = self.certified
        return ZoomInConstants(scheme=self.problem.scheme, theta_a=float_up(c.theta_a),
                               M0=float_up(c.M0), rho=float_up(c.rho),
                               Delta=float_up(c.Delta(self.N if N is None else N)),
                               CR_inv_norm=float_up(c.CR_inv_norm), R=self.R_float)

    def to_json(self) -> dict:
        p = self.problem
        limits = zoom_out_limits(p)
        return {
            "system": p.system, "scheme": p.scheme, "theorem": p.label, "N": self.N,
            "objective": p.objective,
            "nu_d": None if p.nu_d is None else float(p.nu_d),
            "nu_f": float(p.nu_f) if p.general and p.objective != "nu_f" else None,
            "free": p.free, "zoom_out": p.zoom_out,
            "paper": self.paper,
            "designed": {
                "bound": self.value,
                "certified_interval": list(self.certified_interval),
                "certified_lower": self.certified_interval[0],
                "nu_d_interval": None if self.nu_d_interval is None else list(self.nu_d_interval),
                "constants": _float_constants_json(self.float_constants, self.N),
                "certified_constants": self.certified.to_json(self.N),
                "R": _matrix_json(self.R_float),
                "L": _matrix_json(self.L_float),
                "from_start": self.origin,
                "exact_norms": self.certified.exact_norms,
                "schur_A_LC_proven": self.schur_proven,
            },
            "improvement": self.improvement,
            "data_rate_limit": self.data_rate.to_json(),
            "zoom_out_limits": limits,
            **_guarantees(self, limits),
            "method": self.search.method,
            "starts": [s.to_json() for s in self.search.starts],
            "evaluations": self.search.evaluations,
            "complete": self.search.complete,
            "stop_reason": self.search.stop_reason or None,
            "seconds": round(self.seconds, 4),
        }


def _guarantees(d: "CoderDesign", limits: dict | None = None) -> dict:
    """``guaranteed`` (the combined coder with the ``consecutive`` zoom-out: the certified
    ``ν_d`` bound capped by the zoom-out theorems) and ``guaranteed_general`` (with the
    ``general`` zoom-out: capped by the exact ``ν_d*``); both None without a ``ν_d`` bound or
    without zoom-out.

    >>> from verify.systems.files import load_system
    >>> from model.design.problem import design_problem
    >>> p = design_problem(load_system("batch_reactor"), "estimate-contractive", N=71, free="R,L")
    >>> d = certify_design(p, paper_constants(p).transform.R.real)
    >>> g, lo = _guarantees(d), d.certified_interval[0]
    >>> g["guaranteed"] == min(lo, 0.5), g["guaranteed_general"] == lo   # 1/eta = 1/2, nu_d* = 1
    (True, True)
    """
    p = d.problem
    limits = zoom_out_limits(p) if limits is None else limits
    bound = d.certified_interval[0] if p.objective == "nu_d" else (
        d.nu_d_interval[0] if d.nu_d_interval else None)
    if limits is None or bound is None or p.objective == "nu_f":
        return {"guaranteed": None, "guaranteed_general": None}
    cap = limits["thm:DoS_duration"]
    if limits["thm:DoS_frequency_duration"] is not None:
        cap = max(cap, limits["thm:DoS_frequency_duration"])
    return {"guaranteed": min(bound, cap), "guaranteed_general": min(bound, limits["general"]["nu_d"])}


def _matrix_json(M: np.ndarray):
    if np.iscomplexobj(M) and np.any(np.imag(M)):
        return {"re": [[repr(float(v)) for v in row] for row in np.real(M)],
                "im": [[repr(float(v)) for v in row] for row in np.imag(M)]}
    return [[repr(float(v)) for v in row] for row in np.real(M)]


def _float_constants_json(sc: SchemeConstants, N: int | None) -> dict:
    """The paper's symbols (:mod:`model.control.conditions` table) as floats; at ``N`` also ``Δ``, ``θ_0``, ``θ``."""
    out = {"theta_a": sc.theta_a, "M0": sc.M0, "rho": sc.rho, "M": sc.M, "CR_inv_norm": sc.CR_inv_norm}
    if N is not None:
        _theta_a, t0, t = sc.rates(N)
        out.update(Delta=sc.Delta(N), theta_0=t0, theta=t)
    out.update(N_lower_bound=sc.N_lower_bound, RL_norm=sc.norms.get("RL"),
               norm_RXR_inv=sc.norms.get("RXR_inv"))
    if N is not None:
        line = sc.dos_line(N)
        out.update(nu_d_intercept=None if line is None else line[0],
                   nu_d_slope=None if line is None else line[1])
    lim = sc.limit_line()
    out.update(nu_d_limit_intercept=lim[0], nu_d_limit_slope=lim[1])
    return out


def _paper_json(problem: DesignProblem) -> dict:
    sc = paper_constants(problem)
    v = objective_value(sc, problem)
    value: float | None = v
    N = problem.N
    if problem.objective == "N":
        m = sc.min_N(float(problem.nu_d), float(problem.nu_f) if problem.general else None)
        if m is not None and problem.zoom_out and m % 2 == 0:
            m += 1
        value, N = m, m
    elif v <= 0:
        value = None
    return {"R": sc.transform.kind + "-" + sc.transform.target, "bound": value,
            "constants": _float_constants_json(sc, N)}


def _exact_R(R: np.ndarray):
    from model.design.certified_bounds import GaussianMatrix
    from verify.exact.matrices import exact_matrix

    im = np.imag(R) if np.iscomplexobj(R) else None
    return GaussianMatrix(exact_matrix(np.real(R).astype(float), name="R"),
                          None if im is None or not np.any(im) else exact_matrix(im.astype(float),
                                                                                  name="R_imag"))


def finish_design(result: SearchResult) -> "CoderDesign | NoDesign":
    """Round the best candidate to rationals and certify it (exact norms, ``arb`` logarithms).

    Candidates are re-ranked by the independent float evaluation; the first one that
    certifies is the design.  :class:`NoDesign` when no candidate meets the scheme's
    conditions (e.g. ``N`` too small for every ``R`` found) or none is proven to.
    """
    from model.design.certified_bounds import (certify_constants, float_down, float_up, least_certified_N,
                                        nu_d_bound_enclosure, nu_f_bound_enclosure,
                                        spectral_radius_enclosure)
    from verify.exact.matrices import exact_matrix

    t0 = time.perf_counter()
    p = result.problem
    ranked = []
    for v, R, L, kind in result.candidates:
        sc = _independent(p, R, L)
        if sc is None:
            continue
        ranked.append((objective_value(sc, p), sc, R, L, kind))
    ranked.sort(key=lambda c: -c[0])
    failures = []
    for v, sc, R, L, kind in ranked:
        if v <= (_INFEASIBLE if p.objective == "N" else 0.0):
            break
        Rq = _exact_R(R)
        Lq = exact_matrix(np.asarray(L, dtype=float), name="L") if p.free_L else p.exact["L"]
        e = p.exact
        try:
            cc = certify_constants(p.scheme, A=e["A"], B=e["B"], C=e["C"], K=e["K"], L=Lq, R=Rq)
        except DesignError as exc:
            failures.append(f"{kind}: {exc}")
            continue
        nu_f = p.nu_f if p.general else 0
        if p.objective == "N":
            n_star = _critical_N(sc, float(p.nu_d), float(nu_f))
            start = max(1, int(math.floor(n_star)) - 2) if n_star is not None else 1
            N = least_certified_N(cc, p.nu_d, nu_f, start=start, odd=p.zoom_out)
            if N is None:
                failures.append(f"{kind}: no N proven")
                continue
            interval = (float(N), float(N))
            value = float(N)
        else:
            N = p.N
            ball = (nu_d_bound_enclosure(cc, N, nu_f) if p.objective == "nu_d"
                    else nu_f_bound_enclosure(cc, N, p.nu_d))
            if ball is None:
                failures.append(f"{kind}: conditions not proven at N = {N}")
                continue
            cap = 1.0 if p.objective == "nu_d" else min(0.5, 1 - float(p.nu_d))
            interval = (min(float_down(ball), cap), min(float_up(ball), cap))
            if not interval[0] > 0:
                failures.append(f"{kind}: certified bound {interval[0]:.6g} <= 0")
                continue
            value = v
        nb = nu_d_bound_enclosure(cc, N, nu_f)
        nu_interval = None if nb is None else (float_down(nb), float_up(nb))
        X = e["A"] - Lq * e["C"]
        schur = bool(spectral_radius_enclosure(X).upper() < 1)
        if not schur:
            failures.append(f"{kind}: A - LC not proven Schur")
            continue
        Lf = np.asarray(L, dtype=float)
        return CoderDesign(problem=p, R=Rq, L=Lq, R_float=np.asarray(R), L_float=Lf,
                           float_constants=sc,
                           certified=cc, N=int(N), value=value, certified_interval=interval,
                           nu_d_interval=nu_interval, paper=_paper_json(p), search=result,
                           data_rate=data_rate_limit(e["A"], p.gains.outputs, N=N, nu_d=p.nu_d),
                           origin=kind, schur_proven=schur,
                           seconds=result.seconds + time.perf_counter() - t0)
    what = {"nu_d": f"a positive nu_d bound at N = {p.N}", "nu_f": f"a positive nu_f bound at "
            f"N = {p.N}, nu_d = {float(p.nu_d or 0):g}", "N": f"any N for nu_d = {float(p.nu_d or 0):g}"}
    best = ranked[0][0] if ranked else None
    return NoDesign(problem=p, search=result, reason=f"no candidate R gives {what[p.objective]} "
                    f"under {p.label}", failures=failures, best_value=best, paper=_paper_json(p),
                    data_rate=data_rate_limit(p.exact["A"], p.gains.outputs, N=p.N, nu_d=p.nu_d),
                    seconds=result.seconds + time.perf_counter() - t0)


@dataclass(frozen=True)
class NoDesign:
    """The outcome when no candidate meets (or is proven to meet) the scheme's conditions.

    Attributes
    ----------
    reason : str
        One line.
    failures : list of str
        Why each feasible-looking candidate failed certification.
    best_value : float or None
        The best (infeasible) objective value seen, a measure of the violation.
    """

    problem: DesignProblem
    search: SearchResult
    reason: str
    failures: list
    best_value: float | None
    paper: dict
    data_rate: DataRateLimit
    seconds: float

    def to_json(self) -> dict:
        p = self.problem
        return {"system": p.system, "scheme": p.scheme, "theorem": p.label, "N": p.N,
                "objective": p.objective, "nu_d": None if p.nu_d is None else float(p.nu_d),
                "nu_f": float(p.nu_f) if p.general and p.objective != "nu_f" else None, "free": p.free,
                "zoom_out": p.zoom_out, "paper": self.paper, "designed": None,
                "improvement": None, "data_rate_limit": self.data_rate.to_json(),
                "zoom_out_limits": zoom_out_limits(p),
                "reason": self.reason, "failures": self.failures, "best_value": self.best_value,
                "method": self.search.method, "starts": [s.to_json() for s in self.search.starts],
                "evaluations": self.search.evaluations, "complete": self.search.complete,
                "stop_reason": self.search.stop_reason or None, "seconds": round(self.seconds, 4)}


def design_coder(problem: DesignProblem, **search_options) -> "CoderDesign | NoDesign":
    """:func:`run_search` then :func:`finish_design` (no time limit).

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> from model.design.problem import design_problem
    >>> p = design_problem(load_system("batch_reactor"), "estimate-contractive", N=71)
    >>> d = design_coder(p, starts=1, max_restarts=2)
    >>> d.value > 0.2 and d.certified_interval[0] > 0.2 and d.improvement > 2
    True
    """
    return finish_design(run_search(problem, **search_options))


def certify_design(problem: DesignProblem, R, L=None, *, kind: str = "given") -> "CoderDesign | NoDesign":
    """Certify a given coder ``(R, L)`` without a search (e.g. a committed design file).

    The paper's own ``R`` is a candidate too, so the result is never below it (as for
    :func:`design_coder`).  ``L`` defaults to the problem's (it must be the problem's
    unless ``free="R,L"``).

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> from model.design.problem import design_problem
    >>> p = design_problem(load_system("batch_reactor"), "estimate-contractive", N=71)
    >>> d = certify_design(p, paper_constants(p).transform.R.real, kind="paper")
    >>> round(d.certified_interval[0], 4), d.search.method
    (0.1064, 'none (a given coder, certified)')
    """
    t0 = time.perf_counter()
    L = problem.gains.L if L is None else np.asarray(L, dtype=float)
    if not problem.free_L and not np.array_equal(L, problem.gains.L):
        raise InputError("certify_design: with free = R the coder's L must be the problem's")
    R = np.asarray(R)
    paper = paper_constants(problem)
    candidates = [(objective_value(_independent(problem, R, L), problem), R, L, kind),
                  (objective_value(paper, problem), np.asarray(paper.transform.R), problem.gains.L,
                   "paper (as published)")]
    candidates.sort(key=lambda c: -c[0])
    result = SearchResult(problem=problem, method="none (a given coder, certified)",
                          candidates=candidates, starts=[], evaluations=0,
                          seconds=time.perf_counter() - t0)
    return finish_design(result)
