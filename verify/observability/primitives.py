"""Observability primitives, exact.

Layer: ``verify``, above :mod:`verify.exact.matrices` and :mod:`verify.exact.subspaces`.

* :func:`generalized_observability_matrix` -- ``O({s_m})`` of ``eq:Obs_matrix_DoS``:
  rows ``C A^{s_m - s_0}`` for received times ``s_0 < s_1 < ... < s_chi``;
* :func:`sigma_observability_matrix` -- ``O_sigma(k)`` of Section IV-B3: rows
  ``sigma(j) C A^j``, ``j = 0..k-1`` (``sigma(j) = 1`` received, ``0`` lost);
* :func:`observability_matrix`, :func:`observability_index` (``eta`` of
  ``eq:O_def``), :func:`unobservable_subspace`, :func:`is_observable`.

All ranks are exact (python-flint).  The case that motivates this: the
observability matrix of ``A = diag(1..16)``, ``C = ones`` has rank 16, while
``numpy.linalg.matrix_rank`` says 8.

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from verify.observability.primitives import generalized_observability_matrix, is_observable
>>> A = exact_matrix([[0, 1, 0], [0, 0, 1], [1, 0, 0]])   # ex:cycle, n = 3
>>> C = exact_matrix([[1, 0, 0]])
>>> is_observable(A, C)
True
>>> generalized_observability_matrix(A, C, [1, 2, 4, 5]).rank()   # attack at 0, 3, 6, ...
2
"""

from __future__ import annotations

from typing import Any, Iterable, Literal, Sequence

import flint

from verify.dos.models import as_sigma, parse_times
from verify.runtime.budget import checkpoint
from verify.runtime.errors import InputError, NotObservableError
from verify.exact.matrices import check_pair, rank, vstack
from verify.exact.subspaces import Subspace, kernel
from verify.systems.inputs import plant_pair

__all__ = [
    "MODES",
    "SENSOR_MODES",
    "ACTUATION_MODES",
    "Mode",
    "validate_mode",
    "observability_matrix",
    "generalized_observability_matrix",
    "sigma_observability_matrix",
    "observability_rank",
    "observability_index",
    "unobservable_subspace",
    "is_observable",
]


#: The sensor-channel properties (:doc:`/explanation/decision`):
#: every admissible σ makes ``O_σ(k)`` full column rank (observability), or makes the current
#: state determined, ``W_k = {0}`` (reconstructability).
SENSOR_MODES = ("observability", "reconstructability")
#: The properties of the actuation channel and the asymptotic ones (Jungers, Kundu, Heemels
#: 2018; :mod:`verify.actuation.decide`): ``S_σ(k) = Q^n`` (reachability), ``Im A^k ⊆ S_σ(k)``
#: (controllability to zero), every hidden trajectory decays (detectability, about ``(C, A)``),
#: every state can be steered to zero asymptotically (stabilizability).
ACTUATION_MODES = ("reachability", "controllability", "detectability", "stabilizability")
#: Every property ``dosbench decide --mode`` decides.  The one definition; import it.
MODES = SENSOR_MODES + ACTUATION_MODES
Mode = Literal["observability", "reconstructability"]


def validate_mode(mode: Any) -> str:
    """``"observability"`` or ``"reconstructability"`` (anything else is an :class:`InputError`).

    >>> validate_mode("reconstructability")
    'reconstructability'
    >>> validate_mode("obs")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: mode must be 'observability' or 'reconstructability', got 'obs'
    """
    if not isinstance(mode, str) or mode not in SENSOR_MODES:
        raise InputError(f"mode must be 'observability' or 'reconstructability', got {mode!r}")
    return mode


def _exact_pair(A: Any, C: Any) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    """``(A, C)`` as exact matrices, read as every query of the bench reads a plant.

    Two ``fmpq_mat`` (the searches' own calls) pass through; anything else -- lists, numpy
    arrays, SymPy matrices, or one system in the place of ``A`` -- goes through the one door
    :func:`verify.systems.inputs.plant_pair`, so a wrong input is an :class:`InputError`.
    """
    if type(A) is flint.fmpq_mat and type(C) is flint.fmpq_mat:
        check_pair(A, C)
        return A, C
    return plant_pair(A, C)


