"""The rigorous enclosures (``model.design.certified_bounds``) against the paper and brute force."""

from __future__ import annotations

from fractions import Fraction

import flint
from hypothesis import assume, given, settings
from hypothesis import strategies as st
import numpy as np
import pytest

from model.control.conditions import scheme_constants
from model.control.transforms import closed_loop_matrices
from model.design.certified_bounds import (GaussianMatrix, certify_constants, exact_closed_loop, float_down,
                                           nu_d_bound_enclosure, spectral_radius_enclosure, sup_upper_bound)
from oracles.sups import brute_force_sup, frac_matrix
from verify.systems.files import load_system

N71 = 71


def test_the_certifier_reproduces_the_papers_numbers(reactor):
    # the paper's own R = V^-1, rounded through repr: certified bound = printed 0.106 / 0.2306
    d = load_system("batch_reactor")
    from model.control.plant import design_gains
    from verify.exact.matrices import exact_matrix

    g = design_gains(d)
    for scheme, paper in (("estimate-contractive", 0.10638465813200121),
                          ("estimate-general", 0.23055567204679603)):
        sc = scheme_constants(scheme, A=g.A, B=g.B, C=g.C, K=g.K, L=g.L)
        R = GaussianMatrix(exact_matrix(np.real(sc.transform.R)))
        cc = certify_constants(scheme, A=d.A, B=d.B, C=d.C, K=exact_matrix(g.K), L=exact_matrix(g.L), R=R)
        ball = nu_d_bound_enclosure(cc, N71, 0)
        assert abs(float_down(ball) - paper) < 1e-9
        # the exact constants are the float ones of model.control.conditions, symbol by symbol
        for exact, flt in zip((*cc.rates(N71), cc.M0, cc.rho, cc.M, cc.CR_inv_norm, cc.Delta(N71),
                               cc.N_lower_bound),
                              (*sc.rates(N71), sc.M0, sc.rho, sc.M, sc.CR_inv_norm, sc.Delta(N71),
                               sc.N_lower_bound)):
            assert float(exact) == pytest.approx(flt, rel=1e-12, abs=0), scheme
        assert cc.rates(N71)[1] == cc.M0 * cc.rho + cc.Delta(N71)          # exactly
        assert cc.rates(N71)[2] == cc.rho + cc.Delta(N71)
    # thm:state_conv's M_0 = 2.9725 is only approached (l -> infinity): the tail bound matters
    assert cc.M0_sup.approached and abs(float(cc.M0) - 2.9724527910137475) < 1e-9
    assert cc.M0 == cc.M0_sup.value and cc.M == cc.M_sup.value
    assert not cc.M_sup.approached and cc.M_sup.ell == 0


_small = st.integers(min_value=-4, max_value=4)


@settings(max_examples=25)
@given(st.lists(_small, min_size=4, max_size=4), st.lists(_small, min_size=4, max_size=4),
       st.lists(_small, min_size=2, max_size=2))
def test_sup_upper_bound_is_sound_and_tight(x, r, y):
    # X = entries/8 (2x2), R integer, Y a column; rho from the rigorous enclosure
    X = flint.fmpq_mat(2, 2, [flint.fmpq(v, 8) for v in x])
    R = flint.fmpq_mat(2, 2, r)
    assume(R.det() != 0 and any(y))
    sr = spectral_radius_enclosure(X)
    assume(0.05 < float(sr.mid()) < 0.99)
    ev = np.linalg.eigvals(np.array([[float(v) for v in row] for row in frac_matrix(X)]))
    assume(abs(abs(ev[0]) - abs(ev[1])) > 0.05 or abs(ev[0].imag) > 1e-9)   # simple eigenvalues
    rho = flint.fmpq(int((sr.upper() * 2**40).ceil().unique_fmpz()) + 1, 2**40)
    Y = GaussianMatrix(flint.fmpq_mat(2, 1, y))
    s = sup_upper_bound(GaussianMatrix(R), X, Y, rho)
    terms = 400
    brute = brute_force_sup(R, X, Y.re, Fraction(int(rho.p), int(rho.q)), terms)
    value = Fraction(int(s.value.p), int(s.value.q))
    assert value >= brute                                             # sound
    ratio = sorted(abs(ev))
    if abs(ev[0].imag) < 1e-9 and ratio[0] / ratio[1] < 0.8:
        assert value - brute <= Fraction(1, 10**9) * max(value, 1)   # tight (real dominant)
    else:
        assert float(value) <= 1.05 * float(brute) + 1e-12            # conjugate pair: phases dense


def test_exact_closed_loop_agrees_with_the_float_one(reactor):
    from model.control.plant import design_gains
    from verify.exact.matrices import exact_matrix

    g = design_gains(reactor)
    exact = exact_closed_loop(reactor.A, reactor.B, reactor.C, exact_matrix(g.K), exact_matrix(g.L))
    floats = closed_loop_matrices(g.A, g.B, g.C, g.K, g.L)
    for key in ("A_cl", "A_op", "L_cl", "C_cl"):
        E = np.array([[float(v) for v in row] for row in frac_matrix(exact[key])])
        assert np.allclose(E, floats[key], rtol=0, atol=1e-14), key
