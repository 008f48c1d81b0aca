"""The expression grammar of parametric system files (verify.exact.expressions): good and bad input.

The good table compares with SymPy expressions built here from objects (never from text);
the bad table pins the message and the 1-based character position of every rejection,
including injection attempts.  A Hypothesis test renders random expression trees to text
and compares our parser with SymPy arithmetic on the same tree.
"""

import re

import pytest
import sympy
from hypothesis import given, strategies as st

from properties.strategies import parametric_polynomials
from verify.runtime.errors import ParseError
from verify.exact.expressions import (MAX_DEGREE, MAX_TEXT, RationalFunction, parameter_context,
                                parse_expression, parse_polynomial, validate_parameter_names)

k, a, b = sympy.symbols("k a b", real=True)
R = sympy.Rational

GOOD = [
    ("k", ("k",), k),
    ("  k\t", ("k",), k),
    ("-0.2077", ("k",), R(-2077, 10000)),
    ("1/3", ("k",), R(1, 3)),
    ("3/-4", ("k",), R(-3, 4)),
    (".5*k", ("k",), k / 2),
    ("1e-3*k + 2E2", ("k",), k / 1000 + 200),
    ("2*k^2 - 1/3", ("k",), 2 * k**2 - R(1, 3)),
    ("2*k**2", ("k",), 2 * k**2),
    ("-k^2", ("k",), -k**2),
    ("(-k)^2", ("k",), k**2),
    ("k^-2", ("k",), k**-2),
    ("k^(-2)", ("k",), k**-2),
    ("k^(+3)", ("k",), k**3),
    ("--k", ("k",), k),
    ("2*-k", ("k",), -2 * k),
    ("(k^2 - 1)/(k + 1)", ("k",), k - 1),
    ("1/(1/k)", ("k",), k),
    ("k^0", ("k",), sympy.Integer(1)),
    ("0^0", ("k",), sympy.Integer(1)),
    ("a - b", ("a", "b"), a - b),
    ("(a + b)^2 / (a*b)", ("a", "b"), (a + b)**2 / (a * b)),
    ("a/b/a", ("a", "b"), 1 / b),
    ("k^64", ("k",), k**64),
    ("7", ("k",), sympy.Integer(7)),
]


@pytest.mark.parametrize("text, names, expected", GOOD)
def test_good_expressions(text, names, expected):
    value = parse_expression(text, names)
    symbols = {"k": k, "a": a, "b": b}
    assert sympy.simplify(value.to_sympy(symbols) - expected) == 0


# (text, names, message fragment, 1-based position or None)
BAD = [
    ("__import__('os')", ("k",), "unknown name '__import__'", 1),
    ("__import__('os').system('rm -rf /')", ("k",), "unknown name '__import__'", 1),
    ("k.real", ("k",), "unexpected '.'", 2),
    ("k.__class__", ("k",), "unexpected '.'", 2),
    ("lambda: 1", ("k",), "unknown name 'lambda'", 1),
    ("lambda k: k", ("k",), "unknown name 'lambda'", 1),
    ("exec('1')", ("k",), "unknown name 'exec'", 1),
    ("[k]", ("k",), "unexpected character '['", 1),
    ("k[0]", ("k",), "unexpected character '['", 2),
    ("f(k)", ("k",), "unknown name 'f'", 1),
    ("sqrt(2)", ("k",), "unknown name 'sqrt'", 1),
    ("k*x", ("k",), "unknown name 'x'", 3),
    ("k; 1", ("k",), "unexpected character ';'", 2),
    ("k, 1", ("k",), "unexpected ','", 2),
    ("'k'", ("k",), "unexpected character \"'\"", 1),
    ("k\n", ("k",), "unexpected character '\\n'", 2),
    ("\u0663", ("k",), "unexpected character", 1),         # Arabic-Indic digit three
    ("k^1.5", ("k",), "exponent must be a literal integer", 3),
    ("k^k", ("k",), "exponent must be a literal integer", 3),
    ("k^(k)", ("k",), "exponent must be a literal integer", 4),
    ("k^65", ("k",), "exponent 65 is out of range", 3),
    ("k^-65", ("k",), "exponent -65 is out of range", 4),
    ("k^99999999999999999999", ("k",), "out of range", 3),
    ("((k^64)^64)^64", ("k",), f"exceeds the limit {MAX_DEGREE}", 8),
    ("k^2^3", ("k",), "chained powers", 4),
    ("k/0", ("k",), "division by the zero polynomial", 2),
    ("k/(k - k)", ("k",), "division by the zero polynomial", 2),
    ("0^-1", ("k",), "division by the zero polynomial", 2),
    ("(k - k)^-2", ("k",), "division by the zero polynomial", 8),
    ("2k", ("k",), "write '*' for multiplication", 2),
    ("k k", ("k",), "write '*' for multiplication", 3),
    ("2(k)", ("k",), "write '*' for multiplication", 2),
    ("k +", ("k",), "unexpected end of text", 4),
    ("(k", ("k",), "missing ')'", 1),
    ("k)", ("k",), "unbalanced ')'", 2),
    ("()", ("k",), "operand is missing", 2),
    ("*k", ("k",), "operand is missing", 1),
    ("", ("k",), "empty expression", None),
    ("   ", ("k",), "empty expression", None),
    ("1e99999", ("k",), "exponent out of range", 1),
    ("(" * 70 + "k" + ")" * 70, ("k",), "nesting deeper than", 65),
    ("-" * 70 + "k", ("k",), "nesting deeper than", 65),
    ("k + " * 1001 + "k", ("k",), f"longer than {MAX_TEXT}", None),
    ("(a+b+c+d+e+f+g+h)^64", tuple("abcdefgh"), "expression too large", 18),
    ("(a+b+c+d+e+f+g+h)^8*(a+b+c+d+e+f+g+h)^8", tuple("abcdefgh"), "expression too large", 18),
]


