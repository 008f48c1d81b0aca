"""Deciding a whole family: the generic verdict under ϖ and every exceptional parameter value.

Layer: ``verify``, above :mod:`verify.symbolic.exceptional` (polynomial forms over ``Z[p]``, fraction-free
elimination, the gcd of minors), :mod:`verify.exact.algebraic` (real algebraic numbers, restriction
of scalars) and :mod:`verify.observability.decide` (the decision at one rational plant, called unchanged on
rational realizations).  Flint only: no SymPy, numpy or python-control.

For a family ``(C(p), A(p))`` over ``K = Q(p)`` (a :class:`verify.systems.parametric.ParametricSystem`)
and a question (observable under at most ϖ consecutive losses, ``assump:consecutiveDOS``, or the
largest such ϖ), this module computes

* the **generic** answer: the verdict of the decision theorem of :mod:`verify.observability.decide` over the
  field ``K`` (Theorem A), obtained, provably, as the verdict of :func:`verify.observability.decide.decide`
  at one *regular* rational point (Theorem B);
* with **one parameter**, the complete list of real values of algebraic degree ``<= d`` in the
  box where the answer differs (Theorem C and the Corollary), each decided exactly at the point
  (restriction of scalars, then :func:`verify.observability.decide.decide_with_max_varpi`);
* with **several parameters**, the hypersurfaces on which the answer can differ, factored,
  each with its cause (no enumeration of points).

Notation
--------
Write ``A = P_A/δ_A`` and ``C = P_C/δ_C`` with ``P_A, P_C`` over ``Z[p]`` (polynomial forms,
:func:`verify.symbolic.exceptional.polynomial_form`).  A point ``p_0`` is a point of the family when no
denominator of ``A``, ``B`` or ``C`` vanishes there (the *poles* are not points of the family:
they are excluded from every list, and the reason names them); there ``A(p_0)`` and
``P_A(p_0)`` differ by the nonzero factor ``δ_A(p_0)``, so they have the same eigenvalue
ratios, kernels and ranks, and the rows ``P_C P_A^j`` span, block by block, what the rows
``C A^j`` span.  Let ``χ(λ) = det(λI - P_A) ∈ Z[p][λ]`` (monic), ``z`` the largest power of
``λ`` dividing it, ``χ̃ = χ/λ^z``, ``n' = n - z`` and ``c_z = χ̃(0) ≢ 0``.  Let

    ``R(ω) = Res_λ(χ̃(λ), χ̃(ωλ)) ∈ Z[p][ω]``.

Since ``χ̃`` is monic, ``R = ∏_{i,j} (ω λ_i - λ_j)`` over its roots ``λ_i`` (in an algebraic
closure of ``K``), and the same identity holds at every point ``p_0`` with the roots of
``χ̃(λ, p_0)``: the Sylvester matrix specializes and ``χ̃`` stays monic.  Factor ``R`` over
``Z[p, ω]``.  Its factors free of ``p`` that are cyclotomic, ``Φ_m`` with ``m >= 2``, are the
*generic orders*; ``L`` is their least common multiple (1 if none).  The other factors are
``ω - 1`` (the pairs ``i = j`` and generically equal eigenvalues), ``p``-free non-cyclotomic
ones (a constant ratio such as 2: never a root of unity), factors free of ``ω``, and the
*mixed* factors ``F`` (involving both).

**Theorem A (the generic structure).**  Over the algebraic closure of ``K`` the
eigenvalue-ratio period of ``A`` is ``L``, and the decision theorem of :mod:`verify.observability.decide`
holds over ``K`` with this period: for invertible ``A`` (and, in reconstructability mode, on
the invertible part ``S = Im A^n``) the pair is not observable under ϖ iff some
``R ⊆ Z_L`` with ``0 ∈ R`` and cyclic gaps ``<= ϖ + 1`` has ``V_R = ∩_{a ∈ R} U_a ≠ {0}``.

*Proof.*  A ratio ``λ_i/λ_j`` of nonzero eigenvalues that is a root of unity is a primitive
``m``-th root ``ζ ∈ Q̄``.  ``Φ_m`` stays irreducible over ``K`` (``K`` is purely transcendental
over ``Q``, so ``Q`` is algebraically closed in ``K``), so ``R(ζ) = 0`` gives ``Φ_m | R`` in
``K[ω]``, and by Gauss's lemma ``Φ_m`` is an irreducible factor in ``Z[p, ω]``; conversely
such a factor gives a pair with ratio ``ζ``, of distinct eigenvalues when ``m >= 2``.  The proof
of the theorem in :mod:`verify.observability.decide` uses only that ``A^L`` is non-degenerate and
Skolem-Mahler-Lech, which holds over every field of characteristic 0.  ∎

The verdict over ``K`` for every ϖ, hence ``max_varpi`` over ``K``, is the *generic* answer.

Regular points
--------------
The decision at a point involves three kinds of data, and each can only change on a
polynomial condition.  The *chain matrices*: for ``R = {0 = r_0 < r_1 < ...} ⊆ Z_L``,
``M_R`` stacks the rows ``P_C P_A^{a + L t}`` for ``a ∈ R`` and ``t < n``, times ``T``, where
``T = I`` except in reconstructability mode with ``z > 0``, where ``T`` is ``n'`` columns of
``P_A^n`` that are independent over ``K`` (a basis of ``Im A^n`` over ``K``).  By
Cayley-Hamilton for ``A^L``, ``ker M_R`` is ``V_R`` (in the coordinates of ``T``).

The **enumeration** (:func:`rank_conditions`) visits chains depth first (children of ``R``:
``R ∪ {b}``, ``b > max R``), and for each visited ``R`` computes ``r_R = rank_K M_R`` and the
gcd ``D_R`` of its ``r_R x r_R`` minors (:func:`verify.symbolic.exceptional.determinantal_divisor`).  It
does not expand ``R`` when ``V_R = {0}`` over ``K``, nor when an earlier expanded chain
``R_0`` with ``max R_0 = max R`` has the same subspace over ``K``: verified exactly as
``rank_K [M_R; M_{R_0}] = r_R = r_{R_0}``, and then the gcd of the minors of the stacked matrix
is recorded as well.  The family ``𝓜`` is: every visited ``M_R``, every such stacked matrix,
``T``; in observability mode with ``z > 0`` it is ``{O(C, A)}`` alone.  It is finite and
explicit: at most ``2^{L-1}`` chains (the enumeration stops with exit 3 beyond
:data:`MAX_CHAINS`).

A point ``p_0`` of the family is **regular** when

(i)   ``c_z(p_0) ≠ 0``;
(ii)  every root-of-unity ratio of two nonzero eigenvalues of ``A(p_0)`` has an order
      dividing ``L``;
(iii) ``rank M(p_0) = rank_K M`` for every ``M ∈ 𝓜``.

(Under (i), the generic orders persist: ``Φ_m | R`` gives ``R(ζ_m, p_0) = 0``, a pair of
nonzero eigenvalues with ratio ``ζ_m``; so (ii) says exactly that the period of ``A(p_0)`` is
``L``.)

**Theorem B (regular points have the generic answer).**  At a regular point the verdict under
every ϖ, hence ``max_varpi``, equals the generic one.

*Proof.*  *Observability mode, z > 0.*  ``det A ≡ 0``, so ``A(p_0)`` is singular at every point
and over ``K``; by :mod:`verify.observability.decide` the pair is then not observable for ``ϖ >= 1`` and, for
``ϖ = 0``, observable iff ``O(C, A)`` has rank ``n`` -- at ``p_0`` and over ``K`` alike by
(iii).  *Otherwise.*  By (i) ``z(p_0) = z`` (the coefficients of ``λ^j``, ``j < z``, vanish
identically): in observability mode (``z = 0``) ``A(p_0)`` is invertible; in reconstructability
mode ``dim Im A(p_0)^n = n - z = n'``, the columns of ``T(p_0)`` lie in ``Im A(p_0)^n`` and are
independent by (iii), so they span it; as over ``K``.  The restriction of ``A(p_0)`` to that
space is invertible and has the nonzero eigenvalues of ``A(p_0)``, so by (ii) its power ``L``
is non-degenerate (if ``μ_1 ≠ μ_2`` were eigenvalues of the ``L``-th power with a root-of-unity
ratio, preimages ``λ_i, λ_j`` would have a root-of-unity ratio, of order ``m | L``, whence
``μ_1 = μ_2``).  The theorem of :mod:`verify.observability.decide` (any ``L`` with a non-degenerate power
works) decides at ``p_0`` with the subspaces ``V_R(p_0) = ker M_R(p_0)``, and over ``K`` with
``V_R = ker_K M_R``.  It remains to show ``dim V_R(p_0) = dim_K V_R`` for *every* chain ``R``;
then the chains with nonzero ``V_R`` are the same and so are the verdicts, for every ϖ.
For a visited chain this is (iii).  Below a chain with ``V_R = {0}`` over ``K`` both sides are
0 (``V_{R ∪ S}(p_0) ⊆ V_R(p_0) = {0}``).  If a chain ``R'`` was not expanded because of
``R_0``: by (iii) ``M_{R'}(p_0)``, ``M_{R_0}(p_0)`` and the stack have the same rank, so the
kernel of the stack, contained in both kernels, equals both: ``V_{R'}(p_0) = V_{R_0}(p_0)``;
then for ``S ⊆ (max R', L)``, ``V_{R' ∪ S}(p_0) = V_{R_0 ∪ S}(p_0)`` and, over ``K``,
``V_{R' ∪ S} = V_{R_0 ∪ S}``: the claim for ``R' ∪ S`` follows from the claim for
``R_0 ∪ S``.  The depth-first order visits the whole subtree of ``R_0`` before ``R'`` (which is
not in it: same maximum), so the first non-expanded prefix of ``R_0 ∪ S``, if any, was visited
before ``R'``: induction on the visiting index of the first non-expanded prefix.  ∎

**Theorem C (where the irregular points are).**  Let ``p_0`` be a real point of the family
generating a number field of degree ``<= d``.  If ``p_0`` is not regular, it is a zero of

(a) ``c_z`` (``det P_A`` when ``z = 0``: *singular A*); or
(b) ``S_{m,F} = Res_ω(Φ_m(ω), F(ω, p))`` for a mixed factor ``F`` of ``R`` and an ``m >= 2``
    with ``φ(m) <= d · deg_ω F`` (*eigenvalue ratio of order m*; in particular
    ``φ(m) <= d n'(n' - 1)``); or
(c) the gcd ``D`` of the ``r x r`` minors of some ``M ∈ 𝓜``, ``r = rank_K M`` (*rank drop*),
    when there is one parameter; with several, the rank of ``M`` drops exactly on
    ``V(D) ∪ V(J_M)`` with ``V(J_M)`` of codimension ``>= 2`` (Theorem 4 of
    :mod:`verify.symbolic.exceptional`).

*Proof.*  (c): Theorem 3 of :mod:`verify.symbolic.exceptional` (``Q[k]`` is a PID: the minors generate
``(D)``), at any real algebraic point.  (b): assume (i) holds and (ii) fails: a ratio
``ζ = λ_i/λ_j`` at ``p_0`` is a primitive ``m``-th root of unity with ``m ∤ L``.  Then
``R(ζ, p_0) = 0`` and some irreducible factor ``f`` of ``R`` vanishes at ``(ζ, p_0)``.  It is
not ``ω - 1`` nor a generic ``Φ_{m'}`` (``m' | L``; ``ζ`` is a root of ``Φ_m`` only), nor a
``p``-free non-cyclotomic factor (its roots are not roots of unity), nor free of ``ω`` (then
``R(ω, p_0) ≡ 0``, so some ``ω λ_i - λ_j ≡ 0``, ``λ_i = λ_j = 0`` and ``c_z(p_0) = 0``).  So
``f = F`` is mixed.  With one parameter ``F(ω, p_0) ≢ 0`` (else the minimal polynomial of
``p_0`` would divide every ``ω``-coefficient of the irreducible ``F``), so ``ζ`` has degree
``<= deg_ω F`` over ``Q(p_0)`` and ``φ(m) = [Q(ζ):Q] <= [Q(p_0, ζ):Q] <= d deg_ω F``; and
``S_{m,F}(p_0) = ∏_{ζ'} F(ζ', p_0) = 0`` (``Φ_m`` is monic, so the resultant specializes).
(With several parameters ``F(ω, p_0) ≡ 0`` can happen on a set of codimension ``>= 2``: the
``ω``-coefficients of ``F`` have no common factor.)  ∎

*Collisions* (``m = 1``, ``S_{1,F} = F(1, p)``: two generically distinct eigenvalues become
equal) never break regularity (``1 | L``); they are candidates anyway, as the issue asks.

**Corollary (completeness, one parameter).**  Every real value of degree ``<= d`` in the box,
off the poles, where the verdict (``--varpi``) or ``max_varpi`` differs from the generic one is
a root of a candidate polynomial of Theorem C; every such root of degree ``<= d`` is decided
exactly at the point (restriction of scalars, :mod:`verify.exact.algebraic`, then
:func:`verify.observability.decide.decide_with_max_varpi`), so the list is *exactly* the set where the answer
differs.  Roots of degree ``> d`` are candidates without a verdict (``higher_degree``; listed
up to degree :data:`MAX_LISTED_DEGREE`).  Points of degree ``> d`` may be exceptional for orders
``m`` beyond the bound: no claim is made about them.

**The generic answer is computed** (:func:`decide_family`) as the answer of
:func:`verify.observability.decide.decide_with_max_varpi` at a rational point ``p*`` in the box shown
regular: one parameter, ``p*`` is no root of a candidate polynomial (then (i)-(iii) hold by
Theorem C with ``d = 1``); several, (i) and (iii) are checked by exact evaluation and rank
computations at ``p*``.  In both cases (ii) is checked directly: the period found by
:func:`verify.observability.decide.decide` at ``p*`` must be ``L`` (a mismatch is an internal error).  By
Theorem B that is the answer over ``K``.

Computing ``S_{m,F}`` (:func:`ratio_conditions`)
------------------------------------------------
A mixed factor ``F`` is either *self-reciprocal* (``ω^D F(1/ω) = ±F``; then the sign is ``+``
and ``D = 2e`` is even, else ``ω ∓ 1`` would divide ``F``) or its reciprocal is another factor
with the same roots ``ζ`` replaced by ``ζ^{-1}`` (also primitive), whose conditions are the same
and are computed once.  A self-reciprocal ``F`` is ``ω^e G(ω + 1/ω)`` (write
``ω^j + ω^{-j} = D_j(u)``, ``D_0 = 2``, ``D_1 = u``, ``D_{j+1} = u D_j - D_{j-1}``), and for
``m >= 1`` the primitive ``m``-th roots map onto the roots of ``ψ_m``, the monic minimal
polynomial of ``2 cos(2π/m)`` (flint ``cos_minpoly``), so ``S_{m,F}`` has the roots of
``Res_u(ψ_m, G)`` (degree ``φ(m)/2`` instead of ``φ(m)``).  With one parameter the
resultant, a polynomial of degree ``<= deg ψ · deg_k G`` (Sylvester: the coefficients of
``ψ`` are constants), is interpolated exactly from that many plus one integer points, each a
univariate flint resultant (``ψ`` monic: ``Res(ψ, g) = ∏ g(u_i)`` whatever the degree of
``g``); this is about ten times faster than the bivariate resultant.  Several parameters use
flint's ``fmpz_mpoly.resultant``.

Examples
--------
>>> from verify.systems.files import load_system
>>> from verify.family.decide import decide_family
>>> fam = load_system("oscillator_k", allow_parameters=True)
>>> res = decide_family(fam, degree=1)
>>> res.generic.max_varpi, res.generic.period
('unbounded', 1)
>>> [(p.value.value_text("k"), p.max_varpi) for p in res.points]
[('-1', 1), ('0', 0), ('1', 1)]
>>> sorted({h.value.decimal(6) for h in res.higher_degree})[:2]
['-1.41421', '-1.73205']

References
----------
``assump:consecutiveDOS``; Section IV-B3 (``O_σ(k)``); ``eq:Obs_matrix_DoS``.
R. M. Jungers, A. Kundu, W. P. M. H. Heemels, IEEE TAC 63(10), 2018 (the decision problem);
C. Lech, *A note on recurring series*, Ark. Mat. 2 (1953) (Skolem-Mahler-Lech in
characteristic 0).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Sequence

import flint

from verify.exact.algebraic import RealAlgebraic, real_roots
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, InputError, InvalidArgument
from verify.exact.expressions import factor_polynomial
from verify.symbolic.exceptional import _bareiss, _determinantal_divisor, _to_z, point_text, polynomial_form
from verify.systems.parametric import ParametricSystem

__all__ = [
    "DEFAULT_DEGREE",
    "MAX_DEGREE",
    "MAX_LISTED_DEGREE",
    "MAX_CHAINS",
    "FamilyStructure",
    "RatioCondition",
    "Condition",
    "family_structure",
    "ratio_conditions",
    "rank_conditions",
    "orders_up_to",
    "GenericAnswer",
    "ExceptionalPoint",
    "Candidate",
    "FamilyDecision",
    "decide_family",
    "realization_at",
    "family_document",
    "structure_document",
]

#: Default algebraic degree ``d`` of the parameter values listed (``--degree``).
DEFAULT_DEGREE = 2
#: Largest accepted ``--degree``.
MAX_DEGREE = 8
#: Candidate factors of degree in ``(d, MAX_LISTED_DEGREE]`` have their real roots listed as
#: ``higher_degree`` candidates; larger factors are only counted (``unlisted_factors``).
MAX_LISTED_DEGREE = 16
#: Most chains the rank-condition enumeration visits before giving up (exit 3).
MAX_CHAINS = 4096

_L, _W, _U = "_l", "_w", "_u"      # auxiliary variables (parameter names cannot start with _)


# ----------------------------------------------------------------------------- polynomials

def _ctx(names: Sequence[str]) -> flint.fmpz_mpoly_ctx:
    return flint.fmpz_mpoly_ctx.get(tuple(names), "lex")


def _move(f: flint.fmpz_mpoly, target: flint.fmpz_mpoly_ctx, index: Sequence[int | None]) -> flint.fmpz_mpoly:
    """``f`` in another context: variable ``i`` of ``f`` becomes variable ``index[i]`` of ``target``.

    ``index[i] = None`` requires the exponent of variable ``i`` to be 0 in every term.
    """
    width = target.nvars()
    out: dict[tuple, int] = {}
    for monom, c in f.to_dict().items():
        e = [0] * width
        for i, x in enumerate(monom):
            if x:
                j = index[i]
                if j is None:
                    raise ArithmeticError("internal error: dropping a variable that occurs")
                e[j] += x
        key = tuple(e)
        out[key] = out.get(key, 0) + int(c)
    return target.from_dict({k: v for k, v in out.items() if v})


def _normalized(f: flint.fmpz_mpoly) -> flint.fmpz_mpoly:
    """Primitive, positive leading coefficient (a canonical associate over Z)."""
    if f.is_zero():
        return f
    _, prim = f.primitive()
    return -prim if prim.leading_coefficient() < 0 else prim


def _univariate(f: flint.fmpz_mpoly, var: int) -> flint.fmpz_poly:
    """A polynomial in the single variable ``var`` (all others absent) as ``fmpz_poly``."""
    degs = f.degrees()
    coeffs = [0] * (int(degs[var]) + 1 if not f.is_zero() else 1)
    for monom, c in f.to_dict().items():
        if any(x for i, x in enumerate(monom) if i != var):
            raise ArithmeticError("internal error: not univariate")
        coeffs[monom[var]] += int(c)
    return flint.fmpz_poly(coeffs)


def _by_power(f: flint.fmpz_mpoly, var: int, target: flint.fmpz_mpoly_ctx) -> list[flint.fmpz_mpoly]:
    """Coefficients of ``f`` as a polynomial in variable ``var``, in ``target`` (that variable dropped)."""
    deg = int(f.degrees()[var]) if not f.is_zero() else 0
    parts: list[dict] = [{} for _ in range(deg + 1)]
    for monom, c in f.to_dict().items():
        key = tuple(x for i, x in enumerate(monom) if i != var)
        parts[monom[var]][key] = parts[monom[var]].get(key, 0) + int(c)
    return [target.from_dict(p) for p in parts]


def _primitive_poly(p: flint.fmpz_poly) -> flint.fmpz_poly:
    content = flint.fmpz(0)
    for c in p.coeffs():
        content = content.gcd(c)
    if content == 0:
        return p
    if p.leading_coefficient() < 0:
        content = -content
    return flint.fmpz_poly([c // content for c in p.coeffs()])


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


# ----------------------------------------------------------------------------- structure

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


@dataclass(frozen=True)
class _RatioFactor:
    F: flint.fmpz_mpoly              # over names + (_w,)
    degree_w: int
    G: flint.fmpz_mpoly | None       # over names + (_u,), when F is self-reciprocal
    exponent: int


@dataclass(frozen=True)
class FamilyStructure:
    """Generic eigenvalue structure of a family (Theorem A) and what the conditions need.

    Attributes
    ----------
    names : tuple of str
    n : int
    charpoly : flint.fmpz_mpoly
        ``χ(λ) = det(λI - P_A)`` over ``names + ("_l",)``.
    zero_multiplicity : int
        ``z``.
    lowest : flint.fmpz_mpoly
        ``c_z = χ̃(0)`` over ``Z[p]``.
    orders : tuple of int
        Generic orders ``m >= 2`` (the ``p``-free cyclotomic factors ``Φ_m`` of ``R``).
    period : int
        ``L`` = lcm of ``orders`` (1 if none).
    constant_ratios : tuple of flint.fmpz_poly
        ``p``-free non-cyclotomic factors of ``R`` (constant ratios that are not roots of unity).
    mixed : tuple
        The mixed factors, one of each reciprocal pair.
    ratio_polynomial : flint.fmpz_mpoly
        ``R`` over ``names + ("_w",)``.
    """

    names: tuple
    n: int
    charpoly: flint.fmpz_mpoly
    zero_multiplicity: int
    lowest: flint.fmpz_mpoly
    orders: tuple
    period: int
    constant_ratios: tuple
    mixed: tuple
    ratio_polynomial: flint.fmpz_mpoly
    PA: list = field(repr=False, default_factory=list)

    @property
    def reduced_size(self) -> int:
        """``n' = n - z``, the number of nonzero eigenvalues (with multiplicity)."""
        return self.n - self.zero_multiplicity

    def charpoly_text(self) -> str:
        """``χ`` written in ``lambda`` and the parameters, powers of ``lambda`` first."""
        s = len(self.names)
        ctx = _ctx((_L,) + self.names)
        return str(_move(self.charpoly, ctx, list(range(1, s + 1)) + [0])).replace(_L, "lambda")

    def distinct_nonzero_eigenvalues(self) -> int:
        """Number of distinct nonzero eigenvalues over the algebraic closure of ``K``."""
        ctx = _ctx(self.names + (_L,))
        chi = _reduced_charpoly(self.charpoly, self.zero_multiplicity, ctx, len(self.names))
        if chi.degrees()[len(self.names)] == 0:
            return 0
        _, factors = factor_polynomial(chi)
        return sum(int(f.degrees()[len(self.names)]) for f, _ in factors)


