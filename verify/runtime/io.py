"""Reading user files and writing output files: the one place for both.

Layer: bottom of ``verify`` (imports :mod:`verify.runtime.errors` and :mod:`verify.exact.numbers`).
Every command, and the ``model`` / ``properties`` packages, read user text files with
:func:`read_text_file`, parse JSON and TOML documents with :func:`parse_json` /
:func:`parse_toml` and write results with :func:`write_atomic` after checking the target
with :func:`check_output_path` *before* any work, so that a directory, a device, a missing
file, a binary file or a hostile document is reported the same way everywhere (one line
naming the file) and an output file is written completely or not at all.

The strict document readers
---------------------------
Both readers return plain ``dict`` / ``list`` / ``str`` / ``int`` / ``bool`` values, except
that a number literal with a fraction or an exponent becomes a :class:`decimal.Decimal`
holding exactly the digits written (``-1.00000000000000000001`` and ``1e-400`` stay what
they say; a binary float would make them ``-1`` and ``0``).  :func:`verify.exact.numbers.parse_rational`
reads a ``Decimal`` exactly, and a schema can tell ``4.0`` (a ``Decimal``) from ``4``.
They reject, each with one message naming the source:

* syntax errors (with line and column);
* duplicate keys in a JSON object (TOML rejects them itself; JSON's default keeps the last);
* ``NaN``, ``Infinity`` and ``-Infinity`` in JSON;
* integers with more than :data:`MAX_DIGITS` digits (Python's ``int()``
  would raise a bare ``ValueError``);
* nesting deeper than :data:`MAX_DEPTH` containers (a ``RecursionError`` of the parser is
  caught here and reported the same way);
* strings with lone surrogates (``"\\ud800"``), which cannot be printed;
* texts too large for memory (``MemoryError`` of the parser).

Examples
--------
>>> import os, tempfile
>>> from verify.runtime.io import read_text_file, write_atomic, parse_json
>>> folder = tempfile.mkdtemp()
>>> path = os.path.join(folder, "out.txt")
>>> write_atomic(path, "hello\\n")
>>> read_text_file(path)
'hello\\n'
>>> read_text_file(os.path.join(folder, "missing.toml"), "system file")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
verify.runtime.errors.SystemFileError: .../missing.toml: cannot read system file: no such file
>>> read_text_file(folder, "system file")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
verify.runtime.errors.SystemFileError: ...: is a directory, not a system file
>>> parse_json('{"a": [1, -1.00000000000000000001, 1e-400]}', "doc.json")
{'a': [1, Decimal('-1.00000000000000000001'), Decimal('1E-400')]}
>>> parse_json('{"n": 1, "n": 2}', "doc.json")
Traceback (most recent call last):
...
verify.runtime.errors.DocumentError: doc.json: duplicate key 'n' in a JSON object
"""

from __future__ import annotations

import json
import math
import os
import re
import stat
import sys
import tempfile
import tomllib
from decimal import Decimal
from pathlib import Path
from typing import Any

from verify.runtime.errors import DocumentError, InputError, SystemFileError

__all__ = [
    "toml_text",
    "json_text",
    "MAX_DEPTH",
    "MAX_FILE_BYTES",
    "MAX_DIGITS",
    "read_text_file",
    "check_regular_file",
    "path_exists",
    "is_regular_file",
    "parse_json",
    "parse_toml",
    "check_output_path",
    "check_output_paths",
    "check_outputs",
    "check_output_directory",
    "write_atomic",
    "write_all",
    "write_directory",
]

#: Deepest nesting of arrays / objects / tables accepted in a document (a decide document
#: needs 3, a system file 4).
MAX_DEPTH = 64
#: Largest file read as a document (bigger files are refused before reading them).
MAX_FILE_BYTES = 64 * 2**20
#: Largest number of decimal digits of a numerator or denominator read from input (the
#: limit of Python's ``int(str)``, ``sys.get_int_max_str_digits()``'s default); the number
#: parser (:mod:`verify.exact.numbers`) and the document readers here share it.
MAX_DIGITS = 4300

