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

from hypothesis import HealthCheck, settings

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
