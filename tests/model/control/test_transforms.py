"""Tests of model.control.transforms: the R choices of Section III-D (prop:Rc_existence)."""

import numpy as np
import pytest
from hypothesis import given, strategies as st

from verify.runtime.errors import DesignError, DimensionError, SystemFileError
from model.control.transforms import (closed_loop_matrices, eigenvector_transform, inf_norm,
                              jordan_transform, load_user_transform, make_transform,
                              user_transform)


def _naive_inf_norm(M):
    return max(sum(abs(complex(v)) for v in row) for row in np.asarray(M).tolist())


@given(st.lists(st.lists(st.floats(-5, 5), min_size=3, max_size=3), min_size=3, max_size=3))
def test_inf_norm_matches_row_sum_oracle(rows):
    assert inf_norm(rows) == pytest.approx(_naive_inf_norm(rows), rel=1e-12, abs=1e-12)


@given(st.lists(st.floats(-0.95, 0.95).filter(lambda x: abs(x) > 1e-3), min_size=2, max_size=4,
                unique=True),
       st.integers(0, 10**6))
def test_eigenvector_transform_diagonalizes_with_unit_columns(eigs, seed):
    eigs = sorted(eigs)
    if min(np.diff(eigs)) < 1e-2:
        return
    rng = np.random.default_rng(seed)
    n = len(eigs)
    S = rng.normal(size=(n, n)) + 2 * np.eye(n)
    if np.linalg.cond(S) > 1e4:
        return
    X = S @ np.diag(eigs) @ np.linalg.inv(S)
    T = eigenvector_transform(X, target="X")
    D = T.R @ X @ T.R_inv
    assert np.allclose(D - np.diag(np.diag(D)), 0, atol=1e-8)
    assert inf_norm(D) == pytest.approx(max(abs(e) for e in eigs), rel=1e-8)
    # the columns of V = R^-1 have unit 2-norm (the Section V convention)
    assert np.allclose(np.linalg.norm(T.R_inv, axis=0), 1.0)


@given(st.integers(-3, 3), st.integers(1, 4), st.integers(-3, 3),
       st.sampled_from([0.5, 0.1, 0.01]), st.integers(0, 10**6))
def test_jordan_transform_meets_prop_Rc_existence(lam, k, mu, eps, seed):
    """eq:max_norm_prop: ||R X R^-1|| <= varrho(X) + eps, and R X R^-1 = eps J exactly in shape."""
    rng = np.random.default_rng(seed)
    n = k + 1
    J = np.diag([float(lam)] * k + [float(mu)])
    for i in range(k - 1):
        J[i, i + 1] = 1.0
    # unimodular integer similarity keeps the matrix exactly integer
    U = np.eye(n)
    for _ in range(3):
        i, j = rng.choice(n, size=2, replace=False)
        U[i] += rng.integers(-1, 2) * U[j]
    X = U @ J @ np.linalg.inv(U)
    X = np.round(X)
    T = jordan_transform(X, epsilon=eps, target="X")
    radius = max(abs(lam), abs(mu))
    assert inf_norm(T.R @ X @ T.R_inv) <= radius + eps + 1e-9
    assert T.defective == (k >= 2)


def test_jordan_of_distinct_eigenvalues_equals_eigenvector_choice():
    X = np.array([[0.5, 0.2], [0.1, -0.3]])
    a, b = jordan_transform(X, epsilon=0.1, target="X"), eigenvector_transform(X, target="X")
    assert not a.defective and np.allclose(a.R, b.R)
    assert "eps unused" in a.note


def test_jordan_block_structure():
    X = np.array([[2.0, 1.0], [0.0, 2.0]])
    T = jordan_transform(X, epsilon=0.25, target="X")
    assert np.allclose(T.R @ X @ T.R_inv, [[2.0, 0.25], [0.0, 2.0]])


