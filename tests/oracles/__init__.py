"""Independent naive oracles used by the differential tests (and reusable by other tests).

Layer: tests only.  An oracle here must not import the algorithm it checks: it
uses flint's exact linear algebra directly and the definitions, never the theory.
"""

from .brute_force import (brute_force_decide, brute_force_unresolved_prefix,
                          brute_force_worst_time)

__all__ = ["brute_force_decide", "brute_force_worst_time", "brute_force_unresolved_prefix"]
