"""Modules that are also functions: ``model.design(system, ...)`` beside ``import model.design.coder``.

Layer: :mod:`model`, standard library only.  The four queries of the float side
(:func:`model.simulate`, :func:`model.thresholds`, :func:`model.design`, :func:`model.map`) share
their names with modules (``model.design`` and ``model.map`` are subpackages, ``model.simulate``
and ``model.thresholds`` modules): an attribute ``design`` of :mod:`model` would be replaced by
the subpackage the moment ``model.design.coder`` is imported.  So the module itself is the
query: :func:`make_callable` gives it the class :class:`CallableModule`, whose call runs the
module's query function; everything else about the module stays as it was.

Examples
--------
>>> import sys, types
>>> m = types.ModuleType("demo")
>>> sys.modules["demo"] = m
>>> make_callable("demo", lambda x: 2 * x)
>>> m(21), isinstance(m, types.ModuleType)
(42, True)
>>> del sys.modules["demo"]
"""

from __future__ import annotations

import sys
import types
from typing import Any, Callable

__all__ = ["CallableModule", "make_callable"]


class CallableModule(types.ModuleType):
    """A module whose call runs its query (the function :func:`make_callable` gave it)."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        return self.__dict__["_query"](*args, **kwargs)


def make_callable(module_name: str, query: Callable[..., Any]) -> None:
    """Make the imported module ``module_name`` callable: ``module(...)`` is ``query(...)``."""
    module = sys.modules[module_name]
    module.__class__ = CallableModule
    module._query = query
