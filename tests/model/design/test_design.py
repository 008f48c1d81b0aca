"""Coder design (``model.design.coder``) and its certificates (``model.design.certified_bounds``).

The designs are computed once per module with small search budgets (a few seconds in
total); they must still beat the paper's choice, so the search itself is exercised.
"""

from __future__ import annotations

import json
from fractions import Fraction

import flint
import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from model.design.certified_bounds import (GaussianMatrix, certify_constants, exact_closed_loop, float_down,
                                    float_up, nu_d_bound_enclosure, spectral_radius_enclosure,
                                    sup_upper_bound)
from model.control.conditions import scheme_constants
from model.design.coder import (data_rate_limit, design_coder, design_file_text, design_problem,
                          load_design_file, paper_value, run_search, write_design_file)
from model.control.transforms import closed_loop_matrices, load_user_transform, user_transform
from oracles.sups import brute_force_sup, frac_matrix, inf_norm_fractions, mat_mul
from verify.cli import main
from verify.runtime.errors import DesignError
from verify.systems.files import load_system

N71 = 71


@pytest.fixture(scope="module")
def reactor():
    return load_system("batch_reactor")


@pytest.fixture(scope="module")
def coro(reactor):
    p = design_problem(reactor, "estimate-contractive", N=N71)
    return design_coder(p, starts=1, method="nelder-mead", max_restarts=4)


@pytest.fixture(scope="module")
def coro_RL(reactor):
    # L-BFGS-B reaches a bound above the zoom-out cap 1/eta = 1/2 in ~2 s (the tightness test
    # needs one); Nelder-Mead stays near 0.35
    p = design_problem(reactor, "estimate-contractive", N=N71, free="R,L")
    return design_coder(p, starts=1, method="lbfgsb-smooth")


@pytest.fixture(scope="module")
def general(reactor):
    p = design_problem(reactor, "estimate-general", N=N71)
    return design_coder(p, starts=1, method="nelder-mead", max_restarts=2)


def _independent_bound(d) -> float:
    """The nu_d bound of the rational design recomputed by model.control.conditions (floats)."""
    p = d.problem
    g = p.gains
    R = d.R_float
    T = user_transform(np.real(R), R_imag=np.imag(R) if np.iscomplexobj(R) else None)
    sc = scheme_constants(p.scheme, A=g.A, B=g.B, C=g.C, K=g.K, L=d.L_float, R=T)
    b, s = sc.dos_line(d.N)
    return b + s * float(p.nu_f)


# -- the headline numbers --------------------------------------------------------------------

def test_design_beats_the_paper_on_the_batch_reactor(coro, coro_RL, general):
    assert coro.paper["bound"] == pytest.approx(0.1064, abs=1e-4)
    assert coro.certified_interval[0] >= 0.24 > coro.paper["bound"]
    assert coro_RL.certified_interval[0] >= 0.28
    assert general.paper["bound"] == pytest.approx(0.2306, abs=1e-4)
    assert general.certified_interval[0] > 0.2306
    assert coro.improvement > 2


@pytest.mark.parametrize("which", ["coro", "coro_RL", "general"])
def test_certified_bound_equals_an_independent_float_recomputation(which, request):
    d = request.getfixturevalue(which)
    lo, hi = d.certified_interval
    f = _independent_bound(d)
    assert lo <= hi
    assert abs(lo - f) <= 1e-9 and abs(hi - f) <= 1e-9
    assert abs(d.value - f) <= 1e-12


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


def test_complex_paper_R_is_certified_with_arb_norms(reactor):
    # origin scheme: the paper's R_cl = V^-1 of A_cl is complex; with a budget of a few
    # evaluations the design is the paper's own R, certified through Gaussian rationals.
    p = design_problem(reactor, "origin-contractive", N=3001)
    d = design_coder(p, starts=1, max_evals=5)
    assert not d.search.complete
    assert d.value >= d.paper["bound"]
    assert d.R_float.dtype.kind in "fc"
    f = _independent_bound(d)
    assert abs(d.certified_interval[0] - f) <= 1e-9


