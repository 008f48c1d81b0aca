"""dosbench stability: exit codes (0 stable, 1 unstable, 3 undecided, 2 bad input with one line
on stderr and nothing written), and the document certify re-checks (a forged one rejected)."""

import contextlib
import io
import json

from fractions import Fraction

import pytest

from dosbench.cli import main


def _run(*argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


def _file(tmp_path, text, name):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_stable_unstable_and_certify(tmp_path):
    code, out, _ = _run("stability", "batch_reactor", "--varpi", "3")
    assert code == 0 and "STABLE" in out
    doc_path = tmp_path / "s.json"
    code, out, _ = _run("stability", "batch_reactor", "--varpi", "4", "--json", "-o", str(doc_path))
    doc = json.loads(out)
    assert code == 1 and doc["verdict"] == "unstable" and doc["jsr"]["verdict"] == "unstable"
    assert set(doc["jsr"]["modes"]) == {"received", "lost"} and doc["jsr"]["automaton"]["transitions"]
    code, out, _ = _run("certify", str(doc_path))
    assert code == 0 and "stability claims verified" in out


@pytest.fixture(scope="module")
def unstable_document():
    """The document of ``stability batch_reactor --varpi 4`` (certified unstable), computed once
    for the forgeries below (each takes a deep copy)."""
    code, out, _ = _run("stability", "batch_reactor", "--varpi", "4", "--json")
    assert code == 1
    return out


@pytest.mark.parametrize("forge", ["mode", "verdict", "gain"])
def test_forged_stability_document_rejected(tmp_path, forge, unstable_document):
    doc = json.loads(unstable_document)
    path = _file(tmp_path, unstable_document, "genuine.json")
    assert _run("certify", path)[0] == 0           # the genuine one passes: the forgery is the cause
    if forge == "mode":
        doc["jsr"]["modes"]["lost"][0][0] = "1/2"
    elif forge == "verdict":
        doc["verdict"] = "stable"
    else:
        doc["L"][0][0] = "0"   # the received mode A - LC no longer matches
    path = _file(tmp_path, json.dumps(doc), "forged.json")
    code, out, _ = _run("certify", path)
    assert code == 1 and "REJECTED" in out


def test_actuation_channel_and_window():
    code, out, _ = _run("stability", "batch_reactor", "--channel", "actuation", "--varpi", "2")
    assert code == 1 and "UNSTABLE" in out
    code, out, _ = _run("stability", "batch_reactor", "--window", "2,4")
    assert code == 0


def test_frontier_batch_reactor():
    code, out, _ = _run("stability", "batch_reactor", "--frontier", "--json")
    doc = json.loads(out)
    assert code == 0 and (doc["largest_stable"], doc["smallest_unstable"]) == (3, 4)


def test_duration_reports_only_what_is_proved():
    code, out, _ = _run("stability", "batch_reactor", "--duration", "10,1/5", "--timeout", "20")
    assert code == 3 and "UNDECIDED" in out


NOT_SCHUR_K = 'K = [["0", "0", "0", "0"], ["0", "0", "0", "0"]]\n'


@pytest.mark.parametrize("args, needle", [
    (["batch_reactor", "--window", "3"], "M,K"),
    (["batch_reactor", "--window", "1,0"], "--window"),
    (["batch_reactor", "--varpi", "-1"], "--varpi"),
    (["batch_reactor"], "DoS model"),
    (["batch_reactor", "--varpi", "1", "--actuation-varpi", "0"], "--channel both"),
    (["batch_reactor", "--frequency", "1,1/10", "--varpi", "1"], "--duration"),
    (["batch_reactor", "--varpi", "1", "--gains", "/nonexistent/gains.toml"], "gains"),
])
def test_bad_input(args, needle, tmp_path):
    out_file = tmp_path / "o.json"
    code, out, err = _run("stability", *args, "-o", str(out_file))
    assert code == 2 and needle in err and len(err.strip().splitlines()) == 1 and not out_file.exists()


def test_no_B_and_non_schur_A_BK_and_bad_gains(tmp_path):
    code, _, err = _run("stability", "circulant4", "--varpi", "1", "--gains",
                        _file(tmp_path, 'L = [["1"], ["0"], ["0"], ["0"]]\nX = 1\n', "bad.toml"))
    assert code == 2 and "K and/or L" in err
    code, _, err = _run("stability", "batch_reactor", "--varpi", "1", "--gains",
                        _file(tmp_path, NOT_SCHUR_K, "k.toml"))
    assert code == 2 and "Schur" in err and len(err.strip().splitlines()) == 1
    system = _file(tmp_path, 'name = "noB"\ntime = "discrete"\nA = [["1/2"]]\nC = [["1"]]\n', "nob.toml")
    code, _, err = _run("stability", system, "--varpi", "1")
    assert code == 2 and "no input matrix B" in err and len(err.strip().splitlines()) == 1


def test_thresholds_shows_the_ideal_loop_beside_the_paper():
    code, out, _ = _run("thresholds", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                        "--ideal-loop", "--json")
    ideal = json.loads(out)["ideal_loop"]
    assert (ideal["varpi"]["largest_stable"], ideal["varpi"]["smallest_unstable"]) == (3, 4)
    assert ideal["duration"] is not None and ideal["duration"]["lower"] >= "1"
    from fractions import Fraction

    assert Fraction(ideal["duration"]["nu_d"]) > Fraction(1064, 10000)   # above the paper's bound


def test_map_quick_uses_the_strongest_attacker_and_labels_a_zero_frequency_bound():
    from dosbench.cli.commands.map import QUICK
    from model.map.plots import _label

    assert "lookahead" in QUICK["attackers"].split(",") and "rule18" in QUICK["attackers"].split(",")
    assert "Pi_f" in _label(0) and "Pi_f" not in _label(Fraction(1, 10))


def test_map_ideal_loop_in_the_document():
    from model.map.conservatism import MapSettings
    from model.map.run import run_map

    r = run_map("batch_reactor", N=71, nu_f=None, schemes=["estimate-contractive"],
                settings=MapSettings(trajectories=2, steps=100, iterations=2), ideal_loop=True)
    assert r.doc["ideal_loop"]["varpi"]["largest_stable"] == 3


def test_an_automaton_file_is_the_varpi_model(tmp_path):
    """docs/automata/varpi2.json (at most 2 consecutive losses) gives the interval of --varpi 2."""
    from pathlib import Path

    aut = str(Path(__file__).resolve().parents[2] / "docs" / "automata" / "varpi2.json")
    code, out, _ = _run("stability", "batch_reactor", "--automaton", aut, "--json")
    by_file = json.loads(out)
    code2, out2, _ = _run("stability", "batch_reactor", "--varpi", "2", "--json")
    by_varpi = json.loads(out2)
    assert code == code2 == 0
    assert by_file["jsr"]["lower"] == by_varpi["jsr"]["lower"]
    path = _file(tmp_path, out, "aut.json")
    assert _run("certify", path)[0] == 0
    code, _, err = _run("stability", "batch_reactor", "--automaton", _file(tmp_path, "{}", "bad.json"))
    assert code == 2 and len(err.strip().splitlines()) == 1
