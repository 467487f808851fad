"""Crease-pattern generators: the paper's tessellations, its kaleidocycle and the samples.

Each generator is a pure function of keyword parameters (lengths in mm, angles in degrees) that
returns a :class:`~origaknit.pattern.model.CreasePattern` in the model's frame (mm, y up, lower-left
corner at the origin). Every crease ends at a vertex of the pattern: outline edges are split
wherever a crease meets them and creases wherever another ends on them, so that the pattern is
a planar graph a FOLD file can carry as it is, and vertex rules (Maekawa, Kawasaki) can be
checked on it. Mountain and valley are as seen from the front, the knit side.

The defaults fit the Silver Reed SK840 (200 needles) at the example gauge 3.2 x 4.1 per cm.
"""

from __future__ import annotations

import inspect
import math
import re
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import UsageError
from ..pattern.model import Crease, CreasePattern

Point = tuple[float, float]
#: (start, end, assignment, source) before splitting.
_Segment = tuple[Point, Point, str, str]

#: Generator name -> function; the CLI names of ``origaknit generate KIND``.
KINDS: dict[str, Callable[..., CreasePattern]] = {}
_PARAMETER_INFO: dict[str, dict[str, tuple[str, str]]] = {}
_CHOICES: dict[str, dict[str, tuple[str, ...]]] = {}


@dataclass(frozen=True)
class KindParameter:
    """One keyword parameter of a generator, as a CLI lists it."""

    name: str
    default: object
    unit: str  # "mm", "deg", "" (a count or a choice)
    help: str
    choices: tuple[str, ...] = ()


def _kind(name: str, info: dict[str, tuple[str, str]],
          choices: dict[str, tuple[str, ...]] | None = None,
          ) -> Callable[[Callable[..., CreasePattern]], Callable[..., CreasePattern]]:
    """Register a generator with (unit, help) per parameter; a mismatch fails at import."""

    def register(func: Callable[..., CreasePattern]) -> Callable[..., CreasePattern]:
        names = list(inspect.signature(func).parameters)
        if sorted(names) != sorted(info):
            raise AssertionError(f"{func.__name__}: parameter info {sorted(info)} != {names}")
        KINDS[name] = func
        _PARAMETER_INFO[name] = info
        _CHOICES[name] = choices or {}
        return func

    return register


def parameters(kind: str) -> tuple[KindParameter, ...]:
    """The parameters of ``kind`` in signature order, with defaults, units and help."""
    func = _lookup(kind)
    info, choices = _PARAMETER_INFO[kind], _CHOICES[kind]
    return tuple(
        KindParameter(p.name, p.default, info[p.name][0], info[p.name][1],
                      choices.get(p.name, ()))
        for p in inspect.signature(func).parameters.values()
    )


def generate(kind: str, **params: object) -> CreasePattern:
    """Build a pattern by CLI name; string values (from a command line) are converted.

    A string becomes the type of the parameter's default (int, float or str; a default of
    None means a length in mm, a float).
    """
    func = _lookup(kind)
    known = {p.name: p for p in parameters(kind)}
    unknown = [name for name in params if name not in known]
    if unknown:
        raise UsageError(f"{kind} has no parameter {flag(unknown[0])}; its parameters are "
                         f"{', '.join(flag(k) for k in known)}")
    try:
        values = {name: _convert(kind, known[name], value) for name, value in params.items()}
        return func(**values)
    except UsageError as exc:
        # the checks name Python parameters (cells_x); here they were given as --cells-x
        names = "|".join(re.escape(k) for k in sorted(known, key=len, reverse=True))
        message = re.sub(rf"(?<![\w-])({names})(?![\w-])", lambda m: flag(m.group(1)),
                         exc.message.split(": ", 1)[1])
        raise UsageError(f"{kind}: {message}") from None


def flag(name: str) -> str:
    """A parameter as the command line spells it: ``cells_x`` -> ``--cells-x``."""
    return "--" + name.replace("_", "-")


