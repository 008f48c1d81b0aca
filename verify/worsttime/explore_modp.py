"""Post-reception states modulo a prime: the fast worst-time search for bounded runs, confirmed over Q.

The fast worst-time search for bounded runs and invertible ``A``: only the states right after
a reception (and the start) are stored, with edges of length ``j + 1`` for ``j`` losses, and
the recursion runs modulo a prime.  Every pattern resolves over Q no later than over
``F_p`` (rank mod ``p`` at most the rank over Q), so the worst time over ``F_p`` bounds the
one over Q, and the pattern attaining it is confirmed over Q (the layered search over Q when
the confirmation fails, a bad prime).

Layer: ``verify``, above :mod:`verify.worsttime.explore_state` (the cycle search and
the budgets), :mod:`verify.worsttime.explore_result` and
:mod:`verify.observability.primitives`.  Driven by
:func:`verify.worsttime.explore.worst_case_time`; it explores the essential receptions
of :mod:`verify.worsttime.essential` (Theorem 1 there).

The proofs: :doc:`/explanation/worst-time` (section "Post-reception states modulo a prime").

References
----------
``assump:consecutiveDOS`` and Section IV-B3 (the rank of ``O_σ(k)``, here over ``F_p`` first).
"""

from __future__ import annotations

import random
import time
from array import array

import flint

from verify.decision.periodic_bound import BOUND_PRIMES
from verify.dos.consecutive import ProgressCallback
from verify.exact.matrices import rank
from verify.worsttime.explore_result import WorstCaseResult
from verify.worsttime.explore_state import RESOLVED, find_cycle, state_budget
from verify.observability.primitives import sigma_observability_matrix
from verify.runtime.budget import checkpoint

__all__ = [
    "PRIMES",
    "RunsModP",
    "runs_modulo_primes",
]

#: Primes for the modular exploration, tried in order (then the layered exploration over Q):
#: those of the certified lower bound that worst-time computes first (one definition).
PRIMES = BOUND_PRIMES



def _identity_modulo(n: int, p: int) -> flint.nmod_mat:
    """The ``n x n`` identity modulo ``p`` (set on the diagonal: no list of ``n^2`` entries)."""
    one = flint.nmod_mat(n, n, p)
    for i in range(n):
        one[i, i] = 1
    return one

class _BadPrime(Exception):
    """The prime divides ``det A'`` (or the run over F_p is not conclusive)."""


