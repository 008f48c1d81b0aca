"""Hostile input to the surfaces of this wave: the actuation modes, ``jsr`` and ``stability``.

Each bad input is one line on stderr, exit 2, nothing on stdout and no file written; a closed
standard output is bad input too.  The automaton, output-path and regular-file checks are the
shared ones (``tests/dosbench/test_hostile_inputs.py``); these rows check that the new
commands go through them.
"""

from __future__ import annotations

import json

import pytest

from dosbench.cli import main

UNDIRECTED = ('<?xml version="1.0"?><graphml xmlns="http://graphml.graphdrawing.org/xmlns">'
              '<graph edgedefault="undirected"><node id="0"/><edge source="0" target="0"/>'
              '</graph></graphml>')

FILES = {
    "j.json": json.dumps({"modes": {"a": [["1/2"]]}}),
    "float.json": '{"modes": {"a": [[0.5]]}}',
    "extra.json": json.dumps({"modes": {"a": [["1"]]}, "extra": 1}),
    "u.graphml": UNDIRECTED,
}

CASES = [
    (["decide", "circulant4", "--mode", "reachability", "--varpi", "x"], "--varpi"),
    (["decide", "circulant4", "--mode", "detectability", "--nu-d-threshold", "--frequency", "1,1/3"],
     "detectability"),
    (["decide", "circulant4", "--mode", "stabilizability", "--automaton", "u.graphml"], "undirected"),
    (["decide", "circulant4", "--mode", "controllability", "--automaton", "u.graphml"], "undirected"),
    (["worst-time", "circulant4", "--mode", "controllability", "--automaton", "u.graphml"], "automaton"),
    (["stability", "batch_reactor", "--window", "1,99"], "W must be an integer in [1, 20]"),
    (["stability", "batch_reactor", "--varpi", "1", "--window", "1,3"], "not allowed"),
    (["stability", "batch_reactor", "--automaton", "u.graphml"], "undirected"),
    (["stability", "batch_reactor", "--duration", "1e400,1/2"], "Pi_d must lie in"),
    (["stability", "batch_reactor", "--varpi", "2", "--json", "-o", "/dev/full"], "regular file"),
    (["jsr", "j.json", "-o", "j.json"], "reads"),
    (["jsr", "j.json", "--tol", "2"], "--tol"),
    (["jsr", "j.json", "--tol", "0"], "--tol"),
    (["jsr", "float.json"], "decimal literal"),
    (["jsr", "extra.json"], "unknown key"),
    (["jsr", "u.graphml"], ""),
    (["jsr", "missing.json"], ""),
]


@pytest.mark.parametrize("argv, match", CASES, ids=[" ".join(a) for a, _ in CASES])
def test_bad_input_is_one_line_exit_2_nothing_written(tmp_path, monkeypatch, capsys, argv, match):
    monkeypatch.chdir(tmp_path)
    for name, text in FILES.items():
        (tmp_path / name).write_text(text, encoding="utf-8")
    before = {p.name: p.read_bytes() for p in tmp_path.iterdir()}
    try:
        code = main(argv)
    except SystemExit as exc:           # argparse's own usage errors (exit 2, one line)
        code = exc.code
    out, err = capsys.readouterr()
    assert code == 2, (code, err)
    assert out == "" and len(err.strip().splitlines()) == 1 and match in err, err
    assert {p.name: p.read_bytes() for p in tmp_path.iterdir()} == before


@pytest.mark.parametrize("mode, flag", [("reachability", "--nu-d-threshold"),
                                        ("controllability", "--varpi"),
                                        ("detectability", "--varpi")])
@pytest.mark.parametrize("mangle", ["parameters", "box"])
def test_family_document_box_not_matching_parameters_is_exit_2(tmp_path, capsys, mode, flag, mangle):
    """Every family kind (threshold, actuation, asymptotic): a box that does not name the parameters."""
    doc_path = tmp_path / "fam.json"
    argv = ["decide", "oscillator_k", "--mode", mode, flag]
    if flag == "--varpi":
        argv.append("2")
    main([*argv, "--json", "-o", str(doc_path)])
    capsys.readouterr()
    doc = json.loads(doc_path.read_text())
    if mangle == "parameters":
        doc["parameters"] = ["garbage"]
    else:
        del doc["box"]["k"]
    doc_path.write_text(json.dumps(doc))
    code = main(["certify", str(doc_path)])
    out, err = capsys.readouterr()
    assert code == 2, (code, err)
    assert out == "" and len(err.strip().splitlines()) == 1 and "$.box must have exactly the keys" in err, err