# -- exactness of the result ---------------------------------------------------------------

def test_rational_R_is_invertible_and_satisfies_the_constraint_exactly(coro, coro_RL, reactor):
    for d in (coro, coro_RL):
        R = frac_matrix(d.R.re)
        assert d.R.im is None
        Rq = flint.fmpq_mat([[flint.fmpq(v.numerator, v.denominator) for v in row] for row in R])
        assert Rq.det() != 0
        Ri = frac_matrix(Rq.inv())
        A, C, L = frac_matrix(reactor.A), frac_matrix(reactor.C), frac_matrix(d.L)
        ALC = [[A[i][j] - sum(L[i][k] * C[k][j] for k in range(len(C))) for j in range(4)]
               for i in range(4)]
        rxr = inf_norm_fractions(mat_mul(mat_mul(R, ALC), Ri))
        assert rxr < 1                                      # eq:R_ALC_cond, exactly
        assert Fraction(int(d.certified.RXR_inv_norm.p), int(d.certified.RXR_inv_norm.q)) == rxr
        # the rational R is the float the search found (shortest repr read exactly)
        assert np.array_equal(np.array([[float(v) for v in row] for row in R]), d.R_float)
    assert coro_RL.schur_proven and not np.array_equal(coro_RL.L_float, coro.L_float)


def test_design_is_never_below_the_paper(reactor):
    # even a search stopped after one evaluation reports at least the paper's value
    for scheme in ("estimate-contractive", "estimate-general"):
        p = design_problem(reactor, scheme, N=N71)
        d = design_coder(p, starts=2, max_evals=1)
        assert d.value >= paper_value(p)


# -- the designed coder in the closed loop ----------------------------------------------------

@pytest.mark.parametrize("which", ["coro", "coro_RL"])
def test_designed_coder_converges_at_nine_tenths_of_its_bound(which, request):
    from model.control.coders import make_coders
    from model.control.attackers import make_attacker
    from model.control.simulate import simulate
    from verify.dos.models import DosConstraints

    d = request.getfixturevalue(which)
    nu = Fraction(0.9 * d.certified_interval[0]).limit_denominator(10**6)
    # with zoom-out the coder also needs thm:DoS_duration (nu_d < 1/eta = 1/2); beyond it the
    # zoom-in bound is checked from a known initial bound (assum:initial_bound)
    zoom_out = float(nu) < d.to_json()["zoom_out_limits"]["thm:DoS_duration"]
    cfg = make_coders(d.gains(), d.problem.scheme, d.N, E0=0.01, constants=d.zoom_in_constants(),
                      zoom_out=zoom_out)
    att = make_attacker("rule18", DosConstraints(duration=(2, str(nu))))
    x0 = [0, 0.5, 0.5, 1] if zoom_out else [0, 0.005, 0.005, 0.01]
    r = simulate(cfg, x0, att, steps=1500)
    assert r.converged and not r.diverged
    assert int((r.sigma == 0).sum()) > 0.8 * float(nu) * 1500     # the attacker did attack
    if which == "coro":
        # the paper's coder does not survive that attacker (so the test can fail)
        paper = make_coders(d.problem.gains, d.problem.scheme, d.N, E0=0.01)
        rp = simulate(paper, [0, 0.5, 0.5, 1], make_attacker("rule18", DosConstraints(duration=(2, str(nu)))),
                      steps=1500)
        assert not rp.converged


# -- the smooth surrogate and the optimizers ---------------------------------------------------

@pytest.mark.parametrize("scheme, kw", [("estimate-contractive", {"N": 71}),
                                         ("estimate-contractive", {"objective": "N", "nu_d": "0.05"}),
                                         ("origin-contractive", {"N": 3001})])
