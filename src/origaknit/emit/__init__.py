"""Emitters: a chart -> files. All outputs of one compile are written atomically together."""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from ..errors import OrigaknitError, clipped
from ..formats import OPTIONAL, SUFFIXES, parse_formats
from ..io.atomic import replace_all, write_bytes
from ..knit.chart import Chart
from ..options import CompileOptions


class _Render:
    """One compile's outputs: the options they read, and the plan, built once and shared."""

    def __init__(self, options: CompileOptions) -> None:
        self.options = options
        self._plan: Any = None
        self._report: Any = None
        #: the plan's feasibility warnings, for the summary
        self.notes: list[str] = []
        #: selection outputs the instructions name that were not written: format -> why
        self.unwritten: dict[str, str] = {}

    def plan(self, chart: Chart) -> Any:
        if self._plan is None:
            from ..machine.plan import build_plan
            from .instructions import check_lines

            self._plan = build_plan(chart, options=self.options)
            self.notes = [f"plan: {line}" for line in check_lines(self._plan.checks)]
        return self._plan

    def report(self, chart: Chart) -> Any:
        if self._report is None:
            from ..analysis.report import predict

            self._report = predict(chart, self.options)
        return self._report


def _json(chart: Chart, job: _Render) -> bytes:
    return chart.to_json().encode("utf-8")


def _txt(chart: Chart, job: _Render) -> bytes:
    from .text import render_text

    return render_text(chart).encode("utf-8")


def _png(chart: Chart, job: _Render) -> bytes:
    from .png import render_png

    return render_png(chart, options=job.options)


def _instructions(chart: Chart, job: _Render) -> bytes:
    from .instructions import render_instructions

    return render_instructions(job.plan(chart), unwritten=job.unwritten).encode("utf-8")


def _plan(chart: Chart, job: _Render) -> bytes:
    return job.plan(chart).to_json().encode("utf-8")


def _preview(chart: Chart, job: _Render) -> bytes:
    from .preview import render_preview

    return render_preview(chart, job.options)


def _needles(chart: Chart, job: _Render) -> bytes:
    from .cards import render_needles_png

    return render_needles_png(job.plan(chart), invert=job.options.selection_invert,
                              mirror=job.options.selection_mirror)


def _knitout(chart: Chart, job: _Render) -> bytes:
    from .knitout import render_knitout

    return render_knitout(chart, job.options.vbed)


def _page(chart: Chart, job: _Render) -> bytes:
    from .page import render_page

    return render_page(job.plan(chart), job.report(chart), job.unwritten)


def _report(as_json: bool) -> Callable[[Chart, _Render], bytes]:
    def render(chart: Chart, job: _Render) -> bytes:
        report = job.report(chart)
        return (report.to_json() if as_json else report.to_markdown()).encode("utf-8")

    return render


def _card(kind: str, text: bool) -> Callable[[Chart, _Render], bytes]:
    def render(chart: Chart, job: _Render) -> bytes:
        from .cards import render_card

        return render_card(job.plan(chart), kind, text=text)

    return render


#: format name -> renderer (suffixes in :mod:`.formats`)
RENDERERS: dict[str, Callable[[Chart, _Render], bytes]] = {
    "json": _json,
    "txt": _txt,
    "png": _png,
    "instructions": _instructions,
    "plan": _plan,
    "preview": _preview,
    "needles": _needles,
    "punchcard": _card("punchcard", text=False),
    "punchcard-txt": _card("punchcard", text=True),
    "ec1": _card("ec1", text=False),
    "knitout": _knitout,
    "report": _report(as_json=False),
    "report-json": _report(as_json=True),
    "html": _page,
}


def with_referred(chart: Chart, job: _Render, chosen: tuple[str, ...]) -> tuple[str, ...]:
    """``chosen`` and the selection outputs the instructions (and the knitting page) name:
    the needles image and the EC1 sheet, or the punchcard, when the plan's tuck rows read a
    selection, so that the page and the files it names are written together."""
    from .instructions import referred_outputs

    return tuple(dict.fromkeys((*chosen, *referred_outputs(job.plan(chart)))))


def output_paths(stem: str, out_dir: str | Path, formats: Iterable[str]) -> dict[str, Path]:
    return {f: Path(out_dir) / f"{stem}{SUFFIXES[f]}" for f in formats}


