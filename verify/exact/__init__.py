"""Exact primitives: rationals, matrices and subspaces over Q, algebraic numbers, cyclotomic
tests, eigenvalue-ratio periods, primary decomposition.

Layer: above :mod:`verify.runtime`; python-flint, never a float tolerance.  Modules:
:mod:`verify.exact.numbers` (the one strict number parser), :mod:`verify.exact.matrices`,
:mod:`verify.exact.subspaces`, :mod:`verify.exact.algebraic` (real algebraic numbers,
restriction of scalars), :mod:`verify.exact.cyclotomic`, :mod:`verify.exact.periods`,
:mod:`verify.exact.primary`.
"""

__all__: list[str] = []