_KINDS = ((stat.S_ISCHR, "character device"), (stat.S_ISBLK, "block device"),
          (stat.S_ISSOCK, "socket"), (stat.S_ISDIR, "directory"), (stat.S_ISFIFO, "named pipe (FIFO)"))


_PLAIN = frozenset({str, int, bool, type(None)})
#: Lists of at least this many strings are written by one join (:func:`json_text`).
_JOINED_LIST = 64


def _finite(value: Any, runs: list | None = None, level: int = 0) -> Any:
    """``value`` with non-finite floats as None; with ``runs``, long lists of strings are
    replaced by placeholder texts and recorded in ``runs`` as ``(list, indent level)``."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _finite(v, runs, level + 1) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        kinds = set(map(type, value))
        if kinds <= _PLAIN:
            if runs is not None and kinds == {str} and len(value) >= _JOINED_LIST:
                runs.append((value, level))
                return f"\x00{len(runs) - 1}\x00"
            return list(value)
        return [_finite(v, runs, level + 1) for v in value]
    return value


def _indented_json(data: Any, indent: int | str, default: Any) -> str:
    """``json.dumps(data, indent=indent)``, the same text, with long lists of strings joined.

    The standard library writes an indented document with its pure-Python encoder, one
    call per item (a 1024 x 1024 matrix of strings: about a second).  Those lists are
    replaced by placeholders, the rest is written by :func:`json.dumps`, and each
    placeholder becomes its list as ``json.dumps`` would write it at that depth (one item a
    line, ``,`` between).  A placeholder that does not occur exactly once in the text (a
    string of the document that looks like one) falls back to the plain writer.
    """
    runs: list = []
    shape = _finite(data, runs)
    text = json.dumps(shape, indent=indent, allow_nan=False, default=default)
    if not runs:
        return text
    unit = " " * indent if isinstance(indent, int) else indent
    encode = json.encoder.encode_basestring_ascii
    pieces = re.split(r'"\\u0000(\d+)\\u0000"', text)
    order = [int(k) for k in pieces[1::2]]
    if sorted(order) != list(range(len(runs))):
        return json.dumps(_finite(data), indent=indent, allow_nan=False, default=default)
    for slot, k in enumerate(order, start=0):
        items, level = runs[k]
        inner = "\n" + unit * (level + 1)
        pieces[2 * slot + 1] = ("[" + inner + ("," + inner).join(map(encode, items))
                                + "\n" + unit * level + "]")
    return "".join(pieces)


def json_text(data: Any, indent: int | None = 2, default: Any = None) -> str:
    """``data`` as standard JSON text (RFC 8259): the one JSON writer of the bench.

    A float that is not finite (NaN, ±inf: a slope or a bound that does not exist) is written
    as ``null``, since JSON has no such numbers (``json.dumps`` would write ``NaN``, which
    strict readers, our own :func:`parse_json` among them, refuse).  Integers longer than
    Python's 4300-digit conversion limit are written in full: that limit protects the
    *parsing* of untrusted text, so it is lifted here, for the output only.  The key order
    is kept (the documented order).  ``default`` is :func:`json.dumps`'s (``str`` writes any
    other object, e.g. a ``Fraction``, as its text).

    Examples
    --------
    >>> json_text({"slope": float("nan"), "bound": float("inf"), "n": 3}, indent=None)
    '{"slope": null, "bound": null, "n": 3}'
    >>> len(json_text(10 ** 5000))
    5001
    """
    limit = sys.get_int_max_str_digits()
    sys.set_int_max_str_digits(0)
    try:
        if indent is None:
            return json.dumps(_finite(data), indent=None, allow_nan=False, default=default)
        return _indented_json(data, indent, default)
    finally:
        sys.set_int_max_str_digits(limit)


def _kind(mode: int) -> str:
    for test, name in _KINDS:
        if test(mode):
            return name
    return "special file"


def path_exists(path: str | Path) -> bool:
    """Whether ``path`` names something on disk; never raises.

    A name the system cannot even look up (longer than ``NAME_MAX``, ``ENAMETOOLONG``; an
    embedded NUL byte; a loop of links) names nothing: callers that accept "a file or a
    name" (an embedded system, an R choice, a spec) then treat it as a name.

    >>> path_exists("x" * 300), path_exists("a" + chr(0) + "b"), path_exists(".")
    (False, False, True)
    """
    try:
        os.stat(path)
    except (OSError, ValueError):
        return False
    return True


def is_regular_file(path: str | Path) -> bool:
    """Whether ``path`` is a regular file (links followed); never raises (see :func:`path_exists`).

    >>> is_regular_file("x" * 300 + ".toml"), is_regular_file("/dev/null")
    (False, False)
    """
    try:
        return stat.S_ISREG(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def check_regular_file(path: str | Path, what: str = "file") -> os.stat_result:
    """The ``stat`` of ``path`` if it is a regular file; else :class:`SystemFileError` naming it.

    The one check, made *before* a file is opened, of every reader (:func:`read_text_file`):
    a named pipe would block the reader until some writer appears (forever), a device may
    act when it is opened (a tape rewinds), a directory is not text.  A missing file, a name
    too long for the file system (``ENAMETOOLONG``) and an unreadable folder are one line
    each.

    >>> check_regular_file("/dev/null", "system file")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.SystemFileError: /dev/null: is a character device, not a system file
    """
    try:
        info = os.stat(path)
    except FileNotFoundError:
        raise SystemFileError(f"{_shown_path(path)}: cannot read {what}: no such file") from None
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise SystemFileError(f"{_shown_path(path)}: cannot read {what} ({reason})") from None
    if not stat.S_ISREG(info.st_mode):
        kind = _kind(info.st_mode)
        article = "an" if kind[0] in "aeiou" else "a"
        raise SystemFileError(f"{_shown_path(path)}: is {article} {kind}, not a {what}")
    return info


def _shown_path(path: str | Path, limit: int = 120) -> str:
    """A path for a one-line message: control characters escaped, a long one shortened."""
    text = str(path)
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in text):
        text = repr(text)[1:-1]
    return text if len(text) <= limit else f"{text[:limit - 30]}...{text[-25:]} ({len(str(path))} characters)"


def read_text_file(path: str | Path, what: str = "file") -> str:
    """Read a UTF-8 text file; anything else raises :class:`SystemFileError` naming it.

    Only regular files are read (:func:`check_regular_file`, before the file is opened): a
    directory, a device (``/dev/null``, ``/dev/zero``), a named pipe (a FIFO, ``<(...)``),
    a socket, a missing, unreadable, binary or too large file (more than
    :data:`MAX_FILE_BYTES`) is refused with a message saying what it is.  The file is then
    opened without blocking and checked again on the open descriptor, so a path swapped for
    a pipe in between cannot block the reader either.

    Parameters
    ----------
    path : str or Path
    what : str
        What the file should be, for the message (``"system file (.toml or .json)"``).

    Raises
    ------
    SystemFileError
    """
    info = check_regular_file(path, what)
    shown = _shown_path(path)
    if info.st_size > MAX_FILE_BYTES:
        raise SystemFileError(f"{shown}: is too large for a {what} ({info.st_size} bytes, "
                              f"at most {MAX_FILE_BYTES})")
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    except (OSError, ValueError) as exc:
        raise SystemFileError(f"{shown}: cannot read {what} ({getattr(exc, 'strerror', None) or exc})") from None
    try:
        opened = os.fstat(fd)
        if not stat.S_ISREG(opened.st_mode):
            raise SystemFileError(f"{shown}: is a {_kind(opened.st_mode)}, not a {what}")
        with os.fdopen(fd, "rb", closefd=False) as handle:
            data = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise SystemFileError(f"{shown}: cannot read {what} ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    if len(data) > MAX_FILE_BYTES:
        raise SystemFileError(f"{shown}: is too large for a {what} (more than {MAX_FILE_BYTES} bytes)")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise SystemFileError(f"{shown}: not a text file (expected a {what})") from None
    # a byte order mark (Windows editors write one) marks the encoding; it is not content
    return text[1:] if text.startswith("\ufeff") else text


# -- strict documents ----------------------------------------------------------------------

class _Reject(Exception):
    """Raised inside the parser hooks; turned into the caller's error class with the source."""


