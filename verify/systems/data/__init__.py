"""Embedded example systems (package data: one TOML file per system).

Layer: data of ``verify``, next to the loader :mod:`verify.systems.files`; load them by
name with :func:`verify.systems.files.load_system` (``dosbench systems`` lists them).
"""

__all__: list[str] = []
