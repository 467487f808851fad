"""Batch compiles: inputs (files, folders, globs) -> jobs -> results, serial or in parallel.

Inputs are processed in sorted order and the output folder mirrors the input tree, so the
same inputs give the same files whatever the number of worker processes.
"""

from __future__ import annotations

import glob
import os
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..errors import OrigaknitError, UsageError, listed, shown
from ..io import PATTERN_FORMATS
from ..options import CompileOptions
from .project import options_for

_GLOB_CHARS = set("*?[")


@dataclass(frozen=True)
class Job:
    """One pattern to compile, and where its outputs go relative to the output folder."""

    source: Path
    subdir: str  # posix path under the output folder ('' for the top)
    options: CompileOptions

    @property
    def stem(self) -> str:
        name = self.source.name
        for suffix in PATTERN_FORMATS:
            if name.lower().endswith(suffix):
                return name[: -len(suffix)]
        return self.source.stem

    @property
    def key(self) -> str:
        """The output name without suffix, e.g. ``fold/miura``: two jobs must not share it."""
        return f"{self.subdir}/{self.stem}" if self.subdir else self.stem


@dataclass
class Result:
    """What one job did; ``error`` is set when the pattern failed to compile."""

    job: Job
    width: int = 0
    height: int = 0
    counts: dict[str, int] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
    outputs: tuple[str, ...] = ()
    error: str | None = None
    timings: dict[str, float] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)
    gauge: str = ""
    #: outputs asked for but not written (a punchcard without a repeat ...): format -> why
    missing: dict[str, str] = field(default_factory=dict)
    #: selection outputs asked for and refused while another output of one of the machine's
    #: routes was written (ec1 refused beside a written needles image): format -> why. The
    #: knitter has a route, so these do not make the run incomplete. The reason ends with the
    #: outputs written instead.
    covered: dict[str, str] = field(default_factory=dict)
    #: how much of its pattern the chart keeps (:class:`origaknit.knit.fidelity.Fidelity`)
    fidelity: Any = None

    @property
    def ok(self) -> bool:
        return self.error is None

    @property
    def unfaithful(self) -> bool:
        """Compiled into a chart that keeps too little of its pattern."""
        return self.ok and self.fidelity is not None and not self.fidelity.faithful

    @property
    def strict_failure(self) -> bool:
        """Unfaithful under ``--strict``: the run fails."""
        return self.unfaithful and self.job.options.strict

    @property
    def complete(self) -> bool:
        """Compiled, and every output asked for was written."""
        return self.ok and not self.missing


def _is_pattern(path: Path) -> bool:
    return path.is_file() and path.suffix.lower() in PATTERN_FORMATS


def collect(inputs: Iterable[str], *, recursive: bool = False,
            notes: list[str] | None = None) -> list[tuple[Path, str]]:
    """Expand files, folders and globs into (pattern file, output subfolder), sorted.

    A file found under several names (a link beside the file it names) is one pattern,
    compiled once under the name that is no link, so that its golden and outputs keep the
    real file's name; ``notes`` gets a line per name left out."""
    found: dict[Path, tuple[Path, str]] = {}
    aliases: dict[Path, set[Path]] = {}

    def add(path: Path, root: Path | None) -> None:
        subdir = ""
        if root is not None:
            # as the path is written, not resolved: a symlink to a folder outside the root
            # still mirrors to the subfolder it appears as
            rel = Path(os.path.relpath(path.parent, root))
            subdir = "" if str(rel) == "." or rel.parts[:1] == ("..",) else rel.as_posix()
        real = path.resolve()
        had = found.get(real)
        if had is None:
            found[real] = (path, subdir)
            return
        if had[0] == path:
            return
        aliases.setdefault(real, set()).update((path, had[0]))
        if _alias_rank(path) < _alias_rank(had[0]):
            found[real] = (path, subdir)

    for text in inputs:
        path = Path(text)
        if path.is_dir():
            walker = path.rglob("*") if recursive else path.glob("*")
            for child in walker:
                if _is_pattern(child) and not _hidden(child.relative_to(path)):
                    add(child, path)
        elif not path.exists() and _GLOB_CHARS & set(text):
            root = _static_root(text)
            matches = [Path(m) for m in glob.glob(text, recursive=True)]
            patterns = [m for m in matches if _is_pattern(m)]
            if not patterns:
                raise UsageError(f"{text}: no pattern files match")
            for match in patterns:
                add(match, root)
        else:
            add(path, None)  # a missing or odd file is reported by its compile
    for real, names in sorted(aliases.items()):
        kept = found[real][0]
        left = sorted(str(n) for n in names if n != kept)
        if notes is not None:
            notes.append(f"{shown(listed(left))} and {shown(str(kept))} are one file; "
                         f"compiled once, as {shown(str(kept))}")
    return sorted(found.values(), key=lambda item: (item[1], str(item[0])))


