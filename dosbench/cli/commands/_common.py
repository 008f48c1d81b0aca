"""Helpers shared by the CLI commands: argument parsing, JSON output, safe writes.

Layer: :mod:`dosbench`, the top (used by :mod:`dosbench.cli.commands` and the commands that
other packages register).
"""

from __future__ import annotations

import re
import sys
from fractions import Fraction
from typing import Any

import flint

from verify.runtime.errors import InputError, ParseError
from verify.runtime.io import check_output_path, json_text, write_atomic
from verify.exact.numbers import ASCII_SPACE, parse_rational, to_float

__all__ = [
    "decide_limits", "emit_document", "verdict_word", "pattern_lines",
    "add_budget_arguments",
    "parse_budgets",
    "parse_timeout",
    "add_system_argument",
    "add_json_argument",
    "parse_int_list",
    "parse_rational_arg",
    "parse_real_arg",
    "parse_nonnegative_int",
    "parse_positive_int",
    "add_timeout_argument",
    "JSON_HELP",
    "TIMEOUT_HELP",
    "add_progress_argument",
    "DEFAULT_TIMEOUT",
    "format_integer",
    "print_json",
]

MAX_REASONABLE_INT = 10**6
#: Default ``--timeout`` of the exact commands (decide, certify, structure, vandermonde): long
#: enough for every embedded system, short enough that a hopeless input stops within a minute.
DEFAULT_TIMEOUT = 60.0


def add_system_argument(parser) -> None:
    """``SYSTEM``: a path to a .toml/.json file or an embedded name."""
    parser.add_argument("system", metavar="SYSTEM",
                        help="system file (.toml or .json) or embedded name (see 'dosbench systems')")


#: The help sentences of ``--json`` and ``--timeout``, the same in every command
#: (:mod:`dosbench.cli.commands._options`).
JSON_HELP = "print the result as JSON on stdout"
TIMEOUT_HELP = ("stop with exit 3 SECONDS after the command started (start-up included); with --json "
                "the partial statistics are printed")


def add_json_argument(parser) -> None:
    """``--json``: the result as JSON on stdout."""
    parser.add_argument("--json", action="store_true", help=JSON_HELP).shared = "--json"


# ASCII only: str.isdigit() accepts superscripts and int() accepts Arabic-Indic or fullwidth digits.
_INTEGER = re.compile(r"([+-]?)([0-9]+)")


def _shown(text: Any) -> str:
    shown = repr(text)
    return shown if len(shown) <= 40 else shown[:37] + "..."


def parse_nonnegative_int(text: str | int, name: str, maximum: int = MAX_REASONABLE_INT,
                          minimum: int = 0) -> int:
    """An integer in ``[minimum, maximum]`` from ASCII text like ``"3"`` or ``"+3"``.

    Rejected with one line naming ``name``: ``"3.5"``, ``"-1"``, ``"++1"``, ``"١"``,
    ``"¹"``, ``"１"``, and values beyond ``maximum`` (checked on the digit count first, so a
    5,000-digit value never reaches ``int()``).

    Examples
    --------
    >>> parse_nonnegative_int("+7", "argument --varpi")
    7
    >>> parse_nonnegative_int("\u0661", "argument --varpi")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --varpi must be a non-negative integer (ASCII digits), got '١'
    """
    if isinstance(text, int) and not isinstance(text, bool):
        value = text
    else:
        s = str(text).strip(ASCII_SPACE)
        match = _INTEGER.fullmatch(s)
        if not match:
            raise InputError(f"{name} must be a non-negative integer (ASCII digits), got {_shown(text)}")
        sign, digits = match.groups()
        digits = digits.lstrip("0") or "0"
        if len(digits) > len(str(maximum)):
            if sign == "-":
                raise InputError(f"{name} must be a non-negative integer, got {_shown(text)}")
            raise InputError(f"{name} = {_shown(s)} is absurdly large (at most {maximum})")
        value = -int(digits) if sign == "-" else int(digits)
    if value < 0:
        raise InputError(f"{name} must be a non-negative integer, got {value}")
    if value < minimum:
        raise InputError(f"{name} must be at least {minimum}, got {value}")
    if value > maximum:
        raise InputError(f"{name} = {value} is absurdly large (at most {maximum})")
    return value


