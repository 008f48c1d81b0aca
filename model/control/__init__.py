"""The closed loop in floats: plant and gains, transforms R, quantizer, coders, attackers,
simulator, the paper's sufficient conditions and the tightness bisection.

Layer: the bottom of :mod:`model`; imports :mod:`verify`.  Modules:
:mod:`model.control.floats` (the one door from exact numbers to float64),
:mod:`model.control.plant`, :mod:`model.control.transforms`,
:mod:`model.control.quantizer`, :mod:`model.control.coders`,
:mod:`model.control.attackers`, :mod:`model.control.batch_attackers`,
:mod:`model.control.simulate`, :mod:`model.control.conditions`,
:mod:`model.control.tightness`.
"""

__all__: list[str] = []
