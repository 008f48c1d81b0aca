"""Plant and gains (model/control/plant.py): Section V defaults, overrides, Schur checks, ZOH."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st
from hypothesis.extra import numpy as hnp

from model.control.plant import (c2d_zoh, design_gains, dlqe_gain, dlqr_gain, float_matrices, is_schur,
                                 spectral_radius)
from verify.runtime.errors import DesignError, DimensionError
from verify.exact.matrices import matrix_to_numpy
from verify.systems.files import load_system, parse_system


@pytest.fixture(scope="module")
def reactor():
    return load_system("batch_reactor")


def _kalman_by_iteration(A, C, W, V, steps=5000):
    """Independent oracle: iterate the filter Riccati recursion to its fixed point."""
    P = np.eye(A.shape[0])
    for _ in range(steps):
        S = C @ P @ C.T + V
        P_next = A @ P @ A.T - A @ P @ C.T @ np.linalg.solve(S, C @ P @ A.T) + W
        if np.max(np.abs(P_next - P)) < 1e-14 * max(1.0, np.max(np.abs(P))):
            P = P_next
            break
        P = P_next
    return A @ P @ C.T @ np.linalg.inv(C @ P @ C.T + V), P


def _lqr_by_iteration(A, B, Q, R, steps=5000):
    P = Q.copy()
    for _ in range(steps):
        K = np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)
        P_next = Q + A.T @ P @ (A - B @ K)
        if np.max(np.abs(P_next - P)) < 1e-14 * max(1.0, np.max(np.abs(P))):
            P = P_next
            break
        P = P_next
    return np.linalg.solve(R + B.T @ P @ B, B.T @ P @ A)


def test_defaults_are_section_v(reactor):
    d = design_gains(reactor)
    A, B, C = float_matrices(reactor)
    L_oracle, _ = _kalman_by_iteration(A, C, np.eye(4), 0.1 * np.eye(2))
    K_oracle = _lqr_by_iteration(A, B, np.eye(4), np.eye(2))
    # dlqe returns the predictor form A P C^T (C P C^T + R_n)^{-1}
    np.testing.assert_allclose(d.L, L_oracle, rtol=1e-9, atol=1e-11)
    np.testing.assert_allclose(d.K, K_oracle, rtol=1e-9, atol=1e-11)
    assert d.gain_source.startswith("dlqr/dlqe defaults")
    assert is_schur(d.A_BK) and is_schur(d.A_LC)
    # Section V / DESIGN.md: rho(A) = theta_a = 1.4891 after ZOH with h = 0.2
    assert abs(spectral_radius(d.A) - 1.4891) < 5e-5


_SMALL = st.floats(-2, 2, allow_subnormal=False).map(lambda v: round(v, 3))


@settings(max_examples=10)
@given(st.integers(1, 3).flatmap(lambda n: st.tuples(hnp.arrays(np.float64, (n, n), elements=_SMALL),
                                                     hnp.arrays(np.float64, (n, 2), elements=_SMALL),
                                                     hnp.arrays(np.float64, (1, n), elements=_SMALL))))
def test_gains_are_python_controls_dlqr_and_dlqe(plant):
    """dlqr_gain / dlqe_gain (scipy, without importing python-control) agree with
    python-control's dlqr / dlqe on random plants that are controllable and observable with
    margin (so that both solvers succeed); the iterations above are the independent oracle
    of the defaults and of the design table (test_defaults_are_section_v and below)."""
    import control

    A, B, C = plant
    n = A.shape[0]
    ctrb = np.hstack([np.linalg.matrix_power(A, j) @ B for j in range(n)])
    obsv = np.vstack([C @ np.linalg.matrix_power(A, j) for j in range(n)])
    assume(np.linalg.svd(ctrb, compute_uv=False)[-1] > 0.1 and np.linalg.svd(obsv, compute_uv=False)[-1] > 0.1)
    Q, R, W, V = np.eye(n), np.diag([1.0, 2.0]), np.eye(n), 0.1 * np.eye(1)
    K = dlqr_gain(A, B, Q, R)
    L = dlqe_gain(A, C, W, V)
    np.testing.assert_allclose(K, control.dlqr(A, B, Q, R)[0], rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(L, control.dlqe(A, np.eye(n), C, W, V)[0], rtol=1e-9, atol=1e-10)


def test_predictor_form_differs_from_filter_form(reactor):
    # The filter form P C^T (C P C^T + R_n)^{-1} is a different gain: make sure we are
    # not accidentally returning it.
    d = design_gains(reactor)
    _, P = _kalman_by_iteration(d.A, d.C, np.eye(4), 0.1 * np.eye(2))
    filter_form = P @ d.C.T @ np.linalg.inv(d.C @ P @ d.C.T + 0.1 * np.eye(2))
    assert np.max(np.abs(d.L - filter_form)) > 1e-2
    np.testing.assert_allclose(d.L, d.A @ filter_form, rtol=1e-9, atol=1e-11)


def test_c2d_agrees_with_exact_zoh(reactor):
    Ac = np.array(matrix_to_numpy(reactor.A_c), dtype=float)
    Bc = np.array(matrix_to_numpy(reactor.B_c), dtype=float)
    C = np.array(matrix_to_numpy(reactor.C), dtype=float)
    Ad, Bd, Cd = c2d_zoh(Ac, Bc, C, 0.2)
    A, B, _ = float_matrices(reactor)
    np.testing.assert_allclose(Ad, A, rtol=0, atol=1e-12)
    np.testing.assert_allclose(Bd, B, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(Cd, C)


def test_design_table_overrides_defaults():
    data = {"name": "t", "A": [[2, 0], [0, "1/2"]], "B": [[1], [0]], "C": [[1, 1]],
            "design": {"Q": [[10, 0], [0, 1]], "measurement_noise": [[1]]}}
    s = parse_system(data)
    d = design_gains(s)
    assert d.gain_source == "design table"
    np.testing.assert_array_equal(d.weights["Q_lqr"], [[10, 0], [0, 1]])
    A, B, C = float_matrices(s)
    np.testing.assert_allclose(d.K, _lqr_by_iteration(A, B, np.diag([10.0, 1.0]), np.eye(1)),
                               rtol=1e-9)
    np.testing.assert_allclose(d.L, _kalman_by_iteration(A, C, np.eye(2), np.eye(1))[0], atol=1e-12,
                               rtol=1e-9)
    # keywords win over the table
    d2 = design_gains(s, Q_lqr=np.eye(2))
    assert d2.gain_source == "keywords"
    np.testing.assert_array_equal(d2.weights["Q_lqr"], np.eye(2))


def test_gains_given_directly_in_table():
    data = {"A": [[2]], "B": [[1]], "C": [[1]], "design": {"K": [["1.5"]], "L": [["1.75"]]}}
    d = design_gains(parse_system(data))
    assert d.K.tolist() == [[1.5]] and d.L.tolist() == [[1.75]]


@pytest.mark.parametrize("kwargs, match", [
    ({"K": [[0.0]], "L": [[1.75]]}, r"A - BK is not Schur stable"),
    ({"K": [[1.5]], "L": [[1.0]]}, r"A - LC is not Schur stable"),
    ({"K": [[3.0]], "L": [[1.5]]}, r"A - BK is not Schur stable"),   # eigenvalue exactly -1
    ({"R_lqr": [[0.0]]}, r"LQR weight R must be positive definite"),
    ({"Q_lqr": [[-1.0]]}, r"LQR weight Q must be positive semidefinite"),
    ({"K": [[1.0, 2.0]]}, r"K must be 1x1"),
])
def test_design_errors(kwargs, match):
    s = parse_system({"A": [[2]], "B": [[1]], "C": [[1]]})
    err = DimensionError if "1x1" in match else DesignError
    with pytest.raises(err, match=match):
        design_gains(s, **kwargs)


def test_unstabilizable_plant_rejected():
    # (A, B) not stabilizable: dlqr fails or the Schur check catches it
    s = parse_system({"A": [[2, 0], [0, 3]], "B": [[1], [0]], "C": [[1, 1]]})
    with pytest.raises(DesignError) as info:
        design_gains(s)
    # the failure inside python-control is kept as the cause (raise ... from exc)
    assert str(info.value).startswith("dlqr failed") and info.value.__cause__ is not None


@given(hnp.arrays(np.float64, (3, 3), elements=st.floats(-1.5, 1.5, allow_subnormal=False)))
def test_is_schur_agrees_with_eigenvalues_away_from_boundary(M):
    r = spectral_radius(M)
    if abs(r - 1) < 1e-6:
        return
    assert is_schur(M) == (r < 1)


def test_is_schur_exact_on_boundary():
    assert not is_schur(np.array([[0.0, 1.0], [1.0, 0.0]]))        # eigenvalues +-1
    assert not is_schur(np.array([[0.0, -1.0], [1.0, 0.0]]))       # +-i
    assert is_schur(np.array([[1.0 - 2.0**-52]]))                  # 1 - eps is inside
    assert not is_schur(np.array([[np.nan]]))


def test_pole_placement(reactor):
    d = design_gains(reactor, controller_poles=[0.5, 0.4, 0.3, 0.2],
                     observer_poles=[0.1, -0.1, 0.2 + 0.1j, 0.2 - 0.1j])
    assert d.gain_source == "keywords"
    np.testing.assert_allclose(sorted(np.linalg.eigvals(d.A_BK).real), [0.2, 0.3, 0.4, 0.5],
                               atol=1e-8)
    ev = np.linalg.eigvals(d.A_LC)
    np.testing.assert_allclose(sorted(np.abs(ev)), sorted(np.abs([0.1, -0.1, 0.2 + 0.1j, 0.2 - 0.1j])),
                               atol=1e-8)
    with pytest.raises(DimensionError, match=r"controller_poles needs 4 poles, got 2"):
        design_gains(reactor, controller_poles=[0.5, 0.4])
    with pytest.raises(DesignError, match=r"A - BK is not Schur stable"):
        design_gains(reactor, controller_poles=[1.5, 0.4, 0.3, 0.2])
