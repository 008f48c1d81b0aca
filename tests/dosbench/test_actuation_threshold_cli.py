"""dosbench decide --mode reachability --nu-d-threshold for a singular A (and --mode
controllability for a nilpotent A): the threshold document, certify accepting it and
rejecting forged ones, the text, and the refusals that stay (one line, exit 2)."""

from __future__ import annotations

import contextlib
import copy
import io
import json

import pytest

from dosbench.cli import main

PLANTS = {
    "nil": ([[0, 1], [0, 0]], [[0], [1]]),                                 # windows: 1/2
    "diag": ([[2, 0, 0], [0, 0, 1], [0, 0, 0]], [[1], [0], [1]]),          # windows: 1/2 < 1
    "swap": ([[0, 1, 0], [1, 0, 0], [0, 0, 0]], [[1], [0], [1]]),          # invertible part: 1/2
}


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def files(tmp_path):
    out = {"tmp": tmp_path}
    for name, (A, B) in PLANTS.items():
        f = tmp_path / f"{name}.toml"
        f.write_text(f'name = "{name}"\ntime = "discrete"\nA = {A}\nB = {B}\n'
                     f'C = [{[1] + [0] * (len(A) - 1)}]\n')
        out[name] = str(f)
    return out


def certify(doc: dict, tmp) -> int:
    path = tmp / "doc.json"
    path.write_text(json.dumps(doc))
    return run("certify", str(path))[0]


def threshold(files, plant: str, mode: str = "reachability") -> dict:
    code, out, err = run("decide", files[plant], "--mode", mode, "--nu-d-threshold", "--json")
    assert (code, err) == (0, "")
    return json.loads(out)


@pytest.mark.parametrize("plant, value, limited", [
    ("nil", "1/2", "windows"), ("diag", "1/2", "windows"), ("swap", "1/2", "invertible_part")])
def test_reachability_threshold_documents_certify(files, plant, value, limited):
    doc = threshold(files, plant)
    assert doc["kind"] == "actuation_threshold"
    assert (doc["nu_d_threshold"], doc["threshold_included"], doc["limited_by"]) == \
        (value, False, limited)
    assert (doc["dual"] is None) == (plant == "nil")
    assert certify(doc, files["tmp"]) == 0


def test_nilpotent_controllability_is_every_nu_d(files):
    doc = threshold(files, "nil", "controllability")
    assert (doc["nu_d_threshold"], doc["threshold_included"], doc["windows"]) == ("1", True, None)
    assert certify(doc, files["tmp"]) == 0
    assert certify({**doc, "threshold_included": False}, files["tmp"]) == 1
    code, out, _ = run("decide", files["nil"], "--mode", "controllability", "--nu-d-threshold")
    assert code == 0 and "every nu_d in [0, 1]" in out


def _forged(doc: dict, path: tuple, value) -> dict:
    forged = copy.deepcopy(doc)
    at = forged
    for key in path[:-1]:
        at = at[key]
    at[path[-1]] = value
    return forged


@pytest.mark.parametrize("plant, path, value", [
    ("nil", ("nu_d_threshold",), "1/3"),
    ("nil", ("threshold_included",), True),
    ("nil", ("limited_by",), "both"),
    ("nil", ("windows", "cycle"), "011"),           # a cycle that reaches (11)
    ("nil", ("windows", "cycle"), "0"),             # a cycle that loses more than claimed
    ("nil", ("B",), [["1"], ["0"]]),                # another plant
    ("diag", ("windows", "windows"), 4),
    ("diag", ("invertible_basis",), [["2"], ["0"], ["0"]]),
    ("swap", ("dual", "nu_d_threshold"), "1"),      # the dual's own claim, rejected inside
    ("swap", ("nu_d_threshold",), "1"),
])
def test_forged_threshold_documents_are_rejected(files, plant, path, value):
    doc = threshold(files, plant)
    assert certify(_forged(doc, path, value), files["tmp"]) == 1


def test_a_cheaper_claim_with_its_cycle_is_rejected(files):
    # nil: claiming 1/3 with (011)^w fails (it reaches); claiming 2/3 with (001)^w: cheaper (01)
    doc = threshold(files, "nil")
    forged = _forged(doc, ("windows",), {**doc["windows"], "threshold": "2/3", "cycle": "001"})
    forged["nu_d_threshold"] = "2/3"
    assert certify(forged, files["tmp"]) == 1


def test_text_names_the_threshold_and_the_witness(files):
    code, out, err = run("decide", files["diag"], "--mode", "reachability", "--nu-d-threshold")
    assert (code, err) == (0, "")
    assert "nu_d < nu_d* = 1/2 (limited by: windows)" in out and "witness" in out


@pytest.mark.parametrize("argv", [
    ("decide", "nil", "--mode", "reachability", "--nu-d-threshold", "--frequency", "1,1/4"),
    ("decide", "swap", "--mode", "reachability", "--nu-d-threshold", "--frequency", "1,1/4"),
    ("decide", "nil", "--mode", "controllability", "--nu-d-threshold", "--frequency", "1,1/4"),
    ("decide", "swap", "--mode", "detectability", "--nu-d-threshold", "--frequency", "1,1/4"),
])
def test_what_stays_refused_is_one_line(files, argv):
    argv = [files.get(a, a) for a in argv]
    code, out, err = run(*argv)
    assert code == 2 and out == "" and err.count("\n") == 1, (argv, err)
