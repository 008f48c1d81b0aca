"""Empirical tightness of a DoS bound: bisection on the simulated closed loop.

Layer: ``model`` (float side), above :mod:`model.simulate`, :mod:`model.coders`
and :mod:`model.dos`; the DoS constraints are :class:`verify.dos.DosConstraints`.

A theorem gives a sufficient bound on ``ν_d`` (``coro:simle_case``,
``eq:DoS_cond_coro``) or on ``ν_f`` (``thm:state_conv``, ``eq:DoS_cond``).  How
close is it?  :func:`tightness_threshold` bisects, inside a bracket
``[lo, hi]``, the largest value of the variable at which **every** trajectory
(from the given initial states, under the given attacker, for ``steps`` steps)
converges, in the sense of :func:`run_verdict`.  The design is a plant with its
gains (:class:`model.plant.Design`); the transform ``R`` and the observer gain
``L`` are parameters, so a designed coder (another ``R``, another ``L``) can be
measured the same way.

What it claims and what it does not.  The verdict is a finite-horizon one
(averaged exponential rates), the attacker is one attacker, and the bisection
assumes the verdict switches once inside the bracket: ``bracketed`` says the
endpoints disagree (``lo`` converges, ``hi`` does not), and ``monotone`` whether
every verdict seen is consistent with a single switch.  Bisection values are
exact rationals (the constraints are exact); reports show them as floats.

References
----------
``coro:simle_case`` (``eq:DoS_cond_coro``), ``thm:state_conv`` (``eq:DoS_cond``),
``eq:DoS_rule`` (the default attacker), Section V.

Examples
--------
>>> from verify.systems import load_system
>>> from model.plant import design_gains
>>> d = design_gains(load_system("batch_reactor"))
>>> t = tightness_threshold(d, "estimate-contractive", 71, variable="nu_d", bracket=("0.05", "0.2"),
...                         Pi_d=2, steps=300, iterations=3)
>>> t.bracketed, round(t.threshold, 4), len(t.evaluations)   # short runs: a rough threshold
(True, 0.1156, 5)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any, Callable, Sequence

import numpy as np

from model.coders import ZoomOutSettings, make_coders, zoom_in_constants
from model.dos import make_attacker
from model.floats import float_array
from model.plant import Design, is_schur
from model.simulate import simulate
from verify.budget import checkpoint
from verify.dos import DosConstraints
from verify.errors import DesignError, DimensionError, InputError
from verify.numbers import parse_rational

__all__ = ["run_verdict", "TightnessResult", "closed_loop_converges", "tightness_threshold",
           "with_observer_gain", "VARIABLES"]

VARIABLES = ("nu_d", "nu_f")
"""The bisection variables: the duration rate ``ν_d`` or the frequency rate ``ν_f``."""


def _slope(values) -> float:
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v) & (v > 0)
    if ok.sum() < 2:
        return math.nan
    k = np.arange(len(v))[ok]
    return float(np.polyfit(k, np.log(v[ok]), 1)[0])


def run_verdict(result) -> dict:
    """Convergence of one run: the verdict of :mod:`model.simulate`, and the state's too.

    ``result.converged`` is the one definition of a converged run
    (:func:`model.simulate.converged_from_bounds`: not diverged, zoom-in reached,
    ``E_{R,T} < E_{R,T_1}`` and a negative least-squares slope of ``log E_R`` over the
    zoom-in steps); on top of it ``|x_k|_inf`` must have a negative least-squares slope
    of its logarithm over the zoom-in steps as well (the state follows ``E_R`` by the
    proof of ``thm:state_conv``; checking it catches a coder that breaks that link).
    Averaged rates are used because DoS bursts make both jump by orders of magnitude;
    near a threshold the rates are of order ``1e-3`` per step, so the verdict there is
    only as good as the horizon is long.

    Returns
    -------
    dict
        ``converging``, ``E_R_log_slope``, ``x_log_slope``, ``diverged``, ``T1``,
        ``attacks`` (lost steps), ``final_E_R``.
    """
    start = result.T1 if result.T1 is not None else result.steps
    er = _slope(result.E_R[start:])
    xs = _slope(np.max(np.abs(result.x[start:]), axis=1)) if not result.diverged else math.nan
    converging = bool(result.converged) and xs < 0
    return {"converging": bool(converging), "E_R_log_slope": er, "x_log_slope": xs,
            "diverged": bool(result.diverged), "T1": result.T1,
            "attacks": int((result.sigma == 0).sum()), "final_E_R": float(result.final_E_R)}


def with_observer_gain(design: Design, L: Any) -> Design:
    """The design with observer gain ``L`` instead of its own (``A - LC`` checked Schur, exactly).

    Raises
    ------
    DimensionError, DesignError
        ``L`` is not ``n x p`` or ``A - LC`` is not Schur stable.
    """
    L = float_array(L, "observer gain L")
    if L.shape != (design.n, design.outputs):
        raise DimensionError(f"observer gain L must be {design.n}x{design.outputs}, got {L.shape}")
    if not np.all(np.isfinite(L)):
        raise DesignError("observer gain L has non-finite entries")
    d = replace(design, L=L, gain_source=f"{design.gain_source}; L given")
    if not is_schur(d.A_LC):
        raise DesignError(f"A - LC is not Schur stable with the given L (spectral radius "
                          f"{d.spectral_radius_ALC:.6g})")
    return d


def closed_loop_converges(design: Design, scheme: str, N: int, constraints: DosConstraints, *,
                          attacker: str = "rule18", x0s: Sequence[Sequence[float]] = ((0, 0.5, 0.5, 1),),
                          steps: int = 2500, R: Any = None, E0: float = 0.01, kappa: float = 0.01,
                          zoom_out: bool = True) -> tuple[bool, list[dict]]:
    """Whether every trajectory from ``x0s`` converges (:func:`run_verdict`) under the attacker.

    Returns ``(all converge, verdicts)`` with one verdict per initial state.
    """
    constants = zoom_in_constants(design, scheme, N, R=R)
    cfg = make_coders(design, scheme, N, E0=E0, constants=constants,
                      zoom_out=ZoomOutSettings(E0x=E0, kappa=kappa) if zoom_out else False)
    verdicts = [run_verdict(simulate(cfg, list(x0), make_attacker(attacker, constraints), steps))
                for x0 in x0s]
    return all(v["converging"] for v in verdicts), verdicts


@dataclass(frozen=True)
class TightnessResult:
    """Outcome of :func:`tightness_threshold`.

    Attributes
    ----------
    variable : {"nu_d", "nu_f"}
    attacker : str
    steps : int
    bracket : (Fraction, Fraction)
        The endpoints searched.
    bracketed : bool
        ``lo`` converges and ``hi`` does not (else no threshold is claimed).
    threshold : float or None
        Midpoint of the final interval.
    last_converging, first_not_converging : Fraction or None
        The final interval.
    monotone : bool
        Every verdict seen is consistent with one switch at the threshold.
    evaluations : list of dict
        ``{variable: value, "converging": bool, ...}`` per value tried, with the
        :func:`run_verdict` of the first non-converging trajectory (or of the first one).
    """

    variable: str
    attacker: str
    steps: int
    bracket: tuple[Fraction, Fraction]
    bracketed: bool
    threshold: float | None
    last_converging: Fraction | None
    first_not_converging: Fraction | None
    monotone: bool
    evaluations: list = field(default_factory=list)

    def note(self) -> str:
        if not self.bracketed:
            ends = {float(e[self.variable]): e["converging"] for e in self.evaluations}
            lo, hi = (float(v) for v in self.bracket)
            return (f"no bracket: the endpoints {lo:g} (converging={ends.get(lo)}) and {hi:g} "
                    f"(converging={ends.get(hi)}) do not enclose a switch")
        return (f"bisection on {self.variable}; verdict = averaged log-rates of E_R and |x| over "
                f"the zoom-in part of {self.steps} steps"
                + ("" if self.monotone else f"; the verdicts seen are NOT monotone in "
                   f"{self.variable} (see evaluations)"))

    def to_json(self) -> dict:
        f = (lambda v: None if v is None else float(v))
        return {"variable": self.variable, "attacker": self.attacker, "steps": self.steps,
                "bracket": [float(v) for v in self.bracket], "bracketed": self.bracketed,
                "empirical_threshold": self.threshold, "monotone": self.monotone,
                "last_converging": f(self.last_converging),
                "first_not_converging": f(self.first_not_converging),
                "evaluations": self.evaluations, "note": self.note()}


def _rate(value: Any, name: str) -> Fraction | None:
    return None if value is None else parse_rational(value, name)


def tightness_threshold(design: Design, scheme: str, N: int, *, variable: str = "nu_d",
                        bracket: tuple[Any, Any], Pi_d: Any = 0, nu_d: Any = None,
                        Pi_f: Any = 0, nu_f: Any = None, attacker: str = "rule18",
                        x0s: Sequence[Sequence[float]] = ((0, 0.5, 0.5, 1),), steps: int = 2500,
                        iterations: int = 9, R: Any = None, L: Any = None, E0: float = 0.01,
                        kappa: float = 0.01, zoom_out: bool = True,
                        progress: Callable[[str], None] | None = None) -> TightnessResult:
    """The largest ``ν_d`` (or ``ν_f``) at which every trajectory converges, by bisection.

    Parameters
    ----------
    design : model.plant.Design
        Plant and gains.
    scheme : str
        One of :data:`model.conditions.SCHEMES`.
    N : int
        Quantization level.
    variable : {"nu_d", "nu_f"}
        What is bisected.  With ``"nu_d"`` the attacker obeys ``(Pi_d, v)`` and, when
        ``nu_f`` is given, ``(Pi_f, nu_f)``; with ``"nu_f"`` it obeys ``(Pi_d, nu_d)``
        (``nu_d`` required) and ``(Pi_f, v)``.
    bracket : (lo, hi)
        Exact numbers ``lo < hi``; the search claims a threshold only when ``lo``
        converges and ``hi`` does not.
    Pi_d, nu_d, Pi_f, nu_f : number
        The fixed DoS constants (``assump:duration``, ``assump:freq``).
    attacker : str
        :func:`model.dos.make_attacker` name (default ``rule18``, ``eq:DoS_rule``).
    x0s : sequence of initial states
        Every trajectory must converge.
    steps, iterations : int
        Horizon of each run and number of bisection steps.
    R : Transform or str, optional
        The transform (default: the scheme's Section V choice).
    L : array_like, optional
        An observer gain replacing the design's (:func:`with_observer_gain`).
    E0, kappa, zoom_out
        Coder settings (:func:`model.coders.make_coders`).
    progress : callable, optional
        ``progress(line)`` after each value tried (``"nu_d = 0.125: converges (3 of 11)"``).

    Returns
    -------
    TightnessResult

    Raises
    ------
    InputError
        Unknown variable, ``lo >= hi``, missing ``nu_d`` for ``variable="nu_f"``, bad
        constants (:class:`verify.dos.DosConstraints` validates each value tried).
    """
    if variable not in VARIABLES:
        raise InputError(f"variable must be one of {', '.join(VARIABLES)}, got {variable!r}")
    if isinstance(iterations, bool) or not isinstance(iterations, int) or iterations < 0:
        raise InputError(f"iterations must be a non-negative int, got {iterations!r}")
    lo, hi = (parse_rational(v, f"bracket[{i}]") for i, v in enumerate(bracket))
    if not lo < hi:
        raise InputError(f"bracket must satisfy lo < hi, got ({lo}, {hi})")
    nd, nf = _rate(nu_d, "nu_d"), _rate(nu_f, "nu_f")
    if variable == "nu_f" and nd is None:
        raise InputError("bisection on nu_f needs a fixed nu_d")
    if L is not None:
        design = with_observer_gain(design, L)

    def constraints(v: Fraction) -> DosConstraints:
        if variable == "nu_d":
            return DosConstraints(duration=(Pi_d, v), frequency=None if nf is None else (Pi_f, nf))
        return DosConstraints(duration=(Pi_d, nd), frequency=(Pi_f, v))

    for v in (lo, hi):          # validate both ends before simulating anything
        constraints(v)
    evaluations: list[dict] = []

    def converges(v: Fraction) -> bool:
        checkpoint({"evaluations": len(evaluations)})     # honours an active --timeout
        ok, verdicts = closed_loop_converges(design, scheme, N, constraints(v), attacker=attacker,
                                             x0s=x0s, steps=steps, R=R, E0=E0, kappa=kappa,
                                             zoom_out=zoom_out)
        shown = next((x for x in verdicts if not x["converging"]), verdicts[0])
        evaluations.append({variable: float(v), **shown, "converging": ok})
        if progress is not None:
            progress(f"{variable} = {float(v):.4f}: {'converges' if ok else 'does not converge'} "
                     f"({len(evaluations)} of at most {iterations + 2})")
        return ok

    ok_lo, ok_hi = converges(lo), converges(hi)
    bracketed = ok_lo and not ok_hi
    a, b = lo, hi
    if bracketed:
        for _ in range(iterations):
            mid = (a + b) / 2
            if converges(mid):
                a = mid
            else:
                b = mid
    monotone = bracketed and all(e["converging"] == (e[variable] <= float(a)) for e in evaluations)
    return TightnessResult(variable=variable, attacker=attacker, steps=steps, bracket=(lo, hi),
                           bracketed=bracketed, threshold=float((a + b) / 2) if bracketed else None,
                           last_converging=a if bracketed else None,
                           first_not_converging=b if bracketed else None, monotone=monotone,
                           evaluations=evaluations)
