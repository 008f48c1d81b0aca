"""Families on the asymptotic modes: detectability of ``(C(p), A(p))`` or stabilizability of
``(A(p), B(p))`` under ϖ, as a partition of the parameter's box into intervals and points.

The answer is not generic (``A(p) = p``, ``C = 0``: detectable iff ``|p| < 1``), so for one
parameter this module returns every piece of the box with its verdict.

**Theorem (the partition).**  Let ``Z`` be the finite set of real values in the box that are
(a) real roots (of any degree) of a candidate factor of Theorem B/C of
:mod:`verify.family.conditions` for the relevant pair (``(C, A)`` for detectability, the
transposed family ``(B^T, A^T)`` for stabilizability, both in reconstructability mode, which
is about the invertible part ``A_I``), (b) real roots of the *circle polynomials* of each
``p``-dependent irreducible factor ``f`` of ``det(λI - A)`` (``Res_λ(f, f*)`` when ``f`` is not
self-reciprocal, ``f(1) f(-1) disc_λ f`` when it is; ``f*`` the reversed polynomial), (c) roots
of the lowest coefficient ``c_z`` of ``det(λI - A)``, poles, and the finite ends of the box.
On each open interval ``I`` between consecutive points of ``Z`` the verdict is constant, except
possibly at isolated values of algebraic degree ``> d`` where an eigenvalue ratio is a root of
unity of an order that Theorem C did not search (the caveat of
:func:`verify.family.decide.decide_family`): it is the verdict at one rational sample point of
``I``, decided by :func:`verify.actuation.decide.decide_actuation_with_max_varpi`.  Rational
points of ``Z`` are decided at the point; at an irrational point ``α`` the rational
realization (restriction of scalars) is the direct sum, over ``C``, of the plants at the
conjugates of ``α``, so if it holds the property holds at ``α``; so it does if ``A(α)`` is Schur
stable (:func:`verify.exact.schur.is_schur_stable_at`, exact in ``Q(α)``); if it fails, and an adjacent
interval fails, the property fails at ``α`` by the Lemma; else the verdict at ``α`` is not
decided (``None``).

**Lemma (failure is closed).**  For a fixed ϖ the set of parameter values (off the poles) where
``(C, A)`` is not detectable, or ``(A, B)`` not stabilizable, is closed: take the limit of the
hidden unit vectors of the unstable spectral subspace and of the admissible patterns (a compact
shift-invariant set), as in the proof of Theorem 4 of the actuation page.

The proof: :doc:`/explanation/families` (section "Detectability and stabilizability of a
family").

Layer: ``verify.family``, above :mod:`verify.family.decide` (the candidate factors),
:mod:`verify.family.actuation` (the transposed family) and :mod:`verify.actuation.decide`
(the decision at a point); flint only.

Examples
--------
>>> from verify.systems.parametric import ParametricSystem
>>> fam = ParametricSystem("scalar", ("p",), [["p"]], [["0"]])
>>> res = decide_asymptotic_family(fam, 1, "detectability")
>>> [(piece.text("p"), piece.verdict) for piece in res.pieces][:3]
[('p < -1', 'not_detectable'), ('p = -1', 'not_detectable'), ('-1 < p < 0', 'detectable')]
>>> [(r.text("p"), r.verdict) for r in res.regions()]
[('p <= -1', 'not_detectable'), ('-1 < p < 1', 'detectable'), ('p >= 1', 'not_detectable')]

References
----------
``assump:consecutiveDOS``; R. M. Jungers, A. Kundu, W. P. M. H. Heemels, IEEE TAC 63(10), 2018
(detectability and stabilizability under losses).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from verify.actuation.decide import VERDICTS, decide_actuation_with_max_varpi
from verify.exact.algebraic import MAX_ROOT_DEGREE, RealAlgebraic, real_roots
from verify.exact.expressions import factor_polynomial
from verify.exact.schur import is_schur_stable_at
from verify.family.conditions import DEFAULT_DEGREE, _validate_degree
from verify.family.decide import check_box_is_not_a_point, _conditions
from verify.family.polynomials import _by_power, _ctx, _univariate
from verify.family.actuation import transposed_family
from verify.runtime.budget import checkpoint, time_limit
from verify.runtime.errors import BudgetExhausted, InputError
from verify.symbolic.elimination import _normalized
from verify.systems.parametric import ParametricSystem

__all__ = ["ASYMPTOTIC_MODES", "Piece", "Region", "AsymptoticFamilyDecision", "circle_polynomials",
           "decide_asymptotic_family", "asymptotic_family_document"]

#: The modes whose family answer is a partition of the box.
ASYMPTOTIC_MODES = ("detectability", "stabilizability")


@dataclass(frozen=True)
class Piece:
    """One piece of the partition: an open interval ``(lo, hi)`` or a point ``lo == hi``.

    Attributes
    ----------
    kind : {"interval", "point"}
    lo, hi : RealAlgebraic or None
        The ends (None: unbounded); a point has ``lo is hi``.
    sample : RealAlgebraic
        Where the verdict was decided (the point itself for a point).
    verdict : str or None
        None: not decided (an irrational point where the rational realization fails).
    max_varpi : int or str or None
    reason : str
    decision : verify.actuation.decide.ActuationDecision or None
    A, M : flint.fmpq_mat or None
        The plant decided (``M`` is ``C`` for detectability, ``B`` for stabilizability); at an
        irrational point its rational realization.  ``decision`` is None for a point decided
        by closedness (Lemma of the module) or by the Schur stability of ``A`` there, with no
        certificate of its own.
    lower : int or str or None
        At an irrational point, the realization's ``max_varpi`` (a lower bound).
    """

    kind: str
    lo: Any
    hi: Any
    sample: Any
    verdict: str | None
    max_varpi: Any
    reason: str
    decision: Any = None
    A: Any = None
    M: Any = None
    lower: Any = None

    def text(self, name: str) -> str:
        """The piece as an inequality in ``name`` (``-1 < p < 1``, ``p = 2``, ``p < -1``)."""
        if self.kind == "point":
            return f"{name} = {self.lo}"
        if self.hi is None and self.lo is not None:
            return f"{name} > {self.lo}"
        left = f"{self.lo} < " if self.lo is not None else ""
        right = f" < {self.hi}" if self.hi is not None else ""
        return f"{left}{name}{right}" if (left or right) else f"every {name}"


@dataclass(frozen=True)
class Region:
    """A union of consecutive pieces with the same answer (for reading; the pieces are the proof)."""

    lo: Any
    lo_closed: bool
    hi: Any
    hi_closed: bool
    verdict: str | None
    max_varpi: Any
    pieces: tuple

    def text(self, name: str) -> str:
        """``-1 < p <= 2``, ``p = 3``, ``p >= 1``, ``every p``."""
        if self.lo is not None and self.lo is self.hi and self.lo_closed:
            return f"{name} = {self.lo}"
        if self.lo is not None and self.hi is not None and self.lo_closed and self.hi_closed \
                and self.lo.compare(self.hi) == 0:
            return f"{name} = {self.lo}"
        left = f"{self.lo} {'<=' if self.lo_closed else '<'} " if self.lo is not None else ""
        right = f" {'<=' if self.hi_closed else '<'} {self.hi}" if self.hi is not None else ""
        if left and not right:
            return f"{name} {'>=' if self.lo_closed else '>'} {self.lo}"
        return f"{left}{name}{right}" if (left or right) else f"every {name}"


@dataclass
class AsymptoticFamilyDecision:
    """Result of :func:`decide_asymptotic_family`.

    Attributes
    ----------
    family : ParametricSystem
    mode : {"detectability", "stabilizability"}
    varpi : int or None
        None: the question is ``max_varpi`` of each piece.
    degree : int
        Theorem C searched the eigenvalue-ratio orders for values of degree ``<= degree``.
    pieces : list of Piece
        In ascending order, covering the box off the poles.
    poles : list of RealAlgebraic
        Values in the box where the family is undefined.
    boundary : list of RealAlgebraic
        The set ``Z`` of the Theorem (poles excluded).
    statistics : dict
    reason : str
    """

    family: ParametricSystem
    mode: str
    varpi: int | None
    degree: int
    pieces: list
    poles: list
    boundary: list
    statistics: dict
    reason: str

    def _key(self, piece: Piece) -> Any:
        return piece.max_varpi if self.varpi is None else piece.verdict

    @property
    def undecided(self) -> list:
        """The pieces without a verdict."""
        return [p for p in self.pieces if p.verdict is None]

    @property
    def fails_somewhere(self) -> bool:
        """Some piece decided and failing (its decision is the certificate); for the
        ``max_varpi`` question, a piece with ``max_varpi = -1`` (fails with no loss at all)."""
        if self.varpi is None:
            return any(p.verdict is not None and p.max_varpi == -1 for p in self.pieces)
        return any(p.verdict == VERDICTS[self.mode][1] for p in self.pieces)

    def exit_code(self) -> int:
        """``dosbench decide``'s: 1 some piece fails, else 3 some piece undecided, else 0."""
        return 1 if self.fails_somewhere else (3 if self.undecided else 0)

    def regions(self) -> list:
        """Maximal runs of consecutive decided pieces with the same answer, as :class:`Region`."""
        out: list[Region] = []
        for p in self.pieces:
            closed = p.kind == "point"
            if out and p.verdict is not None and out[-1].verdict is not None \
                    and self._key(out[-1].pieces[-1]) == self._key(p) \
                    and "point" in (p.kind, out[-1].pieces[-1].kind):   # never across a pole
                last = out[-1]
                out[-1] = Region(last.lo, last.lo_closed, p.hi, closed, last.verdict, last.max_varpi,
                                 last.pieces + (p,))
            else:
                out.append(Region(p.lo, closed, p.hi, closed, p.verdict, p.max_varpi, (p,)))
        return out

    def __repr__(self) -> str:
        name = self.family.parameter_names[0]
        q = "max_varpi" if self.varpi is None else f"varpi = {self.varpi}"
        parts = ", ".join(f"{p.text(name)}: {p.max_varpi if self.varpi is None else p.verdict}"
                          for p in self.pieces)
        return f"AsymptoticFamilyDecision({self.family.name!r}, {self.mode}, {q}: {parts})"


