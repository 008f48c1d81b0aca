"""Helpers shared by the CLI commands: argument parsing, JSON output, safe writes.

Layer: top of ``verify`` (used by :mod:`verify.commands` and the commands that
other packages register).
"""

from __future__ import annotations

import json
import sys
from fractions import Fraction
from typing import Any

from verify.errors import InputError
from verify.numbers import parse_rational

__all__ = [
    "add_budget_arguments",
    "parse_budgets",
    "parse_timeout",
    "add_system_argument",
    "add_json_argument",
    "parse_int_list",
    "parse_rational_arg",
    "parse_rational_pair",
    "parse_nonnegative_int",
    "print_json",
]

MAX_REASONABLE_INT = 10**6


def add_system_argument(parser) -> None:
    """``SYSTEM``: a path to a .toml/.json file or an embedded name."""
    parser.add_argument("system", metavar="SYSTEM",
                        help="system file (.toml or .json) or embedded name (see 'dosbench systems')")


def add_json_argument(parser) -> None:
    parser.add_argument("--json", action="store_true", help="print the result as JSON on stdout")


def parse_nonnegative_int(text: str | int, name: str, maximum: int = MAX_REASONABLE_INT) -> int:
    """An integer in ``[0, maximum]``, from text like ``"3"`` (not ``"3.5"`` or ``"-1"``)."""
    if isinstance(text, int) and not isinstance(text, bool):
        value = text
    else:
        s = str(text).strip()
        if not s.lstrip("+").isdigit() and not (s.startswith("-") and s[1:].isdigit()):
            raise InputError(f"{name} must be a non-negative integer, got {text!r}")
        value = int(s)
    if value < 0:
        raise InputError(f"{name} must be a non-negative integer, got {value}")
    if value > maximum:
        raise InputError(f"{name} = {value} is absurdly large (at most {maximum})")
    return value


def parse_int_list(text: str, name: str) -> list[int]:
    """Comma-separated non-negative integers, e.g. ``"0,2,3,7"``."""
    parts = [p.strip() for p in str(text).split(",")]
    if not parts or any(p == "" for p in parts):
        raise InputError(f"{name} must be a comma-separated list of integers, got {text!r}")
    return [parse_nonnegative_int(p, name) for p in parts]


def parse_rational_arg(text: str, name: str) -> Fraction:
    """One exact number from the command line (``"1/10"``, ``"0.1"``, ``"2"``)."""
    return parse_rational(text, f"{name}")


def parse_rational_pair(text: str, name: str) -> tuple[Fraction, Fraction]:
    """``"PI,NU"`` as two exact numbers (e.g. ``--duration 2,1/10``)."""
    parts = str(text).split(",")
    if len(parts) != 2:
        raise InputError(f"{name} expects two numbers 'PI,NU', got {text!r}")
    return parse_rational(parts[0], name), parse_rational(parts[1], name)


def print_json(data: Any) -> None:
    """JSON on stdout, one document, sorted keys off (the documented order is kept)."""
    sys.stdout.write(json.dumps(data, indent=2) + "\n")


def add_budget_arguments(parser) -> None:
    """``--max-states N``, ``--timeout SECONDS`` and ``--progress`` (exit 3 when a budget runs out)."""
    parser.add_argument("--max-states", metavar="N", help="stop with exit 3 after N states")
    parser.add_argument("--timeout", metavar="SECONDS", help="stop with exit 3 after SECONDS")
    parser.add_argument("--progress", action="store_true",
                        help="show a progress bar on stderr (default: only when stderr is a terminal)")


def parse_timeout(text: str | None, name: str = "argument --timeout") -> float | None:
    """``None`` or a positive exact number of seconds (``"2"``, ``"0.5"``, ``"1/4"``)."""
    if text is None:
        return None
    from verify.budget import MAX_TIMEOUT

    t = parse_rational(text, name)
    if t <= 0 or t > MAX_TIMEOUT:
        raise InputError(f"{name} must be a number of seconds in (0, {MAX_TIMEOUT:.0f}], got {text!r}")
    return float(t)


def parse_budgets(args) -> tuple[int | None, float | None]:
    """``(max_states, timeout)`` from :func:`add_budget_arguments`'s flags."""
    max_states = None if args.max_states is None else parse_nonnegative_int(
        args.max_states, "argument --max-states", maximum=10**9)
    return max_states, parse_timeout(args.timeout)
