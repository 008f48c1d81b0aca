"""Coder design: the ``R`` (and observer gain ``L``) that tolerates the most DoS, certified.

Layer: ``model`` (float search), above :mod:`model.control.conditions`,
:mod:`model.control.transforms`, :mod:`model.control.plant`; the verdict comes from
:mod:`model.design.certified_bounds` (exact rationals and ``arb`` balls).  SciPy is
imported inside the search functions only.

The paper leaves the choice of ``R`` open (remark after ``coro:simle_case``:
"it is difficult to design the matrix R ... without employing metaheuristics
... We leave this issue for future investigation") and uses ``R = V^-1``
(eigenvectors, ``eq:R_choice_ex1``, ``eq:R_choice_ex2``).  This module searches
``R`` directly.

Problem (:func:`design_problem`)
--------------------------------
For one scheme (``estimate-general`` = ``thm:state_conv``,
``estimate-contractive`` = ``coro:simle_case``, ``origin-general`` =
``thm:state_conv_origin``, ``origin-contractive`` = ``coro:simle_case_origin``)
the constants ``θ_a``, ``M_0``, ``ρ``, ``M``, ``||CR^-1||`` of
:class:`model.control.conditions.SchemeConstants` (the symbol table of :mod:`model.control.conditions`;
``θ_0 = M_0 ρ + Δ``, ``θ = ρ + Δ``, ``Δ = M ||CR^-1|| / N``) are functions of ``R``
(``R_cl``, ``2n x 2n``, for the origin schemes) and, with ``free="R,L"``, of ``L``.
Objectives:

``nu_d``
    maximise the ``nu_d`` bound at the given ``N`` (and ``nu_f``, general schemes):
    ``log(1/θ)/log(θ_a/θ) - log(θ_0/θ)/log(θ_a/θ) nu_f``;
``N``
    minimise the quantization level ``N`` that meets given ``(nu_d, nu_f)``; the
    search minimises the real critical level ``N*`` (the condition holds exactly for
    ``N > N*``) and the result is the least integer (odd with zoom-out) proven to work;
``nu_f``
    maximise the ``nu_f`` bound at given ``N`` and ``nu_d`` (general schemes):
    ``(intercept - nu_d) / (-slope)``, at most ``min(0.5, 1 - nu_d)``.

Each scheme's constraint is part of the objective: ``eq:R_ALC_cond``
(``||R X R^-1|| < 1``) for the contractive schemes, ``eq:N_cond`` always; an
infeasible ``R`` gets a penalty that measures the violation (continuous at the
boundary), so a local search walks into the feasible set.  For the general schemes
``rho = varrho(X)`` (the paper's choice) and ``M_0``, ``M`` are the sups of
``eq:normcond_all`` (from the eigendecomposition of ``X``, like
:func:`model.control.conditions.norm_sup`).

Search (:func:`run_search`)
---------------------------
Multi-start local optimisation.  ``R`` is parametrised with its scale removed:
every constant is invariant under ``R -> c R``, so the entry of largest modulus is
fixed to 1 and the other ``n^2 - 1`` entries (plus the ``n p`` entries of ``L``)
are the coordinates; the chart is re-centred at every restart.  Starts: the
paper's ``R`` (always the first; a complex ``R = V^-1`` is replaced by its real
form, rows ``Re v``, ``Im v`` for a conjugate pair, and the complex ``R`` itself is
kept as a candidate), then alternately the paper's ``R`` times ``I + 0.5 G`` and a
Gaussian matrix ``G`` (seeded).  Methods (measured in
``tests/benchmarks/bench_design.py``):

``nelder-mead``
    adaptive Nelder--Mead on the exact (nonsmooth) objective, restarted from its
    own optimum until a restart gains less than ``1e-7``;
``lbfgsb-smooth``
    L-BFGS-B on a smooth surrogate (``|x| -> sqrt(x^2 + delta^2)``, the max over
    rows (and over ``l`` in the sups) replaced by a log-sum-exp with temperature
    ``tau``, continued over ``tau = 0.1 ... 0.001``); analytic gradients for the
    contractive schemes (objectives ``nu_d``, ``N``, :func:`_smooth_gradient`),
    finite differences otherwise;
``hybrid`` (default)
    ``lbfgsb-smooth``, then at most 5 ``nelder-mead`` restarts from its result on
    the exact objective;
``differential-evolution``
    SciPy's differential evolution in a box of half-width 0.3 (in the chart's scale)
    around the start, which is in the initial population.

Measured on the batch reactor at ``N = 71`` (``coro:simle_case``, one start from the
paper's ``R``, bound reached and seconds; ``--free R`` / ``--free R,L``): hybrid
0.2600 in 1.8 s / 0.668 in 4.5 s; lbfgsb-smooth 0.2599 in 0.6 s / 0.667 in 2.0 s;
nelder-mead 0.2590 in 7.7 s / 0.444 in 19.7 s; differential-evolution 0.2575 in
9.0 s / 0.323 in 16.3 s.  The search runs with one OpenBLAS thread
(:func:`_single_threaded_blas`): with two, L-BFGS-B was 20x slower on a loaded
2-core machine.

Every candidate (the best of each start, the paper's own ``R``) is re-evaluated by
the independent :func:`model.control.conditions.scheme_constants` and the best is kept, so
the design is never below the paper's choice.  With zoom-out the coder also needs
the zoom-out conditions (:func:`zoom_out_limits`, ``thm:DoS_duration``,
``thm:DoS_frequency_duration``, from the exact :func:`verify.dos.consecutive.zoom_out_bounds`);
they are reported beside the zoom-in bound.

Verdict (:func:`finish_design`)
-------------------------------
The floats are rounded to rationals through their shortest repr (the decimal
``repr(x)`` read exactly, so the float of the rational is the float found), and
:func:`model.design.certified_bounds.certify_constants` proves the constants; the
reported bound is the lower end of an ``arb`` ball (for ``N``: the least ``N``
at which the condition is proven).  With ``free="R,L"``, ``A - LC`` Schur is proven
(spectral-radius enclosure; for the contractive schemes ``||R(A-LC)R^-1|| < 1``
already proves it).

The design file (:func:`design_file_text`, :func:`load_design_file`) is TOML::

    R = [["0.51916736", ...], ...]          # exact decimals (R_imag too if complex)
    [design]                                  # the keys of a system file's [design]
    K = [[...]]                               # table: the gains the design is certified with
    L = [[...]]
    [certificate]                             # what was proven (informational)
    scheme = "estimate-contractive" ...

:func:`resolve_coder` is the one place that turns ``--R CHOICE|FILE`` and ``--L FILE``
into a coder (used by ``simulate``, ``thresholds``, ``design`` and ``check`` specs): a
design file's ``[design]`` ``K`` and ``L`` come with its ``R`` (a designed ``R`` with another
``L`` is another coder, so that mix is refused, never made silently), and ``A - LC`` is
decided Schur exactly over Q.  :func:`load_design_file` and :func:`load_observer_gain` read
the files strictly.

Tightness (:func:`design_tightness`)
------------------------------------
:func:`model.control.tightness.tightness_threshold` with the designed ``R`` and ``L``: per attacker
(``eq:DoS_rule``, look-ahead), with zoom-out on (the combined coder, guaranteed only below
the zoom-out cap ``nu_d < 1/eta`` of ``thm:DoS_duration``) and zoom-in only (from
``|x0| <= E0``).  :func:`certify_design` certifies a given coder without a search.

References
----------
``eq:normcond_all``, ``eq:theta_def_all``, ``thm:state_conv`` (``eq:N_cond``,
``eq:DoS_cond``), ``sec:Choice_of_R``, ``eq:R_ALC_cond``, ``coro:simle_case``
(``eq:N_cond_coro``, ``eq:DoS_cond_coro``) and the remarks after it,
``thm:state_conv_origin``, ``coro:simle_case_origin``, ``assump:odd``,
``eq:R_choice_ex1``, ``eq:R_choice_ex2``, Section V.

Examples
--------
>>> from verify.systems.files import load_system
>>> p = design_problem(load_system("batch_reactor"), "estimate-contractive", N=71)
>>> p.objective, p.size, p.free, round(paper_value(p), 4)
('nu_d', 4, 'R', 0.1064)
>>> round(data_rate_limit(p.exact["A"], 2, N=71).nu_d_limit, 4)
0.9518
"""

from __future__ import annotations

import contextlib
import itertools
import math
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from model.control.conditions import (SCHEME_LABELS, NormSup, SchemeConstants, SchemeKind, check_dos_bounds,
                              check_scheme, scheme_constants)
from model.control.floats import float_array, float_vector, to_float
from model.control.plant import Design, design_gains
from model.control.transforms import Transform, closed_loop_matrices, inf_norm, user_transform
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, DesignError, DimensionError, InputError, SystemFileError
from verify.exact.numbers import format_exact

__all__ = [
    "OBJECTIVES",
    "FREE_CHOICES",
    "SEARCH_METHODS",
    "DesignProblem",
    "design_problem",
    "DataRateLimit",
    "data_rate_limit",
    "spectral_ceiling",
    "zoom_out_limits",
    "paper_constants",
    "paper_value",
    "objective_value",
    "StartRecord",
    "SearchResult",
    "run_search",
    "CoderDesign",
    "NoDesign",
    "finish_design",
    "design_coder",
    "certify_design",
    "design_file_text",
    "write_design_file",
    "DesignFile",
    "load_design_file",
    "load_observer_gain",
    "Coder",
    "resolve_coder",
    "TIGHTNESS_ATTACKERS",
    "design_tightness",
]

OBJECTIVES = ("nu_d", "N", "nu_f")
FREE_CHOICES = ("R", "R,L")
SEARCH_METHODS = ("nelder-mead", "lbfgsb-smooth", "hybrid", "differential-evolution")

# A restart of Nelder--Mead that gains less than this ends a start.
_RESTART_GAIN = 1e-7
_MAX_RESTARTS = 40
_SUP_RTOL = 1e-13
_MAX_SUP_TERMS = 400
_SMOOTH_TAUS = (0.1, 0.03, 0.01, 0.003, 0.001)
_INFEASIBLE = -100.0
_DE_WIDTH = 0.3
# Nelder--Mead restarts that polish the L-BFGS-B result in the hybrid method.
_HYBRID_POLISH = 5


