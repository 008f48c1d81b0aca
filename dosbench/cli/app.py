"""The ``dosbench`` command line.

Layer: :mod:`dosbench`, the top (may import :mod:`properties`, :mod:`model` and
:mod:`verify`).  Each subcommand lives in its own module under :mod:`dosbench.cli.commands`
(or elsewhere) and is imported only when it is run, so ``dosbench decide`` never pays for
python-control or matplotlib.

A command module defines ``add_arguments(parser)`` and ``run(args) -> int``.

Exit codes (all commands): 0 = holds / observable, 1 = does not hold / not
observable, 2 = bad input (one line on stderr, no traceback), 3 = budget exhausted
(``--timeout``, the state budget, or the process ran out of memory), 4 = internal error:
an exception nobody raised on purpose (a bug), one line on stderr naming it; set
``DOSBENCH_TRACEBACK=1`` to see the traceback.  An unexpected exception never exits 1, the
code of a verdict.
"""

from __future__ import annotations

import argparse
import importlib
import os
import re
import time
import sys
from typing import Sequence

from verify.runtime.errors import EXIT_INTERNAL_ERROR, DosbenchError
from verify.runtime.io import json_text

__all__ = ["main", "console_main", "COMMANDS", "build_parser", "StdoutError", "internal_error"]

# name -> (module, one-line help).  Keep the order: it is the order of --help.
COMMANDS: dict[str, tuple[str, str]] = {
    "systems": ("dosbench.cli.commands.systems", "list the embedded example systems"),
    "obsv": ("dosbench.cli.commands.obsv",
             "exact rank of the generalized observability matrix O({s_m}) (eq:Obs_matrix_DoS); "
             "generic rank and exceptional parameter values of a family"),
    "decide": ("dosbench.cli.commands.decide",
               "exact verdict under at most varpi consecutive losses, with a certificate (assump:consecutiveDOS)"),
    "certify": ("dosbench.cli.commands.certify",
                "re-check a 'dosbench decide --json' or 'dosbench jsr --json' document independently of the search"),
    "structure": ("dosbench.cli.commands.structure",
                  "eigenvalue root-of-unity classes, assump:diagonal, thm:prime / lem:one_cycle bounds"),
    "vandermonde": ("dosbench.cli.commands.vandermonde",
                    "exact rank of a generalized Vandermonde matrix at roots of unity (thm:evans)"),
    "thresholds": ("dosbench.cli.commands.thresholds",
                   "sufficient conditions on N, DoS duration/frequency (thm:state_conv, coro:simle_case, ...)"),
    "reproduce": ("dosbench.cli.commands.reproduce",
                  "rerun the paper's Section V example: table, figures, report.html/json"),
    "simulate": ("dosbench.cli.commands.simulate",
                 "simulate the quantized closed loop under DoS attackers (zoom-out, then zoom-in), with plots"),
    "worst-time": ("dosbench.cli.commands.worst_time",
                   "exact worst-case detection time under a DoS automaton or averaged model (T_1)"),
    "consecutive": ("dosbench.cli.commands.consecutive",
                    "exact worst time to eta consecutive data vs thm:DoS_frequency_duration / thm:DoS_duration"),
    "check": ("dosbench.cli.commands.check",
              "check a spec's claims about a design (CI gate): table, --json, --junit"),
    "design": ("dosbench.cli.commands.design",
               "design R (and L) that tolerate the most DoS, with certified bounds (sec:Choice_of_R)"),
    "map": ("dosbench.cli.commands.map",
            "conservatism map over N and nu_f: sufficient bounds vs the closed loop vs the data-rate limit (Dask)"),
    "jsr": ("dosbench.cli.commands.jsr",
            "certified interval on the (constrained) joint spectral radius of a switched linear system"),
    "stability": ("dosbench.cli.commands.stability",
                  "certified stability of the loop without quantization under DoS (its CJSR), and its frontier"),
}