def _reduced_charpoly(chi: flint.fmpz_mpoly, z: int, ctx: flint.fmpz_mpoly_ctx, lam: int) -> flint.fmpz_mpoly:
    out = {}
    for monom, c in chi.to_dict().items():
        e = list(monom)
        e[lam] -= z
        out[tuple(e)] = int(c)
    return ctx.from_dict(out)


def _charpoly(PA: list[list[flint.fmpz_mpoly]], names: tuple) -> flint.fmpz_mpoly:
    """``det(λI - P_A)`` over ``names + (_l,)`` by fraction-free elimination (monic in λ)."""
    n = len(PA)
    ctx = _ctx(names + (_L,))
    lam = ctx.gen(len(names))
    index = list(range(len(names)))
    rows = []
    for i in range(n):
        row = []
        for j in range(n):
            e = -_move(PA[i][j], ctx, index)
            if i == j:
                e = e + lam
            row.append(e)
        rows.append(row)
    pivots = _bareiss(rows)
    if len(pivots) != n:
        raise ArithmeticError("internal error: det(lambda I - A) vanished")
    det = pivots[-1][2]
    lead = _by_power(det, len(names), _ctx(names))[-1]
    if lead.is_constant() and int(lead.leading_coefficient()) == -1:
        det = -det
    return det