def _json_int(text: str) -> int:
    if len(text.lstrip("-")) > MAX_DIGITS:
        raise _Reject(f"number with more than {MAX_DIGITS} digits")
    return int(text)


def _json_constant(text: str) -> Any:
    raise _Reject(f"non-finite number {text} is not allowed")


def _unique_keys(pairs: list[tuple[str, Any]]) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            shown = key if len(key) <= 40 else key[:37] + "..."
            raise _Reject(f"duplicate key {shown!r} in a JSON object")
        out[key] = value
    return out


def _check_tree(data: Any, source: str, error: type[InputError]) -> None:
    """Depth at most :data:`MAX_DEPTH`, and only printable strings (iterative: no recursion).

    A container is checked as a whole: the types of its items are collected by ``map`` and
    its strings joined into one text for :func:`_check_string` (a lone surrogate stays a
    surrogate in the join), so the million entries of a 1024-agent system file cost no
    Python step each; only items that are containers (or subclasses of ``str``) are visited
    one by one.
    """
    stack = [(data, 0)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, str):
            _check_string(value, source, error)
            continue
        if not isinstance(value, (dict, list)):
            continue
        if depth >= MAX_DEPTH:
            raise error(f"{source}: nested more than {MAX_DEPTH} levels deep")
        if isinstance(value, dict):
            for key in value:
                _check_string(key, source, error)
            items: Any = list(value.values())
        else:
            items = value
        kinds = set(map(type, items))
        if str in kinds:
            _check_string("".join(items if len(kinds) == 1 else [x for x in items if type(x) is str]),
                          source, error)
        if any(kind is not str and issubclass(kind, (str, dict, list)) for kind in kinds):
            stack.extend((item, depth + 1) for item in items
                         if type(item) is not str and isinstance(item, (str, dict, list)))