@pytest.mark.parametrize("text, names, fragment, position", BAD)
def test_bad_expressions_are_one_line_with_the_position(text, names, fragment, position):
    with pytest.raises(ParseError) as info:
        parse_expression(text, names, where="f.toml: matrix A, row 1, column 2")
    message = str(info.value)
    assert "\n" not in message
    assert message.startswith("f.toml: matrix A, row 1, column 2: ")
    assert fragment in message
    if position is not None:
        assert f"at character {position} of" in message


def test_unknown_name_lists_the_declared_parameters():
    with pytest.raises(ParseError, match=r"unknown name 'c' .*\(declared parameters: a, b\)"):
        parse_expression("a*c", ("a", "b"))


@pytest.mark.parametrize("names, fragment", [
    ([], "at least one parameter"),
    (["lambda"], "clashes with a keyword"),
    (["if"], "clashes with a keyword"),
    (["match"], "clashes with a keyword"),
    (["root"], "clashes with a keyword"),
    (["_k"], "must not start with '_'"),
    (["__import__"], "must not start with '_'"),
    (["2k"], "must be an identifier"),
    (["k-1"], "must be an identifier"),
    (["k", "k"], "declared twice"),
    ([3], "must be an identifier"),
    ([f"p{i}" for i in range(9)], "at most 8 parameters"),
])
def test_bad_parameter_names(names, fragment):
    with pytest.raises(ParseError, match=re.escape(fragment)):
        validate_parameter_names(names)


def test_numbers_and_polynomials():
    assert parse_expression(3, ("k",)) == RationalFunction.constant(parameter_context(("k",)), 3)
    assert str(parse_polynomial("k^2/2 - 1", ("k",))) == "1/2*k^2 - 1"
    with pytest.raises(ParseError, match="expected a polynomial"):
        parse_polynomial("1/k", ("k",))
    with pytest.raises(ParseError, match="boolean"):
        parse_expression(True, ("k",))


def test_rational_function_is_in_lowest_terms_with_monic_denominator():
    f = parse_expression("(2*k^2 - 2)/(4*k + 4)", ("k",))
    assert str(f.numerator) == "1/2*k - 1/2" and f.denominator.is_one()
    g = parse_expression("3/(2*k - 4)", ("k",))
    assert str(g.denominator) == "k - 2" and str(g.numerator) == "3/2"
    assert hash(f) == hash(parse_expression("k/2 - 1/2", ("k",)))
    assert g.evaluate({"k": 3}) == 3 / 2
    with pytest.raises(ZeroDivisionError):
        g.evaluate({"k": 2})


@given(parametric_polynomials(("a", "b"), max_degree=3))
def test_polynomial_text_round_trips(text):
    f = parse_expression(text, ("a", "b"))
    assert parse_expression(str(f), ("a", "b")) == f


# ---------------------------------------------------------------- random trees vs SymPy arithmetic

def _trees():
    leaves = st.one_of(
        st.sampled_from(["k", "b"]).map(lambda s: (s, sympy.Symbol(s, real=True))),
        st.integers(0, 20).map(lambda v: (str(v), sympy.Integer(v))),
        st.sampled_from([("1/2", R(1, 2)), ("0.25", R(1, 4)), ("3e-1", R(3, 10))]),
    )

    def extend(children):
        binary = st.tuples(st.sampled_from(["+", "-", "*", "/"]), children, children)
        power = st.tuples(st.just("^"), children, st.integers(-3, 3))
        neg = st.tuples(st.just("neg"), children)
        return st.one_of(binary, power, neg).map(_combine)

    return st.recursive(leaves, extend, max_leaves=8)


def _combine(node):
    op = node[0]
    if op == "neg":
        text, value = node[1]
        return (f"-({text})", -value)
    if op == "^":
        (text, value), e = node[1], node[2]
        return (f"({text})^{e}" if e >= 0 else f"({text})^({e})", _power(value, e))
    (lt, lv), (rt, rv) = node[1], node[2]
    if op == "/":
        value = lv / rv if rv != 0 else sympy.zoo
    else:
        value = {"+": lv + rv, "-": lv - rv, "*": lv * rv}[op]
    return (f"({lt}) {op} ({rt})", value)


def _power(value, e):
    if e < 0 and sympy.simplify(value) == 0:
        return sympy.zoo
    return value ** e


@given(_trees())
def test_parser_agrees_with_sympy_arithmetic_on_random_trees(tree):
    text, value = tree
    value = sympy.cancel(sympy.together(value)) if value.has(sympy.zoo) is False else value
    if value.has(sympy.zoo) or value.has(sympy.nan):
        with pytest.raises(ParseError, match="division by the zero polynomial"):
            parse_expression(text, ("k", "b"))
        return
    try:
        parsed = parse_expression(text, ("k", "b"))
    except ParseError as exc:
        # only the size limits may reject a well-formed tree
        assert "limit" in str(exc) or "bits" in str(exc)
        return
    symbols = {"k": sympy.Symbol("k", real=True), "b": sympy.Symbol("b", real=True)}
    assert sympy.cancel(parsed.to_sympy(symbols) - value) == 0
