"""Cyclotomic rank (verify.exact.cyclotomic) against two independent oracles.

Oracles (share nothing with the elimination or the modular reduction):

* ``naive_rank``: the largest k with a nonzero k x k minor, each minor by the Leibniz
  formula in Z[x] and reduced modulo Phi_m (exact, tiny matrices only);
* ``acb_determinant``: the complex determinant with rigorous ball arithmetic; an
  enclosure excluding 0 proves the matrix invertible.

References: thm:evans (Evans & Isaacs, Theorem 6), lem:one_cycle.
"""

import itertools
import json

import flint
import pytest
from hypothesis import given, settings, strategies as st

from dosbench.cli import main
from verify.exact.cyclotomic import (CyclotomicRank, cyclotomic_polynomial, cyclotomic_rank, exact_rank,
                               format_cyclotomic, generalized_vandermonde, modular_rank,
                               primes_one_mod, reduce_entry, root_of_unity_mod, vandermonde_rank)
from verify.runtime.errors import DimensionError, InputError, InvalidArgument

PRIMES = [2, 3, 5, 7, 11, 13]


# ----------------------------------------------------------------------------- oracles

def _perm_sign(p):
    sign, seen = 1, [False] * len(p)
    for i in range(len(p)):
        if not seen[i]:
            j, length = i, 0
            while not seen[j]:
                seen[j] = True
                j = p[j]
                length += 1
            if length % 2 == 0:
                sign = -sign
    return sign


def leibniz_det_mod_phi(M, m):
    """det of a square matrix of coefficient lists, as an fmpz_poly reduced mod Phi_m."""
    phi = flint.fmpz_poly.cyclotomic(m)
    k = len(M)
    total = flint.fmpz_poly(0)
    for p in itertools.permutations(range(k)):
        term = flint.fmpz_poly(_perm_sign(p))
        for i in range(k):
            term *= flint.fmpz_poly(list(M[i][p[i]]) or [0])
        total += term
    return total % phi


def naive_rank(M, m):
    rows, cols = len(M), len(M[0])
    for k in range(min(rows, cols), 0, -1):
        for R in itertools.combinations(range(rows), k):
            for C in itertools.combinations(range(cols), k):
                if leibniz_det_mod_phi([[M[i][j] for j in C] for i in R], m) != 0:
                    return k
    return 0


def acb_determinant(M, m):
    w = [flint.acb(flint.arb(2 * i) / m).exp_pi_i() for i in range(m)]
    entries = [[sum((c * w[i % m] for i, c in enumerate(e)), flint.acb(0)) for e in row] for row in M]
    return flint.acb_mat(entries).det()


def apply_right(M, v, m):
    """M v in Q[x]/Phi_m, each entry as fmpq_poly (independent of the module's checker)."""
    phi = flint.fmpq_poly(flint.fmpz_poly.cyclotomic(m))
    return [sum((flint.fmpq_poly(list(x)) * flint.fmpq_poly(list(y)) for x, y in zip(row, v)),
                flint.fmpq_poly(0)) % phi for row in M]


# ----------------------------------------------------------------------------- strategies

@st.composite
def distinct_residues(draw, zeta, size):
    """``size`` integers pairwise distinct mod zeta, not necessarily reduced (0 <= a < 3 zeta)."""
    res = draw(st.lists(st.integers(0, zeta - 1), min_size=size, max_size=size, unique=True))
    return [r + zeta * draw(st.integers(0, 2)) for r in res]


@st.composite
def evans_case(draw):
    zeta = draw(st.sampled_from(PRIMES))
    n = draw(st.integers(1, min(zeta, 7)))
    return zeta, draw(distinct_residues(zeta, n)), draw(distinct_residues(zeta, n))


@st.composite
def cyclotomic_matrices(draw, max_size=4):
    """Small matrices over Z[w_m], often rank deficient (low-rank products, repeated rows)."""
    m = draw(st.integers(1, 12))
    rows = draw(st.integers(1, max_size))
    cols = draw(st.integers(1, max_size))
    entry = st.lists(st.integers(-2, 2), min_size=0, max_size=m + 1)
    kind = draw(st.sampled_from(["random", "lowrank", "vandermonde"]))
    if kind == "random":
        M = [[draw(entry) for _ in range(cols)] for _ in range(rows)]
    elif kind == "vandermonde":
        a = draw(st.lists(st.integers(0, 2 * m), min_size=cols, max_size=cols))
        b = draw(st.lists(st.integers(0, 2 * m), min_size=rows, max_size=rows))
        M = generalized_vandermonde(m, a, b)
    else:
        r = draw(st.integers(1, max(1, min(rows, cols) - 1)))
        X = [[draw(entry) for _ in range(r)] for _ in range(rows)]
        Y = [[draw(entry) for _ in range(cols)] for _ in range(r)]
        M = []
        for i in range(rows):
            row = []
            for j in range(cols):
                p = flint.fmpz_poly(0)
                for t in range(r):
                    p += flint.fmpz_poly(X[i][t] or [0]) * flint.fmpz_poly(Y[t][j] or [0])
                row.append([int(c) for c in p.coeffs()] or [0])
            M.append(row)
    return m, M


