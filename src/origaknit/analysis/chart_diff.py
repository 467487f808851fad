"""Golden-chart regression: compare charts by content and report what changed, cell by cell.

Charts compare by their stitch, yarn and unit layers, size and gauge - never by bytes - so a new
optional field in the chart JSON does not break a golden set.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from ..knit import chart as C
from ..knit.chart import Chart, join_key
from ..machine.needles import Placement


def cell_label(stitch: str, yarn: str, unit: str, *, with_unit: bool = False) -> str:
    label = C.stitch_name(stitch)
    if yarn == C.FUSIBLE:
        label += " + fusible"
    if with_unit and unit != C.NO_UNIT:
        label += f" (unit cell {unit})"
    return label


@dataclass
class ChartDiff:
    """Differences between a golden chart (``was``) and the current one (``now``)."""

    was: Chart
    now: Chart
    changed: np.ndarray  # (rows, stitches) bool over the current chart's grid
    notes: list[str] = field(default_factory=list)

    @property
    def same(self) -> bool:
        return not self.notes and not self.changed.any()

    def _changes(self) -> list[tuple[int, int, int, str, str]]:
        """(kind, row, stitch, was, now) for every changed cell, counted from 1; kind 0 is
        a stitch change, 1 a change of the yarn only, 2 of the unit only."""
        out = []
        h, w = self.was.height, self.was.width
        for r, s in np.argwhere(self.changed):
            r, s = int(r), int(s)
            now = self.now.stitches[r, s], self.now.yarns[r, s], self.now.units[r, s]
            was = ((self.was.stitches[r, s], self.was.yarns[r, s], self.was.units[r, s])
                   if r < h and s < w else None)
            unit_only = was is not None and was[:2] == now[:2]
            kind = 0 if was is None or was[0] != now[0] else 1 if was[1] != now[1] else 2
            out.append((kind, r + 1, s + 1,
                        cell_label(*was, with_unit=unit_only) if was else "(outside old chart)",
                        cell_label(*now, with_unit=unit_only)))
        out.sort(key=lambda change: change[:3])
        return out

    def cells(self) -> list[tuple[int, int, str, str]]:
        """(row, stitch, was, now) for every changed cell, counted from 1: stitch changes
        first (what a knitter must act on), then changes of the yarn only, then of the unit
        only, each bottom row first."""
        return [change[1:] for change in self._changes()]

    def kinds(self) -> list[tuple[str, str, int]]:
        """(was, now, cells) per kind of change, in the order of :meth:`cells`' groups,
        the most frequent first within each."""
        counts = Counter((kind, was, now) for kind, _, _, was, now in self._changes())
        ranked = sorted(counts.items(), key=lambda kv: (kv[0][0], -kv[1], kv[0][1:]))
        return [(was, now, n) for (_, was, now), n in ranked]

    def report(self, name: str, limit: int = 20, *, first_needle: str | None = None,
               needles: int = 200) -> str:
        """The changes for people; needles are named as the plan places the chart."""
        lines = [f"{name}: chart changed"]
        lines.extend(f"  {note}" for note in self.notes)
        cells = self.cells()
        if cells:
            lines[0] += f" ({len(cells)} cell{'s' if len(cells) != 1 else ''})"
            placement = _placement(self.now, first_needle, needles)
            for row, stitch, was, now in cells[:limit]:
                needle = f", needle {placement.needle(stitch)}" if placement else ""
                lines.append(f"  row {row}, stitch {stitch}{needle}: {was} -> {now}")
            if len(cells) > limit:
                lines.append(f"  ... and {len(cells) - limit} more")
            kinds = ", ".join(f"{was} -> {now}: {n}" for was, now, n in self.kinds())
            lines.append(f"  changed cells by kind: {kinds}")
        return "\n".join(lines)


def _placement(chart: Chart, first_needle: str | None = None,
               needles: int = 200) -> Placement | None:
    try:
        return Placement.centred(chart.width, needles, first_needle)
    except Exception:  # noqa: BLE001 - a chart wider than the bed still gets a report
        return None


def compare(was: Chart, now: Chart) -> ChartDiff:
    notes = []
    if (was.width, was.height) != (now.width, now.height):
        notes.append(f"size {was.width} x {was.height} -> {now.width} x {now.height} "
                     "(stitches x rows)")
    if was.gauge != now.gauge:
        notes.append(f"gauge {was.gauge} -> {now.gauge}")
    if join_key(was) != join_key(now):
        notes.append(f"joins changed ({len(was.joins)} -> {len(now.joins)} join edges, or "
                     "their positions)")
    h, w = min(was.height, now.height), min(was.width, now.width)
    changed = np.ones((now.height, now.width), dtype=bool)
    overlap = np.zeros((h, w), dtype=bool)
    for layer in ("stitches", "yarns", "units"):
        overlap |= getattr(was, layer)[:h, :w] != getattr(now, layer)[:h, :w]
    changed[:h, :w] = overlap
    return ChartDiff(was, now, changed, notes)
