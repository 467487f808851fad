"""``origaknit check``: compile patterns and hold the charts against golden charts (for CI)."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import click

from .app import (
    CONTEXT,
    Progress,
    compile_options,
    fail,
    main,
    plan_jobs,
    time_limit,
    timeout_option,
    usage,
    workers,
)


@main.command("check", context_settings=CONTEXT,
              short_help="Compare compiled charts with golden charts (for CI).")
@click.argument("golden_dir", metavar="GOLDEN_DIR")
@click.argument("patterns", nargs=-1, metavar="[PATTERNS]...")
@compile_options
@click.option("-o", "--output-dir", metavar="DIR",
              help="Draw each changed chart's cells in DIR/<stem>.diff.png [default: none].")
@click.option("--update", is_flag=True,
              help="Write the golden charts from this compile (new and changed ones).")
@click.option("--prune", is_flag=True,
              help="With --update: delete goldens check wrote that no pattern makes any more.")
@click.option("--force", is_flag=True,
              help="With --update --prune: remove goldens even when that is every golden of "
                   "the folder.")
@click.option("--dry-run", is_flag=True,
              help="With --update: report what would be written and deleted; change nothing.")
@click.option("-j", "--jobs", type=int, metavar="N", help="Worker processes [default: CPUs].")
@click.option("-q", "--quiet", is_flag=True, help="Print differences and errors only.")
@timeout_option
def check_command(golden_dir: str, patterns: tuple[str, ...], cli_settings: dict[str, Any],
                  recursive: bool, no_project: bool, output_dir: str | None, update: bool,
                  prune: bool, force: bool, dry_run: bool, jobs: int | None, quiet: bool,
                  timeout: float | None) -> None:
    """Compile PATTERNS (default: this folder, recursively, leaving GOLDEN_DIR out) and
    compare the charts with the goldens in GOLDEN_DIR.

    Goldens are <stem>.chart.json files laid out as `compile -o GOLDEN_DIR` writes them;
    GOLDEN_DIR/origaknit-goldens.txt lists those check wrote (--prune deletes only those).
    Exit status 1 on any changed chart, new pattern without a golden, extra golden, bad
    golden, or pattern that does not compile; with --update, only for the last. A chart that
    keeps too little of its pattern is warned about (and --update stores it); with --strict
    it fails the check, and --update does not store it.
    """
    from ..errors import OrigaknitError, listed, shown
    from .batch import run
    from .golden_check import (
        CHECK_ORDER,
        FAILED_TO_COMPILE,
        STRICT_FAILURE,
        UPDATE_ORDER,
        CheckWork,
        check_layout,
        extra_goldens,
        golden_key,
        golden_path,
        made_from_hint,
        manifest_entries,
        outside_reason,
        read_manifest,
        update_manifest,
        write_gitignore,
    )

    if prune and not update:
        fail(usage("--prune goes with --update"))
    if dry_run and not update:
        fail(usage("--dry-run goes with --update"))
    if force and not prune:
        fail(usage("--force goes with --update --prune"))
    default_inputs = not patterns
    if default_inputs:
        patterns, recursive = (".",), True
    planned = plan_jobs(patterns, cli_settings, recursive, no_project, quiet)
    golden = Path(golden_dir)
    if golden.exists() and not golden.is_dir():
        fail(usage(f"{golden_dir}: is a file, not a golden folder"))
    if not update and not golden.is_dir():
        fail(usage(f"{golden_dir}: no such golden folder (create it with --update)"))
    try:
        check_layout(golden, patterns, planned, output_dir, default_inputs=default_inputs)
    except OrigaknitError as exc:
        fail(exc)
    elsewhere = made_from_hint(golden, planned)
    folders = any(Path(p).is_dir() for p in patterns)
    if update and prune and not force and not dry_run and folders:
        doomed = extra_goldens(golden, planned, recursive=recursive)
        if doomed and set(doomed) >= set(read_manifest(golden)) & set(
                key for key in read_manifest(golden) if (golden / key).is_file()):
            fail(usage(f"--prune would remove every golden in {golden_dir} ({len(doomed)}), "
                       "as no pattern checked here makes any of them"
                       + (f"; {elsewhere}" if elsewhere else "")
                       + "; give --force if you mean it"))
    progress = Progress([str(job.source) for job in planned], not quiet)
    tally: dict[str, int] = {}
    kept: set[str] = set()
    work = CheckWork(golden_dir, output_dir, update, dry_run)
    limit = time_limit(timeout, len(planned))
    # goldens about to be written are listed first, so that a run killed before its end
    # leaves none that check would neither report nor prune
    listed_first = [golden_key(job) for job in planned
                    if not golden_path(golden, job).exists()
                    and outside_reason(golden, golden_key(job)) is None]
    if update and not dry_run and listed_first:
        try:
            update_manifest(golden, add=listed_first)
        except OrigaknitError as exc:
            fail(exc)
    progress.show()
    for result in run(planned, work, workers=workers(jobs), timeout=limit):
        progress.step()
        status = result.extra["status"]
        tally[status] = tally.get(status, 0) + 1
        if status in ("new", "updated", "unchanged"):
            kept.add(golden_key(result.job))
        if status == "same" or status in ("new", "updated", "unchanged"):
            if not quiet:
                progress.echo(f"{shown(str(result.job.source))}: "
                              f"{_UPDATE_WORDS.get(status, status)}"
                              + (" (dry run)" if dry_run and status != "unchanged" else ""))
        else:
            progress.echo(result.extra["report"])
        if result.unfaithful and status != "not stored (--strict)" and (
                not quiet or result.strict_failure):
            progress.echo(f"origaknit: warning: {result.job.source}: the chart "
                          f"{result.fidelity.words()}"
                          + ("; the golden stores it as it is" if update else "")
                          + " (compile it to see the --width-mm that would keep it; --strict "
                          "fails the check on it)", err=True)
            if result.strict_failure:
                tally[STRICT_FAILURE] = tally.get(STRICT_FAILURE, 0) + 1
        progress.show()
    progress.clear()
    refused = manifest_entries(golden)[1]
    if refused:
        click.echo(f"origaknit: warning: {shown(str(golden / 'origaknit-goldens.txt'))}: "
                   f"{len(refused)} entr{'y' if len(refused) == 1 else 'ies'} refused "
                   f"({shown(listed([repr(k) for k in refused], 3))}): not plain paths inside "
                   "the golden folder reached through no link; nothing they name is touched",
                   err=True)
    extras = extra_goldens(golden, planned, recursive=recursive) if folders else []
    removed = _prune(golden, extras, dry_run) if update and prune else []
    for key in extras:
        path = shown(str(golden / key))
        if key in removed:
            click.echo(f"{path}: {'would be removed' if dry_run else 'removed'} (no pattern "
                       "compiles to it)")
        else:
            tally["extra golden"] = tally.get("extra golden", 0) + 1
            hint = " (--update --prune removes it)" if update else ""
            click.echo(f"{path}: extra golden: no pattern compiles to it{hint}")
    if removed:
        tally["removed"] = len(removed)
    if update and not dry_run and (kept or removed or listed_first):
        try:
            update_manifest(golden, add=kept, drop=removed, gone=listed_first)
            write_gitignore(golden)
        except OrigaknitError as exc:
            fail(exc)
    if elsewhere:
        click.echo(f"check: no golden here is the golden of a pattern checked; {elsewhere}")
    order = UPDATE_ORDER + ("extra golden",) if update else CHECK_ORDER
    summary = ", ".join(f"{tally[k]} {k}" for k in order if tally.get(k)) or "nothing checked"
    click.echo(f"check: {summary}" + (" (dry run: nothing written or removed)"
                                      if dry_run else ""))
    if update:
        bad = sum(tally.get(k, 0) for k in (*FAILED_TO_COMPILE, STRICT_FAILURE))
    else:
        bad = sum(n for k, n in tally.items() if k != "same")
    sys.exit(1 if bad else 0)


_UPDATE_WORDS = {"new": "golden written (new)", "updated": "golden updated",
                 "unchanged": "unchanged"}


def _prune(golden: Path, extras: list[str], dry_run: bool) -> list[str]:
    """Delete the extra goldens (listed in the manifest, so check wrote them); with
    ``dry_run`` only name them."""
    from .golden_check import outside_reason

    removed = []
    for key in extras:
        path = golden / key
        if outside_reason(golden, key) is not None or not path.is_file():
            continue
        if not dry_run:
            try:
                path.unlink()
            except OSError as exc:
                click.echo(f"origaknit: error: {path}: cannot remove: {exc.strerror}",
                           err=True)
                continue
        removed.append(key)
    return removed