def _lookup(kind: str) -> Callable[..., CreasePattern]:
    func = KINDS.get(kind)
    if func is None:
        raise UsageError(f"unknown pattern kind {kind!r}; known: {', '.join(KINDS)}")
    return func


def _convert(kind: str, param: KindParameter, value: object) -> object:
    if not isinstance(value, str):
        return value
    default = param.default
    target: type = type(default) if default is not None else float
    if target is str:
        return value
    try:
        return target(value)
    except ValueError:
        kind_of = "a whole number" if target is int else "a number"
        raise UsageError(f"{kind}: {param.name} must be {kind_of}, got {value!r}") from None


# --- parameter checks: one-line messages that name the parameter -------------------------

#: Most cells, units, sides or tetrahedra along one direction: far past what a 200-needle
#: bed can knit as creases, and the pattern is built at once.
MAX_COUNT = 100
#: Most cells of one pattern (across x along): about 2 s to build at the most.
MAX_CELLS = 6400
#: Longest length in mm (10 m): no sheet a knitting machine makes is longer.
MAX_LENGTH_MM = 10_000.0


def _count(kind: str, name: str, value: object, minimum: int) -> int:
    if (isinstance(value, bool) or not isinstance(value, (int, np.integer))
            or not minimum <= value <= MAX_COUNT):
        raise UsageError(f"{kind}: {name} must be a whole number of at least {minimum} and "
                         f"at most {MAX_COUNT}, got {value!r}")
    return int(value)


def _cells(kind: str, names: tuple[str, str], across: int, along: int) -> None:
    """Refuse a pattern of more than :data:`MAX_CELLS` cells, naming both counts."""
    if across * along > MAX_CELLS:
        raise UsageError(f"{kind}: {names[0]} x {names[1]} is {across} x {along} = "
                         f"{across * along:,} cells; origaknit generates at most "
                         f"{MAX_CELLS:,}")


def _length(kind: str, name: str, value: object) -> float:
    if (isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer))
            or not math.isfinite(value) or not 0 < value <= MAX_LENGTH_MM):
        raise UsageError(f"{kind}: {name} must be a positive length in mm, at most "
                         f"{MAX_LENGTH_MM:g}, got {value!r}")
    return float(value)


def _angle(kind: str, name: str, value: object, low: float, high: float, *,
           open_interval: bool = False) -> float:
    number = float(value) if isinstance(value, (int, float, np.floating, np.integer)) \
        and not isinstance(value, bool) else math.nan
    inside = math.isfinite(number) and (low < number < high if open_interval
                                        else low <= number <= high)
    if not inside:
        span = (f"strictly between {low:g} and {high:g}" if open_interval
                else f"between {low:g} and {high:g}")
        raise UsageError(f"{kind}: {name} must be {span} degrees, got {value!r}")
    return number


def _choice(kind: str, name: str, value: object, options: dict[str, str]) -> str:
    key = value.lower() if isinstance(value, str) else value
    if key not in options:
        shown = ", ".join(dict.fromkeys(options.values()))
        raise UsageError(f"{kind}: {name} must be one of {shown}, "
                         f"got {value!r}")
    return options[key]


# --- building the planar graph ------------------------------------------------------------

def _pattern(name: str, segments: list[_Segment]) -> CreasePattern:
    """Split every segment at every vertex that lies on it, move the lower-left to 0, 0."""
    xy = np.array([(*a, *b) for a, b, _, _ in segments], dtype=float)
    xy[:, [0, 2]] -= xy[:, [0, 2]].min()
    xy[:, [1, 3]] -= xy[:, [1, 3]].min()
    size = float(max(xy[:, [0, 2]].max(), xy[:, [1, 3]].max()))
    tol = 1e-9 * size
    ends = np.unique(np.round(np.concatenate([xy[:, :2], xy[:, 2:]]), 9), axis=0)
    creases: list[Crease] = []
    for (x1, y1, x2, y2), (_, _, letter, source) in zip(xy, segments, strict=True):
        dx, dy = x2 - x1, y2 - y1
        length2 = dx * dx + dy * dy
        t = ((ends[:, 0] - x1) * dx + (ends[:, 1] - y1) * dy) / length2
        off = np.abs((ends[:, 0] - x1) * dy - (ends[:, 1] - y1) * dx) / math.sqrt(length2)
        cuts = np.sort(t[(off <= tol) & (t > tol) & (t < 1 - tol)])
        stops = [0.0, *cuts.tolist(), 1.0]
        pieces = len(stops) - 1
        for k in range(pieces):
            a, b = stops[k], stops[k + 1]
            label = source if pieces == 1 else f"{source} piece {k + 1}"
            creases.append(Crease(_clean(x1 + a * dx), _clean(y1 + a * dy),
                                  _clean(x1 + b * dx), _clean(y1 + b * dy), letter, label))
    return CreasePattern(tuple(creases), name=name)


