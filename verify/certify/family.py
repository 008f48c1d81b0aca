"""Independent re-check of a ``dosbench decide FAMILY --json`` document (``dosbench certify``).

Layer: ``verify``, beside :mod:`verify.certify.point` (which validates the schema and checks the
single-plant certificates embedded in the document).  Nothing of :mod:`verify.family.decide` or of the
decision search of :mod:`verify.observability.decide` is imported: this module recomputes what it needs with
*other algorithms*, sharing only the exact primitives (the expression parser and polynomial
forms of :mod:`verify.symbolic.exceptional`, restriction of scalars and real roots of
:mod:`verify.exact.algebraic`, the period of :mod:`verify.exact.periods`, the residue-layer enumeration
and certificate checks of :mod:`verify.certify.point`).

What a document that passes has been shown to satisfy
------------------------------------------------------
Write ``K = Q(p)``, ``P_A, P_C`` the polynomial forms, ``χ = det(λI - P_A) = λ^z χ̃``,
``n' = n - z``, ``L`` the eigenvalue-ratio period over ``K``, and (as in
:mod:`verify.family.decide`) ``M_R`` the chain matrices of the subsets ``0 ∈ R ⊆ Z_L`` (rows
``P_C P_A^{a + L t} T``, ``a ∈ R``, ``t < n``; ``T`` a basis of ``Im A^n`` over ``K`` in
reconstructability mode when ``z > 0``, else ``I``).  A point is *regular* when (i) its zero
eigenvalue has multiplicity ``z``, (ii) every root-of-unity ratio of its nonzero eigenvalues has
an order dividing ``L``, (iii) every ``M_R`` (and ``T``; ``O(C, A)`` in observability mode with
``z > 0``) has its rank over ``K``.  Theorem B of :mod:`verify.family.decide` (whose proof applies
verbatim to *all* ``2^{L-1}`` chains, without its memoisation) says that at a regular point the
answer is the one over ``K``.  Here every generic quantity is established without that module:

* *identically zero* is decided by evaluation: a polynomial of degree ``<= D`` in each variable
  vanishing on a grid ``{0, ..., D}^s`` is zero (induction on ``s``).  The generic rank of a
  matrix whose entries have degree ``<= e`` is the largest rank on the grid ``{0, ..., c e}^s``
  (``c`` its number of columns): a larger rank would give a nonzero minor of degree ``<= c e``
  vanishing on the grid.  ``z``: the first coefficient of ``χ`` not identically zero.
* *orders*: ``Q_m = ∏_{i,j} λ_j^{φ(m)} Φ_m(λ_i/λ_j)`` over the roots of ``χ̃`` is a polynomial in
  ``p`` (symmetric in the roots) of degree ``<= n'^2 φ(m) e`` in each variable (``|λ| = O(|p|^e)``
  by Fujiwara's bound, ``e`` the largest degree of an entry of ``P_A``), and ``Q_m ≡ 0`` iff some
  ratio over ``K`` is a primitive ``m``-th root of unity.  Its value at a point is computed from
  the companion matrix ``F`` of ``χ̃``: ``F ⊗ F^{-1}`` has the eigenvalues ``λ_i/λ_j``, so
  ``Q_m = ± Res(Φ_m, charpoly(F ⊗ F^{-1})) · χ̃(0)^{n' φ(m)}`` (a fixed sign), and, where
  ``χ̃(0) = 0``, ``Q_m = det Σ_t h_t (F ⊗ I)^t (I ⊗ F)^{φ - t}`` (``Φ_m = Σ h_t ω^t``; the two
  factors commute with joint eigenvalues ``(λ_i, λ_j)``).  The generic orders are the orders at
  the document's generic point ``p*`` with ``Q_m ≡ 0`` (generic orders persist at every point
  with ``c_z ≠ 0``), and (ii) holds at a point iff its orders are generic ones.

**Claims checked.**  (1) The schema (:func:`verify.certify.point.validate_family_document`; exit
2 when malformed).  (2) The generic answer: ``p*`` is regular by the tests above, the embedded
certificate is the plant of the family at ``p*`` and passes
:func:`verify.certify.point.check_point_document` (its verdict and ``max_varpi`` recomputed by the
residue-layer enumeration, its period recomputed), and ``generic`` repeats it, with ``L`` as
period; by Theorem B this is the answer over ``K``.  (3) Every exceptional point: exact value of
degree ``<= d`` in the box, off the poles, listed once; its certificate is the realization of the
family at the point (restriction of scalars, recomputed) and passes ``check_document``; its
answer differs from the generic one.  (4) One parameter, *completeness*: a candidate set
containing every irregular point of degree ``<= d`` is recomputed by interpolation -- ``c_z``;
``Q_m`` for every ``m >= 2`` with ``φ(m) <= d n'(n' - 1)`` (the coarse bound of Theorem C) that is
not identically zero; ``g_M = det(U M V)`` for *every* chain matrix (no memoisation), ``T``, or
``O(C, A)``, with random integer ``U, V`` such that ``g_M ≢ 0`` (by Cauchy-Binet ``g_M`` is a
combination of the ``r x r`` minors, so the gcd ``D`` of Theorem C (c) divides it) -- and every
real root of degree ``<= d`` in the box off the poles is either listed or shown, by the
residue-layer enumeration at the point, to have the generic answer.  A document that drops an
exceptional point is rejected.  (5) A few random rational points (seeded by the document): not
listed (one parameter) or off the listed hypersurfaces (several), their answer is the generic
one, or (several parameters) they are shown irregular.  ``higher_degree_candidates``,
``statistics``, ``reason``, ``seconds`` are informational (noted), and so is
``exceptional_conditions`` with one parameter.  A document with several parameters must say
``complete: false`` (its points are not enumerated); its ``exceptional_conditions`` are checked
by (6).

**(6) Several parameters: completeness of the exceptional conditions.**  Claim (what certify's
``complete: true`` means for ``s >= 2`` parameters): *every real point of degree ``<= d`` in the
box, off the poles, where the answer differs from the generic one lies on a listed hypersurface
or in a real algebraic set of dimension ``<= s - 2``.*  Certify recomputes a set of candidate
hypersurfaces by exact tensor interpolation on grids ``{0..D}^s`` (a polynomial of degree
``<= D`` in each variable is determined by its values there): ``c_z``; ``Q_m`` for every
``m >= 2`` with ``φ(m) <= d n'(n' - 1)`` that is not identically zero (at points with
``χ̃(0) != 0`` the companion formula of (2) gives ``(-1)^{φ(m) n'^2} Q_m``, corrected); and
``g_M = det(U M V)`` for every matrix ``M`` of (2) (random integer ``U, V`` with ``g_M ≢ 0``).
*Proof of the claim when every irreducible factor ``f`` of these polynomials (poles and listed
factors aside) passes one of the tests below.*  Let ``p`` be such a real point.  If ``p`` is
regular (i)-(iii) its answer is generic (Theorem B).  Otherwise: (i) fails, so ``c_z(p) = 0``;
or (ii) fails with a ratio of order ``m``, ``m`` not generic, and ``φ(m) <= d n'(n' - 1)`` (the
ratio lies in a field of degree ``<= d n'(n' - 1)`` over ``Q``), so ``Q_m(p) = 0``, where
``Q_m ≢ 0``; or (iii) fails for some ``M`` of rank ``r``: every ``r x r`` minor vanishes at ``p``,
so ``g_M(p) = 0`` (Cauchy-Binet).  In each case ``p`` lies on ``V(f)`` for a candidate factor
``f``.  If ``f`` is listed, done.  Test 1 (``s = 2``): the real zeros of ``f`` are finite
(:func:`_real_curve_is_finite`: a one-level cylindrical decomposition by the real roots of
``lc_y(f) Res_y(f, ∂f/∂y)``), a set of dimension ``0 = s - 2``.  Test 2: ``f = h p_j + g`` is of
degree 1 in some ``p_j``; on ``V(f)`` minus ``V(h)`` the family is the family ``F_f`` in the
other ``s - 1`` parameters with forms ``h^{e} P(p', -g/h)`` (nonzero scalar multiples: same ratios,
kernels and ranks); certify finds a rational point of ``V(f)`` in the box, off the poles, that is
regular for ``F_f`` by the tests of (2), so by Theorem B applied to ``F_f`` its answer is the
answer at every regular point of ``F_f``, and if that is the generic answer of the family the
points of ``V(f)`` where the answer differs lie in ``V(f) ∩ V(h)`` or among the irregular points
of ``F_f``: proper algebraic subsets of the irreducible ``V(f)``, of dimension ``<= s - 2``.  If
instead the answer differs there, it differs on the nonempty Zariski-open set of regular points of
``F_f`` in ``V(f)``, a set of dimension ``s - 1`` that the document does not list: the document
is **rejected** (``diag_ab`` without ``a + b``: ``max_varpi = 0`` on it).  A factor that passes
neither test leaves the claim unproven: ``complete: false`` with the reason (as when the grids
exceed :data:`MAX_SEVERAL_EVALUATIONS` evaluations or the time limit runs out first).  The
brute-force check is ``tests/verify/family/test_family.py::test_several_parameter_completeness_against_brute_force``.

Examples
--------
>>> from verify.systems.files import load_system
>>> from verify.family.decide import decide_family, family_document
>>> doc = family_document(decide_family(load_system("oscillator_k", allow_parameters=True), degree=1))
>>> check_family_document(doc)
[]
>>> del doc["exceptional_points"][1]                     # drop k = 0
>>> check_family_document(doc)
['the document omits the exceptional value k = 0 (max_varpi = 0 there, generic max_varpi = unbounded; cause: eigenvalue ratio of order 2)']
"""

