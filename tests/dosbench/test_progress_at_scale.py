"""``--progress`` names the stage of the long exact work (before any search state), and the
decide document is written once, with its matrices, whether printed or saved."""

from __future__ import annotations

import json
import time

from dosbench.cli import main
from verify.runtime.budget import checkpoint, stage_listener, time_limit
from verify.runtime.progress import ProgressBar


def _ring(tmp_path, n=40):
    path = tmp_path / f"ring{n}.json"
    assert main(["systems", "--ring", f"{n},2/7,0+1+3", "-o", str(path)]) == 0
    return path


def test_the_bar_names_each_stage(capsys):
    bar = ProgressBar("dosbench decide", True)
    with stage_listener(bar.stage), time_limit(60):
        checkpoint({"stage": "period"})
        time.sleep(0.11)                   # the bar redraws at most ten times a second
        checkpoint({"stage": "unobservable subspace"})
    bar.close()
    err = capsys.readouterr().err
    assert "stage period" in err and "stage unobservable subspace" in err
    with time_limit(60):                   # the listener is gone with its block
        checkpoint({"stage": "after"})
    assert "after" not in capsys.readouterr().err


def test_decide_and_worst_time_progress_show_stage_states_and_depth(tmp_path, capsys):
    path = _ring(tmp_path)
    capsys.readouterr()
    assert main(["decide", str(path), "--max-varpi", "--progress"]) == 0
    out, err = capsys.readouterr()
    assert "stage reading the system" in err and "states 0" in err and "depth 0" in err
    assert "max_varpi: unbounded" in out and "stage" not in out
    assert main(["worst-time", str(path), "--varpi", "1", "--progress", "--timeout", "60"]) in (0, 3)
    err = capsys.readouterr().err
    assert "stage reading the system" in err and "states" in err and "depth" in err


def test_the_document_keeps_its_matrices_in_json_and_in_the_file(tmp_path, capsys):
    path = _ring(tmp_path, 20)
    saved = tmp_path / "d.json"
    capsys.readouterr()
    assert main(["decide", str(path), "--max-varpi", "--json", "-o", str(saved)]) == 0
    printed = capsys.readouterr().out
    doc = json.loads(printed)
    assert saved.read_text() == printed
    assert len(doc["A"]) == 20 and doc["A"][0][:2] == ["3/7", "2/7"] and len(doc["C"]) == 3
    assert main(["certify", str(saved)]) == 0
