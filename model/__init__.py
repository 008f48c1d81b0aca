"""dosbench model side: plant, gains, attackers, coders, simulator, Section V.

The DoS constraints and their one convention (``σ = 1`` received) are defined in
:mod:`verify.dos`; :mod:`model.dos` holds the attackers.  Modules: :mod:`model.floats` (the one door from
exact numbers to float64), :mod:`model.plant`,
:mod:`model.transforms`, :mod:`model.conditions` (the symbol table of the paper's
growth constants), :mod:`model.quantizer`, :mod:`model.coders`, :mod:`model.dos`,
:mod:`model.simulate`, :mod:`model.tightness`, :mod:`model.section_v`,
:mod:`model.plotting`, :mod:`model.report`, :mod:`model.design` (coder design search) and
:mod:`model.certified_bounds` (its rigorous certification).

Layer: ``model`` (float side).  May import ``verify`` (exact helpers, system files,
the DoS constraints, the zoom-out bounds); never :mod:`properties`.  Heavy packages
(python-control, matplotlib, scipy) are imported lazily inside the functions that need
them, so importing :mod:`model` stays cheap.

The embedded example systems live in :mod:`verify.data`, next to their loader.
"""

__all__: list[str] = []
