"""Exact DoS pattern constraints: duration, frequency and consecutive-loss counts.

Layer: ``properties`` (bottom; imports only :mod:`verify.errors` and
:mod:`verify.numbers`).  The strategies of :mod:`properties.strategies` and the
checks of :mod:`properties.checks` use it; the tests compare it with
``model.dos`` (when that module exists) and with a brute-force counter.

A *pattern* is a finite sequence ``sigma`` with ``sigma[k] = 1`` when the packet
of time ``k`` is received and ``0`` when it is lost to DoS (the convention of
DESIGN.md and of the simulator records).  Counting, for ``k = 0, ..., len(sigma)``:

* ``Φ_d(k)``: number of attacked time steps on ``[0, k)`` (``assump:duration``);
* ``Φ_f(k)``: number of DoS intervals (maximal runs of attacks) *begun* on
  ``[0, k)`` (``assump:freq``, "number of consecutive DoS attacks");
* the longest run of attacks (``assump:consecutiveDOS``).

All bounds are exact rationals (:func:`verify.numbers.parse_rational`), so
``Φ_d(k) <= Π_d + ν_d k`` is decided without rounding.  A finite pattern is
*admissible* when every prefix bound holds for ``k = 0, ..., len(sigma)``; it
then extends to an admissible infinite pattern (no further attacks).

References
----------
``assump:duration`` (``eq:DOSduration``), ``assump:freq`` (``eq:DOSfrequency``),
``assump:consecutiveDOS``.

Examples
--------
>>> c = DosConstraints(duration=("1", "1/3"))
>>> c.first_violation([1, 0, 0, 1, 1, 1])
>>> c.first_violation([0, 0, 1])
Violation(name='duration', step=2, values={'count': 2, 'bound': '5/3'})
>>> dos_frequency([0, 0, 1, 0], 4), dos_duration([0, 0, 1, 0], 4)
(2, 3)
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Iterable, Sequence

from verify.errors import InvalidArgument
from verify.numbers import format_rational, parse_rational

__all__ = [
    "Violation",
    "DosConstraints",
    "as_sigma",
    "dos_duration",
    "dos_frequency",
    "longest_attack_run",
    "attack_intervals",
]


@dataclass(frozen=True)
class Violation:
    """One failed property: which one, at which time step, and the numbers involved.

    Attributes
    ----------
    name : str
        Name of the property (``"duration"``, ``"eq:eRk<ERk"``, ...).
    step : int or None
        Time step ``k`` where it fails (``None`` when it is not about one step).
    values : dict
        The numbers that show the failure (left side, right side, ...).
    """

    name: str
    step: int | None
    values: dict = field(default_factory=dict)

    def describe(self) -> str:
        """One line: ``name at k = step: key=value, ...``."""
        where = "" if self.step is None else f" at k = {self.step}"
        shown = ", ".join(f"{k}={v}" for k, v in self.values.items())
        return f"{self.name}{where}: {shown}" if shown else f"{self.name}{where}"


def as_sigma(pattern: Iterable[Any]) -> tuple[int, ...]:
    """A pattern as a tuple of 0/1 (1 received, 0 lost); bools and 0/1 ints accepted.

    Examples
    --------
    >>> as_sigma([True, 0, 1])
    (1, 0, 1)
    """
    out = []
    for k, s in enumerate(pattern):
        if s is True or s is False or s in (0, 1):
            out.append(int(s))
        else:
            raise InvalidArgument(f"pattern entry {k} must be 0 (lost) or 1 (received), got {s!r}")
    return tuple(out)


def dos_duration(sigma: Sequence[int], k: int) -> int:
    """``Φ_d(k)``: attacked steps on ``[0, k)`` (``eq:DOSduration``)."""
    return sum(1 for s in sigma[:k] if not s)


def dos_frequency(sigma: Sequence[int], k: int) -> int:
    """``Φ_f(k)``: DoS intervals begun on ``[0, k)`` (``eq:DOSfrequency``)."""
    return sum(1 for j in range(min(k, len(sigma)))
               if not sigma[j] and (j == 0 or sigma[j - 1]))


def longest_attack_run(sigma: Sequence[int]) -> int:
    """Length of the longest run of consecutive losses (``assump:consecutiveDOS``)."""
    best = run = 0
    for s in sigma:
        run = 0 if s else run + 1
        best = max(best, run)
    return best


def attack_intervals(sigma: Sequence[int]) -> list[tuple[int, int]]:
    """The DoS intervals as ``(k_m, τ_m)``: start and length (proof of ``lem:ERk_conv``).

    Examples
    --------
    >>> attack_intervals([0, 1, 0, 0, 1])
    [(0, 1), (2, 2)]
    """
    out: list[tuple[int, int]] = []
    for j, s in enumerate(sigma):
        if not s:
            if j > 0 and not sigma[j - 1]:
                out[-1] = (out[-1][0], out[-1][1] + 1)
            else:
                out.append((j, 1))
    return out


def _pair(value: Any, name: str, nu_max: Fraction) -> tuple[Fraction, Fraction] | None:
    if value is None:
        return None
    try:
        pi, nu = value
    except (TypeError, ValueError):
        raise InvalidArgument(f"{name} must be a pair (Pi, nu), got {value!r}") from None
    try:
        pi, nu = parse_rational(pi, f"{name} Pi"), parse_rational(nu, f"{name} nu")
    except ValueError as exc:
        raise InvalidArgument(str(exc)) from None
    if pi < 0:
        raise InvalidArgument(f"{name}: Pi must be >= 0, got {format_rational(pi)}")
    if not 0 <= nu <= nu_max:
        raise InvalidArgument(f"{name}: nu must be in [0, {format_rational(nu_max)}], "
                              f"got {format_rational(nu)}")
    return pi, nu


@dataclass(frozen=True, init=False)
class DosConstraints:
    """Exact constraints ``(Π_d, ν_d)``, ``(Π_f, ν_f)`` and ``ϖ`` on DoS patterns.

    Parameters
    ----------
    duration : (Pi_d, nu_d), optional
        ``Φ_d(k) <= Π_d + ν_d k`` for all ``k``; ``Π_d >= 0``, ``ν_d ∈ [0, 1]``.
    frequency : (Pi_f, nu_f), optional
        ``Φ_f(k) <= Π_f + ν_f k`` for all ``k``; ``Π_f >= 0``, ``ν_f ∈ [0, 1/2]``.
    max_consecutive : int, optional
        ``ϖ``: no more than this many consecutive losses.

    Numbers are read exactly (ints, ``"p/q"``, decimal strings, floats by shortest repr).

    Raises
    ------
    verify.errors.InvalidArgument
        A bound is negative, out of range or not a number.

    References
    ----------
    ``assump:duration``, ``assump:freq``, ``assump:consecutiveDOS``.
    """

    duration: tuple[Fraction, Fraction] | None
    frequency: tuple[Fraction, Fraction] | None
    max_consecutive: int | None

    def __init__(self, duration: Any = None, frequency: Any = None,
                 max_consecutive: int | None = None):
        object.__setattr__(self, "duration", _pair(duration, "duration", Fraction(1)))
        object.__setattr__(self, "frequency", _pair(frequency, "frequency", Fraction(1, 2)))
        if max_consecutive is not None:
            if (not isinstance(max_consecutive, int) or isinstance(max_consecutive, bool)
                    or max_consecutive < 0):
                raise InvalidArgument(f"max_consecutive must be a non-negative int, "
                                      f"got {max_consecutive!r}")
        object.__setattr__(self, "max_consecutive", max_consecutive)

    def allows_attack(self, sigma: Sequence[int]) -> bool:
        """Whether losing the packet at time ``k = len(sigma)`` keeps the prefix admissible.

        ``sigma`` must itself be admissible; only the bounds at ``k + 1`` can change.
        """
        k = len(sigma)
        if self.duration is not None:
            pi, nu = self.duration
            if dos_duration(sigma, k) + 1 > pi + nu * (k + 1):
                return False
        starts = k == 0 or bool(sigma[k - 1])
        if self.frequency is not None and starts:
            pi, nu = self.frequency
            if dos_frequency(sigma, k) + 1 > pi + nu * (k + 1):
                return False
        if self.max_consecutive is not None:
            run = 0
            for s in reversed(sigma):
                if s:
                    break
                run += 1
            if run + 1 > self.max_consecutive:
                return False
        return True

    def first_violation(self, pattern: Iterable[Any]) -> Violation | None:
        """The first ``k`` at which a bound fails, or ``None`` when the pattern is admissible.

        Checked for ``k = 0, ..., len(pattern)`` in increasing ``k``; at equal ``k`` the
        order is duration, frequency, consecutive.
        """
        sigma = as_sigma(pattern)
        d = f = run = 0
        for k in range(len(sigma) + 1):
            if k > 0:
                lost = not sigma[k - 1]
                if lost:
                    d += 1
                    if k == 1 or sigma[k - 2]:
                        f += 1
                    run += 1
                else:
                    run = 0
            if self.duration is not None:
                pi, nu = self.duration
                if d > pi + nu * k:
                    return Violation("duration", k, {"count": d, "bound": format_rational(pi + nu * k)})
            if self.frequency is not None:
                pi, nu = self.frequency
                if f > pi + nu * k:
                    return Violation("frequency", k, {"count": f, "bound": format_rational(pi + nu * k)})
            if self.max_consecutive is not None and run > self.max_consecutive:
                return Violation("consecutive", k, {"run": run, "bound": self.max_consecutive})
        return None

    def admits(self, pattern: Iterable[Any]) -> bool:
        """Whether the pattern satisfies every constraint for ``k = 0, ..., len(pattern)``."""
        return self.first_violation(pattern) is None

    def to_json(self) -> dict:
        """Exact strings: ``{"duration": [Pi, nu] | None, "frequency": ..., "max_consecutive": ...}``."""
        pair = (lambda p: None if p is None else [format_rational(p[0]), format_rational(p[1])])
        return {"duration": pair(self.duration), "frequency": pair(self.frequency),
                "max_consecutive": self.max_consecutive}