from __future__ import annotations

import hashlib
import json
import math
import random
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Sequence

import flint

from verify.runtime.budget import checkpoint
from verify.runtime.errors import InputError
from verify.exact.matrices import companion_matrix, kronecker

__all__ = ["check_family_document", "family_from_document", "RANDOM_POINTS", "MAX_CERTIFY_CHAINS",
           "MAX_SEVERAL_EVALUATIONS"]

#: Random rational points at which the generic claim is re-checked.
RANDOM_POINTS = 3
#: Most chains ``2^{L-1}`` the completeness check enumerates (beyond: not checked, exit 3).
MAX_CERTIFY_CHAINS = 4096
#: Most grid evaluations of the several-parameter completeness check (beyond: not made,
#: ``complete`` false).
MAX_SEVERAL_EVALUATIONS = 60_000


# ----------------------------------------------------------------------------- the family

def family_from_document(doc: dict):
    """The :class:`verify.systems.parametric.ParametricSystem` a family document describes (parsed strictly)."""
    from verify.systems.parametric import parse_parametric_system

    params = {}
    for name in doc["parameters"]:
        bounds = doc["box"][name]
        params[name] = {k: v for k, v in bounds.items() if v is not None}
    data = {"name": doc["system"] or "family", "parameters": params, "A": doc["A"], "C": doc["C"]}
    if doc["B"] is not None:
        data["B"] = doc["B"]
    return parse_parametric_system(data, source="document")


def _q(v: Fraction) -> flint.fmpq:
    return flint.fmpq(v.numerator, v.denominator)


class _Evaluator:
    """The polynomial forms ``P_A``, ``P_C`` at rational points (exact, cached conversions)."""

    def __init__(self, family):
        from verify.symbolic.exceptional import polynomial_form

        self.names = tuple(family.parameter_names)
        self.n = family.n
        self.p = family.outputs
        PA, _ = polynomial_form(family.A)
        PC, _ = polynomial_form(family.C)
        qctx = flint.fmpq_mpoly_ctx.get(self.names, "lex")
        self._A = [[qctx.from_dict({m: int(c) for m, c in f.to_dict().items()}) for f in row] for row in PA]
        self._C = [[qctx.from_dict({m: int(c) for m, c in f.to_dict().items()}) for f in row] for row in PC]
        self.eA = max((int(f.total_degree()) for row in PA for f in row if not f.is_zero()), default=0)
        self.eC = max((int(f.total_degree()) for row in PC for f in row if not f.is_zero()), default=0)

    def at(self, point: Sequence[Fraction]) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
        vals = [_q(Fraction(v)) for v in point]

        def ev(f):
            return f(*vals) if not f.is_zero() else flint.fmpq(0)

        A = flint.fmpq_mat(self.n, self.n, [ev(f) for row in self._A for f in row])
        C = flint.fmpq_mat(self.p, self.n, [ev(f) for row in self._C for f in row])
        return A, C


class _OnHypersurface(_Evaluator):
    """The family on ``f = h p_j + g = 0`` (``h, g`` free of ``p_j``), parametrized by the other
    parameters ``p'``: ``p_j = -g/h``.  Its polynomial forms are ``h^{e_A} P_A(p', -g/h)`` and
    ``h^{e_C} P_C(p', -g/h)``, polynomials in ``p'``; where ``h(p') != 0`` they are the family's
    forms at the point times the nonzero scalars ``h^{e_A}``, ``h^{e_C}``, which change no
    eigenvalue ratio, zero multiplicity, kernel or rank, hence no answer."""

    def __init__(self, base: _Evaluator, j: int, h, g):
        self.base, self.j = base, j
        self.names = tuple(nm for i, nm in enumerate(base.names) if i != j)
        self.n, self.p = base.n, base.p
        self.ctx = flint.fmpq_mpoly_ctx.get(self.names, "lex")
        self.h = self._drop(h)
        self.g = self._drop(g)
        eA = max((int(f.degrees()[j]) for row in base._A for f in row if not f.is_zero()), default=0)
        eC = max((int(f.degrees()[j]) for row in base._C for f in row if not f.is_zero()), default=0)
        self._A = [[self._substitute(f, max(eA, 0)) for f in row] for row in base._A]
        self._C = [[self._substitute(f, max(eC, 0)) for f in row] for row in base._C]
        self.eA = max((int(f.total_degree()) for row in self._A for f in row if not f.is_zero()), default=0)
        self.eC = max((int(f.total_degree()) for row in self._C for f in row if not f.is_zero()), default=0)

    def _drop(self, f):
        return self.ctx.from_dict({tuple(e for i, e in enumerate(m) if i != self.j): c
                                   for m, c in f.to_dict().items()})

    def _substitute(self, f, E: int):
        out = self.ctx.from_dict({})
        if f.is_zero():
            return out
        minus_g = -self.g
        for m, c in f.to_dict().items():
            k = m[self.j]
            rest = self.ctx.from_dict({tuple(e for i, e in enumerate(m) if i != self.j): c})
            out = out + rest * minus_g ** k * self.h ** (E - k)
        return out

    def point(self, q: Sequence[Fraction]) -> list[Fraction] | None:
        """The family's parameter point over ``q`` (None where ``h(q) = 0``)."""
        vals = [_q(Fraction(v)) for v in q]
        hv = self.h(*vals)
        if hv == 0:
            return None
        pj = -(self.g(*vals) if not self.g.is_zero() else flint.fmpq(0)) / hv
        out = [Fraction(v) for v in q]
        out.insert(self.j, Fraction(int(pj.p), int(pj.q)))
        return out