def test_analytic_gradient_of_the_surrogate_matches_finite_differences(reactor, scheme, kw):
    from model.design.coder import _Chart, _Evaluator, _chart_gradient, _realify, _smooth_gradient
    from model.design.coder import objective_value, paper_constants

    p = design_problem(reactor, scheme, free="R,L", **kw)
    ev = _Evaluator(p)
    rng = np.random.default_rng(0)
    R = _realify(paper_constants(p).transform.R) @ (np.eye(p.size) + 0.05 * rng.standard_normal((p.size,) * 2))
    chart = _Chart(R, p.gains.L, True)
    x = chart.encode()
    smooth = (0.01, 1e-5)
    v, gR, gL = _smooth_gradient(ev, *chart.decode(x), smooth)
    # the surrogate is the objective of the smoothed constants
    assert v == pytest.approx(objective_value(ev.constants(*chart.decode(x), smooth), p), abs=1e-12)
    g = _chart_gradient(chart, gR, gL)
    f = lambda z: _smooth_gradient(ev, *chart.decode(z), smooth)[0]
    fd = np.array([(f(x + 1e-6 * e) - f(x - 1e-6 * e)) / 2e-6 for e in np.eye(x.size)])
    assert np.max(np.abs(fd - g)) <= 1e-5 * np.max(np.abs(g))


@pytest.mark.parametrize("method", ["hybrid", "lbfgsb-smooth", "differential-evolution"])
def test_every_method_runs_and_keeps_the_paper(reactor, method):
    p = design_problem(reactor, "estimate-contractive", N=N71)
    r = run_search(p, starts=1, method=method, max_evals=200)
    assert not r.complete and r.evaluations == 200
    assert r.candidates[0][0] >= paper_value(p)


# -- the design file -------------------------------------------------------------------------

def test_design_file_round_trip_and_R_file_compatibility(coro_RL, tmp_path):
    path = tmp_path / "design.toml"
    write_design_file(coro_RL, path)
    f = load_design_file(path, n=4)
    assert f.R.re == coro_RL.R.re and f.R.im is None
    assert f.L == coro_RL.L
    assert f.certificate["scheme"] == "estimate-contractive" and f.certificate["N"] == N71
    assert float(f.certificate["certified_lower"]) == coro_RL.certified_interval[0]
    T = load_user_transform(path, n=4)                   # what --R FILE reads
    assert np.array_equal(T.R.real, coro_RL.R_float)
    assert np.array_equal(f.L_float, coro_RL.L_float)
    assert design_file_text(coro_RL).startswith("# dosbench design file")


def test_singular_R_file_is_rejected_exactly(tmp_path):
    path = tmp_path / "r.toml"
    path.write_text('R = [["1", "1/3"], ["3", "1"]]\n')
    with pytest.raises(DesignError, match="singular"):
        load_design_file(path)


# -- the data-rate limit ---------------------------------------------------------------------

def test_data_rate_limit_matches_the_eigenvalues(reactor):
    r = data_rate_limit(reactor.A, 2, N=N71, nu_d="0.5")
    lam = np.abs(np.linalg.eigvals(np.array([[float(v) for v in row] for row in frac_matrix(reactor.A)])))
    bits = float(np.sum(np.log2(lam[lam >= 1])))
    assert abs(r.unstable_bits - bits) < 1e-12
    assert abs(r.nu_d_limit - (1 - bits / (2 * np.log2(71)))) < 1e-12
    assert r.nu_d_limit == pytest.approx(0.9518, abs=1e-4)
    assert abs(r.N_min - 2 ** (bits / (0.5 * 2))) < 1e-9


# -- the sup certificate against brute force ---------------------------------------------------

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


# -- the other objectives -----------------------------------------------------------------------

def test_objective_N_and_nu_f(reactor):
    p = design_problem(reactor, "estimate-contractive", objective="N", nu_d="0.1")
    d = design_coder(p, starts=1, method="nelder-mead", max_restarts=2)
    assert d.paper["bound"] == 61 and d.N <= 21 and d.N % 2 == 1
    assert d.nu_d_interval[0] > 0.1                                 # proven at that N
    p = design_problem(reactor, "estimate-general", objective="nu_f", N=N71, nu_d="0.15")
    d = design_coder(p, starts=1, method="nelder-mead", max_restarts=2)
    assert d.paper["bound"] == pytest.approx(0.0396, abs=1e-4)
    assert d.certified_interval[0] > 0.1


