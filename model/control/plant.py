"""Plant matrices as floats and the controller/observer gains ``K``, ``L``.

Layer: ``model`` (float side), bottom.  Imports :mod:`verify.systems.files` for the
exact system and turns it into numpy float arrays.  The default gains solve their
Riccati equations with :func:`scipy.linalg.solve_discrete_are` (:func:`dlqr_gain`,
:func:`dlqe_gain`: the computation python-control's ``dlqr``/``dlqe`` run without slycot,
step for step, without importing python-control, which with its matplotlib and
scipy.signal costs about 1.2 s of every command's start-up); python-control is imported
lazily inside the functions that need it (pole placement, :func:`c2d_zoh`).

The paper's controller (``eq:controller``) needs a feedback gain ``K`` with
``A - BK`` Schur and an observer gain ``L`` with ``A - LC`` Schur
(``assump:stabilizability_detectability``).  Section V uses

* ``K = dlqr(A, B, I, I)`` (state weight ``Q_lqr = I_n``, input weight ``R_lqr = I_m``;
  named so in code because ``R`` is the coders' transform and ``L`` the observer gain);
* ``L`` = the steady-state Kalman gain in **predictor form**
  ``L = A P C^T (C P C^T + R_n)^{-1}`` where ``P`` solves the filter DARE
  ``P = A P A^T - A P C^T (C P C^T + R_n)^{-1} C P A^T + W`` with process noise
  covariance ``W = I_n`` and measurement noise covariance ``R_n = 0.1 I_p``.
  This is what python-control's ``dlqe`` returns and it is the form that goes
  into ``xhat_{k+1} = A xhat_k + B u_k + L (q_k - C xhat_k)``.

A system file may override the defaults in its ``[design]`` table (``Q``, ``R`` -- the
file keys keep the paper's short names -- ``process_noise``, ``measurement_noise``) or
give ``K`` and ``L`` directly.  Keyword arguments of :func:`design_gains` (``Q_lqr``,
``R_lqr``, ...) override the table.

Continuous plants: :mod:`verify.systems.files` already holds the exact,
reproducible ZOH matrices in ``system.A``/``system.B``; :func:`c2d_zoh` does the
same discretization through python-control's ``c2d`` for float plants given by
a user (the tests check that both agree on the batch reactor).

References
----------
Section V ("Plant and controller"), ``assump:stabilizability_detectability``,
``eq:controller``, ``eq:L_def``.

Examples
--------
>>> from verify.systems.files import load_system
>>> d = design_gains(load_system("batch_reactor"))
>>> d.K.shape, d.L.shape, d.gain_source
((2, 4), (4, 2), 'dlqr/dlqe defaults (Section V)')
>>> bool(d.spectral_radius_ABK < 1 and d.spectral_radius_ALC < 1)
True
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from model.control.floats import float_array
from verify.exact.numbers import to_float
from verify.runtime.errors import DesignError, DimensionError

__all__ = [
    "Design",
    "design_gains",
    "c2d_zoh",
    "dlqr_gain",
    "dlqe_gain",
    "spectral_radius",
    "is_schur",
    "float_matrices",
    "DEFAULT_MEASUREMENT_NOISE",
]

#: Measurement noise scale of Section V (``R_n = 0.1 I``).
DEFAULT_MEASUREMENT_NOISE = 0.1


@dataclass(frozen=True)
class Design:
    """A plant with its gains, all numpy float arrays.

    Attributes
    ----------
    A, B, C : numpy.ndarray
        Discrete-time plant matrices (``eq:plant``).
    K : numpy.ndarray
        Feedback gain, ``u_k = -K xhat_k`` (``eq:controller``).
    L : numpy.ndarray
        Observer gain in predictor form.
    name : str
        Name of the system.
    gain_source : str
        Where ``K``/``L`` came from (defaults, design table, keywords).
    weights : dict
        The weights actually used (``Q_lqr``, ``R_lqr``, ``process_noise``,
        ``measurement_noise``); empty entries when a gain was given directly.
    exact : object or None
        The exact :class:`verify.systems.system.System` when the design was built from one.
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    K: np.ndarray
    L: np.ndarray
    name: str = "system"
    gain_source: str = ""
    weights: Any = None
    exact: Any = None

    @property
    def n(self) -> int:
        return self.A.shape[0]

    @property
    def outputs(self) -> int:
        return self.C.shape[0]

    @property
    def inputs(self) -> int:
        return self.B.shape[1]

    @property
    def A_BK(self) -> np.ndarray:
        return self.A - self.B @ self.K

    @property
    def A_LC(self) -> np.ndarray:
        return self.A - self.L @ self.C

    @property
    def spectral_radius_ABK(self) -> float:
        return spectral_radius(self.A_BK)

    @property
    def spectral_radius_ALC(self) -> float:
        return spectral_radius(self.A_LC)