_DESCRIPTION = """\
dosbench: exact verification bench for networked control under DoS attacks and
output quantization (Wakaiki, Cetinkaya, Ishii). SYSTEM arguments accept a path
to a .toml/.json system file or the name of an embedded system (see
'dosbench systems').

exit codes: 0 holds/observable, 1 does not hold/not observable, 2 bad input,
3 budget exhausted, 4 internal error (a bug; DOSBENCH_TRACEBACK=1 shows it).
'dosbench COMMAND --help' describes a command; the dosbench documentation site has
a page for each (Reference > Command line)."""


class _Parser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line on stderr and exit code 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        raise SystemExit(2)


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("dosbench")
    except Exception:  # not installed (running from a checkout)
        from verify import __version__

        return __version__


def _selected(argv: Sequence[str]) -> str | None:
    for arg in argv:
        if arg in COMMANDS:
            return arg
        if not arg.startswith("-"):
            return None
    return None


def build_parser(command: str | None = None) -> argparse.ArgumentParser:
    """The full parser; only ``command``'s module is imported to add its arguments."""
    parser = _Parser(prog="dosbench", description=_DESCRIPTION,
                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"dosbench {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for name, (module_name, help_text) in COMMANDS.items():
        if name == command:
            module = importlib.import_module(module_name)
            # the module docstring is the --help text; a reStructuredText literal-block marker
            # ("...::" ending a line, for the documentation) reads as one colon on a terminal
            description = re.sub(r"::$", ":", (module.__doc__ or help_text).strip(), flags=re.M)
            from dosbench.cli.documentation import epilog

            p = sub.add_parser(name, help=help_text, description=description, epilog=epilog(name),
                               formatter_class=argparse.RawDescriptionHelpFormatter)
            module.add_arguments(p)
            p.set_defaults(_run=module.run)
        else:
            sub.add_parser(name, help=help_text)
    return parser


class StdoutError(DosbenchError):
    """Standard output cannot be written (``> /dev/full``, a closed terminal): exit 2."""


class _GuardedStdout:
    """``sys.stdout`` during a command: a failed write becomes :class:`StdoutError`.

    Only writes to standard output are translated; an ``OSError`` anywhere else is still a
    bug (or a condition its own code reports) and keeps its traceback.  A broken pipe
    (``dosbench systems | head -1``) stays a :class:`BrokenPipeError`: quiet, by convention.
    """

    def __init__(self, stream):
        self._stream = stream

    def write(self, text: str) -> int:
        try:
            return self._stream.write(text)
        except BrokenPipeError:
            raise
        except OSError as exc:
            raise StdoutError(f"cannot write to standard output ({exc.strerror or exc})") from None

    def flush(self) -> None:
        try:
            self._stream.flush()
        except BrokenPipeError:
            raise
        except OSError as exc:
            raise StdoutError(f"cannot write to standard output ({exc.strerror or exc})") from None

    def __getattr__(self, name: str):
        return getattr(self._stream, name)


def _silence_stdout() -> None:
    """Point file descriptor 1 at /dev/null so that Python's final flush cannot fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.__stdout__.fileno() if sys.__stdout__ else 1)
        os.close(devnull)
    except (OSError, ValueError):   # no real file descriptor (tests capture stdout)
        pass


#: Commands never run in a watched child: ``map`` starts Dask worker processes of its own
#: and keeps every finished point, so its checkpoints between points are the limit.
_UNWATCHED = frozenset({"map"})


def _hard_timeout(args) -> float | None:
    """The command's ``--timeout`` in seconds, if it has a valid one (else None)."""
    from dosbench.cli.commands._common import parse_timeout

    if args.command in _UNWATCHED:
        return None
    try:
        return parse_timeout(getattr(args, "timeout", None))
    except DosbenchError:          # the command itself reports the bad value
        return None


def _command_deadline(timeout: float, age: float):
    """The ``--timeout`` deadline of the whole command, counted from ``age`` seconds ago.

    The console script passes the age of its process (:func:`verify.runtime.watchdog.process_age`),
    so the start-up and the imports before the command's own code count against the limit
    too: ``--timeout 0.5`` is half a second of wall time for the whole command.  The
    command's own :func:`verify.runtime.budget.time_limit` nests inside it and keeps this
    earlier end, with its own message and statistics.
    """
    from verify.runtime.budget import Deadline

    started = time.monotonic() - age
    return Deadline(timeout, started + timeout, "", None, started)


def _run_limited(args, deadline) -> int:
    from verify.runtime.budget import time_limit

    with time_limit(until=deadline):
        return _run_command(args)


def _run_watched(args, timeout: float, deadline=None) -> int:
    """Run the command in a watched child (:mod:`verify.runtime.watchdog`); report a kill as exit 3."""
    import dataclasses

    from verify.runtime.watchdog import grace_seconds, killed_document, run_watched

    deadline = deadline or _command_deadline(timeout, 0.0)
    before = time.monotonic() - deadline.started        # spent before the fork
    try:
        result = run_watched(lambda: _run_limited(args, deadline),
                             max(0.0, deadline.end - time.monotonic()) + grace_seconds(timeout))
    except OSError:                 # no fork possible (process limit, no memory): in-process
        return _run_limited(args, deadline)
    if not result.killed:
        return result.code
    result = dataclasses.replace(result, seconds=result.seconds + before)
    message, stats = killed_document(result, timeout, args.command)
    if "lower_bound" in stats:                       # worst-time relayed its certified bound
        from dosbench.cli.commands.worst_time import lower_bound_text

        message += lower_bound_text(stats)
    from verify.runtime.progress import progress_enabled

    if progress_enabled(getattr(args, "progress", False)):
        sys.stderr.write("\n")               # end the killed child's progress line
    sys.stderr.write(f"dosbench {args.command}: error: {message}\n")
    if getattr(args, "json", False):
        try:
            doc = {"error": message, "budget_exhausted": True, **stats}
            sys.stdout.write(json_text(doc, indent=None, default=str) + "\n")
            sys.stdout.flush()
        except OSError:
            _silence_stdout()
    return 3


def console_main() -> int:
    """Entry point of the ``dosbench`` console script: :func:`main` with the hard time limit.

    A command with a time limit (``--timeout``, or its default) runs in a forked child
    process that the parent kills when one uninterruptible computation overruns the
    limit (:mod:`verify.runtime.watchdog`); set ``DOSBENCH_NO_FORK=1`` to run in-process.
    An exception that escapes even :func:`main` (while the parser is built) is exit
    :data:`~verify.runtime.errors.EXIT_INTERNAL_ERROR`, never 1.
    """
    try:
        from verify.runtime.watchdog import process_age

        return main(watch=True, startup=process_age())
    except (SystemExit, KeyboardInterrupt):
        raise
    except BaseException as exc:          # noqa: BLE001 - a bug: its own exit code
        return internal_error(_selected(sys.argv[1:]), exc)


def internal_error(command: str | None, exc: BaseException) -> int:
    """Report an exception that no code raised on purpose: one line, exit code 4.

    Exit 1 means "does not hold", so a crash must not end with it (Python's default);
    :class:`MemoryError` is a limit (exit 3, as the memory budget).  The traceback is
    printed too when ``DOSBENCH_TRACEBACK`` is ``1``, ``true`` or ``yes``.
    """
    where = f"dosbench {command}" if command else "dosbench"
    if isinstance(exc, MemoryError):
        _write_stderr(f"{where}: error: out of memory (the process could not allocate more)\n")
        return 3
    if os.environ.get("DOSBENCH_TRACEBACK", "").strip().lower() in ("1", "true", "yes"):
        import traceback

        _write_stderr("".join(traceback.format_exception(exc)))
    text = " ".join(str(exc).split())
    text = text if len(text) <= 200 else text[:197] + "..."
    _write_stderr(f"{where}: internal error (a bug in dosbench; DOSBENCH_TRACEBACK=1 shows the "
                  f"traceback): {type(exc).__name__}" + (f": {text}" if text else "") + "\n")
    return EXIT_INTERNAL_ERROR


def _write_stderr(text: str) -> None:
    """Write to standard error if there is one (it may be closed as well)."""
    try:
        if sys.stderr is not None:
            sys.stderr.write(text)
            sys.stderr.flush()
    except (OSError, ValueError):
        pass


def main(argv: Sequence[str] | None = None, *, watch: bool = False, startup: float = 0.0) -> int:
    """Run ``dosbench`` with ``argv`` (default ``sys.argv[1:]``); returns the exit code.

    ``watch=True`` (the console script, :func:`console_main`) runs a command that has a
    time limit in a watched child process (:mod:`verify.runtime.watchdog`); library and test
    calls run in-process.  ``startup``: seconds already spent before this call (the console
    script's process age), counted against ``--timeout``.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    if sys.stderr is None:          # started with standard error closed (2>&-): messages go nowhere,
        sys.stderr = open(os.devnull, "w", encoding="utf-8")     # but the exit code stays right
    parser = build_parser(_selected(argv))
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    if _stdout_closed():
        _write_stderr(f"dosbench {args.command}: error: cannot write to standard output (it is closed)\n")
        return 2
    timeout = _hard_timeout(args)
    if timeout is None:
        return _run_command(args)
    from verify.runtime.watchdog import fork_available

    deadline = _command_deadline(timeout, startup)
    if watch and fork_available():
        return _run_watched(args, timeout, deadline)
    return _run_limited(args, deadline)


def _stdout_closed() -> bool:
    """True when there is no standard output to write to (``dosbench ... >&-``).

    Python then sets ``sys.stdout`` to None; a stream whose descriptor was closed behind it
    counts too.  Checked before any work, so nothing is written anywhere.
    """
    stream = sys.stdout
    if stream is None:
        return True
    try:
        fd = stream.fileno()
    except (AttributeError, OSError, ValueError):   # a captured or in-memory stream: usable
        return False
    try:
        os.fstat(fd)
    except OSError:
        return True
    return False


def _run_command(args) -> int:
    """Run the parsed command in this process: exit codes, one-line errors, guarded stdout.

    The output file arguments are checked first, the same way for every command
    (:func:`dosbench.cli.commands._options.check_file_arguments`).
    """
    real_stdout = sys.stdout
    sys.stdout = _GuardedStdout(real_stdout)
    try:
        try:
            from dosbench.cli.commands._options import check_file_arguments

            check_file_arguments(args)
            code = int(args._run(args))
            sys.stdout.flush()
            return code
        except DosbenchError as exc:
            message = str(exc).replace("\n", " ")
            sys.stderr.write(f"dosbench {args.command}: error: {message}\n")
            stats = getattr(exc, "stats", None)
            if stats and getattr(args, "json", False):
                doc = {"error": message, "budget_exhausted": True, **stats}
                sys.stdout.write(json_text(doc, indent=None, default=str) + "\n")
                sys.stdout.flush()
            return exc.exit_code
    except StdoutError as exc:
        sys.stderr.write(f"dosbench {args.command}: error: {exc}\n")
        if real_stdout is sys.__stdout__:
            _silence_stdout()
        return exc.exit_code
    except KeyboardInterrupt:
        sys.stderr.write(f"dosbench {args.command}: interrupted\n")
        return 130
    except BrokenPipeError:
        if real_stdout is sys.__stdout__:
            _silence_stdout()
        return 0
    except Exception as exc:           # noqa: BLE001 - a bug (or MemoryError): never exit 1
        code = internal_error(args.command, exc)
        if code == 3 and getattr(args, "json", False):      # out of memory: a limit, as documented
            try:
                real_stdout.write(json_text({"error": "out of memory", "budget_exhausted": True},
                                            indent=None) + "\n")
                real_stdout.flush()
            except (OSError, ValueError, AttributeError):
                pass
        return code
    finally:
        sys.stdout = real_stdout


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(console_main())
