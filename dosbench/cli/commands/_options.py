"""The options several commands share, defined once: flag, metavar, help, reader.

Layer: :mod:`dosbench`, the top (command helpers).  ``--R``, ``--L``, ``--Pi-d``, ``--Pi-f``,
``--nu-d``, ``--nu-f``, ``--seed``, ``--timeout``, ``--json`` and ``-o/--output`` have one
meaning in every command that has them: the help text starts with the same sentence and the
metavar is the same (a test checks every command of :data:`dosbench.cli.app.COMMANDS`); a
command adds what is its own (a default, what it does with the value) after a ``;``.

====================  =======================================================================
option                meaning
====================  =======================================================================
``--R CHOICE|FILE``   the coder's transform R: a choice name or an R/design file
                      (``design``: where the search starts, beside the paper's R)
``--L FILE``          the observer gain L from a file
``--Pi-d``, ``--Pi-f`` the constants of the DoS duration / frequency bounds
``--nu-d``, ``--nu-f`` the DoS duration / frequency bounds (``map --nu-f``: a grid of them)
``--seed S``          the seed of what the command draws at random
``--timeout SECONDS`` one limit on the command's work (exit 3)
``--json``            the result as JSON on stdout
``-o/--output FILE``  write the command's document or file to FILE
====================  =======================================================================

Numbers are read exactly and refused (exit 2, one line) when they have no float64
(:func:`dosbench.cli.commands._common.parse_real_arg`).

Examples
--------
>>> import argparse
>>> p = argparse.ArgumentParser()
>>> add_nu_d(p, note="objectives N and nu_f")
>>> p.parse_args(["--nu-d", "1/10"]).nu_d, SHARED["--nu-d"].help
('1/10', 'DoS duration bound nu_d (assump:duration), an exact number in [0, 1]')
>>> read(SHARED["--nu-d"], "1/10")
Fraction(1, 10)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

from dosbench.cli.commands._common import (JSON_HELP, TIMEOUT_HELP, add_json_argument, add_timeout_argument,
                                         parse_nonnegative_int, parse_real_arg)

__all__ = ["SharedOption", "SHARED", "read", "add_R", "add_L", "add_Pi_d", "add_Pi_f", "add_nu_d",
           "add_nu_f", "add_seed", "add_output", "add_timeout", "add_json", "R_CHOICES_HELP",
           "INPUT_FILES", "OUTPUT_FILES", "check_file_arguments", "read_tol"]


@dataclass(frozen=True)
class SharedOption:
    """One shared option: its flags, ``dest``, metavar, help sentence and reader."""

    flags: tuple[str, ...]
    dest: str
    metavar: str | None
    help: str
    reader: Callable[[str, str], Any] | None = None

    @property
    def name(self) -> str:
        """The long flag (``--nu-d``), as error messages name it."""
        return next(f for f in self.flags if f.startswith("--"))


R_CHOICES_HELP = ("eig-ALC | eig-A | eig-Acl | jordan-ALC | jordan-A | jordan-Acl | FILE (.toml/.json "
                  "with key R, optional R_imag; a design file brings its [design] K and L)")


def _seed(text: str, name: str, maximum: int = 2**64 - 1) -> int:
    return parse_nonnegative_int(text, name, maximum=maximum)


def _bound_reader(kind: str, part: int) -> Callable[[str, str], Any]:
    """The reader of ``Pi`` (``part = 0``) or ``nu`` (``part = 1``) of a DoS bound: a float64
    (:func:`~dosbench.cli.commands._common.parse_real_arg`) in the range of the one check,
    :func:`verify.dos.parameters.check_bound` (its message)."""
    def read_part(text: str, name: str) -> Any:
        from verify.dos.parameters import check_bound

        value = parse_real_arg(text, name)
        pair = (value, 0) if part == 0 else (0, value)
        return check_bound(kind, *pair, name)[part]
    return read_part


#: The shared options by flag (the long one; ``-o`` is ``--output``).
SHARED: dict[str, SharedOption] = {o.name: o for o in (
    SharedOption(("--R",), "R", "CHOICE|FILE", "the coder's transform R: " + R_CHOICES_HELP),
    SharedOption(("--L",), "L_file", "FILE",
                 "observer gain L from FILE (a design file's [design].L or a file with key L); "
                 "must agree with the L of a design file given to --R"),
    SharedOption(("--Pi-d",), "Pi_d", "PI_D", "Pi_d of the DoS duration bound (assump:duration), "
                 "an exact number in [0, 1000000]", _bound_reader("duration", 0)),
    SharedOption(("--Pi-f",), "Pi_f", "PI_F", "Pi_f of the DoS frequency bound (assump:freq), "
                 "an exact number in [0, 1000000]", _bound_reader("frequency", 0)),
    SharedOption(("--nu-d",), "nu_d", "NU_D", "DoS duration bound nu_d (assump:duration), an exact "
                 "number in [0, 1]", _bound_reader("duration", 1)),
    SharedOption(("--nu-f",), "nu_f", "NU_F", "DoS frequency bound nu_f (assump:freq), an exact "
                 "number in [0, 0.5]", _bound_reader("frequency", 1)),
    SharedOption(("--seed",), "seed", "S", "seed of the random draws (integer >= 0)", _seed),
    SharedOption(("-o", "--output"), "output", "FILE", "write the result to FILE (written atomically)"),
    SharedOption(("--timeout",), "timeout", "SECONDS", TIMEOUT_HELP),
    SharedOption(("--json",), "json", None, JSON_HELP),
)}


def read(option: SharedOption, text: str | None, **limits: Any) -> Any:
    """The value of ``option`` given as ``text`` (None stays None), read by its reader."""
    if text is None or option.reader is None:
        return text
    return option.reader(text, f"argument {option.name}", **limits)


def _add(parser, flag: str, note: str = "", **kwargs: Any):
    o = SHARED[flag]
    text = o.help + (f"; {note}" if note else "")
    action = parser.add_argument(*o.flags, dest=o.dest, metavar=o.metavar, help=text, **kwargs)
    action.shared = flag
    return action


def add_R(parser, note: str = "") -> None:
    """``--R CHOICE|FILE``: the coder's transform R."""
    _add(parser, "--R", note, default=None)


