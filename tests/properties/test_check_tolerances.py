"""The property checks refuse a negative or NaN ``rtol`` instead of reporting false violations.

Before, ``check_update_rule(record, cfg, rtol=-0.5)`` on a correct Section V run reported
``eq:E_diff_equation`` violated with ``E_R == expected``, and ``rtol=nan`` made every check of
:func:`check_lemma_invariants` fail.
"""

import pytest

from properties import checks
from verify.runtime.errors import InputError


@pytest.fixture(scope="module")
def run():
    import model.control.coders
    import model.control.plant
    import model.control.simulate
    import verify.systems.files

    design = model.control.plant.design_gains(verify.systems.files.load_system("batch_reactor"))
    cfg = model.control.coders.make_coders(design, "estimate-contractive", 71, zoom_out=True)
    record = model.control.simulate.simulate(cfg, [0.01, 0, 0, 0], sigma="1101100111", steps=10)
    return record, cfg


CALLS = {
    "check_error_bound": lambda r, c, tol: checks.check_error_bound(r, c, rtol=tol),
    "check_dos_error_growth": lambda r, c, tol: checks.check_dos_error_growth(r, c, rtol=tol),
    "check_update_rule": lambda r, c, tol: checks.check_update_rule(r, c, rtol=tol),
    "check_representation": lambda r, c, tol: checks.check_representation(r, c, rtol=tol),
    "check_geometric_decay": lambda r, c, tol: checks.check_geometric_decay(
        r, c, duration=(2, "1/4"), rtol=tol),
    "check_quantizer_bound": lambda r, c, tol: checks.check_quantizer_bound(r, c, rtol=tol),
    "check_zoom_out_bound": lambda r, c, tol: checks.check_zoom_out_bound(r, rtol=tol),
    "check_lemma_invariants": lambda r, c, tol: checks.check_lemma_invariants(
        r, c, duration=(2, "1/4"), rtol=tol),
}


@pytest.mark.parametrize("name", sorted(CALLS))
def test_the_record_holds_with_a_meaningful_rtol(run, name):
    record, cfg = run
    assert CALLS[name](record, cfg, checks.RTOL) == []
    assert CALLS[name](record, cfg, "1e-9") == []


@pytest.mark.parametrize("name", sorted(CALLS))
@pytest.mark.parametrize("tol, match", [
    (-0.5, r"rtol must be >= 0, got -0.5"),
    (-1e-12, r"rtol must be >= 0"),
    (float("nan"), r"rtol: expected a finite number, got nan"),
    (None, r"rtol: expected a number"),
])
def test_a_meaningless_rtol_is_refused(run, name, tol, match):
    record, cfg = run
    with pytest.raises(InputError, match=match):
        CALLS[name](record, cfg, tol)