def _check_string(text: str, source: str, error: type[InputError]) -> None:
    if text.isascii():          # no surrogate in an ASCII text (and no copy to find that out)
        return
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raise error(f"{source}: a string contains a lone surrogate (\\ud800-\\udfff)") from None


def parse_json(text: str, source: str = "<json>", error: type[InputError] = DocumentError) -> Any:
    """Parse a JSON document strictly (see the module docstring); numbers stay exact.

    Parameters
    ----------
    text : str
    source : str
        File name, for the messages.
    error : subclass of InputError
        The class raised (:class:`verify.runtime.errors.SystemFileError` for system files).

    Examples
    --------
    >>> parse_json("[" * 100 + "]" * 100, "deep.json")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DocumentError: deep.json: nested more than 64 levels deep
    >>> parse_json("[NaN]", "x.json")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DocumentError: x.json: non-finite number NaN is not allowed
    """
    try:
        data = json.loads(text, parse_float=Decimal, parse_int=_json_int,
                          parse_constant=_json_constant, object_pairs_hook=_unique_keys)
    except _Reject as exc:
        raise error(f"{source}: {exc}") from None
    except json.JSONDecodeError as exc:
        raise error(f"{source}: not valid JSON ({exc.msg} at line {exc.lineno}, "
                    f"column {exc.colno})") from None
    except RecursionError:
        raise error(f"{source}: nested more than {MAX_DEPTH} levels deep") from None
    except MemoryError:
        raise error(f"{source}: too large to parse") from None
    _check_tree(data, source, error)
    return data


def parse_toml(text: str, source: str = "<toml>", error: type[InputError] = DocumentError) -> dict:
    """Parse a TOML document strictly (see the module docstring); floats become exact ``Decimal``.

    Examples
    --------
    >>> parse_toml('h = 0.1\\nA = [[1_000, 2.5e-3]]', "plant.toml")
    {'h': Decimal('0.1'), 'A': [[1000, Decimal('0.0025')]]}
    >>> parse_toml("a = 1\\na = 2", "plant.toml")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DocumentError: plant.toml: not valid TOML (Cannot overwrite a value ...)
    """
    try:
        data = tomllib.loads(text, parse_float=Decimal)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{source}: not valid TOML ({exc})") from None
    except RecursionError:
        raise error(f"{source}: nested more than {MAX_DEPTH} levels deep") from None
    except MemoryError:
        raise error(f"{source}: too large to parse") from None
    except ValueError as exc:
        # tomllib builds integers with int(), which refuses more than 4300 digits
        if "digits" in str(exc):
            raise error(f"{source}: number with more than {MAX_DIGITS} digits") from None
        raise
    _check_tree(data, source, error)
    return data


