"""A hard time limit for the console script: ``--timeout`` also stops one long C call.

Layer: bottom of ``verify`` (imports :mod:`verify.runtime.budget` only; standard library otherwise).

:func:`verify.runtime.budget.checkpoint` enforces a limit *between* computations.  One call into
python-flint (the characteristic polynomial of a 1024 × 1024 matrix, the complex roots
of a factor of degree 256) holds the interpreter until it returns, so a limit could be
overrun by the longest such call: measured, ``dosbench structure`` on the 1024-agent
ring of ``dosbench systems --ring`` with ``--timeout 3`` ran 126 s.  The console script
therefore runs a command that has a time limit in a forked child process
(:func:`run_watched`); the parent waits at most the limit plus a grace period
(:func:`grace_seconds`), and if the child is still running then, kills it and reports
the limit itself: exit code 3, one line on stderr, and with ``--json`` the documented
partial-statistics document, whose ``stage`` is the last stage the child reached
(announced through a pipe by :func:`verify.runtime.budget.checkpoint`, once per change of stage).

What the parent guarantees
--------------------------
* **The child's own answer wins.**  When the child finishes before the hard deadline
  (also with its own exit 3 from a checkpoint, which carries the full partial
  statistics), the parent returns the child's exit code and adds nothing.
* **Exit 3 within the limit plus the grace** otherwise (plus the time to reap the
  child, a few milliseconds).
* **Nothing written.**  Commands print their document and write their files at the
  end of their work, files through :func:`verify.runtime.io.write_atomic` (a temporary file
  renamed into place); a child killed before that has written neither.  (A child killed
  inside the rename's few microseconds may leave its temporary ``.NAME.*.tmp``.)
* **Ctrl-C** reaches both processes (same process group): the child reports
  ``interrupted`` (exit 130); the parent ignores the signal and returns the child's code.
* **No orphan.**  ``SIGTERM`` or ``SIGHUP`` to the parent (``timeout 5 dosbench ...``, a CI
  job cancelled) kills the child first; on Linux the child also dies with a parent that
  is killed outright (``prctl(PR_SET_PDEATHSIG)``), so it never writes its output after
  the parent is gone.

Library calls from Python are never forked: :func:`dosbench.cli.main` forks only when
called as the ``dosbench`` console script (:func:`dosbench.cli.console_main`), and not when
the environment sets ``DOSBENCH_NO_FORK=1`` or ``os.fork`` does not exist.

Examples
--------
>>> import time
>>> from verify.runtime.watchdog import run_watched
>>> run_watched(lambda: 0, hard_seconds=5)                  # the child's exit code
WatchResult(code=0, killed=False, stage=None, seconds=...)
>>> r = run_watched(lambda: time.sleep(30) or 0, hard_seconds=0.2)
>>> r.code, r.killed
(3, True)
"""

from __future__ import annotations

import json
import os
import select
import signal
import sys
import time
from dataclasses import dataclass
from typing import Any, Callable

from verify.runtime import budget
from verify.runtime.errors import EXIT_INTERNAL_ERROR

__all__ = ["WatchResult", "run_watched", "grace_seconds", "fork_available", "killed_document",
           "die_with_parent", "process_age", "START_UP"]

#: The ``stage`` of a partial document when the limit passed before the command's first stage
#: (``--timeout`` counts from the process start, so start-up and imports count).
START_UP = "start-up (before the first stage)"


def fork_available() -> bool:
    """True when commands can run in a watched child (``os.fork`` exists, not disabled)."""
    return hasattr(os, "fork") and os.environ.get("DOSBENCH_NO_FORK", "") not in ("1", "true", "yes")


def grace_seconds(timeout: float) -> float:
    """How long after ``timeout`` the parent kills the child: ``max(0.25, timeout / 100)`` seconds.

    The child stops by itself at its next checkpoint, usually within milliseconds of
    the limit; the grace is for the checkpoint and for writing the document.  It bounds
    the overrun of a limit that one long C call holds up (``--timeout 0.5`` ends by
    0.75 s).

    >>> grace_seconds(3), grace_seconds(60), grace_seconds(600)
    (0.25, 0.6, 6.0)
    """
    return max(0.25, timeout / 100.0)


def process_age() -> float:
    """Seconds since this process was started (0.0 where that cannot be read).

    Linux: from the start time in ``/proc/self/stat`` (clock ticks since boot) and the
    boot-time clock, so a limit can count the interpreter's start-up and the imports
    that run before any command code; elsewhere 0.0 (the limit counts from the call).

    >>> 0.0 <= process_age() < 24 * 3600
    True
    """
    try:
        with open("/proc/self/stat", "rb") as handle:
            fields = handle.read().rsplit(b")", 1)[1].split()
        started = int(fields[19]) / os.sysconf("SC_CLK_TCK")      # field 22: starttime
        age = time.clock_gettime(time.CLOCK_BOOTTIME) - started
    except (OSError, ValueError, IndexError, AttributeError):
        return 0.0
    return age if 0.0 <= age < 3600.0 else 0.0


@dataclass(frozen=True)
class WatchResult:
    """How a watched command ended.

    Attributes
    ----------
    code : int
        The child's exit code, or 3 when the parent killed it.
    killed : bool
        The parent killed the child at the hard deadline.
    stage : dict or None
        The last stage statistics the child announced (``{"stage": ..., ...}``).
    seconds : float
        Wall time from the fork to the end.
    """

    code: int
    killed: bool
    stage: dict | None
    seconds: float

    def __repr__(self) -> str:   # seconds vary: keep the doctest stable
        return f"WatchResult(code={self.code}, killed={self.killed}, stage={self.stage}, seconds=...)"


