"""The ``origaknit`` command: a thin shell over the library that formats errors and summaries.

Heavy modules (numpy, shapely, svgpathtools, Pillow) are imported inside commands so that
``--help`` and ``--version`` answer at once.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import click

from . import __version__

CONTEXT = {"help_option_names": ["-h", "--help"], "max_content_width": 100}


def _error(message: str) -> None:
    click.echo(f"origaknit: error: {message}", err=True)


def _warn(message: str) -> None:
    click.echo(f"origaknit: warning: {message}", err=True)


@click.group(context_settings=CONTEXT)
@click.version_option(__version__, "-V", "--version", prog_name="origaknit")
def main() -> None:
    """Compile origami crease patterns (SVG, FOLD) into knit charts for folding fabric.

    Charts are seen from the front (knit side), row 1 at the bottom is knitted first and
    stitch 1 is at the left. Run `origaknit compile --help` to start.
    """


@main.command("compile", context_settings=CONTEXT)
@click.argument("patterns", nargs=-1, required=True, metavar="PATTERN...")
@click.option("-g", "--gauge", required=True, metavar="SxR",
              help="Stitches x rows per cm of relaxed plain knitting (3.2x4.1), or per 10 cm "
                   "(32x41/10cm).")
@click.option("-o", "--output-dir", default=".", show_default=True, metavar="DIR",
              type=click.Path(file_okay=False), help="Folder for <stem>.chart.<ext> files.")
@click.option("-f", "--format", "formats", default="json,txt,png", show_default=True,
              metavar="LIST", help="Comma-separated outputs: json, txt, png.")
@click.option("--rules", "rules_file", metavar="FILE", type=click.Path(dir_okay=False),
              help="A YAML rule table laid over the built-in one (see the README).")
@click.option("--width-mm", type=float, metavar="MM", help="Resize the sheet to this width.")
@click.option("--scale", type=float, metavar="FACTOR",
              help="Multiply every length; for a FOLD file without units, mm per file unit.")
@click.option("--no-fusible", is_flag=True, help="Knit everything in the main yarn only.")
@click.option("-q", "--quiet", is_flag=True, help="Print errors only.")
def compile_command(patterns: tuple[str, ...], gauge: str, output_dir: str, formats: str,
                    rules_file: str | None, width_mm: float | None, scale: float | None,
                    no_fusible: bool, quiet: bool) -> None:
    """Compile each PATTERN (.svg or .fold) into a knit chart.

    Example: origaknit compile patterns/preliminary-base.svg --gauge 3.2x4.1 -o out
    """
    from .compiler import compile as compile_pattern
    from .emit import parse_formats, write_outputs
    from .errors import OrigaknitError
    from .gauge import Gauge
    from .rules import load_rules

    try:
        parsed_gauge = Gauge.parse(gauge)
        chosen = parse_formats(formats)
        rules = load_rules(rules_file)
        for label, value in (("--width-mm", width_mm), ("--scale", scale)):
            if value is not None and not value > 0:
                raise click.UsageError(f"{label} must be above zero")
        if width_mm is not None and scale is not None:
            raise click.UsageError("give --width-mm or --scale, not both")
    except OrigaknitError as exc:
        _error(str(exc))
        sys.exit(exc.exit_status)
    except click.UsageError as exc:
        _error(exc.format_message())
        sys.exit(2)
    failed = 0
    for pattern in patterns:
        try:
            chart = compile_pattern(pattern, parsed_gauge, width_mm=width_mm, scale=scale,
                                    rules=rules, fusible=not no_fusible)
            stem = _stem(pattern)
            written = write_outputs(chart, output_dir, stem, chosen)
        except OrigaknitError as exc:
            failed += 1
            message = str(exc)
            _error(message if exc.source else f"{pattern}: {message}")
            continue
        except Exception as exc:  # a bug: keep the one-line promise, allow a traceback on demand
            if os.environ.get("ORIGAKNIT_DEBUG"):
                raise
            failed += 1
            _error(f"{pattern}: internal error ({type(exc).__name__}: {exc}); please report it "
                   "(set ORIGAKNIT_DEBUG=1 for a traceback)")
            continue
        for warning in chart.warnings:
            _warn(f"{pattern}: {warning}")
        if not quiet:
            click.echo(_summary(pattern, chart, written))
    sys.exit(1 if failed else 0)


def _stem(pattern: str) -> str:
    name = Path(pattern).name
    for suffix in (".svg", ".fold"):
        if name.lower().endswith(suffix):
            return name[: -len(suffix)]
    return Path(pattern).stem


def _summary(pattern: str, chart: object, written: list[Path]) -> str:
    from .chart import Chart

    assert isinstance(chart, Chart)
    counts = chart.counts()
    g = chart.gauge
    size = (f"{chart.width} stitches x {chart.height} rows "
            f"({chart.width / g.stitches_per_cm:.1f} x {chart.height / g.rows_per_cm:.1f} cm)")
    kinds = [f"knit {counts['k']} ({counts['fusible']} with fusible)", f"purl {counts['p']}",
             f"tuck {counts['t']}", f"left twist {counts['l']}", f"right twist {counts['r']}"]
    if counts["."]:
        kinds.append(f"no stitch {counts['.']}")
    lines = [f"{pattern}: {size}", "  cells: " + ", ".join(kinds)]
    if chart.warnings:
        lines.append(f"  {len(chart.warnings)} warning(s), printed above")
    lines.append("  wrote " + ", ".join(str(p) for p in written))
    return "\n".join(lines)


if __name__ == "__main__":  # pragma: no cover
    main()
