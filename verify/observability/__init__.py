"""Observability under DoS, decided exactly: the primitives, the decision under at most varpi
losses, the search at scale, the eigenvalue structure, worst-case times, the duration and
frequency model, finite DoS automata.

Layer: above :mod:`verify.dos`, :mod:`verify.systems` and :mod:`verify.exact`.  Modules:
:mod:`verify.observability.primitives` (observability matrices, unobservable subspaces,
modes; its names are handed on here), :mod:`verify.observability.decide`,
:mod:`verify.observability.scale`, :mod:`verify.observability.structure`,
:mod:`verify.observability.explore` (worst-case times; with
:mod:`verify.observability.explore_state`, :mod:`verify.observability.essential`,
:mod:`verify.observability.explore_layers`, :mod:`verify.observability.explore_modp`,
:mod:`verify.observability.explore_result`), :mod:`verify.observability.duration`,
:mod:`verify.observability.region`, :mod:`verify.observability.automaton`.
"""

from verify.observability.primitives import *  # noqa: F401,F403
from verify.observability.primitives import __all__ as _names

__all__ = list(_names)
