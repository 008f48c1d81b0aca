"""Time limits for long exact work: one deadline, checked inside every long loop.

Layer: bottom of ``verify`` (imports :mod:`verify.runtime.errors` only).

A command sets a limit once, around all of its work::

    with time_limit(seconds, stats=lambda: {"states": len(seen)}):
        ...                      # period search, factorizations, exploration, ...

and every long loop anywhere below calls :func:`checkpoint` (cheap: a context
variable lookup and a clock read).  When the limit has passed, ``checkpoint``
raises :class:`verify.runtime.errors.BudgetExhausted` (exit code 3) carrying the partial
statistics given to it, merged with those of the enclosing :func:`time_limit`.
Nested limits keep the earliest deadline.  Without an active limit
``checkpoint`` does nothing, so library calls from Python are unlimited unless
the caller asks for a limit.

Work inside a single C call of python-flint (one factorization, one rank) is not
interrupted; loops call :func:`checkpoint` between such calls.  The ``dosbench``
console script adds a hard limit on top (:mod:`verify.runtime.watchdog`: the command runs in a
forked child that is killed when one such call overruns); :func:`set_stage_relay` tells
that parent the stage reached.

Examples
--------
>>> from verify.runtime.budget import time_limit, checkpoint, remaining
>>> with time_limit(60):
...     checkpoint()                       # far from the deadline: nothing happens
...     remaining() > 0
True
>>> remaining() is None                    # no active limit
True
>>> import time
>>> with time_limit(1e-9, what="period search"):
...     time.sleep(0.001)
...     checkpoint({"factors": 3})
Traceback (most recent call last):
...
verify.runtime.errors.BudgetExhausted: time limit of 1e-09 s exhausted (period search)
"""

from __future__ import annotations

import contextlib
import contextvars
import math
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Iterator

from verify.runtime.errors import BudgetExhausted, InputError, InvalidArgument

__all__ = ["Deadline", "time_limit", "checkpoint", "remaining", "validate_timeout", "validate_limit",
           "validate_max_states", "MAX_TIMEOUT",
           "set_stage_relay", "stage_listener", "memory_limit_bytes", "check_memory"]

#: Largest accepted limit in seconds (one year): beyond it a limit means "none".
MAX_TIMEOUT = 365 * 24 * 3600.0

Stats = dict | Callable[[], dict] | None


@dataclass
class Deadline:
    """An absolute deadline on :func:`time.monotonic` and what to report when it passes."""

    seconds: float
    end: float
    what: str = ""
    stats: Stats = None
    started: float = field(default_factory=time.monotonic)

    def expired(self) -> bool:
        """True once the deadline has passed."""
        return time.monotonic() > self.end


_current: contextvars.ContextVar[Deadline | None] = contextvars.ContextVar("dosbench_deadline",
                                                                           default=None)


def validate_timeout(seconds: Any, name: str = "timeout") -> float | None:
    """``None`` or a finite number of seconds in ``(0, MAX_TIMEOUT]``.

    Examples
    --------
    >>> validate_timeout(2), validate_timeout(None)
    (2.0, None)
    >>> validate_timeout(0)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: timeout must be a number of seconds in (0, 31536000], got 0
    """
    if seconds is None:
        return None
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)):
        raise InputError(f"{name} must be a number of seconds, got {seconds!r}")
    value = float(seconds)
    if not (math.isfinite(value) and 0 < value <= MAX_TIMEOUT):
        raise InputError(f"{name} must be a number of seconds in (0, {MAX_TIMEOUT:.0f}], got {seconds!r}")
    return value


def validate_limit(value: Any, name: str, what: str) -> int:
    """A positive integer limit of a search (at most so many ``what``); 0 is refused, not
    silently made 1.

    >>> validate_limit(8, "max_cycle_length", "steps")
    8
    >>> validate_limit(-1, "max_cycle_length", "steps")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: max_cycle_length must be a positive number of steps, got -1
    >>> validate_limit("8", "max_cycle_length", "steps")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InvalidArgument: max_cycle_length must be a positive integer, got '8'
    """
    if isinstance(value, bool) or not hasattr(value, "__index__"):
        raise InvalidArgument(f"{name} must be a positive integer, got {value!r}")
    if int(value.__index__()) < 1:
        raise InputError(f"{name} must be a positive number of {what}, got {value}")
    return int(value.__index__())


