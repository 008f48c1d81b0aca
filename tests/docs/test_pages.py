"""The shell examples of the tutorials, how-to guides and explanations run, with their documented exit codes.

Every ``$ dosbench ...`` line of a ``console`` block runs (in-process when it is a plain
command; see ``tests/docs/console_blocks.py``), except in blocks marked
``<!-- docs-test: skip (...) -->`` (slow or long-running), whose commands are still parsed by
the real argument parser.  The Python examples of the pages are doctests of the Sphinx build
(``python -m sphinx -b doctest docs ...``), not run here.
"""

import importlib.util
from pathlib import Path

import pytest

_HERE = Path(__file__).resolve().parent
_spec = importlib.util.spec_from_file_location("docs_console_blocks", _HERE / "console_blocks.py")
console_blocks = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(console_blocks)

DOCS = console_blocks.ROOT / "docs"
PAGES = sorted([*DOCS.glob("tutorials/*.md"), *DOCS.glob("howto/*.md"), *DOCS.glob("explanation/*.md"),
                DOCS / "benchmarks.md"])


@pytest.mark.parametrize("page", PAGES, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_console_examples_run(page, tmp_path):
    ran, skipped = console_blocks.run_page(page.read_text(encoding="utf-8"), tmp_path)
    assert ran or skipped or "```console" not in page.read_text(encoding="utf-8")


def test_the_runner_can_fail(tmp_path):
    """A documented exit code that is wrong, and a flag that does not exist, are caught."""
    with pytest.raises(AssertionError, match="exited 1, documented 0"):
        console_blocks.run_page("```console\n$ dosbench decide circulant4 --varpi 1\n```\n", tmp_path)
    with pytest.raises(AssertionError, match="does not parse"):
        console_blocks.run_page("<!-- docs-test: skip (x) -->\n```console\n"
                                "$ dosbench decide circulant4 --no-such-flag\n```\n", tmp_path)


def test_explanation_pages_exist_with_the_names_docstrings_link_to():
    names = {p.stem for p in DOCS.glob("explanation/*.md")}
    assert names >= {"decision", "worst-time", "duration-frequency", "scale", "families",
                     "certificates", "certified-bounds", "zoom-out", "conservatism"}