def _clean(value: float) -> float:
    """Round away float noise (1e-9 mm) so shared vertices compare equal."""
    return float(round(value, 9)) + 0.0


def _outline(kind: str, corners: list[Point], letters: list[str]) -> list[_Segment]:
    """Closed outline through ``corners``; edge k runs from corner k to corner k + 1."""
    names = {"B": "border", "J": "join", "C": "cut"}
    return [
        (corners[k], corners[(k + 1) % len(corners)], letter,
         f"generated: {kind} {names[letter]} {k + 1}")
        for k, letter in enumerate(letters)
    ]


def _square(kind: str, size: float) -> list[_Segment]:
    return _outline(kind, [(0.0, 0.0), (size, 0.0), (size, size), (0.0, size)], ["B"] * 4)


# --- the tessellations ----------------------------------------------------------------------

@_kind("miura-ori", {
    "cells_x": ("", "parallelogram cells across"),
    "cells_y": ("", "parallelogram cells up"),
    "angle": ("deg", "parallelogram angle: the zig-zag's slant from horizontal (45-89)"),
    "cell_width": ("mm", "distance between neighbouring zig-zags"),
    "cell_height": ("mm", "distance between neighbouring horizontal creases"),
})
def miura_ori(cells_x: int = 4, cells_y: int = 4, angle: float = 70.0,
              cell_width: float = 30.0, cell_height: float = 30.0) -> CreasePattern:
    """A rectangular Miura-ori sheet: vertical zig-zags crossed by straight horizontal creases.

    Flat-foldable as Miura-ori is: at each vertex the horizontal crease on the side the
    zig-zag points to is the odd one out (it bounds both acute sectors), so every zig-zag keeps
    one assignment along its length (mountain and valley alternate from one zig-zag to the
    next) and the horizontal creases alternate segment by segment. The zig-zags are centred
    on x = k * cell_width, so the edge columns are trapezoids of mean width cell_width.
    """
    kind = "miura-ori"
    cx = _count(kind, "cells_x", cells_x, 2)
    cy = _count(kind, "cells_y", cells_y, 2)
    _cells(kind, ("cells_x", "cells_y"), cx, cy)
    phi = _angle(kind, "angle", angle, 45.0, 89.0)
    w = _length(kind, "cell_width", cell_width)
    h = _length(kind, "cell_height", cell_height)
    d = h / math.tan(math.radians(phi))  # horizontal run of one zig-zag segment
    if d / 2 >= w:
        raise UsageError(f"{kind}: angle {phi:g} is too shallow for cell_height {h:g} and "
                         f"cell_width {w:g}: the zig-zags would leave the sheet")
    width, height = cx * w, cy * h

    def zig(i: int) -> str:  # zig-zag i (1 .. cx - 1); 0 and cx are virtual
        return "M" if i % 2 else "V"

    def offset(j: int) -> float:  # x of zig-zag vertices on line j, relative to k * w
        return -d / 2 + (d if j % 2 else 0.0)

    segs = _outline(kind, [(0.0, 0.0), (width, 0.0), (width, height), (0.0, height)],
                    ["B"] * 4)
    for i in range(1, cx):
        for j in range(cy):
            segs.append(((i * w + offset(j), j * h), (i * w + offset(j + 1), (j + 1) * h),
                         zig(i), f"generated: {kind} zig-zag {i} segment {j + 1}"))
    for j in range(1, cy):
        xs = [0.0, *(i * w + offset(j) for i in range(1, cx)), width]
        for k in range(cx):
            # j odd: the zig-zags point right here, and the segment takes its left zig-zag's
            # assignment; j even: they point left, and it takes its right zig-zag's.
            letter = zig(k) if j % 2 else zig(k + 1)
            segs.append(((xs[k], j * h), (xs[k + 1], j * h), letter,
                         f"generated: {kind} horizontal {j} segment {k + 1}"))
    return _pattern(kind, segs)