class RunsModP:
    """The post-reception exploration over ``F_p`` (:doc:`/explanation/worst-time`).

    A state is ``(W, a)``: ``W`` as the ``d x n`` reduced row echelon form over ``F_p`` of a
    basis (``d = dim W``; canonical, so equal subspaces have equal forms), ``a`` the run
    before its last reception.  A successor costs ``O(d n^2)`` (``n x n`` forms with zero
    rows cost ``O(n^3)`` whatever ``d``; the frozen copy is ``tests/oracles/runs_modp.py``),
    and a state takes ``d n`` words of memory.
    """

    def __init__(self, A: flint.fmpq_mat, C: flint.fmpq_mat, varpi: int, p: int, *,
                 max_states: int | None, progress: ProgressCallback | None):
        n = A.nrows()
        Tt = flint.nmod_mat(A.numer_denom()[0].transpose(), p)        # rows: v ↦ v A'^T
        if Tt.det() == 0:
            raise _BadPrime(p)
        Ct = flint.nmod_mat(C.numer_denom()[0].transpose(), p)
        self.n, self.p, self.varpi = n, p, varpi
        self.CT, self.P = [], []        # (C' A'^j)^T and (A'^{j+1})^T for j = 0..varpi
        power = _identity_modulo(n, p)
        for _ in range(varpi + 1):
            checkpoint()
            self.CT.append(power * Ct)
            checkpoint()                     # one n x n product modulo p (n = 1024: 0.5 s)
            power = power * Tt
            self.P.append(power)
        rng = random.Random(20261216)
        self.u = [rng.randrange(1, p) for _ in range(n)]          # hash: u[:d] · W · v
        self.v = flint.nmod_mat(n, 1, [rng.randrange(1, p) for _ in range(n)], p)
        self.max_states, self.progress = max_states, progress
        self.ids: dict[tuple[int, int], list[int]] = {}
        self.mats: list[flint.nmod_mat] = []
        self.before: array = array("i")       # runs are at most varpi <= 10**6
        self.dims: array = array("i")
        self.succ: list[tuple | None] = []
        self.t0 = time.monotonic()
        self.time = 0
        self.expanded = 0

    def stats(self) -> dict:
        return {"states": len(self.mats), "depth": self.time, "prime": self.p,
                "seconds": round(time.monotonic() - self.t0, 6)}

    def node(self, R: flint.nmod_mat, dim: int, a: int) -> int:
        h = int((flint.nmod_mat(1, dim, self.u[:dim], self.p) * (R * self.v))[0, 0])
        bucket = self.ids.setdefault((a, dim, h), [])
        for i in bucket:
            if self.mats[i] == R:
                return i
        i = len(self.mats)
        bucket.append(i)
        self.mats.append(R)
        self.before.append(a)
        self.dims.append(dim)
        self.succ.append(None)
        state_budget(i + 1, self.max_states, self.time, self.stats)
        return i

    def expand(self, i: int) -> tuple:
        out = self.succ[i]
        if out is None:
            checkpoint(self.stats)
            R, a = self.mats[i], self.before[i]
            n = self.n
            kids = []
            for j in range(max(0, self.varpi - a), self.varpi + 1):
                checkpoint(self.stats)       # each child: a few n x n products (n = 512: 0.1 s)
                # W ∩ A^{-j} ker C: combinations y R with y (R (C A^j)^T) = 0, then apply A^{j+1}
                X, nullity = (R * self.CT[j]).transpose().nullspace()
                if nullity == 0:
                    kids.append((j, RESOLVED))
                    continue
                Y = flint.nmod_mat(nullity, X.nrows(), X.transpose().entries()[: nullity * X.nrows()],
                                   self.p) if X.ncols() != nullity else X.transpose()
                S, dim = ((Y * R) * self.P[j]).rref()
                if dim == 0:
                    kids.append((j, RESOLVED))
                    continue
                if dim < S.nrows():
                    S = flint.nmod_mat(dim, n, S.entries()[: dim * n], self.p)
                kids.append((j, self.node(S, dim, j)))
            out = self.succ[i] = tuple(kids)
            self.expanded += 1
        return out

    def run(self) -> tuple[int, str] | None:
        """``(worst time, attaining pattern)`` over ``F_p``, or None when a cycle was found."""
        n, varpi = self.n, self.varpi
        start = self.node(_identity_modulo(n, self.p), n, varpi)
        pending: dict[int, dict[int, tuple[int, int]]] = {0: {start: (-1, 0)}}
        done: dict[int, tuple[array, array, array]] = {}
        last = (0, start)
        checked = 0
        while pending:
            bucket = pending.pop(self.time, None)
            if bucket is not None:
                checkpoint(self.stats)
                if self.progress is not None:
                    self.progress(self.time, len(self.mats), len(bucket))
                last = (self.time, next(iter(bucket)))
                for i in bucket:
                    for j, child in self.expand(i):
                        if child != RESOLVED:
                            pending.setdefault(self.time + j + 1, {}).setdefault(child, (i, j))
                done[self.time] = (array("q", bucket.keys()), array("q", (u for u, _ in bucket.values())),
                                   array("i", (j for _, j in bucket.values())))
                fresh = len(self.mats) - self.expanded
                if self.expanded >= 2 * max(checked, 8) or (fresh == 0 and self.expanded > checked) \
                        or self.time > (varpi + 1) * (len(self.mats) + 1):
                    checked = self.expanded
                    if find_cycle(self.succ, self.dims, self.stats) is not None:
                        return None
                    if self.time > (varpi + 1) * (len(self.mats) + 1):  # pragma: no cover
                        raise AssertionError("a path longer than the state count without a cycle")
            self.time += 1
        t, i = last
        bits = []
        while t > 0:
            nodes, parents, runs = done[t]
            k = nodes.index(i)
            bits.append("0" * runs[k] + "1")
            i, t = parents[k], t - runs[k] - 1
        return last[0] + varpi + 1, "".join(reversed(bits)) + "0" * varpi + "1"


def runs_modulo_primes(A, C, varpi, mode, model_name, *, max_states, progress, holder) -> WorstCaseResult | None:
    """The modular post-reception exploration, confirmed over Q; None when no prime was conclusive."""
    n = A.nrows()
    for p in PRIMES:
        try:
            ex = RunsModP(A, C, varpi, p, max_states=max_states, progress=progress)
        except _BadPrime:
            continue
        holder["stats"] = ex.stats
        out = ex.run()
        if out is None:
            continue
        worst, pattern = out
        checkpoint(ex.stats)
        # exact confirmation: the prefix of length worst - 1 is unresolved over Q
        prefix = pattern[:worst - 1]
        if prefix and rank(sigma_observability_matrix(A, C, prefix)) >= n:
            continue
        return WorstCaseResult(
            worst_case_time=worst, worst_case_pattern=pattern, resolved=True, unresolved_pattern=None,
            unresolved_reason=None, cycle_length=None, states=len(ex.mats), depth=worst - 1,
            seconds=time.monotonic() - ex.t0, mode=mode, model=model_name, horizon=None,
            method=f"essential receptions, post-reception states modulo p = {p}, confirmed over Q")
    return None
