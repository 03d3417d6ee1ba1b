"""The output folder's lock: what a run that stops early leaves behind."""

from __future__ import annotations

import pytest

from racketopt.errors import BadInput, Interrupted
from racketopt.io.lock import LOCK_FILE, run_lock


@pytest.mark.parametrize("stop", [BadInput("bad"), KeyboardInterrupt(), Interrupted(None, "")],
                         ids=["bad input", "ctrl-c", "interrupted"])
def test_a_run_stopped_before_it_wrote_leaves_no_folder(tmp_path, stop):
    out = tmp_path / "new"
    with pytest.raises(type(stop)):
        with run_lock(out):
            assert (out / LOCK_FILE).exists()
            raise stop
    assert not out.exists()


def test_an_interrupted_run_keeps_what_it_wrote(tmp_path):
    out = tmp_path / "new"
    with pytest.raises(KeyboardInterrupt):
        with run_lock(out):
            (out / "front.json").write_text("{}")
            raise KeyboardInterrupt
    assert sorted(p.name for p in out.iterdir()) == [LOCK_FILE, "front.json"]


def test_a_folder_that_was_there_stays(tmp_path):
    out = tmp_path / "old"
    out.mkdir()
    with pytest.raises(KeyboardInterrupt):
        with run_lock(out):
            raise KeyboardInterrupt
    assert out.is_dir()


def test_a_run_that_ends_keeps_its_lock_file(tmp_path):
    """The lock file stays after a finished run (removing it could let two runs lock two files)."""
    out = tmp_path / "new"
    with run_lock(out):
        (out / "result.json").write_text("{}")
    assert (out / LOCK_FILE).exists()
