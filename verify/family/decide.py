"""Deciding a whole family: the generic verdict under ϖ and every exceptional parameter value.

For a family ``(C(p), A(p))`` over ``K = Q(p)`` and a question (observable under at most ϖ
consecutive losses, ``assump:consecutiveDOS``, or the largest such ϖ) this module computes the
**generic** answer, as the verdict of :func:`verify.decision.decide.decide` at one
*regular* rational point ``p*`` (Theorem B of :mod:`verify.family.conditions`; ``p*`` is
checked regular, its period must be ``L``); with **one parameter**, the complete list of real
values of algebraic degree ``<= d`` in the box where the answer differs, each decided exactly
at the point (restriction of scalars, :mod:`verify.exact.algebraic`); with **several
parameters**, the hypersurfaces on which it may differ.  **Corollary (completeness, one
parameter)**: every real value of degree ``<= d`` in the box, off the poles, where the answer
differs is a root of a candidate polynomial of Theorem C, so the list is exactly that set
(higher degrees listed as ``higher_degree``).  :func:`decide_family` is the entry point.

Layer: ``verify.family``, the top of the subpackage: above :mod:`verify.family.structure`,
:mod:`verify.family.conditions` and :mod:`verify.family.documents`; :mod:`verify.symbolic`
(points), :mod:`verify.exact.algebraic` (real algebraic numbers, restriction of scalars) and
:mod:`verify.decision.decide` (the decision at one rational plant, called unchanged on
rational realizations).  Flint only: no SymPy, numpy or python-control.

The proofs: :doc:`/explanation/families` (section "Deciding a whole family: the generic verdict
under ϖ and every exceptional parameter value").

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
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from verify.exact.algebraic import RealAlgebraic, real_roots
from verify.family.conditions import (DEFAULT_DEGREE, Condition, _factor_table, _validate_degree,
                                      rank_conditions, ratio_conditions)
from verify.family.polynomials import _univariate
from verify.family.structure import FamilyStructure, _pole_factors, family_structure
from verify.runtime.budget import checkpoint, time_limit
from verify.runtime.errors import BudgetExhausted, InputError
from verify.symbolic.points import point_text
from verify.systems.parametric import ParametricSystem

__all__ = [
    "check_box_is_not_a_point",
    "MAX_LISTED_DEGREE",
    "GenericAnswer",
    "ExceptionalPoint",
    "Candidate",
    "FamilyDecision",
    "decide_family",
    "realization_at",
]

#: Candidate factors of degree in ``(d, MAX_LISTED_DEGREE]`` have their real roots listed as
#: ``higher_degree`` candidates; larger factors are only counted (``unlisted_factors``).
MAX_LISTED_DEGREE = 16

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
    decision : verify.decision.decide.Decision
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

    See Also
    --------
    decide_family : computes it.
    verify.decision.decide.Decision : the verdict for one plant.
    verify.systems.parametric.ParametricSystem : the family decided.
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

def _question_key(varpi: int | None, decision: Any, best: Any) -> Any:
    return best if varpi is None else decision.verdict


def _decide_point(A, C, varpi, mode, max_states, progress):
    from verify.decision.decide import decide_with_max_varpi

    return decide_with_max_varpi(A, C, varpi, mode, max_states=max_states, progress=progress)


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
                  degree: int = DEFAULT_DEGREE, *, max_states: int | None = None,
                  timeout: float | None = None, progress: Any = None,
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
    max_states : int, optional
        Search states of *each* exact decision (:func:`verify.decision.decide.decide_with_max_varpi`;
        default its ``DEFAULT_MAX_STATES``).
    timeout : float or None, optional
        Seconds for the whole call; ``None``: no limit of its own (an enclosing
        :func:`verify.runtime.budget.time_limit` still applies).
    progress : ProgressBar, optional
        Advanced once per candidate point decided (its ``total`` is set here).
    partial : dict, optional
        Filled as the work proceeds (stage, generic answer, points found so far): what an
        interrupted run (time limit) reports.

    Returns
    -------
    FamilyDecision
        ``generic`` (the answer over ``Q(p)``), ``points`` (one parameter: every exceptional
        value of degree ``<= degree``, each with its verdict and certificate),
        ``higher_degree`` candidates, ``conditions`` (several parameters) and ``complete``.

    Raises
    ------
    InputError, DimensionError, ParseError
        Bad ``varpi``, ``mode`` or ``degree``; matrices that are not square, do not fit, or
        have entries that are not rational functions over ``Q``.
    BudgetExhausted
        A decision ran out of states, the chain enumeration exceeded :data:`MAX_CHAINS`, or
        ``timeout`` (or the time limit of an enclosing :func:`verify.runtime.budget.time_limit`)
        passed; ``stats`` carries the partial results.

    See Also
    --------
    verify.decision.decide.decide : the same question for one plant (a family at one point).
    verify.decision.decide.max_varpi : the ``varpi=None`` question for one plant.
    verify.systems.inputs.family_of : a family from SymPy matrices.
    verify.symbolic.exceptional.exceptional_set : the parameter values where a rank drops.
    verify.certify.certificate.check_certificate :
        re-checks the certificate of each exceptional point.

    References
    ----------
    ``assump:consecutiveDOS``; Theorem A of :mod:`verify.family.structure`, Theorems B-C of
    :mod:`verify.family.conditions`, the Corollary of this module.

    Examples
    --------
    >>> import sympy
    >>> k = sympy.Symbol("k")
    >>> decide_family((sympy.Matrix([[0, 1], [-1, k]]), sympy.Matrix([[1, 0]])), varpi=1)
    FamilyDecision('family', observability, varpi = 1: generic observable; exceptional k = 0: not_observable)
    """
    with time_limit(timeout, what="decide_family"):
        return _decide_family(family, varpi, mode, degree, max_states, progress, partial)


