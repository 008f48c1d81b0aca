"""Sphinx configuration of the dosbench documentation site.

Build: ``python -m sphinx -W -b html docs docs/_build/html`` (the ``docs`` extra installs
what it needs); the examples run with ``python -m sphinx -b doctest docs docs/_build/doctest``.
"""

import os
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.dirname(__file__))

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
    "sphinx.ext.intersphinx",
    "numpydoc",
    "sphinxarg.ext",
    "sphinx_copybutton",
]

source_suffix = {".md": "markdown", ".rst": "restructuredtext"}
master_doc = "index"
exclude_patterns = ["_build", "automata", "Thumbs.db", ".DS_Store", "**/README.md"]

myst_enable_extensions = ["colon_fence", "dollarmath", "amsmath", "deflist"]
myst_heading_anchors = 3

autosummary_generate = True
autodoc_default_options = {"members": True, "show-inheritance": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

html_theme = "furo"
html_title = "dosbench"
html_static_path = []

intersphinx_mapping = {}
