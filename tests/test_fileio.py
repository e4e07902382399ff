"""Atomic writes: complete files, a readable mode, nothing left behind on failure."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from hormodular.fileio import write_bytes_atomic, write_json_atomic, write_text_atomic


def test_text_and_json_land_whole(tmp_path: Path) -> None:
    write_text_atomic(tmp_path / "a" / "b.txt", "hello\n")
    write_json_atomic(tmp_path / "c.json", {"x": 1})
    assert (tmp_path / "a" / "b.txt").read_text() == "hello\n"
    assert (tmp_path / "c.json").read_text() == '{\n  "x": 1\n}\n'


def test_mode_follows_the_process_umask(tmp_path: Path) -> None:
    umask = os.umask(0o022)
    os.umask(umask)
    path = write_bytes_atomic(tmp_path / "f.bin", b"\x00")
    assert stat.S_IMODE(path.stat().st_mode) == 0o666 & ~umask != 0o600


def test_failed_write_leaves_no_temporary(tmp_path: Path) -> None:
    with pytest.raises(TypeError):
        write_bytes_atomic(tmp_path / "g.bin", "not bytes")  # type: ignore[arg-type]  # the error under test
    assert list(tmp_path.iterdir()) == []
