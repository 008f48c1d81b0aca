"""The coder a command runs: ``R`` and the gains, from the system or a design file.

Layer: ``model``, above :mod:`model.design.files` and :mod:`model.control`.

:func:`resolve_coder` is the one place that turns ``--R CHOICE|FILE`` and ``--L FILE``
into a coder (used by ``simulate``, ``thresholds``, ``design`` and ``check`` specs): a
design file's ``[design]`` ``K`` and ``L`` come with its ``R`` (a designed ``R`` with another
``L`` is another coder, so that mix is refused, never made silently), and ``A - LC`` is
decided Schur exactly over Q.

References
----------
``assump:stabilizability_detectability``, ``sec:Choice_of_R``, Section V.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, replace
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from model.control.floats import float_array
from model.control.plant import Design
from model.control.transforms import Transform, user_transform
from model.design.files import DesignFile, load_design_file, load_observer_gain
from verify.runtime.errors import DesignError, DimensionError, InputError, InvalidArgument
from verify.runtime.io import is_regular_file

__all__ = [
    "Coder",
    "resolve_coder",
]


def _agree(given: list, what: str):
    """The one exact matrix of ``given`` (``[(source, fmpq_mat or None), ...]``) or None."""
    present = [(s, M) for s, M in given if M is not None]
    if not present:
        return None, None
    (s0, M0), rest = present[0], present[1:]
    for s, M in rest:
        if (M.nrows(), M.ncols()) != (M0.nrows(), M0.ncols()) or M != M0:
            raise InputError(f"conflicting {what}: {s0} and {s} differ; give one of them "
                             f"(a design file's R is certified with its own [design] gains)")
    return s0, M0


@dataclass(frozen=True)
class Coder:
    """The coder a command runs: the plant with its gains, and the transform ``R``.

    Attributes
    ----------
    design : model.control.plant.Design
        Float plant and the gains ``K``, ``L`` in use (``A - LC`` Schur, decided exactly).
    R : Transform, str or None
        What to pass as ``R=`` to :func:`model.control.conditions.scheme_constants` /
        :func:`model.control.coders.zoom_in_constants`: a :class:`model.control.transforms.Transform` read
        from a file, a choice name, or None (the scheme's Section V choice).
    K_exact, L_exact : flint.fmpq_mat
        The gains exactly (a file's rationals, or the floats' shortest repr).
    design_file : DesignFile or None
        The file ``--R FILE`` named, when it was one.
    sources : dict
        ``{"R": ..., "K": ..., "L": ...}``: where each came from (one line each).
    """

    design: Design
    R: Any
    K_exact: Any
    L_exact: Any
    design_file: "DesignFile | None"
    sources: dict

    def to_json(self) -> dict:
        """``{R, K, L}`` sources, ``design_file`` (path or null), ``certificate`` (its table or null)."""
        f = self.design_file
        cert = None if f is None else {k: (str(v) if isinstance(v, Fraction) else v)
                                       for k, v in f.certificate.items()}
        return {**self.sources, "design_file": None if f is None else f.path, "certificate": cert}


def resolve_coder(system, scheme: str, *, R: Any = None, L_file: str | Path | None = None,
                  K: Any = None, L: Any = None) -> Coder:
    """The coder of ``--R CHOICE|FILE`` and ``--L FILE``: never a designed ``R`` with another ``L``.

    A design file (``dosbench design -o``) is an ``R`` file with a ``[design]`` table:
    its ``K`` and ``L`` are the gains its ``R`` is certified with, so they come with it.
    ``--L FILE`` (:func:`load_observer_gain`) or an explicit ``L`` (a spec's ``[design].L``)
    may give the same ``L`` again; a different one is refused.  Without any, the gains are
    the system's (Section V defaults or its ``[design]`` table).

    Parameters
    ----------
    system : verify.systems.system.System
    scheme : str
        Encoding scheme (fixes the size of ``R``: ``n``, or ``2n`` for the origin schemes).
    R : str, Path or None
        A choice name (:data:`model.control.transforms.TRANSFORM_CHOICES`), an ``R``/design file
        (``.toml``/``.json``), or None.
    L_file : str or Path, optional
        ``--L FILE``.
    K, L : array_like, optional
        Explicit gains (e.g. a spec's ``[design]`` table), read exactly.

    Raises
    ------
    InputError
        Conflicting gains (the design file's ``L`` or ``K`` and another one).
    DesignError
        ``R`` singular; ``A - LC`` (with the given ``L``, decided exactly over Q) or ``A - BK``
        not Schur.
    SystemFileError, DimensionError
        Unreadable files, wrong shapes.
    InvalidArgument
        ``R`` or ``L_file`` neither a name nor a path.

    Examples
    --------
    >>> from verify.systems.files import load_system
    >>> c = resolve_coder(load_system("batch_reactor"), "estimate-contractive")
    >>> c.R, c.sources["L"]
    (None, 'system (dlqr/dlqe defaults (Section V))')
    """
    from model.control.conditions import check_scheme
    from model.control.plant import design_gains, float_matrices, is_schur
    from model.control.transforms import TRANSFORM_CHOICES
    from verify.exact.matrices import exact_matrix

    check_scheme(scheme)
    if R is not None and not isinstance(R, (str, os.PathLike, Transform)):
        raise InvalidArgument(f"R must be a choice name ({', '.join(TRANSFORM_CHOICES)}) or the name "
                              f"of an R or design file (.toml or .json), got {type(R).__name__}")
    if L_file is not None and not isinstance(L_file, (str, os.PathLike)):
        raise InvalidArgument("L must be the name of an L or design file (.toml or .json), "
                              f"got {type(L_file).__name__}")
    n, p = system.n, system.C.nrows()
    size = 2 * n if scheme.startswith("origin") else n
    design_file = None
    R_value: Any = R
    sources = {"R": "the scheme's Section V choice" if R is None else f"--R {R}"}
    if R is not None and not isinstance(R, Transform) and str(R) not in TRANSFORM_CHOICES:
        path = Path(R)
        if path.suffix in (".toml", ".json") and is_regular_file(path):
            design_file = load_design_file(path, n=size)
            R_value = replace(user_transform(np.real(design_file.R_float), n=size,
                                             R_imag=(np.imag(design_file.R_float)
                                                     if np.iscomplexobj(design_file.R_float) else None)),
                              target=f"file {path.name}", note=f"R of {path}")
            sources["R"] = (f"design file {path}" if design_file.L is not None or design_file.K is not None
                            else f"R file {path}")
    m = system.B.ncols() if system.B is not None else 0
    Lx = None if L is None else exact_matrix(L, name="L", rows=n, cols=p)
    Kx = None if K is None else exact_matrix(K, name="K", rows=m, cols=n)
    Lf = None if L_file is None else load_observer_gain(L_file, n=n, p=p)
    fileL = fileK = None
    if design_file is not None:
        fileL, fileK = design_file.L, design_file.K
        for M, name, shape in ((fileL, "L", (n, p)), (fileK, "K", (m, n))):
            if M is not None and (M.nrows(), M.ncols()) != shape:
                raise DimensionError(f"[design].{name} of {design_file.path} must be "
                                     f"{shape[0]}x{shape[1]}, got {M.nrows()}x{M.ncols()} "
                                     f"(a design file for another system?)")
    src_L, L_q = _agree([(f"design file {design_file.path if design_file else ''} ([design].L)", fileL),
                         (f"--L {L_file}", Lf), ("the given L", Lx)], "observer gains L")
    src_K, K_q = _agree([(f"design file {design_file.path if design_file else ''} ([design].K)", fileK),
                         ("the given K", Kx)], "feedback gains K")
    if L_q is not None:
        A_q, C_q = system.A, system.C
        if not is_schur(A_q - L_q * C_q):
            from model.control.plant import spectral_radius

            X = float_array(A_q - L_q * C_q, "A - LC")
            raise DesignError(f"A - LC is not Schur stable with the observer gain L of {src_L} "
                              f"(spectral radius {spectral_radius(X):.6g}, decided exactly over Q); "
                              f"assump:stabilizability_detectability needs a stabilizing L")
    to_float = (lambda M: None if M is None else float_array(M, "gain"))
    if system.B is None:
        float_matrices(system)               # the one message for a plant without input
    base = design_gains(system)                  # the system's own gains (defaults or [design])
    design = base if K_q is None and L_q is None else design_gains(
        system, K=to_float(K_q) if K_q is not None else base.K,
        L=to_float(L_q) if L_q is not None else base.L)
    sources["K"] = src_K or f"system ({base.gain_source})"
    sources["L"] = src_L or f"system ({base.gain_source})"
    if K_q is not None or L_q is not None:
        design = replace(design, gain_source=f"K from {sources['K']}; L from {sources['L']}")
    return Coder(design=design, R=R_value,
                 K_exact=K_q if K_q is not None else exact_matrix(design.K, name="K"),
                 L_exact=L_q if L_q is not None else exact_matrix(design.L, name="L"),
                 design_file=design_file, sources=sources)
