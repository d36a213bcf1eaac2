"""Atomic writes: whole files only, with the mode an ordinary write gives (issue 11)."""

from __future__ import annotations

import os
import stat

import pytest

from delaysusp._util.fileio import atomic_write, atomic_write_text


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_atomic_write_respects_the_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        atomic_write_text(tmp_path / "a.csv", "x\n")
        with open(tmp_path / "b.csv", "w") as fh:  # what an ordinary write gives
            fh.write("x\n")
    finally:
        os.umask(old)
    mode = stat.S_IMODE(os.stat(tmp_path / "a.csv").st_mode)
    assert mode == stat.S_IMODE(os.stat(tmp_path / "b.csv").st_mode) == 0o666 & ~umask


def test_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "keep.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_write(target) as fh:
        fh.write("half")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.txt"]
