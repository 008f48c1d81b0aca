"""Property checks of the paper's lemmas: plain functions that return violations.

Layer: ``properties`` (top).  Imports numpy and :mod:`verify` (exact side:
:class:`verify.dos.models.DosConstraints`, :class:`verify.dos.models.Violation`); the
simulation records come from :mod:`model.control.simulate` but any object or mapping
with the same fields works, and nothing from :mod:`model` is imported at module
level.

Every check returns a list of :class:`~verify.dos.models.Violation` (empty = the
property holds) naming the property by its label in the paper, the time step
and the numbers, so it can be used from any pytest test.  A check takes the
record and what the coders were built from -- the coder configuration
(:class:`model.control.coders.CoderConfig`, from :func:`model.control.coders.make_coders`) or
its zoom-in rule (:class:`model.control.coders.ZoomInConstants`) -- and derives
everything else (``θ_a, θ_0, θ``, ``M_0, ρ, Δ``, ``||R||``, ``C``,
``||CR^-1||``, ``N``, whether the scheme is an origin scheme)::

    cfg = make_coders(design, "estimate-contractive", 71, zoom_out=False)
    r = simulate(cfg, x0, sigma=sigma, steps=80)
    assert check_lemma_invariants(r, cfg, duration=(2, "1/10")) == []

Two kinds of check:

*Float checks on simulation records* (the paper computes these with reals).  A
record is a :class:`model.control.simulate.SimulationResult`, a
:class:`model.control.simulate.BatchResult` (every trajectory is checked; the values
name the trajectory) or a mapping with the keys ``sigma`` (1 = received),
``E_R``, ``e_R_norm`` and optionally ``stage``/``zoom_in``, ``x``, ``q``,
``T1``, ``E_T1``, ``final_E_R``.

**Tolerance.**  An inequality ``lhs <= rhs`` is reported as violated only when
``lhs > rhs (1 + rtol)`` with ``rtol = 1e-9`` by default (:data:`RTOL`; ``rtol=0`` compares
exactly), and an identity ``lhs = rhs`` when ``|lhs - rhs| > rtol |rhs|``; when the record
holds ``x`` and ``xhat`` and the norm ``||M||`` of the matrix involved is known, the right
side also gets ``4 (n + 2) u ||M|| (|x_k| + |x̂_k|)``.  Why these suffice and still catch
broken coders: :doc:`/explanation/zoom-out` (section "How the property checks compare floats").

*Exact checks* (verdicts, ranks, time bounds): no tolerance at all.

See Also
--------
check_error_bound : ``lem:ERk_bound``, ``|e_{R,k}| <= E_{R,k}`` (origin schemes: ``thm:state_conv_origin``).
check_dos_error_growth : ``lem:Ek_design_DoS``, the error grows by at most ``θ_a`` per DoS step.
check_update_rule : ``eq:E_diff_equation`` (and its three variants).
check_representation : ``lem:E_representation`` (``eq:Ek_def_naive``).
check_geometric_decay : ``lem:ERk_conv`` (``eq:ERk_conv``), ``Ω``, ``γ`` of its proof.
check_quantizer_bound : ``eq:qe_y``.
check_zoom_out_bound : ``eq:Ek1_eta_bound``.
check_time_bound : ``thm:DoS_frequency_duration``, ``thm:DoS_duration``, never below the exact worst case.
check_decision : the ``dosbench decide`` verdict against the independent certificate checks.
check_cyclotomic_rank : a modular rank certificate against exact elimination.
check_evans_isaacs : ``thm:evans`` (Evans and Isaacs, Theorem 6).

References
----------
``lem:E_representation``, ``lem:ERk_bound``, ``lem:ERk_conv``, ``eq:qe_y``,
``eq:E_diff_equation``, ``eq:Ek1_eta_bound``, ``thm:state_conv_origin``,
``thm:DoS_frequency_duration``, ``thm:DoS_duration``, ``thm:evans``.

Examples
--------
>>> record = {"sigma": [1, 0, 1], "E_R": [1.0, 0.5, 1.0], "e_R_norm": [0.9, 0.6, 0.1]}
>>> check_error_bound(record)
[Violation(name='eq:eRk<ERk', step=1, values={'e_R_norm': 0.6, 'E_R': 0.5})]
>>> import numpy as np
>>> from model.control.coders import ZoomInConstants
>>> g = ZoomInConstants("estimate-general", theta_a=2.0, M0=1.5, rho=0.5, Delta=0.25,
...                     CR_inv_norm=1.0, R=np.eye(1))
>>> g.rates
(2.0, 1.0, 0.75)
>>> check_update_rule({"sigma": [1, 0, 1], "E_R": [1.0, 1.0, 2.0], "e_R_norm": [0, 0, 0]}, g)
[]
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence

import numpy as np

from verify.dos.models import DosConstraints, Violation
from verify.exact.numbers import check_tolerance
from verify.runtime.errors import BudgetExhausted, InvalidArgument

__all__ = [
    "RTOL",
    "Trajectory",
    "trajectories",
    "check_error_bound",
    "check_dos_error_growth",
    "check_update_rule",
    "check_representation",
    "convergence_constants",
    "check_geometric_decay",
    "check_quantizer_bound",
    "check_zoom_out_bound",
    "check_time_bound",
    "check_decision",
    "check_cyclotomic_rank",
    "check_evans_isaacs",
    "check_lemma_invariants",
]

#: Default relative tolerance of the float checks (justified in the module docstring).
RTOL = 1e-9


# --------------------------------------------------------------------------- constants

def _rule(constants: Any) -> Any:
    """The zoom-in rule (:class:`model.control.coders.ZoomInConstants`) of a coder configuration, or
    the rule itself; anything with ``theta_a``, ``theta_0``, ``theta``, ``M0``, ``rho``,
    ``Delta`` works."""
    rule = getattr(constants, "constants", constants)
    if not all(hasattr(rule, a) for a in ("theta_a", "theta_0", "theta")):
        raise InvalidArgument(f"expected a model.control.coders.CoderConfig or ZoomInConstants, got "
                              f"{type(constants).__name__}")
    return rule


def _R_norm(constants: Any) -> float | None:
    return None if constants is None else getattr(_rule(constants), "R_norm", None)


# --------------------------------------------------------------------------- records

@dataclass(frozen=True)
class Trajectory:
    """One trajectory of a record, as plain numpy arrays (see :func:`trajectories`).

    Attributes
    ----------
    index : int or None
        The trajectory's index in a batch (``None`` for a single run).
    sigma : numpy.ndarray
        The DoS pattern, ``1`` = received.
    E_R, e_R_norm : numpy.ndarray
        The bound ``E_{R,k}`` and the norm ``|e_{R,k}|_inf`` it bounds.
    zoom_in : numpy.ndarray of bool
        The steps in the zoom-in stage.
    T1 : int or None
        The first zoom-in step (``None``: never left zoom-out).
    E_T1, final_E_R : float or None
        The zoom-out bound at ``T_1`` and the last ``E_{R,k}``.
    x, q, xhat : numpy.ndarray or None
        The states, the decoded outputs and the estimates, when recorded.

    See Also
    --------
    trajectories : splits a record into them.
    """

    index: int | None
    sigma: np.ndarray
    E_R: np.ndarray
    e_R_norm: np.ndarray
    zoom_in: np.ndarray
    T1: int | None
    E_T1: float | None
    final_E_R: float | None
    x: np.ndarray | None
    q: np.ndarray | None
    xhat: np.ndarray | None = None

    def tag(self, values: dict) -> dict:
        return values if self.index is None else {"trajectory": self.index, **values}


def _get(record: Any, key: str, default: Any = None) -> Any:
    if isinstance(record, dict):
        return record.get(key, default)
    return getattr(record, key, default)


def _opt_int(v: Any) -> int | None:
    if v is None:
        return None
    v = int(v)
    return None if v < 0 else v


def _opt_float(v: Any) -> float | None:
    if v is None:
        return None
    v = float(v)
    return None if math.isnan(v) else v


def trajectories(record: Any) -> list[Trajectory]:
    """Split a record (single run, batch, or mapping) into :class:`Trajectory` objects.

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.

    Returns
    -------
    list of Trajectory
        One per trajectory of the record (one for a single run).

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        A required field (``sigma``, ``E_R``, ``e_R_norm``) is missing or the shapes differ.

    See Also
    --------
    Trajectory : the fields of each.
    check_lemma_invariants : the checks that read trajectories.

    Examples
    --------
    >>> [t.index for t in trajectories({"sigma": [1], "E_R": [1.0], "e_R_norm": [0.5]})]
    [None]
    """
    for key in ("sigma", "E_R", "e_R_norm"):
        if _get(record, key) is None:
            raise InvalidArgument(f"record has no field {key!r} (need sigma, E_R, e_R_norm)")
    sigma = np.atleast_1d(np.asarray(_get(record, "sigma"), dtype=np.int64))
    E_R = np.atleast_1d(np.asarray(_get(record, "E_R"), dtype=float))
    eR = np.atleast_1d(np.asarray(_get(record, "e_R_norm"), dtype=float))
    if sigma.shape != E_R.shape or sigma.shape != eR.shape:
        raise InvalidArgument(f"record shapes differ: sigma {sigma.shape}, E_R {E_R.shape}, "
                              f"e_R_norm {eR.shape}")
    batch = sigma.ndim == 2
    zoom = _get(record, "zoom_in")
    stage = _get(record, "stage")
    if zoom is None and stage is not None:
        zoom = np.asarray([s == "zoom-in" for s in stage])
    if zoom is None:
        zoom = np.isfinite(E_R)
    zoom = np.asarray(zoom, dtype=bool)
    x, q, xhat = _get(record, "x"), _get(record, "q"), _get(record, "xhat")
    T1, E_T1, final = _get(record, "T1"), _get(record, "E_T1"), _get(record, "final_E_R")
    if not batch:
        return [Trajectory(None, sigma, E_R, eR, zoom, _opt_int(T1), _opt_float(E_T1),
                           _opt_float(final), None if x is None else np.asarray(x, dtype=float),
                           None if q is None else np.asarray(q, dtype=float),
                           None if xhat is None else np.asarray(xhat, dtype=float))]
    out = []
    for i in range(sigma.shape[0]):
        pick = (lambda v: None if v is None else np.asarray(v)[i])
        out.append(Trajectory(i, sigma[i], E_R[i], eR[i], zoom[i], _opt_int(pick(T1)),
                              _opt_float(pick(E_T1)), _opt_float(pick(final)),
                              None if x is None else np.asarray(x[i], dtype=float),
                              None if q is None else np.asarray(q[i], dtype=float),
                              None if xhat is None else np.asarray(xhat[i], dtype=float)))
    return out


def _zoom_start(t: Trajectory) -> int | None:
    """First zoom-in step (``T_1``; ``0`` for zoom-in-only runs)."""
    idx = np.flatnonzero(t.zoom_in & np.isfinite(t.E_R))
    return int(idx[0]) if idx.size else None


_EPS = float(np.finfo(float).eps)


def _state_slack(t: Trajectory, k: int, norm: float | None) -> float:
    """Absolute float slack ``4 (n + 2) u norm (|x_k| + |x̂_k|)`` of a quantity computed as
    a matrix of inf-norm ``norm`` times ``x_k`` and ``x̂_k`` (module docstring); 0 when
    the record has no states or ``norm`` is not given."""
    if norm is None or t.x is None:
        return 0.0
    scale = float(np.max(np.abs(t.x[k])))
    if t.xhat is not None:
        scale += float(np.max(np.abs(t.xhat[k])))
    if not math.isfinite(scale):
        return 0.0
    return 4 * (t.x.shape[-1] + 2) * _EPS * float(norm) * scale


def _state_slacks(t: Trajectory, norm: float | None):
    """:func:`_state_slack` for every step at once (an array, or 0.0)."""
    if norm is None or t.x is None:
        return 0.0
    with np.errstate(invalid="ignore"):
        scale = np.max(np.abs(t.x), axis=-1)
        if t.xhat is not None:
            scale = scale + np.max(np.abs(t.xhat), axis=-1)
    scale = np.where(np.isfinite(scale), scale, 0.0)
    return 4 * (t.x.shape[-1] + 2) * _EPS * float(norm) * scale


def _slack(rtol: Any) -> float:
    """The ``rtol`` of a check, refused when negative or no finite number (the one check of a
    tolerance, :func:`verify.exact.numbers.check_tolerance`): a negative slack reports
    violations of a correct record, NaN makes every comparison fail."""
    return float(check_tolerance(rtol, "rtol"))


def _exceeds(lhs: float, rhs: float, rtol: float) -> bool:
    return not lhs <= rhs * (1 + rtol) if rhs >= 0 else not lhs <= rhs * (1 - rtol)


def _differs(lhs: float, rhs: float, rtol: float) -> bool:
    return not abs(lhs - rhs) <= rtol * abs(rhs)


def _bounds(t: Trajectory) -> np.ndarray:
    """``E_{R,k}`` for ``k = 0..steps`` (the last one is ``final_E_R`` when known)."""
    tail = np.nan if t.final_E_R is None else t.final_E_R
    return np.concatenate([t.E_R, [tail]])


def _zoom_in_runs(record: Any):
    """``(trajectory, T_1, E_{R,0..steps})`` for each trajectory that reached zoom-in."""
    for t in trajectories(record):
        start = _zoom_start(t)
        if start is not None:
            yield t, start, _bounds(t)


# --------------------------------------------------------------------------- lemma checks

def check_error_bound(record: Any, coders: Any = None, *, rtol: float = RTOL) -> list[Violation]:
    """``lem:ERk_bound`` (``eq:eRk<ERk``): ``|e_{R,k}|_inf <= E_{R,k}`` at every zoom-in step.

    For an origin-scheme run (``e_R_norm`` is ``|R_cl z_k|``) this is the bound
    ``|z_{R,k}|_inf <= E^z_{R,k}`` of ``thm:state_conv_origin``, and the violation is
    labelled so.  A non-finite value in zoom-in (a diverged run) is a violation too.

    Parameters
    ----------
    record
        See the module docstring.
    coders : CoderConfig or ZoomInConstants, optional
        The coders of the run: with a record holding ``x`` and ``xhat`` their ``||R||``
        adds the absolute float slack of computing ``R (x_k - x̂_k)`` (module
        docstring), and an origin scheme names the bound ``thm:state_conv_origin``.
    rtol : float, default RTOL
        Relative tolerance (module docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape.
    verify.runtime.errors.InputError
        ``rtol`` negative or no finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.
    check_dos_error_growth : the growth of the error under DoS.

    References
    ----------
    ``lem:ERk_bound``, ``eq:eRk<ERk``, ``thm:state_conv_origin``.

    Examples
    --------
    >>> check_error_bound({"sigma": [1, 0, 1], "E_R": [1.0, 0.5, 1.0], "e_R_norm": [0.9, 0.6, 0.1]})
    [Violation(name='eq:eRk<ERk', step=1, values={'e_R_norm': 0.6, 'E_R': 0.5})]
    """
    rtol = _slack(rtol)
    R_norm = _R_norm(coders)
    origin = coders is not None and getattr(_rule(coders), "origin", False)
    name = "thm:state_conv_origin" if origin else "eq:eRk<ERk"
    out = []
    for t in trajectories(record):
        idx = np.flatnonzero(t.zoom_in)
        if not idx.size:
            continue
        e, E = t.e_R_norm[idx], t.E_R[idx]
        slack = _state_slacks(t, R_norm)
        slack = 0.0 if np.isscalar(slack) else slack[idx]
        with np.errstate(invalid="ignore"):
            bad = ~(np.isfinite(e) & np.isfinite(E)) | ~(e - slack <= E * (1 + rtol))
        if bad.any():
            k = int(idx[np.argmax(bad)])
            out.append(Violation(name, k, t.tag({"e_R_norm": float(t.e_R_norm[k]),
                                                 "E_R": float(t.E_R[k])})))
    return out


def check_dos_error_growth(record: Any, constants: Any, *, rtol: float = RTOL) -> list[Violation]:
    """``lem:Ek_design_DoS`` (``eq:error_dynamics_DoS``): under DoS the error grows by at most ``θ_a``.

    With ``L_k = 0`` the error obeys ``e_{R,k+1} = R A R^{-1} e_{R,k}``, so
    ``|e_{R,k+1}|_inf <= θ_a |e_{R,k}|_inf`` at every zoom-in step ``k`` with DoS (for the
    origin schemes ``z_{R,k+1} = R_cl A_op R_cl^{-1} z_{R,k}`` and ``φ_a``).  Float slack:
    ``rtol (θ_a |e_{R,k}| + E_{R,k+1})``, i.e. rounding relative to the error and to its
    bound (module docstring), plus the state slack of :func:`check_error_bound` with the
    coders' ``||R||``.  ``constants``: the :class:`~model.control.coders.CoderConfig` or its
    :class:`~model.control.coders.ZoomInConstants`.

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.
    constants : model.control.coders.CoderConfig or model.control.coders.ZoomInConstants
        The coders the run implements (:func:`model.control.coders.make_coders`), or their
        zoom-in rule: ``θ_a``, ``θ_0``, ``θ`` (``M_0``, ``ρ``, ``Δ``) and the scheme.
    rtol : float, keyword-only, default RTOL (1e-9)
        Relative float slack of the comparison (``0``: exact comparison; see the module
        docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape, or
        ``constants`` is neither a ``CoderConfig`` nor a ``ZoomInConstants``.
    verify.runtime.errors.InputError
        ``rtol`` negative or no finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.

    References
    ----------
    ``lem:Ek_design_DoS``, ``eq:error_dynamics_DoS``, ``eq:L_def``.

    Examples
    --------
    >>> import numpy as np
    >>> from model.control.coders import ZoomInConstants
    >>> g = ZoomInConstants("estimate-general", theta_a=2.0, M0=1.5, rho=0.5, Delta=0.25,
    ...                     CR_inv_norm=1.0, R=np.eye(1))
    >>> g.rates                                   # theta_a, theta_0, theta
    (2.0, 1.0, 0.75)
    >>> record = {"sigma": [1, 0, 1, 1], "E_R": [1.0, 1.0, 2.0, 2.0],
    ...           "e_R_norm": [0.5, 0.5, 1.0, 0.25]}
    >>> check_dos_error_growth(record, g)
    []
    >>> check_dos_error_growth(dict(record, e_R_norm=[0.5, 0.5, 1.5, 0.25]), g)
    [Violation(name='eq:error_dynamics_DoS', step=2, values={'e_R_norm': 1.5, 'bound': 1.0, 'previous': 0.5})]
    """
    rtol = _slack(rtol)
    theta_a, R_norm = _rule(constants).theta_a, _R_norm(constants)
    out = []
    for t in trajectories(record):
        for k in range(len(t.sigma) - 1):
            if t.sigma[k] or not (t.zoom_in[k] and t.zoom_in[k + 1]):
                continue
            e0, e1, E1 = float(t.e_R_norm[k]), float(t.e_R_norm[k + 1]), float(t.E_R[k + 1])
            if not all(math.isfinite(v) for v in (e0, e1, E1)):
                continue
            bound = theta_a * e0
            slack = rtol * (bound + E1) + _state_slack(t, k + 1, R_norm) \
                + theta_a * _state_slack(t, k, R_norm)
            if e1 > bound + slack:
                out.append(Violation("eq:error_dynamics_DoS", k + 1, t.tag(
                    {"e_R_norm": e1, "bound": bound, "previous": e0})))
                break
    return out


def check_update_rule(record: Any, constants: Any, *, rtol: float = RTOL) -> list[Violation]:
    """``eq:E_diff_equation``: each zoom-in step multiplies ``E_{R,k}`` by ``θ_a``, ``θ_0`` or ``θ``.

    ``θ_a`` under DoS at ``k``; ``θ_0`` when ``k`` is the first zoom-in step or DoS
    occurred at ``k - 1``; ``θ`` otherwise.  Also the ``eq:E_diff_equation_coro``,
    ``eq:E_diff_equation_origin``, ``eq:E_diff_equation_coro_origin`` variants, with
    their constants.

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.
    constants : model.control.coders.CoderConfig or model.control.coders.ZoomInConstants
        The coders the run implements (:func:`model.control.coders.make_coders`), or their
        zoom-in rule: ``θ_a``, ``θ_0``, ``θ`` (``M_0``, ``ρ``, ``Δ``) and the scheme.
    rtol : float, keyword-only, default RTOL (1e-9)
        Relative float slack of the comparison (``0``: exact comparison; see the module
        docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape, or
        ``constants`` is neither a ``CoderConfig`` nor a ``ZoomInConstants``.
    verify.runtime.errors.InputError
        ``rtol`` negative or no finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.
    check_representation : the closed form of the same recursion.

    References
    ----------
    ``eq:E_diff_equation``, ``lem:Ek_design_DoS`` (``eq:E_update_with_attack``),
    ``lem:E_representation`` (``eq:E_update_without_attack``).

    Examples
    --------
    >>> import numpy as np
    >>> from model.control.coders import ZoomInConstants
    >>> g = ZoomInConstants("estimate-general", theta_a=2.0, M0=1.5, rho=0.5, Delta=0.25,
    ...                     CR_inv_norm=1.0, R=np.eye(1))
    >>> g.rates                                   # theta_a, theta_0, theta
    (2.0, 1.0, 0.75)
    >>> record = {"sigma": [1, 0, 1, 1], "E_R": [1.0, 1.0, 2.0, 2.0],
    ...           "e_R_norm": [0.5, 0.5, 1.0, 0.25]}
    >>> check_update_rule(record, g)
    []
    >>> check_update_rule(dict(record, E_R=[1.0, 1.0, 2.0, 1.5]), g)
    [Violation(name='eq:E_diff_equation', step=3, values={'E_R': 1.5, 'expected': 2.0, 'rule': 'theta_0'})]
    """
    rtol = _slack(rtol)
    out = []
    g = _rule(constants)
    for t, start, E in _zoom_in_runs(record):
        for k in range(start, len(t.sigma)):
            if not t.zoom_in[k] or not math.isfinite(E[k + 1]):
                break
            first = k == start or not t.sigma[k - 1]
            factor, which = ((g.theta_a, "theta_a") if not t.sigma[k] else
                             (g.theta_0, "theta_0") if first else (g.theta, "theta"))
            if _differs(float(E[k + 1]), float(E[k]) * factor, rtol):
                out.append(Violation("eq:E_diff_equation", k + 1, t.tag(
                    {"E_R": float(E[k + 1]), "expected": float(E[k]) * factor, "rule": which})))
                break
    return out


def check_representation(record: Any, constants: Any, *, rtol: float = RTOL) -> list[Violation]:
    """``lem:E_representation`` (``eq:Ek_def_naive``) on every DoS-free stretch.

    For each ``k`` that starts a stretch (first zoom-in step or DoS at ``k - 1``,
    no DoS at ``k``) and every ``ℓ >= 1`` with no DoS on ``[k, k + ℓ)``:
    ``E_{R,k+ℓ} = M_0 ρ^ℓ E_{R,k} + Δ Σ_{j<ℓ} ρ^{ℓ-j-1} E_{R,k+j}``
    (an identity; compared with relative tolerance ``rtol``).

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.
    constants : model.control.coders.CoderConfig or model.control.coders.ZoomInConstants
        The coders the run implements (:func:`model.control.coders.make_coders`), or their
        zoom-in rule: ``θ_a``, ``θ_0``, ``θ`` (``M_0``, ``ρ``, ``Δ``) and the scheme.
    rtol : float, keyword-only, default RTOL (1e-9)
        Relative float slack of the comparison (``0``: exact comparison; see the module
        docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape, or
        ``constants`` is neither a ``CoderConfig`` nor a ``ZoomInConstants``.
    verify.runtime.errors.InputError
        ``rtol`` negative or no finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.

    References
    ----------
    ``lem:E_representation``, ``eq:E_update_without_attack``, ``eq:Ek_def_naive``.

    Examples
    --------
    >>> import numpy as np
    >>> from model.control.coders import ZoomInConstants
    >>> g = ZoomInConstants("estimate-general", theta_a=2.0, M0=1.5, rho=0.5, Delta=0.25,
    ...                     CR_inv_norm=1.0, R=np.eye(1))
    >>> g.rates                                   # theta_a, theta_0, theta
    (2.0, 1.0, 0.75)
    >>> record = {"sigma": [1, 0, 1, 1], "E_R": [1.0, 1.0, 2.0, 2.0],
    ...           "e_R_norm": [0.5, 0.5, 1.0, 0.25]}
    >>> check_representation(record, g)
    []
    >>> check_representation(dict(record, E_R=[1.0, 1.0, 2.0, 1.5]), g)
    [Violation(name='eq:Ek_def_naive', step=3, values={'stretch_start': 2, 'ell': 1, 'E_R': 1.5, 'representation': 2.0})]
    """
    rtol = _slack(rtol)
    out = []
    g = _rule(constants)
    for t, start, E in _zoom_in_runs(record):
        steps = len(t.sigma)
        found = False
        for k in range(start, steps):
            if found or not t.zoom_in[k]:
                break
            if not t.sigma[k] or not (k == start or not t.sigma[k - 1]):
                continue
            ell = 1
            while k + ell <= steps and t.sigma[k + ell - 1] and math.isfinite(E[k + ell]):
                rhs = g.M0 * g.rho ** ell * E[k] + g.Delta * sum(
                    g.rho ** (ell - j - 1) * E[k + j] for j in range(ell))
                if _differs(float(E[k + ell]), float(rhs), rtol):
                    out.append(Violation("eq:Ek_def_naive", k + ell, t.tag(
                        {"stretch_start": k, "ell": ell, "E_R": float(E[k + ell]),
                         "representation": float(rhs)})))
                    found = True
                    break
                ell += 1
    return out


def convergence_constants(constants: Any, duration: Any,
                          frequency: Any = None) -> tuple[float, float]:
    """``(Ω, γ)`` of the proof of ``lem:ERk_conv``.

    ``Ω = θ_0^{Π_f+1} θ_a^{Π_d} / θ^{Π_f+Π_d+1}`` and
    ``γ = θ (θ_0/θ)^{ν_f} (θ_a/θ)^{ν_d}``, from ``E_{R,k} = θ^k (θ_0/θ)^{b} (θ_a/θ)^{d} E_{R,0}``
    with ``d = Φ_d(k)`` attacked steps and ``b <= Φ_f(k) + 1`` first steps (``eq:ET``).
    The proof needs ``θ_0 >= θ`` and ``θ_a >= θ``; when a ratio is below 1 the factor
    is at most 1 anyway, so the ratio is replaced by 1 (the bound stays valid).
    Without a frequency constraint ``Φ_f(k) <= Φ_d(k)`` (every interval has an attacked
    step), so ``(Π_f, ν_f) = (Π_d, ν_d)`` is used.  ``γ < 1`` is exactly
    ``eq:DoS_cond``; the inequality ``E_{R,k} <= Ω E_{R,0} γ^k`` holds either way.

    Parameters
    ----------
    constants : model.control.coders.CoderConfig or model.control.coders.ZoomInConstants
        The coders the run implements (:func:`model.control.coders.make_coders`), or their
        zoom-in rule: ``θ_a``, ``θ_0``, ``θ`` (``M_0``, ``ρ``, ``Δ``) and the scheme.
    duration : (Pi_d, nu_d)
        ``assump:duration`` (exact numbers such as ``"1/10"``).
    frequency : (Pi_f, nu_f), optional
        ``assump:freq``; default ``(Π_d, ν_d)``.

    Returns
    -------
    (float, float)
        ``(Ω, γ)``; ``γ < 1`` exactly when ``eq:DoS_cond`` holds.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``constants`` of the wrong kind, or no ``duration``.
    verify.runtime.errors.InputError
        A DoS bound out of range.

    See Also
    --------
    check_geometric_decay : checks a record against ``E_{R,0} Ω γ^k``.
    model.thresholds : the paper's sufficient conditions (``eq:DoS_cond``) for a plant.

    References
    ----------
    ``lem:ERk_conv`` (its proof), ``eq:ET``, ``eq:DoS_cond``.

    Examples
    --------
    >>> import numpy as np
    >>> from model.control.coders import ZoomInConstants
    >>> g = ZoomInConstants("estimate-general", theta_a=2.0, M0=1.0, rho=0.5, Delta=0.0,
    ...                     CR_inv_norm=1.0, R=np.eye(1))
    >>> convergence_constants(g, (0, "1/4"))     # θ = θ_0 = 1/2: γ = 4^(1/4) / 2
    (1.0, 0.7071067811865476)
    """
    if duration is None:
        raise InvalidArgument("convergence_constants needs the duration bound (Pi_d, nu_d)")
    c = DosConstraints(duration=duration, frequency=frequency)
    d = tuple(map(float, c.duration))
    f = d if c.frequency is None else tuple(map(float, c.frequency))
    g = _rule(constants)
    th, th0, tha = g.theta, g.theta_0, g.theta_a
    r0, ra = max(th0 / th, 1.0), max(tha / th, 1.0)
    omega = r0 ** (f[0] + 1) * ra ** d[0]
    gamma = th * r0 ** f[1] * ra ** d[1]
    return omega, gamma


def check_geometric_decay(record: Any, constants: Any, *, duration: Any,
                          frequency: Any = None, rtol: float = RTOL) -> list[Violation]:
    """``lem:ERk_conv`` (``eq:ERk_conv``): ``E_{R,k} <= Ω E_{R,0} γ^k`` with the proof's ``Ω, γ``.

    Time is counted from the first zoom-in step ``T_1`` (``0`` without zoom-out);
    as the paper notes after ``eq:y_bound_zo``, the shifted pattern satisfies the
    constraints with ``Π_d + ν_d T_1`` and ``Π_f + ν_f T_1``.  The pattern itself is
    checked exactly first: an inadmissible pattern is reported as a violation of
    ``assump:duration`` / ``assump:freq`` (the lemma's hypothesis), not of the lemma.

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.
    constants : model.control.coders.CoderConfig or model.control.coders.ZoomInConstants
        The coders the run implements (:func:`model.control.coders.make_coders`), or their
        zoom-in rule: ``θ_a``, ``θ_0``, ``θ`` (``M_0``, ``ρ``, ``Δ``) and the scheme.
    duration : (Pi_d, nu_d), keyword-only
        ``assump:duration``, the bound the attacker obeyed (exact numbers such as ``"1/10"``).
    frequency : (Pi_f, nu_f), keyword-only, optional
        ``assump:freq``; without it ``(Π_f, ν_f) = (Π_d, ν_d)``.
    rtol : float, keyword-only, default RTOL (1e-9)
        Relative float slack of the comparison (``0``: exact comparison; see the module
        docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape, or
        ``constants`` is neither a ``CoderConfig`` nor a ``ZoomInConstants``.
    verify.runtime.errors.InputError
        A DoS bound out of range (``ν_d`` outside ``[0, 1]``, ...); ``rtol`` negative or no
        finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    model.simulate : the simulation whose record these check.
    convergence_constants : the ``Ω``, ``γ`` it compares with.

    References
    ----------
    ``lem:ERk_conv``, ``eq:ERk_conv``, ``eq:ET``, ``eq:dp_bound``.

    Examples
    --------
    >>> import numpy as np
    >>> from model.control.coders import ZoomInConstants
    >>> g = ZoomInConstants("estimate-general", theta_a=2.0, M0=1.5, rho=0.5, Delta=0.25,
    ...                     CR_inv_norm=1.0, R=np.eye(1))
    >>> g.rates                                   # theta_a, theta_0, theta
    (2.0, 1.0, 0.75)
    >>> record = {"sigma": [1, 0, 1, 1], "E_R": [1.0, 1.0, 2.0, 2.0],
    ...           "e_R_norm": [0.5, 0.5, 1.0, 0.25]}
    >>> check_geometric_decay(record, g, duration=(1, "1/2"))
    []
    >>> check_geometric_decay(record, g, duration=(0, "1/4"))   # not the lemma's hypothesis
    [Violation(name='assump:duration', step=2, values={'count': 1, 'bound': '1/2', 'note': 'hypothesis of lem:ERk_conv'})]
    """
    rtol = _slack(rtol)
    c = DosConstraints(duration=duration, frequency=frequency)
    out = []
    for t in trajectories(record):
        v = c.first_violation(t.sigma)
        if v is not None:
            out.append(Violation(v.name, v.step, t.tag(dict(v.values, note="hypothesis of lem:ERk_conv"))))
            continue
        start = _zoom_start(t)
        if start is None:
            continue
        Pi_d, nu_d = c.duration
        shifted_d = (Pi_d + nu_d * start, nu_d)
        shifted_f = None if c.frequency is None else (c.frequency[0] + c.frequency[1] * start,
                                                      c.frequency[1])
        omega, gamma = convergence_constants(constants, shifted_d, shifted_f)
        E = _bounds(t)[start:]
        finite = np.isfinite(E)
        stop = int(np.argmin(finite)) if not finite.all() else len(E)
        bounds = omega * float(E[0]) * gamma ** np.arange(stop)
        with np.errstate(invalid="ignore"):
            bad = ~(E[:stop] <= bounds * (1 + rtol))
        if bad.any():
            j = int(np.argmax(bad))
            out.append(Violation("eq:ERk_conv", start + j, t.tag(
                {"E_R": float(E[j]), "bound": float(bounds[j]), "Omega": omega, "gamma": gamma})))
        elif stop < len(E) and start + stop < len(t.sigma) and t.zoom_in[start + stop]:
            out.append(Violation("eq:ERk_conv", start + stop, t.tag({"E_R": float(E[stop])})))
    return out


def check_quantizer_bound(record: Any, coders: Any, *, rtol: float = RTOL) -> list[Violation]:
    """``eq:qe_y``: ``|y_k - q_k|_inf <= ||C R^{-1}||_inf E_{R,k} / N`` at received zoom-in steps.

    ``y_k = C x_k`` from the recorded state; ``q_k`` is the decoded value; ``C``, ``N``
    and ``||C R^{-1}||`` (``||C_cl R_cl^{-1}||`` for the origin schemes) come from the
    coder configuration ``coders`` (:class:`model.control.coders.CoderConfig`).  Besides ``rtol``
    the comparison allows the absolute float error of ``y_k - q_k`` (both are computed
    from ``x_k``, ``x̂_k`` through ``C``): ``4 (n + 2) u ||C|| (|x_k| + |x̂_k|)``.  Measured
    need: on ``x+ = 2x + u`` the bound ``E_{R,k}/N`` falls to ``1e-31`` while
    ``|x_k| = 3.5e-16``, whose ulp is ``8e-32``.

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.
    coders : model.control.coders.CoderConfig
        The coders the run implements (:func:`model.control.coders.make_coders`): ``C``,
        ``N`` and ``||C R^{-1}||`` come from it.
    rtol : float, keyword-only, default RTOL (1e-9)
        Relative float slack of the comparison (``0``: exact comparison; see the module
        docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``coders`` is not a ``CoderConfig``, or the record has no ``x`` and ``q``.
    verify.runtime.errors.InputError
        ``rtol`` negative or no finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.

    References
    ----------
    ``eq:quantization``, ``eq:qe_y``.

    Examples
    --------
    A zoom-in-only run of the Section V coders (the record holds ``x`` and ``q``):

    >>> import verify.systems.files, model.control.plant, model.control.coders, model.control.simulate
    >>> design = model.control.plant.design_gains(verify.systems.files.load_system("batch_reactor"))
    >>> cfg = model.control.coders.make_coders(design, "estimate-contractive", 71, zoom_out=False)
    >>> r = model.control.simulate.simulate(cfg, [0.01, 0, 0, 0], sigma="1101100111", steps=10)
    >>> check_quantizer_bound(r, cfg)
    []
    """
    rtol = _slack(rtol)
    if not all(hasattr(coders, a) for a in ("design", "N", "constants")):
        raise InvalidArgument(f"check_quantizer_bound needs the coder configuration "
                              f"(model.control.coders.CoderConfig), got {type(coders).__name__}")
    C = np.atleast_2d(np.asarray(coders.design.C, dtype=float))
    CR_inv_norm, N = coders.constants.CR_inv_norm, coders.N
    out = []
    for t in trajectories(record):
        if t.x is None or t.q is None:
            raise InvalidArgument("check_quantizer_bound needs a record with x and q")
        for k in np.flatnonzero(t.zoom_in & (t.sigma == 1)):
            y = C @ t.x[k]
            err = float(np.max(np.abs(y - t.q[k])))
            bound = CR_inv_norm * float(t.E_R[k]) / N
            slack = _state_slack(t, int(k), float(np.max(np.sum(np.abs(C), axis=1))))
            if not math.isfinite(err) or _exceeds(err - slack, bound, rtol):
                out.append(Violation("eq:qe_y", int(k), t.tag({"quantization_error": err,
                                                               "bound": bound})))
                break
    return out


def check_zoom_out_bound(record: Any, *, rtol: float = RTOL) -> list[Violation]:
    """``eq:Ek1_eta_bound``: the zoom-out state bound holds, ``|x_{T_1}|_inf <= E_{T_1}``.

    Runs that never left zoom-out (or have no zoom-out) have nothing to check.

    Parameters
    ----------
    record : SimulationResult, BatchResult or mapping
        A simulation record (:func:`model.simulate` or :func:`model.control.simulate.simulate`;
        a batch is checked trajectory by trajectory), or a mapping with the keys ``sigma``
        (``1`` = received), ``E_R``, ``e_R_norm`` and optionally ``zoom_in``, ``x``, ``xhat``,
        ``q``, ``T1``, ``E_T1``, ``final_E_R``.
    rtol : float, keyword-only, default RTOL (1e-9)
        Relative float slack of the comparison (``0``: exact comparison; see the module
        docstring).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape.
    verify.runtime.errors.InputError
        ``rtol`` negative or no finite number.

    See Also
    --------
    check_lemma_invariants : every record check that applies, in one call.
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.
    check_time_bound : the time the zoom-out stage may last.

    References
    ----------
    ``eq:x_0_reconstruction_time_varying``, ``eq:Ek1_eta_bound``.

    Examples
    --------
    >>> record = {"sigma": [1, 1], "E_R": [1.0, 1.0], "e_R_norm": [0.5, 0.5],
    ...           "zoom_in": [False, True], "T1": 1, "E_T1": 1.0, "x": [[0.5], [2.0]]}
    >>> check_zoom_out_bound(record)
    [Violation(name='eq:Ek1_eta_bound', step=1, values={'x_norm': 2.0, 'E_T1': 1.0})]
    """
    rtol = _slack(rtol)
    out = []
    for t in trajectories(record):
        if t.T1 is None or t.E_T1 is None or t.x is None or t.T1 >= len(t.sigma) or t.T1 == 0:
            continue
        xn = float(np.max(np.abs(t.x[t.T1])))
        if not math.isfinite(xn) or _exceeds(xn, t.E_T1, rtol):
            out.append(Violation("eq:Ek1_eta_bound", t.T1, t.tag({"x_norm": xn, "E_T1": t.E_T1})))
    return out


# --------------------------------------------------------------------------- exact checks

def check_time_bound(time_bound: int | None, eta: int, duration: Any, frequency: Any = None, *,
                     theorem: str = "thm:DoS_frequency_duration",
                     worst_time_function: Callable | None = None) -> list[Violation]:
    """A claimed time bound (``k_e + 1`` of ``eq:T_cond`` / ``eq:T_cond_duration_only``) is
    never below the exact worst case.

    The worst case is the largest first time by which ``η`` consecutive packets have
    been received, over all patterns with ``Φ_d(k) <= Π_d + ν_d k`` (and
    ``Φ_f(k) <= Π_f + ν_f k``) for every ``k``, computed exactly by
    :func:`verify.dos.consecutive.consecutive_worst_time` (or ``worst_time_function(eta,
    duration, frequency)`` returning an object with ``worst_case_time``,
    ``worst_case_pattern``, ``unresolved_pattern``).  ``time_bound=None`` means
    "the theorem gives no bound" (its condition fails): nothing to check.  The
    violation shows the worst pattern (``1`` = received).

    Parameters
    ----------
    time_bound : int or None
        The claimed bound on the first time ``η`` consecutive packets have been received;
        ``None``: the theorem gives none (nothing to check).
    eta : int
        ``η``, the observability index (``1 <= η <= 10000``).
    duration : (Pi_d, nu_d)
        ``assump:duration`` (exact numbers such as ``"1/10"``).
    frequency : (Pi_f, nu_f), optional
        ``assump:freq``.
    theorem : str, keyword-only, default "thm:DoS_frequency_duration"
        The label the violation is named by.
    worst_time_function : callable, keyword-only, optional
        ``worst_time_function(eta, duration, frequency)`` in the place of the exact search.

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one, named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InputError
        ``eta`` or a DoS bound out of range.
    verify.runtime.errors.BudgetExhausted
        The exact worst-case search ran out of states or time.

    See Also
    --------
    verify.worsttime.explore.worst_case_time : the worst time of the observability question.
    check_zoom_out_bound : the zoom-out state bound a simulated run meets.
    model.thresholds : the paper's bounds ``T̄_1`` for a plant.

    References
    ----------
    ``thm:DoS_frequency_duration`` (``eq:T_cond``, ``eqT_cond``), ``thm:DoS_duration``
    (``eq:T_cond_duration_only``).

    Examples
    --------
    >>> check_time_bound(7, 2, (2, "1/10"), theorem="thm:DoS_duration")
    []
    >>> check_time_bound(5, 2, (2, "1/10"), theorem="thm:DoS_duration")
    [Violation(name='thm:DoS_duration', step=5, values={'time_bound': 5, 'worst_time': 6, 'pattern': '101011'})]
    """
    if time_bound is None:
        return []
    if worst_time_function is None:
        from verify.dos.consecutive import consecutive_worst_time as worst_time_function
    r = worst_time_function(eta, duration, frequency)
    if r.worst_case_time is None:
        return [Violation(theorem, None, {"time_bound": int(time_bound), "worst_time": "infinite",
                                          "pattern": r.unresolved_pattern})]
    if r.worst_case_time > time_bound:
        return [Violation(theorem, r.worst_case_time - 1,
                          {"time_bound": int(time_bound), "worst_time": r.worst_case_time,
                           "pattern": r.worst_case_pattern})]
    return []


def check_decision(A: Any, C: Any, varpi: int, mode: str = "observability", *,
                   decide_function: Callable | None = None) -> list[Violation]:
    """The decision verdict against the independent checks of :mod:`verify.certify.point`.

    *not observable*: the certificate ``σ = prefix·cycle^ω, x0`` must pass
    :func:`verify.certify.certificate.check_certificate`; *observable*: the claim must pass
    :func:`verify.certify.certificate.check_observable_claim` (the layered enumeration of the
    residue sets, exact for every eigenvalue-ratio period).  Only when the time limit of an
    enclosing :func:`verify.runtime.budget.time_limit` passes before that check ends is the
    claim reported as a violation named ``unchecked`` (with the reason): never as passing.
    ``decide_function`` defaults to :func:`verify.decision.decide.decide` (the mutation tests pass
    broken ones).

    Parameters
    ----------
    A, C : matrices
        The plant, exact (anything :func:`verify.exact.matrices.exact_matrix` accepts).
    varpi : int
        ``ϖ``: at most this many consecutive losses.
    mode : {"observability", "reconstructability"}, default "observability"
    decide_function : callable, keyword-only, optional
        Used in the place of :func:`verify.decision.decide.decide` (mutation tests).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the verdict is confirmed; a violation naming the failed check (or
        ``unchecked``, when a time limit cut the check short) otherwise.

    Raises
    ------
    verify.runtime.errors.InputError, verify.runtime.errors.DimensionError
        Bad ``varpi``, ``mode`` or matrices.
    verify.runtime.errors.BudgetExhausted
        The decision ran out of states or time.

    See Also
    --------
    verify.decision.decide.decide : the verdict checked.
    verify.certify.certificate.check_certificate : the check of a *not observable* verdict.
    properties.strategies.cycle_plants : plants with a known answer to run it on.

    References
    ----------
    ``assump:consecutiveDOS``; the theorem on :doc:`/explanation/decision` (section "Theory implemented here").

    Examples
    --------
    >>> check_decision([[0, 1], [0, 0]], [[1, 0]], 1)
    []
    """
    from verify.certify import certificate as certificates

    if decide_function is None:
        from verify.decision.decide import decide as decide_function
    d = decide_function(A, C, varpi, mode)
    if d.observable:
        try:
            problems = certificates.check_observable_claim(A, C, varpi, mode)
        except BudgetExhausted as exc:  # the time limit ran out before the independent check ended
            return [Violation("unchecked", None, {"verdict": d.verdict, "reason": str(exc)})]
        return [Violation("decision", None, {"verdict": d.verdict, "problem": p}) for p in problems]
    cert = d.certificate
    if cert is None:
        return [Violation("decision", None, {"verdict": d.verdict, "problem": "no certificate"})]
    problems = certificates.check_certificate(A, C, varpi, mode, cert.prefix, cert.cycle,
                                              list(cert.x0))
    return [Violation("decision", None, {"verdict": d.verdict, "prefix": cert.prefix,
                                         "cycle": cert.cycle, "problem": p}) for p in problems]


def check_cyclotomic_rank(entries: Sequence[Sequence[Any]], m: int, *,
                          fast: Callable | None = None, exact: Callable | None = None
                          ) -> list[Violation]:
    """The modular fast path of :func:`verify.exact.cyclotomic.cyclotomic_rank` against exact elimination.

    Also checks that the rank modulo every prime ``q ≡ 1 (mod m)`` the fast path may
    use is at most the exact rank (reduction can only lose rank).  ``fast`` and
    ``exact`` default to ``cyclotomic_rank(..., method="auto")`` and
    ``cyclotomic_rank(..., method="exact")``.

    Parameters
    ----------
    entries : sequence of sequences
        The matrix over ``Z[ω_m]``: each entry an integer or the list of integer coefficients
        of a polynomial in ``ω_m``.
    m : int
        The order of the root of unity ``ω_m`` (``>= 1``).
    fast, exact : callable, keyword-only, optional
        The two rank functions compared (defaults in the summary).

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the ranks agree (and every modular rank is at most the exact one).

    Raises
    ------
    verify.runtime.errors.InputError
        ``m < 1``.
    verify.runtime.errors.InvalidArgument
        An entry that is not an integer or a list of integers.

    See Also
    --------
    check_evans_isaacs : ``thm:evans``, a Vandermonde matrix over ``Z[ω_ζ]`` is invertible.
    verify.observability.structure.eigenvalue_structure : where these ranks are used.

    References
    ----------
    ``thm:evans``, ``lem:one_cycle``.

    Examples
    --------
    >>> check_cyclotomic_rank([[1, 0], [0, 1]], 5)
    []
    """
    from verify.exact import cyclotomic as cy

    fast = fast or (lambda e, mm: cy.cyclotomic_rank(e, mm))
    exact = exact or (lambda e, mm: cy.cyclotomic_rank(e, mm, method="exact"))
    r_fast, r_exact = fast(entries, m), exact(entries, m)
    out = []
    if r_fast.rank != r_exact.rank:
        out.append(Violation("cyclotomic_rank", None, {"m": m, "fast_rank": r_fast.rank,
                                                       "method": r_fast.method,
                                                       "exact_rank": r_exact.rank}))
    for q in cy.primes_one_mod(m, 2):
        r_mod = cy.modular_rank(entries, m, q)
        if r_mod > r_exact.rank:
            out.append(Violation("modular_rank", None, {"m": m, "prime": q, "modular_rank": r_mod,
                                                        "exact_rank": r_exact.rank}))
    return out


def _is_prime(p: int) -> bool:
    return p >= 2 and all(p % d for d in range(2, int(math.isqrt(p)) + 1))


def check_evans_isaacs(zeta: int, a: Sequence[int], b: Sequence[int], *,
                       rank_function: Callable | None = None) -> list[Violation]:
    """``thm:evans``: for prime ``ζ`` and ``a``'s, ``b``'s distinct mod ``ζ``, ``[ω_ζ^{a_l b_k}]``
    is invertible.  The rank comes from :func:`verify.exact.cyclotomic.vandermonde_rank`
    (or ``rank_function(zeta, a, b)``).

    Parameters
    ----------
    zeta : int
        A prime ``ζ``.
    a, b : sequence of int
        Residues, distinct mod ``ζ``, of the same length.
    rank_function : callable, keyword-only, optional
        ``rank_function(zeta, a, b)`` in the place of
        :func:`verify.exact.cyclotomic.vandermonde_rank`.

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the matrix has full rank.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        The hypotheses of the theorem fail (``ζ`` not prime, residues repeated,
        ``len(a) != len(b)``): there is nothing to check.

    See Also
    --------
    check_cyclotomic_rank : the modular rank against exact elimination.

    References
    ----------
    ``thm:evans`` (Evans and Isaacs, Theorem 6).

    Examples
    --------
    >>> check_evans_isaacs(7, [0, 1, 3], [0, 2, 5])
    []
    """
    if not _is_prime(int(zeta)):
        raise InvalidArgument(f"thm:evans needs a prime zeta, got {zeta}")
    if len(a) != len(b) or not a:
        raise InvalidArgument(f"thm:evans needs len(a) == len(b) >= 1, got {len(a)} and {len(b)}")
    for name, xs in (("a", a), ("b", b)):
        if len({x % zeta for x in xs}) != len(xs):
            raise InvalidArgument(f"thm:evans needs the {name}'s distinct mod {zeta}, got {list(xs)}")
    if rank_function is None:
        from verify.exact.cyclotomic import vandermonde_rank as rank_function
    r = rank_function(zeta, list(a), list(b))
    if r.rank != len(a):
        return [Violation("thm:evans", None, {"zeta": zeta, "a": list(a), "b": list(b),
                                              "rank": r.rank})]
    return []


# --------------------------------------------------------------------------- all at once

def check_lemma_invariants(record: Any, coders: Any, *, duration: Any = None,
                           frequency: Any = None, rtol: float = RTOL) -> list[Violation]:
    """Every record check that applies, with what it needs derived from the coders.

    ``eq:eRk<ERk`` (or the origin bound of ``thm:state_conv_origin``),
    ``eq:error_dynamics_DoS``, ``eq:E_diff_equation``, ``eq:Ek_def_naive``,
    ``eq:ERk_conv`` (when the hypothesis ``duration`` -- and optionally
    ``frequency`` -- is given: it is an assumption about the attacker, not a
    property of the record), ``eq:qe_y`` (when the record has ``x`` and ``q``),
    ``eq:Ek1_eta_bound`` (when it has ``x``).

    Parameters
    ----------
    record
        A simulation record (module docstring).
    coders : model.control.coders.CoderConfig
        The configuration the run implements, or claims to (:func:`model.control.coders.make_coders`):
        the rule ``θ_a, θ_0, θ``, ``||R||``, ``C``, ``||CR^-1||``, ``N`` and the scheme.
    duration, frequency : (Pi, nu), optional
        ``assump:duration`` / ``assump:freq`` the attacker obeyed (for ``lem:ERk_conv``).
    rtol : float, default RTOL

    Returns
    -------
    list of verify.dos.models.Violation
        Empty when the property holds; otherwise one per failing step (and trajectory), named
        by the paper's label, with the numbers that show it.

    Raises
    ------
    verify.runtime.errors.InvalidArgument
        ``record`` lacks ``sigma``, ``E_R`` or ``e_R_norm``, or its arrays differ in shape, or
        ``coders`` is not a ``CoderConfig``.
    verify.runtime.errors.InputError
        A DoS bound out of range; ``rtol`` negative or no finite number.

    See Also
    --------
    check_error_bound : ``lem:ERk_bound``, the error never exceeds its bound.
    check_update_rule : ``eq:E_diff_equation``, the zoom-in update of ``E_{R,k}``.
    check_geometric_decay : ``lem:ERk_conv``, ``E_{R,k} <= Ω E_{R,0} γ^k``.
    model.simulate : the simulation whose record these check.
    properties.strategies.designed_plants : plants and coders to run it on.

    Examples
    --------
    A zoom-in-only run of the Section V coders under ``σ = 1101100111``:

    >>> import verify.systems.files, model.control.plant, model.control.coders, model.control.simulate
    >>> design = model.control.plant.design_gains(verify.systems.files.load_system("batch_reactor"))
    >>> cfg = model.control.coders.make_coders(design, "estimate-contractive", 71, zoom_out=False)
    >>> r = model.control.simulate.simulate(cfg, [0.01, 0, 0, 0], sigma="1101100111", steps=10)
    >>> check_lemma_invariants(r, cfg, duration=(2, "1/4"))
    []
    """
    rtol = _slack(rtol)
    if not all(hasattr(coders, a) for a in ("design", "N", "constants")):
        raise InvalidArgument(f"check_lemma_invariants needs the coder configuration "
                              f"(model.control.coders.CoderConfig), got {type(coders).__name__}")
    out = check_error_bound(record, coders, rtol=rtol)
    out += check_dos_error_growth(record, coders, rtol=rtol)
    out += check_update_rule(record, coders, rtol=rtol)
    out += check_representation(record, coders, rtol=rtol)
    if duration is not None:
        out += check_geometric_decay(record, coders, duration=duration, frequency=frequency,
                                     rtol=rtol)
    if _get(record, "x") is not None and _get(record, "q") is not None:
        out += check_quantizer_bound(record, coders, rtol=rtol)
    if _get(record, "x") is not None:
        out += check_zoom_out_bound(record, rtol=rtol)
    return out