def test_no_design_found_when_N_is_too_small(reactor):
    p = design_problem(reactor, "estimate-contractive", N=3)
    out = design_coder(p, starts=1, method="nelder-mead", max_restarts=1)
    assert not hasattr(out, "certified") and out.to_json()["designed"] is None
    assert "no candidate R" in out.reason


# -- the command line ----------------------------------------------------------------------------

BAD = [
    (["--scheme", "estimate-contractive", "--N", "70"], "needs an odd N (assump:odd)"),
    (["--scheme", "estimate-contractive", "--objective", "N", "--nu-d", "0.35"], "spectral ceiling"),
    (["--scheme", "estimate-contractive", "--N", "1", "--zoom-in-only"], "data-rate limit"),
    (["--scheme", "estimate-contractive", "--N", "71", "--nu-f", "0.1"], "no frequency assumption"),
    (["--scheme", "estimate-contractive", "--N", "71", "--objective", "nu_f", "--nu-d", "0.1"],
     "needs a general scheme"),
    (["--scheme", "estimate-general", "--objective", "N"], "needs --nu-d"),
    (["--scheme", "estimate-general", "--N", "71", "--nu-d", "0.1"], "drop --nu-d"),
    (["--scheme", "estimate-contractive", "--N", "71", "--starts", "0"], "argument --starts must be at least 1"),
    (["--scheme", "estimate-contractive", "--N", "71", "-o", "/nonexistent/dir/d.toml"], "does not exist"),
]