# ----------------------------------------------------------------------------- the set Z

def _reversed(f: flint.fmpz_mpoly, lam: int, ctx: flint.fmpz_mpoly_ctx) -> flint.fmpz_mpoly:
    deg = int(f.degrees()[lam])
    out = {}
    for monom, c in f.to_dict().items():
        e = list(monom)
        e[lam] = deg - e[lam]
        out[tuple(e)] = int(c)
    return ctx.from_dict(out)


def circle_polynomials(charpoly: flint.fmpz_mpoly, names: tuple) -> list[flint.fmpz_mpoly]:
    """Polynomials in the parameters whose nonvanishing on an interval keeps the number of
    eigenvalues on the unit circle constant (the set (b) of the module's Theorem).

    ``charpoly`` is over ``names + ("_l",)``.  For each irreducible factor ``f`` that depends on
    the parameters and on ``λ``: ``Res_λ(f, f*)`` (``f*`` reversed) if ``f`` is not
    self-reciprocal, else ``f(1)``, ``f(-1)`` and ``Res_λ(f, ∂f/∂λ)``; and the leading
    coefficient of ``f`` in ``λ``.  Factors free of the parameters have fixed roots.

    Examples
    --------
    >>> ctx = _ctx(("p", "_l"))
    >>> p, l = ctx.gens()
    >>> [str(c) for c in circle_polynomials(l - p, ("p",))]
    ['p^2 - 1']
    >>> [str(c) for c in circle_polynomials(l**2 - p * l + 1, ("p",))]   # self-reciprocal
    ['p - 2', 'p + 2', 'p^2 - 4']
    """
    s = len(names)
    ctx = charpoly.context()
    ctxP = _ctx(names)
    out: list[flint.fmpz_mpoly] = []
    _, factors = factor_polynomial(charpoly)
    for f, _e in factors:
        degs = f.degrees()
        if degs[s] == 0 or all(degs[i] == 0 for i in range(s)):
            continue
        checkpoint({"stage": "circle polynomials"})
        rev = _reversed(f, s, ctx)
        coeffs = _by_power(f, s, ctxP)
        lead = coeffs[-1]
        if not lead.is_constant():
            out.append(lead)
        nf, nr = _normalized(f), _normalized(rev)
        if nf != nr and nf != -nr:
            res = f.resultant(rev, "_l")
            out.append(_move_p(res, ctxP))
        else:
            one = sum(coeffs[1:], coeffs[0])
            minus = sum(((-1) ** j * c for j, c in enumerate(coeffs[1:], 1)), coeffs[0])
            disc = f.resultant(f.derivative("_l"), "_l")
            out.extend([one, minus, _move_p(disc, ctxP)])
    kept = []
    for c in out:
        if c.is_zero():
            raise InputError("internal error: a circle polynomial vanished identically")
        if not c.is_constant():
            c = _normalized(c)
            if all(str(c) != str(k) for k in kept):
                kept.append(c)
    return kept


