"""The TOML design file: a designed coder written down exactly, and read back strictly.

Layer: ``model``, above :mod:`model.design.certificate` (what is written) and
:mod:`model.control.transforms` (the ``R`` file reader); every TOML text goes through
``tomli_w`` (:func:`verify.runtime.io.toml_text`).

The design file (:func:`design_file_text`, :func:`load_design_file`) is TOML::

    R = [["0.51916736", ...], ...]          # exact decimals (R_imag too if complex)
    [design]                                  # the keys of a system file's [design]
    K = [[...]]                               # table: the gains the design is certified with
    L = [[...]]
    [certificate]                             # what was proven (informational)
    scheme = "estimate-contractive" ...

:func:`load_design_file` and :func:`load_observer_gain` (``--L FILE``: an ``L`` file or a
design file's ``[design].L``) read the files strictly.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from model.control.floats import float_array
from model.design.certificate import CoderDesign
from verify.exact.numbers import format_exact
from verify.runtime.errors import DesignError, DimensionError, SystemFileError

__all__ = [
    "design_file_text",
    "write_design_file",
    "DesignFile",
    "load_design_file",
    "load_observer_gain",
]


def _float_rows(M: np.ndarray) -> list[list[str]]:
    """Float entries as their shortest repr, which :mod:`verify.exact.numbers` reads back exactly."""
    return [[repr(float(v)) for v in row] for row in M]


def _toml_scalar(v):
    """A certificate value for TOML: booleans and integers as such, floats as their repr strings
    (read back exactly), anything else as its text."""
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (int, np.integer)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)


def _exact_rows(M) -> list[list[str]]:
    return [[format_exact(Fraction(int(M[i, j].p), int(M[i, j].q))) for j in range(M.ncols())]
            for i in range(M.nrows())]


def design_file_text(d: CoderDesign) -> str:
    """The TOML design file: exact ``R`` (``R_imag``), ``[design]`` gains, ``[certificate]``."""
    from verify.runtime.io import toml_text

    p = d.problem
    R = d.R_float
    doc: dict = {"R": _float_rows(np.real(R))}
    if np.iscomplexobj(R) and np.any(np.imag(R)):
        doc["R_imag"] = _float_rows(np.imag(R))
    # the gains the design is certified with (keys of a system file's [design])
    doc["design"] = {"K": _exact_rows(p.exact["K"]), "L": _exact_rows(d.L)}
    cert = {"system": p.system, "scheme": p.scheme, "theorem": p.label, "objective": p.objective,
            "N": d.N, "nu_d": None if p.nu_d is None else str(p.nu_d),
            "nu_f": str(p.nu_f) if p.general and p.objective != "nu_f" else None, "free": p.free, "zoom_out": p.zoom_out,
            "value": d.value, "certified_lower": d.certified_interval[0],
            "certified_upper": d.certified_interval[1],
            "nu_d_bound_lower": None if d.nu_d_interval is None else d.nu_d_interval[0],
            "rho": d.certified.to_json()["rho_exact"], "method": d.search.method,
            "complete": d.search.complete}
    doc["certificate"] = {k: _toml_scalar(v) for k, v in cert.items() if v is not None}
    return toml_text(doc, ["dosbench design file, written by `dosbench design` (model/design/files.py).",
                           "Every matrix entry is a decimal string read exactly (verify.exact.numbers);",
                           "[design] holds the gains K, L the design is certified with."])


def write_design_file(d: CoderDesign, path: str | Path) -> None:
    """Write :func:`design_file_text` atomically (:func:`verify.runtime.io.write_atomic`)."""
    from verify.runtime.io import write_atomic

    write_atomic(path, design_file_text(d))


@dataclass(frozen=True)
class DesignFile:
    """A design file read back: exact ``R`` and gains, and the certificate table.

    Attributes
    ----------
    R : model.design.certified_bounds.GaussianMatrix
    K, L : flint.fmpq_mat or None
        From the ``[design]`` table (None when absent, e.g. a plain ``R`` file).
    certificate : dict
    path : str
    """

    R: Any
    K: Any
    L: Any
    certificate: dict
    path: str

    @property
    def R_float(self) -> np.ndarray:
        """``R`` in float64 (:func:`model.control.floats.float_array`: an entry without a float64 is one
        :class:`InputError`)."""
        re = float_array(self.R.re, f"R in {self.path}: R")
        return re if self.R.im is None else re + 1j * float_array(self.R.im, f"R in {self.path}: R_imag")

    @property
    def L_float(self) -> np.ndarray | None:
        """``[design].L`` in float64 (None without one)."""
        return None if self.L is None else float_array(self.L, f"{self.path}: design.L")


def load_design_file(path: str | Path, *, n: int | None = None) -> DesignFile:
    """Read a design file (or any ``R`` file with key ``R``) exactly.

    Raises
    ------
    SystemFileError
        Unreadable, not TOML/JSON, unknown keys, wrong shapes.
    DesignError
        ``R`` is singular (exact determinant 0).

    Examples
    --------
    >>> import tempfile, os
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     f = os.path.join(tmp, "r.toml")
    ...     _ = open(f, "w").write('R = [["1", "2"], ["2", "4"]]\\n')
    ...     load_design_file(f)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DesignError: R in ... is singular (exact determinant 0)
    """
    from model.design.certified_bounds import GaussianMatrix
    from model.control.transforms import read_transform_file
    from verify.exact.matrices import exact_matrix

    path = Path(path)
    Rr, Ri, tables = read_transform_file(path)
    if Ri is not None and (Ri.nrows(), Ri.ncols()) != (Rr.nrows(), Rr.ncols()):
        raise DimensionError(f"R_imag in {path} must have the shape of R")
    if n is not None and Rr.nrows() != n:
        raise DimensionError(f"R in {path} must be {n}x{n}, got {Rr.nrows()}x{Rr.ncols()}")
    R = GaussianMatrix(Rr, Ri)
    try:
        R.inv()
    except DesignError:
        raise DesignError(f"R in {path} is singular (exact determinant 0)") from None
    table = tables.get("design", {})
    if not isinstance(table, dict) or sorted(set(table) - {"K", "L"}):
        raise SystemFileError(f"design file {path}: [design] may hold K and L only")
    K = exact_matrix(table["K"], name="design.K", source=str(path)) if "K" in table else None
    L = exact_matrix(table["L"], name="design.L", source=str(path)) if "L" in table else None
    cert = tables.get("certificate", {})
    if not isinstance(cert, dict):
        raise SystemFileError(f"design file {path}: [certificate] must be a table")
    return DesignFile(R=R, K=K, L=L, certificate=dict(cert), path=str(path))


def load_observer_gain(path: str | Path, *, n: int | None = None, p: int | None = None):
    """The observer gain ``L`` of ``--L FILE``: a design file's ``[design].L`` or an ``L`` file.

    An ``L`` file is TOML/JSON with the one key ``L`` (an ``n x p`` matrix, entries read
    exactly); a design file (it has a key ``R``) must have ``[design].L``.

    Returns
    -------
    flint.fmpq_mat

    Raises
    ------
    SystemFileError
        Unreadable, not TOML/JSON, other keys, a design file without ``[design].L``.
    DimensionError
        ``L`` is not ``n x p``.

    Examples
    --------
    >>> import os, tempfile
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     f = os.path.join(tmp, "l.toml")
    ...     _ = open(f, "w").write('L = [["1/2"], [0.25]]\\n')
    ...     load_observer_gain(f, n=2, p=1)
    [1/2]
    [1/4]
    """
    from verify.runtime.io import parse_json, parse_toml, read_text_file
    from verify.exact.matrices import exact_matrix

    path = Path(path)
    text = read_text_file(path, "L file (.toml or .json)")
    if path.suffix == ".json":
        data = parse_json(text, str(path), error=SystemFileError)
    else:
        data = parse_toml(text, str(path), error=SystemFileError)
    if isinstance(data, dict) and "R" in data:            # a design file
        f = load_design_file(path)
        if f.L is None:
            raise SystemFileError(f"design file {path} has no [design].L table entry to take L from")
        L = f.L
    elif isinstance(data, dict) and set(data) == {"L"}:
        L = exact_matrix(data["L"], name="L", source=str(path))
    else:
        raise SystemFileError(f"L file {path} must have the one key 'L' (or be a design file with "
                              f"[design].L)")
    if n is not None and p is not None and (L.nrows(), L.ncols()) != (n, p):
        raise DimensionError(f"L in {path} must be {n}x{p}, got {L.nrows()}x{L.ncols()}")
    return L
