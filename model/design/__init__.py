"""Coder design: search a transform R (and observer gain L) with a certified bound.

Layer: above :mod:`model.control`.  Modules: :mod:`model.design.coder` (problem, objective,
search, certificate, design files, coder resolution, tightness; its names are handed on
here) and :mod:`model.design.certified_bounds` (the rigorous enclosures).
"""

from model.design.coder import *  # noqa: F401,F403
from model.design.coder import __all__ as _names

__all__ = list(_names)
