"""certify recomputes the boundary of a detectability/stabilizability partition
(verify.certify.family.recomputed_boundary): the recomputed set contains the decision's boundary
values and poles, its circle polynomials contain the decision's, a document that merges two
pieces across a value where the verdict changes is rejected, one that merges them where the
verdict does not change passes, and every document of the examples certifies."""

import copy
import json
from fractions import Fraction

import pytest
from hypothesis import given, settings, strategies as st

from dosbench.cli import main
from verify.certify.documents import check_document
from verify.certify.family import recomputed_boundary
from verify.certify.family_forms import circle_polynomials as certify_circle_polynomials
from verify.exact.algebraic import real_roots
from verify.runtime.errors import BudgetExhausted
from verify.family.asymptotic import (_charpoly_of_A, asymptotic_family_document, circle_polynomials,
                                      decide_asymptotic_family)
from verify.family.polynomials import _univariate
from verify.family.structure import family_structure
from verify.symbolic.parameters import Parameter
from verify.systems.files import load_system
from verify.systems.parametric import ParametricSystem


def _family(A, C, B=None, box=(-3, 3), name="fam"):
    lo = None if box[0] is None else Fraction(box[0])
    hi = None if box[1] is None else Fraction(box[1])
    return ParametricSystem(name, (Parameter("k", lo, hi),), A, C, B=B)


SCALAR = _family([["k"]], [["0"]], [["0"]], name="scalar")
ROTATION = _family([["0", "-k"], ["k", "0"]], [["1", "0"]], [["1"], ["0"]], box=(-2, 2), name="rot_k")
TURNING0 = _family([["k/2", "-1/2"], ["1/2", "k/2"]], [["0", "0"]], [["0"], ["0"]], name="turning0")
POLE = _family([["1/(k - 2)", "1"], ["0", "1/2"]], [["0", "1"]], [["1"], ["1"]], box=(-4, 6), name="pole")
DIAG = _family([["k - 1", "0", "0"], ["0", "k^2 - 2", "0"], ["0", "0", "2"]], [["0", "0", "1"]],
               box=("11/10", "3/2"), name="diag")
THREE = _family([["k", "1", "0"], ["0", "1/3", "0"], ["0", "0", "k - 1"]], [["0", "1", "0"]],
                [["0"], ["1"], ["0"]], box=(-4, 4), name="three")
OSC = load_system("oscillator_k", allow_parameters=True)
EXAMPLES = {"scalar": SCALAR, "rot_k": ROTATION, "turning0": TURNING0, "pole": POLE, "diag": DIAG,
            "three": THREE, "oscillator_k": OSC}

_DECIDED: dict = {}


def _decided(fam, varpi, mode, degree=2):
    key = (fam.name, str(fam.A.to_strings()), str(fam.C.to_strings()), varpi, mode, degree)
    if key not in _DECIDED:
        _DECIDED[key] = decide_asymptotic_family(fam, varpi, mode, degree)
    return _DECIDED[key]


def _contains(values, wanted) -> list:
    """The values of ``wanted`` that are not in ``values`` (exact comparison)."""
    return [v.value_text("k") for v in wanted if not any(v.compare(w) == 0 for w in values)]


def _assert_recomputed_contains(fam, mode, degree=2):
    res = _decided(fam, 1, mode, degree)
    found = [v for v, _causes in recomputed_boundary(fam, mode, degree).values()]
    assert _contains(found, list(res.boundary) + list(res.poles)) == [], (fam.name, mode)
    return found


def _modes(fam):
    return ("detectability",) if fam.B is None else ("detectability", "stabilizability")


# ----------------------------------------------------------------------------- Z' contains Z

@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_the_recomputed_boundary_contains_the_decisions_on_the_examples(name):
    fam = EXAMPLES[name]
    for mode in _modes(fam):
        _assert_recomputed_contains(fam, mode)


def _circle_roots(polys) -> list:
    out = []
    for f in polys:
        for g, _e in f.factor()[1]:
            out.extend(real_roots(g))
    return out


def _their_circle_roots(fam) -> list:
    structure = family_structure(fam)
    return _circle_roots([_univariate(c, 0) for c in
                          circle_polynomials(_charpoly_of_A(fam, structure), tuple(fam.parameter_names))])


def _our_circle_roots(fam) -> list:
    return _circle_roots([f.numer() for f, _cause in certify_circle_polynomials(fam)])


@pytest.mark.parametrize("name", sorted(EXAMPLES))
def test_the_circle_polynomials_recomputed_by_evaluation_contain_the_decisions(name):
    fam = EXAMPLES[name]
    assert _contains(_our_circle_roots(fam), _their_circle_roots(fam)) == []


