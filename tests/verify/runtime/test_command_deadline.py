"""The whole-command ``--timeout``: counted from the start of the process, the parent's grace short."""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time

import pytest

from verify.runtime.budget import checkpoint, remaining, time_limit
from verify.runtime.watchdog import fork_available, grace_seconds, process_age


def _args(run, **extra):
    return argparse.Namespace(command="decide", json=True, _run=run, **extra)


def test_the_deadline_counts_the_time_before_the_command():
    from dosbench.cli.app import _command_deadline, _run_limited

    seen = {}

    def run(args):
        with time_limit(10, what="decide"):          # the command's own, longer limit
            seen["left"] = remaining()
        return 0

    assert _run_limited(_args(run), _command_deadline(1.0, 0.6)) == 0
    assert 0 < seen["left"] <= 0.4


def test_a_start_up_longer_than_the_limit_stops_at_the_first_checkpoint(capsys):
    from dosbench.cli.app import _command_deadline, _run_limited

    def run(args):
        with time_limit(60, what="decide", stats={"n": 4}):
            checkpoint({"stage": "period"})
        return 0

    assert _run_limited(_args(run), _command_deadline(0.5, 0.7)) == 3
    out, err = capsys.readouterr()
    assert err.strip().splitlines() == ["dosbench decide: error: time limit of 0.5 s exhausted (decide)"]
    doc = json.loads(out)
    assert doc["budget_exhausted"] and doc["stage"] == "period" and doc["seconds"] >= 0.7


def test_process_age_grows_with_the_process():
    first = process_age()
    time.sleep(0.05)
    assert process_age() >= first
    code = "import time; time.sleep(0.3); from verify.runtime.watchdog import process_age; print(process_age())"
    age = float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
    assert age == 0.0 or age >= 0.3                  # 0.0: not readable on this platform


@pytest.mark.skipif(not fork_available(), reason="no fork")
def test_the_parent_kills_within_the_short_grace(capsys):
    from dosbench.cli.app import _command_deadline, _run_watched

    def stuck(args):
        time.sleep(30)                               # one long call: no checkpoint
        return 0

    started = time.monotonic()
    assert _run_watched(_args(stuck), 0.2, _command_deadline(0.2, 0.0)) == 3
    took = time.monotonic() - started
    assert 0.2 + grace_seconds(0.2) <= took < 30     # killed after the grace, before the sleep ends
    out, err = capsys.readouterr()
    assert len(err.strip().splitlines()) == 1 and json.loads(out)["budget_exhausted"]
