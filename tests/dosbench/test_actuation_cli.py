"""dosbench decide / worst-time --mode reachability|controllability|detectability|stabilizability:
exit codes, JSON documents that certify accepts, one-line errors."""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from dosbench.cli import main


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("argv, code, verdict", [
    (("circulant4", "--mode", "reachability", "--varpi", "0"), 0, "reachable"),
    (("circulant4", "--mode", "controllability", "--varpi", "1"), 1, "not_controllable"),
    (("batch_reactor", "--mode", "stabilizability", "--varpi", "3"), 0, "stabilizable"),
    (("rotation", "--mode", "detectability", "--varpi", "1"), 0, "detectable"),
    (("circulant4", "--mode", "reachability", "--max-varpi"), 0, "not_reachable"),
])
def test_decide_modes_exit_codes_and_certify(tmp_path, argv, code, verdict):
    path = tmp_path / "doc.json"
    got, out, err = run("decide", *argv, "--json", "-o", str(path))
    assert (got, err) == (code, "")
    doc = json.loads(out)
    assert doc["verdict"] == verdict and doc["kind"] == "actuation"
    assert json.loads(path.read_text()) == doc
    assert run("certify", str(path))[0] == 0
    doc["verdict"] = {"reachable": "not_reachable", "not_reachable": "reachable",
                      "not_controllable": "controllable", "stabilizable": "not_stabilizable",
                      "detectable": "not_detectable"}[verdict]
    if doc["verdict"] in ("reachable", "controllable"):
        doc["certificate"] = None
    path.write_text(json.dumps(doc))
    assert run("certify", str(path))[0] == 1


def test_max_varpi_exit_and_text():
    code, out, _ = run("decide", "batch_reactor", "--mode", "controllability", "--max-varpi")
    assert code == 0 and "unbounded" in out
    code, out, _ = run("decide", "circulant4", "--mode", "reachability", "--varpi", "1")
    assert code == 1 and "certificate (functional)" in out and "w = [" in out


def test_a_system_without_B_is_bad_input(tmp_path):
    f = tmp_path / "nob.toml"
    f.write_text('name = "nob"\ntime = "discrete"\nA = [[1, 1], [0, 1]]\nC = [[1, 0]]\n')
    code, out, err = run("decide", str(f), "--mode", "controllability", "--varpi", "1")
    assert code == 2 and out == "" and err.count("\n") == 1 and "has no input matrix B" in err
    assert run("decide", str(f), "--mode", "detectability", "--varpi", "1")[0] == 0
    code, _, err = run("worst-time", str(f), "--mode", "reachability", "--varpi", "1")
    assert code == 2 and "has no input matrix B" in err


@pytest.mark.parametrize("argv, message", [
    (("decide", "circulant4", "--mode", "stabilizability", "--nu-d-threshold", "--frequency", "1,1/4"),
     "not decided under --frequency with --nu-d-threshold"),
    (("decide", "oscillator_k", "--mode", "detectability", "--automaton", "a.json"), "give --at"),
    (("worst-time", "circulant4", "--mode", "detectability", "--varpi", "1"), "no worst-case time"),
    (("worst-time", "circulant4", "--mode", "reachability", "--varpi", "1", "--horizon", "3"),
     "not used"),
])
def test_unsupported_combinations_are_one_line_errors(argv, message):
    code, out, err = run(*argv)
    assert code == 2 and out == "" and err.count("\n") == 1 and message in err


