"""Writing files so that a reader never sees half of one and a folder never mixes the outputs
of two runs, even when a run is interrupted.

:func:`replace_all` puts every output of one compile in place together or not at all:

1. the output folder is locked (``flock`` on the folder itself), so concurrent runs writing
   into one folder take turns and never take each other's files for leftovers;
2. leftovers of a run that was killed outright (SIGKILL, power loss) are cleared first: a
   half-done replacement is undone from its journal (earlier versions put back, new files
   removed), and its temporary files and backups are deleted. A journal is untrusted input
   (a folder may come from an archive or a repository): one that is not this user's, names
   anything but this tool's files in this folder, or names them other than by its own
   token is left in place, untouched, with a line saying how to remove it; and a target
   whose size, mtime and inode are no longer those the journal recorded (the user edited it
   since) is kept as it is;
3. each file is written to a temporary file beside its target and fsynced;
4. a journal naming every target, temporary file and backup is written and fsynced;
5. with Ctrl-C, SIGTERM, SIGHUP and SIGQUIT held back, earlier versions are hard-linked
   as backups, each temporary file is renamed onto its target, the folder is fsynced and the journal
   deleted (the commit); a failure before the commit puts every earlier version back;
6. a signal that arrived meanwhile is delivered after the commit: the run then stops with
   every file new.

Every file these steps leave behind is named ``.origaknit-<token>[-<n>].*``, so recovery
deletes only files origaknit made; temporary names stay short whatever the target's.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import secrets
import shlex
import shutil
import signal
import stat
import sys
import threading
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path

from ..errors import OrigaknitError, bounded, quoted, read_limited, shown

#: Names of the files a replacement leaves while it runs (and after a SIGKILL).
PREFIX = ".origaknit-"
_JOURNAL = ".journal"
#: Signals held back during the renames: each would otherwise stop the run half-way (a closed
#: terminal sends SIGHUP, Ctrl-\ SIGQUIT).
_HELD = tuple(getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP", "SIGQUIT")
              if hasattr(signal, name))
JOURNAL_FORMAT = "origaknit.journal/2"
#: Largest journal read back (one entry per output of a pattern: a few hundred bytes each).
MAX_JOURNAL_BYTES = 1 << 20


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _fsync_folder(folder: Path) -> None:
    """Make renames and deletions in ``folder`` durable (where folders can be fsynced)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


@contextlib.contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """Hold an exclusive lock on ``folder`` (advisory; released when the process dies)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: no lock, one writer at a time is up to the user
        yield
        return
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        yield
        return
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX)
        except OSError:  # a file system without locks
            pass
        yield
    finally:
        os.close(fd)  # closing releases the lock


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Hold Ctrl-C (SIGINT), SIGTERM, SIGHUP and SIGQUIT back for the block, then deliver
    them: the block
    runs to its end whatever the user presses. Only the main thread handles signals; in
    other threads the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    previous = {}
    for sig in _HELD:
        handler = signal.getsignal(sig)
        if handler is None:  # installed outside Python: leave it alone
            continue
        previous[sig] = signal.signal(sig, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for sig in dict.fromkeys(caught):
            signal.raise_signal(sig)


def _new_name(token: str, index: int, kind: str) -> str:
    """A temporary file's or backup's name: short whatever the target's name (a target may
    take all 255 bytes a name may have)."""
    return f"{PREFIX}{token}-{index}.{kind}"


def _write_temp(temp: Path, data: bytes) -> Stamp:
    """``data`` in the new temporary file ``temp`` beside its target, on disk, usual
    permissions; the file's stamp, which its target keeps once renamed."""
    fd = os.open(temp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666 & ~_umask())
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
            stamp = _stamp(os.fstat(handle.fileno()))
    except BaseException:
        temp.unlink(missing_ok=True)
        raise
    return stamp


#: What identifies one version of a file: (size, mtime in ns, inode). A rename keeps all three,
#: and an edit or a replacement by the user changes at least one.
Stamp = tuple[int, int, int]


def _stamp(info: os.stat_result) -> Stamp:
    return info.st_size, info.st_mtime_ns, info.st_ino


def _backup(target: Path, backup: Path) -> None:
    try:
        os.link(target, backup)
    except OSError:  # no hard links here: a copy does as well
        shutil.copy2(target, backup)


#: Endings of the names this tool writes (outputs, goldens, the manifest, generated and swatch
#: files, diff pictures): a journal naming anything else was not written by it.
OWN_SUFFIXES = (".json", ".txt", ".png", ".md", ".svg", ".k", ".fold")
OWN_NAMES = (".gitignore",)
_TOKEN = re.compile(r"[0-9a-f]{8}")


def _plain_name(name: object) -> bool:
    """A file name of this folder: no separator, not ``.``/``..``, not absolute, no NUL."""
    return (isinstance(name, str) and name not in ("", ".", "..") and "/" not in name
            and "\\" not in name and "\0" not in name and os.sep not in name)


def own_name(name: object) -> bool:
    """Whether ``name`` is a plain name of a file this tool writes."""
    return _plain_name(name) and (str(name).endswith(OWN_SUFFIXES) or name in OWN_NAMES)