# -- the problem ---------------------------------------------------------------------------

@dataclass(frozen=True)
class DesignProblem(SchemeKind):
    """What to design: scheme, objective, the fixed data, and the exact plant.

    Attributes
    ----------
    system : str
        System name.
    scheme : str
        One of :data:`model.control.conditions.SCHEMES`.
    objective : str
        ``"nu_d"``, ``"N"`` or ``"nu_f"`` (:data:`OBJECTIVES`).
    N : int or None
        Quantization level (None for ``objective="N"``).
    nu_d : Fraction or None
        DoS duration bound (objectives ``N`` and ``nu_f``).
    nu_f : Fraction
        DoS frequency bound (general schemes; 0 otherwise).
    free : str
        ``"R"`` or ``"R,L"``.
    zoom_out : bool
        The coder starts with the zoom-out stage (``N`` odd, ``assump:odd``).
    gains : model.control.plant.Design
        Plant and default gains (floats).
    exact : dict
        ``A``, ``B``, ``C``, ``K``, ``L`` as ``flint.fmpq_mat`` (``K``, ``L`` read through
        their shortest repr).
    """

    system: str
    scheme: str
    objective: str
    N: int | None
    nu_d: Fraction | None
    nu_f: Fraction
    free: str
    zoom_out: bool
    gains: Design
    exact: dict = field(repr=False)

    @property
    def label(self) -> str:
        return SCHEME_LABELS[self.scheme]

    @property
    def free_L(self) -> bool:
        return self.free == "R,L"

    @property
    def size(self) -> int:
        return 2 * self.gains.n if self.origin else self.gains.n


def _gains_exact(d: Design) -> dict:
    from verify.exact.matrices import exact_matrix

    if d.exact is None:
        raise DesignError("the design needs the exact system (build the gains with design_gains)")
    return {"A": d.exact.A, "B": d.exact.B, "C": d.exact.C,
            "K": exact_matrix(d.K, name="K"), "L": exact_matrix(d.L, name="L")}


def spectral_ceiling(problem: DesignProblem):
    """``(varrho(X), varrho(X_a))`` enclosures when ``L`` is fixed, else None.

    Every ``R`` has ``||R X R^-1|| >= varrho(X)``, ``θ_a >= varrho(X_a)`` (``X_a = A`` or
    ``A_op``) and ``theta_0 >= theta > varrho(X)``, so the DoS condition fails for every
    ``R`` and ``N`` when ``(1 - nu_d) log varrho(X) + nu_d log varrho(X_a) >= 0``.
    """
    if problem.free_L:
        return None
    from model.design.certified_bounds import exact_closed_loop, spectral_radius_enclosure

    e = problem.exact
    if problem.origin:
        cl = exact_closed_loop(e["A"], e["B"], e["C"], e["K"], e["L"])
        X, Xa = cl["A_cl"], cl["A_op"]
    else:
        X, Xa = e["A"] - e["L"] * e["C"], e["A"]
    return spectral_radius_enclosure(X), spectral_radius_enclosure(Xa)


def _spectrally_infeasible(problem: DesignProblem, nu_d: Fraction) -> bool:
    import flint

    ceil = spectral_ceiling(problem)
    if ceil is None:
        return False
    rX, ra = ceil
    if not (rX.lower() > 0 and ra.lower() > 0):
        return False
    with flint.ctx.workprec(128):
        q = flint.fmpq(nu_d.numerator, nu_d.denominator)
        h = (1 - q) * rX.log() + q * ra.log()
        return bool(h.lower() >= 0)


def design_problem(system, scheme: str, *, objective: str = "nu_d", N: int | None = None,
                   nu_d=None, nu_f=None, free: str = "R", zoom_out: bool = True,
                   gains: Design | None = None, exact_gains: dict | None = None) -> DesignProblem:
    """Validate a design problem (bad input and provably infeasible objectives raise).

    Parameters
    ----------
    system : verify.systems.files.System
        Exact system.
    scheme : str
        Encoding scheme.
    objective : str
        ``"nu_d"`` (needs ``N``), ``"N"`` (needs ``nu_d``, no ``N``) or ``"nu_f"``
        (general schemes; needs ``N`` and ``nu_d``).
    N : int, optional
        Quantization level.
    nu_d, nu_f : number, optional
        DoS bounds, read exactly (``nu_f`` only for the general schemes).
    free : str
        ``"R"`` or ``"R,L"``.
    zoom_out : bool
        Design for the combined zoom-out/zoom-in coder (``N`` odd).
    gains : model.control.plant.Design, optional
        Default: :func:`model.control.plant.design_gains` (Section V gains).
    exact_gains : dict, optional
        ``{"K": fmpq_mat, "L": fmpq_mat}``: the gains exactly (e.g. :attr:`Coder.K_exact`,
        :attr:`Coder.L_exact` of a design file); default: ``gains``' floats read through
        their shortest repr.

    Raises
    ------
    InputError
        Unknown scheme/objective, missing or superfluous arguments, ``N`` even with
        zoom-out (``assump:odd``), bounds out of range, or an objective that no coder
        can meet: ``N`` at or below the data-rate limit (:func:`data_rate_limit`), or
        ``nu_d`` beyond the spectral ceiling of every ``R`` (fixed ``L``,
        :func:`spectral_ceiling`).

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> s = load_system("batch_reactor")
    >>> design_problem(s, "estimate-contractive", N=70)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: the combined zoom-out/zoom-in coder needs an odd N (assump:odd), got 70; design a zoom-in-only coder (zoom_out=False, --zoom-in-only) for an even N
    >>> design_problem(s, "estimate-contractive", objective="N", nu_d="0.35")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: infeasible objective: nu_d = 0.35 is beyond the spectral ceiling of coro:simle_case with this L (every R has ||R(A-LC)R^-1|| >= varrho(A-LC), ||RAR^-1|| >= varrho(A), so no N works); let L move (--free R,L) or lower nu_d
    """
    check_scheme(scheme)
    if objective not in OBJECTIVES:
        raise InputError(f"unknown objective {objective!r}: expected one of {', '.join(OBJECTIVES)}")
    if free not in FREE_CHOICES:
        raise InputError(f"--free must be R or R,L, got {free!r}")
    from verify.exact.numbers import parse_rational

    label = SCHEME_LABELS[scheme]
    general = scheme.endswith("general")
    nu_d_q = None if nu_d is None else parse_rational(nu_d, "nu_d")
    nu_f_q = None if nu_f is None else parse_rational(nu_f, "nu_f")
    for value, name in ((nu_d_q, "nu_d"), (nu_f_q, "nu_f")):
        if value is not None:
            to_float(value, name)           # the search computes with float(nu): 1e-400 would be 0
    if nu_f_q is not None and not general:
        raise InputError(f"{scheme} ({label}) has no frequency assumption: drop --nu-f")
    if objective == "nu_d":
        if N is None:
            raise InputError("objective nu_d needs --N")
        if nu_d_q is not None:
            raise InputError("objective nu_d maximises the nu_d bound: drop --nu-d")
    elif objective == "N":
        if N is not None:
            raise InputError("objective N searches the quantization level: drop --N")
        if nu_d_q is None:
            raise InputError("objective N needs --nu-d (and --nu-f for the general schemes)")
    else:
        if not general:
            raise InputError(f"objective nu_f needs a general scheme (estimate-general, origin-general): "
                             f"{scheme} ({label}) has no frequency assumption")
        if N is None or nu_d_q is None:
            raise InputError("objective nu_f needs --N and --nu-d")
    nu_f_q = Fraction(0) if nu_f_q is None else nu_f_q
    check_dos_bounds(0 if nu_d_q is None else nu_d_q, nu_f_q)
    if nu_d_q is not None and nu_d_q + nu_f_q > 1:
        raise InputError(f"nu_d + nu_f = {float(nu_d_q + nu_f_q):g} > 1: no DoS pattern has that "
                         f"many attacked steps plus attack onsets per step")
    if nu_d_q is not None and nu_d_q >= 1:
        raise InputError("nu_d must be < 1: with nu_d = 1 every packet may be lost")
    if N is not None:
        if isinstance(N, bool) or int(N) != N or int(N) < 1:
            raise InputError(f"N must be a positive integer, got {N!r}")
        N = int(N)
        if zoom_out and N % 2 == 0:
            raise InputError(f"the combined zoom-out/zoom-in coder needs an odd N (assump:odd), got {N}; "
                             f"design a zoom-in-only coder (zoom_out=False, --zoom-in-only) for an even N")
    d = design_gains(system) if gains is None else gains
    exact = _gains_exact(d)
    if exact_gains:
        exact.update({k: v for k, v in exact_gains.items() if k in ("K", "L") and v is not None})
    if zoom_out:
        from verify.runtime.errors import NotObservableError
        from verify.observability.primitives import observability_index

        try:
            observability_index(exact["A"], exact["C"])
        except NotObservableError as exc:
            raise NotObservableError(f"the zoom-out stage needs (C, A) observable "
                                     f"(assump:observability): {exc}; design a zoom-in-only "
                                     f"coder (zoom_out=False, --zoom-in-only)") from None
    problem = DesignProblem(system=getattr(system, "name", "system"), scheme=scheme, objective=objective,
                            N=N, nu_d=nu_d_q, nu_f=nu_f_q, free=free, zoom_out=bool(zoom_out),
                            gains=d, exact=exact)
    rate = data_rate_limit(exact["A"], d.outputs, N=N, nu_d=nu_d_q)
    if N is not None and rate.nu_d_limit <= 0:
        raise InputError(f"infeasible objective: N = {N} is at or below the data-rate limit: "
                         f"{d.outputs} log2 N = {rate.bits_per_step:.4g} bits per step <= "
                         f"{rate.unstable_bits:.4g} = sum log2|lambda_i(A)| over unstable "
                         f"eigenvalues; no coder stabilises even without DoS")
    if objective == "nu_f" and rate.nu_d_limit <= float(nu_d_q):
        raise InputError(f"infeasible objective: nu_d = {float(nu_d_q):g} >= the data-rate limit "
                         f"{rate.nu_d_limit:.4g} at N = {N}: no coder stabilises")
    if objective in ("N", "nu_f") and _spectrally_infeasible(problem, nu_d_q):
        xn = "A_cl" if problem.origin else "A-LC"
        an = "A_op" if problem.origin else "A"
        raise InputError(f"infeasible objective: nu_d = {float(nu_d_q):g} is beyond the spectral "
                         f"ceiling of {label} with this L (every R has ||R({xn})R^-1|| >= "
                         f"varrho({xn}), ||R{an}R^-1|| >= varrho({an}), so no N works); let L move "
                         f"(--free R,L) or lower nu_d")
    return problem


