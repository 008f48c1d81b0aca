"""Independent checks of what the searches claim: point certificates, families, the duration
model, automata, and the documents that carry them.

Layer: above :mod:`verify.exact`, :mod:`verify.dos` and :mod:`verify.systems`; by contract
(import-linter, ``pyproject.toml``) it imports nothing of the searches it checks.  Modules:
:mod:`verify.certify.point` (certificates and documents of one plant; the dispatcher),
:mod:`verify.certify.family`, :mod:`verify.certify.duration`, :mod:`verify.certify.automaton`.
"""

__all__: list[str] = []