class Refused(Exception):
    """A journal recovery does not act on; the message says why."""


def _journal_entries(folder: Path,
                     name: str) -> list[tuple[str, str | None, str | None, Stamp]]:
    """The checked entries of the journal ``name`` in ``folder``: (target, temp, backup,
    stamp of the new file). A journal is untrusted input (a folder may come from anywhere):
    it must be this user's regular file, named by its own token, and name only this tool's
    files in this folder, with the temporary and backup names of that token."""
    token = name[len(PREFIX):-len(_JOURNAL)]
    if not _TOKEN.fullmatch(token):
        raise Refused("its name is not one origaknit gives")
    try:
        info = os.lstat(folder / name)
    except OSError as exc:
        raise Refused(f"cannot be read ({exc.strerror})") from None
    if not stat.S_ISREG(info.st_mode):
        raise Refused("is not a regular file")
    if hasattr(os, "geteuid") and info.st_uid != os.geteuid():
        raise Refused("belongs to another user")
    try:
        text = read_limited(folder / name, MAX_JOURNAL_BYTES).decode("utf-8", "surrogateescape")
        body = json.loads(text)
        assert body["format"] == JOURNAL_FORMAT and body["token"] == token
        entries = body["entries"]
        assert isinstance(entries, list)
    except (OSError, ValueError, KeyError, TypeError, AssertionError):
        if not any(n.startswith(f"{PREFIX}{token}-") and n.endswith(".bak")
                   for n in os.listdir(folder)):
            return []  # torn while written (it is written before any backup or rename)
        raise Refused("cannot be parsed as an origaknit journal") from None
    checked = []
    for index, entry in enumerate(entries):
        try:
            target, temp, backup = entry["target"], entry["temp"], entry["backup"]
            size, mtime, inode = (int(v) for v in entry["stamp"])
        except (KeyError, TypeError, ValueError):
            raise Refused("cannot be parsed as an origaknit journal") from None
        if not own_name(target):
            raise Refused(f"names {quoted(target)}, not a file origaknit writes here")
        removal = temp is None and backup is not None  # an output removed as stale
        if (temp != _new_name(token, index, "tmp") and not removal) or backup not in (
                None, _new_name(token, index, "bak")):
            raise Refused("names temporary files that are not its own")
        if os.path.isdir(folder / target) and not os.path.islink(folder / target):
            raise Refused(f"names the folder {quoted(target)}")
        checked.append((target, temp, backup, (size, mtime, inode)))
    return checked


def _undo(folder: Path, entries: list[tuple[str, str | None, str | None, Stamp]],
          notes: list[str]) -> list[str]:
    """Put back what the journal's replacement changed; a target changed since (the user
    edited or replaced it) is kept as it is, with a note."""
    undone = []
    for target, temp, backup, stamp in entries:
        if temp is None:  # a removal: put the file back unless one is there again
            if backup is not None and not os.path.lexists(folder / target) \
                    and _stamp_of(folder / backup) == stamp:  # the removed file itself
                os.replace(folder / backup, folder / target)
                undone.append(target)
            continue
        if os.path.lexists(folder / temp):
            continue  # never renamed: the target is still its earlier version
        now = _stamp_of(folder / target)
        if now != stamp:
            if now is not None:
                notes.append(f"{shown(str(folder / target))}: not the file an interrupted run "
                             "wrote there (edited or replaced since), so kept as it is")
            continue
        if backup is not None and _regular(folder / backup):
            os.replace(folder / backup, folder / target)
        elif backup is None:
            (folder / target).unlink()
        else:
            continue
        undone.append(target)
    return undone


def _stamp_of(path: Path) -> Stamp | None:
    try:
        return _stamp(os.lstat(path))
    except OSError:
        return None


def _regular(path: Path) -> bool:
    """Whether ``path`` is a regular file (a backup is one: never a link put in its place)."""
    try:
        return stat.S_ISREG(os.lstat(path).st_mode)
    except OSError:
        return False


def recover(folder: Path, notes: list[str] | None = None) -> list[str]:
    """Undo what a killed replacement left in ``folder`` and delete its files; the names of
    the targets put back or removed. A journal that cannot be trusted is left in place with
    everything it names, and a line in ``notes`` (printed when None) says how to remove it.
    Call it holding the folder's lock."""
    try:
        names = [e.name for e in os.scandir(folder) if e.name.startswith(PREFIX)]
    except OSError:
        return []
    if not names:
        return []
    said: list[str] = []
    undone: list[str] = []
    kept: set[str] = set()
    for journal in sorted(n for n in names if n.endswith(_JOURNAL)):
        token = journal[len(PREFIX):-len(_JOURNAL)]
        try:
            undone += _undo(folder, _journal_entries(folder, journal), said)
        except (Refused, OSError) as exc:
            reason = str(exc) if isinstance(exc, Refused) else f"cannot be undone ({exc})"
            kept.add(token)
            path = shlex.quote(str(folder / journal))
            said.append(f"{shown(str(folder / journal))}: a recovery journal that {reason}; "
                        f"nothing it names was touched; if no origaknit run is writing here, "
                        f"remove it with: rm {shown(path)}")
    for name in names:
        if any(name.startswith(f"{PREFIX}{token}") for token in kept):
            continue
        with contextlib.suppress(OSError):
            if not os.path.isdir(folder / name) or os.path.islink(folder / name):
                (folder / name).unlink()
    _fsync_folder(folder)
    if notes is None:
        for line in said:
            sys.stderr.write(f"origaknit: warning: {bounded(line)}\n")
    else:
        notes.extend(said)
    return undone


