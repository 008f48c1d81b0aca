"""Independent checks of the duration-bound documents of ``dosbench decide`` (verify.worsttime.duration).

Re-checks the duration-bound documents of ``dosbench decide`` (``dosbench certify``
dispatches here), importing nothing of :mod:`verify.worsttime.duration`.  The threshold
claim ``nu_d_threshold = 1 - |R|/L`` is checked on its witness vectors (nonzero, independent,
``C A^{a + L i} x = 0`` for ``a ∈ R``, as many as ``dim V_R``) and its maximality by a search
over the subspaces ``V_R`` (any period ``L``); the region of ``--frequency`` at the vertices and
edge midpoints of its curved side, and ``region_all_pairs``; ``unobservable_dim_AL`` and the
paper's bounds (``eta``, ``thm_DoS_duration``, ``thm_DoS_frequency_duration``); a *not
observable* certificate ``prefix · cycle^ω, x0`` for zero received outputs forever
(Cayley-Hamilton) and admissibility at every ``k`` (the periodic argument); an *observable*
worst time by its pattern and the absence of a longer unresolved admissible prefix; every
derived key is recomputed.

Layer: ``verify``, beside :mod:`verify.certify.point` (nothing of :mod:`verify.worsttime.duration`
is imported: only flint, the shared period and the strict parsers).  ``dosbench certify``
dispatches here on the document's ``kind``: ``"duration"`` or ``"nu_d_threshold"``.

What a document that passes has been shown to satisfy: :doc:`/explanation/duration-frequency`
(section "Independent checks of the duration-bound documents").
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint

from verify.certify.shapes import no_floats
from verify.runtime.budget import checkpoint
from verify.dos.parameters import read_bound
from verify.runtime.errors import BudgetExhausted, DocumentError, InputError, InvalidArgument
from verify.exact.matrices import exact_matrix, identity, nullspace, rank, vstack
from verify.exact.numbers import format_rational, parse_rational
from verify.exact.periods import eigenvalue_ratio_period
from verify.schemas import load_schema, validate

__all__ = ["DURATION_KEYS", "THRESHOLD_KEYS", "check_duration_document", "threshold_at"]

#: The keys of a ``--nu-d-threshold`` and a ``--duration`` document, in order (their schemas:
#: ``verify/schemas/decide-threshold.json``, ``verify/schemas/decide-duration.json``).
THRESHOLD_KEYS = tuple(load_schema("decide-threshold")["properties"])
DURATION_KEYS = tuple(load_schema("decide-duration")["properties"])


def _bound(kind: str, value: Any) -> tuple[Fraction, Fraction] | None:
    """The document's ``[Pi, nu]`` of ``kind`` by the one check of the DoS parameters."""
    try:
        return read_bound(kind, value, f"key '{kind}'")
    except (InputError, InvalidArgument) as exc:
        raise DocumentError(str(exc)) from None


def _validate(doc: dict) -> dict:
    """The shape by the schema (``decide-duration`` or ``decide-threshold``), then the exact numbers."""
    validate(doc, "decide-duration" if doc.get("kind") == "duration" else "decide-threshold")
    out = dict(doc)
    for key in ("A", "C"):
        no_floats(doc[key], key)
    out["A"] = exact_matrix(doc["A"], name="A", square=True)
    out["C"] = exact_matrix(doc["C"], name="C")
    if out["C"].ncols() != out["A"].nrows():
        raise DocumentError("C and A have different numbers of columns")
    out["nu"] = parse_rational(doc["nu_d_threshold"], "nu_d_threshold")
    out["basis"] = [[parse_rational(v, "witness_basis") for v in x] for x in doc["witness_basis"]]
    if doc["kind"] == "duration":
        out["Pi"], out["nu_d"] = _bound("duration", doc["duration"])
        out["freq"] = _bound("frequency", doc["frequency"])
        if doc["verdict"] == "not_observable":
            no_floats(doc["certificate"]["x0"], "certificate x0")
            out["x0"] = [parse_rational(v, "certificate x0") for v in doc["certificate"]["x0"]]
    return out


def _vec(values, n) -> flint.fmpq_mat:
    return flint.fmpq_mat(n, 1, [flint.fmpq(v.numerator, v.denominator) for v in values])