def _grid(D: int, s: int) -> list[tuple[int, ...]]:
    import itertools

    return list(itertools.product(range(D + 1), repeat=s))


def _charpoly_coeffs(A: flint.fmpq_mat) -> list[flint.fmpq]:
    return list(A.charpoly().coeffs())


def _interpolate(x0: int, ys: list[Any]) -> flint.fmpq_poly:
    """The polynomial of degree ``< len(ys)`` with the values ``ys`` at ``x0, x0 + 1, ...``.

    Newton's forward differences: ``p(x) = Σ_j Δ^j y_0 binom(x - x0, j)``, expanded exactly.

    >>> _interpolate(3, [1, 1, 1])
    1
    """
    d = [flint.fmpq(y) for y in ys]
    diffs = []
    while d:
        checkpoint({"stage": "certify: interpolation"})
        diffs.append(d[0])
        d = [d[i + 1] - d[i] for i in range(len(d) - 1)]
    p = flint.fmpq_poly([diffs[-1]])
    for j in range(len(diffs) - 2, -1, -1):
        p = p * flint.fmpq_poly([-(x0 + j), 1]) / (j + 1) + diffs[j]
    return p


def _q_values(reduced: list[flint.fmpq], orders: Sequence[int]) -> dict[int, flint.fmpq]:
    """``Q_m`` at one point (up to a fixed sign) for each ``m``, from ``χ̃`` (low-to-high coefficients)."""
    nr = len(reduced) - 1
    if nr == 0:
        return {m: flint.fmpq(1) for m in orders}
    F = companion_matrix(flint.fmpq_poly(reduced))
    c0 = reduced[0]
    out = {}
    if c0 != 0:
        # ((-1)^n' c0)^n' charpoly(F ⊗ F^-1) = ∏_{i,j} (λ_j ω - λ_i): integer coefficients when χ̃ is
        W = kronecker(F, F.inv())
        P = flint.fmpq_poly(W.charpoly().coeffs()) * ((-1) ** nr * c0) ** nr
        Pz = P.numer() if P.denom() == 1 else None
        for m in orders:
            if Pz is not None:
                out[m] = flint.fmpq(flint.fmpz_poly.cyclotomic(m).resultant(Pz))
            else:
                out[m] = flint.fmpq_poly(flint.fmpz_poly.cyclotomic(m)).resultant(P)
        return out
    I = flint.fmpq_mat(nr, nr)
    for i in range(nr):
        I[i, i] = 1
    X, Y = kronecker(F, I), kronecker(I, F)
    for m in orders:
        h = flint.fmpz_poly.cyclotomic(m).coeffs()
        phi = len(h) - 1
        Xp = [None] * (phi + 1)
        Yp = [None] * (phi + 1)
        Xp[0] = Yp[0] = kronecker(I, I)
        for t in range(1, phi + 1):
            Xp[t] = Xp[t - 1] * X
            Yp[t] = Yp[t - 1] * Y
        H = flint.fmpq_mat(nr * nr, nr * nr)
        for t, c in enumerate(h):
            if c != 0:
                H = H + (Xp[t] * Yp[phi - t]) * flint.fmpq(int(c))
        out[m] = H.det()
    return out


def _orders_up_to(bound: int) -> list[int]:
    return [m for m in range(2, 2 * bound * bound + 3) if int(flint.fmpz(m).euler_phi()) <= bound]


# ----------------------------------------------------------------------------- generic data

@dataclass
class _Matrix:
    """A matrix of the family 𝓜: a builder at rational points, an entry-degree bound, its generic rank."""

    label: str
    build: Callable[[Any, Any], flint.fmpq_mat]      # (A(x), C(x)) of the polynomial forms -> matrix
    degree: int
    columns: int
    rank: int = -1


@dataclass
class _Generic:
    z: int
    nred: int
    orders: set
    period: int
    matrices: list = field(default_factory=list)


def _powers_rows(A, C, exponents, T=None):
    rows = []
    cache = {}
    top = max(exponents)
    cur = flint.fmpq_mat(A.nrows(), A.nrows())
    for i in range(A.nrows()):
        cur[i, i] = 1
    for j in range(top + 1):
        cache[j] = cur
        cur = cur * A
    for j in exponents:
        M = C * cache[j]
        if T is not None:
            M = M * T
        rows.append(M)
    out = flint.fmpq_mat(sum(M.nrows() for M in rows), rows[0].ncols())
    r = 0
    for M in rows:
        for i in range(M.nrows()):
            for k in range(M.ncols()):
                out[r, k] = M[i, k]
            r += 1
    return out


def _select_columns(M: flint.fmpq_mat, cols: list[int]) -> flint.fmpq_mat:
    out = flint.fmpq_mat(M.nrows(), len(cols))
    for i in range(M.nrows()):
        for k, j in enumerate(cols):
            out[i, k] = M[i, j]
    return out


def _pivot_columns(M: flint.fmpq_mat) -> list[int]:
    R, r = M.rref()
    cols = []
    for i in range(r):
        j = 0
        while R[i, j] == 0:
            j += 1
        cols.append(j)
    return cols


