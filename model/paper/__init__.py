"""Section V of the paper, recomputed: the numbers, the runs, the figures and the report.

Layer: the top of :mod:`model`.  Modules: :mod:`model.paper.section_v`,
:mod:`model.paper.plotting`, :mod:`model.paper.report`; the committed designs of the
"beyond the paper" section are in ``model/paper/data``.
"""

__all__: list[str] = []
