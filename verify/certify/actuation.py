"""Independent checks of the actuation-channel documents of ``dosbench decide --mode MODE``.

Checks the verdicts of :mod:`verify.actuation.decide` importing nothing of it, of the
decision searches or of the worst-time explorations: the problem statement, exact linear
algebra, the exact Schur-Cohn test :func:`verify.exact.schur.is_schur_matrix`, and the
sensor-channel checkers of :mod:`verify.certify.certificate` applied to the dual pair.

Certificates (:func:`check_actuation_certificate`), for ``σ = prefix · cycle^ω``:

* ``functional`` (reachability, controllability): ``w ≠ 0``, ``w^T P = w^T`` and
  ``w^T D^t P B = 0`` at every received ``t``, where ``P`` is the projector on ``Im A^n``
  along ``ker A^n`` and ``D`` the Drazin inverse of ``A`` (both computed here from the
  Fitting basis).  Then ``f_k = w^T D^{k-1}`` is nonzero, vanishes on ``S_σ(k)`` and not on
  ``Im A^k``: neither reachable nor controllable at any ``k``.  The received times are checked
  by :func:`verify.certify.certificate.check_certificate` on ``(D^T, (P B)^T)`` (prefix times,
  and ``n`` repetitions of each received offset of the cycle, by Cayley-Hamilton).
* ``window`` (reachability, singular ``A``): for ``k <= |prefix| + |cycle| + n`` (after that the
  windows repeat) the projections ``A^j P_N B`` (``P_N = I - P``) of the last ``n`` received
  steps do not span ``ker A^n``: ``S_σ(k)`` never projects onto it.
* ``unstable_cycle`` (detectability, stabilizability; empty prefix): the pattern is periodic
  from time 0, so over one cycle the plant is the time-invariant lifted pair ``F = A^c`` with
  ``H = [C A^o]`` (received offsets ``o``) or ``G = [A^{c-1-o} B]``; the hidden subspace
  ``ker [H; H F; ...]`` with ``F`` on it not Schur stable is a non-decaying hidden trajectory,
  the left uncontrollable subspace ``ker [G^T; G^T F^T; ...]`` with ``F^T`` on it not Schur
  stable is a mode no input reaches (PBH).

Positive claims (:func:`actuation_holds`) are re-decided by other methods: the dual
observability of the invertible part by the exhaustive residue-layer enumeration
(:func:`verify.certify.certificate.hidden_state`), the nilpotent windows by the forward sets
of attacker states (empty at some time, or a repeated set: an infinite safe pattern by
König's lemma), detectability and stabilizability by the lifted test of every admissible
``L``-periodic pattern (every ``R ∋ 0`` with cyclic gaps ``<= ϖ + 1``; at most
:data:`MAX_CHECKED_PERIOD`).  Why these suffice: :doc:`/explanation/actuation`.

Documents of kind ``actuation_duration`` (detectability, stabilizability under the duration
bound), ``actuation_automaton`` and ``stabilizability_automaton`` (under a DoS automaton): the
``check_*_document`` functions below (their sections say what they check).

Layer: ``verify.certify``.

Examples
--------
>>> from verify.certify.actuation import check_actuation_certificate
>>> P4 = [[0, 0, 0, 1], [1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]]; e1 = [[1], [0], [0], [0]]
>>> cert = {"kind": "functional", "prefix": "", "cycle": "10", "w": ["0", "1", "0", "1"]}
>>> check_actuation_certificate(P4, e1, 1, "reachability", cert)
[]
>>> check_actuation_certificate(P4, e1, 1, "reachability", {**cert, "w": ["1", "0", "0", "0"]})
['w: received output at time 0 (cycle offset 0) is (P B)^T (D^T)^0 w = [1], not zero']

References
----------
``assump:consecutiveDOS``; Jungers, Kundu, Heemels (2018).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint

from verify.certify.certificate import _longest_zero_run, check_certificate, hidden_state
from verify.exact.matrices import exact_matrix, hstack, identity, nullspace, vstack
from verify.exact.numbers import format_rational, parse_rational
from verify.exact.periods import eigenvalue_ratio_period
from verify.exact.schur import is_schur_matrix
from verify.observability.primitives import ACTUATION_MODES
from verify.runtime.budget import checkpoint
from verify.runtime.errors import BudgetExhausted, DocumentError, InputError

__all__ = [
    "MAX_CHECKED_PERIOD",
    "check_actuation_certificate",
    "actuation_holds",
    "check_actuation_document",
    "first_reaching_time",
    "check_worst_time_document",
    "check_dual_document",
    "check_threshold_document",
    "MAX_CHECKED_STATES",
    "check_actuation_duration_document",
    "pattern_unstable",
    "duration_cycle_problems",
    "frequency_cycle_problems",
    "lasso_unstable",
    "check_actuation_automaton_document",
    "lasso_never_stabilized",
    "check_stabilizability_automaton_document",
]

#: States (subspace, run) of one time layer the upper-bound check of a worst time may hold.
MAX_CHECKED_STATES = 20_000

#: Detectability / stabilizability claims that hold are re-checked over every admissible
#: ``L``-periodic pattern when ``L`` is at most this (else the claim is noted unchecked).
MAX_CHECKED_PERIOD = 12

_WORDS = {
    "reachability": ("reachable", "not_reachable"),
    "controllability": ("controllable", "not_controllable"),
    "detectability": ("detectable", "not_detectable"),
    "stabilizability": ("stabilizable", "not_stabilizable"),
}


# -- the Fitting data, computed here ----------------------------------------------

def _columns(M: flint.fmpq_mat) -> flint.fmpq_mat:
    """Independent columns spanning the column space of ``M``."""
    n = M.nrows()
    if M.ncols() == 0 or M.rank() == 0:
        return flint.fmpq_mat(n, 0)
    R, r = M.transpose().rref()
    return flint.fmpq_mat(r, n, R.entries()[: r * n]).transpose()


class _Split:
    """``T = [ker A^n | Im A^n]``, ``P`` (onto ``Im A^n``), the Drazin inverse ``D``, ``A_I``."""

    def __init__(self, A: flint.fmpq_mat):
        n = A.nrows()
        An = A ** n
        K, I = nullspace(An), _columns(An)
        self.m, self.r = K.ncols(), I.ncols()
        T = hstack([K, I])
        Tinv = T.inv()
        self.T, self.Tinv = T, Tinv
        X = Tinv * A * T
        m, r = self.m, self.r
        self.A_I = flint.fmpq_mat(r, r, [X[m + i, m + j] for i in range(r) for j in range(r)])
        self.A_N = flint.fmpq_mat(m, m, [X[i, j] for i in range(m) for j in range(m)])
        E = flint.fmpq_mat(n, n)
        for i in range(m, n):
            E[i, i] = 1
        self.P = T * E * Tinv
        Dblock = flint.fmpq_mat(n, n)
        if r:
            inv = self.A_I.inv()
            for i in range(r):
                for j in range(r):
                    Dblock[m + i, m + j] = inv[i, j]
        self.D = T * Dblock * Tinv

    def coords(self, B: flint.fmpq_mat) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
        X = self.Tinv * B
        m, r, k = self.m, self.r, B.ncols()
        return (flint.fmpq_mat(m, k, [X[i, j] for i in range(m) for j in range(k)]),
                flint.fmpq_mat(r, k, [X[m + i, j] for i in range(r) for j in range(k)]))

    def nilpotency_index(self) -> int:
        nu, P = 0, identity(self.m)
        while self.m and any(e != 0 for e in P.entries()):
            P, nu = P * self.A_N, nu + 1
        return nu


def _matrices(A: Any, M: Any, mode: str) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    A = exact_matrix(A, name="A", square=True)
    if mode == "detectability":
        return A, exact_matrix(M, name="C", cols=A.nrows())
    return A, exact_matrix(M, name="B", rows=A.nrows())


def _sigma(prefix: str, cycle: str, k: int) -> int:
    return int(prefix[k]) if k < len(prefix) else int(cycle[(k - len(prefix)) % len(cycle)])


def _pattern_problems(prefix: Any, cycle: Any, varpi: int, cyclic_only: bool = False) -> list[str]:
    if not isinstance(prefix, str) or not isinstance(cycle, str):
        return [f"prefix and cycle must be strings over {{0, 1}}, got {prefix!r} and {cycle!r}"]
    for name, s in (("prefix", prefix), ("cycle", cycle)):
        bad = [ch for ch in s if ch not in "01"]
        if bad:
            return [f"{name} must be a string over {{0, 1}}, found {bad[0]!r}"]
    if not cycle:
        return ["cycle is empty (sigma = prefix . cycle^omega needs a non-empty cycle)"]
    if "1" not in cycle:
        return ["cycle has no received step: sigma ends in infinitely many consecutive losses"]
    if cyclic_only and prefix:
        return ["an unstable_cycle certificate is periodic from time 0 (its prefix must be empty)"]
    run, start = _longest_zero_run(prefix + cycle + cycle)
    if run > varpi:
        return [f"sigma is not admissible: a run of {run} consecutive losses (at most varpi = "
                f"{varpi} allowed) starting at time {start}"]
    return []


# -- the lifted test of one periodic pattern -----------------------------------------

def _lifted_unstable(A: flint.fmpq_mat, M: flint.fmpq_mat, cycle: str, mode: str) -> bool:
    """The pattern ``cycle^ω`` (from time 0) defeats detectability / stabilizability."""
    n, c = A.nrows(), len(cycle)
    F = A ** c
    if mode == "detectability":
        H = vstack([M * A ** o for o in range(c) if cycle[o] == "1"], cols=n)
        G = F
    else:
        H = hstack([A ** (c - 1 - o) * M for o in range(c) if cycle[o] == "1"]).transpose()
        G = F.transpose()
    blocks, cur = [], H
    for _ in range(n):
        checkpoint({"stage": "certify actuation: lifted pair"})
        blocks.append(cur)
        cur = cur * G
    V = nullspace(vstack(blocks, cols=n))
    if V.ncols() == 0:
        return False
    Vt = V.transpose()
    restricted = (Vt * V).inv() * Vt * G * V
    if V * restricted != G * V:  # pragma: no cover (the kernel is G-invariant)
        raise AssertionError("lifted hidden subspace is not invariant")
    return not is_schur_matrix(restricted)


class _LiftedResidues:
    """:func:`_lifted_unstable` for many patterns of one length ``L``, sharing the work.

    Every pattern of length ``L`` has the same ``G = A^L`` (or its transpose), and the rows of
    its ``H`` are the rows ``P_o`` of the received residues ``o``; the hidden subspace
    ``ker [H; HG; ...; HG^{n-1}]`` is the intersection over those ``o`` of
    ``ker [P_o; P_o G; ...; P_o G^{n-1}]``.  So the reduced row basis of each residue's
    block is computed once, the patterns' row spaces grow one residue at a time along the
    shared prefixes of the enumeration (at most ``n`` rows, never the whole stack), a full
    row space (no hidden state) answers at once, and the Schur test on the restricted map is
    kept per row space (it depends only on the subspace).  The answers are those of
    :func:`_lifted_unstable` pattern by pattern.
    """

    def __init__(self, A: flint.fmpq_mat, M: flint.fmpq_mat, L: int, mode: str):
        self.n, self.L = A.nrows(), L
        F = A ** L
        if mode == "detectability":
            self.G, rows, P = F, [], M
            for _ in range(L):
                rows.append(P)
                P = P * A
        else:
            self.G, rows, P = F.transpose(), [None] * L, M
            for o in range(L - 1, -1, -1):      # P_o = (A^{L-1-o} M)^T
                rows[o] = P.transpose()
                P = A * P
        self._residue = [None] * L
        self._rows_of = rows
        self._spaces: dict = {(): flint.fmpq_mat(0, self.n)}
        self._verdicts: dict = {}

    def _basis(self, M: flint.fmpq_mat) -> flint.fmpq_mat:
        R, r = M.rref()
        return flint.fmpq_mat(r, self.n, R.entries()[: r * self.n])

    def _residue_basis(self, o: int) -> flint.fmpq_mat:
        if self._residue[o] is None:
            blocks, cur = [], self._rows_of[o]
            for _ in range(self.n):
                checkpoint({"stage": "certify actuation: lifted pair"})
                blocks.append(cur)
                cur = cur * self.G
            self._residue[o] = self._basis(vstack(blocks, cols=self.n))
        return self._residue[o]

    def _space(self, received: tuple) -> flint.fmpq_mat:
        if received not in self._spaces:
            head = self._space(received[:-1])
            if head.nrows() == self.n:
                self._spaces[received] = head
            else:
                both = vstack([head, self._residue_basis(received[-1])], cols=self.n)
                self._spaces[received] = self._basis(both)
        return self._spaces[received]

    def unstable(self, pattern: str) -> bool:
        """``pattern^ω`` (length ``L``, from time 0) defeats the mode."""
        S = self._space(tuple(o for o in range(self.L) if pattern[o] == "1"))
        if S.nrows() == self.n:
            return False
        key = tuple(S.entries())
        if key not in self._verdicts:
            V, G = nullspace(S), self.G
            Vt = V.transpose()
            restricted = (Vt * V).inv() * Vt * G * V
            if V * restricted != G * V:  # pragma: no cover (the kernel is G-invariant)
                raise AssertionError("lifted hidden subspace is not invariant")
            self._verdicts[key] = not is_schur_matrix(restricted)
        return self._verdicts[key]


# -- certificates ---------------------------------------------------------------------

def check_actuation_certificate(A: Any, M: Any, varpi: int, mode: str, cert: Any) -> list[str]:
    """Problems with a certificate that ``mode`` fails under ``varpi`` (empty list = valid).

    ``M`` is ``B`` (reachability, controllability, stabilizability) or ``C`` (detectability);
    ``cert`` a dict ``{"kind", "prefix", "cycle", "w"}`` as in the document.

    Examples
    --------
    >>> check_actuation_certificate([[0, 1], [0, 0]], [[0], [1]], 1, "reachability",
    ...                             {"kind": "window", "prefix": "", "cycle": "01", "w": None})
    []
    >>> check_actuation_certificate([[0, 1], [0, 0]], [[0], [1]], 1, "reachability",
    ...                             {"kind": "window", "prefix": "", "cycle": "1", "w": None})
    ['at time 2 the last received steps fill ker A^n (rank 2): S_sigma(2) = Q^n there']
    """
    if mode not in ACTUATION_MODES:
        raise InputError(f"mode must be one of {', '.join(ACTUATION_MODES)}, got {mode!r}")
    A, M = _matrices(A, M, mode)
    if not isinstance(cert, dict):
        return [f"certificate must be an object, got {cert!r}"]
    kind, prefix, cycle, w = (cert.get(k) for k in ("kind", "prefix", "cycle", "w"))
    allowed = {"reachability": ("functional", "window"), "controllability": ("functional",),
               "detectability": ("unstable_cycle",), "stabilizability": ("unstable_cycle",)}[mode]
    if kind not in allowed:
        return [f"certificate kind {kind!r} cannot refute {mode} (expected {' or '.join(allowed)})"]
    problems = _pattern_problems(prefix, cycle, varpi, cyclic_only=kind == "unstable_cycle")
    if problems:
        return problems
    if kind == "unstable_cycle":
        if w is not None:
            return ["an unstable_cycle certificate has no vector w (null expected)"]
        if not _lifted_unstable(A, M, cycle, mode):
            what = ("every hidden trajectory of the lifted pair decays" if mode == "detectability"
                    else "the lifted pair is stabilizable (its uncontrollable modes are stable)")
            return [f"the pattern {cycle!r} repeated does not defeat {mode}: {what}"]
        return []
    split = _Split(A)
    if kind == "window":
        if w is not None:
            return ["a window certificate has no vector w (null expected)"]
        if split.m == 0:
            return ["A is invertible: ker A^n = {0} is always filled, a window certificate "
                    "cannot exist"]
        n = A.nrows()
        PN_B = (identity(n) - split.P) * M
        powers = [PN_B]
        for _ in range(n - 1):
            powers.append(A * powers[-1])
        for k in range(1, len(prefix) + len(cycle) + n + 1):
            checkpoint({"stage": "certify actuation: windows", "time": k})
            cols = [powers[j] for j in range(min(k, n)) if _sigma(prefix, cycle, k - 1 - j)]
            rank = hstack(cols).rank() if cols else 0
            if rank == split.m:
                return [f"at time {k} the last received steps fill ker A^n (rank {rank}): "
                        f"S_sigma({k}) = Q^n there"]
        return []
    if not isinstance(w, list):
        return [f"a functional certificate needs the vector w (a list of n numbers), got {w!r}"]
    values = [parse_rational(v, f"w[{i}]") for i, v in enumerate(w)]
    n = A.nrows()
    if len(values) != n:
        return [f"w has {len(values)} entries, the state has n = {n}"]
    wv = flint.fmpq_mat(n, 1, [flint.fmpq(v.numerator, v.denominator) for v in values])
    if all(e == 0 for e in wv.entries()):
        return ["w is zero (a certificate needs a nonzero functional)"]
    if split.P.transpose() * wv != wv:
        return ["w^T P != w^T: w does not vanish on ker A^n (the nilpotent part reaches every "
                "functional there)"]
    found = check_certificate(split.D.transpose(), (split.P * M).transpose(), varpi,
                              "observability", prefix, cycle, values)
    return [f"w: {m}".replace("C A^", "(P B)^T (D^T)^").replace("x0", "w") for m in found]


# -- positive claims ---------------------------------------------------------------------

def _forward_safe(split: _Split, B_N: flint.fmpq_mat, varpi: int) -> bool:
    """True when some admissible pattern never fills ``ker A^n`` (forward sets of states)."""
    m, nu = split.m, split.nilpotency_index()
    vecs, V = [], B_N
    for _ in range(nu):
        vecs.append(V)
        V = split.A_N * V
    cap = min(varpi, 2 * nu + 2)
    fills: dict = {}

    def filled(window) -> bool:
        if window not in fills:
            cols = [vecs[j] for j in range(nu) if window[j]]
            fills[window] = bool(cols) and hstack(cols).rank() == m
        return fills[window]

    current = frozenset({((0,) * nu, 0)})
    seen = set()
    while current:
        checkpoint({"stage": "certify actuation: forward sets", "states": len(current)})
        if current in seen:
            return True
        seen.add(current)
        nxt = set()
        for window, run in current:
            for bit in (0, 1):
                nrun = 0 if bit else run + 1
                if nrun > cap:
                    continue
                nw = (bit,) + window[:-1]
                if not filled(nw):
                    nxt.add((nw, nrun))
        current = frozenset(nxt)
    return False


def _residue_patterns(L: int, step: int):
    """Every ``R ∋ 0`` of ``Z_L`` with cyclic gaps ``<= step``, as a pattern of length ``L``."""
    def go(a: int, chosen: list[int]):
        if L - a <= step:
            bits = ["0"] * L
            for x in chosen:
                bits[x] = "1"
            yield "".join(bits)
        for b in range(a + 1, min(a + step, L - 1) + 1):
            yield from go(b, chosen + [b])
    yield from go(0, [0])


def actuation_holds(A: Any, M: Any, varpi: int, mode: str) -> bool | None:
    """Re-decide ``mode`` under ``varpi`` by the checker's own methods (None: not checkable here).

    Examples
    --------
    >>> actuation_holds([[0, 1], [0, 0]], [[0], [1]], 3, "controllability")
    True
    >>> actuation_holds([[0, 1], [-1, 0]], [[1, 0]], 1, "detectability")
    False
    """
    A, M = _matrices(A, M, mode)
    if mode in ("detectability", "stabilizability"):
        L = eigenvalue_ratio_period(A)
        if L > MAX_CHECKED_PERIOD:
            return None
        lifted = _LiftedResidues(A, M, L, mode)
        return not any(lifted.unstable(pattern) for pattern in _residue_patterns(L, varpi + 1))
    split = _Split(A)
    B_N, B_I = split.coords(M)
    if split.r:
        dual = split.A_I.inv().transpose()
        if hidden_state(dual, B_I.transpose(), varpi, "observability") is not None:
            return False
    if mode == "reachability" and split.m:
        return not _forward_safe(split, B_N, varpi)
    return True


# -- documents -------------------------------------------------------------------------

def check_actuation_document(doc: dict, *, check_max_varpi: bool = True,
                             notes: list[str] | None = None) -> list[str]:
    """Problems with a ``dosbench decide --mode MODE --json`` document of the actuation channel.

    The document is validated against the ``decide-actuation`` schema, then ``n``, ``inputs`` /
    ``outputs``, ``invertible`` and ``period`` are recomputed, the verdict is checked (the
    certificate, or :func:`actuation_holds`) and the ``max_varpi`` claim (holds at it, fails
    one above; ``"unbounded"``: holds under ``max(L - 1, 2n + 2)``).

    Examples
    --------
    >>> doc = {"kind": "actuation", "system": None, "n": 2, "inputs": 1, "mode": "reachability",
    ...        "varpi": 1, "verdict": "not_reachable", "period": 1, "max_varpi": 0,
    ...        "certificate": {"kind": "window", "prefix": "", "cycle": "01", "w": None},
    ...        "seconds": None, "A": [["0", "1"], ["0", "0"]], "B": [["0"], ["1"]],
    ...        "invertible": False, "reason": ""}
    >>> check_actuation_document(doc)
    []
    >>> check_actuation_document({**doc, "verdict": "reachable", "certificate": None})
    ['max_varpi = 0 contradicts verdict reachable at varpi = 1', 'verdict reachable under varpi = 1 is wrong: the property fails there']
    """
    from verify.schemas import validate

    notes = [] if notes is None else notes
    validate(doc, "decide-actuation")
    mode = doc["mode"]
    name = "C" if mode == "detectability" else "B"
    if name not in doc:
        raise DocumentError(f"decide-actuation document of mode {mode} lacks the matrix {name}")
    A, M = _matrices(doc["A"], doc[name], mode)
    problems: list[str] = []
    try:
        _check(doc, A, M, mode, problems, notes, check_max_varpi)
    except BudgetExhausted as exc:
        if not problems:
            raise
        notes.append(f"not all claims were checked: {exc}")
    return problems


def _check(doc, A, M, mode, problems, notes, check_max_varpi) -> None:
    n = A.nrows()
    if doc["n"] != n:
        problems.append(f"n = {doc['n']!r} but A is {n}x{n}")
    if mode == "detectability":
        if doc.get("outputs") != M.nrows():
            problems.append(f"outputs = {doc.get('outputs')!r} but C has {M.nrows()} rows")
    elif doc.get("inputs") != M.ncols():
        problems.append(f"inputs = {doc.get('inputs')!r} but B has {M.ncols()} columns")
    invertible = A.det() != 0
    if doc["invertible"] != invertible:
        problems.append(f"invertible = {doc['invertible']} but A is "
                        f"{'invertible' if invertible else 'singular'}")
    period = eigenvalue_ratio_period(A)
    if doc["period"] != period:
        problems.append(f"period = {doc['period']!r} but the eigenvalue-ratio period of A is {period}")
    holds_word, fails_word = _WORDS[mode]
    verdict, claimed = doc["verdict"], doc["max_varpi"]
    if verdict not in (holds_word, fails_word):
        problems.append(f"verdict {verdict!r} is not a verdict of mode {mode} "
                        f"({holds_word} or {fails_word})")
        return
    top = max(period - 1, 2 * n + 2, 1)
    varpi = top if doc["varpi"] is None else doc["varpi"]
    if doc["varpi"] is not None:
        if verdict == holds_word and claimed != "unbounded" and claimed < varpi:
            problems.append(f"max_varpi = {claimed} contradicts verdict {verdict} at varpi = {varpi}")
        if verdict == fails_word and (claimed == "unbounded" or claimed >= varpi):
            problems.append(f"max_varpi = {claimed!r} contradicts verdict {verdict} at varpi = {varpi}")
    cache: dict = {}

    def holds(v: int) -> bool | None:
        if v not in cache:
            cache[v] = actuation_holds(A, M, v, mode)
        return cache[v]

    if verdict == fails_word:
        if doc["certificate"] is None:
            problems.append(f"verdict {fails_word} needs a certificate")
        else:
            found = check_actuation_certificate(A, M, varpi, mode, doc["certificate"])
            problems += [f"certificate: {m}" for m in found]
            if not found:
                cache[varpi] = False
    else:
        if doc["certificate"] is not None:
            problems.append(f"verdict {holds_word} carries a certificate (null expected)")
        h = holds(varpi)
        if h is None:
            notes.append(f"the verdict {holds_word} was not re-checked (period {period} > "
                         f"{MAX_CHECKED_PERIOD})")
        elif not h:
            problems.append(f"verdict {holds_word} under varpi = {varpi} is wrong: the property "
                            "fails there")
    if not check_max_varpi:
        notes.append("max_varpi claim not checked (--no-max-varpi)")
        return
    checks = [(top, True)] if claimed == "unbounded" else \
        ([(claimed, True)] if claimed >= 0 else []) + [(claimed + 1, False)]
    for v, expected in checks:
        h = holds(v)
        if h is None:
            notes.append(f"max_varpi claim at varpi = {v} not checked (period {period})")
        elif h != expected:
            problems.append(f"max_varpi = {claimed!r} is wrong: the property "
                            f"{'fails' if expected else 'holds'} under varpi = {v}")


# -- worst-time documents ------------------------------------------------------------------

def _reached(S: flint.fmpq_mat, target: flint.fmpq_mat, n: int, mode: str) -> bool:
    rank = S.rank() if S.ncols() else 0
    if mode == "reachability":
        return rank == n
    if target.rank() == 0:
        return True
    return hstack([S, target]).rank() == rank if S.ncols() else False


def first_reaching_time(A: Any, B: Any, pattern: str, mode: str) -> int | None:
    """First ``k <= len(pattern)`` with ``S_σ(k) = Q^n`` (or ``Im A^k ⊆ S_σ(k)``), else None.

    >>> first_reaching_time([[0, 1], [0, 0]], [[0], [1]], "0101", "controllability")
    2
    >>> first_reaching_time([[0, 1], [0, 0]], [[0], [1]], "0101", "reachability") is None
    True
    """
    A, B = _matrices(A, B, mode)
    n = A.nrows()
    S = flint.fmpq_mat(n, 0)
    for k, bit in enumerate(pattern):
        S = _columns(hstack([A * S, B]) if bit == "1" else A * S)
        if _reached(S, A ** min(k + 1, n), n, mode):
            return k + 1
    return None


def _every_prefix_reaches(A, B, varpi: int, mode: str, T: int) -> bool | None:
    """Every admissible prefix of length ``T`` has reached by ``T`` (layers with exact keys);
    None when a layer exceeds :data:`MAX_CHECKED_STATES`."""
    n = A.nrows()
    layer = {((), 0): flint.fmpq_mat(n, 0)}
    for k in range(T):
        checkpoint({"stage": "certify actuation: worst time layers", "time": k})
        nxt: dict = {}
        target = A ** min(k + 1, n)
        for (_, run), S in layer.items():
            AS = A * S
            for bit in (0, 1):
                nrun = 0 if bit else run + 1
                if nrun > varpi:
                    continue
                S2 = _columns(hstack([AS, B]) if bit else AS)
                if _reached(S2, target, n, mode):
                    continue
                key = (tuple(S2.transpose().rref()[0].entries()) if S2.ncols() else (), nrun)
                nxt[key] = S2
        if len(nxt) > MAX_CHECKED_STATES:
            return None
        layer = nxt
        if not layer:
            return True
    return not layer


def check_worst_time_document(doc: dict, *, notes: list[str] | None = None) -> list[str]:
    """Problems with a ``dosbench worst-time --mode reachability|controllability --json``
    document (empty list = every claim checks): under ``--varpi K``, or under the automaton or
    the duration (and frequency) bound the document carries (every ``A``).

    A finite worst time ``T`` is checked both ways: its pattern is admissible and first reaches
    at ``T`` (the worst time is at least ``T``), and every admissible prefix of length ``T`` has
    reached (layers of the recursion with exact keys: at most ``T``).  An infinite one needs the
    verdict's certificate (:func:`check_actuation_certificate`).
    """
    from verify.schemas import validate

    notes = [] if notes is None else notes
    validate(doc, "reach-time")
    mode, varpi = doc["mode"], doc["varpi"]
    if varpi is None and (doc.get("automaton") is not None or doc.get("duration") is not None):
        return _check_model_worst_time(doc, notes)
    if varpi is None:
        raise DocumentError("certify checks the actuation worst-time documents that carry their "
                            "verdict and their DoS model (--varpi K, --automaton FILE, --window, "
                            "--periodic, --duration with or without --frequency) (this one is of "
                            "the model " + repr(doc["model"]) + ")")
    A, B = _matrices(doc["A"], doc["B"], mode)
    problems: list[str] = []
    if doc["n"] != A.nrows():
        problems.append(f"n = {doc['n']!r} but A is {A.nrows()}x{A.nrows()}")
    if doc["inputs"] != B.ncols():
        problems.append(f"inputs = {doc['inputs']!r} but B has {B.ncols()} columns")
    T, pattern = doc["worst_case_time"], doc["worst_case_pattern"]
    holds_word, fails_word = _WORDS[mode]
    if T is None:
        if doc["verdict"] != fails_word or doc["certificate"] is None:
            return problems + [f"an infinite worst time needs the verdict {fails_word} and its "
                               "certificate"]
        found = check_actuation_certificate(A, B, varpi, mode, doc["certificate"])
        return problems + [f"certificate: {m}" for m in found]
    if doc["verdict"] != holds_word or doc["certificate"] is not None:
        problems.append(f"a finite worst time goes with the verdict {holds_word} and no certificate")
    run, start = _longest_zero_run(pattern)
    if len(pattern) != T:
        problems.append(f"worst_case_pattern has length {len(pattern)}, not the worst time {T}")
    elif run > varpi:
        problems.append(f"worst_case_pattern is not admissible: {run} consecutive losses from "
                        f"time {start} (at most varpi = {varpi})")
    else:
        first = first_reaching_time(A, B, pattern, mode)
        if first != T:
            problems.append(f"worst_case_pattern first reaches at {first}, not at {T}")
    every = _every_prefix_reaches(A, B, varpi, mode, T)
    if every is None:
        notes.append(f"upper bound not checked: more than {MAX_CHECKED_STATES} states in a layer")
    elif not every:
        problems.append(f"some admissible pattern has not reached by time {T}: the worst time is "
                        "larger")
    return problems


# -- documents decided on the dual (duration, frequency, automata) ---------------------------

def check_dual_document(doc: dict, inner_check, *, notes: list[str] | None = None) -> list[str]:
    """Problems with a ``decide --mode reachability|controllability --duration | --nu-d-threshold |
    --automaton`` document (kind ``actuation_dual``).

    ``A`` must be invertible, the inner document must be about exactly ``(A^{-T}, B^T)`` in
    observability mode (theorem 1 of :doc:`/explanation/actuation`: the same patterns reach
    ``(A, B)`` as observe the dual), the outer verdict the translation of the inner one, and the
    inner document must pass ``inner_check`` (the dispatcher of
    :func:`verify.certify.documents.check_document`, passed in to keep the imports acyclic).
    """
    from verify.schemas import validate

    validate(doc, "decide-dual")
    mode = doc["mode"]
    A, B = _matrices(doc["A"], doc["B"], mode)
    inner = doc["dual"]
    if not isinstance(inner, dict):
        raise DocumentError("decide-dual document: 'dual' must be a document (an object)")
    problems: list[str] = []
    try:
        Ad = exact_matrix(inner.get("A"), name="dual A", square=True)
        Cd = exact_matrix(inner.get("C"), name="dual C")
    except ValueError as exc:
        raise DocumentError(f"decide-dual document: the dual's matrices: {exc}") from None
    if A.det() == 0:
        if doc.get("invertible_basis") is None:
            return ["A is singular: the dual (A^-T, B^T) does not exist (decide under --varpi)"]
        problems += _invertible_part_dual(A, B, doc, Ad, Cd)
    else:
        if doc.get("invertible_basis") is not None:
            problems.append("invertible_basis is only for a singular A")
        if Ad != A.inv().transpose():
            problems.append("the dual's A is not A^-T")
        if Cd.nrows() != B.ncols() or Cd.ncols() != B.nrows() or Cd != B.transpose():
            problems.append("the dual's C is not B^T")
    if inner.get("mode") != "observability":
        problems.append(f"the dual is decided in mode {inner.get('mode')!r}, not observability")
    holds, fails = _WORDS[mode]
    expected = {None: None, "observable": holds, "not_observable": fails}.get(inner.get("verdict"), "?")
    if doc["verdict"] != expected:
        problems.append(f"verdict {doc['verdict']!r} is not the translation {expected!r} of the "
                        f"dual's verdict {inner.get('verdict')!r}")
    return problems + [f"dual: {m}" for m in inner_check(inner, notes=notes)]


def _invertible_part_dual(A, B, doc: dict, Ad, Cd) -> list[str]:
    """The dual is ``(A_I^{-T}, B_I^T)`` of the invertible part in the basis ``T_I`` of the
    document: ``T_I`` a basis of ``Im A^n``, ``A T_I = T_I A_I``, ``P B = T_I B_I``; only
    controllability is the invertible part's property (theorem 7 (i) of the explanation page)."""
    if doc["mode"] != "controllability":
        return [f"mode {doc['mode']}: only controllability of a singular A is decided on the dual "
                "of its invertible part"]
    return _basis_problems(A, B, doc["invertible_basis"], Ad, Cd, "decide-dual")


