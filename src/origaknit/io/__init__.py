"""Readers: each turns one file format into a :class:`~origaknit.model.CreasePattern`."""

from __future__ import annotations

from pathlib import Path

from ..errors import PatternError
from ..model import CreasePattern

READERS = {".svg": "svg", ".fold": "fold"}


def read_pattern(path: str | Path, *, convention: str = "origaknit") -> CreasePattern:
    """Read a crease pattern, choosing the reader by file extension."""
    path = Path(path)
    kind = READERS.get(path.suffix.lower())
    if kind is None:
        known = ", ".join(sorted(READERS))
        raise PatternError(
            f"unknown file type {path.suffix or '(none)'!r}; origaknit reads {known}",
            source=str(path))
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise PatternError("no such file", source=str(path)) from None
    except IsADirectoryError:
        raise PatternError("is a directory, not a pattern file", source=str(path)) from None
    except OSError as exc:
        raise PatternError(f"cannot read: {exc.strerror}", source=str(path)) from None
    try:
        if kind == "svg":
            from .svg import parse_svg

            return parse_svg(data, name=path.name, convention=convention)
        from .fold import parse_fold

        return parse_fold(data, name=path.name)
    except PatternError as exc:
        if exc.source is None:
            exc.source = str(path)
        raise
