"""The TOML design file (``model.design.files``): written through tomli_w, read back strictly and exactly."""

from __future__ import annotations

import tomllib
from dataclasses import replace

import flint
import numpy as np
import pytest

from model.control.transforms import load_user_transform
from model.design.files import design_file_text, load_design_file, write_design_file
from verify.runtime.errors import DesignError

N71 = 71


def test_design_file_round_trip_and_R_file_compatibility(coro_RL, tmp_path):
    path = tmp_path / "design.toml"
    write_design_file(coro_RL, path)
    f = load_design_file(path, n=4)
    assert f.R.re == coro_RL.R.re and f.R.im is None
    assert f.L == coro_RL.L
    assert f.certificate["scheme"] == "estimate-contractive" and f.certificate["N"] == N71
    assert float(f.certificate["certified_lower"]) == coro_RL.certified_interval[0]
    T = load_user_transform(path, n=4)                   # what --R FILE reads
    assert np.array_equal(T.R.real, coro_RL.R_float)
    assert np.array_equal(f.L_float, coro_RL.L_float)
    assert design_file_text(coro_RL).startswith("# dosbench design file")


def test_singular_R_file_is_rejected_exactly(tmp_path):
    path = tmp_path / "r.toml"
    path.write_text('R = [["1", "1/3"], ["3", "1"]]\n')
    with pytest.raises(DesignError, match="singular"):
        load_design_file(path)


@pytest.mark.parametrize("name, text, message", [
    ("dup.json", '{"R": [[1, 0], [0, 1]], "R": [[2, 0], [0, 1]]}', "duplicate key 'R'"),
    ("nan.json", '{"R": [[NaN, 0], [0, 1]]}', "non-finite number NaN"),
    ("dup.toml", 'R = [[1, 0], [0, 1]]\n[design]\nL = [[1], [0]]\n[design]\nK = [[1, 0]]\n',
     "not valid TOML"),
    ("extra.toml", 'R = [[1, 0], [0, 1]]\n[design]\nQ = [[1]]\n', "may hold K and L only"),
])
def test_design_files_are_read_strictly(tmp_path, name, text, message):
    from verify.runtime.errors import SystemFileError

    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(SystemFileError, match=message):
        load_design_file(path)


def test_design_file_float_literals_are_read_exactly(tmp_path):
    # a TOML float literal is the decimal it spells (verify.runtime.io.parse_toml), not a binary float
    path = tmp_path / "r.toml"
    path.write_text('R = [[0.1, 0], [0, 1.00000000000000000001]]\n[design]\nL = [[0.3], [0]]\n')
    f = load_design_file(path, n=2)
    assert f.R.re[0, 0] == flint.fmpq(1, 10) and f.R.re[1, 1] == flint.fmpq(10**20 + 1, 10**20)
    assert f.L[0, 0] == flint.fmpq(3, 10)


@pytest.mark.parametrize("name", ['a "ring"\nwith\ttabs', "back\\slash ' and \"\"\" quotes", "[design]\nK = 1"])
def test_a_system_name_with_newlines_and_quotes_round_trips(coro, tmp_path, name):
    # the design file's text is tomli_w's (verify.runtime.io.toml_text): the name is one string
    named = replace(coro, problem=replace(coro.problem, system=name))
    text = design_file_text(named)
    assert tomllib.loads(text)["certificate"]["system"] == name
    path = tmp_path / "named.toml"
    write_design_file(named, path)
    f = load_design_file(path, n=4)
    assert f.certificate["system"] == name and f.R.re == coro.R.re and f.L == coro.L
