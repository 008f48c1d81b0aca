"""Independent tasks on every core: forked worker processes under the caller's time limit.

Layer: bottom of ``verify`` (imports :mod:`verify.runtime.budget`, :mod:`verify.runtime.errors` and the
standard library).  Used by :mod:`model.paper.section_v` (the tightness bisections of
``dosbench reproduce`` run side by side).

:func:`process_map` runs ``fn(task)`` for every task and returns the results in the order
of the tasks.  The workers are *forked*, so a task is never pickled: the worker reads it
from the memory it shares with the parent at the moment of the fork (python-flint
matrices, closures and designs need no pickling); only the results travel back, so they
must pickle (plain dicts, numbers, strings).  Each worker

* runs under the caller's deadline (:func:`verify.runtime.budget.time_limit`): the same absolute
  end on the system-wide monotonic clock, so :func:`verify.runtime.budget.checkpoint` inside a
  task stops it when the caller's ``--timeout`` passes; the parent then raises the
  :class:`~verify.runtime.errors.BudgetExhausted` of its own limit;
* dies with its parent on Linux (``PR_SET_PDEATHSIG``, as the watched child of
  :mod:`verify.runtime.watchdog`), so a killed command leaves no worker behind;
* computes exactly what the same call computes in-process: a task is a pure function of
  its input, and one process runs one task at a time.

Without ``fork`` (:func:`verify.runtime.watchdog.fork_available`: a platform without it,
``DOSBENCH_NO_FORK=1``), with one worker, or with
a single task, the tasks run one after another in this process: the same results.

How many workers: ``workers`` if given, else ``DOSBENCH_WORKERS`` if set, else the number
of cores this process may run on (:func:`available_cores`); never more than the tasks.

Examples
--------
>>> process_map(abs, [-3, 1, -2], workers=2)
[3, 1, 2]
>>> process_map(abs, [], workers=2)
[]
"""

from __future__ import annotations

import os
from typing import Any, Callable, Sequence

from verify.runtime.budget import Deadline, checkpoint, remaining, time_limit
from verify.runtime.errors import BudgetExhausted, InputError
from verify.runtime.watchdog import die_with_parent, fork_available

__all__ = ["available_cores", "worker_count", "process_map", "MAX_WORKERS"]

#: Upper bound on ``workers`` / ``DOSBENCH_WORKERS`` (a larger value is bad input).
MAX_WORKERS = 256

# The tasks of the map in progress, read by the forked workers (never pickled).
_JOB: tuple[Callable[[Any], Any], Sequence[Any], Deadline | None] | None = None


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity), at least 1."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):      # not Linux
        return max(1, os.cpu_count() or 1)


def worker_count(workers: Any = None, tasks: int | None = None) -> int:
    """The number of worker processes for ``tasks`` tasks (module docstring).

    >>> worker_count(3, tasks=2), worker_count(1, tasks=9)
    (2, 1)
    >>> worker_count(0)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: workers must be an integer between 1 and 256, got 0
    """
    source = "workers"
    if workers is None and os.environ.get("DOSBENCH_WORKERS", "").strip():
        workers, source = os.environ["DOSBENCH_WORKERS"].strip(), "DOSBENCH_WORKERS"
    if workers is None:
        count = available_cores()
    else:
        text = str(workers)
        ok = isinstance(workers, int) and not isinstance(workers, bool) or \
            (isinstance(workers, str) and text.isascii() and text.isdigit())
        count = int(text) if ok else 0
        if not 1 <= count <= MAX_WORKERS:
            raise InputError(f"{source} must be an integer between 1 and {MAX_WORKERS}, "
                             f"got {workers!r}")
    return count if tasks is None else max(1, min(count, tasks))




def _run(index: int) -> tuple[str, Any]:
    """Worker side: task ``index`` of the job inherited at the fork, under its deadline."""
    fn, tasks, deadline = _JOB
    try:
        if deadline is None:
            return "ok", fn(tasks[index])
        with time_limit(until=deadline):
            return "ok", fn(tasks[index])
    except BudgetExhausted as exc:
        return "budget", exc.stats


def process_map(fn: Callable[[Any], Any], tasks: Sequence[Any], *, workers: Any = None,
                done: Callable[[int, Any], None] | None = None) -> list:
    """``[fn(t) for t in tasks]``, computed by forked workers (module docstring).

    Parameters
    ----------
    fn : callable
        A function of one task; its results must pickle.
    tasks : sequence
        Anything (never pickled).
    workers : int, optional
        Worker processes (default :func:`worker_count`).
    done : callable, optional
        ``done(index, result)`` in the parent as each task finishes (in the order they
        finish), e.g. to print a progress line.

    Returns
    -------
    list
        The results, in the order of ``tasks``.

    Raises
    ------
    BudgetExhausted
        The caller's time limit passed (in a worker or while waiting for one).
    Exception
        The first exception a task raised (re-raised in the parent).
    """
    global _JOB
    tasks = list(tasks)
    count = worker_count(workers, len(tasks))
    if count == 1 or len(tasks) <= 1 or not fork_available():
        results = []
        for i, task in enumerate(tasks):
            results.append(fn(task))
            if done is not None:
                done(i, results[-1])
        return results
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    from verify.runtime.budget import _current

    deadline = _current.get()
    if deadline is not None:       # the stats callable may not survive the fork's pickling
        deadline = Deadline(deadline.seconds, deadline.end, deadline.what, None, deadline.started)
    _JOB = (fn, tasks, deadline)
    pool = ProcessPoolExecutor(max_workers=count, mp_context=multiprocessing.get_context("fork"),
                               initializer=die_with_parent, initargs=(os.getpid(),))
    results: list = [None] * len(tasks)
    finished_all = False
    try:
        pending = {pool.submit(_run, i): i for i in range(len(tasks))}
        while pending:
            left = remaining()
            finished, _ = wait(pending, timeout=None if left is None else max(left, 0) + 0.05,
                               return_when=FIRST_COMPLETED)
            checkpoint({"stage": "parallel tasks", "finished": len(tasks) - len(pending)})
            for future in finished:
                i = pending.pop(future)
                status, value = future.result()
                if status == "budget":      # the caller's deadline, or a limit the task set itself
                    what = "a task's time limit" if deadline is None else (
                        f"time limit of {deadline.seconds:g} s"
                        + (f" ({deadline.what})" if deadline.what else ""))
                    raise BudgetExhausted(f"{what} exhausted", value)
                results[i] = value
                if done is not None:
                    done(i, value)
        finished_all = True
    finally:
        _JOB = None
        if finished_all:
            pool.shutdown(wait=True)
        else:
            _stop(pool)
    return results


def _stop(pool) -> None:
    """Shut the pool down at once: cancel what did not start, kill what runs."""
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        if p.is_alive():
            p.kill()
    for p in processes:
        p.join(timeout=5)
