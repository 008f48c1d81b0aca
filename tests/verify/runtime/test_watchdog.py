"""The hard time limit of the console script (verify/runtime/watchdog.py).

The mechanism in-process (:func:`verify.runtime.watchdog.run_watched`: exit codes pass through,
an overrunning child is killed, the last stage is relayed), and end to end on a command
whose one long computation has no checkpoint inside (parsing a 5 MB system file).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

import pytest

from verify.runtime.budget import checkpoint, set_stage_relay, time_limit
from verify.runtime.watchdog import START_UP, fork_available, grace_seconds, killed_document, run_watched

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="os.fork is POSIX only")


@pytest.mark.parametrize("code", [0, 1, 2, 3])
def test_exit_codes_pass_through(code):
    result = run_watched(lambda: code, hard_seconds=30)
    assert (result.code, result.killed) == (code, False)


def test_an_exception_in_the_child_is_exit_4_with_its_traceback(capfd):
    """A bug in the child is exit 4 (internal error), never 1: that code is a verdict."""
    def boom():
        raise ValueError("bug")

    result = run_watched(boom, hard_seconds=30)
    assert (result.code, result.killed) == (4, False)
    assert "ValueError: bug" in capfd.readouterr().err


def test_an_overrunning_child_is_killed_and_its_last_stage_is_known():
    def work():
        with time_limit(60, stats={"n": 7}):
            checkpoint({"stage": "first", "k": 1})
            checkpoint({"stage": "first", "k": 2})            # same stage: not relayed again
            checkpoint({"stage": "one long call", "degree": 256})
            time.sleep(60)                                    # no checkpoint inside
        return 0

    started = time.monotonic()
    result = run_watched(work, hard_seconds=0.5)
    assert result.killed and result.code == 3
    assert result.stage == {"n": 7, "stage": "one long call", "degree": 256}
    assert time.monotonic() - started < 30                   # killed, not waited for
    message, stats = killed_document(result, 0.25, "decide")
    assert message.startswith("time limit of 0.25 s exhausted (decide)") and "'one long call'" in message
    assert stats["stage"] == "one long call" and stats["stopped_by"].startswith("hard time limit")


def test_relay_is_off_outside_a_limit_and_after_reset():
    seen = []
    set_stage_relay(seen.append)
    try:
        checkpoint({"stage": "no limit active"})
        with time_limit(60):
            checkpoint({"stage": "a"})
            checkpoint(lambda: {"stage": "callables are not evaluated"})
    finally:
        set_stage_relay(None)
    with time_limit(60):
        checkpoint({"stage": "after reset"})
    assert [s["stage"] for s in seen] == ["a"]


def test_grace():
    assert grace_seconds(0.1) == 0.25 and grace_seconds(100) == 1.0


def test_fork_can_be_disabled(monkeypatch):
    monkeypatch.setenv("DOSBENCH_NO_FORK", "1")
    assert not fork_available()
    monkeypatch.setenv("DOSBENCH_NO_FORK", "")
    assert fork_available()


def _dosbench(*args, env=None):
    return subprocess.run([sys.executable, "-m", "dosbench.cli", *args], capture_output=True, text=True,
                          timeout=120, env=env)


@pytest.fixture(scope="module")
def big_system(tmp_path_factory):
    """A 1024-agent ring: a 5 MB JSON file whose parsing alone takes about a second (JSON: the
    TOML that tomli_w writes is 2.6 times larger and slower to write than this test needs)."""
    path = tmp_path_factory.mktemp("watchdog") / "ring1024.json"
    proc = _dosbench("systems", "--ring", "1024,1/3,0", "-o", str(path))
    assert proc.returncode == 0, proc.stderr
    return path


def test_cli_kill_is_reported_as_exit_3(capsys):
    """The parent's report when the command sits in one call without checkpoints."""
    import argparse

    from dosbench.cli.app import _run_watched

    def stuck(args):
        with time_limit(0.1, what="decide", stats={"n": 3}):
            checkpoint({"stage": "period: characteristic polynomial"})
            time.sleep(60)                                     # one long call: no checkpoint
        return 0

    args = argparse.Namespace(command="decide", json=True, _run=stuck)
    assert _run_watched(args, 0.1) == 3
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dosbench decide: error: time limit of 0.1 s exhausted")
    assert "'period: characteristic polynomial'" in lines[0]
    doc = json.loads(out)
    assert doc["budget_exhausted"] is True and doc["stage"] == "period: characteristic polynomial"
    assert doc["n"] == 3 and doc["stopped_by"].startswith("hard time limit") and doc["seconds"] >= 0.1 + grace_seconds(0.1)


