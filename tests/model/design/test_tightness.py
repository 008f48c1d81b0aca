"""Tightness of a designed coder (``model.design.tightness``)."""

from __future__ import annotations

import pytest


def test_tightness_of_the_designed_coder_with_the_zoom_out_cap(coro_RL):
    from model.design.tightness import design_tightness

    assert coro_RL.certified_interval[0] > 0.6          # above the zoom-out cap 1/eta = 1/2
    runs = design_tightness(coro_RL, attackers=("lookahead",), steps=800, iterations=4)
    by_mode = {r["zoom_out"]: r for r in runs}
    out, inside = by_mode[True], by_mode[False]
    bound = coro_RL.certified_interval[0]
    # zoom-out on: guaranteed only below thm:DoS_duration's 1/2, and it stops near there
    assert out["capped"] and out["zoom_out_cap"] == 0.5 and out["guaranteed"] == 0.5
    assert out["bracketed"] and 0.4 < out["empirical_threshold"] < 0.56 < bound
    assert "zoom-out" in out["note"]
    # zoom-in only (|x0| <= E0 = 1): the zoom-in bound is (nearly) tight
    assert not inside["capped"] and inside["E0"] == 1.0
    assert inside["bracketed"] and 0.85 * bound < inside["empirical_threshold"] < 1.15 * bound
    for r in runs:
        assert r["steps"] == 800 and r["attacker"] == "lookahead" and r["variable"] == "nu_d"
        assert r["ratio"] == pytest.approx(r["empirical_threshold"] / r["guaranteed"])
