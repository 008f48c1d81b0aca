"""Reading user files and writing output files: the one place for both.

Layer: bottom of ``verify`` (imports :mod:`verify.errors` only).  Every command,
and the ``model`` / ``properties`` packages, read user text files with
:func:`read_text_file` and write results with :func:`write_atomic`, so that a
directory, a missing file or a binary file is reported the same way everywhere
(one line naming the file) and an output file is written completely or not at all.

Examples
--------
>>> import os, tempfile
>>> from verify.io import read_text_file, write_atomic
>>> folder = tempfile.mkdtemp()
>>> path = os.path.join(folder, "out.txt")
>>> write_atomic(path, "hello\\n")
>>> read_text_file(path)
'hello\\n'
>>> read_text_file(os.path.join(folder, "missing.toml"), "system file")  # doctest: +ELLIPSIS
Traceback (most recent call last):
...
verify.errors.SystemFileError: .../missing.toml: cannot read system file (No such file or directory)
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from verify.errors import InputError, SystemFileError

__all__ = ["read_text_file", "write_atomic"]


def read_text_file(path: str | Path, what: str = "file") -> str:
    """Read a UTF-8 text file; unreadable or binary files raise :class:`SystemFileError`.

    Parameters
    ----------
    path : str or Path
    what : str
        What the file should be, for the message (``"system file (.toml or .json)"``).

    Raises
    ------
    SystemFileError
        The file is missing, a directory, unreadable or not UTF-8 text.
    """
    try:
        return Path(path).read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise SystemFileError(f"{path}: not a text file (expected a {what})") from None
    except OSError as exc:
        raise SystemFileError(f"{path}: cannot read {what} ({exc.strerror or exc})") from None


def write_atomic(path: str | Path, data: str | bytes) -> None:
    """Write a file completely or not at all (temporary file in the same folder, then rename).

    The file gets the permissions a plain ``open()`` would give it (the umask),
    not the ``0600`` of :func:`tempfile.mkstemp`.

    Raises
    ------
    InputError
        The folder of ``path`` does not exist.
    """
    path = Path(path)
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise InputError(f"cannot write {path}: directory {directory} does not exist")
    mode = "wb" if isinstance(data, bytes) else "w"
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, mode) as handle:
            handle.write(data)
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
