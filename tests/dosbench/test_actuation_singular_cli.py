"""dosbench decide / worst-time --mode reachability|controllability under --automaton and
--duration for singular A: exit codes, documents certify accepts, forged ones it rejects,
one-line errors."""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from dosbench.cli import main

ONE_LOSS = {"states": [0, 1], "start": 0, "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.fixture
def files(tmp_path):
    nil = tmp_path / "nil.toml"
    nil.write_text('name = "nil"\ntime = "discrete"\nA = [[0, 1], [0, 0]]\nB = [[0], [1]]\n'
                   'C = [[1, 0]]\n')
    diag = tmp_path / "diag.toml"
    diag.write_text('name = "diag"\ntime = "discrete"\nA = [[1, 0], [0, 0]]\nB = [[1], [1]]\n'
                    'C = [[1, 0]]\n')
    aut = tmp_path / "one_loss.json"
    aut.write_text(json.dumps(ONE_LOSS))
    return {"nil": str(nil), "diag": str(diag), "aut": str(aut), "tmp": tmp_path}


def certify(doc: dict, tmp) -> int:
    path = tmp / "doc.json"
    path.write_text(json.dumps(doc))
    return run("certify", str(path))[0]


@pytest.mark.parametrize("command", ["decide", "worst-time"])
@pytest.mark.parametrize("plant, mode, model, code, time", [
    ("nil", "reachability", ("--automaton", "aut"), 1, None),
    ("nil", "controllability", ("--automaton", "aut"), 0, 2),
    ("diag", "reachability", ("--automaton", "aut"), 0, 4),
    ("nil", "reachability", ("--duration", "1,1/3"), 0, 8),
    ("nil", "reachability", ("--duration", "1,1/2"), 1, None),
    ("diag", "controllability", ("--duration", "1,1/2"), 0, 4),
    ("diag", "controllability", ("--duration", "1,1/2", "--frequency", "1,1/4"), 0, 4),
    ("nil", "reachability", ("--duration", "1,2/3", "--frequency", "1,1/4"), 0, 23),
    ("nil", "reachability", ("--duration", "1,2/3", "--frequency", "1,1/3"), 1, None),
])
def test_singular_routes_exit_codes_and_certify(files, command, plant, mode, model, code, time):
    flag = model[0]
    model = [files.get(v, v) for v in model]
    got, out, err = run(command, files[plant], "--mode", mode, *model, "--json")
    assert (got, err) == (code, "")
    doc = json.loads(out)
    assert doc["kind"] == "actuation_worst_time" and doc["worst_case_time"] == time
    assert ("automaton" in doc) == (flag == "--automaton")
    assert ("duration" in doc) == (flag == "--duration")
    assert certify(doc, files["tmp"]) == 0
    forged = dict(doc)
    if time is None:
        forged["certificate"] = {**doc["certificate"], "cycle": "1"}
    else:
        forged["worst_case_time"] = time - 1
        forged["worst_case_pattern"] = doc["worst_case_pattern"][:-1]
    assert certify(forged, files["tmp"]) == 1
    flipped = {**doc, "verdict": {"reachable": "not_reachable", "not_reachable": "reachable",
                                  "controllable": "not_controllable"}[doc["verdict"]]}
    assert certify(flipped, files["tmp"]) == 1


def test_forged_automaton_duration_and_w_are_rejected(files):
    _, out, _ = run("worst-time", files["diag"], "--mode", "reachability", "--automaton",
                    files["aut"], "--json")
    doc = json.loads(out)
    doc["automaton"] = {"states": [0], "start": 0, "transitions": [[0, 1, 0]]}   # no losses
    assert certify(doc, files["tmp"]) == 1
    _, out, _ = run("worst-time", files["nil"], "--mode", "reachability", "--duration", "1,1/2",
                    "--json")
    doc = json.loads(out)
    assert certify({**doc, "duration": ["1", "1/3"]}, files["tmp"]) == 1
    _, out, _ = run("worst-time", "circulant4", "--mode", "reachability", "--automaton",
                    files["aut"], "--json")
    doc = json.loads(out)
    assert doc["certificate"]["kind"] == "functional" and certify(doc, files["tmp"]) == 0
    doc["certificate"]["w"] = ["0", "0", "0", "1"] if doc["certificate"]["w"][3] == "0" \
        else ["1", "0", "0", "0"]
    assert certify(doc, files["tmp"]) == 1


def test_what_stays_refused_is_one_line(files):
    dead = str(files["tmp"] / "dead.json")          # no infinite path from the start
    (files["tmp"] / "dead.json").write_text(json.dumps(
        {"states": [0, 1], "start": 0, "transitions": [[0, 1, 1]]}))
    for argv in (("decide", files["nil"], "--mode", "reachability", "--nu-d-threshold",
                  "--frequency", "1,1/4"),
                 ("worst-time", files["nil"], "--mode", "detectability", "--automaton", files["aut"]),
                 ("decide", files["nil"], "--mode", "reachability", "--automaton",
                  str(files["tmp"] / "missing.json")),
                 ("worst-time", files["nil"], "--mode", "reachability", "--automaton", dead)):
        code, out, err = run(*argv)
        assert code == 2 and out == "" and err.count("\n") == 1, (argv, err)
    # stabilizability under an automaton is decided now (a nilpotent A: every state reaches 0)
    code, out, _ = run("decide", files["nil"], "--mode", "stabilizability", "--automaton", files["aut"])
    assert code == 0 and "STABILIZABLE" in out


def test_decide_text_names_the_verdict_and_the_certificate(files):
    code, out, _ = run("decide", files["nil"], "--mode", "reachability", "--automaton", files["aut"])
    assert code == 1 and "NOT REACHABLE" in out and "certificate (lasso)" in out


def test_threshold_of_singular_controllability_is_the_invertible_parts(files):
    from verify.actuation.automaton import duration_actuation

    A = [[0, 1, 0, 0, 0], [0, 0, 0, 0, 0], [0, 0, 0, 0, 1], [0, 0, 1, 0, 0], [0, 0, 0, 1, 0]]
    B = [[0], [1], [1], [0], [0]]
    f = files["tmp"] / "sing.toml"
    f.write_text(f'name = "sing"\ntime = "discrete"\nA = {A}\nB = {B}\nC = [[1, 0, 0, 0, 0]]\n')
    code, out, err = run("decide", str(f), "--mode", "controllability", "--nu-d-threshold", "--json")
    doc = json.loads(out)
    assert (code, err, doc["kind"]) == (0, "", "actuation_dual")
    assert doc["dual"]["nu_d_threshold"] == "1/3" and len(doc["invertible_basis"]) == 5
    assert certify(doc, files["tmp"]) == 0
    # the threshold is where the verdict under the duration bound changes
    assert duration_actuation(A, B, 2, "3/10", "controllability").holds
    assert not duration_actuation(A, B, 2, "1/3", "controllability").holds
    forged = json.loads(json.dumps(doc))
    forged["invertible_basis"][0][0] = "7"
    assert certify(forged, files["tmp"]) == 1
    assert certify({**doc, "mode": "reachability", "verdict": None}, files["tmp"]) == 1
    code, _, err = run("decide", files["nil"], "--mode", "controllability", "--nu-d-threshold",
                       "--frequency", "1,1/4")
    assert code == 2 and "nilpotent" in err and err.count("\n") == 1