@pytest.mark.parametrize("argv, message", BAD)
def test_bad_input_is_one_line_and_exit_2(argv, message, capsys):
    assert main(["design", "batch_reactor", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err


def test_zoom_out_needs_an_observable_pair(tmp_path, capsys):
    path = tmp_path / "unobs.toml"
    path.write_text('time = "discrete"\nA = [[2, 0], [0, "1/2"]]\nB = [[1], [1]]\nC = [[1, 0]]\n')
    assert main(["design", str(path), "--scheme", "estimate-contractive", "--N", "31"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "observable" in err and "--zoom-in-only" in err


def test_singular_R_file_on_the_command_line(tmp_path, capsys):
    path = tmp_path / "r.toml"
    path.write_text('R = [["1", "2", "3", "4"], ["2", "4", "6", "8"], ["0", "0", "1", "0"], '
                    '["0", "0", "0", "1"]]\n')
    out = tmp_path / "out.toml"
    rc = main(["design", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
               "--R", str(path), "-o", str(out)])
    err = capsys.readouterr().err
    assert rc == 2 and err.count("\n") == 1 and "singular" in err
    assert not out.exists()


def test_budget_exhausted_reports_the_best_design_so_far(tmp_path, capsys):
    out = tmp_path / "d.toml"
    rc = main(["design", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
               "--method", "nelder-mead", "--budget", "300", "--json", "-o", str(out)])
    captured = capsys.readouterr()
    assert rc == 3
    doc = json.loads(captured.out)
    assert doc["budget_exhausted"] and not doc["complete"]
    assert doc["designed"]["bound"] >= doc["paper"]["bound"]               # never below the paper
    assert doc["designed"]["certified_lower"] >= doc["paper"]["bound"] - 1e-12
    assert out.exists() and load_design_file(out).certificate["complete"] is False


def test_command_json_schema(tmp_path, capsys):
    out = tmp_path / "d.toml"
    rc = main(["design", "batch_reactor", "--scheme", "estimate-general", "--N", "71", "--starts", "1",
               "--method", "nelder-mead", "--restarts", "2", "--json", "-o", str(out)])
    doc = json.loads(capsys.readouterr().out)
    assert rc == 0, doc
    for key in ("scheme", "N", "objective", "paper", "designed", "improvement", "data_rate_limit",
                "zoom_out_limits", "starts", "seconds"):
        assert key in doc
    for key in ("bound", "certified_interval", "constants", "R", "L"):
        assert key in doc["designed"]
    assert doc["designed"]["certified_interval"][0] > 0.2306 and doc["improvement"] > 1
    assert doc["starts"][0]["kind"] == "paper"
    assert doc["design_file"] == str(out)
    # the constants are named by the paper's symbols (model.control.conditions' table), nothing else
    symbols = {"theta_a", "M0", "rho", "M", "CR_inv_norm", "Delta", "theta_0", "theta"}
    old_names = {"attack_rate", "base_first", "base", "coupling", "a", "first", "plain"}
    for c in (doc["paper"]["constants"], doc["designed"]["constants"],
              doc["designed"]["certified_constants"]):
        assert symbols <= set(c) and not old_names & set(c), sorted(c)
        assert c["theta_0"] == pytest.approx(c["M0"] * c["rho"] + c["Delta"], rel=1e-12)
        assert c["theta"] == pytest.approx(c["rho"] + c["Delta"], rel=1e-12)
        assert c["Delta"] == pytest.approx(c["M"] * c["CR_inv_norm"] / 71, rel=1e-12)
        assert c["M0"] > 1                                    # thm:state_conv: a real sup
    cc = doc["designed"]["certified_constants"]
    assert set(cc["sups"]) == {"M0", "M"} and cc["sups"]["M0"]["value"] == cc["M0"]


def test_contractive_constants_are_the_corollary_s(coro):
    # coro:simle_case: M_0 = 1, rho = ||R(A-LC)R^-1||, M = ||RL||, so theta_0 = theta
    c = coro.certified
    assert c.M0 == 1 and c.rho == c.RXR_inv_norm and c.M == c.RL_norm
    assert c.M0_sup is None and c.M_sup is None
    _theta_a, theta_0, theta = c.rates(N71)
    assert theta_0 == theta
    z = coro.zoom_in_constants()
    assert (z.theta_a, z.M0, z.rho) == (float_up(c.theta_a), 1.0, float_up(c.rho))
    assert z.theta >= float(theta) and z.Delta >= float(c.Delta(N71))


def test_zoom_out_limits_are_the_exact_theorems(coro, general):
    from verify.dos.consecutive import zoom_out_bounds

    fd, d = zoom_out_bounds(2)
    assert coro.to_json()["zoom_out_limits"] == {"eta": 2, "thm:DoS_duration": float(d.nu_d_intercept),
                                                 "thm:DoS_frequency_duration": None,
                                                 "general": {"nu_d": 1.0, "nu_d_threshold": "1"}}
    limits = general.to_json()["zoom_out_limits"]        # estimate-general at nu_f = 0
    assert limits["thm:DoS_frequency_duration"] == float(fd.nu_d_intercept) == 1.0


def test_output_path_is_checked_before_the_search(tmp_path, capsys, monkeypatch):
    import model.design.coder

    def no_search(*args, **kwargs):
        raise AssertionError("the search ran before -o was checked")

    monkeypatch.setattr(model.design.coder, "run_search", no_search)
    for target, message in ((tmp_path, "is a directory"), (tmp_path / "no" / "d.toml", "does not exist")):
        rc = main(["design", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                   "-o", str(target)])
        err = capsys.readouterr().err
        assert rc == 2 and err.count("\n") == 1 and message in err, err


@pytest.mark.parametrize("name, text, message", [
    ("dup.json", '{"R": [[1, 0], [0, 1]], "R": [[2, 0], [0, 1]]}', "duplicate key 'R'"),
    ("nan.json", '{"R": [[NaN, 0], [0, 1]]}', "non-finite number NaN"),
    ("dup.toml", 'R = [[1, 0], [0, 1]]\n[design]\nL = [[1], [0]]\n[design]\nK = [[1, 0]]\n',
     "not valid TOML"),
    ("extra.toml", 'R = [[1, 0], [0, 1]]\n[design]\nQ = [[1]]\n', "may hold K and L only"),
])
def test_design_files_are_read_strictly(tmp_path, name, text, message):
    from verify.runtime.errors import SystemFileError

    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(SystemFileError, match=message):
        load_design_file(path)


def test_design_file_float_literals_are_read_exactly(tmp_path):
    # a TOML float literal is the decimal it spells (verify.runtime.io.parse_toml), not a binary float
    path = tmp_path / "r.toml"
    path.write_text('R = [[0.1, 0], [0, 1.00000000000000000001]]\n[design]\nL = [[0.3], [0]]\n')
    f = load_design_file(path, n=2)
    assert f.R.re[0, 0] == flint.fmpq(1, 10) and f.R.re[1, 1] == flint.fmpq(10**20 + 1, 10**20)
    assert f.L[0, 0] == flint.fmpq(3, 10)


# -- a design file's gains come with its R (--R FILE, --L FILE) --------------------------------

@pytest.fixture(scope="module")
def rl_file(coro_RL, tmp_path_factory):
    path = tmp_path_factory.mktemp("designs") / "coro_RL.toml"
    write_design_file(coro_RL, path)
    return path


def _json_of(argv, capsys):
    rc = main(argv)
    captured = capsys.readouterr()
    return rc, (json.loads(captured.out) if captured.out.strip().startswith("{") else None), captured.err


def test_thresholds_R_file_uses_the_design_files_L(coro_RL, rl_file, capsys, reactor):
    rc, doc, _ = _json_of(["thresholds", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                           "--R", str(rl_file), "--json"], capsys)
    assert rc == 0
    assert doc["nu_d_intercept"] == pytest.approx(coro_RL.value, abs=1e-12)      # the certified coder
    assert doc["coder"]["L"].startswith("design file") and doc["coder"]["design_file"] == str(rl_file)
    assert doc["coder"]["certificate"]["free"] == "R,L"
    # the same R with the default L (the phase-1 bug) is another, much worse coder
    from model.control.plant import design_gains

    g = design_gains(reactor)
    T = load_user_transform(rl_file, n=4)
    try:
        mixed = scheme_constants("estimate-contractive", A=g.A, B=g.B, C=g.C, K=g.K, L=g.L, R=T)
        mixed_bound = (mixed.dos_line(71) or (0.0,))[0]
    except DesignError:                                   # eq:R_ALC_cond fails for the mix
        mixed_bound = None
    assert mixed_bound is None or mixed_bound < coro_RL.value - 0.05
    # --L with the same file agrees; the library refuses the file's R with another L
    rc, doc2, _ = _json_of(["thresholds", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                            "--R", str(rl_file), "--L", str(rl_file), "--json"], capsys)
    assert rc == 0 and doc2["nu_d_intercept"] == doc["nu_d_intercept"]
    with pytest.raises(DesignError, match=r"its own \[design\]\.L"):
        scheme_constants("estimate-contractive", A=g.A, B=g.B, C=g.C, K=g.K, L=g.L, R=str(rl_file))


def test_L_file_alone_and_its_schur_check(coro_RL, tmp_path, capsys):
    from model.design.coder import load_observer_gain

    lfile = tmp_path / "l.json"
    rows = [[repr(float(v)) for v in row] for row in coro_RL.L_float]
    lfile.write_text(json.dumps({"L": rows}))
    assert load_observer_gain(lfile, n=4, p=2) == coro_RL.L
    rc, doc, _ = _json_of(["thresholds", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                           "--L", str(lfile), "--json"], capsys)
    assert rc == 0 and doc["coder"]["L"] == f"--L {lfile}" and doc["coder"]["design_file"] is None
    assert doc["R"]["target"] == "A-LC"                    # the paper's R, built for this L


BAD_CODERS = [
    # (file text, extra flags, message)
    ('R = [["1", "0", "0", "0"], ["0", "1", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1"]]\n'
     '[design]\nL = [["0.5", "0"], ["0", "0"], ["0", "0"], ["0", "0"]]\n', [], "not Schur stable"),
    ('R = [["1", "0", "0", "0"], ["0", "1", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1"]]\n'
     '[design]\nL = [["0.5", "0"], ["0", "0"]]\n', [], "must be 4x2"),
    ('R = [["1", "2", "0", "0"], ["2", "4", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1"]]\n',
     [], "singular"),
]


@pytest.mark.parametrize("command", ["simulate", "thresholds", "design"])
@pytest.mark.parametrize("text, extra, message", BAD_CODERS)
def test_bad_design_files_exit_2_with_one_line(command, text, extra, message, tmp_path, capsys):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    plot = tmp_path / "p.png"
    argv = [command, "batch_reactor", "--scheme", "estimate-contractive", "--N", "71", "--R", str(path),
            *extra]
    if command == "simulate":
        argv += ["--plot", str(plot)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
    assert not plot.exists()


@pytest.mark.parametrize("command", ["simulate", "thresholds", "design"])
def test_conflicting_L_exits_2_with_one_line(command, rl_file, tmp_path, capsys):
    other = tmp_path / "other.toml"
    other.write_text('L = [["1", "0"], ["0", "1"], ["0", "0"], ["0", "0"]]\n')
    argv = [command, "batch_reactor", "--scheme", "estimate-contractive", "--N", "71", "--R", str(rl_file),
            "--L", str(other)]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "conflicting observer gains L" in err, err


def test_check_spec_takes_the_design_files_gains(rl_file, coro_RL, tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    base = (f'system = "batch_reactor"\n[design]\nscheme = "estimate-contractive"\nN = 71\n'
            f'R = "{rl_file}"\n')
    claims = f'[[claims]]\nkind = "nu_d_bound"\nat_least = {0.99 * coro_RL.value}\n'
    spec.write_text(base + claims)
    assert main(["check", str(spec), "--json"]) == 0            # holds only with the file's L
    capsys.readouterr()
    spec.write_text(base + 'L = [[1, 0], [0, 1], [0, 0], [0, 0]]\n' + claims)
    assert main(["check", str(spec)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "conflicting observer gains L" in err, err


# -- tightness of the designed coder ----------------------------------------------------------

def test_tightness_of_the_designed_coder_with_the_zoom_out_cap(coro_RL):
    from model.design.coder import design_tightness

    assert coro_RL.certified_interval[0] > 0.6          # above the zoom-out cap 1/eta = 1/2
    runs = design_tightness(coro_RL, attackers=("lookahead",), steps=800, iterations=4)
    by_mode = {r["zoom_out"]: r for r in runs}
    out, inside = by_mode[True], by_mode[False]
    bound = coro_RL.certified_interval[0]
    # zoom-out on: guaranteed only below thm:DoS_duration's 1/2, and it stops near there
    assert out["capped"] and out["zoom_out_cap"] == 0.5 and out["guaranteed"] == 0.5
    assert out["bracketed"] and 0.4 < out["empirical_threshold"] < 0.56 < bound
    assert "zoom-out" in out["note"]
    # zoom-in only (|x0| <= E0 = 1): the zoom-in bound is (nearly) tight
    assert not inside["capped"] and inside["E0"] == 1.0
    assert inside["bracketed"] and 0.85 * bound < inside["empirical_threshold"] < 1.15 * bound
    for r in runs:
        assert r["steps"] == 800 and r["attacker"] == "lookahead" and r["variable"] == "nu_d"
        assert r["ratio"] == pytest.approx(r["empirical_threshold"] / r["guaranteed"])


# -- done when (issue 15): the command's design, used by simulate --R FILE ------------------------

def test_done_when_design_json_then_simulate_with_the_file(tmp_path, capsys):
    # `dosbench design batch_reactor --scheme estimate-contractive --N 71 --json` (one start and
    # L-BFGS-B here: the default 4 starts reach the same 0.2600 in ~12 s) reports a certified
    # bound >= 0.24 with an exact R; `simulate --R FILE` uses it and converges at nu_d = 0.22
    # under eq:DoS_rule, where the paper's R does not
    path = tmp_path / "coro71.toml"
    rc, doc, _ = _json_of(["design", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                           "--starts", "1", "--method", "lbfgsb-smooth", "--json", "-o", str(path),
                           "--tightness", "--tightness-steps", "400", "--tightness-iterations", "2"],
                          capsys)
    assert rc == 0 and doc["design_file"] == str(path)
    assert doc["designed"]["certified_lower"] >= 0.24 > doc["paper"]["bound"]
    f = load_design_file(path, n=4)
    assert f.R.re.det() != 0 and f.certificate["certified_lower"] == repr(doc["designed"]["certified_lower"])
    assert [(t["zoom_out"], t["attacker"]) for t in doc["tightness"]] == [
        (True, "rule18"), (True, "lookahead"), (False, "rule18"), (False, "lookahead")]
    for t in doc["tightness"]:
        assert not t["capped"] and t["steps"] == 400 and t["bound"] == doc["designed"]["certified_lower"]
    argv = ["simulate", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
            "--dos", "duration=2,0.22", "--steps", "1500", "--json"]
    rc, sim, _ = _json_of(argv + ["--R", str(path)], capsys)
    assert rc == 0 and sim["converged"] and not sim["diverged"] and sim["attacks"] > 250
    assert sim["coder"]["design_file"] == str(path) and sim["attacker"] == "rule18"
    rc, paper, _ = _json_of(argv, capsys)
    assert rc == 1 and not paper["converged"]


def test_certify_design_of_a_file_is_the_search_result(coro, reactor):
    from model.design.coder import certify_design

    p = design_problem(reactor, "estimate-contractive", N=N71)
    again = certify_design(p, coro.R_float, kind="file")
    assert again.R.re == coro.R.re and again.certified_interval == coro.certified_interval
    worse = certify_design(p, np.eye(4), kind="identity")       # eq:R_ALC_cond fails for I
    assert worse.origin == "paper (as published)"              # never below the paper


@pytest.mark.slow
def test_committed_fixtures_are_what_the_full_search_finds(tmp_path):
    # model/paper/data/beyond_*.toml (used by `reproduce --quick`) = write_beyond_fixtures' output
    from model.paper import section_v

    for written in section_v.write_beyond_fixtures(tmp_path):
        name = written.rsplit("/", 1)[-1]
        new = load_design_file(written)
        old = load_design_file(section_v._fixture_path(name[len("beyond_"):-len(".toml")]))
        assert new.R.re == old.R.re and new.L == old.L and new.K == old.K, name


def test_the_general_zoom_out_is_guaranteed_up_to_the_exact_threshold():
    """Issue 22: with the general zoom-out the combined coder is guaranteed below
    min(zoom-in bound, nu_d*) -- the batch reactor has nu_d* = 1 (L = 1, N_1 = {0}), so the
    designed R, L coder keeps its zoom-in bound 0.668 where the consecutive zoom-out caps it at
    1/eta = 0.5 -- and the simulation at nu_d = 0.6 converges with it under eq:DoS_rule and the
    look-ahead attacker, while the consecutive zoom-out never gets its state bound."""
    from model.control.coders import ZoomOutSettings, make_coders
    from model.control.attackers import make_attacker
    from model.control.simulate import simulate
    from model.paper import section_v
    from verify.dos import DosConstraints

    consts = section_v.section_v_constants()
    d = section_v.fixture_design(consts, "coro_RL")
    doc = d.to_json()
    lo = d.certified_interval[0]
    assert doc["zoom_out_limits"]["general"] == {"nu_d": 1.0, "nu_d_threshold": "1"}
    assert doc["guaranteed"] == 0.5 and doc["guaranteed_general"] == lo > 0.6
    constants = d.zoom_in_constants()
    dos = DosConstraints(duration=(2, "0.6"))
    for mode, converges in (("general", True), ("consecutive", False)):
        cfg = make_coders(d.gains(), "estimate-contractive", 71, E0=0.01, constants=constants,
                          zoom_out=ZoomOutSettings(E0x=0.01, kappa=0.01, mode=mode))
        for attacker in ("rule18", "lookahead"):
            r = simulate(cfg, [0, 0.5, 0.5, 1], make_attacker(attacker, dos), 600)
            assert r.converged == converges, (mode, attacker, r.T1)
            if converges:
                assert r.T1 is not None and r.final_E_R < 1e-20 * r.E_R[r.T1]