def _move_p(f: flint.fmpz_mpoly, ctxP: flint.fmpz_mpoly_ctx) -> flint.fmpz_mpoly:
    """A polynomial of ``names + (_l,)`` free of ``_l`` in the context of ``names``."""
    return ctxP.from_dict({m[:-1]: int(c) for m, c in f.to_dict().items() if int(c)})


def _charpoly_of_A(family, structure) -> flint.fmpz_mpoly:
    """``det(δ λ I - P_A)`` over ``names + (_l,)``, where ``A = P_A / δ``: its roots in ``λ`` are the
    eigenvalues of ``A`` (``structure.charpoly`` is that of ``P_A``; ratios do not see ``δ``)."""
    from verify.family.polynomials import _move
    from verify.symbolic.matrices import polynomial_form

    names = structure.names
    ctx = structure.charpoly.context()
    _, delta = polynomial_form(family.A)
    gens = ctx.gens()
    d = _move(delta, ctx, list(range(len(names))))
    return structure.charpoly.compose(*gens[:-1], d * gens[-1])


def _roots_in_box(f: flint.fmpz_mpoly, param, what: str) -> list[RealAlgebraic]:
    u = _univariate(f, 0)
    if u.degree() < 1:
        return []
    out = []
    for g, _e in u.factor()[1]:
        if g.degree() > MAX_ROOT_DEGREE:
            raise BudgetExhausted(f"a {what} factor has degree {g.degree()} > {MAX_ROOT_DEGREE}: its real "
                                  "roots are not isolated, so the partition is not computed",
                                  {"stage": what})
        out.extend(a for a in real_roots(g) if param.contains(a))
    return out


