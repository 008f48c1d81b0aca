"""DoS patterns, exact constraint checkers, and attackers.

Layer: ``model`` (float side) but the constraint arithmetic is exact: bounds are
:class:`fractions.Fraction` and every comparison is done in integers.

Convention: an *attack pattern* is a 0/1 sequence with ``1`` = DoS at time ``k``
(the packet of time ``k`` is lost); ``sigma = 1 - attack`` is the reception
indicator of Section IV-C (``sigma(k) = 1`` received).

Constraints (any subset may be given):

* duration ``(Pi_d, nu_d)`` (``assump:duration``, ``eq:DOSduration``):
  ``Phi_d(k) = #{t < k : attack(t)} <= Pi_d + nu_d k`` for every ``k >= 0``;
* frequency ``(Pi_f, nu_f)`` (``assump:freq``, ``eq:DOSfrequency``):
  ``Phi_f(k)`` = number of maximal DoS intervals *started* on ``[0, k)``
  ``<= Pi_f + nu_f k`` for every ``k``;
* ``varpi`` (``assump:consecutiveDOS``): no run of more than ``varpi`` attacks.

For a finite pattern of length ``K`` the checker tests ``k = 0, ..., K``.
Online, an attack at ``k`` is *admissible* when the prefix stays admissible:
``Phi_d(k) + 1 <= Pi_d + nu_d (k + 1)``, ``Phi_f(k) + [attack(k-1) = 0] <=
Pi_f + nu_f (k + 1)`` and the run stays ``<= varpi``.  Because every right-hand
side is nondecreasing in ``k`` and not attacking never increases a count, the
prefix check is enough for *all* future ``k`` (refraining is always feasible).

Attackers decide online, step by step, from an :class:`Observation` (this
bench's attacker knows everything, as in Section V), and never violate the
constraints: each has an :class:`AdmissibilityTracker`.

References
----------
``assump:duration``, ``assump:freq``, ``assump:consecutiveDOS``, ``eq:DoS_rule``
and the remark after it (look-ahead, "MPC-like" attacker), Section V.

Examples
--------
>>> from fractions import Fraction
>>> c = DosConstraints(duration=(Fraction(2), Fraction(1, 10)))
>>> greedy_pattern(c, 25).tolist()    # two at once, then one per ten steps
[1, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0]
>>> check_pattern([1, 1, 1], c).admissible
False
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any, Sequence

import numpy as np

from verify.errors import InputError
from verify.numbers import format_rational, parse_rational

__all__ = [
    "DosConstraints",
    "PatternCheck",
    "check_pattern",
    "duration_counts",
    "frequency_counts",
    "longest_run",
    "AdmissibilityTracker",
    "Observation",
    "Attacker",
    "PatternAttacker",
    "GreedyAttacker",
    "PeriodicAttacker",
    "RandomAttacker",
    "RuleAttacker",
    "LookaheadAttacker",
    "make_attacker",
    "ATTACKERS",
    "greedy_pattern",
    "random_admissible_patterns",
    "MAX_LOOKAHEAD",
]

MAX_LOOKAHEAD = 12
ATTACKERS = ("greedy", "periodic", "random", "rule18", "lookahead", "pattern")


class _LinearBound:
    """``Pi + nu k`` with integer arithmetic: ``count <= Pi + nu k`` iff
    ``count * den <= a + b k``."""

    __slots__ = ("Pi", "nu", "den", "a", "b")

    def __init__(self, Pi: Fraction, nu: Fraction):
        self.Pi, self.nu = Pi, nu
        self.den = Pi.denominator * nu.denominator
        self.a = Pi.numerator * nu.denominator
        self.b = nu.numerator * Pi.denominator

    def holds(self, count: int, k: int) -> bool:
        return count * self.den <= self.a + self.b * k

    def holds_array(self, count: np.ndarray, k) -> np.ndarray:
        # Python ints inside object arrays would be slow; int64 is exact while
        # den * count and b * k stay below 2^62 (checked by the caller's sizes).
        return count * self.den <= self.a + self.b * np.asarray(k, dtype=np.int64)


def _pair(value, name: str, nu_max: Fraction) -> tuple[Fraction, Fraction] | None:
    if value is None:
        return None
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise InputError(f"{name} must be a pair (Pi, nu), got {value!r}")
    Pi = parse_rational(value[0], name)
    nu = parse_rational(value[1], name)
    if Pi < 0:
        raise InputError(f"{name}: Pi must be >= 0, got {format_rational(Pi)}")
    if not 0 <= nu <= nu_max:
        raise InputError(f"{name}: nu must lie in [0, {format_rational(nu_max)}], "
                         f"got {format_rational(nu)}")
    if Pi.denominator * nu.denominator > 10**9 or Pi.numerator > 10**12:
        raise InputError(f"{name}: ({format_rational(Pi)}, {format_rational(nu)}) has "
                         "too large numerators/denominators for the integer checks")
    return Pi, nu


@dataclass(frozen=True)
class DosConstraints:
    """Constraints on the attacker; ``None`` means "not constrained".

    Parameters
    ----------
    duration : (Pi_d, nu_d), optional
        ``assump:duration``; ``Pi_d >= 0``, ``nu_d in [0, 1]``.
    frequency : (Pi_f, nu_f), optional
        ``assump:freq``; ``Pi_f >= 0``, ``nu_f in [0, 1/2]``.
    varpi : int, optional
        ``assump:consecutiveDOS``: at most ``varpi`` consecutive attacks.

    Examples
    --------
    >>> DosConstraints(duration=(2, "0.1")).duration
    (Fraction(2, 1), Fraction(1, 10))
    >>> DosConstraints(frequency=(1, "0.6"))
    Traceback (most recent call last):
    ...
    verify.errors.InputError: frequency: nu must lie in [0, 1/2], got 3/5
    """

    duration: tuple[Fraction, Fraction] | None = None
    frequency: tuple[Fraction, Fraction] | None = None
    varpi: int | None = None

    def __post_init__(self):
        object.__setattr__(self, "duration", _pair(self.duration, "duration", Fraction(1)))
        object.__setattr__(self, "frequency", _pair(self.frequency, "frequency", Fraction(1, 2)))
        if self.varpi is not None:
            if isinstance(self.varpi, bool) or not isinstance(self.varpi, (int, np.integer)) \
                    or self.varpi < 0:
                raise InputError(f"varpi must be an integer >= 0, got {self.varpi!r}")
            object.__setattr__(self, "varpi", int(self.varpi))

    def to_dict(self) -> dict:
        """JSON-ready form with exact strings."""
        pair = (lambda p: None if p is None else [format_rational(p[0]), format_rational(p[1])])
        return {"duration": pair(self.duration), "frequency": pair(self.frequency),
                "varpi": self.varpi}


def duration_counts(attacks: Sequence[int]) -> list[int]:
    """``[Phi_d(0), ..., Phi_d(K)]``: attacks on ``[0, k)``.

    >>> duration_counts([1, 0, 1, 1])
    [0, 1, 1, 2, 3]
    """
    out = [0]
    for a in attacks:
        out.append(out[-1] + (1 if a else 0))
    return out


def frequency_counts(attacks: Sequence[int]) -> list[int]:
    """``[Phi_f(0), ..., Phi_f(K)]``: DoS intervals started on ``[0, k)``.

    >>> frequency_counts([1, 0, 1, 1])
    [0, 1, 1, 2, 2]
    """
    out, prev = [0], 0
    for a in attacks:
        out.append(out[-1] + (1 if a and not prev else 0))
        prev = 1 if a else 0
    return out


def longest_run(attacks: Sequence[int]) -> int:
    """Longest run of consecutive attacks.

    >>> longest_run([1, 0, 1, 1, 0])
    2
    """
    best = run = 0
    for a in attacks:
        run = run + 1 if a else 0
        best = max(best, run)
    return best


@dataclass(frozen=True)
class PatternCheck:
    """Result of :func:`check_pattern`.

    Attributes
    ----------
    admissible : bool
    violations : list of dict
        ``{"constraint", "k", "count", "bound"}`` (bound as an exact string), the
        first violation of each constraint.
    """

    admissible: bool
    violations: list = field(default_factory=list)


def check_pattern(attacks: Sequence[int], constraints: DosConstraints) -> PatternCheck:
    """Check a finite 0/1 pattern (1 = DoS) against the constraints, exactly.

    References
    ----------
    ``assump:duration``, ``assump:freq``, ``assump:consecutiveDOS``.

    Examples
    --------
    >>> c = DosConstraints(duration=(1, "1/3"), frequency=(1, 0), varpi=2)
    >>> check_pattern([1, 0, 0, 1], c).violations
    [{'constraint': 'frequency', 'k': 4, 'count': 2, 'bound': '1'}]
    """
    values = [int(a) for a in attacks]
    if any(a not in (0, 1) for a in values):
        raise InputError("an attack pattern must contain only 0 and 1")
    violations = []
    for name, pair, counts in (("duration", constraints.duration, duration_counts),
                               ("frequency", constraints.frequency, frequency_counts)):
        if pair is None:
            continue
        Pi, nu = pair
        for k, c in enumerate(counts(values)):
            if c > Pi + nu * k:
                violations.append({"constraint": name, "k": k, "count": c,
                                   "bound": format_rational(Pi + nu * k)})
                break
    if constraints.varpi is not None:
        run = 0
        for k, a in enumerate(values):
            run = run + 1 if a else 0
            if run > constraints.varpi:
                violations.append({"constraint": "varpi", "k": k, "count": run,
                                   "bound": str(constraints.varpi)})
                break
    return PatternCheck(not violations, violations)


class AdmissibilityTracker:
    """Online state of the counts; :meth:`allowed` says whether attacking now is admissible.

    Examples
    --------
    >>> t = AdmissibilityTracker(DosConstraints(varpi=1))
    >>> [t.step(True) for _ in range(4)]    # asks to attack four times
    [True, False, True, False]
    """

    def __init__(self, constraints: DosConstraints):
        self.constraints = constraints
        self._dur = None if constraints.duration is None else _LinearBound(*constraints.duration)
        self._freq = None if constraints.frequency is None else _LinearBound(*constraints.frequency)
        self.reset()

    def reset(self) -> None:
        self.k = 0
        self.phi_d = 0
        self.phi_f = 0
        self.run = 0

    def allowed(self) -> bool:
        """Whether an attack at the current time keeps every prefix admissible."""
        k1 = self.k + 1
        if self._dur is not None and not self._dur.holds(self.phi_d + 1, k1):
            return False
        if self._freq is not None and not self._freq.holds(self.phi_f + (self.run == 0), k1):
            return False
        if self.constraints.varpi is not None and self.run + 1 > self.constraints.varpi:
            return False
        return True

    def step(self, want: bool) -> bool:
        """Advance one step; attacks iff ``want`` and :meth:`allowed`; returns the decision."""
        attack = bool(want) and self.allowed()
        if attack:
            self.phi_d += 1
            self.phi_f += self.run == 0
            self.run += 1
        else:
            self.run = 0
        self.k += 1
        return attack

    def sequences_allowed(self, seqs: np.ndarray) -> np.ndarray:
        """Which rows of the 0/1 matrix ``seqs`` (shape ``(S, h)``, steps
        ``k, ..., k+h-1``) keep the pattern admissible (vectorized, exact integers)."""
        seqs = np.asarray(seqs, dtype=np.int64)
        S, h = seqs.shape
        ok = np.ones(S, dtype=bool)
        times = self.k + 1 + np.arange(h, dtype=np.int64)
        if self._dur is not None:
            phi = self.phi_d + np.cumsum(seqs, axis=1)
            ok &= np.all(self._dur.holds_array(phi, times[None, :]), axis=1)
        prev = np.concatenate([np.full((S, 1), 1 if self.run > 0 else 0, dtype=np.int64),
                               seqs[:, :-1]], axis=1)
        if self._freq is not None:
            starts = self.phi_f + np.cumsum(seqs * (1 - prev), axis=1)
            ok &= np.all(self._freq.holds_array(starts, times[None, :]), axis=1)
        if self.constraints.varpi is not None:
            run = np.full(S, self.run, dtype=np.int64)
            for t in range(h):
                run = np.where(seqs[:, t] == 1, run + 1, 0)
                ok &= run <= self.constraints.varpi
        return ok


@dataclass
class Observation:
    """What an attacker may observe at time ``k`` (everything, as in Section V).

    Attributes
    ----------
    k : int
    stage : {"zoom-out", "zoom-in"}
    x, xhat, y : numpy.ndarray
        Plant state, controller estimate, plant output.
    A : numpy.ndarray
        System matrix (for ``|A e_k|`` in ``eq:DoS_rule``).
    q : numpy.ndarray or None
        The quantized value the decoder would produce if the packet got through
        (zoom-in only).
    q_error_bound : float or None
        ``||C R^{-1}||_inf E_{R,k} / N`` (the bound ``eq:qe_y``; with ``C_cl``,
        ``R_cl`` for the origin schemes).
    E_R : float or None
        Current zoom-in bound.
    growth : (float, float, float) or None
        Update-rule constants ``(a, first, plain)`` of the zoom-in rule.
    first_next : bool
        Whether a reception at ``k`` would use the "first" constant
        (``k`` is the start of zoom-in or DoS occurred at ``k-1``).
    """

    k: int
    stage: str
    x: Any
    xhat: Any
    y: Any
    A: Any = None
    q: Any = None
    q_error_bound: float | None = None
    E_R: float | None = None
    growth: tuple | None = None
    first_next: bool = False


class Attacker:
    """Base class: subclasses define :meth:`wants`; the tracker enforces the constraints."""

    name = "attacker"

    def __init__(self, constraints: DosConstraints | None = None):
        self.constraints = constraints or DosConstraints()
        self.tracker = AdmissibilityTracker(self.constraints)
        self.history: list[int] = []

    def reset(self) -> None:
        self.tracker.reset()
        self.history = []

    def wants(self, obs: Observation) -> bool:  # pragma: no cover - abstract
        raise NotImplementedError

    def decide(self, obs: Observation) -> bool:
        """True = DoS at time ``obs.k`` (always admissible)."""
        attack = self.tracker.step(self.wants(obs))
        self.history.append(int(attack))
        return attack

    def describe(self) -> dict:
        return {"attacker": self.name, **self.constraints.to_dict()}


class GreedyAttacker(Attacker):
    """Attack whenever the constraints allow."""

    name = "greedy"

    def wants(self, obs: Observation) -> bool:
        return True


class PatternAttacker(Attacker):
    """Replay an explicit pattern (checked against the constraints when built)."""

    name = "pattern"

    def __init__(self, pattern: Sequence[int], constraints: DosConstraints | None = None):
        super().__init__(constraints)
        self.pattern = [int(a) for a in pattern]
        check = check_pattern(self.pattern, self.constraints)
        if not check.admissible:
            v = check.violations[0]
            raise InputError(f"the attack pattern violates the {v['constraint']} constraint at "
                             f"k = {v['k']} (count {v['count']} > bound {v['bound']})")

    def wants(self, obs: Observation) -> bool:
        return obs.k < len(self.pattern) and self.pattern[obs.k] == 1


class PeriodicAttacker(Attacker):
    """Attack on ``width`` steps out of every ``period``, starting at ``offset``."""

    name = "periodic"

    def __init__(self, constraints: DosConstraints | None = None, *, period: int = 10,
                 width: int = 1, offset: int = 0):
        super().__init__(constraints)
        if period < 1 or not 0 <= width <= period or offset < 0:
            raise InputError(f"periodic attacker needs period >= 1, 0 <= width <= period, "
                             f"offset >= 0 (got {period}, {width}, {offset})")
        self.period, self.width, self.offset = period, width, offset

    def wants(self, obs: Observation) -> bool:
        return obs.k >= self.offset and (obs.k - self.offset) % self.period < self.width


class RandomAttacker(Attacker):
    """Attack with probability ``p`` whenever admissible (seeded, one draw per step)."""

    name = "random"

    def __init__(self, constraints: DosConstraints | None = None, *, p: float = 0.5,
                 seed: int = 0):
        super().__init__(constraints)
        if not 0 <= p <= 1:
            raise InputError(f"attack probability must lie in [0, 1], got {p}")
        self.p, self.seed = p, seed
        self.rng = np.random.default_rng(seed)

    def reset(self) -> None:
        super().reset()
        self.rng = np.random.default_rng(self.seed)

    def wants(self, obs: Observation) -> bool:
        return bool(self.rng.random() < self.p)


class RuleAttacker(Attacker):
    """The paper's rule ``eq:DoS_rule`` at the zoom-in stage; greedy during zoom-out.

    Zoom-in: attack at ``k`` iff ``|A e_k| > alpha_1 |e_k|`` and
    ``|y_k - q_k| > alpha_2 ||C R^{-1}|| E_{R,k} / N`` (and admissible), with
    ``alpha_1 = 1``, ``alpha_2 = 1/2`` by default.  Zoom-out: the paper does not
    say; we attack greedily, which delays the state bound the most under the
    duration constraint alone.
    """

    name = "rule18"

    def __init__(self, constraints: DosConstraints | None = None, *, alpha1: float = 1.0,
                 alpha2: float = 0.5):
        super().__init__(constraints)
        self.alpha1, self.alpha2 = alpha1, alpha2

    def wants(self, obs: Observation) -> bool:
        if obs.stage != "zoom-in":
            return True
        e = np.asarray(obs.x, dtype=float) - np.asarray(obs.xhat, dtype=float)
        grow = np.max(np.abs(obs.A @ e)) > self.alpha1 * np.max(np.abs(e))
        coarse = np.max(np.abs(np.asarray(obs.y) - np.asarray(obs.q))) > \
            self.alpha2 * obs.q_error_bound
        return bool(grow and coarse)


class LookaheadAttacker(Attacker):
    """Look-ahead ("MPC-like") attacker of the remark after ``eq:DoS_rule``.

    At each zoom-in step it enumerates all ``2^h`` 0/1 sequences for times
    ``k, ..., k+h-1``, keeps the admissible ones, and predicts ``E_{R,k+h+1}``
    (the sequence followed by one reception, which charges the recovery cost of
    an attack at the end of the horizon) under the coder's own update rule (``eq:E_diff_equation`` and its variants: growth
    ``a`` on an attack, ``first`` on a reception right after DoS or at the start
    of zoom-in, ``plain`` otherwise).  It attacks now iff a maximizing sequence
    attacks now (ties broken towards attacking now).  ``E_R`` is the natural
    objective because it is the decoder's worst-case error bound and it
    depends only on the attack sequence; for the two "contractive" rules
    (``first == plain``) the prediction only counts attacks, so the attacker
    behaves like a greedy one that knows the constraints ahead.  Zoom-out: greedy.
    """

    name = "lookahead"

    def __init__(self, constraints: DosConstraints | None = None, *, horizon: int = 8):
        super().__init__(constraints)
        if not 1 <= horizon <= MAX_LOOKAHEAD:
            raise InputError(f"look-ahead horizon must lie in 1..{MAX_LOOKAHEAD}, got {horizon}")
        self.horizon = horizon
        # row r: bits of r, most significant = time k; attack-now sequences first
        rows = np.arange(2**horizon)[::-1]
        self._seqs = ((rows[:, None] >> np.arange(horizon - 1, -1, -1)[None, :]) & 1).astype(np.int64)

    def predicted_log_E(self, growth, first_next: bool) -> np.ndarray:
        """``log E_{R,k+h+1} - log E_{R,k}`` for every enumerated sequence of
        ``k..k+h-1`` followed by a reception at ``k+h``."""
        a, first, plain = (np.log(g) for g in growth)
        seqs = self._seqs
        prev = np.concatenate([np.full((len(seqs), 1), 1 if first_next else 0), seqs[:, :-1]],
                              axis=1)
        per_step = np.where(seqs == 1, a, np.where(prev == 1, first, plain))
        # terminal reception at k+h: charges the cost of recovering from an attack
        # placed at the end of the horizon (otherwise the attacker would postpone
        # its attacks to the horizon's end forever when first > plain)
        terminal = np.where(seqs[:, -1] == 1, first, plain)
        return per_step.sum(axis=1) + terminal

    def wants(self, obs: Observation) -> bool:
        if obs.stage != "zoom-in" or obs.growth is None:
            return True
        ok = self.tracker.sequences_allowed(self._seqs)
        value = np.where(ok, self.predicted_log_E(obs.growth, obs.first_next), -np.inf)
        top = np.max(value)
        # sums of logs of equal products differ in the last bits: treat them as ties,
        # and break ties towards attacking now (rows with an attack now come first)
        best = int(np.argmax(value >= top - 1e-12 * (1 + abs(top))))
        return bool(self._seqs[best, 0] == 1)


def make_attacker(kind: str, constraints: DosConstraints | None = None, **options) -> Attacker:
    """Attacker by name: ``greedy``, ``periodic``, ``random``, ``rule18``, ``lookahead``,
    ``pattern`` (``options`` are the constructor's keywords).

    >>> make_attacker("nope")
    Traceback (most recent call last):
    ...
    verify.errors.InputError: unknown attacker 'nope' (choose from greedy, periodic, random, rule18, lookahead, pattern)
    """
    classes = {"greedy": GreedyAttacker, "periodic": PeriodicAttacker,
               "random": RandomAttacker, "rule18": RuleAttacker,
               "lookahead": LookaheadAttacker}
    if kind == "pattern":
        return PatternAttacker(options.pop("pattern"), constraints)
    if kind not in classes:
        raise InputError(f"unknown attacker {kind!r} (choose from {', '.join(ATTACKERS)})")
    return classes[kind](constraints, **options)


def greedy_pattern(constraints: DosConstraints, steps: int) -> np.ndarray:
    """The pattern of :class:`GreedyAttacker` (attack whenever admissible)."""
    t = AdmissibilityTracker(constraints)
    return np.array([int(t.step(True)) for _ in range(steps)], dtype=np.int8)


def random_admissible_patterns(constraints: DosConstraints, steps: int, count: int, *,
                               p: float = 0.5, seed: int = 0) -> np.ndarray:
    """``count`` random admissible patterns (shape ``(count, steps)``, 1 = DoS).

    Vectorized over patterns; at each step every pattern attacks with
    probability ``p`` if the attack is admissible (same rule as
    :class:`RandomAttacker`, exact integer checks).
    """
    rng = np.random.default_rng(seed)
    dur = None if constraints.duration is None else _LinearBound(*constraints.duration)
    freq = None if constraints.frequency is None else _LinearBound(*constraints.frequency)
    phi_d = np.zeros(count, dtype=np.int64)
    phi_f = np.zeros(count, dtype=np.int64)
    run = np.zeros(count, dtype=np.int64)
    out = np.zeros((count, steps), dtype=np.int8)
    for k in range(steps):
        want = rng.random(count) < p
        ok = np.ones(count, dtype=bool)
        if dur is not None:
            ok &= dur.holds_array(phi_d + 1, k + 1)
        if freq is not None:
            ok &= freq.holds_array(phi_f + (run == 0), k + 1)
        if constraints.varpi is not None:
            ok &= run + 1 <= constraints.varpi
        attack = want & ok
        phi_d += attack
        phi_f += attack & (run == 0)
        run = np.where(attack, run + 1, 0)
        out[:, k] = attack
    return out
