"""Plain wrong inputs to the front doors' functions are the bench's errors, one line each.

Found by probing every exported function of ``dosbench``, ``verify`` and ``model`` with a
string, None, a number or a dict in each place: these raised ``AttributeError`` or
``TypeError`` from deep inside (``'str' object has no attribute 'transitions'``, ``expected
str, bytes or os.PathLike object, not int``, ``'int' object is not iterable``).
"""

import pytest

import dosbench
import verify
from verify.runtime.errors import DosbenchError, InvalidArgument


@pytest.fixture(scope="module")
def plant():
    return verify.load_system("circulant4")


@pytest.mark.parametrize("system", ["abc", None, 5, {"modes": {"a": [[1]]}}])
def test_jsr_of_something_that_is_no_switched_system(system):
    with pytest.raises(InvalidArgument, match=r"a switched system .*parse_switched_system"):
        dosbench.jsr(system)


def test_jsr_of_a_plant_says_what_to_give(plant):
    with pytest.raises(InvalidArgument, match=r"got a verify\.System"):
        dosbench.jsr(plant)


@pytest.mark.parametrize("times", [5, None, 1.5])
def test_received_times_that_are_no_sequence(times):
    with pytest.raises(verify.InputError, match="times must be a sequence of integers"):
        verify.generalized_observability_matrix([[1]], [[1]], times)


@pytest.mark.parametrize("n, rows, match", [
    ("abc", None, "n must be an integer >= 0"),
    (-1, None, "n must be an integer >= 0"),
    (2, [[1, 2], [2, 4]], None),
    (2, "abc", "rows"),
    (2, [[1, 2, 3]], "spanning rows have 3 entries"),
])
def test_subspace_constructor_reads_its_rows(n, rows, match):
    if match is None:
        assert verify.Subspace(n, rows) == verify.Subspace.span(rows)
        return
    with pytest.raises(DosbenchError, match=match):
        verify.Subspace(n, rows)


@pytest.mark.parametrize("query", ["simulate", "thresholds"])
@pytest.mark.parametrize("keyword, value, match", [
    ("R", -1, "R must be a choice name"), ("R", [[1, 0], [0, 1]], "R must be a choice name"),
    ("L", 1.5, "L must be the name of an L or design file"),
])
def test_coder_files_that_are_no_file_names(plant, query, keyword, value, match):
    with pytest.raises(InvalidArgument, match=match):
        getattr(dosbench, query)(plant, scheme="estimate-contractive", N=71, **{keyword: value})


def test_structure_document_stats_must_be_a_dict(plant):
    with pytest.raises(InvalidArgument, match="stats must be a dict"):
        verify.structure_document(plant, stats=[])


@pytest.mark.parametrize("limit, value, error, match", [
    ("max_cycle_length", -1, verify.InputError, "max_cycle_length must be a positive number of steps, got -1"),
    ("max_cycle_length", 0, verify.InputError, "positive number of steps"),
    ("max_cycle_length", "8", InvalidArgument, "max_cycle_length must be a positive integer, got '8'"),
    ("max_steps", 1.5, InvalidArgument, "max_steps must be a positive integer"),
    ("max_lift_walks", -3, verify.InputError, "lifted edges"),
    ("max_vertices", None, InvalidArgument, "max_vertices must be a positive integer"),
])
def test_jsr_search_limits(limit, value, error, match):
    from verify.stability.problem import parse_switched_system

    golden = parse_switched_system({"modes": {"a": [[1, 1], [0, 1]], "b": [[1, 0], [1, 1]]}})
    with pytest.raises(error, match=match):
        dosbench.jsr(golden, **{limit: value})


@pytest.mark.parametrize("keyword, value, match", [
    ("max_cycle_length", -1, "max_cycle_length must be a positive number of steps"),
    ("gains", 1.5, "gains must be a dict with the keys K and/or L or the name of a gains"),
    ("gains", [[1, 2]], "gains must be a dict"),
])
def test_stability_arguments(keyword, value, match):
    with pytest.raises(DosbenchError, match=match):
        dosbench.stability("batch_reactor", varpi=1, **{keyword: value})


@pytest.mark.parametrize("parameters", [-1, 1.5, True])
def test_exceptional_set_parameters_that_are_no_names(parameters):
    family = verify.load_system("oscillator_k", allow_parameters=True)
    with pytest.raises(InvalidArgument, match="parameters must be a name or a sequence of names"):
        dosbench.exceptional_set(family, parameters=parameters)
