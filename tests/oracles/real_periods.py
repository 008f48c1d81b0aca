"""Oracle: the eigenvalue-ratio period of a matrix with real spectrum, by Sturm chains.

Layer: tests only (flint polynomials; from :mod:`verify.exact.periods` only the squarefree
eigenvalue polynomial, not its period algorithm).  Written for issue 16 as a fast path
for real spectra (symmetric matrices: consensus and diffusion networks on undirected
graphs, the ring consensus family of :mod:`verify.systems.examples`); once
:func:`verify.exact.periods.eigenvalue_ratio_period` used root enclosures it was within a few
milliseconds on rings (n = 64: 13-17 ms against 6-7 ms; n = 128: 54-133 ms against 15-29 ms),
so it lives on as an independent oracle of that function (``tests/verify/observability/test_scale.py``):
one definition of the period in ``verify``.

*Claim.*  If every eigenvalue of ``A`` is real, ``L ∈ {1, 2}``, and ``L = 2`` exactly
when two distinct nonzero eigenvalues satisfy ``α = -β``, i.e. when some irreducible
factors ``g, h`` (``g = h`` allowed) of the squarefree nonzero part ``f`` of ``χ_A``
have ``g(x) ∝ h(-x)``.  Proof: a ratio of real numbers is real, and the only real
roots of unity are ``±1``; ``α/β = 1`` would make them equal.  ``α/β = -1`` with
``g(α) = 0 = h(β)``: ``h(-α) = 0``, so the irreducible ``g`` divides ``h(-x)``, and
both are irreducible of the same degree; conversely ``g ∝ h(-x)`` gives ``-α`` as a
root of ``h`` for every root ``α`` of ``g`` (``α ≠ 0``, so ``-α ≠ α``).  ∎

*Realness* is decided exactly by Sturm's theorem: for a squarefree ``g`` with Sturm
chain ``g_0 = g``, ``g_1 = g'``, ``g_{i+1} = -rem(g_{i-1}, g_i)``, the number of real
roots is ``V(-∞) - V(+∞)`` (sign changes of the leading terms), so ``g`` has only
real roots iff that count is ``deg g``.

Examples
--------
>>> from verify.exact.matrices import exact_matrix
>>> from oracles.real_periods import real_ratio_period
>>> real_ratio_period(exact_matrix([[2, 0], [0, -2]])), real_ratio_period(exact_matrix([[1, 1], [1, 1]]))
(2, 1)
>>> real_ratio_period(exact_matrix([[0, -1], [1, 0]])) is None       # ±i: not a real spectrum
True
"""

from __future__ import annotations

import flint

from verify.runtime.budget import checkpoint
from verify.exact.periods import distinct_nonzero_eigenvalue_polynomial, eigenvalue_ratio_period

__all__ = ["real_root_count", "real_ratio_period", "ratio_period"]


def _sign_changes(signs: list[int]) -> int:
    signs = [s for s in signs if s != 0]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def real_root_count(g: flint.fmpq_poly) -> int:
    """Number of distinct real roots of a nonzero polynomial (Sturm's theorem, exact).

    Examples
    --------
    >>> real_root_count(flint.fmpq_poly([-2, 0, 1])), real_root_count(flint.fmpq_poly([1, 0, 1]))
    (2, 0)
    """
    g = flint.fmpq_poly(g)
    if g.is_zero():
        raise ValueError("real_root_count of the zero polynomial")
    g = g / g.gcd(g.derivative()) if g.degree() > 0 else g       # distinct roots only
    chain = [g, g.derivative()]
    while not chain[-1].is_zero() and chain[-1].degree() > 0:
        checkpoint()
        chain.append(-(chain[-2] % chain[-1]))
    chain = [p for p in chain if not p.is_zero()]
    lead = [1 if p.leading_coefficient() > 0 else -1 for p in chain]
    at_plus = _sign_changes(lead)
    at_minus = _sign_changes([s if p.degree() % 2 == 0 else -s for s, p in zip(lead, chain)])
    return at_minus - at_plus


def _reflect(h: flint.fmpq_poly) -> flint.fmpq_poly:
    """Monic ``h(-x)``."""
    r = flint.fmpq_poly([c if i % 2 == 0 else -c for i, c in enumerate(h.coeffs())])
    return r / r.leading_coefficient()


def real_ratio_period(A: flint.fmpq_mat) -> int | None:
    """``L`` of :func:`verify.exact.periods.eigenvalue_ratio_period` when the spectrum is real, else None.

    Returns
    -------
    int or None
        ``1`` or ``2`` (module docstring), or ``None`` when some eigenvalue is not
        real (then use :func:`verify.exact.periods.eigenvalue_ratio_period`).

    References
    ----------
    ``assump:diagonal``; DESIGN fact 1.
    """
    f = distinct_nonzero_eigenvalue_polynomial(A)
    if f.degree() < 1:
        return 1
    fq = flint.fmpq_poly(f)
    if real_root_count(fq) != fq.degree():
        return None
    _, factors = fq.factor()
    monic = [g / g.leading_coefficient() for g, _ in factors]
    reflected = {tuple(_reflect(g).coeffs()) for g in monic}
    return 2 if any(tuple(g.coeffs()) in reflected for g in monic) else 1


def ratio_period(A: flint.fmpq_mat) -> int:
    """The eigenvalue-ratio period: :func:`real_ratio_period` when it applies, else :mod:`verify.exact.periods`.

    Same value as :func:`verify.exact.periods.eigenvalue_ratio_period` (tested).

    Examples
    --------
    >>> from verify.exact.matrices import exact_matrix
    >>> ratio_period(exact_matrix([[2, 0, 0], [0, 0, -2], [0, 2, 0]]))     # 2, 2i, -2i (not real)
    4
    """
    L = real_ratio_period(A)
    return eigenvalue_ratio_period(A) if L is None else L
