"""The actuation channel under at most ϖ consecutive losses: reachability, controllability,
detectability, stabilizability, exactly, with certificates.

A control packet sent at ``t`` arrives when ``σ(t) = 1`` (lost: ``u = 0``);
``S_σ(k) = span{A^{k-1-t} B : σ(t) = 1, t < k}``.  Under at most ``ϖ`` consecutive losses
``(A, B)`` is *reachable* (every admissible ``σ`` has a ``k`` with ``S_σ(k) = Q^n``),
*controllable* (``Im A^k ⊆ S_σ(k)``), *stabilizable* (for every ``σ`` and ``x_0`` some inputs
give ``x_k → 0``), and ``(C, A)`` *detectable* (every trajectory with zero received outputs
decays): the definitions of Jungers, Kundu, Heemels (2018).

The theorems (proofs: :doc:`/explanation/actuation`).  Fitting: ``Q^n = ker A^n ⊕ Im A^n``,
``A = diag(A_N, A_I)`` with ``A_N`` nilpotent (index ``ν``) and ``A_I`` invertible,
``B = (B_N; B_I)``.

1. *Invertible part.*  ``(A_I, B_I)`` is reachable under ``σ`` at ``k`` iff the dual
   ``(A_I^{-T}, B_I^T)`` is observable under the same ``σ`` at ``k``
   (``S^I_σ(k) = A_I^{k-1} span{A_I^{-t} B_I : σ(t) = 1, t < k}``): same verdict, same worst
   times, same ``max_varpi``.  Under ϖ the residue sets of the dual are those of
   ``(B_I^T, A_I^T)`` reflected (``R -> -R``), so :mod:`verify.decision.decide` decides the
   transposed pair, as sparse as ``A``, and the certificate's pattern is reflected back.
2. *Controllability* holds iff the invertible part is reachable (``Im A^k = Im A^n`` for
   ``k >= ν``); for invertible ``A`` it is reachability.
3. *Reachability, singular A.*  Not reachable iff (a) the invertible part is not reachable or
   (b) some infinite admissible ``σ`` never fills the nilpotent part: every window of the last
   ``ν`` bits has ``span{A_N^j B_N : σ(k-1-j) = 1, j < ν} ≠ Q^m``.  (b) is a finite automaton
   over the windows; its answer does not change for ``ϖ >= 2ν``.
4. *Detectability / stabilizability.*  Let ``(C', A')`` be ``(C_I, A_I)`` (detectability) or the
   dual ``(B_I^T, A_I^{-T})`` (stabilizability), ``L`` its eigenvalue-ratio period, ``N_L``
   the unobservable subspace of ``(C', A'^L)``, ``V_R = {x : A'^a x ∈ N_L, a ∈ R}`` and
   ``G = A'^L`` (detectability) or ``A'^{-L}`` (stabilizability).  The property fails iff some
   ``R ∋ 0`` with cyclic gaps ``<= ϖ + 1`` has ``G`` restricted to ``V_R`` not Schur stable
   (exact characteristic polynomial, :func:`verify.exact.schur.is_schur_stable`); receiving
   exactly at ``R + L Z`` is then the certificate.

Layer: ``verify.actuation``, above :mod:`verify.decision.decide` (the dual observability
decisions), :mod:`verify.exact.schur`, :mod:`verify.exact.primary` and
:mod:`verify.exact.subspaces` (flint only: ``dosbench decide`` stays light).  The independent
checker is :mod:`verify.certify.actuation`.

Examples
--------
>>> from verify.actuation.decide import decide_actuation, max_varpi_actuation
>>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]
>>> e1 = [[1], [0], [0], [0]]
>>> decide_actuation(P4, e1, 0, "reachability").verdict, decide_actuation(P4, e1, 1, "reachability").verdict
('reachable', 'not_reachable')
>>> N2, e2 = [[0, 1], [0, 0]], [[0], [1]]
>>> [decide_actuation(N2, e2, v, "controllability").verdict for v in (0, 5)]
['controllable', 'controllable']
>>> max_varpi_actuation(N2, e2, "reachability"), max_varpi_actuation(N2, e2, "controllability")
(0, 'unbounded')

References
----------
``assump:consecutiveDOS``; Section IV-B3; the paper's conclusion (DoS on the actuation
channel left for future work).  R. M. Jungers, A. Kundu, W. P. M. H. Heemels, *Observability
and controllability analysis of linear systems subject to data losses*, IEEE TAC 63(10), 2018.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from verify.decision.decide import (DEFAULT_MAX_STATES, _primitive_cycle, _primitive_vector,
                                    _vector, decide, max_varpi)
from verify.dos.parameters import check_varpi
from verify.runtime.budget import validate_max_states
from verify.decision.decide import _prepare as _prepare_pair
from verify.exact.matrices import exact_matrix, hstack, identity, matrix_to_strings
from verify.exact.numbers import format_rational
from verify.exact.primary import restriction
from verify.exact.schur import is_schur_matrix
from verify.exact.subspaces import Subspace, image, kernel
from verify.observability.primitives import ACTUATION_MODES, unobservable_subspace
from verify.runtime.budget import checkpoint
from verify.runtime.errors import InputError

__all__ = [
    "VERDICTS",
    "ActuationCertificate",
    "ActuationDecision",
    "Fitting",
    "fitting",
    "validate_actuation_mode",
    "window_attack",
    "decide_actuation",
    "max_varpi_actuation",
    "decide_actuation_with_max_varpi",
    "actuation_document",
]

#: ``mode -> (holds, fails)``: the verdict words of each actuation-channel mode.
VERDICTS = {
    "reachability": ("reachable", "not_reachable"),
    "controllability": ("controllable", "not_controllable"),
    "detectability": ("detectable", "not_detectable"),
    "stabilizability": ("stabilizable", "not_stabilizable"),
}


def validate_actuation_mode(mode: Any) -> str:
    """One of :data:`verify.observability.primitives.ACTUATION_MODES` (else :class:`InputError`).

    >>> validate_actuation_mode("observability")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: mode must be one of reachability, controllability, detectability, stabilizability, got 'observability'
    """
    if not isinstance(mode, str) or mode not in ACTUATION_MODES:
        raise InputError(f"mode must be one of {', '.join(ACTUATION_MODES)}, got {mode!r}")
    return mode


@dataclass(frozen=True)
class ActuationCertificate:
    """A witness that the property fails: ``σ = prefix · cycle^ω`` and what it defeats.

    Attributes
    ----------
    kind : {"functional", "window", "unstable_cycle"}
        ``functional``: ``w ≠ 0`` with ``w^T P = w^T`` and ``w^T D^t P B = 0`` at every received
        ``t`` (``P`` the projector on ``Im A^n`` along ``ker A^n``, ``D`` the Drazin inverse;
        ``A^{-1}`` and ``I`` for invertible ``A``), so ``w^T D^{k-1}`` is a nonzero functional
        vanishing on every ``S_σ(k)``.  ``window``: no window of ``σ`` fills ``ker A^n``.
        ``unstable_cycle``: the one-cycle lifted pair of ``σ`` (from time 0) is not detectable /
        not stabilizable.
    prefix, cycle : str
    w : tuple of Fraction or None
        Only for ``functional``.
    """

    kind: str
    prefix: str
    cycle: str
    w: tuple[Fraction, ...] | None = None

    def to_dict(self) -> dict[str, Any]:
        """``{"kind", "prefix", "cycle", "w"}``, ``w`` as exact strings or null."""
        return {"kind": self.kind, "prefix": self.prefix, "cycle": self.cycle,
                "w": None if self.w is None else [format_rational(v) for v in self.w]}


@dataclass(frozen=True)
class ActuationDecision:
    """Result of :func:`decide_actuation`.

    Attributes
    ----------
    verdict : str
        ``VERDICTS[mode][0]`` (holds) or ``[1]`` (fails).
    mode : str
    varpi, n : int
    invertible : bool
        ``A`` is invertible (then reachability and controllability coincide).
    period : int
        The eigenvalue-ratio period of ``A``.
    certificate : ActuationCertificate or None
        Present exactly when the property fails.
    reason : str
    """

    verdict: str
    mode: str
    varpi: int
    n: int
    invertible: bool
    period: int
    certificate: ActuationCertificate | None
    reason: str

    @property
    def holds(self) -> bool:
        """True when the property holds under ``varpi``."""
        return self.verdict == VERDICTS[self.mode][0]

    def __repr__(self) -> str:
        cert = "" if self.certificate is None else \
            f", certificate sigma = {self.certificate.prefix}({self.certificate.cycle})^w"
        return f"ActuationDecision({self.verdict} under varpi = {self.varpi}, n = {self.n}{cert})"


# -- the Fitting decomposition --------------------------------------------------

@dataclass(frozen=True)
class Fitting:
    """``Q^n = ker A^n ⊕ Im A^n`` in the basis ``T = [T_N | T_I]``: ``T^{-1} A T = diag(A_N, A_I)``."""

    T: flint.fmpq_mat
    Tinv: flint.fmpq_mat
    A_N: flint.fmpq_mat
    A_I: flint.fmpq_mat

    @property
    def m(self) -> int:
        """``dim ker A^n`` (0 for invertible ``A``)."""
        return self.A_N.nrows()

    @property
    def r(self) -> int:
        """``dim Im A^n``."""
        return self.A_I.nrows()

    def split(self, B: flint.fmpq_mat) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
        """``(B_N, B_I)``: the coordinates of the columns of ``B`` in ``T``."""
        X = self.Tinv * B
        m, k = self.m, B.ncols()
        top = flint.fmpq_mat(m, k, [X[i, j] for i in range(m) for j in range(k)])
        bottom = flint.fmpq_mat(self.r, k, [X[i, j] for i in range(m, m + self.r) for j in range(k)])
        return top, bottom

    def nilpotency_index(self) -> int:
        """Least ``ν`` with ``A_N^ν = 0`` (0 when ``ker A^n = {0}``)."""
        if self.m == 0:
            return 0
        P, nu = identity(self.m), 0
        while any(e != 0 for e in P.entries()):
            P, nu = P * self.A_N, nu + 1
        return nu


def fitting(A: flint.fmpq_mat, invertible: bool | None = None) -> Fitting:
    """The Fitting decomposition of ``A`` over Q (exact); ``invertible`` when already known.

    >>> F = fitting(flint.fmpq_mat([[0, 1], [0, 2]]))
    >>> F.m, F.r, F.A_I
    (1, 1, [2])
    """
    n = A.nrows()
    if invertible is None:
        invertible = bool(n) and A.det() != 0
    if n and invertible:            # no nilpotent part, T = I
        return Fitting(identity(n), identity(n), flint.fmpq_mat(0, 0), flint.fmpq_mat(A))
    An = A ** n
    T_N, A_N = restriction(A, kernel(An))
    T_I, A_I = restriction(A, image(An))
    T = hstack([T_N, T_I]) if n else flint.fmpq_mat(0, 0)
    return Fitting(T, T.inv() if n else T, A_N, A_I)


# -- helpers ------------------------------------------------------------------

def _inverse_transpose(M: flint.fmpq_mat) -> flint.fmpq_mat:
    return M.inv().transpose()


def _column(values: Any) -> flint.fmpq_mat:
    vals = [flint.fmpq(v.numerator, v.denominator) for v in values]
    return flint.fmpq_mat(len(vals), 1, vals)


def _functional(F: Fitting, z: tuple[Fraction, ...]) -> tuple[Fraction, ...]:
    """``w`` with ``w^T = [0, z^T] T^{-1}``: the functional ``z`` on ``Im A^n``, zero on ``ker A^n``."""
    col = _column([Fraction(0)] * F.m + list(z))
    return _primitive_vector(_vector(F.Tinv.transpose() * col))


def _pair_matrix(M: Any, name: str, n: int) -> flint.fmpq_mat:
    return exact_matrix(M, name=name, rows=n) if name == "B" else exact_matrix(M, name=name, cols=n)


def _matrices(A: Any, M: Any, mode: str) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    name = "C" if mode == "detectability" else "B"
    from verify.systems.system import System

    if isinstance(A, System):
        if M is not None:
            raise InputError(f"give either a system or the matrices A and {name}, not both")
        M = A.C if name == "C" else A.B
        if M is None:
            raise InputError(f"system {A.name} has no input matrix B: mode {mode} needs it")
        A = A.A
    A = exact_matrix(A, name="A", square=True)
    if M is None:
        raise InputError(f"mode {mode} needs the matrix {name}")
    return A, _pair_matrix(M, name, A.nrows())


def _system_first(A: Any, M: Any, varpi: Any) -> tuple[Any, Any]:
    """``f(system, varpi)`` is ``f(system.A, system.B, varpi)`` (``C`` for detectability)."""
    from verify.systems.system import System

    if isinstance(A, System) and M is not None and not hasattr(M, "__len__"):
        if varpi is not None:
            raise InputError(f"varpi given twice: {M!r} after the system and varpi={varpi!r}")
        return None, M
    return M, varpi


# -- theorem 3: the nilpotent windows -------------------------------------------

def _window_vectors(F: Fitting, B_N: flint.fmpq_mat) -> list[flint.fmpq_mat]:
    nu = F.nilpotency_index()
    out, V = [], B_N
    for _ in range(nu):
        out.append(V)
        V = F.A_N * V
    return out


def window_attack(F: Fitting, B_N: flint.fmpq_mat, varpi: int) -> tuple[str, str] | None:
    """An admissible ``σ = prefix · cycle^ω`` none of whose windows fills ``ker A^n``, or None.

    The state after ``k`` bits is the window ``(σ(k-1), ..., σ(k-ν))`` (missing bits before time
    0 read as 0, which are not losses) and the current run of losses; a state whose window
    spans ``Q^m`` (``m = dim ker A^n``) is forbidden to the attacker.  An infinite path through
    allowed states exists iff a lasso does; the answer for ``ϖ`` is the answer for
    ``min(ϖ, 2ν + 2)`` (theorem 3 of :doc:`/explanation/actuation`).
    """
    m = F.m
    if m == 0:
        return None
    vecs = _window_vectors(F, B_N)
    nu = len(vecs)
    cap = min(varpi, 2 * nu + 2)

    @functools.lru_cache(maxsize=None)
    def good(window: tuple[int, ...]) -> bool:
        cols = [vecs[j] for j in range(nu) if window[j]]
        return bool(cols) and hstack(cols).rank() == m

    def succ(state):
        window, run = state
        for bit in (1, 0):
            nrun = 0 if bit else run + 1
            if nrun > cap:
                continue
            nwin = (bit,) + window[:-1]
            if not good(nwin):
                yield bit, (nwin, nrun)

    start = ((0,) * nu, 0)
    seen, stack, order = {start}, [start], []
    while stack:
        checkpoint({"stage": "actuation: nilpotent windows", "states": len(seen)})
        s = stack.pop()
        order.append(s)
        for _, t in succ(s):
            if t not in seen:
                seen.add(t)
                stack.append(t)
    live = set(seen)
    changed = True
    while changed:                      # greatest fixed point: states with an infinite future
        changed = False
        for s in list(live):
            if not any(t in live for _, t in succ(s)):
                live.discard(s)
                changed = True
    if start not in live:
        return None
    bits, at, where = [], start, {start: 0}
    while True:
        bit, at = next((b, t) for b, t in succ(at) if t in live)
        bits.append(str(bit))
        if at in where:
            i = where[at]
            return "".join(bits[:i]), "".join(bits[i:])
        where[at] = len(bits)


# -- theorem 4: unstable residue sets --------------------------------------------

class _UnstableSearch:
    """Residue sets ``0 ∈ R ⊆ Z_L`` with ``G`` restricted to ``V_R`` not Schur stable."""

    def __init__(self, Ap: flint.fmpq_mat, Cp: flint.fmpq_mat, inverse: bool, L: int):
        self.L = L                      # the period of A (inverted ratios: the same for A^-T)
        self.Ap = Ap
        AL = Ap ** L
        self.N = unobservable_subspace(AL, Cp)
        self.whole = Subspace.full(Ap.nrows())     # V of the empty residue set
        self.G = AL.inv() if inverse else AL
        # U_a = {x : A'^a x in N_L}, computed when the search first reaches the residue a: when
        # G restricted to U_0 = N_L is Schur stable no R is unstable and none is needed
        self._U: dict[int, Subspace] = {0: self.N}
        self._powers = [identity(Ap.nrows())]          # A'^0, A'^1, ...
        self._stable: dict = {}

    def U(self, a: int) -> Subspace:
        """``U_a = {x : A'^a x ∈ N_L}`` (``0 <= a < L``), memoised."""
        if a not in self._U:
            checkpoint({"stage": "actuation: U_a", "period": self.L})
            while len(self._powers) <= a:
                self._powers.append(self.Ap * self._powers[-1])
            self._U[a] = self.N.preimage(self._powers[a])
        return self._U[a]

    def unstable(self, V: Subspace) -> bool:
        key = V.key
        if key not in self._stable:
            checkpoint({"stage": "actuation: Schur test"})
            self._stable[key] = V.is_zero() or is_schur_matrix(restriction(self.G, V)[1])
        return not self._stable[key]

    def find(self, varpi: int) -> list[int] | None:
        L, step = self.L, varpi + 1
        failed: set = set()

        def go(a: int, V: Subspace) -> list[int] | None:
            if L - a <= step:
                return [a]               # the wrap gap closes: R ends here (V already unstable)
            key = (a, V.key)
            if key in failed:
                return None
            for b in range(min(a + step, L - 1), a, -1):
                W = V & self.U(b)
                if self.unstable(W):
                    rest = go(b, W)
                    if rest is not None:
                        return [a] + rest
            failed.add(key)
            return None

        V0 = self.N
        return go(0, V0) if self.unstable(V0) else None

    def max_varpi(self) -> int | str:
        if self.find(self.L - 1) is None:
            return "unbounded"
        if self.find(0) is not None:
            return -1
        lo, hi = 0, self.L - 1
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if self.find(mid) is None:
                lo = mid
            else:
                hi = mid
        return lo


def _reflected(cycle: str) -> str:
    """The pattern receiving at ``-R`` (mod the cycle length) when ``cycle`` receives at ``R``."""
    return cycle[0] + cycle[:0:-1]


def _cycle_of(R: list[int], L: int) -> str:
    bits = ["0"] * L
    for a in R:
        bits[a] = "1"
    return _primitive_cycle("".join(bits))


# -- the decision ---------------------------------------------------------------

@dataclass(frozen=True)
class _Prepared:
    A: flint.fmpq_mat
    M: flint.fmpq_mat
    mode: str
    F: Fitting
    #: The eigenvalue-ratio period of ``A``, from the sensor decision's cached preparation of
    #: ``(A, C)`` or ``(A^T, B^T)``: the period depends only on the set of distinct nonzero
    #: eigenvalues, which ``A``, ``A^T`` and the invertible part ``A_I`` share.
    ratio_period: int

    @functools.cached_property
    def period(self) -> int:
        """The eigenvalue-ratio period of ``A``: that of its invertible part and of the duals
        (inverted ratios have the same orders), taken from the search that needs it anyway."""
        if self.F.r == 0:
            return 1
        if self.mode in ("detectability", "stabilizability"):
            return self.unstable_search.L
        return _prepare_pair(*self.transposed).period

    @functools.cached_property
    def parts(self) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
        """``(M_N, M_I)``: ``B`` split (control modes) or ``C T`` split by columns (detectability)."""
        if self.mode == "detectability":
            CT = self.M * self.F.T
            p, m, r = CT.nrows(), self.F.m, self.F.r
            C_N = flint.fmpq_mat(p, m, [CT[i, j] for i in range(p) for j in range(m)])
            C_I = flint.fmpq_mat(p, r, [CT[i, j] for i in range(p) for j in range(m, m + r)])
            return C_N, C_I
        return self.F.split(self.M)

    @functools.cached_property
    def dual(self) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
        """``(A_I^{-T}, B_I^T)``, the observability dual of the invertible part."""
        return _inverse_transpose(self.F.A_I), self.parts[1].transpose()

    @functools.cached_property
    def transposed(self) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
        """``(A_I^T, B_I^T)``: its residue sets are those of the dual reflected, ``R -> -R``
        (theorem 1': as sparse and integral as ``A``, where ``A^{-T}`` is dense)."""
        return self.F.A_I.transpose(), self.parts[1].transpose()

    @functools.cached_property
    def unstable_search(self) -> _UnstableSearch:
        L = self.ratio_period
        if self.mode == "detectability":
            return _UnstableSearch(self.F.A_I, self.parts[1], inverse=False, L=L)
        Ap, Cp = self.transposed          # V_R of the dual is V_{-R} of (B_I^T, A_I^T)
        return _UnstableSearch(Ap, Cp, inverse=False, L=L)


def _prepare(A: flint.fmpq_mat, M: flint.fmpq_mat, mode: str) -> _Prepared:
    # the sensor decision's cached preparation of the pair it will search anyway ((A^T, B^T),
    # or (A, C)) knows whether A is invertible: a 512 x 512 determinant is not paid twice
    pair = (A, M) if mode == "detectability" else (A.transpose(), M.transpose())
    prepared = _prepare_pair(*pair)
    return _Prepared(A, M, mode, fitting(A, prepared.invertible), prepared.period)


def _decide(p: _Prepared, varpi: int, max_states: int) -> ActuationDecision:
    mode, F = p.mode, p.F
    holds, fails = VERDICTS[mode]
    common = dict(mode=mode, varpi=varpi, n=p.A.nrows(), invertible=F.m == 0)
    where = "" if F.m == 0 else f" (the invertible part Im A^n, dimension {F.r})"
    if mode in ("detectability", "stabilizability"):
        if F.r == 0:
            return ActuationDecision(holds, certificate=None, period=1, reason=(
                "A is nilpotent: every trajectory reaches 0 by time n"), **common)
        search = p.unstable_search
        common["period"] = search.L
        R = search.find(varpi)
        G = "A'^L" if mode == "detectability" else "A'^(-L)"
        pair = "(C, A)" if mode == "detectability" else "the dual (B^T, A^-T)"
        if R is None:
            return ActuationDecision(holds, certificate=None, reason=(
                f"{pair}{where}: L = {search.L}, dim N_L = {search.N.dim}; for every R containing 0 "
                f"with cyclic gaps <= varpi + 1 = {varpi + 1}, {G} restricted to V_R = "
                "{x : A'^a x in N_L, a in R} is Schur stable (exact Schur-Cohn test)"), **common)
        if mode == "stabilizability":
            R = sorted((-a) % search.L for a in R)     # back from (B^T, A^T) to the dual
        cycle = _cycle_of(R, search.L)
        return ActuationDecision(fails, certificate=ActuationCertificate("unstable_cycle", "", cycle),
                                 reason=(f"{pair}{where}: L = {search.L}, R = {R} has cyclic gaps <= "
                                         f"{varpi + 1} and {G} restricted to V_R is not Schur stable: "
                                         "receiving exactly at R + LZ, a trajectory that does not "
                                         "decay stays hidden (or cannot be steered to 0)"), **common)
    common["period"] = 1
    if F.r > 0:
        d = decide(*p.transposed, varpi, max_states=max_states)
        common["period"] = d.period      # the eigenvalue ratios of A^T are those of A
        if not d.observable:
            c = d.certificate
            w = _functional(F, c.x0)
            cycle = _reflected(c.cycle)
            return ActuationDecision(fails, certificate=ActuationCertificate("functional", c.prefix,
                                                                             cycle, w),
                                     reason=(f"the dual (A^-T, B^T){where} is not observable under "
                                             f"varpi = {varpi} (period {d.period}): w^T A^-t B = 0 at "
                                             "every received t, so w^T A^-(k-1) vanishes on S_sigma(k) "
                                             "for every k"), **common)
    if mode == "reachability" and F.m > 0:
        B_N = p.parts[0]
        found = window_attack(F, B_N, varpi)
        if found is not None:
            prefix, cycle = found
            return ActuationDecision(fails, certificate=ActuationCertificate("window", prefix, cycle),
                                     reason=(f"A is singular (dim ker A^n = {F.m}, nilpotency index "
                                             f"{F.nilpotency_index()}): no window of the last bits of "
                                             "sigma spans ker A^n, so S_sigma(k) never projects onto "
                                             "it"), **common)
        return ActuationDecision(holds, certificate=None, reason=(
            f"the invertible part is reachable (its dual is observable under varpi = {varpi}) and "
            "every admissible sigma has a window of the last bits that fills ker A^n"), **common)
    if F.r == 0:
        return ActuationDecision(holds, certificate=None, reason=(
            "A is nilpotent: Im A^k = {0} for k >= n, so every state is steered to 0"), **common)
    return ActuationDecision(holds, certificate=None, reason=(
        f"the dual (A^-T, B^T){where} is observable under varpi = {varpi}"
        + ("" if F.m == 0 else ", and Im A^k = Im A^n for k >= n")), **common)


def _max_varpi(p: _Prepared, max_states: int) -> int | str:
    mode, F = p.mode, p.F
    if mode in ("detectability", "stabilizability"):
        return "unbounded" if F.r == 0 else p.unstable_search.max_varpi()
    best: int | str = "unbounded" if F.r == 0 else max_varpi(*p.transposed, max_states=max_states)
    if mode == "reachability" and F.m > 0:
        B_N = p.parts[0]
        nu = F.nilpotency_index()
        top = 2 * nu + 2
        if window_attack(F, B_N, top) is None:
            window: int | str = "unbounded"
        elif window_attack(F, B_N, 0) is not None:
            window = -1
        else:
            lo, hi = 0, top
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if window_attack(F, B_N, mid) is None:
                    lo = mid
                else:
                    hi = mid
            window = lo
        if best == "unbounded":
            best = window
        elif window != "unbounded":
            best = min(best, window)
    return best


def decide_actuation(A: Any, M: Any = None, varpi: int | None = None,
                     mode: str = "controllability", *,
                     max_states: int = DEFAULT_MAX_STATES) -> ActuationDecision:
    """Decide reachability, controllability, stabilizability of ``(A, B)`` or detectability of ``(C, A)``.

    Parameters
    ----------
    A : matrix
        ``n x n``, exact (anything :func:`verify.exact.matrices.exact_matrix` accepts).
    M : matrix
        ``B`` (``n x m``) for reachability, controllability, stabilizability; ``C`` (``p x n``)
        for detectability.  Or one :class:`verify.systems.system.System` in the place of ``A``
        (its ``B`` or ``C``), then ``decide_actuation(system, varpi, mode)``.
    varpi : int
        At most ``varpi`` consecutive lost packets.
    mode : {"reachability", "controllability", "detectability", "stabilizability"}
    max_states : int, keyword-only
        Search states of the dual observability decision.

    Returns
    -------
    ActuationDecision
        With an :class:`ActuationCertificate` when the property fails.

    Raises
    ------
    InputError, DimensionError, ParseError
        Bad arguments or matrices.
    BudgetExhausted
        A search ran out of states, or an enclosing time limit passed.

    See Also
    --------
    max_varpi_actuation, verify.actuation.worst_time.worst_case_time_actuation,
    verify.certify.actuation.check_actuation_document

    References
    ----------
    ``assump:consecutiveDOS``; Jungers, Kundu, Heemels (2018).

    Examples
    --------
    >>> [decide_actuation([[2, 0], [0, "1/2"]], B, 3, "stabilizability").verdict for B in ([[1], [0]], [[0], [1]])]
    ['stabilizable', 'not_stabilizable']
    >>> decide_actuation([[2, 0], [0, "1/2"]], [[0], [1]], 3, "controllability").certificate.to_dict()
    {'kind': 'functional', 'prefix': '', 'cycle': '1', 'w': ['1', '0']}
    >>> decide_actuation([[0, 1], [-1, 0]], [[1, 0]], 1, "detectability").certificate.cycle
    '10'
    >>> from verify.systems.files import load_system
    >>> decide_actuation(load_system("circulant4"), 1, mode="reachability")
    ActuationDecision(not_reachable under varpi = 1, n = 4, certificate sigma = (10)^w)
    """
    mode = validate_actuation_mode(mode)
    M, varpi = _system_first(A, M, varpi)
    A, M = _matrices(A, M, mode)
    if varpi is None:
        raise InputError("decide_actuation needs varpi (the largest number of consecutive losses)")
    varpi = check_varpi(varpi)
    return _decide(_prepare(A, M, mode), varpi, validate_max_states(max_states))


def max_varpi_actuation(A: Any, M: Any = None, mode: str = "controllability", *,
                        max_states: int = DEFAULT_MAX_STATES) -> int | str:
    """The largest ``ϖ`` under which the property holds (``"unbounded"``, or ``-1`` if never).

    Every property is monotone in ``ϖ`` (more admissible patterns can only defeat it).

    Examples
    --------
    >>> max_varpi_actuation([[0, 1], [1, 0]], [[0], [1]], "reachability")   # dual of the swap
    0
    >>> max_varpi_actuation([[0, 1], [-1, 0]], [[1, 0]], "detectability")
    0
    >>> from verify.systems.files import load_system
    >>> max_varpi_actuation(load_system("batch_reactor"), mode="stabilizability")
    'unbounded'
    """
    mode = validate_actuation_mode(mode)
    A, M = _matrices(A, M, mode)
    return _max_varpi(_prepare(A, M, mode), validate_max_states(max_states))


def decide_actuation_with_max_varpi(A: Any, M: Any, varpi: int | None, mode: str, *,
                                    max_states: int = DEFAULT_MAX_STATES
                                    ) -> tuple[ActuationDecision, int | str]:
    """``max_varpi`` and the decision at ``varpi`` (or at ``max_varpi + 1``; at
    ``max(L - 1, 1)`` when unbounded), as ``dosbench decide`` reports them.

    >>> d, best = decide_actuation_with_max_varpi([[0, 1], [1, 0]], [[0], [1]], None, "reachability")
    >>> best, d.varpi, d.verdict, d.certificate.cycle
    (0, 1, 'not_reachable', '10')
    """
    mode = validate_actuation_mode(mode)
    A, M = _matrices(A, M, mode)
    max_states = validate_max_states(max_states)
    if varpi is not None:
        varpi = check_varpi(varpi)
    p = _prepare(A, M, mode)
    best = _max_varpi(p, max_states)
    if varpi is None:
        varpi = max(p.period - 1, 1) if best == "unbounded" else best + 1
    return _decide(p, varpi, max_states), best


def actuation_document(decision: ActuationDecision, A: Any, M: Any, *, system: str | None = None,
                       max_varpi: int | str | None = None, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide --mode MODE --json`` (schema ``decide-actuation``).

    >>> d = decide_actuation([[0, 1], [1, 0]], [[0], [1]], 1, "reachability")
    >>> doc = actuation_document(d, [[0, 1], [1, 0]], [[0], [1]])
    >>> doc["kind"], doc["verdict"], doc["max_varpi"], doc["certificate"]["w"], "C" in doc
    ('actuation', 'not_reachable', 0, ['1', '0'], False)
    """
    mode = decision.mode
    A, M = _matrices(A, M, mode)
    if max_varpi is None:
        max_varpi = _max_varpi(_prepare(A, M, mode), DEFAULT_MAX_STATES)
    name = "C" if mode == "detectability" else "B"
    return {
        "kind": "actuation",
        "system": system,
        "n": decision.n,
        ("outputs" if name == "C" else "inputs"): M.nrows() if name == "C" else M.ncols(),
        "mode": mode,
        "varpi": decision.varpi,
        "verdict": decision.verdict,
        "period": decision.period,
        "max_varpi": max_varpi,
        "certificate": None if decision.certificate is None else decision.certificate.to_dict(),
        "seconds": seconds,
        "A": matrix_to_strings(A),
        name: matrix_to_strings(M),
        "invertible": decision.invertible,
        "reason": decision.reason,
    }