@_kind("yoshimura", {
    "units": ("", "diamonds around the tube"),
    "rows": ("", "rows of triangles up the tube"),
    "unit_width": ("mm", "width of one diamond (the tube's circumference / units)"),
    "row_height": ("mm", "height of one row of triangles"),
})
def yoshimura(units: int = 6, rows: int = 3, unit_width: float = 30.0,
              row_height: float = 25.0) -> CreasePattern:
    """The Yoshimura (diamond) pattern closed into a tube: left and right edges are joins.

    A triangular lattice: horizontal valleys, diagonal mountains (seen from the outside the
    diamonds sink along their horizontal diagonals), so each interior vertex has 4 mountains
    and 2 valleys; it is flat-foldable while the diagonals rise at 60 deg or less
    (row_height <= unit_width * sqrt(3) / 2; steeper, the narrow sector between two mountain
    diagonals breaks big-little-big). Rows alternate their half-unit shift; the seam runs
    through the lattice vertices of every other line, so no crease lies along it.
    """
    kind = "yoshimura"
    n = _count(kind, "units", units, 3)
    r = _count(kind, "rows", rows, 1)
    _cells(kind, ("units", "rows"), n, r)
    w = _length(kind, "unit_width", unit_width)
    h = _length(kind, "row_height", row_height)
    width, height = n * w, r * h
    segs = _outline(kind, [(0.0, 0.0), (width, 0.0), (width, height), (0.0, height)],
                    ["B", "J", "B", "J"])
    for k in range(1, r):
        segs.append(((0.0, k * h), (width, k * h), "V", f"generated: {kind} horizontal {k}"))
    for k in range(r):
        shift = (k % 2) * w / 2  # x of the lattice vertices on line k, modulo w
        count = 0
        for i in range(n + 1):
            xb = shift + i * w
            if xb > width + 1e-9 * width:
                break
            for xt in (xb - w / 2, xb + w / 2):
                if -1e-9 * width <= xt <= width * (1 + 1e-9):
                    count += 1
                    segs.append(((xb, k * h), (xt, (k + 1) * h), "M",
                                 f"generated: {kind} row {k + 1} diagonal {count}"))
    return _pattern(kind, segs)


def kresling_geometry(sides: int, twist: float, storey_height: float,
                      side_length: float) -> tuple[float, float]:
    """Flat layout of one Kresling storey: (e, H), the shift and height of its top line.

    The storey's triangles are the faces of the deployed tower: two regular ``sides``-gons of
    side ``side_length`` and circumradius R, ``storey_height`` apart, the top one turned by
    ``twist``. Bottom vertex B_i sits at (i * a, 0) and top vertex T_i at (i * a + e, H), with
    |B_i T_i|^2 = h^2 + 2 R^2 (1 - cos twist) and
    |B_(i+1) T_i|^2 = h^2 + 2 R^2 (1 - cos(360/sides - twist)).
    """
    a, h = side_length, storey_height
    radius = a / (2 * math.sin(math.pi / sides))
    theta = math.radians(twist)
    b2 = h * h + 2 * radius * radius * (1 - math.cos(theta))
    c2 = h * h + 2 * radius * radius * (1 - math.cos(2 * math.pi / sides - theta))
    e = (a * a + b2 - c2) / (2 * a)
    return e, math.sqrt(b2 - e * e)