def validate_max_states(value: Any, name: str = "max_states") -> int:
    """A positive integer number of search states, the state cap of every search (0 is
    refused, not silently made 1).

    >>> validate_max_states(10)
    10
    >>> validate_max_states(0)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: max_states must be a positive number of search states, got 0
    """
    return validate_limit(value, name, "search states")


def _stats_of(stats: Stats) -> dict:
    if stats is None:
        return {}
    return dict(stats() if callable(stats) else stats)


@contextlib.contextmanager
def time_limit(seconds: float | None = None, *, what: str = "", stats: Stats = None,
               until: Deadline | None = None) -> Iterator[Deadline | None]:
    """Run the enclosed work under a deadline of ``seconds`` from now (``None``: no new limit).

    Parameters
    ----------
    seconds : float or None
        Validated by :func:`validate_timeout`.
    what : str
        Name of the work, for the message.
    stats : dict or callable returning a dict, optional
        Partial statistics added to the :class:`BudgetExhausted` raised inside.
    until : Deadline, optional
        Instead of ``seconds``: the deadline an earlier ``time_limit`` yielded, active
        again (the same end and the same message, e.g. "time limit of 60 s exhausted
        (design)"), for work that must run between two parts of one limit.

    Examples
    --------
    >>> with time_limit(60, what="design") as whole:
    ...     pass                                   # first part
    >>> with time_limit(until=whole) as again:      # later part, same limit
    ...     again is whole
    True
    """
    if until is not None:
        seconds = None
        outer = _current.get()
        deadline = until if outer is None or until.end <= outer.end else outer
        token = _current.set(deadline)
        try:
            yield deadline
        finally:
            _current.reset(token)
        return
    seconds = validate_timeout(seconds)
    outer = _current.get()
    if seconds is None:
        yield outer
        return
    now = time.monotonic()
    end = now + seconds
    if outer is not None and outer.end <= end:
        deadline = Deadline(outer.seconds, outer.end, outer.what or what, stats or outer.stats, outer.started)
    else:
        deadline = Deadline(seconds, end, what, stats, now)
    token = _current.set(deadline)
    try:
        yield deadline
    finally:
        _current.reset(token)


def remaining() -> float | None:
    """Seconds left before the active deadline (``None`` without one; may be negative)."""
    deadline = _current.get()
    return None if deadline is None else deadline.end - time.monotonic()


#: Called with the statistics of a checkpoint whose ``stage`` differs from the last one
#: (see :func:`set_stage_relay`); None: nothing relayed.
_relay: Callable[[dict], None] | None = None
_relayed_stage: Any = None


def set_stage_relay(relay: Callable[[dict], None] | None) -> None:
    """Announce every change of ``stage`` seen by :func:`checkpoint` to ``relay`` (None: stop).

    Used by :mod:`verify.runtime.watchdog`: a command running in a watched child process tells
    the parent where it is, so that a parent that has to kill it (one C call overran the
    limit) can still say which stage was reached.  Only checkpoints inside an active
    :func:`time_limit` that pass a dict with a ``"stage"`` key are relayed, merged over the
    statistics of the enclosing limit (as :class:`BudgetExhausted` merges them).

    >>> seen = []
    >>> set_stage_relay(seen.append)
    >>> with time_limit(60):
    ...     checkpoint({"stage": "period"}); checkpoint({"stage": "period"}); checkpoint({"stage": "search"})
    >>> set_stage_relay(None)
    >>> [s["stage"] for s in seen]
    ['period', 'search']
    """
    global _relay, _relayed_stage
    _relay, _relayed_stage = relay, None


#: Further callbacks told of every change of stage (:func:`stage_listener`), after the relay.
_listeners: list[Callable[[dict], None]] = []


