"""dosbench decide --mode detectability|stabilizability --duration PI,NU | --nu-d-threshold: exit
codes, documents of the schema decide-actuation-duration that certify accepts, one-line errors."""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from dosbench.cli import main
from verify.schemas import validate


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("argv, code, verdict, nu", [
    (("circulant4", "--mode", "detectability", "--duration", "2,1/5"), 0, "detectable", "1/4"),
    (("circulant4", "--mode", "detectability", "--duration", "0,1/4"), 1, "not_detectable", "1/4"),
    (("circulant4", "--mode", "stabilizability", "--duration", "0,1/2"), 1, "not_stabilizable", "1/4"),
    (("batch_reactor", "--mode", "stabilizability", "--duration", "3,99/100"), 0, "stabilizable", "1"),
    (("batch_reactor", "--mode", "detectability", "--nu-d-threshold"), 0, None, "1"),
    (("circulant4", "--mode", "detectability", "--duration", "0,1/2", "--frequency", "0,1/2"), 1,
     "not_detectable", "1/4"),
])
def test_exit_codes_documents_and_certify(tmp_path, argv, code, verdict, nu):
    path = tmp_path / "doc.json"
    got, out, err = run("decide", *argv, "--json", "-o", str(path))
    doc = json.loads(out)
    validate(doc, "decide-actuation-duration")
    assert (got, err, doc["kind"], doc["verdict"], doc["nu_d_threshold"]) == (
        code, "", "actuation_duration", verdict, nu)
    assert json.loads(path.read_text()) == doc
    assert (doc["certificate"] is not None) == (code == 1)
    got, out, _ = run("certify", str(path))
    assert got == 0 and "claims verified" in out
    doc["nu_d_threshold"] = "1/8" if nu == "1/4" else "1/2"
    path.write_text(json.dumps(doc))
    got, out, _ = run("certify", str(path))
    assert got == 1 and "REJECTED" in out


def test_text_output_names_the_threshold_and_the_certificate():
    code, out, _ = run("decide", "circulant4", "--mode", "stabilizability", "--duration", "0,1/2")
    assert code == 1
    assert "iff nu_d < nu* = 1/4" in out and "sigma = '1011' repeated from time 0" in out


@pytest.mark.parametrize("argv, match", [
    (("circulant4", "--mode", "detectability", "--nu-d-threshold", "--frequency", "1,1/3"), "--frequency"),
    (("circulant4", "--mode", "detectability", "--duration", "0,1/2", "--frequency", "0,1/10"),
     "not decided exactly"),
    (("circulant4", "--mode", "detectability", "--duration", "1,3/2"), "nu_d must lie in"),
    (("circulant4", "--mode", "detectability", "--duration", "1"), "--duration"),
    (("NOB", "--mode", "stabilizability", "--duration", "1,1/2"), "needs B"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, argv, match):
    nob = tmp_path / "nob.toml"
    nob.write_text('name = "nob"\ntime = "discrete"\nA = [[2]]\nC = [[1]]\n')
    argv = tuple(str(nob) if a == "NOB" else a for a in argv)
    path = tmp_path / "doc.json"
    code, out, err = run("decide", *argv, "-o", str(path))
    assert (code, out) == (2, "") and len(err.strip().splitlines()) == 1 and match in err, err
    assert not path.exists()


def test_time_limit_exits_3():
    code, out, _ = run("decide", "circulant4", "--mode", "detectability", "--duration", "1,1/2",
                       "--timeout", "0.000001", "--json")
    assert code == 3 and json.loads(out)["budget_exhausted"] is True


VARPI1 = '{"states": [0, 1], "start": 0, "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}'


@pytest.mark.parametrize("system, code, verdict", [("circulant4", 1, "not_detectable"),
                                                   ("batch_reactor", 0, "detectable")])
def test_detectability_under_an_automaton(tmp_path, system, code, verdict):
    aut, path = tmp_path / "v1.json", tmp_path / "doc.json"
    aut.write_text(VARPI1)
    got, out, err = run("decide", system, "--mode", "detectability", "--automaton", str(aut),
                        "--json", "-o", str(path))
    doc = json.loads(out)
    validate(doc, "decide-actuation-automaton")
    assert (got, err, doc["kind"], doc["verdict"]) == (code, "", "actuation_automaton", verdict)
    got, out, _ = run("certify", str(path))
    assert got == 0 and "verified" in out
    doc["verdict"] = "detectable" if code else "not_detectable"
    doc["depth"], doc["certificate"] = (4, None) if code else (None, {"prefix": "", "cycle": "1"})
    path.write_text(json.dumps(doc))
    got, out, _ = run("certify", str(path))
    assert got == 1 and "REJECTED" in out


def test_a_bad_automaton_file_is_one_line_exit_2(tmp_path):
    aut = tmp_path / "bad.json"
    aut.write_text('{"states": [0], "start": 0, "transitions": [[0, 2, 0]]}')
    code, out, err = run("decide", "circulant4", "--mode", "detectability", "--automaton", str(aut))
    assert (code, out) == (2, "") and len(err.strip().splitlines()) == 1
