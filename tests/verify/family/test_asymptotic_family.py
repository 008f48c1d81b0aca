"""Detectability and stabilizability of a one-parameter family (verify.family.asymptotic): the
partition against point decisions at random rationals of the box and near every boundary
value, the point decisions against the brute-force oracle, the circle polynomials, bad input,
the CLI and its exit codes."""

import json
from fractions import Fraction

import flint
import pytest
from hypothesis import given, settings, strategies as st

from dosbench.cli import main
from oracles.actuation_brute import brute_unstable_cycle
from verify.actuation.decide import VERDICTS, decide_actuation_with_max_varpi
from verify.exact.algebraic import RealAlgebraic
from verify.family.asymptotic import (asymptotic_family_document, circle_polynomials,
                                      decide_asymptotic_family)
from verify.exact.schur import is_schur_matrix
from verify.family.polynomials import _ctx
from verify.runtime.errors import InputError
from verify.schemas import validate
from verify.symbolic.parameters import Parameter
from verify.systems.parametric import ParametricSystem


def _family(A, C, B=None, box=(-3, 3), name="fam"):
    lo = None if box[0] is None else Fraction(box[0])
    hi = None if box[1] is None else Fraction(box[1])
    return ParametricSystem(name, (Parameter("k", lo, hi),), A, C, B=B)


SCALAR = _family([["k"]], [["0"]], [["0"]], name="scalar")
ROTATION = _family([["0", "-k"], ["k", "0"]], [["1", "0"]], [["1"], ["0"]], name="rotation")
#: eigenvalues (k ± i)/2 turning with k: on the unit circle at k = ±sqrt(3) (irrational ends)
TURNING = _family([["k/2", "-1/2"], ["1/2", "k/2"]], [["1", "0"]], [["1"], ["0"]], name="turning")
TURNING0 = _family([["k/2", "-1/2"], ["1/2", "k/2"]], [["0", "0"]], [["0"], ["0"]], name="turning0")
#: a pole at k = 2, eigenvalues 1/(k - 2) and 1/2
POLE = _family([["1/(k - 2)", "1"], ["0", "1/2"]], [["0", "1"]], [["1"], ["1"]], box=(-4, 6), name="pole")
#: eigenvalues k - 1, k^2 - 2 (hidden) and 2 (seen): detectable at sqrt 2, not at its conjugate -sqrt 2
DIAG = _family([["k - 1", "0", "0"], ["0", "k^2 - 2", "0"], ["0", "0", "2"]], [["0", "0", "1"]],
               box=("11/10", "3/2"), name="diag")
#: eigenvalues k - 1 and k^2 - 2, nothing seen: Schur stable at sqrt 2, on the circle at sqrt 3
DIAG0 = _family([["k - 1", "0"], ["0", "k^2 - 2"]], [["0", "0"]], box=("11/10", "2"), name="diag0")
#: n = 3, a block that is observable and one that is not
THREE = _family([["k", "1", "0"], ["0", "1/3", "0"], ["0", "0", "k - 1"]], [["0", "1", "0"]],
                [["0"], ["1"], ["0"]], box=(-4, 4), name="three")


def _point_answer(fam, value, varpi, mode):
    system = fam.at({"k": value if isinstance(value, RealAlgebraic) else RealAlgebraic.from_rational(value)})
    M = system.C if mode == "detectability" else system.B
    d, best = decide_actuation_with_max_varpi(system.A, M, varpi, mode)
    return (best if varpi is None else d.verdict), system.A, M


def _piece_of(res, x: Fraction):
    for p in res.pieces:
        if p.kind == "point" and p.lo.compare(RealAlgebraic.from_rational(x)) == 0:
            return p
        if p.kind == "interval" and (p.lo is None or p.lo < x) and (p.hi is None or p.hi > x):
            return p
    return None


def _probes(res, param, extra, near=True):
    """Rationals of the box: the given ones and, for every boundary value, rationals just left
    and right of it (inside its isolating interval, or at distance 1/1000 of a rational one)."""
    out = list(extra)
    for v in (res.boundary + res.poles) if near else ():
        if v.is_rational:
            out += [v.rational, v.rational - Fraction(1, 1000), v.rational + Fraction(1, 1000)]
        else:
            r = v.refined(Fraction(1, 10 ** 4))
            out += [r.lo, r.hi]
    return [x for x in out if param.contains(x)]