_entry = st.sampled_from(["0", "1", "-1", "2", "1/2", "k", "-k", "k/3", "1 - k", "2 + k", "k^2 - 1"])


@st.composite
def one_parameter_families(draw):
    """Families of size 1 to 3 with small polynomial entries (a pole sometimes), C and B of one row/column."""
    n = draw(st.integers(1, 3))
    A = [[draw(_entry) for _ in range(n)] for _ in range(n)]
    if draw(st.integers(0, 5)) == 0:
        A[0][0] = "1/(k - 1)"
    C = [[draw(st.sampled_from(["0", "1", "k"])) for _ in range(n)]]
    B = [[draw(st.sampled_from(["0", "1", "k"]))] for _ in range(n)]
    box = draw(st.sampled_from([(-3, 3), (None, None), (0, 2)]))
    return _family(A, C, B, box=box)


@settings(max_examples=8, deadline=None)
@given(one_parameter_families(), st.sampled_from(["detectability", "stabilizability"]))
def test_the_recomputed_boundary_contains_the_decisions_on_random_families(fam, mode):
    _assert_recomputed_contains(fam, mode, degree=1)
    assert _contains(_our_circle_roots(fam), _their_circle_roots(fam)) == []


@settings(max_examples=4, deadline=None)
@given(one_parameter_families().filter(lambda f: f.n <= 2), st.sampled_from(["detectability", "stabilizability"]),
       st.sampled_from([0, None]))
def test_random_documents_certify_with_no_problem(fam, mode, varpi):
    doc = asymptotic_family_document(_decided(fam, varpi, mode, degree=1))
    assert check_document(doc, notes=[]) == []


# ----------------------------------------------------------------------------- every example certifies

@pytest.mark.parametrize("name", ["scalar", "rot_k", "pole", "three"])
@pytest.mark.parametrize("varpi", [1, None])
def test_every_document_of_the_examples_certifies(name, varpi):
    fam = EXAMPLES[name]
    for mode in _modes(fam):
        notes: list = []
        assert check_document(asymptotic_family_document(_decided(fam, varpi, mode)), notes=notes) == []
        assert not any("not recomputed" in n or "could not be decided" in n for n in notes), notes


@pytest.mark.parametrize("mode", ["detectability", "stabilizability"])
def test_the_oscillator_max_varpi_documents_certify(mode):
    notes: list = []
    assert check_document(asymptotic_family_document(_decided(OSC, None, mode)), notes=notes) == []
    assert any("caveat of the partition theorem" in n for n in notes)


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["detectability", "stabilizability"])
def test_the_oscillator_varpi_documents_certify(mode):
    assert check_document(asymptotic_family_document(_decided(OSC, 1, mode)), notes=[]) == []


# ----------------------------------------------------------------------------- forged partitions

def _merged(doc, first: int, last: int, keep: int) -> dict:
    """The document with pieces ``first..last`` (0-based, intervals at both ends) replaced by one
    interval from the first's lower end to the last's upper end, decided as piece ``keep``."""
    d = copy.deepcopy(doc)
    merged = dict(d["pieces"][keep], lo=d["pieces"][first]["lo"], hi=d["pieces"][last]["hi"])
    d["pieces"][first:last + 1] = [merged]
    return d


def _texts(doc):
    from verify.certify.family import _piece_text

    return [_piece_text(p, "k") for p in doc["pieces"]]


@pytest.mark.parametrize("mode", ["detectability", "stabilizability"])
@pytest.mark.parametrize("varpi", [1, None])
def test_a_merge_across_a_value_where_the_verdict_changes_is_rejected(mode, varpi):
    doc = asymptotic_family_document(_decided(SCALAR, varpi, mode))
    assert _texts(doc)[3:8] == ["-1 < k < 0", "k = 0", "0 < k < 1", "k = 1", "1 < k < 3"]
    for forged in (_merged(doc, 3, 7, 3),            # -1 < k < 3 decided at -1/2: across k = 1
                   _merged(doc, 5, 7, 5)):           # the point k = 1 dropped, 0 < k < 3
        problems = check_document(forged, notes=[])
        assert len(problems) == 1 and problems[0].startswith("the document omits the boundary value k = 1,")
        assert "just below" in problems[0] and "\n" not in problems[0]
    forged = _merged(doc, 5, 7, 7)                   # the same, decided at the sample 2 (fails)
    assert check_document(forged, notes=[])[0].startswith("the document omits the boundary value k = 1,")


