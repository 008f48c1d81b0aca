"""The design problem and its limits (``model.design.problem``)."""

from __future__ import annotations

import numpy as np
import pytest

from model.design.problem import data_rate_limit
from oracles.sups import frac_matrix

N71 = 71


def test_data_rate_limit_matches_the_eigenvalues(reactor):
    r = data_rate_limit(reactor.A, 2, N=N71, nu_d="0.5")
    lam = np.abs(np.linalg.eigvals(np.array([[float(v) for v in row] for row in frac_matrix(reactor.A)])))
    bits = float(np.sum(np.log2(lam[lam >= 1])))
    assert abs(r.unstable_bits - bits) < 1e-12
    assert abs(r.nu_d_limit - (1 - bits / (2 * np.log2(71)))) < 1e-12
    assert r.nu_d_limit == pytest.approx(0.9518, abs=1e-4)
    assert abs(r.N_min - 2 ** (bits / (0.5 * 2))) < 1e-9


def test_zoom_out_limits_are_the_exact_theorems(coro, general):
    from verify.dos.consecutive import zoom_out_bounds

    fd, d = zoom_out_bounds(2)
    assert coro.to_json()["zoom_out_limits"] == {"eta": 2, "thm:DoS_duration": float(d.nu_d_intercept),
                                                 "thm:DoS_frequency_duration": None,
                                                 "general": {"nu_d": 1.0, "nu_d_threshold": "1"}}
    limits = general.to_json()["zoom_out_limits"]        # estimate-general at nu_f = 0
    assert limits["thm:DoS_frequency_duration"] == float(fd.nu_d_intercept) == 1.0
