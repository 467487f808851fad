"""The knitting plan's model: one pass per chart row with its yarn blocks, settings and
operations, the balls, the checks, and the plan's public JSON form (plan.json).

Conventions, printed in every plan's header: the chart is drawn from the front (knit side); the
knitter faces the purl side, so chart stitch 1 sits at the knitter's right. Needles are named
L100..L1, R1..R100 from the knitter's left to right. Row n is the pass that takes the row
counter from RC(n-1) to RC(n). Directions are given from the knitter's side.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import Any

import numpy as np

from ..errors import OrigaknitError
from ..knit import chart as C
from ..knit.chart import Chart
from . import costs
from .costs import MethodSummary
from .needles import Placement
from .operations import Check, Operation
from .profile import Machine

FORMAT = "origaknit.plan"
#: Version 2: typed carriage settings per pass, ribber and carriage operations, yarn
#: parking, purl method decisions, ball lengths and the manual burden with a time estimate.
#: Version 3: the machine's pass tables and words, the yarn's loop length and margins, the
#: end needles knitted instead of tucked, each pass's dial and the yarn it is set for, and
#: the operations that move needles, set up the selection, follow the main yarn and cut a
#: ball before it is joined again; both edges' bind-offs with their yarn.
VERSION = 3
YARN_NAMES = {C.MAIN: "main", C.FUSIBLE: "main+fusible"}
YARN_WORDS = {"main": "main yarn", "main+fusible": "main + fusible held together",
              "fusible": "fusible strand"}
#: How the fusible yarn goes in: a ball per block (the paper's), plated over one main strand
#: on the AG24, or laid in at D on the main carriage.
YARN_METHODS = ("intarsia", "plated", "laid-in")
PURL_METHODS = ("auto", "ribber", "latch")


class PlanError(OrigaknitError):
    """The chart cannot be knitted as planned on this machine."""


@dataclass(slots=True)
class Block:
    """An intarsia block: chart stitches ``start``..``end`` (0-based, inclusive) in one yarn."""

    start: int
    end: int
    yarn: str
    ball: int = 0
    note: str = ""


@dataclass(slots=True)
class Ball:
    """One intarsia ball: a yarn that knits one block per row and hangs where its last row
    ended, until the block it follows is finished."""

    number: int
    yarn: str
    start: int
    end: int
    hang: int  # chart stitch (0-based) where the yarn hangs after its last row
    first_row: int
    last_row: int = 0
    stitches: int = 0  # stitches it knits in all, for its length
    start_needle: int = 0  # chart stitch where its yarn is first laid
    rejoins: int = 0  # times it is cut and joined again (two more tails each)
    carried: int = 0  # stitches its yarn is carried across, in all
    crossings: int = 0  # neighbouring blocks it is crossed with, summed over its rows


@dataclass
class Settings:
    """How the machine is set for one pass: the carriage's cam setting and Stitch Dial, and the
    ribber's state."""

    cam: str  # "knit", "tuck" or "intarsia": a key of the carriage's settings
    #: the Stitch Dial from the swatch's setting and the profile's offsets: a number with
    #: --tension, else relative to the swatch ("swatch dial +1")
    tension: str | None
    ribber: str  # "none", "lowered" or "raised"
    coupled: bool
    #: the yarn the dial is set for: on an AG24 row of both yarns, the panels'
    dial_for: str = "main"


@dataclass
class Pass:
    """One carriage pass, which knits one chart row, and what the knitter does around it."""

    row: int
    direction: str  # "right-to-left" or "left-to-right", seen by the knitter
    carriage: str  # "main" or "intarsia"
    in_work: tuple[int, int]  # chart stitches (0-based, inclusive) on needles in work
    yarn: str | None = None  # main-carriage rows: the carriage's yarn
    blocks: list[Block] = field(default_factory=list)
    operations: list[Operation] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)  # before the row
    after_notes: list[str] = field(default_factory=list)
    selection_row: int | None = None  # row of the needle selection this pass reads, from 1
    settings: Settings | None = None
    manual: dict[str, int] = field(default_factory=dict)  # manual work, by kind
    seconds: float = 0.0  # estimated time of the pass and its manual work

    @property
    def start_side(self) -> str:
        return "right" if self.direction == "right-to-left" else "left"

    @property
    def end_side(self) -> str:
        return "left" if self.direction == "right-to-left" else "right"


@dataclass(frozen=True)
class YarnChoice:
    """How ``--yarns`` chose the plan's method, with every method's figures."""

    option: str
    method: str
    reason: str
    methods: tuple[MethodSummary, ...]


@dataclass(frozen=True)
class PurlDecision:
    """How the purl runs are worked, and why (said once in the plan)."""

    ribber_runs: int
    latch_runs: int
    reason: str


