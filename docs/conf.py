"""Sphinx configuration of the dosbench documentation site.

Build (what ``bash tests/ci/docs.sh`` runs): ``python -m sphinx -W --keep-going -b html docs
docs/_build/html``; the examples run with ``python -m sphinx -b doctest docs
docs/_build/doctest``. The ``docs`` extra installs what it needs. ``docs/_ext/dosbench_docs.py``
generates the CLI and API reference, the JSON documents' page and the concordance at every
build.
"""

import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(os.path.dirname(__file__), "_ext"))

project = "dosbench"
author = "dosbench developers"
copyright = "2026, dosbench developers"
release = version = "0.1.0"

extensions = [
    "myst_parser",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.doctest",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",          # MathJax 3 shipped with the site: the math renders offline
    "numpydoc",
    "sphinxarg.ext",
    "sphinx_copybutton",
    "dosbench_docs",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
master_doc = "index"
exclude_patterns = ["_build", "_ext", "_templates", "automata", "Thumbs.db", ".DS_Store",
                    "**/README.md"]
templates_path = ["_templates"]

myst_enable_extensions = ["colon_fence", "dollarmath", "amsmath", "deflist"]
myst_heading_anchors = 3

# The module pages are written by dosbench_docs (autosummary tables, autodoc of each member):
# autosummary itself generates no stubs.
autosummary_generate = False
autodoc_default_options = {"members": True, "show-inheritance": False}
autodoc_typehints = "none"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
numpydoc_xref_param_type = False

# Broken cross-references are errors under -W; see nitpick_ignore_regex for what may stay
# unresolved (names outside this project: the site has no intersphinx, it builds offline).
nitpicky = True
nitpick_ignore_regex = [
    (r"py:.*", r"(flint|sympy|numpy|np|scipy|control|networkx|nx|matplotlib|dask|pyarrow|"
               r"hypothesis|argparse|pathlib|fractions|collections|typing|concurrent|"
               r"multiprocessing|json|os|io|enum|dataclasses|datetime|tomllib)(\..*)?"),
]

doctest_global_setup = "import verify, model, properties"

html_theme = "furo"
html_title = "dosbench"
html_static_path = []

# dosbench_docs: where the JSON Schemas are (default verify/schemas/) and the paper's source
dosbench_schema_dir = os.environ.get("DOSBENCH_DOCS_SCHEMAS", "")
dosbench_paper = os.environ.get("DOSBENCH_DOCS_PAPER", "")

# sphinx -b doctest runs the pages' {doctest} blocks; the docstrings' >>> examples are run by
# pytest (--doctest-modules, with their module's globals), not a second time here.
doctest_test_doctest_blocks = ""
smartquotes = False          # "--varpi" stays two hyphens, quotes stay straight
