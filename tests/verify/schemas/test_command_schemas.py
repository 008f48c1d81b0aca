"""verify.schemas: the --json of obsv, structure, certify, thresholds, simulate, check, systems and
vandermonde, the JSON system file and the exit-3 budget document have the shape of their schemas,
produced by the bench on the smallest embedded systems; each schema refuses a document without a
required key (issue 23)."""

import contextlib
import copy
import io
import tomllib

import pytest

from dosbench.cli import main
from verify.runtime.errors import DocumentError
from verify.runtime.io import parse_json
from verify.schemas import SCHEMAS, load_schema, schema_errors, validate

NAMES = ("decide-actuation", "decide-dual", "decide-actuation-duration", "decide-actuation-automaton",
         "decide-family-actuation", "decide-family-threshold", "decide-family-asymptotic", "reach-time",
         "obsv", "structure", "structure-family", "actuation-nu-d", "decide-stabilizability-automaton",
         "certify", "thresholds", "simulate", "check", "systems", "system", "vandermonde", "jsr",
         "budget", "stability", "stability-frontier")


def _run(*argv: str, code: int | tuple = (0, 1)) -> str:
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        got = main(list(argv))
    assert got in ((code,) if isinstance(code, int) else code), (argv, got)
    return out.getvalue()


def _json(*argv: str, code: int | tuple = (0, 1)) -> dict:
    return parse_json(_run(*argv, code=code), " ".join(argv))


