"""``decide --mode reachability|controllability`` under --duration, --nu-d-threshold and
--automaton decides on the dual (A^-T, B^T) in memory: its inner document is the document that
``decide`` prints for the dual system written to a file, and its exit code is that run's."""

from __future__ import annotations

import contextlib
import io
import json
from pathlib import Path

import pytest

from dosbench.cli import main

ROOT = Path(__file__).resolve().parents[2]
SING = 'name = "sing"\ntime = "discrete"\nA = [[2, 1, 0], [0, 0, 1], [0, 0, 0]]\nB = [[0], [0], [1]]\n' \
       'C = [[1, 0, 0]]\n'


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def without_seconds(doc: dict) -> dict:
    return {k: v for k, v in doc.items() if k != "seconds"}


def dual_file(system: str, tmp_path: Path) -> Path:
    """The dual (A^-T, B^T) of an invertible ``A``, computed here and written as a system file."""
    from verify.exact.matrices import matrix_to_strings
    from verify.systems.files import load_system

    s = load_system(system)
    path = tmp_path / "written_dual.json"
    path.write_text(json.dumps({"name": f"{s.name}_dual", "time": "discrete",
                                "A": matrix_to_strings(s.A.inv().transpose()),
                                "C": matrix_to_strings(s.B.transpose())}))
    return path


@pytest.mark.parametrize("system, mode, model", [
    ("circulant4", "reachability", ("--duration", "2,1/5")),
    ("circulant4", "controllability", ("--duration", "1,1/2")),                  # exit 1
    ("circulant4", "reachability", ("--duration", "2,1/5", "--frequency", "1,1/4")),
    ("circulant4", "reachability", ("--nu-d-threshold",)),
    ("circulant4", "reachability", ("--nu-d-threshold", "--frequency", "1,1/4")),
    ("circulant4", "reachability", ("--automaton", "docs/automata/varpi2.json")),  # exit 1
    ("batch_reactor", "controllability", ("--duration", "2,3/5")),
    ("rotation", "reachability", ("--automaton", "docs/automata/window_2_5.json")),
])
def test_inner_document_is_the_sensor_document_of_the_dual_file(tmp_path, monkeypatch, system,
                                                                  mode, model):
    monkeypatch.chdir(ROOT)
    code, out, err = run("decide", system, "--mode", mode, *model, "--json")
    doc = json.loads(out)
    assert (err, doc["kind"], doc["mode"]) == ("", "actuation_dual", mode)
    sensor_code, sensor_out, sensor_err = run("decide", str(dual_file(system, tmp_path)), *model,
                                              "--json")
    assert (code, sensor_err) == (sensor_code, "")
    assert without_seconds(doc["dual"]) == without_seconds(json.loads(sensor_out))


def test_the_text_shows_the_sensor_text_of_the_dual_indented(tmp_path, monkeypatch):
    monkeypatch.chdir(ROOT)
    model = ("--duration", "1,1/2")
    code, out, _ = run("decide", "circulant4", "--mode", "reachability", *model)
    _, sensor_out, _ = run("decide", str(dual_file("circulant4", tmp_path)), *model)
    head, *inner = out.splitlines()
    assert code == 1 and head.endswith(": NOT REACHABLE")
    assert inner == ["  " + line for line in sensor_out.splitlines()]


def test_invertible_part_of_a_singular_A(tmp_path):
    f = tmp_path / "sing.toml"
    f.write_text(SING)
    code, out, _ = run("decide", str(f), "--mode", "controllability", "--nu-d-threshold", "--json")
    doc = json.loads(out)
    inner = doc["dual"]
    assert (code, doc["kind"], len(doc["invertible_basis"][0])) == (0, "actuation_dual", 1)
    path = tmp_path / "part.json"          # the dual of the part, as the document states it
    path.write_text(json.dumps({"name": inner["system"], "time": "discrete", "A": inner["A"],
                                "C": inner["C"]}))
    _, sensor_out, _ = run("decide", str(path), "--nu-d-threshold", "--json")
    assert without_seconds(inner) == without_seconds(json.loads(sensor_out))
    assert run("certify", str(_write(tmp_path / "doc.json", doc)))[0] == 0


def _write(path: Path, doc: dict) -> Path:
    path.write_text(json.dumps(doc))
    return path


@pytest.mark.parametrize("argv, message", [
    (("--duration", "2,x"), "argument --duration: nu_d"),
    (("--automaton", "/nonexistent/aut.json"), "cannot read DoS automaton file"),
])
def test_bad_input_is_one_line_and_writes_nothing(tmp_path, argv, message):
    out_file = tmp_path / "o.json"
    code, out, err = run("decide", "circulant4", "--mode", "reachability", *argv, "-o", str(out_file))
    assert (code, out, err.count("\n")) == (2, "", 1) and message in err
    assert not out_file.exists()
