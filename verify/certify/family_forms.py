"""The generic data of a parametric family, for :mod:`verify.certify.family`: exact evaluation of its
polynomial forms at rational points, identically-zero tests on grids, generic ranks and orders,
the answer at a point by the residue-layer enumeration, and for one parameter the candidate
polynomials of the irregular points and the circle polynomials of the characteristic polynomial,
by evaluation at integer points and interpolation.

Layer: ``verify.certify`` (imports :mod:`verify.certify.certificate` and the exact primitives;
nothing of :mod:`verify.family.decide`).  The proofs (grid tests, the ``Q_m`` formulas, the chain
matrices of Theorem B) are on :doc:`/explanation/certificates` (the re-check of a family document, claims (2)-(6)).

Examples
--------
>>> interpolate(3, [1, 2, 3])             # the line through (3, 1), (4, 2), (5, 3)
x + (-2)
>>> orders_up_to(2)
[2, 3, 4, 6]
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Callable, Sequence

import flint

from verify.certify.certificate import Verdicts
from verify.runtime.budget import checkpoint
from verify.exact.matrices import companion_matrix, kronecker
from verify.exact.periods import eigenvalue_ratio_period

__all__ = ["MAX_CERTIFY_CHAINS", "Evaluator", "OnHypersurface", "grid", "charpoly_coeffs", "interpolate",
           "q_values", "orders_up_to", "ChainMatrix", "Checker", "Irregular", "TooLarge", "answer_at",
           "realization", "same_plant", "consecutive_block", "candidate_polynomials", "candidate_roots",
           "resultant_in_parameter", "charpoly_in_parameter", "circle_polynomials", "ratio_factor_degree"]

#: Most chains ``2^{L-1}`` the completeness check enumerates (beyond: not checked, exit 3).
MAX_CERTIFY_CHAINS = 4096


def _q(v: Fraction) -> flint.fmpq:
    return flint.fmpq(v.numerator, v.denominator)


class Evaluator:
    """The polynomial forms ``P_A``, ``P_C`` at rational points (exact, cached conversions)."""

    def __init__(self, family):
        from verify.symbolic.matrices import polynomial_form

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


class OnHypersurface(Evaluator):
    """The family on ``f = h p_j + g = 0`` (``h, g`` free of ``p_j``), parametrized by the other
    parameters ``p'``: ``p_j = -g/h``.  Its polynomial forms are ``h^{e_A} P_A(p', -g/h)`` and
    ``h^{e_C} P_C(p', -g/h)``, polynomials in ``p'``; where ``h(p') != 0`` they are the family's
    forms at the point times the nonzero scalars ``h^{e_A}``, ``h^{e_C}``, which change no
    eigenvalue ratio, zero multiplicity, kernel or rank, hence no answer."""

    def __init__(self, base: Evaluator, j: int, h, g):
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


def grid(D: int, s: int) -> list[tuple[int, ...]]:
    import itertools

    return list(itertools.product(range(D + 1), repeat=s))


def charpoly_coeffs(A: flint.fmpq_mat) -> list[flint.fmpq]:
    return list(A.charpoly().coeffs())


def interpolate(x0: int, ys: list[Any]) -> flint.fmpq_poly:
    """The polynomial of degree ``< len(ys)`` with the values ``ys`` at ``x0, x0 + 1, ...``.

    Newton's forward differences: ``p(x) = Σ_j Δ^j y_0 binom(x - x0, j)``, expanded exactly.

    >>> interpolate(3, [1, 1, 1])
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


def q_values(reduced: list[flint.fmpq], orders: Sequence[int]) -> dict[int, flint.fmpq]:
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


def orders_up_to(bound: int) -> list[int]:
    return [m for m in range(2, 2 * bound * bound + 3) if int(flint.fmpz(m).euler_phi()) <= bound]


# ----------------------------------------------------------------------------- generic data

@dataclass
class ChainMatrix:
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


class Checker:
    """The generic data of a family (identically-zero tests on grids / by interpolation)."""

    def __init__(self, family, mode: str, ev: "Evaluator | None" = None):
        self.family = family
        self.mode = mode
        self.ev = Evaluator(family) if ev is None else ev
        self.names = self.ev.names
        self.s = len(self.names)
        self.n = family.n

    # -- (i) zero eigenvalues
    def zero_multiplicity(self) -> int:
        """``z``: the first coefficient of ``χ`` not identically zero (grid of degree ``n e``)."""
        D = self.n * self.ev.eA
        pts = grid(D, self.s)
        nonzero = [False] * (self.n + 1)
        for x in pts:
            checkpoint({"stage": "certify: characteristic polynomial"})
            A, _ = self.ev.at(x)
            for j, c in enumerate(charpoly_coeffs(A)):
                if c != 0:
                    nonzero[j] = True
        return next(j for j, v in enumerate(nonzero) if v)

    # -- (iii) the matrices
    def matrices(self, z: int, period: int, at_point: Sequence[Fraction]) -> list[ChainMatrix]:
        n = self.n
        eA, eC = self.ev.eA, self.ev.eC
        if self.mode == "observability" and z > 0:
            return [ChainMatrix("observability matrix of (C, A)",
                            lambda A, C: _powers_rows(A, C, list(range(n))), eC + (n - 1) * eA, n)]
        nred = n - z
        if nred == 0:
            return []
        out: list[ChainMatrix] = []
        cols = None
        if z > 0:
            A0, _ = self.ev.at(at_point)
            cols = _pivot_columns(A0 ** n)
            if len(cols) != nred:
                raise Irregular(f"A^n has rank {len(cols)} at the generic point, not n - z = {nred}")
            out.append(ChainMatrix("basis of Im A^n", lambda A, C, cols=cols: _select_columns(A ** n, cols),
                               n * eA, nred))
        count = 1 << (period - 1)
        if count > MAX_CERTIFY_CHAINS:
            raise TooLarge(f"the period L = {period} gives {count} chains (certify enumerates at most "
                            f"{MAX_CERTIFY_CHAINS})")
        for mask in range(count):
            R = [0] + [a for a in range(1, period) if mask >> (a - 1) & 1]
            exps = [a + period * t for a in R for t in range(n)]
            top = max(exps)

            def build(A, C, exps=exps, cols=cols):
                T = None if cols is None else _select_columns(A ** n, cols)
                return _powers_rows(A, C, exps, T)

            deg = eC + top * eA + (n * eA if cols is not None else 0)
            out.append(ChainMatrix(f"chain R = {{{', '.join(map(str, R))}}}", build, deg,
                               nred if cols is not None else n))
        return out

    def generic_rank(self, M: ChainMatrix) -> int:
        """The largest rank on the grid ``{0..c e}^s``: the rank over ``K``."""
        D = M.columns * M.degree
        best = 0
        for x in grid(D, self.s):
            checkpoint({"stage": "certify: generic ranks", "matrix": M.label})
            A, C = self.ev.at(x)
            best = max(best, M.build(A, C).rank())
            if best == M.columns:
                break
        return best

    # -- (ii) orders
    def reduced_charpoly_at(self, x, z: int) -> list[flint.fmpq]:
        A, _ = self.ev.at(x)
        return charpoly_coeffs(A)[z:]

    def identically_zero_order(self, m: int, z: int) -> bool:
        """``Q_m ≡ 0`` (grid of degree ``n'^2 φ(m) e``)."""
        nred = self.n - z
        D = nred * nred * int(flint.fmpz(m).euler_phi()) * self.ev.eA
        for x in grid(D, self.s):
            checkpoint({"stage": "certify: generic orders", "order": m})
            if q_values(self.reduced_charpoly_at(x, z), [m])[m] != 0:
                return False
        return True


class Irregular(Exception):
    pass


class TooLarge(Exception):
    pass


# ----------------------------------------------------------------------------- answers at points

def answer_at(A: flint.fmpq_mat, C: flint.fmpq_mat, mode: str, varpi: int | None) -> Any:
    """The verdict under ``varpi`` or ``max_varpi``, by the residue-layer enumeration (not the search)."""
    period = eigenvalue_ratio_period(A)
    verdicts = Verdicts(A, C, mode, period)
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


def realization(family, point: dict):
    """The rational plant of the family at ``point`` (:meth:`ParametricSystem.at`: restriction of
    scalars at an algebraic point, InputError at a pole)."""
    system = family.at(point)
    return system.A, system.C


def same_plant(cert: dict, A, C) -> bool:
    from verify.exact.matrices import exact_matrix

    try:
        return exact_matrix(cert["A"]) == A and exact_matrix(cert["C"]) == C
    except ValueError:
        return False


# ----------------------------------------------------------------------------- one parameter: candidate polynomials

def consecutive_block(count: int, avoid: Callable[[int], bool] = lambda x: False) -> list[int]:
    """``count`` consecutive integers ``x0, x0 + 1, ...`` (``x0 >= 0``) none of which is avoided.

    >>> consecutive_block(3, lambda x: x == 1)
    [2, 3, 4]
    """
    x0, xs = 0, []
    while len(xs) < count:
        x = x0 + len(xs)
        if avoid(x):
            x0, xs = x + 1, []
        else:
            xs.append(x)
    return xs


def ratio_factor_degree(checker: Checker, z: int) -> int:
    """The largest degree in ``ω`` of an irreducible factor of ``∏_{i,j} (λ_j ω - λ_i)`` (over the
    nonzero eigenvalues ``λ`` of ``A``) that depends on the parameter (0: none does).

    The polynomial is ``((-1)^{n'} c_0)^{n'} det(ω I - F ⊗ F^{-1})`` at each point (``F`` the
    companion matrix of the reduced characteristic polynomial, ``c_0`` its constant term), with
    coefficients of degree ``<= n'^2 e`` in ``p``, so interpolated from ``n'^2 e + 1``
    consecutive integers where ``c_0 != 0``, then factored over ``Q[p, ω]``.  At a point of
    degree ``<= d`` a ratio that is a primitive ``m``-th root of unity is a root of such a
    factor, so ``φ(m) <= d`` times its degree (Theorem C's bound, per factor).

    >>> from verify.systems.parametric import ParametricSystem
    >>> osc = ParametricSystem("osc", ("k",), [["0", "1"], ["-1", "k"]], [["1", "0"]])
    >>> ratio_factor_degree(Checker(osc, "reconstructability"), 0)     # ω^2 - (k^2 - 2) ω + 1
    2
    >>> diag = ParametricSystem("diag", ("k",), [["2", "0"], ["0", "3"]], [["1", "1"]])
    >>> ratio_factor_degree(Checker(diag, "reconstructability"), 0)    # constant ratios
    0
    """
    nred = checker.n - z
    if nred < 2:
        return 0
    N = nred * nred * checker.ev.eA + 1
    xs = consecutive_block(N, lambda x: checker.reduced_charpoly_at([x], z)[0] == 0)
    values = []
    for x in xs:
        checkpoint({"stage": "certify: ratio polynomial"})
        reduced = checker.reduced_charpoly_at([x], z)
        F = companion_matrix(flint.fmpq_poly(reduced))
        P = flint.fmpq_poly(kronecker(F, F.inv()).charpoly().coeffs()) * ((-1) ** nred * reduced[0]) ** nred
        values.append([P[i] for i in range(nred * nred + 1)])
    name = checker.names[0]
    ctx = flint.fmpz_mpoly_ctx.get((name, "_w" if name != "_w" else "_v"), "lex")
    terms: dict[tuple[int, int], int] = {}
    for j in range(nred * nred + 1):
        c = interpolate(xs[0], [v[j] for v in values])
        if c.denom() != 1:
            raise ArithmeticError("internal error: the ratio polynomial is not an integer polynomial")
        for i, a in enumerate(c.numer().coeffs()):
            if a != 0:
                terms[(i, j)] = int(a)
    top = 0
    for f, _e in ctx.from_dict(terms).factor()[1]:
        degs = f.degrees()
        if degs[0] > 0 and degs[1] > 0:
            top = max(top, int(degs[1]))
    return top


def candidate_polynomials(checker: Checker, z: int, generic_orders: set, mats: list, degree: int,
                          problems: list[str], *, mode: str | None = None, compressions: int = 1,
                          order_bound: int | None = None) -> list[tuple[flint.fmpq_poly, str]]:
    """Polynomials in the one parameter whose real roots contain every irregular point of
    degree ``<= degree`` (Theorem B of the families page): ``(polynomial, cause)``.

    ``c_z`` and ``Q_m`` (``m >= 2``, ``φ(m) <= degree n'(n' - 1)``, not identically zero) by
    interpolation, and for each chain matrix ``M`` of generic rank ``r`` the gcd of
    ``compressions`` determinants ``det(U M V)`` with random integer ``U`` (``r`` rows), ``V``
    (``r`` columns): each vanishes where the rank of ``M`` drops, the gcd has fewer other roots.
    An identically zero ``Q_m`` of an order that is not generic is an internal inconsistency,
    appended to ``problems``.  ``mode`` (default the checker's) decides whether the ratio
    conditions count (not in observability with a singular ``A``: Theorem B).  ``order_bound``
    replaces the coarse ``degree n'(n' - 1)`` as the largest ``φ(m)`` (e.g. ``degree`` times
    :func:`ratio_factor_degree`).
    """
    import random

    from verify.runtime.errors import BudgetExhausted

    ev = checker.ev
    n = checker.n
    nred = n - z
    polys: list[tuple[flint.fmpq_poly, str]] = []
    mode = checker.mode if mode is None else mode
    if not (mode == "observability" and z > 0):
        N = n * ev.eA + 1
        xs = consecutive_block(N)
        vals = [charpoly_coeffs(ev.at([x])[0])[z] for x in xs]
        polys.append((interpolate(xs[0], vals), "singular A"))
        if nred >= 2:
            orders = orders_up_to(degree * nred * (nred - 1) if order_bound is None else order_bound)
            top = max((int(flint.fmpz(m).euler_phi()) for m in orders), default=0)
            N = nred * nred * top * ev.eA + 1

            def bad(x):
                return checker.reduced_charpoly_at([x], z)[0] == 0

            xs = consecutive_block(N, bad)
            need = {m: nred * nred * int(flint.fmpz(m).euler_phi()) * ev.eA + 1 for m in orders}
            table = {}
            for i, x in enumerate(xs):
                checkpoint({"stage": "certify: order conditions"})
                table[x] = q_values(checker.reduced_charpoly_at([x], z), [m for m in orders if need[m] > i])
            for m in orders:
                Q = interpolate(xs[0], [table[x][m] for x in xs[:need[m]]])
                if Q.is_zero():
                    if m not in generic_orders:
                        problems.append(f"internal inconsistency: Q_{m} vanishes identically but {m} is not "
                                        "an order at the generic point")
                    continue
                polys.append((Q, f"eigenvalue ratio of order {m}"))
    rng = random.Random(1234)
    for M in mats:
        r = M.rank
        if r == 0:
            continue
        N = r * M.degree + 1
        xs = consecutive_block(N)
        built = [(x, M.build(*ev.at([x]))) for x in xs]
        rows, cols = built[0][1].nrows(), built[0][1].ncols()
        g = None
        found = 0
        for _attempt in range(8 * compressions):
            U = flint.fmpq_mat(r, rows, [rng.randint(-9, 9) for _ in range(r * rows)])
            V = flint.fmpq_mat(cols, r, [rng.randint(-9, 9) for _ in range(r * cols)])
            vals = []
            for x, B in built:
                checkpoint({"stage": "certify: rank conditions", "matrix": M.label})
                vals.append((U * B * V).det())
            h = interpolate(xs[0], vals)
            if h.is_zero():
                continue
            g = h if g is None else g.gcd(h)
            found += 1
            if found == compressions or g.degree() < 1:
                break
        if g is None:  # pragma: no cover (probability ~ 0)
            raise BudgetExhausted(f"not checked: no compression of the {M.label} matrix was nonzero",
                                  {"stage": "certify: rank conditions"})
        polys.append((g, f"rank drop of the {M.label} matrix"))
    return polys


def candidate_roots(polys: list[tuple[flint.fmpq_poly, str]], param, name: str,
                    max_degree: int | None = None) -> dict[str, tuple[Any, list[str]]]:
    """The real roots in ``param``'s box of the polynomials, ``value text -> (value, causes)``.

    ``max_degree``: only the irreducible factors of at most this degree; None: every factor (a
    factor too large to isolate, over :data:`verify.exact.algebraic.MAX_ROOT_DEGREE`, raises
    BudgetExhausted: the roots are not known, so nothing is claimed).
    """
    from verify.exact.algebraic import MAX_ROOT_DEGREE, real_roots
    from verify.runtime.errors import BudgetExhausted

    out: dict[str, tuple[Any, list[str]]] = {}
    for poly, cause in polys:
        if poly.degree() < 1:
            continue
        _, factors = poly.numer().factor()
        for f, _e in factors:
            if max_degree is not None and f.degree() > max_degree:
                continue
            if f.degree() > MAX_ROOT_DEGREE:
                raise BudgetExhausted(f"not checked: a factor of degree {f.degree()} > {MAX_ROOT_DEGREE} "
                                      f"({cause}) is too large to isolate its real roots",
                                      {"stage": "certify: boundary values"})
            checkpoint({"stage": "certify: real roots", "degree": int(f.degree())})
            for a in real_roots(f):
                if not param.contains(a):
                    continue
                entry = out.setdefault(a.value_text(name), (a, []))
                if cause not in entry[1]:
                    entry[1].append(cause)
    return out


# ----------------------------------------------------------------------------- one parameter: the circle

def _lambda_coefficients(f: flint.fmpz_mpoly) -> list[flint.fmpz_poly]:
    """A polynomial of ``(p, λ)`` as its coefficients (low to high in ``λ``), polynomials in ``p``."""
    d = f.to_dict()
    top = max((int(m[1]) for m in d), default=0)
    coeffs: list[dict[int, int]] = [{} for _ in range(top + 1)]
    for (ep, el), c in d.items():
        coeffs[int(el)][int(ep)] = int(c)
    return [flint.fmpz_poly([c.get(i, 0) for i in range(max(c, default=-1) + 1)]) for c in coeffs]


def resultant_in_parameter(F: list[flint.fmpz_poly], G: list[flint.fmpz_poly]) -> flint.fmpq_poly:
    """``Res_λ(F, G)`` for polynomials of ``λ`` given by their coefficients in ``p`` (low to high
    in ``λ``, leading coefficients not identically zero), as a polynomial in ``p``.

    Evaluated at consecutive integers where neither leading coefficient vanishes (there the
    resultant of the specializations is the specialization of the resultant: the degrees in
    ``λ`` are kept) and interpolated: the Sylvester determinant has degree at most
    ``deg_λ G · e_F + deg_λ F · e_G`` in ``p`` (``e`` the largest degree of a coefficient).

    >>> resultant_in_parameter([flint.fmpz_poly([0, -1]), flint.fmpz_poly([1])],     # λ - p
    ...                        [flint.fmpz_poly([-1]), flint.fmpz_poly([0, 1])])     # p λ - 1
    x^2 + (-1)
    """
    k, l = len(F) - 1, len(G) - 1
    eF = max(max(c.degree(), 0) for c in F)
    eG = max(max(c.degree(), 0) for c in G)
    xs = consecutive_block(l * eF + k * eG + 1, lambda x: F[-1](x) == 0 or G[-1](x) == 0)
    vals = []
    for x in xs:
        checkpoint({"stage": "certify: circle polynomials"})
        vals.append(flint.fmpz_poly([c(x) for c in F]).resultant(flint.fmpz_poly([c(x) for c in G])))
    return interpolate(xs[0], vals)


def charpoly_in_parameter(family) -> flint.fmpz_mpoly:
    """``det(δ(p) λ I - P_A(p))`` (``A = P_A / δ``) over ``(p, λ)``: its roots in ``λ`` are the
    eigenvalues of ``A``.  Each coefficient ``c_j`` of ``det(μ I - P_A)`` (degree ``<= n e`` in
    ``p``) is interpolated from ``n e + 1`` integer points, then ``μ = δ λ`` gives
    ``Σ_j c_j δ^j λ^j``."""
    from verify.symbolic.matrices import polynomial_form

    ev = Evaluator(family)
    n = family.n
    _, delta = polynomial_form(family.A)
    dd = {int(m[0]) if m else 0: int(c) for m, c in delta.to_dict().items()}
    dpoly = flint.fmpq_poly([dd.get(i, 0) for i in range(max(dd, default=0) + 1)])
    values = [charpoly_coeffs(ev.at([x])[0]) for x in range(n * ev.eA + 1)]
    name = family.parameter_names[0]
    ctx = flint.fmpz_mpoly_ctx.get((name, "_lam" if name != "_lam" else "_mu"), "lex")
    terms: dict[tuple[int, int], int] = {}
    for j in range(n + 1):
        checkpoint({"stage": "certify: characteristic polynomial"})
        c = interpolate(0, [v[j] for v in values]) * dpoly ** j
        if c.denom() != 1:
            raise ArithmeticError("internal error: det(delta lambda I - P_A) is not an integer polynomial")
        for i, a in enumerate(c.numer().coeffs()):
            if a != 0:
                terms[(i, j)] = int(a)
    return ctx.from_dict(terms)


def circle_polynomials(family) -> list[tuple[flint.fmpq_poly, str]]:
    """Polynomials in the one parameter whose real roots contain every value where the number of
    eigenvalues of ``A`` on the unit circle can change, or two eigenvalues meet (the sets (b) and
    the collisions of the partition theorem of the families page), recomputed by evaluation.

    For each irreducible factor ``f`` of :func:`charpoly_in_parameter` depending on ``p`` and
    ``λ``: its leading coefficient; ``Res_λ(f, f*)`` (``f*`` reversed) when ``f`` is not
    self-reciprocal, else ``f(1)``, ``f(-1)`` and ``Res_λ(f, ∂f/∂λ)``; ``Res_λ(f, ∂f/∂λ)``
    when ``f`` has degree ``>= 2`` in ``λ`` (collisions inside ``f``) and ``Res_λ(f, g)`` for
    every other factor ``g`` of positive degree in ``λ`` other than ``λ`` (collisions between
    factors).  All by :func:`resultant_in_parameter`.

    >>> from verify.systems.parametric import ParametricSystem
    >>> osc = ParametricSystem("osc", ("k",), [["0", "1"], ["-1", "k"]], [["1", "0"]])
    >>> [(str(f), cause) for f, cause in circle_polynomials(osc)]
    [('x + (-2)', 'the unit circle'), ('x + 2', 'the unit circle'), ('x^2 + (-4)', 'the unit circle')]
    """
    chi = charpoly_in_parameter(family)
    factors = []
    for f, _e in chi.factor()[1]:
        F = _lambda_coefficients(f)
        if len(F) < 2 or F == [flint.fmpz_poly([]), flint.fmpz_poly([1])]:
            continue                                  # free of λ (a pole factor of δ^n), or λ itself
        factors.append((F, any(c.degree() > 0 for c in F)))
    out: list[tuple[flint.fmpq_poly, str]] = []
    for i, (F, moving) in enumerate(factors):
        if not moving:
            continue                                  # fixed roots
        if F[-1].degree() > 0:
            out.append((flint.fmpq_poly(F[-1]), "leading coefficient"))
        R = F[::-1]
        derivative = [c * j for j, c in enumerate(F)][1:]
        if R == F or R == [-c for c in F]:            # self-reciprocal
            out.append((flint.fmpq_poly(sum(F[1:], F[0])), "the unit circle"))
            out.append((flint.fmpq_poly(sum(((-1) ** j * c for j, c in enumerate(F[1:], 1)), F[0])),
                        "the unit circle"))
            out.append((resultant_in_parameter(F, derivative), "the unit circle"))
        else:
            out.append((resultant_in_parameter(F, R), "the unit circle"))
            if len(F) > 2:
                out.append((resultant_in_parameter(F, derivative), "eigenvalue collision"))
        for G, _moving in factors[i + 1:] + [g for g in factors[:i] if not g[1]]:
            out.append((resultant_in_parameter(F, G), "eigenvalue collision"))
    for f, cause in out:
        if f.is_zero():
            raise ArithmeticError(f"internal error: a polynomial of {cause} vanished identically")
    return [(-f if f.coeffs()[-1] < 0 else f, cause) for f, cause in out if f.degree() >= 1]