# -- the data-rate limit -------------------------------------------------------------------

@dataclass(frozen=True)
class DataRateLimit:
    """The data-rate limit under DoS (a physical reference, not the paper's bound).

    Attributes
    ----------
    unstable_bits : float
        ``sum_{|lambda_i| >= 1} log2 |lambda_i(A)|`` (upper end of its enclosure).
    unstable_bits_interval : tuple of float
    outputs : int
        ``p``: the coder sends ``p log2 N`` bits per received step (``N^p`` boxes).
    N : int or None
    bits_per_step : float or None
        ``p log2 N``.
    nu_d_limit : float or None
        ``1 - unstable_bits / (p log2 N)`` (upper end): no coder stabilises at a DoS
        duration ratio ``nu_d >= nu_d_limit``.
    nu_d : float or None
    N_min : float or None
        ``2^(unstable_bits / ((1 - nu_d) p))``: no coder with ``N`` at or below it
        stabilises at ``nu_d``.
    """

    unstable_bits: float
    unstable_bits_interval: tuple[float, float]
    outputs: int
    N: int | None = None
    bits_per_step: float | None = None
    nu_d_limit: float | None = None
    nu_d: float | None = None
    N_min: float | None = None

    def to_json(self) -> dict:
        return {"unstable_bits": self.unstable_bits,
                "unstable_bits_interval": list(self.unstable_bits_interval),
                "outputs": self.outputs, "N": self.N, "bits_per_step": self.bits_per_step,
                "nu_d_limit": self.nu_d_limit, "nu_d": self.nu_d, "N_min": self.N_min,
                "reference": "data-rate theorem (Nair and Evans, SIAM J. Control Optim. 2004; "
                             "Tatikonda and Mitter, IEEE TAC 2004); DoS: Feng, Cetinkaya, Ishii, "
                             "Tesi, De Persis, IEEE TAC 2021"}


def data_rate_limit(A, outputs: int, *, N: int | None = None, nu_d=None) -> DataRateLimit:
    """The data-rate limit for DoS with duration ratio ``nu_d``.

    The data-rate theorem (Nair and Evans, "Stabilizability of stochastic linear
    systems with finite feedback data rates", SIAM J. Control Optim. 43(2), 2004;
    Tatikonda and Mitter, "Control under communication constraints", IEEE TAC
    49(7), 2004): a plant is stabilizable over a channel of average rate ``R_c``
    bits per step only if ``R_c > sum_{|lambda_i| >= 1} log2 |lambda_i(A)|``.  Under
    DoS with duration ratio ``nu_d`` a coder that sends ``p log2 N`` bits per received
    step (the ``N^p`` boxes of ``eq:quantization``) delivers on average at most
    ``(1 - nu_d) p log2 N`` bits per step, so no such coder stabilises when
    ``(1 - nu_d) p log2 N <= sum log2 |lambda_i(A)|`` (the DoS trade-off between
    data rate and duration: Feng, Cetinkaya, Ishii, Tesi, De Persis, "Resilient
    quantized control under denial-of-service: co-designing a deadbeat controller
    and transmission protocol", IEEE TAC 66(8), 2021).  Batch reactor, ``N = 71``:
    ``nu_d < 0.952``.

    Parameters
    ----------
    A : flint.fmpq_mat
        Exact plant matrix (its eigenvalues are enclosed rigorously).
    outputs : int
        Number of outputs ``p``.
    N : int, optional
        Quantization level: gives ``nu_d_limit``.
    nu_d : number, optional
        Gives ``N_min``.

    Examples
    --------
    ``A = diag(4, 1/2)``, one output: 2 bits per step are needed.

    >>> from flint import fmpq_mat
    >>> r = data_rate_limit(fmpq_mat([[4, 0], [0, "1/2"]]), 1, N=16, nu_d="1/4")
    >>> round(r.unstable_bits, 12), round(r.nu_d_limit, 12), round(r.N_min, 9)
    (2.0, 0.5, 6.349604208)
    """
    import flint

    from model.design.certified_bounds import PREC, float_down, float_up, unstable_log2_sum

    ball = unstable_log2_sum(A)
    lo, hi = float_down(ball), float_up(ball)
    out: dict[str, Any] = {"unstable_bits": hi, "unstable_bits_interval": (lo, hi),
                           "outputs": int(outputs)}
    p = int(outputs)
    with flint.ctx.workprec(PREC):
        if N is not None:
            # upper end: no coder stabilises at nu_d >= nu_d_limit (proven)
            bits = p * flint.arb(int(N)).log() / flint.arb(2).log()
            out.update(N=int(N), bits_per_step=float(bits.mid()),
                       nu_d_limit=float_up(1 - ball / bits) if int(N) > 1 else -math.inf)
        if nu_d is not None:
            from verify.exact.numbers import parse_rational

            q = parse_rational(nu_d, "nu_d")
            v = flint.fmpq(q.numerator, q.denominator)
            # lower end: no coder with N <= N_min stabilises at nu_d (proven)
            out.update(nu_d=float(q), N_min=(float_down((ball / ((1 - v) * p) * flint.arb(2).log()).exp())
                                             if q < 1 else math.inf))
    return DataRateLimit(**out)


def zoom_out_limits(problem: DesignProblem) -> dict | None:
    """The zoom-out conditions the combined coder needs besides the zoom-in bound (None without zoom-out).

    ``thm:DoS_duration``: ``nu_d < 1/eta``; ``thm:DoS_frequency_duration``:
    ``nu_d < 1 - (eta - 1) nu_f`` (``eta`` = exact observability index), the ``ν_d``
    limits of :func:`verify.dos.consecutive.zoom_out_bounds` at the problem's ``ν_f``
    (general schemes): what the ``consecutive`` zoom-out mode (``eta`` consecutive received
    outputs) needs.  The designed bound is the zoom-in bound (``assum:initial_bound``);
    with zoom-out the coder is guaranteed only where one of these holds too.

    ``general`` (issue 22): the ``general`` zoom-out mode ends with any received times whose
    ``O({s_m})`` has full column rank (condition (C2)).  Under ``assump:duration`` that holds
    for every admissible pattern and every ``Π_d`` exactly when ``ν_d < ν_d*``
    (:func:`verify.observability.duration.nu_d_threshold`, Theorem 2 there; from the time the
    zoom-out range has captured the state on, the pattern is admissible with the shifted
    budget ``Π_d + ν_d T``, and the same ``ν_d``), so that mode's limit is the exact
    ``ν_d*`` instead of ``1/eta``: ``nu_d`` (float) and ``nu_d_threshold`` (exact, ``"p/q"``).
    """
    if not problem.zoom_out:
        return None
    from verify.dos.consecutive import zoom_out_bounds
    from verify.observability.primitives import observability_index

    eta = observability_index(problem.exact["A"], problem.exact["C"])
    frequency_duration, duration = zoom_out_bounds(eta)
    fd = None
    if problem.general:
        fd = float(frequency_duration.nu_d_intercept + frequency_duration.nu_d_slope * problem.nu_f)
    from verify.exact.numbers import format_rational
    from verify.observability.duration import nu_d_threshold

    star = nu_d_threshold(problem.exact["A"], problem.exact["C"]).value
    return {"eta": eta, "thm:DoS_duration": float(duration.nu_d_intercept),
            "thm:DoS_frequency_duration": fd,
            "general": {"nu_d": float(star), "nu_d_threshold": format_rational(star)}}


# -- float evaluation ----------------------------------------------------------------------

def _smooth_max(v: np.ndarray, tau: float) -> float:
    s = tau * max(float(np.mean(np.abs(v))), 1e-300)
    m = float(np.max(v))
    return m + s * math.log(float(np.sum(np.exp((v - m) / s))))


def _norm_smooth(M: np.ndarray, tau: float, delta: float) -> float:
    r = np.sqrt(np.abs(M) ** 2 + delta ** 2).sum(axis=1)
    return _smooth_max(r, tau)


class _Spectral:
    """Eigendecomposition of ``X`` for the sups ``sup_l ||R X^l Y|| / rho^l`` (floats)."""

    def __init__(self, X: np.ndarray):
        mu, V = np.linalg.eig(X)
        if not np.all(np.isfinite(mu)):
            raise DesignError("X has non-finite eigenvalues")
        self.rho = float(np.max(np.abs(mu)))
        if not self.rho > 0:
            raise DesignError("varrho(X) = 0: choose rho explicitly")
        W = np.linalg.inv(V)
        # unit-norm columns: |V| <= 1, so a huge V^-1 means no well-conditioned eigenbasis
        if not np.all(np.isfinite(W)) or np.abs(W).max() > 1e12:
            raise DesignError("X has no well-conditioned eigenvector basis")
        self.V, self.W = V, W
        mus = mu / self.rho
        a = np.abs(mus)
        self.dom = [i for i in range(len(mu)) if a[i] > 1 - 1e-9]
        sub = [a[i] for i in range(len(mu)) if i not in self.dom]
        r2 = max(sub) if sub else 0.0
        m = 1 if r2 == 0 else int(math.ceil(math.log(_SUP_RTOL) / math.log(r2)))
        self.m = max(1, min(m, _MAX_SUP_TERMS))
        self.powers = mus[None, :] ** np.arange(self.m)[:, None]
        self.pair = (len(self.dom) == 2 and abs(mus[self.dom[0]].imag) > 1e-12)

    def sup(self, R: np.ndarray, Y: np.ndarray, smooth: tuple[float, float] | None) -> float:
        RV = R @ self.V
        WY = self.W @ Y
        T = np.einsum("ik,lk,kj->lij", RV, self.powers, WY)
        if smooth is None:
            terms = np.abs(T).sum(axis=2).max(axis=1)
        else:  # _norm_smooth of every T[l] at once
            tau, delta = smooth
            rows = np.sqrt(np.abs(T) ** 2 + delta ** 2).sum(axis=2)
            scale = tau * np.maximum(rows.mean(axis=1), 1e-300)
            top = rows.max(axis=1)
            terms = top + scale * np.log(np.exp((rows - top[:, None]) / scale[:, None]).sum(axis=1))
        if len(self.dom) == 1:
            i = self.dom[0]
            limit = inf_norm(np.outer(RV[:, i], WY[i]))
        elif self.pair and WY.shape[1] <= 12:
            # sup over the phase of ||2 Re(e^{i psi} G)||, G = u w^T: max_s |sum_k s_k 2 w_k| max|u|
            i = self.dom[0]
            k = WY.shape[1]
            signs = np.array(list(itertools.product((1.0, -1.0), repeat=k - 1))).reshape(-1, k - 1)
            S = 2 * WY[i, 0] + signs @ (2 * WY[i, 1:])
            limit = float(np.max(np.abs(RV[:, i]))) * float(np.max(np.abs(S)))
        else:
            limit = sum(inf_norm(np.outer(RV[:, i], WY[i])) for i in self.dom)
        if smooth is None:
            return max(float(terms.max()), limit)
        return _smooth_max(np.append(terms, limit), smooth[0])