_DECIDED: dict = {}


def _decided(fam, varpi, mode):
    key = (fam.name, varpi, mode)
    if key not in _DECIDED:
        _DECIDED[key] = decide_asymptotic_family(fam, varpi, mode)
    return _DECIDED[key]


def _check_partition(fam, varpi, mode, extra=(), near=True):
    res = _decided(fam, varpi, mode)
    key = (lambda p: p.max_varpi) if varpi is None else (lambda p: p.verdict)
    poles = fam.denominators()
    for x in _probes(res, fam.parameters[0], extra, near):
        if any(f(flint.fmpq(x.numerator, x.denominator)) == 0 for f in poles):
            assert _piece_of(res, x) is None
            continue
        piece = _piece_of(res, x)
        assert piece is not None, str(x)
        expected, A, M = _point_answer(fam, x, varpi, mode)
        if piece.verdict is not None:
            assert key(piece) == expected, (fam.name, mode, varpi, str(x), piece.text("k"))
        if A.nrows() <= 2 and varpi is not None and varpi <= 2:
            cycle = brute_unstable_cycle(A, M, varpi, mode, 6)     # the oracle refutes only
            assert cycle is None or expected == VERDICTS[mode][1], (str(x), cycle)
    for i, p in enumerate(res.pieces):         # irrational points: realization holds, or closedness
        if p.kind == "point" and not p.lo.is_rational and p.verdict is not None:
            if p.decision is None and p.verdict == VERDICTS[mode][0]:    # A(alpha) Schur stable
                r = p.lo.refined(Fraction(1, 10 ** 9))
                assert all(is_schur_matrix(fam.at({"k": RealAlgebraic.from_rational(x)}).A)
                           for x in (r.lo, r.hi))                      # an open condition
            elif p.decision is None:
                near = [q for q in res.pieces[max(i - 1, 0):i + 2] if q.kind == "interval"]
                assert p.verdict == VERDICTS[mode][1]
                assert any(q.verdict == p.verdict and (varpi is not None or q.max_varpi == p.max_varpi)
                           for q in near)
            else:
                assert p.decision.verdict == VERDICTS[mode][0] or p.max_varpi == "unbounded"
    return res


_rationals = st.fractions(min_value=-3, max_value=3, max_denominator=12)


@settings(max_examples=8, deadline=None)
@given(st.lists(_rationals, min_size=2, max_size=4), st.sampled_from([0, 1, 2, None]),
       st.sampled_from(["detectability", "stabilizability"]),
       st.sampled_from(["scalar", "rotation", "turning", "turning0", "pole", "three"]))
def test_the_partition_agrees_with_point_decisions_at_random_rationals(points, varpi, mode, name):
    fam = {"scalar": SCALAR, "rotation": ROTATION, "turning": TURNING, "turning0": TURNING0, "pole": POLE,
           "three": THREE}[name]
    _check_partition(fam, varpi, mode, points, near=False)


@pytest.mark.parametrize("varpi", [0, 1, None])
def test_the_partition_agrees_with_point_decisions_near_every_boundary_value(varpi):
    for mode in ("detectability", "stabilizability"):
        _check_partition(TURNING, varpi, mode)


def test_scalar_and_rotation_regions():
    for fam in (SCALAR, ROTATION):
        for mode in ("detectability", "stabilizability"):
            res = _check_partition(fam, 1, mode)
            bad, good = VERDICTS[mode][1], VERDICTS[mode][0]
            assert [(r.text("k"), r.verdict) for r in res.regions()] == \
                [("-3 <= k <= -1", bad), ("-1 < k < 1", good), ("1 <= k <= 3", bad)]
            assert res.exit_code() == 1 and not res.undecided


