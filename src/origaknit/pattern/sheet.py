"""The sheet: the region the knitted piece covers, bounded by the pattern's outline edges.

The SVG page is not the sheet: a pattern drawn with a margin inside a bigger page knits at the
size of its outline. Outline edges are borders (B), plus joins (J) and cuts (C) that lie on the
outline (a tube pattern is bounded partly by join edges).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import PatternError, listed
from .model import Crease, CreasePattern

OUTLINE_ASSIGNMENTS = ("B", "J", "C")
#: Outline ends closer than this (relative to the pattern's size) are joined.
SNAP_TOLERANCE = 1e-5


@dataclass(frozen=True)
class Sheet:
    """The sheet outline in pattern mm, and its bounding box (the chart's frame)."""

    polygon: Any  # shapely geometry (Polygon or MultiPolygon), which has no type information
    xmin: float
    ymin: float
    width_mm: float
    height_mm: float
    rectangular: bool
    warnings: tuple[str, ...] = ()


def find_sheet(pattern: CreasePattern) -> Sheet:
    """Build the sheet from the outline edges; fall back to the creases' bounding box."""
    import shapely
    from shapely.geometry import LineString, box
    from shapely.ops import polygonize, unary_union

    outline = [c for c in pattern.creases if c.assignment in OUTLINE_ASSIGNMENTS]
    warnings: list[str] = []
    region = None
    if outline:
        xmin, ymin, xmax, ymax = pattern.bounds()
        snap = SNAP_TOLERANCE * max(xmax - xmin, ymax - ymin)
        lines = unary_union([LineString([(c.x1, c.y1), (c.x2, c.y2)]) for c in outline])
        # close hairline gaps (ends that miss each other by a rounding error)
        lines = unary_union(shapely.snap(lines, lines, snap))
        faces = list(polygonize(lines))
        if faces:
            # even-odd: a closed border inside the sheet bounds a hole, not more sheet
            region = None
            for face in faces:
                shell = shapely.Polygon(face.exterior)
                region = shell if region is None else region.symmetric_difference(shell)
            if region is None or region.is_empty or region.area <= 0:
                region = None
            elif any(len(p.interiors) for p in getattr(region, "geoms", [region])):
                warnings.append("the outline has a hole (a closed border inside the sheet): "
                                "its rows need split knitting")
        if region is None and any(c.assignment == "B" for c in outline):
            warnings.append(
                "the border (B) edges do not close into an outline; knitting the bounding box "
                "of all creases instead"
            )
    elif pattern.creases:
        warnings.append(
            "no outline (border) edges; knitting the bounding box of all creases as the sheet"
        )
    if region is None:
        xmin, ymin, xmax, ymax = pattern.bounds()
        if xmax - xmin <= 0 or ymax - ymin <= 0:
            raise PatternError("all creases lie on one line: the pattern has no area to knit")
        region = box(xmin, ymin, xmax, ymax)
    xmin, ymin, xmax, ymax = region.bounds
    width, height = xmax - xmin, ymax - ymin
    rectangular = abs(region.area - width * height) <= 1e-9 * max(1.0, width * height)
    _refuse_inner_cuts(pattern.creases, region, max(width, height))
    shapely.prepare(region)
    return Sheet(region, xmin, ymin, width, height, rectangular, tuple(warnings))


def _refuse_inner_cuts(creases: tuple[Crease, ...], region: object, size: float) -> None:
    from shapely.geometry import Point

    tolerance = 1e-6 * size
    boundary = region.boundary  # type: ignore[attr-defined]
    inner = []
    for crease in creases:
        if crease.assignment != "C":
            continue
        mid = Point((crease.x1 + crease.x2) / 2, (crease.y1 + crease.y2) / 2)
        if boundary.distance(mid) > tolerance and region.contains(mid):  # type: ignore[attr-defined]
            inner.append(crease.source)
    if inner:
        names = listed(inner)
        raise PatternError(
            f"cut (C) inside the sheet: {names}; slits need split knitting, which origaknit "
            "does not plan yet (mark it as a border of a separate piece, or remove it)"
        )


def cell_mask(sheet: Sheet, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """Which cell centres (pattern mm) lie inside the sheet."""
    if sheet.rectangular:
        return np.ones(np.broadcast(xs, ys).shape, dtype=bool)
    import shapely

    xx, yy = np.broadcast_arrays(xs, ys)
    return shapely.contains_xy(sheet.polygon, xx, yy)
