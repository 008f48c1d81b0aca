"""The conditions where a family's answer can change: regular points (Theorem B), the ratio
conditions ``S_{m,F}`` and the rank conditions of the chain matrices (Theorem C).

The conditions where the answer of a family can change (notation and Theorem A of
:mod:`verify.family.structure`).  A point is *regular* when (i) its zero eigenvalue has the
generic multiplicity ``z``, (ii) its eigenvalue-ratio period is the generic ``L`` and (iii)
the chain matrices ``M_R`` of the enumeration (:func:`rank_conditions`) keep their generic
ranks.  **Theorem B**: at a regular point the verdict under every ϖ, hence ``max_varpi``,
equals the generic one.  **Theorem C**: a real point of degree ``<= d`` that is not regular
is a zero of ``c_z`` (singular ``A``), of a ratio condition ``S_{m,F} = Res_ω(Φ_m(ω), F(ω,
p))`` (:func:`ratio_conditions`) for a mixed factor ``F`` and an ``m >= 2`` with ``φ(m)``
bounded by ``d``, or of a rank condition ``D_R`` (a gcd of minors of ``M_R``).

Layer: ``verify.family``, above :mod:`verify.family.structure` (the generic structure),
:mod:`verify.symbolic` (fraction-free elimination, gcds of minors), :mod:`verify.exact.matrices`
and :mod:`verify.systems.parametric`; python-flint only.

The proofs: :doc:`/explanation/families` (section "Deciding a whole family", "Regular points"
and "Computing S_{m,F}").

Examples
--------
>>> from verify.systems.files import load_system
>>> from verify.family.structure import family_structure
>>> s = family_structure(load_system("oscillator_k", allow_parameters=True))
>>> [c.cause for c in ratio_conditions(s, 1)][:2]
['eigenvalue collision', 'eigenvalue ratio of order 2']

References
----------
``assump:consecutiveDOS``; Section IV-B3 (``O_σ(k)``); ``eq:Obs_matrix_DoS``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Sequence

import flint

from verify.exact.expressions import factor_polynomial
from verify.family.polynomials import _by_power, _ctx, _move, _univariate
from verify.family.structure import FamilyStructure
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, InputError, InvalidArgument
from verify.symbolic.elimination import _bareiss, _determinantal_divisor, _normalized
from verify.symbolic.matrices import _poly_mul, polynomial_form
from verify.systems.parametric import ParametricSystem

__all__ = ["DEFAULT_DEGREE", "MAX_DEGREE", "MAX_CHAINS", "RatioCondition", "Condition", "ratio_conditions",
           "rank_conditions", "orders_up_to"]

#: Default algebraic degree ``d`` of the parameter values listed (``--degree``).
DEFAULT_DEGREE = 2
#: Largest accepted ``--degree``.
MAX_DEGREE = 8
#: Most chains the rank-condition enumeration visits before giving up (exit 3).
MAX_CHAINS = 4096

def _validate_degree(degree: Any) -> int:
    if isinstance(degree, bool) or not isinstance(degree, int):
        raise InvalidArgument(f"degree must be an integer, got {degree!r}")
    if not 1 <= degree <= MAX_DEGREE:
        raise InputError(f"degree must be in [1, {MAX_DEGREE}] (algebraic degree of the parameter "
                         f"values listed), got {degree}")
    return degree


def orders_up_to(bound: int) -> list[int]:
    """The integers ``m >= 1`` with ``φ(m) <= bound``, ascending (finite: ``φ(m) >= sqrt(m/2)``).

    >>> orders_up_to(2), len(orders_up_to(4))
    ([1, 2, 3, 4, 6], 9)
    """
    if bound < 1:
        return []
    return [m for m in range(1, 2 * bound * bound + 3) if int(flint.fmpz(m).euler_phi()) <= bound]


def _interpolate(x0: int, ys: list[Any]) -> flint.fmpz_poly:
    """The integer polynomial of degree ``< len(ys)`` with values ``ys`` at ``x0, x0 + 1, ...`` (exact).

    Forward differences ``Δ_j`` (integers), then the Newton form
    ``p(x) = Σ_j Δ_j binom(x - x0, j)`` expanded from the top with one common denominator.

    >>> _interpolate(0, [1, 2, 5, 10])       # x^2 + 1
    x^2 + 1
    """
    d = [int(y) for y in ys]
    diffs = []
    while d:
        checkpoint({"stage": "interpolation"})
        diffs.append(d[0])
        d = [d[i + 1] - d[i] for i in range(len(d) - 1)]
    p = flint.fmpz_poly([diffs[-1]])
    scale = 1
    for j in range(len(diffs) - 2, -1, -1):
        p = p * flint.fmpz_poly([-(x0 + j), 1]) + diffs[j] * scale * (j + 1)
        scale *= j + 1
    q = flint.fmpq_poly(p) / scale
    if q.denom() != 1:
        raise ArithmeticError("internal error: interpolated resultant is not an integer polynomial")
    return q.numer()


@dataclass(frozen=True)
class RatioCondition:
    """One polynomial of Theorem C (a) or (b): the parameters where the structure changes.

    Attributes
    ----------
    kind : {"singular", "collision", "order"}
    order : int or None
        ``m`` (1 for a collision), None for ``singular``.
    polynomial : flint.fmpz_mpoly
        Over ``Z[p]``, nonzero; its zeros contain the points in question.
    """

    kind: str
    order: int | None
    polynomial: flint.fmpz_mpoly

    @property
    def cause(self) -> str:
        if self.kind == "singular":
            return "singular A"
        if self.kind == "zero eigenvalue":
            return "an eigenvalue becomes zero"
        if self.kind == "collision":
            return "eigenvalue collision"
        return f"eigenvalue ratio of order {self.order}"


def _resultant_one_parameter(fixed: flint.fmpz_poly, coeffs: list[flint.fmpz_poly]) -> flint.fmpz_poly:
    """``Res_x(fixed(x), Σ_i coeffs[i](k) x^i)`` as a polynomial in ``k`` (``fixed`` monic, integer).

    Interpolated from ``deg fixed · max deg coeffs[i] + 1`` integer points.
    """
    dk = max((c.degree() for c in coeffs if not c.is_zero()), default=0)
    N = fixed.degree() * max(dk, 0) + 1
    ys = []
    for x in range(N):
        checkpoint({"stage": "ratio conditions: evaluation"})
        g = flint.fmpz_poly([c(x) for c in coeffs])
        ys.append(fixed.resultant(g) if not g.is_zero() else 0)
    return _interpolate(0, ys)


def ratio_conditions(structure: FamilyStructure, degree: int) -> list[RatioCondition]:
    """The polynomials of Theorem C (a) and (b) for points of algebraic degree ``<= degree``.

    ``(a)``: ``c_z`` (unless constant); ``(b)``: for each mixed factor ``F`` (one of each
    reciprocal pair) and every ``m`` with ``φ(m) <= degree · deg_ω F``, the polynomial
    ``S_{m,F}`` (``m = 1``: collisions), nonzero by construction.  Conditions with the same order
    are multiplied into one polynomial.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> from verify.family.structure import family_structure
    >>> s = family_structure(load_system("oscillator_k", allow_parameters=True))
    >>> [(c.cause, str(c.polynomial)) for c in ratio_conditions(s, 1)]
    [('eigenvalue collision', 'k^2 - 4'), ('eigenvalue ratio of order 2', 'k'), ('eigenvalue ratio of order 3', 'k^2 - 1'), ('eigenvalue ratio of order 4', 'k^2 - 2'), ('eigenvalue ratio of order 6', 'k^2 - 3')]
    """
    names = structure.names
    s = len(names)
    ctxP = _ctx(names)
    out: list[RatioCondition] = []
    if not structure.lowest.is_constant():
        kind = "singular" if structure.zero_multiplicity == 0 else "zero eigenvalue"
        out.append(RatioCondition(kind, None, _normalized(structure.lowest)))
    by_order: dict[int, flint.fmpz_mpoly] = {}
    for rf in structure.mixed:
        for m in orders_up_to(degree * rf.degree_w):
            checkpoint({"stage": "ratio conditions", "order": m})
            if rf.G is not None:
                fixed = flint.fmpz_poly.cos_minpoly(m)
                var, poly = s, rf.G
            else:
                fixed = flint.fmpz_poly.cyclotomic(m)
                var, poly = s, rf.F
            if s == 1:
                coeffs = [_univariate(c, 0) for c in _by_power(poly, var, ctxP)]
                res = _resultant_one_parameter(fixed, coeffs)
                cond = ctxP.from_dict({(i,): int(c) for i, c in enumerate(res.coeffs()) if c != 0})
            else:
                ctxX = poly.context()
                fx = ctxX.from_dict({tuple([0] * s + [i]): int(c) for i, c in enumerate(fixed.coeffs())
                                     if c != 0})
                cond = _move(fx.resultant(poly, ctxX.names()[var]), ctxP, list(range(s)) + [None])
            if cond.is_zero():
                raise ArithmeticError(f"internal error: condition of order {m} vanishes identically")
            if cond.is_constant():
                continue
            cond = _squarefree(cond)
            prev = by_order.get(m)
            by_order[m] = cond if prev is None else _squarefree(prev * cond)
    for m in sorted(by_order):
        out.append(RatioCondition("collision" if m == 1 else "order", m, by_order[m]))
    return out


def _squarefree(f: flint.fmpz_mpoly) -> flint.fmpz_mpoly:
    """The product of the distinct irreducible factors (normalized)."""
    _, factors = factor_polynomial(f)
    out = f.context().constant(1)
    for g, _ in factors:
        out = out * _normalized(g)
    return _normalized(out)


@dataclass(frozen=True)
class Condition:
    """A polynomial whose zeros may change the answer, with its causes (irreducible factors later).

    Attributes
    ----------
    polynomial : flint.fmpz_mpoly
    causes : tuple of str
    """

    polynomial: flint.fmpz_mpoly
    causes: tuple


@dataclass
class _Chains:
    """The family 𝓜 of Theorem B: matrices with their generic ranks, and the gcd conditions."""

    matrices: list = field(default_factory=list)        # (rows, generic rank, cause)
    conditions: list = field(default_factory=list)      # Condition
    visited: int = 0
    expanded: int = 0
    merged: int = 0


def _mat_mul(P, Q):
    return _poly_mul(P, Q)


def _chain_text(R: Sequence[int], L: int) -> str:
    if list(R) == [0]:
        return f"unobservable subspace of (C, A^L), L = {L}"
    return f"intersection of U_a for a in {{{', '.join(map(str, R))}}} (L = {L})"


def _record(chains: _Chains, rows, cause: str) -> int:
    D = _determinantal_divisor(rows)
    chains.matrices.append((rows, D.rank, cause))
    for f, _e in D.factors:
        chains.conditions.append(Condition(f, (f"rank drop: {cause}",)))
    return D.rank


def _eval_key(rows, point: list[int]) -> tuple:
    from verify.exact.matrices import nullspace

    M = flint.fmpq_mat(len(rows), len(rows[0]), [flint.fmpq(int(f(*point))) if not f.is_zero() else 0
                                                  for row in rows for f in row])
    N = nullspace(M)
    if N.ncols() == 0:
        return (0,)
    R, r = N.transpose().rref()
    return (r,) + tuple(R.entries())


def rank_conditions(family: ParametricSystem, structure: FamilyStructure, mode: str,
                    *, hash_point: Sequence[int] | None = None) -> _Chains:
    """The family 𝓜 of Theorem B (chain matrices, merges, ``T``) and the gcds of their minors.

    Raises
    ------
    BudgetExhausted
        More than :data:`MAX_CHAINS` chains (or the time limit).
    """
    names = structure.names
    s = len(names)
    PA = structure.PA
    PC, _ = polynomial_form(family.C)
    n = structure.n
    z = structure.zero_multiplicity
    L = structure.period
    chains = _Chains()
    if hash_point is None:
        hash_point = [3 + 2 * i for i in range(s)]
    if mode == "observability" and z > 0:
        rows = [list(r) for r in PC]
        cur = PC
        for _ in range(1, n):
            cur = _mat_mul(cur, PA)
            rows.extend(list(r) for r in cur)
        _record(chains, rows, "observability matrix of (C, A) (A singular)")
        return chains
    if structure.reduced_size == 0:
        return chains                        # nilpotent, reconstructability: nothing can change
    T = None
    if z > 0:                                # reconstructability on Im A^n
        power = PA
        for _ in range(1, n):
            checkpoint({"stage": "rank conditions: A^n"})
            power = _mat_mul(power, PA)
        pivots = _bareiss(power)
        cols = sorted(j for _i, j, _p in pivots)
        if len(cols) != structure.reduced_size:
            raise ArithmeticError("internal error: rank of A^n is not n - z")
        T = [[power[i][j] for j in cols] for i in range(n)]
        _record(chains, T, "basis of Im A^n (invertible part)")
    # E_j = P_C P_A^j for j < L n
    powers = [PC]
    for _ in range(1, L * n):
        checkpoint({"stage": "rank conditions: powers", "period": L})
        powers.append(_mat_mul(powers[-1], PA))
    if T is not None:
        powers = [_mat_mul(E, T) for E in powers]
    blocks = []
    for a in range(L):
        rows = []
        for t in range(n):
            rows.extend(list(r) for r in powers[a + L * t])
        blocks.append(rows)
    width = structure.reduced_size if T is not None else n
    expanded: dict[tuple, list] = {}
    stack = [[0]]
    while stack:
        R = stack.pop()
        chains.visited += 1
        if chains.visited > MAX_CHAINS:
            raise BudgetExhausted(f"the rank-condition enumeration visited more than {MAX_CHAINS} chains "
                                  f"(period L = {L})", {"stage": "rank conditions", "period": L,
                                                         "chains": chains.visited - 1})
        checkpoint({"stage": "rank conditions: chains", "period": L, "chains": chains.visited})
        rows = [r for a in R for r in blocks[a]]
        r = _record(chains, rows, _chain_text(R, L))
        if r == width:
            continue                         # V_R = {0} over K
        key = (R[-1], _eval_key(rows, list(hash_point)))
        for R0, rows0, r0 in expanded.get(key, []):
            if r0 == r:
                stacked = rows + rows0
                if len(_bareiss(stacked)) == r:
                    _record(chains, stacked, f"{_chain_text(R, L)} equals that of {{{', '.join(map(str, R0))}}}")
                    chains.merged += 1
                    break
        else:
            expanded.setdefault(key, []).append((R, rows, r))
            chains.expanded += 1
            for b in range(R[-1] + 1, L):
                stack.append(R + [b])
    return chains


def _factor_table(conditions: Sequence[Condition], names: tuple) -> list[Condition]:
    """Irreducible factors of all conditions, merged by factor, causes kept in order."""
    table: dict[str, tuple[flint.fmpz_mpoly, list]] = {}
    for cond in conditions:
        checkpoint({"stage": "factoring the candidate polynomials"})
        f = cond.polynomial
        if f.is_constant():
            continue
        _, factors = factor_polynomial(f)
        for g, _ in factors:
            g = _normalized(g)
            if g.is_constant():
                continue
            entry = table.setdefault(str(g), (g, []))
            for c in cond.causes:
                if c not in entry[1]:
                    entry[1].append(c)
    return [Condition(g, tuple(c)) for g, c in table.values()]
