"""The ideal loop's certified stability under DoS: the query behind ``dosbench stability``.

Layer: ``model.stability``, above :mod:`model.stability.search` (imports it, :mod:`model.design`
for the gains and :mod:`verify.stability.loop`, which builds the loop exactly and decides).

:func:`stability` takes a plant, its gains (the system's default dlqr/dlqe gains, as
``dosbench thresholds`` and ``design`` use them, read exactly through their shortest repr; or a
design file; or ``K`` and ``L`` given), a channel and a DoS model, and returns a
:class:`verify.stability.loop.StabilityResult`: the certified CJSR interval of the loop's
switched system and the verdict it proves.  :func:`stability_frontier` searches ``ϖ`` (or the
``M`` of an ``(M, K)`` window) upward.

DoS models: ``varpi`` (at most ϖ consecutive losses, ``assump:consecutiveDOS``), ``window``
``(M, K)`` (at most M losses in any K consecutive steps), ``automaton`` (any finite DoS
automaton: a file or an automaton of :mod:`verify.dos.models`), and ``duration``/``frequency``
(``assump:duration``, ``assump:freq``).  The last two are not finite automata (the attacker
saves credit), so only what is proved is reported: stability when the loop is stable under
*arbitrary* switching, instability by a periodic pattern whose loss rate fits ``ν_d`` (and
whose DoS-interval rate fits ``ν_f``), which is admissible for every ``Π_d`` from the exact
least budget on; otherwise ``undecided``.

Examples
--------
>>> r = stability("batch_reactor", varpi=1, timeout=60)
>>> r.verdict, r.jsr.verdict, r.channel
('stable', 'stable', 'sensor')
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

from verify.runtime.errors import BudgetExhausted, DesignError, InputError, InvalidArgument, SystemFileError

__all__ = ["stability", "stability_frontier", "loop_gains", "dos_model", "FrontierResult",
           "duration_instability", "ideal_loop_frontier",
           "MAX_FRONTIER", "MAX_VERTICES", "MAX_BLOCK"]

#: Polytopes beyond this many vertices are given up (a loop's cycle is rarely spectrum maximizing).
MAX_VERTICES = 60

#: The longest period ``1^a 0^b`` tried under a duration/frequency bound.
MAX_BLOCK = 120

#: The largest ϖ the frontier search tries (it stops earlier at an instability certificate).
MAX_FRONTIER = 30

_SCHEME = "estimate-contractive"   # size n: the gains of coro:simle_case, the Section V defaults


def loop_gains(system, gains: Any = None) -> tuple:
    """``(K, L, source)``: exact gains of the loop, with ``A − BK`` checked Schur exactly.

    Parameters
    ----------
    system : verify.systems.files.System
    gains : None, str, Path or dict
        None: the system's gains (the Section V defaults dlqr/dlqe, or its ``[design]`` table),
        the float gains read exactly through their shortest repr.  A path: a design file
        (``dosbench design -o``; its ``[design]`` ``K``, ``L``) or a TOML/JSON file with the keys
        ``K`` and/or ``L``.  A dict with ``K`` and/or ``L``.  A missing gain is the system's.

    Raises
    ------
    DesignError
        No ``B``; ``A − BK`` or ``A − LC`` not Schur (decided exactly).
    SystemFileError, DimensionError
        Unreadable gains, other keys, wrong shapes.
    """
    from model.control.plant import is_schur
    from model.design.resolve import resolve_coder

    if system.B is None:
        raise DesignError(f"system {system.name!r} has no input matrix B: the loop u = -K x̂ needs one")
    if gains is None:
        coder = resolve_coder(system, _SCHEME)
    elif isinstance(gains, dict):
        extra = sorted(set(gains) - {"K", "L"})
        if extra or not gains:
            raise InputError(f"gains must have the keys K and/or L, got {', '.join(map(str, gains)) or 'none'}")
        coder = resolve_coder(system, _SCHEME, K=gains.get("K"), L=gains.get("L"))
    else:
        from verify.runtime.io import parse_json, parse_toml, read_text_file

        if not isinstance(gains, (str, os.PathLike)):
            raise InvalidArgument("gains must be a dict with the keys K and/or L or the name of a gains "
                                  f"or design file (.toml or .json), got {type(gains).__name__}")
        path = Path(gains)
        text = read_text_file(path, "gains file (.toml or .json)")
        data = (parse_json if path.suffix == ".json" else parse_toml)(text, str(path), error=SystemFileError)
        if isinstance(data, dict) and "R" in data:       # a design file: its [design] K and L
            coder = resolve_coder(system, _SCHEME, R=str(path))
        elif isinstance(data, dict) and data and set(data) <= {"K", "L"}:
            coder = resolve_coder(system, _SCHEME, K=data.get("K"), L=data.get("L"))
        else:
            raise SystemFileError(f"gains file {path} must be a design file or have the keys K and/or L")
    K, L = coder.K_exact, coder.L_exact
    if not is_schur(system.A - system.B * K):
        raise DesignError(f"A - BK is not Schur stable for system {system.name!r} (decided exactly): "
                          "the loop cannot be stable even without DoS")
    source = coder.sources["K"] if coder.sources["K"] == coder.sources["L"] else \
        f"K from {coder.sources['K']}; L from {coder.sources['L']}"
    return K, L, source


def dos_model(varpi: Any = None, window: Any = None, automaton: Any = None) -> tuple:
    """``(automaton, description)`` of exactly one finite DoS model.

    ``varpi``: :func:`verify.dos.models.bounded_runs`; ``window`` ``(M, K)``:
    :func:`verify.dos.models.sliding_window`; ``automaton``: a file
    (:func:`verify.worsttime.automaton.read_automaton`) or an automaton object.

    >>> dos_model(varpi=2)[1], dos_model(window=(1, 3))[1]
    ({'varpi': 2}, {'window': [1, 3]})
    """
    from verify.dos.models import bounded_runs, sliding_window

    given = [x is not None for x in (varpi, window, automaton)]
    if sum(given) != 1:
        raise InputError("give exactly one DoS model: varpi, window or automaton")
    if varpi is not None:
        return bounded_runs(varpi), {"varpi": int(varpi)}
    if window is not None:
        M, K = window
        if not (isinstance(M, int) and isinstance(K, int)) or K < 1 or M < 0:
            raise InputError(f"window (M, K) needs integers K >= 1 and M >= 0, got {window!r}")
        return sliding_window(M, K), {"window": [M, K]}
    if isinstance(automaton, (str, Path)):
        from verify.worsttime.automaton import read_automaton

        aut = read_automaton(str(automaton))
        return aut, {"automaton": aut.to_json()}
    return automaton, {"automaton": str(automaton.graph.get("model", "automaton"))
                       if hasattr(automaton, "graph") else "automaton"}


def _loop_system(system, K, L, channel, sensor, actuation):
    from verify.stability.loop import loop_switched_system

    return loop_switched_system(system.A, system.B, system.C, K, L, channel, sensor, actuation,
                                name=f"{system.name} ({channel} channel)")


def _duration_cycles(arbitrary, lost_modes, duration, frequency, max_length, max_block=MAX_BLOCK):
    """Periodic patterns that fit the rates, best float score first: every word up to
    ``max_length``, then one burst per period (``1^a 0^b``) up to ``max_block`` steps."""
    import itertools

    import numpy as np

    from model.stability.cycles import float_modes
    from verify.dos.models import duration_count, frequency_count
    from verify.runtime.budget import checkpoint

    F = float_modes(arbitrary)
    names = arbitrary.mode_names
    scored = []
    for length in range(1, max_length + 1):
        checkpoint()
        for word in itertools.product(names, repeat=length):
            pattern = "".join("0" if m in lost_modes else "1" for m in word)
            if duration is not None and duration_count(pattern) > duration[1] * length:
                continue
            if frequency is not None and frequency_count(pattern + pattern, 2 * length) - \
                    frequency_count(pattern) > frequency[1] * length:
                continue
            P = np.eye(arbitrary.n)
            for m in word:
                P = F[m] @ P
            r = float(max(abs(np.linalg.eigvals(P)))) if P.size else 0.0
            scored.append((r ** (1 / length), length, word, pattern))
    # one burst per period, 1^a 0^b: the attacker that saves credit for a long burst
    recv, lost_mode = [m for m in names if m not in lost_modes][0], [m for m in names if m in lost_modes][0]
    for length in range(max_length + 1, max_block + 1):
        checkpoint()
        for b in range(1, length):
            a = length - b
            if duration is not None and b > duration[1] * length:
                continue
            if frequency is not None and 1 > frequency[1] * length:
                continue
            P = np.linalg.matrix_power(F[lost_mode], b) @ np.linalg.matrix_power(F[recv], a)
            r = float(max(abs(np.linalg.eigvals(P))))
            scored.append((r ** (1 / length) if r > 0 else 0.0, length, (recv,) * a + (lost_mode,) * b,
                           "1" * a + "0" * b))
    scored.sort(key=lambda s: (-round(s[0], 12), s[1]))
    return scored


def _periodic_document(word, pattern, duration, frequency) -> dict:
    """The least budgets that admit ``pattern^ω`` (over its rotations, the best one)."""
    from verify.dos.models import duration_count, frequency_count
    from verify.exact.numbers import format_rational
    from verify.stability.loop import periodic_budget

    best = None
    for i in range(len(pattern)):
        rot = pattern[i:] + pattern[:i]
        need = []
        for bound, count in ((duration, duration_count), (frequency, frequency_count)):
            need.append(None if bound is None else periodic_budget(rot, bound[1], count))
        key = tuple(x if x is not None else Fraction(0) for x in need)
        if best is None or key < best[0]:
            best = (key, i, need)
    _, i, (pi_d, pi_f) = best
    admissible = (duration is None or pi_d <= duration[0]) and (frequency is None or pi_f <= frequency[0])
    return {"pattern": pattern[i:] + pattern[:i], "rotation": i,
            "loss_fraction": format_rational(Fraction(pattern.count("0"), len(pattern))),
            "least_pi_d": None if pi_d is None else format_rational(pi_d),
            "least_pi_f": None if pi_f is None else format_rational(pi_f),
            "admissible": admissible}


def _averaged(system, K, L, channel, duration, frequency, tol, timeout, max_cycle_length):
    """The duration/frequency case: arbitrary switching above, a fitting periodic pattern below."""
    from model.stability.search import certified_jsr
    from verify.dos.models import DosConstraints
    from verify.stability.document import JsrResult
    from verify.stability.lower import cycle_lower_bound
    from verify.stability.loop import loop_modes
    from verify.stability.problem import parse_switched_system
    from verify.exact.matrices import matrix_to_strings

    if channel == "both":
        raise InputError("a duration or frequency bound applies to one channel: use --channel sensor "
                         "or actuation")
    c = DosConstraints(duration=duration, frequency=frequency)
    modes = loop_modes(system.A, system.B, system.C, K, L, channel)
    lost = {"lost"} if channel == "sensor" else {"s1a0"}
    arbitrary = parse_switched_system({"name": f"{system.name} ({channel} channel, arbitrary switching)",
                                       "modes": {m: matrix_to_strings(M) for m, M in modes.items()}})
    result = certified_jsr(arbitrary, tol=tol, timeout=timeout, max_cycle_length=max_cycle_length,
                           max_vertices=MAX_VERTICES, decide=True)
    periodic = None
    if result.verdict != "stable":
        cands = _duration_cycles(arbitrary, lost, c.duration, c.frequency, max_cycle_length)
        best = None
        for _, _, word, pattern in cands[:3]:
            b = cycle_lower_bound(arbitrary, [("*", m, "*") for m in word])
            if best is None or b.lower > best[0].lower:
                best = (b, word, pattern)
        if best is not None:
            b, word, pattern = best
            rot = _periodic_document(word, pattern, c.duration, c.frequency)["rotation"]
            cycle = [("*", m, "*") for m in word[rot:] + word[:rot]]
            b = cycle_lower_bound(arbitrary, cycle)
            result = JsrResult(arbitrary, b, result.upper_bound, result.tol, result.stats)
            periodic = _periodic_document(word[rot:] + word[:rot], pattern[rot:] + pattern[:rot],
                                          c.duration, c.frequency)
        else:
            periodic = {"pattern": None, "rotation": 0, "loss_fraction": None, "least_pi_d": None,
                        "least_pi_f": None, "admissible": False}
    from verify.exact.numbers import format_rational

    dos = {"duration": None if c.duration is None else [format_rational(x) for x in c.duration],
           "frequency": None if c.frequency is None else [format_rational(x) for x in c.frequency]}
    return result, dos, periodic


def stability(system: Any, *, channel: str = "sensor", varpi: Any = None, window: Any = None,
              automaton: Any = None, duration: Any = None, frequency: Any = None,
              actuation: dict | None = None, gains: Any = None, tol: Any = "1e-6",
              timeout: float | None = None, max_cycle_length: int = 8):
    """Certified stability of the paper's loop without quantization under a DoS model.

    Parameters
    ----------
    system : name, file, :class:`verify.System`, ``control.StateSpace`` or ``(A, B, C)``
        A plant with an input matrix ``B``.
    channel : {"sensor", "actuation", "both"}
        Which packets the attacker jams (:mod:`verify.stability.loop`).
    varpi, window, automaton : DoS model (exactly one, unless ``duration``/``frequency``)
        :func:`dos_model`; with ``both`` it is the sensor channel's model.
    duration, frequency : (Pi, nu), optional
        ``assump:duration`` / ``assump:freq`` (module docstring: only what is proved).
    actuation : dict, optional
        With ``both``: the actuation channel's model (keys ``varpi``, ``window`` or
        ``automaton``); default the sensor channel's.
    gains : see :func:`loop_gains`
    tol : relative width of the CJSR interval (default 1e-6)
    timeout : float, optional
        Seconds; the best certified interval by then decides (possibly ``undecided``).
    max_cycle_length : int
        Longest cycle (or periodic pattern) tried for the lower bound.

    Returns
    -------
    verify.stability.loop.StabilityResult
        ``verdict`` (``stable``, ``unstable`` or ``undecided``), the certified interval ``jsr``,
        the loop's matrices and the DoS model; ``to_dict()`` is the ``dosbench stability --json``
        document, which ``dosbench certify`` re-checks.

    Raises
    ------
    verify.runtime.errors.InputError
        No DoS model or two of them, a bad ``varpi``/``window``/``duration``, a plant without
        ``B``, ``A - BK`` not Schur, unreadable gains.

    See Also
    --------
    stability_frontier : the largest ``ϖ`` (or window ``M``) with a stability certificate.
    model.stability.search.certified_jsr : the certified CJSR of any switched system.
    model.sufficient.thresholds : the paper's sufficient conditions for the quantized loop.

    References
    ----------
    ``eq:controller``, ``eq:L_def``, ``assump:consecutiveDOS``, ``assump:duration``.

    Examples
    --------
    >>> r = stability("batch_reactor", varpi=3)      # the Section V gains, no quantization
    >>> r.verdict, r.jsr.lower <= r.jsr.upper < 1
    ('stable', True)
    """
    from model.control.inputs import as_system
    from model.stability.search import certified_jsr
    from verify.runtime.budget import validate_limit
    from verify.stability.loop import CHANNELS, StabilityResult

    if channel not in CHANNELS:
        raise InputError(f"channel must be one of {', '.join(CHANNELS)}, got {channel!r}")
    max_cycle_length = validate_limit(max_cycle_length, "max_cycle_length", "steps")
    system = as_system(system)
    K, L, source = loop_gains(system, gains)
    matrices = {"A": system.A, "B": system.B, "C": system.C, "K": K, "L": L}
    averaged = duration is not None or frequency is not None
    if averaged:
        if any(x is not None for x in (varpi, window, automaton, actuation)):
            raise InputError("a duration/frequency bound is one DoS model: no varpi, window or automaton with it")
        result, dos, periodic = _averaged(system, K, L, channel, duration, frequency, tol, timeout,
                                          max_cycle_length)
        key = "sensor" if channel == "sensor" else "actuation"
        return StabilityResult(system.name, channel, matrices, source, {key: dos}, result, None, periodic)
    sensor, sdesc = dos_model(varpi, window, automaton)
    act, adesc = (None, None)
    if actuation is not None:
        if channel != "both":
            raise InputError("a separate actuation-channel DoS model needs channel 'both'")
        act, adesc = dos_model(**actuation)
    loop = _loop_system(system, K, L, channel, sensor, act)
    dos = ({"sensor": sdesc} if channel == "sensor" else {"actuation": sdesc} if channel == "actuation"
           else {"sensor": sdesc, "actuation": adesc or sdesc})
    result = certified_jsr(loop, tol=tol, timeout=timeout, max_cycle_length=max_cycle_length,
                           max_vertices=MAX_VERTICES, decide=True)
    from verify.stability.loop import dos_edges, product_edges

    if channel == "both":
        start = product_edges(sensor, sensor if act is None else act)[0]
        start = f"{start[0]}|{start[1]}" if f"{start[0]}|{start[1]}" in loop.states else None
    else:
        start = dos_edges(sensor)[0]
    return StabilityResult(system.name, channel, matrices, source, dos, result,
                           start if start in loop.states else None)


@dataclass(frozen=True)
class FrontierResult:
    """The result of :func:`stability_frontier`.

    Attributes
    ----------
    largest_stable, smallest_unstable : int or None
        The largest value certified stable, the smallest certified unstable (None: not found).
    rows : list of dict
        Each tried value: ``value``, ``verdict``, ``lower``, ``upper``.
    parameter : str
        ``"varpi"`` or ``"M (window K = ...)"``.
    """

    largest_stable: int | None
    smallest_unstable: int | None
    rows: list
    parameter: str

    def to_dict(self) -> dict:
        return {"parameter": self.parameter, "largest_stable": self.largest_stable,
                "smallest_unstable": self.smallest_unstable, "rows": self.rows}


def stability_frontier(system: Any, *, channel: str = "sensor", window_length: int | None = None,
                       cap: int = MAX_FRONTIER, gains: Any = None, tol: Any = "1e-4",
                       timeout: float | None = None) -> FrontierResult:
    """The largest ``ϖ`` (or ``M`` of the window ``(M, K)`` with ``K = window_length``) with a
    stability certificate and the smallest with an instability certificate.

    Admitting more patterns can only raise the CJSR, so ``ϖ`` is tried upward from 0 and the
    search stops at the first instability certificate, at ``cap`` (``K`` for a window: ``M = K``
    is no constraint) or when the time runs out.  ``rows`` holds each tried value's verdict and
    interval.

    Returns
    -------
    FrontierResult
        ``largest_stable`` (None: not even at 0) and ``smallest_unstable`` (None: not found).
    """
    from model.control.inputs import as_system

    system = as_system(system)
    gains_exact = loop_gains(system, gains)
    start = time.perf_counter()
    rows: list = []
    largest = smallest = None
    top = cap if window_length is None else window_length
    for value in range(0, top + 1):
        left = None if timeout is None else timeout - (time.perf_counter() - start)
        if left is not None and left <= 0:
            break
        model = {"varpi": value} if window_length is None else {"window": (value, window_length)}
        try:
            r = stability(system, channel=channel, gains={"K": gains_exact[0], "L": gains_exact[1]},
                          tol=tol, timeout=left, **model)
        except BudgetExhausted:
            break
        doc = r.jsr.to_dict()
        rows.append({"value": value, "verdict": r.verdict, "lower": doc["lower"], "upper": doc["upper"]})
        if r.verdict == "stable" and largest == (value - 1 if value else None):
            largest = value
        if r.verdict == "unstable":
            smallest = value
            break
    return FrontierResult(largest, smallest, rows, "varpi" if window_length is None else
                          f"M (window K = {window_length})")


def _float_loop_radius(system, K, L, sensor) -> float:
    """The best float cycle score of the sensor loop under ``sensor`` (a guess, never a verdict)."""
    from model.stability.cycles import candidate_cycles

    loop = _loop_system(system, K, L, "sensor", sensor, None)
    best = candidate_cycles(loop, max_length=8, keep=1)
    return best[0][0] if best else 0.0


def duration_instability(system: Any, *, gains: Any = None, max_block: int = MAX_BLOCK) -> dict | None:
    """The smallest loss fraction ``b/(a+b)`` (``a + b ≤ max_block``) of a one-burst periodic
    pattern ``1^a 0^b`` whose loop (sensor channel) is certified unstable, or None.

    Receptions come first, so the pattern satisfies ``Φ_d(k) ≤ ν_d k`` for every ``k`` at
    ``ν_d = b/(a+b)``: under the duration bound (``assump:duration``) with that ``ν_d`` and any
    ``Π_d ≥ 0`` the loop without quantization is unstable, and so is every coder with these gains.

    Returns
    -------
    dict or None
        ``nu_d`` (exact string), ``a``, ``b``, ``lower`` (the certified ``ρ^{1/(a+b)} ≥ 1``).
    """
    import numpy as np

    from model.control.inputs import as_system
    from verify.exact.matrices import matrix_to_strings
    from verify.exact.numbers import format_rational
    from verify.stability.lower import cycle_lower_bound, decimal_text
    from verify.stability.loop import sensor_modes
    from verify.stability.problem import parse_switched_system

    system = as_system(system)
    K, L, _ = loop_gains(system, gains)
    modes = sensor_modes(system.A, system.C, L)
    F = {m: np.array([[float(M[i, j]) for j in range(M.ncols())] for i in range(M.nrows())])
         for m, M in modes.items()}
    candidates = []
    for length in range(2, max_block + 1):
        for b in range(1, length):
            P = np.linalg.matrix_power(F["lost"], b) @ np.linalg.matrix_power(F["received"], length - b)
            r = float(max(abs(np.linalg.eigvals(P))))
            if r > 1 + 1e-9:
                candidates.append((Fraction(b, length), length, b))
    arbitrary = parse_switched_system({"name": f"{system.name} (sensor channel)",
                                       "modes": {m: matrix_to_strings(M) for m, M in modes.items()}})
    for nu, length, b in sorted(candidates)[:5]:
        cycle = [("*", "received", "*")] * (length - b) + [("*", "lost", "*")] * b
        bound = cycle_lower_bound(arbitrary, cycle)
        if bound.lower >= 1:
            return {"nu_d": format_rational(nu), "a": length - b, "b": b, "lower": decimal_text(bound.lower)}
    return None


def ideal_loop_frontier(system: Any, *, gains: Any = None, timeout: float | None = 30.0) -> dict:
    """The ideal loop's certified frontiers (sensor channel) beside the paper's bounds: the
    largest ϖ certified stable and the smallest certified unstable, and
    :func:`duration_instability`.

    Cheap by monotonicity: more admissible patterns can only raise the CJSR, so a stability
    certificate at ``ϖ`` and an instability certificate at ``ϖ + 1`` prove the frontier.  The
    float cycle scores guess ``ϖ + 1`` (the first ``ϖ`` whose best cycle exceeds 1); the two
    certificates are then computed, and :func:`stability_frontier` searches when they do not
    close the gap.
    """
    from model.control.inputs import as_system
    from verify.dos.models import bounded_runs

    system = as_system(system)
    K, L, source = loop_gains(system, gains)
    g = {"K": K, "L": L}
    guess = next((v for v in range(1, MAX_FRONTIER + 1)
                  if _float_loop_radius(system, K, L, bounded_runs(v)) > 1), None)
    largest = smallest = None
    rows = []
    if guess is not None:
        for v in (guess, guess - 1):
            r = stability(system, varpi=v, gains=g, tol="1e-4", timeout=timeout)
            d = r.jsr.to_dict()
            rows.append({"value": v, "verdict": r.verdict, "lower": d["lower"], "upper": d["upper"]})
        if rows[0]["verdict"] == "unstable" and rows[1]["verdict"] == "stable":
            largest, smallest = guess - 1, guess
    if largest is None:
        f = stability_frontier(system, gains=g, timeout=timeout)
        largest, smallest, rows = f.largest_stable, f.smallest_unstable, f.rows
    return {"system": system.name, "gains": source, "channel": "sensor",
            "varpi": {"largest_stable": largest, "smallest_unstable": smallest, "rows": rows},
            "duration": duration_instability(system, gains=g)}