def _cmp(a: RealAlgebraic, b: RealAlgebraic) -> int:
    return a.compare(b)


def _unique(values: list) -> list:
    values = sorted(values, key=functools.cmp_to_key(_cmp))
    out: list = []
    for v in values:
        if not out or out[-1].compare(v) != 0:
            out.append(v)
    return out


# ----------------------------------------------------------------------------- sample points

def _simplest_between(lo: Fraction, hi: Fraction) -> Fraction:
    """The rational of least denominator (then least |numerator|) in the open ``(lo, hi)``."""
    if lo < 0 < hi:
        return Fraction(0)
    if hi <= 0:
        return -_simplest_between(-hi, -lo)
    q = 1
    while True:
        k = (lo * q).__floor__() + 1
        if Fraction(k, q) < hi:
            return Fraction(k, q)
        q += 1


def _ends(a: RealAlgebraic | None, b: RealAlgebraic | None) -> tuple[Fraction | None, Fraction | None]:
    """Rationals ``l <= a`` and ``h >= b`` with ``l < h`` ... separated isolating intervals."""
    if a is not None and b is not None:
        width = Fraction(1)
        while True:
            a2, b2 = a.refined(width), b.refined(width)
            if a2.hi < b2.lo:
                return a2.hi, b2.lo
            width /= 2
    return (None if a is None else a.hi, None if b is None else b.lo)


def _sample(a: RealAlgebraic | None, b: RealAlgebraic | None) -> Fraction:
    lo, hi = _ends(a, b)
    if lo is None and hi is None:
        return Fraction(0)
    if lo is None:
        return Fraction((hi - 1).__floor__()) if hi <= 0 else _simplest_between(hi - 2 * abs(hi) - 1, hi)
    if hi is None:
        return Fraction((lo + 1).__ceil__()) if lo >= 0 else _simplest_between(lo, lo + 2 * abs(lo) + 1)
    # a.hi == lo may equal a itself (a rational): the open interval (lo, hi) excludes it
    return _simplest_between(lo, hi)


# ----------------------------------------------------------------------------- the decision

def _decide_at(family, mode, varpi, point, max_states):
    system = family.at(point)
    M = system.C if mode == "detectability" else system.B
    d, best = decide_actuation_with_max_varpi(system.A, M, varpi, mode, max_states=max_states)
    return d, best, system.A, M


