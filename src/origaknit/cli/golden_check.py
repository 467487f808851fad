"""``origaknit check``: compile jobs and hold them against a folder of golden charts.

The golden folder is check's own. Goldens are ``<subfolder>/<stem>.chart.json``, laid out as
``compile -o`` lays out charts; the manifest :data:`MANIFEST` lists every golden that check
wrote, and ``--prune`` deletes only goldens listed there, so a user's own ``.chart.json``
files beside them are never touched; a ``.gitignore`` written beside them keeps the goldens
visible to git where a ``.gitignore`` above ignores compiled charts.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path, PurePosixPath

from ..errors import OrigaknitError, UsageError, read_limited, shown
from ..io import PATTERN_FORMATS
from ..knit.chart import Chart, read_chart
from .batch import OUT_OF_MEMORY, Job, Result, compile_job, error_line, internal_error

#: The list of goldens check wrote, in the golden folder (one relative path a line).
MANIFEST = "origaknit-goldens.txt"
_MANIFEST_HEAD = ("# Golden charts written by `origaknit check --update`; `--prune` deletes "
                  "only files listed here.\n")
#: Keeps goldens (and the manifest) visible to git where a .gitignore above ignores charts.
GITIGNORE = ("# Written by `origaknit check --update`: golden charts are meant to be "
             "committed,\n# also where a .gitignore above ignores compiled charts.\n"
             f"!*.chart.json\n!{MANIFEST}\n")
GOLDEN_SUFFIX = ".chart.json"

#: Statuses, in the order the summary lists them; the first group is a check's, the second
#: an update's. Only "same" (check) and "new"/"updated"/"unchanged" (update) are success.
CHECK_ORDER = ("same", "changed", "new (no golden)", "no longer compiles", "does not compile",
               "bad golden", "keeping too little (--strict)", "extra golden")
UPDATE_ORDER = ("new", "updated", "unchanged", "no longer compiles", "does not compile",
                "not written", "not stored (--strict)", "removed")
#: An update's failures: the statuses that make its exit status 1.
FAILED_TO_COMPILE = ("no longer compiles", "does not compile", "not written",
                     "not stored (--strict)")
#: Counted besides a pattern's status: a chart that keeps too little of its pattern
#: (:mod:`origaknit.knit.fidelity`) under --strict.
STRICT_FAILURE = "keeping too little (--strict)"
#: Largest manifest read (a line per golden: a million goldens fit).
MAX_MANIFEST_BYTES = 64 * 1024 * 1024


def golden_key(job: Job) -> str:
    """The golden's path inside the golden folder, posix (``fold/miura.chart.json``)."""
    name = f"{job.stem}{GOLDEN_SUFFIX}"
    return f"{job.subdir}/{name}" if job.subdir else name


def golden_path(golden_dir: str | Path, job: Job) -> Path:
    return Path(golden_dir) / golden_key(job)