@dataclass
class Plan:
    """A chart translated for one machine: needle placement, one pass per row with its
    settings and operations, the intarsia balls, the feasibility checks the translation
    raised, and the manual burden with a time estimate."""

    chart: Chart
    machine: Machine
    placement: Placement
    passes: list[Pass]
    balls: list[Ball]
    checks: list[Check]
    tension: str | None = None
    unverified: list[str] = field(default_factory=list)
    purl: PurlDecision | None = None
    purl_option: str = "auto"
    #: (row, stitch), 0-based: tucks of the chart at a row's end needles, knitted instead
    edge_knits: list[tuple[int, int]] = field(default_factory=list)
    #: how the fusible yarn goes in (one of YARN_METHODS), and with ``auto`` why
    yarn_method: str = "intarsia"
    yarn_choice: YarnChoice | None = None

    def needle(self, stitch0: int) -> str:
        """Needle name of chart stitch ``stitch0`` (0-based)."""
        return self._names[stitch0]

    @cached_property
    def _names(self) -> tuple[str, ...]:
        return needle_names(self.placement)

    @property
    def swatch_yarn(self) -> str:
        """The yarn the gauge swatch was knitted in, that ``--tension`` is the dial of: the
        panels' (see ``origaknit swatch``)."""
        return swatch_yarn_of(self.chart.yarns)

    def cast_off_dial(self) -> str | None:
        """The Stitch Dial of the top edge's loose cast-off row, in main yarn on the main
        carriage: the profile's offset above the main yarn's dial; None without --tension."""
        if self.tension is None:
            return None
        main = self.machine.main
        return moved_dial(self.tension, main.dial("main") - main.dial(self.swatch_yarn)
                          + main.dial("cast_off"))

    def needles(self, stitches: list[int]) -> list[str]:
        return [self.needle(s) for s in stitches]

    def span(self, start: int, end: int) -> str:
        """Needle range of chart stitches start..end, written from the knitter's left."""
        a, b = self.needle(end), self.needle(start)
        return a if a == b else f"{a}-{b}"

    # -- figures: origaknit.machine.costs works them out -------------------------------------
    def burden(self) -> dict[str, int]:
        return costs.burden(self)

    def seconds(self) -> float:
        return costs.seconds(self)

    def tails(self) -> int:
        return costs.tails(self)

    def machine_seconds(self) -> float:
        return costs.machine_seconds(self)

    def finishing_seconds(self) -> float:
        return costs.finishing_seconds(self)

    def loop_m(self) -> float:
        return costs.loop_m(self)

    def ball_need(self, ball: Ball) -> float:
        return costs.ball_need(self, ball)

    def wound(self, need: float) -> float:
        return costs.wound(self, need)

    def ball_metres(self, ball: Ball) -> float:
        return costs.ball_metres(self, ball)

    def bind_off_metres(self, needles: int) -> float:
        return costs.bind_off_metres(self, needles)

    def summary(self) -> MethodSummary:
        return costs.summary(self)

    def yarn_totals(self) -> tuple[float, float]:
        return costs.yarn_totals(self)

    def expected_layers(self) -> tuple[np.ndarray, np.ndarray]:
        """The layers the plan means to knit: the chart's, with the end needles it knits
        instead of tucking (both cells of the tuck unit)."""
        stitches = self.chart.stitches.copy()
        s, u = self.chart.stitches, self.chart.units
        for r, c in self.edge_knits:
            stitches[r, c] = C.KNIT
            if r + 1 < s.shape[0] and s[r + 1, c] == C.TUCK and u[r + 1, c] == C.UNIT_SECOND:
                stitches[r + 1, c] = C.KNIT
        return stitches, self.chart.yarns

    def machine_dict(self) -> dict[str, Any]:
        """The machine as the plan JSON carries it: enough for the bed replay to judge the
        plan by the machine's own behaviour (its pass tables)."""
        machine = self.machine
        carriages = {"main": machine.main, "intarsia": machine.intarsia}
        return {
            "profile": machine.key, "name": machine.name, "needles": machine.needles,
            "needle_pitch_mm": machine.needle_pitch_mm, "ribber": machine.ribber,
            "limits": {"tuck_loops_per_needle": machine.tuck_loops_per_needle},
            "end_needles": machine.end_needles, "patterning": machine.patterning,
            "carriages": {kind: {"name": c.name, "tuck_cam": c.tuck_cam,
                                 "knits_ribber": c.knits_ribber,
                                 "catches_empty_needles": c.catches_empty_needles,
                                 "passes": {k: [r.to_dict() for r in rules]
                                            for k, rules in c.passes}}
                          for kind, c in carriages.items() if c is not None},
        }

    def yarn_dict(self) -> dict[str, Any]:
        yarn = self.machine.yarn("main")
        return {"loop_m": round(self.loop_m(), 5), "tail_m": float(yarn.get("tail_m", 0.0)),
                "crossing_m": float(yarn.get("crossing_m", 0.0)),
                "margin": float(yarn.get("margin", 0.0)),
                "margin_min_m": float(yarn.get("margin_min_m", 0.0)),
                "bind_off_widths": float(yarn.get("bind_off_widths", 0.0)), "estimate": True}

    def ball_dict(self, b: Ball) -> dict[str, Any]:
        return {"ball": b.number, "yarn": b.yarn, "first_row": b.first_row,
                "last_row": b.last_row, "stitches": b.stitches, "rejoins": b.rejoins,
                "metres": round(self.ball_metres(b), 2),
                "first_needle": self.needle(b.start_needle)}

    # -- the public JSON form ---------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        chart = self.chart
        return {
            "format": FORMAT,
            "version": VERSION,
            "source": chart.source,
            "machine": self.machine_dict(),
            "yarn": self.yarn_dict(),
            "gauge": {"stitches_per_cm": chart.gauge.stitches_per_cm,
                      "rows_per_cm": chart.gauge.rows_per_cm},
            "tension": self.tension,
            "size": {"stitches": chart.width, "rows": chart.height},
            "placement": {
                "stitch_1_needle": self.needle(0),
                "needles": self.needles(list(range(chart.width))),
                "conventions": [
                    "chart stitch 1 is the leftmost stitch seen from the front (knit side); the "
                    "knitter faces the purl side, so it sits at the knitter's right",
                    "needles L100..L1, R1..R100 from the knitter's left; there is no needle 0",
                    "row n is the pass from RC(n-1) to RC(n); directions as the knitter sees them",
                ],
            },
            "yarns": {"method": self.yarn_method,
                      "option": self.yarn_choice.option if self.yarn_choice else self.yarn_method,
                      "reason": self.yarn_choice.reason if self.yarn_choice else None,
                      "methods": [vars(m) for m in self.yarn_choice.methods]
                      if self.yarn_choice else []},
            "purl": None if self.purl is None else {
                "option": self.purl_option, "ribber_runs": self.purl.ribber_runs,
                "latch_runs": self.purl.latch_runs, "reason": self.purl.reason},
            "passes": [_pass_dict(self, p) for p in self.passes],
            "balls": [self.ball_dict(b) for b in self.balls],
            "edge_knits": [[r + 1, self.needle(c)] for r, c in self.edge_knits],
            "burden": {"operations": self.burden(), "minutes": round(self.seconds() / 60, 1),
                       "machine_minutes": round(self.machine_seconds() / 60, 1),
                       "finishing_minutes": round(self.finishing_seconds() / 60, 1),
                       "estimate": True},
            "checks": [c.to_dict() for c in self.checks],
            "unverified_methods": self.unverified,
        }

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=1, ensure_ascii=False) + "\n"