def write_outputs(chart: Chart, out_dir: str | Path, stem: str,
                  formats: str | Iterable[str] | None = None,
                  timings: dict[str, float] | None = None,
                  options: CompileOptions | None = None,
                  notes: list[str] | None = None,
                  skipped: dict[str, str] | None = None) -> list[Path]:
    """Render every format first, then move them into place; on any failure nothing is left.

    ``formats`` is ``"json,png"`` or a list of names (default: the options' formats, else
    json, txt and png). An optional format this pattern cannot make (a punchcard without a
    repeat, say) is left out and the others are still written: ``skipped`` (if given)
    receives each such format and the reason, else ``notes`` a line for it. The command line
    makes a skipped format its user asked for an exit status of 1, unless it is a selection
    output and another output one of the machine's routes reads was written (ec1 refused
    beside a written needles image: the knitter has a route).
    """
    options = options or CompileOptions()
    chosen = parse_formats(formats) if formats is not None else options.formats
    out = Path(out_dir)
    job = _Render(options)
    asked = set(chosen)
    if {"instructions", "html"} & set(chosen):
        chosen = with_referred(chart, job, chosen)
    rendered = {}
    # the instructions and the knitting page last: they mark the selection files that could
    # not be written
    for fmt in sorted(chosen, key=lambda f: f in ("instructions", "html")):
        start = time.perf_counter()
        try:
            rendered[fmt] = RENDERERS[fmt](chart, job)
        except OrigaknitError as exc:
            # imported only when a renderer refuses: the selection module loads the planner
            from ..machine.selection import SelectionError

            if fmt not in OPTIONAL or not isinstance(exc, SelectionError):
                raise
            job.unwritten[fmt] = exc.message
            if fmt.endswith("-txt"):
                continue
            if fmt not in asked:
                if notes is not None:
                    notes.append(f"{SUFFIXES[fmt].lstrip('.')}, which the instructions name, "
                                 f"not written: {exc.message}")
            elif skipped is not None:
                skipped[fmt] = exc.message
            elif notes is not None:
                notes.append(f"no {SUFFIXES[fmt].lstrip('.')}: {exc.message}")
            continue
        if timings is not None:
            timings[fmt] = time.perf_counter() - start
    if out.exists() and not out.is_dir():
        raise OrigaknitError("the output folder is a file; choose another -o", source=str(out))
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OrigaknitError(f"cannot create output folder: {exc.strerror}",
                             source=str(out)) from None
    if notes is not None:
        notes.extend(n for n in job.notes if n not in notes)
    kept = tuple(f for f in chosen if f in rendered)  # in the order asked, the named ones after
    targets = output_paths(stem, out, kept)
    _check_name_lengths(out, stem, targets.values())
    for target in targets.values():
        if target.is_dir():
            raise OrigaknitError("is a folder, not a file: nothing was written",
                                 source=str(target))
    # an asked-for format this chart cannot make leaves no earlier run's file beside it
    stale = [path for f, path in output_paths(stem, out, chosen).items() if f not in rendered]
    files: dict[Path, bytes | None] = {targets[f]: rendered[f] for f in kept}
    files.update({path: None for path in stale if path.is_file()})
    replace_all(files, out)
    return [targets[f] for f in kept]


def _check_name_lengths(out: Path, stem: str, targets: Iterable[Path]) -> None:
    """Refuse outputs whose names the file system cannot hold (a 250-byte stem leaves no room
    for ``.chart.json``), naming the longest stem that fits, before anything is written."""
    try:
        most = os.pathconf(out, "PC_NAME_MAX")
    except (OSError, ValueError, AttributeError):
        most = 255
    longest = max(targets, key=lambda t: len(os.fsencode(t.name)), default=None)
    if longest is None or len(os.fsencode(longest.name)) <= most:
        return
    room = most - (len(os.fsencode(longest.name)) - len(os.fsencode(stem)))
    raise OrigaknitError(f"the output name {clipped(longest.name, 60)} is "
                         f"{len(os.fsencode(longest.name))} bytes, more than the {most} a file "
                         f"name may have here: rename the pattern to a name of at most {room} "
                         "bytes before its suffix")


__all__ = ["RENDERERS", "output_paths", "parse_formats", "write_bytes", "write_outputs"]