def _decide_family(family, varpi, mode, degree, max_states, progress, partial) -> FamilyDecision:
    if not isinstance(family, ParametricSystem):
        from verify.systems.inputs import family_of

        family = family_of(*family) if isinstance(family, tuple) and len(family) == 2 \
            else family_of(family)
    from verify.decision.decide import DEFAULT_MAX_STATES
    from verify.dos.parameters import check_varpi
    from verify.observability.primitives import validate_mode

    if varpi is not None:
        varpi = check_varpi(varpi)
    mode = validate_mode(mode)
    degree = _validate_degree(degree)
    max_states = DEFAULT_MAX_STATES if max_states is None else max_states
    partial = {} if partial is None else partial
    names = tuple(family.parameter_names)
    one = len(names) == 1
    check_box_is_not_a_point(family)

    def stage(text: str, **more: Any) -> None:
        partial["stage"] = text
        partial.update(more)
        checkpoint()

    try:
        structure, chains, factors, poles, stats = _conditions(family, mode, degree, stage, partial)
        stage("generic point")
        gpoint = _generic_point(family, structure, factors, chains, poles)
        A, C = realization_at(family, gpoint)
        d, best = _decide_point(A, C, varpi, mode, max_states, None)
        if d.period != structure.period:
            raise ArithmeticError(f"internal error: period {d.period} at the generic point "
                                  f"{point_text(gpoint)}, but the generic period is {structure.period}")
        generic = GenericAnswer(d.verdict, best, structure.period, gpoint, d, A, C)
        partial["generic"] = {"verdict": d.verdict, "max_varpi": best, "period": structure.period,
                              "point": point_text(gpoint)}
        generic_key = _question_key(varpi, d, best)
        points: list[ExceptionalPoint] = []
        higher: list[Candidate] = []
        kept_conditions: list[Condition] = []
        if one:
            stage("real roots of the candidate factors")
            candidates, higher, unlisted = _candidate_roots(family, factors, degree)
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
                dp, bp = _decide_point(Ap, Cp, varpi, mode, max_states, None)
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


def _conditions(family, mode, degree, stage, partial) -> tuple:
    """Theorem C's candidate factors: ``(structure, chains, factors, poles, statistics)``, the
    factors irreducible, with their causes, off the poles."""
    names = tuple(family.parameter_names)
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
    return structure, chains, factors, poles, stats


def _candidate_roots(family, factors, degree) -> tuple[list, list, list]:
    """One parameter: ``(candidates, higher_degree, unlisted)``, the real roots in the box of the
    candidate factors of degree ``<= degree``, of degree up to :data:`MAX_LISTED_DEGREE`, and the
    larger factors (degree and causes), roots sorted."""
    param = family.parameters[0]
    candidates: list[Candidate] = []
    higher: list[Candidate] = []
    unlisted: list[dict] = []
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
    return candidates, higher, unlisted


def _sort_key(c):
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


def check_box_is_not_a_point(family: ParametricSystem) -> None:
    """Refuse a box that is a single point for some parameter (bad input: decide that point with
    ``--at``), before any family work.

    >>> from fractions import Fraction
    >>> from verify.symbolic.parameters import Parameter
    >>> half = Fraction(1, 2)
    >>> check_box_is_not_a_point(ParametricSystem("s", (Parameter("p", half, half),), [["p"]], [["1"]]))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: the box of p is the single point p = 1/2: decide it with --at p=1/2
    """
    for p in family.parameters:
        if p.min is not None and p.min == p.max:
            raise InputError(f"the box of {p.name} is the single point {p.name} = {p.min}: decide it with "
                             f"--at {p.name}={p.min}")
