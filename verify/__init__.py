"""dosbench exact side: rationals, exact matrices and subspaces, observability,
the decision procedure, the DoS constraints and automata, certificates and the
worst-time searches.

Layer: ``verify`` (exact), the bottom: ``verify`` <- ``model`` (float) <- ``properties``
<- ``dosbench`` (the command line :mod:`dosbench.cli` and the front door ``import dosbench``).
``verify`` imports none of the packages above it, at module level or inside a function.
``import verify`` itself imports almost nothing: each name below is loaded on first use
(PEP 562), python-flint with the first exact one; sympy, numpy and python-control only lazily,
inside the functions that convert to them.  Subpackages, top to bottom:
:mod:`verify.family`, :mod:`verify.certify` and :mod:`verify.stability`, :mod:`verify.worsttime`,
:mod:`verify.decision`, :mod:`verify.observability`, :mod:`verify.systems`,
:mod:`verify.symbolic`, :mod:`verify.dos`, :mod:`verify.exact` and :mod:`verify.schemas`,
:mod:`verify.runtime` (import-linter contracts in ``pyproject.toml``).

One definition per idea lives here for the whole bench: the DoS constraints and
their convention (``σ = 1`` received, :mod:`verify.dos.models`), the zoom-out bounds of
``thm:DoS_frequency_duration`` / ``thm:DoS_duration`` (:mod:`verify.dos.consecutive`),
the modes (:mod:`verify.observability.primitives`).

The exact queries a user makes are exported here (``load_system``, ``decide``, ``max_varpi``,
``worst_case_time``, ``structure`` (and ``structure_document``, what ``dosbench structure --json``
prints), ``generic_rank``, ``symbolic_observability_matrix``,
``exceptional_set``, ``decide_family``; :mod:`dosbench` exports them again with the float
queries of :mod:`model`), each taking
lists, numpy arrays, SymPy matrices (symbols for parameters), a ``verify.System`` or a
discrete-time ``control.StateSpace`` (:mod:`verify.systems.inputs`).

>>> import sympy, verify
>>> k = sympy.Symbol("k")
>>> A, C = sympy.Matrix([[0, 1], [-1, k]]), sympy.Matrix([[1, 0]])
>>> verify.exceptional_set(verify.symbolic_observability_matrix(A, C, [0, 2]))
ExceptionalSet(generic rank 2 of 2x2 over Q(k); exceptional: k = 0 (rank 1))
>>> verify.decide(verify.load_system("circulant4"), varpi=1).verdict
'not_observable'
>>> verify.worst_case_time(verify.load_system("batch_reactor"), 1).worst_case_time
4

References
----------
M. Wakaiki, A. Cetinkaya, H. Ishii, *Stabilization of networked control systems
under DoS attacks and output quantization* (labels such as ``eq:Obs_matrix_DoS``
refer to that paper's source).
"""


from verify.runtime.lazy import lazy_front_door

__version__ = "0.1.0"

# Every name of the front door is loaded on first use (PEP 562), so ``import verify`` costs
# little: reading a system file or a spec (the pytest plugin's collection, ``dosbench check``)
# imports what it uses and not the decision, the certificate checkers or SymPy bridges.
_LAZY = {
    "check_certificate": ("verify.certify.certificate", "check_certificate"),
    "DosConstraints": ("verify.dos.models", "DosConstraints"),
    "Violation": ("verify.dos.models", "Violation"),
    "exact_matrix": ("verify.exact.matrices", "exact_matrix"),
    "parse_rational": ("verify.exact.numbers", "parse_rational"),
    "Subspace": ("verify.exact.subspaces", "Subspace"),
    "Certificate": ("verify.decision.decide", "Certificate"),
    "Decision": ("verify.decision.decide", "Decision"),
    "decide": ("verify.decision.decide", "decide"),
    "max_varpi": ("verify.decision.decide", "max_varpi"),
    "generalized_observability_matrix": ("verify.observability.primitives",
                                         "generalized_observability_matrix"),
    "is_observable": ("verify.observability.primitives", "is_observable"),
    "observability_index": ("verify.observability.primitives", "observability_index"),
    "sigma_observability_matrix": ("verify.observability.primitives", "sigma_observability_matrix"),
    "unobservable_subspace": ("verify.observability.primitives", "unobservable_subspace"),
    "structure": ("verify.observability.structure", "eigenvalue_structure"),
    "structure_document": ("verify.actuation.structure_document", "structure_document"),
    "BudgetExhausted": ("verify.runtime.errors", "BudgetExhausted"),
    "DimensionError": ("verify.runtime.errors", "DimensionError"),
    "DosbenchError": ("verify.runtime.errors", "DosbenchError"),
    "InputError": ("verify.runtime.errors", "InputError"),
    "InvalidArgument": ("verify.runtime.errors", "InvalidArgument"),
    "NotObservableError": ("verify.runtime.errors", "NotObservableError"),
    "ParseError": ("verify.runtime.errors", "ParseError"),
    "SystemFileError": ("verify.runtime.errors", "SystemFileError"),
    "exceptional_set": ("verify.symbolic.exceptional", "exceptional_set"),
    "generic_rank": ("verify.symbolic.elimination", "generic_rank"),
    "symbolic_matrix": ("verify.symbolic.matrices", "symbolic_matrix"),
    "symbolic_observability_matrix": ("verify.symbolic.matrices", "symbolic_observability_matrix"),
    "System": ("verify.systems.system", "System"),
    "load_system": ("verify.systems.files", "load_system"),
    "ParametricSystem": ("verify.systems.parametric", "ParametricSystem"),
    "worst_case_time": ("verify.worsttime.explore", "worst_case_time"),
    "WorstCaseResult": ("verify.worsttime.explore_result", "WorstCaseResult"),
    "decide_family": ("verify.family.decide", "decide_family"),
    "FamilyDecision": ("verify.family.decide", "FamilyDecision"),
    "family_of": ("verify.systems.inputs", "family_of"),
}

#: The subpackages, importable as attributes (``verify.exact.numbers`` after ``import verify``).
_SUBPACKAGES = ("actuation", "certify", "decision", "dos", "exact", "family", "observability",
                "runtime", "schemas", "stability", "symbolic", "systems", "worsttime")


__getattr__, __dir__ = lazy_front_door(globals(), _LAZY, _SUBPACKAGES)

__all__ = [
    "BudgetExhausted", "DimensionError", "DosbenchError", "InputError", "InvalidArgument",
    "NotObservableError", "ParseError", "SystemFileError",
    "exact_matrix", "parse_rational", "Subspace", "System", "load_system",
    "generalized_observability_matrix", "sigma_observability_matrix", "is_observable",
    "observability_index", "unobservable_subspace",
    "decide", "max_varpi", "Decision", "Certificate", "check_certificate",
    "DosConstraints", "Violation",
    "ParametricSystem", "symbolic_matrix", "exceptional_set", "generic_rank",
    "symbolic_observability_matrix", "family_of", "decide_family", "FamilyDecision",
    "worst_case_time", "WorstCaseResult", "structure", "structure_document",
]