@_kind("kresling", {
    "sides": ("", "sides of the tower's polygon (parallelograms around)"),
    "storeys": ("", "storeys of the tower"),
    "twist": ("deg", "turn of a storey's top polygon against its bottom, deployed "
                     "(0 to 360/sides)"),
    "storey_height": ("mm", "height of a deployed storey"),
    "side_length": ("mm", "side of the polygon"),
})
def kresling(sides: int = 6, storeys: int = 3, twist: float = 30.0,
             storey_height: float = 30.0, side_length: float = 30.0) -> CreasePattern:
    """The Kresling pattern closed into a tube: a parallelogram strip, slanted edges joined.

    Horizontal creases (the polygons) and the shorter slanted family are mountains, the longer
    family (the parallelograms' diagonals when twist <= 180/sides) valleys, as Kresling towers
    are usually drawn. The seams run parallel to the slanted sides through the middle of the
    first parallelogram, so no crease lies along them: a diagonal and the horizontals cross
    them and must line up when the seam is sewn.
    """
    kind = "kresling"
    n = _count(kind, "sides", sides, 3)
    s = _count(kind, "storeys", storeys, 1)
    _cells(kind, ("sides", "storeys"), n, s)
    theta = _angle(kind, "twist", twist, 0.0, 360.0 / n, open_interval=True)
    h = _length(kind, "storey_height", storey_height)
    a = _length(kind, "side_length", side_length)
    e, rise = kresling_geometry(n, theta, h, a)
    # the family B_i T_i ("sides") vs B_(i+1) T_i ("diagonals"): the shorter one is mountain
    side_letter, diagonal_letter = ("M", "V") if theta <= 180.0 / n else ("V", "M")

    def vertex(i: float, k: int) -> Point:
        return (i * a + k * e, k * rise)

    segs = _outline(kind, [vertex(0.5, 0), vertex(n + 0.5, 0), vertex(n + 0.5, s),
                           vertex(0.5, s)], ["B", "J", "B", "J"])
    for k in range(1, s):
        segs.append((vertex(0.5, k), vertex(n + 0.5, k), "M",
                     f"generated: {kind} horizontal {k}"))
    for k in range(s):
        for i in range(1, n + 1):
            segs.append((vertex(i, k), vertex(i, k + 1), side_letter,
                         f"generated: {kind} storey {k + 1} side {i}"))
        for i in range(n + 1):  # B_(i+1) -> T_i; the first and last are cut by the seams
            start, end = vertex(i + 1, k), vertex(i, k + 1)
            middle = ((start[0] + end[0]) / 2, (start[1] + end[1]) / 2)
            if i == 0:
                start, end = start, middle
            elif i == n:
                start = middle
            segs.append((start, end, diagonal_letter,
                         f"generated: {kind} storey {k + 1} diagonal {i + 1}"))
    return _pattern(kind, segs)