def add_L(parser, note: str = "") -> None:
    """``--L FILE``: the observer gain L."""
    _add(parser, "--L", note, default=None)


def add_Pi_d(parser, default: str | None = None, note: str = "") -> None:
    """``--Pi-d PI_D``."""
    _add(parser, "--Pi-d", note, default=default)


def add_Pi_f(parser, default: str | None = None, note: str = "") -> None:
    """``--Pi-f PI_F``."""
    _add(parser, "--Pi-f", note, default=default)


def add_nu_d(parser, note: str = "") -> None:
    """``--nu-d NU_D``."""
    _add(parser, "--nu-d", note, default=None)


def add_nu_f(parser, note: str = "", default: str | None = None) -> None:
    """``--nu-f NU_F``."""
    _add(parser, "--nu-f", note, default=default)


def add_seed(parser, note: str = "", default: str = "0") -> None:
    """``--seed S``."""
    _add(parser, "--seed", note, default=default)


def add_output(parser, note: str = "") -> None:
    """``-o/--output FILE``."""
    _add(parser, "--output", note, default=None)


def add_timeout(parser, default: float | None, note: str = "") -> None:
    """``--timeout SECONDS`` (:func:`dosbench.cli.commands._common.add_timeout_argument`)."""
    add_timeout_argument(parser, default=default, note=note)


def read_tol(text: str, name: str = "argument --tol"):
    """``--tol`` of ``jsr`` and ``stability``: a target relative width, exactly, in ``(0, 1)``."""
    from verify.exact.numbers import check_tolerance

    return check_tolerance(text, name, target_width=True)


def add_json(parser) -> None:
    """``--json``."""
    add_json_argument(parser)


#: The arguments (by ``dest``) that name a file a command reads, and what it is (for messages).
INPUT_FILES: dict[str, str] = {"system": "system file", "document": "document", "spec": "spec file",
                               "automaton": "DoS automaton file", "R": "--R file", "L_file": "--L file",
                               "designed": "--designed file", "file": "switched-system file"}
#: The arguments (by ``dest``) that name a file a command writes.
OUTPUT_FILES: dict[str, str] = {"output": "output file", "junit": "--junit file", "csv": "--csv file",
                                "plot": "--plot file", "graph": "--graph file"}


def _paths(value: Any) -> list[str]:
    values = value if isinstance(value, (list, tuple)) else [value]
    out = []
    for v in values:
        if isinstance(v, str):
            out.append(v)
            if "=" in v:                   # map --designed SCHEME=FILE
                out.append(v.split("=", 1)[1])
    return out


def check_file_arguments(args) -> None:
    """Every output file argument of the parsed ``args`` checked before any work, once for all commands.

    :func:`verify.runtime.io.check_outputs` on the arguments of :data:`OUTPUT_FILES` against
    those of :data:`INPUT_FILES`: ``-o ''`` is refused, ``-o`` (or ``--csv``, ``--plot``,
    ``--graph``, ``--junit``) naming a file the same command reads (the system file, the
    document, an automaton, even through a symbolic or hard link) is bad input, exit 2, and
    nothing is written.

    >>> import argparse
    >>> check_file_arguments(argparse.Namespace(system="circulant4", output=""))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: the output file path is empty
    """
    from verify.runtime.io import check_outputs

    outputs = [(getattr(args, dest), what) for dest, what in OUTPUT_FILES.items()
               if getattr(args, dest, None) is not None]
    if not outputs:
        return
    inputs = [(path, what) for dest, what in INPUT_FILES.items()
              for path in _paths(getattr(args, dest, None))]
    check_outputs(outputs, inputs)