def family_structure(family: ParametricSystem) -> FamilyStructure:
    """Characteristic polynomial, zero eigenvalues, the ratio polynomial ``R`` and its factors.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> s = family_structure(load_system("oscillator_k", allow_parameters=True))
    >>> s.charpoly_text(), s.period, s.orders, s.zero_multiplicity
    ('lambda^2 - lambda*k + 1', 1, (), 0)
    """
    names = tuple(family.parameter_names)
    s = len(names)
    PA, _ = polynomial_form(family.A)
    checkpoint({"stage": "characteristic polynomial"})
    chi = _charpoly(PA, names)
    ctxP = _ctx(names)
    coeffs = _by_power(chi, s, ctxP)
    z = next(j for j, c in enumerate(coeffs) if not c.is_zero())
    lowest = coeffs[z]
    n = len(PA)
    nred = n - z
    ctxW = _ctx(names + (_W,))
    orders: list[int] = []
    constants: list[flint.fmpz_poly] = []
    mixed: list[_RatioFactor] = []
    if nred == 0:
        R = ctxW.constant(1)
    else:
        ctxLW = _ctx(names + (_L, _W))
        chi_t = _move(_reduced_charpoly(chi, z, _ctx(names + (_L,)), s), ctxLW, list(range(s + 1)))
        gens = ctxLW.gens()
        scaled = chi_t.compose(*gens[:s], gens[s] * gens[s + 1], gens[s + 1])
        checkpoint({"stage": "ratio polynomial (resultant)"})
        R = _move(chi_t.resultant(scaled, _L), ctxW, list(range(s)) + [None, s])
        checkpoint({"stage": "ratio polynomial (factorization)"})
        _, factors = factor_polynomial(R)
        seen: set[str] = set()
        for f, e in factors:
            f = _normalized(f)
            degs = f.degrees()
            if degs[s] == 0:
                continue                                 # free of omega: covered by c_z
            if all(degs[i] == 0 for i in range(s)):
                u = _univariate(f, s)
                if u.degree() == 1 and u == flint.fmpz_poly([-1, 1]):
                    continue                             # omega - 1: the trivial factor
                m = int(u.is_cyclotomic())
                if m >= 2:
                    orders.append(m)
                elif m != 1:
                    constants.append(u)
                continue
            key = str(f)
            if key in seen:
                continue
            rec = _reciprocal(f, s)
            seen.add(key)
            self_rec = rec == f
            if not self_rec:
                seen.add(str(rec))
            G = _half_angle(f, s, names) if self_rec else None
            mixed.append(_RatioFactor(f, int(degs[s]), G, int(e)))
    period = 1
    for m in orders:
        period = period * m // math.gcd(period, m)
    return FamilyStructure(names, n, chi, z, lowest, tuple(sorted(orders)), period, tuple(constants),
                           tuple(mixed), R, PA)