def test_worst_time_modes():
    code, out, _ = run("worst-time", "circulant4", "--mode", "reachability", "--varpi", "0", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["worst_case_time"] == 4 and doc["worst_case_pattern"] == "1111"
    code, out, _ = run("worst-time", "circulant4", "--mode", "controllability", "--varpi", "1", "--json")
    doc = json.loads(out)
    assert code == 1 and doc["worst_case_time"] is None and doc["certificate"]["kind"] == "functional"
    code, out, _ = run("worst-time", "circulant4", "--mode", "reachability", "--duration", "2,1/5")
    assert code == 0 and "time 44" in out
    code, out, _ = run("worst-time", "batch_reactor", "--mode", "reachability", "--varpi", "2")
    assert code == 0 and "time 6" in out


@pytest.mark.parametrize("argv, code, verdict", [
    (("--duration", "2,1/5"), 0, "reachable"),
    (("--automaton", "docs/automata/varpi2.json"), 1, "not_reachable"),
    (("--nu-d-threshold", "--frequency", "1,1/4"), 0, None),
])
def test_other_dos_models_through_the_dual_and_certify(tmp_path, monkeypatch, argv, code, verdict):
    from pathlib import Path

    monkeypatch.chdir(Path(__file__).resolve().parents[2])
    path = tmp_path / "dual.json"
    got, out, err = run("decide", "circulant4", "--mode", "reachability", *argv, "--json",
                        "-o", str(path))
    doc = json.loads(out)
    assert (got, err, doc["kind"], doc["verdict"]) == (code, "", "actuation_dual", verdict)
    assert doc["dual"]["A"] == [["0", "1", "0", "0"], ["0", "0", "1", "0"], ["0", "0", "0", "1"],
                                ["1", "0", "0", "0"]]
    assert run("certify", str(path))[0] == 0
    doc["B"] = [["0"], ["1"], ["0"], ["0"]]
    path.write_text(json.dumps(doc))
    code, out, _ = run("certify", str(path))
    assert code == 1 and "not B^T" in out


def test_other_dos_models_need_an_invertible_A_and_a_control_mode(tmp_path):
    f = tmp_path / "nil.toml"
    f.write_text('name = "nil"\ntime = "discrete"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                 'C = [[1, 0]]\n')
    code, _, err = run("decide", str(f), "--mode", "reachability", "--nu-d-threshold",
                       "--frequency", "1,1/4")
    assert code == 2 and "invertible A" in err and err.count("\n") == 1
    code, _, err = run("decide", str(f), "--mode", "reachability", "--duration", "1,1/2",
                       "--frequency", "1,0")
    assert (code, err) == (0, "")             # decided for a singular A too (theorem 10)
    code, _, err = run("decide", "circulant4", "--mode", "detectability", "--nu-d-threshold",
                       "--frequency", "1,1/3")
    assert code == 2 and "use --duration" in err


def test_budget_and_time_limits_exit_3():
    code, out, _ = run("decide", "circulant5", "--mode", "reachability", "--max-varpi",
                       "--budget", "1", "--json")
    assert code == 3 and json.loads(out)["budget_exhausted"] is True
    code, _, err = run("worst-time", "batch_reactor", "--mode", "reachability", "--varpi", "2",
                       "--max-states", "1")
    assert code == 3 and err.count("\n") == 1


def test_structure_reports_the_actuation_channel():
    code, out, _ = run("structure", "circulant4", "--json")
    act = json.loads(out)["actuation"]
    assert act["max_varpi"] == {"detectability": 0, "reachability": 0, "controllability": 0,
                                "stabilizability": 0}
    assert act["worst_time"] == {"varpi_0": 4, "varpi_1": None}
    assert act["nu_d_threshold"] == {"value": "1/4", "included": False}
    code, out, _ = run("structure", "circulant4")
    assert "worst reachability time: 4 without losses" in out


def test_simulate_with_an_actuation_channel():
    from verify.schemas import validate

    base = ("simulate", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
            "--dos", "duration=2,1/10", "--steps", "100", "--json")
    code, out, _ = run(*base)
    plain = json.loads(out)
    assert code == 0 and plain["actuation_sigma"] is None and plain["actuation_violations"] is None
    validate(plain, "simulate")
    for loss in ("zero", "hold"):
        code, out, _ = run(*base, "--actuation-dos", "varpi=1", "--on-actuation-loss", loss)
        doc = json.loads(out)
        validate(doc, "simulate")
        assert doc["actuation_sigma"][:4] == [0, 1, 0, 1] and doc["on_actuation_loss"] == loss
        # the decoder's bound is a belief the true error leaves: the lemmas break
        assert doc["actuation_violations"] > 0
        assert code == 1 and not doc["converged"]
    code, _, err = run(*base, "--actuation-dos", "varpi")
    assert code == 2 and "--actuation-dos expects KIND=VALUES" in err


def test_model_simulate_actuation_semantics():
    import numpy as np

    from model.control.coders import make_coders
    from model.control.plant import design_gains
    from model.control.simulate import simulate
    from verify.systems.files import load_system

    cfg = make_coders(design_gains(load_system("batch_reactor")), "estimate-contractive", 71,
                      zoom_out=False)
    x0 = [0.001, 0, 0, 0]
    ideal = simulate(cfg, x0, sigma="1" * 20, steps=20)
    every = simulate(cfg, x0, sigma="1" * 20, steps=20, actuation_sigma="1" * 20)
    assert np.array_equal(ideal.x, every.x) and ideal.actuation_sigma is None
    lost = simulate(cfg, x0, sigma="1" * 20, steps=20, actuation_sigma="10")   # then all arrive
    assert lost.actuation_sigma.tolist() == [1, 0] + [1] * 18
    d = cfg.design
    # step 1 lost: x_2 = A x_1 (u = 0), while the controller's u_1 is recorded unchanged
    assert np.allclose(lost.x[2], d.A @ lost.x[1])
    held = simulate(cfg, x0, sigma="1" * 20, steps=20, actuation_sigma="10", on_actuation_loss="hold")
    assert np.allclose(held.x[2], d.A @ held.x[1] + d.B @ held.u[0])
    with pytest.raises(ValueError, match="zero' or 'hold"):
        simulate(cfg, x0, sigma="1", steps=2, on_actuation_loss="drop")
