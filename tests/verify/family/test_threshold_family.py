"""The generic nu_d* of a family: completeness against the brute-force threshold (every residue
mask, tests/oracles/duration_brute.py) on a grid of rationals and at every listed value, the
oscillator's 1 - 1/m, several parameters, the CLI and bad input."""

import json
from fractions import Fraction

import flint
import pytest
from hypothesis import given, settings, strategies as st

from dosbench.cli import main
from oracles.duration_brute import brute_threshold
from verify.exact.algebraic import RealAlgebraic
from verify.family.threshold import nu_d_threshold_family, threshold_family_document
from verify.runtime.errors import InputError
from verify.symbolic.parameters import Parameter
from verify.systems.files import load_system
from verify.systems.parametric import ParametricSystem

_GRID = sorted({Fraction(j, q) for q in (1, 2, 3) for j in range(-9, 10)})     # some outside the box


def _family(A, C, box=(-3, 3)):
    return ParametricSystem("fam", (Parameter("k", Fraction(box[0]), Fraction(box[1])),),
                            [[str(e) for e in row] for row in A], [[str(e) for e in row] for row in C])


def _brute_at(fam, value, mode):
    v = value if isinstance(value, RealAlgebraic) else RealAlgebraic.from_rational(value)
    system = fam.at({"k": v})
    return brute_threshold(system.A, system.C, mode)


def _check_complete(fam, mode, degree=1):
    res = nu_d_threshold_family(fam, mode, degree)
    assert res.complete
    generic = (res.generic.value, res.generic.included)
    assert _brute_at(fam, res.generic_point.value, mode) == generic
    listed = {p.value.value_text("k"): p.key() for p in res.points}
    for p in res.points:
        assert _brute_at(fam, p.value, mode) == p.key() != generic
    poles = fam.denominators()
    for v in _GRID:
        if any(f(flint.fmpq(v.numerator, v.denominator)) == 0 for f in poles) or not fam.parameters[0].contains(v):
            continue
        expected = listed.get(RealAlgebraic.from_rational(v).value_text("k"), generic)
        assert _brute_at(fam, v, mode) == expected, (str(v), mode)
    return res


_linear = st.builds(lambda a, b: f"{a} + ({b})*k", st.integers(-2, 2), st.integers(-1, 1))


@st.composite
def linear_families(draw):
    """2 x 2 families with entries a + b k, one output with entries in {0, 1, k}; and 3 x 3
    companion families of lambda^3 - c (c a + b k) for a period L = 3."""
    if draw(st.booleans()):
        A = [[draw(_linear) for _ in range(2)] for _ in range(2)]
        C = [[draw(st.sampled_from(["0", "1", "k"])) for _ in range(2)]]
        return A, C
    c = draw(_linear)
    A = [["0", "0", c], ["1", "0", "0"], ["0", "1", "0"]]
    C = [[draw(st.sampled_from(["0", "1", "k"])) for _ in range(3)]]
    return A, C


@settings(max_examples=8, deadline=None)
@given(linear_families(), st.sampled_from(["observability", "reconstructability"]))
def test_the_exceptional_values_of_nu_d_star_are_complete_on_a_grid(family, mode):
    A, C = family
    if all(e == "0" for e in C[0]):
        C = [["1"] + C[0][1:]]
    _check_complete(_family(A, C), mode)


def test_the_oscillator_has_nu_d_star_one_minus_one_over_m():
    """k = 2 cos(2 pi j / m): the eigenvalue ratio has order m and nu_d* = 1 - 1/m; else 1."""
    osc = load_system("oscillator_k", allow_parameters=True)
    res = nu_d_threshold_family(osc, degree=2)
    assert (res.generic.value, res.generic.included, res.period) == (1, False, 1)
    orders = {"0": 2, "-1": 3, "1": 3}
    got = {p.value.value_text("k"): p.threshold.value for p in res.points}
    assert {k: got[k] for k in orders} == {k: 1 - Fraction(1, m) for k, m in orders.items()}
    assert sorted(set(got.values())) == [Fraction(1, 2), Fraction(2, 3), Fraction(3, 4), Fraction(4, 5),
                                         Fraction(5, 6)]
    sqrt2 = next(p for p in res.points if p.value.decimal(4) == "1.414")
    assert _brute_at(osc, sqrt2.value, "observability") == (Fraction(3, 4), False)


