"""FOLD reader (edemaine/fold spec 1.0 to 1.2): the crease-pattern frame's edges -> creases.

FOLD has no y direction of its own; Rabbit Ear and Origami Simulator write and draw its
coordinates like SVG's (y grows downward), so we flip y exactly as the SVG reader does and the
SVG and FOLD twins of a pattern compile to the same chart.

Which frame is the crease pattern (frames are resolved through ``frame_parent`` +
``frame_inherit`` first; frame 0 is the top level, ``file_frames[i]`` is frame i+1):

1. the first frame classed ``creasePattern``;
2. else the first frame that is the unfolded sheet whatever its label: flat (2D, or 3D in an
   axis plane) and with no two faces overlapping. Real files need this: Origami Simulator
   labels its flat sheet ``foldedForm`` (3D, in the x-z plane); Flat-Folder and Oriedita write
   no frame classes at all. A frame without faces counts as unfolded unless it is classed
   ``foldedForm`` and two of its vertices coincide (a flat-folded state stacks vertices);
3. else the file holds only folded forms and is refused with that reason.

Crease Pattern Editor's "U" is its *Unfolded* line type (it sends U to Origami Simulator as F),
so in its files (``file_creator`` "Crease Pattern Editor", a ``cpedit:page`` field, or a
``.cp`` file holding JSON) U reads as flat F, which makes no stitch and no warning. Elsewhere
U stays unassigned (a warning). Namespaced custom fields (``oriedita:...``) are ignored.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import PatternError, listed, quoted
from ..pattern.model import ASSIGNMENTS, Crease, CreasePattern, Reading
from .limits import check_segments, check_size

#: frame_unit -> millimetres; "unit" (or no frame_unit) has no physical size.
MM_PER_FOLD_UNIT = {
    "mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4, "pt": 25.4 / 72, "um": 1e-3, "nm": 1e-6,
}
#: The newest FOLD spec version this reader knows.
SPEC_VERSION = 1.2
CREASE_PATTERN_EDITOR = "Crease Pattern Editor"


@dataclass
class _Frame:
    """One frame with inheritance resolved; ``origin`` says where each field came from."""

    frame_id: int
    values: dict[str, Any]
    origin: dict[str, str]

    @property
    def label(self) -> str:
        return "the top level" if self.frame_id == 0 else f"file_frames[{self.frame_id - 1}]"

    def field(self, key: str) -> str:
        """The field's name as the user finds it in the file (``file_frames[2].edges_...``)."""
        prefix = self.origin.get(key, "")
        return f"{prefix}{key}"

    def classes(self) -> list[str]:
        value = self.values.get("frame_classes")
        if isinstance(value, str):
            return [value]
        if isinstance(value, list):
            return [c for c in value if isinstance(c, str)]
        return []

    def has_geometry(self) -> bool:
        return self.values.get("vertices_coords") is not None \
            and self.values.get("edges_vertices") is not None


def _load(data: bytes) -> dict[str, Any]:
    check_size(len(data))
    try:
        doc = json.loads(data.decode("utf-8-sig"))
    except UnicodeDecodeError:
        raise PatternError("not a FOLD file: not UTF-8 text") from None
    except json.JSONDecodeError as exc:
        raise PatternError(f"malformed FOLD JSON: {exc.msg} at line {exc.lineno}") from None
    except RecursionError:
        raise PatternError("malformed FOLD JSON: nested too deeply") from None
    except ValueError as exc:  # e.g. an integer with more digits than Python converts
        raise PatternError(f"malformed FOLD JSON: {exc}") from None
    if not isinstance(doc, dict):
        raise PatternError("not a FOLD file: the top level must be a JSON object")
    return doc