# ----------------------------------------------------------------------------- thm:evans

@given(evans_case())
def test_evans_isaacs_every_square_vandermonde_invertible(case):
    zeta, a, b = case
    r = vandermonde_rank(zeta, a, b)
    assert (r.rank, r.full_rank, r.method) == (len(a), True, "modular")
    assert r.prime % zeta == 1 and r.witness is None


@settings(max_examples=25)
@given(evans_case())
def test_evans_isaacs_exact_path_and_complex_determinant(case):
    zeta, a, b = case
    assert exact_rank(generalized_vandermonde(zeta, a, b), zeta).rank == len(a)
    assert not acb_determinant(generalized_vandermonde(zeta, a, b), zeta).contains(0)


def test_composite_counterexample_zeta4_kernel_vector():
    r = vandermonde_rank(4, [0, 2], [0, 2])
    assert (r.rank, r.full_rank, r.method, r.prime) == (1, False, "exact", None)
    assert r.witness == ((1,), (-1,)) and r.witness_side == "right"
    V = generalized_vandermonde(4, [0, 2], [0, 2])
    assert all(e == 0 for e in apply_right(V, r.witness, 4))
    assert acb_determinant(V, 4).contains(0)


@pytest.mark.parametrize("zeta, a, b", [
    (4, [0, 1, 2, 3], [0, 2, 1, 3]),      # the full DFT of order 4 is invertible
    (6, [0, 1, 2], [0, 3, 1]),
    (9, [0, 3], [0, 3]),
])
def test_composite_orders_agree_with_oracles(zeta, a, b):
    V = generalized_vandermonde(zeta, a, b)
    assert vandermonde_rank(zeta, a, b).rank == naive_rank(V, zeta)


def test_composite_order_six_singular_with_witness():
    # a = {0, 3}, b = {0, 2}: rows (1, 1), (1, w^6 = 1): singular although residues are distinct
    r = vandermonde_rank(6, [0, 3], [0, 2])
    assert r.rank == 1 and not r.full_rank
    assert all(e == 0 for e in apply_right(generalized_vandermonde(6, [0, 3], [0, 2]), r.witness, 6))


# ----------------------------------------------------------------------------- differential

@given(cyclotomic_matrices())
def test_auto_and_exact_agree_with_naive_minors(case):
    m, M = case
    expected = naive_rank(M, m)
    auto, exact = cyclotomic_rank(M, m), exact_rank(M, m)
    assert auto.rank == exact.rank == expected
    assert auto.full_rank == (expected == min(len(M), len(M[0])))
    if auto.method == "modular":          # a modular claim is only ever a full-rank claim
        assert auto.full_rank
    if exact.witness is not None:
        if exact.witness_side == "right":
            assert all(e == 0 for e in apply_right(M, exact.witness, m))
        else:
            Mt = [list(col) for col in zip(*M)]
            assert all(e == 0 for e in apply_right(Mt, exact.witness, m))
        assert any(c != (0,) for c in exact.witness)


@given(cyclotomic_matrices(max_size=4))
def test_modular_rank_is_a_lower_bound(case):
    m, M = case
    q = primes_one_mod(m)[0]
    assert modular_rank(M, m, q) <= exact_rank(M, m).rank


@settings(max_examples=30)
@given(cyclotomic_matrices(max_size=5))
def test_square_matrices_against_complex_determinant(case):
    m, M = case
    n = min(len(M), len(M[0]))
    M = [row[:n] for row in M[:n]]
    det = acb_determinant(M, m)
    r = cyclotomic_rank(M, m)
    if not det.contains(0):
        assert r.full_rank
    if not r.full_rank:
        assert det.contains(0)


def test_unlucky_primes_fall_back_to_exact():
    # det = q1 * q2 vanishes modulo both primes tried: the modular path must not decide
    q1, q2 = primes_one_mod(1, 2)
    r = cyclotomic_rank([[q1 * q2]], 1)
    assert (r.rank, r.full_rank, r.method) == (1, True, "exact")
    assert modular_rank([[q1 * q2]], 1, q1) == 0


def test_wide_matrix_deficiency_has_left_witness():
    r = exact_rank([[[1], [0, 1], [2]], [[2], [0, 2], [4]]], 5)
    assert r.rank == 1 and not r.full_rank and r.witness_side == "left"
    assert r.witness == ((2,), (-1,))


