"""Exact signs in Q(alpha) (RealAlgebraic.sign_of) and Schur stability over Q(alpha)
(verify.exact.schur.is_schur_stable_at) against rigorous ball arithmetic: an arb enclosure of
g(alpha), and acb enclosures of the roots of the polynomial at alpha (cases whose enclosures
touch the value 0 or the unit circle are decided by the exact side only when exact)."""

from fractions import Fraction

import flint
from hypothesis import assume, given, settings, strategies as st

from verify.exact.algebraic import real_roots
from verify.exact.schur import is_schur_stable, is_schur_stable_at

_small = st.integers(-6, 6)


@st.composite
def quadratic_points(draw):
    """A real root of an irreducible x^2 + b x + c, and the polynomial."""
    b, c = draw(_small), draw(_small)
    mu = flint.fmpz_poly([c, b, 1])
    assume(b * b - 4 * c > 0 and len(mu.factor()[1]) == 1 and mu.factor()[1][0][0].degree() == 2)
    return draw(st.sampled_from(real_roots(mu)))


def _arb_value(g: flint.fmpq_poly, alpha, prec: int = 200):
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        r = alpha.refined(Fraction(1, 2 ** 120))
        x = flint.arb(flint.fmpq(r.lo.numerator, r.lo.denominator)).union(
            flint.arb(flint.fmpq(r.hi.numerator, r.hi.denominator)))
        total = flint.arb(0)
        for c in reversed(g.coeffs()):                       # Horner in balls
            total = total * x + flint.arb(c)
        return total
    finally:
        flint.ctx.prec = old


@settings(max_examples=40, deadline=None)
@given(quadratic_points(), st.lists(st.integers(-9, 9), min_size=1, max_size=3))
def test_sign_of_agrees_with_ball_arithmetic(alpha, coeffs):
    g = flint.fmpq_poly(coeffs)
    exact = alpha.sign_of(g)
    v = _arb_value(g % flint.fmpq_poly(alpha.minimal_polynomial), alpha)
    if exact == 0:
        assert (g % flint.fmpq_poly(alpha.minimal_polynomial)).is_zero()
    elif v > 0:
        assert exact == 1
    elif v < 0:
        assert exact == -1


_coefficient = st.builds(lambda a, b: flint.fmpq_poly([flint.fmpq(a, 4), flint.fmpq(b, 4)]), _small, _small)


@settings(max_examples=40, deadline=None)
@given(quadratic_points(), st.lists(_coefficient, min_size=1, max_size=3))
def test_schur_over_q_alpha_agrees_with_root_enclosures(alpha, coeffs):
    coeffs = coeffs + [flint.fmpq_poly([1])]                  # monic: a polynomial of degree >= 1
    old = flint.ctx.prec
    flint.ctx.prec = 200
    try:
        values = [_arb_value(c, alpha) for c in coeffs]
        roots = flint.acb_poly([flint.acb(v) for v in values]).roots()
    finally:
        flint.ctx.prec = old
    moduli = [abs(z) for z in roots]
    assume(all(not m.contains(1) for m in moduli))            # off the circle: the balls decide
    assert is_schur_stable_at(coeffs, alpha) == all(m < 1 for m in moduli)


def test_rational_points_agree_with_the_rational_recursion():
    alpha = real_roots(flint.fmpz_poly([-1, 3]))[0]           # 1/3
    for coeffs in ([[-1, 1], [0, 2]], [[1], [5], [4]], [[0, 1], [1]]):
        polys = [flint.fmpq_poly(c) for c in coeffs]
        at = flint.fmpq_poly([c(flint.fmpq(1, 3)) for c in polys])
        assert is_schur_stable_at(polys, alpha) == is_schur_stable(at)