def _basis_problems(A, B, basis: Any, Ad, Cd, what: str) -> list[str]:
    """``basis`` is a basis ``T_I`` of ``Im A^n`` and ``(Ad, Cd) = (A_I^{-T}, B_I^T)`` in it."""
    n = A.nrows()
    try:
        T = exact_matrix(basis, name="invertible_basis", rows=n)
    except ValueError as exc:
        raise DocumentError(f"{what} document: invertible_basis: {exc}") from None
    split = _Split(A)
    r = split.r
    if T.ncols() != r or (r and T.rank() != r) or (r and hstack([A ** n, T]).rank() != r):
        return [f"invertible_basis is not a basis of Im A^n (dimension {r})"]
    if Ad.nrows() != r or Cd.ncols() != r or Cd.nrows() != B.ncols() or Ad.det() == 0:
        return ["the dual's matrices do not have the size of the invertible part"]
    A_I = Ad.transpose().inv()
    problems = []
    if A * T != T * A_I:
        problems.append("the dual's A is not A_I^-T for the basis invertible_basis")
    if split.P * B != T * Cd.transpose():
        problems.append("the dual's C is not B_I^T for the basis invertible_basis")
    return problems


# -- the threshold of a singular A (theorem 9) -------------------------------------------------

def _window_problems(split: _Split, B, win: Any) -> tuple[list[str], Any]:
    """The witness cycle's windows never fill ``ker A^n`` and its loss fraction is the claimed
    ``μ*``; no cycle of such windows loses less (Bellman-Ford: no negative cycle for the
    weights ``q [loss] - p``).  Returns the problems and ``μ*`` (a Fraction)."""
    from fractions import Fraction

    nu = split.nilpotency_index()
    if win.get("nilpotency_index") != nu:
        return [f"windows: nilpotency index {win.get('nilpotency_index')!r}, not {nu}"], None
    mu = Fraction(parse_rational(win["threshold"], "windows threshold"))
    cycle = win["cycle"]
    vecs, V = [], split.coords(B)[0]
    for _ in range(nu):
        vecs.append(V)
        V = split.A_N * V

    def fills(window: tuple) -> bool:
        cols = [vecs[j] for j in range(nu) if window[j]]
        return bool(cols) and hstack(cols).rank() == split.m

    problems = []
    c = len(cycle)
    word = cycle * (nu // c + 2)            # a window of cycle^omega at each cycle offset
    for k in range(len(word) - c, len(word)):
        window = tuple(int(word[k - 1 - j]) for j in range(nu))
        if fills(window):
            problems.append(f"windows: the cycle {cycle!r} repeated fills ker A^n at offset "
                            f"{k % c}: it reaches")
            break
    if Fraction(cycle.count("0"), c) != mu:
        problems.append(f"windows: the cycle {cycle!r} loses {cycle.count('0')}/{c} of the packets, "
                        f"not {win['threshold']}")
    bad = [w for w in (tuple((code >> j) & 1 for j in range(nu)) for code in range(2 ** nu))
           if not fills(w)]
    if win.get("windows") != len(bad):
        problems.append(f"windows: {win.get('windows')!r} windows claimed not to fill ker A^n, "
                        f"there are {len(bad)}")
    where = {w: i for i, w in enumerate(bad)}
    edges = [(where[w], where[(b,) + w[:-1]], 1 - b) for w in bad for b in (0, 1)
             if (b,) + w[:-1] in where]
    p, q = mu.numerator, mu.denominator
    d = [0] * len(bad)
    for _ in range(len(bad) + 1):
        checkpoint({"stage": "certify actuation threshold: Bellman-Ford"})
        changed = False
        for u, v, loss in edges:
            if d[u] + q * loss - p < d[v]:
                d[v], changed = d[u] + q * loss - p, True
        if not changed:
            break
    else:
        problems.append(f"windows: some cycle of windows that do not fill ker A^n loses less "
                        f"than {win['threshold']} of the packets")
    return problems, mu


def check_threshold_document(doc: dict, inner_check, *, notes: list[str] | None = None) -> list[str]:
    """Problems with a ``decide --mode reachability --nu-d-threshold`` document of a singular
    ``A`` (or ``--mode controllability`` of a nilpotent ``A``; kind ``actuation_threshold``).

    Re-checked (theorem 9 of :doc:`/explanation/actuation`): ``A`` singular; nilpotent
    controllability claims every ``ν_d`` (``1``, included); for reachability the witness cycle
    (every window of ``cycle^ω`` fails to fill ``ker A^n``, its loss fraction is ``μ*``), that
    no cycle of such windows loses a smaller fraction (Bellman-Ford on the window graph, built
    here), and, when ``Im A^n ≠ {0}``, that the inner document is the threshold of
    ``(A_I^{-T}, B_I^T)`` in the document's basis (checked by ``inner_check``); then
    ``ν_d* = min(ν_I*, μ*)``, not included.

    >>> doc = {"kind": "actuation_threshold", "system": "n2", "mode": "reachability", "n": 2,
    ...        "inputs": 1, "nu_d_threshold": "1/2", "threshold_included": False,
    ...        "limited_by": "windows", "dual": None, "invertible_basis": None,
    ...        "windows": {"nilpotency_index": 2, "threshold": "1/2", "cycle": "01", "windows": 3},
    ...        "A": [["0", "1"], ["0", "0"]], "B": [["0"], ["1"]], "reason": ""}
    >>> check_threshold_document(doc, None)
    []
    >>> check_threshold_document({**doc, "nu_d_threshold": "2/3", "windows": {
    ...     **doc["windows"], "threshold": "2/3", "cycle": "001"}}, None)[-1]
    'windows: some cycle of windows that do not fill ker A^n loses less than 2/3 of the packets'
    """
    from fractions import Fraction

    from verify.schemas import validate

    validate(doc, "actuation-nu-d")
    mode = doc["mode"]
    A, B = _matrices(doc["A"], doc["B"], mode)
    if A.det() != 0:
        return ["A is invertible: its threshold is the dual's (an actuation_dual document)"]
    if doc["n"] != A.nrows() or doc["inputs"] != B.ncols():
        return [f"n = {doc['n']}, inputs = {doc['inputs']} do not match A and B"]
    split = _Split(A)
    claimed = Fraction(parse_rational(doc["nu_d_threshold"], "nu_d_threshold"))
    if mode == "controllability":
        if split.r:
            return ["controllability of a singular A that is not nilpotent is decided on the dual "
                    "of its invertible part (an actuation_dual document)"]
        problems = []
        if claimed != 1 or doc["threshold_included"] is not True or doc["limited_by"] != "none":
            problems.append("A is nilpotent: controllability holds for every nu_d in [0, 1] "
                            "(nu_d_threshold 1, included, limited by none)")
        if doc["windows"] is not None or doc["dual"] is not None:
            problems.append("controllability of a nilpotent A has no windows and no dual")
        return problems
    if doc["windows"] is None:
        return ["reachability of a singular A needs the windows' threshold"]
    problems, mu = _window_problems(split, B, doc["windows"])
    if mu is None:
        return problems
    candidates = {"windows": mu}
    if split.r == 0:
        if doc["dual"] is not None or doc["invertible_basis"] is not None:
            problems.append("A is nilpotent: there is no invertible part and no dual")
    else:
        inner = doc["dual"]
        if not isinstance(inner, dict) or doc["invertible_basis"] is None:
            return problems + ["Im A^n is not {0}: the document needs the dual's threshold "
                               "document and invertible_basis"]
        try:
            Ad = exact_matrix(inner.get("A"), name="dual A", square=True)
            Cd = exact_matrix(inner.get("C"), name="dual C")
        except ValueError as exc:
            raise DocumentError(f"actuation threshold document: the dual's matrices: {exc}") from None
        problems += _basis_problems(A, B, doc["invertible_basis"], Ad, Cd, "actuation threshold")
        if inner.get("kind") != "nu_d_threshold" or inner.get("mode") != "observability":
            problems.append("the dual's document is not an observability threshold document")
            return problems
        if inner.get("frequency") is not None:
            problems.append("the dual's threshold document has a frequency bound")
        problems += [f"dual: {m}" for m in inner_check(inner, notes=notes)]
        candidates["invertible_part"] = Fraction(parse_rational(inner["nu_d_threshold"],
                                                                "dual nu_d_threshold"))
    least = min(candidates.values())
    attained = [k for k, v in candidates.items() if v == least]
    limited = attained[0] if len(attained) == 1 else "both"
    if claimed != least:
        problems.append(f"nu_d_threshold {doc['nu_d_threshold']} is not the minimum "
                        f"{format_rational(least)}")
    if doc["threshold_included"]:
        problems.append("reachability fails at nu_d = nu_d* (the witness is admissible there)")
    if doc["limited_by"] != limited:
        problems.append(f"limited_by {doc['limited_by']!r}, not {limited!r}")
    return problems


# -- worst-time documents under a finite automaton -------------------------------------------

def _entries_key(M: flint.fmpq_mat) -> tuple:
    # (numerator, denominator) pairs: equal exactly when the entries are, and hashed as plain
    # ints (hashing an fmpq goes through a Fraction, ~1 us per entry)
    return tuple((int(e.p), int(e.q)) for e in M.entries())


def _subspace_key(S: flint.fmpq_mat) -> tuple:
    return _entries_key(S.transpose().rref()[0]) if S.ncols() else ()


def _span_and_rows(M: flint.fmpq_mat) -> tuple[flint.fmpq_mat, flint.fmpq_mat]:
    """``_columns(M)`` and the reduced rows it is the transpose of, from one reduction (they
    are their own reduced form: ``_subspace_key`` of the span is their ``_entries_key``)."""
    n = M.nrows()
    R, r = M.transpose().rref() if M.ncols() else (None, 0)
    rows = flint.fmpq_mat(r, n, R.entries()[: r * n]) if r else flint.fmpq_mat(0, n)
    return rows.transpose(), rows


def _functional_problems(A, B, prefix: str, cycle: str, w: Any) -> list[str]:
    """``w ≠ 0``, ``w^T P = w^T`` and ``w^T D^t P B = 0`` at every received time of
    ``prefix · cycle^ω`` (prefix times; ``n`` repetitions of each received cycle offset, by
    Cayley-Hamilton for ``D^c``), whatever the DoS model."""
    if not isinstance(w, list):
        return [f"a functional certificate needs the vector w (a list of n numbers), got {w!r}"]
    values = [parse_rational(v, f"w[{i}]") for i, v in enumerate(w)]
    n = A.nrows()
    if len(values) != n:
        return [f"w has {len(values)} entries, the state has n = {n}"]
    wv = flint.fmpq_mat(n, 1, [flint.fmpq(v.numerator, v.denominator) for v in values])
    if all(e == 0 for e in wv.entries()):
        return ["w is zero (a certificate needs a nonzero functional)"]
    split = _Split(A)
    if split.P.transpose() * wv != wv:
        return ["w^T P != w^T: w does not vanish on ker A^n"]
    row, PB = wv.transpose(), split.P * B
    p, c = len(prefix), len(cycle)
    times = [t for t in range(p) if prefix[t] == "1"]
    times += [p + o + c * i for o in range(c) if cycle[o] == "1" for i in range(n)]
    D, Dt, at = split.D, identity(n), 0
    for t in sorted(times):
        checkpoint({"stage": "certify actuation: functional", "time": t})
        while at < t:
            Dt, at = Dt * D, at + 1
        if any(e != 0 for e in (row * Dt * PB).entries()):
            return [f"w^T D^{t} P B is not zero: the packet received at time {t} reaches w"]
    return []


def _lasso_problems(A, B, prefix: str, cycle: str, mode: str) -> list[str]:
    """``S_σ(k)`` has not reached for ``k <= p + c`` and ``S_σ(p + c) = S_σ(p)`` (``p >= n``
    for controllability, where ``Im A^k = Im A^n``): then ``S_σ`` is periodic from ``p`` on and
    never reaches."""
    n, p = A.nrows(), len(prefix)
    if mode == "controllability" and p < n:
        return [f"a controllability lasso needs a prefix of at least n = {n} steps"]
    S = flint.fmpq_mat(n, 0)
    at_p = None
    for k, bit in enumerate(prefix + cycle):
        checkpoint({"stage": "certify actuation: lasso", "time": k})
        if k == p:
            at_p = _subspace_key(S)
        S = _columns(hstack([A * S, B]) if bit == "1" else A * S)
        if _reached(S, A ** min(k + 1, n), n, mode):
            return [f"sigma reaches at time {k + 1}: S_sigma({k + 1}) "
                    + ("= Q^n" if mode == "reachability" else "contains Im A^k")]
    if _subspace_key(S) != at_p:
        return [f"S_sigma({p + len(cycle)}) differs from S_sigma({p}): the lasso does not close"]
    return []


class _AutomatonPatterns:
    """The admissible patterns of the document's automaton, re-read and trimmed by
    :mod:`verify.certify.automaton`."""

    def __init__(self, data: Any):
        from verify.certify.automaton import _automaton

        self.start, self.succ = _automaton(data)

    def empty(self) -> bool:
        return self.start not in self.succ

    def prefix_ok(self, word: str) -> bool:
        from verify.certify.automaton import _read

        return bool(_read(self.succ, {self.start}, word))

    def lasso_ok(self, prefix: str, cycle: str) -> bool:
        from verify.certify.automaton import _infinite, _read

        return _infinite(self.succ, _read(self.succ, {self.start}, prefix), cycle)

    def successors(self, state: Any):
        return self.succ[state]


class _DurationPatterns:
    """The patterns of ``Φ_d(k) <= Π_d + ν_d k`` (and ``Φ_f(k) <= Π_f + ν_f k`` with a
    frequency bound; :class:`verify.dos.models.DosConstraints`, counted from the definitions
    for words).  A lasso is admissible iff ``prefix · cycle · cycle`` is and one pass of the
    cycle after another loses at most ``ν_d |cycle|`` packets and starts at most
    ``ν_f |cycle|`` bursts: from the second pass on every pass sees the same steps, so the
    slacks at its start only grow."""

    def __init__(self, bound: Any, frequency: Any = None):
        from verify.dos.models import DosConstraints

        try:
            pair = (lambda b: None if b is None else tuple(parse_rational(v, "bound") for v in b))
            self.model = DosConstraints(duration=pair(bound), frequency=pair(frequency))
        except (InputError, ValueError) as exc:
            raise DocumentError(f"reach-time document: duration or frequency: {exc}") from None
        self.start = self.model.start

    def empty(self) -> bool:
        return False

    def prefix_ok(self, word: str) -> bool:
        return self.model.admits(word)

    def lasso_ok(self, prefix: str, cycle: str) -> bool:
        c = len(cycle)
        if not self.model.admits(prefix + cycle + cycle) or \
                cycle.count("0") > self.model.duration[1] * c:
            return False
        if self.model.frequency is None:
            return True
        bursts = sum(1 for o in range(c) if cycle[o] == "0" and cycle[o - 1] == "1")
        if "1" not in cycle:
            bursts = 0                         # one endless burst, started before
        return bursts <= self.model.frequency[1] * c

    def successors(self, state: Any):
        return self.model.successors(state)


def _check_model_worst_time(doc: dict, notes: list[str]) -> list[str]:
    """A worst-time document under the document's automaton or duration bound: patterns
    checked against that model, the certificate and the time as for ``--varpi``."""
    if doc.get("automaton") is not None:
        return _check_patterns_worst_time(doc, _AutomatonPatterns(doc["automaton"]), notes)
    from verify.dos.models import DosConstraints

    problems = []
    named = DosConstraints(duration=doc["duration"], frequency=doc.get("frequency")).describe()
    if doc.get("model") != named:          # the text a reader sees must be the model checked
        problems.append(f"model {doc.get('model')!r} is not that of the duration/frequency fields "
                        f"({named!r})")
    return problems + _check_patterns_worst_time(
        doc, _DurationPatterns(doc["duration"], doc.get("frequency")), notes)


def _check_patterns_worst_time(doc: dict, patterns: Any, notes: list[str]) -> list[str]:
    mode = doc["mode"]
    A, B = _matrices(doc["A"], doc["B"], mode)
    problems: list[str] = []
    if patterns.empty():
        return ["the automaton has no infinite path from its start"]
    if doc["n"] != A.nrows() or doc["inputs"] != B.ncols():
        problems.append("n or inputs do not match A and B")
    T, pattern = doc["worst_case_time"], doc["worst_case_pattern"]
    holds_word, fails_word = _WORDS[mode]
    cert = doc["certificate"]
    if T is None:
        if doc["verdict"] != fails_word or cert is None:
            return problems + [f"an infinite worst time needs the verdict {fails_word} and its "
                               "certificate"]
        prefix, cycle = cert["prefix"], cert["cycle"]
        if not patterns.lasso_ok(prefix, cycle):
            return problems + ["certificate: prefix.cycle^omega is not an admissible pattern of "
                               "the DoS model"]
        if cert["kind"] == "functional":
            found = _functional_problems(A, B, prefix, cycle, cert["w"])
        elif cert["kind"] == "lasso":
            found = ([] if cert["w"] is None else ["a lasso certificate has no vector w"]) \
                or _lasso_problems(A, B, prefix, cycle, mode)
        else:
            found = [f"certificate kind {cert['kind']!r} cannot refute {mode} under this model "
                     "(expected functional or lasso)"]
        return problems + [f"certificate: {m}" for m in found]
    if doc["verdict"] != holds_word or cert is not None:
        problems.append(f"a finite worst time goes with the verdict {holds_word} and no certificate")
    if pattern is None or len(pattern) != T:
        return problems + [f"worst_case_pattern must have length the worst time {T}"]
    if not patterns.prefix_ok(pattern):
        problems.append("worst_case_pattern is not admissible under the DoS model")
    else:
        first = first_reaching_time(A, B, pattern, mode)
        if first != T:
            problems.append(f"worst_case_pattern first reaches at {first}, not at {T}")
    n = A.nrows()
    layer = {((), patterns.start): flint.fmpq_mat(n, 0)}
    for k in range(T):
        checkpoint({"stage": "certify actuation: model layers", "time": k})
        nxt: dict = {}
        target = A ** min(k + 1, n) if mode != "reachability" else None
        for (_, q), S in layer.items():
            AS, spans = A * S, {}
            for bit, v in patterns.successors(q):
                if bit not in spans:
                    S2, rows = _span_and_rows(hstack([AS, B]) if bit else AS)
                    spans[bit] = None if _reached(S2, target, n, mode) else \
                        (S2, _entries_key(rows) if rows.nrows() else ())
                if spans[bit] is not None:
                    S2, key = spans[bit]
                    nxt[(key, v)] = S2
        if len(nxt) > MAX_CHECKED_STATES:
            notes.append(f"upper bound not checked: more than {MAX_CHECKED_STATES} states in a layer")
            return problems
        layer = nxt
    if layer:
        problems.append(f"some admissible pattern has not reached by time {T}: the worst time is "
                        "larger")
    return problems


# -- the duration bound (kind actuation_duration) --------------------------------------------
#
# Documents of ``dosbench decide --mode detectability|stabilizability --duration PI,NU |
# --nu-d-threshold``.  ``n``, ``inputs`` / ``outputs``, ``invertible`` and ``L`` are recomputed.
# ``nu_d_threshold`` null: ``A`` is Schur stable.  Otherwise the witness ``R ⊆ Z_L`` is unstable
# (the lifted pair of the pattern receiving exactly at ``R + LZ`` from time 0; ``R = ∅``: ``A`` is
# not Schur stable), ``ν* = 1 - |R|/L``, and no ``R' ∋ 0`` with ``|R'| > |R|`` is unstable (all
# enumerated when ``L <= MAX_CHECKED_PERIOD``; rotations need no check).  A *fails* verdict: the
# cycle is admissible for ``(Π_d, ν_d)`` (``Φ_d`` on two periods, loss fraction ``<= ν_d``) and
# for the frequency bound when the document has one, unstable, and ``ν_d >= ν*``; a *holds*
# verdict: ``ν_d < ν*`` (theorem 5 of :doc:`/explanation/actuation` once the threshold is checked;
# a frequency bound only removes patterns).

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


def frequency_cycle_problems(cycle: str, Pi_f: Fraction, nu_f: Fraction) -> list[str]:
    """Why ``cycle^ω`` is not admissible under ``Φ_f(k) <= Π_f + ν_f k`` (empty: admissible).

    ``Φ_f(k)`` counts the DoS intervals (maximal runs of losses) starting on ``[0, k)``; after
    time 0 each period starts the same number ``b`` of them, so the bound holds for every ``k``
    iff ``b <= ν_f |cycle|`` and it holds for ``k <= 2 |cycle| + 1``.

    >>> frequency_cycle_problems("10", Fraction(0), Fraction(1, 2)), frequency_cycle_problems("0", Fraction(0), Fraction(1, 2))
    ([], ['the pattern starts 1 DoS interval(s) on [0, 1), more than Pi_f + nu_f k = 1/2'])
    """
    c = len(cycle)
    bursts = sum(1 for t in range(c) if cycle[t] == "0" and cycle[t - 1] == "1")
    if Fraction(bursts, c) > nu_f:
        return [f"the cycle starts {bursts} DoS interval(s) per {c} steps, more than nu_f = "
                f"{format_rational(nu_f)}"]
    word, count = cycle * 2 + cycle[:1], 0
    for k in range(1, len(word) + 1):
        count += word[k - 1] == "0" and (k == 1 or word[k - 2] == "1")
        if count > Pi_f + nu_f * k:
            return [f"the pattern starts {count} DoS interval(s) on [0, {k}), more than "
                    f"Pi_f + nu_f k = {format_rational(Pi_f + nu_f * k)}"]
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
        if verdict is not None or cert is not None or doc["frequency"] is not None:
            problems.append("a threshold document (duration null) has no verdict, no certificate "
                            "and no frequency bound")
        return problems
    frequency = None
    if doc["frequency"] is not None:
        frequency = tuple(parse_rational(x, "frequency") for x in doc["frequency"])
        if not (frequency[0] >= 0 and 0 <= frequency[1] <= Fraction(1, 2)):
            problems.append(f"frequency {doc['frequency']} is out of range (Pi_f >= 0, 0 <= nu_f <= 1/2)")
            return problems
    Pi_d, nu_d = (parse_rational(x, "duration") for x in doc["duration"])
    if not (0 <= nu_d <= 1 and Pi_d >= 0):
        problems.append(f"duration {doc['duration']} is out of range (Pi_d >= 0, 0 <= nu_d <= 1)")
        return problems
    shown = "" if nu_star is None else format_rational(nu_star)
    if verdict == holds_word:
        if cert is not None:
            problems.append(f"verdict {holds_word} carries a certificate (null expected)")
        finite_losses = (frequency is not None and frequency[1] == 0 and nu_d < 1
                         and not pattern_unstable(A, M, "1", mode))
        if nu_star is not None and nu_d >= nu_star and not finite_losses:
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
            if not found and frequency is not None:
                found = frequency_cycle_problems(cert["cycle"], *frequency)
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


# -- finite DoS automata (kind actuation_automaton) -------------------------------------------
#
# Documents of ``dosbench decide --mode detectability --automaton FILE``.  A *fails* verdict:
# ``prefix · cycle^ω`` is a run of the (trimmed) automaton from its start, and the states
# hidden by the prefix whose ``A^{|prefix|}``-image is hidden by the lifted cycle are not all in
# the stable subspace (their ``A``-invariant closure is not Schur stable).  A *holds* verdict
# with depth ``K``: the hidden current states ``Y`` (``Y_0 = Q^n``, ``A (Y ∩ ker C)`` received,
# ``A Y`` lost) of every admissible prefix of length ``K`` lie in the stable subspace, so every
# hidden trajectory decays (theorem 6 of :doc:`/explanation/actuation`).

def _closure_unstable(A: flint.fmpq_mat, W: flint.fmpq_mat) -> bool:
    """``span{A^i W}`` (columns of ``W``) is not inside the stable subspace of ``A``."""
    n = A.nrows()
    if W.ncols() == 0:
        return False
    K = W
    for _ in range(n):
        checkpoint({"stage": "certify actuation: Krylov closure"})
        K = _columns(hstack([K, A * K]))
    Kt = K.transpose()
    return not is_schur_matrix((Kt * K).inv() * Kt * A * K)


def lasso_unstable(A: flint.fmpq_mat, C: flint.fmpq_mat, prefix: str, cycle: str) -> bool:
    """``prefix · cycle^ω`` hides a trajectory of ``(C, A)`` that does not decay.

    >>> A, C = flint.fmpq_mat([[2, 0], [0, 1]]), flint.fmpq_mat([[1, 1]])
    >>> lasso_unstable(A, C, "1", "0"), lasso_unstable(A, C, "", "1")
    (True, False)
    """
    n, p, c = A.nrows(), len(prefix), len(cycle)
    rows = [C * A ** t for t in range(p) if prefix[t] == "1"]
    F = A ** c
    for o in range(c):
        if cycle[o] == "1":
            R = C * A ** (p + o)
            for _ in range(n):
                rows.append(R)
                R = R * F
    W = nullspace(vstack(rows, cols=n)) if rows else identity(n)
    return _closure_unstable(A, W)


def _automaton_claim_problems(doc: dict, start: Any, succ: dict, fails: str, holds: str,
                              lasso_ok: Any, lasso_wrong: str) -> list[str] | None:
    """The claim checks both automaton documents share (theorems 6 and 11).

    A ``fails`` verdict needs a certificate whose ``prefix · cycle^ω`` is a run of the automaton
    from its start and satisfies ``lasso_ok(prefix, cycle)`` (else ``lasso_wrong``, formatted
    with ``prefix`` and ``cycle``); a ``holds`` verdict needs a depth and no certificate.
    Returns the problems to add and stop, or None when a ``holds`` depth remains to be checked.
    """
    from verify.certify.automaton import _infinite, _read

    cert, depth = doc["certificate"], doc["depth"]
    if doc["verdict"] == fails:
        if cert is None or depth is not None:
            return [f"verdict {fails} needs a certificate and depth null"]
        prefix, cycle = cert["prefix"], cert["cycle"]
        if start not in succ or not _infinite(succ, _read(succ, {start}, prefix), cycle):
            return [f"certificate: {prefix!r} then {cycle!r} repeated is not a run of the "
                    "automaton from its start"]
        if not lasso_ok(prefix, cycle):
            return [lasso_wrong.format(prefix=prefix, cycle=cycle)]
        return []
    if cert is not None or depth is None:
        return [f"verdict {holds} needs a depth and no certificate"]
    return None


def _automaton_layers(start: Any, succ: dict, depth: int, initial: Any, initial_key: Any,
                      step: Any, key: Any, claim: str, notes: list[str]) -> list | None:
    """The distinct states after every admissible prefix of length ``depth`` from ``start``
    (``step(state, bit)``, merged by ``key``); None, with a note, past
    :data:`MAX_CHECKED_STATES` states in a layer."""
    layer = {(initial_key, start): initial} if start in succ else {}
    for _ in range(depth):
        nxt: dict = {}
        for (_, q), S in layer.items():
            checkpoint({"stage": "certify actuation: automaton layers"})
            for b, v in succ[q]:
                S2 = step(S, b)
                nxt[(key(S2), v)] = S2
        if len(nxt) > MAX_CHECKED_STATES:
            notes.append(f"the {claim} claim was not re-checked (more than {MAX_CHECKED_STATES} "
                         "states in a layer)")
            return None
        layer = nxt
    return list(layer.values())


def check_actuation_automaton_document(doc: dict, *, notes: list[str] | None = None) -> list[str]:
    """Problems with an ``actuation_automaton`` document (empty list = valid); see the section above."""
    from verify.certify.automaton import _automaton
    from verify.exact.subspaces import Subspace, kernel

    notes = [] if notes is None else notes
    from verify.schemas import validate

    validate(doc, "decide-actuation-automaton")
    A = exact_matrix(doc["A"], name="A", square=True)
    n = A.nrows()
    C = exact_matrix(doc["C"], name="C", cols=n)
    start, succ = _automaton(doc["automaton"])
    problems: list[str] = []
    if doc["n"] != n or doc["outputs"] != C.nrows():
        problems.append(f"n = {doc['n']!r}, outputs = {doc['outputs']!r} but A is {n}x{n} and C has "
                        f"{C.nrows()} rows")
    if doc["period"] != eigenvalue_ratio_period(A):
        problems.append(f"period = {doc['period']!r} but the eigenvalue-ratio period of A is "
                        f"{eigenvalue_ratio_period(A)}")
    claim = _automaton_claim_problems(
        doc, start, succ, "not_detectable", "detectable", lambda p, c: lasso_unstable(A, C, p, c),
        "certificate: every trajectory hidden by {prefix!r} then {cycle!r} repeated decays")
    if claim is not None:
        return problems + claim
    depth = doc["depth"]
    kerC = kernel(C)
    last = _automaton_layers(start, succ, depth, Subspace.full(n), Subspace.full(n).key,
                             lambda Y, b: (Y & kerC).image(A) if b else Y.image(A),
                             lambda Y: Y.key, "detectable", notes)
    if last is None:
        return problems
    for Y in last:
        if _closure_unstable(A, Y.basis_columns()):
            problems.append(f"verdict detectable is wrong at depth {depth}: an admissible prefix of "
                            "that length leaves a hidden state outside the stable subspace")
            break
    return problems


# -- stabilizability under finite DoS automata (kind stabilizability_automaton) ----------------
#
# Documents of ``dosbench decide --mode stabilizability --automaton FILE``.  By theorem 11 of
# :doc:`/explanation/actuation`, ``(A, B)`` is stabilizable under one pattern iff the reachable
# set ``S_σ(k)`` (``S_{k+1} = A S_k + σ(k) Im B``, recomputed here) spans ``Q^n`` together with
# the stable subspace ``X_s`` at some ``k``.  A *fails* verdict: ``prefix · cycle^ω`` is a run of
# the automaton and ``S_σ(k) + X_s ≠ Q^n`` up to ``k = p + n c + n`` (from ``p + r c`` on, the
# invertible part's reachable span ``A_I^{-(k-1)} S^I_σ(k)`` no longer grows: a Krylov space of
# ``A_I^{-c}``).  A *holds* verdict with depth ``K``: every admissible prefix of length ``K``
# has ``S_σ(K) + X_s = Q^n`` (then inputs cancel the unstable part and the state decays).

def _spans_with(S: flint.fmpq_mat, Xu_dual: Any, n: int) -> bool:
    """``S + X_s = Q^n``, i.e. no functional vanishing on ``S`` lies in ``X_s^⊥``, the spectral
    subspace of ``A^T`` for ``|λ| >= 1`` (``Xu_dual``, a :class:`verify.exact.spectral.SpectralTest`)."""
    from verify.exact.subspaces import Subspace

    perp = Subspace.full(n) if S.ncols() == 0 else Subspace.from_columns(nullspace(S.transpose()))
    return not Xu_dual.meets(perp)


def lasso_never_stabilized(A: flint.fmpq_mat, B: flint.fmpq_mat, prefix: str, cycle: str) -> bool:
    """Under ``prefix · cycle^ω`` no inputs drive every initial state to 0 (theorem 11): the
    reachable set never spans the space together with the stable subspace.

    >>> A, B = flint.fmpq_mat([[2, 0], [0, 3]]), flint.fmpq_mat([[1], [1]])
    >>> lasso_never_stabilized(A, B, "1", "0"), lasso_never_stabilized(A, B, "", "1")
    (True, False)
    """
    from verify.exact.spectral import SpectralTest

    n, p, c = A.nrows(), len(prefix), len(cycle)
    Xs = SpectralTest(A.transpose(), unstable=True)
    S = flint.fmpq_mat(n, 0)
    for k in range(p + n * c + n + 1):
        if _spans_with(S, Xs, n):
            return False
        checkpoint({"stage": "certify actuation: reachable sets"})
        S = A * S
        if (prefix[k] if k < p else cycle[(k - p) % c]) == "1":
            S = hstack([S, B])
        S = _columns(S)
    return not _spans_with(S, Xs, n)


def check_stabilizability_automaton_document(doc: dict, *, notes: list[str] | None = None) -> list[str]:
    """Problems with a ``stabilizability_automaton`` document (empty list = valid); see the
    section above."""
    from verify.certify.automaton import _automaton
    from verify.exact.spectral import MixedSpectrum, SpectralTest
    from verify.schemas import validate

    notes = [] if notes is None else notes
    validate(doc, "decide-stabilizability-automaton")
    A = exact_matrix(doc["A"], name="A", square=True)
    n = A.nrows()
    B = exact_matrix(doc["B"], name="B", rows=n)
    start, succ = _automaton(doc["automaton"])
    problems: list[str] = []
    if doc["n"] != n or doc["inputs"] != B.ncols():
        problems.append(f"n = {doc['n']!r}, inputs = {doc['inputs']!r} but A is {n}x{n} and B has "
                        f"{B.ncols()} columns")
    split = _Split(A)
    L = eigenvalue_ratio_period(split.A_I) if split.r else 1
    if doc["period"] != L:
        problems.append(f"period = {doc['period']!r} but the eigenvalue-ratio period of the "
                        f"invertible part of A is {L}")
    try:
        Xs = SpectralTest(A.transpose(), unstable=True)
    except MixedSpectrum as exc:
        problems.append(f"no verdict can be checked: {exc}")
        return problems
    claim = _automaton_claim_problems(
        doc, start, succ, "not_stabilizable", "stabilizable",
        lambda p, c: lasso_never_stabilized(A, B, p, c),
        "certificate: under {prefix!r} then {cycle!r} repeated the inputs reach the unstable part "
        "(the plant is stabilized)")
    if claim is not None:
        return problems + claim
    depth = doc["depth"]
    last = _automaton_layers(start, succ, depth, flint.fmpq_mat(n, 0), (),
                             lambda S, b: _columns(hstack([A * S, B]) if b else A * S),
                             _subspace_key, "stabilizable", notes)
    if last is None:
        return problems
    for S in last:
        if not _spans_with(S, Xs, n):
            problems.append(f"verdict stabilizable is wrong at depth {depth}: along an admissible "
                            "prefix of that length the inputs have not reached the unstable part")
            break
    return problems