def test_full_rank_wide_matrix_has_no_witness():
    r = cyclotomic_rank([[1, 0, 1], [0, 1, 1]], 3, method="exact")
    assert r.full_rank and r.witness is None


# ----------------------------------------------------------------------------- helpers

def test_root_of_unity_has_exact_order():
    for m in (1, 2, 3, 4, 6, 12, 13):
        q = primes_one_mod(m)[0]
        h = root_of_unity_mod(m, q)
        assert pow(h, m, q) == 1
        assert all(pow(h, d, q) != 1 for d in range(1, m))
        # Phi_m(h) = 0 mod q: the reduction is a ring map from Z[w_m]
        assert int(flint.fmpz_poly.cyclotomic(m)(h)) % q == 0


def test_reduce_entry_and_format():
    assert reduce_entry([0, 0, 0, 1], 3) == 1
    assert reduce_entry([1, 1, 1], 3) == 0
    assert cyclotomic_polynomial(1) == flint.fmpq_poly([-1, 1])
    assert format_cyclotomic((0, 1, -1)) == "w - w^2"
    assert isinstance(vandermonde_rank(3, [0], [0]), CyclotomicRank)
    assert vandermonde_rank(3, [0, 1], [0, 1]).to_json()["witness"] is None


@pytest.mark.parametrize("call, error, match", [
    (lambda: cyclotomic_rank([[1]], 0), InputError, "must be >= 1"),
    (lambda: cyclotomic_rank([[1]], True), InvalidArgument, "must be an int"),
    (lambda: cyclotomic_rank([[1]], 10**5), InputError, "too large"),
    (lambda: cyclotomic_rank([], 3), DimensionError, "at least one row"),
    (lambda: cyclotomic_rank([[]], 3), DimensionError, "at least one column"),
    (lambda: cyclotomic_rank([[1, 2], [3]], 3), DimensionError, r"row 2 has 1 entries, expected 2"),
    (lambda: cyclotomic_rank([[[1, 0.5]]], 3), InvalidArgument, r"entry \(1, 1\).*integers"),
    (lambda: cyclotomic_rank([["1"]], 3), InvalidArgument, r"entry \(1, 1\)"),
    (lambda: cyclotomic_rank("abc", 3), InvalidArgument, "list of rows"),
    (lambda: cyclotomic_rank([[1]], 3, method="float"), InvalidArgument, "method"),
    (lambda: generalized_vandermonde(3, [], [0]), InputError, "non-empty"),
    (lambda: generalized_vandermonde(3, [0.5], [0]), InvalidArgument, "integers"),
    (lambda: root_of_unity_mod(4, 7), InputError, "not 1 modulo"),
])
def test_bad_arguments(call, error, match):
    with pytest.raises(error, match=match):
        call()


# ----------------------------------------------------------------------------- CLI

def test_cli_vandermonde_composite_witness(capsys):
    assert main(["vandermonde", "--zeta", "4", "--a", "0,2", "--b", "0,2", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["rank"] == 1 and data["full_rank"] is False and data["method"] == "exact"
    assert data["witness"] == [[1], [-1]] and "prime" not in data
    assert main(["vandermonde", "--zeta", "4", "--a", "0,2", "--b", "0,2"]) == 1
    out = capsys.readouterr().out
    assert "rank 1" in out and "kernel vector (V v = 0): (1, -1)" in out


def test_cli_vandermonde_prime_modular(capsys):
    assert main(["vandermonde", "--zeta", "7", "--a", "0,1,3", "--b", "0,2,5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert (data["rank"], data["full_rank"], data["method"]) == (3, True, "modular")
    assert data["prime"] % 7 == 1 and data["witness"] is None
    assert main(["vandermonde", "--zeta", "7", "--a", "0,1,3", "--b", "0,2,5", "--exact", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["method"] == "exact"


@pytest.mark.parametrize("args, message", [
    (["--zeta", "0", "--a", "0", "--b", "0"], "--zeta must be >= 1"),
    (["--zeta", "x", "--a", "0", "--b", "0"], "--zeta must be a non-negative integer"),
    (["--zeta", "20000", "--a", "0", "--b", "0"], "absurdly large"),
    (["--zeta", "5", "--a", "0,y", "--b", "0"], "--a must be a non-negative integer"),
    (["--zeta", "5", "--a", "0", "--b", ""], "comma-separated"),
    (["--zeta", "5", "--a", "0"], "required: --b"),
])
def test_cli_vandermonde_bad_input(capsys, args, message):
    # in-process (the process's exit 2 and one line: tests/dosbench/test_cli_foundation.py)
    try:
        code = main(["vandermonde", *args])
    except SystemExit as exc:                            # argparse's errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and message in err
    assert "Traceback" not in err
