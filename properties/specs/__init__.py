"""Example ``dosbench check`` specs (package data)."""

__all__: list[str] = []
