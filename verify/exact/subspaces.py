"""Subspaces of Q^n with a canonical, hashable basis.

Layer: ``verify`` exact primitives, above :mod:`verify.exact.matrices`.

A :class:`Subspace` stores its basis as the rows of the reduced row echelon
form (RREF) of any spanning set.  The RREF of a subspace is unique, so two
subspaces are equal exactly when their stored bases are equal; the basis gives
the hash, and subspaces can key a dict (the exploration of DoS automata merges
states that way).

Operations: kernel and image of a matrix, sum, intersection, image and preimage
under a matrix, inclusion, equality, dimension.  Intersections go through
*equations*: ``U = {x : E_U x = 0}`` with the rows of ``E_U`` spanning the
annihilator of ``U`` (the nullspace of the basis matrix, transposed).

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from verify.exact.subspaces import Subspace
>>> U = Subspace.span([[1, 0, 0], [0, 1, 0]])
>>> V = Subspace.span([[0, 1, 0], [0, 0, 1]])
>>> (U & V).dim, (U + V).dim
(1, 3)
>>> U & V == Subspace.span([[0, 2, 0]])
True
>>> A = exact_matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]])   # e1 -> e2 -> e3 -> e1
>>> U.image(A) == V
True
"""

from __future__ import annotations

import numbers
from typing import Any, Iterable

import flint

from verify.runtime.errors import DimensionError, InputError, InvalidArgument
from verify.exact.matrices import exact_matrix, identity, nullspace, vstack

__all__ = ["Subspace", "kernel", "image"]


