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


def test_the_parents_a_stopped_run_made_go_too_but_not_the_others(tmp_path):
    """results/compare/flags of a fresh checkout: a Ctrl-C leaves neither flags nor compare (nor results)."""
    kept = tmp_path / "results"
    kept.mkdir()
    (kept / "other").mkdir()
    out = kept / "compare" / "flags"
    with pytest.raises(KeyboardInterrupt):
        with run_lock(out):
            raise KeyboardInterrupt
    assert sorted(p.name for p in kept.iterdir()) == ["other"]


def test_the_folder_is_removed_while_its_lock_is_held(tmp_path, monkeypatch):
    """Removed after the lock was released, a second run could lock the old file and a third a new one."""
    from racketopt.errors import ConfigError
    from racketopt.io import lock

    real, seen = lock._remove_if_only_lock, []

    def check_then_remove(made):
        with pytest.raises(ConfigError, match="in use by another run"):
            with lock.folder_lock(made[0]):
                pass
        seen.append(made)
        real(made)

    monkeypatch.setattr(lock, "_remove_if_only_lock", check_then_remove)
    out = tmp_path / "new"
    with pytest.raises(KeyboardInterrupt):
        with run_lock(out):
            raise KeyboardInterrupt
    assert seen and not out.exists()


def test_a_lock_file_removed_while_it_was_being_locked_is_locked_again(tmp_path, monkeypatch):
    """The file locked must still be the one at .lock: else the lock is taken again on the new one."""
    from racketopt.io import lock

    out = tmp_path / "run"
    out.mkdir()
    real_flock, calls = lock.fcntl.flock, []

    def flock_then_replace(fd, op):
        real_flock(fd, op)
        if not calls:                                  # another run removes the file just after our lock
            (out / LOCK_FILE).unlink()
            (out / LOCK_FILE).write_text("")
        calls.append(fd)

    monkeypatch.setattr(lock.fcntl, "flock", flock_then_replace)
    with lock.folder_lock(out) as path:
        assert len(calls) == 2
        assert (out / LOCK_FILE).read_text().split()[0] == str(__import__("os").getpid())
    assert path == out / LOCK_FILE
