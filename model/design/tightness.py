"""Design tightness: where the closed loop with a designed coder stops converging, per attacker.

Layer: ``model``, above :mod:`model.design.certificate` (the designed coder),
:mod:`model.design.problem` (the zoom-out limits) and :mod:`model.control.tightness`.

Tightness (:func:`design_tightness`)
------------------------------------
:func:`model.control.tightness.tightness_threshold` with the designed ``R`` and ``L``: per attacker
(``eq:DoS_rule``, look-ahead), with zoom-out on (the combined coder, guaranteed only below
the zoom-out cap ``nu_d < 1/eta`` of ``thm:DoS_duration``) and zoom-in only (from
``|x0| <= E0``).

References
----------
``eq:DoS_rule``, ``eq:nu_d_cond_example``, ``thm:DoS_duration``,
``thm:DoS_frequency_duration``, ``assum:initial_bound``, Section V.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from model.control.floats import float_vector
from model.control.simulate import SECTION_V_X0
from model.design.certificate import CoderDesign
from model.design.problem import zoom_out_limits
from verify.runtime.errors import DimensionError, InputError

__all__ = [
    "TIGHTNESS_ATTACKERS",
    "design_tightness",
]

#: The attackers of the tightness runs (``eq:DoS_rule`` and the look-ahead attacker).
TIGHTNESS_ATTACKERS = ("rule18", "lookahead")
#: Section V's DoS constants ``Pi_d`` (``eq:nu_d_cond_example``) and ``Pi_f``.
_TIGHT_PI_D, _TIGHT_PI_F = 2, 1


def _zoom_out_cap(d: "CoderDesign", variable: str, nu_d=None) -> float | None:
    """The largest value of ``variable`` for which a zoom-out theorem holds (None: no cap).

    ``thm:DoS_duration``: ``nu_d < 1/eta``; ``thm:DoS_frequency_duration`` (only when the
    attacker also obeys a frequency bound, i.e. the general schemes):
    ``nu_d < 1 - (eta - 1) nu_f``.  Either suffices for the zoom-out stage.
    """
    limits = zoom_out_limits(d.problem)
    if limits is None:
        return None
    p = d.problem
    dur = limits["thm:DoS_duration"]
    if variable == "nu_d":
        fd = limits["thm:DoS_frequency_duration"] if p.general else None
        return dur if fd is None else max(dur, fd)
    nu_d = float(p.nu_d if nu_d is None else nu_d)
    if nu_d < dur:
        return None
    eta = limits["eta"]
    return (1 - nu_d) / (eta - 1) if eta > 1 else None


def design_tightness(d: "CoderDesign", *, attackers=TIGHTNESS_ATTACKERS, modes=("zoom-out", "zoom-in"),
                     steps: int = 2500, iterations: int = 6, x0=None, E0: float = 0.01,
                     kappa: float = 0.01, nu_d=None, progress=None) -> list[dict]:
    """Where the closed loop with the designed coder stops converging (bisection, per attacker).

    :func:`model.control.tightness.tightness_threshold` with the designed ``R`` and ``L`` (and the
    plant's ``K``), under ``eq:DoS_rule`` (``rule18``) and the look-ahead attacker, on the
    objective's variable: ``nu_d`` (objectives ``nu_d`` and ``N``; the general schemes with
    the frequency bound ``(Pi_f, nu_f) = (1, nu_f)`` of the problem) or ``nu_f`` (objective
    ``nu_f``, at the problem's ``nu_d``); ``Pi_d = 2`` as in Section V.

    ``modes``: ``"zoom-out"`` runs the combined coder (zoom-out first, ``E0 = kappa = 0.01``,
    Section V); ``"zoom-in"`` runs zoom-in only from ``|x0| <= E0`` with ``E0 = |x0|_inf``
    (``assum:initial_bound``, what the zoom-in bound assumes).  The bound the combined coder
    is guaranteed for is ``min(bound, cap)``, ``cap`` from :func:`zoom_out_limits`
    (``thm:DoS_duration``: ``nu_d < 1/eta``): above the cap the greedy zoom-out attacker can
    deny the ``eta`` consecutive outputs the state bound needs, so the zoom-out runs are
    expected to stop there, not at the zoom-in bound.  The bracket is
    ``[0.8 min(bound, cap), min(1.25 bound, 0.99)]`` (``nu_f``: at most ``min(0.5, 1 - nu_d)``);
    no threshold is claimed unless ``lo`` converges and ``hi`` does not.

    Parameters
    ----------
    d : CoderDesign
    attackers : sequence of str
    modes : sequence of {"zoom-out", "zoom-in"}
        ``"zoom-out"`` is skipped for a zoom-in-only design.
    steps, iterations : int
        Horizon of each run and bisection steps.
    x0 : sequence of float, optional
        Initial state (default: Section V's ``(0, 0.5, 0.5, 1)`` for ``n = 4``, else ones).
    E0, kappa : float
        Zoom-out settings.
    nu_d : number, optional
        General schemes: bisect ``nu_f`` at this ``nu_d`` instead (the bound is then the
        certified ``nu_f`` bound at ``(N, nu_d)``, :func:`model.design.certified_bounds.nu_f_bound_enclosure`),
        as Section V does for ``thm:state_conv`` at ``nu_d = 0.15``.
    progress : callable, optional
        Called with one line per finished search.

    Returns
    -------
    list of dict
        Per (mode, attacker): ``attacker``, ``zoom_out`` (bool), ``variable``, ``bound`` (the
        certified lower end), ``zoom_out_cap`` (null when none applies), ``capped`` (the cap
        is below the bound), ``E0``, ``x0``, the :meth:`TightnessResult.to_json` keys
        (``bracket``, ``bracketed``, ``empirical_threshold``, ``last_converging``,
        ``first_not_converging``, ``monotone``, ``steps``, ``evaluations``, ``note``), and
        ``ratio`` (threshold / the bound the mode is guaranteed for).
    """
    from model.control.tightness import tightness_threshold
    from model.control.transforms import user_transform

    from model.design.certified_bounds import float_down, nu_f_bound_enclosure
    from verify.exact.numbers import parse_rational

    p = d.problem
    variable = "nu_f" if p.objective == "nu_f" else "nu_d"
    at_nu_d = None
    if nu_d is not None:
        if not p.general:
            raise InputError(f"{p.scheme} has no frequency bound to bisect: drop nu_d")
        at_nu_d = parse_rational(nu_d, "nu_d")
        variable = "nu_f"
        ball = nu_f_bound_enclosure(d.certified, d.N, at_nu_d)
        bound = None if ball is None else min(float_down(ball), 0.5, 1 - float(at_nu_d))
    elif p.objective == "N":
        bound = d.nu_d_interval[0] if d.nu_d_interval else None
    else:
        bound = d.certified_interval[0]
    if bound is None or not bound > 0:
        return []
    fixed_nu_d = at_nu_d if at_nu_d is not None else p.nu_d
    n = p.gains.n
    x0 = tuple(float_vector(x0 if x0 is not None else
                            (SECTION_V_X0 if n == len(SECTION_V_X0) else (1.0,) * n), "x0"))
    if len(x0) != n:
        raise DimensionError(f"x0 must have n = {n} entries, got {len(x0)}")
    R = d.R_float
    T = user_transform(np.real(R), R_imag=np.imag(R) if np.iscomplexobj(R) else None)
    if variable == "nu_d":
        fixed = dict(Pi_d=_TIGHT_PI_D)
        if p.general:
            fixed.update(Pi_f=_TIGHT_PI_F, nu_f=p.nu_f)
        upper = 0.99
    else:
        fixed = dict(Pi_d=_TIGHT_PI_D, nu_d=fixed_nu_d, Pi_f=_TIGHT_PI_F)
        upper = min(0.5, 1 - float(fixed_nu_d))
    cap = _zoom_out_cap(d, variable, fixed_nu_d)
    gains = d.gains()
    out = []
    for mode in modes:
        if mode not in ("zoom-out", "zoom-in"):
            raise InputError(f"tightness mode must be zoom-out or zoom-in, got {mode!r}")
        zoom_out = mode == "zoom-out"
        if zoom_out and not p.zoom_out:
            continue
        guaranteed = min(bound, cap) if (zoom_out and cap is not None) else bound
        lo = Fraction(0.8 * guaranteed).limit_denominator(10**6)
        hi = Fraction(min(1.25 * bound, upper)).limit_denominator(10**6)
        e0 = E0 if zoom_out else max(E0, max(abs(v) for v in x0))
        for attacker in attackers:
            t = tightness_threshold(gains, p.scheme, d.N, variable=variable, bracket=(lo, hi),
                                    attacker=attacker, x0s=(x0,), steps=steps, iterations=iterations,
                                    R=T, E0=e0, kappa=kappa, zoom_out=zoom_out, **fixed)
            doc = t.to_json()
            thr = doc["empirical_threshold"]
            rec = {"attacker": attacker, "zoom_out": zoom_out, "variable": variable, "bound": bound,
                   "nu_d": None if variable == "nu_d" else float(fixed_nu_d),
                   "zoom_out_cap": cap if zoom_out else None,
                   "capped": bool(zoom_out and cap is not None and cap < bound),
                   "guaranteed": guaranteed, "E0": e0, "x0": list(x0), **doc,
                   "ratio": None if thr is None else thr / guaranteed}
            if rec["capped"]:
                rec["note"] += (f"; with zoom-out the coder is guaranteed only for {variable} < "
                                f"{cap:.4g} (zoom-out conditions, thm:DoS_duration: the greedy zoom-out "
                                f"attacker denies the eta consecutive outputs beyond it), below the "
                                f"zoom-in bound {bound:.4g}")
            out.append(rec)
            if progress is not None:
                progress(f"tightness {p.label} free {p.free} {mode} {attacker}: "
                         + (f"{variable} ~ {thr:.4f} (guaranteed {guaranteed:.4f}, bound {bound:.4f})"
                            if thr is not None else "no bracket"))
    return out
