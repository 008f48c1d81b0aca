"""Exact rational matrices on python-flint's ``fmpq_mat``.

Layer: ``verify`` exact primitives, above :mod:`verify.exact.numbers`; imports flint only
(sympy, numpy and python-control are touched lazily, in the conversion functions
that need them).

``flint.fmpq_mat`` is the one matrix type of the exact side.  This module
converts to and from it (lists, :class:`~fractions.Fraction`, strings,
``sympy.Matrix``, numpy arrays, python-control ``StateSpace``), checks shapes with
one validator (:func:`exact_matrix`, after python-control's ``_ssmatrix``), and
adds what flint lacks: a nullspace over Q, stacking, powers.

Measured here: ``fmpq_mat.rank`` of a 40x40 matrix takes 0.14 ms, against 300 s
for ``sympy.Matrix.rank``; that is why every verdict goes through flint.

Examples
--------
>>> from verify.exact.matrices import exact_matrix, nullspace, is_zero_matrix
>>> M = exact_matrix([[1, 2, 3], ["1/2", 1, "1.5"]], name="M")
>>> M.rank()
1
>>> N = nullspace(M)
>>> N.ncols(), is_zero_matrix(M * N)
(2, True)
"""

from __future__ import annotations

import itertools
from fractions import Fraction
from typing import Any, Iterable, Sequence

import flint

from verify.runtime.budget import checkpoint
from verify.runtime.errors import DimensionError, ParseError
from verify.exact.numbers import Location, parse_rational

__all__ = [
    "check_shape",
    "check_pair",
    "companion_matrix",
    "kronecker",
    "exact_matrix",
    "identity",
    "zero_matrix",
    "vstack",
    "hstack",
    "matrix_power",
    "nullspace",
    "rank",
    "is_invertible",
    "is_zero_matrix",
    "shape",
    "matrix_to_fractions",
    "matrix_to_strings",
    "matrix_to_numpy",
    "matrix_to_sympy",
    "statespace_matrices",
]


#: Exact values of short entry texts already parsed ("0", "1", "1/3", ...): a system file of a
#: 1024-agent network repeats a handful of texts a million times.  Only texts that parsed are
#: kept, so an error still names its matrix, row and column.
_TEXT_CACHE: dict[str, flint.fmpq] = {}
_TEXT_CACHE_MAX = 4096


def _fmpq(value: Any, where: Location) -> flint.fmpq:
    if type(value) is str and len(value) <= 24:
        hit = _TEXT_CACHE.get(value)
        if hit is not None:
            return hit
        q = parse_rational(value, where)
        result = flint.fmpq(q.numerator, q.denominator)
        if len(_TEXT_CACHE) < _TEXT_CACHE_MAX:
            _TEXT_CACHE[value] = result
        return result
    q = parse_rational(_sympy_scalar(value, where), where)
    return flint.fmpq(q.numerator, q.denominator)


def _cached_row(row: list, i: int, where: Location) -> list:
    """The entries of row ``i`` (0-based): one ``map`` over the text cache when every entry is a
    cached text (no Python step per entry), else entry by entry as :func:`_fmpq` (which
    names the row and column of a bad entry)."""
    if set(map(type, row)) == {str}:
        hits = list(map(_TEXT_CACHE.get, row))
        if None not in hits:
            return hits
    cached = _TEXT_CACHE.get
    out = []
    for j, value in enumerate(row):              # a cached text needs no Location
        hit = cached(value) if type(value) is str else None
        out.append(hit if hit is not None else _fmpq(value, where.at(i, j)))
    return out


def _sympy_scalar(value: Any, where: Location) -> Any:
    """SymPy numbers become Fractions; other SymPy expressions are rejected."""
    module = type(value).__module__ or ""
    if not module.startswith("sympy"):
        return value
    if getattr(value, "is_Rational", False):
        return Fraction(int(value.p), int(value.q))
    raise ParseError(f"{where}: expected an exact rational, got the SymPy expression {value}")


