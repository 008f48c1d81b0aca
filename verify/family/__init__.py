"""Families of plants: the structure of A(p), the conditions where answers can change, the
decision of a whole family, its documents.

Layer: above :mod:`verify.observability` and :mod:`verify.symbolic`.  Module:
:mod:`verify.family.decide` (its names are handed on here).
"""

from verify.family.decide import *  # noqa: F401,F403
from verify.family.decide import __all__ as _names

__all__ = list(_names)
