"""Test configuration: Hypothesis profiles (registered once, here) and shared fixtures.

Profiles
--------
``ci`` (default)
    derandomized, 30 examples unless a test says otherwise: sized so that the whole
    ``pytest`` run (on both cores, pytest-xdist) stays within 150 s on a 2-core machine.
``thorough``
    many more examples, random seeds; select with ``HYPOTHESIS_PROFILE=thorough``.
"""

import importlib.util
import os
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

# The tests mirror the packages (tests/verify/exact/...) and pytest imports them with
# --import-mode=importlib (pyproject.toml), which leaves sys.path alone: a folder tests/verify
# on sys.path would shadow the package verify.  The oracles are a package of their own,
# imported as ``oracles.*`` from every folder: registered here, from this folder.
_ORACLES = Path(__file__).resolve().parent / "oracles"
if "oracles" not in sys.modules:
    _spec = importlib.util.spec_from_file_location("oracles", _ORACLES / "__init__.py",
                                                   submodule_search_locations=[str(_ORACLES)])
    _module = importlib.util.module_from_spec(_spec)
    sys.modules["oracles"] = _module
    _spec.loader.exec_module(_module)

# Bytecode caches for the suite's own processes: a machine that sets PYTHONDONTWRITEBYTECODE=1
# (this one does) makes every command-line test recompile the package in its child process,
# about 0.15 s of each 0.4 s run.  Caching changes no result; a read-only checkout just skips it.
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
sys.dont_write_bytecode = False

# One BLAS thread per process.  The bench's float matrices are tiny, so OpenBLAS's threads never
# help, and with pytest-xdist on every core a threaded call waits for a core another worker holds:
# measured on a loaded 2-core machine (8 x 8 matrices, default threads -> one thread),
# scipy.linalg.solve_triangular 5.3 ms -> 0.12 ms, scipy.linalg.solve 0.69 -> 0.04 ms,
# numpy.linalg.eigvals 0.44 -> 0.03 ms, scipy.linalg.expm 3.1 -> 0.02 ms.  Set before numpy is
# first imported (nothing has imported it when this file runs); the xdist workers and the
# processes the tests start inherit it; a value set by the caller is kept.  No result changes:
# no test may depend on a float's last bits (tests/ci/float_kernels.sh varies the kernels).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

# the benchmarks and the CI scripts (python tests/benchmarks/bench_x.py, tests/ci/*) are not
# test modules (tests/ci/docs_browser.py needs selenium, from the docs extra)
collect_ignore = ["benchmarks", "ci"]

settings.register_profile(
    "ci",
    max_examples=30,
    derandomize=True,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.register_profile(
    "thorough",
    max_examples=2000,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