class CheckWork:
    """A picklable runner: compile one job, compare (or update) its golden chart.

    ``output_dir`` is where diff pictures go (None: none are drawn); with ``dry_run`` an
    update reports what it would write and writes nothing.
    """

    def __init__(self, golden_dir: str, output_dir: str | None, update: bool,
                 dry_run: bool = False) -> None:
        self.golden_dir, self.output_dir = golden_dir, output_dir
        self.update, self.dry_run = update, dry_run

    def prepare(self, jobs: list[Job]) -> None:
        from .batch import prepare_pipeline

        prepare_pipeline(jobs)

    def failed(self, job: Job, reason: str) -> Result:
        """A job that did not compile (refused, stopped, or its worker died)."""
        message = reason if reason.startswith(str(job.source)) else f"{job.source}: {reason}"
        if golden_path(self.golden_dir, job).is_file():
            status, head = "no longer compiles", "no longer compiles"
        else:
            status, head = "does not compile", "does not compile (new, no golden)"
        cause = message[len(str(job.source)) + 2:]
        return Result(job, error=message,
                      extra={"status": status, "report": f"{job.source}: {head}: {cause}"})

    def __call__(self, job: Job) -> Result:
        try:
            chart = compile_job(job)
        except OrigaknitError as exc:
            return self.failed(job, error_line(job, exc))
        except MemoryError:
            return self.failed(job, OUT_OF_MEMORY)
        except Exception as exc:  # noqa: BLE001 - a bug must not stop the check
            return self.failed(job, internal_error(exc))
        result = Result(job, width=chart.width, height=chart.height, fidelity=chart.fidelity)
        golden = golden_path(self.golden_dir, job)
        if self.update:
            return self._update(result, chart, golden)
        if not golden.is_file():
            result.extra = {"status": "new (no golden)",
                            "report": f"{job.source}: new, no golden (check --update writes "
                                      f"{golden})"}
            return result
        try:
            was = read_chart(golden)
        except OrigaknitError as exc:
            result.extra = {"status": "bad golden",
                            "report": f"{job.source}: bad golden: {exc}; check --update "
                                      "rewrites it"}
            return result
        from ..analysis.chart_diff import compare

        diff = compare(was, chart)
        if diff.same:
            result.extra = {"status": "same", "report": ""}
            return result
        from ..machine.profile import load_machine

        report = diff.report(str(job.source), first_needle=job.options.first_needle,
                             needles=load_machine(job.options.machine).needles)
        if self.output_dir is None:
            report += "\n  (check -o DIR draws the changed cells in DIR/<stem>.diff.png)"
        else:
            from ..emit.diff_png import GOLDEN_NAMES, render_diff_png
            from ..io.atomic import write_bytes

            picture = Path(self.output_dir) / job.subdir / f"{job.stem}.diff.png"
            try:
                write_bytes(picture, render_diff_png(diff, GOLDEN_NAMES))
                report += f"\n  changed cells drawn in {picture}"
            except OrigaknitError as exc:
                report += f"\n  (no diff picture: {exc})"
        result.extra = {"status": "changed", "report": report}
        return result

    def _update(self, result: Result, chart: Chart, golden: Path) -> Result:
        from ..analysis.chart_diff import compare
        from ..io.atomic import write_bytes

        why = outside_reason(Path(self.golden_dir), golden_key(result.job))
        if why is not None:
            result.extra = {"status": "not written",
                            "report": f"{shown(str(result.job.source))}: golden not written: "
                                      f"{shown(str(golden))} {why}"}
            return result
        status = "new"
        if result.strict_failure:
            result.extra = {"status": "not stored (--strict)",
                            "report": f"{result.job.source}: golden not stored: the chart "
                                      f"{result.fidelity.words()} (--strict; compile it to see "
                                      "the --width-mm that would keep it)"}
            return result
        if golden.is_file():
            try:
                status = "unchanged" if compare(read_chart(golden), chart).same else "updated"
            except OrigaknitError:
                status = "updated"  # an unreadable golden is rewritten
        if status != "unchanged" and not self.dry_run:
            try:
                write_bytes(golden, chart.to_json().encode("utf-8"))
            except OrigaknitError as exc:
                result.extra = {"status": "not written",
                                "report": f"{shown(str(result.job.source))}: golden not "
                                          f"written: {exc}"}
                return result
        result.extra = {"status": status, "report": ""}
        return result


def outside_reason(golden_dir: Path, key: str) -> str | None:
    """Why the golden ``key`` would lie outside ``golden_dir`` (None: it lies inside): a
    link on the way (a linked subfolder, a linked golden) would take a write or a delete
    out of the folder, so none is followed."""
    if not safe_key(key):
        return "is not a plain path inside the golden folder"
    at = golden_dir
    for part in PurePosixPath(key).parts:
        at = at / part
        if at.is_symlink():
            return f"goes through the link {shown(str(at))}; check never follows links"
    try:
        if not _inside(at.resolve(), golden_dir.resolve()):
            return "lies outside the golden folder"
    except (OSError, RuntimeError):
        return "cannot be resolved"
    return None