def _announcer(fd: int) -> Callable[[dict], None]:
    """A :func:`verify.runtime.budget.set_stage_relay` callback writing one JSON line per stage to ``fd``."""

    def announce(stats: dict) -> None:
        simple = {k: v for k, v in stats.items()
                  if isinstance(v, (str, int, float, bool)) or v is None}
        line = (json.dumps(simple, default=str) + "\n").encode()
        if len(line) > 4000:        # keep writes atomic on the pipe (PIPE_BUF >= 4096)
            line = (json.dumps({"stage": str(stats.get("stage"))[:200]}) + "\n").encode()
        try:
            os.write(fd, line)
        except OSError:             # the parent is gone: nothing to tell
            pass

    return announce


def die_with_parent(parent: int) -> None:
    """Linux: have the kernel send ``SIGKILL`` to this process when its parent dies."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        ctypes.CDLL(None, use_errno=True).prctl(1, signal.SIGKILL)   # PR_SET_PDEATHSIG = 1
    except (OSError, AttributeError):      # no prctl: SIGTERM/SIGHUP are still forwarded
        return
    if os.getppid() != parent:             # the parent died before prctl took effect
        os._exit(3)


def _child(target: Callable[[], int], fd: int, parent: int) -> None:
    """Run ``target`` in the forked child and leave through ``os._exit`` with its code."""
    code = 1
    try:
        die_with_parent(parent)
        budget.set_stage_relay(_announcer(fd))
        code = int(target())
    except SystemExit as exc:                      # argparse-style exits
        code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except KeyboardInterrupt:
        code = 130
    except BaseException:                          # a bug: show it, never exit 1 (a verdict)
        import traceback

        traceback.print_exc()
        code = EXIT_INTERNAL_ERROR
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:                      # noqa: BLE001 - exiting anyway
                pass
    os._exit(code)


def run_watched(target: Callable[[], int], hard_seconds: float) -> WatchResult:
    """Run ``target()`` in a forked child; kill it after ``hard_seconds``.

    Parameters
    ----------
    target : callable returning an int
        The work (a command); its return value is the child's exit code.
    hard_seconds : float
        Wall-clock seconds after which the child is killed (``SIGKILL``).

    Returns
    -------
    WatchResult
        ``code`` is the child's exit code (``128 + signal`` if a signal ended it), or 3
        with ``killed=True``.

    Raises
    ------
    OSError
        The fork failed (process limit, memory); nothing ran.  :func:`dosbench.cli.main` then
        runs the command in-process.
    """
    sys.stdout.flush()
    sys.stderr.flush()
    read_fd, write_fd = os.pipe()
    started = time.monotonic()
    parent = os.getpid()
    try:
        pid = os.fork()
    except OSError:                                # EAGAIN, ENOMEM: the caller runs in-process
        os.close(read_fd)
        os.close(write_fd)
        raise
    if pid == 0:                                   # pragma: no cover (runs in the child)
        os.close(read_fd)
        _child(target, write_fd, parent)
    os.close(write_fd)

    def forward(signum, frame):                    # kill the child, then die of the signal
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        signal.signal(signum, signal.SIG_DFL)
        os.kill(os.getpid(), signum)

    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    forwarded = {sig: signal.signal(sig, forward) for sig in (signal.SIGTERM, signal.SIGHUP)}
    stage: dict | None = None
    buffer = b""
    killed = False
    try:
        end = started + hard_seconds
        while True:
            left = end - time.monotonic()
            if left <= 0:
                killed = True
                break
            ready, _, _ = select.select([read_fd], [], [], left)
            if not ready:
                continue
            chunk = os.read(read_fd, 65536)
            if not chunk:                          # EOF: the child has exited
                break
            buffer += chunk
            *lines, buffer = buffer.split(b"\n")
            for line in lines[-1:]:
                try:
                    stage = json.loads(line)
                except ValueError:
                    pass
        if killed:
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        _, status = os.waitpid(pid, 0)
    finally:
        os.close(read_fd)
        signal.signal(signal.SIGINT, previous)
        for sig, handler in forwarded.items():
            signal.signal(sig, handler)
    seconds = time.monotonic() - started
    if killed:
        return WatchResult(3, True, stage, seconds)
    if os.WIFSIGNALED(status):
        return WatchResult(128 + os.WTERMSIG(status), False, stage, seconds)
    return WatchResult(os.WEXITSTATUS(status), False, stage, seconds)


def killed_document(result: WatchResult, timeout: float, what: str) -> tuple[str, dict[str, Any]]:
    """The stderr message and the partial-statistics document of a killed child."""
    stage = dict(result.stage or {})
    if stage.get("stage") is None:        # the limit counts from the process start: none reached yet
        stage["stage"] = START_UP
    where = stage["stage"]
    message = (f"time limit of {timeout:g} s exhausted ({what}); stopped inside one computation that "
               f"cannot be interrupted, during '{where}'")
    stage["seconds"] = round(result.seconds, 6)
    stage["stopped_by"] = "hard time limit (the child process was killed)"
    return message, stage
