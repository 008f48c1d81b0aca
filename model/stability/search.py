"""The certified CJSR interval: cycles below, polytopes and quadratic lifts above, within a time limit.

Layer: ``model.stability``, its top (imports the proposers of this subpackage and
:mod:`verify.stability`).

:func:`certified_jsr` runs, until the relative width ``(upper − lower)/lower ≤ tol`` or the time
limit (:func:`verify.runtime.budget.time_limit`, given by ``timeout`` or by the caller):

1. candidate cycles (:func:`model.stability.cycles.candidate_cycles`), the best few certified
   exactly (:func:`verify.stability.lower.cycle_lower_bound`): the ``lower`` bound;
2. the trivial bound ``max_m ‖A_m‖_∞`` (exact): an ``upper`` bound from the start;
3. an invariant polytope (:func:`model.stability.polytope.polytope_bound`) at ``γ`` just above
   the lower bound, from each candidate cycle: tight when the cycle is spectrum maximizing;
4. path-complete quadratic functions on the ``k``-step lifts, ``k = 1, 2, …``
   (:func:`model.stability.quadratic.quadratic_bound`) while the lift stays small.

Every bound returned has been checked in exact arithmetic; when the time runs out the best
certified interval so far is returned (``reached_tol`` false), never an uncertified one.

Examples
--------
>>> from verify.stability.problem import parse_switched_system
>>> p = parse_switched_system({"modes": {"a": [[-1, -1], [-4, 0]], "b": [[3, 3], [-2, 1]]}})
>>> r = certified_jsr(p)
>>> r.verdict, r.reached_tol, r.to_dict()["lower"][:10], r.to_dict()["certificate"]["upper"]["kind"]
('unstable', True, '3.91738471', 'polytope')
"""

from __future__ import annotations

import time
from fractions import Fraction

from model.stability.cycles import candidate_cycles
from model.stability.polytope import polytope_bound
from model.stability.quadratic import quadratic_bound, walk_count
from verify.exact.numbers import check_tolerance
from verify.runtime.budget import checkpoint, time_limit, validate_limit
from verify.runtime.errors import BudgetExhausted, InvalidArgument
from verify.stability.document import JsrResult, infinity_norm_bound
from verify.stability.lower import cycle_lower_bound, decimal_up
from verify.stability.problem import SwitchedSystem

__all__ = ["certified_jsr", "DEFAULT_TOL"]

#: Target relative width of the interval.
DEFAULT_TOL = Fraction(1, 10 ** 6)




