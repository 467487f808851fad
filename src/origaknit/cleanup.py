"""Crease cleanup before rasterizing: collinear pieces of one crease become one crease.

Tools split a crease wherever another crease meets it (a FOLD file's edges end at every
vertex), while an SVG draws it as one line. Merging collinear, touching or overlapping pieces
of the same assignment makes both forms compile to the same chart.
"""

from __future__ import annotations

import math

from .model import Crease, CreasePattern

#: Relative to the pattern's size: two pieces closer than this are on one line.
RELATIVE_TOLERANCE = 1e-6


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
        if ux < -1e-12 or (abs(ux) <= 1e-12 and uy < 0):
            ux, uy = -ux, -uy
        angle = math.atan2(uy, ux)
        offset = -uy * c.x1 + ux * c.y1
        keyed.append((c.assignment, angle, offset, index, ux, uy))
    keyed.sort()
    merged: list[tuple[int, Crease]] = []
    group: list[tuple[str, float, float, int, float, float]] = []

    def flush() -> None:
        if not group:
            return
        ux, uy = group[0][4], group[0][5]
        spans = []
        for *_, index, _, _ in group:
            c = creases[index]
            t1, t2 = c.x1 * ux + c.y1 * uy, c.x2 * ux + c.y2 * uy
            a, b = ((t1, (c.x1, c.y1)), (t2, (c.x2, c.y2)))
            if t2 < t1:
                a, b = b, a
            spans.append((a, b, index))
        spans.sort(key=lambda s: (s[0][0], s[2]))
        current = [spans[0][0], spans[0][1], [spans[0][2]]]
        for start, end, index in spans[1:]:
            if start[0] <= current[1][0] + tol:
                if end[0] > current[1][0]:
                    current[1] = end
                current[2].append(index)
            else:
                merged.append(_joined(current, creases))
                current = [start, end, [index]]
        merged.append(_joined(current, creases))

    for item in keyed:
        if group and not (item[0] == group[-1][0] and abs(item[1] - group[-1][1]) <= 1e-9
                          and abs(item[2] - group[-1][2]) <= tol):
            flush()
            group = []
        group.append(item)
    flush()
    if len(merged) == len(creases):
        return pattern
    merged.sort(key=lambda m: m[0])
    return CreasePattern(tuple(c for _, c in merged), pattern.name, pattern.physical,
                         pattern.warnings)


def _joined(span: list, creases: list[Crease]) -> tuple[int, Crease]:
    (_, (x1, y1)), (_, (x2, y2)), indices = span
    indices = sorted(indices)
    first = creases[indices[0]]
    if len(indices) == 1:
        return indices[0], first
    names = [creases[i].source for i in indices]
    source = " + ".join(names[:3]) + (f" + {len(names) - 3} more" if len(names) > 3 else "")
    angles = {creases[i].fold_angle for i in indices}
    return indices[0], Crease(x1, y1, x2, y2, first.assignment, source,
                              angles.pop() if len(angles) == 1 else None)
