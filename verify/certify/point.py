"""Independent checks of ``dosbench decide`` results: certificates and whole JSON documents.

Layer: ``verify``, beside :mod:`verify.observability.decide` (not above it: nothing of the decision search
is imported).  Uses flint's exact arithmetic with the matrix primitives of
:mod:`verify.exact.matrices`, the strict reader of :mod:`verify.runtime.io`, the parsers of
:mod:`verify.exact.numbers` and the shared period :func:`verify.exact.periods.eigenvalue_ratio_period`.

*Not observable* certificate (:func:`check_certificate`).  ``σ = prefix · cycle^ω``
(``1`` = received) and ``x0`` prove that the pair is not observable under ``ϖ``
consecutive losses when

1. ``σ`` is admissible: ``cycle`` contains a ``1`` and no run of zeros in
   ``prefix + cycle + cycle`` is longer than ``ϖ`` (a run of ``σ`` either ends in
   the first copy of the cycle or wraps once into the second, so this finite
   string sees every run, including those across the wrap);
2. ``x0 ≠ 0`` and, in reconstructability mode, ``A^n x0 ≠ 0`` (the state is
   never determined: ``W_k ∋ A^k x0 ≠ 0`` for every ``k``);
3. ``C A^j x0 = 0`` at every received prefix time ``j < p = |prefix|``;
4. for each received offset ``o`` of the cycle (length ``c``),
   ``C A^{p+o+ci} x0 = 0`` for ``i = 0, ..., n-1``.  That is
   ``A^{p+o} x0 ∈`` unobservable subspace of ``(C, A^c)``, hence
   ``C A^{p+o+ct} x0 = 0`` for *every* ``t >= 0`` (Cayley-Hamilton: ``A^{cn}`` is a
   combination of ``I, A^c, ..., A^{c(n-1)}``).

Then every received output of ``x0`` vanishes forever, so ``O_σ(k)`` never has full column
rank (``x0 ∈ ker O_σ(k)`` for all ``k``).  This check uses no theory beyond
Cayley-Hamilton: not even the period.

*Observable* claim (:func:`check_observable_claim`, :func:`hidden_state`): the residue-layer
enumeration, a second method that shares nothing with the depth-first search of
:mod:`verify.observability.decide` but the theorem (DESIGN facts 3-4, proved in :mod:`verify.observability.decide`) and
the period ``L``.

* *Singular A, observability mode*: for ``ϖ >= 1`` the pattern ``0 1 1 1 ...`` and any
  ``x0 ∈ ker A`` hide a state (a certificate, checked by :func:`check_certificate`); for
  ``ϖ = 0`` the claim is classical observability (rank of ``[C; CA; ...; CA^{n-1}]``).
* *Otherwise*: let ``T`` be a basis (columns) of ``S = Im A^n`` (all of ``Q^n`` for
  invertible ``A``), ``E`` a row basis of the observability matrix of ``(C, A^L)`` (so
  ``ker E = N_L``) and ``F_a = E A^a T``.  *Claim*: the pair is not observable (not
  reconstructable) under ``ϖ`` iff some chain ``0 = r_0 < r_1 < ... < r_m < L`` with
  ``r_{i+1} - r_i <= s`` and ``L - r_m <= s`` (``s = min(ϖ + 1, L)``: all cyclic gaps
  ``<= ϖ + 1``) has ``∩_i ker F_{r_i} ≠ {0}``.  (⇐) ``x0 = T y`` for ``y`` in the
  intersection is nonzero in ``S`` (so ``A^n x0 ≠ 0``, ``A`` being invertible on ``S``)
  and ``A^{r_i} x0 ∈ N_L``, so receiving exactly at the times ``≡ r_i (mod L)`` gives the
  certificate ``("", cycle, x0)``, which is then checked by :func:`check_certificate`
  (a found witness never rests on the theory).  (⇒) By the theorem of :mod:`verify.observability.decide`
  some ``x`` with ``A^n x ≠ 0`` has ``R(x) = {a ∈ Z_L : A^a x ∈ N_L}`` with all cyclic gaps
  ``<= ϖ + 1``.  Take ``a_0 ∈ R(x)``, ``k`` with ``c_0 = a_0 + kL >= n`` and
  ``s' = A^{c_0} x = A^{c_0 - n}(A^n x)``, nonzero in ``S`` (``A`` is invertible on ``S``).
  For ``a ∈ R(x)``, ``A^{(a - a_0) mod L} s' = A^c x`` with ``c ≡ a (mod L)`` and ``c >= a``;
  ``A^a x ∈ N_L`` means ``C A^{a+Lt} x = 0`` for every ``t >= 0`` (Cayley-Hamilton on
  ``A^L``), hence ``C A^{c+Lt} x = 0`` too: ``A^c x ∈ N_L``.  So
  ``R(s') ⊇ R(x) - a_0 (mod L)``, which contains 0 and has all cyclic gaps ``<= ϖ + 1``;
  the elements of ``R(s')`` in increasing order form such a chain, and ``T^{-1} s'`` lies in
  every ``ker F_r``, ``r ∈ R(s')`` (``F_r y = E A^r T y`` and ``ker E = N_L``).
* *The enumeration*: layer ``a`` (``a = 0, 1, ..., L - 1``, in this order) holds the
  distinct nonzero subspaces ``∩_i ker F_{r_i}`` over chains ending at ``a`` (canonical
  RREF keys), each with one chain that produced it.  Layer 0 is ``{ker F_0}`` (if nonzero);
  a subspace ``K`` of layer ``a`` goes to layer ``b`` (``a < b <= min(a + s, L - 1)``) as
  ``K ∩ ker F_b`` when that is nonzero.  *Exact*: by induction on ``a``, layer ``a`` is the
  set of all such intersections (every chain ending at ``b`` extends a chain ending at its
  previous element ``a < b``, whose layer was complete when ``b``'s was built), and a chain
  closes iff ``L - a <= s``.  *Terminates*: ``L`` layers, each a finite set of subspaces,
  each subspace expanded once; every loop calls :func:`verify.runtime.budget.checkpoint`, so a
  time limit turns an enumeration too large to finish into exit 3 ("not checked"), never
  into a verdict.  There is no limit on ``L``.
* *The probe*: before the layers, a depth-first walk over the same chains (largest jump
  first, at most ``_PROBE_EXPANSIONS`` steps, no memo) looks for a witness.  It can only
  make *not observable* faster (what it finds is a chain of the same kind, checked as a
  certificate); *observable* is concluded by the exhaustive layers alone.

Documents (:func:`check_point_document`, :func:`load_document`; every kind of document:
:func:`verify.certify.documents.check_document`).  A ``dosbench decide --json``
document is read by the strict reader (:func:`verify.runtime.io.parse_json`: numbers exactly as
written, duplicate keys and deep nesting rejected), validated against :data:`SCHEMA` (every
key required, no other key, each of one type; a binary float anywhere but ``seconds`` is
refused, since its decimal meaning is lost) and every derived field is recomputed: ``n``,
``outputs``, ``modes_coincide``, ``period``, ``unobservable_dim_AL``, the verdict and the
``max_varpi`` claim.  ``system``, ``seconds`` and ``reason`` are informational.

Examples
--------
>>> from verify.certify.point import check_certificate
>>> A = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]; C = [[1, 0, 0]]          # ex:cycle, n = 3
>>> check_certificate(A, C, 1, "observability", "", "011", [1, 0, 0])   # lose at 0, 3, 6, ...
[]
>>> check_certificate(A, C, 1, "observability", "", "011", [0, 1, 0])
['received output at time 1 (cycle offset 1) is C A^1 x0 = [1], not zero']
>>> check_certificate(A, C, 1, "observability", "", "001", [1, 0, 0])
['sigma is not admissible: a run of 2 consecutive losses (at most varpi = 1 allowed) starting at time 0']

References
----------
``assump:consecutiveDOS``; Section IV-B3 (``O_σ(k)``); ``ex:cycle``.
"""