def decide_asymptotic_family(family: ParametricSystem, varpi: int | None = None,
                             mode: str = "detectability", degree: int = DEFAULT_DEGREE, *,
                             max_states: int | None = None, timeout: float | None = None
                             ) -> AsymptoticFamilyDecision:
    """Detectability or stabilizability of a one-parameter family, piece by piece.

    Parameters
    ----------
    family : ParametricSystem
        One parameter; with ``B`` for stabilizability.
    varpi : int or None
        At most ``varpi`` consecutive lost packets, or (None) ``max_varpi`` on each piece.
    mode : {"detectability", "stabilizability"}
    degree : int
        Theorem C's search bound (eigenvalue-ratio orders for values of degree ``<= degree``).
    max_states : int, optional
        Search states of each point decision.
    timeout : float, optional
        Seconds for the whole call.

    Returns
    -------
    AsymptoticFamilyDecision

    Raises
    ------
    InputError
        Several parameters; no ``B`` for stabilizability; a mode other than these two.
    BudgetExhausted
        A point decision ran out of states, a boundary factor is too large to isolate, or the
        time limit passed.

    References
    ----------
    ``assump:consecutiveDOS``; the Theorem of this module.

    Examples
    --------
    >>> from verify.systems.parametric import ParametricSystem
    >>> fam = ParametricSystem("rot", ("k",), [["0", "-k"], ["k", "0"]], [["1", "0"]], B=[["1"], ["0"]])
    >>> [(r.text("k"), r.verdict) for r in decide_asymptotic_family(fam, 1, "detectability").regions()]
    [('k <= -1', 'not_detectable'), ('-1 < k < 1', 'detectable'), ('k >= 1', 'not_detectable')]
    >>> [(r.text("k"), r.verdict) for r in decide_asymptotic_family(fam, 1, "stabilizability").regions()]
    [('k <= -1', 'not_stabilizable'), ('-1 < k < 1', 'stabilizable'), ('k >= 1', 'not_stabilizable')]
    """
    from verify.decision.decide import DEFAULT_MAX_STATES
    from verify.dos.parameters import check_varpi

    if mode not in ASYMPTOTIC_MODES:
        raise InputError(f"mode must be one of {', '.join(ASYMPTOTIC_MODES)}, got {mode!r}")
    if varpi is not None:
        varpi = check_varpi(varpi)
    degree = _validate_degree(degree)
    max_states = DEFAULT_MAX_STATES if max_states is None else max_states
    names = tuple(family.parameter_names)
    if len(names) != 1:
        raise InputError(f"family {family.name} has {len(names)} parameters ({', '.join(names)}): "
                         f"{mode} of a family is decided for one parameter only (fix the others, or "
                         "decide a point with --at)")
    check_box_is_not_a_point(family)
    pair = family if mode == "detectability" else transposed_family(family)
    param = family.parameters[0]
    with time_limit(timeout, what="decide_family"):
        return _partition(family, pair, mode, varpi, degree, max_states, param)


def _partition(family, pair, mode, varpi, degree, max_states, param) -> AsymptoticFamilyDecision:
    names = tuple(family.parameter_names)
    name = names[0]
    partial: dict = {}

    def stage(text: str, **more: Any) -> None:
        partial["stage"] = text
        checkpoint()

    structure, _chains, factors, poles, stats = _conditions(pair, "reconstructability", degree, stage,
                                                            partial)
    pole_values = _unique([a for f in poles for a in _roots_in_box(f, param, "pole")])
    pole_keys = {str(f) for f in poles}
    z: list[RealAlgebraic] = []
    for cond in factors:
        z.extend(_roots_in_box(cond.polynomial, param, "candidate"))
    n_candidates = len(z)
    chi_A = _charpoly_of_A(family, structure)
    circle = circle_polynomials(chi_A, names)
    lam_coeffs = [flint.fmpq_poly(_univariate(c, 0)) for c in _by_power(chi_A, 1, _ctx(names))]
    for c in circle:
        if str(c) not in pole_keys:
            z.extend(_roots_in_box(c, param, "circle polynomial"))
    n_circle = len(z) - n_candidates
    if not structure.lowest.is_constant():
        z.extend(_roots_in_box(structure.lowest, param, "lowest coefficient"))
    for bound in (param.min, param.max):
        if bound is not None:
            z.append(RealAlgebraic.from_rational(bound))
    z = [v for v in _unique(z) if all(v.compare(q) != 0 for q in pole_values)]
    cuts = _unique(z + pole_values)
    pieces: list[Piece] = []
    is_pole = {v.value_text(name) for v in pole_values}
    for i, v in enumerate(cuts):
        if i == 0 and param.min is None:
            pieces.append(_interval(family, mode, varpi, None, v, name, max_states))
        if v.value_text(name) not in is_pole:
            pieces.append(_point(family, mode, varpi, v, name, max_states, lam_coeffs))
        nxt = cuts[i + 1] if i + 1 < len(cuts) else None
        if nxt is not None or param.max is None:
            pieces.append(_interval(family, mode, varpi, v, nxt, name, max_states))
    if not cuts:
        pieces.append(_interval(family, mode, varpi, None, None, name, max_states))
    pieces = _closed(pieces, mode, varpi)
    stats = dict(stats, candidate_values=n_candidates, circle_polynomials=len(circle),
                 circle_values=n_circle, boundary_values=len(z), poles=len(pole_values),
                 pieces=len(pieces), undecided=sum(p.verdict is None for p in pieces))
    reason = (f"{mode} under varpi is constant on each open interval between consecutive boundary "
              f"values (candidate values of Theorem B/C for the "
              f"{'pair (C, A)' if mode == 'detectability' else 'transposed pair (B^T, A^T)'}, values "
              "where the number of eigenvalues on the unit circle can change, roots of the lowest "
              "coefficient of det(lambda I - A), poles, ends of the box): decided at a rational sample "
              "point of each interval and at each boundary value; values of degree > "
              f"{degree} where an eigenvalue ratio is a root of unity of an order not searched are "
              "not covered")
    return AsymptoticFamilyDecision(family, mode, varpi, degree, pieces, pole_values, z, stats, reason)