def _frames(doc: dict[str, Any]) -> list[_Frame]:
    """Frame 0 (the top level) and every ``file_frames`` entry, inheritance resolved."""
    raw = doc.get("file_frames")
    if raw is None:
        raw = []
    if not isinstance(raw, list):
        raise PatternError("file_frames must be a list of frames")
    own: list[dict[str, Any]] = [
        {k: v for k, v in doc.items() if not k.startswith("file_")}
    ]
    for index, frame in enumerate(raw):
        if not isinstance(frame, dict):
            raise PatternError(
                f"file_frames[{index}] must be an object, got {type(frame).__name__}")
        own.append(frame)
    prefixes = [""] + [f"file_frames[{i}]." for i in range(len(raw))]
    resolved: dict[int, _Frame] = {}

    def parent_of(frame_id: int) -> int | None:
        values = own[frame_id]
        if frame_id == 0 or values.get("frame_inherit") is not True:
            return None
        parent = values.get("frame_parent", 0)
        where = f"{prefixes[frame_id]}frame_parent"
        if isinstance(parent, bool) or not isinstance(parent, int):
            raise PatternError(f"{where} must be a frame number, got {quoted(parent)}")
        if not 0 <= parent < len(own):
            raise PatternError(f"{where} is {parent}, but the file has frames 0 to "
                               f"{len(own) - 1} (0 is the top level)")
        return parent

    for start in range(len(own)):
        # walk up to a resolved (or non-inheriting) ancestor, then resolve back down; a loop
        # in the chain is an error (a file may hold thousands of frames: no recursion)
        chain = [start]
        parent = parent_of(start)
        while parent is not None and parent not in resolved:
            if parent in chain:
                raise PatternError(f"{prefixes[chain[-1]]}frame_parent: the frame_parent chain "
                                   f"loops back to frame {parent}")
            chain.append(parent)
            parent = parent_of(parent)
        for frame_id in reversed(chain):
            if frame_id in resolved:
                continue
            values = dict(own[frame_id])
            origin = dict.fromkeys(values, prefixes[frame_id])
            up = parent_of(frame_id)
            if up is not None:
                base = resolved[up]
                merged = {k: v for k, v in base.values.items()
                          if k not in ("frame_parent", "frame_inherit")}
                merged_origin = {k: base.origin[k] for k in merged}
                merged.update(values)
                merged_origin.update(origin)
                values, origin = merged, merged_origin
            resolved[frame_id] = _Frame(frame_id, values, origin)
    return [resolved[i] for i in range(len(own))]


def _pick_frame(frames: list[_Frame]) -> tuple[_Frame, list[tuple[float, float]]]:
    """The crease-pattern frame and its 2D points (see the module docstring).

    Frames that inherit their geometry share its lists, so each list is read and judged
    once, however many frames inherit it (thousands may)."""
    for frame in frames:
        if "creasePattern" in frame.classes() and frame.has_geometry():
            return frame, _read_coords(frame)
    read: dict[int, list[tuple[float, float]] | None] = {}  # id(vertices_coords) -> points
    judged: dict[tuple[int, ...], str | None] = {}
    reasons: list[str] = []
    for frame in frames:
        if not frame.has_geometry():
            continue
        values = frame.values
        key = id(values["vertices_coords"])
        if key not in read:
            try:
                read[key] = _read_coords(frame)
            except _NotFlat:
                read[key] = None
        points = read[key]
        if points is None:
            reasons.append(f"{frame.label} is 3D and not flat")
            continue
        shape = (key, id(values["edges_vertices"]), id(values.get("faces_vertices")),
                 "foldedForm" in frame.classes())
        if shape not in judged:
            judged[shape] = _folded_flat(frame, points)
        overlap = judged[shape]
        if overlap:
            reasons.append(f"{frame.label} {overlap}")
            continue
        return frame, points
    if reasons:
        raise PatternError(
            "the file holds only a folded form, not a crease pattern ("
            + "; ".join(reasons[:3]) + (" ..." if len(reasons) > 3 else "")
            + "); export the crease pattern (the unfolded sheet) from your tool"
        )
    raise PatternError("the file has no vertices_coords and edges_vertices: no creases")


class _NotFlat(PatternError):
    """3D coordinates that do not lie in an axis plane: a folded state."""


