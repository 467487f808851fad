"""Crease cleanup before rasterizing: collinear pieces of one crease become one crease.

Tools split a crease wherever another crease meets it (a FOLD file's edges end at every
vertex), while an SVG draws it as one line; drawings also repeat a line, or draw it twice a
hair apart. Merging collinear, touching or overlapping pieces of the same assignment makes all
these forms compile to the same chart. A mountain and a valley drawn on the same line cannot
both be knitted: that is reported.
"""

from __future__ import annotations

import math

from .model import Crease, CreasePattern

#: Pieces whose lines differ by less than this (relative to the pattern's size) are one line.
RELATIVE_TOLERANCE = 1e-5
#: ... and whose directions differ by less than this many radians.
ANGLE_TOLERANCE = 1e-5


def merge_collinear(pattern: CreasePattern) -> CreasePattern:
    creases = list(pattern.creases)
    if len(creases) < 2:
        return pattern
    xmin, ymin, xmax, ymax = pattern.bounds()
    tol = RELATIVE_TOLERANCE * max(xmax - xmin, ymax - ymin, 1e-12)
    keyed = []
    for index, c in enumerate(creases):
        dx, dy = c.x2 - c.x1, c.y2 - c.y1
        length = math.hypot(dx, dy)
        ux, uy = dx / length, dy / length
        if abs(ux) < ANGLE_TOLERANCE:  # near-vertical: one direction for all of them
            ux, uy = (-ux, -uy) if uy < 0 else (ux, uy)
        elif ux < 0:
            ux, uy = -ux, -uy
        keyed.append((math.atan2(uy, ux), -uy * c.x1 + ux * c.y1, index, ux, uy))
    keyed.sort()
    groups: list[list[tuple[float, float, int, float, float]]] = []
    for item in keyed:
        if groups and abs(item[0] - groups[-1][0][0]) <= ANGLE_TOLERANCE \
                and abs(item[1] - groups[-1][0][1]) <= tol:
            groups[-1].append(item)
        else:
            groups.append([item])
    merged: list[tuple[int, Crease]] = []
    warnings = list(pattern.warnings)
    for group in groups:
        ux, uy = group[0][3], group[0][4]
        spans: dict[str, list[tuple[float, float, int]]] = {}
        for *_, index, _, _ in group:
            c = creases[index]
            t1, t2 = c.x1 * ux + c.y1 * uy, c.x2 * ux + c.y2 * uy
            spans.setdefault(c.assignment, []).append((min(t1, t2), max(t1, t2), index))
        joined: dict[str, list[tuple[float, float, list[int]]]] = {}
        for letter, items in spans.items():
            items.sort()
            runs: list[tuple[float, float, list[int]]] = []
            for lo, hi, index in items:
                if runs and lo <= runs[-1][1] + tol:
                    runs[-1] = (runs[-1][0], max(runs[-1][1], hi), runs[-1][2] + [index])
                else:
                    runs.append((lo, hi, [index]))
            joined[letter] = runs
            merged.extend(_joined(run[2], creases, ux, uy) for run in runs)
        for a_lo, a_hi, a_ids in joined.get("M", []):
            for b_lo, b_hi, b_ids in joined.get("V", []):
                if min(a_hi, b_hi) - max(a_lo, b_lo) > tol:
                    warnings.append(
                        f"{creases[a_ids[0]].source} (mountain) and {creases[b_ids[0]].source} "
                        "(valley) lie on the same line: the chart gets both stitches there, "
                        "which folds neither way; fix the pattern")
    if len(merged) == len(creases) and len(warnings) == len(pattern.warnings):
        return pattern
    merged.sort(key=lambda m: m[0])
    return CreasePattern(tuple(c for _, c in merged), pattern.name, pattern.physical,
                         tuple(warnings))


def _joined(indices: list[int], creases: list[Crease], ux: float,
            uy: float) -> tuple[int, Crease]:
    """One crease from the outermost endpoints of its pieces (original coordinates kept)."""
    indices = sorted(indices)
    first = creases[indices[0]]
    if len(indices) == 1:
        return indices[0], first
    points = [(c.x1, c.y1) for c in (creases[i] for i in indices)] + \
        [(c.x2, c.y2) for c in (creases[i] for i in indices)]
    start = min(points, key=lambda p: p[0] * ux + p[1] * uy)
    end = max(points, key=lambda p: p[0] * ux + p[1] * uy)
    names = [creases[i].source for i in indices]
    source = " + ".join(names[:3]) + (f" + {len(names) - 3} more" if len(names) > 3 else "")
    angles = {creases[i].fold_angle for i in indices}
    return indices[0], Crease(start[0], start[1], end[0], end[1], first.assignment, source,
                              angles.pop() if len(angles) == 1 else None)