class _Evaluator:
    """The constants of a candidate ``(R, L)`` as a :class:`SchemeConstants` (floats, fast)."""

    def __init__(self, problem: DesignProblem):
        self.p = problem
        self._fixed = None if problem.free_L else self._matrices(problem.gains.L)

    def _matrices(self, L: np.ndarray):
        g = self.p.gains
        if self.p.origin:
            cl = closed_loop_matrices(g.A, g.B, g.C, g.K, L)
            X, Xa, Lx, Cx = cl["A_cl"], cl["A_op"], cl["L_cl"], cl["C_cl"]
        else:
            X, Xa, Lx, Cx = g.A - L @ g.C, g.A, L, g.C
        spectral = None
        if self.p.general:
            spectral = _Spectral(X)
        return X, Xa, Lx, Cx, spectral

    def constants(self, R: np.ndarray, L: np.ndarray | None = None,
                  smooth: tuple[float, float] | None = None) -> SchemeConstants | None:
        """None when ``R`` is (numerically) singular or ``X`` is not usable."""
        if not np.all(np.isfinite(R)):
            return None
        try:
            mats = self._fixed if self._fixed is not None else self._matrices(L)
        except (DesignError, np.linalg.LinAlgError):
            return None
        X, Xa, Lx, Cx, spectral = mats
        try:
            Ri = np.linalg.inv(R)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(Ri)) or np.abs(Ri).max() * np.abs(R).max() > 1e13:
            return None
        nrm = inf_norm if smooth is None else (lambda M: _norm_smooth(M, *smooth))
        theta_a = nrm(R @ Xa @ Ri)
        cr = nrm(Cx @ Ri)
        rl = nrm(R @ Lx)
        rxr = nrm(R @ X @ Ri)
        norms = {"CR_inv": cr, "RL": rl, "RXR_inv": rxr}
        T = Transform(R=R, R_inv=Ri, kind="user", target="design")
        common = dict(scheme=self.p.scheme, label=self.p.label, theta_a=theta_a, CR_inv_norm=cr,
                      transform=T, norms=norms)
        if not self.p.general:
            return SchemeConstants(M0=1.0, rho=rxr, M=rl, **common)
        rho = spectral.rho
        if not rho < 1:
            return None
        M0 = spectral.sup(R, Ri, smooth)
        M = spectral.sup(R, Lx, smooth)
        sup = lambda v: NormSup(value=v, ell=None, limit=v, terms=spectral.m, tail_bound=0.0,
                                method="design")
        return SchemeConstants(M0=M0, rho=rho, M=M, M0_sup=sup(M0), M_sup=sup(M), **common)


def _smooth_norm_grad(M: np.ndarray, tau: float, delta: float) -> tuple[float, np.ndarray]:
    """:func:`_norm_smooth` of a real matrix and its gradient with respect to ``M``."""
    A = np.sqrt(M * M + delta ** 2)
    r = A.sum(axis=1)
    S = tau * max(float(np.mean(r)), 1e-300)
    m = float(np.max(r))
    e = np.exp((r - m) / S)
    Z = float(e.sum())
    w = e / Z
    value = m + S * math.log(Z)
    # d/dr_i: softmax weight, plus the temperature's dependence on mean(r)
    c = (tau / r.size) * (math.log(Z) - float(np.dot(w, (r - m) / S)))
    return value, (w + c)[:, None] * (M / A)


def _smooth_gradient(ev: "_Evaluator", R: np.ndarray, L: np.ndarray,
                     smooth: tuple[float, float]) -> tuple[float, np.ndarray, np.ndarray] | None:
    """Objective of the smooth surrogate and its gradient in ``(R, L)`` (contractive schemes).

    ``nu_d`` and ``N`` objectives of ``estimate-contractive`` / ``origin-contractive``
    only (None otherwise: the caller falls back to finite differences).  With ``M =
    R X R^-1``: ``dM = dR X R^-1 - M dR R^-1``, so a gradient ``G`` of a norm in ``M``
    pulls back to ``G R^-T X^T - M^T G R^-T``; ``d(R L) = dR L + R dL``;
    ``d(C R^-1) = -C R^-1 dR R^-1``; ``d(A - LC) = -dL C``.
    """
    p = ev.p
    if p.general or p.objective == "nu_f" or np.iscomplexobj(R):
        return None
    try:
        X, Xa, Lx, Cx, _spectral = ev._fixed if ev._fixed is not None else ev._matrices(L)
        Ri = np.linalg.inv(R)
    except (DesignError, np.linalg.LinAlgError):
        return None
    if not np.all(np.isfinite(Ri)):
        return None
    tau, delta = smooth
    M1, M2, M3, M4 = R @ Xa @ Ri, Cx @ Ri, R @ Lx, R @ X @ Ri
    theta_a, G1 = _smooth_norm_grad(M1, tau, delta)
    cr, G2 = _smooth_norm_grad(M2, tau, delta)
    rl, G3 = _smooth_norm_grad(M3, tau, delta)
    rr, G4 = _smooth_norm_grad(M4, tau, delta)
    if p.objective == "nu_d":
        N = float(p.N)
        theta = rr + rl * cr / N
        if rr >= 1:  # the penalties of objective_value
            v, ga, gt = -(rr - 1) - 1.0, 0.0, 0.0
            g_rr, g_rl, g_cr = -1.0, 0.0, 0.0
        elif theta >= 1:
            v, ga, gt = -(theta - 1), 0.0, -1.0
        elif theta_a <= theta:
            return None
        else:
            lu, lv = math.log(theta_a), math.log(theta)
            v = -lv / (lu - lv)
            ga, gt = lv / (lu - lv) ** 2 / theta_a, -lu / (lu - lv) ** 2 / theta
        if rr < 1:
            g_rr, g_rl, g_cr = gt, gt * cr / N, gt * rl / N
    else:
        # -log N* = log Delta* - log(M ||CR^-1||), Delta* = theta_a^(-q) - rho (_critical_N)
        nu = float(p.nu_d)
        q = nu / (1 - nu)
        Delta_star = theta_a ** (-q) - rr
        if rr >= 1:
            v, ga, g_rr, g_rl, g_cr = _INFEASIBLE - (rr - 1), 0.0, -1.0, 0.0, 0.0
        elif Delta_star <= 0:
            h = (1 - nu) * math.log(rr) + nu * math.log(theta_a)
            v = _INFEASIBLE - h
            ga, g_rr, g_rl, g_cr = -nu / theta_a, -(1 - nu) / rr, 0.0, 0.0
        else:
            v = -math.log(rl * cr) + math.log(Delta_star)
            ga, g_rr = -q * theta_a ** (-q - 1) / Delta_star, -1.0 / Delta_star
            g_rl, g_cr = -1.0 / rl, -1.0 / cr
    RiT = Ri.T
    gR = (ga * (G1 @ RiT @ Xa.T - M1.T @ G1 @ RiT)
          + g_rr * (G4 @ RiT @ X.T - M4.T @ G4 @ RiT)
          + g_rl * (G3 @ Lx.T)
          - g_cr * (RiT @ Cx.T @ G2 @ RiT))
    off = p.gains.n if p.origin else 0
    H = R.T @ G4 @ RiT
    gL = g_rr * (-H[off:, off:] @ p.gains.C.T) + g_rl * (R.T @ G3)[off:, :]
    return v, gR, gL


def _critical_N(sc: SchemeConstants, nu_d: float, nu_f: float) -> float | None:
    """The real ``N*`` with the DoS condition holding exactly for ``N > N*`` (None: no ``N``).

    The condition ``(1 - ν_d - ν_f) log(ρ + Δ) + ν_f log(M_0 ρ + Δ) + ν_d log θ_a < 0``
    (and ``ρ + Δ < 1``, ``eq:N_cond``) holds exactly for ``Δ < Δ*``; ``N* = M ||CR^-1|| / Δ*``.
    """
    theta_a, rho = sc.theta_a, sc.rho
    M0rho, MC = sc.M0 * sc.rho, sc.M * sc.CR_inv_norm
    if not sc.general:
        nu_f = 0.0
    if not (rho < 1 and MC > 0):
        return None

    def F(Delta: float) -> float:
        return ((1 - nu_d - nu_f) * math.log(rho + Delta) + nu_f * math.log(M0rho + Delta)
                + nu_d * math.log(theta_a))

    if F(0.0) >= 0:
        return None
    if not sc.general or nu_f == 0:
        if nu_d >= 1:
            return None
        Delta_star = theta_a ** (-nu_d / (1 - nu_d)) - rho
    else:
        lo, hi = 0.0, 1.0 - rho
        if F(hi) < 0:
            Delta_star = hi
        else:
            for _ in range(200):
                mid = 0.5 * (lo + hi)
                if F(mid) < 0:
                    lo = mid
                else:
                    hi = mid
            Delta_star = lo
    Delta_star = min(Delta_star, 1.0 - rho)
    if not Delta_star > 0:
        return None
    return MC / Delta_star