def _powers_rows(A: flint.fmpq_mat, C: flint.fmpq_mat, exponents: Sequence[int]) -> flint.fmpq_mat:
    """Stack ``C A^e`` for the given non-decreasing exponents, reusing powers.

    Each product ``(C A^t) A`` is one python-flint call; a time limit is checked before each
    (:func:`verify.runtime.budget.checkpoint`, without a stage of its own: the caller's stage
    stays the one reported), so ``--timeout`` stops a long stack of rows between two products
    (the rows of a rational realization at an algebraic point of high degree, whose entries
    grow with every power).
    """
    n = check_pair(A, C)
    blocks = []
    current, at = flint.fmpq_mat(C), 0
    for e in exponents:
        while at < e:
            checkpoint()
            current = current * A
            at += 1
        blocks.append(current)
    checkpoint()                                  # the stack itself: one more call
    return vstack(blocks, cols=n)


def generalized_observability_matrix(A: Any, C: Any, times: Iterable[int]) -> flint.fmpq_mat:
    """``O({s_m}) = [C; C A^{s_1 - s_0}; ...; C A^{s_chi - s_0}]``.

    Parameters
    ----------
    A, C : matrices
        ``n x n`` and ``p x n``: lists of rows, numpy arrays, SymPy matrices or python-flint
        matrices, entries read exactly (:func:`verify.exact.matrices.exact_matrix`).
    times : iterable of int
        Received time steps ``s_0 < s_1 < ... < s_chi`` (non-negative).

    Returns
    -------
    flint.fmpq_mat
        ``p (chi + 1) x n``.

    Raises
    ------
    InputError
        ``times`` negative or not strictly increasing; ``A`` or ``C`` not a matrix.
    DimensionError
        ``A`` not square, or ``C`` without ``n`` columns.

    See Also
    --------
    verify.observability.primitives.is_observable : observability of ``(C, A)`` without losses.
    verify.observability.primitives.unobservable_subspace : the states the outputs never see.
    verify.observability.primitives.observability_index : the least ``k`` with ``O`` of rank ``n``.
    verify.observability.primitives.sigma_observability_matrix : ``O_σ(k)`` of a loss pattern.
    verify.decision.decide.decide : observability under at most ``ϖ`` consecutive losses.
    verify.symbolic.matrices.symbolic_observability_matrix : the same matrix over ``Q(p)``.

    References
    ----------
    ``eq:Obs_matrix_DoS`` (condition (C2) asks for full column rank).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> A = exact_matrix([[2, 0], [0, 3]]); C = exact_matrix([[1, 1]])
    >>> generalized_observability_matrix(A, C, [3, 5])
    [1, 1]
    [4, 9]
    """
    A, C = _exact_pair(A, C)
    s = parse_times(times)
    return _powers_rows(A, C, [t - s[0] for t in s])