def _interval(family, mode, varpi, a, b, name, max_states) -> Piece:
    checkpoint({"stage": "deciding the intervals"})
    q = _sample(a, b)
    s = RealAlgebraic.from_rational(q)
    if (a is not None and s.compare(a) <= 0) or (b is not None and s.compare(b) >= 0):
        raise ArithmeticError(f"internal error: sample {q} is not inside the interval")
    d, best, A, M = _decide_at(family, mode, varpi, {name: s}, max_states)
    return Piece("interval", a, b, s, d.verdict, best, f"decided at the sample point {name} = {s}",
                 d, A, M)


#: Irrational boundary values of larger degree are not decided through their rational
#: realization (dimension ``n * degree``): only by closedness (Lemma), else listed undecided.
#: A time limit would stop them (checkpoints between the products ``C A^t``), but the limit
#: is not the reason: one such value of a dense ``n = 3`` family costs 27 s at degree 12 and
#: minutes and gigabytes at degree 36, mostly in single exact eliminations, and a family
#: has dozens of them.
MAX_REALIZED_DEGREE = 8


def _point(family, mode, varpi, v, name, max_states, lam_coeffs) -> Piece:
    checkpoint({"stage": "deciding the boundary values"})
    if not v.is_rational and is_schur_stable_at(lam_coeffs, v):
        return Piece("point", v, v, v, VERDICTS[mode][0], "unbounded",
                     "A is Schur stable here (exact Schur-Cohn recursion in Q(alpha)): every trajectory "
                     "decays under every loss pattern")
    if v.degree > MAX_REALIZED_DEGREE:
        return Piece("point", v, v, v, None, None,
                     f"not decided: degree {v.degree} > {MAX_REALIZED_DEGREE}, the rational realization "
                     f"(dimension {family.n * v.degree}) is not tried")
    d, best, A, M = _decide_at(family, mode, varpi, {name: v}, max_states)
    if v.is_rational:
        return Piece("point", v, v, v, d.verdict, best, "decided at the point", d, A, M)
    good = VERDICTS[mode][0]
    if (varpi is not None and d.verdict == good) or best == "unbounded":
        return Piece("point", v, v, v, d.verdict, best,
                     f"the rational realization (restriction of scalars, dimension {A.nrows()}) holds, "
                     "so the property holds at every conjugate, this one included", d, A, M)
    return Piece("point", v, v, v, None, None,
                 f"not decided: the rational realization (restriction of scalars, dimension {A.nrows()}) "
                 + (f"is {d.verdict}" if varpi is not None else f"has max_varpi {best}")
                 + ", so the property fails at some conjugate of this value, not necessarily at this "
                 "real one" + ("" if varpi is not None else f" (max_varpi here is at least {best})"),
                 d, A, M, lower=best)


def _order(x: Any) -> float:
    return float("inf") if x == "unbounded" else float(x)