def parse_fold(data: bytes, *, name: str = "pattern.fold",
               crease_pattern_editor: bool | None = None) -> CreasePattern:
    """Parse FOLD JSON into a crease pattern (mm or file units, y up, lower-left at 0, 0).

    ``crease_pattern_editor`` forces (True) or forbids (False) reading U as Crease Pattern
    Editor's "unfolded"; None decides from the file.
    """
    doc = _load(data)
    warnings: list[str] = []
    spec = doc.get("file_spec")
    if isinstance(spec, (int, float)) and not isinstance(spec, bool) and spec > SPEC_VERSION:
        warnings.append(f"file_spec {spec} is newer than FOLD {SPEC_VERSION}, the newest "
                        "origaknit knows: read as 1.2")
    frames = _frames(doc)
    frame, points = _pick_frame(frames)
    values = frame.values
    edges = values["edges_vertices"]
    if not isinstance(edges, list):
        raise PatternError(f"{frame.field('edges_vertices')} must be a list")
    check_segments(len(edges))
    assignments = values.get("edges_assignment")
    angle_key = "edges_foldAngle" if values.get("edges_foldAngle") is not None \
        else "edges_foldAngles"  # FOLD 1.0's name
    angles = values.get(angle_key)
    for key, field_values in (("edges_assignment", assignments), (angle_key, angles)):
        if field_values is not None and (not isinstance(field_values, list)
                                         or len(field_values) != len(edges)):
            raise PatternError(f"{frame.field(key)} must be a list as long as edges_vertices "
                               f"({len(edges)})")
    unit = values.get("frame_unit", doc.get("frame_unit"))
    if unit is not None and not isinstance(unit, str):
        raise PatternError(f"frame_unit must be a string such as \"mm\", got {quoted(unit)}")
    physical = unit in MM_PER_FOLD_UNIT
    if unit is not None and unit != "unit" and not physical:
        raise PatternError(
            f"frame_unit {quoted(unit)} is not a FOLD unit "
            f"({', '.join(['unit', *MM_PER_FOLD_UNIT])})"
        )
    if crease_pattern_editor is None:
        crease_pattern_editor = doc.get("file_creator") == CREASE_PATTERN_EDITOR \
            or "cpedit:page" in doc
    factor = MM_PER_FOLD_UNIT.get(unit or "", 1.0) if physical else 1.0
    edges_field = frame.field("edges_vertices")
    creases: list[Crease] = []
    sign_warnings: list[int] = []
    zero_length: list[int] = []
    for index, edge in enumerate(edges):
        if (not isinstance(edge, list) or len(edge) != 2
                or not all(isinstance(v, int) and not isinstance(v, bool) for v in edge)):
            raise PatternError(
                f"{edges_field}[{index}] must be two vertex indices, got {quoted(edge)}")
        a, b = edge
        for v in (a, b):
            if not 0 <= v < len(points):
                raise PatternError(
                    f"{edges_field}[{index}] names vertex {v}, but there are {len(points)}"
                )
        angle = _angle(angles, index, frame.field(angle_key))
        letter = _assignment(assignments, angle, index, frame.field("edges_assignment"))
        if letter == "U" and crease_pattern_editor:
            letter = "F"
        if angle is not None and ((letter == "M" and angle > 0) or (letter == "V" and angle < 0)):
            sign_warnings.append(index)
        (x1, y1), (x2, y2) = points[a], points[b]
        if x1 == x2 and y1 == y2:
            zero_length.append(index)
            continue
        creases.append(Crease(x1 * factor, y1 * factor, x2 * factor, y2 * factor, letter,
                              f"edge {index}", angle))
    if not creases:
        raise PatternError("no creases found (edges_vertices is empty)")
    if zero_length:
        names = listed([f"edge {i}" for i in zero_length])
        warnings.append(f"{len(zero_length)} zero-length edge(s) dropped: {names}")
    if sign_warnings:
        names = listed([f"edge {i}" for i in sign_warnings])
        warnings.append(f"{len(sign_warnings)} edge(s) have a fold angle whose sign contradicts "
                        f"their assignment (FOLD: + valley, - mountain): {names}; the "
                        "assignment letter is used")
    units = (f"{unit} (frame_unit): 1 unit = {factor:g} mm" if physical else
             f"none (frame_unit {unit!r})" if unit else "none (no frame_unit)")
    reading = Reading(units=units, hint="a fold is an edge assigned M or V (edges_assignment) "
                                        "or with a fold angle (edges_foldAngle)")
    return CreasePattern.from_drawing(creases, y_down=True, name=name, physical=physical,
                                      warnings=warnings, reading=reading)


