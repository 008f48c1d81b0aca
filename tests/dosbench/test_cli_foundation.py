"""CLI skeleton: --help, --version, systems, obsv, and the bad-input contract (exit 2, one line)."""

import json
import subprocess
import sys

import pytest

from dosbench.cli import main


def run(*args):
    proc = subprocess.run([sys.executable, "-m", "dosbench.cli", *args], capture_output=True, text=True)
    return proc.returncode, proc.stdout, proc.stderr


def test_help_lists_commands():
    code, out, _ = run("--help")
    assert code == 0
    for name in ("systems", "obsv"):
        assert name in out


def test_version():
    code, out, _ = run("--version")
    assert code == 0 and out.startswith("dosbench ")


def test_no_command_is_usage_error(capsys):
    assert main([]) == 2


def test_systems_json(capsys):
    assert main(["systems", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {row["name"] for row in data["systems"]} >= {"batch_reactor", "rotation"}


def test_obsv_json(capsys):
    assert main(["obsv", "circulant4", "--times", "1,2,3,5,6,7", "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data == {"system": "circulant4", "n": 4, "times": [1, 2, 3, 5, 6, 7], "rank": 3,
                    "full_column_rank": False}
    assert main(["obsv", "circulant4", "--times", "0,1,2,3", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["rank"] == 4


@pytest.mark.parametrize("args, message", [
    (["obsv", "circulant4", "--times", "0,2,2"], "strictly increasing"),
    (["obsv", "circulant4", "--times", "0,-1"], "non-negative integer"),
    (["obsv", "circulant4", "--times", "a,b"], "non-negative integer"),
    (["obsv", "circulant4", "--times", ""], "comma-separated"),
    (["obsv", "circulant4", "--times", "0,99999999999"], "absurdly large"),
    (["obsv", "nosuch", "--times", "0"], "no file and no embedded system"),
    (["obsv", "missing.toml", "--times", "0"], "no such file"),
    (["obsv", "circulant4"], "required: --times"),
    (["obsv", "circulant4", "--times", "0", "--bogus"], "unrecognized arguments"),
    (["frobnicate"], "invalid choice"),
])
def test_bad_input_one_line_exit_2(args, message):
    code, out, err = run(*args)
    assert code == 2
    assert err.count("\n") == 1, err
    assert message in err
    assert "Traceback" not in err


def test_bad_system_file_one_line(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text('A = [[1, "x"]]\nC = [[1, 0]]\n')
    code, _, err = run("obsv", str(path), "--times", "0,1")
    assert code == 2 and err.count("\n") == 1
    assert "bad.toml: matrix A, row 1, column 2" in err


def test_obsv_does_not_import_heavy_packages():
    code = ("import sys; from dosbench.cli import main; main(['obsv', 'batch_reactor', '--times', '0,1']);"
            "heavy = [m for m in ('control', 'matplotlib', 'scipy') if m in sys.modules];"
            "print('HEAVY:' + ','.join(heavy))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert proc.stdout.strip().splitlines()[-1] == "HEAVY:"


def test_default_gains_do_not_import_python_control():
    """The Section V gains (dlqr, the Kalman gain) come from scipy: python-control and the
    matplotlib it imports cost about 1.2 s of start-up and are not needed."""
    code = ("import sys; from dosbench.cli import main;"
            "main(['thresholds', 'batch_reactor', '--scheme', 'estimate-contractive', '--N', '71']);"
            "heavy = [m for m in ('control', 'matplotlib') if m in sys.modules];"
            "print('HEAVY:' + ','.join(heavy))")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert "nu_d < 0.1064" in proc.stdout and proc.stdout.strip().splitlines()[-1] == "HEAVY:", proc.stderr


@pytest.mark.parametrize("command", [
    ["obsv", "{f}", "--times", "0"],
    ["decide", "{f}", "--varpi", "1"],
    ["certify", "{f}"],
    ["check", "{f}"],
    ["thresholds", "batch_reactor", "--scheme", "estimate-general", "--N", "71", "--R", "{f}"],
])
def test_binary_files_are_bad_input(tmp_path, command):
    binary = tmp_path / "image.json"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    code, _, err = run(*[part.format(f=binary) for part in command])
    assert code == 2 and err.count("\n") == 1 and "not a text file" in err, err
