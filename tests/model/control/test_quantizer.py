"""Box quantizer (model/control/quantizer.py): eq:qe_y, the index map, ties, saturation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, strategies as st

from model.control.quantizer import (box_centre, cells_centre, cells_to_index, check_levels, index_to_cells,
                             overflow, quantize_cells, quantize_index)
from verify.runtime.errors import InputError

SLACK = 1e-12   # relative float slack of the bound (module docstring)


@st.composite
def cube_points(draw, max_dim=3, max_N=9):
    p = draw(st.integers(1, max_dim))
    N = draw(st.integers(1, max_N))
    centre = np.array(draw(st.lists(st.floats(-100, 100), min_size=p, max_size=p)))
    h = draw(st.floats(1e-6, 1e3))
    frac = np.array(draw(st.lists(st.floats(-1, 1), min_size=p, max_size=p)))
    return p, N, centre, h, centre + frac * h


def _naive_boxes(centre, h, N):
    """Oracle: every box as (index, lower corner, upper corner, centre), built by
    enumerating cell tuples in the documented order."""
    p = len(centre)
    w = 2 * h / N
    out = []
    for idx, cells in enumerate(itertools.product(range(N), repeat=p)):
        cells = cells[::-1]          # itertools varies the last slot fastest
        lo = centre - h + np.array(cells) * w
        out.append((lo, lo + w, lo + w / 2))
    return out


@given(cube_points())
def test_bound_eq_qe_y(case):
    p, N, centre, h, y = case
    idx = quantize_index(y, centre, h, N)
    assert 1 <= idx <= N**p
    q = box_centre(idx, centre, h, N, p)
    assert np.max(np.abs(y - q)) <= h / N * (1 + SLACK) + SLACK * np.max(np.abs(centre))


@given(cube_points(max_dim=2, max_N=5))
def test_against_naive_box_enumeration(case):
    p, N, centre, h, y = case
    boxes = _naive_boxes(centre, h, N)
    idx = int(quantize_index(y, centre, h, N))
    lo, hi, mid = boxes[idx - 1]
    tol = SLACK * (h + np.max(np.abs(centre)))
    assert np.all(lo - tol <= y) and np.all(y <= hi + tol)
    np.testing.assert_allclose(box_centre(idx, centre, h, N, p), mid, rtol=0, atol=10 * tol)


@pytest.mark.parametrize("N, p", [(1, 1), (2, 3), (3, 2), (5, 1), (4, 3)])
def test_index_map_is_one_to_one(N, p):
    cells = np.array(list(itertools.product(range(N), repeat=p)))
    idx = cells_to_index(cells, N)
    assert sorted(idx.tolist()) == list(range(1, N**p + 1))
    np.testing.assert_array_equal(index_to_cells(idx, N, p), cells)


def test_ties_and_faces():
    c, h, N = np.zeros(1), 1.0, 4      # cell boundaries at -1, -0.5, 0, 0.5, 1
    assert quantize_cells(np.array([-0.5]), c, h, N).tolist() == [1]   # upper cell
    assert quantize_cells(np.array([0.0]), c, h, N).tolist() == [2]
    assert quantize_cells(np.array([1.0]), c, h, N).tolist() == [3]    # top face
    assert quantize_cells(np.array([-1.0]), c, h, N).tolist() == [0]


@given(st.integers(0, 20), st.floats(-50, 50), st.floats(1e-3, 1e3))
def test_odd_N_maps_the_centre_to_itself(j, c, h):
    N = 2 * j + 1
    centre = np.array([c, -c])
    assert np.array_equal(box_centre(quantize_index(centre, centre, h, N), centre, h, N, 2), centre)


def test_saturation_outside_the_cube():
    c, h, N = np.zeros(2), 1.0, 3
    y = np.array([5.0, -0.1])
    assert bool(overflow(y, c, h))
    assert quantize_cells(y, c, h, N).tolist() == [2, 1]
    assert not bool(overflow(np.array([1.0, -1.0]), c, h))


def test_zero_half_width_and_nan():
    c = np.array([0.3])
    assert box_centre(quantize_index(np.array([7.0]), c, 0.0, 5), c, 0.0, 5, 1).tolist() == [0.3]
    assert quantize_cells(np.array([np.nan]), c, 1.0, 5).tolist() == [2]


def test_vectorized_matches_scalar():
    rng = np.random.default_rng(1)
    y = rng.normal(size=(50, 2))
    c = rng.normal(size=(50, 2))
    h = rng.uniform(0.5, 3, size=50)
    idx = quantize_index(y, c, h, 7)
    for i in range(50):
        assert idx[i] == quantize_index(y[i], c[i], h[i], 7)
    q = box_centre(idx, c, h, 7, 2)
    np.testing.assert_array_equal(q[3], box_centre(idx[3], c[3], h[3], 7, 2))
    np.testing.assert_array_equal(q, cells_centre(index_to_cells(idx, 7, 2), c, h, 7))


@pytest.mark.parametrize("N, p, match", [
    (0, 1, r"N must be an integer >= 1, got 0"),
    (2.5, 1, r"N must be an integer >= 1, got 2.5"),
    (True, 1, r"N must be an integer >= 1, got True"),
    (3, 0, r"output dimension must be >= 1"),
    (10**6, 4, r"do not fit a 63-bit integer"),
])
def test_bad_levels(N, p, match):
    with pytest.raises(InputError, match=match):
        check_levels(N, p)


def test_bad_index():
    with pytest.raises(InputError, match=r"quantizer index 0 is outside 1..9"):
        index_to_cells(0, 3, 2)
