"""One root exception, so callers can catch everything origaknit refuses with one clause.

The CLI prints ``str(error)`` as a single line and exits with ``error.exit_status``.
"""

from __future__ import annotations

import errno
import os
import re
import stat
from collections.abc import Callable
from pathlib import Path

#: Longest an item of a listed message may be before it is cut (a name, a value).
ITEM_CHARS = 120


def clipped(text: str, limit: int = ITEM_CHARS) -> str:
    """``text`` cut to ``limit`` characters (with an ellipsis), so one odd value cannot make a
    message line megabytes long."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def quoted(value: object, limit: int = ITEM_CHARS) -> str:
    """``repr(value)`` cut to ``limit`` characters, for a value quoted in a message."""
    return clipped(repr(value), limit)


def did_you_mean(name: object, known: list[str] | tuple[str, ...]) -> str:
    """`` (did you mean 'kniterate'?)`` for a misspelt name close to a known one, else ""."""
    import difflib

    if not isinstance(name, str):
        return ""
    close = difflib.get_close_matches(name.lower(), list(known), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def listed(items: list[str], limit: int = 5, sep: str = ", ", last: str = " and ",
           total: int | None = None) -> str:
    """``a, b, c, d, e and 3 more``: the first items of a long list, for a one-line message.

    ``sep`` joins the items shown and ``last`` precedes the count of the others
    (``listed(names, 3, " + ", " + ")`` gives ``a + b + c + 4 more``); ``total`` counts
    the list when only its first items were kept.
    """
    shown = sep.join(clipped(str(item)) for item in items[:limit])
    rest = (len(items) if total is None else total) - limit
    return shown + (f"{last}{rest} more" if rest > 0 else "")


#: What a key of a user's YAML file looks like when it is shown in a message.
_KEY_SHAPE = re.compile(r"[A-Za-z0-9_. -]{1,40}")


def key_named(key: object) -> str:
    """A key of the user's file for a message: quoted when it looks like a key, else not
    shown at all, so that a file that is no settings file (``rules: /etc/shadow``) does not
    have a line of it echoed."""
    if isinstance(key, str) and _KEY_SHAPE.fullmatch(key):
        return repr(key)
    return "that is no option name (not shown)"


#: Control characters (C0, DEL, C1) -> their escapes, for :func:`shown`.
_CONTROLS = {c: repr(chr(c))[1:-1] for c in (*range(32), *range(127, 160))}


def shown(text: str) -> str:
    """``text`` with control characters written as escapes (a newline as ``\\n``), so that a
    file name holding one cannot break a one-line message or forge a second line."""
    return text.translate(_CONTROLS)


#: Longest message or warning line, whatever values went into it.
LINE_CHARS = 1000


def bounded(text: str, limit: int = LINE_CHARS) -> str:
    """``text`` cut in the middle to at most ``limit`` characters: a backstop so that no
    message or warning line grows with the input, keeping its start (what) and its end
    (the fix)."""
    if len(text) <= limit:
        return text
    tail = limit // 3
    return text[: limit - tail - 5] + " ... " + text[-tail:]


class OrigaknitError(Exception):
    """Anything origaknit refuses to do; the message is one line a user can act on."""

    exit_status = 1

    def __init__(self, message: str, *, source: str | None = None) -> None:
        message = bounded(shown(message))
        super().__init__(message)
        self.message = message
        self.source = source

    def __str__(self) -> str:
        return f"{shown(self.source)}: {self.message}" if self.source else self.message


class UsageError(OrigaknitError):
    """A bad option value (gauge, scale, rule file path): exit status 2, like click's own."""

    exit_status = 2


class PatternError(OrigaknitError):
    """The crease-pattern file cannot be read or makes no sense as a crease pattern."""


class RulesError(OrigaknitError):
    """The stitch-rule table is malformed."""


class FitError(OrigaknitError):
    """The chart does not fit the machine (too many needles)."""


class KnitoutError(OrigaknitError):
    """The chart cannot be knitted on the v-bed as its profile describes it."""


class ChartFileError(OrigaknitError):
    """A file handed over as a chart is not one (or not readable): unusable input, exit
    status 2, so that ``diff`` keeps 1 for "the charts differ"."""

    exit_status = 2


class NotRegularFile(OSError):
    """A path that names a device, a pipe or a socket: never read (``/dev/zero`` never ends,
    a FIFO blocks until someone writes)."""

    def __init__(self, path: str) -> None:
        super().__init__(errno.EINVAL, "not a regular file (a device, a pipe or a socket)",
                         path)


class FileTooLarge(OSError):
    """A file past the byte limit of what reads it; ``size`` is its size, or the bytes read
    before the limit stopped the read (a file that grows while read)."""

    def __init__(self, path: str, size: int) -> None:
        super().__init__(errno.EFBIG, "too large", path)
        self.size = size


#: Bytes read at a time by :func:`read_limited`.
_READ_CHUNK = 1 << 20


def read_limited(path: str | Path, max_bytes: int) -> bytes:
    """The bytes of the regular file at ``path``, reading at most ``max_bytes``.

    The one way origaknit reads a user's file: the file is opened without blocking (a FIFO
    would wait for a writer) and checked on its open descriptor, so a link to a device, a
    pipe or a socket is refused before a byte is read, and the read stops at the limit
    whatever ``stat`` said (a file that grows meanwhile). Raises ``FileNotFoundError``,
    ``IsADirectoryError``, :class:`NotRegularFile`, :class:`FileTooLarge` or another
    ``OSError``.
    """
    where = os.fspath(path)
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    fd = os.open(where, flags)
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise IsADirectoryError(errno.EISDIR, "Is a directory", where)
        if not stat.S_ISREG(info.st_mode):
            raise NotRegularFile(where)
        if info.st_size > max_bytes:
            raise FileTooLarge(where, info.st_size)
        chunks: list[bytes] = []
        total = 0
        while True:
            chunk = os.read(fd, min(_READ_CHUNK, max_bytes + 1 - total))
            if not chunk:
                return b"".join(chunks)
            chunks.append(chunk)
            total += len(chunk)
            if total > max_bytes:
                raise FileTooLarge(where, total)
    finally:
        os.close(fd)


def read_document(path: str | Path, error: type[OrigaknitError], noun: str, max_bytes: int,
                  too_big: Callable[[int], str]) -> bytes:
    """The bytes of the user's ``noun`` file at ``path`` (a chart file, a plan file), or
    ``error`` in one line naming it: no such file, a folder, a device or pipe, unreadable,
    or larger than ``max_bytes`` (``too_big(size)`` says so; see :func:`read_limited`)."""
    where = str(path)
    try:
        return read_limited(path, max_bytes)
    except FileTooLarge as exc:
        raise error(too_big(exc.size), source=where) from None
    except FileNotFoundError:
        raise error("no such file", source=where) from None
    except IsADirectoryError:
        raise error(f"is a folder, not a {noun}", source=where) from None
    except NotRegularFile:
        raise error(f"is a device, a pipe or a socket, not a {noun}", source=where) from None
    except OSError as exc:
        raise error(f"cannot read: {exc.strerror}", source=where) from None


class Terminated(BaseException):
    """SIGTERM as an exception, so that a terminated run cleans up as Ctrl-C does (a
    BaseException, as KeyboardInterrupt is: no ``except Exception`` swallows it)."""