class _Checker:
    """The generic data of a family (identically-zero tests on grids / by interpolation)."""

    def __init__(self, family, mode: str, ev: "_Evaluator | None" = None):
        self.family = family
        self.mode = mode
        self.ev = _Evaluator(family) if ev is None else ev
        self.names = self.ev.names
        self.s = len(self.names)
        self.n = family.n

    # -- (i) zero eigenvalues
    def zero_multiplicity(self) -> int:
        """``z``: the first coefficient of ``χ`` not identically zero (grid of degree ``n e``)."""
        D = self.n * self.ev.eA
        pts = _grid(D, self.s)
        nonzero = [False] * (self.n + 1)
        for x in pts:
            checkpoint({"stage": "certify: characteristic polynomial"})
            A, _ = self.ev.at(x)
            for j, c in enumerate(_charpoly_coeffs(A)):
                if c != 0:
                    nonzero[j] = True
        return next(j for j, v in enumerate(nonzero) if v)

    # -- (iii) the matrices
    def matrices(self, z: int, period: int, at_point: Sequence[Fraction]) -> list[_Matrix]:
        n = self.n
        eA, eC = self.ev.eA, self.ev.eC
        if self.mode == "observability" and z > 0:
            return [_Matrix("observability matrix of (C, A)",
                            lambda A, C: _powers_rows(A, C, list(range(n))), eC + (n - 1) * eA, n)]
        nred = n - z
        if nred == 0:
            return []
        out: list[_Matrix] = []
        cols = None
        if z > 0:
            A0, _ = self.ev.at(at_point)
            cols = _pivot_columns(A0 ** n)
            if len(cols) != nred:
                raise _Irregular(f"A^n has rank {len(cols)} at the generic point, not n - z = {nred}")
            out.append(_Matrix("basis of Im A^n", lambda A, C, cols=cols: _select_columns(A ** n, cols),
                               n * eA, nred))
        count = 1 << (period - 1)
        if count > MAX_CERTIFY_CHAINS:
            raise _TooLarge(f"the period L = {period} gives {count} chains (certify enumerates at most "
                            f"{MAX_CERTIFY_CHAINS})")
        for mask in range(count):
            R = [0] + [a for a in range(1, period) if mask >> (a - 1) & 1]
            exps = [a + period * t for a in R for t in range(n)]
            top = max(exps)

            def build(A, C, exps=exps, cols=cols):
                T = None if cols is None else _select_columns(A ** n, cols)
                return _powers_rows(A, C, exps, T)

            deg = eC + top * eA + (n * eA if cols is not None else 0)
            out.append(_Matrix(f"chain R = {{{', '.join(map(str, R))}}}", build, deg,
                               nred if cols is not None else n))
        return out

    def generic_rank(self, M: _Matrix) -> int:
        """The largest rank on the grid ``{0..c e}^s``: the rank over ``K``."""
        D = M.columns * M.degree
        best = 0
        for x in _grid(D, self.s):
            checkpoint({"stage": "certify: generic ranks", "matrix": M.label})
            A, C = self.ev.at(x)
            best = max(best, M.build(A, C).rank())
            if best == M.columns:
                break
        return best

    # -- (ii) orders
    def reduced_charpoly_at(self, x, z: int) -> list[flint.fmpq]:
        A, _ = self.ev.at(x)
        return _charpoly_coeffs(A)[z:]

    def identically_zero_order(self, m: int, z: int) -> bool:
        """``Q_m ≡ 0`` (grid of degree ``n'^2 φ(m) e``)."""
        nred = self.n - z
        D = nred * nred * int(flint.fmpz(m).euler_phi()) * self.ev.eA
        for x in _grid(D, self.s):
            checkpoint({"stage": "certify: generic orders", "order": m})
            if _q_values(self.reduced_charpoly_at(x, z), [m])[m] != 0:
                return False
        return True


class _Irregular(Exception):
    pass


class _TooLarge(Exception):
    pass


# ----------------------------------------------------------------------------- answers at points

def _answer(A: flint.fmpq_mat, C: flint.fmpq_mat, mode: str, varpi: int | None) -> Any:
    """The verdict under ``varpi`` or ``max_varpi``, by the residue-layer enumeration (not the search)."""
    from verify.certify.point import _Verdicts
    from verify.exact.periods import eigenvalue_ratio_period

    period = eigenvalue_ratio_period(A)
    verdicts = _Verdicts(A, C, mode, period)
    if varpi is not None:
        return "observable" if verdicts.observable(varpi) else "not_observable"
    top = verdicts.top
    if verdicts.observable(top):
        return "unbounded"
    if not verdicts.observable(0):
        return -1
    lo, hi = 0, top
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if verdicts.observable(mid):
            lo = mid
        else:
            hi = mid
    return lo


def _key(entry: dict, varpi: int | None) -> Any:
    return entry["max_varpi"] if varpi is None else entry["verdict"]


def _realization(family, point: dict):
    """The rational plant of the family at ``point`` (:meth:`ParametricSystem.at`: restriction of
    scalars at an algebraic point, InputError at a pole)."""
    system = family.at(point)
    return system.A, system.C


def _same_plant(cert: dict, A, C) -> bool:
    from verify.exact.matrices import exact_matrix

    try:
        return exact_matrix(cert["A"]) == A and exact_matrix(cert["C"]) == C
    except ValueError:
        return False


# ----------------------------------------------------------------------------- the check

def check_family_document(doc: dict, *, notes: list[str] | None = None,
                          check_max_varpi: bool = True, status: dict | None = None) -> list[str]:
    """Problems with a family document (empty list = every checked claim holds).

    See the module docstring for what is established.  ``notes`` receives the claims that are
    informational or were not checked.  ``status`` (a dict) receives ``complete``: True when
    the exceptional set was shown complete -- one parameter: the document claims it and (4)
    checked it; several: (6) -- and ``complete_reason`` (why not, else None),
    ``complete_budget`` (True when only the time limit stopped (6)).

    Raises
    ------
    DocumentError, ParseError, DimensionError
        Not a family document (:func:`verify.certify.point.validate_family_document`).
    BudgetExhausted
        The time limit passed before a problem was found (the document is *not checked*), or
        the completeness check needs more than :data:`MAX_CERTIFY_CHAINS` chains.
    """
    from verify.certify.point import check_point_document as check_document, validate_family_document
    from verify.runtime.errors import BudgetExhausted

    doc = validate_family_document(doc)
    notes = [] if notes is None else notes
    status = {} if status is None else status
    status.update(complete=False, complete_reason="not checked", complete_budget=False)
    problems: list[str] = []

    def check_cert(cert: dict) -> list[str]:
        return check_document(cert, check_max_varpi=check_max_varpi)

    if not check_max_varpi:
        notes.append("max_varpi claims of the embedded certificates not checked (--no-max-varpi)")
    try:
        _check(doc, problems, notes, check_cert, status)
    except BudgetExhausted as exc:
        if not problems:
            raise
        notes.append(f"not all claims were checked: {exc}")
    several = len(doc["parameters"]) > 1
    notes.append(f"higher_degree_candidates, {'' if several else 'exceptional_conditions, '}statistics, "
                 "reason and seconds are informational (not checked)")
    if problems:
        status.update(complete=False, complete_reason="the document was rejected")
    return problems


