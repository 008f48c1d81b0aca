"""Families of plants: the structure of A(p), the conditions where answers can change, the
decision of a whole family, its documents.

Layer: above :mod:`verify.observability` and :mod:`verify.symbolic`.  Modules, bottom to top:
:mod:`~verify.family.polynomials` (flint contexts), :mod:`~verify.family.structure` (the generic
structure, Theorem A), :mod:`~verify.family.conditions` (regular points and the conditions,
Theorems B and C), :mod:`~verify.family.documents` (the JSON documents) and
:mod:`~verify.family.decide` (the decision); above it :mod:`~verify.family.actuation` (reachability
and controllability of a family, through the transposed family) and
:mod:`~verify.family.threshold` (the generic ν_d* of a family).
"""

__all__: list[str] = []
