"""dosbench: an exact verification bench for networked control under DoS attacks and output
quantization (Wakaiki, Cetinkaya, Ishii).

The front door.  ``import dosbench`` gives the bench's main queries, each taking a system as a
name of an example, a system file, a :class:`System`, the matrices (lists, numpy arrays, SymPy
matrices whose symbols are parameters) or a discrete-time ``control.StateSpace``:

* exact (from :mod:`verify`): :func:`load_system`, :func:`decide`, :func:`max_varpi`,
  :func:`worst_case_time`, :func:`structure` (:func:`structure_document`: the dict that
  ``dosbench structure --json`` prints), :func:`check_certificate`,
  :func:`symbolic_observability_matrix`, :func:`generic_rank`, :func:`exceptional_set`,
  :func:`decide_family`;
* float (from :mod:`model`): :func:`simulate`, :func:`thresholds`, :func:`design`, :func:`map`,
  :func:`jsr` (a certified CJSR interval), :func:`stability` (the loop without quantization under DoS).

Layer: the top, above :mod:`properties`, :mod:`model` and :mod:`verify`; the command line
(:mod:`dosbench.cli`) lives here too, and so do the assertion helpers for hand-written tests
(:mod:`dosbench.testing`) and the pytest plugin that runs the claims of ``dosbench_*.toml``
spec files as tests (:mod:`dosbench.pytest_plugin`).  Every query is loaded on first use (PEP 562), so
``import dosbench`` and the ``dosbench`` command stay light.

Examples
--------
>>> import dosbench
>>> dosbench.decide(dosbench.load_system("circulant4"), varpi=1).verdict
'not_observable'
>>> dosbench.worst_case_time(dosbench.load_system("batch_reactor"), 1).worst_case_time
4

References
----------
M. Wakaiki, A. Cetinkaya, H. Ishii, *Stabilization of networked control systems under DoS
attacks and output quantization* (labels such as ``eq:Obs_matrix_DoS`` refer to that paper's
source).
"""

from __future__ import annotations

from verify.runtime.lazy import lazy_front_door

__version__ = "0.1.0"

#: Each name of the front door and the module that defines it (``name -> (module, attribute)``).
_HOME = {
    # exact
    "System": ("verify.systems.system", "System"),
    "load_system": ("verify.systems.files", "load_system"),
    "ParametricSystem": ("verify.systems.parametric", "ParametricSystem"),
    "DosConstraints": ("verify.dos.models", "DosConstraints"),
    "decide": ("verify.decision.decide", "decide"),
    "max_varpi": ("verify.decision.decide", "max_varpi"),
    "Decision": ("verify.decision.decide", "Decision"),
    "worst_case_time": ("verify.worsttime.explore", "worst_case_time"),
    "WorstCaseResult": ("verify.worsttime.explore_result", "WorstCaseResult"),
    "structure": ("verify.observability.structure", "eigenvalue_structure"),
    "structure_document": ("verify.actuation.structure_document", "structure_document"),
    "check_certificate": ("verify.certify.certificate", "check_certificate"),
    "symbolic_observability_matrix": ("verify.symbolic.matrices", "symbolic_observability_matrix"),
    "generic_rank": ("verify.symbolic.elimination", "generic_rank"),
    "exceptional_set": ("verify.symbolic.exceptional", "exceptional_set"),
    "decide_family": ("verify.family.decide", "decide_family"),
    "FamilyDecision": ("verify.family.decide", "FamilyDecision"),
    # float
    "simulate": ("model.simulation", "simulate_system"),
    "thresholds": ("model.sufficient", "thresholds"),
    "design": ("model.design.query", "run_design"),
    "map": ("model.map.run", "run_map"),
    "jsr": ("model.stability.search", "certified_jsr"),
    "stability": ("model.stability.loop", "stability"),
    # errors
    "DosbenchError": ("verify.runtime.errors", "DosbenchError"),
    "InputError": ("verify.runtime.errors", "InputError"),
    "BudgetExhausted": ("verify.runtime.errors", "BudgetExhausted"),
}

__all__ = sorted(_HOME)


__getattr__, __dir__ = lazy_front_door(globals(), _HOME)
