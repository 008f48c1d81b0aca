"""Coder design: search a transform R (and observer gain L) with a certified bound.

Layer: above :mod:`model.control`.  Modules: :mod:`model.design.coder` (problem, objective,
search, certificate, design files, coder resolution, tightness; its names are handed on
here), :mod:`model.design.certified_bounds` (the rigorous enclosures) and
:mod:`model.design.query` (:func:`~model.design.query.run_design`, the whole design as one call).

The package is callable: ``model.design(system, scheme, N=...)`` is
:func:`model.design.query.run_design` (:mod:`model._callable`).
"""

from model._callable import make_callable
from model.design.coder import *  # noqa: F401,F403
from model.design.coder import __all__ as _names
from model.design.query import DesignRun, prepare_design, run_design

__all__ = list(_names) + ["run_design", "prepare_design", "DesignRun"]

make_callable(__name__, run_design)