def test_a_merge_where_the_verdict_does_not_change_passes():
    """k = 0 is a boundary value (A = 0 there) but the verdict is the same at it and on both
    sides: the merged document is still right.  So is one without the irrational values of
    TURNING0 inside the circle (A is Schur stable there, decided exactly in Q(alpha))."""
    doc = asymptotic_family_document(_decided(SCALAR, 1, "detectability"))
    notes: list = []
    assert check_document(_merged(doc, 3, 5, 3), notes=notes) == []
    assert not any("could not be decided" in n for n in notes)
    doc = asymptotic_family_document(_decided(TURNING0, 0, "detectability"))
    inner = [i for i, p in enumerate(doc["pieces"]) if p["kind"] == "interval" and p["verdict"] == "detectable"]
    forged = _merged(doc, inner[0], inner[-1], inner[0])
    assert len(forged["pieces"]) < len(doc["pieces"]) - 2
    assert check_document(forged, notes=[]) == []


def test_an_undecidable_unlisted_value_is_not_checked_never_passed():
    """DIAG at k = sqrt 2 is detectable but the rational realization (with -sqrt 2, where it is
    not) fails: the decision lists the point undecided.  A document that drops it and joins the
    two detectable intervals cannot be checked there: certify says not checked (exit 3)."""
    doc = asymptotic_family_document(_decided(DIAG, 0, "detectability"))
    j = next(j for j, p in enumerate(doc["pieces"]) if p["verdict"] is None)
    forged = _merged(doc, j - 1, j + 1, j - 1)
    forged["undecided"] -= 1
    with pytest.raises(BudgetExhausted, match=r"not checked: .*root:k\^2-2.*could not be decided"):
        check_document(forged, notes=[])


def test_a_false_claim_over_an_undecided_value_is_not_certified(tmp_path, capsys):
    """The oscillator at k = sqrt 3 has an eigenvalue ratio of order 6 (max_varpi 4 there: the
    realization, both conjugates alike, fails under varpi = 5), the decision lists it undecided; a
    document that drops it and claims max_varpi unbounded across it once passed certify (exit 0)
    with a note.  Now: exit 3, NOT CHECKED, and the genuine document still certifies."""
    from verify.certify.actuation import actuation_holds
    from verify.exact.matrices import exact_matrix

    real = exact_matrix([[0, 0, 1, 0], [0, 0, 0, 1], [-1, 0, 0, 3], [0, -1, 1, 0]])  # k = [[0, 3], [1, 0]]
    obs = exact_matrix([[1, 0, 0, 0], [0, 1, 0, 0]])
    assert actuation_holds(real, obs, 4, "detectability") and not actuation_holds(real, obs, 5, "detectability")
    osc = _family([["0", "1"], ["-1", "k"]], [["1", "0"]], box=("33/20", "9/5"), name="osc_sqrt3")
    doc = asymptotic_family_document(_decided(osc, None, "detectability"))
    j = next(j for j, p in enumerate(doc["pieces"]) if p["verdict"] is None)
    assert doc["pieces"][j]["lo"]["minimal_polynomial"] is not None          # k = sqrt 3, undecided
    forged = _merged(doc, j - 1, j + 1, j - 1)
    forged["undecided"] -= 1
    forged["holds"] = forged["undecided"] == 0                                 # every piece decided now
    assert forged["pieces"][j - 1]["max_varpi"] == "unbounded"
    path = tmp_path / "forged.json"
    path.write_text(json.dumps(forged))
    assert main(["certify", str(path)]) == 3
    assert "NOT CHECKED" in capsys.readouterr().err
    path.write_text(json.dumps(doc))
    assert main(["certify", str(path)]) == 0


def test_a_pole_the_document_does_not_list_is_a_problem():
    doc = asymptotic_family_document(_decided(POLE, 1, "detectability"))
    i = next(i for i, p in enumerate(doc["pieces"]) if p["hi"] is not None and p["hi"]["value"] == "2")
    forged = _merged(doc, i, i + 1, i)
    forged["poles"] = []
    assert "the family has a pole at k = 2, which the document does not list" in check_document(forged, notes=[])
    forged["poles"] = copy.deepcopy(doc["poles"])          # listed, but inside an interval
    assert "the family has a pole at k = 2, inside piece" in " ".join(check_document(forged, notes=[]))


def test_certify_exits_1_on_a_forged_partition(tmp_path, capsys):
    doc = asymptotic_family_document(_decided(SCALAR, 1, "stabilizability"))
    path = tmp_path / "forged.json"
    path.write_text(json.dumps(_merged(doc, 5, 7, 5)))
    assert main(["certify", str(path)]) == 1
    out = capsys.readouterr().out
    assert "the document omits the boundary value k = 1, where the verdict under varpi = 1 changes: " \
           "stabilizable just below, not_stabilizable at it, not_stabilizable just above" in out
    path.write_text(json.dumps(doc))
    assert main(["certify", str(path)]) == 0
    assert "boundary values recomputed" in capsys.readouterr().out