# -- outputs -------------------------------------------------------------------------------

def _output_target(path: str | Path, what: str) -> Path:
    """The file that writing ``path`` would replace (symlinks resolved), validated."""
    text = str(path)
    if not text:
        raise InputError(f"the {what} path is empty")
    if text == "-":
        raise InputError(f"the {what} cannot be '-' (standard output): the result is printed there "
                         "already (with --json, as JSON)")
    if text.endswith(("/", os.sep)):
        raise InputError(f"cannot write {what} {_shown_path(text)}: the path ends with '/' (a folder, "
                         "not a file)")
    if any(ord(ch) < 32 or ord(ch) == 127 for ch in text):
        raise InputError(f"cannot write {what} {_shown_path(text)}: the path contains a control "
                         "character (a line break, a tab, ...)")
    try:
        p = Path(text)
        target = Path(os.path.realpath(p)) if p.is_symlink() else p
        try:
            info: os.stat_result | None = os.stat(target)
        except (FileNotFoundError, NotADirectoryError):
            info = None
        directory = target.parent if str(target.parent) else Path(".")
        folder = os.stat(directory) if info is None and directory.exists() else None
    except OSError as exc:
        raise InputError(f"cannot write {what} {_shown_path(text)} ({exc.strerror or exc})") from None
    except ValueError as exc:     # embedded NUL byte
        raise InputError(f"cannot write {what} {_shown_path(text)} ({exc})") from None
    if info is not None:
        if stat.S_ISDIR(info.st_mode):
            raise InputError(f"cannot write {what} {text}: it is a directory")
        if not stat.S_ISREG(info.st_mode):
            raise InputError(f"cannot write {what} {text}: it is a {_kind(info.st_mode)}, "
                             "not a regular file")
    elif folder is None:
        raise InputError(f"cannot write {what} {text}: directory {directory} does not exist")
    elif not stat.S_ISDIR(folder.st_mode):
        raise InputError(f"cannot write {what} {text}: {directory} is not a directory")
    return target


def toml_text(document: dict, header: tuple[str, ...] | list[str] = ()) -> str:
    r"""A TOML document as text, written by ``tomli_w`` (every TOML file dosbench writes).

    ``tomli_w`` escapes every string (names, descriptions, notes), so whatever a system
    file may name itself reads back as itself; ``header`` lines become ``#`` comments (our
    own text: a line with a line break is refused).

    Examples
    --------
    >>> text = toml_text({"name": 'a "ring"\nwith\ttabs 😀', "A": [["1/3"]]}, ["a system"])
    >>> print(text.splitlines()[0])
    # a system
    >>> tomllib.loads(text)["name"] == 'a "ring"\nwith\ttabs 😀'
    True
    """
    import tomli_w

    for line in header:
        if "\n" in line or "\r" in line:
            raise ValueError(f"a TOML comment line must be one line: {line!r}")
    comments = "".join(f"# {line}\n" for line in header)
    return comments + tomli_w.dumps(document)


def check_output_path(path: str | Path, what: str = "output file") -> None:
    """Check, before any work, that :func:`write_atomic` can write ``path``.

    Refused with an :class:`InputError` naming the path: a directory, an existing file that
    is not a regular file (a device: replacing ``/dev/null`` by a file would be a disaster),
    a missing folder, a file used as a folder (``plant.toml/out.json``) and a folder where no
    file can be created (``/proc``, read-only file systems).  The last check creates and
    removes a temporary file in the folder, exactly as :func:`write_atomic` will.

    Examples
    --------
    >>> check_output_path("/proc/out.json")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: cannot write output file /proc/out.json: cannot create files in /proc (...)
    """
    target = _output_target(path, what)
    fd, tmp = _temporary(target, path, what, ".check")
    os.close(fd)
    os.unlink(tmp)