def _rref_rows(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """Nonzero rows of the RREF of ``M`` (a ``rank x n`` matrix)."""
    n = M.ncols()
    if M.nrows() == 0:
        return flint.fmpq_mat(0, n)
    R, r = M.rref()
    if r == R.nrows():
        return R
    return flint.fmpq_mat(r, n, R.entries()[: r * n])


class Subspace:
    """A subspace of Q^n, stored by the RREF of a basis.

    Build one with :meth:`span`, :meth:`from_columns`, :meth:`zero`, :meth:`full`,
    :func:`kernel` or :func:`image`; the constructor takes the ambient dimension and
    rows that span the subspace.

    Parameters
    ----------
    n : int
        Ambient dimension, ``>= 0``.
    rows : flint.fmpq_mat or matrix, optional
        ``k x n`` matrix whose rows span the subspace (need not be independent); lists of rows,
        numpy arrays or SymPy matrices are read exactly (:func:`verify.exact.matrices.exact_matrix`).

    Attributes
    ----------
    n : int
        Ambient dimension.
    dim : int
        Dimension of the subspace.
    basis : flint.fmpq_mat
        A copy of the RREF basis (``dim x n``).

    See Also
    --------
    verify.observability.primitives.unobservable_subspace : the unobservable subspace of ``(C, A)``.
    verify.exact.subspaces.kernel : the kernel of a matrix.
    verify.exact.subspaces.image : the column space of a matrix.

    Notes
    -----
    Instances are immutable: the basis matrix is private, :attr:`basis` returns a
    copy.

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> Subspace(2, exact_matrix([[1, 2], [2, 4]]))
    Subspace(n=2, dim=1, basis=[['1', '2']])
    >>> Subspace(2, exact_matrix([[1, 2, 3]]))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DimensionError: Subspace of Q^2: spanning rows have 3 entries
    """

    __slots__ = ("_n", "_basis", "_key", "_equations")

    def __init__(self, n: int, rows: flint.fmpq_mat | None = None):
        if type(n) is not int:
            if isinstance(n, bool) or not isinstance(n, numbers.Integral):
                raise InputError(f"Subspace: n must be an integer >= 0, got {n!r}")
            n = int(n)
        if n < 0:
            raise InputError(f"Subspace: n must be an integer >= 0, got {n!r}")
        if rows is None:
            rows = flint.fmpq_mat(0, n)
        elif type(rows) is not flint.fmpq_mat:
            rows = exact_matrix(rows, name="rows")
        if rows.ncols() != n:
            raise DimensionError(f"Subspace of Q^{n}: spanning rows have {rows.ncols()} entries")
        self._n = n
        self._basis = _rref_rows(rows)
        self._key = (n, tuple(self._basis.entries()))
        self._equations: flint.fmpq_mat | None = None

    # -- construction -------------------------------------------------------
    @classmethod
    def span(cls, vectors: Iterable[Any], n: int | None = None) -> "Subspace":
        """Span of vectors (each a list of numbers).  ``n`` is needed when there are none."""
        vectors = [list(v) for v in vectors]
        if not vectors:
            if n is None:
                raise DimensionError("Subspace.span of no vectors needs the dimension n")
            return cls.zero(n)
        M = exact_matrix(vectors, name="vectors")
        if n is not None and M.ncols() != n:
            raise DimensionError(f"Subspace.span: vectors have {M.ncols()} entries, expected {n}")
        return cls(M.ncols(), M)

    @classmethod
    def from_columns(cls, M: flint.fmpq_mat) -> "Subspace":
        """Column space of ``M``."""
        return cls(M.nrows(), M.transpose())

    @classmethod
    def zero(cls, n: int) -> "Subspace":
        """``{0}`` in Q^n."""
        return cls(n)

    @classmethod
    def full(cls, n: int) -> "Subspace":
        """Q^n itself."""
        return cls(n, identity(n))

    # -- data ---------------------------------------------------------------
    @property
    def n(self) -> int:
        """Ambient dimension."""
        return self._n

    @property
    def dim(self) -> int:
        """Dimension of the subspace."""
        return self._basis.nrows()

    @property
    def basis(self) -> flint.fmpq_mat:
        """Canonical basis: the nonzero rows of the RREF (a ``dim x n`` copy)."""
        return flint.fmpq_mat(self._basis)

    def basis_columns(self) -> flint.fmpq_mat:
        """The canonical basis as the columns of an ``n x dim`` matrix."""
        return self._basis.transpose()

    def is_zero(self) -> bool:
        """True for ``{0}``."""
        return self.dim == 0

    def is_full(self) -> bool:
        """True for the whole space."""
        return self.dim == self._n

    def equations(self) -> flint.fmpq_mat:
        """Rows ``E`` with ``self = {x : E x = 0}`` (``(n - dim) x n``)."""
        if self._equations is None:
            if self.dim == 0:
                self._equations = identity(self._n)
            else:
                self._equations = nullspace(self._basis).transpose()
        return self._equations

    # -- algebra ------------------------------------------------------------
    def _check(self, other: "Subspace") -> None:
        if not isinstance(other, Subspace):
            raise InvalidArgument(f"expected a Subspace, got {type(other).__name__}")
        if other._n != self._n:
            raise DimensionError(f"subspaces of Q^{self._n} and Q^{other._n} do not combine")

    def __add__(self, other: "Subspace") -> "Subspace":
        """Sum ``U + V``."""
        self._check(other)
        return Subspace(self._n, vstack([self._basis, other._basis], cols=self._n))

    def __and__(self, other: "Subspace") -> "Subspace":
        """Intersection ``U ∩ V``."""
        self._check(other)
        if self.is_full():
            return other
        if other.is_full():
            return self
        return kernel(vstack([self.equations(), other.equations()], cols=self._n))

    intersection = __and__
    sum = __add__

    def image(self, M: flint.fmpq_mat) -> "Subspace":
        """``M U = {M u : u ∈ U}`` for an ``m x n`` matrix ``M``."""
        if M.ncols() != self._n:
            raise DimensionError(f"image: matrix has {M.ncols()} columns, subspace lives in Q^{self._n}")
        if self.dim == 0:
            return Subspace.zero(M.nrows())
        return Subspace(M.nrows(), (M * self._basis.transpose()).transpose())

    def preimage(self, M: flint.fmpq_mat) -> "Subspace":
        """``{x : M x ∈ U}`` for an ``n x m`` matrix ``M`` (``U`` in Q^n)."""
        if M.nrows() != self._n:
            raise DimensionError(f"preimage: matrix has {M.nrows()} rows, subspace lives in Q^{self._n}")
        if self.is_full():
            return Subspace.full(M.ncols())
        return kernel(self.equations() * M)

    def contains_vector(self, x: Any) -> bool:
        """True when the vector ``x`` (list of numbers or ``n x 1`` matrix) lies in ``U``."""
        v = x if isinstance(x, flint.fmpq_mat) else exact_matrix([list(x)], name="x").transpose()
        if v.nrows() != self._n:
            raise DimensionError(f"vector has {v.nrows()} entries, subspace lives in Q^{self._n}")
        if self.is_full():
            return True
        return all(e == 0 for e in (self.equations() * v).entries())

    def __le__(self, other: "Subspace") -> bool:
        """Inclusion ``U ⊆ V``."""
        self._check(other)
        if self.dim > other.dim:
            return False
        if other.is_full() or self.is_zero():
            return True
        return all(e == 0 for e in (other.equations() * self._basis.transpose()).entries())

    def __ge__(self, other: "Subspace") -> bool:
        return other <= self

    def __lt__(self, other: "Subspace") -> bool:
        return self.dim < other.dim and self <= other

    def __gt__(self, other: "Subspace") -> bool:
        return other < self

    issubspace = __le__

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Subspace):
            return NotImplemented
        return self._key == other._key

    def __hash__(self) -> int:
        return hash(self._key)

    @property
    def key(self) -> tuple:
        """The canonical key (ambient dimension and RREF entries): equal iff the subspaces are."""
        return self._key

    def __repr__(self) -> str:
        rows = [[str(self._basis[i, j]) for j in range(self._n)] for i in range(self.dim)]
        return f"Subspace(n={self._n}, dim={self.dim}, basis={rows})"


def kernel(M: flint.fmpq_mat) -> Subspace:
    """``ker M = {x : M x = 0}``.

    >>> from verify.exact.matrices import exact_matrix
    >>> kernel(exact_matrix([[1, -1]])) == Subspace.span([[1, 1]])
    True
    """
    return Subspace.from_columns(nullspace(M)) if M.nrows() else Subspace.full(M.ncols())


def image(M: flint.fmpq_mat) -> Subspace:
    """Column space ``Im M``."""
    return Subspace.from_columns(M)