def _reciprocal(f: flint.fmpz_mpoly, w: int) -> flint.fmpz_mpoly:
    """``ω^D f(1/ω)`` normalized (``D = deg_ω f``)."""
    D = int(f.degrees()[w])
    out = {}
    for monom, c in f.to_dict().items():
        e = list(monom)
        e[w] = D - e[w]
        out[tuple(e)] = int(c)
    return _normalized(f.context().from_dict(out))


def _half_angle(f: flint.fmpz_mpoly, w: int, names: tuple) -> flint.fmpz_mpoly:
    """``G`` with ``f(ω) = ω^e G(ω + 1/ω)`` for a self-reciprocal ``f`` of ``ω``-degree ``2e``."""
    D = int(f.degrees()[w])
    if D % 2:
        raise ArithmeticError("internal error: self-reciprocal factor of odd degree")
    e = D // 2
    ctxP = _ctx(names)
    ctxU = _ctx(names + (_U,))
    a = _by_power(f, w, ctxP)               # a[i] = coefficient of omega^i
    s = len(names)
    u = ctxU.gen(s)
    lift = list(range(s))
    # D_0 = 2, D_1 = u, D_{j+1} = u D_j - D_{j-1}
    dick = [ctxU.constant(2), u]
    while len(dick) <= e:
        dick.append(u * dick[-1] - dick[-2])
    G = _move(a[e], ctxU, lift)
    for j in range(1, e + 1):
        G = G + _move(a[e + j], ctxU, lift) * dick[j]
    # exact check f = omega^e G(omega + 1/omega), i.e. omega^e G = sum_i a_i omega^i after
    # substituting u -> omega + 1/omega: compare a_{e+j} = a_{e-j}, the only requirement
    if any(not (a[e + j] - a[e - j]).is_zero() for j in range(1, e + 1)):
        raise ArithmeticError("internal error: factor is not self-reciprocal")
    return G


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