def replace_all(files: Mapping[Path, bytes | None], folder: Path) -> None:
    """Put every file in place or none (see the module docstring); all targets lie in
    ``folder``. A target whose bytes are None is removed, in the same replacement (the
    stale output of a format this run could not make)."""
    folder = Path(folder)
    try:
        with _locked(folder):
            recover(folder)
            _replace(files, folder)
    except OSError as exc:
        raise OrigaknitError(f"cannot write outputs: {exc.strerror or exc}",
                             source=str(folder)) from None


def update_bytes(path: str | Path, change: Callable[[bytes | None], bytes],
                 max_bytes: int) -> None:
    """Rewrite the file ``path`` as ``change`` makes it from its bytes (None: no such file),
    under its folder's lock, so that two runs updating it at once both count."""
    target = Path(path)
    try:
        with _locked(target.parent):
            recover(target.parent)
            try:
                data: bytes | None = read_limited(target, max_bytes)
            except FileNotFoundError:
                data = None
            _replace({target: change(data)}, target.parent)
    except OSError as exc:
        raise OrigaknitError(f"cannot write: {exc.strerror or exc}",
                             source=str(target)) from None


def _replace(files: Mapping[Path, bytes | None], folder: Path) -> None:
    """:func:`replace_all` with the folder's lock held and its leftovers cleared."""
    token = secrets.token_hex(4)
    temps: dict[Path, Path] = {}
    backups: dict[Path, Path] = {}
    removed: list[Path] = []
    journal = folder / f"{PREFIX}{token}{_JOURNAL}"
    try:
        entries: list[dict[str, object]] = []
        for index, (target, data) in enumerate(files.items()):
            backup = folder / _new_name(token, index, "bak") if target.exists() else None
            if data is None:  # to be removed: an entry with no temporary file
                if backup is None or not target.is_file():
                    continue
                removed.append(target)
                temp_name, stamp = None, _stamp(os.lstat(target))
            else:
                # named before it is made: a signal handled as os.open or _write_temp
                # returns (a Ctrl-C, a worker's SIGTERM) still has the file removed below
                temp = temps[target] = folder / _new_name(token, index, "tmp")
                try:
                    stamp = _write_temp(temp, data)
                except FileExistsError:
                    del temps[target]  # not this run's file: left as it is
                    raise
                temp_name = temp.name
            if backup is not None:
                backups[target] = backup
            entries.append({"target": target.name, "temp": temp_name,
                            "backup": backup.name if backup else None, "stamp": list(stamp)})
        if not entries:
            return
        _write_journal(journal, token, entries)
        with signals_held():
            _commit(folder, temps, backups, removed, journal)
    finally:
        for path in (*temps.values(), *backups.values(), journal):
            with contextlib.suppress(OSError):
                path.unlink()


def _write_journal(journal: Path, token: str, entries: list[dict[str, object]]) -> None:
    fd = os.open(journal, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666 & ~_umask())
    with os.fdopen(fd, "w", encoding="utf-8", errors="surrogateescape") as handle:
        json.dump({"format": JOURNAL_FORMAT, "token": token, "entries": entries}, handle,
                  ensure_ascii=False)
        handle.flush()
        os.fsync(handle.fileno())
    _fsync_folder(journal.parent)


def _commit(folder: Path, temps: dict[Path, Path], backups: dict[Path, Path],
            removed: list[Path], journal: Path) -> None:
    """Backups, renames and removals, fsync, journal deleted: all or, on any failure,
    none."""
    done: list[Path] = []
    try:
        for target, backup in backups.items():
            _backup(target, backup)
        for target, temp in temps.items():
            os.replace(temp, target)
            done.append(target)
        for target in removed:
            target.unlink()
            done.append(target)
        _fsync_folder(folder)
        journal.unlink()  # the commit: from here on the new files stay
    except BaseException:
        for target in reversed(done):
            with contextlib.suppress(OSError):
                if target in backups:
                    os.replace(backups[target], target)
                else:
                    target.unlink()
        raise
    _fsync_folder(folder)


def write_bytes(path: str | Path, data: bytes) -> Path:
    """Write one file atomically (as :func:`replace_all` does), creating its folder."""
    target = Path(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OrigaknitError(f"cannot write: {exc.strerror}", source=str(target)) from None
    try:
        replace_all({target: data}, target.parent)
    except OrigaknitError as exc:
        raise OrigaknitError(exc.message.replace("cannot write outputs", "cannot write"),
                             source=str(target)) from None
    return target
