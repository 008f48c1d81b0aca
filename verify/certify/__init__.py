"""Independent checks of what the searches claim: point certificates, families, the duration
model, automata, and the documents that carry them.

Layer: above :mod:`verify.exact`, :mod:`verify.dos`, :mod:`verify.systems` and
:mod:`verify.schemas`; by contract (import-linter, ``pyproject.toml``) it imports nothing of the
searches it checks.  Modules: :mod:`verify.certify.certificate` (certificates and claims of one
plant, :class:`~verify.certify.certificate.Verdicts`), :mod:`verify.certify.shapes` (document
shapes: the JSON Schemas of :mod:`verify.schemas`, then exact numbers),
:mod:`verify.certify.point` (documents of one plant), :mod:`verify.certify.family` (with
:mod:`verify.certify.family_forms` and :mod:`verify.certify.family_several`),
:mod:`verify.certify.duration`, :mod:`verify.certify.automaton` and the dispatcher
:mod:`verify.certify.documents`.
"""

__all__: list[str] = []