def _zero(M) -> bool:
    return all(e == 0 for e in M.entries())


def _rows(A, C, word: str) -> flint.fmpq_mat:
    n, blocks, P = A.nrows(), [], identity(A.nrows())
    for j, ch in enumerate(word):
        if ch == "1":
            blocks.append(C * P)
        P = P * A
    return vstack(blocks, cols=n) if blocks else flint.fmpq_mat(0, n)


def _unresolved(A, C, word: str, mode: str) -> bool:
    n = A.nrows()
    O = _rows(A, C, word)
    K = nullspace(O) if O.nrows() else identity(n)
    if K.ncols() == 0:
        return False
    return mode == "observability" or not _zero((A ** len(word)) * K)


def _admissible_prefix(word: str, Pi: Fraction, nu: Fraction, freq=None) -> bool:
    """``Φ_d(k) <= Π_d + ν_d k`` (and ``Φ_f(k) <= Π_f + ν_f k``) for ``k = 0 .. len(word)``."""
    lost = starts = 0
    for k in range(len(word) + 1):
        if lost > Pi + nu * k or (freq is not None and starts > freq[0] + freq[1] * k):
            return False
        if k < len(word) and word[k] == "0":
            lost += 1
            starts += k == 0 or word[k - 1] == "1"
    return True


def _image_basis(M) -> flint.fmpq_mat:
    R, r = M.transpose().rref()
    return flint.fmpq_mat(M.nrows(), r, [R[j, i] for i in range(M.nrows()) for j in range(r)])


def _threshold_problems(d: dict, A, C, mode: str, problems: list, notes: list) -> None:
    n = A.nrows()
    invertible = A.det() != 0
    nu, R, basis = d["nu"], d["witness_residues"], d["basis"]
    if mode == "observability" and not invertible:
        if nu != 0 or d["threshold_included"]:
            problems.append("A is singular in observability mode: nu_d_threshold must be 0, not included")
        return
    T = _image_basis(A ** n)
    r = T.ncols()
    if r == 0:
        if nu != 1 or not d["threshold_included"]:
            problems.append("A is nilpotent: every nu_d works (nu_d_threshold 1, included)")
        return
    if d["threshold_included"]:
        problems.append("threshold_included is true but A is not nilpotent (nu_d = nu_d* admits a witness)")
    L = d["period"]
    if R is None or any(not 0 <= a < L for a in R) or len(set(R)) != len(R):
        problems.append(f"witness_residues must be distinct residues modulo L = {L}")
        return
    if nu != 1 - Fraction(len(R), L):
        problems.append(f"nu_d_threshold = {d['nu_d_threshold']} is not 1 - |R|/L = "
                        f"{1 - Fraction(len(R), L)}")
    if not basis or any(len(x) != n for x in basis):
        problems.append("witness_basis must hold at least one vector of length n")
        return
    rows = _residue_blocks(A, C, L, identity(n))          # rows[a]: C A^(a + L i), i < n
    blocks = [M * T for M in rows]
    X = flint.fmpq_mat(n, len(basis), [flint.fmpq(x[i].numerator, x[i].denominator)
                                       for i in range(n) for x in basis])
    if rank(X) != len(basis):
        problems.append("witness_basis vectors are not independent (or one is zero)")
    for j, x in enumerate(basis):
        v = _vec(x, n)
        if mode == "reconstructability" and _zero((A ** n) * v):
            problems.append(f"witness_basis[{j}] has A^n x = 0 (not in the invertible part)")
        for a in R:
            checkpoint()
            if not _zero(rows[a] * v):
                problems.append(f"witness_basis[{j}] is not in V_R: C A^(a + L i) x != 0 for a = {a}")
                break
    M = vstack([blocks[a] for a in R], cols=r) if R else flint.fmpq_mat(0, r)
    dim_V = r - (rank(M) if M.nrows() else 0)
    if dim_V != len(basis):
        problems.append(f"witness_basis has {len(basis)} vectors but dim V_R = {dim_V} (not a basis of V_R)")
    try:
        larger = _larger_residue_set(blocks, r, L, len(R))
    except BudgetExhausted as exc:
        _not_checked(exc, problems, f"maximality of R (L = {L})",
                     f"n, outputs, period, unobservable_dim_AL, the paper's bounds, and a basis of V_R "
                     f"for |R| = {len(R)} (so nu_d* <= {format_rational(nu)})")
        return
    if larger is not None:
        problems.append(f"R = {list(larger)} is larger than witness_residues and has V_R != {{0}}")
    notes.append(f"maximality of R: every residue set with more than {len(R)} elements refuted "
                 f"(search over the subspaces V_R, L = {L})")


