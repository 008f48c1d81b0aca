"""The box quantizer of Section III-B: ``N^{n_y}`` equal boxes of a hypercube.

The hypercube ``{y : |y - c|_inf <= h}`` of ``eq:quantization`` (centre at the output estimate
or at the origin) cut into ``N`` equal intervals per output coordinate: cells
``floor((y_i - c_i + h) / w)`` clipped to ``{0, ..., N-1}`` (ties to the upper cell, the top
face to cell ``N-1``), the one-to-one index ``1 + Σ_i j_i N^i``, and the centre of each box
as the decoder's reconstruction (error at most ``h/N`` per coordinate).

Layer: ``model`` (float side), bottom; numpy only.

Cells, index, reconstruction and the error bound: :doc:`/explanation/zoom-out` (section "The box
quantizer of Section III-B").

References
----------
``eq:quantization``, ``eq:qe_y`` (Section III-B), the origin-centred hypercube of
Section III-E, ``assump:odd``.

Examples
--------
>>> import numpy as np
>>> idx = quantize_index(np.array([0.3, -0.9]), np.zeros(2), 1.0, 5)
>>> int(idx)
4
>>> index_to_cells(idx, 5, 2).tolist()
[3, 0]
>>> box_centre(idx, np.zeros(2), 1.0, 5, 2).tolist()
[0.4, -0.8]
"""

from __future__ import annotations

import numpy as np

from verify.runtime.errors import InputError

__all__ = [
    "quantize_cells",
    "cells_to_index",
    "index_to_cells",
    "quantize_index",
    "box_centre",
    "cells_centre",
    "overflow",
    "check_levels",
]


def check_levels(N: int, n_y: int) -> None:
    """Validate the quantization level ``N`` (an integer >= 1) and the index range.

    >>> check_levels(0, 1)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: quantization level N must be an integer >= 1, got 0
    """
    if isinstance(N, bool) or not isinstance(N, (int, np.integer)) or N < 1:
        raise InputError(f"quantization level N must be an integer >= 1, got {N!r}")
    if n_y < 1:
        raise InputError(f"the output dimension must be >= 1, got {n_y}")
    count = 1
    for _ in range(n_y):          # exact, stops as soon as the product is too large
        count *= int(N)
        if count >= 2**62:
            raise InputError(f"N^n_y = {N}^{n_y} indices do not fit a 63-bit integer")


def quantize_cells(y, center, half_width, N: int) -> np.ndarray:
    """Cell numbers ``j`` (int array, shape of ``y``) of the boxes containing ``y``.

    >>> quantize_cells(np.array([1.0, -1.0, 0.2]), np.zeros(3), 1.0, 5).tolist()
    [4, 0, 3]
    """
    y = np.asarray(y, dtype=float)
    center = np.asarray(center, dtype=float)
    h = np.asarray(half_width, dtype=float)[..., None]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        scaled = (y - center + h) * (N / (2.0 * h))
        cells = np.floor(scaled)
    # h == 0: every point goes to the middle cell (centre c for odd N);
    # NaN (a diverged run) is mapped to the middle cell too, never to garbage.
    cells = np.where(np.isfinite(cells), cells, (N - 1) // 2)
    return np.clip(cells, 0, N - 1).astype(np.int64)


def cells_to_index(cells, N: int) -> np.ndarray:
    """``1 + sum_i j_i N^i`` along the last axis.

    >>> int(cells_to_index(np.array([3, 0]), 5))
    4
    """
    cells = np.asarray(cells, dtype=np.int64)
    weights = np.int64(N) ** np.arange(cells.shape[-1], dtype=np.int64)
    return 1 + (cells * weights).sum(axis=-1)


def index_to_cells(index, N: int, n_y: int) -> np.ndarray:
    """Inverse of :func:`cells_to_index` (raises on an index outside ``1..N^n_y``).

    >>> index_to_cells(np.array([1, 25]), 5, 2).tolist()
    [[0, 0], [4, 4]]
    >>> index_to_cells(26, 5, 2)
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: quantizer index 26 is outside 1..25
    """
    index = np.asarray(index, dtype=np.int64)
    top = int(N) ** int(n_y)
    if np.any((index < 1) | (index > top)):
        bad = index[(index < 1) | (index > top)].ravel()[0]
        raise InputError(f"quantizer index {int(bad)} is outside 1..{top}")
    rest = index - 1
    out = np.empty(index.shape + (n_y,), dtype=np.int64)
    for i in range(n_y):
        out[..., i] = rest % N
        rest = rest // N
    return out


def cells_centre(cells, center, half_width, N: int) -> np.ndarray:
    """Box centres ``c + (j - (N-1)/2) * 2h/N`` for cell numbers ``j``."""
    center = np.asarray(center, dtype=float)
    h = np.asarray(half_width, dtype=float)[..., None]
    return center + (np.asarray(cells, dtype=float) - (N - 1) / 2.0) * (2.0 * h / N)


def quantize_index(y, center, half_width, N: int) -> np.ndarray:
    """Index in ``1..N^{n_y}`` of the box containing ``y`` (encoder side)."""
    return cells_to_index(quantize_cells(y, center, half_width, N), N)


def box_centre(index, center, half_width, N: int, n_y: int) -> np.ndarray:
    """Centre ``q`` of the box with this index (decoder side: needs only the index,
    the centre ``c`` and the half-width ``h`` that both sides compute)."""
    return cells_centre(index_to_cells(index, N, n_y), center, half_width, N)


def overflow(y, center, half_width) -> np.ndarray:
    """True where ``y`` lies outside the hypercube ``|y - c|_inf <= h`` (saturated).

    >>> bool(overflow(np.array([1.5]), np.zeros(1), 1.0))
    True
    """
    y = np.asarray(y, dtype=float)
    with np.errstate(invalid="ignore"):
        return ~(np.max(np.abs(y - np.asarray(center, dtype=float)), axis=-1)
                 <= np.asarray(half_width, dtype=float))
