"""Plots of a simulation run like ``fig:stable`` / ``fig:unstable`` of Section V.

Layer: ``model`` (float side), top.  matplotlib is imported lazily with the
non-interactive Agg backend, so importing this module is cheap and works
without a display.

Two panels sharing the time axis: (a) ``x^1`` and ``xhat^1``; (b) ``E_R`` (and
``|e_R|_inf`` dashed) on a log scale.  DoS time steps are shaded grey in both
panels, the zoom-out stage is shaded light blue in panel (b).

References
----------
``fig:stable``, ``fig:unstable``, ``fig:stable_freq``, ``fig:unstable_freq``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["plot_run", "dos_intervals"]


def dos_intervals(sigma) -> list[tuple[int, int]]:
    """Maximal DoS intervals ``[start, end)`` of a reception sequence (0 = DoS).

    >>> dos_intervals([1, 0, 0, 1, 0])
    [(1, 3), (4, 5)]
    """
    out, start = [], None
    for k, s in enumerate(list(sigma) + [1]):
        if s == 0 and start is None:
            start = k
        elif s != 0 and start is not None:
            out.append((start, k))
            start = None
    return out


def plot_run(result, path: str | Path | None = None, *, title: str = "") -> bytes:
    """Draw a :class:`model.simulate.SimulationResult`; return PNG bytes (and write
    them to ``path`` atomically when given)."""
    import io

    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    k = np.arange(result.steps)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for a, b in dos_intervals(result.sigma):
        for ax in (ax1, ax2):
            ax.axvspan(a - 0.5, b - 0.5, color="0.8", lw=0)
    zoom_out = [i for i, s in enumerate(result.stage) if s == "zoom-out"]
    if zoom_out:
        ax2.axvspan(-0.5, max(zoom_out) + 0.5, color="#d8e8f8", lw=0, label="zoom-out")
    ax1.plot(k, result.x[:, 0], "b-", lw=1.2, label="$x^1$")
    ax1.plot(k, result.xhat[:, 0], "r--", lw=1.2, label=r"$\hat x^1$")
    ax1.set_ylabel("state")
    ax1.legend(loc="best", framealpha=0.7)
    ER = np.where(result.E_R > 0, result.E_R, np.nan)
    eR = np.where(result.e_R_norm > 0, result.e_R_norm, np.nan)
    if np.any(np.isfinite(ER)):
        ax2.semilogy(k, ER, "k-", lw=1.2, label="$E_R$")
        ax2.semilogy(k, eR, "g:", lw=1.0, label=r"$|e_R|_\infty$")
    else:
        ax2.text(0.5, 0.5, "no state bound obtained (zoom-out only)", ha="center",
                 transform=ax2.transAxes)
        ax2.set_yscale("log")
    ax2.set_xlabel("time step k")
    ax2.set_ylabel("error bound")
    ax2.legend(loc="best", framealpha=0.7)
    verdict = "converged" if result.converged else ("diverged" if result.diverged else "not converged")
    fig.suptitle((title + ": " if title else "") + verdict)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    data = buf.getvalue()
    if path is not None:
        from verify.io import write_atomic

        write_atomic(path, data)
    return data
