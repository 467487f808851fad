"""Files in a folder cannot reach outside it, and nothing runs unbounded: planted journals,
tampered manifests, links, devices and pipes, huge parameters (issue 22)."""

from __future__ import annotations

import json
import os
import shutil

import pytest
from click.testing import CliRunner

from origaknit.cli import main
from origaknit.io import atomic

from conftest import PATTERNS

BASE = PATTERNS / "preliminary-base.svg"


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def lines_of(output: str, kind: str) -> list[str]:
    assert "Traceback" not in output
    return [ln for ln in output.splitlines() if ln.startswith(f"origaknit: {kind}:")]


@pytest.fixture
def folder(tmp_path, monkeypatch):
    """A pattern folder (the current one) and a precious file outside it."""
    work = tmp_path / "work"
    work.mkdir()
    shutil.copy(BASE, work / "p.svg")
    outside = tmp_path / "outside"
    outside.mkdir()
    (outside / "precious.txt").write_text("mine")
    monkeypatch.chdir(work)
    return work, outside / "precious.txt"


def plant(folder, entries, token="0badc0de", body=None):
    journal = folder / f".origaknit-{token}.journal"
    text = body if body is not None else json.dumps(
        {"format": atomic.JOURNAL_FORMAT, "token": token, "entries": entries})
    journal.write_text(text)
    return journal


# --- 1. a journal is untrusted input -------------------------------------------------------

@pytest.mark.parametrize("entry", [
    {"target": "../outside/precious.txt", "temp": "x", "backup": None},
    {"target": "PRECIOUS", "temp": "x", "backup": "payload.txt"},
    {"target": "p.chart.json", "temp": "../x", "backup": None, "stamp": [1, 2, 3]},
])
def test_a_planted_journal_touches_nothing_and_says_so_in_one_line(folder, entry):
    work, precious = folder
    if entry["target"] == "PRECIOUS":
        entry["target"] = str(precious)
    (work / "payload.txt").write_text("payload")
    journal = plant(work, [entry])
    before = work.joinpath("p.svg").read_bytes()
    result = run("compile", "p.svg", "-g", "3.2x4.1", "-q")
    assert result.exit_code == 0
    warned = lines_of(result.output, "warning")
    assert len(warned) == 1 and "rm " in warned[0] and "nothing it names" in warned[0]
    assert precious.read_text() == "mine" and journal.exists()
    assert (work / "payload.txt").read_text() == "payload"
    assert work.joinpath("p.svg").read_bytes() == before
    assert (work / "p.chart.json").exists()  # the run itself went on


def test_a_journal_naming_a_file_it_did_not_write_leaves_it_with_a_note(folder):
    work, _ = folder
    before = work.joinpath("p.svg").read_bytes()
    plant(work, [{"target": "p.svg", "temp": ".origaknit-0badc0de-0.tmp", "backup": None,
                  "stamp": [1, 2, 3]}])
    result = run("compile", "p.svg", "-g", "3.2x4.1", "-q")
    assert result.exit_code == 0 and work.joinpath("p.svg").read_bytes() == before
    assert "kept as it is" in lines_of(result.output, "warning")[0]


def test_a_journal_naming_a_folder_or_torn_with_backups_never_blocks(folder):
    work, _ = folder
    (work / "sub.json").mkdir()
    plant(work, [{"target": "sub.json", "temp": ".origaknit-0badc0de-0.tmp", "backup": None,
                  "stamp": [1, 2, 3]}])
    plant(work, None, token="0badc0df", body='{"format": "origaknit.jour')
    (work / ".origaknit-0badc0df-0.bak").write_text("old")
    for _ in range(2):
        result = run("compile", "p.svg", "-g", "3.2x4.1", "-q")
        assert result.exit_code == 0
        assert len(lines_of(result.output, "warning")) == 2
    assert (work / "sub.json").is_dir()


def test_a_journal_torn_before_any_backup_is_cleared_quietly(folder):
    work, _ = folder
    plant(work, None, body='{"format": "origaknit.jour')
    (work / ".origaknit-0badc0de-0.tmp").write_text("half")
    result = run("compile", "p.svg", "-g", "3.2x4.1", "-q")
    assert result.exit_code == 0 and not lines_of(result.output, "warning")
    assert not list(work.glob(".origaknit-*"))


def test_another_user_s_journal_is_refused(folder, monkeypatch):
    work, _ = folder
    (work / "p.chart.json").write_text("{}")
    stamp = atomic._stamp(os.lstat(work / "p.chart.json"))  # noqa: SLF001 - the test's own
    journal = plant(work, [{"target": "p.chart.json", "temp": ".origaknit-0badc0de-0.tmp",
                            "backup": None, "stamp": list(stamp)}])
    monkeypatch.setattr(atomic.os, "geteuid", lambda: os.lstat(journal).st_uid + 1)
    notes: list[str] = []
    assert atomic.recover(work, notes) == []
    assert "another user" in notes[0] and (work / "p.chart.json").exists()


# --- 4. recovery keeps a file the user edited since ---------------------------------------

def _killed_during_renames(folder, files, when):
    """Run a replacement in a forked child that dies at its ``when``-th rename."""
    pid = os.fork()
    if pid == 0:  # pragma: no cover - the child
        real = os.replace
        calls = []

        def replace(src, dst):
            calls.append(dst)
            if len(calls) == when:
                os._exit(9)
            return real(src, dst)

        atomic.os.replace = replace
        try:
            atomic.replace_all(files, folder)
        finally:
            os._exit(0)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 9


def test_recovery_keeps_an_output_the_user_edited_since_and_says_so(tmp_path):
    a, b = tmp_path / "x.chart.json", tmp_path / "x.chart.txt"
    a.write_text("old a")
    b.write_text("old b")
    _killed_during_renames(tmp_path, {a: b"new a", b: b"new b", tmp_path / "x.k": b"k"}, 3)
    assert a.read_text() == "new a" and b.read_text() == "new b"
    b.write_text("edited by the user")
    notes: list[str] = []
    assert atomic.recover(tmp_path, notes) == ["x.chart.json"]
    assert a.read_text() == "old a" and b.read_text() == "edited by the user"
    assert len(notes) == 1 and "x.chart.txt" in notes[0] and "kept as it is" in notes[0]
    assert not list(tmp_path.glob(".origaknit-*"))


def test_a_255_byte_output_name_is_written(tmp_path):
    target = tmp_path / ("n" * 250 + ".json")
    atomic.write_bytes(target, b"{}")
    assert target.read_bytes() == b"{}" and not list(tmp_path.glob(".origaknit-*"))


# --- 15. every signal that would stop the renames is held ---------------------------------

@pytest.mark.parametrize("name", ["SIGHUP", "SIGQUIT", "SIGINT", "SIGTERM"])
def test_hangup_and_quit_are_held_through_the_renames(name):
    import signal

    sig = getattr(signal, name)
    caught = []
    previous = signal.signal(sig, lambda *_: caught.append("after"))
    try:
        with atomic.signals_held():
            signal.raise_signal(sig)
            caught.append("inside")
    finally:
        signal.signal(sig, previous)
    assert caught == ["inside", "after"]
