"""Matrices over Q(p): generic ranks by fraction-free elimination, points of a family, exceptional
sets.

Layer: above :mod:`verify.dos` and :mod:`verify.exact` (whose :mod:`verify.exact.expressions`
parses parameter expressions exactly); :mod:`verify.systems.parametric` builds the families on
it.  Modules: :mod:`~verify.symbolic.parameters` (the box), :mod:`~verify.symbolic.matrices`
(matrices over Q(p), polynomial forms), :mod:`~verify.symbolic.elimination` (generic ranks, gcds
of minors), :mod:`~verify.symbolic.points` (points, evaluation, ranks at a point) and
:mod:`~verify.symbolic.exceptional` (exceptional sets), which hands on the names of the others;
they are all handed on here, so ``from verify.symbolic import exceptional_set`` keeps working.
"""

from verify.symbolic.exceptional import *  # noqa: F401,F403
from verify.symbolic.exceptional import __all__ as _names

__all__ = list(_names)
