"""dosbench properties: public Hypothesis strategies and property checks.

Layer: ``properties`` (top); may import ``model`` and ``verify``.  Hypothesis is
imported only by :mod:`properties.strategies`.
"""

__all__: list[str] = []