@pytest.mark.parametrize("eps", [0, -1, float("nan"), "x"])
def test_jordan_rejects_bad_epsilon(eps):
    with pytest.raises(DesignError, match="epsilon must be a positive number"):
        jordan_transform(np.eye(2), epsilon=eps, target="X")


def test_eigenvector_transform_rejects_defective():
    with pytest.raises(DesignError, match="no well-conditioned eigenvector basis"):
        eigenvector_transform(np.array([[1.0, 1.0], [0.0, 1.0]]), target="X")


def test_user_transform_file(tmp_path):
    p = tmp_path / "r.toml"
    p.write_text('R = [["1/2", 0], [0, 2]]\nR_imag = [[0, 0], [1, 0]]\n')
    T = load_user_transform(p, n=2)
    assert np.allclose(T.R, [[0.5, 0], [1j, 2]])
    assert np.allclose(T.R @ T.R_inv, np.eye(2))
    assert make_transform(str(p), A=np.eye(2), n=2).kind == "user"
    with pytest.raises(DimensionError, match="must be 3x3"):
        load_user_transform(p, n=3)


@pytest.mark.parametrize("text, message", [
    ("S = [[1]]\n", "must have a key 'R'"),
    ("R = [[1]]\nextra = 1\n", "unknown key"),
    ("R = [[1, 2], [2, 4]]\n", "singular"),
    ("R = [[\n", "not valid TOML"),
])
def test_user_transform_file_errors(tmp_path, text, message):
    p = tmp_path / "r.toml"
    p.write_text(text)
    with pytest.raises((SystemFileError, DesignError), match=message):
        load_user_transform(p)


def test_user_transform_missing_file(tmp_path):
    # a file name is read as a file: "no such file", not "unknown R choice"
    with pytest.raises(SystemFileError, match="no such file"):
        make_transform(str(tmp_path / "absent.toml"), A=np.eye(2))
    with pytest.raises(SystemFileError, match="is a directory"):
        make_transform(str(tmp_path), A=np.eye(2))
    with pytest.raises(DesignError, match="unknown R choice"):
        make_transform("absent", A=np.eye(2))
    with pytest.raises(SystemFileError, match="cannot read"):
        load_user_transform(tmp_path / "absent.toml")


def test_user_transform_shape_errors():
    with pytest.raises(DimensionError, match="square"):
        user_transform([[1, 2, 3]])


def test_closed_loop_matrices_blocks():
    rng = np.random.default_rng(1)
    A, B, C = rng.normal(size=(3, 3)), rng.normal(size=(3, 2)), rng.normal(size=(1, 3))
    K, L = rng.normal(size=(2, 3)), rng.normal(size=(3, 1))
    m = closed_loop_matrices(A, B, C, K, L)
    # z = [x; e], x+ = (A-BK) x + BK e, e+ = (A-LC) e without DoS, A e with DoS
    x, e = rng.normal(size=3), rng.normal(size=3)
    z = np.concatenate([x, e])
    assert np.allclose(m["A_cl"] @ z, np.concatenate([(A - B @ K) @ x + B @ K @ e, (A - L @ C) @ e]))
    assert np.allclose(m["A_op"] @ z, np.concatenate([(A - B @ K) @ x + B @ K @ e, A @ e]))
    assert np.allclose(m["C_cl"] @ z, C @ x)
    assert np.allclose(m["L_cl"], np.vstack([np.zeros((3, 1)), L]))


def test_make_transform_targets():
    A = np.array([[1.2, 0.3], [0.0, 0.5]])
    B = np.array([[0.0], [1.0]])
    C = np.array([[1.0, 0.0]])
    K = np.array([[0.5, 0.4]])
    L = np.array([[1.0], [0.2]])
    for choice, target, size in [("eig-A", "A", 2), ("eig-ALC", "A-LC", 2), ("eig-Acl", "A_cl", 4),
                                 ("jordan-A", "A", 2)]:
        T = make_transform(choice, A=A, B=B, C=C, K=K, L=L)
        assert T.target == target and T.n == size