# ----------------------------------------------------------------------------- rank conditions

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
    from verify.symbolic.exceptional import _poly_mul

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


# ----------------------------------------------------------------------------- the decision

@dataclass(frozen=True)
class GenericAnswer:
    """The generic verdict (Theorem A) and how it was obtained (Theorem B).

    Attributes
    ----------
    verdict : str
        Of the question asked (at ``varpi``, or at ``max_varpi + 1`` for ``--max-varpi``).
    max_varpi : int or str
    period : int
        ``L``.
    point : dict of str to RealAlgebraic
        The regular rational point ``p*`` where it was decided.
    decision : verify.observability.decide.Decision
    A, C : flint.fmpq_mat
        The plant at ``p*``.
    """

    verdict: str
    max_varpi: Any
    period: int
    point: dict
    decision: Any
    A: Any
    C: Any


@dataclass(frozen=True)
class Candidate:
    """A real root of a candidate polynomial (Theorem C), with the causes of its factor."""

    value: RealAlgebraic
    causes: tuple


@dataclass(frozen=True)
class ExceptionalPoint:
    """A parameter value where the answer differs from the generic one, decided exactly."""

    value: RealAlgebraic
    causes: tuple
    verdict: str
    max_varpi: Any
    decision: Any
    A: Any
    C: Any


@dataclass
class FamilyDecision:
    """Result of :func:`decide_family`.

    Attributes
    ----------
    family : ParametricSystem
    mode : str
    varpi : int or None
        None for the ``max_varpi`` question.
    degree : int
    structure : FamilyStructure
    generic : GenericAnswer
    points : list of ExceptionalPoint
        One parameter: every value of degree ``<= degree`` where the answer differs (complete).
    higher_degree : list of Candidate
        One parameter: candidate roots of degree in ``(degree, MAX_LISTED_DEGREE]``, no verdict.
    conditions : list of Condition
        Several parameters: the irreducible candidate factors with their causes.
    statistics : dict
    complete : bool
    reason : str
    """

    family: ParametricSystem
    mode: str
    varpi: int | None
    degree: int
    structure: FamilyStructure
    generic: GenericAnswer
    points: list
    higher_degree: list
    conditions: list
    statistics: dict
    complete: bool
    reason: str

    def _question(self) -> str:
        return "max_varpi" if self.varpi is None else f"varpi = {self.varpi}"

    def __repr__(self) -> str:
        g = self.generic
        answer = f"max_varpi {g.max_varpi}" if self.varpi is None else g.verdict
        points = ", ".join(f"{self.family.parameter_names[0]} = {p.value}: "
                           + (f"max_varpi {p.max_varpi}" if self.varpi is None else p.verdict)
                           for p in self.points)
        rest = f"; exceptional {points}" if self.points else (
            f"; {len(self.conditions)} candidate condition(s)" if self.conditions else "; no exceptional value")
        return (f"FamilyDecision({self.family.name!r}, {self.mode}, {self._question()}: generic "
                f"{answer}{rest}{'' if self.complete else '; NOT complete'})")

    def _repr_html_(self) -> str:
        import html

        g = self.generic
        name = self.family.parameter_names[0] if self.family.parameter_names else "p"
        head = (f"<p><b>{html.escape(self.family.name)}</b>, {self.mode}, {self._question()}: generic "
                f"answer <b>{html.escape(str(g.verdict if self.varpi is not None else g.max_varpi))}"
                f"</b> (period L = {g.period}){'' if self.complete else ', <b>not complete</b>'}</p>")
        rows = "".join(f"<tr><td>{html.escape(name)} = {html.escape(str(p.value))}</td>"
                       f"<td>{html.escape(str(p.verdict if self.varpi is not None else p.max_varpi))}</td>"
                       f"<td>{html.escape(', '.join(map(str, p.causes)))}</td></tr>" for p in self.points)
        table = (f"<table><tr><th>exceptional value</th><th>answer</th><th>causes</th></tr>{rows}</table>"
                 if rows else "<p>no exceptional value of degree &le; "
                 f"{self.degree}</p>")
        return head + table


