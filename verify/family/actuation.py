"""Families on the actuation channel: the generic reachability or controllability of
``(A(p), B(p))`` under ϖ and every exceptional parameter value, through the transposed family.

For a family with an input matrix ``B(p)`` this module answers, for ``mode`` reachability or
controllability (lost control packets, :mod:`verify.actuation.decide`), what
:func:`verify.family.decide.decide_family` answers for observability: the **generic** answer
over ``Q(p)`` and, with one parameter, the **complete** list of real values of algebraic degree
``<= d`` in the box where it differs, each decided exactly at the point by
:func:`verify.actuation.decide.decide_actuation_with_max_varpi` (singular points included).

**Lemma (the transposed family).**  For every plant over a field of characteristic 0 and
every ϖ, ``(A, B)`` is controllable under ϖ iff ``(B^T, A^T)`` is reconstructable under ϖ;
where ``A`` is invertible, reachable iff controllable.

**Theorem (completeness, one parameter).**  Let ``T = (B^T, A^T)`` be the transposed family
and ``c_z`` the lowest nonzero coefficient of ``det(λI - A)`` (``det A`` when generically
invertible).  Every real value of degree ``<= d`` in the box, off the poles, where the answer
differs from the generic one is either a root of ``c_z`` or an exceptional value of ``T`` in
reconstructability mode; every such value is decided at the point, so the list is exactly
the set where the answer differs.  Reachability of a family with ``det A ≡ 0`` is refused
(:class:`~verify.runtime.errors.InputError`).

Layer: ``verify.family``, above :mod:`verify.family.decide` (the transposed family's decision)
and :mod:`verify.actuation.decide` (the decision at each point); flint only.

The proofs: :doc:`/explanation/families` (section "Families on the actuation channel").

Examples
--------
>>> from verify.systems.parametric import ParametricSystem
>>> fam = ParametricSystem("f", ("k",), [["k", "1"], ["0", "1"]], [["1", "0"]], B=[["0"], ["1"]])
>>> res = decide_actuation_family(fam, 1, "reachability", degree=1)
>>> res.generic.verdict, [(p.value.value_text("k"), p.verdict) for p in res.points]
('reachable', [('-1', 'not_reachable')])

References
----------
``assump:consecutiveDOS``; the paper's conclusion (DoS on the actuation channel).
R. M. Jungers, A. Kundu, W. P. M. H. Heemels, IEEE TAC 63(10), 2018.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

from verify.actuation.decide import VERDICTS, decide_actuation_with_max_varpi
from verify.exact.algebraic import real_roots
from verify.exact.expressions import factor_polynomial
from verify.family.conditions import DEFAULT_DEGREE, _validate_degree
from verify.family.decide import (ExceptionalPoint, FamilyDecision, GenericAnswer, _question_key,
                                  decide_family)
from verify.family.polynomials import _univariate
from verify.family.structure import _pole_factors, family_structure
from verify.runtime.budget import checkpoint, time_limit
from verify.runtime.errors import InputError
from verify.symbolic.elimination import _normalized
from verify.symbolic.matrices import SymbolicMatrix
from verify.symbolic.points import point_text
from verify.systems.parametric import ParametricSystem

__all__ = ["FAMILY_ACTUATION_MODES", "ActuationFamilyDecision", "transposed_family",
           "decide_actuation_family"]

#: The actuation modes decided for a whole family.
FAMILY_ACTUATION_MODES = ("reachability", "controllability")


@dataclass
class ActuationFamilyDecision:
    """Result of :func:`decide_actuation_family`.

    Attributes
    ----------
    family : ParametricSystem
    mode : {"reachability", "controllability"}
    varpi : int or None
        None for the ``max_varpi`` question.
    degree : int
    dual : FamilyDecision
        The transposed family ``(B^T, A^T)`` decided in reconstructability mode.
    generic : GenericAnswer
        ``decision`` an :class:`~verify.actuation.decide.ActuationDecision`; ``C`` holds ``B``.
    points : list of ExceptionalPoint
        One parameter: every value of degree ``<= degree`` where the answer differs (complete).
    singular_values : list of ExceptionalPoint
        The roots of ``c_z`` of degree ``<= degree`` in the box, each decided at the point
        (whether or not its answer differs).
    statistics : dict
    complete : bool
    reason : str
    """

    family: ParametricSystem
    mode: str
    varpi: int | None
    degree: int
    dual: FamilyDecision
    generic: GenericAnswer
    points: list
    singular_values: list
    statistics: dict
    complete: bool
    reason: str

    @property
    def higher_degree(self) -> list:
        return self.dual.higher_degree

    @property
    def conditions(self) -> list:
        return self.dual.conditions

    def __repr__(self) -> str:
        q = "max_varpi" if self.varpi is None else f"varpi = {self.varpi}"
        g = self.generic
        answer = f"max_varpi {g.max_varpi}" if self.varpi is None else g.verdict
        name = self.family.parameter_names[0]
        pts = ", ".join(f"{name} = {p.value}: " + (f"max_varpi {p.max_varpi}" if self.varpi is None
                                                  else p.verdict) for p in self.points)
        rest = f"; exceptional {pts}" if self.points else (
            f"; {len(self.conditions)} candidate condition(s)" if self.conditions else "; no exceptional value")
        return (f"ActuationFamilyDecision({self.family.name!r}, {self.mode}, {q}: generic {answer}{rest}"
                f"{'' if self.complete else '; NOT complete'})")


def _transpose(M: SymbolicMatrix) -> SymbolicMatrix:
    return SymbolicMatrix([M[i, j] for j in range(M.ncols()) for i in range(M.nrows())],
                          M.ncols(), M.nrows(), M.parameters)


def transposed_family(family: ParametricSystem) -> ParametricSystem:
    """``(B^T, A^T)`` as a family (``C^T`` as its input matrix, so the poles are the same).

    >>> from verify.systems.parametric import ParametricSystem
    >>> fam = ParametricSystem("f", ("k",), [["k", "1"], ["0", "1"]], [["1", "0"]], B=[["0"], ["1"]])
    >>> t = transposed_family(fam)
    >>> t.A.to_strings(), t.C.to_strings()
    ([['k', '0'], ['1', '1']], [['0', '1']])
    """
    if family.B is None:
        raise InputError(f"family {family.name} has no input matrix B: the actuation modes are about "
                         "lost control packets and need B (add B to the system file)")
    return ParametricSystem(f"{family.name}_transposed", family.parameters, _transpose(family.A),
                            _transpose(family.B), B=_transpose(family.C), description=family.description,
                            source=family.source)


def decide_actuation_family(family: ParametricSystem, varpi: int | None = None,
                            mode: str = "controllability", degree: int = DEFAULT_DEGREE, *,
                            max_states: int | None = None, timeout: float | None = None,
                            progress: Any = None, partial: dict | None = None
                            ) -> ActuationFamilyDecision:
    """The generic reachability or controllability of a family and every exceptional value.

    Parameters
    ----------
    family : ParametricSystem
        With an input matrix ``B``.
    varpi : int or None
        The verdict under at most ``varpi`` consecutive lost control packets, or (None)
        ``max_varpi``.
    mode : {"reachability", "controllability"}
    degree : int
        List every exceptional real value of algebraic degree ``<= degree``.
    max_states, timeout, progress, partial
        As in :func:`verify.family.decide.decide_family` (for the transposed family; each point
        decision has ``max_states`` too).

    Returns
    -------
    ActuationFamilyDecision

    Raises
    ------
    InputError
        No ``B``; a mode other than reachability or controllability; reachability when
        ``det A(p) ≡ 0``.
    BudgetExhausted
        As :func:`verify.family.decide.decide_family`.

    See Also
    --------
    verify.family.decide.decide_family : the sensor-channel question of a family.
    verify.actuation.decide.decide_actuation : the question at one plant.

    References
    ----------
    ``assump:consecutiveDOS``; the Lemma and Theorem of this module.

    Examples
    --------
    >>> from verify.systems.parametric import ParametricSystem
    >>> fam = ParametricSystem("osc", ("k",), [["0", "1"], ["-1", "k"]], [["1", "0"]], B=[["0"], ["1"]])
    >>> decide_actuation_family(fam, None, "controllability", degree=1)
    ActuationFamilyDecision('osc', controllability, max_varpi: generic max_varpi unbounded; exceptional k = -1: max_varpi 1, k = 0: max_varpi 0, k = 1: max_varpi 1)
    """
    if mode not in FAMILY_ACTUATION_MODES:
        if mode in ("detectability", "stabilizability"):
            raise InputError(f"mode {mode} of a family has no generic answer (it can change on whole "
                             "intervals of the parameter): decide_asymptotic_family of "
                             "verify.family.asymptotic splits the box into pieces")
        raise InputError(f"mode must be one of {', '.join(FAMILY_ACTUATION_MODES)}, got {mode!r}")
    degree = _validate_degree(degree)
    dual_family = transposed_family(family)
    with time_limit(timeout, what="decide_family"):
        structure = family_structure(family)
        if mode == "reachability" and structure.zero_multiplicity > 0:
            raise InputError(f"A of family {family.name} is singular for every parameter value: "
                             "reachability of such a family is not decided (ask --mode controllability, "
                             "or decide a point with --at)")
        dual = decide_family(dual_family, varpi, "reconstructability", degree, max_states=max_states,
                             progress=progress, partial=partial)
        return _assemble(family, mode, varpi, degree, dual, structure, max_states)


def _decide_at(family, point, varpi, mode, max_states):
    from verify.decision.decide import DEFAULT_MAX_STATES

    system = family.at(point)
    d, best = decide_actuation_with_max_varpi(system.A, system.B, varpi, mode,
                                              max_states=DEFAULT_MAX_STATES if max_states is None
                                              else max_states)
    return d, best, system.A, system.B


def _mapped(mode: str, dual_verdict: str) -> str:
    holds, fails = VERDICTS[mode]
    return holds if dual_verdict in ("observable", "reconstructable") else fails


def _assemble(family, mode, varpi, degree, dual, structure, max_states) -> ActuationFamilyDecision:
    names = family.parameter_names
    g = dual.generic
    d, best, A, B = _decide_at(family, g.point, varpi, mode, max_states)
    if (best, d.verdict) != (g.max_varpi, _mapped(mode, g.verdict)):
        raise ArithmeticError(f"internal error: at {point_text(g.point)} the {mode} answer "
                              f"({d.verdict}, max_varpi {best}) is not the transposed family's "
                              f"({g.verdict}, max_varpi {g.max_varpi})")
    generic = GenericAnswer(d.verdict, best, g.period, g.point, d, A, B)
    generic_key = _question_key(varpi, d, best)
    points, singular = [], []
    stats = dict(dual.statistics)
    if dual.complete:
        name = names[0]
        singular = _singular_values(family, structure, degree)
        keys = {s.value_text(name) for s in singular}
        for p in dual.points:                    # off c_z: the Lemma gives the same answer
            if p.value.value_text(name) in keys:
                continue
            checkpoint({"stage": "actuation: exceptional values"})
            dp, bp, Ap, Bp = _decide_at(family, {name: p.value}, varpi, mode, max_states)
            if (bp, dp.verdict) != (p.max_varpi, _mapped(mode, p.verdict)):
                raise ArithmeticError(f"internal error: at {name} = {p.value} the {mode} answer differs "
                                      "from the transposed family's")
            points.append(ExceptionalPoint(p.value, p.causes, dp.verdict, bp, dp, Ap, Bp))
        causes = {p.value.value_text(name): p.causes for p in dual.points}
        decided = []
        for value in singular:
            checkpoint({"stage": "actuation: singular values"})
            dp, bp, Ap, Bp = _decide_at(family, {name: value}, varpi, mode, max_states)
            cause = causes.get(value.value_text(name), ("singular A",))
            decided.append(ExceptionalPoint(value, cause, dp.verdict, bp, dp, Ap, Bp))
            if _question_key(varpi, dp, bp) != generic_key:
                points.append(decided[-1])
        singular = decided
        points.sort(key=functools.cmp_to_key(lambda a, b: a.value.compare(b.value)))
        stats.update(singular_values=len(singular), exceptional_points=len(points))
    q = "max_varpi" if varpi is None else f"verdict under varpi = {varpi}"
    reason = (f"{mode} of (A, B) under varpi equals reconstructability of the transposed family "
              f"(B^T, A^T) (and reachability equals controllability where A is invertible); generic "
              f"{q} decided at the regular point {point_text(g.point)} of the transposed family")
    if dual.complete:
        reason += (f"; every real value of degree <= {degree} in the box where it differs is listed: the "
                   f"transposed family's exceptional values and the {len(singular)} root(s) of the lowest "
                   "coefficient of det(lambda I - A), each decided at the point")
    reason += "; transposed family: " + dual.reason
    return ActuationFamilyDecision(family, mode, varpi, degree, dual, generic, points, singular, stats,
                                   dual.complete, reason)


def _singular_values(family, structure, degree) -> list:
    """Real roots of ``c_z`` of degree ``<= degree`` in the box, off the poles (one parameter)."""
    if structure.lowest.is_constant():
        return []
    names = structure.names
    poles = {str(p) for p in _pole_factors(family, names)}
    param = family.parameters[0]
    out = []
    _, factors = factor_polynomial(structure.lowest)
    for f, _e in factors:
        f = _normalized(f)
        if f.is_constant() or str(f) in poles:
            continue
        u = _univariate(f, 0)
        if u.degree() > degree:
            continue
        out.extend(a for a in real_roots(u) if param.contains(a))
    out.sort(key=functools.cmp_to_key(lambda a, b: a.compare(b)))
    return out
