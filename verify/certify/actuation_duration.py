"""Independent checks of the documents of ``dosbench decide --mode detectability|stabilizability
--duration PI,NU | --nu-d-threshold`` (kind ``actuation_duration``).

Imports nothing of :mod:`verify.actuation`, of the decision searches or of the worst-time
explorations: the problem statement, exact linear algebra, the lifted test of one periodic
pattern of :mod:`verify.certify.actuation` and the exact Schur-Cohn test.  What is checked:

* ``n``, ``inputs`` / ``outputs``, ``invertible`` and the period ``L`` are recomputed.
* ``nu_d_threshold`` null: ``A`` is Schur stable (then every trajectory decays).  Otherwise the
  witness ``R ⊆ Z_L`` is unstable (the lifted pair of the ``L``-periodic pattern receiving
  exactly at ``R``, from time 0, is not detectable / not stabilizable; ``R = ∅``: ``A`` is not
  Schur stable), ``ν* = 1 - |R|/L``, and no ``R' ∋ 0`` with ``|R'| > |R|`` is unstable (every
  one is enumerated when ``L <= MAX_CHECKED_PERIOD``; rotations need no check, theorem 5).
* A *fails* verdict: the certificate's cycle is admissible for ``(Π_d, ν_d)`` (``Φ_d`` counted
  on two periods, and loss fraction ``<= ν_d``: each further period adds no excess) and its
  lifted pair is unstable; and ``ν_d >= ν*``.
* A *holds* verdict: ``ν_d < ν*`` (or ``ν*`` null), which by theorem 5 of
  :doc:`/explanation/actuation` is the property once the threshold is checked.

Layer: ``verify.certify``.

Examples
--------
>>> doc = {"kind": "actuation_duration", "system": None, "n": 2, "outputs": 1,
...        "mode": "detectability", "duration": ["0", "1/2"], "verdict": "not_detectable",
...        "nu_d_threshold": "1/2", "period": 2, "witness_residues": [0],
...        "certificate": {"kind": "unstable_cycle", "prefix": "", "cycle": "10", "w": None},
...        "seconds": None, "A": [["0", "2"], ["2", "0"]], "C": [["1", "0"]],
...        "invertible": True, "reason": ""}
>>> check_actuation_duration_document(doc)
[]
>>> check_actuation_duration_document({**doc, "duration": ["0", "2/5"]})
['verdict not_detectable needs nu_d >= nu* = 1/2, got nu_d = 2/5', 'certificate: the cycle loses 1/2 of its steps, more than nu_d = 2/5']

References
----------
``assump:duration``; Jungers, Kundu, Heemels (2018).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint

from verify.certify.actuation import MAX_CHECKED_PERIOD, _lifted_unstable
from verify.exact.matrices import exact_matrix
from verify.exact.numbers import format_rational, parse_rational
from verify.exact.periods import eigenvalue_ratio_period
from verify.exact.schur import is_schur_matrix
from verify.runtime.errors import DocumentError

__all__ = ["check_actuation_duration_document", "pattern_unstable", "duration_cycle_problems"]

_WORDS = {"detectability": ("detectable", "not_detectable"),
          "stabilizability": ("stabilizable", "not_stabilizable")}


def pattern_unstable(A: flint.fmpq_mat, M: flint.fmpq_mat, cycle: str, mode: str) -> bool:
    """``cycle^ω`` (from time 0) defeats detectability / stabilizability (lifted test).

    >>> A = flint.fmpq_mat([[2, 0], [0, "1/2"]])
    >>> pattern_unstable(A, flint.fmpq_mat([[1, 0]]), "0", "detectability"), pattern_unstable(A, flint.fmpq_mat([[1, 0]]), "1", "detectability")
    (True, False)
    """
    if "1" not in cycle:        # nothing received: every trajectory hidden, no input arrives
        return not is_schur_matrix(A ** len(cycle))
    return _lifted_unstable(A, M, cycle, mode)


def duration_cycle_problems(cycle: Any, Pi_d: Fraction, nu_d: Fraction) -> list[str]:
    """Why ``cycle^ω`` is not admissible under ``Φ_d(k) <= Π_d + ν_d k`` (empty: admissible).

    >>> duration_cycle_problems("0011", Fraction(0), Fraction(1, 2))
    ['the pattern loses 1 > Pi_d + nu_d k = 1/2 packets on [0, 1)']
    >>> duration_cycle_problems("1100", Fraction(0), Fraction(1, 2))
    []
    """
    if not isinstance(cycle, str) or not cycle or any(ch not in "01" for ch in cycle):
        return [f"cycle must be a non-empty string over {{0, 1}}, got {cycle!r}"]
    c = len(cycle)
    if Fraction(cycle.count("0"), c) > nu_d:
        return [f"the cycle loses {format_rational(Fraction(cycle.count('0'), c))} of its steps, "
                f"more than nu_d = {format_rational(nu_d)}"]
    lost = 0
    for k, bit in enumerate(cycle + cycle, start=1):
        lost += bit == "0"
        if lost > Pi_d + nu_d * k:
            return [f"the pattern loses {lost} > Pi_d + nu_d k = {format_rational(Pi_d + nu_d * k)} "
                    f"packets on [0, {k})"]
    return []


def _residue_sets(L: int, size: int):
    """Every ``R ∋ 0`` of ``Z_L`` with ``|R| = size``, as a pattern of length ``L``."""
    from itertools import combinations

    for rest in combinations(range(1, L), size - 1):
        bits = ["0"] * L
        for a in (0,) + rest:
            bits[a] = "1"
        yield "".join(bits)


def check_actuation_duration_document(doc: dict, *, notes: list[str] | None = None) -> list[str]:
    """Problems with an ``actuation_duration`` document (empty list = valid); see the module docstring."""
    from verify.schemas import validate

    notes = [] if notes is None else notes
    validate(doc, "decide-actuation-duration")
    mode = doc["mode"]
    name = "C" if mode == "detectability" else "B"
    if name not in doc:
        raise DocumentError(f"decide-actuation-duration document of mode {mode} lacks the matrix {name}")
    A = exact_matrix(doc["A"], name="A", square=True)
    n = A.nrows()
    M = exact_matrix(doc[name], name=name, **({"cols": n} if name == "C" else {"rows": n}))
    problems: list[str] = []
    if doc["n"] != n:
        problems.append(f"n = {doc['n']!r} but A is {n}x{n}")
    count, key = (M.nrows(), "outputs") if name == "C" else (M.ncols(), "inputs")
    if doc.get(key) != count:
        problems.append(f"{key} = {doc.get(key)!r} but {name} has {count}")
    if doc["invertible"] != (A.det() != 0):
        problems.append(f"invertible = {doc['invertible']} is wrong")
    L = eigenvalue_ratio_period(A)
    if doc["period"] != L:
        problems.append(f"period = {doc['period']!r} but the eigenvalue-ratio period of A is {L}")
        return problems
    nu_star = _check_threshold(doc, A, M, mode, L, problems, notes)
    holds_word, fails_word = _WORDS[mode]
    verdict, cert = doc["verdict"], doc["certificate"]
    if doc["duration"] is None:
        if verdict is not None or cert is not None:
            problems.append("a threshold document (duration null) has no verdict and no certificate")
        return problems
    Pi_d, nu_d = (parse_rational(x, "duration") for x in doc["duration"])
    if not (0 <= nu_d <= 1 and Pi_d >= 0):
        problems.append(f"duration {doc['duration']} is out of range (Pi_d >= 0, 0 <= nu_d <= 1)")
        return problems
    shown = "" if nu_star is None else format_rational(nu_star)
    if verdict == holds_word:
        if cert is not None:
            problems.append(f"verdict {holds_word} carries a certificate (null expected)")
        if nu_star is not None and nu_d >= nu_star:
            problems.append(f"verdict {holds_word} needs nu_d < nu* = {shown}, got nu_d = "
                            f"{format_rational(nu_d)}")
    elif verdict == fails_word:
        if nu_star is None or nu_d < nu_star:
            problems.append(f"verdict {fails_word} needs nu_d >= nu* = {shown or 'none (A is Schur stable)'}, "
                            f"got nu_d = {format_rational(nu_d)}")
        if cert is None:
            problems.append(f"verdict {fails_word} needs a certificate")
        elif cert.get("kind") != "unstable_cycle" or cert.get("prefix") != "" or cert.get("w") is not None:
            problems.append("certificate: expected kind unstable_cycle, an empty prefix and w null")
        else:
            found = duration_cycle_problems(cert["cycle"], Pi_d, nu_d)
            if not found and not pattern_unstable(A, M, cert["cycle"], mode):
                found = [f"under sigma = ({cert['cycle']})^w every hidden trajectory decays"
                         if mode == "detectability" else
                         f"under sigma = ({cert['cycle']})^w every unreached mode is stable"]
            problems += [f"certificate: {m}" for m in found]
    else:
        problems.append(f"verdict {verdict!r} is not a verdict of mode {mode} ({holds_word} or {fails_word})")
    return problems


def _check_threshold(doc, A, M, mode, L, problems, notes) -> Fraction | None:
    """Check ``nu_d_threshold`` and ``witness_residues``; return the claimed ``ν*`` (or None)."""
    claim, R = doc["nu_d_threshold"], doc["witness_residues"]
    if claim is None:
        if R is not None:
            problems.append("nu_d_threshold null (holds under every pattern) carries witness residues")
        if not is_schur_matrix(A):
            problems.append("nu_d_threshold null claims A is Schur stable; it is not")
        return None
    nu_star = parse_rational(claim, "nu_d_threshold")
    if R is None or len(set(R)) != len(R) or any(not 0 <= a < L for a in R) or (R and 0 not in R):
        problems.append(f"witness_residues must be distinct residues of Z_{L} containing 0, got {R!r}")
        return nu_star
    if nu_star != 1 - Fraction(len(R), L):
        problems.append(f"nu_d_threshold = {claim} but 1 - |R|/L = "
                        f"{format_rational(1 - Fraction(len(R), L))}")
    bits = ["0"] * L
    for a in R:
        bits[a] = "1"
    if not pattern_unstable(A, M, "".join(bits), mode):
        problems.append(f"witness_residues {R}: the pattern receiving exactly there is not unstable")
    if L > MAX_CHECKED_PERIOD:
        notes.append(f"maximality of the witness not checked (period {L} > {MAX_CHECKED_PERIOD})")
        return nu_star
    for size in range(max(len(R), 0) + 1, L + 1):
        for pattern in _residue_sets(L, size):
            if pattern_unstable(A, M, pattern, mode):
                problems.append(f"nu_d_threshold = {claim} is too large: the pattern {pattern} "
                                f"(|R| = {size} > {len(R)}) is unstable")
                return nu_star
    return nu_star