@_kind("kaleidocycle", {
    "tetrahedra": ("", "tetrahedra in the ring (6 or more)"),
    "edge": ("mm", "length of the hinge edges (the horizontal creases)"),
    "side": ("mm", "length of the other four edges of each tetrahedron (default: edge, "
                   "regular tetrahedra)"),
})
def kaleidocycle(tetrahedra: int = 8, edge: float = 30.0,
                 side: float | None = None) -> CreasePattern:
    """The flat net of a ring of tetrahedra: one row of four triangles per tetrahedron.

    Row r is the strip A B C D A B of tetrahedron r (triangles ABC, BCD, CDA, DAB), whose
    bottom edges are its hinge AC and top edges its hinge BD, shared with the next row: a
    parallelogram. Every outline edge is sewn (J): each row's two ends close its tetrahedron
    and the first row's bottom meets the last row's top to close the ring, so the net has no
    free border. Tetrahedron edges are mountains, hinges valleys (seen from outside, neighbour
    tetrahedra fold toward each other at the hinge).
    """
    kind = "kaleidocycle"
    count = _count(kind, "tetrahedra", tetrahedra, 6)
    base = _length(kind, "edge", edge)
    leg = base if side is None else _length(kind, "side", side)
    if leg <= base / math.sqrt(2):
        raise UsageError(f"{kind}: side must be longer than edge / sqrt(2) = "
                         f"{base / math.sqrt(2):.4g} mm (shorter sides make no tetrahedron), "
                         f"got {leg:g}")
    t = math.sqrt(leg * leg - base * base / 4)  # height of a row

    def at(r: int, u: float) -> Point:  # u in half-edges along row r's bottom line
        return (r * base / 2 + u * base / 2, r * t)

    segs = _outline(kind, [at(0, 0), at(0, 4), at(count, 4), at(count, 0)], ["J"] * 4)
    for r in range(1, count):
        segs.append((at(r, 0), at(r, 4), "V", f"generated: {kind} hinge {r}"))
    for r in range(count):
        # the top line of row r is the bottom line of row r + 1: at(r + 1, u) = at(r, u + 1)
        for number, (bottom, top) in enumerate(((2, 0), (2, 2), (4, 2)), start=1):
            segs.append((at(r, bottom), at(r + 1, top), "M",
                         f"generated: {kind} tetrahedron {r + 1} edge {number}"))
    return _pattern(kind, segs)


# --- bases and samples on a square ---------------------------------------------------------

def _star(kind: str, size: float, diagonal: str, centre_lines: dict[str, str]) -> list[_Segment]:
    """Half-creases from the centre of a square: both diagonals, and the named centre lines."""
    c = size / 2
    segs = _square(kind, size)
    corners = {"lower left": (0.0, 0.0), "lower right": (size, 0.0),
               "upper right": (size, size), "upper left": (0.0, size)}
    for where, corner in corners.items():
        segs.append(((c, c), corner, diagonal, f"generated: {kind} diagonal {where}"))
    ends = {"horizontal": {"left": (0.0, c), "right": (size, c)},
            "vertical": {"bottom": (c, 0.0), "top": (c, size)}}
    for line, letter in centre_lines.items():
        for where, end in ends[line].items():
            segs.append(((c, c), end, letter, f"generated: {kind} {line} centre line {where}"))
    return segs


@_kind("preliminary-base", {"size": ("mm", "side of the square")})
def preliminary_base(size: float = 150.0) -> CreasePattern:
    """The paper's Figure 1: both diagonals mountain, both centre lines valley.

    Not flat-foldable as drawn (4 mountains and 4 valleys meet at the centre; the folded base
    uses only one diagonal), but it is the pattern the paper knits.
    """
    kind = "preliminary-base"
    side = _length(kind, "size", size)
    return _pattern(kind, _star(kind, side, "M", {"horizontal": "V", "vertical": "V"}))


@_kind("waterbomb-base", {
    "size": ("mm", "side of the square"),
    "centre_line": ("", "the centre line that is folded"),
}, choices={"centre_line": ("horizontal", "vertical")})
def waterbomb_base(size: float = 150.0, centre_line: str = "horizontal") -> CreasePattern:
    """The waterbomb base: both diagonals valley, one centre line mountain; flat-foldable.

    Only one centre line is folded in the base (the other runs up the middle of a flap):
    with both, 4 mountains would meet 4 valleys at the centre and break Maekawa's theorem.
    """
    kind = "waterbomb-base"
    side = _length(kind, "size", size)
    line = _choice(kind, "centre_line", centre_line,
                   {"horizontal": "horizontal", "vertical": "vertical"})
    return _pattern(kind, _star(kind, side, "V", {line: "M"}))