def _rows_of(data: Any, where: Location) -> list[list[Any]]:
    """Turn the accepted containers into a list of rows (1-D input is one row)."""
    if isinstance(data, flint.fmpq_mat) or isinstance(data, flint.fmpz_mat):
        return [[data[i, j] for j in range(data.ncols())] for i in range(data.nrows())]
    if hasattr(data, "tolist") and not isinstance(data, (list, tuple)):
        # numpy arrays, sympy matrices
        data = data.tolist()
    if isinstance(data, (str, bytes)) or not isinstance(data, Sequence):
        raise ParseError(f"{where}: expected a matrix (a list of rows), got {type(data).__name__}")
    if len(data) == 0:
        raise DimensionError(f"{where}: expected a non-empty matrix, got []")
    if all(not isinstance(row, (list, tuple)) and not hasattr(row, "tolist") for row in data):
        return [list(data)]
    rows = []
    for i, row in enumerate(data):
        if hasattr(row, "tolist") and not isinstance(row, (list, tuple)):
            row = row.tolist()
        if not isinstance(row, (list, tuple)):
            raise ParseError(f"{where.at(row=i)}: expected a row (a list of numbers), "
                             f"got {type(row).__name__}")
        rows.append(list(row))
    width = len(rows[0])
    for i, row in enumerate(rows):
        if len(row) != width:
            raise DimensionError(f"{where.at(row=i)}: has {len(row)} entries, "
                                 f"row 1 has {width}")
    if width == 0:
        raise DimensionError(f"{where}: expected a non-empty matrix, got rows of length 0")
    return rows


def exact_matrix(data: Any, *, name: str | None = None, source: str | None = None,
                 rows: int | None = None, cols: int | None = None,
                 square: bool = False) -> flint.fmpq_mat:
    """Validate and convert a matrix to ``flint.fmpq_mat``, exactly.

    Parameters
    ----------
    data : fmpq_mat, fmpz_mat, list of rows, 1-D list (one row), numpy array or sympy.Matrix
        Entries are read by :func:`verify.exact.numbers.parse_rational` (floats through
        their shortest repr).
    name, source : str, optional
        Matrix name and file name, used in error messages.
    rows, cols : int, optional
        Required numbers of rows and columns.
    square : bool
        Require a square matrix.

    Returns
    -------
    flint.fmpq_mat

    Raises
    ------
    ParseError
        An entry is not a number; the message names matrix, row and column.
    DimensionError
        Ragged rows, empty matrix, or a shape that does not fit.

    See Also
    --------
    verify.exact.numbers.parse_rational : how each entry is read.
    verify.symbolic.matrices.symbolic_matrix : a matrix over ``Q(p)`` (entries with parameters).
    verify.systems.files.load_system : matrices from a system file.

    Examples
    --------
    >>> exact_matrix([[1, 0.5], [0, "2/3"]], name="A", square=True)
    [1, 1/2]
    [0, 2/3]
    >>> exact_matrix([[1, "x"]], name="A", source="p.toml")
    Traceback (most recent call last):
    ...
    verify.runtime.errors.ParseError: p.toml: matrix A, row 1, column 2: expected a number (integer, 'p/q' or decimal), got 'x'
    """
    where = Location(source, name)
    if isinstance(data, flint.fmpq_mat):
        result = flint.fmpq_mat(data)
    else:
        table = _rows_of(data, where)
        if len(table) * len(table[0]) <= 4096:
            entries = [_fmpq(value, where.at(i, j))
                       for i, row in enumerate(table) for j, value in enumerate(row)]
        else:                                   # large: honour a time limit between rows
            entries = []
            for i, row in enumerate(table):
                checkpoint({"stage": "reading matrix entries", "matrix": name, "row": i})
                entries.extend(_cached_row(row, i, where))
        result = flint.fmpq_mat(len(table), len(table[0]), entries)
    check_shape(str(where) or "matrix", (result.nrows(), result.ncols()), rows=rows, cols=cols,
                square=square)
    return result


def check_shape(label: str, shape: tuple[int, int], *, rows: int | None = None,
                cols: int | None = None, square: bool = False) -> None:
    """Refuse a matrix of the wrong shape, one line naming it (``exact_matrix``, ``symbolic_matrix``).

    >>> check_shape("matrix C", (1, 3), cols=2)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DimensionError: matrix C: expected 2 columns, got 3
    """
    r, c = shape
    if square and r != c:
        raise DimensionError(f"{label}: expected a square matrix, got {r}x{c}")
    if rows is not None and r != rows:
        raise DimensionError(f"{label}: expected {rows} rows, got {r}")
    if cols is not None and c != cols:
        raise DimensionError(f"{label}: expected {cols} columns, got {c}")


def shape(M: flint.fmpq_mat) -> tuple[int, int]:
    """``(rows, columns)`` of a flint matrix."""
    return M.nrows(), M.ncols()


def identity(n: int) -> flint.fmpq_mat:
    """The ``n x n`` identity matrix.

    >>> identity(2)
    [1, 0]
    [0, 1]
    """
    M = flint.fmpq_mat(n, n)
    for i in range(n):
        M[i, i] = 1
    return M


