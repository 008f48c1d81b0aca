"""The actuation channel, exact: reachability, controllability, detectability and
stabilizability when control packets are lost (a lost packet applies ``u = 0``).

Layer: above :mod:`verify.worsttime` and :mod:`verify.decision`; below :mod:`verify.certify`
(which imports nothing of this package: its checks are independent).  Modules:
:mod:`verify.actuation.decide` (the verdicts and ``max_varpi``, through the dual
``(A^{-T}, B^T)`` on the invertible part and an exact search on the nilpotent part),
:mod:`verify.actuation.worst_time` (the worst time to reach or to steer to zero),
:mod:`verify.actuation.automaton` (reachability and controllability under a finite DoS automaton
or the duration bound, with or without a frequency bound, singular ``A`` included: a search
over the subspace reached and the model's state), :mod:`verify.actuation.threshold` (the exact
duration threshold ``ν_d*`` of a singular ``A``: the invertible part's and the nilpotent
windows' minimum mean loss cycle), :mod:`verify.actuation.duration` (detectability and
stabilizability under the duration bound), :mod:`verify.actuation.detect_automaton`
(detectability under a finite DoS automaton), :mod:`verify.actuation.stab_automaton`
(stabilizability under a finite DoS automaton) and :mod:`verify.actuation.structure_document`
(the document of ``dosbench structure``, which puts the actuation facts beside the sensor
channel's).  The proofs:
the explanation page *The actuation channel*.
"""

__all__: list[str] = []