def spectral_radius(M: np.ndarray) -> float:
    """Largest eigenvalue modulus ``varrho(M)`` (float; used for Schur checks of gains).

    >>> spectral_radius(np.array([[0.5, 1.0], [0.0, -0.25]]))
    0.5
    """
    return float(np.max(np.abs(np.linalg.eigvals(np.asarray(M, dtype=float))))) if np.size(M) else 0.0


def _schur_cohn(coeffs: list[Fraction]) -> bool:
    # coeffs a_0..a_d (real, exact).  Schur-Cohn: p is Schur iff |a_0| < |a_d| and
    # (a_d p - a_0 p*)/z is Schur, p*(z) = z^d p(1/z) (Rouche on the unit circle).
    a = list(coeffs)
    while len(a) > 1:
        a0, ad = a[0], a[-1]
        if abs(a0) >= abs(ad):
            return False
        rev = a[::-1]
        t = [ad * a[i] - a0 * rev[i] for i in range(len(a))]
        a = t[1:]  # t[0] == 0 exactly
    return True


def is_schur(M) -> bool:
    """Exact test that every eigenvalue of the float matrix ``M`` has modulus < 1.

    ``M`` may also be an exact ``flint.fmpq_mat`` (e.g. ``A - LC`` with a designed ``L``
    read exactly from a design file).  The float entries are read as the exact rationals they are; the
    characteristic polynomial is computed exactly (python-flint) and decided by
    the Schur-Cohn recursion in exact rational arithmetic, so borderline cases
    (an eigenvalue exactly on the unit circle) are never decided by rounding.

    References
    ----------
    ``assump:stabilizability_detectability`` (``A - BK``, ``A - LC`` Schur).

    Examples
    --------
    >>> is_schur(np.array([[0.6, -0.8], [0.8, 0.6]]))   # rotation: |lambda| = 1
    False
    >>> is_schur(np.array([[0.5, 10.0], [0.0, -0.9]]))
    True
    >>> import flint
    >>> is_schur(flint.fmpq_mat([[0, 1], [-1, 0]])), is_schur(flint.fmpq_mat([["1/2", 3], [0, "-99/100"]]))
    (False, True)
    """
    import flint

    if isinstance(M, flint.fmpq_mat):      # an exact matrix: decided as it is
        if M.nrows() == 0:
            return True
        exact = M
    else:
        M = np.atleast_2d(np.asarray(M, dtype=float))
        n = M.shape[0]
        if n == 0:
            return True
        if not np.all(np.isfinite(M)):
            return False
        exact = flint.fmpq_mat(n, n, [flint.fmpq(*Fraction(float(v)).as_integer_ratio())
                                      for v in M.ravel()])
    poly = exact.charpoly()
    coeffs = [Fraction(int(c.p), int(c.q)) for c in poly.coeffs()]
    return _schur_cohn(coeffs)