def _not_checked(exc: BudgetExhausted, problems: list, what: str, checked: str) -> None:
    """The time ran out inside a check: exit 3 naming what was and was not checked.

    A problem already found stays a rejection (exit 1): a forgery is a forgery whatever
    was left unchecked.
    """
    if problems:
        problems.append(f"{what} not checked: {exc}")
        return
    raise BudgetExhausted(f"{exc}: {what} not checked; checked: {checked}", exc.stats) from None


def _residue_blocks(A, C, L: int, T) -> list:
    """``blocks[a]`` = rows ``C A^{a + L i} T`` (``i < n``): ``V_R`` (inside ``Im T``) is the common
    kernel of ``blocks[a]``, ``a ∈ R`` (Cayley-Hamilton: ``n`` powers of ``A^L`` suffice)."""
    n = A.nrows()
    AL, Q = A ** L, []
    row = C
    for _ in range(n):
        Q.append(row)
        row = row * AL
    out, P = [], T
    for a in range(L):
        checkpoint()
        out.append(vstack([q * P for q in Q], cols=T.ncols()))
        P = A * P
    return out


def _key(K) -> tuple:
    return tuple(K.transpose().rref()[0].entries())


def _residue_layers(blocks, r: int, L: int, *, keep=None, first: int | None = None) -> dict:
    """Every nonzero ``V_R`` (``R ⊆ Z_L``), by layers over ``a = 0 .. L-1``: ``key -> (basis, R)``.

    A layer holds, for each distinct subspace ``V_{R ∩ [0, a)}``, one largest such ``R``
    (what can still be added depends on the subspace only).  ``first`` forces ``first ∈ R``;
    ``keep(R, a)`` drops the states that cannot matter any more.  Shares nothing with the
    decision's enumeration of closed sets.
    """
    full = identity(r)
    layer = {_key(full): (full, ())}
    for a in range(L):
        nxt: dict = {}

        def put(K, R):
            k = _key(K)
            if k not in nxt or len(nxt[k][1]) < len(R):
                nxt[k] = (K, R)

        for K, R in layer.values():
            checkpoint()
            if first != a:
                put(K, R)
            Z = blocks[a] * K
            K2 = K if _zero(Z) else K * nullspace(Z)
            if K2.ncols():
                put(K2, R + (a,))
        if keep is not None:
            nxt = {k: v for k, v in nxt.items() if keep(v[1], a)}
        layer = nxt
    return layer


def _larger_residue_set(blocks, r: int, L: int, m: int) -> tuple | None:
    """A residue set with more than ``m`` elements and ``V_R ≠ {0}``, or None.

    ``V_{R+c} = A^{-c} V_R`` on the invertible part, so such a set may be taken with ``0 ∈ R``;
    a state that cannot reach ``m + 1`` elements any more is dropped.
    """
    layer = _residue_layers(blocks, r, L, first=0, keep=lambda R, a: len(R) + (L - 1 - a) > m)
    best = max((R for _, R in layer.values()), key=len, default=None)
    return best if best is not None and len(best) > m else None


def _maximal_residue_sets(blocks, r: int, L: int) -> list:
    """The maximal ``R ⊆ Z_L`` (by inclusion) with ``V_R ≠ {0}`` (the empty set if no other)."""
    closed = set()
    for K, _ in _residue_layers(blocks, r, L).values():
        checkpoint()
        closed.add(frozenset(a for a in range(L) if _zero(blocks[a] * K)))
    return [R for R in closed if not any(R < S for S in closed)]


