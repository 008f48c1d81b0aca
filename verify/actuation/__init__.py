"""The actuation channel, exact: reachability, controllability, detectability and
stabilizability when control packets are lost (a lost packet applies ``u = 0``).

Layer: above :mod:`verify.worsttime` and :mod:`verify.decision`; below :mod:`verify.certify`
(which imports nothing of this package: its checks are independent).  Modules:
:mod:`verify.actuation.decide` (the verdicts and ``max_varpi``, through the dual
``(A^{-T}, B^T)`` on the invertible part and an exact search on the nilpotent part) and
:mod:`verify.actuation.worst_time` (the worst time to reach or to steer to zero),
:mod:`verify.actuation.duration` (detectability and stabilizability under the duration bound)
and :mod:`verify.actuation.automaton` (detectability under a finite DoS automaton).  The proofs:
the explanation page *The actuation channel*.
"""

__all__: list[str] = []