@pytest.fixture(scope="module")
def documents(tmp_path_factory) -> dict[str, list[dict]]:
    tmp = tmp_path_factory.mktemp("cmd")
    _run("decide", "circulant3", "--varpi", "1", "-o", str(tmp / "plant.json"), code=1)
    _run("decide", "oscillator_k", "--varpi", "1", "--degree", "1", "-o", str(tmp / "family.json"),
          code=0)
    _run("systems", "--ring", "5,1/3,0+2", "-o", str(tmp / "ring.json"))
    _run("systems", "--ring", "4,-1/4,1", "-o", str(tmp / "ring.toml"))
    (tmp / "ajpr.json").write_text('{"modes": {"a": [["-1", "-1"], ["-4", "0"]], "b": [["3", "3"], ["-2", "1"]]}}')
    (tmp / "dos.json").write_text('{"modes": {"a": [["1/2", "1"], ["-1/4", "0"]], "b": [["1", "1"], ["-1/2", "1"]]}, '
                                  '"automaton": {"states": [0, 1, 2], "transitions": [[0, "a", 0], [1, "a", 0], '
                                  '[2, "a", 0], [0, "b", 1], [1, "b", 2]]}}')
    (tmp / "jordan.json").write_text('{"modes": {"a": [["0.9", "0.5"], ["0", "0.9"]]}}')
    _run("jsr", str(tmp / "ajpr.json"), "-o", str(tmp / "jsr.json"), code=1)
    (tmp / "swap0.toml").write_text('name = "swap0"\ntime = "discrete"\n'
                                    'A = [[0, 1, 0], [1, 0, 0], [0, 0, 0]]\nB = [[1], [0], [1]]\n'
                                    'C = [[1, 0, 0]]\n')
    (tmp / "nil2.toml").write_text('name = "nil2"\ntime = "discrete"\nA = [[0, 1], [0, 0]]\n'
                                   'B = [[0], [1]]\nC = [[1, 0]]\n')
    (tmp / "v1.json").write_text('{"states": [0, 1], "start": 0, "transitions": [[0, 1, 0], [0, 0, 1], [1, 1, 0]]}')
    docs = {
        "decide-actuation": [
            _json("decide", "circulant4", "--mode", "reachability", "--varpi", "1", "--json", code=1),
            _json("decide", "batch_reactor", "--mode", "controllability", "--max-varpi", "--json", code=0),
            _json("decide", "rotation", "--mode", "detectability", "--varpi", "1", "--json"),
            _json("decide", "batch_reactor", "--mode", "stabilizability", "--varpi", "0", "--json", code=0)],
        "decide-family-actuation": [
            _json("decide", "oscillator_k", "--mode", "reachability", "--varpi", "1", "--degree", "1", "--json",
                  code=0),
            _json("decide", "oscillator_k", "--mode", "controllability", "--max-varpi", "--degree", "2",
                  "--json", code=0)],
        "decide-family-threshold": [
            _json("decide", "oscillator_k", "--nu-d-threshold", "--degree", "2", "--json", code=0),
            _json("decide", "diag_ab", "--nu-d-threshold", "--mode", "reconstructability", "--degree", "1",
                  "--json", code=0),
            _json("decide", "oscillator_k", "--nu-d-threshold", "--mode", "controllability", "--degree", "1",
                  "--json", code=0)],
        "decide-family-asymptotic": [
            _json("decide", "oscillator_k", "--mode", "detectability", "--varpi", "1", "--degree", "1", "--json",
                  code=1),
            _json("decide", "oscillator_k", "--mode", "stabilizability", "--max-varpi", "--degree", "2",
                  "--json", code=3)],
        "decide-dual": [
            _json("decide", "circulant4", "--mode", "reachability", "--duration", "2,1/5", "--json", code=0),
            _json("decide", "circulant4", "--mode", "controllability", "--nu-d-threshold", "--json", code=0)],
        "actuation-nu-d": [
            _json("decide", str(tmp / "swap0.toml"), "--mode", "reachability", "--nu-d-threshold",
                  "--json", code=0),
            _json("decide", str(tmp / "nil2.toml"), "--mode", "controllability", "--nu-d-threshold",
                  "--json", code=0)],
        "decide-actuation-duration": [
            _json("decide", "circulant4", "--mode", "stabilizability", "--duration", "0,1/2", "--json", code=1),
            _json("decide", "circulant4", "--mode", "detectability", "--nu-d-threshold", "--json", code=0)],
        "decide-actuation-automaton": [
            _json("decide", "circulant4", "--mode", "detectability", "--automaton", str(tmp / "v1.json"),
                  "--json", code=1),
            _json("decide", "batch_reactor", "--mode", "detectability", "--automaton", str(tmp / "v1.json"),
                  "--json", code=0)],
        "decide-stabilizability-automaton": [
            _json("decide", "circulant4", "--mode", "stabilizability", "--automaton", str(tmp / "v1.json"),
                  "--json", code=1),
            _json("decide", "rotation", "--mode", "stabilizability", "--automaton", str(tmp / "v1.json"),
                  "--json", code=0)],
        "reach-time": [
            _json("worst-time", "circulant4", "--mode", "reachability", "--varpi", "0", "--json", code=0),
            _json("worst-time", "circulant4", "--mode", "controllability", "--varpi", "1", "--json", code=1),
            _json("worst-time", "circulant4", "--mode", "reachability", "--duration", "2,1/5", "--json",
                  code=0)],
        "jsr": [_json("jsr", str(tmp / "ajpr.json"), "--json", code=1),
                _json("jsr", str(tmp / "dos.json"), "--json", code=0),
                _json("jsr", str(tmp / "jordan.json"), "--tol", "0.6", "--json", code=3)],
        "obsv": [_json("obsv", "circulant3", "--times", "0,1,2", "--latex", "--json", code=0),
                 _json("obsv", "circulant4", "--times", "0,2", "--json", code=1),
                 _json("obsv", "oscillator_k", "--times", "0,2", "--json"),
                 _json("obsv", "oscillator_k", "--times", "0,2", "--at", "k=root:k^2-2:1:2", "--json"),
                 _json("obsv", "diag_ab", "--times", "0,1", "--json", code=0)],
        "structure": [_json("structure", "circulant3", "--json", code=0),
                      _json("structure", "rotation", "--duration", "1,1/3", "--json", code=0),
                      _json("structure", "circulant4", "--duration", "0,1/2", "--json", code=1),
                      _json("structure", "oscillator_k", "--at", "k=root:k^2-2:1:2", "--json")],
        "structure-family": [_json("structure", "oscillator_k", "--degree", "1", "--json", code=0),
                             _json("structure", "diag_ab", "--degree", "1", "--json", code=0)],
        "certify": [_json("certify", str(tmp / "plant.json"), "--json", code=0),
                    _json("certify", str(tmp / "family.json"), "--json", code=0),
                    _json("certify", str(tmp / "jsr.json"), "--json", code=0)],
        "thresholds": [_json("thresholds", "batch_reactor", "--scheme", "origin-general", "--N", "71",
                             "--nu-d", "1/100", "--nu-f", "1/100", "--Pi-d", "1", "--Pi-f", "1", "--json"),
                       _json("thresholds", "batch_reactor", "--scheme", "estimate-contractive",
                             "--min-N", "--nu-d", "1/100", "--json")],
        "simulate": [_json("simulate", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                           "--steps", "25", "--attacker", "periodic", "--json"),
                     _json("simulate", "batch_reactor", "--scheme", "estimate-contractive", "--N", "71",
                           "--steps", "300", "--attacker", "random", "--p", "0.9", "--zoom-out", "none",
                           "--x0", "0,0,0,0.001", "--json")],
        "check": [_json("check", "batch_reactor_fail", "--json", code=1)],
        "systems": [_json("systems", "--json", code=0)],
        "system": [_json("systems", "--ring", "4,1/3,0", "--json", code=0),
                   parse_json((tmp / "ring.json").read_text(encoding="utf-8"), "ring.json"),
                   tomllib.loads((tmp / "ring.toml").read_text(encoding="utf-8"))],
        "vandermonde": [_json("vandermonde", "--zeta", "5", "--a", "0,1,2", "--b", "0,1,2", "--json", code=0),
                        _json("vandermonde", "--zeta", "4", "--a", "0,2", "--b", "0,2", "--json", code=1),
                        _json("vandermonde", "--zeta", "4", "--a", "0,2,4", "--b", "0,2", "--json", code=1)],
        "stability": [_json("stability", "batch_reactor", "--varpi", "2", "--json", code=0),
                      _json("stability", "batch_reactor", "--channel", "both", "--varpi", "4", "--json", code=1)],
        "stability-frontier": [_json("stability", "batch_reactor", "--frontier", "--json", code=0),
                               _json("stability", "batch_reactor", "--frontier", "--window", "2,3",
                                     "--json", code=0)],
        "budget": [_json("worst-time", "batch_reactor", "--varpi", "5", "--max-states", "2", "--json", code=3),
                   _json("decide", "circulant5", "--max-varpi", "--budget", "1", "--json", code=3)],
    }
    return docs


