"""The README stays true: every command is documented, and its first Python snippet runs."""

import re
from pathlib import Path

from verify.cli import COMMANDS

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")


def test_every_command_has_a_readme_section_and_vice_versa():
    documented = set(re.findall(r"^### `dosbench ([a-z][a-z-]*)", README, flags=re.M))
    assert documented == set(COMMANDS)


def test_setup_commands_are_the_two_documented_ones():
    setup = README.split("## Set up on a fresh machine", 1)[1].split("## ", 1)[0]
    blocks = re.findall(r"```sh\n(.*?)```", setup, flags=re.S)
    assert [b.strip() for b in blocks] == ["pip install -e . && dosbench reproduce",
                                           "pip install -e '.[test]' && pytest"]


def test_python_api_snippet_runs():
    api = README.split("## Python API", 1)[1]
    code = re.search(r"```python\n(.*?)```", api, flags=re.S).group(1)
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)   # our own README, not user input
    assert namespace["s"].name == "circulant4"
