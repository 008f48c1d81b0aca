"""The import graph respects the layers: verify (exact) <- model (float) <- properties.

Every module of the three packages is parsed with ``ast`` and every import is
collected, module-level and function-level (lazy) alike, ``from x import y`` and
``import x``, and imports spelled with ``importlib.import_module("...")`` /
``__import__("...")`` with a literal name.  Then:

* no module of ``verify`` imports ``model`` or ``properties``, except the front door
  (``verify/cli.py`` and ``verify/commands/*``);
* no module of ``model`` imports ``properties``.

The parser is checked on a snippet that hides imports in every way it claims to see.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("verify", "model", "properties")


def imported_modules(source: str) -> set[str]:
    """Every module name imported anywhere in ``source`` (also inside functions)."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0 and node.module:
                found.add(node.module)
                found.update(f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", None)
            if name in ("import_module", "__import__", "_need"):
                found.add(node.args[0].value)
    return found


def _top(name: str) -> str:
    return name.split(".")[0]


def modules() -> list[tuple[str, Path]]:
    out = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            out.append((package, path))
    return out


def _front_door(path: Path) -> bool:
    rel = path.relative_to(ROOT).as_posix()
    return rel == "verify/cli.py" or rel.startswith("verify/commands/")


def test_the_parser_sees_lazy_and_dynamic_imports():
    snippet = '''
import os, model.plant as mp
from properties import checks
def f():
    from model.dos import make_attacker
    import importlib
    importlib.import_module("properties.spec")
    return __import__("model.coders")
class C:
    def g(self):
        from . import sibling          # relative: ignored
'''
    got = {_top(m) for m in imported_modules(snippet)}
    assert got == {"os", "model", "properties", "importlib"}
    assert "properties.spec" in imported_modules(snippet)


def test_every_package_has_modules_to_check():
    counts = {p: sum(1 for q, _ in modules() if q == p) for p in PACKAGES}
    assert all(c >= 3 for c in counts.values()), counts


@pytest.mark.parametrize("package, path", modules(),
                         ids=[p.relative_to(ROOT).as_posix() for _, p in modules()])
def test_layers(package, path):
    tops = {_top(m) for m in imported_modules(path.read_text(encoding="utf-8"))}
    rel = path.relative_to(ROOT).as_posix()
    if package == "verify" and not _front_door(path):
        assert not tops & {"model", "properties"}, \
            f"{rel} imports {sorted(tops & {'model', 'properties'})}: only verify/cli.py and " \
            "verify/commands/ may import upward"
    if package == "model":
        assert "properties" not in tops, f"{rel} imports properties"


def test_the_front_door_does_import_upward():
    # the exemption is used (so the detection works on the real files, not only on the snippet)
    upward = [p.relative_to(ROOT).as_posix() for pkg, p in modules()
              if _front_door(p) and {_top(m) for m in imported_modules(p.read_text())} & {"model"}]
    assert "verify/commands/thresholds.py" in upward and "verify/commands/simulate.py" in upward