def parse_positive_int(text: str | int, name: str, maximum: int = MAX_REASONABLE_INT) -> int:
    """An integer in ``[1, maximum]`` (``--budget 0`` is refused, not silently made 1)."""
    return parse_nonnegative_int(text, name, maximum, minimum=1)


def parse_int_list(text: str, name: str, maximum: int = MAX_REASONABLE_INT) -> list[int]:
    """Comma-separated non-negative integers, e.g. ``"0,2,3,7"``."""
    parts = [p.strip(ASCII_SPACE) for p in str(text).split(",")]
    if not parts or any(p == "" for p in parts):
        raise InputError(f"{name} must be a comma-separated list of integers, got {_shown(text)}")
    return [parse_nonnegative_int(p, name, maximum) for p in parts]


def parse_rational_arg(text: str, name: str) -> Fraction:
    """One exact number from the command line (``"1/10"``, ``"0.1"``, ``"2"``)."""
    return parse_rational(text, f"{name}")


def parse_real_arg(text: str, name: str) -> Fraction:
    """One exact number from the command line that the float side computes with.

    Read exactly, then refused (exit 2, one line) when it has no float64 -- ``|x| >=
    2^1024`` (``1e400``) or nonzero and rounding to 0 (``1e-400``) -- by the one door into
    the float side, :func:`verify.exact.numbers.to_float`: values that round to zero or overflow are refused.

    >>> parse_real_arg("1/8", "argument --nu-d")
    Fraction(1, 8)
    >>> parse_real_arg("1e-400", "argument --nu-d")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --nu-d = '1e-400' is nonzero but below the float64 range (it would become 0)
    """
    to_float(text, name)
    return parse_rational(text, name)


def format_integer(value: Any, width: int = 60) -> str:
    """A computed integer for a text line: in full up to ``width`` digits, else shortened.

    Python refuses ``str()`` of integers beyond 4300 digits; flint does not, and the text
    output only needs the leading and trailing digits (``--json`` has the exact value).

    >>> format_integer(7), format_integer(10**100 + 7)
    ('7', '10000000000000000000...00000007 (101 digits; exact value in --json)')
    """
    if value is None or isinstance(value, bool) or not isinstance(value, int):
        return str(value)
    text = str(flint.fmpz(value))
    digits = len(text.lstrip("-"))
    if digits <= width:
        return text
    sign = "-" if text.startswith("-") else ""
    body = text.lstrip("-")
    return f"{sign}{body[:20]}...{body[-8:]} ({digits} digits; exact value in --json)"


def print_json(data: Any) -> None:
    """JSON on stdout, one document, sorted keys off (the documented order is kept).

    Written by :func:`verify.runtime.io.json_text` (standard JSON: a non-finite float is
    ``null``; integers of any length).
    """
    text = json_text(data)
    sys.stdout.write(text + "\n")


def decide_limits(args) -> tuple[int, float | None]:
    """``(max_states, timeout)`` of a ``decide`` run: ``--max-states STATES`` (1 to 10^9) and
    ``--timeout`` read, and ``-o FILE`` checked writable, before any work."""
    limits = (parse_positive_int(args.max_states, "argument --max-states", maximum=10**9),
              parse_timeout(args.timeout))
    if getattr(args, "output", None):
        check_output_path(args.output)
    return limits


def emit_document(args, doc: dict, describe) -> None:
    """A command's result: ``doc`` to ``-o FILE`` (if given), then JSON or text on stdout.

    ``describe`` is the text (a string, or a function of ``doc`` called only when the text
    is printed).  The file is written by :func:`verify.runtime.io.write_atomic` with
    :func:`verify.runtime.io.json_text`.
    """
    text = json_text(doc) if (args.json or getattr(args, "output", None)) else None
    if getattr(args, "output", None):
        write_atomic(args.output, text + "\n")
    if args.json:
        sys.stdout.write(text + "\n")     # the same text as print_json's, written once
    else:
        print(describe(doc) if callable(describe) else describe)


