"""Helpers shared by the CLI commands: argument parsing, JSON output, safe writes.

Layer: top of ``verify`` (used by :mod:`verify.commands` and the commands that
other packages register).
"""

from __future__ import annotations

import json
import os
import sys
import tempfile
from fractions import Fraction
from pathlib import Path
from typing import Any

from verify.errors import InputError
from verify.numbers import parse_rational

__all__ = [
    "add_system_argument",
    "add_json_argument",
    "parse_int_list",
    "parse_rational_arg",
    "parse_rational_pair",
    "parse_nonnegative_int",
    "print_json",
    "write_atomic",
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


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write a file completely or not at all (temporary file, then rename)."""
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise InputError(f"cannot write {path}: directory {directory} does not exist")
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as handle:
            handle.write(data)
        # mkstemp creates 0600; give the file the permissions a plain open() would
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