def certified_jsr(system: SwitchedSystem, tol: Fraction | float | str = DEFAULT_TOL,
                  timeout: float | None = None, *, max_cycle_length: int = 8,
                  max_steps: int = 6, max_lift_walks: int = 256, max_vertices: int = 400,
                  polytope: bool = True, quadratic: bool = True, decide: bool = False) -> JsrResult:
    """A certified interval ``lower ≤ CJSR ≤ upper`` (see the module docstring).

    Parameters
    ----------
    system : SwitchedSystem
        From :func:`verify.stability.problem.parse_switched_system`.
    tol : Fraction, float or str
        Target relative width (default ``1e-6``).
    timeout : float, optional
        Seconds; the best certified interval found by then is returned.
    max_cycle_length : int
        Longest candidate cycle.
    max_steps, max_lift_walks : int
        Quadratic lifts: at most ``max_steps`` steps and ``max_lift_walks`` lifted edges.
    max_vertices : int
        Give up a polytope beyond this many vertices (the cycle is probably not spectrum maximizing).
    polytope, quadratic : bool
        Which upper-bound certificates to try.
    decide : bool
        Stop as soon as the verdict is certified (``upper < 1`` or ``lower ≥ 1``), before the
        target width: what a stability question needs.

    Returns
    -------
    JsrResult
        ``stats`` holds the seconds of each stage, SDP and LP solves.

    Raises
    ------
    verify.runtime.errors.InputError
        ``tol`` not in ``(0, 1)``, a bad ``timeout``.
    verify.runtime.errors.InvalidArgument
        ``system`` is no :class:`verify.stability.problem.SwitchedSystem`, a limit
        (``max_cycle_length``, ...) no integer (a limit below 1: ``InputError``).
    verify.runtime.errors.BudgetExhausted
        Not raised for the time limit: when ``timeout`` passes, the best interval certified so
        far is returned (its verdict may be ``undecided``).

    See Also
    --------
    verify.certify.jsr.check_jsr_document : the independent re-check of ``to_dict()``.
    model.stability.loop.stability : the paper's loop without quantization under DoS.

    Examples
    --------
    >>> from verify.stability.problem import parse_switched_system
    >>> golden = parse_switched_system({"modes": {"a": [[1, 1], [0, 1]], "b": [[1, 0], [1, 1]]}})
    >>> r = certified_jsr(golden, tol="1e-6")      # the golden ratio, attained by ab
    >>> r.verdict, float(r.lower) < 1.6180339888 < float(r.upper), (r.upper - r.lower) / r.lower < 1e-6
    ('unstable', True, True)
    """
    if not isinstance(system, SwitchedSystem):
        kind = type(system).__name__ if type(system).__module__ == "builtins" else \
            f"{type(system).__module__.split('.')[0]}.{type(system).__name__}"
        raise InvalidArgument("certified_jsr needs a switched system (verify.stability.problem."
                              f"parse_switched_system of {{\"modes\": ...}}), got a {kind}")
    tol = check_tolerance(tol, "tol", target_width=True)
    max_cycle_length = validate_limit(max_cycle_length, "max_cycle_length", "steps")
    max_steps = validate_limit(max_steps, "max_steps", "steps")
    max_lift_walks = validate_limit(max_lift_walks, "max_lift_walks", "lifted edges")
    max_vertices = validate_limit(max_vertices, "max_vertices", "vertices")
    stats: dict = {"seconds": {}}
    start = time.perf_counter()
    lower_bound = None
    upper_bound = infinity_norm_bound(system)
    try:
        with time_limit(timeout, what="jsr"):
            t = time.perf_counter()
            candidates = candidate_cycles(system, max_length=max_cycle_length)
            for _, cycle in candidates[:3]:
                b = cycle_lower_bound(system, cycle)
                if lower_bound is None or b.lower > lower_bound.lower:
                    lower_bound = b
            stats["seconds"]["lower"] = time.perf_counter() - t

            def done() -> bool:
                if decide and (upper_bound.upper < 1 or lower_bound.lower >= 1):
                    return True
                return upper_bound.upper - lower_bound.lower <= tol * lower_bound.lower

            if polytope and not done() and lower_bound.lower > 0:
                t = time.perf_counter()
                # an exact lower bound (a rational or unimodular eigenvalue): try gamma = lower itself
                b = polytope_bound(system, lower_bound.cycle, lower_bound.lower, max_vertices=max_vertices,
                                   stats=stats, exact_eigenvalue=True)
                if b is not None and b.upper < upper_bound.upper:
                    upper_bound = b
                gamma = decimal_up(Fraction(lower_bound.estimate) * (1 + tol / 4))
                gamma = max(gamma, decimal_up(lower_bound.lower * (1 + tol / 4)))
                for _, cycle in candidates[:3] if not done() else ():
                    checkpoint()
                    b = polytope_bound(system, cycle, gamma, max_vertices=max_vertices, stats=stats)
                    if b is not None and b.upper < upper_bound.upper:
                        upper_bound = b
                        break
                stats["seconds"]["polytope"] = time.perf_counter() - t
            if quadratic and not done():
                t = time.perf_counter()
                for k in range(1, max_steps + 1):
                    if k > 1 and walk_count(system, k) > max_lift_walks:
                        break
                    # coarse first, then to the target: a time limit keeps the coarse bound
                    coarse = quadratic_bound(system, k, lower_bound.lower, max(float(tol), 1e-3), stats=stats)
                    if coarse is not None and coarse.upper < upper_bound.upper:
                        upper_bound = coarse
                    if done():
                        break
                    if float(tol) >= 1e-3 or coarse is None:
                        continue
                    b = quadratic_bound(system, k, lower_bound.lower, float(tol), stats=stats,
                                        hi=float(coarse.gamma))
                    if b is not None and b.upper < upper_bound.upper:
                        upper_bound = b
                    if done():
                        break
                stats["seconds"]["quadratic"] = time.perf_counter() - t
    except BudgetExhausted:
        stats["budget_exhausted"] = True
    if lower_bound is None:   # the time ran out before any cycle: the first transition's loop, if any
        from verify.stability.lower import CycleBound

        lower_bound = CycleBound((), 0, Fraction(0), 0.0)
    stats["seconds"]["total"] = time.perf_counter() - start
    return JsrResult(system, lower_bound, upper_bound, tol, stats)