def realization_at(family: ParametricSystem, point: dict) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    """``(A, C)`` of the rational realization at a point: :meth:`ParametricSystem.at` (restriction of
    scalars at an algebraic point; InputError at a pole).

    >>> from verify.systems.files import load_system
    >>> fam = load_system("oscillator_k", allow_parameters=True)
    >>> A, C = realization_at(fam, fam.point("k=root:k^2-2:1.41:1.42"))
    >>> A.nrows(), C.nrows()
    (4, 2)
    """
    system = family.at(point)               # InputError at a pole of A, B or C
    return system.A, system.C


def _validate_degree(degree: Any) -> int:
    if isinstance(degree, bool) or not isinstance(degree, int):
        raise InvalidArgument(f"degree must be an integer, got {degree!r}")
    if not 1 <= degree <= MAX_DEGREE:
        raise InputError(f"degree must be in [1, {MAX_DEGREE}] (algebraic degree of the parameter "
                         f"values listed), got {degree}")
    return degree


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


def _pole_factors(family: ParametricSystem, names: tuple) -> list[flint.fmpz_mpoly]:
    ctx = _ctx(names)
    out = []
    for f in family.denominators():
        scale = 1
        for c in f.coeffs():
            scale = scale * int(c.q) // math.gcd(scale, int(c.q))
        out.append(_normalized(_to_z(f, scale, ctx)))
    return out


def _question_key(varpi: int | None, decision: Any, best: Any) -> Any:
    return best if varpi is None else decision.verdict


def _decide_point(A, C, varpi, mode, budget, progress):
    from verify.observability.decide import decide_with_max_varpi

    return decide_with_max_varpi(A, C, varpi, mode, budget=budget, progress=progress)


def _sample_rationals(param) -> list[Fraction]:
    """Rationals of the parameter's box to try as the generic point (simple ones first)."""
    values = []
    lo, hi = param.min, param.max
    if lo is not None and hi is not None:
        values.append((lo + hi) / 2)
        values.extend(lo + (hi - lo) * Fraction(j, 37) for j in range(1, 37))
    base = [Fraction(1, 3), Fraction(2, 7), Fraction(-3, 5), Fraction(5, 11), Fraction(7, 3),
            Fraction(-11, 13), Fraction(13, 17), Fraction(1, 2), Fraction(0), Fraction(1)]
    values.extend(base + [Fraction(j, 97) for j in range(-300, 301, 7)])
    for bound, sign in ((lo, 1), (hi, -1)):
        if bound is not None:
            values.extend(bound + sign * Fraction(j, 7) for j in range(1, 30))
            values.append(bound)
    out = []
    for v in values:
        if param.contains(v) and v not in out:
            out.append(v)
    return out


def _q(v: Fraction) -> flint.fmpq:
    return flint.fmpq(v.numerator, v.denominator)


def _value_q(f: flint.fmpz_mpoly, point: list[Fraction]) -> flint.fmpq:
    total = flint.fmpq(0)
    for monom, c in f.to_dict().items():
        term = flint.fmpq(int(c))
        for x, e in zip(point, monom):
            if e:
                term *= _q(x) ** int(e)
        total += term
    return total


def _rank_at_q(rows, point: list[Fraction]) -> int:
    M = flint.fmpq_mat(len(rows), len(rows[0]), [_value_q(f, point) for row in rows for f in row])
    return M.rank()


def _generic_point(family, structure, factors, chains, poles) -> dict:
    """A rational point of the box, off the poles and every candidate factor, with generic ranks."""
    import itertools

    params = family.parameters
    names = structure.names
    lists = [_sample_rationals(p) for p in params]
    tried = 0
    for combo in itertools.product(*lists):
        tried += 1
        checkpoint({"stage": "generic point", "tried": tried})
        if tried > 20000:
            break
        pt = list(combo)
        if any(_value_q(f, pt) == 0 for f in poles):
            continue
        if any(_value_q(c.polynomial, pt) == 0 for c in factors):
            continue
        if len(names) > 1:
            if _value_q(structure.lowest, pt) == 0:
                continue
            if any(_rank_at_q(rows, pt) != r for rows, r, _ in chains.matrices):
                continue
        return {name: RealAlgebraic.from_rational(v) for name, v in zip(names, pt)}
    raise BudgetExhausted("no regular rational point found in the box among the sample points "
                          "(the box may be a single exceptional point)", {"stage": "generic point"})