def _alias_rank(path: Path) -> tuple[bool, int, str]:
    """Which of a file's names to compile it under: one that is no link, then the one with
    the fewest links in its folders, then the first by name (the same whatever the walk's
    order)."""
    links = sum(1 for p in (path, *path.parents) if p.is_symlink())
    return path.is_symlink(), links, str(path)


def skipped_folders(inputs: Iterable[str], recursive: bool) -> list[str]:
    """A note per input folder whose subfolders hold patterns that a compile without -r
    leaves out, so that they are not skipped silently."""
    if recursive:
        return []
    notes = []
    for text in inputs:
        path = Path(text)
        if not path.is_dir():
            continue
        skipped = sorted(child.name for child in path.iterdir()
                         if child.is_dir() and not child.name.startswith(".")
                         and any(_is_pattern(p) and not _hidden(p.relative_to(child))
                                 for p in child.rglob("*")))
        if skipped:
            count = f"{len(skipped)} subfolder{'s' if len(skipped) != 1 else ''}"
            notes.append(f"{path}: {count} with pattern files skipped ({listed(skipped)}); "
                         "add -r to compile them too")
    return notes


def _hidden(rel: Path) -> bool:
    return any(part.startswith(".") for part in rel.parts)


def _static_root(pattern: str) -> Path:
    parts = []
    for part in Path(pattern).parts:
        if _GLOB_CHARS & set(part):
            break
        parts.append(part)
    return Path(*parts) if parts else Path(".")


def plan(inputs: Iterable[str], cli: Mapping[str, Any], *, recursive: bool = False,
         use_project: bool = True, notes: list[str] | None = None) -> list[Job]:
    """Jobs for the inputs, refusing two inputs that would write the same output name;
    ``notes`` gets the names of files found twice (see :func:`collect`)."""
    jobs = []
    for path, subdir in collect(inputs, recursive=recursive, notes=notes):
        try:
            options = options_for(path, cli, use_project=use_project)
        except UsageError as exc:
            exc.source = exc.source or str(path)
            raise
        jobs.append(Job(path, subdir, options))
    seen: dict[str, Job] = {}
    for job in jobs:
        other = seen.get(job.key)
        if other is not None:
            raise UsageError(
                f"{other.source} and {job.source} would both write {job.key}.chart.*; "
                "rename one or compile them into different folders")
        seen[job.key] = job
    return jobs


def compile_job(job: Job, timings: dict[str, float] | None = None):  # -> Chart
    """Compile one job's pattern with its settings."""
    from ..compiler import compile as compile_pattern

    return compile_pattern(job.source, options=job.options, timings=timings)


def internal_error(exc: Exception) -> str:
    """A bug, in one line (or re-raised with ORIGAKNIT_DEBUG=1 for its traceback)."""
    if os.environ.get("ORIGAKNIT_DEBUG"):
        raise exc
    return (f"internal error ({type(exc).__name__}: {exc}); please report it (set "
            "ORIGAKNIT_DEBUG=1 for a traceback)")


def error_line(job: Job, exc: OrigaknitError) -> str:
    """One line naming the pattern once: its path, then the cause."""
    if exc.source in (None, str(job.source), job.source.name):
        return f"{shown(str(job.source))}: {exc.message}"
    return f"{shown(str(job.source))}: {exc}"