def _closed(pieces: list, mode: str, varpi: int | None) -> list:
    """Undecided points next to a failing interval fail too (the Lemma: failure is closed)."""
    bad = VERDICTS[mode][1]
    out = list(pieces)
    for i, p in enumerate(pieces):
        if p.verdict is not None:
            continue
        near = [q for q in (pieces[i - 1] if i else None, pieces[i + 1] if i + 1 < len(pieces) else None)
                if q is not None and q.kind == "interval" and q.verdict is not None]
        if varpi is not None:
            if any(q.verdict == bad for q in near):
                out[i] = Piece("point", p.lo, p.hi, p.sample, bad, None,
                               "fails on an adjacent interval, and the set of parameter values where it "
                               "fails is closed (Lemma of the partition)", None, None, None, p.lower)
            continue
        if not near:
            continue
        m = min((q.max_varpi for q in near), key=_order)
        if p.lower is not None and _order(p.lower) == _order(m):
            out[i] = Piece("point", p.lo, p.hi, p.sample, bad, m,
                           f"max_varpi = {m}: at least {m} (the rational realization) and at most the "
                           "adjacent interval's (the set where the property fails under a given varpi "
                           "is closed)", None, None, None, p.lower)
    return out


# ----------------------------------------------------------------------------- the document

def asymptotic_family_document(result: AsymptoticFamilyDecision, *, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide FAMILY --mode detectability|stabilizability --json``.

    Kind ``asymptotic_family`` (schema ``decide-family-asymptotic``): the family, ``pieces`` in
    ascending order (``kind`` interval or point, ``lo``/``hi`` real algebraic numbers in the family
    documents' form or null for an unbounded end, the ``sample`` where it was decided, ``verdict``
    (null: not decided), ``max_varpi``, ``reason``, ``certificate`` the ``dosbench decide --mode
    MODE --json`` document of the plant decided), ``regions`` (runs of pieces with one answer),
    ``boundary`` and ``poles``.

    Examples
    --------
    >>> from verify.systems.parametric import ParametricSystem
    >>> fam = ParametricSystem("scalar", ("p",), [["p"]], [["0"]])
    >>> doc = asymptotic_family_document(decide_asymptotic_family(fam, 1, "detectability"))
    >>> doc["kind"], [(r["lo"] and r["lo"]["value"], r["verdict"]) for r in doc["regions"]]
    ('asymptotic_family', [(None, 'not_detectable'), ('-1', 'detectable'), ('1', 'not_detectable')])
    >>> doc["pieces"][2]["sample"]["value"], doc["pieces"][2]["certificate"]["kind"]
    ('-1/2', 'actuation')
    """
    from verify.family.documents import _actuation_certificate, _box, _point_json
    from verify.symbolic.points import point_text

    fam = result.family
    name = fam.parameter_names[0]

    def value(v):
        return None if v is None else _point_json(name, v)

    def piece(p: Piece) -> dict:
        cert = None
        if p.verdict is not None and p.decision is not None:
            cert = _actuation_certificate(p.decision, p.max_varpi, p.A, p.M,
                                          f"{fam.name} at {point_text({name: p.sample})}", result.varpi)
        return {"kind": p.kind, "lo": value(p.lo), "hi": value(p.hi), "sample": value(p.sample),
                "verdict": p.verdict, "max_varpi": p.max_varpi, "reason": p.reason, "certificate": cert}

    return {
        "kind": "asymptotic_family",
        "system": fam.name,
        "parameters": [name],
        "box": _box(fam),
        "n": fam.n,
        "mode": result.mode,
        "varpi": result.varpi,
        "degree": result.degree,
        "A": fam.A.to_strings(),
        "B": None if fam.B is None else fam.B.to_strings(),
        "C": fam.C.to_strings(),
        "pieces": [piece(p) for p in result.pieces],
        "regions": [{"lo": value(r.lo), "lo_closed": r.lo_closed, "hi": value(r.hi),
                     "hi_closed": r.hi_closed, "verdict": r.verdict, "max_varpi": r.max_varpi,
                     "text": r.text(name)} for r in result.regions()],
        "boundary": [value(v) for v in result.boundary],
        "poles": [value(v) for v in result.poles],
        "undecided": len(result.undecided),
        "holds": result.exit_code() == 0,
        "statistics": dict(result.statistics),
        "reason": result.reason,
        "seconds": seconds,
    }