def manifest_entries(golden_dir: Path) -> tuple[set[str], list[str]]:
    """The goldens check wrote into ``golden_dir`` (the manifest's entries that are relative
    plain paths inside it, reached through no link), and the entries refused."""
    try:
        data = read_limited(golden_dir / MANIFEST, MAX_MANIFEST_BYTES)
    except OSError:
        return set(), []
    keys: set[str] = set()
    refused: list[str] = []
    for line in _lines(data):
        if not line or line.startswith("#"):
            continue
        if outside_reason(golden_dir, line) is None:
            keys.add(line)
        else:
            refused.append(line)
    return keys, refused


def read_manifest(golden_dir: Path) -> set[str]:
    """The goldens check wrote into ``golden_dir`` (see :func:`manifest_entries`)."""
    return manifest_entries(golden_dir)[0]


def _lines(data: bytes) -> list[str]:
    """The manifest's lines; a name that is not UTF-8 keeps its bytes (surrogate escapes),
    so one such name neither fails the read nor drops the other entries."""
    return [line.strip() for line in data.decode("utf-8", "surrogateescape").splitlines()]


def safe_key(key: str) -> bool:
    """A manifest key that is a relative plain path ending in ``.chart.json``: no ``..``,
    not absolute, no backslash, no control character (a newline would split the line)."""
    path = PurePosixPath(key)
    return (bool(key) and not key.startswith("#") and not path.is_absolute()
            and ".." not in path.parts and "\\" not in key and key.endswith(GOLDEN_SUFFIX)
            and shown(key) == key)


def update_manifest(golden_dir: Path, add: Iterable[str] = (), drop: Iterable[str] = (),
                    gone: Iterable[str] = ()) -> None:
    """Add and drop manifest entries, under the golden folder's lock, on the manifest as
    it is then (two updates at once both count); ``gone`` entries are dropped when their
    golden is not there (listed before being written, by a run that then wrote none)."""
    from ..io.atomic import update_bytes

    added, dropped = {k for k in add if safe_key(k)}, set(drop)
    missing = {k for k in gone if not (golden_dir / k).is_file()}

    def change(data: bytes | None) -> bytes:
        listed = {line for line in _lines(data or b"") if safe_key(line)}
        keys = (listed - dropped - missing) | added
        body = "".join(f"{key}\n" for key in sorted(keys))
        return (_MANIFEST_HEAD + body).encode("utf-8", "surrogateescape")

    try:
        golden_dir.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OrigaknitError(f"cannot create the golden folder: {exc.strerror}",
                             source=str(golden_dir)) from None
    update_bytes(golden_dir / MANIFEST, change, MAX_MANIFEST_BYTES)


def write_gitignore(golden_dir: Path) -> Path | None:
    """The golden folder's ``.gitignore``, unless it has one already."""
    from ..io.atomic import write_bytes

    path = golden_dir / ".gitignore"
    if path.exists():
        return None
    return write_bytes(path, GITIGNORE.encode("utf-8"))


def in_scope(key: str, recursive: bool) -> bool:
    """Whether a golden lies where the check covers whole pattern folders: the golden
    folder's top level, or its tree with ``recursive``."""
    return recursive or "/" not in key


def extra_goldens(golden_dir: Path, jobs: list[Job], *, recursive: bool) -> list[str]:
    """Goldens check wrote (the manifest) in the folder the check covers that no job
    compiles to any more and that are still there."""
    expected = {golden_key(job) for job in jobs}
    return sorted(key for key in read_manifest(golden_dir)
                  if in_scope(key, recursive) and key not in expected
                  and (golden_dir / key).is_file())


def _inside(path: Path, folder: Path) -> bool:
    return path == folder or folder in path.parents


