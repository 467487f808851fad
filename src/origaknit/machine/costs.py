"""What a plan costs: manual operations, time at the machine and off it, and yarn.

Figures from the profile's seconds per operation and its yarn constants; each operation says
its own counts and seconds (:mod:`.operations`), and these add them up per pass and per plan.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..knit import chart as C
from .operations import BindOff, MainYarn

if TYPE_CHECKING:
    from .model import Ball, Pass, Plan
    from .profile import Machine


@dataclass(frozen=True)
class MethodSummary:
    """One yarn method's plan in figures, for choosing between them."""

    method: str
    strands_max: int
    strands_mean: float
    carriage_changes: int
    manual: int
    seconds: float
    problem: str = ""  # why the method cannot knit this chart, if it cannot


def burden(plan: Plan) -> dict[str, int]:
    """Manual operations of the whole plan, by kind."""
    total: Counter[str] = Counter()
    for p in plan.passes:
        total.update(p.manual)
    return dict(sorted(total.items()))


def seconds(plan: Plan) -> float:
    """The estimated time of the rows and their manual work, from the profile's seconds
    per operation."""
    return sum(p.seconds for p in plan.passes)


def tails(plan: Plan) -> int:
    """Tails to weave in: each ball's start and end, every cut and join of a ball or of
    the main yarn, and both ends of both bind-offs."""
    total = burden(plan)
    return (total.get("balls started", 0) + total.get("balls cut", 0)
            + total.get("main yarn cuts", 0) + total.get("main yarn joins", 0) + 4)