def verdict_word(observable: bool, mode: str) -> str:
    """``OBSERVABLE`` / ``NOT OBSERVABLE`` (``RECONSTRUCTABLE`` in reconstructability mode).

    >>> verdict_word(False, "reconstructability")
    'NOT RECONSTRUCTABLE'
    """
    word = "RECONSTRUCTABLE" if mode == "reconstructability" else "OBSERVABLE"
    return word if observable else f"NOT {word}"


def pattern_lines(observable: bool, worst_time, worst_pattern, certificate) -> list[str]:
    """The text lines of a pattern verdict: the worst time and its pattern, or the lasso.

    >>> pattern_lines(True, 3, "", None)
    ['  worst-case time 3, attained by (empty)']
    >>> pattern_lines(False, None, None, {"prefix": "1", "cycle": "0", "x0": ["1", "0"]})[0]
    "  certificate: sigma = '1' then '0' repeated (1 = received), x0 = [1, 0]"
    """
    if observable:
        return [f"  worst-case time {worst_time}, attained by {worst_pattern or '(empty)'}"]
    c = certificate
    return [f"  certificate: sigma = '{c['prefix']}' then '{c['cycle']}' repeated "
            f"(1 = received), x0 = [{', '.join(c['x0'])}]"]


def add_budget_arguments(parser, default_timeout: float | None = None) -> None:
    """``--max-states N``, ``--timeout SECONDS`` and ``--progress`` (exit 3 when a budget runs out).

    ``default_timeout``: the ``--timeout`` used when the flag is not given (``None``: no limit).
    """
    parser.add_argument("--max-states", metavar="STATES", help="stop with exit 3 after STATES search states")
    add_timeout_argument(parser, default=default_timeout)
    parser.add_argument("--progress", action="store_true",
                        help="show a progress bar on stderr (default: only when stderr is a terminal)")


def parse_timeout(text: str | float | None, name: str = "argument --timeout") -> float | None:
    """``None`` or a positive exact number of seconds (``"2"``, ``"0.5"``, ``"1/4"``).

    Examples
    --------
    >>> parse_timeout("1/4"), parse_timeout(None)
    (0.25, None)
    >>> parse_timeout("1e10000")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: argument --timeout must be a number of seconds in (0, 31536000], got '1e10000'
    """
    if text is None:
        return None
    from verify.runtime.budget import MAX_TIMEOUT

    message = f"{name} must be a number of seconds in (0, {MAX_TIMEOUT:.0f}], got {_shown(text)}"
    try:
        t = parse_rational(text, name)
    except ParseError:
        raise InputError(message) from None
    if t <= 0 or t > MAX_TIMEOUT:
        raise InputError(message)
    return to_float(text, name)          # 1e-400 is in range exactly but would become 0 s


def add_timeout_argument(parser, default: float | None = DEFAULT_TIMEOUT, note: str = "") -> None:
    """``--timeout SECONDS``: one limit on all the work of the command (exit 3 when it runs out).

    The help is :data:`TIMEOUT_HELP`, then the default and the command's ``note``.
    """
    shown = "none" if default is None else f"{default:g}"
    parser.add_argument("--timeout", metavar="SECONDS", default=None if default is None else str(default),
                        help=f"{TIMEOUT_HELP}; default {shown}" + (f"; {note}" if note else "")
                        ).shared = "--timeout"


def add_progress_argument(parser) -> None:
    """``--progress``: a progress line on stderr (default: only when stderr is a terminal)."""
    parser.add_argument("--progress", action="store_true",
                        help="show a progress line on stderr (default: only when stderr is a terminal)")


def parse_budgets(args) -> tuple[int | None, float | None]:
    """``(max_states, timeout)`` from :func:`add_budget_arguments`'s flags."""
    max_states = None if args.max_states is None else parse_nonnegative_int(
        args.max_states, "argument --max-states", maximum=10**9)
    return max_states, parse_timeout(args.timeout)