def objective_value(sc: SchemeConstants | None, problem: DesignProblem) -> float:
    """The objective of a candidate, to be maximised; infeasible candidates score below 0.

    ``nu_d``: the ``nu_d`` bound at ``(N, nu_f)`` (at most 1); ``nu_f``: the ``nu_f``
    bound at ``(N, nu_d)`` (at most ``min(0.5, 1 - nu_d)``); ``N``: ``-log N*``.
    Infeasible: ``-(θ - 1)`` when ``θ >= 1`` (``eq:N_cond`` violated),
    ``-(ρ - 1) - 1`` when ``ρ >= 1`` (``eq:R_ALC_cond`` violated), ``bound - nu_d``
    for ``nu_f``, ``-100 - h_inf`` for ``N`` (``h_inf``: the DoS condition's left side
    as ``N -> infinity``).
    """
    if sc is None:
        return _INFEASIBLE * 10
    nu_f = float(problem.nu_f) if problem.general else 0.0
    if problem.objective == "N":
        if not sc.rho < 1:
            return _INFEASIBLE - (sc.rho - 1)
        n_star = _critical_N(sc, float(problem.nu_d), nu_f)
        if n_star is None:
            nu_d = float(problem.nu_d)
            h = ((1 - nu_d - nu_f) * math.log(sc.rho) + nu_f * math.log(sc.M0 * sc.rho)
                 + nu_d * math.log(sc.theta_a))
            return _INFEASIBLE - max(h, 0.0)
        return -math.log(n_star)
    _theta_a, t0, t = sc.rates(problem.N)
    if not sc.rho < 1:
        return -(sc.rho - 1) - 1.0
    if not t < 1:
        return -(t - 1)
    line = sc.dos_line(problem.N)
    if line is None:  # theta_a <= theta < 1: nu_d does not hurt; the condition at nu_d = 0 decides
        bound = 1.0 if (1 - nu_f) * math.log(t) + nu_f * math.log(t0) < 0 else 0.0
    else:
        bound = min(line[0] + line[1] * nu_f, 1.0)
    if problem.objective == "nu_d":
        return bound
    nu_d = float(problem.nu_d)
    cap = min(0.5, 1 - nu_d)
    if line is None:
        return cap if bound > nu_d else bound - nu_d
    b, s = line
    if b <= nu_d:
        return b - nu_d
    if s >= 0:
        return cap
    return min((b - nu_d) / -s, cap)


def paper_constants(problem: DesignProblem) -> SchemeConstants:
    """The paper's choice: the Section V ``R`` of the scheme with the default gains."""
    g = problem.gains
    return scheme_constants(problem.scheme, A=g.A, B=g.B, C=g.C, K=g.K, L=g.L)


def paper_value(problem: DesignProblem) -> float:
    """:func:`objective_value` of the paper's choice (independent float evaluation)."""
    return objective_value(paper_constants(problem), problem)


def _independent(problem: DesignProblem, R: np.ndarray, L: np.ndarray) -> SchemeConstants | None:
    g = problem.gains
    try:
        T = user_transform(np.real(R), n=problem.size,
                           R_imag=np.imag(R) if np.iscomplexobj(R) and np.any(np.imag(R)) else None)
        return scheme_constants(problem.scheme, A=g.A, B=g.B, C=g.C, K=g.K, L=L, R=T)
    except (DesignError, BudgetExhausted, np.linalg.LinAlgError):
        return None


# -- search --------------------------------------------------------------------------------

class _EvalBudget(Exception):
    pass


@dataclass
class StartRecord:
    """One start of the search: where it began and what it reached."""

    index: int
    kind: str
    value_start: float
    value: float
    evaluations: int
    seconds: float
    restarts: int = 0

    def to_json(self) -> dict:
        def clean(v):
            return v if math.isfinite(v) else None

        return {"index": self.index, "kind": self.kind, "value_start": clean(self.value_start),
                "value": clean(self.value), "evaluations": self.evaluations,
                "restarts": self.restarts, "seconds": round(self.seconds, 4)}


@dataclass
class SearchResult:
    """Best candidates of a search (floats) and how it went."""

    problem: DesignProblem
    method: str
    candidates: list  # (value, R, L, origin) sorted best first
    starts: list[StartRecord]
    evaluations: int
    seconds: float
    complete: bool = True
    stop_reason: str = ""


class _Tracker:
    """Counts evaluations, keeps the best point, enforces budgets, draws progress."""

    def __init__(self, ev: _Evaluator, problem: DesignProblem, max_evals: int | None, progress):
        self.ev, self.p, self.max_evals, self.progress = ev, problem, max_evals, progress
        self.evals = 0
        self.best = (-math.inf, None, None)
        self.start_best = (-math.inf, None, None)
        self.start_index = 0

    def __call__(self, R: np.ndarray, L: np.ndarray, smooth=None) -> float:
        if self.max_evals is not None and self.evals >= self.max_evals:
            raise _EvalBudget()
        self.evals += 1
        if self.evals % 64 == 0:
            checkpoint({"evaluations": self.evals})
            if self.progress is not None:
                self.progress.update(0, start=self.start_index + 1, best=f"{self.best[0]:.6g}",
                                     evals=self.evals)
        v = objective_value(self.ev.constants(R, L, smooth), self.p)
        if smooth is not None:
            return v
        if v > self.start_best[0]:
            self.start_best = (v, R.copy(), L.copy())
            if v > self.best[0]:
                self.best = self.start_best
        return v

    def smooth_with_gradient(self, chart: "_Chart", x: np.ndarray, smooth) -> tuple[float, np.ndarray]:
        """``(-surrogate, -gradient)`` at chart coordinates ``x`` (one counted evaluation)."""
        if self.max_evals is not None and self.evals >= self.max_evals:
            raise _EvalBudget()
        self.evals += 1
        if self.evals % 64 == 0:
            checkpoint({"evaluations": self.evals})
        R, L = chart.decode(x)
        out = _smooth_gradient(self.ev, R, L, smooth)
        if out is None:
            return 1e3, np.zeros_like(x)
        v, gR, gL = out
        return -v, -_chart_gradient(chart, gR, gL)


def _chart_gradient(chart: "_Chart", gR: np.ndarray, gL: np.ndarray) -> np.ndarray:
    gx = gR.ravel()[chart.keep]
    return np.concatenate([gx, gL.ravel()]) if chart.free_L else gx