def zero_matrix(rows: int, cols: int) -> flint.fmpq_mat:
    """The ``rows x cols`` zero matrix (either may be 0)."""
    return flint.fmpq_mat(rows, cols)


def vstack(blocks: Iterable[flint.fmpq_mat], cols: int | None = None) -> flint.fmpq_mat:
    """Stack matrices with equal column counts on top of each other.

    ``cols`` gives the width when ``blocks`` may be empty.

    >>> vstack([identity(2), zero_matrix(1, 2)]).nrows()
    3
    """
    blocks = list(blocks)
    if not blocks:
        if cols is None:
            raise DimensionError("vstack of no blocks needs the column count")
        return flint.fmpq_mat(0, cols)
    width = blocks[0].ncols() if cols is None else cols
    entries: list = []
    total = 0
    for block in blocks:
        if block.ncols() != width:
            raise DimensionError(f"vstack: blocks have {block.ncols()} and {width} columns")
        entries.extend(block.entries())
        total += block.nrows()
    return flint.fmpq_mat(total, width, entries)


def hstack(blocks: Iterable[flint.fmpq_mat]) -> flint.fmpq_mat:
    """Put matrices with equal row counts side by side."""
    blocks = list(blocks)
    return vstack([b.transpose() for b in blocks]).transpose()


def companion_matrix(f: flint.fmpz_poly | flint.fmpq_poly) -> flint.fmpq_mat:
    """Companion matrix of a polynomial of degree >= 1 (eigenvalues = roots of ``f``).

    >>> import flint
    >>> companion_matrix(flint.fmpz_poly([2, 0, 1]))          # x^2 + 2
    [0, -2]
    [1,  0]
    """
    coeffs = [flint.fmpq(c) for c in f.coeffs()]
    d = len(coeffs) - 1
    if d < 1:
        raise DimensionError("companion_matrix needs a polynomial of degree >= 1")
    lead = coeffs[-1]
    M = flint.fmpq_mat(d, d)
    for i in range(1, d):
        M[i, i - 1] = 1
    for i in range(d):
        M[i, d - 1] = -coeffs[i] / lead
    return M


def kronecker(X: flint.fmpq_mat, Y: flint.fmpq_mat) -> flint.fmpq_mat:
    """The Kronecker product ``X ⊗ Y`` of two square matrices (eigenvalues ``λ_i μ_j``).

    >>> kronecker(identity(2), exact_matrix([[0, 1], [1, 0]])).rank()
    4
    """
    a, b = X.nrows(), Y.nrows()
    out = flint.fmpq_mat(a * b, a * b)
    for i in range(a):
        for j in range(a):
            x = X[i, j]
            if x == 0:
                continue
            for k in range(b):
                for l in range(b):
                    out[i * b + k, j * b + l] = x * Y[k, l]
    return out


def matrix_power(M: flint.fmpq_mat, k: int) -> flint.fmpq_mat:
    """``M**k`` for ``k >= 0`` (``M**0`` is the identity)."""
    if k < 0:
        raise DimensionError(f"matrix_power: exponent must be >= 0, got {k}")
    if k == 0:
        return identity(M.nrows())
    return M ** k


def rank(M: flint.fmpq_mat) -> int:
    """Exact rank over Q (0 for an empty matrix)."""
    if M.nrows() == 0 or M.ncols() == 0:
        return 0
    return M.rank()


#: The prime of :func:`is_invertible`'s modular test (below 2^63, as flint's ``nmod`` needs).
INVERTIBILITY_PRIME = 2**62 - 57


def is_invertible(A: flint.fmpq_mat) -> bool:
    """Whether the square rational matrix ``A`` is invertible, exactly.

    First modulo the prime :data:`INVERTIBILITY_PRIME`: with ``A = Z / D`` (``Z`` an integer
    matrix), ``det Z ≢ 0 (mod p)`` implies ``det Z ≠ 0``, hence ``det A ≠ 0`` -- a proof, at the
    cost of one elimination modulo p (a 512 x 512 rational determinant takes seconds).
    Otherwise (``det A = 0``, or ``p`` divides ``det Z``) the exact determinant decides.

    Examples
    --------
    >>> is_invertible(exact_matrix([[1, 2], [3, 4]])), is_invertible(exact_matrix([[1, 2], [2, 4]]))
    (True, False)
    >>> is_invertible(identity(0))
    True
    """
    if A.nrows() == 0:
        return True
    Z, _ = A.numer_denom()
    if flint.nmod_mat(Z, INVERTIBILITY_PRIME).det() != 0:
        return True
    return A.det() != 0


