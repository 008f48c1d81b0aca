"""Detectability and stabilizability under the duration bound, exactly: the threshold and the verdict.

Under ``Φ_d(k) <= Π_d + ν_d k`` (``assump:duration``, counted from time 0, on the sensor
channel for detectability of ``(C, A)``, on the actuation channel for stabilizability of
``(A, B)``).  With ``(C', A')``, ``L``, ``N_L``, ``V_R = {x : A'^a x ∈ N_L, a ∈ R}`` and ``G``
as in theorem 4 of :mod:`verify.actuation.decide` (the invertible part, or the dual
``(B_I^T, A_I^{-T})``), let ``m* = max{|R| : R ⊆ Z_L, G|V_R not Schur stable}`` (``R = ∅``:
``V_∅`` is the whole invertible part).

**Theorem 5** (:doc:`/explanation/actuation`).  If ``G`` is Schur stable on the whole
invertible part (``A`` is Schur stable), the property holds under every pattern.  Otherwise,
for every ``Π_d >= 0``, it holds under ``(Π_d, ν_d)`` iff ``ν_d < ν* = 1 - m*/L``: the verdict
does not depend on ``Π_d``.  When it fails, the ``L``-periodic pattern receiving exactly at a
maximal unstable ``R``, rotated to start where its running excess of losses over ``ν_d`` is
largest (the cycle lemma), is admissible even for ``Π_d = 0`` and is the certificate
(``unstable_cycle``, checked by :mod:`verify.certify.actuation`).

The duration model is not shift-invariant (a suffix may spend credit saved before it), so the
compactness proof of theorem 4 does not carry over; the proof here is by densities.  With the
frequency bound too, a case is decided when the duration bound alone proves it or a periodic
pattern satisfies both bounds, else refused; automata: :mod:`verify.actuation.detect_automaton`.

Layer: ``verify.actuation``, above :mod:`verify.actuation.decide` (the prepared pair and its
unstable-residue search) and :mod:`verify.exact.numbers` (flint only).

Examples
--------
>>> from verify.actuation.duration import actuation_nu_d_threshold, decide_actuation_duration
>>> A, C = [[0, 2], [2, 0]], [[1, 0]]          # eigenvalues ±2: L = 2, x_2 hidden at even times
>>> t = actuation_nu_d_threshold(A, C, "detectability")
>>> str(t.value), t.period, t.witness_residues
('1/2', 2, (0,))
>>> d = decide_actuation_duration(A, C, 0, "1/2", "detectability")
>>> d.verdict, d.certificate.cycle
('not_detectable', '10')
>>> decide_actuation_duration(A, C, 100, "49/100", "detectability").verdict
'detectable'

References
----------
``assump:duration``; Jungers, Kundu, Heemels (2018).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from verify.actuation.decide import (VERDICTS, ActuationCertificate, _cycle_of, _matrices,
                                     _prepare, _Prepared, validate_actuation_mode)
from verify.dos.models import DosConstraints
from verify.dos.parameters import check_duration, check_frequency
from verify.exact.matrices import matrix_to_strings
from verify.exact.numbers import format_rational
from verify.runtime.budget import checkpoint
from verify.runtime.errors import InputError

__all__ = [
    "DURATION_MODES",
    "ActuationThreshold",
    "ActuationDurationDecision",
    "actuation_nu_d_threshold",
    "decide_actuation_duration",
    "least_excess_rotation",
    "actuation_duration_document",
]

#: The modes decided under the duration bound here (reachability and controllability go
#: through the dual observability decision instead).
DURATION_MODES = ("detectability", "stabilizability")


@dataclass(frozen=True)
class ActuationThreshold:
    """``ν*`` of theorem 5 and a largest unstable residue set.

    Attributes
    ----------
    value : Fraction or None
        ``ν* = 1 - m*/L``; ``None`` when the property holds under every pattern (``A`` Schur
        stable, or nilpotent).
    period : int
        ``L``, the eigenvalue-ratio period of ``A``.
    witness_residues : tuple of int or None
        A largest ``R`` with ``G|V_R`` not Schur stable, in the pattern's own coordinates
        (received times ``R + LZ``; for stabilizability already reflected back from the
        transposed pair); ``()`` for ``R = ∅``.
    """

    value: Fraction | None
    period: int
    witness_residues: tuple[int, ...] | None

    def to_dict(self) -> dict[str, Any]:
        """``{"nu_d_threshold", "period", "witness_residues"}`` (exact strings, or null)."""
        return {"nu_d_threshold": None if self.value is None else format_rational(self.value),
                "period": self.period,
                "witness_residues": None if self.witness_residues is None else list(self.witness_residues)}


@dataclass(frozen=True)
class ActuationDurationDecision:
    """Result of :func:`decide_actuation_duration`: the verdict, ``ν*`` and the certificate."""

    verdict: str
    mode: str
    duration: tuple[Fraction, Fraction]
    n: int
    invertible: bool
    threshold: ActuationThreshold
    certificate: ActuationCertificate | None
    reason: str
    frequency: tuple[Fraction, Fraction] | None = None

    @property
    def holds(self) -> bool:
        """True when the property holds under the duration bound."""
        return self.verdict == VERDICTS[self.mode][0]


def _largest_unstable(p: _Prepared) -> tuple[int, ...] | None:
    """A largest ``R ⊆ Z_L`` with ``G|V_R`` not Schur stable (``()``: only ``∅``), or None.

    Unstable sets are closed under subsets (``V_R ⊆ V_R'`` for ``R' ⊆ R``, and ``V_R`` is
    ``G``-invariant) and under rotation (``A'^r V_R ⊆ V_{R - r}`` with ``G`` commuting with
    ``A'^r``), so a non-empty one may be taken to contain 0; the depth-first walk adds residues
    in increasing order and memoises the best extension of each ``(last residue, V_R)``.
    """
    s = p.unstable_search
    L = s.L
    if not s.unstable(s.whole):
        return None
    if not s.unstable(s.N):
        return ()
    memo: dict = {}

    def best(a: int, V) -> tuple[int, ...]:
        key = (a, V.key)
        if key not in memo:
            checkpoint({"stage": "actuation: largest unstable residue set", "period": L})
            top: tuple[int, ...] = ()
            for b in range(a + 1, L):
                if len(top) >= L - b:
                    break                    # no extension through b can be longer
                W = V & s.U(b)
                if s.unstable(W):
                    ext = (b,) + best(b, W)
                    if len(ext) > len(top):
                        top = ext
            memo[key] = top
        return memo[key]

    return (0,) + best(0, s.N)


def _threshold(p: _Prepared) -> ActuationThreshold:
    if p.F.r == 0:
        return ActuationThreshold(None, 1, None)
    L = p.unstable_search.L
    R = _largest_unstable(p)
    if R is None:
        return ActuationThreshold(None, L, None)
    if R and p.mode == "stabilizability":
        R = tuple(sorted((-a) % L for a in R))       # back from (B^T, A^T) to the dual
    return ActuationThreshold(1 - Fraction(len(R), L), L, R)


def least_excess_rotation(cycle: str, nu_d: Fraction) -> str:
    """The rotation of ``cycle`` whose running excess ``Φ_d(k) - ν_d k`` never exceeds 0.

    It exists when the loss fraction of ``cycle`` is at most ``ν_d`` (the cycle lemma: start
    where the excess of the periodic word is largest; from there each partial sum within a
    period is ``<= 0`` and each period adds ``|cycle| (loss fraction - ν_d) <= 0``).  Then
    ``cycle^ω`` is admissible under ``(Π_d, ν_d)`` for every ``Π_d >= 0``.

    >>> least_excess_rotation("0011", Fraction(1, 2))
    '1100'
    >>> least_excess_rotation("1110", Fraction(1, 4))
    '1110'
    """
    c = len(cycle)
    losses = cycle.count("0")
    if Fraction(losses, c) > nu_d:
        raise InputError(f"the cycle {cycle!r} loses {losses}/{c} > nu_d = {format_rational(nu_d)} "
                         "of its steps: no rotation is admissible")
    excess, best, start = Fraction(0), Fraction(0), 0
    for j in range(c):
        excess += (cycle[j] == "0") - nu_d
        if excess > best:
            best, start = excess, (j + 1) % c
    return cycle[start:] + cycle[:start]


def actuation_nu_d_threshold(A: Any, M: Any = None, mode: str = "detectability") -> ActuationThreshold:
    """``ν*`` of theorem 5: the property holds under ``(Π_d, ν_d)`` iff ``ν_d < ν*``.

    Parameters
    ----------
    A, M : matrices
        ``A`` and ``C`` (detectability) or ``B`` (stabilizability), or a system in the place
        of ``A``.
    mode : {"detectability", "stabilizability"}

    Returns
    -------
    ActuationThreshold

    See Also
    --------
    decide_actuation_duration : the verdict at one ``(Π_d, ν_d)``, with its certificate.
    verify.worsttime.duration.nu_d_threshold : the sensor channel's threshold (``V_R ≠ {0}``
        in the place of "not Schur stable").

    Examples
    --------
    >>> actuation_nu_d_threshold([["1/2", 0], [0, "1/3"]], [[0, 0]], "detectability").value is None
    True
    >>> t = actuation_nu_d_threshold([[2, 0], [0, 3]], [[1], [1]], "stabilizability")
    >>> str(t.value), t.witness_residues          # only losing everything defeats it
    ('1', ())
    >>> str(actuation_nu_d_threshold([[2, 0], [0, 3]], [[1], [0]], "stabilizability").value)
    '0'
    """
    mode = _duration_mode(mode)
    A, M = _matrices(A, M, mode)
    return _threshold(_prepare(A, M, mode))


def _duration_mode(mode: Any) -> str:
    mode = validate_actuation_mode(mode)
    if mode not in DURATION_MODES:
        raise InputError(f"mode {mode} under the duration bound is decided on the dual "
                         "observability problem, not here (modes: detectability, stabilizability)")
    return mode


def _periodic_candidates(p: _Prepared, nu_d: Fraction):
    """Cycles (from time 0) of every unstable ``R ∋ 0`` with loss fraction ``<= ν_d``, every
    rotation, largest ``R`` first; the all-lost cycle when ``ν_d = 1``."""
    s = p.unstable_search
    L = s.L
    found: list[tuple[int, ...]] = []

    def walk(R: tuple[int, ...], V) -> None:
        checkpoint({"stage": "actuation: unstable residue sets", "period": L})
        if 1 - Fraction(len(R), L) <= nu_d:
            found.append(R)
        for b in range(R[-1] + 1, L):
            W = V & s.U(b)
            if s.unstable(W):
                walk(R + (b,), W)

    if s.unstable(s.N):
        walk((0,), s.N)
    seen = set()
    for R in sorted(found, key=len, reverse=True):
        if p.mode == "stabilizability":
            R = tuple(sorted((-a) % L for a in R))
        cycle = _cycle_of(list(R), L)
        for r in range(len(cycle)):
            word = cycle[r:] + cycle[:r]
            if word not in seen:
                seen.add(word)
                yield word
    if nu_d == 1 and s.unstable(s.whole):
        yield "0"


#: Largest period whose unstable residue sets are enumerated with a frequency bound.
MAX_FREQUENCY_PERIOD = 12


def decide_actuation_duration(A: Any, M: Any, Pi_d: Any, nu_d: Any,
                              mode: str = "detectability", *,
                              frequency: Any = None) -> ActuationDurationDecision:
    """Detectability of ``(C, A)`` or stabilizability of ``(A, B)`` under ``Φ_d(k) <= Π_d + ν_d k``.

    Exact (theorem 5 of the module docstring); the verdict does not depend on ``Π_d``.  With
    ``frequency = (Π_f, ν_f)`` as well (``assump:freq``, both bounds): it holds when it holds
    under the duration bound alone (fewer patterns), and fails with the first periodic pattern
    of an unstable residue set that satisfies both bounds; when neither happens the case is
    not decided and :class:`InputError` says so (never a guess).

    Returns
    -------
    ActuationDurationDecision
        With an ``unstable_cycle`` certificate (periodic from time 0, admissible for every
        ``Π_d >= 0``) when the property fails.

    Raises
    ------
    InputError
        Bad matrices, bound or mode; or, with ``frequency``, a case this method cannot decide.

    See Also
    --------
    actuation_nu_d_threshold : ``ν*`` alone.
    verify.actuation.decide.decide_actuation : under at most ``ϖ`` consecutive losses.
    verify.certify.actuation.check_actuation_duration_document : the independent check.

    Examples
    --------
    >>> d = decide_actuation_duration([[2, 0], [0, 3]], [[1], [1]], 5, 1, "stabilizability")
    >>> d.verdict, d.certificate.cycle
    ('not_stabilizable', '0')
    >>> decide_actuation_duration([[2, 0], [0, 3]], [[1], [1]], 5, "9/10", "stabilizability").verdict
    'stabilizable'
    >>> decide_actuation_duration([[0, 2], [2, 0]], [[1, 0]], 0, "1/2", frequency=(0, "1/2")).certificate.cycle
    '10'
    """
    mode = _duration_mode(mode)
    A, M = _matrices(A, M, mode)
    Pi_d, nu_d = check_duration(Pi_d, nu_d)
    if frequency is not None:
        frequency = check_frequency(*frequency)
    p = _prepare(A, M, mode)
    th = _threshold(p)
    holds, fails = VERDICTS[mode]
    common = dict(mode=mode, duration=(Pi_d, nu_d), n=A.nrows(), invertible=p.F.m == 0, threshold=th,
                  frequency=frequency)
    pair = "(C, A)" if mode == "detectability" else "the dual (B^T, A^-T)"
    if th.value is None:
        why = "A is nilpotent" if p.F.r == 0 else "A is Schur stable"
        return ActuationDurationDecision(holds, certificate=None, reason=(
            f"{why}: every trajectory decays, whatever the losses"), **common)
    nu_star = format_rational(th.value)
    if nu_d < th.value:
        return ActuationDurationDecision(holds, certificate=None, reason=(
            f"{pair}: L = {th.period}, every residue set R with G restricted to V_R not Schur "
            f"stable has 1 - |R|/L >= nu* = {nu_star} > nu_d = {format_rational(nu_d)}: a "
            "non-decaying hidden trajectory needs a loss fraction >= nu* (for every Pi_d)"), **common)
    if frequency is not None:
        return _with_frequency(p, th, (Pi_d, nu_d), frequency, common, pair)
    if th.witness_residues:
        cycle = least_excess_rotation(_cycle_of(list(th.witness_residues), th.period), nu_d)
    else:
        cycle = "0"                        # R = ∅ and nu_d = nu* = 1: lose everything
    return ActuationDurationDecision(fails, certificate=ActuationCertificate("unstable_cycle", "", cycle),
                                     reason=(
        f"{pair}: L = {th.period}, R = {list(th.witness_residues)} has G restricted to V_R not "
        f"Schur stable and loss fraction 1 - |R|/L = nu* = {nu_star} <= nu_d = "
        f"{format_rational(nu_d)}: the cycle, rotated to start at its largest excess of losses, is "
        "admissible for every Pi_d"), **common)


def _with_frequency(p: _Prepared, th: ActuationThreshold, duration, frequency, common: dict,
                    pair: str) -> ActuationDurationDecision:
    """``ν_d >= ν*`` and a frequency bound: finitely many losses, a periodic pattern admissible
    under both, or refuse.

    With ``ν_f = 0`` and ``ν_d < 1`` every admissible pattern loses finitely many packets (at
    most ``Π_f`` bursts, none infinite), and from its last loss on it receives everything; when
    ``ν* > 0`` the residue set of all phases is stable (no losses at all keeps the property),
    and then the property holds under every such pattern (theorem 5 of
    :doc:`/explanation/actuation`, the frequency paragraph)."""
    Pi_f, nu_f = frequency
    if nu_f == 0 and duration[1] < 1 and th.value > 0:
        return ActuationDurationDecision(VERDICTS[p.mode][0], certificate=None, reason=(
            f"{pair}: nu_f = 0 and nu_d < 1, so every admissible pattern has at most Pi_f bursts, "
            "each finite, and receives everything after its last loss; and nu* = "
            f"{format_rational(th.value)} > 0: with every packet received the property holds, so "
            "it holds under every admissible pattern"), **common)
    if th.period > MAX_FREQUENCY_PERIOD:
        raise InputError(f"mode {p.mode} under --duration and --frequency is not decided exactly for "
                         f"period L = {th.period} > {MAX_FREQUENCY_PERIOD} (nu_d >= nu* = "
                         f"{format_rational(th.value)}, so the duration bound alone does not decide it)")
    model = DosConstraints(duration=duration, frequency=frequency)
    for cycle in _periodic_candidates(p, duration[1]):
        # both counts grow by a fixed amount per period after time 0, so two periods and one
        # step decide admissibility of cycle^ω once the densities are within the bounds
        c = len(cycle)
        bursts = sum(1 for t in range(c) if cycle[t] == "0" and cycle[t - 1] == "1")
        if Fraction(bursts, c) <= frequency[1] and model.admits(cycle * 2 + cycle[:1]):
            return ActuationDurationDecision(VERDICTS[p.mode][1], certificate=ActuationCertificate(
                "unstable_cycle", "", cycle), reason=(
                f"{pair}: L = {th.period}, the periodic pattern {cycle!r} of an unstable residue set "
                "satisfies both the duration and the frequency bound"), **common)
    raise InputError(f"mode {p.mode} under --duration and --frequency is not decided exactly here: "
                     f"nu_d >= nu* = {format_rational(th.value)} (the duration bound alone does not "
                     "prove it) and no periodic pattern of period L of an unstable residue set satisfies "
                     "both bounds")


def actuation_duration_document(A: Any, M: Any, mode: str, *, duration: Any = None,
                                frequency: Any = None, system: str | None = None,
                                seconds: float | None = None) -> dict:
    """The JSON document of ``dosbench decide --mode MODE --duration PI,NU | --nu-d-threshold``
    (schema ``decide-actuation-duration``; ``duration=None``: the threshold only, verdict null).

    >>> doc = actuation_duration_document([[0, 2], [2, 0]], [[1, 0]], "detectability", duration=(0, "1/2"))
    >>> doc["kind"], doc["verdict"], doc["nu_d_threshold"], doc["certificate"]["cycle"]
    ('actuation_duration', 'not_detectable', '1/2', '10')
    """
    mode = _duration_mode(mode)
    A, M = _matrices(A, M, mode)
    if duration is None:
        p = _prepare(A, M, mode)
        th, verdict, cert, reason, invertible = _threshold(p), None, None, None, p.F.m == 0
    else:
        d = decide_actuation_duration(A, M, duration[0], duration[1], mode, frequency=frequency)
        th, verdict, cert, reason, invertible = (d.threshold, d.verdict, d.certificate, d.reason,
                                                 d.invertible)
        duration, frequency = d.duration, d.frequency
    if reason is None:
        reason = ("the property holds under every loss pattern (A is Schur stable or nilpotent)"
                  if th.value is None else
                  f"largest residue set R with G restricted to V_R not Schur stable: "
                  f"{list(th.witness_residues)} of Z_{th.period}, so nu* = 1 - |R|/L")
    name = "C" if mode == "detectability" else "B"
    return {
        "kind": "actuation_duration",
        "system": system,
        "n": A.nrows(),
        ("outputs" if name == "C" else "inputs"): M.nrows() if name == "C" else M.ncols(),
        "mode": mode,
        "duration": None if duration is None else [format_rational(duration[0]),
                                                   format_rational(duration[1])],
        "frequency": None if frequency is None else [format_rational(frequency[0]),
                                                     format_rational(frequency[1])],
        "verdict": verdict,
        **th.to_dict(),
        "certificate": None if cert is None else cert.to_dict(),
        "seconds": seconds,
        "A": matrix_to_strings(A),
        name: matrix_to_strings(M),
        "invertible": invertible,
        "reason": reason,
    }
