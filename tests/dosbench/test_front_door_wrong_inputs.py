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