def _points(R, L):
    """The Pareto points ``(|P|/L, runs(P)/L)`` of the cyclic loss sets ``P ⊇ Z_L ∖ R``.

    A run is a ``j ∈ P`` with ``j - 1 ∉ P`` (mod ``L``).  Dynamic programming over the cycle
    (state: the first and the last bit, then the pairs (losses, runs) reached), so ``O(L^3)``
    instead of ``2^|R|`` sets; only points no other point beats in both coordinates are kept
    (a dominated point never gives a smaller ``ν_d*``).
    """
    free = set(R)
    states: dict = {}
    for lost in ((True, False) if 0 in free else (True,)):
        states.setdefault((lost, lost), set()).add((int(lost), 0))
    for j in range(1, L):
        checkpoint()
        nxt: dict = {}
        for (first, last), pairs in states.items():
            for lost in ((True, False) if j in free else (True,)):
                add = int(lost and not last)
                bucket = nxt.setdefault((first, lost), set())
                bucket.update((d + lost, k + add) for d, k in pairs)
        states = nxt
    best: dict = {}
    for (first, last), pairs in states.items():
        for d, k in pairs:
            k += int(first and not last) if L > 1 else 0
            if k not in best or d < best[k]:
                best[k] = d
    out, low = set(), None
    for k in sorted(best):
        if low is None or best[k] < low:
            low = best[k]
            out.add((Fraction(best[k], L), Fraction(k, L)))
    return out


def _nu_d_star(masks_points, f: Fraction) -> Fraction:
    """``min d`` over convex combinations of two points of one ``P_R`` with frequency ``<= f``."""
    best = Fraction(1)
    for pts in masks_points:
        for p in pts:
            for q in pts:
                lo, hi = Fraction(0), Fraction(1)        # lambda p + (1 - lambda) q, f-coordinate <= f
                slope, rest = p[1] - q[1], f - q[1]
                if slope > 0:
                    hi = min(hi, rest / slope)
                elif slope < 0:
                    lo = max(lo, rest / slope)
                elif rest < 0:
                    continue
                if lo <= hi:
                    best = min(best, q[0] + lo * (p[0] - q[0]), q[0] + hi * (p[0] - q[0]))
    return best


def _region_problems(d: dict, A, C, mode, problems: list, notes: list) -> None:
    """The region claim: its vertices and the midpoints of its curved edges, recomputed."""
    region, freq = d["region"], d["frequency"]
    if region is None:
        if freq is not None or d["region_all_pairs"] is not None or d["nu_d_threshold_at_nu_f"] is not None:
            problems.append("region null but frequency, region_all_pairs or nu_d_threshold_at_nu_f set")
        return
    if freq is None or not isinstance(d["region_all_pairs"], bool):
        raise DocumentError("a region needs frequency [Pi_f, nu_f], region (list), region_all_pairs")
    Pi_f, nu_f = _bound("frequency", freq)
    verts = [(parse_rational(v[0], "region"), parse_rational(v[1], "region")) for v in region]
    n = A.nrows()
    from verify.observability.primitives import unobservable_subspace

    invertible = A.det() != 0
    T = _image_basis(A ** n)

    def no_curve(all_pairs: bool, why: str) -> None:
        at = parse_rational(d["nu_d_threshold_at_nu_f"], "nu_d_threshold_at_nu_f")
        if verts or d["region_all_pairs"] != all_pairs or at != (1 if all_pairs else 0):
            problems.append(f"{why}: expected region [], region_all_pairs {str(all_pairs).lower()}, "
                            f"nu_d_threshold_at_nu_f {1 if all_pairs else 0}")

    if mode == "observability" and not invertible:
        return no_curve(False, "A is singular: no (nu_d, nu_f) works")
    if T.ncols() == 0:
        return no_curve(True, "A is nilpotent: every pair (nu_d, nu_f) works")
    if not invertible:                   # reconstructability: the invertible part Im A^n
        G = T.transpose() * T
        A = G.inv() * T.transpose() * A * T
        C = C * T
        n = A.nrows()
    if not unobservable_subspace(A, C).is_zero():
        return no_curve(False, "(C, A) is not observable (on the invertible part): no pair works")
    if d["region_all_pairs"]:
        problems.append("region_all_pairs is true but A is not nilpotent (nu_d = 1 admits losing everything)")
    L = d["period"]
    try:
        blocks = _residue_blocks(A, C, L, identity(n))
        masks = [_points(R, L) for R in _maximal_residue_sets(blocks, n, L)]
    except BudgetExhausted as exc:
        _not_checked(exc, problems, f"the region (L = {L})", "every fact of the threshold")
        return
    curve = [v for v in verts if v[0] != 0]
    if len(verts) < 4 or verts[0] != (0, 0) or verts[-1] != (0, Fraction(1, 2)) or not curve \
            or curve[0][1] != 0 or curve[-1][1] != Fraction(1, 2):
        problems.append("region must run (0, 0), the curve from nu_f = 0 to nu_f = 1/2, (0, 1/2)")
        return
    checks = list(curve) + [((a[0] + b[0]) / 2, (a[1] + b[1]) / 2) for a, b in zip(curve, curve[1:])]
    for dd, ff in checks:
        checkpoint()
        star = _nu_d_star(masks, ff)
        if star != dd:
            problems.append(f"region: nu_d*({ff}) = {star}, the polygon says {dd}")
            return
    at = _nu_d_star(masks, nu_f)
    if d["nu_d_threshold_at_nu_f"] != str(at) and parse_rational(d["nu_d_threshold_at_nu_f"], "at") != at:
        problems.append(f"nu_d_threshold_at_nu_f = {d['nu_d_threshold_at_nu_f']}, recomputed {at}")
    notes.append("region: vertices and midpoints of the curved edges recomputed (pairs of periodic patterns)")


