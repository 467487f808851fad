"""One root exception, so callers can catch everything origaknit refuses with one clause.

The CLI prints ``str(error)`` as a single line and exits with ``error.exit_status``.
"""

from __future__ import annotations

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
        message = bounded(message)
        super().__init__(message)
        self.message = message
        self.source = source

    def __str__(self) -> str:
        return f"{self.source}: {self.message}" if self.source else self.message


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


def read_document(path: str | Path, error: type[OrigaknitError], noun: str, max_bytes: int,
                  too_big: Callable[[int], str]) -> bytes:
    """The bytes of the user's ``noun`` file at ``path`` (a chart file, a plan file), or
    ``error`` in one line naming it: no such file, a folder, unreadable, or larger than
    ``max_bytes`` (``too_big(size)`` says so before anything is read)."""
    where = str(path)
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > max_bytes:
            raise error(too_big(size), source=where)
        return path.read_bytes()
    except FileNotFoundError:
        raise error("no such file", source=where) from None
    except IsADirectoryError:
        raise error(f"is a folder, not a {noun}", source=where) from None
    except OSError as exc:
        raise error(f"cannot read: {exc.strerror}", source=where) from None
