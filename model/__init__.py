"""dosbench model side: the closed loop in floats, coder design, conservatism maps, Section V.

Subpackages, bottom to top (an import-linter contract in ``pyproject.toml``):
:mod:`model.control` (plant and gains, transforms, quantizer, coders, attackers, simulator,
the paper's sufficient conditions, the tightness bisection), :mod:`model.design` (coder design
and its certified bounds), :mod:`model.paper` (Section V: numbers, runs, figures, report),
:mod:`model.map` (conservatism maps).  The DoS constraints and their one convention
(``σ = 1`` received) are defined in :mod:`verify.dos`; :mod:`model.control.attackers` holds
the attackers.

Layer: ``model`` (float side).  May import ``verify`` (exact helpers, system files,
the DoS constraints, the zoom-out bounds); never :mod:`properties`.  Heavy packages
(python-control, matplotlib, scipy) are imported lazily inside the functions that need
them, so importing :mod:`model` stays cheap.

The embedded example systems live in :mod:`verify.systems.data`, next to their loader.
"""

from verify.runtime._moved import install as _install_moved

__all__: list[str] = []

#: Modules of the flat layout before the subpackages (issue 23), importable by their old
#: names for one release, with a DeprecationWarning.
MOVED = {
    "model.floats": "model.control.floats", "model.plant": "model.control.plant",
    "model.transforms": "model.control.transforms", "model.quantizer": "model.control.quantizer",
    "model.coders": "model.control.coders", "model.dos": "model.control.attackers",
    "model.batch_attack": "model.control.batch_attackers", "model.simulate": "model.control.simulate",
    "model.conditions": "model.control.conditions", "model.tightness": "model.control.tightness",
    "model.certified_bounds": "model.design.certified_bounds",
    "model.conservatism": "model.map.conservatism", "model.map_plots": "model.map.plots",
    "model.section_v": "model.paper.section_v", "model.report": "model.paper.report",
    "model.plotting": "model.paper.plotting",
}
_install_moved(MOVED)
