"""A worst-time search that runs out of its budget reports the certified lower bound (Python,
the stage relay of the watchdog, the command line's exit-3 message and --json document)."""

from __future__ import annotations

import json

import pytest

from dosbench.cli import main
from verify.dos.models import sliding_window
from verify.runtime.budget import set_stage_relay, time_limit
from verify.runtime.errors import BudgetExhausted
from verify.schemas import validate
from verify.systems.examples import ring_consensus, write_system_file
from verify.worsttime.explore import worst_case_time

RING = ring_consensus(24, "2/7", [0, 1, 3])      # worst time 24 by (001)^8, 294 states
PATTERN = "001" * 8


@pytest.fixture(scope="module")
def ring_file(tmp_path_factory):
    return str(write_system_file(RING, tmp_path_factory.mktemp("ring") / "ring24.json"))


def test_the_state_budget_carries_the_bound_and_the_finished_search_is_unchanged():
    with pytest.raises(BudgetExhausted) as info:
        worst_case_time(RING, 2, max_states=20)
    assert info.value.stats["lower_bound"] == 24 and info.value.stats["lower_bound_pattern"] == PATTERN
    r = worst_case_time(RING, 2)
    assert (r.worst_case_time, r.worst_case_pattern) == (24, PATTERN)
    assert "lower_bound" not in r.to_dict()


def test_other_models_carry_no_bound():
    with pytest.raises(BudgetExhausted) as info:
        worst_case_time(RING, sliding_window(2, 3), max_states=5)
    assert "lower_bound" not in info.value.stats


def test_the_bound_is_relayed_with_the_exploration_stage():
    """What a parent that kills the process at a hard time limit still reports."""
    seen = []
    set_stage_relay(seen.append)
    try:
        with time_limit(600):
            worst_case_time(RING, 2)
    finally:
        set_stage_relay(None)
    stages = {s["stage"]: s for s in seen}
    assert list(stages)[-4:] == ["lower bound", "lower bound: modular search",
                                 "lower bound: confirmation over Q", "exploration"]
    for stage in ("lower bound", "exploration"):                     # by the row count, then all
        assert stages[stage]["lower_bound"] == 24 and stages[stage]["lower_bound_pattern"] == PATTERN


def test_cli_exit_3_says_the_bound(ring_file, capsys):
    assert main(["worst-time", ring_file, "--varpi", "2", "--max-states", "20"]) == 3
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1
    assert err.endswith("; worst-case time at least 24 (witnessed by (001)^8), the exact value not "
                        "determined within the limit\n")
    assert main(["worst-time", ring_file, "--varpi", "2", "--max-states", "20", "--json"]) == 3
    doc = json.loads(capsys.readouterr().out)
    assert doc["budget_exhausted"] is True and doc["lower_bound"] == 24
    assert doc["lower_bound_pattern"] == PATTERN
    validate(doc, "budget")


def test_cli_finished_search_is_unchanged(ring_file, capsys):
    assert main(["worst-time", ring_file, "--varpi", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["worst_case_time"] == 24 and "lower_bound" not in doc


def test_a_killed_child_names_the_relayed_bound_on_stderr(monkeypatch, capsys):
    """The watchdog's kill line (a child stopped inside one uninterruptible computation) says
    the certified bound the child relayed as its stage, as the --json document does."""
    import argparse

    import verify.runtime.watchdog as watchdog
    from dosbench.cli import app

    stage = {"stage": "exploration", "lower_bound": 24, "lower_bound_pattern": PATTERN}
    monkeypatch.setattr(watchdog, "run_watched",
                        lambda work, limit: watchdog.WatchResult(3, True, stage, 0.4))
    args = argparse.Namespace(command="worst-time", json=True, progress=False)
    assert app._run_watched(args, 0.3) == 3
    captured = capsys.readouterr()
    assert "worst-case time at least 24 (witnessed by (001)^8)" in captured.err
    doc = json.loads(captured.out)
    assert doc["lower_bound"] == 24 and "at least 24" in doc["error"]