def test_irrational_ends_are_listed_without_a_guess():
    """TURNING0 (C = 0, B = 0: the property is Schur stability, |k| < sqrt 3) is on the unit
    circle at k = ±sqrt 3: the rational realization (both conjugates) fails there, but the outer
    interval fails and failure is closed, so both points fail; the values of Theorem C where
    an eigenvalue ratio is a root of unity (1 ± sqrt 2, ...) and the realization fails are
    decided the same way outside, and inside because A is Schur stable there (exactly, in
    Q(alpha))."""
    for mode in ("detectability", "stabilizability"):
        res = _check_partition(TURNING0, 0, mode, [Fraction(17, 10), Fraction(-7, 4)])
        regions = [(r.text("k"), r.verdict) for r in res.regions()]
        assert regions[0] == ("-3 <= k <= root:x^2-3:-1.74:-1.73", VERDICTS[mode][1])
        assert regions[-1] == ("root:x^2-3:1.73:1.74 <= k <= 3", VERDICTS[mode][1])
        assert [v for _, v in regions[1:-1]] == [VERDICTS[mode][0]] and not res.undecided
        assert res.exit_code() == 1


def test_a_pole_splits_the_box_and_is_excluded():
    for mode in ("detectability", "stabilizability"):
        res = _check_partition(POLE, 1, mode, [Fraction(5, 2), Fraction(-7, 2), Fraction(3, 2)])
        assert [v.value_text("k") for v in res.poles] == ["2"]
        assert all(p.kind == "interval" for p in res.pieces if p.lo is not None and p.lo == res.poles[0])


def test_three_states_and_unbounded_box():
    _check_partition(THREE, 1, "detectability", [Fraction(1, 2), Fraction(3, 2), Fraction(-2)])
    _check_partition(THREE, None, "stabilizability", [Fraction(1, 2), Fraction(3, 2)])
    free = _family([["k"]], [["0"]], [["0"]], box=(None, None))
    res = _check_partition(free, 1, "detectability", [Fraction(-10), Fraction(10), Fraction(0)])
    assert res.pieces[0].lo is None and res.pieces[-1].hi is None


def test_circle_polynomials():
    ctx = _ctx(("k", "_l"))
    k, lam = ctx.gens()
    assert [str(c) for c in circle_polynomials((lam - k) * (lam - 2), ("k",))] == ["k^2 - 1"]
    assert circle_polynomials(lam**2 + 1, ("k",)) == []          # free of k: fixed roots
    # a self-reciprocal factor (the oscillator): the circle is left at k = ±2 only
    assert [str(c) for c in circle_polynomials(lam**2 - k * lam + 1, ("k",))] == \
        ["k - 2", "k + 2", "k^2 - 4"]


def test_bad_input():
    two = ParametricSystem("two", ("a", "b"), [["a"]], [["b"]], B=[["1"]])
    with pytest.raises(InputError, match="one parameter only"):
        decide_asymptotic_family(two, 1, "detectability")
    with pytest.raises(InputError, match="no input matrix B"):
        decide_asymptotic_family(_family([["k"]], [["1"]]), 1, "stabilizability")
    with pytest.raises(InputError, match="mode must be"):
        decide_asymptotic_family(SCALAR, 1, "observability")


