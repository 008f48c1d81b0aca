"""Exact rank of matrices over the cyclotomic integers ``Z[ω_m]``, ``ω_m = e^{2πi/m}``.

Exact rank of matrices over ``Z[ω_m]``, used for the generalized Vandermonde matrices
``V = [ω^{a_l b_k}]`` of ``thm:evans`` (Evans & Isaacs 1976) in the proof of
``lem:one_cycle``: for a single-output plant with eigenvalues ``λ ω_ζ^{a_1}, ...``, the
matrix ``O({s_m})`` of ``eq:Obs_matrix_DoS`` has the rank of ``V``.  Entries are lists of
integers ``[c_0, c_1, ...]`` (``Σ c_i ω_m^i``).  Two ways to the rank, both exact: a
*modular certificate* (a prime ``q ≡ 1 (mod m)`` and an element of order ``m`` in ``F_q``
give a ring homomorphism ``Z[ω_m] → F_q``: full rank mod ``q`` proves full rank), and
exact elimination in ``Q(ω_m) = Q[x]/(Φ_m)`` as the fallback, with an integer kernel vector,
checked, as the witness when the rank is deficient.

Layer: ``verify`` exact primitives (python-flint only: ``nmod_mat``, ``fmpq_poly``,
``fmpz_poly``); imports nothing from the project except :mod:`verify.runtime.errors`,
:mod:`verify.exact.numbers` and :mod:`verify.runtime.budget` (every elimination loop calls
:func:`verify.runtime.budget.checkpoint`).

The proofs: :doc:`/explanation/decision` (section "Exact rank of matrices over the cyclotomic
integers", "Two ways to the rank").

Examples
--------
>>> from verify.exact.cyclotomic import vandermonde_rank
>>> r = vandermonde_rank(7, [0, 1, 3], [0, 2, 5])      # thm:evans, ζ = 7 prime
>>> r.rank, r.full_rank, r.method
(3, True, 'modular')
>>> r = vandermonde_rank(4, [0, 2], [0, 2])            # composite ζ: singular
>>> r.rank, r.full_rank, r.method, r.witness
(1, False, 'exact', ((1,), (-1,)))

References
----------
``thm:evans`` (Theorem 6 of Evans & Isaacs, 1976), ``lem:one_cycle`` and the proof of
``thm:prime`` in the paper's appendix.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, Sequence

import flint

from verify.runtime.budget import checkpoint
from verify.runtime.errors import DimensionError, InputError, InvalidArgument
from verify.exact.numbers import primitive_integers

__all__ = [
    "CyclotomicRank",
    "cyclotomic_polynomial",
    "primes_one_mod",
    "root_of_unity_mod",
    "generalized_vandermonde",
    "reduce_entry",
    "modular_rank",
    "exact_rank",
    "cyclotomic_rank",
    "vandermonde_rank",
    "format_cyclotomic",
]

MAX_ORDER = 10_000
MODULAR_PRIME_BITS = 62


@dataclass(frozen=True)
class CyclotomicRank:
    """Rank of a matrix over ``Q(ω_m)`` and how it was proved.

    Attributes
    ----------
    rank : int
        The exact rank over ``Q(ω_m)``.
    full_rank : bool
        ``rank == min(rows, cols)``.
    method : str
        ``'modular'`` (full rank modulo ``prime``: a certificate) or ``'exact'``
        (elimination in ``Q[x]/(Φ_m)``).
    prime : int or None
        The prime ``q ≡ 1 (mod m)`` of the modular certificate.
    witness : tuple of tuple of int, or None
        ``None`` when the rank is full.  Otherwise, for ``rows >= cols``, a nonzero ``v`` with
        ``M v = 0``, each entry the integer coefficients of ``1, ω, ..., ω^{φ(m)-1}`` (content
        1, first nonzero coefficient positive); for ``rows < cols`` a left kernel vector
        ``vᵀ M = 0`` (a right kernel vector exists for every wide matrix, so it would prove
        nothing).  See ``witness_side``.
    witness_side : str or None
        ``'right'`` (``M v = 0``) or ``'left'`` (``vᵀ M = 0``).
    m : int
        The order of ``ω``.
    shape : tuple of int
        ``(rows, cols)``.
    """

    rank: int
    full_rank: bool
    method: str
    prime: int | None
    witness: tuple[tuple[int, ...], ...] | None
    witness_side: str | None
    m: int
    shape: tuple[int, int]

    def to_json(self) -> dict[str, Any]:
        """Plain-data form (the ``dosbench vandermonde --json`` schema)."""
        data: dict[str, Any] = {"rank": self.rank, "full_rank": self.full_rank,
                                "method": self.method}
        if self.prime is not None:
            data["prime"] = self.prime
        data["witness"] = None if self.witness is None else [list(c) for c in self.witness]
        data["witness_side"] = self.witness_side
        return data


def _check_order(m: Any) -> int:
    if isinstance(m, bool) or not isinstance(m, int):
        raise InvalidArgument(f"the order m of ω must be an int, got {m!r}")
    if m < 1:
        raise InputError(f"the order m of ω must be >= 1, got {m}")
    if m > MAX_ORDER:
        raise InputError(f"the order m of ω = {m} is too large (at most {MAX_ORDER})")
    return m


@functools.lru_cache(maxsize=None)
def cyclotomic_polynomial(m: int) -> flint.fmpq_poly:
    """``Φ_m`` as an ``fmpq_poly``.

    Examples
    --------
    >>> cyclotomic_polynomial(4)
    x^2 + 1
    """
    return flint.fmpq_poly(flint.fmpz_poly.cyclotomic(_check_order(m)))


def _prime_factors(m: int) -> list[int]:
    out, p = [], 2
    while p * p <= m:
        if m % p == 0:
            out.append(p)
            while m % p == 0:
                m //= p
        p += 1
    if m > 1:
        out.append(m)
    return out


def primes_one_mod(m: int, count: int = 1, *, bits: int = MODULAR_PRIME_BITS) -> list[int]:
    """The ``count`` smallest primes ``q ≡ 1 (mod m)`` with ``q > 2^bits / 2`` (and ``q < 2^bits``).

    Large primes make an unlucky reduction (``q`` dividing the norm of every maximal minor)
    improbable; ``nmod_mat`` works with word-size moduli.

    Examples
    --------
    >>> all(q % 13 == 1 for q in primes_one_mod(13, 2))
    True
    """
    return list(_primes_one_mod(_check_order(m), count, bits))


@functools.lru_cache(maxsize=None)
def _primes_one_mod(m: int, count: int, bits: int) -> tuple[int, ...]:
    found: list[int] = []
    k = -(-(1 << (bits - 1)) // m)
    while len(found) < count:
        q = k * m + 1
        if q >= 1 << bits:
            raise InputError(f"no prime q = 1 (mod {m}) below 2^{bits}")
        if flint.fmpz(q).is_prime():
            found.append(q)
        k += 1
    return tuple(found)


@functools.lru_cache(maxsize=None)
def root_of_unity_mod(m: int, q: int) -> int:
    """An element of multiplicative order exactly ``m`` in ``F_q`` (``q`` prime, ``q ≡ 1 mod m``).

    Deterministic: the first ``g^{(q-1)/m}``, ``g = 2, 3, ...``, of order ``m``.

    Examples
    --------
    >>> h = root_of_unity_mod(4, 13); pow(h, 4, 13), pow(h, 2, 13) != 1
    (1, True)
    """
    _check_order(m)
    if (q - 1) % m:
        raise InputError(f"q = {q} is not 1 modulo m = {m}")
    factors = _prime_factors(m)
    for g in range(2, q):
        h = pow(g, (q - 1) // m, q)
        if all(pow(h, m // p, q) != 1 for p in factors):
            return h
    if m == 1:
        return 1
    raise InputError(f"no element of order {m} modulo {q}")  # pragma: no cover (q not prime)


def _entry_coeffs(value: Any, where: str) -> list[int]:
    if isinstance(value, bool):
        raise InvalidArgument(f"{where}: expected an integer or a list of integers, got {value!r}")
    if isinstance(value, int):
        return [value]
    if isinstance(value, (list, tuple)):
        out = []
        for c in value:
            if isinstance(c, bool) or not isinstance(c, int):
                raise InvalidArgument(f"{where}: coefficients must be integers, got {c!r}")
            out.append(c)
        return out
    raise InvalidArgument(f"{where}: expected an integer or a list of integers, got {value!r}")


def _matrix_coeffs(entries: Sequence[Sequence[Any]]) -> tuple[list[list[list[int]]], int, int]:
    if not isinstance(entries, (list, tuple)):
        raise InvalidArgument(f"matrix must be a list of rows, got {type(entries).__name__}")
    rows = len(entries)
    if rows == 0:
        raise DimensionError("matrix must have at least one row")
    out = []
    cols = None
    for i, row in enumerate(entries):
        if not isinstance(row, (list, tuple)):
            raise InvalidArgument(f"matrix row {i + 1} must be a list of entries, got {row!r}")
        if cols is None:
            cols = len(row)
            if cols == 0:
                raise DimensionError("matrix must have at least one column")
        elif len(row) != cols:
            raise DimensionError(f"matrix row {i + 1} has {len(row)} entries, expected {cols}")
        out.append([_entry_coeffs(v, f"matrix entry ({i + 1}, {j + 1})") for j, v in enumerate(row)])
    return out, rows, int(cols)


def generalized_vandermonde(m: int, a: Sequence[int], b: Sequence[int]) -> list[list[list[int]]]:
    """Entries of ``V[k][l] = ω_m^{a_l b_k}`` (rows indexed by ``b``, columns by ``a``).

    Each entry is the coefficient list of a single power ``ω^{(a_l b_k) mod m}``.

    Examples
    --------
    >>> generalized_vandermonde(3, [0, 1], [1, 2])
    [[[1], [0, 1]], [[1], [0, 0, 1]]]

    References
    ----------
    ``thm:evans``; the matrix ``𝒱`` in the proof of ``lem:one_cycle``.
    """
    m = _check_order(m)
    for name, seq in (("a", a), ("b", b)):
        if not isinstance(seq, (list, tuple)) or not seq:
            raise InputError(f"{name} must be a non-empty list of integers, got {seq!r}")
        for v in seq:
            if isinstance(v, bool) or not isinstance(v, int):
                raise InvalidArgument(f"{name} must contain integers, got {v!r}")
    return [[[0] * ((al * bk) % m) + [1] for al in a] for bk in b]


def reduce_entry(coeffs: Sequence[int], m: int) -> flint.fmpq_poly:
    """The element ``Σ c_i ω^i`` as its canonical representative in ``Q[x]/(Φ_m)``.

    Examples
    --------
    >>> reduce_entry([0, 0, 0, 0, 1], 4)      # ω_4^4 = 1
    1
    """
    return flint.fmpq_poly(list(coeffs)) % cyclotomic_polynomial(m)


def _nmod_matrix(coeffs: list[list[list[int]]], rows: int, cols: int, m: int, q: int) -> flint.nmod_mat:
    h = root_of_unity_mod(m, q)
    powers = [pow(h, i, q) for i in range(m)]
    values = []
    for row in coeffs:
        checkpoint({"stage": "reduction modulo q", "prime": q})
        for c in row:
            s = 0
            for i, ci in enumerate(c):
                if ci:
                    s += ci * powers[i % m]
            values.append(s % q)
    return flint.nmod_mat(rows, cols, values, q)


def modular_rank(entries: Sequence[Sequence[Any]], m: int, q: int) -> int:
    """Rank over ``F_q`` of the image of ``M`` under ``ω ↦ h`` (``h`` of order ``m``).

    A lower bound for the rank over ``Q(ω_m)`` (:doc:`/explanation/decision`); equal to it
    for all but finitely many primes ``q``.

    Examples
    --------
    >>> q = primes_one_mod(4)[0]
    >>> modular_rank(generalized_vandermonde(4, [0, 1], [0, 1]), 4, q)
    2
    """
    m = _check_order(m)
    coeffs, rows, cols = _matrix_coeffs(entries)
    return int(_nmod_matrix(coeffs, rows, cols, m, q).rank())


def _inverse(a: flint.fmpq_poly, phi: flint.fmpq_poly) -> flint.fmpq_poly:
    g, s, _ = a.xgcd(phi)
    # Φ_m irreducible and a ≠ 0 of smaller degree: gcd is 1 (xgcd returns it monic).
    if g.degree() != 0 or g == 0:  # pragma: no cover (would be a bug: a not reduced, or zero)
        raise ArithmeticError(f"{a} is not invertible modulo {phi}")
    return (s / g) % phi


def _rref(rows: list[list[flint.fmpq_poly]], phi: flint.fmpq_poly) -> tuple[list[list[flint.fmpq_poly]], list[int]]:
    """Reduced row echelon form over ``Q[x]/(Φ)``; returns the matrix and pivot columns."""
    M = [list(r) for r in rows]
    nrows = len(M)
    ncols = len(M[0]) if M else 0
    pivots: list[int] = []
    r = 0
    for c in range(ncols):
        checkpoint({"stage": "exact elimination in Q[x]/Phi_m", "column": c, "of": ncols})
        if r == nrows:
            break
        p = next((i for i in range(r, nrows) if M[i][c] != 0), None)
        if p is None:
            continue
        M[r], M[p] = M[p], M[r]
        inv = _inverse(M[r][c], phi)
        M[r] = [(v * inv) % phi if v != 0 else v for v in M[r]]
        for i in range(nrows):
            if i != r and M[i][c] != 0:
                checkpoint({"stage": "exact elimination in Q[x]/Phi_m", "column": c, "of": ncols})
                f = M[i][c]
                pr = M[r]
                M[i] = [(vi - f * vr) % phi if vr != 0 else vi for vi, vr in zip(M[i], pr)]
        pivots.append(c)
        r += 1
    return M, pivots


def _kernel_vector(R: list[list[flint.fmpq_poly]], pivots: list[int], ncols: int,
                   phi: flint.fmpq_poly) -> list[flint.fmpq_poly]:
    free = next(c for c in range(ncols) if c not in pivots)
    v = [flint.fmpq_poly(0)] * ncols
    v[free] = flint.fmpq_poly(1)
    for i, pc in enumerate(pivots):
        v[pc] = (-R[i][free]) % phi
    return v


def _integer_vector(v: list[flint.fmpq_poly], deg: int) -> tuple[tuple[int, ...], ...]:
    """Integer coefficients with content 1, the first nonzero coefficient of the first nonzero
    entry positive (:func:`verify.exact.numbers.primitive_integers` over all coefficients)."""
    coeffs = [list(e.coeffs()) for e in v]
    flat = primitive_integers([c for e in coeffs for c in e], sign="first")
    out, at = [], 0
    for e in coeffs:
        part = flat[at:at + len(e)]
        at += len(e)
        while part and part[-1] == 0:
            part.pop()
        out.append(tuple(part) if part else (0,))
    return tuple(out)


def _check_kernel(rows: list[list[flint.fmpq_poly]], v: Sequence[Sequence[int]], phi: flint.fmpq_poly) -> None:
    vp = [flint.fmpq_poly(list(c)) for c in v]
    for row in rows:
        checkpoint({"stage": "checking the kernel vector"})
        s = flint.fmpq_poly(0)
        for x, y in zip(row, vp):
            s += x * y
        if s % phi != 0:  # pragma: no cover (would be a bug in the elimination)
            raise AssertionError("cyclotomic kernel witness failed its check")
    if all(c == (0,) for c in v):  # pragma: no cover
        raise AssertionError("cyclotomic kernel witness is zero")


def exact_rank(entries: Sequence[Sequence[Any]], m: int) -> CyclotomicRank:
    """Rank by exact elimination in ``Q[x]/(Φ_m)``, with a checked kernel vector when deficient.

    Examples
    --------
    >>> r = exact_rank([[[1], [1]], [[0, 1], [0, 1]]], 3)     # rows (1, 1), (ω, ω)
    >>> r.rank, r.witness
    (1, ((1,), (-1,)))

    References
    ----------
    ``thm:evans``, ``lem:one_cycle``.
    """
    m = _check_order(m)
    coeffs, nrows, ncols = _matrix_coeffs(entries)
    phi = cyclotomic_polynomial(m)
    rows = [[reduce_entry(c, m) for c in row] for row in coeffs]
    R, pivots = _rref(rows, phi)
    rank = len(pivots)
    full = rank == min(nrows, ncols)
    witness = side = None
    if rank < ncols and nrows >= ncols:
        witness = _integer_vector(_kernel_vector(R, pivots, ncols, phi), phi.degree())
        _check_kernel(rows, witness, phi)
        side = "right"
    elif not full:
        cols_as_rows = [[rows[i][j] for i in range(nrows)] for j in range(ncols)]
        RT, pivT = _rref(cols_as_rows, phi)
        witness = _integer_vector(_kernel_vector(RT, pivT, nrows, phi), phi.degree())
        _check_kernel(cols_as_rows, witness, phi)
        side = "left"
    return CyclotomicRank(rank=rank, full_rank=full, method="exact", prime=None, witness=witness,
                          witness_side=side, m=m, shape=(nrows, ncols))


def cyclotomic_rank(entries: Sequence[Sequence[Any]], m: int, *, method: str = "auto",
                    modular_attempts: int = 2) -> CyclotomicRank:
    """Exact rank over ``Q(ω_m)``: modular certificate first, exact elimination otherwise.

    Parameters
    ----------
    entries : list of rows
        Entries as integer coefficient lists in powers of ``ω_m`` (or bare ints).
    m : int
        Order of ``ω``, ``1 <= m <= 10000``.
    method : {'auto', 'exact'}
        ``'auto'`` tries ``modular_attempts`` primes ``q ≡ 1 (mod m)`` and accepts only a
        full modular rank (a proof); otherwise, and always with ``'exact'``, it eliminates
        exactly in ``Q[x]/(Φ_m)``.
    modular_attempts : int
        Number of primes tried before the exact fallback.

    Returns
    -------
    CyclotomicRank

    Examples
    --------
    >>> cyclotomic_rank([[1, [0, 1]], [[0, 1], [0, 0, 1]]], 5).rank      # rows (1, ω), (ω, ω²)
    1

    References
    ----------
    ``thm:evans``, ``lem:one_cycle``.
    """
    if method not in ("auto", "exact"):
        raise InvalidArgument(f"method must be 'auto' or 'exact', got {method!r}")
    m = _check_order(m)
    coeffs, nrows, ncols = _matrix_coeffs(entries)
    if method == "auto":
        target = min(nrows, ncols)
        for q in _primes_one_mod(m, max(1, modular_attempts), MODULAR_PRIME_BITS):
            if _nmod_matrix(coeffs, nrows, ncols, m, q).rank() == target:
                return CyclotomicRank(rank=target, full_rank=True, method="modular", prime=q,
                                      witness=None, witness_side=None, m=m, shape=(nrows, ncols))
    return exact_rank(coeffs, m)


def vandermonde_rank(m: int, a: Sequence[int], b: Sequence[int], **kwargs: Any) -> CyclotomicRank:
    """Rank of the generalized Vandermonde ``[ω_m^{a_l b_k}]`` (rows ``b``, columns ``a``).

    Examples
    --------
    >>> vandermonde_rank(5, [0, 1, 2, 3, 4], [0, 1, 2, 3, 4]).full_rank     # the DFT matrix
    True

    References
    ----------
    ``thm:evans``: for prime ``m`` and residues distinct mod ``m`` on both sides every square
    such matrix is invertible.
    """
    return cyclotomic_rank(generalized_vandermonde(m, a, b), m, **kwargs)


def format_cyclotomic(coeffs: Sequence[int], symbol: str = "w", descending: bool = False) -> str:
    """Human-readable ``Σ c_i w^i`` (lowest power first, or highest first with ``descending``).

    Examples
    --------
    >>> format_cyclotomic((1, 0, -2)), format_cyclotomic((0,)), format_cyclotomic((0, -1))
    ('1 - 2*w^2', '0', '-w')
    >>> format_cyclotomic((-2, 0, 1), symbol="x", descending=True)
    'x^2 - 2'
    """
    order = range(len(coeffs) - 1, -1, -1) if descending else range(len(coeffs))
    terms = []
    for i in order:
        c = int(coeffs[i])
        if c == 0:
            continue
        mono = "" if i == 0 else (symbol if i == 1 else f"{symbol}^{i}")
        digits = str(flint.fmpz(abs(c)))        # no int -> str digit limit on computed values
        if mono == "":
            body = digits
        elif abs(c) == 1:
            body = mono
        else:
            body = f"{digits}*{mono}"
        terms.append(("-" if c < 0 else "+", body))
    if not terms:
        return "0"
    out = ("-" if terms[0][0] == "-" else "") + terms[0][1]
    for sign, body in terms[1:]:
        out += f" {sign} {body}"
    return out
