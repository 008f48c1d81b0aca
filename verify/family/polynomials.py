"""Polynomials of a family's computations: moving them between flint contexts (the parameters with
auxiliary variables ``lambda``, ``omega``, ``u``), their coefficients in one variable, canonical
associates.

Layer: ``verify.family``, the bottom of the subpackage; python-flint only (the canonical
associate of a polynomial is :func:`verify.symbolic.elimination._normalized`).

Examples
--------
>>> ctx = _ctx(("k", _W))
>>> k, w = ctx.gens()
>>> [str(c) for c in _by_power(k * w**2 - 3 * w + k, 1, _ctx(("k",)))]
['k', '-3', 'k']

References
----------
``eq:Obs_matrix_DoS`` (the families whose polynomials these are).
"""

from __future__ import annotations

from typing import Sequence

import flint

__all__: list[str] = []

_L, _W, _U = "_l", "_w", "_u"      # auxiliary variables (parameter names cannot start with _)


def _ctx(names: Sequence[str]) -> flint.fmpz_mpoly_ctx:
    return flint.fmpz_mpoly_ctx.get(tuple(names), "lex")


def _move(f: flint.fmpz_mpoly, target: flint.fmpz_mpoly_ctx, index: Sequence[int | None]) -> flint.fmpz_mpoly:
    """``f`` in another context: variable ``i`` of ``f`` becomes variable ``index[i]`` of ``target``.

    ``index[i] = None`` requires the exponent of variable ``i`` to be 0 in every term.
    """
    width = target.nvars()
    out: dict[tuple, int] = {}
    for monom, c in f.to_dict().items():
        e = [0] * width
        for i, x in enumerate(monom):
            if x:
                j = index[i]
                if j is None:
                    raise ArithmeticError("internal error: dropping a variable that occurs")
                e[j] += x
        key = tuple(e)
        out[key] = out.get(key, 0) + int(c)
    return target.from_dict({k: v for k, v in out.items() if v})


def _univariate(f: flint.fmpz_mpoly, var: int) -> flint.fmpz_poly:
    """A polynomial in the single variable ``var`` (all others absent) as ``fmpz_poly``."""
    degs = f.degrees()
    coeffs = [0] * (int(degs[var]) + 1 if not f.is_zero() else 1)
    for monom, c in f.to_dict().items():
        if any(x for i, x in enumerate(monom) if i != var):
            raise ArithmeticError("internal error: not univariate")
        coeffs[monom[var]] += int(c)
    return flint.fmpz_poly(coeffs)


def _by_power(f: flint.fmpz_mpoly, var: int, target: flint.fmpz_mpoly_ctx) -> list[flint.fmpz_mpoly]:
    """Coefficients of ``f`` as a polynomial in variable ``var``, in ``target`` (that variable dropped)."""
    deg = int(f.degrees()[var]) if not f.is_zero() else 0
    parts: list[dict] = [{} for _ in range(deg + 1)]
    for monom, c in f.to_dict().items():
        key = tuple(x for i, x in enumerate(monom) if i != var)
        parts[monom[var]][key] = parts[monom[var]].get(key, 0) + int(c)
    return [target.from_dict(p) for p in parts]


def _primitive_poly(p: flint.fmpz_poly) -> flint.fmpz_poly:
    content = flint.fmpz(0)
    for c in p.coeffs():
        content = content.gcd(c)
    if content == 0:
        return p
    if p.leading_coefficient() < 0:
        content = -content
    return flint.fmpz_poly([c // content for c in p.coeffs()])
