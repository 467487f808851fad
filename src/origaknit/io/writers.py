"""Writers: a :class:`~origaknit.pattern.model.CreasePattern` as SVG or FOLD text.

Both are canonical (fixed number format, fixed order, no dates), so a generated file is the
same bytes every time and diffs cleanly. Both read back through origaknit's own readers to the
same creases: SVG and FOLD coordinates are written y down, the way the readers (and Rabbit
Ear, Origami Simulator) expect them, and the readers flip them back.
"""

from __future__ import annotations

import json
from xml.sax.saxutils import escape, quoteattr

from ..pattern.model import CreasePattern

#: Stroke colour per assignment: the first colour of origaknit's default convention for each
#: (grey for flat, as Rabbit Ear draws it). ``data-assignment`` is written too and wins anyway.
STROKES = {
    "B": "#000000",
    "M": "#ff0000",
    "V": "#0000ff",
    "C": "#00ff00",
    "F": "#808080",
    "U": "#ff00ff",
    "J": "#00ffff",
}
#: FOLD fold angles (degrees, + valley, - mountain) for creases that carry none of their own.
FOLD_ANGLES = {"M": -180.0, "V": 180.0}
#: Blank page around the drawing (mm), so that the outline strokes are not clipped.
SVG_MARGIN_MM = 10.0
SVG_STROKE_MM = 0.5
#: Coordinates are written to this many decimals (mm): far below a stitch, above float noise.
DECIMALS = 6


def number(value: float) -> str:
    """Fixed-point text without trailing zeros: ``12.5``, ``150``, never ``-0`` or ``1e-07``."""
    text = f"{value:.{DECIMALS}f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def write_svg(pattern: CreasePattern, *, description: str | None = None) -> str:
    """The pattern as an SVG drawing in mm: one ``<line>`` per crease, coloured and labelled.

    The page is the pattern's bounding box plus a margin, with ``width``/``height`` in mm and
    a viewBox in mm, so one user unit is one millimetre. ``description`` (for instance the
    command that generated the pattern) goes into ``<desc>``.
    """
    xmin, ymin, xmax, ymax = pattern.bounds()
    m = SVG_MARGIN_MM
    width, height = number(xmax - xmin + 2 * m), number(ymax - ymin + 2 * m)
    lines = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}mm" height="{height}mm" '
        f'viewBox="0 0 {width} {height}">',
        f"  <title>{escape(pattern.name)}</title>",
    ]
    if description:
        lines.append(f"  <desc>{escape(description)}</desc>")
    lines.append(f'  <g id="creases" fill="none" stroke-width="{number(SVG_STROKE_MM)}" '
                 'stroke-linecap="round">')
    for index, crease in enumerate(pattern.creases, start=1):
        x1, x2 = (number(x - xmin + m) for x in (crease.x1, crease.x2))
        y1, y2 = (number(ymax - y + m) for y in (crease.y1, crease.y2))
        letter = crease.assignment
        lines.append(
            f'    <line id="crease-{index}" x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}" '
            f'stroke="{STROKES.get(letter, STROKES["U"])}" data-assignment="{letter}" '
            f"data-source={quoteattr(crease.source)}/>"
        )
    lines += ["  </g>", "</svg>", ""]
    return "\n".join(lines)


def write_fold(pattern: CreasePattern, *, description: str | None = None) -> str:
    """The pattern as a FOLD 1.2 crease pattern: shared vertices, one edge per crease.

    Vertices are written y down with the drawing's top-left corner at 0, 0 (as SVG), in mm
    (``frame_unit`` ``unit`` for a pattern without physical units). Vertices closer than the
    written precision are one vertex. Each edge's crease name is kept in the custom field
    ``edges_origaknit:source``.
    """
    xmin, _, _, ymax = pattern.bounds()
    index: dict[tuple[str, str], int] = {}
    coords: list[tuple[str, str]] = []
    edges: list[tuple[int, int]] = []
    for crease in pattern.creases:
        ends = []
        for x, y in ((crease.x1, crease.y1), (crease.x2, crease.y2)):
            key = (number(x - xmin), number(ymax - y))
            if key not in index:
                index[key] = len(coords)
                coords.append(key)
            ends.append(index[key])
        edges.append((ends[0], ends[1]))
    angles = [
        crease.fold_angle if crease.fold_angle is not None
        else FOLD_ANGLES.get(crease.assignment, 0.0)
        for crease in pattern.creases
    ]

    def listing(items: list[str]) -> str:
        if not items:
            return "[]"
        return "[\n" + ",\n".join(f"  {item}" for item in items) + "\n ]"

    fields: list[tuple[str, str]] = [
        ("file_spec", "1.2"),
        ("file_creator", json.dumps("origaknit")),
        ("file_classes", json.dumps(["singleModel"])),
        ("frame_title", json.dumps(pattern.name)),
    ]
    if description:
        fields.append(("frame_description", json.dumps(description)))
    fields += [
        ("frame_classes", json.dumps(["creasePattern"])),
        ("frame_unit", json.dumps("mm" if pattern.physical else "unit")),
        ("vertices_coords", listing([f"[{x}, {y}]" for x, y in coords])),
        ("edges_vertices", listing([f"[{a}, {b}]" for a, b in edges])),
        ("edges_assignment", json.dumps([c.assignment for c in pattern.creases])),
        ("edges_foldAngle", "[" + ", ".join(number(a) for a in angles) + "]"),
        ("edges_origaknit:source", listing([json.dumps(c.source) for c in pattern.creases])),
    ]
    body = ",\n".join(f" {json.dumps(key)}: {value}" for key, value in fields)
    return "{\n" + body + "\n}\n"


__all__ = ["FOLD_ANGLES", "STROKES", "number", "write_fold", "write_svg"]