def check_layout(golden_dir: Path, inputs: Iterable[str], jobs: list[Job],
                 output_dir: str | None, *, default_inputs: bool) -> None:
    """Refuse a golden folder that overlaps the patterns or the diff pictures' folder.

    A golden folder holding pattern files is most likely a pattern folder given as
    GOLDEN_DIR; one inside (or around) a pattern folder named on the command line would
    mix goldens and patterns. Without PATTERNS the current folder is searched, leaving the
    golden folder (which then holds no pattern file) out.
    """
    golden = golden_dir.resolve()
    name = str(golden_dir)
    found = next((job.source for job in jobs if _inside(job.source.resolve(), golden)), None)
    if found is None and golden.is_dir():
        for root, folders, files in os.walk(golden):
            folders[:] = sorted(f for f in folders if not f.startswith("."))
            hit = next((f for f in sorted(files) if Path(f).suffix.lower() in PATTERN_FORMATS),
                       None)
            if hit:
                found = Path(root, hit)
                break
    if found is not None:
        hint = ("did you leave out GOLDEN_DIR? (check GOLDEN_DIR [PATTERNS]..., e.g. check "
                "golden patterns)" if default_inputs else
                "keep goldens in a folder of their own (e.g. check golden patterns)")
        raise UsageError(f"the golden folder {name} holds pattern files ({found}): {hint}")
    if not default_inputs:
        for text in inputs:
            folder = Path(text)
            if folder.is_dir() and (_inside(golden, folder.resolve())
                                    or _inside(folder.resolve(), golden)):
                raise UsageError(f"the golden folder {name} overlaps the pattern folder "
                                 f"{text}: keep goldens in a folder of their own, beside the "
                                 "patterns")
    if output_dir is not None:
        out = Path(output_dir).resolve()
        if _inside(out, golden) or _inside(golden, out):
            raise UsageError(f"-o {output_dir} overlaps the golden folder {name}: put diff "
                             "pictures in a folder of their own")


def golden_keys_found(golden_dir: Path) -> set[str]:
    """Every golden in the folder: those the manifest lists and the ``.chart.json`` files."""
    found = {key for key in read_manifest(golden_dir) if (golden_dir / key).is_file()}
    if golden_dir.is_dir():
        found |= {p.relative_to(golden_dir).as_posix()
                  for p in golden_dir.rglob(f"*{GOLDEN_SUFFIX}") if p.is_file()}
    return found


def made_from(golden_dir: Path, jobs: list[Job]) -> Path | None:
    """When goldens exist but none is a pattern's golden here, the folder (resolved) they
    look made from: the patterns' files and the goldens' paths agree below it (goldens made
    with ``check golden patterns`` and checked from the folder above, say). None otherwise."""
    found = golden_keys_found(golden_dir)
    if not found or not jobs or any(golden_key(job) in found for job in jobs):
        return None
    by_name: dict[str, list[PurePosixPath]] = {}
    for key in found:
        by_name.setdefault(PurePosixPath(key).name, []).append(PurePosixPath(key))
    votes: dict[Path, int] = {}
    for job in jobs:
        above = job.source.resolve().parent.parts
        for golden in by_name.get(f"{job.stem}{GOLDEN_SUFFIX}", ()):
            folders = golden.parts[:-1]
            if len(folders) < len(above) and above[len(above) - len(folders):] == folders:
                root = Path(*above[:len(above) - len(folders)])
                votes[root] = votes.get(root, 0) + 1
    if not votes:
        return None
    return max(sorted(votes), key=lambda root: votes[root])


def made_from_hint(golden_dir: Path, jobs: list[Job]) -> str:
    """`` the goldens look made from `check GOLDEN ROOT`...`` (or "" when no folder fits)."""
    root = made_from(golden_dir, jobs)
    if root is None:
        return ""
    nested = " -r" if any("/" in key for key in golden_keys_found(golden_dir)) else ""
    golden = golden_dir.resolve()
    if _inside(golden, root):  # the goldens' folder is inside the patterns' folder
        return (f"the goldens look made from `check {os.path.relpath(golden, root)}` run in "
                f"{os.path.relpath(root)} (the same patterns, checked from another folder)")
    return (f"the goldens look made from `check {golden_dir} {os.path.relpath(root)}{nested}`"
            " (the same patterns, checked from another folder)")
