"""Coder design: the ``R`` (and observer gain ``L``) that tolerates the most DoS, certified.

Layer: ``model``.  This module hands on the names of the modules that do the work, one idea
each (import from here or from them):

* :mod:`model.design.problem` -- the design problem (:func:`design_problem`), the
  data-rate limit (:func:`data_rate_limit`), the spectral ceiling and the zoom-out limits;
* :mod:`model.design.objective` -- a candidate's float constants and the objective
  (:func:`objective_value`), the paper's choice (:func:`paper_constants`);
* :mod:`model.design.search` -- the multi-start search (:func:`run_search`);
* :mod:`model.design.certificate` -- the verdict (:func:`finish_design`,
  :func:`design_coder`, :func:`certify_design`, :class:`CoderDesign`, :class:`NoDesign`);
* :mod:`model.design.files` -- the TOML design file (:func:`design_file_text`,
  :func:`load_design_file`, :func:`load_observer_gain`);
* :mod:`model.design.resolve` -- the coder a command runs (:func:`resolve_coder`);
* :mod:`model.design.tightness` -- where the designed coder stops converging
  (:func:`design_tightness`).

References
----------
``eq:normcond_all``, ``eq:theta_def_all``, ``thm:state_conv`` (``eq:N_cond``,
``eq:DoS_cond``), ``sec:Choice_of_R``, ``eq:R_ALC_cond``, ``coro:simle_case``
(``eq:N_cond_coro``, ``eq:DoS_cond_coro``) and the remarks after it,
``thm:state_conv_origin``, ``coro:simle_case_origin``, ``assump:odd``,
``eq:R_choice_ex1``, ``eq:R_choice_ex2``, Section V.

Examples
--------
>>> from verify.systems.files import load_system
>>> p = design_problem(load_system("batch_reactor"), "estimate-contractive", N=71)
>>> p.objective, p.size, p.free, round(paper_value(p), 4)
('nu_d', 4, 'R', 0.1064)
>>> round(data_rate_limit(p.exact["A"], 2, N=71).nu_d_limit, 4)
0.9518
"""

from __future__ import annotations

from model.design import certificate, files, objective, problem, resolve, search, tightness
from model.design.certificate import *  # noqa: F401,F403
from model.design.files import *  # noqa: F401,F403
from model.design.objective import *  # noqa: F401,F403
from model.design.problem import *  # noqa: F401,F403
from model.design.resolve import *  # noqa: F401,F403
from model.design.search import *  # noqa: F401,F403
from model.design.tightness import *  # noqa: F401,F403

# The private helpers stay importable from here (model.paper.section_v and the tests import some).
from model.design.certificate import (  # noqa: F401
    _exact_R, _float_constants_json, _guarantees, _matrix_json, _paper_json)
from model.design.files import _exact_rows, _float_rows, _toml_scalar  # noqa: F401
from model.design.objective import (  # noqa: F401
    _INFEASIBLE, _MAX_SUP_TERMS, _SUP_RTOL, _critical_N, _Evaluator, _independent, _norm_smooth,
    _smooth_gradient, _smooth_max, _smooth_norm_grad, _Spectral)
from model.design.problem import _gains_exact, _spectrally_infeasible  # noqa: F401
from model.design.resolve import _agree  # noqa: F401
from model.design.search import (  # noqa: F401
    _DE_WIDTH, _HYBRID_POLISH, _MAX_RESTARTS, _RESTART_GAIN, _SMOOTH_TAUS, _Chart, _chart_gradient,
    _differential_evolution, _EvalBudget, _lbfgsb_smooth, _nelder_mead, _realify, _run_starts,
    _single_threaded_blas, _start_points, _Tracker)
from model.control.simulate import SECTION_V_X0 as _SECTION_V_X0  # noqa: F401
from model.design.tightness import _TIGHT_PI_D, _TIGHT_PI_F, _zoom_out_cap  # noqa: F401

__all__ = [*problem.__all__, *objective.__all__, *search.__all__, *certificate.__all__, *files.__all__,
           *resolve.__all__, *tightness.__all__]
