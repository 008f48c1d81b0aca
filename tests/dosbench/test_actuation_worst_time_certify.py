"""``dosbench worst-time --mode reachability|controllability --duration PI,NU [--frequency ...]``
of an invertible A: the document carries its verdict and bounds, ``certify`` accepts it (exit 0)
and refuses tampered ones (exit 1), and a document without a verdict stays bad input (exit 2)."""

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


def certify(doc: dict, tmp_path) -> tuple[int, str, str]:
    path = tmp_path / "doc.json"
    path.write_text(json.dumps(doc))
    return run("certify", str(path))


def worst_time(*argv: str) -> tuple[int, dict]:
    code, out, err = run("worst-time", *argv, "--json")
    assert err == ""
    return code, json.loads(out)


@pytest.mark.parametrize("system, mode, model, code, time, verdict", [
    ("batch_reactor", "reachability", ("--duration", "2,1/5"), 0, 4, "reachable"),
    ("batch_reactor", "controllability", ("--duration", "2,1/5", "--frequency", "1,1/4"), 0, 4,
     "controllable"),
    ("circulant4", "reachability", ("--duration", "2,1/5"), 0, 44, "reachable"),
    ("circulant3", "controllability", ("--duration", "2,1/5", "--frequency", "1,1/4"), 0, 15,
     "controllable"),
    ("circulant4", "reachability", ("--duration", "1,1/2"), 1, None, "not_reachable"),
    ("circulant3", "controllability", ("--duration", "1,1/2", "--frequency", "1,1/3"), 1, None,
     "not_controllable"),
])
def test_the_document_carries_its_verdict_and_certifies(tmp_path, system, mode, model, code, time,
                                                        verdict):
    got, doc = worst_time(system, "--mode", mode, *model)
    assert (got, doc["kind"], doc["worst_case_time"], doc["verdict"]) == (code, "actuation_worst_time",
                                                                          time, verdict)
    assert doc["duration"] == model[1].split(",")
    assert doc.get("frequency") == (model[3].split(",") if "--frequency" in model else None)
    assert (doc["certificate"] is None) == (time is not None)
    shown = time if time else "infinite (certificate valid)"
    code, out, _ = certify(doc, tmp_path)
    assert (code, out.split(": ", 1)[1]) == (0, f"worst-case {mode} time verified ({system}, under "
                                                f"the document's DoS model: {shown})\n")


@pytest.fixture(scope="module")
def reachable() -> dict:
    return worst_time("batch_reactor", "--mode", "reachability",
                      "--duration", "2,1/5")[1]


@pytest.fixture(scope="module")
def unreachable() -> dict:
    return worst_time("circulant4", "--mode", "reachability",
                      "--duration", "1,1/2")[1]


def _tamper_time(doc: dict, shift: int) -> dict:
    T, w = doc["worst_case_time"], doc["worst_case_pattern"]
    return {**doc, "worst_case_time": T + shift, "worst_case_pattern": (w + "1")[:T + shift]}


@pytest.mark.parametrize("tamper, message", [
    (lambda d: _tamper_time(d, -1), "has not reached by time 3"),
    (lambda d: _tamper_time(d, +1), "first reaches at 4, not at 5"),
    (lambda d: {**d, "worst_case_pattern": "1111"}, "first reaches at 2, not at 4"),
    (lambda d: {**d, "worst_case_pattern": "0000"}, "not admissible"),
    (lambda d: {**d, "duration": ["3", "1/5"]}, "has not reached by time 4"),
    (lambda d: {**d, "verdict": "not_reachable"}, "goes with the verdict reachable"),
    (lambda d: {**d, "model": "duration(Pi_d=2, nu_d=1/4)"}, "is not that of the duration"),
])
def test_a_tampered_finite_worst_time_is_refused(tmp_path, reachable, tamper, message):
    code, out, err = certify(tamper(reachable), tmp_path)
    assert (code, err) == (1, "") and message in out


@pytest.mark.parametrize("tamper, message", [
    (lambda d: {**d, "certificate": {**d["certificate"], "w": ["1", "0", "0", "0"]}},
     "reaches w"),
    (lambda d: {**d, "certificate": {**d["certificate"], "cycle": "0"}}, "not an admissible pattern"),
    (lambda d: {**d, "worst_case_time": 4, "worst_case_pattern": "1111", "certificate": None,
                "verdict": "reachable"}, "has not reached by time 4"),
])
def test_a_tampered_infinite_worst_time_is_refused(tmp_path, unreachable, tamper, message):
    assert unreachable["certificate"]["kind"] == "functional"
    assert unreachable["certificate"]["w"] != ["1", "0", "0", "0"]
    code, out, err = certify(tamper(unreachable), tmp_path)
    assert (code, err) == (1, "") and message in out


def test_a_document_without_its_verdict_and_model_is_bad_input(tmp_path, reachable):
    doc = {k: v for k, v in reachable.items() if k != "duration"}
    code, out, err = certify({**doc, "verdict": None}, tmp_path)
    assert (code, out, err.count("\n")) == (2, "", 1) and "carry their verdict" in err
