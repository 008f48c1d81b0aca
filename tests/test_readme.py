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
    api = README.split("## Python API", 1)[1].split("\n## ", 1)[0]
    first, front = re.findall(r"```python\n(.*?)```", api, flags=re.S)[:2]
    namespace: dict = {}
    exec(compile(first, "<README.md>", "exec"), namespace)   # our own README, not user input
    assert namespace["s"].name == "circulant4"
    namespace = {}
    exec(compile(front, "<README.md>", "exec"), namespace)   # the front door snippet
    E = namespace["E"]
    assert repr(E) == "ExceptionalSet(generic rank 2 of 2x2 over Q(k); exceptional: k = 0 (rank 1))"
    assert namespace["verify"].decide(namespace["plant"], varpi=2).verdict == "observable"


def test_property_check_example_runs_and_can_fail():
    """The 'Using the strategies' example: the user's test, run as written (with a few
    examples), then against a coder that claims the wrong rule, where it must fail."""
    import dataclasses

    from hypothesis import Phase, settings

    section = README.split("## Using the strategies in your tests", 1)[1].split("\n## ", 1)[0]
    code = re.search(r"<!-- property-example -->\n```python\n(.*?)```", section, flags=re.S).group(1)
    assert "1 - s" not in code and "GrowthConstants" not in code and len(code.splitlines()) <= 16
    def load():
        namespace: dict = {}
        exec(compile(code, "<README.md>", "exec"), namespace)   # our own README, not user input
        return namespace

    settings(max_examples=5)(load()["test_my_coder"])()
    # the same test against a configuration that claims a wrong theta_a finds a violation
    wrong = load()
    cfg = wrong["cfg"]
    wrong["cfg"] = dataclasses.replace(cfg, constants=dataclasses.replace(
        cfg.constants, theta_a=0.5 * cfg.constants.theta_a))
    try:
        settings(max_examples=20, phases=[Phase.generate])(wrong["test_my_coder"])()
    except AssertionError:
        pass
    else:
        raise AssertionError("the README property test did not catch a wrong theta_a")