def nullspace(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """A basis of ``{x : M x = 0}`` as the columns of an ``n x d`` matrix.

    flint has no ``fmpq_mat.nullspace``; we clear denominators and use
    ``fmpz_mat.nullspace`` (same kernel: scaling by the common denominator does not
    change it).

    Examples
    --------
    >>> N = nullspace(exact_matrix([[1, 1]]))
    >>> N.nrows(), N.ncols()
    (2, 1)
    >>> nullspace(identity(2)).ncols()
    0
    """
    n = M.ncols()
    if M.nrows() == 0:
        return identity(n)
    numer, _ = M.numer_denom()
    basis, nullity = numer.nullspace()
    if nullity == 0:
        return flint.fmpq_mat(n, 0)
    entries = [basis[i, j] for i in range(n) for j in range(nullity)]
    return flint.fmpq_mat(n, nullity, entries)


def is_zero_matrix(M: flint.fmpq_mat) -> bool:
    """True when every entry is zero (also for empty matrices)."""
    return all(e == 0 for e in M.entries())


def matrix_to_fractions(M: flint.fmpq_mat) -> list[list[Fraction]]:
    """Rows of :class:`~fractions.Fraction`.

    >>> matrix_to_fractions(exact_matrix([["1/2", 3]]))
    [[Fraction(1, 2), Fraction(3, 1)]]
    """
    return [[Fraction(int(M[i, j].p), int(M[i, j].q)) for j in range(M.ncols())]
            for i in range(M.nrows())]


def matrix_to_strings(M: flint.fmpq_mat) -> list[list[str]]:
    """Rows of exact strings ``"p/q"``: the JSON form, read back by :func:`exact_matrix`.

    flint writes an ``fmpq`` as :func:`~verify.exact.numbers.format_rational` does (``"p"`` or
    ``"p/q"``, lowest terms, no digit limit), without a Fraction per entry; zero entries are
    found by one ``map`` and written as ``"0"`` without a conversion each (a 1024-agent
    network's matrix is 99.7 % zeros: 0.2 s instead of 1.2 s).

    >>> matrix_to_strings(exact_matrix([["-1/2", 3], [0, "10/4"]]))
    [['-1/2', '3'], ['0', '5/2']]
    """
    k = M.ncols()
    entries = M.entries()
    flat = ["0"] * len(entries)
    for i in itertools.compress(range(len(entries)), map(bool, entries)):
        flat[i] = str(entries[i])
    return [flat[i * k:(i + 1) * k] for i in range(M.nrows())]


def matrix_to_numpy(M: flint.fmpq_mat):
    """A float64 numpy array (for the model side only: this rounds)."""
    import numpy as np

    return np.array([[float(v) for v in row] for row in matrix_to_fractions(M)],
                    dtype=float).reshape(M.nrows(), M.ncols())


def matrix_to_sympy(M: flint.fmpq_mat):
    """An exact ``sympy.Matrix`` of Rationals."""
    import sympy

    return sympy.Matrix(M.nrows(), M.ncols(),
                        [sympy.Rational(v.numerator, v.denominator)
                         for row in matrix_to_fractions(M) for v in row])


def statespace_matrices(system: Any) -> tuple[flint.fmpq_mat, flint.fmpq_mat,
                                              flint.fmpq_mat, flint.fmpq_mat]:
    """``(A, B, C, D)`` of a python-control ``StateSpace`` as exact matrices.

    The float entries are read through their shortest repr, like every float
    input.  python-control itself is not imported here.
    """
    for attr in ("A", "B", "C", "D"):
        if not hasattr(system, attr):
            raise ParseError(f"expected a StateSpace with A, B, C, D, got {type(system).__name__}")
    return tuple(exact_matrix(getattr(system, attr), name=attr)
                 for attr in ("A", "B", "C", "D"))  # type: ignore[return-value]


def check_pair(A: flint.fmpq_mat, C: flint.fmpq_mat) -> int:
    """Check that ``A`` is square and ``C`` has as many columns; return ``n``."""
    n = A.nrows()
    if A.ncols() != n:
        raise DimensionError(f"A must be square, got {A.nrows()}x{A.ncols()}")
    if C.ncols() != n:
        raise DimensionError(f"C must have n = {n} columns, got {C.ncols()}")
    return n