def _certificate_problems(d: dict, A, C, mode, problems: list) -> None:
    n = A.nrows()
    cert = d["certificate"]
    prefix, cycle, x = cert["prefix"], cert["cycle"], d["x0"]
    if len(x) != n:
        problems.append(f"certificate x0 has {len(x)} entries, expected {n}")
        return
    v = _vec(x, n)
    if _zero(v):
        problems.append("certificate x0 is zero")
    if mode == "reconstructability" and _zero((A ** n) * v):
        problems.append("certificate x0 has A^n x0 = 0: the state is determined by time n")
    P = identity(n)
    for j, ch in enumerate(prefix):
        checkpoint()
        if ch == "1" and not _zero(C * P * v):
            problems.append(f"C A^{j} x0 != 0 at the received prefix time {j}")
            return
        P = P * A
    Ac = A ** len(cycle)
    for o, ch in enumerate(cycle):
        checkpoint()
        if ch == "1":
            w = P * v
            for i in range(n):
                if not _zero(C * w):
                    problems.append(f"a received output of x0 is nonzero (cycle offset {o}, period {i})")
                    return
                w = Ac * w
        P = P * A
    Pi, nu, freq = d["Pi"], d["nu_d"], d["freq"]
    if not _admissible_prefix(prefix + cycle + cycle, Pi, nu, freq):
        problems.append("the certificate pattern violates a bound within prefix + two cycles")
    if cycle.count("0") > nu * len(cycle):
        problems.append("one cycle loses more than nu_d |cycle| packets: the bound fails for large k")
    c = len(cycle)
    if freq is not None and sum(1 for j in range(c) if cycle[j] == "0" and cycle[j - 1] == "1") > freq[1] * c:
        problems.append("one cycle starts more than nu_f |cycle| DoS intervals: the bound fails for large k")


def _observable_problems(d: dict, A, C, mode, problems: list) -> None:
    T, w = d["worst_case_time"], d["worst_case_pattern"]
    Pi, nu, freq = d["Pi"], d["nu_d"], d["freq"]
    if len(w) != T:
        problems.append(f"worst_case_pattern has length {len(w)}, not worst_case_time = {T}")
        return
    if not _admissible_prefix(w, Pi, nu, freq):
        problems.append("worst_case_pattern is not admissible")
    if T > 0 and not _unresolved(A, C, w[:T - 1], mode):
        problems.append(f"worst_case_pattern is already resolved after {T - 1} steps")
    found = (_unresolved_prefix(A, C, mode, Pi, nu, T) if freq is None
             else _unresolved_prefix_layers(A, C, mode, Pi, nu, freq, T))
    if found is not None:
        problems.append(f"the admissible prefix {found} of length {T} is still unresolved")