def _check(doc: dict, problems: list[str], notes: list[str], check_document, status: dict) -> None:
    from verify.runtime.errors import BudgetExhausted
    from verify.symbolic.exceptional import parse_point

    family = family_from_document(doc)
    names = list(family.parameter_names)
    one = len(names) == 1
    mode, varpi, degree = doc["mode"], doc["varpi"], doc["degree"]
    if doc["n"] != family.n:
        problems.append(f"n = {doc['n']} but A is {family.n}x{family.n}")
    if doc["outputs"] != family.outputs:
        problems.append(f"outputs = {doc['outputs']} but C has {family.outputs} rows")
    if not one and doc["complete"]:
        problems.append("complete = true, but with several parameters the exceptional points are not "
                        "enumerated")
    if not one and doc["exceptional_points"]:
        problems.append("exceptional_points must be empty with several parameters")
    if one and not doc["complete"]:
        notes.append("the document does not claim completeness: the exceptional list was not "
                     "checked for omissions")

    # (2) the generic answer
    g = doc["generic"]
    gcert = g["certificate"]
    gpoint = parse_point(",".join(f"{p['name']}={p['value']}" for p in g["point"]), family.parameters,
                         where="generic point")
    if any(not v.is_rational for v in gpoint.values()):
        problems.append("the generic point must be rational")
        return
    pt = [gpoint[n].rational for n in names]
    try:
        Ag, Cg = _realization(family, gpoint)
    except InputError as exc:
        problems.append(f"the generic point is not a point of the family: {exc}")
        return
    if not _same_plant(gcert, Ag, Cg):
        problems.append("the generic certificate is not the plant of the family at the generic point")
    sub = check_document(gcert)
    problems += [f"generic certificate: {m}" for m in sub]
    if gcert["mode"] != mode or gcert["varpi"] != (varpi if varpi is not None else gcert["varpi"]):
        problems.append("the generic certificate answers another question (mode or varpi)")
    if (g["verdict"], g["max_varpi"]) != (gcert["verdict"], gcert["max_varpi"]):
        problems.append(f"generic verdict/max_varpi {g['verdict']}/{g['max_varpi']} differ from the "
                        f"certificate's {gcert['verdict']}/{gcert['max_varpi']}")
    checker = _Checker(family, mode)
    z = checker.zero_multiplicity()
    A0, _C0 = checker.ev.at(pt)
    coeffs = _charpoly_coeffs(A0)
    zp = next(j for j, c in enumerate(coeffs) if c != 0)
    if zp != z:
        problems.append(f"the generic point is not regular: A has a zero eigenvalue of multiplicity {zp} "
                        f"there, {z} over Q(p)")
        return
    from verify.exact.periods import ratio_orders

    generic_orders = {m for m in ratio_orders(A0) if checker.identically_zero_order(m, z)}
    if set(ratio_orders(A0)) != generic_orders:
        problems.append(f"the generic point is not regular: eigenvalue ratios of order "
                        f"{sorted(set(ratio_orders(A0)) - generic_orders)} there, not over Q(p)")
        return
    period = 1
    for m in generic_orders:
        period = period * m // math.gcd(period, m)
    if g["period"] != period:
        problems.append(f"generic period = {g['period']} but the eigenvalue-ratio period over Q(p) is {period}")
    try:
        mats = checker.matrices(z, period, pt)
    except _Irregular as exc:
        problems.append(f"the generic point is not regular: {exc}")
        return
    except _TooLarge as exc:
        raise BudgetExhausted(f"not checked: {exc}", {"stage": "certify: chains"}) from None
    for M in mats:
        M.rank = checker.generic_rank(M)
        Ax, Cx = checker.ev.at(pt)
        r = M.build(Ax, Cx).rank()
        if r != M.rank:
            problems.append(f"the generic point is not regular: the rank of the {M.label} matrix is {r} "
                            f"there, {M.rank} over Q(p)")
            return
    generic_key = _key(g, varpi)

    # (3) the exceptional points
    listed: dict[str, dict] = {}
    for i, p in enumerate(doc["exceptional_points"]):
        where = f"exceptional point {i + 1} ({p['name']} = {p['value']})"
        if p["name"] != names[0]:
            problems.append(f"{where}: unknown parameter {p['name']!r}")
            continue
        try:
            value = parse_point(f"{p['name']}={p['value']}", family.parameters, where=where)[names[0]]
        except InputError as exc:
            problems.append(f"{where}: {exc}")
            continue
        text = value.value_text(names[0])
        if text in listed:
            problems.append(f"{where}: listed twice")
            continue
        expected = value.to_json(names[0])
        for key in ("minimal_polynomial", "interval", "decimal"):
            if p[key] != expected[key]:
                problems.append(f"{where}: {key} = {p[key]!r} but the value has {expected[key]!r}")
        if p["degree"] != value.degree:
            problems.append(f"{where}: degree = {p['degree']} but the value has degree {value.degree}")
        if value.degree > degree:
            problems.append(f"{where}: degree {value.degree} > {degree}")
        try:
            Ap, Cp = _realization(family, {names[0]: value})
        except InputError as exc:
            problems.append(f"{where}: not a point of the family: {exc}")
            continue
        cert = p["certificate"]
        if not _same_plant(cert, Ap, Cp):
            problems.append(f"{where}: the certificate is not the plant of the family at the point "
                            "(restriction of scalars recomputed)")
        sub = check_document(cert)
        problems += [f"{where}: certificate: {m}" for m in sub]
        if cert["mode"] != mode:
            problems.append(f"{where}: the certificate is in mode {cert['mode']}")
        if varpi is not None and cert["varpi"] != varpi:
            problems.append(f"{where}: the certificate is about varpi = {cert['varpi']}, not {varpi}")
        if (p["verdict"], p["max_varpi"]) != (cert["verdict"], cert["max_varpi"]):
            problems.append(f"{where}: verdict/max_varpi differ from the certificate's")
        if _key(p, varpi) == generic_key:
            problems.append(f"{where}: its answer ({_key(p, varpi)}) is the generic one: not exceptional")
        listed[text] = p

    # (4) completeness, one parameter
    if one and doc["complete"]:
        before = len(problems)
        _completeness(doc, family, checker, z, period, generic_orders, mats, listed, generic_key,
                      problems, pt)
        if len(problems) == before:
            status.update(complete=True, complete_reason=None)
    elif one:
        status.update(complete=False, complete_reason="the document does not claim completeness")

    # (5) random points
    _random_points(doc, family, checker, z, generic_orders, mats, listed, generic_key, problems, notes)

    # (6) completeness of the exceptional conditions, several parameters
    if not one:
        try:
            reason = _several_completeness(doc, family, checker, z, generic_orders, mats, generic_key,
                                           problems, notes)
        except BudgetExhausted as exc:
            if problems:
                raise
            reason = f"the time limit ran out first ({exc})"
            status["complete_budget"] = True
        status.update(complete=reason is None, complete_reason=reason)


def _block(count: int, avoid: Callable[[int], bool] = lambda x: False) -> list[int]:
    """``count`` consecutive integers ``x0, x0 + 1, ...`` (``x0 >= 0``) none of which is avoided."""
    x0, xs = 0, []
    while len(xs) < count:
        x = x0 + len(xs)
        if avoid(x):
            x0, xs = x + 1, []
        else:
            xs.append(x)
    return xs


