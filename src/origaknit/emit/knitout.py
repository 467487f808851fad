"""Knitout 2 for v-bed machines: the chart, pass by pass, for a v-bed profile.

The operations come from the v-bed planner (:mod:`origaknit.machine.vbed_plan`, where how
each stitch is made is described); this module gives them the knitout header: the machine,
its carriers, and comments that say how the chart maps onto the bed and which yarn each
carrier holds.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .. import __version__
from ..knit import chart as C
from ..knit.chart import Chart, describe_join
from ..machine.planner import planner_for
from ..machine.vbed import VBed, load_vbed
from ..machine.vbed_plan import ROW_MARK, VbedPlan, VbedPlanner

if TYPE_CHECKING:
    from .job import RenderJob

__all__ = ["ROW_MARK", "render_knitout"]


def render_knitout(chart: Chart, profile: VBed | str = "kniterate") -> bytes:
    """The knitout of ``chart`` for a v-bed profile (a name, a YAML path or a :class:`VBed`)."""
    bed = profile if isinstance(profile, VBed) else load_vbed(profile)
    planner = planner_for(bed)
    assert isinstance(planner, VbedPlanner)
    plan = planner.plan(chart, bed)
    return ("\n".join(_header(plan) + plan.operations) + "\n").encode("utf-8")


def _header(plan: VbedPlan) -> list[str]:
    bed, chart = plan.bed, plan.chart
    width, height = chart.width, chart.height
    lines = [";!knitout-2"]
    if bed.header_machine:
        lines.append(f";;Machine: {bed.header_machine}")
    if bed.gauge is not None:
        lines.append(f";;Gauge: {bed.gauge}")
    if bed.width_header:
        lines.append(f";;Width: {bed.needles}")
    lines.append(";;Carriers: " + " ".join(str(c) for c in bed.carriers))
    lines.append(f";;Position: {bed.position}")
    g = chart.gauge
    last = plan.first + width - 1
    lines += [
        f"; origaknit {__version__}: {chart.source or 'chart'}, {C.size_text(width, height)}"
        f" at {g.stitches_per_cm:g} x {g.rows_per_cm:g} stitches x rows per cm",
        f"; machine: {bed.name} (v-bed profile {bed.key})",
        "; seen from the front of the machine the fabric shows its front (knit side), as "
        "the chart does:",
        f";   chart stitch s is needle f{plan.first - 1}+s: stitch 1 (left) = f{plan.first}, "
        f"stitch {width} (right) = f{last}",
        f"; chart row n is the pass after the comment '{ROW_MARK.strip()} n'; its transfers,"
        " new needles and carrier changes come before it",
        "; knit: front bed; purl: knitted on the back bed, the loop moved there for its "
        "whole run; all knitting at rack 0",
        "; tuck: tucked on the unit's lower row, knitted off with the next row",
        "; twist: both loops to the back bed, racked back crossed; the loop put back first "
        "shows on top (left twist: the right stitch's loop)",
    ]
    lines += _carrier_notes(plan)
    lines.append("; cast-on: alternating tucks over row 1's needles (leftward, then "
                 "rightward); bind-off: a chain after the last row")
    lines.append("; knit the machine's usual waste section and draw thread first (not "
                 "written here)")
    if chart.joins:
        lines.append(f"; seams, sewn after knitting ({len(chart.joins)} join edges):")
        lines += [f";   {j.source}: {describe_join(j, width, height)}" for j in chart.joins]
    if bed.unverified:
        lines.append("; unverified profile values, check them before knitting: "
                     + ", ".join(bed.unverified))
    return lines


def _carrier_notes(plan: VbedPlan) -> list[str]:
    """One line per carrier to thread, so the operator (and a reader) knows its yarn."""
    words = {"main": "main yarn alone", "fusible": "heat-fusible yarn",
             "panel": "main + heat-fusible yarn held together"}
    notes = []
    for c in plan.carriers:
        if c.ins:
            use = {"main": " (creases)" if not plan.plating else "",
                   "fusible": f", plated with carrier {plan.bed.main_carrier} in the panel "
                              "stitches",
                   "panel": " (panels)"}[c.yarn]
            notes.append(f"; thread carrier {c.number}: {words[c.yarn]}{use}")
    again = sum(c.ins - 1 for c in plan.carriers if c.ins)
    if again:
        notes.append(f"; carriers taken out and brought in again {again} times (their next "
                     f"stitch was more than {plan.bed.max_float} needles away): weave in the "
                     "tails")
    return notes


def knitout_file(chart: Chart, job: RenderJob) -> bytes:
    """``-f knitout``, for the options' v-bed profile."""
    return render_knitout(chart, job.options.vbed)
