"""Crease cleanup before rasterizing, each step counted for the summary.

Tools split a crease wherever another crease meets it (a FOLD file's edges end at every
vertex), while an SVG draws it as one line; drawings also repeat a line, draw it twice a hair
apart, leave ends a hair off a vertex, or stop a crease just short of one. Snapping, extending
and merging make all these forms compile to the same chart. A mountain and a valley drawn on
the same line cannot both be knitted: that is reported.
"""

from __future__ import annotations

import bisect
import itertools
import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..errors import listed
from .model import Crease, CreasePattern

#: Vertices closer than this (relative to the pattern's size) are one vertex.
SNAP_TOLERANCE = 1e-4
#: A crease end this close (relative) short of a vertex, on the crease's line, reaches it.
EXTEND_TOLERANCE = 2e-3
#: Collinear pieces of one assignment with gaps up to this (relative) between them are one
#: crease drawn dashed (expanded dashes from a drawing program).
GAP_TOLERANCE = 3e-2
#: Coordinates are rounded to this fraction of the size, and creases within this slope of an
#: axis are made exactly straight: float noise (ORIPA writes 1e-14) must not decide which
#: side of a cell boundary a crease falls on.
NOISE = 1e-9


@dataclass(frozen=True)
class CleanupReport:
    snapped: int = 0
    extended: int = 0
    dropped: int = 0
    merged_pieces: int = 0
    merged_into: int = 0

    def lines(self) -> tuple[str, ...]:
        out = []
        if self.merged_pieces:
            out.append(f"{self.merged_pieces} collinear pieces merged into {self.merged_into} "
                       "crease(s)")
        if self.snapped:
            out.append(f"{self.snapped} crease end(s) snapped onto a nearby vertex")
        if self.extended:
            out.append(f"{self.extended} crease end(s) extended to the vertex they stopped short "
                       "of")
        if self.dropped:
            out.append(f"{self.dropped} zero-length edge(s) dropped")
        return tuple(out)


def clean(pattern: CreasePattern) -> tuple[CreasePattern, CleanupReport]:
    """Snap, extend, drop and merge; the pattern keeps its sources and warnings."""
    if not pattern.creases:
        return pattern, CleanupReport()
    xmin, ymin, xmax, ymax = pattern.bounds()
    size = max(xmax - xmin, ymax - ymin, 1e-12)
    original = pattern.coords()
    xy = _denoise(original, size)
    ends = xy.reshape(-1, 2)
    snapped_ends, snapped = snap_points(ends, SNAP_TOLERANCE * size)
    xy = snapped_ends.reshape(-1, 4)
    xy, extended = _extend(xy, EXTEND_TOLERANCE * size, SNAP_TOLERANCE * size)
    keep = np.hypot(xy[:, 2] - xy[:, 0], xy[:, 3] - xy[:, 1]) > 0
    changed = (xy != original).any(axis=1)
    creases = list(pattern.creases)
    for i in np.flatnonzero(changed).tolist():  # only creases that moved are built anew
        a, b, c, d = xy[i].tolist()
        k = creases[i]
        creases[i] = Crease(a, b, c, d, k.assignment, k.source, k.fold_angle)
    if not keep.all():
        creases = [c for c, ok in zip(creases, keep.tolist(), strict=True) if ok]
    moved = replace(pattern, creases=tuple(creases))
    merged, pieces, into = _merge(moved)
    return merged, CleanupReport(snapped, extended, int((~keep).sum()), pieces, into)


def denoise(pattern: CreasePattern) -> CreasePattern:
    """The pattern with float noise taken out, at its final size (see :data:`NOISE`)."""
    if not pattern.creases:
        return pattern
    xmin, ymin, xmax, ymax = pattern.bounds()
    xy = _denoise(pattern.coords(), max(xmax - xmin, ymax - ymin, 1e-12))
    creases = tuple(
        Crease(float(a), float(b), float(c), float(d), k.assignment, k.source, k.fold_angle)
        for (a, b, c, d), k in zip(xy.tolist(), pattern.creases, strict=True)
    )
    return replace(pattern, creases=creases)


def _denoise(xy: np.ndarray, size: float) -> np.ndarray:
    """Near-axis creases made exactly straight, then every coordinate rounded to the noise."""
    xy = xy.copy()
    dx, dy = xy[:, 2] - xy[:, 0], xy[:, 3] - xy[:, 1]
    flat = (np.abs(dy) <= NOISE * size * 1e2) & (np.abs(dx) > 0)
    upright = (np.abs(dx) <= NOISE * size * 1e2) & (np.abs(dy) > 0)
    y = (xy[flat, 1] + xy[flat, 3]) / 2
    xy[flat, 1] = xy[flat, 3] = y
    x = (xy[upright, 0] + xy[upright, 2]) / 2
    xy[upright, 0] = xy[upright, 2] = x
    digits = max(0, -math.floor(math.log10(NOISE * size)))
    return np.round(xy, digits)  # decimal rounding: 50.0 stays exactly 50.0