def machine_seconds(plan: Plan) -> float:
    """Time at the machine: the rows and their manual work, the start (cast-on, waste
    yarn, ravel cord, plain rows), moving the weights up, and the top cast-off."""
    t = plan.machine.time
    lo, hi = plan.passes[0].in_work
    start = t("start") + t("cast_on_stitch") * (hi - lo + 1)
    weights = t("weights") * (len(plan.passes) // 12)
    lo, hi = plan.passes[-1].in_work
    return seconds(plan) + start + weights + t("bind_off_stitch") * (hi - lo + 1)


def finishing_seconds(plan: Plan) -> float:
    """Time off the machine: the bottom cast-off, every tail woven in, and heat-setting
    with its swatch ladder when the panels hold fusible yarn."""
    t = plan.machine.time
    lo, hi = plan.passes[0].in_work
    heat = t("heat_set") if (plan.chart.yarns == C.FUSIBLE).any() else 0.0
    return t("bind_off_stitch") * (hi - lo + 1) + t("weave_tail") * tails(plan) + heat


def loop_m(plan: Plan) -> float:
    """Yarn in one loop, from the gauge by Munden's constants for relaxed jersey (the
    longer of the two the stitch and row counts give), at least the profile's floor."""
    yarn = plan.machine.yarn("main")
    k = yarn.get("loop_constants") or {}
    g = plan.chart.gauge
    cm = max(float(k.get("wales", 0)) / g.stitches_per_cm,
             float(k.get("courses", 0)) / g.rows_per_cm)
    return max(cm / 100, float(yarn.get("metres_per_stitch", 0.0)))


def ball_need(plan: Plan, ball: Ball) -> float:
    """Yarn ``ball`` uses: its loops, its crossings with the neighbouring blocks, the
    yarn carried, and a tail at each end of every stretch (each rejoin adds two)."""
    yarn = plan.machine.yarn("main")
    return (ball.stitches * loop_m(plan) + ball.crossings * float(yarn.get("crossing_m", 0))
            + ball.carried * plan.machine.needle_pitch_mm / 1000
            + (2 + 2 * ball.rejoins) * float(yarn.get("tail_m", 0.0)))


def wound(plan: Plan, need: float) -> float:
    """What to wind for ``need`` metres: the profile's margin over it, rounded up to
    0.1 m."""
    yarn = plan.machine.yarn("main")
    margin = max(need * float(yarn.get("margin", 0.0)), float(yarn.get("margin_min_m", 0)))
    return math.ceil((need + margin) * 10 - 1e-9) / 10


def ball_metres(plan: Plan, ball: Ball) -> float:
    """Yarn to wind for ``ball``."""
    return wound(plan, ball_need(plan, ball))


def bind_off_metres(plan: Plan, needles: int) -> float:
    """Main yarn to leave for a bind-off over ``needles``: the profile's widths of the
    bed it covers, a tail at each end, and the margin (the top edge's loose cast-off row
    is knitted from the cone: :meth:`yarn_totals` counts it)."""
    yarn = plan.machine.yarn("main")
    need = (needles * plan.machine.needle_pitch_mm / 1000
            * float(yarn.get("bind_off_widths", 0)) + 2 * float(yarn.get("tail_m", 0)))
    return wound(plan, need)


def summary(plan: Plan) -> MethodSummary:
    """The plan's yarn method in figures: strands laid by hand per row (max, mean over
    the rows that lay any), carriage changes, manual operations and time."""
    laid = [len(p.blocks) for p in plan.passes if p.blocks]
    counts = burden(plan)
    return MethodSummary(plan.yarn_method, max(laid, default=0),
                         round(sum(laid) / len(laid), 1) if laid else 0.0,
                         counts.get("carriage changes", 0), sum(counts.values()),
                         round(machine_seconds(plan), 1))


def yarn_totals(plan: Plan) -> tuple[float, float]:
    """Metres of main and of fusible yarn the plan takes: every ball as wound (a main +
    fusible ball is one strand of each), the main carriage's rows at the loop length with
    the margin, a tail at each end of its yarn and of the fusible strand it carries, and
    both bind-offs; the waste yarn and plain rows are not counted."""
    yarn = plan.machine.yarn("main")
    tail = float(yarn.get("tail_m", 0.0))
    main = fusible = 0.0
    for b in plan.balls:
        metres = ball_metres(plan, b)
        main += metres if b.yarn != "fusible" else 0.0
        fusible += metres if b.yarn != "main" else 0.0
    for p in plan.passes:
        if p.carriage == "main":
            lo, hi = p.in_work
            metres = (hi - lo + 1) * loop_m(plan) * (1 + float(yarn.get("margin", 0)))
            main += metres
            fusible += metres if p.yarn == "main+fusible" else 0.0
        for op in p.operations:
            if isinstance(op, MainYarn):
                ends = op.counts()
                main += tail * sum(ends.values())
                if op.action in ("add_fusible", "remove_fusible"):
                    fusible += tail
            elif isinstance(op, BindOff) and op.metres is not None:
                main += op.metres
                if op.edge == "top":  # the loose cast-off row, knitted from the cone
                    lo, hi = p.in_work
                    main += (hi - lo + 1) * loop_m(plan)
    return main, fusible


def pass_cost(machine: Machine, p: Pass) -> None:
    """Manual operations of one pass, counted as a knitter does them, and their time:
    each operation says its own."""
    counts: Counter[str] = Counter()
    lo, hi = p.in_work
    width = hi - lo + 1
    t = machine.time
    seconds = t("pass")
    for op in p.operations:
        counts.update(op.counts())
        seconds += op.seconds(t, width)
    new = sum(1 for b in p.blocks if b.note == "new")
    finished = sum(1 for n in p.after_notes if n.startswith("ball "))
    counts["balls started"] += new
    counts["balls cut"] += finished
    if p.blocks:  # laid by hand, hook by hook, and each strand checked and untangled
        seconds += (t("lay_yarns") + t("strand_row")) * len(p.blocks) + t("lay_stitch") * \
            sum(b.end - b.start + 1 for b in p.blocks)
    seconds += t("ball") * (new + finished)
    p.manual = {k: v for k, v in sorted(counts.items()) if v}
    p.seconds = seconds