def test_singular_and_nilpotent_values():
    """A = [[0, 1], [k, 0]], C = [1, 0]: L = 2 and nu_d* = 1/2 generically; at k = 0, A is
    nilpotent: nu_d* = 0 in observability mode (drop sigma(0)), 1 included in reconstructability."""
    fam = _family([["0", "1"], ["k", "0"]], [["1", "0"]])
    obs = _check_complete(fam, "observability")
    rec = _check_complete(fam, "reconstructability")
    assert (obs.generic.value, obs.period) == (Fraction(1, 2), 2)
    assert [(p.value.value_text("k"), p.key()) for p in obs.points] == [("0", (0, False))]
    assert [(p.value.value_text("k"), p.key()) for p in rec.points] == [("0", (1, True))]


def test_several_parameters_give_conditions():
    diag = load_system("diag_ab", allow_parameters=True)
    res = nu_d_threshold_family(diag, degree=1)
    assert not res.complete and res.points == []
    assert {str(c.polynomial) for c in res.conditions} >= {"a - b", "a + b"}
    doc = threshold_family_document(res)
    assert doc["kind"] == "nu_d_threshold_family" and doc["exceptional_conditions"]


def _cli(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_cli(capsys):
    code, out, _ = _cli(capsys, "decide", "oscillator_k", "--nu-d-threshold", "--degree", "1", "--json")
    doc = json.loads(out)
    assert code == 0 and doc["generic"]["nu_d_threshold"] == "1"
    assert [(p["value"], p["nu_d_threshold"]) for p in doc["exceptional_points"]] == \
        [("-1", "2/3"), ("0", "1/2"), ("1", "2/3")]
    assert doc["exceptional_points"][1]["certificate"]["kind"] == "nu_d_threshold"
    code, out, _ = _cli(capsys, "decide", "oscillator_k", "--nu-d-threshold", "--degree", "1")
    assert code == 0 and "k = 0: nu_d* = 1/2" in out
    for argv, message in ((("--nu-d-threshold", "--frequency", "1,1/2"), "--frequency"),
                          (("--duration", "1,1/2"), "--duration"),
                          (("--nu-d-threshold", "--mode", "detectability"), "--at"),
                          (("--nu-d-threshold", "--degree", "9"), "--degree")):
        code, out, err = _cli(capsys, "decide", "oscillator_k", *argv)
        assert code == 2 and out == "" and message in err and len(err.strip().splitlines()) == 1


def test_bad_input():
    fam = _family([["k"]], [["1"]])
    with pytest.raises(InputError, match="no input matrix B"):
        nu_d_threshold_family(fam, "reachability")
    with pytest.raises(InputError, match="mode"):
        nu_d_threshold_family(fam, "detectability")
    with pytest.raises(InputError, match="singular for every parameter value"):
        nu_d_threshold_family(ParametricSystem("s", (Parameter("k"),), [["k", "1"], ["0", "0"]], [["1", "0"]],
                                               B=[["0"], ["1"]]), "controllability")
    with pytest.raises(InputError, match="degree"):
        nu_d_threshold_family(fam, degree=0)
    with pytest.raises(InputError, match="single point"):
        nu_d_threshold_family(_family([["k"]], [["1"]], box=(1, 1)))


def _with_b(A, B, box=(-3, 3)):
    return ParametricSystem("fam", (Parameter("k", Fraction(box[0]), Fraction(box[1])),),
                            [[str(e) for e in row] for row in A], [["1"] * len(A)],
                            B=[[str(e) for e in row] for row in B])


@settings(max_examples=6, deadline=None)
@given(linear_families(), st.sampled_from(["reachability", "controllability"]))
def test_the_actuation_threshold_is_complete_on_a_grid(family, mode):
    """Actuation modes: nu_d* of the dual (A^-T, B^T), brute force by every residue mask, at every
    rational of the grid in the box where A is invertible; where A is singular the value must be
    listed under singular_values."""
    A, C = family
    fam = _with_b(A, [[e] for e in C[0]])
    try:
        res = nu_d_threshold_family(fam, mode, 1)
    except InputError as exc:
        assert "singular for every parameter value" in str(exc)
        return
    generic = (res.generic.value, res.generic.included)
    listed = {p.value.value_text("k"): p.key() for p in res.points}
    singular = {c.value.value_text("k") for c in res.singular_values}
    for v in _GRID:
        if not fam.parameters[0].contains(v) or any(f(flint.fmpq(v.numerator, v.denominator)) == 0 for f in fam.denominators()):
            continue
        text = RealAlgebraic.from_rational(v).value_text("k")
        system = fam.at({"k": RealAlgebraic.from_rational(v)})
        if system.A.det() == 0:
            assert text in singular
            continue
        got = brute_threshold(system.A.inv().transpose(), system.B.transpose(), "observability")
        assert got == listed.get(text, generic), (str(v), mode)


# ----------------------------------------------------------------------------- certify

@settings(max_examples=25)
@given(st.integers(1, 3).flatmap(lambda n: st.tuples(
    st.lists(st.lists(st.integers(-2, 2), min_size=n, max_size=n), min_size=n, max_size=n),
    st.lists(st.lists(st.integers(-1, 1), min_size=n, max_size=n), min_size=1, max_size=1))),
    st.sampled_from(["observability", "reconstructability"]))
def test_certify_threshold_at_agrees_with_every_residue_mask(plant, mode):
    import flint

    from verify.certify.duration import threshold_at

    A, C = plant
    assert threshold_at(A, C, mode) == brute_threshold(flint.fmpq_mat(A), flint.fmpq_mat(C), mode)


@pytest.fixture(scope="module")
def documents():
    nil_b = ParametricSystem("nil", (Parameter("k", Fraction(-2), Fraction(2)),), [["0", "1"], ["k", "0"]],
                             [["1", "0"]], B=[["0"], ["1"]])
    osc = load_system("oscillator_k", allow_parameters=True)
    return {"osc": json.loads(json.dumps(threshold_family_document(nu_d_threshold_family(osc, degree=1)))),
            "nil": json.loads(json.dumps(threshold_family_document(
                nu_d_threshold_family(nil_b, "controllability", degree=1))))}


def test_certify_accepts_threshold_families(documents):
    from verify.certify.documents import check_document
    from verify.certify.family import check_threshold_family_document

    for doc in documents.values():
        status = {}
        assert check_threshold_family_document(doc, status=status) == [] and status["complete"]
        assert check_document(doc) == []


@pytest.mark.parametrize("which, forge, message", [
    ("osc", lambda d: d["generic"].update(nu_d_threshold="1/2"), "differ from the certificate"),
    ("osc", lambda d: d["exceptional_points"].pop(0), "omits the exceptional value k = -1"),
    ("osc", lambda d: d["exceptional_points"][0].update(nu_d_threshold="1/3"), "differ from the certificate"),
    ("osc", lambda d: d.update(mode="reconstructability"), "in mode observability"),
    ("osc", lambda d: d["generic"]["certificate"].update(nu_d_threshold="1/2", witness_residues=[0, 1]),
     "generic"),
    ("nil", lambda d: d["singular_values"].clear(), "omits the exceptional value k = 0"),
    ("nil", lambda d: d.update(mode="reachability", B=[["1"], ["1"]]), "not the plant"),
])
def test_certify_rejects_forged_threshold_families(documents, which, forge, message):
    import copy

    from verify.certify.family import check_threshold_family_document

    doc = copy.deepcopy(documents[which])
    forge(doc)
    problems = check_threshold_family_document(doc)
    assert problems and any(message in p for p in problems), problems


def test_certify_cli_on_a_threshold_family(capsys, tmp_path):
    path = tmp_path / "t.json"
    assert main(["decide", "oscillator_k", "--nu-d-threshold", "--degree", "1", "-o", str(path)]) == 0
    capsys.readouterr()
    assert main(["certify", str(path), "--require-complete", "--system", "oscillator_k"]) == 0
    assert "nu_d*: generic 1, 3 exceptional value(s)" in capsys.readouterr().out