def _read_coords(frame: _Frame) -> list[tuple[float, float]]:
    """2D points; 3D coordinates are accepted when they lie flat in an axis plane.

    Origami Simulator writes a flat sheet in the x-z plane (y = 0) and draws (x, z) as SVG's
    (x, y), so that is how such a file is read.
    """
    coords = frame.values["vertices_coords"]
    field = frame.field("vertices_coords")
    if not isinstance(coords, list):
        raise PatternError(f"{field} must be a list of points")
    check_segments(len(coords))
    points3: list[tuple[float, ...]] = []
    for index, vertex in enumerate(coords):
        numbers = isinstance(vertex, list) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in vertex)
        if not numbers or len(vertex) not in (2, 3):
            raise PatternError(f"{field}[{index}] must be 2 or 3 numbers, got {quoted(vertex)}")
        try:
            point = tuple(float(v) for v in vertex)
        except OverflowError:  # an integer beyond float range
            point = (math.inf,)
        if not all(math.isfinite(v) for v in point):
            raise PatternError(f"{field}[{index}] is not finite: {quoted(vertex)}")
        points3.append(point)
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
    raise _NotFlat(
        f"{field} are 3D and not flat ({frame.label} is a folded state, not a crease "
        "pattern); export the crease pattern")


def _folded_flat(frame: _Frame, points: list[tuple[float, float]]) -> str | None:
    """Why a flat frame is a flat-folded state (faces overlap), or None if it is a sheet."""
    faces = frame.values.get("faces_vertices")
    if faces is None:
        if "foldedForm" not in frame.classes():
            return None
        used = {v for e in frame.values["edges_vertices"] if isinstance(e, list)
                for v in e if isinstance(v, int) and 0 <= v < len(points)}
        seen: set[tuple[float, float]] = set()
        for v in sorted(used):
            if points[v] in seen:
                return "is a flat-folded state (two vertices lie on top of each other)"
            seen.add(points[v])
        return None
    field = frame.field("faces_vertices")
    if not isinstance(faces, list):
        raise PatternError(f"{field} must be a list of faces")
    import shapely

    polygons: list[Any] = []
    total = 0.0
    for index, face in enumerate(faces):
        if not isinstance(face, list) or not all(
                isinstance(v, int) and not isinstance(v, bool) for v in face):
            raise PatternError(
                f"{field}[{index}] must be a list of vertex indices, got {quoted(face)}")
        for v in face:
            if not 0 <= v < len(points):
                raise PatternError(f"{field}[{index}] names vertex {v}, but there are "
                                   f"{len(points)}")
        if len(face) < 3:
            continue
        ring = [points[v] for v in face]
        check_segments(len(polygons))
        area = 0.5 * abs(sum(x1 * y2 - x2 * y1
                             for (x1, y1), (x2, y2) in zip(ring, ring[1:] + ring[:1],
                                                           strict=True)))
        if area <= 0:
            continue
        total += area
        polygons.append(ring)
    if not polygons:
        return None
    try:
        with np.errstate(all="ignore"):  # absurd coordinates overflow: the test then fails
            union = shapely.union_all(shapely.make_valid(shapely.polygons(
                [shapely.linearrings(ring) for ring in polygons]))).area
    except (shapely.errors.ShapelyError, ValueError):
        raise PatternError(f"{field}: the faces do not form polygons (overlapping or "
                           "degenerate coordinates)") from None
    if total > union * (1 + 1e-6) + 1e-12:
        return "is a flat-folded state (its faces overlap)"
    return None


def _angle(angles: list[Any] | None, index: int, field: str) -> float | None:
    if angles is None or angles[index] is None:
        return None
    value = angles[index]
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise PatternError(f"{field}[{index}] must be a number, got {quoted(value)}")
    try:
        value = float(value)
    except OverflowError:
        value = math.inf
    if not math.isfinite(value):
        raise PatternError(f"{field}[{index}] must be a finite number, got {quoted(angles[index])}")
    return value


def _assignment(assignments: list[Any] | None, angle: float | None, index: int,
                field: str) -> str:
    if assignments is not None and assignments[index] is not None:
        letter = assignments[index]
        if not isinstance(letter, str) or letter.upper() not in ASSIGNMENTS:
            raise PatternError(
                f"{field}[{index}] is {quoted(letter)}, not one of {' '.join(ASSIGNMENTS)}"
            )
        return letter.upper()
    if angle is not None and angle != 0:
        return "V" if angle > 0 else "M"  # FOLD: positive fold angle = valley
    return "U"