def sigma_observability_matrix(A: Any, C: Any, sigma: Sequence[int] | str) -> flint.fmpq_mat:
    """``O_sigma(k) = [sigma(0) C; sigma(1) C A; ...; sigma(k-1) C A^{k-1}]``, ``k = len(sigma)``.

    Lost steps give zero rows, as in the paper.  ``sigma`` is a sequence of 0/1 or a
    string over ``{0, 1}`` (1 = received).

    Parameters
    ----------
    A, C : matrices
        ``n x n`` and ``p x n``: lists of rows, numpy arrays, SymPy matrices or python-flint
        matrices, entries read exactly (:func:`verify.exact.matrices.exact_matrix`).
    sigma : str over {0, 1} or sequence of 0/1
        The pattern ``σ(0) ... σ(k-1)``, ``1`` = received, ``0`` = lost.

    Returns
    -------
    flint.fmpq_mat
        ``p k x n``; the rows of a lost step are zero.

    Raises
    ------
    InputError
        ``sigma`` is not a string or sequence over ``{0, 1}``; ``A`` or ``C`` not a matrix.
    DimensionError
        ``A`` not square, or ``C`` without ``n`` columns.

    See Also
    --------
    verify.observability.primitives.is_observable : observability of ``(C, A)`` without losses.
    verify.observability.primitives.unobservable_subspace : the states the outputs never see.
    verify.observability.primitives.observability_index : the least ``k`` with ``O`` of rank ``n``.
    verify.observability.primitives.generalized_observability_matrix :
        ``O({s_m})`` of the received times.
    verify.decision.decide.decide : observability under at most ``ϖ`` consecutive losses.
    verify.symbolic.matrices.symbolic_observability_matrix : the same matrix over ``Q(p)``.

    References
    ----------
    Section IV-B3 (``assump:consecutiveDOS``); Jungers, Kundu, Heemels (2018).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> A = exact_matrix([[2, 0], [0, 3]]); C = exact_matrix([[1, 1]])
    >>> sigma_observability_matrix(A, C, "011")
    [0, 0]
    [2, 3]
    [4, 9]
    """
    bits = as_sigma(sigma, "sigma")
    A, C = _exact_pair(A, C)
    n = check_pair(A, C)
    p = C.nrows()
    blocks, current = [], flint.fmpq_mat(C)
    for j, bit in enumerate(bits):
        if j:
            checkpoint()
            current = current * A
        blocks.append(current if bit else flint.fmpq_mat(p, n))
    return vstack(blocks, cols=n)


def observability_matrix(A: flint.fmpq_mat, C: flint.fmpq_mat, k: int | None = None) -> flint.fmpq_mat:
    """Classical ``[C; C A; ...; C A^{k-1}]`` (``k = n`` by default)."""
    n = check_pair(A, C)
    k = n if k is None else k
    if k < 1:
        raise InputError(f"k must be >= 1, got {k}")
    return _powers_rows(A, C, range(k))


def observability_rank(A: flint.fmpq_mat, C: flint.fmpq_mat) -> int:
    """Exact rank of the classical observability matrix."""
    return rank(observability_matrix(A, C))


def is_observable(A: Any, C: Any = None) -> bool:
    """True when ``(C, A)`` is observable (exact rank test).

    Parameters
    ----------
    A, C : matrices, or one system in the place of ``A``
        ``n x n`` and ``p x n``: lists of rows, numpy arrays, SymPy matrices or python-flint
        matrices, entries read exactly (:func:`verify.exact.matrices.exact_matrix`); or a
        :class:`verify.systems.system.System` or discrete-time ``control.StateSpace`` alone
        (:mod:`verify.systems.inputs`).

    Returns
    -------
    bool
        ``rank [C; CA; ...; CA^{n-1}] = n``, computed exactly.

    Raises
    ------
    InputError
        ``A`` or ``C`` is not a matrix (``ParseError``: an entry is no exact number), or ``A``
        alone is no system.
    DimensionError
        ``A`` not square, or ``C`` without ``n`` columns.

    See Also
    --------
    verify.observability.primitives.unobservable_subspace : the states the outputs never see.
    verify.observability.primitives.observability_index : the least ``k`` with ``O`` of rank ``n``.
    verify.observability.primitives.generalized_observability_matrix :
        ``O({s_m})`` of the received times.
    verify.observability.primitives.sigma_observability_matrix : ``O_σ(k)`` of a loss pattern.
    verify.decision.decide.decide : observability under at most ``ϖ`` consecutive losses.

    References
    ----------
    ``eq:O_def`` (the observability matrix of ``(C, A)``).

    Examples
    --------
    >>> is_observable([[1, 0], [0, 1]], [[1, 1]])
    False
    >>> is_observable([[2, 0], [0, 3]], [[1, 1]])
    True
    >>> is_observable([[1, 0], [0, 1]], "1 1")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.ParseError: matrix C: expected a matrix (a list of rows), got str
    """
    A, C = _exact_pair(A, C)
    return observability_rank(A, C) == A.nrows()


