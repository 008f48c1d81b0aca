"""The one check of a tolerance: a slack >= 0, a target width in (0, 1), always a finite number."""

from fractions import Fraction

import pytest
from hypothesis import given, strategies as st

from verify.exact.numbers import check_tolerance
from verify.runtime.errors import InputError, ParseError


@given(st.fractions(min_value=0, max_value=10) | st.floats(0, 10))
def test_a_slack_is_any_finite_number_at_least_zero(value):
    assert check_tolerance(value) == Fraction(repr(value)) if isinstance(value, float) \
        else check_tolerance(value) == value


@given(st.fractions(min_value=Fraction(1, 10 ** 9), max_value=Fraction(999, 1000)))
def test_a_target_width_is_in_the_open_unit_interval(value):
    assert check_tolerance(value, "tol", target_width=True) == value


@pytest.mark.parametrize("value, target_width, error, match", [
    (-1e-9, False, InputError, r"rtol must be >= 0, got -1e-09"),
    (Fraction(-1, 3), False, InputError, r"rtol must be >= 0"),
    (float("nan"), False, ParseError, r"rtol: expected a finite number, got nan"),
    (float("inf"), False, ParseError, r"rtol: expected a finite number"),
    (None, False, ParseError, r"rtol: expected a number, got NoneType"),
    (True, False, ParseError, r"rtol: expected a number, got the boolean"),
    ("tiny", False, ParseError, r"rtol: expected a number"),
    (0, True, InputError, r"rtol must be in \(0, 1\), got 0"),
    (1, True, InputError, r"must be in \(0, 1\)"),
    ("-1/2", True, InputError, r"must be in \(0, 1\), got '-1/2'"),
    (float("nan"), True, ParseError, r"expected a finite number"),
])
def test_a_tolerance_that_means_nothing_is_refused(value, target_width, error, match):
    with pytest.raises(error, match=match):
        check_tolerance(value, target_width=target_width)


def test_zero_slack_compares_exactly():
    assert check_tolerance(0) == 0
