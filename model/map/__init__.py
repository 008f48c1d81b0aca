"""Conservatism maps: the paper's bounds, the closed loop's empirical thresholds and the
data-rate limit over a grid of quantization levels and DoS frequencies.

Layer: above :mod:`model.design`.  Modules: :mod:`model.map.conservatism` (plan, points,
tables) and :mod:`model.map.plots`.
"""

__all__: list[str] = []