def float_matrices(system) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(A, B, C)`` of a :class:`verify.systems.system.System` as float arrays.

    Raises
    ------
    DesignError
        The system has no ``B`` matrix (no input to design a controller for).
    InputError
        An entry has no float64 (:func:`verify.exact.numbers.to_float`: ``1e400``).
    """
    if system.B is None:
        raise DesignError(f"system {system.name!r} has no B matrix: the controller u = -K xhat "
                          "(eq:controller) acts through B; add B to the system file")
    return tuple(float_array(getattr(system, key), f"{system.name}: {key}")  # type: ignore[return-value]
                 for key in ("A", "B", "C"))


def _as_float(value, name: str, shape: tuple[int, int]) -> np.ndarray:
    if value is None:
        return None
    if np.ndim(value) == 0 and not hasattr(value, "nrows"):
        arr = to_float(value, name) * np.eye(shape[0])
    else:
        try:
            arr = float_array(value, name)
        except TypeError:
            raise DesignError(f"{name} must be a numeric matrix, got {type(value).__name__}") from None
    if arr.shape != shape:
        raise DimensionError(f"{name} must be {shape[0]}x{shape[1]}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise DesignError(f"{name} has non-finite entries")
    return arr


def _check_psd(M: np.ndarray, name: str, strict: bool) -> None:
    if not np.allclose(M, M.T, rtol=0, atol=1e-12 * max(1.0, np.abs(M).max())):
        raise DesignError(f"{name} must be symmetric")
    w = np.linalg.eigvalsh((M + M.T) / 2)
    if (strict and w.min() <= 0) or (not strict and w.min() < -1e-12 * max(1.0, np.abs(w).max())):
        raise DesignError(f"{name} must be positive {'definite' if strict else 'semidefinite'} "
                          f"(smallest eigenvalue {w.min():.3g})")


def design_gains(system, *, Q_lqr=None, R_lqr=None, process_noise=None, measurement_noise=None,
                 K=None, L=None, controller_poles=None, observer_poles=None) -> Design:
    """Gains ``K`` (dlqr) and ``L`` (predictor-form Kalman) for a system, checked Schur.

    Parameters
    ----------
    system : verify.systems.system.System
        Exact system (discrete-time matrices; continuous plants already ZOH'd).
    Q_lqr, R_lqr : array_like, optional
        LQR weights (default ``I_n``, ``I_m``; or the ``[design]`` table's ``Q``, ``R``).
    process_noise, measurement_noise : array_like, optional
        Kalman covariances ``W`` (default ``I_n``) and ``R_n`` (default ``0.1 I_p``).
    K, L : array_like, optional
        Gains given directly (override everything for that gain).
    controller_poles, observer_poles : sequence of complex, optional
        Pole placement instead of dlqr / Kalman: ``eig(A - BK)`` and ``eig(A - LC)``
        (python-control ``place``; conjugate pairs for complex poles).

    Returns
    -------
    Design

    Raises
    ------
    DesignError
        The system has no ``B``, a weight is not symmetric/definite, the Riccati
        equation has no stabilizing solution, or ``A - BK`` / ``A - LC`` is not Schur.
    InputError
        A matrix entry has no float64 (``1e400``; :mod:`model.control.floats`).

    References
    ----------
    Section V; ``assump:stabilizability_detectability``.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> d = design_gains(load_system("rotation"), K=[[0.0, 0.0]], L=[[0.6], [0.8]])
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DesignError: A - BK is not Schur stable for system 'rotation' (spectral radius 1); choose another K
    """
    table = dict(system.design or {})
    A, B, C = float_matrices(system)
    n, p = A.shape[0], C.shape[0]
    m = B.shape[1]
    explicit = any(v is not None for v in (Q_lqr, R_lqr, process_noise, measurement_noise, K, L,
                                           controller_poles, observer_poles))
    used_table = False

    def pick(kw, key, shape, name=None):
        nonlocal used_table
        if kw is not None:
            return _as_float(kw, name or key, shape)
        if key in table:
            used_table = True
            return _as_float(table[key], f"design.{key}", shape)
        return None

    Kg = pick(K, "K", (m, n))
    Lg = pick(L, "L", (n, p))
    if Kg is None and controller_poles is not None:
        Kg = _place(A, B, controller_poles, "controller_poles", system.name)
    if Lg is None and observer_poles is not None:
        Lg = _place(A.T, C.T, observer_poles, "observer_poles", system.name).T
    weights: dict[str, Any] = {}
    if Kg is None:
        Qw = pick(Q_lqr, "Q", (n, n), "Q_lqr")
        Rw = pick(R_lqr, "R", (m, m), "R_lqr")
        Qw = np.eye(n) if Qw is None else Qw
        Rw = np.eye(m) if Rw is None else Rw
        _check_psd(Qw, "the LQR weight Q", strict=False)
        _check_psd(Rw, "the LQR weight R", strict=True)
        try:
            Kg = dlqr_gain(A, B, Qw, Rw)
        except Exception as exc:  # scipy raises several kinds (ValueError, LinAlgError); keep the cause
            raise DesignError(f"dlqr failed for system {system.name!r}: {exc}") from exc
        weights.update(Q_lqr=Qw, R_lqr=Rw)
    if Lg is None:
        W = pick(process_noise, "process_noise", (n, n))
        V = pick(measurement_noise, "measurement_noise", (p, p))
        W = np.eye(n) if W is None else W
        V = DEFAULT_MEASUREMENT_NOISE * np.eye(p) if V is None else V
        _check_psd(W, "process_noise", strict=False)
        _check_psd(V, "measurement_noise", strict=True)
        try:
            Lg = dlqe_gain(A, C, W, V)
        except Exception as exc:  # scipy raises several kinds (ValueError, LinAlgError); keep the cause
            raise DesignError(f"dlqe failed for system {system.name!r}: {exc}") from exc
        weights.update(process_noise=W, measurement_noise=V)
    source = ("keywords" if explicit else "design table" if used_table
              else "dlqr/dlqe defaults (Section V)")
    d = Design(A=A, B=B, C=C, K=Kg, L=Lg, name=system.name, gain_source=source,
               weights=weights, exact=system)
    if not is_schur(d.A_BK):
        raise DesignError(f"A - BK is not Schur stable for system {system.name!r} "
                          f"(spectral radius {d.spectral_radius_ABK:.6g}); choose another K")
    if not is_schur(d.A_LC):
        raise DesignError(f"A - LC is not Schur stable for system {system.name!r} "
                          f"(spectral radius {d.spectral_radius_ALC:.6g}); choose another L")
    return d


def dlqr_gain(A, B, Q, R) -> np.ndarray:
    """The discrete LQR gain ``K = (B^T X B + R)^{-1} B^T X A``, ``X`` the stabilizing DARE solution.

    The computation of python-control's ``dlqr(A, B, Q, R)`` (0.10, without slycot: its
    ``dare`` with a zero cross weight), step for step, so the gain is the one it returns;
    :func:`scipy.linalg.solve_discrete_are` solves the Riccati equation.  Raises scipy's
    ``ValueError`` or ``LinAlgError`` when there is no stabilizing solution.

    References
    ----------
    Section V ("Plant and controller": ``K`` by dlqr with ``Q = I``, ``R = I``).

    See Also
    --------
    dlqe_gain, design_gains

    Examples
    --------
    >>> K = dlqr_gain([[2.0]], [[1.0]], [[1.0]], [[1.0]])      # X = 2 + sqrt(5), K = 2X / (X + 1)
    >>> round(float(K[0, 0]), 12)
    1.61803398875
    """
    from scipy.linalg import solve, solve_discrete_are

    A, B = np.array(A, ndmin=2, dtype=float), np.array(B, ndmin=2, dtype=float)
    Q, R = np.array(Q, ndmin=2, dtype=float), np.array(R, ndmin=2, dtype=float)
    S = np.zeros((Q.shape[0], R.shape[1]))
    X = solve_discrete_are(A, B, Q, R, e=None, s=S)
    return np.asarray(solve(B.T @ X @ B + R, B.T @ X @ A + S.T), dtype=float)


def dlqe_gain(A, C, W, V) -> np.ndarray:
    """The predictor-form steady-state Kalman gain ``L = A P C^T (C P C^T + V)^{-1}``.

    ``P`` is the stabilizing solution of the filter DARE with process noise ``W`` (entering
    through the identity) and measurement noise ``V``; the computation of python-control's
    ``dlqe(A, I, C, W, V)`` (0.10, without slycot), step for step: the transpose of the LQR
    gain of the dual pair ``(A^T, C^T)``.

    References
    ----------
    Section V ("Plant and controller": the Kalman gain with ``W = I``, ``V = 0.1 I``).

    See Also
    --------
    dlqr_gain, design_gains

    Examples
    --------
    >>> L = dlqe_gain([[2.0]], [[1.0]], [[1.0]], [[1.0]])      # the dual of dlqr_gain's example
    >>> round(float(L[0, 0]), 12)
    1.61803398875
    """
    from scipy.linalg import solve, solve_discrete_are

    A, C = np.array(A, ndmin=2, dtype=float), np.array(C, ndmin=2, dtype=float)
    W, V = np.array(W, ndmin=2, dtype=float), np.array(V, ndmin=2, dtype=float)
    G = np.eye(A.shape[0])
    At, Ct, Wg = np.array(A.T, ndmin=2), np.array(C.T, ndmin=2), np.array(G @ W @ G.T, ndmin=2)
    P = solve_discrete_are(At, Ct, Wg, V, e=None, s=None)
    return np.asarray(solve(Ct.T @ P @ Ct + V, Ct.T @ P @ At), dtype=float).T


def _place(A: np.ndarray, B: np.ndarray, poles, name: str, system_name: str) -> np.ndarray:
    import control

    poles = np.asarray(poles, dtype=complex).ravel()
    if poles.shape[0] != A.shape[0]:
        raise DimensionError(f"{name} needs {A.shape[0]} poles, got {poles.shape[0]}")
    if not np.all(np.isfinite(poles)):
        raise DesignError(f"{name} has non-finite entries")
    try:
        return np.asarray(control.place(A, B, poles), dtype=float)
    except Exception as exc:  # python-control / scipy raise several kinds; keep the cause
        raise DesignError(f"pole placement ({name}) failed for system {system_name!r}: {exc}") from exc


def c2d_zoh(A_c, B_c, C, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ZOH discretization of a float continuous plant through python-control ``c2d``.

    For plants in system files prefer :func:`verify.systems.files.load_system`, which
    discretizes exactly-reproducibly; this is for float plants given in code.

    Examples
    --------
    >>> Ad, Bd, Cd = c2d_zoh([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], 0.5)
    >>> np.round(Ad, 12).tolist(), np.round(Bd, 12).tolist()
    ([[1.0, 0.5], [0.0, 1.0]], [[0.125], [0.5]])
    """
    import control

    A_c = np.atleast_2d(np.asarray(A_c, dtype=float))
    B_c = np.atleast_2d(np.asarray(B_c, dtype=float))
    C = np.atleast_2d(np.asarray(C, dtype=float))
    if not h > 0:
        raise DesignError(f"sampling period must be > 0, got {h}")
    sys_c = control.ss(A_c, B_c, C, np.zeros((C.shape[0], B_c.shape[1])))
    sys_d = control.c2d(sys_c, float(h), method="zoh")
    return np.asarray(sys_d.A), np.asarray(sys_d.B), np.asarray(sys_d.C)