@contextlib.contextmanager
def stage_listener(listener: Callable[[dict], None] | None) -> Iterator[None]:
    """Tell ``listener`` every change of ``stage`` that :func:`set_stage_relay`'s relay sees.

    For a progress line that names the stage a long exact computation is in (the period,
    the Krylov rows modulo p, ...) before any search state exists.  Same rules as the relay:
    checkpoints inside an active :func:`time_limit` with a dict carrying ``"stage"``; the
    watchdog's relay (if any) is told as before.  ``None``: nothing added.

    >>> seen = []
    >>> with stage_listener(seen.append), time_limit(60):
    ...     checkpoint({"stage": "period"}); checkpoint({"stage": "period"}); checkpoint({"stage": "search"})
    >>> [s["stage"] for s in seen]
    ['period', 'search']
    """
    global _relayed_stage
    if listener is None:
        yield
        return
    _listeners.append(listener)
    _relayed_stage = None
    try:
        yield
    finally:
        _listeners.remove(listener)


def checkpoint(stats: Stats = None) -> None:
    """Raise :class:`BudgetExhausted` if the active deadline has passed.

    Parameters
    ----------
    stats : dict or callable returning a dict, optional
        Partial statistics of the loop that calls (evaluated only when raising);
        merged over those given to :func:`time_limit`, plus ``seconds``.
    """
    global _relayed_stage
    deadline = _current.get()
    if deadline is None:
        return
    if (_relay is not None or _listeners) and type(stats) is dict:
        stage = stats.get("stage")
        if stage is not None and stage != _relayed_stage:
            _relayed_stage = stage
            merged = _stats_of(deadline.stats)
            merged.update(stats)
            if _relay is not None:
                _relay(merged)
            for listener in _listeners:
                listener(merged)
    if time.monotonic() <= deadline.end:
        return
    merged = _stats_of(deadline.stats)
    merged.update(_stats_of(stats))
    merged["seconds"] = round(time.monotonic() - deadline.started, 6)
    where = f" ({deadline.what})" if deadline.what else ""
    raise BudgetExhausted(f"time limit of {deadline.seconds:g} s exhausted{where}", merged)


# -- memory ---------------------------------------------------------------------------------

def memory_limit_bytes() -> int | None:
    """The memory budget of explorations: ``DOSBENCH_MAX_MEMORY`` or half the physical memory.

    ``DOSBENCH_MAX_MEMORY`` takes bytes with an optional suffix ``K``, ``M``, ``G`` (powers of
    1024), or ``none``.  Without it the budget is half of the machine's physical memory, so
    an exploration stops with exit 3 before the kernel's out-of-memory killer ends it
    without a word.  None: no budget (or the memory size is unknown).

    >>> import os
    >>> os.environ["DOSBENCH_MAX_MEMORY"] = "2G"; memory_limit_bytes()
    2147483648
    >>> os.environ["DOSBENCH_MAX_MEMORY"] = "none"; memory_limit_bytes() is None
    True
    >>> del os.environ["DOSBENCH_MAX_MEMORY"]
    """
    import os

    text = os.environ.get("DOSBENCH_MAX_MEMORY", "").strip()
    if text:
        if text.lower() == "none":
            return None
        scale = {"K": 1 << 10, "M": 1 << 20, "G": 1 << 30}.get(text[-1].upper(), 1)
        digits = text[:-1] if scale != 1 else text
        if not (digits.isascii() and digits.isdigit()) or int(digits) <= 0:
            raise InputError(f"DOSBENCH_MAX_MEMORY must be a positive number of bytes with an optional "
                             f"K, M or G suffix, or 'none', got {text[:40]!r}")
        return int(digits) * scale
    try:
        return os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE") // 2
    except (ValueError, OSError, AttributeError):
        return None


def check_memory(stats: Stats = None) -> None:
    """Raise :class:`BudgetExhausted` when this process's peak memory passed :func:`memory_limit_bytes`.

    A system call (``getrusage``): call it every few thousand new states, not per step.
    """
    limit = memory_limit_bytes()
    if limit is None:
        return
    try:
        import resource
        import sys

        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
        peak *= 1 if sys.platform == "darwin" else 1024      # bytes on macOS, KiB on Linux
    except (ImportError, OSError):
        return
    if peak > limit:
        merged = _stats_of(stats)
        merged["peak_memory_bytes"] = int(peak)
        raise BudgetExhausted(f"memory budget of {limit / 2**30:.3g} GiB exhausted (peak "
                              f"{peak / 2**30:.3g} GiB; set DOSBENCH_MAX_MEMORY to change it)", merged)
