"""The decision under at most ϖ consecutive losses, exact, with a certificate either way.

Layer: above :mod:`verify.observability`; below :mod:`verify.worsttime`,
:mod:`verify.family` and :mod:`verify.certify` (which imports nothing of this package).
Modules: :mod:`verify.decision.decide` (the decision, ``max_varpi``),
:mod:`verify.decision.scale` (the residue-set search at scale),
:mod:`verify.decision.first` (the decision's periodic certificate checked against any DoS
model, which the worst-time searches ask before they explore) and
:mod:`verify.decision.periodic_bound` (a certified lower bound on the worst-case time, which
the worst-time search reports when its budget runs out).
"""

__all__: list[str] = []
