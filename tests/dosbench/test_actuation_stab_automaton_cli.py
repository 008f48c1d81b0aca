"""dosbench decide --mode stabilizability --automaton FILE: exit 0 stabilizable, 1 not (a lasso
certificate), 2 when a factor of the characteristic polynomial has roots on the unit circle and
on both sides of it; the document passes certify and forged ones do not."""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from dosbench.cli import main
from verify.schemas import validate

VARPI1 = '{"states": [0, 1], "start": 0, "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}'


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(argv))
    return code, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("system, code, verdict", [
    ("circulant4", 1, "not_stabilizable"), ("rotation", 0, "stabilizable")])
def test_verdict_exit_code_and_certify(tmp_path, system, code, verdict):
    aut = tmp_path / "v1.json"
    aut.write_text(VARPI1)
    path = tmp_path / "doc.json"
    got, out, err = run("decide", system, "--mode", "stabilizability", "--automaton", str(aut),
                        "--json", "-o", str(path))
    doc = json.loads(out)
    validate(doc, "decide-stabilizability-automaton")
    assert (got, err, doc["kind"], doc["verdict"]) == (code, "", "stabilizability_automaton", verdict)
    code2, out2, _ = run("certify", str(path))
    assert code2 == 0 and "stabilizability under the automaton verified" in out2
    if verdict == "stabilizable":
        doc.update(verdict="not_stabilizable", depth=None, certificate={"prefix": "", "cycle": "1"})
    else:
        doc.update(verdict="stabilizable", depth=2, certificate=None)
    path.write_text(json.dumps(doc))
    assert run("certify", str(path))[0] == 1


def test_text_output_names_the_certificate(tmp_path):
    aut = tmp_path / "v1.json"
    aut.write_text(VARPI1)
    code, out, _ = run("decide", "circulant4", "--mode", "stabilizability", "--automaton", str(aut))
    assert code == 1 and "NOT STABILIZABLE" in out and "certificate: sigma = '" in out


def test_the_batch_reactor_is_decided_and_a_salem_factor_is_one_line_exit_2(tmp_path):
    aut = tmp_path / "v1.json"
    aut.write_text(VARPI1)
    # an irreducible quartic with two roots inside the circle and two outside: exact algebraic route
    code, out, _ = run("decide", "batch_reactor", "--mode", "stabilizability", "--automaton", str(aut))
    assert code == 0 and "STABILIZABLE" in out
    salem = tmp_path / "salem.toml"
    salem.write_text('name = "salem"\ntime = "discrete"\nA = [[0, 0, 0, -1], [1, 0, 0, 1], '
                     '[0, 1, 0, 1], [0, 0, 1, 1]]\nB = [[1], [0], [0], [0]]\nC = [[1, 0, 0, 0]]\n')
    code, out, err = run("decide", str(salem), "--mode", "stabilizability", "--automaton", str(aut))
    assert code == 2 and out == "" and err.count("\n") == 1 and "on the unit circle and on both" in err
