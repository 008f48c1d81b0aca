"""Section V reproduction: every printed number within 2 % (the paper's numbers as test data),
the statements of Section V, and ``dosbench reproduce --quick`` end to end."""

import base64
import json

import pytest

from verify.cli import main
from verify.commands import reproduce
from verify.commands.reproduce import PAPER_VALUES, paper_claims, paper_rows, section_v_constants


@pytest.fixture(scope="module")
def consts():
    return section_v_constants()


@pytest.fixture(scope="module")
def rows(consts):
    return {r["key"]: r for r in paper_rows(consts)}


@pytest.mark.parametrize("key, quantity, label, paper", PAPER_VALUES, ids=[v[0] for v in PAPER_VALUES])
def test_section_v_number_within_two_percent(rows, key, quantity, label, paper):
    r = rows[key]
    assert r["paper"] == paper
    assert abs(r["ours"] - paper) <= 0.02 * abs(paper), r
    assert r["ok"] and r["rel_diff"] == pytest.approx(abs(r["ours"] - paper) / abs(paper))


def test_a_wrong_paper_number_is_reported_as_mismatch(consts, monkeypatch):
    changed = tuple((k, q, l, 1.6 if k == "theta_a" else p) for k, q, l, p in PAPER_VALUES)
    monkeypatch.setattr(reproduce, "PAPER_VALUES", changed)
    bad = [r for r in paper_rows(consts) if not r["ok"]]
    assert [r["key"] for r in bad] == ["theta_a"]
    assert "MISMATCH" in bad[0]["note"]
    assert "MISMATCH" in reproduce.text_table(paper_rows(consts))


def test_section_v_statements(consts):
    for c in paper_claims(consts):
        assert c["ok"], c


def test_section_v_sup_choice(consts):
    # DESIGN.md: rho = varrho(A - LC); with R = V^-1 of A the sup M0 is only approached (l -> inf)
    thm = consts["thm"]
    assert thm.rho == pytest.approx(0.840228, abs=1e-6)
    assert thm.M0.approached and thm.M0.value == pytest.approx(2.97245, rel=1e-5)
    assert thm.M.ell == 0 and thm.M.value == pytest.approx(thm.norms["RL"])
    assert consts["eta"] == 2


def test_reproduce_quick_end_to_end(tmp_path, capsys):
    out = tmp_path / "rep"
    rc = main(["reproduce", "--quick", "--out", str(out)])
    captured = capsys.readouterr()
    assert rc == 0
    assert "14 of 14 rows within 2% of the paper" in captured.out
    assert "[1/5]" in captured.err and "[5/5]" in captured.err
    for name in reproduce.FIGURES:
        data = (out / name).read_bytes()
        assert data.startswith(b"\x89PNG"), name
    report = json.loads((out / "report.json").read_text())
    assert report["all_ok"] and len(report["rows"]) == len(PAPER_VALUES)
    for r in report["rows"]:
        assert set(r) >= {"quantity", "paper", "ours", "rel_diff", "ok"}
    assert set(report["timing"]) >= {"constants", "figures", "simulations", "tightness", "total"}
    # the four time responses behave as the captions say
    assert [s["verdict"]["converging"] for s in report["simulations"]] == [True, False, True, False]
    assert len(report["tightness"]) == 4
    for t in report["tightness"]:
        assert t["bracketed"], t
        assert abs(t["empirical_threshold"] - t["bound_ours"]) <= 0.15 * t["bound_ours"], t
    assert report["decision"]["max_varpi"] in ("unbounded", "not available") or \
        isinstance(report["decision"]["max_varpi"], int)
    html = (out / "report.html").read_text()
    assert html.count("data:image/png;base64,") == len(reproduce.FIGURES)
    first = html.split("data:image/png;base64,")[1].split("'")[0]
    assert base64.b64decode(first).startswith(b"\x89PNG")
    assert "thm:state_conv" in html and "MISMATCH" not in html.split("<h2>Statements")[0]


def test_reproduce_out_is_a_file_exit_2(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    rc = main(["reproduce", "--out", str(f)])
    err = capsys.readouterr().err
    assert rc == 2 and "is not a directory" in err and err.strip().count("\n") == 0
