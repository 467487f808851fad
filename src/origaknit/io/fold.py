"""FOLD reader (edemaine/fold spec 1.x): the crease-pattern frame's edges -> creases.

FOLD has no y direction of its own; Rabbit Ear and Origami Simulator write and draw its
coordinates like SVG's (y grows downward), so we flip y exactly as the SVG reader does and the
SVG and FOLD twins of a pattern compile to the same chart.
"""

from __future__ import annotations

import json
import math
from typing import Any

from ..errors import PatternError
from ..model import ASSIGNMENTS, Crease, CreasePattern

#: frame_unit -> millimetres; "unit" (or no frame_unit) has no physical size.
MM_PER_FOLD_UNIT = {
    "mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "pt": 25.4 / 72, "um": 1e-3, "nm": 1e-6,
}


def _pick_frame(doc: dict[str, Any]) -> tuple[dict[str, Any], str]:
    """The first frame classed creasePattern, else the top level; inherit like the spec says."""
    top_classes = doc.get("frame_classes") or []
    if "creasePattern" in top_classes:
        return doc, "top level"
    frames = doc.get("file_frames") or []
    if not isinstance(frames, list):
        raise PatternError("file_frames must be a list of frames")
    for index, frame in enumerate(frames, start=1):
        if isinstance(frame, dict) and "creasePattern" in (frame.get("frame_classes") or []):
            if frame.get("frame_inherit"):
                merged = {k: v for k, v in doc.items() if k != "file_frames"}
                merged.update(frame)
                return merged, f"file_frames[{index}]"
            return frame, f"file_frames[{index}]"
    return doc, "top level"


def parse_fold(data: bytes, *, name: str = "pattern.fold") -> CreasePattern:
    try:
        doc = json.loads(data.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise PatternError("not a FOLD file: not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise PatternError(f"malformed FOLD JSON: {exc.msg} at line {exc.lineno}") from None
    if not isinstance(doc, dict):
        raise PatternError("not a FOLD file: the top level must be a JSON object")
    frame, where = _pick_frame(doc)
    coords = frame.get("vertices_coords")
    edges = frame.get("edges_vertices")
    if coords is None or edges is None:
        raise PatternError(f"{where} has no vertices_coords or edges_vertices: no creases")
    if not isinstance(coords, list) or not isinstance(edges, list):
        raise PatternError("vertices_coords and edges_vertices must be lists")
    points = _read_coords(coords)
    assignments = frame.get("edges_assignment")
    angles = frame.get("edges_foldAngle", frame.get("edges_foldAngles"))
    for field, values in (("edges_assignment", assignments), ("edges_foldAngle", angles)):
        if values is not None and (not isinstance(values, list) or len(values) != len(edges)):
            raise PatternError(f"{field} must be a list as long as edges_vertices ({len(edges)})")
    unit = frame.get("frame_unit", doc.get("frame_unit"))
    if unit is not None and not isinstance(unit, str):
        raise PatternError(f"frame_unit must be a string such as \"mm\", got {unit!r}")
    physical = unit in MM_PER_FOLD_UNIT
    if unit is not None and unit != "unit" and not physical:
        raise PatternError(
            f"frame_unit {unit!r} is not a FOLD unit ({', '.join(['unit', *MM_PER_FOLD_UNIT])})"
        )
    factor = MM_PER_FOLD_UNIT.get(unit, 1.0) if physical else 1.0
    creases: list[Crease] = []
    sign_warnings: list[int] = []
    for index, edge in enumerate(edges):
        if (not isinstance(edge, list) or len(edge) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) for v in edge)):
            raise PatternError(f"edges_vertices[{index}] must be two vertex indices, got {edge!r}")
        a, b = edge
        for v in (a, b):
            if not 0 <= v < len(points):
                raise PatternError(
                    f"edges_vertices[{index}] names vertex {v}, but there are {len(points)}"
                )
        angle = _angle(angles, index)
        letter = _assignment(assignments, angle, index)
        if angle is not None and ((letter == "M" and angle > 0) or (letter == "V" and angle < 0)):
            sign_warnings.append(index)
        (x1, y1), (x2, y2) = points[a], points[b]
        if x1 == x2 and y1 == y2:
            continue
        creases.append(Crease(x1 * factor, y1 * factor, x2 * factor, y2 * factor, letter,
                              f"edge {index}", angle))
    if not creases:
        raise PatternError("no creases found (edges_vertices is empty)")
    xs = [v for c in creases for v in (c.x1, c.x2)]
    ys = [v for c in creases for v in (c.y1, c.y2)]
    xmin, ymax = min(xs), max(ys)
    flipped = tuple(
        Crease(c.x1 - xmin, ymax - c.y1, c.x2 - xmin, ymax - c.y2, c.assignment, c.source,
               c.fold_angle)
        for c in creases
    )
    warnings = ()
    if sign_warnings:
        listed = ", ".join(f"edge {i}" for i in sign_warnings[:5])
        more = " ..." if len(sign_warnings) > 5 else ""
        warnings = (f"{len(sign_warnings)} edge(s) have a fold angle whose sign contradicts "
                    f"their assignment (FOLD: + valley, - mountain): {listed}{more}; the "
                    "assignment letter is used",)
    return CreasePattern(flipped, name=name, physical=physical, warnings=warnings)


def _read_coords(coords: list[Any]) -> list[tuple[float, float]]:
    """2D points; 3D coordinates are accepted when they lie flat in an axis plane.

    Origami Simulator writes a flat sheet in the x-z plane (y = 0) and draws (x, z) as SVG's
    (x, y), so that is how such a file is read.
    """
    points3: list[tuple[float, ...]] = []
    for index, vertex in enumerate(coords):
        numbers = isinstance(vertex, list) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in vertex)
        if not numbers or len(vertex) not in (2, 3):
            raise PatternError(f"vertices_coords[{index}] must be 2 or 3 numbers, got {vertex!r}")
        if not all(math.isfinite(v) for v in vertex):
            raise PatternError(f"vertices_coords[{index}] is not finite: {vertex!r}")
        points3.append(tuple(float(v) for v in vertex))
    if not any(len(p) == 3 for p in points3):
        return [(p[0], p[1]) for p in points3]
    full = [p if len(p) == 3 else (p[0], p[1], 0.0) for p in points3]
    spans = [max(p[k] for p in full) - min(p[k] for p in full) for k in range(3)]
    tol = 1e-9 * max(max(spans), 1e-12)
    if spans[2] <= tol:
        return [(p[0], p[1]) for p in full]
    if spans[1] <= tol:  # Origami Simulator's flat sheet in the x-z plane
        return [(p[0], p[2]) for p in full]
    if spans[0] <= tol:
        return [(p[1], p[2]) for p in full]
    raise PatternError(
        "vertices_coords are 3D and not flat (this frame is a folded state, not a crease "
        "pattern); export the crease pattern")


def _angle(angles: list[Any] | None, index: int) -> float | None:
    if angles is None or angles[index] is None:
        return None
    value = angles[index]
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise PatternError(f"edges_foldAngle[{index}] must be a number, got {value!r}")
    return float(value)


def _assignment(assignments: list[Any] | None, angle: float | None, index: int) -> str:
    if assignments is not None and assignments[index] is not None:
        letter = assignments[index]
        if not isinstance(letter, str) or letter.upper() not in ASSIGNMENTS:
            raise PatternError(
                f"edges_assignment[{index}] is {letter!r}, not one of {' '.join(ASSIGNMENTS)}"
            )
        return letter.upper()
    if angle is not None and angle != 0:
        return "V" if angle > 0 else "M"  # FOLD: positive fold angle = valley
    return "U"