def test_every_schema_is_tested_with_real_documents():
    """The schemas of test_schemas.py (HERE; report: tests/model/paper) and of this module are all of them."""
    here = {"decide", "decide-family", "decide-duration", "decide-threshold", "decide-automaton", "worst-time",
            "consecutive", "design", "map", "report"}
    assert set(SCHEMAS) == here | set(NAMES) and not here & set(NAMES)


def test_the_documents_cover_their_variants(documents):
    """The documents above exercise what the schemas allow (a test that cannot pass vacuously)."""
    obsv = documents["obsv"]
    assert [("latex" in d, "generic_rank" in d, "at" in d) for d in obsv] == [
        (True, False, False), (False, False, False), (False, True, False), (False, False, True),
        (False, True, False)]
    assert not obsv[1]["full_column_rank"] and obsv[4]["exceptional"][0]["points"]
    assert obsv[3]["at"][0]["minimal_polynomial"] == "k^2 - 2"
    exact = [d["bounds"]["exact"] for d in documents["structure"]]
    assert exact[1]["duration"]["verdict"] == "observable"
    assert exact[2]["duration"]["verdict"] == "not_observable" and exact[2]["duration"]["certificate"]
    assert exact[3] is None and documents["structure"][0]["bounds"]["one_cycle"]["max_varpi"] == 0
    assert "points" in documents["structure-family"][0]["conditions"][0]
    assert "points" not in documents["structure-family"][1]["conditions"][0]
    assert [d["complete"] for d in documents["certify"]] == [None, True, None]
    assert documents["certify"][2]["verdict"] == "unstable"
    assert [d["certificate"]["upper"]["kind"] for d in documents["jsr"]] == ["polytope", "polytope", "norm"]
    general, contractive = documents["thresholds"]
    assert "phi_a" in general and "sups" in general and "holds" in general
    assert "vartheta_a" in contractive and contractive["min_N"] >= 1
    assert [(d["zoom_out"], d["eta"]) for d in documents["simulate"]] == [("consecutive", 2), ("none", 0)]
    assert documents["check"][0]["counts"]["fails"] >= 1
    assert [d["witness_side"] for d in documents["vandermonde"]] == [None, "right", "left"]
    assert all(d["budget_exhausted"] is True for d in documents["budget"])
    assert documents["system"][1]["name"] != documents["system"][2]["name"]


@pytest.mark.parametrize("name", NAMES)
def test_command_documents_have_the_shape_of_their_schema(documents, name):
    assert documents[name]
    for doc in documents[name]:
        assert schema_errors(doc, name) is None, schema_errors(doc, name)
        assert validate(doc, name) is doc


@pytest.mark.parametrize("name", NAMES)
def test_a_document_without_a_required_key_is_refused(documents, name):
    doc = documents[name][0]
    required = load_schema(name)["required"]
    for key in dict.fromkeys((required[0], required[-1])):
        broken = {k: v for k, v in doc.items() if k != key}
        with pytest.raises(DocumentError, match=rf"lacks the key\(s\) {key}\b") as info:
            validate(broken, name)
        assert "\n" not in str(info.value)


def test_nested_and_conditional_problems_name_their_path(documents):
    s = copy.deepcopy(documents["structure"][2])
    s["bounds"]["exact"]["duration"]["certificate"]["x0"][0] = [0]
    assert "$.bounds.exact.duration.certificate.x0[0] must be an exact number" in schema_errors(s, "structure")
    t = {k: v for k, v in documents["thresholds"][0].items() if k != "phi_0"}
    assert "lacks the key(s) phi_0" in schema_errors(t, "thresholds")
    o = copy.deepcopy(documents["obsv"][4])
    o["exceptional"][0]["points"][0]["interval"] = ["0", "1"]
    assert "both null (rational) or both given" in schema_errors(o, "obsv")
    v = {**documents["vandermonde"][1], "prime": 5}
    assert "$.prime must not be given with method 'exact'" in schema_errors(v, "vandermonde")
    ring = documents["system"][0]
    assert "$.sampling_period must not be given" in schema_errors({**ring, "sampling_period": "1"}, "system")
    assert "lacks the key(s) sampling_period" in schema_errors({**ring, "time": "continuous"}, "system")
    assert "unknown key(s) 'D'" in schema_errors({**ring, "D": [[0]]}, "system")
    sim = {**documents["simulate"][0], "sigma": [2]}
    assert schema_errors(sim, "simulate").startswith("simulate document: $.sigma[0]")
