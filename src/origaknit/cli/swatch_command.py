"""``origaknit swatch`` and ``origaknit gauge``: the paper's step 2, measuring the gauge."""

from __future__ import annotations

import sys

import click

from ..options import DEFAULT_MACHINE
from .app import CONTEXT, fail, main, usage


@main.command("swatch", context_settings=CONTEXT,
              short_help="Write the plans of the gauge swatches (and the paper's samples).")
@click.option("-o", "--output-dir", default=".", show_default=True, metavar="DIR",
              help="Folder for the swatches' instructions and plans.")
@click.option("--machine", default=DEFAULT_MACHINE, show_default=True, metavar="NAME",
              help="Machine profile: sk840, sk840-noribber, sk280 or a .yaml file.")
@click.option("--tension", metavar="DIAL",
              help="The Stitch Dial you knit the panel swatch at (the one swatch with --yarn "
                   "main): compile with it.")
@click.option("--crease-tension", metavar="DIAL",
              help="The Stitch Dial you knit the crease swatch (main yarn alone) at.")
@click.option("--yarn", type=click.Choice(["main+fusible", "main"]), default="main+fusible",
              show_default=True,
              help="The yarn of the panels: main+fusible plans a panel swatch on the intarsia "
                   "carriage and a crease swatch in main yarn; main (for --no-fusible) one "
                   "main-yarn swatch.")
@click.option("--stitches", type=int, default=70, show_default=True, metavar="N",
              help="Swatch width (the manual's 70 needles; measured over the middle 40).")
@click.option("--rows", type=int, default=104, show_default=True, metavar="N",
              help="Swatch height (the manual's 104 rows; measured over the middle 60).")
@click.option("--samples", is_flag=True,
              help="Also plan the paper's eight characterisation samples (needs --gauge).")
@click.option("-g", "--gauge", metavar="SxR", help="The measured gauge, for --samples.")
def swatch_command(output_dir: str, machine: str, tension: str | None,
                   crease_tension: str | None, yarn: str, stitches: int, rows: int,
                   samples: bool, gauge: str | None) -> None:
    """Write the gauge swatches' plans, to knit and measure before compiling a pattern, as
    the SK840 manual's tension swatch (40 stitches x 60 rows measured in a 70 x 104 swatch):
    gauge-swatch-panel.instructions.md and .plan.json (main + fusible, knitted on the intarsia
    carriage as the panels are: its gauge and Stitch Dial are the ones to compile with) and
    gauge-swatch-crease.* (main yarn on the main carriage, as the creases are), or with --yarn
    main one gauge-swatch.*. Each is measured relaxed, never steamed or ironed. With --samples
    --gauge SxR, also the paper's eight single-crease samples (horizontal, vertical, / and \\,
    mountain and valley), charts and plans."""
    from pathlib import Path

    from ..errors import OrigaknitError
    from ..options import convert, problem
    from ..tools.swatch import gauge_swatches, measuring_text, sample_patterns

    for label, dial in (("--tension", tension), ("--crease-tension", crease_tension)):
        try:
            convert("tension", dial)
        except ValueError as exc:
            fail(usage(problem(label, exc, dial)))
    try:
        if samples and gauge is None:
            fail(OrigaknitError("--samples needs --gauge SxR: knit and measure the swatch "
                                "first, then plan the samples at that gauge"))
        from ..emit import write_outputs
        from ..emit.instructions import render_instructions
        from ..io.atomic import write_bytes
        from ..machine.plan import build_plan
        from ..machine.profile import load_machine
        from ..options import CompileOptions

        profile = load_machine(machine)
        out = Path(output_dir)
        written = []
        heat = profile.yarn("fusible").get("heat_set") or {}
        for swatch in gauge_swatches(stitches, rows, yarn, gauge or "3x4",
                                     intarsia=profile.intarsia is not None):
            dial = crease_tension if swatch.role == "crease" else tension
            plan = build_plan(swatch.chart, profile, tension=dial,
                              all_intarsia=swatch.carriage == "intarsia")
            carriage = profile.carriage(swatch.carriage)
            text = (render_instructions(plan, swatch=True) + "\n"
                    + measuring_text(swatch, dial, carriage.name if carriage else "", heat))
            written += [
                write_bytes(out / f"{swatch.name}.instructions.md", text.encode("utf-8")),
                write_bytes(out / f"{swatch.name}.plan.json", plan.to_json().encode("utf-8"))]
        if samples:
            import origaknit

            options = CompileOptions.of(None, gauge=gauge, machine=machine, tension=tension,
                                        formats=("json", "png", "instructions"),
                                        fusible=yarn == "main+fusible")
            for pattern in sample_patterns():
                chart = origaknit.compile(pattern, options=options)
                written += write_outputs(chart, out / "samples", pattern.name, options=options)
    except OrigaknitError as exc:
        fail(exc)
    click.echo("wrote " + ", ".join(str(p) for p in written))


@main.command("gauge", context_settings=CONTEXT,
              short_help="Turn a measured swatch into a --gauge value.")
@click.option("--stitches", type=float, required=True, metavar="N",
              help="Stitches counted across the measured width.")
@click.option("--rows", type=float, required=True, metavar="N",
              help="Rows counted up the measured height.")
@click.option("--width-cm", type=float, required=True, metavar="CM",
              help="Measured width of those stitches, relaxed.")
@click.option("--height-cm", type=float, required=True, metavar="CM",
              help="Measured height of those rows, relaxed.")
@click.option("--tension", metavar="DIAL", help="The Stitch Dial the swatch was knitted at.")
def gauge_command(stitches: float, rows: float, width_cm: float, height_cm: float,
                  tension: str | None) -> None:
    """Print the --gauge value for a swatch: N stitches over W cm and M rows over H cm (the
    manual's tension swatch: --stitches 40 --rows 60, measured relaxed, never steamed or
    ironed)."""
    from ..errors import OrigaknitError
    from ..tools.swatch import gauge_from_counts

    try:
        g = gauge_from_counts(stitches, rows, width_cm, height_cm)
    except OrigaknitError as exc:
        fail(exc)
    at = f" --tension {tension}" if tension else ""
    click.echo(f"--gauge {g}{at}   ({g.stitches_per_cm * 10:g} stitches x "
               f"{g.rows_per_cm * 10:g} rows per 10 cm)")
    sys.exit(0)
