"""Choosing how to lay a sheet on the machine: the eight orientations compiled, planned and
scored.

Each orientation (0, 90, 180 or 270 degrees, from either face) is compiled from the same
reading of the pattern and planned for the machine. One that does not fit the bed, or whose
plan cannot be knitted, is shown with the reason and never chosen. The others are scored

    score = r x (length-weighted mean expected R) + min x (lowest expected R)
            - weak x (creases below --weak-below) - time x (estimated hours at the machine)

with the weights of ``--weights`` (default ``r=1,min=0.5,weak=0.2,time=0.1``); the highest
score wins, ties going to the shorter time, then to the earlier in the table's order.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import FitError, OrigaknitError, PatternError, clipped
from ..machine.plan import PlanError, build_plan
from ..options import Weights
from ..pattern.orientation import Orientation
from .report import predict

if TYPE_CHECKING:
    from collections.abc import Callable

    from ..knit.chart import Chart
    from ..machine.plan import Plan
    from ..options import CompileOptions
    from ..pattern.model import Drawing
    from .report import FoldReport

    #: the compiler's: a drawing, its options and an orientation -> its chart
    CompileOne = Callable[[Drawing, CompileOptions, Orientation], Chart]

@dataclass(frozen=True)
class Candidate:
    """One orientation: its chart, fold report and plan, or why it cannot be knitted."""

    orientation: Orientation
    chart: Chart | None = None
    report: FoldReport | None = None
    plan: Plan | None = None
    problem: str | None = None  # "does not fit: ..." or "cannot be knitted: ..."
    score: float | None = None

    @property
    def usable(self) -> bool:
        return self.problem is None

    def manual(self) -> int:
        return sum(self.plan.burden().values()) if self.plan is not None else 0

    def seconds(self) -> float:
        return self.plan.seconds() if self.plan is not None else 0.0

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"orientation": self.orientation.label(),
                               "rotated_degrees": self.orientation.degrees,
                               "turned_over": self.orientation.turned_over,
                               "options": self.orientation.flags(),
                               "fits": self.usable, "problem": self.problem}
        if self.chart is not None:
            out["size"] = {"stitches": self.chart.width, "rows": self.chart.height}
        if self.report is not None:
            mean = self.report.mean_r()
            out |= {"mean_r": None if mean is None else round(mean, 3),
                    "min_r": self.report.min_r(), "weak": len(self.report.weak),
                    "not_characterised": len(self.report.uncharacterised)}
        if self.plan is not None:
            out |= {"manual": self.plan.burden(), "minutes": round(self.seconds() / 60, 1),
                    "estimate": True}
        out["score"] = None if self.score is None else round(self.score, 4)
        return out


@dataclass(frozen=True)
class Ranking:
    """The eight orientations of one pattern, scored; ``best`` indexes ``candidates``."""

    source: str
    candidates: tuple[Candidate, ...]
    weights: Weights
    weak_below: float
    best: int | None

    @property
    def chosen(self) -> Candidate | None:
        return None if self.best is None else self.candidates[self.best]

    def to_dict(self) -> dict[str, Any]:
        chosen = self.chosen
        return {"format": "origaknit.orientations", "version": 1, "source": self.source,
                "weights": str(self.weights), "weak_below": self.weak_below,
                "best": None if chosen is None else chosen.orientation.label(),
                "orientations": [c.to_dict() for c in self.candidates]}

    def table(self) -> str:
        """The ranking for people: one row per orientation, the best marked with ``*``."""
        head = ("", "orientation", "fits", "stitches x rows", "mean R", "min R", "weak",
                "by hand", "time", "score")
        rows = [head]
        for k, c in enumerate(self.candidates):
            mark = "*" if k == self.best else ""
            if not c.usable or c.report is None or c.plan is None:
                size = f"{c.chart.width} x {c.chart.height}" if c.chart is not None else "-"
                fits = "does not fit" if (c.problem or "").startswith("does not fit") else "no"
                rows.append((mark, c.orientation.label(), fits, size, "-", "-", "-", "-", "-",
                             "-"))
                continue
            mean, low = c.report.mean_r(), c.report.min_r()
            rows.append((mark, c.orientation.label(), "yes",
                         f"{c.chart.width} x {c.chart.height}",  # type: ignore[union-attr]
                         "-" if mean is None else f"{mean:.2f}",
                         "-" if low is None else f"{low:.2f}", str(len(c.report.weak)),
                         str(c.manual()), _duration(c.seconds()), f"{c.score:.2f}"))
        widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
        right = {4, 5, 6, 7, 8, 9}
        lines = ["  ".join(cell.rjust(widths[i]) if i in right else cell.ljust(widths[i])
                           for i, cell in enumerate(row)).rstrip() for row in rows]
        problems: dict[str, list[str]] = {}
        for c in self.candidates:
            if c.problem:
                problems.setdefault(c.problem, []).append(c.orientation.label())
        for problem, labels in problems.items():
            which = "all eight" if len(labels) == len(self.candidates) else ", ".join(labels)
            lines.append(f"  {which}: {problem}")
        chosen = self.chosen
        lines.append(f"score = {self.weights.r:g} x mean R + {self.weights.min_r:g} x min R - "
                     f"{self.weights.weak:g} x weak (R below {self.weak_below:g}) - "
                     f"{self.weights.time:g} x hours [estimate]  (--weights "
                     f"{self.weights})")
        if chosen is not None:
            lines.append(f"best: {chosen.orientation.label()} ({chosen.orientation.flags()}, "
                         f"or --orient best): {chosen.orientation.words()}")
        return "\n".join(lines)


def _duration(seconds: float) -> str:
    minutes = round(seconds / 60)
    return f"{minutes // 60} h {minutes % 60:02d} min" if minutes >= 60 else f"{minutes} min"


def rank(drawing: Drawing, options: CompileOptions, compile_drawing: CompileOne) -> Ranking:
    """Compile (with ``compile_drawing``, the compiler's), plan and score a pattern already
    read in each of the eight orientations."""
    weights = options.weights if isinstance(options.weights, Weights) else Weights()
    candidates = []
    for how in Orientation.all():
        try:
            chart = compile_drawing(drawing, options, how)
        except FitError as exc:
            candidates.append(Candidate(how, problem=f"does not fit: {exc.message}"))
            continue
        except PatternError as exc:
            candidates.append(Candidate(how, problem=f"cannot be compiled: {exc.message}"))
            continue
        try:
            plan = build_plan(chart, options=options)
        except PlanError as exc:
            candidates.append(Candidate(how, chart, problem=f"cannot be knitted: {exc.message}"))
            continue
        report = predict(chart, options)
        score = weights.score(report.mean_r(), report.min_r(), len(report.weak),
                              plan.seconds() / 3600)
        candidates.append(Candidate(how, chart, report, plan, score=score))
    usable = [k for k, c in enumerate(candidates) if c.usable]
    best = None
    if usable:
        best = min(usable, key=lambda k: (-round(candidates[k].score, 9),  # type: ignore[arg-type]
                                          candidates[k].seconds(), k))
    return Ranking(drawing.name, tuple(candidates), weights,
                   float(options.weak_below), best)


def choose(drawing: Drawing, options: CompileOptions, compile_drawing: CompileOne) -> Candidate:
    """The best orientation's candidate (``--orient best``), or the reason none can be
    knitted (a :class:`FitError` when none fits the bed)."""
    ranking = rank(drawing, options, compile_drawing)
    chosen = ranking.chosen
    if chosen is None:
        problems = [c.problem for c in ranking.candidates if c.problem]
        kind = FitError if all(p.startswith("does not fit") for p in problems) else \
            OrigaknitError
        first = dict.fromkeys(problems)
        raise kind("in no orientation can the sheet be knitted: " + "; ".join(
            clipped(p, 300) for p in list(first)[:2]), source=drawing.label)
    return chosen
