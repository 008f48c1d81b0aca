"""Embedded example systems (package data: one TOML file per system).

Load them by name with :func:`verify.systems.load_system`.
"""

__all__: list[str] = []
