"""Test configuration: Hypothesis profiles (registered once, here) and shared fixtures.

Profiles
--------
``ci`` (default)
    derandomized, sized so that the whole ``pytest`` run stays well within 5 minutes
    on a 2-core machine.
``thorough``
    many more examples, random seeds; select with ``HYPOTHESIS_PROFILE=thorough``.
"""

import os
import sys
from pathlib import Path

from hypothesis import HealthCheck, settings

# the tests mirror the packages (tests/verify/exact/...); the oracles are imported as
# ``oracles.*`` from every folder
sys.path.insert(0, str(Path(__file__).resolve().parent))

settings.register_profile(
    "ci",
    max_examples=60,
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