from __future__ import annotations

import json
from decimal import Decimal
from fractions import Fraction
from typing import Any, Iterable, Sequence

import flint

from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, DocumentError, InputError, InvalidArgument
from verify.exact.matrices import exact_matrix, identity, nullspace
from verify.exact.numbers import format_rational, parse_rational, primitive_integers
from verify.observability.primitives import MODES, validate_mode
from verify.exact.periods import eigenvalue_ratio_period

__all__ = [
    "SCHEMA",
    "FAMILY_SCHEMA",
    "validate_family_document",
    "MAX_DOCUMENT_VARPI",
    "check_certificate",
    "hidden_state",
    "check_observable_claim",
    "validate_document",
    "check_point_document",
    "load_document",
    "unobservable_dim_on",
]

#: Largest ``varpi`` a document may name (the limit of ``dosbench decide``).
MAX_DOCUMENT_VARPI = 10**6

#: The keys of a ``dosbench decide --json`` document, in their documented order, with the
#: value each must have.  Every key is required and no other key is allowed.
SCHEMA: dict[str, str] = {
    "system": "a string or null (informational)",
    "n": "an integer >= 1 (recomputed)",
    "outputs": "an integer >= 1 (recomputed)",
    "mode": "'observability' or 'reconstructability'",
    "varpi": "an integer in [0, 10^6], or null only with verdict 'observable' and max_varpi 'unbounded'",
    "verdict": "'observable' or 'not_observable' (checked)",
    "period": "an integer >= 1 (recomputed)",
    "unobservable_dim_AL": "an integer >= 0 (recomputed)",
    "max_varpi": "an integer in [-1, 10^6] or 'unbounded' (checked)",
    "certificate": "null, or an object with exactly prefix, cycle (strings) and x0 (list of exact numbers)",
    "seconds": "a number >= 0 or null (informational)",
    "A": "a square matrix: a list of rows of exact numbers (strings, integers, decimal literals)",
    "C": "a matrix with n columns",
    "modes_coincide": "a boolean (recomputed: A invertible)",
    "reason": "a string (informational)",
}
_CERTIFICATE_KEYS = ("prefix", "cycle", "x0")

#: The keys of a ``dosbench decide FAMILY --json`` document (a parametric system without ``--at``;
#: recognised by the key ``parameters``), in their documented order.  Every key is required and no
#: other key is allowed; ``generic``, the points and the candidates have exactly the keys of
#: :data:`FAMILY_GENERIC_KEYS`, :data:`FAMILY_POINT_KEYS` and :data:`FAMILY_CANDIDATE_KEYS`, and
#: every ``certificate`` is a complete decide document (:data:`SCHEMA`).
FAMILY_SCHEMA: dict[str, str] = {
    "system": "a string or null (informational)",
    "parameters": "a non-empty list of distinct parameter names",
    "box": "an object with, for each parameter, exactly min and max (exact number strings or null)",
    "n": "an integer >= 1 (recomputed)",
    "outputs": "an integer >= 1 (recomputed)",
    "mode": "'observability' or 'reconstructability'",
    "varpi": "an integer in [0, 10^6] (the verdict under varpi) or null (the max_varpi question)",
    "degree": "an integer in [1, 8]",
    "A": "a square matrix of entries (expression strings in the parameters, or exact numbers)",
    "B": "null or a matrix of entries with n rows",
    "C": "a matrix of entries with n columns",
    "generic": "an object with exactly verdict, max_varpi, period, point, certificate (checked)",
    "exceptional_points": "a list of objects with exactly name, value, minimal_polynomial, interval, "
                          "decimal, degree, verdict, max_varpi, cause, certificate (checked)",
    "higher_degree_candidates": "a list of objects with exactly name, value, minimal_polynomial, interval, "
                                "decimal, degree, cause (informational)",
    "exceptional_conditions": "a list of objects with exactly polynomial (a string) and cause (informational)",
    "statistics": "an object (informational)",
    "complete": "a boolean (checked)",
    "reason": "a string (informational)",
    "seconds": "a number >= 0 or null (informational)",
}
FAMILY_GENERIC_KEYS = ("verdict", "max_varpi", "period", "point", "certificate")
FAMILY_POINT_KEYS = ("name", "value", "minimal_polynomial", "interval", "decimal", "degree", "verdict",
                     "max_varpi", "cause", "certificate")