def _temporary(target: Path, path: str | Path, what: str, suffix: str) -> tuple[int, str]:
    """A new temporary file next to ``target`` (the one place dosbench makes one)."""
    directory = target.parent if str(target.parent) else Path(".")
    try:
        return tempfile.mkstemp(dir=directory, prefix=f".{target.name}.", suffix=suffix)
    except OSError as exc:
        raise InputError(f"cannot write {what} {_shown_path(path)}: cannot create files in "
                         f"{_shown_path(directory)} ({exc.strerror or exc})") from None


def check_output_paths(targets: list[tuple[str | Path | None, str]]) -> None:
    """:func:`check_output_path` for every ``(path, what)`` given (``None`` paths skipped),
    and no two of them naming the same file (the second would overwrite the first).

    Examples
    --------
    >>> check_output_paths([("/tmp/a.csv", "--csv file"), ("/tmp/a.csv", "--plot file")])
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: the --csv file and the --plot file are the same file /tmp/a.csv
    """
    seen: dict[str, str] = {}
    for path, what in targets:
        if path is None:
            continue
        check_output_path(path, what)
        key = os.path.realpath(str(path))
        if key in seen:
            raise InputError(f"the {seen[key]} and the {what} are the same file {path}")
        seen[key] = what


def _same_file(a: str, b: str) -> bool:
    """Whether paths ``a`` and ``b`` name one file: equal once resolved, or the same inode."""
    try:
        if os.path.realpath(a) == os.path.realpath(b):
            return True
        return os.path.exists(a) and os.path.exists(b) and os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def check_outputs(outputs: list[tuple[str | Path | None, str]],
                  inputs: list[tuple[str | Path | None, str]] = ()) -> None:
    """The one check of a command's output paths, before any work.

    Every output passes :func:`check_output_path` (an empty path is refused), no two
    outputs are the same file (:func:`check_output_paths`), and no output is one of the
    command's ``inputs`` that exists: writing the result over the system file it was
    computed from would destroy it.  Paths are compared resolved (symbolic links followed)
    and, when both exist, by inode (:func:`os.path.samefile`: hard links).  ``None`` paths
    are skipped (the option was not given); an input that does not exist is a name (an
    embedded system, an R choice), not a file.

    Examples
    --------
    >>> import tempfile
    >>> folder = tempfile.mkdtemp()
    >>> plant = os.path.join(folder, "plant.json")
    >>> _ = open(plant, "w").write("{}")
    >>> check_outputs([(plant, "output file")], [(plant, "system file")])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: cannot write output file .../plant.json: it is the system file .../plant.json that the command reads
    >>> check_outputs([("", "output file")])
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: the output file path is empty
    """
    check_output_paths(list(outputs))
    for path, what in outputs:
        if path is None:
            continue
        for source, kind in inputs:
            if source is None or not path_exists(source):
                continue
            if _same_file(str(path), str(source)):
                raise InputError(f"cannot write {what} {_shown_path(path)}: it is the {kind} "
                                 f"{_shown_path(source)} that the command reads")


def write_all(files: list[tuple[str | Path, str | bytes, str]]) -> None:
    """Write several output files all or nothing: ``[(path, data, what), ...]``.

    The one writer of dosbench (:func:`write_atomic` and :func:`write_directory` are this
    function).  Every file is first written to a temporary file next to its target (text
    as UTF-8), flushed to the disk (``fsync``) and given the permissions a plain ``open()``
    would give it (the umask, not the ``0600`` of :func:`tempfile.mkstemp`); only when all
    are written are they renamed into place (one ``os.replace`` each, which does not fail on
    a checked target), and the folders are synced so that the renames survive a crash.  If
    a temporary file cannot be written (disk full, a folder that became read-only), every
    temporary file is removed and no target is touched.  A symbolic link is followed (its
    target is replaced, not the link).

    Raises
    ------
    InputError
        A target cannot be written (see :func:`check_output_path`), or the disk refused
        the data (full, quota, I/O error).
    """
    staged: list[tuple[str, Path]] = []
    try:
        for path, data, what in files:
            target = _output_target(path, what)
            fd, tmp = _temporary(target, path, what, ".tmp")
            staged.append((tmp, target))
            try:
                with os.fdopen(fd, "wb") as handle:
                    handle.write(data if isinstance(data, bytes) else data.encode("utf-8"))
                    handle.flush()
                    os.fsync(handle.fileno())
            except OSError as exc:
                raise InputError(f"cannot write {what} {path} ({exc.strerror or exc})") from None
        umask = os.umask(0)
        os.umask(umask)
        try:
            for tmp, target in staged:
                os.chmod(tmp, 0o666 & ~umask)
            for tmp, target in staged:
                os.replace(tmp, target)
        except OSError as exc:
            raise InputError(f"cannot write {target} ({exc.strerror or exc})") from None
        folders = {str(target.parent if str(target.parent) else Path(".")) for _, target in staged}
        staged = []
        for folder in folders:
            _sync_folder(folder)
    finally:
        for tmp, _ in staged:
            try:
                os.unlink(tmp)
            except OSError:
                pass


