"""The whole-container checks of the strict readers and the large-matrix path of ``exact_matrix``.

The readers check a list by the types of its items and one join of its strings
(``verify.runtime.io._check_tree``), and ``exact_matrix`` reads a row of cached texts with one
``map``: these tests show that they refuse what the item-by-item checks refused, with the same
messages (row and column named), against a naive item-by-item oracle.
"""

from __future__ import annotations

import json

import pytest
from hypothesis import given, strategies as st

from verify.exact.matrices import exact_matrix
from verify.runtime.errors import DocumentError, ParseError, SystemFileError
from verify.runtime.io import MAX_DEPTH, parse_json, parse_toml
from verify.systems.files import parse_system


def _naive_refusal(data, depth=0):
    """The item-by-item oracle: the first reason found to refuse ``data`` (None: accepted)."""
    if isinstance(data, str):
        try:
            data.encode("utf-8")
        except UnicodeEncodeError:
            return "surrogate"
        return None
    if isinstance(data, (dict, list)):
        if depth >= MAX_DEPTH:
            return "deep"
        items = list(data.items()) if isinstance(data, dict) else [(None, v) for v in data]
        for key, value in items:
            reason = _naive_refusal(key, depth) if key is not None else None
            reason = reason or _naive_refusal(value, depth + 1)
            if reason:
                return reason
    return None


_leaf = st.one_of(st.integers(-5, 5), st.booleans(), st.none(),
                  st.sampled_from(["0", "1/3", "é", "\ud800", "a\udfffb", "\ud83d\ude00"]))
_tree = st.recursive(_leaf, lambda inner: st.one_of(
    st.lists(inner, max_size=4),
    st.dictionaries(st.sampled_from(["a", "b", "\udc00"]), inner, max_size=3)), max_leaves=12)


@given(_tree)
def test_the_reader_refuses_exactly_what_the_item_by_item_check_refuses(tree):
    text = json.dumps({"x": tree})         # ensure_ascii: surrogates travel as \\u escapes
    reason = _naive_refusal(json.loads(text))
    if reason is None:
        assert parse_json(text, "t.json") == json.loads(text)
    else:
        with pytest.raises(DocumentError, match="lone surrogate"):
            parse_json(text, "t.json")


def test_a_surrogate_among_a_million_cells_is_found():
    row = ["0"] * 1000
    rows = [list(row) for _ in range(1000)]
    rows[999][998] = "\ud800"
    with pytest.raises(SystemFileError, match=r"^big.json: a string contains a lone surrogate"):
        parse_json(json.dumps({"A": rows}), "big.json", error=SystemFileError)


def test_a_surrogate_in_a_mixed_list_and_in_a_key_is_found():
    with pytest.raises(DocumentError, match="lone surrogate"):
        parse_json('[1, 2.5, null, true, "\\udfff", [3]]', "m.json")
    with pytest.raises(DocumentError, match="lone surrogate"):
        parse_json('{"ok": 1, "\\ud800": 2}', "k.json")
    assert parse_json('["\\ud83d\\ude00", "é"]', "pair.json") == ["\U0001F600", "é"]


def test_depth_is_still_counted_through_lists_of_scalars():
    deep = "[" * (MAX_DEPTH - 1) + '["1", 2]' + "]" * (MAX_DEPTH - 1)
    assert parse_json(deep, "ok.json")
    with pytest.raises(DocumentError, match="nested more than 64 levels deep"):
        parse_json("[" + deep + "]", "deep.json")
    with pytest.raises(DocumentError, match="nested more than 64 levels deep"):
        parse_toml("a = " + "[" * 65 + "]" * 65, "deep.toml")


@pytest.mark.parametrize("bad, where", [((70, 3), "row 71, column 4"), ((0, 0), "row 1, column 1"),
                                        ((99, 99), "row 100, column 100")])
def test_a_bad_entry_of_a_large_matrix_is_named(bad, where):
    rows = [["1/3" if i == j else "0" for j in range(100)] for i in range(100)]
    rows[bad[0]][bad[1]] = "x"
    with pytest.raises(ParseError, match=f"matrix A, {where}: expected a number"):
        exact_matrix(rows, name="A", source="big.json")


def test_a_large_matrix_of_mixed_entries_is_read_exactly():
    import flint

    rows = [[(i * 7 + j) % 5 if (i + j) % 3 else "2/6" for j in range(80)] for i in range(80)]
    rows[5][5] = "0.25"
    M = exact_matrix(rows, name="A")
    assert M[5, 5] == flint.fmpq(1, 4) and M[0, 0] == flint.fmpq(1, 3) and M[0, 1] == 1
    assert M == exact_matrix([row[:] for row in rows][:40] + rows[40:], name="A")


def test_a_ring_file_reads_back_to_the_same_system():
    from verify.exact.matrices import matrix_to_strings
    from verify.systems.examples import ring_consensus

    plant = ring_consensus(80, "2/7", (0, 1, 3))
    doc = {"name": "r", "A": matrix_to_strings(plant.A), "C": matrix_to_strings(plant.C)}
    system = parse_system(parse_json(json.dumps(doc), "r.json", error=SystemFileError), source="r.json")
    assert system.A == plant.A and system.C == plant.C


# -- the indented JSON writer: long lists of strings joined, the same text as json.dumps -------

def _naive_finite(value):
    if isinstance(value, float):
        return value if value == value and abs(value) != float("inf") else None
    if isinstance(value, dict):
        return {k: _naive_finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_naive_finite(v) for v in value]
    return value


_texts = st.sampled_from(["0", "1/3", "é", "\x00", "\x000\x00", "\x007\x00", 'a"\x000\x00', "\\u0000"])
_json_leaf = st.one_of(_texts, st.integers(-3, 3), st.floats(allow_nan=True), st.booleans(), st.none())
_long = st.builds(lambda t, k: [t] * k, _texts, st.integers(60, 70))
_doc = st.recursive(st.one_of(_json_leaf, _long), lambda inner: st.one_of(
    st.lists(inner, max_size=3), st.tuples(inner, inner),
    st.dictionaries(st.sampled_from(["A", "C", "x0"]), inner, max_size=3)), max_leaves=8)


@given(_doc, st.sampled_from([2, 0, 4, "\t"]))
def test_json_text_writes_what_json_dumps_writes(doc, indent):
    from verify.runtime.io import json_text

    assert json_text(doc, indent=indent) == json.dumps(_naive_finite(doc), indent=indent)
    assert json_text(doc, indent=None) == json.dumps(_naive_finite(doc))


def test_json_text_of_a_large_matrix_document():
    from verify.runtime.io import json_text

    doc = {"A": [["0"] * 300 for _ in range(300)], "n": 300, "seconds": float("nan")}
    doc["A"][7][9] = "2/7"
    assert json_text(doc) == json.dumps({**doc, "seconds": None}, indent=2)


@given(st.integers(1, 6), st.integers(1, 6), st.data())
def test_matrix_to_strings_writes_every_entry_as_format_rational(rows, cols, data):
    from fractions import Fraction

    from verify.exact.matrices import matrix_to_strings
    from verify.exact.numbers import format_rational

    value = st.one_of(st.just(0), st.fractions(max_denominator=50), st.integers(-10**30, 10**30))
    table = [[data.draw(value) for _ in range(cols)] for _ in range(rows)]
    expected = [[format_rational(Fraction(v)) for v in row] for row in table]
    assert matrix_to_strings(exact_matrix([[str(Fraction(v)) for v in row] for row in table])) == expected