@_kind("square-twist", {
    "size": ("mm", "side of the square sheet"),
    "twist": ("deg", "angle between the central square's sides and the sheet's edges"),
    "pleat_width": ("mm", "width of each of the four pleats (default: size / 4)"),
})
def square_twist(size: float = 150.0, twist: float = 45.0,
                 pleat_width: float | None = None) -> CreasePattern:
    """A flat-foldable square twist: a turned central square and four pleats to the edges.

    Each corner of the central square sends two perpendicular creases to the edges, parallel
    to the sheet's sides; its sectors are 90 (inside the square), 90 - twist, 90 and
    90 + twist, so Kawasaki holds, and the ray next to the small sector is the valley, the
    rest mountains (Maekawa 3 : 1, big-little-big). Each pleat is one mountain, one valley.
    The default twist 45 with pleats of size / 4 is the classic twist folded on a 4 x 4 grid.
    """
    kind = "square-twist"
    side = _length(kind, "size", size)
    alpha = _angle(kind, "twist", twist, 0.0, 90.0, open_interval=True)
    pleat = side / 4 if pleat_width is None else _length(kind, "pleat_width", pleat_width)
    square = pleat / math.cos(math.radians(alpha))
    rho = square / math.sqrt(2)  # centre to corner
    beta = math.radians(45.0 + alpha)  # direction of the first corner from the centre
    reach = rho * max(abs(math.cos(beta)), abs(math.sin(beta)))
    if reach >= side / 2 * (1 - 1e-6):
        raise UsageError(f"{kind}: pleat_width {pleat:g} mm at twist {alpha:g} deg makes a "
                         f"central square of side {square:.4g} mm that does not fit the "
                         f"{side:g} mm sheet; use a smaller pleat_width or twist")
    c = side / 2
    corners = [(c + rho * math.cos(beta + k * math.pi / 2),
                c + rho * math.sin(beta + k * math.pi / 2)) for k in range(4)]
    segs = _square(kind, side)
    for k in range(4):
        segs.append((corners[k], corners[(k + 1) % 4], "M",
                     f"generated: {kind} square side {k + 1}"))
    for k, (x, y) in enumerate(corners):
        # corner k sends a valley in direction 90k deg and a mountain in direction 90k + 90
        for quarter, letter in ((k, "V"), (k + 1, "M")):
            direction = quarter % 4
            end = [(side, y), (x, side), (0.0, y), (x, 0.0)][direction]
            segs.append(((x, y), end, letter,
                         f"generated: {kind} pleat from corner {k + 1} "
                         f"{['right', 'up', 'left', 'down'][direction]}"))
    return _pattern(kind, segs)


_ORIENTATIONS = {"horizontal": "horizontal", "vertical": "vertical", "slash": "slash",
                 "/": "slash", "backslash": "backslash", "\\": "backslash"}
_FOLDS = {"m": "M", "mountain": "M", "v": "V", "valley": "V"}


@_kind("single-fold", {
    "orientation": ("", "the crease: horizontal, vertical, slash (/, rising to the right) "
                        "or backslash (\\)"),
    "fold": ("", "M (mountain) or V (valley)"),
    "size": ("mm", "side of the square"),
}, choices={"orientation": ("horizontal", "vertical", "slash", "backslash"),
            "fold": ("M", "V")})
def single_fold(orientation: str = "horizontal", fold: str = "M",
                size: float = 100.0) -> CreasePattern:
    """The paper's characterisation samples: one crease through the middle of a square."""
    kind = "single-fold"
    line = _choice(kind, "orientation", orientation, _ORIENTATIONS)
    letter = _choice(kind, "fold", fold, _FOLDS)
    side = _length(kind, "size", size)
    c = side / 2
    start, end = {
        "horizontal": ((0.0, c), (side, c)),
        "vertical": ((c, 0.0), (c, side)),
        "slash": ((0.0, 0.0), (side, side)),
        "backslash": ((0.0, side), (side, 0.0)),
    }[line]
    name = f"{line}-{'mountain' if letter == 'M' else 'valley'}"
    segs = _square(kind, side) + [(start, end, letter, f"generated: {kind} {name}")]
    return _pattern(name, segs)


__all__ = [
    "KINDS", "KindParameter", "generate", "kaleidocycle", "kresling", "kresling_geometry",
    "miura_ori", "parameters", "preliminary_base", "single_fold", "square_twist",
    "waterbomb_base", "yoshimura",
]