FAMILY_CANDIDATE_KEYS = ("name", "value", "minimal_polynomial", "interval", "decimal", "degree", "cause")
_COORDINATE_KEYS = ("name", "value", "minimal_polynomial", "interval", "decimal")


def _matrices(A: Any, C: Any) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C", cols=A.nrows())
    return A, C


def _varpi(varpi: Any) -> int:
    if isinstance(varpi, bool) or not isinstance(varpi, int):
        raise InvalidArgument(f"varpi must be an integer, got {varpi!r}")
    if varpi < 0:
        raise InputError(f"varpi must be >= 0, got {varpi}")
    return varpi


def _show(v: flint.fmpq_mat) -> str:
    return "[" + ", ".join(format_rational(Fraction(int(e.p), int(e.q))) for e in v.entries()) + "]"


def _is_zero(M: flint.fmpq_mat) -> bool:
    return all(e == 0 for e in M.entries())


def _longest_zero_run(bits: str) -> tuple[int, int]:
    """``(length, start)`` of the longest run of ``0`` in ``bits``."""
    best, best_start, run, start = 0, 0, 0, 0
    for i, ch in enumerate(bits):
        if ch == "0":
            if run == 0:
                start = i
            run += 1
            if run > best:
                best, best_start = run, start
        else:
            run = 0
    return best, best_start


def check_certificate(A: Any, C: Any, varpi: int, mode: str, prefix: str, cycle: str,
                      x0: Iterable[Any]) -> list[str]:
    """Problems with a *not observable* certificate (empty list = valid).

    Parameters
    ----------
    A, C : matrices (anything :func:`verify.exact.matrices.exact_matrix` accepts)
    varpi : int
    mode : {"observability", "reconstructability"}
    prefix, cycle : str
        ``σ = prefix · cycle^ω`` over ``{0, 1}``, ``1`` = received.
    x0 : iterable of numbers
        Exact rationals (``"p/q"`` strings, ints, Fractions).

    Returns
    -------
    list of str
        One sentence per problem found; empty when the certificate is valid.

    Raises
    ------
    InputError, DimensionError, ParseError
        Malformed matrices, ``varpi``, ``mode`` or entries of ``x0``.
    BudgetExhausted
        The time limit of an enclosing :func:`verify.runtime.budget.time_limit` passed.

    References
    ----------
    ``assump:consecutiveDOS``; Section IV-B3.
    """
    A, C = _matrices(A, C)
    varpi, mode = _varpi(varpi), validate_mode(mode)
    n = A.nrows()
    problems: list[str] = []
    if not isinstance(prefix, str) or not isinstance(cycle, str):
        raise InputError(f"prefix and cycle must be strings over {{0, 1}}, got {prefix!r} and {cycle!r}")
    for name, s in (("prefix", prefix), ("cycle", cycle)):
        bad = [ch for ch in s if ch not in "01"]
        if bad:
            problems.append(f"{name} must be a string over {{0, 1}}, found {bad[0]!r}")
    if problems:
        return problems
    if not cycle:
        return ["cycle is empty (sigma = prefix . cycle^omega needs a non-empty cycle)"]
    if "1" not in cycle:
        problems.append("cycle has no received step: sigma ends in infinitely many consecutive losses")
    else:
        run, start = _longest_zero_run(prefix + cycle + cycle)
        if run > varpi:
            problems.append(f"sigma is not admissible: a run of {run} consecutive losses "
                            f"(at most varpi = {varpi} allowed) starting at time {start}")
    values = [parse_rational(v, f"x0[{i}]") for i, v in enumerate(x0)]
    if len(values) != n:
        problems.append(f"x0 has {len(values)} entries, the state has n = {n}")
        return problems
    x = flint.fmpq_mat(n, 1, [flint.fmpq(v.numerator, v.denominator) for v in values])
    if _is_zero(x):
        problems.append("x0 is zero (a certificate needs a nonzero initial state)")
        return problems
    if mode == "reconstructability" and _is_zero((A ** n) * x):
        problems.append(f"A^{n} x0 = 0: the state is determined by time n = {n}, "
                        "so x0 does not defeat reconstructability")
    p, c = len(prefix), len(cycle)
    last = p + c - 1 + c * (n - 1)
    received = {j for j in range(p) if prefix[j] == "1"}
    cycle_times = {p + o + c * i: o for o in range(c) if cycle[o] == "1" for i in range(n)}
    v = x
    for j in range(last + 1):
        checkpoint({"stage": "certificate: received outputs", "time": j, "of": last + 1})
        if j in received or j in cycle_times:
            y = C * v
            if not _is_zero(y):
                where = "prefix" if j < p else f"cycle offset {cycle_times[j]}"
                problems.append(f"received output at time {j} ({where}) is C A^{j} x0 = {_show(y)}, "
                                "not zero")
                break
        v = A * v
    return problems


