"""dosbench exact side: rationals, exact matrices and subspaces, observability,
the decision procedure, the DoS constraints and automata, certificates, and the
``dosbench`` CLI.

Layer: ``verify`` (exact), the bottom of ``verify`` <- ``model`` (float) <-
``properties``.  Imports python-flint eagerly; sympy, numpy and python-control
only lazily, inside the functions that convert to them.

**The CLI is the only part of verify that imports upward.**  ``verify/cli.py`` and
``verify/commands/`` are the front door: a command may import :mod:`model` and
:mod:`properties`.  No other module of ``verify`` imports either of them, at module
level or inside a function (checked by ``tests/test_layers.py``, which also checks
that :mod:`model` never imports :mod:`properties`).

One definition per idea lives here for the whole bench: the DoS constraints and
their convention (``σ = 1`` received, :mod:`verify.dos`), the zoom-out bounds of
``thm:DoS_frequency_duration`` / ``thm:DoS_duration`` (:mod:`verify.consecutive`),
the modes (:mod:`verify.observability`).

References
----------
M. Wakaiki, A. Cetinkaya, H. Ishii, *Stabilization of networked control systems
under DoS attacks and output quantization* (labels such as ``eq:Obs_matrix_DoS``
refer to that paper's source).
"""

from verify.errors import (BudgetExhausted, DimensionError, DosbenchError, InputError,
                           InvalidArgument, NotObservableError, ParseError, SystemFileError)
from verify.matrices import exact_matrix
from verify.numbers import parse_rational
from verify.observability import (generalized_observability_matrix, is_observable,
                                  observability_index, sigma_observability_matrix,
                                  unobservable_subspace)
from verify.subspaces import Subspace
from verify.systems import System, load_system
# ``verify.decide`` is the function (as the API names it); the module stays
# importable with ``from verify.decide import ...`` (avoid ``import verify.decide as m``).
from verify.certificates import check_certificate
from verify.decide import Certificate, Decision, decide, max_varpi
from verify.dos import DosConstraints, Violation
from verify.symbolic import ParametricSystem, exceptional_set, symbolic_matrix

__version__ = "0.1.0"

__all__ = [
    "BudgetExhausted", "DimensionError", "DosbenchError", "InputError", "InvalidArgument",
    "NotObservableError", "ParseError", "SystemFileError",
    "exact_matrix", "parse_rational", "Subspace", "System", "load_system",
    "generalized_observability_matrix", "sigma_observability_matrix", "is_observable",
    "observability_index", "unobservable_subspace",
    "decide", "max_varpi", "Decision", "Certificate", "check_certificate",
    "DosConstraints", "Violation",
    "ParametricSystem", "symbolic_matrix", "exceptional_set",
]
