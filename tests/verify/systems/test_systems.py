"""System files: TOML/JSON parsing, validation messages, embedded systems, ZOH."""

import json
from fractions import Fraction

import flint
import numpy as np
import pytest

from verify.runtime.errors import DimensionError, ParseError, SystemFileError
from verify.exact.matrices import exact_matrix, matrix_to_numpy
from verify.systems.files import embedded_systems, load_system, parse_system, zoh_discretize

GOOD_TOML = """
name = "toy"
time = "discrete"
A = [[1.38, "-1/2"], [0, 2]]
B = [[0], [1]]
C = [1, 0]
[design]
Q = [[1, 0], [0, 1]]
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def test_good_toml_is_exact(tmp_path):
    s = load_system(write(tmp_path, "toy.toml", GOOD_TOML))
    assert s.name == "toy" and s.n == 2 and s.outputs == 1 and s.inputs == 1
    assert s.A[0, 0] == flint.fmpq(69, 50)  # decimal text, not the binary float
    assert s.design["Q"] == exact_matrix([[1, 0], [0, 1]])


def test_good_json_is_exact(tmp_path):
    text = json.dumps({"time": "discrete", "A": [[1.38, 0], [0, 1]], "C": [[1, 1]]})
    s = load_system(write(tmp_path, "plant.json", text))
    assert s.name == "plant" and s.A[0, 0] == flint.fmpq(69, 50) and s.B is None


BAD = [
    ("unknown.toml", 'A = [[1]]\nC = [[1]]\nfoo = 1\n', SystemFileError,
     r"unknown key\(s\) 'foo'; valid keys are name, description, time"),
    ("nonsquare.toml", 'A = [[1, 2]]\nC = [[1, 2]]\n', DimensionError, r"matrix A: expected a square matrix, got 1x2"),
    ("badC.toml", 'A = [[1, 0], [0, 1]]\nC = [[1, 0, 0]]\n', DimensionError, r"matrix C: expected 2 columns, got 3"),
    ("badB.toml", 'A = [[1, 0], [0, 1]]\nB = [[1]]\nC = [[1, 0]]\n', DimensionError, r"matrix B: expected 2 rows, got 1"),
    ("nan.toml", 'A = [[nan]]\nC = [[1]]\n', ParseError, r"matrix A, row 1, column 1: expected a finite number"),
    ("inf.json", '{"A": [[Infinity]], "C": [[1]]}', SystemFileError, r"non-finite number Infinity"),
    ("text.toml", 'A = [["__import__(\'os\')"]]\nC = [[1]]\n', ParseError, r"row 1, column 1: expected a number"),
    ("bool.toml", 'A = [[true]]\nC = [[1]]\n', ParseError, r"boolean"),
    ("ragged.toml", 'A = [[1, 0], [0]]\nC = [[1, 0]]\n', DimensionError, r"matrix A, row 2: has 1 entries"),
    ("missing.toml", 'A = [[1]]\n', SystemFileError, r"missing key 'C'"),
    ("time.toml", 'time = "hybrid"\nA = [[1]]\nC = [[1]]\n', SystemFileError, r"'time' must be"),
    ("noh.toml", 'time = "continuous"\nA = [[1]]\nC = [[1]]\n', SystemFileError, r"needs 'sampling_period'"),
    ("negh.toml", 'time = "continuous"\nsampling_period = -1\nA = [[1]]\nC = [[1]]\n', SystemFileError,
     r"'sampling_period' must be > 0"),
    ("hdisc.toml", 'sampling_period = 1\nA = [[1]]\nC = [[1]]\n', SystemFileError, r"only for continuous"),
    ("syntax.toml", 'A = [[1\n', SystemFileError, r"not valid TOML"),
    ("syntax.json", '{"A": ', SystemFileError, r"not valid JSON"),
    ("list.json", '[1, 2]', SystemFileError, r"expected a table of keys"),
    ("design.toml", 'A = [[1]]\nC = [[1]]\n[design]\nW = [[1]]\n', SystemFileError,
     r"unknown design key\(s\) 'W'; valid design keys are Q, R"),
    ("empty.toml", 'A = []\nC = [[1]]\n', DimensionError, r"non-empty"),
]


@pytest.mark.parametrize("name, text, error, message", BAD)
def test_bad_files(tmp_path, name, text, error, message):
    path = write(tmp_path, name, text)
    with pytest.raises(error, match=message):
        load_system(path)
    # every message names the file
    with pytest.raises(error, match=name.replace(".", r"\.")):
        load_system(path)


def test_missing_file_and_unknown_name(tmp_path):
    with pytest.raises(SystemFileError, match="no such file"):
        load_system(str(tmp_path / "absent.toml"))
    with pytest.raises(SystemFileError, match="embedded: batch_reactor"):
        load_system("batch_reactr")


def test_embedded_systems():
    names = embedded_systems()
    assert set(names) == {"batch_reactor", "circulant3", "circulant4", "circulant5", "rotation",
                          "oscillator_k", "diag_ab", "consensus_path4"}
    for name in names:
        s = load_system(name, allow_parameters=True)
        assert s.A.nrows() == s.n and s.C.ncols() == s.n and s.B.nrows() == s.n


def test_batch_reactor_sign_fix_and_zoh():
    s = load_system("batch_reactor")
    assert s.time == "continuous" and s.sampling_period == Fraction(1, 5)
    assert s.A_c[3, 2] == flint.fmpq(1343, 1000)  # +1.343, see DESIGN.md (paper prints -1.343)
    A = matrix_to_numpy(s.A)
    assert abs(max(abs(np.linalg.eigvals(A))) - 1.4891) < 5e-5   # theta_a = rho(A) of Section V
    import control  # a runtime dependency: a missing install must fail, not skip
    d = control.c2d(control.ss(matrix_to_numpy(s.A_c), matrix_to_numpy(s.B_c), matrix_to_numpy(s.C), 0), 0.2)
    assert np.allclose(A, d.A, rtol=0, atol=1e-13)
    assert np.allclose(matrix_to_numpy(s.B), d.B, rtol=0, atol=1e-13)


def test_zoh_exact_cases():
    A, B = zoh_discretize(exact_matrix([[0]]), exact_matrix([[1]]), Fraction(1, 4))
    assert A == exact_matrix([[1]]) and B == exact_matrix([["1/4"]])
    A, _ = zoh_discretize(exact_matrix([[-1]]), None, Fraction(1))
    assert float(A[0, 0]) == float(np.exp(-1.0))


def test_roundtrip_to_dict():
    s = load_system("batch_reactor")
    again = parse_system(s.to_dict(), source="roundtrip")
    assert again.A == s.A and again.B == s.B and again.C == s.C
