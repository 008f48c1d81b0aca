"""verify.observability.structure: the lem:one_cycle bounds and the rank characterization, and dosbench structure.

The lem:one_cycle formula by brute force over residue sets, the rank characterization by exact
ranks of O({s_m}), both against verify.decision.decide, its time bound against every admissible
attack; then the command line.
"""

import itertools
import json
import math
from fractions import Fraction

import pytest
from hypothesis import assume, given, settings, strategies as st

from oracles.plants import unimodular
from dosbench.cli import main
from verify.exact.matrices import exact_matrix
from verify.observability.primitives import generalized_observability_matrix, is_observable
from verify.observability.structure import (eigenvalue_structure, one_cycle_max_varpi,
                                            one_cycle_time_bound, structure_bounds)

from tests.verify.observability.structure_cases import (conjugate, cyclic_permutation,
                                                        radical_companion, scaled_companion_phi)


# ----------------------------------------------------------------------------- lem:one_cycle


def not_observable_formula(zeta, n, varpi):
    """The issue's claim: not observable under varpi <=> varpi >= 1 and ceil((zeta-n+1)/varpi) <= n-1."""
    return varpi >= 1 and -(-(zeta - n + 1) // varpi) <= n - 1


def not_observable_brute(zeta, n, varpi):
    """rank O = min(#distinct received residues, n): not observable iff some admissible
    residue set R (non-empty, every cyclic gap <= varpi + 1) has |R| <= n - 1."""
    for size in range(1, n):
        for R in itertools.combinations(range(zeta), size):
            gaps = [(R[(i + 1) % size] - R[i]) % zeta or zeta for i in range(size)]
            if max(gaps) <= varpi + 1:
                return True
    return False


@pytest.mark.parametrize("zeta", [2, 3, 5, 7, 11])
def test_one_cycle_formula_by_brute_force(zeta):
    for n in range(1, zeta + 1):
        for varpi in range(0, zeta + 2):
            assert not_observable_formula(zeta, n, varpi) == not_observable_brute(zeta, n, varpi)
        observable = [v for v in range(0, zeta + 2) if not not_observable_brute(zeta, n, v)]
        mv = one_cycle_max_varpi(zeta, n)
        if mv == "unbounded":
            assert n == 1 and len(observable) == zeta + 2
        else:
            assert observable == list(range(0, mv + 1))


@pytest.mark.parametrize("M, C", [
    (scaled_companion_phi(5, 2), [[1, 0, 0, 0]]),
    (cyclic_permutation(5, 1), [[1, 0, 0, 0, 0]]),
    ([[0, 2], [-2, -2]], [[1, 0]]),
    (radical_companion(3, 2), [[1, 2, 0]]),
])
def test_rank_characterization_by_exact_ranks(M, C):
    """lem:one_cycle + thm:evans: rank O({s_m}) = min(#distinct residues of s_m mod zeta, n)."""
    A, C = exact_matrix(M), exact_matrix(C)
    s = eigenvalue_structure(A, C)
    (c,) = s.classes
    zeta, n = c.zeta, c.size
    for k in range(1, 2 * zeta + 1):
        for times in itertools.combinations(range(2 * zeta), k):
            if times[0] != 0 and k > 3:
                continue
            r = generalized_observability_matrix(A, C, list(times)).rank()
            assert r == min(len({t % zeta for t in times}), n), times


@st.composite
def single_block_plants(draw):
    zeta = draw(st.sampled_from([2, 3, 5, 7]))
    kind = draw(st.sampled_from(["P", "Phi", "radical", "scalar"]))
    lam = draw(st.sampled_from([1, 2, -1, 3]))
    if kind == "P":
        M = cyclic_permutation(zeta, lam)
    elif kind == "Phi":
        assume(zeta >= 3)
        M = scaled_companion_phi(zeta, lam)
    elif kind == "radical":
        M = radical_companion(zeta, draw(st.sampled_from([2, 3, -2])))
    else:
        M = [[lam]]
    n = len(M)
    C = draw(st.lists(st.integers(-2, 2), min_size=n, max_size=n))
    ops = draw(st.lists(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1), st.integers(-2, 2)),
                        max_size=4))
    U = unimodular(n, ops)
    A = conjugate(M, U)
    Cq = exact_matrix([C]) * U.inv()
    assume(is_observable(A, Cq))          # single output, simple eigenvalues: all c_j != 0
    return A, Cq


