"""Runtime services of the bench: errors, time and memory budgets, the watchdog, progress, files.

Layer: the bottom of ``verify``; imports the standard library and nothing above it.
Modules: :mod:`verify.runtime.errors` (the one error hierarchy), :mod:`verify.runtime.budget`
(deadlines, memory budget), :mod:`verify.runtime.watchdog` (hard time limits in a forked
child), :mod:`verify.runtime.parallel` (independent tasks on every core),
:mod:`verify.runtime.progress` (progress bars), :mod:`verify.runtime.io` (the strict
JSON/TOML readers and the one atomic writer).
"""

__all__: list[str] = []
