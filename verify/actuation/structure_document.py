"""The document of ``dosbench structure`` for one plant, built on the exact side.

Layer: :mod:`verify.actuation`, the first layer above both halves of the document: the
eigenvalue structure (:mod:`verify.observability.structure`), the exact ``ν_d*`` and region
beside the paper's conditions (:mod:`verify.worsttime.documents`) and the actuation-channel
facts (:mod:`verify.actuation.worst_time`).  What ``dosbench structure SYSTEM --json`` prints is
:func:`structure_document`'s dict, so a Python user gets the same document (the schema
``structure``, :mod:`verify.schemas`); a family's (no ``--at``) is
:func:`verify.family.documents.structure_document`.

Examples
--------
>>> from verify.systems.files import load_system
>>> doc = structure_document(load_system("circulant5"), duration=(2, "1/10"))
>>> doc["system"], doc["period"], doc["bounds"]["one_cycle"]["nu_d_below"]
('circulant5', 5, '1/5')
>>> doc["bounds"]["duration"]["one_cycle"], doc["bounds"]["exact"]["duration"]["worst_case_time"]
({'ell_e': 4, 'time': 25}, 25)
>>> doc["actuation"]["max_varpi"]["detectability"]
0
"""

from __future__ import annotations

from typing import Any

from verify.exact.numbers import format_rational
from verify.runtime.errors import InputError, InvalidArgument
from verify.runtime.io import MAX_DIGITS
from verify.observability.structure import Structure, eigenvalue_structure, one_cycle_time_bound

__all__ = ["EXACT_MAX_N", "structure_document", "document_of_structure"]

#: Largest ``n`` for which the exact ``ν_d*`` and the actuation facts are computed without a
#: duration bound (they are cheap below; a 512-agent ring would triple the structure time).
EXACT_MAX_N = 64


def _duration_json(s: Structure, duration: tuple, where: str) -> dict:
    """``bounds.duration``: the paper's two conditions at ``(Π_d, ν_d)``."""
    Pi_d, nu_d = duration
    b = s.bounds
    out = {"Pi_d": format_rational(Pi_d), "nu_d": format_rational(nu_d),
           "thm_prime_condition": None if b.thm_prime_nu_d is None else nu_d < b.thm_prime_nu_d,
           "one_cycle": None}
    if b.one_cycle_nu_d is not None:
        c = s.classes[0]
        res = one_cycle_time_bound(c.zeta, c.size, Pi_d, nu_d)
        if res is not None and res[1] >= 10 ** MAX_DIGITS:
            raise InputError(f"{where}: the lem:one_cycle time bound has more than {MAX_DIGITS} "
                             "digits (nu_d is too close to the bound)")
        out["one_cycle"] = None if res is None else {"ell_e": res[0], "time": res[1]}
    return out


def document_of_structure(s: Structure, name: str, *, A: Any = None, B: Any = None,
                          C: Any = None, duration: tuple | None = None,
                          stats: dict | None = None, where: str = "duration") -> dict:
    """The document of an eigenvalue structure already computed (the structure over ``Q(α)``
    at an irrational point of a family has no rational ``A``: then only the paper's bounds).

    Parameters
    ----------
    s : verify.observability.structure.Structure
        The eigenvalue structure of the plant.
    name : str
        The document's ``system``.
    A, B, C : flint.fmpq_mat, optional
        The rational plant: with ``A`` and ``C``, the exact ``ν_d*`` (when ``n <=``
        :data:`EXACT_MAX_N` or with ``duration``) and the actuation facts (``n <=``
        :data:`EXACT_MAX_N`; the control modes need ``B``).
    duration : (Fraction, Fraction), optional
        ``(Π_d, ν_d)``, checked (:func:`verify.dos.parameters.check_duration`).
    stats : dict, optional
        The stage is written there (``stats["stage"]``), for what a time limit reports.
    where : str
        How a message names the duration bound (``"argument --duration"`` on the command line).

    Returns
    -------
    dict
        The ``structure`` document (module docstring).

    Raises
    ------
    InputError
        The ``lem:one_cycle`` time bound is too large to write.
    BudgetExhausted
        An enclosing time limit ran out.

    See Also
    --------
    structure_document : the same from the plant.

    Examples
    --------
    >>> from verify.observability.structure import eigenvalue_structure
    >>> doc = document_of_structure(eigenvalue_structure([[0, 1], [1, 0]]), "swap")
    >>> doc["system"], doc["period"], doc["bounds"]["exact"], doc["actuation"]
    ('swap', 2, None, None)
    """
    stats = {} if stats is None else stats
    data = {"system": name, **s.to_json()}
    data["bounds"]["duration"] = None if duration is None else _duration_json(s, duration, where)
    exact = actuation = None
    if A is not None and C is not None:
        n = A.nrows()
        if duration is not None or n <= EXACT_MAX_N:
            from verify.worsttime.documents import exact_beside

            stats["stage"] = "exact duration threshold"
            exact = exact_beside(A, C, duration)
        if n <= EXACT_MAX_N:
            from verify.actuation.worst_time import actuation_facts

            stats["stage"] = "actuation channel"
            actuation = actuation_facts(A, B, C)
    data["bounds"]["exact"] = exact
    data["actuation"] = actuation
    return data