def _write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_cli(capsys, tmp_path):
    scalar = _write(tmp_path, "s.toml", 'name = "s"\nA = [["k"]]\nC = [["0"]]\nB = [["0"]]\n'
                    '[parameters.k]\nmin = "-3"\nmax = "3"\n')
    assert main(["decide", scalar, "--mode", "detectability", "--varpi", "1"]) == 1
    out = capsys.readouterr().out
    assert "-1 < k < 1: detectable" in out and "1 <= k <= 3: not detectable" in out
    inside = _write(tmp_path, "i.toml", 'name = "i"\nA = [["k"]]\nC = [["0"]]\nB = [["0"]]\n'
                    '[parameters.k]\nmin = "-1/2"\nmax = "1/2"\n')
    assert main(["decide", inside, "--mode", "stabilizability", "--varpi", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    validate(doc, "decide-family-asymptotic")
    assert doc["kind"] == "asymptotic_family" and doc["holds"] and doc["undecided"] == 0
    # DIAG: detectable at k = sqrt 2, not at its conjugate -sqrt 2, A not Schur stable, so the
    # rational realization at sqrt 2 fails and that point is not decided: exit 3
    turning = _write(tmp_path, "t.toml", 'name = "t"\nA = [["k - 1", "0", "0"], ["0", "k^2 - 2", "0"], '
                     '["0", "0", "2"]]\nC = [["0", "0", "1"]]\n[parameters.k]\nmin = "11/10"\nmax = "3/2"\n')
    assert main(["decide", turning, "--mode", "detectability", "--varpi", "0", "--json"]) == 3
    doc = json.loads(capsys.readouterr().out)
    validate(doc, "decide-family-asymptotic")
    assert doc["undecided"] == 2 and not doc["holds"]         # also k^2 + k - 3 (ratio -1)
    assert [p["verdict"] for p in doc["pieces"] if p["kind"] == "point"] == \
        ["detectable", None, None, "detectable"]
    assert main(["decide", turning, "--mode", "detectability", "--varpi", "0"]) == 3
    assert "2 boundary value(s) not decided" in capsys.readouterr().out
    # bad input: one line on stderr, exit 2
    assert main(["decide", turning, "--mode", "stabilizability", "--varpi", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert "no input matrix B" in err and len(err.splitlines()) == 1
    two = _write(tmp_path, "two.toml", 'name = "two"\nA = [["a"]]\nC = [["b"]]\nB = [["1"]]\n'
                 'parameters = ["a", "b"]\n')
    assert main(["decide", two, "--mode", "detectability", "--varpi", "0"]) == 2
    err = capsys.readouterr().err.strip()
    assert "one parameter only" in err and len(err.splitlines()) == 1


def test_document_round_trip():
    doc = asymptotic_family_document(decide_asymptotic_family(ROTATION, None, "detectability"))
    validate(doc, "decide-family-asymptotic")
    json.dumps(doc)
    assert [(r["text"], r["max_varpi"]) for r in doc["regions"]] == \
        [("-3 <= k <= -1", 0), ("-1 < k < 1", "unbounded"), ("1 <= k <= 3", 0)]


def test_certify_checks_every_piece_and_rejects_forgeries(capsys, tmp_path):
    import copy

    from verify.certify.documents import check_document

    doc = asymptotic_family_document(_decided(DIAG, 0, "detectability"))
    notes: list = []
    assert check_document(doc, notes=notes) == [] and any("caveat of the partition theorem" in n for n in notes)
    path = tmp_path / "a.json"
    path.write_text(json.dumps(doc))
    assert main(["certify", str(path)]) == 0
    assert "partition claims verified" in capsys.readouterr().out
    forged = []
    d = copy.deepcopy(doc)                          # an interval's verdict turned
    i = next(j for j, p in enumerate(d["pieces"]) if p["verdict"] == "detectable" and p["kind"] == "interval")
    d["pieces"][i]["verdict"] = "not_detectable"
    forged.append(d)
    d = copy.deepcopy(doc)                          # a boundary point dropped
    del d["pieces"][i + 1]
    d["pieces"][i]["hi"] = d["pieces"][i + 1]["lo"]
    forged.append(d)
    d = copy.deepcopy(doc)                          # an undecided point claimed detectable
    j = next(j for j, p in enumerate(d["pieces"]) if p["verdict"] is None)
    d["pieces"][j]["verdict"] = "detectable"
    forged.append(d)
    d = copy.deepcopy(doc)                          # a sample outside its interval
    d["pieces"][i]["sample"] = d["pieces"][0]["sample"]
    forged.append(d)
    d = copy.deepcopy(doc)                          # holds claimed
    d["holds"] = True
    forged.append(d)
    pole = asymptotic_family_document(_decided(POLE, 1, "stabilizability"))
    assert check_document(pole, notes=[]) == []
    d = copy.deepcopy(pole)                         # two intervals meeting where no pole is listed
    d["poles"] = []
    forged.append(d)
    d = copy.deepcopy(pole)                         # a certificate of another plant
    d["pieces"][1]["certificate"] = copy.deepcopy(d["pieces"][3]["certificate"])
    forged.append(d)
    schur = asymptotic_family_document(_decided(DIAG0, 0, "detectability"))   # A Schur stable at sqrt 2
    assert check_document(schur, notes=[]) == []
    assert any(p["certificate"] is None and p["verdict"] == "detectable" for p in schur["pieces"])
    d = copy.deepcopy(schur)                        # Schur stability claimed at sqrt 3 (on the circle)
    j = next(j for j, p in enumerate(d["pieces"]) if p["kind"] == "point" and p["verdict"] == "not_detectable"
             and p["certificate"] is None)
    d["pieces"][j].update(verdict="detectable", max_varpi="unbounded")
    forged.append(d)
    for d in forged:
        assert check_document(d, notes=[]) != []
