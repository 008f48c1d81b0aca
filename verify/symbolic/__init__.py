"""Matrices over Q(p): generic ranks by fraction-free elimination, points of a family, exceptional
sets.

Layer: above :mod:`verify.dos` and :mod:`verify.exact` (whose :mod:`verify.exact.expressions`
parses parameter expressions exactly); :mod:`verify.systems.parametric` builds the families on
it.  Module: :mod:`verify.symbolic.exceptional` (its names are handed on here, so
``from verify.symbolic import exceptional_set`` keeps working).
"""

from verify.symbolic.exceptional import *  # noqa: F401,F403
from verify.symbolic.exceptional import __all__ as _names

__all__ = list(_names)