def _unresolved_prefix(A, C, mode, Pi, nu, T) -> str | None:
    """An admissible unresolved prefix of length ``T``, by enumerating closed received sets.

    Such a prefix exists iff some *closed* ``S ⊆ [0, T)`` (``S = {t < T : C A^t K(S) = 0}``)
    has ``K(S) ≠ {0}`` (``A^T K(S) ≠ {0}`` in reconstructability mode) and ``1_S``
    admissible: from an unresolved prefix with received set ``S_0`` and a hidden ``x``, the
    closure of ``S_0`` in ``K(S_0)`` still hides ``x`` and only adds receptions (admissibility
    under a duration bound is kept).  The closed sets are listed once each by
    prefix-preserving closure extension (Uno et al.).
    """
    n = A.nrows()
    rows, P = [], identity(n)
    for _ in range(T):
        rows.append(C * P)
        P = P * A
    AT = A ** T

    def alive(K):
        return K.ncols() > 0 and (mode == "observability" or not _zero(AT * K))

    def closure(K):
        return tuple(t for t in range(T) if _zero(rows[t] * K))

    K0 = identity(n)
    stack = [(closure(K0), K0, -1)]
    while stack:
        checkpoint()
        S, K, core = stack.pop()
        if not alive(K):
            continue
        word = "".join("1" if t in S else "0" for t in range(T))
        if _admissible_prefix(word, Pi, nu):
            return word
        members = set(S)
        for a in range(core + 1, T):
            if a in members:
                continue
            K2 = K * nullspace(rows[a] * K)
            if not alive(K2):
                continue
            S2 = closure(K2)
            if any(b < a and b not in members for b in S2):
                continue
            stack.append((S2, K2, a))
    return None


def _unresolved_prefix_layers(A, C, mode, Pi, nu, freq, T) -> str | None:
    """With a frequency bound (adding receptions may break it, so closed sets do not apply):
    the layers of (kernel of the received rows at absolute times, losses, starts, last bit),
    equal states merged, no dominance; an admissible unresolved prefix of length ``T`` or None."""
    n = A.nrows()
    AT = A ** T
    P = identity(n)
    layer = {(tuple(identity(n).entries()), 0, 0, 1): (identity(n), "")}
    for k in range(T):
        row = C * P
        P = P * A
        nxt = {}
        for (key, lost, starts, last), (K, word) in layer.items():
            checkpoint()
            for bit in (0, 1):
                lost2, starts2 = lost + (1 - bit), starts + (bit == 0 and last == 1)
                if lost2 > Pi + nu * (k + 1) or starts2 > freq[0] + freq[1] * (k + 1):
                    continue
                K2 = K * nullspace(row * K) if bit and K.ncols() else K
                if K2.ncols() == 0:
                    continue
                key2 = (tuple(K2.transpose().rref()[0].entries()), lost2, starts2, bit)
                nxt.setdefault(key2, (K2, word + str(bit)))
        layer = nxt
    for K, word in layer.values():
        if mode == "observability" or not _zero(AT * K):
            return word
    return None


def _unobservable_dim_AL(A, C, mode: str, L: int) -> int:
    """``dim N_L``, the unobservable subspace of ``(C, A^L)``: of ``A`` itself when it is
    invertible or in observability mode, of its invertible part ``Im A^n`` otherwise (0 when
    ``A`` is nilpotent)."""
    from verify.observability.primitives import unobservable_subspace

    if A.det() != 0 or mode == "observability":
        return unobservable_subspace(A ** L, C).dim
    T = _image_basis(A ** A.nrows())
    if T.ncols() == 0:
        return 0
    Ap = (T.transpose() * T).inv() * T.transpose() * A * T
    return unobservable_subspace(Ap ** L, C * T).dim


def _observability_index(A, C) -> int | None:
    """The least ``k`` with ``[C; CA; ...; CA^{k-1}]`` of rank ``n``, None if none (by definition)."""
    n, rows, P = A.nrows(), [], identity(A.nrows())
    for k in range(1, n + 1):
        checkpoint()
        rows.append(C * P)
        P = P * A
        if rank(vstack(rows, cols=n)) == n:
            return k
    return None


