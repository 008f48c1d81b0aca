"""The generic ν_d* of a family (``assump:duration``) and every exceptional parameter value.

At one plant the exact threshold ``ν_d* = 1 - max{|R| : V_R ≠ {0}}/L`` of the duration bound
(:func:`verify.worsttime.duration.nu_d_threshold`) depends only on whether ``A`` is singular
(observability: ``ν_d* = 0``) or nilpotent (reconstructability: ``ν_d* = 1``, included), on
``L`` and on which residue sets ``R ∋ 0`` have ``V_R ≠ {0}``.

**Theorem (the generic threshold).**  At a regular point of the family (Theorem B of
:mod:`verify.family.conditions`) ``ν_d*`` and whether it is included equal their values over
``Q(p)``.  With one parameter every real value of degree ``<= d`` in the box, off the poles,
where they differ is a root of a candidate polynomial of Theorem C; each such root is decided
at the point, so the list is exactly the set where ``ν_d*`` differs.

Layer: ``verify.family``, above :mod:`verify.family.decide` (the candidates and the regular
point) and :mod:`verify.worsttime.duration` (the threshold at a point); flint only.

The proof: :doc:`/explanation/families` (section "The generic ν_d* of a family").

Examples
--------
>>> from verify.systems.files import load_system
>>> res = nu_d_threshold_family(load_system("oscillator_k", allow_parameters=True), degree=1)
>>> res.generic.value, [(p.value.value_text("k"), str(p.threshold.value)) for p in res.points]
(Fraction(1, 1), [('-1', '2/3'), ('0', '1/2'), ('1', '2/3')])

References
----------
``assump:duration``; ``eq:Obs_matrix_DoS`` (condition (C2)); Theorems B and C of
:mod:`verify.family.conditions`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from verify.family.actuation import FAMILY_ACTUATION_MODES, transposed_family
from verify.family.conditions import DEFAULT_DEGREE, _validate_degree
from verify.family.decide import check_box_is_not_a_point, _candidate_roots, _conditions, _generic_point
from verify.family.documents import _box, _point_json
from verify.family.structure import family_structure
from verify.runtime.budget import checkpoint, time_limit
from verify.runtime.errors import BudgetExhausted, InputError
from verify.symbolic.points import point_text
from verify.systems.parametric import ParametricSystem

__all__ = ["ThresholdPoint", "ThresholdFamilyDecision", "nu_d_threshold_family",
           "threshold_family_document"]


@dataclass(frozen=True)
class ThresholdPoint:
    """``ν_d*`` at one parameter value (the generic point, or an exceptional value).

    Attributes
    ----------
    point : dict of str to RealAlgebraic
    causes : tuple of str
        Of a candidate value (empty at the generic point).
    threshold : verify.worsttime.duration.Threshold
    system : verify.systems.system.System
        The plant at the point (the rational realization at an algebraic point).
    """

    point: dict
    causes: tuple
    threshold: Any
    system: Any

    @property
    def value(self):
        """The value of the first parameter (the only one of a one-parameter family)."""
        return next(iter(self.point.values()))

    def key(self) -> tuple:
        return (self.threshold.value, self.threshold.included)


@dataclass(frozen=True)
class ThresholdFamilyDecision:
    """Result of :func:`nu_d_threshold_family`.

    Attributes
    ----------
    family : ParametricSystem
    mode : str
    degree : int
    period : int
        The generic ``L``.
    generic : verify.worsttime.duration.Threshold
    generic_point : ThresholdPoint
    points : list of ThresholdPoint
        One parameter: every value of degree ``<= degree`` where ``ν_d*`` differs (complete).
    higher_degree : list of verify.family.decide.Candidate
    conditions : list of verify.family.conditions.Condition
        Several parameters: where ``ν_d*`` may differ.
    statistics : dict
    complete : bool
    reason : str
    singular_values : list of verify.family.decide.Candidate
        Actuation modes, one parameter: the candidate values where ``A`` is singular (no
        threshold is defined there).
    """

    family: ParametricSystem
    mode: str
    degree: int
    period: int
    generic: Any
    generic_point: ThresholdPoint
    points: list
    higher_degree: list
    conditions: list
    statistics: dict
    complete: bool
    reason: str
    singular_values: list = ()


def nu_d_threshold_family(family: ParametricSystem, mode: str = "observability",
                          degree: int = DEFAULT_DEGREE, *, timeout: float | None = None,
                          partial: dict | None = None) -> ThresholdFamilyDecision:
    """The generic ``ν_d*`` of a family and (one parameter) every value where it differs.

    Parameters
    ----------
    family : ParametricSystem
    mode : {"observability", "reconstructability", "reachability", "controllability"}
        The actuation modes: the threshold of the dual ``(A^-T, B^T)`` (as ``dosbench decide
        --mode MODE --nu-d-threshold`` at a point), ``A`` generically invertible.
    degree : int
        List every exceptional real value of algebraic degree ``<= degree``.
    timeout : float or None, optional
        Seconds for the whole call.
    partial : dict, optional
        Filled as the work proceeds (what an interrupted run reports).

    Returns
    -------
    ThresholdFamilyDecision

    Raises
    ------
    InputError
        Bad ``mode`` or ``degree``; a box that is one point.
    BudgetExhausted
        The chain enumeration was too large, or the time limit passed.

    See Also
    --------
    verify.worsttime.duration.nu_d_threshold : the threshold at one plant.
    verify.family.decide.decide_family : the verdict under ϖ of a family.

    References
    ----------
    ``assump:duration``; the Theorem of this module.

    Examples
    --------
    >>> import sympy
    >>> k = sympy.Symbol("k")
    >>> from verify.systems.inputs import family_of
    >>> fam = family_of(sympy.Matrix([[0, 1], [k, 0]]), sympy.Matrix([[1, 0]]))
    >>> res = nu_d_threshold_family(fam, "reconstructability", degree=1)
    >>> str(res.generic.value), [(p.value.value_text("k"), str(p.threshold.value)) for p in res.points]
    ('1/2', [('0', '1')])
    """
    from verify.observability.primitives import validate_mode

    if mode in FAMILY_ACTUATION_MODES:
        transposed_family(family)           # InputError without B
    else:
        mode = validate_mode(mode)
    degree = _validate_degree(degree)
    partial = {} if partial is None else partial
    check_box_is_not_a_point(family)

    def stage(text: str, **more: Any) -> None:
        partial["stage"] = text
        partial.update(more)
        checkpoint()

    with time_limit(timeout, what="nu_d_threshold_family"):
        try:
            return _threshold_family(family, mode, degree, stage, partial)
        except BudgetExhausted as exc:
            raise BudgetExhausted(str(exc), {**partial, **exc.stats}) from None


def _at(family, point, mode, causes=()) -> ThresholdPoint | None:
    """``ν_d*`` at a point; for an actuation mode that of the dual ``(A^-T, B^T)`` (None where
    ``A`` is singular: no threshold is defined there)."""
    from verify.worsttime.duration import nu_d_threshold

    system = family.at(point)
    if mode in FAMILY_ACTUATION_MODES:
        if system.A.det() == 0:
            return None
        from verify.systems.system import System

        dual = System(f"{system.name} dual", "discrete", system.A.inv().transpose(), system.B.transpose())
        return ThresholdPoint(point, tuple(causes), nu_d_threshold(dual.A, dual.C, "observability"), dual)
    return ThresholdPoint(point, tuple(causes), nu_d_threshold(system.A, system.C, mode), system)


def _threshold_family(family, mode, degree, stage, partial) -> ThresholdFamilyDecision:
    names = tuple(family.parameter_names)
    # the actuation modes: the conditions of the transposed family (B^T, A^T) in observability
    # mode; the threshold at each point is the dual's (A^-T, B^T)
    actuation = mode in FAMILY_ACTUATION_MODES
    if actuation:
        if family_structure(family).zero_multiplicity > 0:
            raise InputError(f"A of family {family.name} is singular for every parameter value: the "
                             f"{mode} threshold nu_d* needs an invertible A")
        conditions_of, conditions_mode = transposed_family(family), "observability"
    else:
        conditions_of, conditions_mode = family, mode
    structure, chains, factors, poles, stats = _conditions(conditions_of, conditions_mode, degree, stage,
                                                           partial)
    stage("generic point")
    gpoint = _generic_point(conditions_of, structure, factors, chains, poles)
    generic = _at(family, gpoint, mode)
    if generic.threshold.period != structure.period:
        raise ArithmeticError(f"internal error: period {generic.threshold.period} at the generic point "
                              f"{point_text(gpoint)}, but the generic period is {structure.period}")
    partial["generic"] = {"nu_d_threshold": str(generic.threshold.value), "point": point_text(gpoint)}
    points, higher, conditions, singular = [], [], [], []
    one = len(names) == 1
    if one:
        stage("real roots of the candidate factors")
        candidates, higher, unlisted = _candidate_roots(family, factors, degree)
        stats.update(candidate_points=len(candidates), higher_degree_candidates=len(higher),
                     unlisted_factors=unlisted)
        for i, cand in enumerate(candidates):
            partial["stage"] = f"deciding candidate {i + 1} of {len(candidates)}"
            checkpoint({"candidate": cand.value.value_text(names[0])})
            at = _at(family, {names[0]: cand.value}, mode, cand.causes)
            if at is None:
                singular.append(cand)
            elif at.key() != generic.key():
                points.append(at)
        stats["exceptional_points"] = len(points)
    else:
        conditions = factors
    g = generic.threshold
    reason = (f"generic nu_d* = {g.value} ({'included' if g.included else 'excluded'}; period L = "
              f"{structure.period}) decided at the regular point {point_text(gpoint)}: nu_d* depends only "
              "on the zero eigenvalues, L and the residue sets R with V_R != {0}, the same at every "
              "regular point (Theorem B)")
    if one:
        reason += (f"; every real value of degree <= {degree} in the box where nu_d* differs is listed "
                   f"({stats['candidate_factors']} candidate factors, {stats['candidate_points']} candidate "
                   f"points of degree <= {degree}, each decided exactly at the point)")
    else:
        reason += ("; several parameters: nu_d* can differ only on the listed hypersurfaces and on sets "
                   "of codimension >= 2; use --at to decide a point exactly")
    if actuation:
        reason += (f"; mode {mode}: the threshold of the dual (A^-T, B^T) under the same loss patterns, "
                   "the candidates those of the transposed family (B^T, A^T) in observability mode")
        if singular:
            reason += (f"; at {len(singular)} value(s) A is singular and the {mode} threshold is not "
                       "defined (singular_values)")
    if poles:
        reason += "; the family is undefined (excluded) where " + " or ".join(f"{p} = 0" for p in poles)
    return ThresholdFamilyDecision(family, mode, degree, structure.period, g, generic, points, higher,
                                   conditions, stats, one, reason, singular)


def threshold_family_document(result: ThresholdFamilyDecision, *, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide FAMILY --nu-d-threshold --json`` (kind
    ``nu_d_threshold_family``, schema ``decide-family-threshold``): every point carries the
    ``dosbench decide --nu-d-threshold --json`` document of its plant as ``certificate`` (of the
    dual ``(A^-T, B^T)`` in an actuation mode).

    >>> from verify.systems.files import load_system
    >>> doc = threshold_family_document(nu_d_threshold_family(load_system("oscillator_k", allow_parameters=True), degree=1))
    >>> doc["generic"]["nu_d_threshold"], [(p["value"], p["nu_d_threshold"]) for p in doc["exceptional_points"]]
    ('1', [('-1', '2/3'), ('0', '1/2'), ('1', '2/3')])
    """
    from verify.exact.numbers import format_rational
    from verify.worsttime.documents import threshold_document

    fam = result.family
    names = list(fam.parameter_names)

    # actuation modes: the point documents are those of the dual (A^-T, B^T), in observability mode
    cert_mode = "observability" if result.mode in FAMILY_ACTUATION_MODES else result.mode

    def entry(at: ThresholdPoint) -> dict:
        th = at.threshold
        return {"nu_d_threshold": format_rational(th.value), "threshold_included": th.included,
                "certificate": threshold_document(at.system, th, cert_mode, None)}

    g = result.generic_point
    generic = {**entry(g), "period": result.period,
               "point": [v.to_json(n) for n, v in g.point.items()]}
    generic = {k: generic[k] for k in ("nu_d_threshold", "threshold_included", "period", "point",
                                       "certificate")}
    points = [{**_point_json(names[0], p.value), "nu_d_threshold": format_rational(p.threshold.value),
               "threshold_included": p.threshold.included, "cause": list(p.causes),
               "certificate": entry(p)["certificate"]} for p in result.points]
    higher = [{**_point_json(names[0], h.value), "cause": list(h.causes)} for h in result.higher_degree]
    return {
        "kind": "nu_d_threshold_family",
        "system": fam.name,
        "parameters": names,
        "box": _box(fam),
        "n": fam.n,
        "outputs": fam.outputs,
        "mode": result.mode,
        "degree": result.degree,
        "A": fam.A.to_strings(),
        "B": None if fam.B is None else fam.B.to_strings(),
        "C": fam.C.to_strings(),
        "generic": generic,
        "exceptional_points": points,
        "higher_degree_candidates": higher,
        "exceptional_conditions": [{"polynomial": str(c.polynomial), "cause": list(c.causes)}
                                   for c in result.conditions],
        "singular_values": [{**_point_json(names[0], c.value), "cause": list(c.causes)}
                            for c in result.singular_values],
        "statistics": dict(result.statistics),
        "complete": result.complete,
        "reason": result.reason,
        "seconds": seconds,
    }
