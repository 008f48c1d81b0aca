"""Every document ``dosbench certify`` reads: the one dispatcher to the independent checkers.

Layer: ``verify.certify``, the top of it: imports :mod:`verify.certify.point` (one plant,
``dosbench decide --json``), :mod:`verify.certify.family` (documents with the key
``parameters``), :mod:`verify.certify.duration` (``kind`` ``duration`` or ``nu_d_threshold``)
and :mod:`verify.certify.automaton` (``kind`` ``automaton``) and :mod:`verify.certify.jsr`
(``kind`` ``jsr``); none of them imports this module
or another checker's dispatcher, so there is no import circle.

Examples
--------
>>> from verify.decision.decide import decide, decision_document
>>> d = decide([[0, 1], [0, 0]], [[1, 0]], 1)
>>> check_document(decision_document(d, [[0, 1], [0, 0]], [[1, 0]]))
[]
"""

from __future__ import annotations

from verify.certify.actuation import (check_actuation_automaton_document, check_actuation_document,
                                      check_actuation_duration_document, check_dual_document,
                                      check_threshold_document,
                                      check_stabilizability_automaton_document,
                                      check_worst_time_document)
from verify.certify.automaton import check_automaton_document
from verify.certify.duration import check_duration_document
from verify.certify.family import (check_actuation_family_document, check_asymptotic_family_document,
                                    check_family_document, check_threshold_family_document)
from verify.certify.jsr import check_jsr_document
from verify.certify.point import check_point_document
from verify.certify.stability import check_stability_document

__all__ = ["check_document"]


def check_document(doc: dict, *, check_max_varpi: bool = True,
                   notes: list[str] | None = None) -> list[str]:
    """Problems with any document ``dosbench`` writes for ``certify`` (empty list = valid).

    The kind is read from the document: ``kind`` ``"jsr"``
    (:func:`verify.certify.jsr.check_jsr_document`), ``"stability"``
    (:func:`verify.certify.stability.check_stability_document`),
    ``"actuation"`` (the actuation channel,
    :func:`verify.certify.actuation.check_actuation_document`), ``"actuation_worst_time"``
    (:func:`verify.certify.actuation.check_worst_time_document`), ``"actuation_dual"``
    (:func:`verify.certify.actuation.check_dual_document`), ``"actuation_threshold"``
    (:func:`verify.certify.actuation.check_threshold_document`), ``"actuation_duration"``
    (:func:`verify.certify.actuation.check_actuation_duration_document`),
    ``"actuation_automaton"`` (:func:`verify.certify.actuation.check_actuation_automaton_document`),
    ``"actuation_family"`` (:func:`verify.certify.family.check_actuation_family_document`),
    ``"nu_d_threshold_family"`` (:func:`verify.certify.family.check_threshold_family_document`),
    ``"stabilizability_automaton"``
    (:func:`verify.certify.actuation.check_stabilizability_automaton_document`),
    ``"asymptotic_family"`` (:func:`verify.certify.family.check_asymptotic_family_document`),
    ``"automaton"``
    (:func:`verify.certify.automaton.check_automaton_document`), ``"duration"`` or
    ``"nu_d_threshold"`` (:func:`verify.certify.duration.check_duration_document`), the key
    ``parameters`` (a family, :func:`verify.certify.family.check_family_document`), else a
    document of one plant (:func:`verify.certify.point.check_point_document`).  ``notes``
    receives one line per check that was not made; see the checkers for what each proves.
    """
    if isinstance(doc, dict) and doc.get("kind") == "jsr":
        return check_jsr_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "stability":
        return check_stability_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation_dual":
        return check_dual_document(doc, check_document, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation_threshold":
        return check_threshold_document(doc, check_document, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation_worst_time":
        return check_worst_time_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation_automaton":
        return check_actuation_automaton_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "stabilizability_automaton":
        return check_stabilizability_automaton_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation_duration":
        return check_actuation_duration_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation":
        return check_actuation_document(doc, check_max_varpi=check_max_varpi, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "automaton":
        return check_automaton_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") in ("duration", "nu_d_threshold"):
        return check_duration_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "actuation_family":
        return check_actuation_family_document(doc, notes=notes, check_max_varpi=check_max_varpi)
    if isinstance(doc, dict) and doc.get("kind") == "nu_d_threshold_family":
        return check_threshold_family_document(doc, notes=notes)
    if isinstance(doc, dict) and doc.get("kind") == "asymptotic_family":
        return check_asymptotic_family_document(doc, notes=notes, check_max_varpi=check_max_varpi)
    if isinstance(doc, dict) and "parameters" in doc:
        return check_family_document(doc, notes=notes, check_max_varpi=check_max_varpi)
    return check_point_document(doc, check_max_varpi=check_max_varpi, notes=notes)