def _sync_folder(folder: str) -> None:
    """``fsync`` a folder (its new entries); a file system that cannot is left as it is."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _missing_directories(path: Path, what: str) -> list[Path]:
    """The folders that creating directory ``path`` would make (outermost first), checked."""
    missing: list[Path] = []
    current = path
    while True:
        try:
            info = os.stat(current)
        except (FileNotFoundError, NotADirectoryError):   # the file parent is found further up
            missing.append(current)
            if current.parent == current:
                raise InputError(f"cannot create {what} {_shown_path(path)}") from None
            current = current.parent
            continue
        except (OSError, ValueError) as exc:
            raise InputError(f"cannot create {what} {_shown_path(path)} ({getattr(exc, 'strerror', None) or exc})") from None
        if not stat.S_ISDIR(info.st_mode):
            if current == path:
                raise InputError(f"{what} {_shown_path(path)} exists and is not a directory")
            raise InputError(f"cannot create {what} {_shown_path(path)}: {_shown_path(current)} is not a directory")
        return list(reversed(missing))


def check_output_directory(path: str | Path, names: list[str], what: str = "output directory") -> None:
    """Check, before any work, that the files ``names`` can be written in directory ``path``.

    ``path`` is either an existing directory (each ``path/name`` then passes
    :func:`check_output_path`) or can be created: its nearest existing ancestor is a
    directory in which a folder can be made (tried, then removed).  Refused with one
    :class:`InputError`: ``path`` is a file, a parent is a file, ``/proc/...``, a read-only
    folder, an existing ``path/name`` that is a directory or a device.

    Examples
    --------
    >>> check_output_directory("/proc/dosbench-report", ["report.json"])  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: cannot create output directory /proc/dosbench-report: cannot create folders in /proc (...)
    """
    target = Path(path)
    missing = _missing_directories(target, what)
    if not missing:
        for name in names:
            check_output_path(target / name, f"file in the {what}")
        return
    parent = missing[0].parent
    try:
        probe = tempfile.mkdtemp(dir=parent, prefix=".dosbench-", suffix=".check")
    except OSError as exc:
        raise InputError(f"cannot create {what} {_shown_path(path)}: cannot create folders in {_shown_path(parent)} "
                         f"({exc.strerror or exc})") from None
    os.rmdir(probe)


def write_directory(path: str | Path, files: dict[str, str | bytes], what: str = "output directory") -> None:
    """Create directory ``path`` if needed and write ``files`` (name -> data) all or nothing.

    The files are written by :func:`write_all`; if that fails, the folders this call
    created are removed again, so a failing run leaves nothing behind.
    """
    target = Path(path)
    missing = _missing_directories(target, what)
    created: list[Path] = []
    try:
        for folder in missing:
            try:
                folder.mkdir()
            except OSError as exc:
                raise InputError(f"cannot create {what} {path} ({exc.strerror or exc})") from None
            created.append(folder)
        write_all([(target / name, data, f"file in the {what}") for name, data in files.items()])
        created = []
    finally:
        for folder in reversed(created):
            try:
                folder.rmdir()
            except OSError:
                pass


def write_atomic(path: str | Path, data: str | bytes, what: str = "output file") -> None:
    """Write a file completely or not at all: :func:`write_all` of one file.

    Raises
    ------
    InputError
        The target is a directory or a device, or its folder does not exist or is not
        writable (see :func:`check_output_path`, which commands call before their work).
    """
    write_all([(path, data, what)])
