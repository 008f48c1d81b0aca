"""dosbench model side: plant, gains, DoS models and attackers, coders, simulator.

Layer: ``model`` (float side).  May import ``verify`` for exact helpers and system
files.  Heavy packages (python-control, matplotlib, scipy) are imported lazily
inside the functions that need them, so importing :mod:`model` stays cheap.

The embedded example systems live in :mod:`verify.data`, next to their loader.
"""

__all__: list[str] = []