def decide_family(family: ParametricSystem, varpi: int | None = None, mode: str = "observability",
                  degree: int = DEFAULT_DEGREE, *, budget: int | None = None, progress: Any = None,
                  partial: dict | None = None) -> FamilyDecision:
    """The generic answer and (one parameter) every exceptional value of degree ``<= degree``.

    Parameters
    ----------
    family : ParametricSystem or (A, C)
        The family, or a pair of matrices over ``Q(p)`` (SymPy matrices whose free symbols
        are the parameters; :func:`verify.systems.inputs.family_of`).
    varpi : int or None
        The question: the verdict under at most ``varpi`` consecutive losses, or (None) ``max_varpi``.
    mode : {"observability", "reconstructability"}
    degree : int
        ``d``: list every exceptional real value of algebraic degree ``<= d`` (1 = rational).
    budget : int, optional
        Search states of *each* exact decision (:func:`verify.observability.decide.decide_with_max_varpi`).
    progress : ProgressBar, optional
        Advanced once per candidate point decided (its ``total`` is set here).
    partial : dict, optional
        Filled as the work proceeds (stage, generic answer, points found so far): what an
        interrupted run (time limit) reports.

    Returns
    -------
    FamilyDecision

    Raises
    ------
    InputError
        Bad ``varpi``, ``mode`` or ``degree``.
    BudgetExhausted
        A decision ran out of states, the chain enumeration exceeded :data:`MAX_CHAINS`, or the
        time limit of an enclosing :func:`verify.runtime.budget.time_limit` passed; ``stats`` carries
        the partial results.

    References
    ----------
    ``assump:consecutiveDOS``; Theorems A-C of this module.
    """
    if not isinstance(family, ParametricSystem):
        from verify.systems.inputs import family_of

        family = family_of(*family) if isinstance(family, tuple) and len(family) == 2 \
            else family_of(family)
    from verify.observability.decide import DEFAULT_BUDGET, validate_varpi
    from verify.observability.primitives import validate_mode

    if varpi is not None:
        varpi = validate_varpi(varpi)
    mode = validate_mode(mode)
    degree = _validate_degree(degree)
    budget = DEFAULT_BUDGET if budget is None else budget
    partial = {} if partial is None else partial
    names = tuple(family.parameter_names)
    one = len(names) == 1
    for p in family.parameters:
        if p.min is not None and p.min == p.max:
            raise InputError(f"the box of {p.name} is the single point {p.name} = {p.min}: decide it with "
                             f"--at {p.name}={p.min}")

    def stage(text: str, **more: Any) -> None:
        partial["stage"] = text
        partial.update(more)
        checkpoint()

    try:
        stage("eigenvalue structure")
        structure = family_structure(family)
        partial["period"] = structure.period
        stage("ratio conditions")
        if mode == "observability" and structure.zero_multiplicity > 0:
            ratio = []                       # Theorem B: only the rank of O(C, A) matters
        else:
            ratio = ratio_conditions(structure, degree)
        stage("rank conditions")
        chains = rank_conditions(family, structure, mode)
        conds = [Condition(c.polynomial, (c.cause,)) for c in ratio] + chains.conditions
        stage("factoring the candidate polynomials")
        factors = _factor_table(conds, names)
        poles = _pole_factors(family, names)
        pole_keys = {str(p) for p in poles}
        factors = [f for f in factors if str(f.polynomial) not in pole_keys]
        stats = {"ratio_conditions": len(ratio), "chains_visited": chains.visited,
                 "chains_expanded": chains.expanded, "chains_merged": chains.merged,
                 "rank_conditions": len(chains.conditions), "candidate_factors": len(factors)}
        partial["statistics"] = stats
        stage("generic point")
        gpoint = _generic_point(family, structure, factors, chains, poles)
        A, C = realization_at(family, gpoint)
        d, best = _decide_point(A, C, varpi, mode, budget, None)
        if d.period != structure.period:
            raise ArithmeticError(f"internal error: period {d.period} at the generic point "
                                  f"{point_text(gpoint)}, but the generic period is {structure.period}")
        generic = GenericAnswer(d.verdict, best, structure.period, gpoint, d, A, C)
        partial["generic"] = {"verdict": d.verdict, "max_varpi": best, "period": structure.period,
                              "point": point_text(gpoint)}
        generic_key = _question_key(varpi, d, best)
        points: list[ExceptionalPoint] = []
        higher: list[Candidate] = []
        unlisted: list[dict] = []
        kept_conditions: list[Condition] = []
        if one:
            param = family.parameters[0]
            candidates: list[Candidate] = []
            stage("real roots of the candidate factors")
            for cond in factors:
                f = _univariate(cond.polynomial, 0)
                deg = f.degree()
                if deg > max(degree, MAX_LISTED_DEGREE):
                    unlisted.append({"degree": int(deg), "cause": list(cond.causes)})
                    continue
                checkpoint({"stage": "real roots", "degree": int(deg)})
                roots = [a for a in real_roots(f) if param.contains(a)]
                target = candidates if deg <= degree else higher
                target.extend(Candidate(a, cond.causes) for a in roots)
            candidates.sort(key=_sort_key)
            higher.sort(key=_sort_key)
            stats.update(candidate_points=len(candidates), higher_degree_candidates=len(higher),
                         unlisted_factors=unlisted)
            if progress is not None:
                progress.total = len(candidates)
            found = partial.setdefault("exceptional_points", [])
            for i, cand in enumerate(candidates):
                partial["stage"] = f"deciding candidate {i + 1} of {len(candidates)}"
                checkpoint({"candidate": cand.value.value_text(names[0])})
                pt = {names[0]: cand.value}
                Ap, Cp = realization_at(family, pt)
                dp, bp = _decide_point(Ap, Cp, varpi, mode, budget, None)
                if _question_key(varpi, dp, bp) != generic_key:
                    points.append(ExceptionalPoint(cand.value, cand.causes, dp.verdict, bp, dp, Ap, Cp))
                    found.append({"value": cand.value.value_text(names[0]), "verdict": dp.verdict,
                                  "max_varpi": bp})
                if progress is not None:
                    progress.update(1, exceptional=len(points))
            stats["exceptional_points"] = len(points)
        else:
            kept_conditions = factors
        reason = _reason(family, structure, generic, varpi, degree, one, poles, stats, mode)
        return FamilyDecision(family, mode, varpi, degree, structure, generic, points, higher,
                              kept_conditions, stats, one, reason)
    except BudgetExhausted as exc:
        merged = {**partial, **exc.stats}
        inner, outer = exc.stats.get("stage"), partial.get("stage")
        merged["stage"] = f"{outer}: {inner}" if inner and outer and inner != outer else (inner or outer)
        raise BudgetExhausted(str(exc), merged) from None


def _sort_key(c):
    import functools

    return functools.cmp_to_key(lambda a, b: a.compare(b))(c.value)


def _reason(family, structure, generic, varpi, degree, one, poles, stats, mode) -> str:
    q = "max_varpi" if varpi is None else f"verdict under varpi = {varpi}"
    parts = [f"generic eigenvalue-ratio period L = {structure.period}"
             + (f" (generic orders {', '.join(map(str, structure.orders))})" if structure.orders else "")
             + f"; generic {q} decided at the regular point {point_text(generic.point)} "
             "(Theorem B of verify.family.decide: the answer over Q(p))"]
    if mode == "observability" and structure.zero_multiplicity > 0:
        parts.append("A is singular for every parameter value: only the rank of O(C, A) can change "
                     "the answer")
    if one:
        parts.append(f"every real value of degree <= {degree} in the box where {q} differs is listed "
                     f"(Theorem C and its corollary: {stats['candidate_factors']} candidate factors, "
                     f"{stats.get('candidate_points', 0)} candidate points of degree <= {degree}, each "
                     "decided exactly by restriction of scalars)")
        if stats.get("higher_degree_candidates"):
            parts.append(f"{stats['higher_degree_candidates']} candidate values of degree > {degree} are "
                         "listed without a verdict (higher_degree_candidates)")
        if stats.get("unlisted_factors"):
            parts.append(f"{len(stats['unlisted_factors'])} candidate factors of degree > "
                         f"{MAX_LISTED_DEGREE} were not isolated")
        parts.append(f"values of degree > {degree} are not covered (orders m with "
                     f"phi(m) > {degree} deg_w F were not searched)")
    else:
        parts.append("several parameters: the answer can differ from the generic one only on the "
                     "listed hypersurfaces (for points of degree <= "
                     f"{degree}) and on sets of codimension >= 2 where a rank drops; points are not "
                     "enumerated; use --at to decide a point exactly")
    if poles:
        parts.append("the family is undefined (excluded) where " +
                     " or ".join(f"{p} = 0" for p in poles))
    return "; ".join(parts)


# ----------------------------------------------------------------------------- documents

def _point_json(name: str, value: RealAlgebraic) -> dict:
    out = value.to_json(name)
    out["degree"] = value.degree
    return out