@settings(max_examples=30)
@given(single_block_plants())
def test_one_cycle_against_decision_procedure(plant):
    from verify.decision.decide import decide, max_varpi

    A, C = plant
    s = eigenvalue_structure(A, C)
    assert s.assumption_diagonal and s.bounds.single_block
    (c,) = s.classes
    zeta, n = c.zeta, c.size
    for varpi in range(0, zeta + 2):
        assert decide(A, C, varpi).observable == (not not_observable_formula(zeta, n, varpi)), varpi
    expected = "unbounded" if n == 1 else -(-zeta // (n - 1)) - 2
    assert max_varpi(A, C) == expected == one_cycle_max_varpi(zeta, n)
    if n >= 2:
        assert s.to_json()["bounds"]["one_cycle"]["max_varpi"] == expected


@pytest.mark.parametrize("M, C, expected", [
    ([[0, 2], [-2, -2]], [[1, 0]], 1),
    (cyclic_permutation(5), [[1, 0, 0, 0, 0]], 0),
    (cyclic_permutation(7, 2), [[1, 0, 0, 0, 0, 0, 0]], 0),
    (scaled_companion_phi(5, 1), [[1, 0, 0, 0]], 0),
    (scaled_companion_phi(7, 3), [[1, 0, 0, 0, 0, 0]], 0),
    (scaled_companion_phi(3, 5), [[1, 0]], 1),
])
def test_issue_examples_max_varpi(M, C, expected):
    from verify.decision.decide import max_varpi

    assert max_varpi(exact_matrix(M), exact_matrix(C)) == expected


def admissible_prefixes(T, Pi_d, nu_d):
    """All sigma in {0,1}^T (1 = received) with Phi_d(k) <= Pi_d + nu_d k for k = 1..T."""
    out = []

    def rec(prefix, attacks):
        k = len(prefix)
        if k == T:
            out.append(prefix)
            return
        for bit in (1, 0):
            a = attacks + (bit == 0)
            if a <= Pi_d + nu_d * (k + 1):
                rec(prefix + [bit], a)

    rec([], 0)
    return out


@pytest.mark.parametrize("M, C, Pi_d, nu_d", [
    ([[0, 2], [-2, -2]], [[1, 0]], 1, Fraction(1, 2)),
    ([[0, 2], [-2, -2]], [[1, 0]], 2, Fraction(1, 3)),
    ([[0, 2], [-2, -2]], [[1, 0]], 0, Fraction(3, 5)),
    (cyclic_permutation(3), [[1, 0, 0]], 1, Fraction(1, 6)),
    (cyclic_permutation(3), [[1, 0, 0]], 2, Fraction(0)),
    (scaled_companion_phi(5, 1), [[1, 0, 0, 0]], 1, Fraction(1, 5)),
])
def test_one_cycle_time_bound_holds_for_every_attack(M, C, Pi_d, nu_d):
    """lem:one_cycle: under Phi_d(k) <= Pi_d + nu_d k, O({s_m}) over [0, (ell_e+1) zeta) has full rank."""
    A, C = exact_matrix(M), exact_matrix(C)
    s = eigenvalue_structure(A, C)
    (c,) = s.classes
    assert nu_d < s.bounds.one_cycle_nu_d
    ell, T = one_cycle_time_bound(c.zeta, c.size, Pi_d, nu_d)
    assert T == (ell + 1) * c.zeta and ell == math.floor(Pi_d / (c.zeta - c.size + 1 - c.zeta * nu_d))
    sigmas = admissible_prefixes(T, Pi_d, nu_d)
    assert sigmas
    for sigma in sigmas:
        times = [k for k, bit in enumerate(sigma) if bit]
        assert times and generalized_observability_matrix(A, C, times).rank() == s.n, sigma


def test_bounds_without_assumption_and_time_bound_edge():
    b = structure_bounds([], assumption_diagonal=False, single_output=True, observable=True)
    assert not b.applies and b.thm_prime_nu_d is None
    assert one_cycle_time_bound(5, 5, 2, Fraction(1, 5)) is None
    assert one_cycle_time_bound(1, 1, 3, Fraction(1, 2)) == (6, 7)


# ----------------------------------------------------------------------------- CLI


def test_cli_structure_circulant5(capsys):
    assert main(["structure", "circulant5", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["period"] == 5 and data["zeta"] == 5 and data["diagonalizable"] is True
    assert data["assumption_diagonal"] is True and data["reason"] is None
    assert data["single_output"] is True
    assert [(c["size"], c["zeta"], c["residues"], c["lambda_minpoly"]) for c in data["classes"]] == \
        [(5, 5, [0, 1, 2, 3, 4], "x - 1")]
    assert data["bounds"]["thm_prime"]["nu_d_below"] == "1/5"
    assert data["bounds"]["thm_prime"]["Z_known"] is False
    assert data["bounds"]["one_cycle"]["nu_d_below"] == "1/5"
    assert data["bounds"]["one_cycle"]["max_varpi"] == 0
    assert main(["structure", "circulant5"]) == 0
    out = capsys.readouterr().out
    assert "assump:diagonal: holds" in out and "nu_d < 1/5" in out and "Z(A,C) unknown" in out


def test_cli_structure_duration_and_failure(capsys):
    assert main(["structure", "circulant5", "--duration", "2,1/10", "--json"]) == 0
    dur = json.loads(capsys.readouterr().out)["bounds"]["duration"]
    assert dur == {"Pi_d": "2", "nu_d": "1/10", "thm_prime_condition": True,
                   "one_cycle": {"ell_e": 4, "time": 25}}
    assert main(["structure", "circulant4", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["assumption_diagonal"] is False and "order 4" in data["reason"]
    assert data["bounds"]["thm_prime"] is None


@pytest.mark.parametrize("args, message", [
    (["structure", "nosuch"], "no file and no embedded system"),
    (["structure", "circulant5", "--duration", "1"], "two numbers"),
    (["structure", "circulant5", "--duration", "1,2"], "argument --duration: nu_d must lie in [0, 1], got 2"),
    (["structure", "circulant5", "--duration=-1,0"], "argument --duration: Pi_d must lie in [0, 1000000], got -1"),
    (["structure"], "required"),
])
def test_cli_structure_bad_input(capsys, args, message):
    # in-process (the process's exit 2 and one line: tests/dosbench/test_cli_foundation.py)
    try:
        code = main(args)
    except SystemExit as exc:                            # argparse's errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert err.count("\n") == 1 and message in err and "Traceback" not in err