def _compile_and_write(job: Job, output_dir: str) -> Result:
    from ..emit import write_outputs

    result = Result(job)
    timings: dict[str, float] = {}
    notes: list[str] = []
    try:
        chart = compile_job(job, timings)
        written = write_outputs(chart, Path(output_dir) / job.subdir, job.stem,
                                timings=timings, options=job.options, notes=notes,
                                skipped=result.missing)
    except OrigaknitError as exc:
        result.error = error_line(job, exc)
        return result
    except MemoryError:
        result.error = f"{job.source}: {OUT_OF_MEMORY}"
        return result
    except Exception as exc:  # noqa: BLE001 - a bug must not stop the batch
        result.error = f"{job.source}: {internal_error(exc)}"
        return result
    result.width, result.height = chart.width, chart.height
    result.counts = chart.counts()
    result.warnings = chart.warnings + tuple(notes)
    result.extra = {"cleanup": chart.cleanup, "orientation": chart.orientation}
    result.outputs = tuple(str(p) for p in written)
    result.covered = covered_outputs(job, result.missing, chosen_formats(job, written))
    for fmt in result.covered:
        del result.missing[fmt]
    result.timings = timings
    result.gauge = str(chart.gauge)
    result.fidelity = chart.fidelity
    return result


def chosen_formats(job: Job, written: Iterable[Path]) -> set[str]:
    """The formats among ``written`` (by their file suffixes)."""
    from ..formats import SUFFIXES

    names = {p.name for p in written}
    return {fmt for fmt, suffix in SUFFIXES.items() if f"{job.stem}{suffix}" in names}


def covered_outputs(job: Job, missing: dict[str, str], written: set[str]) -> dict[str, str]:
    """The refused selection outputs in ``missing`` whose selection reaches the machine by
    another route anyway: an output that one of the profile's routes reads was written (a
    plan whose tuck rows cannot go on an EC1 sheet still has its needles image)."""
    from ..machine.profile import load_machine

    selection = {"needles", "ec1", "punchcard"}
    if not selection & set(missing):
        return {}
    machine = load_machine(job.options.machine)
    read = {route.output for route in machine.routes} & written
    return {fmt: f"{why}; {', '.join(sorted(read - {fmt}))} written instead"
            for fmt, why in missing.items() if fmt in selection and read - {fmt}}


#: What a job that ran out of memory reports (not a parse error: the file may be fine).
OUT_OF_MEMORY = ("out of memory while compiling it; the pattern is too large for this "
                 "computer (simplify it, or compile it alone with -j 1)")
#: Seconds a job may run before it is stopped and reported as failed (``--timeout``).
DEFAULT_TIMEOUT = 120.0


def run(jobs: list[Job], work: Callable[[Job], Result], *, workers: int = 1,
        timeout: float | None = None) -> Iterator[Result]:
    """Results in job order. With ``workers`` > 1 or a ``timeout`` (seconds per job) the
    jobs run in worker processes (:mod:`.pool`): a job past its time, or whose worker is
    killed, is reported as failed and the others go on; otherwise they run here."""
    if timeout is None and (workers <= 1 or len(jobs) <= 1):
        for job in jobs:
            yield work(job)
        return
    from .pool import run_pool

    yield from run_pool(jobs, work, workers=workers, timeout=timeout)  # type: ignore[arg-type]


class CompileWork:
    """A picklable job runner for :func:`run` that compiles and writes outputs."""

    def __init__(self, output_dir: str) -> None:
        self.output_dir = output_dir

    def __call__(self, job: Job) -> Result:
        return _compile_and_write(job, self.output_dir)

    def failed(self, job: Job, reason: str) -> Result:
        """The result of a job that could not finish (stopped, or its worker died)."""
        return Result(job, error=f"{job.source}: {reason}")

    def prepare(self, jobs: list[Job]) -> None:
        prepare_pipeline(jobs)


def prepare_pipeline(jobs: list[Job]) -> None:
    """Import the pipeline the jobs need (numpy, shapely, the readers and emitters) in this
    process, so that forked workers start with it instead of each importing it again (a
    batch starts its workers afresh each time)."""
    import importlib

    from .. import compiler  # noqa: F401
    from ..emit import png  # noqa: F401
    from ..io import fold, oripa, svg  # noqa: F401
    from ..pattern import sheet  # noqa: F401

    heavy = ["shapely", "shapely.geometry", "shapely.ops"]
    if any(job.source.suffix.lower() == ".svg" for job in jobs):
        heavy.append("svgpathtools")  # the SVG reader's path parser (imports scipy)
    for name in heavy:
        try:
            importlib.import_module(name)
        except ImportError:
            pass


def default_workers() -> int:
    return os.cpu_count() or 1
