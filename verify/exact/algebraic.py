"""Real algebraic numbers and restriction of scalars, exactly.

:class:`RealAlgebraic` is a real algebraic number ``(μ, lo, hi)`` (minimal polynomial and an
isolating interval; root counts exact by Sturm's theorem), with exact arithmetic, comparison
and refinement.  Restriction of scalars turns a matrix ``M`` over ``K = Q(α)`` into the
rational block matrix ``R(M)`` of its regular representation.  *Theorem*: ``R`` is an
injective ring homomorphism compatible with stacking, ``rank_Q R(M) = d · rank_K M`` (and
``rank_K M = rank_C M``), and ``O_σ(k)`` of ``(R(C), R(A))`` is ``R(O_σ(k))``; so a pair over
``Q(α)`` is observable (reconstructable) under any DoS model iff its rational realization
is, with the same worst times and thresholds.  :mod:`verify.family.decide` decides a family
at algebraic points through it.

Layer: ``verify`` exact primitives, beside :mod:`verify.exact.matrices` (imports python-flint,
:mod:`verify.runtime.errors`, :mod:`verify.exact.numbers` and the parser :mod:`verify.exact.expressions`;
SymPy only lazily, in :meth:`RealAlgebraic.to_sympy`).

The proofs: :doc:`/explanation/families` (section "Real algebraic numbers and restriction of
scalars, exactly").

Examples
--------
>>> import flint
>>> from verify.exact.algebraic import RealAlgebraic, real_roots, restrict_scalars
>>> sqrt2 = real_roots(flint.fmpz_poly([-2, 0, 1]))[1]
>>> sqrt2.interval, sqrt2.decimal()
((Fraction(141, 100), Fraction(71, 50)), '1.4142135623730950488')
>>> mu = sqrt2.minimal_polynomial
>>> x = flint.fmpq_poly([0, 1])
>>> restrict_scalars([[x, 1]], mu)        # the 1 x 2 matrix [alpha, 1] over Q(sqrt 2)
[0, 2, 1, 0]
[1, 0, 0, 1]
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from decimal import Context, Decimal, ROUND_HALF_EVEN
from fractions import Fraction
from typing import Any, Sequence

import flint

from verify.runtime.errors import InputError, ParseError
from verify.exact.numbers import format_exact, parse_rational

__all__ = [
    "RealAlgebraic",
    "real_roots",
    "root_count",
    "parse_root",
    "reduce_mod",
    "inverse_mod",
    "regular_representation",
    "restrict_scalars",
    "field_rank",
    "field_poly_trim",
    "field_poly_mul",
    "field_poly_divmod",
    "field_poly_gcd",
    "primitive_element",
    "MAX_ROOT_DEGREE",
]

#: Largest degree of a minimal polynomial given on the command line.
MAX_ROOT_DEGREE = 64


def _q(x: Fraction | int) -> flint.fmpq:
    x = Fraction(x)
    return flint.fmpq(x.numerator, x.denominator)


def _fr(x: flint.fmpq) -> Fraction:
    return Fraction(int(x.p), int(x.q))


def _primitive(poly: Any) -> flint.fmpz_poly:
    """``poly`` (fmpz_poly or fmpq_poly) as a primitive integer polynomial with positive lc."""
    if isinstance(poly, flint.fmpq_poly):
        poly = poly.numer()
    poly = flint.fmpz_poly(poly)
    if poly.is_zero():
        raise InputError("the zero polynomial has no roots to speak of")
    content = flint.fmpz(0)
    for c in poly.coeffs():
        content = content.gcd(c)
    if poly.leading_coefficient() < 0:
        content = -content
    return flint.fmpz_poly([c // content for c in poly.coeffs()])


@functools.lru_cache(maxsize=256)
def _sturm_cached(coeffs: tuple[int, ...]) -> tuple[flint.fmpq_poly, ...]:
    p = flint.fmpq_poly(list(coeffs))
    seq = [p, p.derivative()]
    while not seq[-1].is_zero() and seq[-1].degree() > 0:
        r = seq[-2] % seq[-1]
        if r.is_zero():
            break
        seq.append(-r)
    return tuple(s for s in seq if not s.is_zero())


def _sturm(poly: flint.fmpz_poly) -> tuple[flint.fmpq_poly, ...]:
    return _sturm_cached(tuple(int(c) for c in poly.coeffs()))


def _variations(seq: Sequence[flint.fmpq_poly], x: flint.fmpq) -> int:
    signs = [s(x) for s in seq]
    count, last = 0, 0
    for v in signs:
        if v == 0:
            continue
        sgn = 1 if v > 0 else -1
        if last and sgn != last:
            count += 1
        last = sgn
    return count


def root_count(poly: Any, lo: Any, hi: Any) -> int:
    """Number of distinct real roots of ``poly`` in the closed interval ``[lo, hi]`` (exact).

    >>> import flint
    >>> root_count(flint.fmpz_poly([-2, 0, 1]), -2, 2), root_count(flint.fmpz_poly([-1, 1]), 1, 1)
    (2, 1)
    """
    p = _primitive(poly)
    lo, hi = parse_rational(lo), parse_rational(hi)
    if lo > hi:
        return 0
    # squarefree part: distinct roots
    g = p.gcd(p.derivative()) if p.degree() > 0 else flint.fmpz_poly([1])
    sq = p if g.degree() == 0 else _primitive(flint.fmpq_poly(p) // flint.fmpq_poly(g))
    if sq.degree() == 0:
        return 0
    seq = _sturm(sq)
    a, b = _q(lo), _q(hi)
    # V(a) - V(b) counts roots in (a, b]; add a root at a itself
    count = _variations(seq, a) - _variations(seq, b)
    if sq(a) == 0:
        count += 1
    return count


def _cauchy_bound(p: flint.fmpz_poly) -> Fraction:
    coeffs = p.coeffs()
    lead = abs(int(coeffs[-1]))
    return 1 + max((Fraction(abs(int(c)), lead) for c in coeffs[:-1]), default=Fraction(0))


def _poly_text(p: Any, name: str) -> str:
    """A univariate polynomial in the variable ``name``, in the grammar of :mod:`verify.exact.expressions`."""
    coeffs = flint.fmpq_poly(p).coeffs()
    if not any(coeffs):
        return "0"
    ctx = flint.fmpq_mpoly_ctx.get((name,), "lex")
    return str(ctx.from_dict({(i,): c for i, c in enumerate(coeffs) if c != 0}))


def _decimal(x: Fraction, digits: int) -> Decimal:
    ctx = Context(prec=digits, rounding=ROUND_HALF_EVEN)
    return ctx.divide(Decimal(x.numerator), Decimal(x.denominator))


@dataclass(frozen=True, eq=False)
class RealAlgebraic:
    """A real algebraic number: minimal polynomial and an isolating interval with rational ends.

    Attributes
    ----------
    minimal_polynomial : flint.fmpz_poly
        Primitive, irreducible over Q, positive leading coefficient.
    lo, hi : Fraction
        ``lo < hi`` with exactly one root of the minimal polynomial in ``[lo, hi]``; for a
        rational number ``lo == hi`` is the number.

    Examples
    --------
    >>> a = RealAlgebraic.from_rational(Fraction(-1, 3))
    >>> a.minimal_polynomial, a.degree, a.is_rational, a.decimal()
    (3*x + 1, 1, True, '-0.33333333333333333333')
    >>> RealAlgebraic.from_interval(flint.fmpz_poly([-2, 0, 1]), 0, 2) > Fraction(141, 100)
    True
    """

    minimal_polynomial: flint.fmpz_poly
    lo: Fraction
    hi: Fraction

    # -- construction
    @classmethod
    def from_rational(cls, value: Any) -> "RealAlgebraic":
        q = parse_rational(value)
        return cls(flint.fmpz_poly([-q.numerator, q.denominator]), q, q)

    @classmethod
    def from_interval(cls, poly: Any, lo: Any, hi: Any, *, name: str = "x") -> "RealAlgebraic":
        """The unique root of the irreducible ``poly`` in ``[lo, hi]`` (InputError otherwise).

        ``name`` is the variable used in error messages.
        """
        p = _primitive(poly)
        lo, hi = parse_rational(lo), parse_rational(hi)
        if p.degree() < 1:
            raise InputError(f"{_poly_text(p, name)} is constant: it has no roots")
        if lo > hi:
            raise InputError(f"interval [{format_exact(lo)}, {format_exact(hi)}] has min > max")
        content, factors = p.factor()
        if len(factors) != 1 or factors[0][1] != 1:
            shown = " * ".join(f"({_poly_text(f, name)})" + (f"^{e}" if e > 1 else "")
                               for f, e in factors)
            raise InputError(f"polynomial {_poly_text(p, name)} is not irreducible over Q "
                             f"(it factors as {shown})")
        count = root_count(p, lo, hi)
        if count != 1:
            raise InputError(f"interval [{format_exact(lo)}, {format_exact(hi)}] contains {count} real "
                             f"roots of {_poly_text(p, name)}, not exactly one")
        if p.degree() == 1:
            c = p.coeffs()
            root = Fraction(-int(c[0]), int(c[1]))
            return cls(p, root, root)
        return cls(p, lo, hi)

    # -- basic properties
    @property
    def degree(self) -> int:
        return int(self.minimal_polynomial.degree())

    @property
    def is_rational(self) -> bool:
        return self.degree == 1

    @property
    def rational(self) -> Fraction:
        """The value of a rational number (ValueError for an irrational one)."""
        if not self.is_rational:
            raise ValueError(f"{self} is irrational")
        return self.lo

    @property
    def interval(self) -> tuple[Fraction, Fraction]:
        return (self.lo, self.hi)

    def _sign_at(self, x: Fraction) -> int:
        v = self.minimal_polynomial(_q(x))
        return (v > 0) - (v < 0)

    def sign_of(self, g: Any) -> int:
        """The sign of ``g(α)`` for a rational polynomial ``g`` (exact: ``g(α) = 0`` iff the
        minimal polynomial divides ``g``; else the interval is narrowed until ``g`` has no root
        in it, and ``g`` is evaluated at one end).

        >>> import flint
        >>> r2 = RealAlgebraic.from_interval(flint.fmpz_poly([-2, 0, 1]), 1, 2)
        >>> r2.sign_of(flint.fmpq_poly([-99, 70])), r2.sign_of(flint.fmpq_poly([-2, 0, 1]))  # 70 sqrt2 < 99
        (-1, 0)
        """
        g = flint.fmpq_poly(g) % flint.fmpq_poly(self.minimal_polynomial)
        if g.is_zero():
            return 0
        if self.is_rational or g.degree() == 0:
            v = g(_q(self.lo))
            return (v > 0) - (v < 0)
        gz = _primitive(g)
        r = self
        while root_count(gz, r.lo, r.hi):
            r = r.refined((r.hi - r.lo) / 4)
        v = g(_q(r.lo))
        return (v > 0) - (v < 0)

    def refined(self, width: Any) -> "RealAlgebraic":
        """The same number with an isolating interval of width ``<= width`` (bisection, exact)."""
        width = parse_rational(width)
        if self.is_rational or self.hi - self.lo <= width:
            return self
        lo, hi = self.lo, self.hi
        s_lo = self._sign_at(lo)
        while hi - lo > width:
            mid = (lo + hi) / 2
            s = self._sign_at(mid)
            if s == s_lo:
                lo = mid
            else:
                hi = mid
        return RealAlgebraic(self.minimal_polynomial, lo, hi)

    def tidy(self) -> "RealAlgebraic":
        """The same number with a short isolating interval with decimal ends (width about 1/100)."""
        if self.is_rational:
            return self
        r = self.refined(Fraction(1, 100))
        for j in range(2, 40):
            scale = 10 ** j
            lo = Fraction((r.lo * scale).__floor__(), scale)
            hi = Fraction(-((-r.hi * scale).__floor__()), scale)
            if lo < hi and root_count(self.minimal_polynomial, lo, hi) == 1:
                return RealAlgebraic(self.minimal_polynomial, lo, hi)
        return r

    def decimal(self, digits: int = 20) -> str:
        """The value correctly rounded to ``digits`` significant digits (half-even).

        >>> real_roots(flint.fmpz_poly([-3, 0, 1]))[0].decimal(10)
        '-1.732050808'
        """
        if self.is_rational:
            return str(_decimal(self.lo, digits))
        r = self
        while True:
            if r.lo > 0 or r.hi < 0:
                a, b = _decimal(r.lo, digits), _decimal(r.hi, digits)
                if a == b:
                    return str(a)
            r = r.refined((r.hi - r.lo) / 1024)

    # -- comparisons
    def _compare_rational(self, q: Fraction) -> int:
        if self.is_rational:
            return (self.lo > q) - (self.lo < q)
        if q < self.lo:
            return 1
        if q > self.hi:
            return -1
        # q inside the isolating interval, and not a root (no rational roots in degree >= 2)
        return -1 if self._sign_at(self.lo) != self._sign_at(q) else 1

    def compare(self, other: Any) -> int:
        """``-1, 0, 1`` as ``self <, =, > other`` (``other``: RealAlgebraic or a rational).

        Two irrational numbers: equal iff they have the same minimal polynomial and the
        intersection of their isolating intervals holds a root; otherwise both intervals are
        bisected until they are disjoint (which happens, the numbers being distinct).
        """
        if not isinstance(other, RealAlgebraic):
            return self._compare_rational(parse_rational(other))
        if other.is_rational:
            return self._compare_rational(other.lo)
        if self.is_rational:
            return -other._compare_rational(self.lo)
        if self.minimal_polynomial == other.minimal_polynomial:
            lo, hi = max(self.lo, other.lo), min(self.hi, other.hi)
            if lo <= hi and root_count(self.minimal_polynomial, lo, hi) >= 1:
                return 0
        a, b = self, other
        while True:
            if a.hi < b.lo:
                return -1
            if b.hi < a.lo:
                return 1
            a, b = a.refined((a.hi - a.lo) / 2), b.refined((b.hi - b.lo) / 2)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, (RealAlgebraic, int, Fraction)):
            return NotImplemented
        return self.compare(other) == 0

    def __hash__(self) -> int:
        return hash(tuple(int(c) for c in self.minimal_polynomial.coeffs())) if not self.is_rational \
            else hash(self.lo)

    def __lt__(self, other: Any) -> bool:
        return self.compare(other) < 0

    def __le__(self, other: Any) -> bool:
        return self.compare(other) <= 0

    def __gt__(self, other: Any) -> bool:
        return self.compare(other) > 0

    def __ge__(self, other: Any) -> bool:
        return self.compare(other) >= 0

    # -- text and SymPy
    def polynomial_text(self, name: str = "x") -> str:
        """The minimal polynomial written in the variable ``name`` (``"k^2 - 2"``)."""
        return _poly_text(self.minimal_polynomial, name)

    def value_text(self, name: str = "x") -> str:
        """``"p/q"`` for a rational, ``"root:POLY:LO:HI"`` (the ``--at`` syntax) otherwise."""
        if self.is_rational:
            q = self.lo
            return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
        return f"root:{self.polynomial_text(name).replace(' ', '')}:{format_exact(self.lo)}:" \
               f"{format_exact(self.hi)}"

    def __str__(self) -> str:
        return self.value_text()

    def __repr__(self) -> str:
        if self.is_rational:
            return f"RealAlgebraic({self.value_text()!r})"
        return f"RealAlgebraic({self.polynomial_text()!r}, {format_exact(self.lo)}..{format_exact(self.hi)})"

    def to_json(self, name: str) -> dict:
        """``{name, value, minimal_polynomial, interval, decimal}`` (``dosbench obsv`` JSON)."""
        return {"name": name, "value": self.value_text(name),
                "minimal_polynomial": None if self.is_rational else self.polynomial_text(name),
                "interval": None if self.is_rational else [format_exact(self.lo), format_exact(self.hi)],
                "decimal": self.decimal()}

    def to_sympy(self) -> Any:
        """A SymPy number: ``Rational`` or ``CRootOf`` (which SymPy writes with radicals when it can)."""
        import sympy

        if self.is_rational:
            return sympy.Rational(self.lo.numerator, self.lo.denominator)
        x = sympy.Symbol("x")
        poly = sympy.Poly([int(c) for c in reversed(self.minimal_polynomial.coeffs())], x)
        B = _cauchy_bound(self.minimal_polynomial)
        index = root_count(self.minimal_polynomial, -B, self.lo)
        # radicals for quadratics (sqrt 2); CRootOf beyond, where radicals get unwieldy
        return sympy.rootof(poly, index, radicals=self.degree <= 2)


def real_roots(poly: Any) -> list[RealAlgebraic]:
    """The distinct real roots of a nonzero polynomial, ascending, each with its minimal polynomial.

    >>> import flint
    >>> [r.value_text("k") for r in real_roots(flint.fmpz_poly([0, -2, 0, 1]) * 3)]
    ['root:k^2-2:-1.42:-1.41', '0', 'root:k^2-2:1.41:1.42']
    """
    p = _primitive(poly)
    if p.degree() < 1:
        return []
    _, factors = p.factor()
    roots: list[RealAlgebraic] = []
    for f, _e in factors:
        roots.extend(_isolate_irreducible(_primitive(f)))
    roots.sort(key=functools.cmp_to_key(lambda a, b: a.compare(b)))
    return roots


def _arb_fraction(x: flint.arb) -> Fraction:
    man, exp = x.mid().man_exp()
    man, exp = int(man), int(exp)
    return Fraction(man * 2 ** exp) if exp >= 0 else Fraction(man, 2 ** -exp)


def _isolate_with_arb(p: flint.fmpz_poly) -> list[tuple[Fraction, Fraction]] | None:
    """Isolating intervals of the real roots of a squarefree ``p`` (degree >= 2), or None.

    ``fmpz_poly.complex_roots`` (arb's ``arb_fmpz_poly_complex_roots``) returns ``deg p``
    pairwise disjoint balls, each containing exactly one root (rigorous: validated
    enclosures).  Accepted only when every ball either has an imaginary part that excludes
    0 (no real root inside) or is real, with an exact sign change of ``p`` at the rational
    ends of its real interval, all real intervals disjoint.  Then each real interval holds
    exactly one real root and there are no others.
    """
    roots = p.complex_roots()
    if sum(m for _c, m in roots) != p.degree() or any(m != 1 for _c, m in roots):
        return None
    intervals = []
    for c, _m in roots:
        if not c.imag.contains(0):
            continue                                   # certainly not real
        if not c.imag.is_zero():
            return None                                # a ball touching the real axis: undecided
        lo, hi = _arb_fraction(c.real.lower()), _arb_fraction(c.real.upper())
        if not lo < hi:
            return None
        a, b = p(_q(lo)), p(_q(hi))
        if a == 0 or b == 0 or (a > 0) == (b > 0):
            return None
        intervals.append((lo, hi))
    intervals.sort()
    if any(intervals[i][1] >= intervals[i + 1][0] for i in range(len(intervals) - 1)):
        return None
    return intervals


def _isolate_with_sturm(p: flint.fmpz_poly) -> list[tuple[Fraction, Fraction]]:
    """Isolating intervals by Sturm sequences and bisection of ``(-B, B)`` (exact, slower)."""
    seq = _sturm(p)
    B = _cauchy_bound(p)
    out = []
    stack = [(-B, B, _variations(seq, _q(-B)), _variations(seq, _q(B)))]
    while stack:
        lo, hi, vlo, vhi = stack.pop()
        count = vlo - vhi
        if count == 0:
            continue
        if count == 1:
            out.append((lo, hi))
            continue
        mid = (lo + hi) / 2
        vmid = _variations(seq, _q(mid))
        stack.append((lo, mid, vlo, vmid))
        stack.append((mid, hi, vmid, vhi))
    return sorted(out)


def _tidy_between(r: RealAlgebraic, left: Fraction | None, right: Fraction | None) -> RealAlgebraic:
    """A short decimal isolating interval inside ``(left, right)``, a gap holding only this root."""
    r = r.refined(Fraction(1, 100))
    for j in range(2, 40):
        scale = 10 ** j
        lo = Fraction((r.lo * scale).__floor__(), scale)
        hi = Fraction(-((-r.hi * scale).__floor__()), scale)
        if lo < hi and (left is None or left < lo) and (right is None or hi < right):
            return RealAlgebraic(r.minimal_polynomial, lo, hi)
    return r


def _isolate_irreducible(p: flint.fmpz_poly) -> list[RealAlgebraic]:
    if p.degree() == 1:
        c = p.coeffs()
        q = Fraction(-int(c[0]), int(c[1]))
        return [RealAlgebraic(p, q, q)]
    intervals = _isolate_with_arb(p)
    if intervals is None:
        intervals = _isolate_with_sturm(p)
    out: list[RealAlgebraic] = []
    for i, (lo, hi) in enumerate(intervals):
        left = out[-1].hi if out else None
        right = intervals[i + 1][0] if i + 1 < len(intervals) else None
        out.append(_tidy_between(RealAlgebraic(p, lo, hi), left, right))
    return out


def parse_root(text: str, name: str, *, where: str = "") -> RealAlgebraic:
    """Read ``"POLY:LO:HI"`` (the part after ``root:``) for the parameter ``name``.

    ``POLY`` is a polynomial in ``name`` in the grammar of :mod:`verify.exact.expressions`,
    irreducible over Q, of degree at most :data:`MAX_ROOT_DEGREE`; ``LO <= HI`` are exact
    numbers and ``[LO, HI]`` must contain exactly one real root.

    >>> parse_root("k^2-2:1.41:1.42", "k").decimal()
    '1.4142135623730950488'
    >>> parse_root("k^2-1:0:2", "k")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: polynomial k^2 - 1 is not irreducible over Q (it factors as (k - 1) * (k + 1))
    """
    from verify.exact.expressions import parse_polynomial

    prefix = f"{where}: " if where else ""
    parts = text.split(":")
    if len(parts) != 3:
        raise ParseError(f"{prefix}expected root:POLY:LO:HI (e.g. root:{name}^2-2:1.41:1.42), "
                         f"got root:{text}")
    poly_text, lo_text, hi_text = parts
    f = parse_polynomial(poly_text, (name,), where=f"{prefix}root polynomial".strip())
    if f.is_zero() or f.is_constant():
        raise InputError(f"{prefix}root polynomial {poly_text!r} is constant: it has no roots")
    degree = int(f.total_degree())
    if degree > MAX_ROOT_DEGREE:
        raise InputError(f"{prefix}root polynomial of degree {degree} exceeds {MAX_ROOT_DEGREE}")
    coeffs = [flint.fmpq(0)] * (degree + 1)
    for (e,), c in zip(f.monoms(), f.coeffs()):
        coeffs[e] = c
    lo = parse_rational(lo_text, f"{prefix}root interval LO".strip())
    hi = parse_rational(hi_text, f"{prefix}root interval HI".strip())
    try:
        return RealAlgebraic.from_interval(flint.fmpq_poly(coeffs), lo, hi, name=name)
    except InputError as exc:
        raise InputError(f"{prefix}{exc}") from None


# --------------------------------------------------------------------------- number fields

def reduce_mod(f: Any, mu: flint.fmpq_poly) -> flint.fmpq_poly:
    """``f mod μ`` (degree ``< deg μ``)."""
    return flint.fmpq_poly(f) % flint.fmpq_poly(mu)


def inverse_mod(g: Any, mu: Any) -> flint.fmpq_poly:
    """``g^{-1}`` in ``Q[x]/(μ)`` for irreducible ``μ`` (ZeroDivisionError when ``μ | g``).

    >>> import flint
    >>> inverse_mod(flint.fmpq_poly([0, 1]), flint.fmpq_poly([-2, 0, 1]))   # 1/sqrt2 = sqrt2/2
    1/2*x
    """
    g, mu = reduce_mod(g, mu), flint.fmpq_poly(mu)
    if g.is_zero():
        raise ZeroDivisionError("the element is zero in Q[x]/(mu)")
    d, s, _t = g.xgcd(mu)
    if d.degree() != 0:
        raise ZeroDivisionError("not invertible: mu is not irreducible")
    return reduce_mod(s / d, mu)


def regular_representation(c: Any, mu: Any) -> flint.fmpq_mat:
    """The ``d x d`` rational matrix of multiplication by ``c`` on ``Q[x]/(μ)``, basis ``1, x, ...``.

    >>> import flint
    >>> regular_representation(flint.fmpq_poly([0, 1]), flint.fmpq_poly([-2, 0, 1]))
    [0, 2]
    [1, 0]
    """
    mu = flint.fmpq_poly(mu)
    d = int(mu.degree())
    col = reduce_mod(c, mu)
    x = flint.fmpq_poly([0, 1])
    entries = [[flint.fmpq(0)] * d for _ in range(d)]
    for t in range(d):
        coeffs = col.coeffs()
        for s, v in enumerate(coeffs):
            entries[s][t] = v
        col = reduce_mod(col * x, mu)
    return flint.fmpq_mat(d, d, [v for row in entries for v in row])


def restrict_scalars(rows: Sequence[Sequence[Any]], mu: Any) -> flint.fmpq_mat:
    """``R(M)``: the ``md x nd`` rational realization of the ``m x n`` matrix ``M`` over ``Q[x]/(μ)``.

    Entries of ``M`` are polynomials in ``x`` (``fmpq_poly``, or numbers), reduced mod ``μ``.
    Entry ``(i d + s, j d + t)`` is the coefficient of ``x^s`` in ``M_ij x^t mod μ``.
    """
    mu = flint.fmpq_poly(mu)
    d = int(mu.degree())
    m, n = len(rows), len(rows[0])
    out = [flint.fmpq(0)] * (m * d * n * d)
    width = n * d
    for i, row in enumerate(rows):
        for j, c in enumerate(row):
            block = regular_representation(flint.fmpq_poly([c]) if not isinstance(c, (flint.fmpq_poly,
                                           flint.fmpz_poly)) else c, mu)
            for s in range(d):
                for t in range(d):
                    out[(i * d + s) * width + j * d + t] = block[s, t]
    return flint.fmpq_mat(m * d, n * d, out)


def field_rank(rows: Sequence[Sequence[Any]], mu: Any) -> int:
    """Rank over ``K = Q[x]/(μ)`` (and over C) of a matrix over ``K``: ``rank R(M) / d``.

    >>> import flint
    >>> x = flint.fmpq_poly([0, 1])
    >>> field_rank([[x, 2], [1, x]], flint.fmpq_poly([-2, 0, 1]))      # det = x^2 - 2 = 0
    1
    """
    d = int(flint.fmpq_poly(mu).degree())
    r = restrict_scalars(rows, mu).rank()
    assert r % d == 0, "restriction of scalars gave a rank that is not a multiple of d"
    return r // d


# -- polynomials over K = Q[x]/(μ), and primitive elements ------------------------------------

def field_poly_trim(f: list) -> list:
    """Drop zero leading coefficients of a polynomial over ``K`` (a list, low to high)."""
    while f and f[-1].is_zero():
        f.pop()
    return f


def field_poly_mul(f: list, g: list, mu: Any) -> list:
    """The product of two polynomials over ``K = Q[x]/(μ)`` (coefficient lists, low to high)."""
    mu = flint.fmpq_poly(mu)
    if not f or not g:
        return []
    out = [flint.fmpq_poly(0)] * (len(f) + len(g) - 1)
    for i, a in enumerate(f):
        for j, b in enumerate(g):
            out[i + j] = out[i + j] + a * b
    return field_poly_trim([c % mu for c in out])


def field_poly_divmod(f: list, g: list, mu: Any) -> tuple[list, list]:
    """``(q, r)`` with ``f = q g + r`` and ``deg r < deg g`` over ``K = Q[x]/(μ)`` (``g ≠ 0``)."""
    mu = flint.fmpq_poly(mu)
    f = [flint.fmpq_poly(c) % mu for c in f]
    dg = len(g) - 1
    if len(f) <= dg:
        return [], field_poly_trim(f)
    inv = inverse_mod(g[-1], mu)
    q = [flint.fmpq_poly(0)] * (len(f) - dg)
    for k in range(len(f) - 1 - dg, -1, -1):
        c = (f[k + dg] * inv) % mu
        q[k] = c
        if not c.is_zero():
            for j in range(dg + 1):
                f[k + j] = (f[k + j] - c * g[j]) % mu
    return field_poly_trim(q), field_poly_trim(f[:dg])


def field_poly_gcd(f: list, g: list, mu: Any) -> list:
    """The monic gcd of two polynomials over the field ``K = Q[x]/(μ)`` (``μ`` irreducible).

    >>> x = flint.fmpq_poly([0, 1])                     # K = Q(sqrt 2)
    >>> mu = flint.fmpq_poly([-2, 0, 1])
    >>> one = flint.fmpq_poly(1)
    >>> # gcd(y^2 - 2, y - sqrt 2) = y - sqrt 2
    >>> field_poly_gcd([-2 * one, 0 * one, one], [-x, one], mu)
    [(-1)*x, 1]
    """
    mu = flint.fmpq_poly(mu)
    f = field_poly_trim([flint.fmpq_poly(c) % mu for c in f])
    g = field_poly_trim([flint.fmpq_poly(c) % mu for c in g])
    while g:
        f, g = g, field_poly_divmod(f, g, mu)[1]
    if not f:
        return []
    inv = inverse_mod(f[-1], mu)
    return [(c * inv) % mu for c in f]


def _interval_sum(parts: list[tuple[int, "RealAlgebraic"]]) -> tuple[Fraction, Fraction]:
    lo = hi = Fraction(0)
    for t, a in parts:
        a_lo, a_hi = a.interval
        lo += min(t * a_lo, t * a_hi)
        hi += max(t * a_lo, t * a_hi)
    return lo, hi


def primitive_element(values: Sequence["RealAlgebraic"], *, max_degree: int = MAX_ROOT_DEGREE
                      ) -> tuple["RealAlgebraic", list[flint.fmpq_poly]]:
    """``(γ, images)``: one real algebraic ``γ`` with ``Q(γ) = Q(α_1, ..., α_r)``, and each ``α_i``
    as a polynomial in ``γ`` of degree ``< deg γ``.

    *Theorem (primitive element, constructive).*  Let ``α`` (minimal polynomial ``μ``) and ``β``
    (minimal polynomial ``ν``) be real algebraic, ``t`` a nonzero integer, ``γ = α + tβ`` and
    ``g`` its minimal polynomial: the irreducible factor of ``R_t(x) = Res_y(μ(x − ty), ν(y))``
    (whose roots are the ``α_i + tβ_j``) that has ``γ`` as a root.  In ``Q(γ)[y]`` let
    ``h = gcd(ν(y), μ(γ − ty))``.  Its roots are the conjugates ``β_j`` with
    ``γ − tβ_j`` a root of ``μ``; ``β`` is one.  If ``deg h = 1`` then ``h = y − β``, so ``β ∈ Q(γ)``
    (the coefficients of ``h`` lie in ``Q(γ)``), ``α = γ − tβ ∈ Q(γ)`` and ``Q(γ) = Q(α, β)``.
    Only finitely many ``t`` make ``deg h > 1`` (those with ``α_i + tβ_j = α + tβ`` for some
    ``β_j ≠ β``: one ``t`` per pair ``(i, j)``, at most ``deg μ (deg ν − 1)``), so the first
    ``deg μ (deg ν − 1) + 1`` of ``t = 1, −1, 2, −2, ...`` contain a good one.  Several values
    are combined one at a time.  ``g`` is identified exactly: its roots are isolated (:func:`real_roots`) and
    the one whose interval meets the (refined) interval of ``α + tβ`` is ``γ`` once exactly one
    does.  ∎

    Raises
    ------
    InputError
        The field has degree above ``max_degree`` (or two coordinates have degrees whose
        product exceeds ``4 max_degree``, checked before the resultant).

    Examples
    --------
    >>> sqrt2 = real_roots(flint.fmpz_poly([-2, 0, 1]))[1]
    >>> sqrt3 = real_roots(flint.fmpz_poly([-3, 0, 1]))[1]
    >>> gamma, (a, b) = primitive_element([sqrt2, sqrt3])
    >>> gamma.minimal_polynomial, gamma.decimal(8)
    (x^4 + (-10)*x^2 + 1, '3.1462644')
    >>> a, b                                           # sqrt 2 and sqrt 3 in gamma = sqrt 2 + sqrt 3
    (1/2*x^3 + (-9/2)*x, (-1/2)*x^3 + 11/2*x)
    """
    from verify.runtime.errors import InputError

    values = list(values)
    gamma = values[0]
    images = [flint.fmpq_poly([0, 1])]
    for beta in values[1:]:
        if beta.is_rational:
            images.append(flint.fmpq_poly([_q(beta.rational)]))
            continue
        if gamma.is_rational:                        # Q(rational, beta) = Q(beta)
            c = gamma.rational
            images = [flint.fmpq_poly([_q(c)]) for _ in images] + [flint.fmpq_poly([0, 1])]
            gamma = beta
            continue
        mu = flint.fmpq_poly(gamma.minimal_polynomial)
        nu = flint.fmpq_poly(beta.minimal_polynomial)
        if mu.degree() * nu.degree() > 4 * max_degree:
            raise InputError(f"the point's irrational coordinates have degrees whose product "
                             f"{mu.degree() * nu.degree()} exceeds {4 * max_degree} (the field they "
                             f"generate would be too large)")
        # a bad t solves alpha_i + t beta_j = alpha + t beta with beta_j != beta: at most
        # deg mu (deg nu - 1) values, so that many + 1 distinct integers contain a good one
        tries = int(mu.degree()) * (int(nu.degree()) - 1) + 1
        for t in (k // 2 + 1 if k % 2 == 0 else -(k // 2 + 1) for k in range(2 * tries)):
            # R_t(x) = Res_y(mu(x - t y), nu(y)) via fmpq_mpoly in (x, y)
            ctx = flint.fmpq_mpoly_ctx.get(("x", "y"), "lex")
            X, Y = ctx.gens()
            mu_xy = sum((c * (X - t * Y) ** k for k, c in enumerate(mu.coeffs())), ctx.from_dict({}))
            nu_y = sum((c * Y ** k for k, c in enumerate(nu.coeffs())), ctx.from_dict({}))
            R = mu_xy.resultant(nu_y, "y")
            coeffs = [flint.fmpq(0)] * (int(R.degrees()[0]) + 1)
            for monom, c in zip(R.monoms(), R.coeffs()):
                coeffs[monom[0]] = c
            R_x = flint.fmpq_poly(coeffs)
            _, factors = R_x.factor()
            candidates = [r for f, _ in factors for r in real_roots(flint.fmpq_poly(f))]
            width = Fraction(1, 2 ** 20)
            while True:
                a_r, b_r = gamma.refined(width), beta.refined(width)
                lo, hi = _interval_sum([(1, a_r), (t, b_r)])
                hits = [r for r in candidates if r.interval[0] <= hi and lo <= r.interval[1]]
                if len(hits) == 1:
                    new = hits[0]
                    break
                candidates = [r.refined(width) for r in (hits or candidates)]
                width /= 2 ** 8
            g = flint.fmpq_poly(new.minimal_polynomial)
            if g.degree() > max_degree:
                raise InputError(f"the field generated by the point's coordinates has degree {g.degree()}, "
                                 f"more than {max_degree}")
            # h = gcd(nu(y), mu(new - t y)) over Q(new)
            x = flint.fmpq_poly([0, 1])
            lin = [x % g, flint.fmpq_poly([-t])]            # new - t y, a polynomial in y
            coeffs = mu.coeffs()
            acc = [flint.fmpq_poly([coeffs[-1]])]          # mu(new - t y) by Horner over Q(new)
            for c in reversed(coeffs[:-1]):
                acc = field_poly_mul(acc, lin, g)
                acc[0] = (acc[0] + c) % g
            h = field_poly_gcd([flint.fmpq_poly([c]) for c in nu.coeffs()], acc, g)
            if len(h) == 2:
                beta_img = (-h[0]) % g
                alpha_img = (x - t * beta_img) % g
                images = [_compose_mod(img, alpha_img, g) for img in images]
                images.append(beta_img)
                gamma = new
                break
        else:  # pragma: no cover (impossible: more candidates than bad values of t)
            raise AssertionError("no primitive element among the candidates: the bound is wrong")
    return gamma, images


def _compose_mod(f: flint.fmpq_poly, a: flint.fmpq_poly, g: flint.fmpq_poly) -> flint.fmpq_poly:
    """``f(a) mod g`` (Horner)."""
    acc = flint.fmpq_poly(0)
    for c in reversed(f.coeffs()):
        acc = (acc * a + c) % g
    return acc