def _column_space_basis(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """Independent columns spanning the column space of ``M`` (``n x r``)."""
    n = M.nrows()
    R, r = M.transpose().rref()
    return flint.fmpq_mat(r, n, R.entries()[: r * n]).transpose()


def _row_basis(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """The nonzero rows of the RREF of ``M`` (same row space, hence same kernel)."""
    n = M.ncols()
    if M.nrows() == 0:
        return flint.fmpq_mat(0, n)
    R, r = M.rref()
    return flint.fmpq_mat(r, n, R.entries()[: r * n])


def _nullity(M: flint.fmpq_mat) -> int:
    return M.ncols() - (M.rank() if M.nrows() else 0)


def _obs_rows(A: flint.fmpq_mat, C: flint.fmpq_mat, start: int, step: int, count: int) -> list:
    """Entries of ``C A^{start + step i}``, ``i < count``, stacked."""
    entries = []
    v = A ** start
    Astep = A ** step
    for _ in range(count):
        checkpoint({"stage": "observability matrix"})
        entries.extend((C * v).entries())
        v = v * Astep
    return entries


def unobservable_dim_on(A: flint.fmpq_mat, C: flint.fmpq_mat, period: int, mode: str) -> int:
    """dim of the unobservable subspace of ``(C, A^period)`` on ``Q^n`` (observability) or ``Im A^n``."""
    n, p = A.nrows(), C.nrows()
    O = flint.fmpq_mat(p * n, n, _obs_rows(A, C, 0, period, n))
    if mode == "observability":
        return _nullity(O)
    T = _column_space_basis(A ** n)
    if T.ncols() == 0:
        return 0
    return _nullity(O * T)


def _kernel_within(F: flint.fmpq_mat, Y: flint.fmpq_mat) -> flint.fmpq_mat:
    """Basis (columns) of ``{Y z : F Y z = 0}``, a subspace of the column space of ``Y``."""
    if F.nrows() == 0:
        return Y
    Z = nullspace(F * Y)
    return Y * Z if Z.ncols() else flint.fmpq_mat(Y.nrows(), 0)


def _key(Y: flint.fmpq_mat) -> tuple:
    return tuple(_row_basis(Y.transpose()).entries())


def hidden_state(A: Any, C: Any, varpi: int, mode: str, *,
                 probe: bool = True) -> tuple[str, str, tuple[Fraction, ...]] | None:
    """A certificate ``(prefix, cycle, x0)`` that the pair is not observable under ``varpi``, or None.

    None *proves* "observable (reconstructable) under ``varpi``": the residue-layer
    enumeration of the module docstring is exhaustive.  A returned certificate has passed
    :func:`check_certificate`.  ``probe=False`` skips the quick depth-first probe (the
    exhaustive layers alone; the tests compare both with the oracles).

    Raises
    ------
    BudgetExhausted
        The time limit of an enclosing :func:`verify.runtime.budget.time_limit` passed.

    Examples
    --------
    >>> hidden_state([[0, 1], [1, 0]], [[1, 0]], 0, "observability") is None
    True
    >>> hidden_state([[0, 1], [1, 0]], [[1, 0]], 1, "observability")
    ('', '10', (Fraction(0, 1), Fraction(1, 1)))
    """
    A, C = _matrices(A, C)
    varpi, mode = _varpi(varpi), validate_mode(mode)
    found = _hidden(A, C, varpi, mode, probe)
    if found is None:
        return None
    prefix, cycle, x0 = found
    problems = check_certificate(A, C, varpi, mode, prefix, cycle, x0)
    if problems:  # pragma: no cover (would be a bug in the enumeration)
        raise AssertionError(f"residue-layer witness failed its certificate check: {problems}")
    return found


def _primitive(column: flint.fmpq_mat) -> tuple[Fraction, ...]:
    return tuple(Fraction(c) for c in primitive_integers(column.entries(), sign="first"))


def _hidden(A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int, mode: str,
            probe: bool = True) -> tuple[str, str, tuple[Fraction, ...]] | None:
    n, p = A.nrows(), C.nrows()
    if mode == "observability" and A.det() == 0:
        if varpi >= 1:
            K = nullspace(A)
            return "0", "1", _primitive(flint.fmpq_mat(n, 1, [K[i, 0] for i in range(n)]))
        K = nullspace(flint.fmpq_mat(p * n, n, _obs_rows(A, C, 0, 1, n)))
        if K.ncols() == 0:
            return None
        return "", "1", _primitive(flint.fmpq_mat(n, 1, [K[i, 0] for i in range(n)]))
    T = _column_space_basis(A ** n)
    r = T.ncols()
    if r == 0:
        return None             # nilpotent: W_n = {0} under every pattern
    period = eigenvalue_ratio_period(A)
    step = min(varpi + 1, period)
    E = _row_basis(flint.fmpq_mat(p * n, n, _obs_rows(A, C, 0, period, n)))
    F: list[flint.fmpq_mat] = []
    AT = T
    for a in range(period):
        checkpoint({"stage": "observable claim: F_a", "a": a, "period": period})
        F.append(E * AT)
        AT = A * AT
    start = _kernel_within(F[0], identity(r))
    if start.ncols() == 0:
        return None
    found = (probe and _probe(F, period, step, start)) or _layers(F, period, step, start, varpi)
    if found is None:
        return None
    chain, Y = found
    members = set(chain)
    bits = "".join("1" if b in members else "0" for b in range(period))
    y = flint.fmpq_mat(r, 1, [Y[i, 0] for i in range(r)])
    return "", bits, _primitive(T * y)


#: Expansions of the greedy probe before the exhaustive layers take over.
_PROBE_EXPANSIONS = 2000


def _probe(F: list, period: int, step: int, start: flint.fmpq_mat) -> tuple[list[int], Any] | None:
    """A quick witness: depth first, largest jump first, at most :data:`_PROBE_EXPANSIONS` steps.

    Only an accelerator for *not observable*: what it finds is a chain like any other (and is
    checked as a certificate); when it finds nothing the exhaustive layers decide.
    """
    stack = [([0], start, iter(range(min(step, period - 1), 0, -1)))]
    expansions = 0
    while stack:
        chain, Y, options = stack[-1]
        a = chain[-1]
        if period - a <= step:
            return chain, Y
        b = next(options, None)
        if b is None:
            stack.pop()
            continue
        expansions += 1
        if expansions > _PROBE_EXPANSIONS:
            return None
        checkpoint({"stage": "observable claim: probe", "period": period})
        W = _kernel_within(F[b], Y)
        if W.ncols():
            stack.append((chain + [b], W, iter(range(min(b + step, period - 1), b, -1))))
    return None


def _layers(F: list, period: int, step: int, start: flint.fmpq_mat,
            varpi: int) -> tuple[list[int], Any] | None:
    """The exhaustive residue-layer enumeration of the module docstring."""
    layers: list[dict[tuple, tuple[flint.fmpq_mat, list[int]]]] = [{} for _ in range(period)]
    layers[0][_key(start)] = (start, [0])
    states = 0
    for a in range(period):
        for Y, chain in layers[a].values():
            states += 1
            checkpoint({"stage": "observable claim: residue layers", "layer": a, "period": period,
                        "varpi": varpi, "states": states})
            if period - a <= step:
                return chain, Y
            for b in range(a + 1, min(a + step, period - 1) + 1):
                W = _kernel_within(F[b], Y)
                if W.ncols():
                    key = _key(W)
                    if key not in layers[b]:
                        layers[b][key] = (W, chain + [b])
        layers[a] = {}          # expanded: free the memory
    return None


def check_observable_claim(A: Any, C: Any, varpi: int, mode: str) -> list[str]:
    """Problems with the claim "observable (reconstructable) under ``varpi``" (empty = it holds).

    Exhaustive for every period (:func:`hidden_state`); a problem names a checked
    certificate that refutes the claim.

    Raises
    ------
    BudgetExhausted
        The time limit of an enclosing :func:`verify.runtime.budget.time_limit` passed.

    Examples
    --------
    >>> check_observable_claim([[0, 1], [1, 0]], [[1, 0]], 0, "observability")
    []
    >>> check_observable_claim([[0, 1], [1, 0]], [[1, 0]], 1, "observability")
    ["receiving only at sigma = '' then '10' repeated leaves x0 = [0, 1] with zero outputs forever"]
    """
    found = hidden_state(A, C, varpi, mode)
    if found is None:
        return []
    prefix, cycle, x0 = found
    shown = "[" + ", ".join(format_rational(v) for v in x0) + "]"
    return [f"receiving only at sigma = '{prefix}' then '{cycle}' repeated leaves x0 = {shown} "
            "with zero outputs forever"]


# -- documents ------------------------------------------------------------------------------

def load_document(path: str) -> dict:
    """Read a ``dosbench decide --json`` document with the strict reader (DocumentError if not one)."""
    from verify.runtime.io import parse_json, read_text_file

    text = read_text_file(path, "dosbench decide JSON document")
    doc = parse_json(text, str(path))
    if not isinstance(doc, dict):
        raise DocumentError(f"{path}: expected a JSON object, got {_json_type(doc)}")
    return doc


def _json_type(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, (int, Decimal, float)):
        return f"the number {value}"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


def _bad(key: str, value: Any) -> DocumentError:
    if isinstance(value, int) and not isinstance(value, bool):
        shown = str(flint.fmpz(value))           # no int -> str digit limit
    elif value is None or isinstance(value, (str, bool)):
        shown = json.dumps(value)
    elif isinstance(value, Decimal):
        shown = str(value)
    else:
        shown = _json_type(value)
    if len(shown) > 60:
        shown = shown[:57] + "..."
    return DocumentError(f"key {key!r} must be {SCHEMA[key].split(' (')[0]}, got {shown}")


def _integer(doc: dict, key: str, low: int, high: int | None = None) -> int:
    value = doc[key]
    if isinstance(value, bool) or not isinstance(value, int) or value < low or (
            high is not None and value > high):
        raise _bad(key, value)
    return value


def _no_floats(value: Any, where: str) -> None:
    stack = [(value, where)]
    while stack:
        item, at = stack.pop()
        if isinstance(item, float):
            raise DocumentError(f"{at} is a binary float ({item!r}): its decimal meaning is lost; "
                                "write exact numbers and read documents with load_document")
        if isinstance(item, list):
            stack.extend((v, f"{at}[{i}]") for i, v in enumerate(item))


def validate_document(doc: Any) -> dict:
    """Check a decide document against :data:`SCHEMA`; return it with ``A``, ``C`` exact.

    Raises
    ------
    DocumentError, ParseError, DimensionError
        Not a decide document: a missing, unknown or mistyped key (``n: 4.0``,
        ``outputs: true``, ``max_varpi: null``), a matrix that is not one, a binary float.
        The CLI turns these into exit 2; a false *claim* is a problem (exit 1) instead.

    Examples
    --------
    >>> validate_document({"n": 4})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DocumentError: document lacks the key(s) system, outputs, ... (expected the output of 'dosbench decide --json')
    """
    if not isinstance(doc, dict):
        raise DocumentError(f"expected a JSON object, got {_json_type(doc)}")
    missing = [k for k in SCHEMA if k not in doc]
    if missing:
        raise DocumentError(f"document lacks the key(s) {', '.join(missing)} "
                            "(expected the output of 'dosbench decide --json')")
    unknown = sorted(str(k) for k in doc if k not in SCHEMA)
    if unknown:
        shown = ", ".join(repr(k if len(k) <= 30 else k[:27] + "...") for k in unknown[:5])
        raise DocumentError(f"unknown key(s) {shown}; a decide document has exactly the keys "
                            f"{', '.join(SCHEMA)}")
    out = dict(doc)
    for key in ("system",):
        if doc[key] is not None and not isinstance(doc[key], str):
            raise _bad(key, doc[key])
    if not isinstance(doc["reason"], str):
        raise _bad("reason", doc["reason"])
    _integer(doc, "n", 1)
    _integer(doc, "outputs", 1)
    _integer(doc, "period", 1)
    _integer(doc, "unobservable_dim_AL", 0)
    if not isinstance(doc["mode"], str) or doc["mode"] not in MODES:
        raise _bad("mode", doc["mode"])
    if doc["verdict"] not in ("observable", "not_observable") or not isinstance(doc["verdict"], str):
        raise _bad("verdict", doc["verdict"])
    if not isinstance(doc["modes_coincide"], bool):
        raise _bad("modes_coincide", doc["modes_coincide"])
    mv = doc["max_varpi"]
    if not (mv == "unbounded" and isinstance(mv, str)):
        _integer(doc, "max_varpi", -1, MAX_DOCUMENT_VARPI)
    if doc["varpi"] is None:
        if not (doc["verdict"] == "observable" and mv == "unbounded"):
            raise DocumentError("key 'varpi' may be null only with verdict 'observable' and "
                                "max_varpi 'unbounded'")
    else:
        _integer(doc, "varpi", 0, MAX_DOCUMENT_VARPI)
    seconds = doc["seconds"]
    if seconds is not None and (isinstance(seconds, bool) or not isinstance(seconds, (int, float, Decimal))
                                or not seconds >= 0):
        raise _bad("seconds", seconds)
    cert = doc["certificate"]
    if doc["verdict"] == "not_observable":
        if not isinstance(cert, dict) or sorted(cert) != sorted(_CERTIFICATE_KEYS):
            raise DocumentError("verdict 'not_observable' needs a certificate with exactly the keys "
                                f"prefix, cycle, x0, got {_json_type(cert)}"
                                + (f" with keys {', '.join(map(repr, sorted(cert)))}"
                                   if isinstance(cert, dict) else ""))
        if not isinstance(cert["prefix"], str) or not isinstance(cert["cycle"], str):
            raise DocumentError("certificate prefix and cycle must be strings over {0, 1}")
        if len(cert["prefix"]) > 10**6 or len(cert["cycle"]) > 10**6:
            raise DocumentError("certificate prefix and cycle must have at most 10^6 symbols")
        if not isinstance(cert["x0"], list):
            raise DocumentError(f"certificate x0 must be a list of exact numbers, got {_json_type(cert['x0'])}")
        _no_floats(cert["x0"], "certificate x0")
        for i, value in enumerate(cert["x0"]):
            parse_rational(value, f"certificate x0[{i}]")
    elif cert is not None:
        raise DocumentError(f"verdict 'observable' must come with certificate null, got {_json_type(cert)}")
    for key in ("A", "C"):
        if not isinstance(doc[key], list):
            raise DocumentError(f"key {key!r} must be a matrix (a list of rows), got {_json_type(doc[key])}")
        _no_floats(doc[key], key)
    out["A"], out["C"] = _matrices(doc["A"], doc["C"])
    return out


class _Verdicts:
    """Verdicts at several ``varpi`` for one pair, each computed once, inferred when possible.

    The verdict is monotone in ``varpi`` (more losses allowed, more admissible patterns), so
    "observable at ``w >= v``" implies observable at ``v`` and "not observable at ``w <= v``"
    implies not observable at ``v``; and it is constant for ``v >= max(L - 1, 1)`` (the
    enumeration's step ``min(v + 1, L)`` no longer changes; singular ``A`` in observability
    mode fails for every ``v >= 1``).
    """

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat, mode: str, period: int):
        self.A, self.C, self.mode = A, C, mode
        self.top = max(period - 1, 1)
        self.known: dict[int, bool] = {}

    def refuted(self, varpi: int) -> None:
        """Record a checked certificate at ``varpi``."""
        self.known[min(varpi, self.top)] = False

    def observable(self, varpi: int) -> bool:
        v = min(varpi, self.top)
        for w, ok in self.known.items():
            if ok and w >= v:
                return True
            if not ok and w <= v:
                return False
        self.known[v] = hidden_state(self.A, self.C, v, self.mode) is None
        return self.known[v]


def _max_varpi_problems(verdicts: _Verdicts, claimed: int | str) -> list[str]:
    """Problems with a ``max_varpi`` claim."""
    if claimed == "unbounded":
        if not verdicts.observable(verdicts.top):
            return ["max_varpi 'unbounded' is wrong: the pair is not observable under "
                    f"varpi = {verdicts.top}"]
        return []
    problems = []
    if claimed >= 0 and not verdicts.observable(claimed):
        problems.append(f"max_varpi = {claimed} is wrong: not observable under varpi = {claimed}")
    if verdicts.observable(claimed + 1):
        problems.append(f"max_varpi = {claimed} is wrong: observable under varpi = {claimed + 1}")
    return problems


def check_point_document(doc: dict, *, check_max_varpi: bool = True,
                   notes: list[str] | None = None) -> list[str]:
    """Problems with a ``dosbench decide --json`` document (empty list = every claim checks).

    The document is validated (:func:`validate_document`); then, independently of the
    decision search and cheapest first: ``n``, ``outputs``, ``modes_coincide``, ``period``
    and ``unobservable_dim_AL`` are recomputed, ``max_varpi`` is compared with the verdict,
    the verdict is checked (the certificate with :func:`check_certificate` for
    *not observable*, the exhaustive :func:`check_observable_claim` for *observable*) and,
    unless ``check_max_varpi`` is false, the ``max_varpi`` claim (observable at it, not
    observable one above it; ``"unbounded"``: observable under ``max(L - 1, 1)``).

    ``notes``, when given, receives one line per check that was not made.

    Raises
    ------
    DocumentError, ParseError, DimensionError
        Not a decide document (see :func:`validate_document`).
    BudgetExhausted
        The time limit of an enclosing :func:`verify.runtime.budget.time_limit` passed before any
        problem was found: the document is *not checked* (never "valid").  When a problem
        was found first, the problems are returned and the unfinished checks are noted.
    """
    doc = validate_document(doc)
    A, C = doc["A"], doc["C"]
    mode = doc["mode"]
    problems: list[str] = []
    notes = [] if notes is None else notes
    try:
        _check_claims(doc, A, C, mode, problems, check_max_varpi)
    except BudgetExhausted as exc:
        if not problems:
            raise
        notes.append(f"not all claims were checked: {exc}")
    if not check_max_varpi:
        notes.append("max_varpi claim not checked (--no-max-varpi)")
    return problems


def _check_claims(doc: dict, A, C, mode: str, problems: list[str], check_max_varpi: bool) -> None:
    n = A.nrows()
    if doc["n"] != n:
        problems.append(f"n = {doc['n']!r} but A is {n}x{n}")
    if doc["outputs"] != C.nrows():
        problems.append(f"outputs = {doc['outputs']!r} but C has {C.nrows()} rows")
    checkpoint({"stage": "certify: invertibility"})
    invertible = A.det() != 0
    if doc["modes_coincide"] != invertible:
        problems.append(f"modes_coincide = {doc['modes_coincide']} but A is "
                        f"{'invertible' if invertible else 'singular'}")
    claimed, varpi, verdict = doc["max_varpi"], doc["varpi"], doc["verdict"]
    if varpi is not None:
        if verdict == "observable" and claimed != "unbounded" and claimed < varpi:
            problems.append(f"max_varpi = {claimed} contradicts verdict 'observable' at varpi = {varpi}")
        if verdict == "not_observable" and (claimed == "unbounded" or claimed >= varpi):
            problems.append(f"max_varpi = {claimed!r} contradicts verdict 'not_observable' "
                            f"at varpi = {varpi}")
    checkpoint({"stage": "certify: period"})
    period = eigenvalue_ratio_period(A)
    if doc["period"] != period:
        problems.append(f"period = {doc['period']!r} but the eigenvalue-ratio period of A is {period}")
    dim = unobservable_dim_on(A, C, period, mode)
    if doc["unobservable_dim_AL"] != dim:
        problems.append(f"unobservable_dim_AL = {doc['unobservable_dim_AL']!r} but recomputed {dim}")
    check_varpi = max(period - 1, 1) if varpi is None else varpi
    verdicts = _Verdicts(A, C, mode, period)
    if verdict == "not_observable":
        cert = doc["certificate"]
        found = check_certificate(A, C, check_varpi, mode, cert["prefix"], cert["cycle"], cert["x0"])
        problems += [f"certificate: {m}" for m in found]
        if not found:
            verdicts.refuted(check_varpi)
    if check_max_varpi:
        # before the observable verdict: observable at max_varpi >= varpi implies it
        problems += _max_varpi_problems(verdicts, claimed)
    if verdict == "observable" and not verdicts.observable(check_varpi):
        problems += [f"observable claim: {m}"
                     for m in check_observable_claim(A, C, check_varpi, mode)]


# -- family documents ---------------------------------------------------------------------------

def _bad_family(key: str, value: Any, schema: dict | None = None) -> DocumentError:
    schema = FAMILY_SCHEMA if schema is None else schema
    return DocumentError(f"key {key!r} must be {schema[key].split(' (')[0]}, got {_shown_value(value)}")


def _shown_value(value: Any) -> str:
    if isinstance(value, int) and not isinstance(value, bool):
        shown = str(flint.fmpz(value))
    elif value is None or isinstance(value, (str, bool)):
        shown = json.dumps(value)
    elif isinstance(value, Decimal):
        shown = str(value)
    else:
        shown = _json_type(value)
    return shown if len(shown) <= 60 else shown[:57] + "..."


def _exact_keys(obj: Any, keys: Sequence[str], where: str) -> dict:
    if not isinstance(obj, dict):
        raise DocumentError(f"{where} must be an object with the keys {', '.join(keys)}, got {_json_type(obj)}")
    missing = [k for k in keys if k not in obj]
    unknown = sorted(str(k) for k in obj if k not in keys)
    if missing or unknown:
        raise DocumentError(f"{where} must have exactly the keys {', '.join(keys)}"
                            + (f"; missing {', '.join(missing)}" if missing else "")
                            + (f"; unknown {', '.join(repr(k[:30]) for k in unknown[:5])}" if unknown else ""))
    return obj


def _string_list(value: Any, where: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise DocumentError(f"{where} must be a list of strings, got {_json_type(value)}")
    return value


def _max_varpi_value(value: Any, where: str) -> None:
    if isinstance(value, str) and value == "unbounded":
        return
    if isinstance(value, bool) or not isinstance(value, int) or not -1 <= value <= MAX_DOCUMENT_VARPI:
        raise DocumentError(f"{where} must be an integer in [-1, 10^6] or 'unbounded', got {_shown_value(value)}")


def _coordinate(obj: dict, where: str) -> None:
    for key in ("name", "value", "decimal"):
        if not isinstance(obj[key], str):
            raise DocumentError(f"{where}: {key} must be a string, got {_json_type(obj[key])}")
    if obj["minimal_polynomial"] is not None and not isinstance(obj["minimal_polynomial"], str):
        raise DocumentError(f"{where}: minimal_polynomial must be a string or null")
    interval = obj["interval"]
    if interval is not None and (not isinstance(interval, list) or len(interval) != 2
                                 or not all(isinstance(v, str) for v in interval)):
        raise DocumentError(f"{where}: interval must be null or a list of two exact number strings")
    if (obj["minimal_polynomial"] is None) != (interval is None):
        raise DocumentError(f"{where}: minimal_polynomial and interval are both null (rational) or both given")


def _family_matrix(value: Any, key: str, rows: int | None = None, cols: int | None = None,
                   square: bool = False) -> tuple[int, int]:
    if not isinstance(value, list) or not value or not all(isinstance(r, list) and r for r in value):
        raise DocumentError(f"key {key!r} must be a matrix (a non-empty list of non-empty rows), "
                            f"got {_json_type(value)}")
    width = len(value[0])
    if any(len(r) != width for r in value):
        raise DocumentError(f"key {key!r}: rows of different lengths")
    _no_floats(value, key)
    for row in value:
        for entry in row:
            if isinstance(entry, bool) or not isinstance(entry, (str, int, Decimal)):
                raise DocumentError(f"key {key!r}: entries must be expression strings or exact numbers, "
                                    f"got {_json_type(entry)}")
    shape = (len(value), width)
    if square and shape[0] != shape[1]:
        raise DocumentError(f"key {key!r} must be square, got {shape[0]}x{shape[1]}")
    if rows is not None and shape[0] != rows:
        raise DocumentError(f"key {key!r} must have {rows} rows, got {shape[0]}")
    if cols is not None and shape[1] != cols:
        raise DocumentError(f"key {key!r} must have {cols} columns, got {shape[1]}")
    return shape


def validate_family_document(doc: Any) -> dict:
    """Check a family document against :data:`FAMILY_SCHEMA` (every nested certificate too).

    Returns the document unchanged (the matrices stay text: they are parsed, with the parameters,
    by :func:`verify.certify.family.family_from_document`).

    Raises
    ------
    DocumentError, ParseError, DimensionError
        A missing, unknown or mistyped key, anywhere (the CLI: exit 2).

    Examples
    --------
    >>> validate_family_document({"parameters": ["k"]})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    verify.runtime.errors.DocumentError: family document lacks the key(s) system, box, n, ... (expected the output of 'dosbench decide FAMILY --json')
    """
    if not isinstance(doc, dict):
        raise DocumentError(f"expected a JSON object, got {_json_type(doc)}")
    missing = [k for k in FAMILY_SCHEMA if k not in doc]
    if missing:
        shown = ", ".join(missing[:3]) + (", ..." if len(missing) > 3 else "")
        raise DocumentError(f"family document lacks the key(s) {shown} "
                            "(expected the output of 'dosbench decide FAMILY --json')")
    unknown = sorted(str(k) for k in doc if k not in FAMILY_SCHEMA)
    if unknown:
        shown = ", ".join(repr(k if len(k) <= 30 else k[:27] + "...") for k in unknown[:5])
        raise DocumentError(f"unknown key(s) {shown}; a family document has exactly the keys "
                            f"{', '.join(FAMILY_SCHEMA)}")
    if doc["system"] is not None and not isinstance(doc["system"], str):
        raise _bad_family("system", doc["system"])
    for key in ("reason",):
        if not isinstance(doc[key], str):
            raise _bad_family(key, doc[key])
    names = doc["parameters"]
    if (not isinstance(names, list) or not names or not all(isinstance(v, str) for v in names)
            or len(set(names)) != len(names)):
        raise _bad_family("parameters", names)
    box = _exact_keys(doc["box"], names, "key 'box'")
    for name in names:
        bounds = _exact_keys(box[name], ("min", "max"), f"box of {name!r}")
        for key in ("min", "max"):
            if bounds[key] is not None:
                if not isinstance(bounds[key], str):
                    raise DocumentError(f"box of {name!r}: {key} must be an exact number string or null")
                parse_rational(bounds[key], f"box of {name!r}, {key}")
    for key, low, high in (("n", 1, None), ("outputs", 1, None), ("degree", 1, 8)):
        value = doc[key]
        if isinstance(value, bool) or not isinstance(value, int) or value < low or (high is not None and value > high):
            raise _bad_family(key, value)
    if not isinstance(doc["mode"], str) or doc["mode"] not in MODES:
        raise _bad_family("mode", doc["mode"])
    varpi = doc["varpi"]
    if varpi is not None and (isinstance(varpi, bool) or not isinstance(varpi, int)
                              or not 0 <= varpi <= MAX_DOCUMENT_VARPI):
        raise _bad_family("varpi", varpi)
    if not isinstance(doc["complete"], bool):
        raise _bad_family("complete", doc["complete"])
    if not isinstance(doc["statistics"], dict):
        raise _bad_family("statistics", doc["statistics"])
    seconds = doc["seconds"]
    if seconds is not None and (isinstance(seconds, bool) or not isinstance(seconds, (int, float, Decimal))
                                or not seconds >= 0):
        raise _bad_family("seconds", seconds)
    n, _ = _family_matrix(doc["A"], "A", square=True)
    if doc["B"] is not None:
        _family_matrix(doc["B"], "B", rows=n)
    _family_matrix(doc["C"], "C", cols=n)
    generic = _exact_keys(doc["generic"], FAMILY_GENERIC_KEYS, "key 'generic'")
    if generic["verdict"] not in ("observable", "not_observable") or not isinstance(generic["verdict"], str):
        raise DocumentError(f"generic verdict must be 'observable' or 'not_observable', got "
                            f"{_shown_value(generic['verdict'])}")
    _max_varpi_value(generic["max_varpi"], "generic max_varpi")
    period = generic["period"]
    if isinstance(period, bool) or not isinstance(period, int) or period < 1:
        raise DocumentError(f"generic period must be an integer >= 1, got {_shown_value(period)}")
    if not isinstance(generic["point"], list) or len(generic["point"]) != len(names):
        raise DocumentError("generic point must be a list with one coordinate per parameter")
    for i, coord in enumerate(generic["point"]):
        _coordinate(_exact_keys(coord, _COORDINATE_KEYS, f"generic point coordinate {i + 1}"),
                    f"generic point coordinate {i + 1}")
        if coord["name"] != names[i]:
            raise DocumentError(f"generic point coordinate {i + 1} must be the parameter {names[i]!r}")
    validate_document(generic["certificate"])
    for key, keys in (("exceptional_points", FAMILY_POINT_KEYS),
                      ("higher_degree_candidates", FAMILY_CANDIDATE_KEYS)):
        items = doc[key]
        if not isinstance(items, list):
            raise _bad_family(key, items)
        for i, item in enumerate(items):
            where = f"{key}[{i}]"
            _exact_keys(item, keys, where)
            _coordinate(item, where)
            deg = item["degree"]
            if isinstance(deg, bool) or not isinstance(deg, int) or deg < 1:
                raise DocumentError(f"{where}: degree must be an integer >= 1")
            _string_list(item["cause"], f"{where}: cause")
            if key == "exceptional_points":
                if item["verdict"] not in ("observable", "not_observable") or not isinstance(item["verdict"], str):
                    raise DocumentError(f"{where}: verdict must be 'observable' or 'not_observable'")
                _max_varpi_value(item["max_varpi"], f"{where}: max_varpi")
                validate_document(item["certificate"])
    conditions = doc["exceptional_conditions"]
    if not isinstance(conditions, list):
        raise _bad_family("exceptional_conditions", conditions)
    for i, item in enumerate(conditions):
        _exact_keys(item, ("polynomial", "cause"), f"exceptional_conditions[{i}]")
        if not isinstance(item["polynomial"], str):
            raise DocumentError(f"exceptional_conditions[{i}]: polynomial must be a string")
        _string_list(item["cause"], f"exceptional_conditions[{i}]: cause")
    return doc