def _completeness(doc, family, checker, z, period, generic_orders, mats, listed, generic_key,
                  problems, gpt) -> None:
    """Every real root of degree <= d of certify's own candidate polynomials is listed or generic."""
    from verify.exact.algebraic import real_roots

    names = list(family.parameter_names)
    name = names[0]
    mode, varpi, d = doc["mode"], doc["varpi"], doc["degree"]
    ev = checker.ev
    n = family.n
    nred = n - z
    polys: list[tuple[flint.fmpq_poly, str]] = []
    # c_z by interpolation of the characteristic polynomial (degree <= n e)
    if not (mode == "observability" and z > 0):
        N = n * ev.eA + 1
        xs = _block(N)
        vals = [_charpoly_coeffs(ev.at([x])[0])[z] for x in xs]
        polys.append((_interpolate(xs[0], vals), "singular A"))
        # Q_m for m >= 2, phi(m) <= d n'(n' - 1)
        if nred >= 2:
            orders = _orders_up_to(d * nred * (nred - 1))
            top = max(int(flint.fmpz(m).euler_phi()) for m in orders)
            N = nred * nred * top * ev.eA + 1

            def bad(x):
                return checker.reduced_charpoly_at([x], z)[0] == 0

            xs = _block(N, bad)
            need = {m: nred * nred * int(flint.fmpz(m).euler_phi()) * ev.eA + 1 for m in orders}
            table = {}
            for i, x in enumerate(xs):
                checkpoint({"stage": "certify: order conditions"})
                table[x] = _q_values(checker.reduced_charpoly_at([x], z), [m for m in orders if need[m] > i])
            for m in orders:
                Q = _interpolate(xs[0], [table[x][m] for x in xs[:need[m]]])
                if Q.is_zero():
                    if m not in generic_orders:
                        problems.append(f"internal inconsistency: Q_{m} vanishes identically but {m} is not "
                                        "an order at the generic point")
                    continue
                polys.append((Q, f"eigenvalue ratio of order {m}"))
    # rank conditions g_M = det(U M V)
    rng = random.Random(1234)
    for M in mats:
        r = M.rank
        if r == 0:
            continue
        N = r * M.degree + 1
        xs = _block(N)
        built = [(x, M.build(*ev.at([x]))) for x in xs]
        for _attempt in range(8):
            U = flint.fmpq_mat(r, built[0][1].nrows(), [rng.randint(-9, 9) for _ in range(r * built[0][1].nrows())])
            V = flint.fmpq_mat(built[0][1].ncols(), r, [rng.randint(-9, 9) for _ in range(r * built[0][1].ncols())])
            vals = []
            for x, B in built:
                checkpoint({"stage": "certify: rank conditions", "matrix": M.label})
                vals.append((U * B * V).det())
            g = _interpolate(xs[0], vals)
            if not g.is_zero():
                polys.append((g, f"rank drop of the {M.label} matrix"))
                break
        else:  # pragma: no cover (probability ~ 0)
            from verify.runtime.errors import BudgetExhausted

            raise BudgetExhausted(f"not checked: no compression of the {M.label} matrix was nonzero",
                                  {"stage": "certify: rank conditions"})
    # the candidates
    candidates: dict[str, tuple[Any, list[str]]] = {}
    for poly, cause in polys:
        if poly.degree() < 1:
            continue
        _, factors = poly.numer().factor()
        for f, _e in factors:
            if f.degree() > d:
                continue
            for a in real_roots(f):
                if not family.parameters[0].contains(a):
                    continue
                entry = candidates.setdefault(a.value_text(name), (a, []))
                if cause not in entry[1]:
                    entry[1].append(cause)
    for text, (a, causes) in sorted(candidates.items()):
        checkpoint({"stage": "certify: candidates", "candidate": text})
        try:
            Ap, Cp = _realization(family, {name: a})
        except InputError:
            continue                                   # a pole: not a point of the family
        if text in listed:
            continue
        key = _answer(Ap, Cp, mode, varpi)
        if key != generic_key:
            what = "max_varpi" if varpi is None else f"verdict under varpi = {varpi}"
            shown = text if a.is_rational else f"{a.decimal()} ({text})"
            problems.append(f"the document omits the exceptional value {name} = {shown} ({what} = {key} there, "
                            f"generic {what} = {generic_key}; cause: {' or '.join(causes)})")
    for text in listed:
        if text not in candidates:
            problems.append(f"internal inconsistency: the listed value {name} = {text} is exceptional but not "
                            "a root of certify's candidate polynomials")


def _random_points(doc, family, checker, z, generic_orders, mats, listed, generic_key, problems, notes):
    from verify.exact.algebraic import RealAlgebraic
    from verify.exact.periods import ratio_orders

    names = list(family.parameter_names)
    seed = hashlib.sha256(json.dumps({k: doc[k] for k in ("A", "C", "parameters", "box", "mode")},
                                     sort_keys=True, default=str).encode()).hexdigest()
    rng = random.Random(seed)
    conditions = []
    if len(names) > 1:
        from verify.exact.expressions import parameter_context, parse_polynomial

        ctx = parameter_context(names)
        for c in doc["exceptional_conditions"]:
            try:
                conditions.append(parse_polynomial(c["polynomial"], ctx))
            except ValueError:
                notes.append(f"exceptional condition {c['polynomial'][:40]!r} is not a polynomial in "
                             f"{', '.join(names)} (ignored)")
    done = 0
    tries = 0
    while done < RANDOM_POINTS and tries < 50:
        tries += 1
        point = {}
        for p in family.parameters:
            u = Fraction(rng.randint(1, 996), 997)
            if p.min is not None and p.max is not None:
                v = p.min + (p.max - p.min) * u
            elif p.min is not None:
                v = p.min + Fraction(rng.randint(0, 999), rng.randint(1, 97))
            elif p.max is not None:
                v = p.max - Fraction(rng.randint(0, 999), rng.randint(1, 97))
            else:
                v = Fraction(rng.randint(-999, 999), rng.randint(1, 97))
            point[p.name] = RealAlgebraic.from_rational(v)
        if len(names) == 1 and point[names[0]].value_text(names[0]) in listed:
            continue
        vals = [flint.fmpq(point[n].rational.numerator, point[n].rational.denominator) for n in names]
        if conditions and any(c(*vals) == 0 for c in conditions):
            continue
        try:
            A, C = _realization(family, point)
        except InputError:
            continue
        done += 1
        key = _answer(A, C, doc["mode"], doc["varpi"])
        if key == generic_key:
            continue
        where = ",".join(f"{n}={point[n].value_text(n)}" for n in names)
        if len(names) == 1:
            problems.append(f"at the random point {where} the answer is {key}, not the generic {generic_key}, "
                            "and the point is not listed")
            continue
        pt = [point[n].rational for n in names]
        A0, _ = checker.ev.at(pt)
        coeffs = _charpoly_coeffs(A0)
        regular = next(j for j, c in enumerate(coeffs) if c != 0) == z
        regular = regular and set(ratio_orders(A0)) == set(generic_orders)
        if regular:
            Ax, Cx = checker.ev.at(pt)
            regular = all(M.build(Ax, Cx).rank() == M.rank for M in mats)
        if regular:
            problems.append(f"at the random regular point {where} the answer is {key}, not the generic "
                            f"{generic_key}")
        else:
            notes.append(f"the random point {where} is irregular (answer {key}): on an exceptional set of "
                         "codimension >= 2 that is not listed")