def _paper_problems(paper: Any, A, C) -> list[str]:
    """The paper's bounds of the document: ``eta`` (the observability index, ``eq:O_def``),
    ``thm:DoS_duration``'s ``1/eta`` and ``thm:DoS_frequency_duration``'s ``1 - (eta - 1) nu_f``."""
    eta = _observability_index(A, C)
    expected = {"eta": eta, "thm_DoS_duration": None if eta is None else Fraction(1, eta),
                "thm_DoS_frequency_duration": None if eta is None else f"nu_d < 1 - {eta - 1} nu_f"}
    got = dict(paper)
    if got.get("thm_DoS_duration") is not None:
        got["thm_DoS_duration"] = parse_rational(got["thm_DoS_duration"], "paper.thm_DoS_duration")
    out = []
    for key, value in expected.items():
        if got.get(key) != value or (key == "eta" and isinstance(got.get(key), bool)):
            shown = "null" if value is None else str(value)
            out.append(f"paper.{key} = {paper.get(key)!r}, recomputed {shown} (eta is the observability "
                       "index of (C, A))")
    return out


def check_duration_document(doc: Any, notes: list | None = None) -> list[str]:
    """Problems with a duration or threshold document (empty list: every claim checks).

    Raises
    ------
    DocumentError, ParseError, DimensionError
        Not such a document (exit 2 in ``dosbench certify``).
    """
    if not isinstance(doc, dict):
        raise DocumentError("expected a JSON object")
    d = _validate(doc)
    A, C, mode = d["A"], d["C"], d["mode"]
    problems: list[str] = []
    notes = [] if notes is None else notes
    notes.append("system, states, seconds and reason are informational (not checked)")
    n = A.nrows()
    if d["n"] != n:
        problems.append(f"n = {d['n']} but A is {n}x{n}")
    if d["outputs"] != C.nrows():
        problems.append(f"outputs = {d['outputs']} but C has {C.nrows()} rows")
    if d["modes_coincide"] != (A.det() != 0):
        problems.append("modes_coincide does not match the invertibility of A")
    checkpoint({"stage": "certify: period"})
    if d["period"] != eigenvalue_ratio_period(A):
        problems.append(f"period = {d['period']} but the eigenvalue-ratio period of A is "
                        f"{eigenvalue_ratio_period(A)}")
        return problems
    dim = _unobservable_dim_AL(A, C, mode, d["period"])
    if d["unobservable_dim_AL"] != dim:
        problems.append(f"unobservable_dim_AL = {d['unobservable_dim_AL']} but dim N_L = {dim}")
    problems.extend(_paper_problems(d["paper"], A, C))
    try:
        _threshold_problems(d, A, C, mode, problems, notes)
        if d.get("kind") == "nu_d_threshold":
            _region_problems(d, A, C, mode, problems, notes)
        if d.get("kind") == "duration":
            if d["verdict"] == "not_observable":
                _certificate_problems(d, A, C, mode, problems)
            else:
                _observable_problems(d, A, C, mode, problems)
    except BudgetExhausted as exc:          # a problem found before the limit is still a rejection
        if not problems:
            raise
        problems.append(f"the remaining checks were not made: {exc}")
    return problems


def threshold_at(A: Any, C: Any, mode: str) -> tuple[Fraction, bool]:
    """``(ν_d*, included)`` of one plant, recomputed here: 0 for a singular ``A`` in observability
    mode, ``(1, True)`` for a nilpotent one, else ``1 - m/L`` with ``m`` the largest ``|R|``,
    ``0 ∈ R``, with ``V_R ≠ {0}`` on ``Im A^n`` (every residue layer, :func:`_residue_layers`).

    >>> threshold_at([[0, 1], [1, 0]], [[1, 0]], "observability")
    (Fraction(1, 2), False)
    >>> threshold_at([[0, 1], [0, 0]], [[1, 0]], "reconstructability")
    (Fraction(1, 1), True)
    """
    A = exact_matrix(A, name="A", square=True)
    C = exact_matrix(C, name="C", cols=A.nrows())
    n = A.nrows()
    if mode == "observability" and A.det() == 0:
        return Fraction(0), False
    T = _image_basis(A ** n)
    r = T.ncols()
    if r == 0:
        return Fraction(1), True
    L = eigenvalue_ratio_period(A)
    blocks = [M * T for M in _residue_blocks(A, C, L, identity(n))]
    layer = _residue_layers(blocks, r, L, first=0)
    m = max((len(R) for _, R in layer.values()), default=0)
    return 1 - Fraction(m, L), False
