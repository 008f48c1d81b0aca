"""The schemas' descriptions (and so the JSON documents reference page) say what was computed,
in user words: no source file (``verify/worsttime/duration.py``), no folder of the source
(``verify/stability``), no private module (``dosbench.cli.commands._duration``)."""

import json
import re
from pathlib import Path

import pytest

import verify.schemas

SCHEMA_DIR = Path(verify.schemas.__file__).resolve().parent
#: a file of the source, a folder of a package, a private module or name in a dotted path
SOURCE_NAME = re.compile(r"[\w/]\.py\b|\b(?:verify|model|properties|dosbench|tests|docs)/"
                         r"|\b[a-z]\w*(?:\.\w+)*\._\w")


def texts(node, path="$"):
    """``(JSON path, text)`` of every ``description`` and ``title`` in a schema."""
    if isinstance(node, dict):
        for key, value in node.items():
            if key in ("description", "title") and isinstance(value, str):
                yield f"{path}.{key}", value
            else:
                yield from texts(value, f"{path}.{key}")
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from texts(value, f"{path}[{i}]")


def source_names(schema: dict) -> dict[str, list[str]]:
    """``JSON path -> the source names its text holds``, for every text that names one."""
    return {path: [m.group(0) for m in SOURCE_NAME.finditer(text)]
            for path, text in texts(schema) if SOURCE_NAME.search(text)}


@pytest.mark.parametrize("file", sorted(p.name for p in SCHEMA_DIR.glob("*.json")))
def test_no_schema_text_names_a_source_file_or_module_path(file):
    assert source_names(json.loads((SCHEMA_DIR / file).read_text(encoding="utf-8"))) == {}


@pytest.mark.parametrize("text", [
    "the threshold (verify/worsttime/duration.py)", "a switched system (verify/stability)",
    "built by dosbench.cli.commands._duration.exact_beside", "see model/control/coders",
    "in app.py",
])
def test_the_check_can_fail(text):
    assert source_names({"properties": {"x": {"description": text}}}) != {}


@pytest.mark.parametrize("text", [
    "re-checked by verify.certify.automaton", "rational strings such as '1/3' or '0.25'",
    "dosbench decide SYSTEM --nu-d-threshold", "nu_d/nu_f pairs", "https://dosbench.invalid/schemas/x.json",
])
def test_user_words_pass(text):
    assert source_names({"description": text}) == {}
