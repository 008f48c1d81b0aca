"""The exact duration threshold ``ν_d*`` of the actuation channel for a singular ``A``:
reachability (the invertible part and the nilpotent windows) and a nilpotent ``A``.

Under ``Φ_d(k) <= Π_d + ν_d k`` (``assump:duration``) the threshold is the ``ν_d*`` with: the
property holds for every ``Π_d`` iff ``ν_d < ν_d*`` (``included``: also at ``ν_d*``).  With
the Fitting split ``A = diag(A_N, A_I)`` (:func:`verify.actuation.decide.fitting`, ``ν`` the
nilpotency index of ``A_N``), let ``H`` be the graph of the *bad windows*: ``ν``-bit words
``w = (σ(k-1), ..., σ(k-ν))`` with ``span{A_N^j B_N : w_j = 1} ≠ Q^m``, an edge ``w -> w'``
when ``w' = (b, w_0, ..., w_{ν-2})``, costing one loss when ``b = 0``.  Let ``μ*`` be the
minimum mean loss of a cycle of ``H`` (exact, Karp's algorithm).  Then (theorem 9 of
:doc:`/explanation/actuation`):

* nilpotent ``A``, controllability: every pattern steers every state to 0 by time ``n``:
  every ``ν_d ∈ [0, 1]`` works (``value = 1``, ``included``);
* nilpotent ``A``, reachability: ``ν_d* = μ*``;
* singular ``A`` with ``r = dim Im A^n > 0``, reachability: ``ν_d* = min(ν_I*, μ*)``, ``ν_I*``
  the threshold of the dual ``(A_I^{-T}, B_I^T)`` of the invertible part in observability
  mode (:func:`verify.worsttime.duration.nu_d_threshold`).

``μ* <= 1`` always (the all-zero window loops at cost 1), so ``included`` is False for
reachability.  A cycle attaining ``μ*`` is the witness: ``cycle^ω`` from time 0 never fills
``ker A^n`` and is admissible for ``ν_d = μ*`` and every ``Π_d >= |cycle|``.

Layer: ``verify.actuation``, above :mod:`verify.worsttime.duration`; the independent checker is
:func:`verify.certify.actuation.check_threshold_document`.

Examples
--------
>>> t = nu_d_threshold_actuation([[0, 1], [0, 0]], [[0], [1]], "reachability")
>>> t.value, t.included, t.windows.cycle
(Fraction(1, 2), False, '01')
>>> nu_d_threshold_actuation([[0, 1], [0, 0]], [[0], [1]], "controllability").included
True
>>> t = nu_d_threshold_actuation([[2, 0, 0], [0, 0, 1], [0, 0, 0]], [[1], [0], [1]])
>>> t.value, t.limited_by, t.dual.value                 # diag(2, N2): the windows decide
(Fraction(1, 2), 'windows', Fraction(1, 1))

References
----------
``assump:duration``; Jungers, Kundu, Heemels (2018); the paper's conclusion.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from verify.actuation.decide import _matrices, _prepare, _window_vectors
from verify.exact.matrices import hstack
from verify.exact.numbers import format_rational
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, InputError

__all__ = ["MAX_WINDOWS", "WindowThreshold", "ActuationThreshold", "bad_windows", "channel_nu_d",
           "window_threshold", "nu_d_threshold_actuation"]

#: Karp's table has ``(N + 1) N`` entries for ``N`` bad windows: beyond this many windows (or
#: a nilpotency index above 16) :func:`window_threshold` raises :class:`BudgetExhausted`.
MAX_WINDOWS = 2048


@dataclass(frozen=True)
class WindowThreshold:
    """``μ*``, the least mean loss of a cycle of bad windows, and a cycle attaining it.

    Attributes
    ----------
    nilpotency_index : int
        ``ν``, the window length.
    value : Fraction
        ``μ*`` (losses per step of ``cycle``).
    cycle : str
        ``0``/``1`` bits in time order (1 = received); every window of ``cycle^ω`` is bad.
    windows : int
        The number of bad windows (vertices of ``H``).
    """

    nilpotency_index: int
    value: Fraction
    cycle: str
    windows: int

    def to_dict(self) -> dict[str, Any]:
        """``{"nilpotency_index", "threshold", "cycle", "windows"}`` (the threshold exact)."""
        return {"nilpotency_index": self.nilpotency_index, "threshold": format_rational(self.value),
                "cycle": self.cycle, "windows": self.windows}


@dataclass(frozen=True)
class ActuationThreshold:
    """Result of :func:`nu_d_threshold_actuation`.

    Attributes
    ----------
    mode : {"reachability", "controllability"}
    value : Fraction
        ``ν_d*``.
    included : bool
        ``ν_d = ν_d*`` works as well (only nilpotent controllability: every ``ν_d``).
    limited_by : {"windows", "invertible_part", "both", "none"}
        Which failure mode attains the minimum (``none``: nilpotent controllability).
    windows : WindowThreshold or None
        Reachability only.
    dual : verify.worsttime.duration.Threshold or None
        The dual's threshold; None for a nilpotent ``A``.
    reason : str
    """

    mode: str
    value: Fraction
    included: bool
    limited_by: str
    windows: WindowThreshold | None
    dual: Any
    reason: str


def bad_windows(F: Any, B_N: Any) -> tuple[int, list[tuple[int, ...]]]:
    """``(ν, windows)``: the ``ν``-bit windows that do not fill ``ker A^n`` (bit ``j`` is
    ``σ(k-1-j)``), in increasing order of their integer value.

    >>> from verify.actuation.decide import fitting
    >>> import flint
    >>> F = fitting(flint.fmpq_mat([[0, 1], [0, 0]]))
    >>> bad_windows(F, F.split(flint.fmpq_mat([[0], [1]]))[0])
    (2, [(0, 0), (1, 0), (0, 1)])
    """
    vecs = _window_vectors(F, B_N)
    nu, m = len(vecs), F.m
    if nu > 16:
        raise BudgetExhausted(f"actuation threshold: windows of {nu} bits (nilpotency index "
                              f"{nu}) are more than 2^16 words", stats={"nilpotency_index": nu})
    out = []
    for code in range(2 ** nu):
        checkpoint({"stage": "actuation threshold: windows", "windows": code})
        window = tuple((code >> j) & 1 for j in range(nu))
        cols = [vecs[j] for j in range(nu) if window[j]]
        if not (cols and hstack(cols).rank() == m):
            out.append(window)
    return nu, out


def _edges(windows: list[tuple[int, ...]]) -> list[list[tuple[int, int]]]:
    """``succ[i] = [(j, bit), ...]``: the shifts ``w_i -> (bit,) + w_i[:-1]`` that stay bad."""
    index = {w: i for i, w in enumerate(windows)}
    succ = []
    for w in windows:
        out = []
        for bit in (0, 1):
            j = index.get((bit,) + w[:-1])
            if j is not None:
                out.append((j, bit))
        succ.append(out)
    return succ


def _tight_cycle(succ, p: int, q: int) -> str:
    """Bits of a cycle of mean loss ``p/q``, the least mean: every cycle has
    ``q·losses - p·length >= 0``; the shortest-walk potentials (Bellman-Ford from every vertex)
    make the edges of a zero cycle tight, and every cycle of tight edges is a zero cycle."""
    N = len(succ)
    d = [0] * N
    for _ in range(N):
        checkpoint({"stage": "actuation threshold: potentials"})
        changed = False
        for u in range(N):
            for v, bit in succ[u]:
                c = d[u] + q * (1 - bit) - p
                if c < d[v]:
                    d[v], changed = c, True
        if not changed:
            break
    tight = [[(v, bit) for v, bit in succ[u] if d[u] + q * (1 - bit) - p == d[v]]
             for u in range(N)]
    color = [0] * N                       # 0 new, 1 on the stack, 2 done
    for root in range(N):
        if color[root]:
            continue
        stack, path, bits = [(root, iter(tight[root]))], [root], []
        color[root] = 1
        while stack:
            u, it = stack[-1]
            nxt = next(it, None)
            if nxt is None:
                stack.pop()
                path.pop()
                if bits:
                    bits.pop()
                color[u] = 2
                continue
            v, bit = nxt
            if color[v] == 1:
                at = path.index(v)
                return "".join(str(b) for b in (bits + [bit])[at:])
            if color[v] == 0:
                color[v] = 1
                stack.append((v, iter(tight[v])))
                path.append(v)
                bits.append(bit)
    raise AssertionError("no cycle of least mean among the tight edges")  # pragma: no cover


def window_threshold(F: Any, B_N: Any) -> WindowThreshold:
    """``μ*`` of the bad-window graph by Karp's theorem (exact), with a cycle attaining it.

    ``μ* = min_v max_{k < N} (D_N(v) - D_k(v)) / (N - k)``, ``D_k(v)`` the least losses of a
    walk of ``k`` edges ending at ``v`` (from any vertex), ``N`` the number of bad windows.

    >>> from verify.actuation.decide import fitting
    >>> import flint
    >>> F = fitting(flint.fmpq_mat([[0, 1, 0], [0, 0, 1], [0, 0, 0]]))
    >>> window_threshold(F, F.split(flint.fmpq_mat([[0], [0], [1]]))[0]).value  # 3 in a row
    Fraction(1, 3)
    """
    if F.m == 0:
        raise InputError("A is invertible: there are no nilpotent windows")
    nu, windows = bad_windows(F, B_N)
    N = len(windows)
    if N > MAX_WINDOWS:
        raise BudgetExhausted(f"actuation threshold: {N} windows do not fill ker A^n, more than "
                              f"{MAX_WINDOWS} (Karp's table would hold {N + 1} x {N} entries)",
                              stats={"windows": N})
    succ = _edges(windows)
    INF = None
    D = [[0] * N]
    for k in range(1, N + 1):
        checkpoint({"stage": "actuation threshold: Karp", "k": k, "windows": N})
        prev, row = D[-1], [INF] * N
        for u in range(N):
            if prev[u] is INF:
                continue
            for v, bit in succ[u]:
                c = prev[u] + 1 - bit
                if row[v] is INF or c < row[v]:
                    row[v] = c
        D.append(row)
    best = None                          # (numerator, denominator), compared crosswise
    for v in range(N):
        top = D[N][v]
        if top is INF:
            continue
        worst = None
        for k in range(N):
            low = D[k][v]
            if low is not INF and (worst is None or (top - low) * worst[1] > worst[0] * (N - k)):
                worst = (top - low, N - k)
        if best is None or worst[0] * best[1] < best[0] * worst[1]:
            best = worst
    best = Fraction(*best)
    # the zero window loops (cost 1), so some walk of N edges exists and best is set
    cycle = _tight_cycle(succ, best.numerator, best.denominator)
    return WindowThreshold(nu, best, cycle, N)


def nu_d_threshold_actuation(A: Any, B: Any, mode: str = "reachability") -> ActuationThreshold:
    """The exact ``ν_d*`` of reachability (singular ``A``) or controllability (nilpotent ``A``).

    Parameters
    ----------
    A, B : matrices
        ``n x n`` singular and ``n x m``, exact.
    mode : {"reachability", "controllability"}

    Returns
    -------
    ActuationThreshold

    Raises
    ------
    InputError
        ``A`` invertible (the threshold is the dual's:
        :func:`verify.worsttime.duration.nu_d_threshold` of ``(A^{-T}, B^T)``), controllability
        of a singular ``A`` that is not nilpotent (the dual of its invertible part), or a bad mode.

    References
    ----------
    ``assump:duration``.

    Examples
    --------
    >>> t = nu_d_threshold_actuation([[0, 1, 0], [1, 0, 0], [0, 0, 0]], [[1], [0], [1]])
    >>> t.value, t.limited_by, t.dual.value
    (Fraction(1, 2), 'invertible_part', Fraction(1, 2))
    """
    if mode not in ("reachability", "controllability"):
        raise InputError(f"mode {mode!r}: the actuation threshold is for reachability and "
                         "controllability")
    A, B = _matrices(A, B, mode)
    p = _prepare(A, B, mode)
    F = p.F
    if F.m == 0:
        raise InputError("A is invertible: its threshold is the dual's (A^-T, B^T)")
    if mode == "controllability":
        if F.r:
            raise InputError("controllability of a singular A that is not nilpotent: its "
                             "threshold is that of the dual of the invertible part")
        return ActuationThreshold(mode, Fraction(1), True, "none", None, None, (
            "A is nilpotent: Im A^k = {0} for k >= n, every loss pattern steers every state to "
            "0 by time n, so every nu_d in [0, 1] works"))
    win = window_threshold(F, p.parts[0])
    mu = format_rational(win.value)
    text = (f"the windows of the last {win.nilpotency_index} bits: the least mean loss of a cycle "
            f"of the {win.windows} windows that do not fill ker A^n is {mu} (cycle "
            f"{win.cycle})")
    if F.r == 0:
        return ActuationThreshold(mode, win.value, False, "windows", win, None,
                                  f"A is nilpotent; {text}, so nu_d* = {mu}")
    from verify.worsttime.duration import nu_d_threshold

    dual = nu_d_threshold(*p.dual, "observability")
    value = min(dual.value, win.value)
    limited = ("both" if dual.value == win.value else
               "windows" if win.value < dual.value else "invertible_part")
    return ActuationThreshold(mode, value, False, limited, win, dual, (
        f"the dual of the invertible part has nu_I* = {format_rational(dual.value)} (L = "
        f"{dual.period}); {text}; a pattern that defeats either never reaches, and below both "
        f"every pattern reaches, so nu_d* = {format_rational(value)}"))


def channel_nu_d(A: Any, B: Any, mode: str = "reachability") -> dict | None:
    """``{"value", "included"}``: the exact ``ν_d*`` of reachability or controllability of
    ``(A, B)`` for any ``A``, as ``structure`` and ``thresholds`` report it beside the sensor
    channel's; ``None`` when the window table is over :data:`MAX_WINDOWS`.

    Invertible ``A``: the dual's threshold (:func:`verify.worsttime.duration.nu_d_threshold` of
    ``(A^{-T}, B^T)``, theorem 1 of :doc:`/explanation/actuation`); singular ``A``:
    :func:`nu_d_threshold_actuation`, or for controllability of a singular ``A`` that is not
    nilpotent the dual of the invertible part (theorem 7 (i)).

    Parameters
    ----------
    A, B : matrices
        ``n x n`` and ``n x m``, exact.
    mode : {"reachability", "controllability"}

    Returns
    -------
    dict or None
        ``value`` (a rational string) and ``included`` (``ν_d = ν_d*`` works too).

    Raises
    ------
    InputError
        A bad mode or matrices that do not fit.

    References
    ----------
    ``assump:duration``.

    Examples
    --------
    >>> channel_nu_d([[0, 1, 0], [1, 0, 0], [0, 0, 0]], [[1], [0], [1]])
    {'value': '1/2', 'included': False}
    >>> channel_nu_d([[0, 1], [0, 0]], [[0], [1]], "controllability")
    {'value': '1', 'included': True}
    """
    from verify.worsttime.duration import nu_d_threshold

    if mode not in ("reachability", "controllability"):
        raise InputError(f"mode {mode!r}: the actuation threshold is for reachability and "
                         "controllability")
    A, B = _matrices(A, B, mode)
    if A.det() != 0:
        th = nu_d_threshold(A.inv().transpose(), B.transpose())
        return {"value": format_rational(th.value), "included": th.included}
    p = _prepare(A, B, mode)
    if mode == "controllability" and p.F.r:
        th = nu_d_threshold(*p.dual, "observability")
        return {"value": format_rational(th.value), "included": th.included}
    try:
        t = nu_d_threshold_actuation(A, B, mode)
    except BudgetExhausted:
        checkpoint()                 # an enclosing time limit that passed is not swallowed
        return None
    return {"value": format_rational(t.value), "included": t.included}