def snap_points(points: np.ndarray, tol: float) -> tuple[np.ndarray, int]:
    """Move points within ``tol`` of an earlier point onto it (grid-hashed, deterministic).

    Each distinct point is looked at once, in the order it first occurs, and its copies
    follow it: crease ends meet at shared vertices, and a file may repeat one point
    thousands of times."""
    if tol <= 0 or len(points) < 2:
        return points, 0
    distinct, first, inverse = np.unique(points, axis=0, return_index=True,
                                         return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    snapped, moved = _snap_distinct(distinct[order], tol)
    which = rank[inverse.reshape(-1)]
    counts = np.bincount(which, minlength=len(order))
    moved_copies = int(counts[moved].sum()) if len(moved) else 0
    return snapped[which], moved_copies


def _snap_distinct(points: np.ndarray, tol: float) -> tuple[np.ndarray, list[int]]:
    """:func:`snap_points` over distinct points: the snapped points and which moved."""
    keys = np.floor(points / tol).astype(np.int64).tolist()
    xy = points.tolist()
    out = points.copy()
    cells: dict[tuple[int, int], list[int]] = {}
    moved: list[int] = []
    for i, (kx, ky) in enumerate(keys):
        x, y = xy[i]
        best = None
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for j in cells.get((kx + dx, ky + dy), ()):
                    d = math.hypot(xy[j][0] - x, xy[j][1] - y)
                    if d <= tol and (best is None or d < best[0]):
                        best = (d, j)
        if best is not None:
            if best[0] > 0:
                moved.append(i)
            out[i] = out[best[1]]
        else:
            cells.setdefault((kx, ky), []).append(i)
    return out, moved


def _extend(xy: np.ndarray, reach: float, tol: float) -> tuple[np.ndarray, int]:
    """Carry a dangling crease end forward onto a vertex just ahead of it on its line.

    Vertices are hashed into cells ``reach`` wide, so each end looks at the few vertices
    within reach, not at all of them."""
    ends = xy.reshape(-1, 2)
    rounded = np.round(ends / max(tol, 1e-300)).astype(np.int64)
    _, inverse, counts = np.unique(rounded, axis=0, return_inverse=True, return_counts=True)
    meets = counts[inverse.reshape(-1)]
    dangling = np.flatnonzero(meets == 1).tolist()
    if not dangling:
        return xy, 0
    shared = np.flatnonzero(meets > 1)
    if len(shared) == 0:
        return xy, 0
    vertices = np.unique(ends[shared], axis=0)
    cell = max(reach, 1e-300)
    cells: dict[tuple[int, int], list[int]] = {}
    for k, (cx, cy) in enumerate(np.floor(vertices / cell).astype(np.int64).tolist()):
        cells.setdefault((cx, cy), []).append(k)
    out = ends.copy()
    extended = 0
    for i in dangling:
        other = i ^ 1  # the crease's other end
        direction = ends[i] - ends[other]
        length = float(np.hypot(*direction))
        if length == 0:
            continue
        cx, cy = (int(v) for v in np.floor(ends[i] / cell))
        near = sorted(k for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                      for k in cells.get((cx + dx, cy + dy), ()))
        if not near:
            continue
        u = direction / length
        rel = vertices[near] - ends[i]
        along = rel @ u
        across = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
        ok = (along > 0) & (along <= reach) & (across <= tol)
        if ok.any():
            k = near[int(np.flatnonzero(ok)[np.argmin(along[ok])])]
            out[i] = vertices[k]
            extended += 1
    return out.reshape(-1, 4), extended

#: Pieces whose lines differ by less than this (relative to the pattern's size) are one line.
RELATIVE_TOLERANCE = 1e-5
#: ... and whose directions differ by less than this many radians.
ANGLE_TOLERANCE = 1e-5


def _merge(pattern: CreasePattern) -> tuple[CreasePattern, int, int]:
    """(merged pattern, pieces that were merged, creases they became)."""
    creases = list(pattern.creases)
    if len(creases) < 2:
        return pattern, 0, 0
    xmin, ymin, xmax, ymax = pattern.bounds()
    tol = RELATIVE_TOLERANCE * max(xmax - xmin, ymax - ymin, 1e-12)
    gap = GAP_TOLERANCE * max(xmax - xmin, ymax - ymin, 1e-12)
    xy = pattern.coords()
    letters = [c.assignment for c in creases]
    dx, dy = xy[:, 2] - xy[:, 0], xy[:, 3] - xy[:, 1]
    length = np.hypot(dx, dy)
    ux, uy = dx / length, dy / length
    # near-vertical: one direction for all of them
    flip = np.where(np.abs(ux) < ANGLE_TOLERANCE, uy < 0, ux < 0)
    ux, uy = np.where(flip, -ux, ux), np.where(flip, -uy, uy)
    angle = np.arctan2(uy, ux)
    offset = -uy * xy[:, 0] + ux * xy[:, 1]
    index = np.arange(len(creases))
    # cluster by direction first (chained within the tolerance), then, within a direction,
    # by offset: sorting on both at once would let a parallel line slip between two pieces
    # of one line whose angles differ by float noise
    by_angle = np.lexsort((index, offset, angle))
    bundle = np.concatenate(([0], np.cumsum(np.diff(angle[by_angle]) > ANGLE_TOLERANCE)))
    within = np.lexsort((by_angle, offset[by_angle], bundle))
    order, bundle = by_angle[within], bundle[within]
    new_group = np.ones(len(order), dtype=bool)
    new_group[1:] = (np.diff(bundle) != 0) | (np.diff(offset[order]) > tol)
    starts = np.flatnonzero(new_group)
    ends = np.append(starts[1:], len(order))
    order_list = order.tolist()
    groups = [(order_list[a:b], float(ux[order_list[a]]), float(uy[order_list[a]]))
              for a, b in zip(starts.tolist(), ends.tolist(), strict=True)]
    merged: list[tuple[int, Crease]] = []
    warnings = list(pattern.warnings)
    clashes: list[str] = []
    pieces = into = 0
    for members, gx, gy in groups:
        if len(members) == 1:
            merged.append((members[0], creases[members[0]]))
            continue
        spans: dict[str, list[tuple[float, float, int]]] = {}
        rows = xy[members]
        t1, t2 = rows[:, 0] * gx + rows[:, 1] * gy, rows[:, 2] * gx + rows[:, 3] * gy
        for member, lo, hi in zip(members, np.minimum(t1, t2).tolist(),
                                  np.maximum(t1, t2).tolist(), strict=True):
            spans.setdefault(letters[member], []).append((lo, hi, member))
        joined: dict[str, list[list[Any]]] = {}
        for letter, items in spans.items():
            items.sort()
            blocking = _Spans([(lo, hi) for other, its in spans.items() if other != letter
                               for lo, hi, _ in its])
            runs: list[list[Any]] = []  # [lo, hi, piece indices], in order along the line
            for lo, hi, piece in items:
                reach = tol
                if runs and letter in ("M", "V") and lo - runs[-1][1] <= gap \
                        and not blocking.cross(runs[-1][1] + tol, lo - tol):
                    reach = gap  # a dashed crease: nothing else lies in the gap
                if runs and lo <= runs[-1][1] + reach:
                    runs[-1][1] = max(runs[-1][1], hi)
                    runs[-1][2].append(piece)
                else:
                    runs.append([lo, hi, [piece]])
            joined[letter] = runs
            merged.extend(_joined(run[2], creases, gx, gy) for run in runs)
            for run in runs:
                if len(run[2]) > 1:
                    pieces += len(run[2])
                    into += 1
        clashes.extend(
            f"{creases[a[2][0]].source} (mountain) and {creases[b[2][0]].source} (valley)"
            for a, b in _overlapping(joined.get("M", []), joined.get("V", []), tol))
    if clashes:
        warnings.append(
            f"{listed(clashes, 3, '; ', '; and ')} lie on the same line: the chart gets both "
            "stitches there, which folds neither way; fix the pattern")
    if len(merged) == len(creases) and len(warnings) == len(pattern.warnings):
        return pattern, 0, 0
    merged.sort(key=lambda m: m[0])
    return (replace(pattern, creases=tuple(c for _, c in merged), warnings=tuple(warnings)),
            pieces, into)


class _Spans:
    """Intervals along a line, to ask in log time whether any of them crosses a gap."""

    def __init__(self, spans: list[tuple[float, float]]) -> None:
        spans.sort()
        self.starts = [lo for lo, _ in spans]
        self.reach = list(itertools.accumulate((hi for _, hi in spans), max))

    def cross(self, low: float, high: float) -> bool:
        """Whether a span starts before ``high`` and ends after ``low``."""
        k = bisect.bisect_left(self.starts, high)
        return k > 0 and self.reach[k - 1] > low


def _overlapping(first: list[list[Any]], second: list[list[Any]],
                 tol: float) -> list[tuple[list[Any], list[Any]]]:
    """Pairs of runs, one from each list, that overlap by more than ``tol``; each list is
    sorted along the line and its runs are disjoint, so one sweep finds them all."""
    pairs = []
    i = j = 0
    while i < len(first) and j < len(second):
        a, b = first[i], second[j]
        if min(a[1], b[1]) - max(a[0], b[0]) > tol:
            pairs.append((a, b))
        if a[1] < b[1]:
            i += 1
        else:
            j += 1
    return pairs


def _joined(indices: list[int], creases: list[Crease], ux: float,
            uy: float) -> tuple[int, Crease]:
    """One crease from the outermost endpoints of its pieces (original coordinates kept)."""
    indices = sorted(indices)
    first = creases[indices[0]]
    if len(indices) == 1:
        return indices[0], first
    pieces = [creases[i] for i in indices]
    points = np.array([(c.x1, c.y1) for c in pieces] + [(c.x2, c.y2) for c in pieces])
    along = points[:, 0] * ux + points[:, 1] * uy
    start, end = points[int(np.argmin(along))], points[int(np.argmax(along))]
    source = listed([c.source for c in pieces], 3, " + ", " + ")
    angles = {c.fold_angle for c in pieces}
    return indices[0], Crease(float(start[0]), float(start[1]), float(end[0]), float(end[1]),
                              first.assignment, source,
                              angles.pop() if len(angles) == 1 else None)
