"""dosbench exact side: rationals, exact matrices and subspaces, observability,
the decision procedure, DoS automata, certificates, and the ``dosbench`` CLI.

Layer: ``verify`` (exact).  Imports python-flint eagerly; sympy, numpy and
python-control only lazily, inside the functions that convert to them.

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
from verify.symbolic import ParametricSystem, exceptional_set, symbolic_matrix

__version__ = "0.1.0"

__all__ = [
    "BudgetExhausted", "DimensionError", "DosbenchError", "InputError", "InvalidArgument",
    "NotObservableError", "ParseError", "SystemFileError",
    "exact_matrix", "parse_rational", "Subspace", "System", "load_system",
    "generalized_observability_matrix", "sigma_observability_matrix", "is_observable",
    "observability_index", "unobservable_subspace",
    "decide", "max_varpi", "Decision", "Certificate", "check_certificate",
    "ParametricSystem", "symbolic_matrix", "exceptional_set",
]
