"""The output formats by name: their file suffixes, and which may be left out.

Kept apart from the renderers (:mod:`origaknit.emit`, whose registry of renderers is checked
against this table) so that naming and checking formats (options, the CLI) loads no stage.
"""

from __future__ import annotations

from collections.abc import Iterable

from .errors import UsageError, did_you_mean

#: format name -> file suffix after the stem
SUFFIXES: dict[str, str] = {
    "json": ".chart.json",
    "txt": ".chart.txt",
    "png": ".chart.png",
    "instructions": ".instructions.md",
    "plan": ".plan.json",
    "preview": ".preview.png",
    "needles": ".needles.png",
    "punchcard": ".punchcard.svg",
    "punchcard-txt": ".punchcard.txt",
    "ec1": ".ec1.svg",
    "knitout": ".k",
    "report": ".report.md",
    "report-json": ".report.json",
    "html": ".knit.html",
}
#: ``--png-proportions``: square cells (easy to count), or cells as wide and tall as a stitch
#: and a row at the gauge, which draws the piece as it comes off the machine
PROPORTIONS = ("square", "gauge")
#: formats that always come with another file
COMPANIONS: dict[str, tuple[str, ...]] = {"punchcard": ("punchcard-txt",),
                                          "report": ("report-json",)}
#: formats a pattern may not be able to make (no tuck rows, no repeat): skipped with a note,
#: the others are still written
OPTIONAL = ("needles", "punchcard", "punchcard-txt", "ec1")


def public_formats() -> list[str]:
    """The names a user may ask for (companions come along by themselves)."""
    return [f for f in SUFFIXES if not any(f in c for c in COMPANIONS.values())]


def parse_formats(text: str | Iterable[str]) -> tuple[str, ...]:
    """``"json,png"`` (or ``["json", "png"]``) -> ``("json", "png")``, refusing unknown names."""
    items = text.split(",") if isinstance(text, str) else [p for t in text for p in t.split(",")]
    names = [item.strip().lower() for item in items if item.strip()]
    unknown = [n for n in names if n not in SUFFIXES]
    if unknown or not names:
        hint = did_you_mean(unknown[0], public_formats()) if len(unknown) == 1 else ""
        raise UsageError(f"unknown format {', '.join(unknown) or '(none)'}{hint}; choose from "
                         f"{', '.join(public_formats())}")
    expanded = [m for n in names for m in (n, *COMPANIONS.get(n, ()))]
    return tuple(dict.fromkeys(expanded))