class _Chart:
    """Coordinates with the scale of ``R`` removed: the largest entry is fixed to 1."""

    def __init__(self, R: np.ndarray, L: np.ndarray, free_L: bool):
        R = np.asarray(R, dtype=float)
        self.shape_R, self.shape_L, self.free_L = R.shape, L.shape, free_L
        self.pivot = int(np.argmax(np.abs(R)))
        self.R0 = R / R.flat[self.pivot]
        self.L0 = np.asarray(L, dtype=float).copy()
        self.keep = np.array([i for i in range(R.size) if i != self.pivot])

    def encode(self) -> np.ndarray:
        x = self.R0.ravel()[self.keep]
        return np.concatenate([x, self.L0.ravel()]) if self.free_L else x.copy()

    def decode(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = self.keep.size
        R = np.empty(self.R0.size)
        R[self.pivot] = 1.0
        R[self.keep] = x[:k]
        L = x[k:].reshape(self.shape_L) if self.free_L else self.L0
        return R.reshape(self.shape_R), L


def _realify(R: np.ndarray) -> np.ndarray:
    """A real ``R`` from a complex one: rows ``Re v``, ``Im v`` in place of a conjugate pair ``v``, ``conj(v)``.

    >>> _realify(np.array([[1 + 2j, 3], [1 - 2j, 3]])).tolist()
    [[1.0, 3.0], [2.0, 0.0]]
    """
    if not np.iscomplexobj(R) or not np.any(np.imag(R)):
        return np.real(R).astype(float)
    out = np.real(R).astype(float)
    done: set[int] = set()
    for i in range(R.shape[0]):
        if i in done or not np.any(R[i].imag):
            continue
        scale = max(1.0, float(np.abs(R[i]).max()))
        j = next((j for j in range(i + 1, R.shape[0]) if j not in done
                  and np.allclose(R[j], np.conj(R[i]), rtol=0, atol=1e-10 * scale)), None)
        if j is not None:
            out[j] = R[i].imag
            done.add(j)
        done.add(i)
    if np.linalg.matrix_rank(out) < R.shape[0]:
        out = out + 1e-3 * np.abs(out).max() * np.eye(R.shape[0])
    return out


def _start_points(problem: DesignProblem, starts: int, seed: int, R_paper: np.ndarray,
                  extra: list) -> list[tuple[str, np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    L0 = problem.gains.L
    R0 = _realify(R_paper)
    n = R0.shape[0]
    points = [("paper", R0, L0)]
    points.extend(extra)
    k = 0
    while len(points) < max(starts, 1) + len(extra):
        k += 1
        if k % 2 == 1:
            R = R0 @ (np.eye(n) + 0.5 * rng.standard_normal((n, n)))
            points.append(("perturbed paper", R, L0))
        else:
            points.append(("random", rng.standard_normal((n, n)), L0))
    return points


def _nelder_mead(track: _Tracker, R, L, free_L: bool, maxfev: int | None,
                 max_restarts: int) -> tuple[int]:
    from scipy.optimize import minimize

    v = track(R, L)
    restarts = 0
    for restarts in range(1, max_restarts + 1):
        chart = _Chart(R, L, free_L)
        x0 = chart.encode()
        fev = maxfev or 200 * x0.size
        res = minimize(lambda x: -track(*chart.decode(x)), x0, method="Nelder-Mead",
                       options={"maxfev": fev, "xatol": 1e-12, "fatol": 1e-14, "adaptive": True})
        R, L = chart.decode(res.x)
        gain = -res.fun - v
        v = max(v, -res.fun)
        if gain < _RESTART_GAIN and restarts >= 3:
            break
    return restarts


def _lbfgsb_smooth(track: _Tracker, R, L, free_L: bool) -> int:
    from scipy.optimize import minimize

    track(R, L)
    chart = _Chart(R, L, free_L)
    x = chart.encode()
    analytic = _smooth_gradient(track.ev, R, L, (_SMOOTH_TAUS[0], 1e-3)) is not None
    for tau in _SMOOTH_TAUS:
        smooth = (tau, 1e-3 * tau)
        if analytic:
            res = minimize(lambda z: track.smooth_with_gradient(chart, z, smooth), x, jac=True,
                           method="L-BFGS-B", options={"maxiter": 1000})
        else:
            res = minimize(lambda z: -track(*chart.decode(z), smooth=smooth), x, method="L-BFGS-B",
                           options={"maxiter": 400})
        x = res.x
        track(*chart.decode(x))
    return len(_SMOOTH_TAUS)


def _differential_evolution(track: _Tracker, R, L, free_L: bool, seed: int, maxiter: int) -> int:
    from scipy.optimize import differential_evolution

    chart = _Chart(R, L, free_L)
    x0 = chart.encode()
    # a box of +-0.3 (the chart's scale: the largest entry of R is 1) around the start;
    # measured on the batch reactor: +-0.1 is too narrow (0.186), +-1 and +-2 too wide
    width = _DE_WIDTH * max(1.0, float(np.abs(x0).max()))
    bounds = [(xi - width, xi + width) for xi in x0]
    differential_evolution(lambda z: -track(*chart.decode(z)), bounds, x0=x0, seed=seed,
                           maxiter=maxiter, popsize=15, tol=1e-12, polish=False)
    return 1


@contextlib.contextmanager
def _single_threaded_blas():
    """Run the enclosed code with one OpenBLAS thread, restoring the previous count after.

    The search evaluates 4x4 to 8x8 matrices some 10^5 times and L-BFGS-B calls BLAS on
    vectors of 15 to 70 entries; extra BLAS threads only add wake-ups (measured: L-BFGS-B
    20x slower with two threads on a loaded 2-core machine).  The OpenBLAS libraries that
    numpy and SciPy load are found in ``/proc/self/maps`` (Linux; elsewhere nothing is
    changed), as threadpoolctl does.
    """
    import ctypes

    calls = []
    try:
        with open("/proc/self/maps", encoding="utf-8") as fh:
            libs = sorted({line.split()[-1] for line in fh if "openblas" in line.lower()
                           and line.split()[-1].startswith("/")})
    except OSError:
        libs = []
    for path in libs:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for suffix in ("64_", ""):
            for prefix in ("scipy_openblas", "openblas"):
                get = getattr(lib, f"{prefix}_get_num_threads{suffix}", None)
                put = getattr(lib, f"{prefix}_set_num_threads{suffix}", None)
                if get is not None and put is not None:
                    calls.append((put, int(get())))
                    break
            else:
                continue
            break
    for put, _ in calls:
        put(1)
    try:
        yield
    finally:
        for put, previous in calls:
            put(previous)


def run_search(problem: DesignProblem, *, starts: int = 4, seed: int = 0,
               method: str = "hybrid", max_evals: int | None = None,
               max_restarts: int = _MAX_RESTARTS, maxfev: int | None = None,
               de_maxiter: int = 300, extra_starts: list | None = None,
               progress=None) -> SearchResult:
    """Multi-start local search (floats); stops early, keeping the best, on a budget.

    Parameters
    ----------
    problem : DesignProblem
    starts : int
        Number of starts (>= 1); the first is the paper's ``R``.
    seed : int
        Seed of the random starts.
    method : str
        One of :data:`SEARCH_METHODS` (default ``hybrid``).
    max_evals : int, optional
        Budget of objective evaluations over all starts.
    max_restarts : int
        Nelder--Mead restarts per start.
    maxfev : int, optional
        Evaluations per Nelder--Mead run (default ``200 * dimension``).
    de_maxiter : int
        Generations of differential evolution.
    extra_starts : list of (kind, R, L), optional
        Further starts (e.g. from a design file), after the paper's.
    progress : verify.runtime.progress.ProgressBar, optional

    Returns
    -------
    SearchResult
        ``complete`` is False when the evaluation budget or the time limit
        (:func:`verify.runtime.budget.time_limit`) stopped the search; the best point seen so
        far is among the candidates either way.
    """
    if method not in SEARCH_METHODS:
        raise InputError(f"unknown method {method!r}: expected one of {', '.join(SEARCH_METHODS)}")
    if int(starts) < 1:
        raise InputError(f"starts must be >= 1, got {starts}")
    t_all = time.perf_counter()
    ev = _Evaluator(problem)
    track = _Tracker(ev, problem, max_evals, progress)
    paper = paper_constants(problem)
    R_paper = paper.transform.R
    points = _start_points(problem, int(starts), int(seed), R_paper, list(extra_starts or []))
    records: list[StartRecord] = []
    candidates: list = []
    with _single_threaded_blas():
        complete, reason = _run_starts(problem, method, points, ev, track, records, candidates,
                                       int(seed), maxfev, max_restarts, de_maxiter, progress)
    candidates.append((objective_value(paper, problem), np.asarray(R_paper), problem.gains.L,
                       "paper (as published)"))
    candidates.sort(key=lambda c: -c[0])
    return SearchResult(problem=problem, method=method, candidates=candidates, starts=records,
                        evaluations=track.evals, seconds=time.perf_counter() - t_all,
                        complete=complete, stop_reason=reason)


def _run_starts(problem, method, points, ev, track, records, candidates, seed, maxfev,
                max_restarts, de_maxiter, progress) -> tuple[bool, str]:
    complete, reason = True, ""
    for index, (kind, R, L) in enumerate(points):
        track.start_index = index
        track.start_best = (-math.inf, None, None)
        t = time.perf_counter()
        e0 = track.evals
        v0 = objective_value(ev.constants(R, L), problem)
        restarts = 0
        try:
            if method == "nelder-mead":
                restarts = _nelder_mead(track, R, L, problem.free_L, maxfev, max_restarts)
            elif method == "lbfgsb-smooth":
                restarts = _lbfgsb_smooth(track, R, L, problem.free_L)
            elif method == "hybrid":
                restarts = _lbfgsb_smooth(track, R, L, problem.free_L)
                _, R1, L1 = track.start_best
                restarts += _nelder_mead(track, R1, L1, problem.free_L, maxfev,
                                         min(max_restarts, _HYBRID_POLISH))
            else:
                restarts = _differential_evolution(track, R, L, problem.free_L, int(seed) + index,
                                                   de_maxiter)
        except _EvalBudget:
            complete, reason = False, f"evaluation budget of {track.max_evals} exhausted"
        except BudgetExhausted as exc:
            complete, reason = False, str(exc)
        best_v, best_R, best_L = track.start_best
        records.append(StartRecord(index=index, kind=kind, value_start=v0, value=best_v,
                                   evaluations=track.evals - e0, seconds=time.perf_counter() - t,
                                   restarts=restarts))
        if best_R is not None:
            candidates.append((best_v, best_R, best_L, kind))
        if progress is not None:
            progress.update(1, best=f"{track.best[0]:.6g}", evals=track.evals)
        if not complete:
            break
    return complete, reason


# -- verdict -------------------------------------------------------------------------------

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


# -- the design file -----------------------------------------------------------------------

def _float_rows(M: np.ndarray) -> list[list[str]]:
    """Float entries as their shortest repr, which :mod:`verify.exact.numbers` reads back exactly."""
    return [[repr(float(v)) for v in row] for row in M]


def _toml_scalar(v):
    """A certificate value for TOML: booleans and integers as such, floats as their repr strings
    (read back exactly), anything else as its text."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


def _exact_rows(M) -> list[list[str]]:
    return [[format_exact(Fraction(int(M[i, j].p), int(M[i, j].q))) for j in range(M.ncols())]
            for i in range(M.nrows())]


def design_file_text(d: CoderDesign) -> str:
    """The TOML design file: exact ``R`` (``R_imag``), ``[design]`` gains, ``[certificate]``."""
    from verify.runtime.io import toml_text

    p = d.problem
    R = d.R_float
    doc: dict = {"R": _float_rows(np.real(R))}
    if np.iscomplexobj(R) and np.any(np.imag(R)):
        doc["R_imag"] = _float_rows(np.imag(R))
    # the gains the design is certified with (keys of a system file's [design])
    doc["design"] = {"K": _exact_rows(p.exact["K"]), "L": _exact_rows(d.L)}
    cert = {"system": p.system, "scheme": p.scheme, "theorem": p.label, "objective": p.objective,
            "N": d.N, "nu_d": None if p.nu_d is None else str(p.nu_d),
            "nu_f": str(p.nu_f) if p.general and p.objective != "nu_f" else None, "free": p.free, "zoom_out": p.zoom_out,
            "value": d.value, "certified_lower": d.certified_interval[0],
            "certified_upper": d.certified_interval[1],
            "nu_d_bound_lower": None if d.nu_d_interval is None else d.nu_d_interval[0],
            "rho": d.certified.to_json()["rho_exact"], "method": d.search.method,
            "complete": d.search.complete}
    doc["certificate"] = {k: _toml_scalar(v) for k, v in cert.items() if v is not None}
    return toml_text(doc, ["dosbench design file, written by `dosbench design` (model/design/coder.py).",
                           "Every matrix entry is a decimal string read exactly (verify.exact.numbers);",
                           "[design] holds the gains K, L the design is certified with."])


def write_design_file(d: CoderDesign, path: str | Path) -> None:
    """Write :func:`design_file_text` atomically (:func:`verify.runtime.io.write_atomic`)."""
    from verify.runtime.io import write_atomic

    write_atomic(path, design_file_text(d))


@dataclass(frozen=True)
class DesignFile:
    """A design file read back: exact ``R`` and gains, and the certificate table.

    Attributes
    ----------
    R : model.design.certified_bounds.GaussianMatrix
    K, L : flint.fmpq_mat or None
        From the ``[design]`` table (None when absent, e.g. a plain ``R`` file).
    certificate : dict
    path : str
    """

    R: Any
    K: Any
    L: Any
    certificate: dict
    path: str

    @property
    def R_float(self) -> np.ndarray:
        """``R`` in float64 (:func:`model.control.floats.float_array`: an entry without a float64 is one
        :class:`InputError`)."""
        re = float_array(self.R.re, f"R in {self.path}: R")
        return re if self.R.im is None else re + 1j * float_array(self.R.im, f"R in {self.path}: R_imag")

    @property
    def L_float(self) -> np.ndarray | None:
        """``[design].L`` in float64 (None without one)."""
        return None if self.L is None else float_array(self.L, f"{self.path}: design.L")


def load_design_file(path: str | Path, *, n: int | None = None) -> DesignFile:
    """Read a design file (or any ``R`` file with key ``R``) exactly.

    Raises
    ------
    SystemFileError
        Unreadable, not TOML/JSON, unknown keys, wrong shapes.
    DesignError
        ``R`` is singular (exact determinant 0).

    Examples
    --------
    >>> import tempfile, os
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     f = os.path.join(tmp, "r.toml")
    ...     _ = open(f, "w").write('R = [["1", "2"], ["2", "4"]]\\n')
    ...     load_design_file(f)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DesignError: R in ... is singular (exact determinant 0)
    """
    from model.design.certified_bounds import GaussianMatrix
    from model.control.transforms import read_transform_file
    from verify.exact.matrices import exact_matrix

    path = Path(path)
    Rr, Ri, tables = read_transform_file(path)
    if Ri is not None and (Ri.nrows(), Ri.ncols()) != (Rr.nrows(), Rr.ncols()):
        raise DimensionError(f"R_imag in {path} must have the shape of R")
    if n is not None and Rr.nrows() != n:
        raise DimensionError(f"R in {path} must be {n}x{n}, got {Rr.nrows()}x{Rr.ncols()}")
    R = GaussianMatrix(Rr, Ri)
    try:
        R.inv()
    except DesignError:
        raise DesignError(f"R in {path} is singular (exact determinant 0)") from None
    table = tables.get("design", {})
    if not isinstance(table, dict) or sorted(set(table) - {"K", "L"}):
        raise SystemFileError(f"design file {path}: [design] may hold K and L only")
    K = exact_matrix(table["K"], name="design.K", source=str(path)) if "K" in table else None
    L = exact_matrix(table["L"], name="design.L", source=str(path)) if "L" in table else None
    cert = tables.get("certificate", {})
    if not isinstance(cert, dict):
        raise SystemFileError(f"design file {path}: [certificate] must be a table")
    return DesignFile(R=R, K=K, L=L, certificate=dict(cert), path=str(path))


# -- the coder a command runs: R and the gains, from the system or a design file ----------------

def load_observer_gain(path: str | Path, *, n: int | None = None, p: int | None = None):
    """The observer gain ``L`` of ``--L FILE``: a design file's ``[design].L`` or an ``L`` file.

    An ``L`` file is TOML/JSON with the one key ``L`` (an ``n x p`` matrix, entries read
    exactly); a design file (it has a key ``R``) must have ``[design].L``.

    Returns
    -------
    flint.fmpq_mat

    Raises
    ------
    SystemFileError
        Unreadable, not TOML/JSON, other keys, a design file without ``[design].L``.
    DimensionError
        ``L`` is not ``n x p``.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     f = os.path.join(tmp, "l.toml")
    ...     _ = open(f, "w").write('L = [["1/2"], [0.25]]\\n')
    ...     load_observer_gain(f, n=2, p=1)
    [1/2]
    [1/4]
    """
    from verify.runtime.io import parse_json, parse_toml, read_text_file
    from verify.exact.matrices import exact_matrix

    path = Path(path)
    text = read_text_file(path, "L file (.toml or .json)")
    if path.suffix == ".json":
        data = parse_json(text, str(path), error=SystemFileError)
    else:
        data = parse_toml(text, str(path), error=SystemFileError)
    if isinstance(data, dict) and "R" in data:            # a design file
        f = load_design_file(path)
        if f.L is None:
            raise SystemFileError(f"design file {path} has no [design].L table entry to take L from")
        L = f.L
    elif isinstance(data, dict) and set(data) == {"L"}:
        L = exact_matrix(data["L"], name="L", source=str(path))
    else:
        raise SystemFileError(f"L file {path} must have the one key 'L' (or be a design file with "
                              f"[design].L)")
    if n is not None and p is not None and (L.nrows(), L.ncols()) != (n, p):
        raise DimensionError(f"L in {path} must be {n}x{p}, got {L.nrows()}x{L.ncols()}")
    return L


@dataclass(frozen=True)
class Coder:
    """The coder a command runs: the plant with its gains, and the transform ``R``.

    Attributes
    ----------
    design : model.control.plant.Design
        Float plant and the gains ``K``, ``L`` in use (``A - LC`` Schur, decided exactly).
    R : Transform, str or None
        What to pass as ``R=`` to :func:`model.control.conditions.scheme_constants` /
        :func:`model.control.coders.zoom_in_constants`: a :class:`model.control.transforms.Transform` read
        from a file, a choice name, or None (the scheme's Section V choice).
    K_exact, L_exact : flint.fmpq_mat
        The gains exactly (a file's rationals, or the floats' shortest repr).
    design_file : DesignFile or None
        The file ``--R FILE`` named, when it was one.
    sources : dict
        ``{"R": ..., "K": ..., "L": ...}``: where each came from (one line each).
    """

    design: Design
    R: Any
    K_exact: Any
    L_exact: Any
    design_file: "DesignFile | None"
    sources: dict

    def to_json(self) -> dict:
        """``{R, K, L}`` sources, ``design_file`` (path or null), ``certificate`` (its table or null)."""
        f = self.design_file
        cert = None if f is None else {k: (str(v) if isinstance(v, Fraction) else v)
                                       for k, v in f.certificate.items()}
        return {**self.sources, "design_file": None if f is None else f.path, "certificate": cert}


def _agree(given: list, what: str):
    """The one exact matrix of ``given`` (``[(source, fmpq_mat or None), ...]``) or None."""
    present = [(s, M) for s, M in given if M is not None]
    if not present:
        return None, None
    (s0, M0), rest = present[0], present[1:]
    for s, M in rest:
        if (M.nrows(), M.ncols()) != (M0.nrows(), M0.ncols()) or M != M0:
            raise InputError(f"conflicting {what}: {s0} and {s} differ; give one of them "
                             f"(a design file's R is certified with its own [design] gains)")
    return s0, M0


def resolve_coder(system, scheme: str, *, R: Any = None, L_file: str | Path | None = None,
                  K: Any = None, L: Any = None) -> Coder:
    """The coder of ``--R CHOICE|FILE`` and ``--L FILE``: never a designed ``R`` with another ``L``.

    A design file (``dosbench design -o``) is an ``R`` file with a ``[design]`` table:
    its ``K`` and ``L`` are the gains its ``R`` is certified with, so they come with it.
    ``--L FILE`` (:func:`load_observer_gain`) or an explicit ``L`` (a spec's ``[design].L``)
    may give the same ``L`` again; a different one is refused.  Without any, the gains are
    the system's (Section V defaults or its ``[design]`` table).

    Parameters
    ----------
    system : verify.systems.files.System
    scheme : str
        Encoding scheme (fixes the size of ``R``: ``n``, or ``2n`` for the origin schemes).
    R : str, Path or None
        A choice name (:data:`model.control.transforms.TRANSFORM_CHOICES`), an ``R``/design file
        (``.toml``/``.json``), or None.
    L_file : str or Path, optional
        ``--L FILE``.
    K, L : array_like, optional
        Explicit gains (e.g. a spec's ``[design]`` table), read exactly.

    Raises
    ------
    InputError
        Conflicting gains (the design file's ``L`` or ``K`` and another one).
    DesignError
        ``R`` singular; ``A - LC`` (with the given ``L``, decided exactly over Q) or ``A - BK``
        not Schur.
    SystemFileError, DimensionError
        Unreadable files, wrong shapes.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> c = resolve_coder(load_system("batch_reactor"), "estimate-contractive")
    >>> c.R, c.sources["L"]
    (None, 'system (dlqr/dlqe defaults (Section V))')
    """
    from model.control.conditions import check_scheme
    from model.control.plant import design_gains, float_matrices, is_schur
    from model.control.transforms import TRANSFORM_CHOICES
    from verify.exact.matrices import exact_matrix

    check_scheme(scheme)
    n, p = system.n, system.C.nrows()
    size = 2 * n if scheme.startswith("origin") else n
    design_file = None
    R_value: Any = R
    sources = {"R": "the scheme's Section V choice" if R is None else f"--R {R}"}
    if R is not None and not isinstance(R, Transform) and str(R) not in TRANSFORM_CHOICES:
        path = Path(R)
        if path.suffix in (".toml", ".json") and path.is_file():
            design_file = load_design_file(path, n=size)
            R_value = replace(user_transform(np.real(design_file.R_float), n=size,
                                             R_imag=(np.imag(design_file.R_float)
                                                     if np.iscomplexobj(design_file.R_float) else None)),
                              target=f"file {path.name}", note=f"R of {path}")
            sources["R"] = (f"design file {path}" if design_file.L is not None or design_file.K is not None
                            else f"R file {path}")
    m = system.B.ncols() if system.B is not None else 0
    Lx = None if L is None else exact_matrix(L, name="L", rows=n, cols=p)
    Kx = None if K is None else exact_matrix(K, name="K", rows=m, cols=n)
    Lf = None if L_file is None else load_observer_gain(L_file, n=n, p=p)
    fileL = fileK = None
    if design_file is not None:
        fileL, fileK = design_file.L, design_file.K
        for M, name, shape in ((fileL, "L", (n, p)), (fileK, "K", (m, n))):
            if M is not None and (M.nrows(), M.ncols()) != shape:
                raise DimensionError(f"[design].{name} of {design_file.path} must be "
                                     f"{shape[0]}x{shape[1]}, got {M.nrows()}x{M.ncols()} "
                                     f"(a design file for another system?)")
    src_L, L_q = _agree([(f"design file {design_file.path if design_file else ''} ([design].L)", fileL),
                         (f"--L {L_file}", Lf), ("the given L", Lx)], "observer gains L")
    src_K, K_q = _agree([(f"design file {design_file.path if design_file else ''} ([design].K)", fileK),
                         ("the given K", Kx)], "feedback gains K")
    if L_q is not None:
        A_q, C_q = system.A, system.C
        if not is_schur(A_q - L_q * C_q):
            from model.control.plant import spectral_radius

            X = float_array(A_q - L_q * C_q, "A - LC")
            raise DesignError(f"A - LC is not Schur stable with the observer gain L of {src_L} "
                              f"(spectral radius {spectral_radius(X):.6g}, decided exactly over Q); "
                              f"assump:stabilizability_detectability needs a stabilizing L")
    to_float = (lambda M: None if M is None else float_array(M, "gain"))
    if system.B is None:
        float_matrices(system)               # the one message for a plant without input
    base = design_gains(system)                  # the system's own gains (defaults or [design])
    design = base if K_q is None and L_q is None else design_gains(
        system, K=to_float(K_q) if K_q is not None else base.K,
        L=to_float(L_q) if L_q is not None else base.L)
    sources["K"] = src_K or f"system ({base.gain_source})"
    sources["L"] = src_L or f"system ({base.gain_source})"
    if K_q is not None or L_q is not None:
        design = replace(design, gain_source=f"K from {sources['K']}; L from {sources['L']}")
    return Coder(design=design, R=R_value,
                 K_exact=K_q if K_q is not None else exact_matrix(design.K, name="K"),
                 L_exact=L_q if L_q is not None else exact_matrix(design.L, name="L"),
                 design_file=design_file, sources=sources)


# -- tightness of a designed coder ---------------------------------------------------------------

#: The attackers of the tightness runs (``eq:DoS_rule`` and the look-ahead attacker).
TIGHTNESS_ATTACKERS = ("rule18", "lookahead")
#: Section V's DoS constants ``Pi_d`` (``eq:nu_d_cond_example``) and ``Pi_f``.
_TIGHT_PI_D, _TIGHT_PI_F = 2, 1
_SECTION_V_X0 = (0.0, 0.5, 0.5, 1.0)


def _zoom_out_cap(d: "CoderDesign", variable: str, nu_d=None) -> float | None:
    """The largest value of ``variable`` for which a zoom-out theorem holds (None: no cap).

    ``thm:DoS_duration``: ``nu_d < 1/eta``; ``thm:DoS_frequency_duration`` (only when the
    attacker also obeys a frequency bound, i.e. the general schemes):
    ``nu_d < 1 - (eta - 1) nu_f``.  Either suffices for the zoom-out stage.
    """
    limits = zoom_out_limits(d.problem)
    if limits is None:
        return None
    p = d.problem
    dur = limits["thm:DoS_duration"]
    if variable == "nu_d":
        fd = limits["thm:DoS_frequency_duration"] if p.general else None
        return dur if fd is None else max(dur, fd)
    nu_d = float(p.nu_d if nu_d is None else nu_d)
    if nu_d < dur:
        return None
    eta = limits["eta"]
    return (1 - nu_d) / (eta - 1) if eta > 1 else None


def design_tightness(d: "CoderDesign", *, attackers=TIGHTNESS_ATTACKERS, modes=("zoom-out", "zoom-in"),
                     steps: int = 2500, iterations: int = 6, x0=None, E0: float = 0.01,
                     kappa: float = 0.01, nu_d=None, progress=None) -> list[dict]:
    """Where the closed loop with the designed coder stops converging (bisection, per attacker).

    :func:`model.control.tightness.tightness_threshold` with the designed ``R`` and ``L`` (and the
    plant's ``K``), under ``eq:DoS_rule`` (``rule18``) and the look-ahead attacker, on the
    objective's variable: ``nu_d`` (objectives ``nu_d`` and ``N``; the general schemes with
    the frequency bound ``(Pi_f, nu_f) = (1, nu_f)`` of the problem) or ``nu_f`` (objective
    ``nu_f``, at the problem's ``nu_d``); ``Pi_d = 2`` as in Section V.

    ``modes``: ``"zoom-out"`` runs the combined coder (zoom-out first, ``E0 = kappa = 0.01``,
    Section V); ``"zoom-in"`` runs zoom-in only from ``|x0| <= E0`` with ``E0 = |x0|_inf``
    (``assum:initial_bound``, what the zoom-in bound assumes).  The bound the combined coder
    is guaranteed for is ``min(bound, cap)``, ``cap`` from :func:`zoom_out_limits`
    (``thm:DoS_duration``: ``nu_d < 1/eta``): above the cap the greedy zoom-out attacker can
    deny the ``eta`` consecutive outputs the state bound needs, so the zoom-out runs are
    expected to stop there, not at the zoom-in bound.  The bracket is
    ``[0.8 min(bound, cap), min(1.25 bound, 0.99)]`` (``nu_f``: at most ``min(0.5, 1 - nu_d)``);
    no threshold is claimed unless ``lo`` converges and ``hi`` does not.

    Parameters
    ----------
    d : CoderDesign
    attackers : sequence of str
    modes : sequence of {"zoom-out", "zoom-in"}
        ``"zoom-out"`` is skipped for a zoom-in-only design.
    steps, iterations : int
        Horizon of each run and bisection steps.
    x0 : sequence of float, optional
        Initial state (default: Section V's ``(0, 0.5, 0.5, 1)`` for ``n = 4``, else ones).
    E0, kappa : float
        Zoom-out settings.
    nu_d : number, optional
        General schemes: bisect ``nu_f`` at this ``nu_d`` instead (the bound is then the
        certified ``nu_f`` bound at ``(N, nu_d)``, :func:`model.design.certified_bounds.nu_f_bound_enclosure`),
        as Section V does for ``thm:state_conv`` at ``nu_d = 0.15``.
    progress : callable, optional
        Called with one line per finished search.

    Returns
    -------
    list of dict
        Per (mode, attacker): ``attacker``, ``zoom_out`` (bool), ``variable``, ``bound`` (the
        certified lower end), ``zoom_out_cap`` (null when none applies), ``capped`` (the cap
        is below the bound), ``E0``, ``x0``, the :meth:`TightnessResult.to_json` keys
        (``bracket``, ``bracketed``, ``empirical_threshold``, ``last_converging``,
        ``first_not_converging``, ``monotone``, ``steps``, ``evaluations``, ``note``), and
        ``ratio`` (threshold / the bound the mode is guaranteed for).
    """
    from model.control.tightness import tightness_threshold
    from model.control.transforms import user_transform

    from model.design.certified_bounds import float_down, nu_f_bound_enclosure
    from verify.exact.numbers import parse_rational

    p = d.problem
    variable = "nu_f" if p.objective == "nu_f" else "nu_d"
    at_nu_d = None
    if nu_d is not None:
        if not p.general:
            raise InputError(f"{p.scheme} has no frequency bound to bisect: drop nu_d")
        at_nu_d = parse_rational(nu_d, "nu_d")
        variable = "nu_f"
        ball = nu_f_bound_enclosure(d.certified, d.N, at_nu_d)
        bound = None if ball is None else min(float_down(ball), 0.5, 1 - float(at_nu_d))
    elif p.objective == "N":
        bound = d.nu_d_interval[0] if d.nu_d_interval else None
    else:
        bound = d.certified_interval[0]
    if bound is None or not bound > 0:
        return []
    fixed_nu_d = at_nu_d if at_nu_d is not None else p.nu_d
    n = p.gains.n
    x0 = tuple(float_vector(x0 if x0 is not None else
                            (_SECTION_V_X0 if n == len(_SECTION_V_X0) else (1.0,) * n), "x0"))
    if len(x0) != n:
        raise DimensionError(f"x0 must have n = {n} entries, got {len(x0)}")
    R = d.R_float
    T = user_transform(np.real(R), R_imag=np.imag(R) if np.iscomplexobj(R) else None)
    if variable == "nu_d":
        fixed = dict(Pi_d=_TIGHT_PI_D)
        if p.general:
            fixed.update(Pi_f=_TIGHT_PI_F, nu_f=p.nu_f)
        upper = 0.99
    else:
        fixed = dict(Pi_d=_TIGHT_PI_D, nu_d=fixed_nu_d, Pi_f=_TIGHT_PI_F)
        upper = min(0.5, 1 - float(fixed_nu_d))
    cap = _zoom_out_cap(d, variable, fixed_nu_d)
    gains = d.gains()
    out = []
    for mode in modes:
        if mode not in ("zoom-out", "zoom-in"):
            raise InputError(f"tightness mode must be zoom-out or zoom-in, got {mode!r}")
        zoom_out = mode == "zoom-out"
        if zoom_out and not p.zoom_out:
            continue
        guaranteed = min(bound, cap) if (zoom_out and cap is not None) else bound
        lo = Fraction(0.8 * guaranteed).limit_denominator(10**6)
        hi = Fraction(min(1.25 * bound, upper)).limit_denominator(10**6)
        e0 = E0 if zoom_out else max(E0, max(abs(v) for v in x0))
        for attacker in attackers:
            t = tightness_threshold(gains, p.scheme, d.N, variable=variable, bracket=(lo, hi),
                                    attacker=attacker, x0s=(x0,), steps=steps, iterations=iterations,
                                    R=T, E0=e0, kappa=kappa, zoom_out=zoom_out, **fixed)
            doc = t.to_json()
            thr = doc["empirical_threshold"]
            rec = {"attacker": attacker, "zoom_out": zoom_out, "variable": variable, "bound": bound,
                   "nu_d": None if variable == "nu_d" else float(fixed_nu_d),
                   "zoom_out_cap": cap if zoom_out else None,
                   "capped": bool(zoom_out and cap is not None and cap < bound),
                   "guaranteed": guaranteed, "E0": e0, "x0": list(x0), **doc,
                   "ratio": None if thr is None else thr / guaranteed}
            if rec["capped"]:
                rec["note"] += (f"; with zoom-out the coder is guaranteed only for {variable} < "
                                f"{cap:.4g} (zoom-out conditions, thm:DoS_duration: the greedy zoom-out "
                                f"attacker denies the eta consecutive outputs beyond it), below the "
                                f"zoom-in bound {bound:.4g}")
            out.append(rec)
            if progress is not None:
                progress(f"tightness {p.label} free {p.free} {mode} {attacker}: "
                         + (f"{variable} ~ {thr:.4f} (guaranteed {guaranteed:.4f}, bound {bound:.4f})"
                            if thr is not None else "no bracket"))
    return out