def _pass_dict(plan: Plan, p: Pass) -> dict[str, Any]:
    lo, hi = p.in_work
    out: dict[str, Any] = {
        "row": p.row,
        "rc": [p.row - 1, p.row],
        "direction": p.direction,
        "carriage": p.carriage,
        "needles_in_work": [plan.needle(hi), plan.needle(lo)] if hi >= lo else [],
    }
    out["selection_row"] = p.selection_row
    if p.settings is not None:
        s = p.settings
        out["settings"] = {"cam": s.cam, "tension": s.tension, "dial_for": s.dial_for,
                           "ribber": s.ribber,
                           "coupled": s.coupled}
    if p.carriage == "main":
        out["yarn"] = p.yarn
    if p.carriage != "main" or p.blocks:
        out["blocks"] = [{"needles": [plan.needle(b.end), plan.needle(b.start)], "yarn": b.yarn,
                          "ball": b.ball} for b in p.blocks]
    out["operations"] = [op.to_dict() for op in p.operations]
    out["manual"] = dict(p.manual)
    return out


@lru_cache(maxsize=8)
def needle_names(placement: Placement) -> tuple[str, ...]:
    """Every chart stitch's needle name, worked out once per placement."""
    return tuple(placement.needle(s + 1) for s in range(placement.width))


def swatch_yarn_of(yarns: np.ndarray) -> str:
    """The yarn of the gauge swatch ``--tension`` is the dial of: the panels'."""
    return "main+fusible" if (yarns == C.FUSIBLE).any() else "main"


def moved_dial(base: str, offset: float) -> str:
    """The swatch's dial moved by ``offset`` steps, kept on the dial (0 to 10)."""
    if not offset:
        return base
    value = min(10.0, max(0.0, float(base) + offset))
    return f"{value:g}"


def true_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(start, end) inclusive of each run of True."""
    padded = np.concatenate([[False], mask.astype(bool), [False]])
    edges = np.flatnonzero(padded[1:] != padded[:-1])
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2], strict=True)]