def unobservable_subspace(A: Any, C: Any = None) -> Subspace:
    """``ker [C; CA; ...; CA^{n-1}]``, the largest ``A``-invariant subspace in ``ker C``.

    Parameters
    ----------
    A, C : matrices, or one system in the place of ``A``
        ``n x n`` and ``p x n``: lists of rows, numpy arrays, SymPy matrices or python-flint
        matrices, entries read exactly (:func:`verify.exact.matrices.exact_matrix`); or a
        :class:`verify.systems.system.System` or discrete-time ``control.StateSpace`` alone
        (:mod:`verify.systems.inputs`).

    Returns
    -------
    verify.exact.subspaces.Subspace
        The kernel, exactly (``Subspace.zero`` when ``(C, A)`` is observable).

    Raises
    ------
    InputError
        ``A`` or ``C`` is not a matrix (``ParseError``: an entry is no exact number), or ``A``
        alone is no system.
    DimensionError
        ``A`` not square, or ``C`` without ``n`` columns.

    See Also
    --------
    verify.observability.primitives.is_observable : observability of ``(C, A)`` without losses.
    verify.observability.primitives.observability_index : the least ``k`` with ``O`` of rank ``n``.
    verify.observability.primitives.generalized_observability_matrix :
        ``O({s_m})`` of the received times.
    verify.observability.primitives.sigma_observability_matrix : ``O_σ(k)`` of a loss pattern.
    verify.decision.decide.decide : observability under at most ``ϖ`` consecutive losses.

    References
    ----------
    ``eq:O_def``; the certificates of :func:`verify.decision.decide.decide` take ``x0`` in such a
    kernel.

    Examples
    --------
    >>> unobservable_subspace([[1, 0], [0, 1]], [[1, 1]])
    Subspace(n=2, dim=1, basis=[['1', '-1']])
    >>> from verify.systems.files import load_system
    >>> unobservable_subspace(load_system("circulant4")).is_zero()     # a system alone
    True
    """
    A, C = _exact_pair(A, C)
    return kernel(observability_matrix(A, C))


def observability_index(A: Any, C: Any = None) -> int:
    """The observability index ``eta``: least ``k`` with ``[C; ...; CA^{k-1}]`` of rank ``n``.

    Parameters
    ----------
    A, C : matrices, or one system in the place of ``A``
        ``n x n`` and ``p x n``: lists of rows, numpy arrays, SymPy matrices or python-flint
        matrices, entries read exactly (:func:`verify.exact.matrices.exact_matrix`); or a
        :class:`verify.systems.system.System` or discrete-time ``control.StateSpace`` alone
        (:mod:`verify.systems.inputs`).

    Returns
    -------
    int
        ``eta`` with ``1 <= eta <= n``.

    Raises
    ------
    NotObservableError
        When ``(C, A)`` is not observable (``eta`` is then undefined).
    InputError
        ``A`` or ``C`` is not a matrix (``ParseError``: an entry is no exact number), or ``A``
        alone is no system.
    DimensionError
        ``A`` not square, or ``C`` without ``n`` columns.

    See Also
    --------
    verify.observability.primitives.is_observable : observability of ``(C, A)`` without losses.
    verify.observability.primitives.unobservable_subspace : the states the outputs never see.
    verify.observability.primitives.generalized_observability_matrix :
        ``O({s_m})`` of the received times.
    verify.observability.primitives.sigma_observability_matrix : ``O_σ(k)`` of a loss pattern.
    verify.decision.decide.decide : observability under at most ``ϖ`` consecutive losses.

    References
    ----------
    ``eq:O_def``; ``thm:DoS_frequency_duration`` and ``thm:DoS_duration`` use it.

    Examples
    --------
    >>> observability_index([[1, 1, 0], [0, 1, 0], [0, 0, 2]], [[1, 0, 0], [0, 0, 1]])
    2
    >>> observability_index([[1, 1], [0, 1]], None)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: give the plant as A and C, or as one system (verify.System, a discrete-time control.StateSpace); got A alone, a list
    """
    A, C = _exact_pair(A, C)
    n = check_pair(A, C)
    current, blocks, previous = flint.fmpq_mat(C), [], -1
    for k in range(1, n + 1):
        if k > 1:
            current = current * A
        blocks.append(current)
        r = rank(vstack(blocks, cols=n))
        if r == n:
            return k
        if r == previous:
            break
        previous = r
    raise NotObservableError(f"(C, A) is not observable (rank {r} < n = {n}); "
                             "the observability index is undefined")
