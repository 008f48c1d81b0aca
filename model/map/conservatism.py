"""Conservatism map: the paper's sufficient ν_d bounds, what the closed loop survives, the data-rate limit.

Layer: ``model`` (float side), top: uses :mod:`model.control.conditions` (the closed-form
bounds, the code of ``dosbench thresholds``), :mod:`verify.dos.consecutive` (the
zoom-out conditions), :mod:`model.design.certified_bounds` and :mod:`model.design.coder` (designed
coders, the data-rate limit), :mod:`model.control.coders`, :mod:`model.control.simulate` and
:mod:`model.control.batch_attackers` (the vectorized closed loop under online attackers).
No Dask here: :func:`compute_point` is a plain function on plain data, and the
``dosbench map`` command decides where it runs (in-process, a ``LocalCluster``, a
remote scheduler).

Section V of the paper: "through simulation results, we see how conservative the
obtained sufficient conditions are", with two simulated points per figure.  A map
does it over a grid of quantization levels ``N`` and DoS frequency bounds ``ν_f``.
For every grid point, scheme and attacker it reports

``nu_d_sufficient``
    the theorem's bound ``ν_d < intercept + slope ν_f`` at ``N``
    (:meth:`model.control.conditions.SchemeConstants.dos_line`, ``eq:DoS_cond`` /
    ``eq:DoS_cond_coro`` and the origin variants; None when ``N`` fails the
    quantization condition ``eq:N_cond``, or for a general scheme without a
    frequency bound, which its theorem assumes; a value ``<= 0`` guarantees nothing,
    and ``empirical_minus_sufficient`` is then None);
``nu_d_zoom_out``, ``nu_d_guaranteed``
    the zoom-out conditions the combined coder also needs (``thm:DoS_duration``:
    ``ν_d < 1/η``; ``thm:DoS_frequency_duration``: ``ν_d < 1 − (η−1) ν_f``; either
    suffices, :func:`verify.dos.consecutive.zoom_out_bounds`), and the smaller of the two
    bounds: below ``nu_d_guaranteed`` the paper proves convergence;
``nu_d_designed``, ``nu_d_designed_certified``
    the same for a designed coder (a ``dosbench design`` file, :class:`DesignedCoder`):
    its constants ``θ_a, M_0, ρ, M, ||CR^-1||`` do not depend on ``N`` (only
    ``Δ = M ||CR^-1|| / N`` does), so the bound is recomputed at every grid ``N`` with
    its ``R`` (and ``K``, ``L``): in floats by the same
    :func:`model.control.conditions.scheme_constants` as the paper's coder, and proven
    (:func:`model.design.certified_bounds.certify_constants` once per file, then the lower end
    of :func:`model.design.certified_bounds.nu_d_bound_enclosure` at each ``(N, ν_f)``);
``nu_d_data_rate``
    ``1 − Σ log2|λ_u| / (p log2 N)`` (:func:`model.design.coder.data_rate_limit`): no coder
    sending ``p log2 N`` bits per received step stabilises at a larger ``ν_d``;
the empirical threshold
    the largest ``ν_d`` at which every one of ``K`` trajectories converges under the
    attacker, bracketed: ``[empirical_lo, empirical_hi]`` with ``empirical_lo``
    converging and ``empirical_hi`` not (:func:`empirical_threshold`).

The empirical threshold (:func:`empirical_threshold`)
-----------------------------------------------------
The attacker obeys ``Φ_d(k) <= Π_d + ν_d k`` and (unless ``ν_f`` is None)
``Φ_f(k) <= Π_f + ν_f k`` (:class:`verify.dos.models.DosConstraints`).  The search starts from the bracket ``[0, 1]``
(both ends evaluated) and is a bisection evaluated ``split`` values at a time: with
``split + 1 = 2^j`` each round runs the ``split`` dyadic points inside the current
bracket in one :func:`~model.control.simulate.simulate_batch` call (``K · split``
trajectories, each with its own ``ν_d``), and the new bracket is the step from the
last converging to the first non-converging value.  When the verdict is monotone in
``ν_d`` this visits the points bisection would (and more) and ends on the same dyadic
bracket of width ``2^-iterations`` whenever ``j`` divides ``iterations``; ``monotone``
says whether every verdict seen is consistent with one switch.  Values are exact
dyadic rationals; reports show them as floats and exactly (``"p/q"``).

The verdict
-----------
A trajectory *converges* by one of two finite-horizon verdicts, both
:func:`model.control.simulate.converged_from_bounds` (the definition of ``dosbench simulate``;
``|e_R| <= E_R``, ``lem:ERk_bound``, makes ``E_R`` the quantity the theorems are about):

``endpoint`` (default)
    applied to the two points ``E_{R,T_1}``, ``E_{R,T}``: no divergence, zoom-in
    reached, ``E_{R,T} < E_{R,T_1}``;
``trend``
    applied to the whole zoom-in record: also a negative least-squares slope of
    ``log E_R``.

Why ``endpoint``: ``E_R`` follows ``eq:E_diff_equation`` exactly, so its growth over
``[T_1, T)`` depends only on the counts of the pattern, and the theorem's condition
bounds it.  With ``M = T − T_1`` steps, at most ``Π_d + ν_d T`` attacks and at most
``Π_f + ν_f T + 1`` steps paying ``θ_0`` (the first zoom-in step and one after each DoS
interval), ``log(E_{R,T}/E_{R,T_1}) <= M log θ + (Π_d + ν_d T) log(θ_a/θ) + (Π_f + 1 +
ν_f T) log(θ_0/θ)``.  Substituting the bound ``b`` (``log θ + b log(θ_a/θ) + ν_f
log(θ_0/θ) = 0``) this is ``< 0`` whenever ``ν_d < b − δ`` with
:func:`finite_horizon_margin`
``δ = (Π_d log(θ_a/θ) + (Π_f + 1) log(θ_0/θ) + T_1 |log θ|) / (T log(θ_a/θ))``
(the ``θ_0`` term vanishes for the contractive schemes).  So below ``b − δ`` the
``endpoint`` verdict *must* say "converges" for every admissible pattern: a failure
there (:func:`classify_failures`, column ``violations``) is a counterexample -- to
the theorem, or to the implementation (an attacker breaking its constraints, a coder
using other rates); so is a breach of ``|e_R| <= E_R`` at any ``ν_d``
(``bound_breaches``), and a run that never reaches zoom-in although the zoom-out
stage's time bound -- the time the growing range ``E^x_k`` needs to capture ``x_0``
plus the zoom-out theorem's bound from there (:func:`classify_failures`) -- lies inside
the horizon.  Failures inside the band
``[b − δ, b)`` are finite-horizon effects and are counted separately
(``failures_below_bound``).  The ``trend`` verdict has no such guarantee: an
attacker that saves its slack while ``E_R`` falls fast and then spends it in one burst
leaves a record whose least-squares slope is positive although ``E_{R,T}`` is far below
``E_{R,T_1}`` (measured: batch reactor, ``estimate-general``, ``N = 71``,
``ν_f = 0.02``, ``ν_d = 45/256 ≈ 0.176`` below the bound 0.190: ``E_R`` from 264 down
to ``e^-24`` at ``k ≈ 400``, up to ``e^3`` after a 70-step burst, ``1.3e-5`` at
``T = 1000``, slope ``+0.005``).

Honest limits.  Both verdicts are finite-horizon ones, the attacker is one strategy
(``eq:DoS_rule``, greedy during zoom-out, or the look-ahead attacker), and ``K``
initial states are a sample.  So the empirical threshold is an upper estimate of what
*this* attacker needs, not of what every admissible attacker achieves.

Reproducibility.  The ``K`` initial states of a point are drawn uniformly from
``[-1, 1]^n`` (``[-E_0, E_0]^n`` without zoom-out) by a generator seeded from the
point's parameters (:func:`point_seed`), shared by all schemes and attackers of the
point; everything else is deterministic, so a point's result does not depend on
where or in which order it runs.

References
----------
Section V (``fig:Nnud``, ``fig:Nnudf``, ``eq:DoS_rule`` and the remark after it),
``thm:state_conv``, ``coro:simle_case``, ``thm:state_conv_origin``,
``coro:simle_case_origin``, ``thm:DoS_duration``, ``thm:DoS_frequency_duration``,
``lem:ERk_bound``, DESIGN.md "Data-rate limit under DoS".

Examples
--------
>>> from fractions import Fraction
>>> from verify.systems.files import load_system
>>> from model.control.plant import design_gains
>>> from model.control.coders import make_coders
>>> cfg = make_coders(design_gains(load_system("batch_reactor")), "estimate-contractive", 71)
>>> x0s = initial_states(point_seed("doc", 71, None, 0), 4, 4)
>>> t = empirical_threshold(cfg, x0s, "rule18", nu_f=None, Pi_d=2, steps=300, iterations=6)
>>> t.bracketed, t.first_not_converging - t.last_converging, t.simulations
(True, Fraction(1, 64), 64)
>>> Fraction(1, 16) <= t.last_converging < t.first_not_converging <= Fraction(1, 8)   # bound 0.1064
True

(Here ``[3/32, 7/64]``.  The bracket is asserted within a range, not to the dyadic: a run
at a value within rounding of a switch may end on either side on a machine with other BLAS
kernels or SIMD loops, which moves the bracket by one step.)
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any, Sequence

import numpy as np

from model.control.simulate import VERDICTS
from model.control.tightness import SPLITS
from verify.dos.models import DosConstraints
from verify.runtime.errors import InputError
from verify.exact.numbers import format_rational

__all__ = [
    "MAP_FORMAT",
    "SPLITS",
    "VERDICTS",
    "converged_runs",
    "finite_horizon_margin",
    "classify_failures",
    "MapSettings",
    "EmpiricalThreshold",
    "empirical_threshold",
    "point_seed",
    "initial_states",
    "PointTask",
    "compute_point",
    "portable_config",
    "sufficient_bound",
    "zoom_out_bound",
    "DesignedCoder",
    "designed_coder",
    "TABLE_COLUMNS",
    "table_rows",
    "combined_threshold",
    "fingerprint",
    "MapPlan",
    "plan_map",
    "assemble",
]

MAP_FORMAT = 2
"""Version of the stored per-point results; part of every key (a change recomputes).
2: evaluations carry ``never_zoom_in_capture``, and the endpoint verdict counts a bound that
underflowed to 0 as converged (issue 25)."""


_BREACH_RTOL = 1e-9


_BRACKET = (Fraction(0), Fraction(1))


def _sha(data: Any) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _frac(v: Fraction | None) -> str | None:
    return None if v is None else format_rational(v)


def fingerprint(*arrays: Any) -> str:
    """SHA-256 of float matrices (their exact ``repr``): what identifies a plant and its gains.

    >>> fingerprint([[1.0, 2.0]]) == fingerprint(np.array([[1.0, 2.0]]))
    True
    """
    return _sha([[repr(float(v)) for v in np.asarray(a, dtype=complex).real.ravel()]
                 + [repr(float(v)) for v in np.asarray(a, dtype=complex).imag.ravel()]
                 + [list(np.shape(a))] for a in arrays])


def point_seed(system_key: str, N: int, nu_f: Fraction | None, seed: int) -> int:
    """The seed of a grid point's initial states: a hash of the point's parameters.

    >>> point_seed("sys", 71, Fraction(1, 100), 0) == point_seed("sys", 71, Fraction(1, 100), 0)
    True
    >>> point_seed("sys", 71, None, 0) != point_seed("sys", 73, None, 0)
    True
    """
    digest = _sha({"system": system_key, "N": int(N), "nu_f": _frac(nu_f), "seed": int(seed)})
    return int(digest[:16], 16)


def initial_states(seed: int, count: int, n: int, box: float = 1.0) -> np.ndarray:
    """``count`` initial states uniform in ``[-box, box]^n`` from ``numpy.random.default_rng(seed)``."""
    return np.random.default_rng(seed).uniform(-box, box, size=(count, n))


@dataclass(frozen=True)
class MapSettings:
    """What every empirical threshold of a map is computed with.

    Attributes
    ----------
    trajectories : int
        ``K`` initial states per point.
    steps : int
        Horizon of every run.
    iterations : int
        Bisection steps (final bracket width ``2^-iterations``, rounded up to whole rounds).
    split : int
        Values per round (:data:`SPLITS`).
    Pi_d, Pi_f : Fraction
        ``Π_d`` and ``Π_f`` of the attacker's constraints.
    seed : int
        Base seed of the initial states.
    horizon : int
        Look-ahead attacker's horizon.
    zoom_out : bool
        Combined zoom-out/zoom-in coder (``N`` odd) or zoom-in only (``|x_0| <= E_0``).
    E0, kappa : float
        Coder settings (:func:`model.control.coders.make_coders`).
    verdict : {"endpoint", "trend"}
        :func:`converged_runs`.
    """

    trajectories: int = 16
    steps: int = 1000
    iterations: int = 9
    split: int = 7
    Pi_d: Fraction = Fraction(2)
    Pi_f: Fraction = Fraction(1)
    seed: int = 0
    horizon: int = 8
    zoom_out: bool = True
    E0: float = 0.01
    kappa: float = 0.01
    verdict: str = "endpoint"

    def __post_init__(self):
        for name in ("trajectories", "steps"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise InputError(f"{name} must be an integer >= 1, got {v!r}")
        if isinstance(self.iterations, bool) or not isinstance(self.iterations, int) \
                or not 0 <= self.iterations <= 40:
            raise InputError(f"iterations must be an integer in [0, 40], got {self.iterations!r}")
        if self.split not in SPLITS:
            raise InputError(f"split must be one of {', '.join(map(str, SPLITS))} (values per "
                             f"bisection round, split + 1 a power of two), got {self.split!r}")
        if self.verdict not in VERDICTS:
            raise InputError(f"verdict must be one of {', '.join(VERDICTS)}, got {self.verdict!r}")
        # validates Pi_d, Pi_f (exact, >= 0)
        DosConstraints(duration=(self.Pi_d, 0), frequency=(self.Pi_f, 0))
        object.__setattr__(self, "Pi_d", Fraction(self.Pi_d))
        object.__setattr__(self, "Pi_f", Fraction(self.Pi_f))

    @property
    def rounds(self) -> int:
        """Rounds after the endpoints: ``ceil(iterations / log2(split + 1))``."""
        return -(-self.iterations // int(math.log2(self.split + 1)))

    def to_json(self) -> dict:
        return {"trajectories": self.trajectories, "steps": self.steps,
                "iterations": self.iterations, "split": self.split,
                "Pi_d": format_rational(self.Pi_d), "Pi_f": format_rational(self.Pi_f),
                "seed": self.seed, "horizon": self.horizon, "zoom_out": self.zoom_out,
                "E0": self.E0, "kappa": self.kappa, "verdict": self.verdict}


@dataclass(frozen=True)
class EmpiricalThreshold:
    """Outcome of :func:`empirical_threshold` for one attacker.

    Attributes
    ----------
    attacker : str
    last_converging : Fraction or None
        Largest value seen at which every trajectory converged, below every failure
        (None: already ``ν_d = 0`` fails).
    first_not_converging : Fraction or None
        The least value seen at which some trajectory did not converge (None: even
        ``ν_d = 1`` converged).
    bracketed : bool
        Both ends exist.
    monotone : bool
        Every verdict seen agrees with one switch between the two ends.
    evaluations : list of dict
        Per value tried, in increasing ``ν_d``: ``nu_d`` (``"p/q"``), ``converged``,
        ``diverged``, ``never_zoom_in`` (non-converging trajectories that never reached
        zoom-in), ``never_zoom_in_capture`` (the least
        :func:`model.control.coders.capture_time_bound` among those, or None), ``latest_T1`` (the largest ``T_1`` among the other non-converging
        ones, or None), ``bound_breaches`` (trajectories with ``|e_R| > E_R`` at some
        step, ``lem:ERk_bound``).
    trajectories, steps, simulations : int
        ``K``, the horizon and the number of trajectory runs.
    """

    attacker: str
    last_converging: Fraction | None
    first_not_converging: Fraction | None
    bracketed: bool
    monotone: bool
    evaluations: list
    trajectories: int
    steps: int
    simulations: int

    @property
    def threshold(self) -> float | None:
        """Midpoint of the bracket (None without one)."""
        if not self.bracketed:
            return None
        return float((self.last_converging + self.first_not_converging) / 2)

    def to_json(self) -> dict:
        return {"attacker": self.attacker, "last_converging": _frac(self.last_converging),
                "first_not_converging": _frac(self.first_not_converging),
                "bracketed": self.bracketed, "monotone": self.monotone,
                "evaluations": self.evaluations, "trajectories": self.trajectories,
                "steps": self.steps, "simulations": self.simulations}

    @classmethod
    def from_json(cls, d: dict) -> "EmpiricalThreshold":
        f = (lambda v: None if v is None else Fraction(v))
        return cls(attacker=d["attacker"], last_converging=f(d["last_converging"]),
                   first_not_converging=f(d["first_not_converging"]), bracketed=d["bracketed"],
                   monotone=d["monotone"], evaluations=list(d["evaluations"]),
                   trajectories=d["trajectories"], steps=d["steps"], simulations=d["simulations"])


def converged_runs(b, verdict: str = "endpoint") -> np.ndarray:
    """Per-trajectory verdict of a :class:`model.control.simulate.BatchResult` (module docstring):
    :func:`model.control.simulate.verdict_converged` on its bounds (``b.converged`` is the
    ``endpoint`` one)."""
    from model.control.simulate import verdict_converged

    if verdict not in VERDICTS:
        raise InputError(f"verdict must be one of {', '.join(VERDICTS)}, got {verdict!r}")
    return verdict_converged(b.E_R, b.T1, b.final_E_R, b.diverged, verdict)


def _constraints(nu_d: Fraction, nu_f: Fraction | None, Pi_d, Pi_f) -> DosConstraints:
    return DosConstraints(duration=(Pi_d, nu_d), frequency=None if nu_f is None else (Pi_f, nu_f))


def empirical_threshold(cfg, x0s, attacker: str, *, nu_f: Fraction | None, Pi_d: Any = 2,
                        Pi_f: Any = 1, steps: int = 1000, iterations: int = 9, split: int = 7,
                        horizon: int = 8, verdict: str = "endpoint",
                        checkpoint=None) -> EmpiricalThreshold:
    """The largest ``ν_d`` at which every trajectory from ``x0s`` converges under ``attacker``.

    Parameters
    ----------
    cfg : model.control.coders.CoderConfig
        The coder (scheme, ``N``, zoom-out settings).
    x0s : array_like, shape (K, n)
        Initial states; every one must converge.
    attacker : {"rule18", "lookahead", "greedy"}
        :func:`model.control.batch_attackers.make_batch_attacker` name.
    nu_f : Fraction or None
        Fixed frequency rate (None: no frequency constraint).
    Pi_d, Pi_f : number
        ``Π_d``, ``Π_f``.
    steps, iterations, split, horizon : int
        Horizon, bisection steps, values per round (:data:`SPLITS`), look-ahead horizon.
    verdict : {"endpoint", "trend"}
        :func:`converged_runs`.
    checkpoint : callable, optional
        Called between rounds (:func:`verify.runtime.budget.checkpoint`).

    Returns
    -------
    EmpiricalThreshold

    References
    ----------
    ``eq:DoS_rule``, ``assump:duration``, ``assump:freq``, Section V.
    """
    from model.control.batch_attackers import make_batch_attacker
    from model.control.coders import capture_time_bound
    from model.control.simulate import simulate_batch

    if split not in SPLITS:
        raise InputError(f"split must be one of {', '.join(map(str, SPLITS))}, got {split!r}")
    if verdict not in VERDICTS:
        raise InputError(f"verdict must be one of {', '.join(VERDICTS)}, got {verdict!r}")
    x0s = np.atleast_2d(np.asarray(x0s, dtype=float))
    K = x0s.shape[0]
    options = {"horizon": horizon} if attacker == "lookahead" else {}
    zo = cfg.zoom_out
    capture = (None if zo is None else
               np.array([capture_time_bound(float(np.max(np.abs(x))), zo.E0x, zo.kappa) for x in x0s]))
    seen: dict[Fraction, dict] = {}

    def evaluate(values: Sequence[Fraction]) -> None:
        rows = [_constraints(v, nu_f, Pi_d, Pi_f) for v in values for _ in range(K)]
        b = simulate_batch(cfg, np.tile(x0s, (len(values), 1)), steps=steps, record_states=False,
                           attacker=make_batch_attacker(attacker, rows, **options))
        conv = converged_runs(b, verdict)
        with np.errstate(invalid="ignore"):
            breach = np.any(b.e_R_norm > b.E_R * (1 + _BREACH_RTOL), axis=1)
        for j, v in enumerate(values):
            part = slice(j * K, (j + 1) * K)
            fail = ~conv[part]
            t1 = b.T1[part][fail]
            never = t1 < 0
            seen[v] = {"nu_d": format_rational(v), "converged": int(conv[part].sum()),
                       "diverged": int(b.diverged[part].sum()),
                       "never_zoom_in": int(never.sum()),
                       "never_zoom_in_capture": (int(capture[fail][never].min())
                                                 if capture is not None and never.any() else None),
                       "latest_T1": int(t1.max()) if (t1 >= 0).any() else None,
                       "bound_breaches": int(breach[part].sum())}
        if checkpoint is not None:
            checkpoint()

    def ok(v: Fraction) -> bool:
        return seen[v]["converged"] == K

    lo, hi = _BRACKET
    evaluate([lo, hi])
    if not ok(lo) or ok(hi):
        a, b = (None, lo) if not ok(lo) else (hi, None)
    else:
        a, b = lo, hi
        rounds = -(-iterations // int(math.log2(split + 1)))
        for _ in range(rounds):
            values = [a + (b - a) * j / (split + 1) for j in range(1, split + 1)]
            evaluate(values)
            for v in values:
                if not ok(v):
                    b = v
                    break
                a = v
    bracketed = a is not None and b is not None
    monotone = all(ok(v) == (a is not None and v <= a) for v in seen)
    evaluations = [seen[v] for v in sorted(seen)]
    return EmpiricalThreshold(attacker=attacker, last_converging=a, first_not_converging=b,
                              bracketed=bracketed, monotone=monotone, evaluations=evaluations,
                              trajectories=K, steps=steps, simulations=K * len(seen))


def portable_config(cfg):
    """The coder configuration without its exact (python-flint) matrices, which do not pickle.

    They serve the ``general`` zoom-out mode only, which the batch simulator does not run.
    """
    return replace(cfg, design=replace(cfg.design, exact=None), exact_A=None, exact_C=None,
                   _cache={})


@dataclass(frozen=True)
class PointTask:
    """Everything one grid point needs, as plain picklable data (a Dask task's argument).

    Attributes
    ----------
    N : int
    nu_f : Fraction or None
    entries : tuple of (scheme, attacker)
        What to compute (a resumed run asks only for the missing entries).
    configs : dict
        ``scheme -> CoderConfig`` at ``N`` (:func:`portable_config`).
    x0s : numpy.ndarray
        The point's ``K`` initial states (:func:`initial_states`).
    settings : MapSettings
    """

    N: int
    nu_f: Fraction | None
    entries: tuple
    configs: dict
    x0s: np.ndarray
    settings: MapSettings


def compute_point(task: PointTask, checkpoint=None) -> list[dict]:
    """The empirical thresholds of one grid point: one dict per ``(scheme, attacker)`` entry.

    Each dict is ``{"scheme", "attacker", "result": EmpiricalThreshold.to_json(),
    "seconds"}``; everything but ``seconds`` is a deterministic function of the task.
    """
    s = task.settings
    out = []
    for scheme, attacker in task.entries:
        t0 = time.perf_counter()
        r = empirical_threshold(task.configs[scheme], task.x0s, attacker, nu_f=task.nu_f,
                                Pi_d=s.Pi_d, Pi_f=s.Pi_f, steps=s.steps, iterations=s.iterations,
                                split=s.split, horizon=s.horizon, verdict=s.verdict,
                                checkpoint=checkpoint)
        out.append({"scheme": scheme, "attacker": attacker, "result": r.to_json(),
                    "seconds": round(time.perf_counter() - t0, 6)})
    return out


# -- closed-form columns -------------------------------------------------------------------

def sufficient_bound(sc, N: int, nu_f: Fraction | None) -> float | None:
    """The theorem's ``ν_d`` bound at ``(N, ν_f)``: ``intercept + slope ν_f`` of
    :meth:`~model.control.conditions.SchemeConstants.dos_line` (the ``nu_d_intercept``,
    ``nu_d_slope`` of ``dosbench thresholds``).

    None when ``N`` fails ``eq:N_cond`` (or ``θ_a <= θ``), and for a general scheme
    without a frequency bound (its theorem assumes ``assump:freq``).
    """
    line = sc.dos_line(N)
    if line is None:
        return None
    if sc.general:
        return None if nu_f is None else line[0] + line[1] * float(nu_f)
    return line[0]


def zoom_out_bound(eta: int | None, nu_f: Fraction | None) -> Fraction | None:
    """The ``ν_d`` below which the combined coder gets its state bound (either theorem):
    ``thm:DoS_duration`` ``1/η``, ``thm:DoS_frequency_duration`` ``1 − (η−1) ν_f``
    (:func:`verify.dos.consecutive.zoom_out_bounds`).  None without zoom-out (``eta`` None).

    >>> zoom_out_bound(2, Fraction(1, 10)), zoom_out_bound(3, None)
    (Fraction(9, 10), Fraction(1, 3))
    """
    if eta is None:
        return None
    from verify.dos.consecutive import zoom_out_bounds

    fd, d = zoom_out_bounds(int(eta), nu_f=nu_f)
    values = [d.nu_d_intercept]
    if nu_f is not None:
        values.append(fd.nu_d_intercept + fd.nu_d_slope * nu_f)
    return max(values)


def finite_horizon_margin(sc, N: int, nu_f: Fraction | None, *, Pi_d, Pi_f, steps: int,
                          T1: int) -> float:
    """``δ``: below ``b − δ`` a run of ``steps`` steps from zoom-in at ``T1`` must end with
    ``E_{R,T} < E_{R,T_1}`` (module docstring, "The verdict").

    >>> from model.control.conditions import scheme_constants
    >>> c = scheme_constants("estimate-contractive", A=[[2.0]], B=[[1.0]], C=[[1.0]],
    ...                      K=[[1.5]], L=[[1.5]], R="eig-ALC")
    >>> round(finite_horizon_margin(c, 100, None, Pi_d=2, Pi_f=1, steps=1000, T1=0), 6)
    0.002
    """
    theta_a, theta_0, theta = sc.rates(N)
    up = math.log(theta_a / theta)
    first = math.log(theta_0 / theta) if sc.general and nu_f is not None else 0.0
    return (float(Pi_d) * up + (float(Pi_f) + 1) * first + T1 * abs(math.log(theta))) / (steps * up)


def classify_failures(r: EmpiricalThreshold, sc, N: int, nu_f: Fraction | None, *,
                      sufficient: float | None, guaranteed: float | None, eta: int | None,
                      Pi_d, Pi_f) -> dict:
    """Which non-converging evaluations contradict the paper (module docstring, "The verdict").

    Returns ``{"failures_below_bound": int, "violations": [dict], "bound_breaches": int}``:
    evaluations at ``ν_d < guaranteed`` (``min(sufficient, zoom-out bound)``) with a
    non-converging trajectory; among them those below ``min(guaranteed, sufficient − δ)``
    or without a state bound within the zoom-out stage's time (each with its reason);
    and trajectories breaching
    ``|e_R| <= E_R`` at any ``ν_d``.  Only the ``endpoint`` verdict is guaranteed below
    ``b − δ``; for ``trend`` the caller reports failures without calling them violations.

    The zoom-out stage's time (``sec:basic_zooming_out``).  The zoom-out theorems
    (``thm:DoS_duration``, ``thm:DoS_frequency_duration``) assume
    ``assump:initial_time`` (``Q_k(y_k) = 0`` for every ``k``); the paper gets it by
    moving the time origin to a ``T`` with ``|y_k| <= ||C|| E^x_k`` for ``k >= T``
    (``eq:y_bound_zo``) and using ``Π_d + ν_d T``, ``Π_f + ν_f T`` as the budgets from
    there.  With ``E^x_k = ((1 + κ) ||A||)^k E^x_0`` and ``u = 0`` during zoom-out,
    ``T <= ceil(log(|x_0| / E^x_0) / log(1 + κ))`` whatever ``A`` is
    (:func:`model.control.coders.capture_time_bound`, which adds one step for float rounding):
    e.g. 464 steps for ``|x_0| = 1``, ``E^x_0 = κ = 0.01``.  So a trajectory that never
    zooms in contradicts the paper only when ``T + B <= steps``, ``B`` the theorem's
    bound (η consecutive received data by ``B``) computed with the shifted budgets;
    since ``B`` does not decrease with ``T``, the trajectory with the least ``T``
    (``never_zoom_in_capture`` of the evaluation) decides.  Evaluations without that
    key (stored by an older version) are never called violations for it.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> e = {"nu_d": "0", "converged": 0, "never_zoom_in": 1, "never_zoom_in_capture": 464,
    ...      "latest_T1": None, "bound_breaches": 0}
    >>> r = SimpleNamespace(evaluations=[e], trajectories=1, steps=50)
    >>> classify_failures(r, None, 71, Fraction(0), sufficient=0.15, guaranteed=0.15, eta=4,
    ...                   Pi_d=2, Pi_f=1)["violations"]          # capture alone needs 464 steps
    []
    >>> r = SimpleNamespace(evaluations=[e], trajectories=1, steps=1000)
    >>> classify_failures(r, None, 71, Fraction(0), sufficient=0.15, guaranteed=0.15, eta=4,
    ...                   Pi_d=2, Pi_f=1)["violations"][0]["reason"]
    'no state bound within 1000 steps, zoom-out bound 473 (capture by 464, then eta = 4 consecutive data within 9)'
    """
    from verify.dos.consecutive import zoom_out_bounds

    below, violations = 0, []
    breaches = sum(e["bound_breaches"] for e in r.evaluations)
    for e in r.evaluations:
        if e["bound_breaches"]:
            violations.append({"nu_d": e["nu_d"], "reason": f"{e['bound_breaches']} trajectories "
                               "with |e_R| > E_R (lem:ERk_bound)"})
    if guaranteed is None:
        return {"failures_below_bound": 0, "violations": violations, "bound_breaches": breaches}
    for e in r.evaluations:
        v = Fraction(e["nu_d"])
        if not (v < guaranteed and e["converged"] < r.trajectories):
            continue
        below += 1
        if e["latest_T1"] is not None and sufficient is not None:
            band = min(guaranteed, sufficient - finite_horizon_margin(
                sc, N, nu_f, Pi_d=Pi_d, Pi_f=Pi_f, steps=r.steps, T1=e["latest_T1"]))
            if v < band:
                violations.append({"nu_d": e["nu_d"], "reason": f"E_R(T) >= E_R(T1) below "
                                   f"b - delta = {band:.6g} (T1 = {e['latest_T1']})"})
        capture = e.get("never_zoom_in_capture")
        if e["never_zoom_in"] and eta is not None and capture is not None:
            T = int(capture)
            shifted = zoom_out_bounds(eta, Pi_d=Fraction(Pi_d) + v * T, nu_d=v,
                                      Pi_f=None if nu_f is None else Fraction(Pi_f) + nu_f * T,
                                      nu_f=nu_f)
            bounds = [bd.bound for bd in shifted if bd.bound is not None]
            if bounds and T + min(bounds) <= r.steps:
                violations.append({"nu_d": e["nu_d"], "reason": f"no state bound within "
                                   f"{r.steps} steps, zoom-out bound {T + min(bounds)} (capture by "
                                   f"{T}, then eta = {eta} consecutive data within {min(bounds)})"})
    return {"failures_below_bound": below, "violations": violations, "bound_breaches": breaches}


@dataclass(frozen=True)
class DesignedCoder:
    """A ``dosbench design`` file evaluated at any ``N`` (module docstring).

    Attributes
    ----------
    path, scheme : str
    float_constants : model.control.conditions.SchemeConstants
        Its ``R``, ``K``, ``L`` through :func:`model.control.conditions.scheme_constants`.
    certified : model.design.certified_bounds.CertifiedConstants or None
        Proven constants (None when they could not be proven; ``certify_note`` says why).
    certify_note : str
    own_N : int or None
        The ``N`` the file was designed for (its certificate), if any.
    own_bound : float or None
        The certified lower bound the file states for its own ``N``.
    """

    path: str
    scheme: str
    float_constants: Any
    certified: Any
    certify_note: str
    own_N: int | None
    own_bound: float | None

    def bounds(self, N: int, nu_f: Fraction | None) -> tuple[float | None, float | None]:
        """``(float bound, certified lower bound)`` at ``(N, ν_f)`` (None where they do not exist)."""
        fl = sufficient_bound(self.float_constants, N, nu_f)
        if self.certified is None or (self.float_constants.general and nu_f is None):
            return fl, None
        from model.design.certified_bounds import float_down, nu_d_bound_enclosure

        ball = nu_d_bound_enclosure(self.certified, N, 0 if nu_f is None else nu_f)
        return fl, None if ball is None else float_down(ball)

    def to_json(self) -> dict:
        return {"path": self.path, "scheme": self.scheme, "own_N": self.own_N,
                "own_certified_bound": self.own_bound, "certified": self.certified is not None,
                "note": self.certify_note,
                "constants": {"theta_a": self.float_constants.theta_a, "M0": self.float_constants.M0,
                              "rho": self.float_constants.rho, "M": self.float_constants.M,
                              "CR_inv_norm": self.float_constants.CR_inv_norm}}


def designed_coder(design_file, system, gains, scheme: str | None = None) -> DesignedCoder:
    """Evaluate a :class:`model.design.coder.DesignFile` for ``system`` with default gains ``gains``.

    ``scheme`` defaults to the file's ``[certificate] scheme``.  ``K``, ``L`` come from
    the file's ``[design]`` table when present, else from ``gains``.

    Raises
    ------
    InputError
        No scheme known, or a scheme that does not fit ``R``'s size.
    DesignError
        The float constants cannot be computed (e.g. ``eq:R_ALC_cond`` fails).
    """
    from model.design.certified_bounds import certify_constants
    from model.control.conditions import check_scheme, scheme_constants
    from model.control.transforms import user_transform
    from verify.runtime.errors import DesignError
    from verify.exact.matrices import exact_matrix

    cert = design_file.certificate
    scheme = scheme or cert.get("scheme")
    if scheme is None:
        raise InputError(f"design file {design_file.path} names no scheme ([certificate] scheme); "
                         "give it as SCHEME=FILE")
    check_scheme(scheme)
    size = 2 * system.n if scheme.startswith("origin") else system.n
    R = design_file.R_float
    if R.shape != (size, size):
        raise InputError(f"design file {design_file.path}: {scheme} needs R of size {size}x{size}, "
                         f"got {R.shape[0]}x{R.shape[1]}")
    K = gains.K if design_file.K is None else _float(design_file.K)
    L = gains.L if design_file.L is None else _float(design_file.L)
    if K.shape != gains.K.shape or L.shape != gains.L.shape:
        raise InputError(f"design file {design_file.path}: K or L has the wrong shape for {system.name}")
    T = user_transform(R.real, R_imag=R.imag if np.iscomplexobj(R) and np.any(R.imag) else None,
                       n=size)
    sc = scheme_constants(scheme, A=gains.A, B=gains.B, C=gains.C, K=K, L=L, R=T)
    Kq = design_file.K if design_file.K is not None else exact_matrix(gains.K, name="K")
    Lq = design_file.L if design_file.L is not None else exact_matrix(gains.L, name="L")
    try:
        cc = certify_constants(scheme, A=system.A, B=system.B, C=system.C, K=Kq, L=Lq,
                               R=design_file.R)
        note = "constants proven once (exact norms, rigorous sups); bounds at every N proven"
    except DesignError as exc:
        cc, note = None, f"constants not proven ({exc}); float bounds only"
    own_N = cert.get("N")
    own = cert.get("nu_d_bound_lower", cert.get("certified_lower"))
    return DesignedCoder(path=design_file.path, scheme=scheme, float_constants=sc, certified=cc,
                         certify_note=note,
                         own_N=int(own_N) if isinstance(own_N, int) else None,
                         own_bound=None if own is None else float(Fraction(str(own))))


def _float(M) -> np.ndarray:
    from verify.exact.matrices import matrix_to_numpy

    return np.array(matrix_to_numpy(M), dtype=float)


# -- the table -----------------------------------------------------------------------------

TABLE_COLUMNS = (
    ("system", "str"), ("scheme", "str"), ("theorem", "str"), ("attacker", "str"),
    ("N", "int"), ("nu_f", "float"), ("nu_f_exact", "str"),
    ("nu_d_sufficient", "float"), ("nu_d_zoom_out", "float"), ("nu_d_guaranteed", "float"),
    ("nu_d_designed", "float"), ("nu_d_designed_certified", "float"), ("nu_d_data_rate", "float"),
    ("empirical_lo", "float"), ("empirical_hi", "float"), ("empirical_threshold", "float"),
    ("empirical_lo_exact", "str"), ("empirical_hi_exact", "str"),
    ("empirical_minus_sufficient", "float"), ("bracketed", "bool"), ("monotone", "bool"),
    ("evaluations", "int"), ("trajectories", "int"), ("steps", "int"), ("simulations", "int"),
    ("failing_at_hi", "int"), ("diverged_at_hi", "int"), ("failures_below_bound", "int"),
    ("violations", "int"), ("bound_breaches", "int"), ("point_seed", "str"),
)
"""Columns of ``map.csv`` / ``map.parquet`` and their types (README: schema)."""


def table_rows(system: str, point: dict, closed: dict, results: dict) -> list[dict]:
    """The table rows of one grid point.

    Parameters
    ----------
    point : dict
        ``N``, ``nu_f`` (Fraction or None), ``seed`` (int).
    closed : dict
        ``scheme -> {"theorem", "nu_d_sufficient", "nu_d_zoom_out", "nu_d_guaranteed",
        "nu_d_designed", "nu_d_designed_certified"}`` and ``"nu_d_data_rate"``.
    results : dict
        ``(scheme, attacker) -> (EmpiricalThreshold, classify_failures(...))``.
    """
    out = []
    nu_f = point["nu_f"]
    for (scheme, attacker), (r, cls) in results.items():
        c = closed[scheme]
        hi = r.first_not_converging
        at_hi = next((e for e in r.evaluations if hi is not None and Fraction(e["nu_d"]) == hi), None)
        thr = r.threshold
        suff = c["nu_d_sufficient"]
        out.append({
            "system": system, "scheme": scheme, "theorem": c["theorem"], "attacker": attacker,
            "N": int(point["N"]), "nu_f": None if nu_f is None else float(nu_f),
            "nu_f_exact": _frac(nu_f) if nu_f is not None else "none",
            "nu_d_sufficient": suff, "nu_d_zoom_out": c["nu_d_zoom_out"],
            "nu_d_guaranteed": c["nu_d_guaranteed"], "nu_d_designed": c["nu_d_designed"],
            "nu_d_designed_certified": c["nu_d_designed_certified"],
            "nu_d_data_rate": closed["nu_d_data_rate"],
            "empirical_lo": None if r.last_converging is None else float(r.last_converging),
            "empirical_hi": None if hi is None else float(hi),
            "empirical_threshold": thr,
            "empirical_lo_exact": _frac(r.last_converging), "empirical_hi_exact": _frac(hi),
            "empirical_minus_sufficient": (None if thr is None or suff is None or suff <= 0
                                           else thr - suff),
            "bracketed": r.bracketed, "monotone": r.monotone, "evaluations": len(r.evaluations),
            "trajectories": r.trajectories, "steps": r.steps, "simulations": r.simulations,
            "failing_at_hi": None if at_hi is None else r.trajectories - at_hi["converged"],
            "diverged_at_hi": None if at_hi is None else at_hi["diverged"],
            "failures_below_bound": cls["failures_below_bound"],
            "violations": len(cls["violations"]), "bound_breaches": cls["bound_breaches"],
            "point_seed": str(point["seed"]),
        })
    return out


def combined_threshold(results: Sequence[EmpiricalThreshold]) -> tuple[Fraction | None, Fraction | None]:
    """Bracket of "every trajectory under each attacker converges": ``(min lo, min hi)``.

    With monotone verdicts every attacker converges up to ``min lo`` and the one with the
    least ``hi`` fails there.  A ``lo`` of None (``ν_d = 0`` fails) makes the whole lower
    end None; a ``hi`` of None (nothing failed) is ignored unless all are None.
    """
    los = [r.last_converging for r in results]
    his = [r.first_not_converging for r in results if r.first_not_converging is not None]
    lo = None if any(v is None for v in los) or not los else min(los)
    return lo, (min(his) if his else None)


# -- a whole map ---------------------------------------------------------------------------

@dataclass
class MapPlan:
    """A map's grid, coders, closed-form columns and the tasks of its empirical part.

    Build with :func:`plan_map`; :meth:`task` gives a grid point's :class:`PointTask`
    (only the entries asked for), :meth:`entry_key` the full parameters an entry's stored
    result is keyed by, :func:`assemble` the rows and the summary.

    Attributes
    ----------
    system : str
    schemes, attackers : tuple of str
    N_values : tuple of int
    nu_f_values : tuple of (Fraction or None)
    settings : MapSettings
    constants : dict
        ``scheme -> SchemeConstants`` (the paper's coder, Section V choice of ``R``).
    designed : dict
        ``scheme -> DesignedCoder``.
    eta : int or None
        Observability index (zoom-out), None without zoom-out.
    spec_hash : str
        Hash of everything every entry shares (:data:`MAP_FORMAT`, plant and gains,
        settings).
    """

    system: str
    schemes: tuple
    attackers: tuple
    N_values: tuple
    nu_f_values: tuple
    settings: MapSettings
    gains: Any
    constants: dict
    designed: dict
    eta: int | None
    system_key: str
    spec_hash: str
    data_rate: dict
    unstable_bits: Any = None
    _configs: dict = field(default_factory=dict, repr=False)

    @property
    def points(self) -> list[tuple[int, Fraction | None]]:
        """The grid points, ``N`` major."""
        return [(N, nf) for N in self.N_values for nf in self.nu_f_values]

    @property
    def entries(self) -> list[tuple[str, str]]:
        return [(s, a) for s in self.schemes for a in self.attackers]

    def config(self, scheme: str, N: int):
        """The paper's coder for ``scheme`` at ``N`` (portable, cached)."""
        key = (scheme, N)
        if key not in self._configs:
            from model.control.coders import ZoomInConstants, ZoomOutSettings, make_coders

            s = self.settings
            cfg = make_coders(self.gains, scheme, N, E0=s.E0,
                              constants=ZoomInConstants.from_scheme_constants(self.constants[scheme], N),
                              zoom_out=ZoomOutSettings(E0x=s.E0, kappa=s.kappa) if s.zoom_out else False)
            self._configs[key] = portable_config(cfg)
        return self._configs[key]

    def seed(self, N: int, nu_f: Fraction | None) -> int:
        return point_seed(self.system_key, N, nu_f, self.settings.seed)

    def x0s(self, N: int, nu_f: Fraction | None) -> np.ndarray:
        s = self.settings
        return initial_states(self.seed(N, nu_f), s.trajectories, self.gains.n,
                              1.0 if s.zoom_out else s.E0)

    def entry_key(self, N: int, nu_f: Fraction | None, scheme: str, attacker: str) -> dict:
        """The full parameters of one stored result (the coder's constants included, so a
        change anywhere upstream never reuses a stale result)."""
        cfg = self.config(scheme, N)
        c = cfg.constants
        coder = {"theta_a": repr(c.theta_a), "M0": repr(c.M0), "rho": repr(c.rho),
                 "Delta": repr(c.Delta), "CR_inv_norm": repr(c.CR_inv_norm),
                 "R": fingerprint(c.R), "eta": cfg.eta, "bound_factor": repr(cfg.bound_factor_eta),
                 "A_norm": repr(cfg.A_norm), "C_norm": repr(cfg.C_norm)}
        return {"spec_hash": self.spec_hash, "N": int(N), "nu_f": _frac(nu_f), "scheme": scheme,
                "attacker": attacker, "point_seed": str(self.seed(N, nu_f)), "coder": coder}

    def task(self, N: int, nu_f: Fraction | None, entries: Sequence[tuple[str, str]]) -> PointTask:
        schemes = sorted({s for s, _ in entries})
        return PointTask(N=int(N), nu_f=nu_f, entries=tuple(entries),
                         configs={s: self.config(s, N) for s in schemes}, x0s=self.x0s(N, nu_f),
                         settings=self.settings)

    def closed_form(self, N: int, nu_f: Fraction | None) -> dict:
        """The closed-form columns of a grid point (module docstring)."""
        out: dict[str, Any] = {"nu_d_data_rate": self.data_rate[N]}
        zo = zoom_out_bound(self.eta, nu_f) if self.settings.zoom_out else None
        for scheme in self.schemes:
            from model.control.conditions import SCHEME_LABELS

            suff = sufficient_bound(self.constants[scheme], N, nu_f)
            guaranteed = suff if zo is None or suff is None else min(suff, float(zo))
            d = self.designed.get(scheme)
            designed, certified = (None, None) if d is None else d.bounds(N, nu_f)
            out[scheme] = {"theorem": SCHEME_LABELS[scheme], "nu_d_sufficient": suff,
                           "nu_d_zoom_out": None if zo is None else float(zo),
                           "nu_d_guaranteed": guaranteed, "nu_d_designed": designed,
                           "nu_d_designed_certified": certified}
        return out


def plan_map(system, gains, *, schemes: Sequence[str], attackers: Sequence[str],
             N_values: Sequence[int], nu_f_values: Sequence[Fraction | None],
             settings: MapSettings, designed: Sequence[DesignedCoder] = ()) -> MapPlan:
    """Validate a map and compute everything that is not simulated.

    Raises
    ------
    InputError
        Unknown scheme or attacker, an even ``N`` with zoom-out (``assump:odd``), ``N < 2``,
        ``ν_f`` outside ``[0, 1/2]``, two design files for one scheme or one for a scheme
        not mapped.
    DesignError
        A scheme's constants cannot be computed for the plant (e.g. ``A − LC`` not Schur).
    """
    from model.control.batch_attackers import BATCH_ATTACKERS
    from model.control.conditions import check_scheme, scheme_constants
    from model.design.coder import data_rate_limit
    from verify.observability.primitives import observability_index

    for s in schemes:
        check_scheme(s)
    for a in attackers:
        if a not in BATCH_ATTACKERS:
            raise InputError(f"unknown attacker {a!r} (choose from {', '.join(BATCH_ATTACKERS)})")
    for N in N_values:
        if isinstance(N, bool) or not isinstance(N, int) or N < 2:
            raise InputError(f"N must be an integer >= 2, got {N!r}")
        if settings.zoom_out and N % 2 == 0:
            raise InputError(f"the combined zoom-out/zoom-in coder needs odd N (assump:odd), got "
                             f"N = {N}; use odd values or zoom-in only")
    for nf in nu_f_values:
        if nf is not None:
            DosConstraints(frequency=(0, nf))
    by_scheme: dict[str, DesignedCoder] = {}
    for d in designed:
        if d.scheme not in schemes:
            raise InputError(f"design file {d.path} is for {d.scheme}, which is not mapped "
                             f"(--schemes {','.join(schemes)})")
        if d.scheme in by_scheme:
            raise InputError(f"two design files for {d.scheme}: {by_scheme[d.scheme].path} and {d.path}")
        by_scheme[d.scheme] = d
    g = gains
    constants = {s: scheme_constants(s, A=g.A, B=g.B, C=g.C, K=g.K, L=g.L) for s in schemes}
    eta = observability_index(system.A, system.C) if settings.zoom_out else None
    rates = {N: data_rate_limit(system.A, system.outputs, N=N) for N in N_values}
    system_key = fingerprint(g.A, g.B, g.C, g.K, g.L)
    spec = {"format": MAP_FORMAT, "system": system_key, "settings": settings.to_json()}
    first = next(iter(rates.values()), None)
    return MapPlan(system=system.name, schemes=tuple(schemes), attackers=tuple(attackers),
                   N_values=tuple(N_values), nu_f_values=tuple(nu_f_values), settings=settings,
                   gains=g, constants=constants, designed=by_scheme, eta=eta,
                   system_key=system_key, spec_hash=_sha(spec)[:16],
                   data_rate={N: r.nu_d_limit for N, r in rates.items()},
                   unstable_bits=None if first is None else first.unstable_bits)


def _stats(values: list[float]) -> dict | None:
    v = [x for x in values if x is not None]
    if not v:
        return None
    return {"min": min(v), "median": float(np.median(v)), "max": max(v)}


def assemble(plan: MapPlan, results: dict) -> tuple[list[dict], dict]:
    """Rows of the table and the per-scheme summary from the empirical results.

    ``results`` maps ``(N, nu_f, scheme, attacker)`` to :class:`EmpiricalThreshold`.
    Returns ``(rows, summary)``; the summary has per scheme ``theorem``, ``entries``,
    ``with_bound`` (rows with a sufficient bound), ``empirical_minus_sufficient``
    (``min``/``median``/``max``), ``bound_inside_bracket`` (``lo < bound <= hi``: the bound
    is as tight as the bracket can tell), ``empirical_below_bound`` (``hi <= bound``),
    ``failures_below_bound``, ``violations``, ``bound_breaches``, ``non_monotone``; and
    ``violations`` (every counterexample found: point, scheme, attacker, ``nu_d``, reason).
    """
    rows: list[dict] = []
    violations: list[dict] = []
    s = plan.settings
    for N, nf in plan.points:
        closed = plan.closed_form(N, nf)
        point_results = {}
        for scheme, attacker in plan.entries:
            r = results[(N, nf, scheme, attacker)]
            c = closed[scheme]
            cls = classify_failures(r, plan.constants[scheme], N, nf, sufficient=c["nu_d_sufficient"],
                                    guaranteed=c["nu_d_guaranteed"], eta=plan.eta, Pi_d=s.Pi_d,
                                    Pi_f=s.Pi_f)
            if s.verdict != "endpoint":   # only the endpoint verdict is guaranteed below b - delta
                cls = {**cls, "violations": [v for v in cls["violations"] if "lem:ERk_bound" in v["reason"]]}
            for v in cls["violations"]:
                violations.append({"N": N, "nu_f": _frac(nf) if nf is not None else "none",
                                   "scheme": scheme, "attacker": attacker, **v})
            point_results[(scheme, attacker)] = (r, cls)
        rows += table_rows(plan.system, {"N": N, "nu_f": nf, "seed": plan.seed(N, nf)}, closed,
                           point_results)
    summary = {}
    for scheme in plan.schemes:
        mine = [r for r in rows if r["scheme"] == scheme]
        bounded = [r for r in mine if r["nu_d_sufficient"] is not None]
        summary[scheme] = {
            "theorem": mine[0]["theorem"] if mine else None, "entries": len(mine),
            "with_bound": len(bounded),
            "empirical_minus_sufficient": _stats([r["empirical_minus_sufficient"] for r in mine]),
            "bound_inside_bracket": sum(1 for r in bounded if r["empirical_lo"] is not None
                                        and r["empirical_hi"] is not None
                                        and r["empirical_lo"] < r["nu_d_sufficient"] <= r["empirical_hi"]),
            "empirical_below_bound": sum(1 for r in bounded if r["empirical_hi"] is not None
                                         and r["empirical_hi"] <= r["nu_d_sufficient"]),
            "failures_below_bound": sum(r["failures_below_bound"] for r in mine),
            "violations": sum(r["violations"] for r in mine),
            "bound_breaches": sum(r["bound_breaches"] for r in mine),
            "non_monotone": sum(1 for r in mine if not r["monotone"]),
        }
    return rows, {"schemes": summary, "violations": violations}