def test_cli_limit_on_a_large_file_is_exit_3_and_writes_nothing(big_system, tmp_path):
    """End to end: the soft limit (between rows) or the hard one (inside the parse) stops it."""
    out = tmp_path / "decision.json"
    proc = _dosbench("decide", str(big_system), "--varpi", "1", "--timeout", "0.2", "--json", "-o", str(out))
    assert proc.returncode == 3
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert lines[0].startswith("dosbench decide: error: time limit of 0.2 s exhausted")
    doc = json.loads(proc.stdout)
    # on a loaded machine the limit can pass while the child is still starting (the limit
    # counts from the process start): then the stage says so
    assert doc["budget_exhausted"] is True and doc["stage"] in ("reading the system file",
                                                                 "reading matrix entries", START_UP)
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_cli_soft_limit_is_the_childs_own_answer():
    proc = _dosbench("decide", "oscillator_k", "--max-varpi", "--timeout", "0.000001", "--json")
    assert proc.returncode == 3 and len(proc.stderr.strip().splitlines()) == 1
    doc = json.loads(proc.stdout)
    assert doc["budget_exhausted"] is True and "stopped_by" not in doc


def test_cli_verdicts_and_bad_stdout_through_the_child():
    assert _dosbench("decide", "circulant4", "--varpi", "1").returncode == 1
    assert _dosbench("decide", "circulant4", "--varpi", "0").returncode == 0
    if os.path.exists("/dev/full"):
        with open("/dev/full", "w") as full:
            proc = subprocess.run([sys.executable, "-m", "dosbench.cli", "decide", "circulant4", "--varpi", "1"],
                                  stdout=full, stderr=subprocess.PIPE, text=True, timeout=120)
        assert proc.returncode == 2 and proc.stderr.count("\n") == 1
        assert "cannot write to standard output" in proc.stderr


def test_cli_without_fork_is_unchanged():
    env = dict(os.environ, DOSBENCH_NO_FORK="1")
    proc = _dosbench("decide", "circulant4", "--varpi", "1", "--json", env=env)
    assert proc.returncode == 1 and json.loads(proc.stdout)["verdict"] == "not_observable"


def _children(pid: int) -> list[int]:
    path = f"/proc/{pid}/task/{pid}/children"
    with open(path) as handle:
        return [int(x) for x in handle.read().split()]


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as handle:
            return handle.read().split(") ", 1)[1][0] != "Z"      # a zombie has finished
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not os.path.exists(f"/proc/{os.getpid()}/task/{os.getpid()}/children"),
                    reason="needs Linux /proc/PID/task/TID/children")
@pytest.mark.parametrize("how", ["SIGTERM", "SIGKILL"])
def test_killing_the_parent_kills_the_child(big_system, tmp_path, how):
    """`timeout 5 dosbench ...`: the child must not run on (and write its file) alone."""
    import signal

    out = tmp_path / "decision.json"
    proc = subprocess.Popen([sys.executable, "-m", "dosbench.cli", "decide", str(big_system), "--varpi", "1",
                             "--timeout", "60", "-o", str(out)], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        child = None
        for _ in range(200):                                       # wait for the fork
            time.sleep(0.05)
            kids = _children(proc.pid) if _alive(proc.pid) else []
            if kids:
                child = kids[0]
                break
        assert child is not None, "the command did not fork"
        proc.send_signal(getattr(signal, how))
        proc.wait(timeout=30)
        for _ in range(200):
            if not _alive(child):
                break
            time.sleep(0.05)
        assert not _alive(child)
        assert not out.exists()
    finally:
        if proc.poll() is None:
            proc.kill()


def test_a_failed_fork_runs_the_command_in_process(monkeypatch, capsys):
    import verify.runtime.watchdog as watchdog
    from dosbench.cli import main

    def no_fork():
        raise BlockingIOError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(watchdog.os, "fork", no_fork)
    assert main(["decide", "circulant4", "--varpi", "1", "--json"], watch=True) == 1
    assert json.loads(capsys.readouterr().out)["verdict"] == "not_observable"


def test_a_child_killed_before_its_first_stage_says_start_up():
    from verify.runtime.watchdog import WatchResult

    message, doc = killed_document(WatchResult(3, True, None, 0.3), 0.2, "decide")
    assert doc["stage"] == START_UP and f"during '{START_UP}'" in message
    message, doc = killed_document(WatchResult(3, True, {"stage": "period"}, 0.3), 0.2, "decide")
    assert doc["stage"] == "period" and "during 'period'" in message
