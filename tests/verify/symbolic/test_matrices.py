"""Matrices over Q(p) (verify.symbolic.matrices): the SymPy front end, products, and the
observability matrices against the numeric ``verify.observability.primitives`` at rational points.
"""

import pytest
import sympy
from hypothesis import given, settings, strategies as st

from properties.strategies import parameter_points, parametric_plants
from verify.observability.primitives import generalized_observability_matrix, sigma_observability_matrix
from verify.runtime.errors import DimensionError, ParseError
from verify.symbolic.matrices import symbolic_matrix
from verify.symbolic.points import realize_at

k_ = sympy.Symbol("k", real=True)


@given(parametric_plants(max_n=3), st.lists(st.integers(0, 6), min_size=1, max_size=4, unique=True),
       parameter_points(irrational=False))
@settings(max_examples=30)
def test_symbolic_observability_matrix_at_rational_points(plant, times, point):
    times = sorted(times)
    num = plant.at(point)
    O = plant.observability_matrix(times=times)
    R, d = realize_at(O, point)
    assert d == 1 and R == generalized_observability_matrix(num.A, num.C, times)
    sigma = [1 if t in times else 0 for t in range(max(times) + 1)]
    Os = plant.observability_matrix(sigma=sigma)
    assert realize_at(Os, point)[0] == sigma_observability_matrix(num.A, num.C, sigma)


def test_sympy_front_end():
    k = sympy.Symbol("k")
    M = symbolic_matrix(sympy.Matrix([[k**2, 1], [0, 1 / (k - 1)]]))
    assert M.parameters == ("k",) and M.to_strings() == [["k^2", "1"], ["0", "(1)/(k - 1)"]]
    assert sympy.simplify(M.to_sympy() - sympy.Matrix([[k_**2, 1], [0, 1 / (k_ - 1)]])) == sympy.zeros(2)
    assert "\\frac{1}{k - 1}" in M.latex()
    for bad, fragment in ((sympy.sqrt(2) * k, "not a rational function over Q"),
                          (sympy.pi, "not a rational function"),
                          (sympy.Symbol("q") * k, "unknown symbol 'q'")):
        with pytest.raises(ParseError, match=fragment):
            symbolic_matrix(sympy.Matrix([[bad]]), ["k"])
    with pytest.raises(DimensionError):
        symbolic_matrix([["k", 1], ["k"]], ["k"])
    A = symbolic_matrix([[1, "k"], [0, 1]], ["k"])
    assert (A * A).to_strings() == [["1", "2*k"], ["0", "1"]]