def structure_document(A: Any, C: Any = None, *, B: Any = None, duration: Any = None,
                       name: str | None = None, stats: dict | None = None) -> dict:
    """What ``dosbench structure SYSTEM --json`` prints: the eigenvalue structure, the paper's
    bounds, the exact ``ν_d*`` beside them and the actuation-channel facts.

    Parameters
    ----------
    A, C : matrices, or one system in the place of ``A``
        Lists of rows, numpy arrays, SymPy or python-flint matrices, read exactly; or a
        :class:`verify.systems.system.System` (its ``B`` and name too) or a discrete-time
        ``control.StateSpace`` alone (:mod:`verify.systems.inputs`).
    B : matrix, optional
        The input matrix, for the actuation facts of the control modes (a system's own ``B``
        by default).
    duration : (Pi_d, nu_d), optional
        ``assump:duration``: the paper's conditions and ``lem:one_cycle``'s time at that bound,
        and the exact verdict and worst time (``bounds.exact.duration``).
    name : str, optional
        The document's ``system`` (a system's name, else ``"plant"``).
    stats : dict, optional
        The stage is written there (``stats["stage"]``), for what a time limit reports.

    Returns
    -------
    dict
        Keys ``system``, ``n``, ``period``, ``diagonalizable``, ``classes``,
        ``assumption_diagonal``, ``reason``, ``single_output``, ``observable``, ``zeta``,
        ``bounds`` (``applies``, ``thm_prime``, ``one_cycle``, ``duration``, ``exact``) and
        ``actuation``; the schema ``structure`` of :mod:`verify.schemas`.

    Raises
    ------
    InputError
        Matrices that are not exact or do not fit, a duration bound out of range.
    InvalidArgument
        ``stats`` is no dict.
    BudgetExhausted
        An enclosing time limit (:func:`verify.runtime.budget.time_limit`) ran out.

    See Also
    --------
    verify.observability.structure.eigenvalue_structure : the structure alone (``verify.structure``).
    verify.family.documents.structure_document : the document of a parametric family.
    verify.worsttime.documents.exact_beside : the exact answers beside the paper's conditions.

    References
    ----------
    ``assump:diagonal``, ``assump:single_output``, ``thm:prime``, ``lem:one_cycle``,
    ``assump:duration``.

    Examples
    --------
    The paper's ``lem:one_cycle`` bound and the exact ``ν_d*`` meet here:

    >>> doc = structure_document([[0, 2], [-2, -2]], [[1, 0]], duration=(1, "1/10"))
    >>> doc["system"], doc["zeta"], doc["bounds"]["one_cycle"]["nu_d_below"]
    ('plant', 3, '2/3')
    >>> doc["bounds"]["exact"]["nu_d_threshold"], doc["bounds"]["duration"]["one_cycle"]
    ('2/3', {'ell_e': 0, 'time': 3})
    >>> structure_document([[1, 0], [0, 1]], [[1, 0]], duration=(1, 2))
    Traceback (most recent call last):
    ...
    verify.runtime.errors.InputError: duration: nu_d must lie in [0, 1], got 2
    """
    from verify.dos.parameters import read_bound
    from verify.exact.matrices import exact_matrix
    from verify.systems.inputs import is_system, plant_pair

    if stats is not None and not isinstance(stats, dict):
        raise InvalidArgument(f"stats must be a dict (the stage is written there), got {type(stats).__name__}")
    stats = {} if stats is None else stats
    if is_system(A) and C is None:
        system = A
        A, C = plant_pair(system)
        if B is None:
            B = getattr(system, "B", None)
        if name is None:
            name = getattr(system, "name", None)
    else:
        A, C = plant_pair(A, C)
    if B is not None:
        B = exact_matrix(B, name="B", rows=A.nrows())
    duration = read_bound("duration", duration)
    stats.update(stage="eigenvalue structure", n=A.nrows())
    s = eigenvalue_structure(A, C)
    return document_of_structure(s, "plant" if name is None else name, A=A, B=B, C=C,
                                 duration=duration, stats=stats)
