"""Every subpackage of ``verify`` is readable as an attribute after ``import verify``."""

from pathlib import Path

import verify

ROOT = Path(verify.__file__).parent


def test_every_subpackage_directory_is_an_attribute():
    folders = sorted(p.name for p in ROOT.iterdir() if (p / "__init__.py").exists())
    assert folders == sorted(verify._SUBPACKAGES)
    for name in folders:
        assert getattr(verify, name).__name__ == f"verify.{name}"
