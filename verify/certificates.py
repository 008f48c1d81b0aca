"""Independent checks of ``dosbench decide`` results: certificates and whole JSON documents.

Layer: ``verify``, beside :mod:`verify.decide` (not above it: nothing of the
decision search is imported).  Uses flint's exact arithmetic directly, the
parsers of :mod:`verify.numbers` / :mod:`verify.matrices` and the shared period
:func:`verify.periods.eigenvalue_ratio_period`.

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

Then every received output of ``x0`` vanishes forever, so ``O_σ(k)`` never has
full column rank (``x0 ∈ ker O_σ(k)`` for all ``k``).

*Observable* claim (:func:`check_observable_claim`), independent of the search
in :mod:`verify.decide`: by DESIGN facts 3-4 (proved in :mod:`verify.decide`)
the pair is not observable (not reconstructable) under ``ϖ`` iff some non-empty
``R ⊆ Z_L`` with cyclic gaps ``<= ϖ + 1`` has an ``x`` with
``C A^{a+Li} x = 0`` (``a ∈ R``, ``i < n``) and ``A^n x ≠ 0``; the check
enumerates every inclusion-minimal such ``R`` as a bit mask (plain enumeration,
no memo, no pruning by subspaces), so it is limited to ``L <= 16``.  For singular
``A`` in observability mode, only ``ϖ = 0`` with classical observability is an
observable claim.

Examples
--------
>>> from verify.certificates import check_certificate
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

from fractions import Fraction
from typing import Any, Iterable

import flint

from verify.errors import BudgetExhausted, InputError, InvalidArgument
from verify.matrices import exact_matrix
from verify.numbers import format_rational, parse_rational
from verify.observability import validate_mode
from verify.periods import eigenvalue_ratio_period

__all__ = [
    "MAX_CHECK_PERIOD",
    "check_certificate",
    "check_observable_claim",
    "check_document",
    "load_document",
    "unobservable_dim_on",
]

MAX_CHECK_PERIOD = 16
_REQUIRED_KEYS = ("system", "n", "outputs", "mode", "varpi", "verdict", "period",
                  "unobservable_dim_AL", "max_varpi", "certificate", "seconds", "A", "C")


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
    A, C : matrices (anything :func:`verify.matrices.exact_matrix` accepts)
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


def _nullity(M: flint.fmpq_mat) -> int:
    return M.ncols() - (M.rank() if M.nrows() else 0)


def _obs_rows(A: flint.fmpq_mat, C: flint.fmpq_mat, start: int, step: int, count: int) -> list:
    """Entries of ``C A^{start + step i}``, ``i < count``, stacked."""
    entries = []
    v = A ** start
    Astep = A ** step
    for _ in range(count):
        entries.extend((C * v).entries())
        v = v * Astep
    return entries


def unobservable_dim_on(A: flint.fmpq_mat, C: flint.fmpq_mat, L: int, mode: str) -> int:
    """dim of the unobservable subspace of ``(C, A^L)`` on ``Q^n`` (observability) or ``Im A^n``."""
    n, p = A.nrows(), C.nrows()
    O = flint.fmpq_mat(p * n, n, _obs_rows(A, C, 0, L, n))
    if mode == "observability":
        return _nullity(O)
    T = _column_space_basis(A ** n)
    if T.ncols() == 0:
        return 0
    return _nullity(O * T)


def _minimal_gap_sets(L: int, step: int) -> Iterable[list[int]]:
    """Inclusion-minimal non-empty ``R ⊆ Z_L`` whose cyclic gaps are all ``<= step``."""
    def gaps_ok(mask: int) -> bool:
        elems = [a for a in range(L) if mask >> a & 1]
        if not elems:
            return False
        gaps = [b - a for a, b in zip(elems, elems[1:])] + [elems[0] + L - elems[-1]]
        return max(gaps) <= step

    for mask in range(1, 1 << L):
        if gaps_ok(mask) and not any(mask >> a & 1 and gaps_ok(mask & ~(1 << a))
                                     for a in range(L)):
            yield [a for a in range(L) if mask >> a & 1]


def check_observable_claim(A: Any, C: Any, varpi: int, mode: str) -> list[str]:
    """Problems with the claim "observable (reconstructable) under ``varpi``" (empty = it holds).

    Raises
    ------
    BudgetExhausted
        ``L > MAX_CHECK_PERIOD``: the plain enumeration of ``2^L`` sets is too large.

    Examples
    --------
    >>> check_observable_claim([[0, 1], [1, 0]], [[1, 0]], 0, "observability")
    []
    >>> check_observable_claim([[0, 1], [1, 0]], [[1, 0]], 1, "observability")
    ['receiving only at times = [0] (mod L = 2) leaves x0 = [0, -1] with zero outputs forever']
    """
    A, C = _matrices(A, C)
    varpi, mode = _varpi(varpi), validate_mode(mode)
    n, p = A.nrows(), C.nrows()
    An = A ** n
    if mode == "observability" and A.det() == 0:
        if varpi >= 1:
            return ["A is singular and varpi >= 1: losing time 0 leaves any x0 in ker A unseen"]
        O = flint.fmpq_mat(p * n, n, _obs_rows(A, C, 0, 1, n))
        return [] if _nullity(O) == 0 else ["(C, A) is not observable (classical rank test)"]
    L = eigenvalue_ratio_period(A)
    if L > MAX_CHECK_PERIOD:
        raise BudgetExhausted(f"period L = {L} is too large for the independent exhaustive check "
                              f"(at most {MAX_CHECK_PERIOD})", {"period": L})
    blocks = {a: _obs_rows(A, C, a, L, n) for a in range(L)}
    for R in _minimal_gap_sets(L, min(varpi + 1, L)):
        entries = [e for a in R for e in blocks[a]]
        O = flint.fmpq_mat(len(R) * p * n, n, entries)
        numer, _ = O.numer_denom()
        K, nullity = numer.nullspace()
        for j in range(nullity):
            k = flint.fmpq_mat(n, 1, [K[i, j] for i in range(n)])
            if not _is_zero(An * k):
                return [f"receiving only at times = {R} (mod L = {L}) leaves x0 = {_show(k)} "
                        "with zero outputs forever"]
    return []


def load_document(path: str) -> dict:
    """Read a ``dosbench decide --json`` document (InputError when it is not one)."""
    import json

    from verify.io import read_text_file

    text = read_text_file(path, "dosbench decide JSON document")
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        raise InputError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno})") from None
    if not isinstance(doc, dict):
        raise InputError(f"{path}: expected a JSON object, got {type(doc).__name__}")
    return doc


def _max_varpi_problems(A, C, mode, L, claimed) -> list[str]:
    if claimed == "unbounded":
        if check_observable_claim(A, C, max(L - 1, 1), mode):
            return ["max_varpi 'unbounded' is wrong: the pair is not observable under "
                    f"varpi = {max(L - 1, 1)}"]
        return []
    if isinstance(claimed, bool) or not isinstance(claimed, int) or claimed < -1:
        return [f"max_varpi must be an integer >= -1 or 'unbounded', got {claimed!r}"]
    problems = []
    if claimed >= 0 and check_observable_claim(A, C, claimed, mode):
        problems.append(f"max_varpi = {claimed} is wrong: not observable under varpi = {claimed}")
    if not check_observable_claim(A, C, claimed + 1, mode):
        problems.append(f"max_varpi = {claimed} is wrong: observable under varpi = {claimed + 1}")
    return problems


def check_document(doc: dict, *, check_max_varpi: bool = True,
                   notes: list[str] | None = None) -> list[str]:
    """Problems with a ``dosbench decide --json`` document (empty list = everything checks).

    Checks, independently of the decision search: shapes (``n``, ``outputs``),
    ``period`` (recomputed), ``unobservable_dim_AL`` (recomputed), the verdict (the
    certificate with :func:`check_certificate` for *not observable*, the exhaustive
    :func:`check_observable_claim` for *observable*) and, unless
    ``check_max_varpi`` is false, the ``max_varpi`` claim (observable at it, not
    observable one above it; ``"unbounded"``: observable under ``max(L - 1, 1)``).

    ``notes``, when given, receives one line per check that was skipped (the
    ``max_varpi`` claim of a *not observable* document whose ``L`` exceeds
    :data:`MAX_CHECK_PERIOD`; the certificate itself is still checked).

    Raises
    ------
    InputError
        The document lacks keys or has values of the wrong kind.
    BudgetExhausted
        An *observable* claim with ``L > MAX_CHECK_PERIOD``.
    """
    if not isinstance(doc, dict):
        raise InputError(f"expected a JSON object, got {type(doc).__name__}")
    missing = [k for k in _REQUIRED_KEYS if k not in doc]
    if missing:
        raise InputError(f"document lacks the key(s) {', '.join(missing)} "
                         "(expected the output of 'dosbench decide --json')")
    A, C = _matrices(doc["A"], doc["C"])
    mode = validate_mode(doc["mode"])
    problems: list[str] = []
    if doc["n"] != A.nrows():
        problems.append(f"n = {doc['n']!r} but A is {A.nrows()}x{A.nrows()}")
    if doc["outputs"] != C.nrows():
        problems.append(f"outputs = {doc['outputs']!r} but C has {C.nrows()} rows")
    L = eigenvalue_ratio_period(A)
    if doc["period"] != L:
        problems.append(f"period = {doc['period']!r} but the eigenvalue-ratio period of A is {L}")
    dim = unobservable_dim_on(A, C, L, mode)
    if doc["unobservable_dim_AL"] != dim:
        problems.append(f"unobservable_dim_AL = {doc['unobservable_dim_AL']!r} but recomputed {dim}")
    verdict, cert, varpi = doc["verdict"], doc["certificate"], doc["varpi"]
    if verdict not in ("observable", "not_observable"):
        raise InputError(f"verdict must be 'observable' or 'not_observable', got {verdict!r}")
    if varpi is None:
        if not (verdict == "observable" and doc["max_varpi"] == "unbounded"):
            raise InputError("varpi may be null only with verdict 'observable' and max_varpi 'unbounded'")
        check_varpi = max(L - 1, 1)
    else:
        check_varpi = _varpi(varpi)
    if verdict == "not_observable":
        if not isinstance(cert, dict) or not all(k in cert for k in ("prefix", "cycle", "x0")):
            raise InputError("verdict 'not_observable' needs a certificate {prefix, cycle, x0}")
        if not isinstance(cert["x0"], list):
            raise InputError(f"certificate x0 must be a list of exact rationals, got {cert['x0']!r}")
        problems += [f"certificate: {m}" for m in
                     check_certificate(A, C, check_varpi, mode, cert["prefix"], cert["cycle"], cert["x0"])]
    else:
        if cert is not None:
            problems.append("verdict 'observable' must come with certificate null")
        problems += [f"observable claim: {m}" for m in check_observable_claim(A, C, check_varpi, mode)]
    claimed = doc["max_varpi"]
    if claimed is not None and varpi is not None:
        if verdict == "observable" and claimed != "unbounded" and isinstance(claimed, int) and claimed < varpi:
            problems.append(f"max_varpi = {claimed} contradicts verdict 'observable' at varpi = {varpi}")
        if verdict == "not_observable" and (claimed == "unbounded" or
                                            (isinstance(claimed, int) and claimed >= varpi)):
            problems.append(f"max_varpi = {claimed!r} contradicts verdict 'not_observable' at varpi = {varpi}")
    if check_max_varpi and claimed is not None:
        try:
            problems += _max_varpi_problems(A, C, mode, L, claimed)
        except BudgetExhausted:
            if notes is not None:
                notes.append(f"max_varpi not re-checked: period L = {L} exceeds {MAX_CHECK_PERIOD}")
    return problems
