"""The JSON documents of a family: the decision (``dosbench decide FAMILY --json``) with a
certificate at every point, and the structure (``dosbench structure FAMILY``).

Layer: ``verify.family``, above :mod:`verify.family.structure` and :mod:`verify.family.conditions`;
:mod:`verify.decision.decide` writes the certificates.  It takes a
:class:`verify.family.decide.FamilyDecision` as it comes and imports nothing of that module.

Examples
--------
>>> from verify.systems.files import load_system
>>> doc = structure_document(load_system("oscillator_k", allow_parameters=True), 1)
>>> doc["characteristic_polynomial"], doc["complete"]
('lambda^2 - lambda*k + 1', True)

References
----------
``assump:consecutiveDOS``; Theorems A-C of :mod:`verify.family.structure` and
:mod:`verify.family.conditions`.
"""

from __future__ import annotations

import functools
from typing import Any

from verify.exact.algebraic import RealAlgebraic, real_roots
from verify.exact.expressions import factor_polynomial
from verify.family.conditions import DEFAULT_DEGREE, _validate_degree, ratio_conditions
from verify.family.polynomials import _univariate
from verify.family.structure import _pole_factors, family_structure
from verify.runtime.budget import checkpoint
from verify.symbolic.elimination import _normalized
from verify.symbolic.points import point_text
from verify.systems.parametric import ParametricSystem

__all__ = ["family_document", "actuation_family_document", "structure_document"]


def _point_json(name: str, value: RealAlgebraic) -> dict:
    out = value.to_json(name)
    out["degree"] = value.degree
    return out


def _box(family: ParametricSystem) -> dict:
    """``{name: {"min", "max"}}`` of the parameters, exact strings or None."""
    from verify.exact.numbers import format_rational

    return {p.name: {"min": None if p.min is None else format_rational(p.min),
                     "max": None if p.max is None else format_rational(p.max)} for p in family.parameters}


def _certificate(decision, best, A, C, system: str, varpi: int | None) -> dict:
    from verify.decision.decide import decision_document

    doc = decision_document(decision, A, C, system=system, max_varpi=best, seconds=None)
    if varpi is None and best == "unbounded":
        doc["varpi"] = None
    return doc


def _answers(result: Any, certificate: Any) -> tuple:
    """``generic, exceptional_points, higher_degree_candidates, exceptional_conditions, box`` of a
    family result, the certificates built by ``certificate(decision, best, A, M, system, varpi)``."""
    fam = result.family
    names = list(fam.parameter_names)
    g = result.generic
    where = point_text(g.point)
    generic = {"verdict": g.verdict, "max_varpi": g.max_varpi, "period": g.period,
               "point": [v.to_json(n) for n, v in g.point.items()],
               "certificate": certificate(g.decision, g.max_varpi, g.A, g.C, f"{fam.name} at {where}",
                                          result.varpi)}
    points = []
    for p in result.points:
        pt = {names[0]: p.value}
        entry = _point_json(names[0], p.value)
        entry.update(verdict=p.verdict, max_varpi=p.max_varpi, cause=list(p.causes),
                     certificate=certificate(p.decision, p.max_varpi, p.A, p.C,
                                             f"{fam.name} at {point_text(pt)}", result.varpi))
        points.append(entry)
    higher = []
    for h in result.higher_degree:
        entry = _point_json(names[0], h.value)
        entry["cause"] = list(h.causes)
        higher.append(entry)
    conditions = [{"polynomial": str(c.polynomial), "cause": list(c.causes)} for c in result.conditions]
    return generic, points, higher, conditions, _box(fam)


def family_document(result: Any, *, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide FAMILY --json`` (keys in documented order).

    Every exceptional point and the generic answer carry a ``certificate``: the complete
    ``dosbench decide --json`` document of the rational plant at that point (the realization by
    restriction of scalars at an algebraic point), which ``dosbench certify`` re-checks.

    Parameters
    ----------
    result : verify.family.decide.FamilyDecision
        What :func:`verify.family.decide.decide_family` returned.
    seconds : float, optional
        Wall time, recorded under ``seconds``.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> from verify.family.decide import decide_family
    >>> doc = family_document(decide_family(load_system("oscillator_k", allow_parameters=True), degree=1))
    >>> doc["generic"]["max_varpi"], [(p["value"], p["max_varpi"]) for p in doc["exceptional_points"]]
    ('unbounded', [('-1', 1), ('0', 0), ('1', 1)])
    >>> doc["complete"], sorted({h["minimal_polynomial"] for h in doc["higher_degree_candidates"]})
    (True, ['k^2 - 2', 'k^2 - 3'])
    """
    fam = result.family
    names = list(fam.parameter_names)
    generic, points, higher, conditions, box = _answers(result, _certificate)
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


def _actuation_certificate(decision, best, A, B, system: str, varpi: int | None) -> dict:
    from verify.actuation.decide import actuation_document

    doc = actuation_document(decision, A, B, system=system, max_varpi=best, seconds=None)
    if varpi is None and best == "unbounded":
        doc["varpi"] = None
    return doc


def _singular_json(fam, result, p) -> dict:
    name = fam.parameter_names[0]
    entry = _point_json(name, p.value)
    entry.update(verdict=p.verdict, max_varpi=p.max_varpi,
                 certificate=_actuation_certificate(p.decision, p.max_varpi, p.A, p.C,
                                                    f"{fam.name} at {point_text({name: p.value})}",
                                                    result.varpi))
    return entry


def actuation_family_document(result: Any, *, seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide FAMILY --mode reachability|controllability --json``.

    Kind ``actuation_family`` (schema ``decide-family-actuation``): the keys of the family
    document, ``inputs`` instead of ``outputs``, every ``certificate`` the ``dosbench decide
    --mode MODE --json`` document of the plant at the point (kind ``actuation``), and
    ``transposed``: the family document of ``(B^T, A^T)`` in reconstructability mode.

    Parameters
    ----------
    result : verify.family.actuation.ActuationFamilyDecision
    seconds : float, optional

    Examples
    --------
    >>> from verify.systems.parametric import ParametricSystem
    >>> from verify.family.actuation import decide_actuation_family
    >>> fam = ParametricSystem("f", ("k",), [["k", "1"], ["0", "1"]], [["1", "0"]], B=[["0"], ["1"]])
    >>> doc = actuation_family_document(decide_actuation_family(fam, 1, "reachability", degree=1))
    >>> doc["kind"], doc["generic"]["verdict"], [(p["value"], p["verdict"]) for p in doc["exceptional_points"]]
    ('actuation_family', 'reachable', [('-1', 'not_reachable')])
    >>> doc["generic"]["certificate"]["kind"], doc["transposed"]["mode"]
    ('actuation', 'reconstructability')
    """
    fam = result.family
    generic, points, higher, conditions, box = _answers(result, _actuation_certificate)
    return {
        "kind": "actuation_family",
        "system": fam.name,
        "parameters": list(fam.parameter_names),
        "box": box,
        "n": fam.n,
        "inputs": fam.B.ncols(),
        "mode": result.mode,
        "varpi": result.varpi,
        "degree": result.degree,
        "A": fam.A.to_strings(),
        "B": fam.B.to_strings(),
        "C": fam.C.to_strings(),
        "generic": generic,
        "exceptional_points": points,
        "higher_degree_candidates": higher,
        "exceptional_conditions": conditions,
        "singular_values": [_singular_json(fam, result, v) for v in result.singular_values],
        "statistics": dict(result.statistics),
        "complete": result.complete,
        "reason": result.reason,
        "transposed": family_document(result.dual),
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
    box = _box(family)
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
