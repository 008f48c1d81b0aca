"""verify.runtime.io's one writer: UTF-8 text, umask permissions, fsync, all or nothing."""

import os

import pytest

from verify.runtime.errors import InputError
from verify.runtime.io import write_all, write_atomic


def test_text_is_utf8_and_gets_the_umask_permissions(tmp_path):
    target = tmp_path / "out.txt"
    write_atomic(target, "ϖ = 2, ν_d < 1/η\n")
    assert target.read_bytes() == "ϖ = 2, ν_d < 1/η\n".encode("utf-8")
    umask = os.umask(0)
    os.umask(umask)
    assert (target.stat().st_mode & 0o777) == (0o666 & ~umask)
    assert [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def test_a_disk_that_refuses_the_data_writes_nothing(tmp_path, monkeypatch):
    (tmp_path / "a.txt").write_text("old")
    calls = []

    def full_disk(fd):
        calls.append(fd)
        if len(calls) == 2:                         # the second file's flush fails
            raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full_disk)
    with pytest.raises(InputError, match="cannot write second file .*No space left on device"):
        write_all([(tmp_path / "a.txt", "new", "first file"), (tmp_path / "b.txt", b"x", "second file")])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt"]
    assert (tmp_path / "a.txt").read_text() == "old"


def test_every_file_is_synced_before_the_renames(tmp_path, monkeypatch):
    synced = []
    real = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(fd), real(fd)))
    write_all([(tmp_path / "a", "1", "a"), (tmp_path / "b", "2", "b")])
    assert len(synced) >= 3                          # two files and their folder
    assert (tmp_path / "a").read_text() == "1" and (tmp_path / "b").read_text() == "2"
