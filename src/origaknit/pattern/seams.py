"""Seams of closed patterns (tubes, rings): the two edges of a seam must meet stitch for
stitch, so creases crossing the seam have to line up on both sides at the gauge."""

from __future__ import annotations

import math

from .model import Crease, CreasePattern

#: Join edges whose lengths differ by less than this fraction, and whose directions differ by
#: less than this many degrees, are taken as the two sides of one seam.
LENGTH_TOLERANCE = 0.01
ANGLE_TOLERANCE_DEG = 1.0


def _angle(c: Crease) -> float:
    return math.degrees(math.atan2(c.y2 - c.y1, c.x2 - c.x1)) % 180.0


def _oriented(c: Crease) -> tuple[tuple[float, float], tuple[float, float]]:
    """The edge's ends, from its lower (then left) end."""
    a, b = (c.x1, c.y1), (c.x2, c.y2)
    return (a, b) if (a[1], a[0]) <= (b[1], b[0]) else (b, a)


def _alike(a: Crease, b: Crease) -> bool:
    da = abs(_angle(a) - _angle(b))
    return (min(da, 180 - da) <= ANGLE_TOLERANCE_DEG
            and abs(a.length - b.length) <= LENGTH_TOLERANCE * max(a.length, b.length))


def seam_indices(joins: list[Crease]) -> tuple[tuple[int, int], ...]:
    """Join edges (in mm) paired as seams, as index pairs: equal length and parallel, and only
    where that pairing is unambiguous (each edge has exactly one such partner); other joins
    are not guessed at."""
    partners = [[j for j, b in enumerate(joins) if j != i and _alike(a, b)]
                for i, a in enumerate(joins)]
    return tuple((i, p[0]) for i, p in enumerate(partners)
                 if len(p) == 1 and partners[p[0]] == [i] and i < p[0])




def _crossings(edge: Crease, folds: list[Crease], tol: float) -> list[float]:
    """Distinct distances (mm, from the edge's lower end) where fold creases end on the edge,
    leaving out its two ends (corners, where another seam or the outline takes over)."""
    (ax, ay), (bx, by) = _oriented(edge)
    length = math.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / length, (by - ay) / length
    out: list[float] = []
    for c in folds:
        for px, py in ((c.x1, c.y1), (c.x2, c.y2)):
            rx, ry = px - ax, py - ay
            along = rx * ux + ry * uy
            if abs(rx * uy - ry * ux) <= tol and tol < along < length - tol:
                out.append(along)
    distinct: list[float] = []
    for value in sorted(out):
        if not distinct or value - distinct[-1] > tol:
            distinct.append(value)
    return distinct


def check_seams(pattern: CreasePattern, cell: tuple[float, float],
                pairs: tuple[tuple[int, int], ...] | None = None) -> list[str]:
    """Warnings for seams whose crease crossings do not meet at the gauge, ``cell`` the stitch
    grid's (width, height) in mm; ``pairs`` are the seams as :func:`seam_indices` pairs the
    pattern's join edges (found here if not given)."""
    joins = [c for c in pattern.creases if c.assignment == "J"]
    if len(joins) < 2:
        return []
    if pairs is None:
        pairs = seam_indices(joins)
    folds = [c for c in pattern.creases if c.assignment in ("M", "V")]
    xmin, ymin, xmax, ymax = pattern.bounds()
    tol = 1e-4 * max(xmax - xmin, ymax - ymin)
    warnings = []
    for a, b in ((joins[i], joins[j]) for i, j in pairs):
        angle = _angle(a)
        if abs(angle - 90) < 45:
            unit, size = "row", cell[1]
        else:
            unit, size = "stitch", cell[0]
        ta, tb = _crossings(a, folds, tol), _crossings(b, folds, tol)
        name = f"seam {a.source} / {b.source}"
        if len(ta) != len(tb):
            warnings.append(f"{name}: {len(ta)} crease(s) meet one side and {len(tb)} the "
                            "other, so they cannot line up across the seam")
            continue
        for x, y in zip(ta, tb, strict=True):
            cells = abs(round(x / size) - round(y / size))
            if cells:
                warnings.append(
                    f"{name}: a crease meets one side at {unit} {round(x / size) + 1} and the "
                    f"other at {unit} {round(y / size) + 1} ({cells} {unit}(s) off, "
                    f"{abs(x - y):.2f} mm); move one end so they meet")
    return warnings