def _certificate(decision, best, A, C, system: str, varpi: int | None) -> dict:
    from verify.observability.decide import decision_document

    doc = decision_document(decision, A, C, system=system, max_varpi=best, seconds=None)
    if varpi is None and best == "unbounded":
        doc["varpi"] = None
    return doc


def family_document(result: FamilyDecision, *, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide FAMILY --json`` (keys in documented order).

    Every exceptional point and the generic answer carry a ``certificate``: the complete
    ``dosbench decide --json`` document of the rational plant at that point (the realization by
    restriction of scalars at an algebraic point), which ``dosbench certify`` re-checks.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> doc = family_document(decide_family(load_system("oscillator_k", allow_parameters=True), degree=1))
    >>> doc["generic"]["max_varpi"], [(p["value"], p["max_varpi"]) for p in doc["exceptional_points"]]
    ('unbounded', [('-1', 1), ('0', 0), ('1', 1)])
    >>> doc["complete"], sorted({h["minimal_polynomial"] for h in doc["higher_degree_candidates"]})
    (True, ['k^2 - 2', 'k^2 - 3'])
    """
    fam = result.family
    names = list(fam.parameter_names)
    g = result.generic
    where = point_text(g.point)
    generic = {"verdict": g.verdict, "max_varpi": g.max_varpi, "period": g.period,
               "point": [v.to_json(n) for n, v in g.point.items()],
               "certificate": _certificate(g.decision, g.max_varpi, g.A, g.C, f"{fam.name} at {where}",
                                           result.varpi)}
    points = []
    for p in result.points:
        pt = {names[0]: p.value}
        entry = _point_json(names[0], p.value)
        entry.update(verdict=p.verdict, max_varpi=p.max_varpi, cause=list(p.causes),
                     certificate=_certificate(p.decision, p.max_varpi, p.A, p.C,
                                              f"{fam.name} at {point_text(pt)}", result.varpi))
        points.append(entry)
    higher = []
    for h in result.higher_degree:
        entry = _point_json(names[0], h.value)
        entry["cause"] = list(h.causes)
        higher.append(entry)
    conditions = [{"polynomial": str(c.polynomial), "cause": list(c.causes)} for c in result.conditions]
    from verify.exact.numbers import format_rational

    box = {p.name: {"min": None if p.min is None else format_rational(p.min),
                    "max": None if p.max is None else format_rational(p.max)} for p in fam.parameters}
    return {
        "system": fam.name,
        "parameters": names,
        "box": box,
        "n": fam.n,
        "outputs": fam.outputs,
        "mode": result.mode,
        "varpi": result.varpi,
        "degree": result.degree,
        "A": fam.A.to_strings(),
        "B": None if fam.B is None else fam.B.to_strings(),
        "C": fam.C.to_strings(),
        "generic": generic,
        "exceptional_points": points,
        "higher_degree_candidates": higher,
        "exceptional_conditions": conditions,
        "statistics": dict(result.statistics),
        "complete": result.complete,
        "reason": result.reason,
        "seconds": seconds,
    }


def structure_document(family: ParametricSystem, degree: int = DEFAULT_DEGREE) -> dict:
    """The JSON document of ``dosbench structure FAMILY``: generic structure and the conditions ``R_m``.

    ``conditions`` lists, per cause, the squarefree polynomial whose zeros are the parameter
    values where the structure changes: ``singular A`` (``c_z``, Theorem C (a)), collisions
    (``m = 1``) and new eigenvalue ratios of order ``m`` (``R_m``: the product of the
    ``S_{m,F}`` of Theorem C (b), for every ``m`` with ``φ(m) <= degree · deg_ω F``).  With one
    parameter each carries its real roots of degree ``<= degree`` in the box (off the poles):
    by Theorem C these are *all* the values of degree ``<= degree`` where a new root-of-unity
    ratio, a collision or a zero eigenvalue appears (``complete``).

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> doc = structure_document(load_system("oscillator_k", allow_parameters=True), 1)
    >>> doc["period"], [(c["cause"], [p["value"] for p in c["points"]]) for c in doc["conditions"]][:3]
    (1, [('eigenvalue collision', ['-2', '2']), ('eigenvalue ratio of order 2', ['0']), ('eigenvalue ratio of order 3', ['-1', '1'])])
    """
    from verify.exact.numbers import format_rational

    degree = _validate_degree(degree)
    names = tuple(family.parameter_names)
    st = family_structure(family)
    conds = ratio_conditions(st, degree)
    poles = {str(p) for p in _pole_factors(family, names)}
    one = len(names) == 1
    out_conditions = []
    for c in conds:
        checkpoint({"stage": "structure: conditions"})
        _, factors = factor_polynomial(c.polynomial)
        facs = [_normalized(g) for g, _ in factors if not g.is_constant()]
        entry = {"cause": c.cause, "order": c.order, "polynomial": str(c.polynomial),
                 "factors": [str(g) for g in facs]}
        if one:
            param = family.parameters[0]
            pts = []
            for g in facs:
                u = _univariate(g, 0)
                if u.degree() > degree or str(g) in poles:
                    continue
                pts.extend(a for a in real_roots(u) if param.contains(a))
            pts.sort(key=functools.cmp_to_key(lambda a, b: a.compare(b)))
            entry["points"] = [_point_json(names[0], a) for a in pts]
        out_conditions.append(entry)
    box = {p.name: {"min": None if p.min is None else format_rational(p.min),
                    "max": None if p.max is None else format_rational(p.max)} for p in family.parameters}
    reason = (f"R = Res_lambda(chi~(lambda), chi~(omega lambda)) factored over Z[p, omega]: generic orders "
              f"{list(st.orders) or 'none'}, period L = {st.period} (Theorem A of verify.family.decide); conditions "
              f"for parameter values of algebraic degree <= {degree} (orders m with phi(m) <= {degree} "
              "deg_omega F for each mixed factor F, Theorem C)")
    if one:
        reason += ("; one parameter: every real value of degree <= "
                   f"{degree} in the box where the root-of-unity structure changes is listed")
    if poles:
        reason += "; the family is undefined where " + " or ".join(f"{p} = 0" for p in sorted(poles))
    return {
        "system": family.name,
        "parameters": list(names),
        "box": box,
        "n": family.n,
        "degree": degree,
        "characteristic_polynomial": st.charpoly_text(),
        "zero_eigenvalues": st.zero_multiplicity,
        "distinct_nonzero_eigenvalues": st.distinct_nonzero_eigenvalues(),
        "period": st.period,
        "orders": list(st.orders),
        "constant_ratios": [str(p) for p in st.constant_ratios],
        "conditions": out_conditions,
        "complete": one,
        "reason": reason,
    }