# ----------------------------------------------------------------------------- (6) several parameters

def _interpolate_grid(values: Callable[[tuple], Any], D: int, s: int, ctx) -> Any:
    """The polynomial of degree ``<= D`` in each of ``s`` variables with the given values on
    ``{0, ..., D}^s`` (tensor Newton interpolation, exact), in ``ctx``."""

    def rec(prefix: tuple) -> dict:
        depth = len(prefix)
        if depth == s:
            v = flint.fmpq(values(prefix))
            return {(0,) * s: v} if v != 0 else {}
        parts = [rec(prefix + (x,)) for x in range(D + 1)]
        monos = set().union(*parts)
        out: dict = {}
        for mono in monos:
            u = _interpolate(0, [part.get(mono, flint.fmpq(0)) for part in parts])
            for k in range(u.degree() + 1):
                c = u[k]
                if c != 0:
                    key = list(mono)
                    key[depth] = k
                    out[tuple(key)] = c
        return out

    return ctx.from_dict(rec(()))


def _normalized(f) -> Any:
    """``f`` (an ``fmpq_mpoly``) as a primitive integer polynomial with a positive leading coefficient."""
    terms = f.to_dict()
    den = 1
    for c in terms.values():
        den = den * int(c.q) // math.gcd(den, int(c.q))
    nums = {m: int(c.p) * (den // int(c.q)) for m, c in terms.items()}
    g = 0
    for v in nums.values():
        g = math.gcd(g, v)
    g = g or 1
    out = f.context().from_dict({m: v // g for m, v in nums.items()})
    if out.leading_coefficient() < 0:
        out = -out
    return out


def _irreducible_factors(f) -> list:
    from verify.exact.expressions import factor_polynomial

    if f.is_zero() or f.is_constant():
        return []
    _, factors = factor_polynomial(f)
    return [_normalized(g) for g, _e in factors if not g.is_constant()]


def _several_completeness(doc, family, checker, z, generic_orders, mats, generic_key, problems,
                          notes) -> str | None:
    """(6): None when every point of degree <= d where the answer differs is shown to lie on a
    listed hypersurface or in a set of codimension >= 2 (module docstring), else why not.
    Appends a problem for every unlisted hypersurface on which the answer differs."""
    from verify.exact.expressions import parameter_context, parse_polynomial
    from verify.symbolic.exceptional import polynomial_form

    names = list(family.parameter_names)
    s = len(names)
    mode, varpi, d = doc["mode"], doc["varpi"], doc["degree"]
    ev = checker.ev
    n = family.n
    nred = n - z
    ctx = parameter_context(names)
    observability_singular = mode == "observability" and z > 0

    # the kinds of candidates and their grids (checked against the limit before any work)
    orders = ([m for m in _orders_up_to(d * nred * (nred - 1)) if m not in generic_orders]
              if nred >= 2 and not observability_singular else [])
    Dm = {m: nred * nred * int(flint.fmpz(m).euler_phi()) * ev.eA for m in orders}
    sizes = [] if observability_singular else [(n * ev.eA + 1) ** s]
    if orders:
        sizes.append((max(Dm.values()) + 1) ** s)
    sizes += [(M.rank * M.degree + 1) ** s for M in mats if M.rank > 0]
    if sum(sizes) > MAX_SEVERAL_EVALUATIONS:
        return (f"the candidate hypersurfaces need {sum(sizes)} exact evaluations (certify makes at "
                f"most {MAX_SEVERAL_EVALUATIONS})")

    candidates: list[tuple[Any, str]] = []
    if not observability_singular:
        D = n * ev.eA
        candidates.append((_interpolate_grid(lambda x: _charpoly_coeffs(ev.at(x)[0])[z], D, s, ctx),
                           "singular A"))
    if orders:
        table: dict = {}

        def q_at(x, m):
            if x not in table:
                checkpoint({"stage": "certify: order conditions (several parameters)"})
                reduced = checker.reduced_charpoly_at(x, z)
                want = [k for k in orders if Dm[k] >= max(x)]
                vals = _q_values(reduced, want)
                if reduced[0] != 0:      # that formula is (-1)^(phi n'^2) Q_m: make it Q_m everywhere
                    vals = {k: v * (-1) ** (int(flint.fmpz(k).euler_phi()) * nred * nred)
                            for k, v in vals.items()}
                table[x] = vals
            return table[x][m]

        for m in orders:
            Q = _interpolate_grid(lambda x, m=m: q_at(x, m), Dm[m], s, ctx)
            if Q.is_zero():      # then m is an order at the generic point: it is in generic_orders
                return f"internal inconsistency: Q_{m} vanishes identically but {m} is not a generic order"
            candidates.append((Q, f"eigenvalue ratio of order {m}"))
    rng = random.Random(4321)
    for M in mats:
        r = M.rank
        if r == 0:
            continue
        D = r * M.degree
        built: dict = {}

        def at(x, M=M):
            if x not in built:
                checkpoint({"stage": "certify: rank conditions (several parameters)", "matrix": M.label})
                built[x] = M.build(*ev.at(x))
            return built[x]

        rows, cols = at((0,) * s).nrows(), at((0,) * s).ncols()
        for _attempt in range(8):
            U = flint.fmpq_mat(r, rows, [rng.randint(-9, 9) for _ in range(r * rows)])
            V = flint.fmpq_mat(cols, r, [rng.randint(-9, 9) for _ in range(r * cols)])
            g = _interpolate_grid(lambda x: (U * at(x) * V).det(), D, s, ctx)
            if not g.is_zero():
                candidates.append((g, f"rank drop of the {M.label} matrix"))
                break
        else:  # pragma: no cover (probability ~ 0)
            return f"no compression of the {M.label} matrix was nonzero"

    # what the document lists, and the poles (no points of the family there)
    listed: set[str] = set()
    for c in doc["exceptional_conditions"]:
        try:
            listed.update(str(f) for f in _irreducible_factors(parse_polynomial(c["polynomial"], ctx)))
        except ValueError:
            pass                                   # noted by (5)
    poles: set[str] = set()
    for M in (family.A, family.B, family.C):
        if M is not None:
            den = polynomial_form(M)[1]
            poles.update(str(f) for f in _irreducible_factors(
                ctx.from_dict({m: int(c) for m, c in den.to_dict().items()})))

    causes: dict[str, tuple[Any, list[str]]] = {}
    for poly, cause in candidates:
        for f in _irreducible_factors(poly):
            entry = causes.setdefault(str(f), (f, []))
            if cause not in entry[1]:
                entry[1].append(cause)
    undecided = []
    rng = random.Random(1234)
    for text, (f, why) in sorted(causes.items()):
        if text in listed or text in poles:
            continue
        checkpoint({"stage": "certify: unlisted candidate hypersurfaces", "candidate": text})
        if s == 2 and _real_curve_is_finite(f):
            continue                       # finitely many real points: a set of dimension 0 = s - 2
        j = next((i for i in range(s) if f.degrees()[i] == 1), None)
        if j is None:
            undecided.append(text)
            continue
        terms = f.to_dict()
        h = ctx.from_dict({tuple(0 if i == j else e for i, e in enumerate(m)): c
                           for m, c in terms.items() if m[j] == 1})
        g = ctx.from_dict({m: c for m, c in terms.items() if m[j] == 0})
        found = _generic_on_hypersurface(family, mode, varpi, _OnHypersurface(ev, j, h, g), rng)
        if found is None:
            undecided.append(text)
            continue
        key, point = found
        if key != generic_key:
            what = "max_varpi" if varpi is None else f"verdict under varpi = {varpi}"
            where = ",".join(f"{nm}={_format_value(v)}" for nm, v in zip(names, point))
            cause = " or ".join(why[:3]) + (f" (and {len(why) - 3} more)" if len(why) > 3 else "")
            problems.append(f"the document omits the exceptional condition {text} = 0 ({what} = {key} on it, "
                            f"at its regular point {where}; generic {what} = {generic_key}; cause: {cause})")
    if undecided:
        shown = ", ".join(undecided[:4]) + (f" and {len(undecided) - 4} more" if len(undecided) > 4 else "")
        return (f"the unlisted candidate hypersurface(s) {shown} = 0 were not decided (certify decides "
                "those of degree 1 in some parameter)")
    return None


def _univariate(coeffs: dict[int, Any]) -> flint.fmpz_poly:
    """The primitive integer polynomial with these (rational) coefficients, by degree."""
    top = max(coeffs, default=0)
    q = flint.fmpq_poly([coeffs.get(k, 0) for k in range(top + 1)])
    return q.numer()


def _real_roots_count(f, x: Fraction) -> int:
    """Number of distinct real roots ``y`` of ``f(x, y)`` (``f`` in two variables, ``x`` rational)."""
    from verify.exact.algebraic import real_roots

    xv = flint.fmpq(x.numerator, x.denominator)
    coeffs: dict[int, Any] = {}
    for (ex, ey), c in f.to_dict().items():
        coeffs[ey] = coeffs.get(ey, flint.fmpq(0)) + c * xv ** ex
    u = _univariate(coeffs)
    return len(real_roots(u)) if u.degree() >= 1 else (0 if not u.is_zero() else -1)


def _real_curve_is_finite(f) -> bool:
    """True when the irreducible ``f(x, y)`` has finitely many real zeros (proof in (6)).

    Let ``P(x) = lc_y(f) Res_y(f, ∂f/∂y)`` (nonzero: ``f`` is irreducible with ``deg_y f >= 1``,
    so it shares no factor with its derivative).  Over an open interval free of real roots of
    ``P`` the real roots ``y`` of ``f(x, y)`` are distinct and move continuously, so their
    number is constant: one rational sample per interval decides it.  On a vertical line
    ``x = r`` (``P(r) = 0``) ``f(r, y)`` is not identically zero (else the minimal polynomial of
    ``r`` would divide every ``y``-coefficient, hence ``f``), so it has finitely many roots.
    When ``f`` does not involve ``y`` (or ``x``), its real zeros are the lines ``x = r``: finite
    only without real roots ``r``.
    """
    from verify.exact.algebraic import real_roots

    dx, dy = (int(v) for v in f.degrees())
    if dy == 0 or dx == 0:
        var = 0 if dy == 0 else 1
        u = _univariate({m[var]: c for m, c in f.to_dict().items()})
        return not real_roots(u)
    ctx = f.context()
    lc = ctx.from_dict({(ex, 0): c for (ex, ey), c in f.to_dict().items() if ey == dy})
    res = f.resultant(f.derivative(1), 1) * lc
    P = _univariate({m[0]: c for m, c in res.to_dict().items()})
    roots = real_roots(P) if P.degree() >= 1 else []
    # rational samples: one left of all roots, one between each pair, one right of all
    for _ in range(200):
        if all(roots[i].interval[1] < roots[i + 1].interval[0] for i in range(len(roots) - 1)):
            break
        roots = [r.refined(Fraction(r.interval[1] - r.interval[0]) / 4) for r in roots]
    else:  # pragma: no cover - distinct real roots separate
        return False
    if not roots:
        samples = [Fraction(0)]
    else:
        samples = ([roots[0].interval[0] - 1]
                   + [(roots[i].interval[1] + roots[i + 1].interval[0]) / 2 for i in range(len(roots) - 1)]
                   + [roots[-1].interval[1] + 1])
    return all(_real_roots_count(f, x) == 0 for x in samples)


def _format_value(v: Fraction) -> str:
    from verify.exact.numbers import format_rational

    return format_rational(v)


def _generic_on_hypersurface(family, mode, varpi, sub: _OnHypersurface, rng) -> tuple[Any, list] | None:
    """``(answer, point)``: the answer at a point of the hypersurface regular for the family
    restricted to it (the tests of (2) on ``sub``), which by Theorem B is the answer at every
    regular point of the hypersurface; None when no such point was found in a few tries."""
    from verify.exact.algebraic import RealAlgebraic
    from verify.exact.periods import ratio_orders

    chk = _Checker(family, mode, ev=sub)
    zH = chk.zero_multiplicity()
    params = [p for p in family.parameters if p.name != family.parameter_names[sub.j]]
    for _ in range(16):
        q = []
        for p in params:
            u = Fraction(rng.randint(1, 996), 997)
            if p.min is not None and p.max is not None:
                q.append(p.min + (p.max - p.min) * u)
            elif p.min is not None:
                q.append(p.min + Fraction(rng.randint(0, 999), rng.randint(1, 97)))
            elif p.max is not None:
                q.append(p.max - Fraction(rng.randint(0, 999), rng.randint(1, 97)))
            else:
                q.append(Fraction(rng.randint(-999, 999), rng.randint(1, 97)))
        pt = sub.point(q)
        if pt is None or not family.parameters[sub.j].contains(pt[sub.j]):
            continue
        try:
            Ap, Cp = _realization(family, {nm: RealAlgebraic.from_rational(v)
                                           for nm, v in zip(family.parameter_names, pt)})
        except InputError:
            continue                                   # a pole
        A0, C0 = sub.at(q)
        coeffs = _charpoly_coeffs(A0)
        if next(k for k, c in enumerate(coeffs) if c != 0) != zH:
            continue
        ro = set(ratio_orders(A0))
        gen = {m for m in ro if chk.identically_zero_order(m, zH)}
        if gen != ro:
            continue
        period = 1
        for m in gen:
            period = period * m // math.gcd(period, m)
        try:
            mats = chk.matrices(zH, period, q)
        except _Irregular:
            continue
        except _TooLarge:
            return None
        regular = True
        for M in mats:
            M.rank = chk.generic_rank(M)
            if M.build(A0, C0).rank() != M.rank:
                regular = False
                break
        if regular:
            return _answer(Ap, Cp, mode, varpi), pt
    return None
