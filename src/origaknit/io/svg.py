"""SVG reader: straight strokes -> creases, assignment from colour or ``data-assignment``.

SVG has y growing downward; the pattern model has y up, so the reader flips y and moves the
drawing's lower-left corner to the origin. Lengths become millimetres through the root's
width/height and viewBox (CSS units: 96 px per inch).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from xml.etree.ElementTree import Element, ParseError

import numpy as np

from ..errors import PatternError
from ..model import ASSIGNMENTS, Crease, CreasePattern
from .colors import Convention, format_color, load_convention, parse_color

MM_PER_UNIT = {
    "mm": 1.0,
    "cm": 10.0,
    "q": 0.25,
    "in": 25.4,
    "pt": 25.4 / 72,
    "pc": 25.4 / 6,
    "px": 25.4 / 96,
    "": 25.4 / 96,
}
_LENGTH = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-zA-Z%]*)\s*$")
_NUMBERS = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_TRANSFORM = re.compile(r"([a-zA-Z]+)\s*\(([^)]*)\)")

#: Elements whose content is never drawn directly.
_SKIP = {
    "defs", "symbol", "clipPath", "mask", "marker", "pattern", "text", "image", "metadata",
    "title", "desc", "style", "script", "linearGradient", "radialGradient", "filter",
    "foreignObject", "namedview",
}
_SHAPES = {"line", "polyline", "polygon", "rect", "path"}
#: Inherited CSS properties the reader cares about.
_INHERITED = ("stroke", "stroke-opacity", "visibility", "data-assignment", "color")
#: Curves are flattened until no chord strays more than this from the curve (mm).
CURVE_TOLERANCE_MM = 0.1

Affine = np.ndarray  # 3x3


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _attr(elem: Element, name: str) -> str | None:
    """An attribute by local name, whatever namespace prefix the tool gave it."""
    attrib = elem.attrib
    if name in attrib:
        return attrib[name]
    for key, value in attrib.items():
        if key[0] == "{" and key.rsplit("}", 1)[-1] == name:
            return value
    return None


def parse_length_mm(text: str | None) -> float | None:
    """A length like ``210mm`` in mm; ``None`` when absent or a percentage."""
    if text is None:
        return None
    match = _LENGTH.match(text)
    if not match:
        raise PatternError(f"cannot read length {text!r}")
    value, unit = float(match.group(1)), match.group(2).lower()
    if unit == "%":
        return None
    if unit not in MM_PER_UNIT:
        raise PatternError(f"unknown length unit {unit!r} in {text!r}")
    return value * MM_PER_UNIT[unit]


def _numbers(text: str | None) -> list[float]:
    return [float(n) for n in _NUMBERS.findall(text or "")]


def parse_transform(text: str | None) -> Affine:
    """Parse an SVG ``transform`` attribute into a 3x3 affine matrix."""
    matrix = np.eye(3)
    if not text:
        return matrix
    for name, args_text in _TRANSFORM.findall(text):
        args = _numbers(args_text)
        step = np.eye(3)
        try:
            if name == "matrix":
                a, b, c, d, e, f = args
                step = np.array([[a, c, e], [b, d, f], [0, 0, 1]])
            elif name == "translate":
                tx, ty = (args + [0.0])[:2]
                step[0, 2], step[1, 2] = tx, ty
            elif name == "scale":
                sx = args[0]
                sy = args[1] if len(args) > 1 else sx
                step[0, 0], step[1, 1] = sx, sy
            elif name == "rotate":
                angle = math.radians(args[0])
                cos, sin = math.cos(angle), math.sin(angle)
                rot = np.array([[cos, -sin, 0], [sin, cos, 0], [0, 0, 1]])
                if len(args) >= 3:
                    cx, cy = args[1], args[2]
                    step = _translate(cx, cy) @ rot @ _translate(-cx, -cy)
                else:
                    step = rot
            elif name == "skewX":
                step[0, 1] = math.tan(math.radians(args[0]))
            elif name == "skewY":
                step[1, 0] = math.tan(math.radians(args[0]))
            else:
                raise PatternError(f"unknown transform {name!r} in {text!r}")
        except (ValueError, IndexError):
            raise PatternError(f"malformed transform {text!r}") from None
        matrix = matrix @ step
    return matrix


def _translate(tx: float, ty: float) -> Affine:
    m = np.eye(3)
    m[0, 2], m[1, 2] = tx, ty
    return m


def _parse_style_attr(text: str | None) -> dict[str, str]:
    out: dict[str, str] = {}
    for decl in (text or "").split(";"):
        if ":" in decl:
            key, value = decl.split(":", 1)
            out[key.strip().lower()] = value.strip().replace("!important", "").strip()
    return out


@dataclass(frozen=True)
class _Rule:
    tag: str | None
    ident: str | None
    classes: frozenset[str]
    decls: dict[str, str]
    specificity: tuple[int, int, int]
    order: int

    def matches(self, elem: Element) -> bool:
        if self.tag and _local(elem.tag) != self.tag:
            return False
        if self.ident and elem.get("id") != self.ident:
            return False
        if self.classes and not self.classes <= set((elem.get("class") or "").split()):
            return False
        return True


_SIMPLE_SELECTOR = re.compile(r"^([a-zA-Z][\w-]*|\*)?((?:[.#][\w-]+)*)$")


def parse_stylesheet(text: str, ignored: list[str] | None = None) -> list[_Rule]:
    """Simple ``<style>`` rules: tag, ``.class``, ``#id`` and their compounds.

    Other selectors (descendant, child, attribute, pseudo-class) are listed in ``ignored``.
    """
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    text = text.replace("<![CDATA[", "").replace("]]>", "")
    rules: list[_Rule] = []
    for order, match in enumerate(re.finditer(r"([^{}]+)\{([^}]*)\}", text)):
        decls = _parse_style_attr(match.group(2))
        for selector in match.group(1).split(","):
            sel = selector.strip()
            found = _SIMPLE_SELECTOR.match(sel)
            if not sel or sel.startswith("@"):
                continue
            if not found:
                if ignored is not None:
                    ignored.append(sel)
                continue
            tag = found.group(1) if found.group(1) not in (None, "*") else None
            parts = re.findall(r"([.#])([\w-]+)", found.group(2))
            ids = [p for kind, p in parts if kind == "#"]
            classes = frozenset(p for kind, p in parts if kind == ".")
            spec = (len(ids), len(classes), 1 if tag else 0)
            rules.append(_Rule(tag, ids[0] if ids else None, classes, decls, spec, order))
    rules.sort(key=lambda r: (r.specificity, r.order))
    return rules


@dataclass
class _Context:
    convention: Convention
    rules: list[_Rule]
    ids: dict[str, Element]
    creases: list[Crease]
    unknown: dict[str, list[str]]
    warnings: list[str]
    counters: dict[str, int]
    use_depth: int = 0
    root: Element | None = None


def _element_style(elem: Element, rules: list[_Rule]) -> dict[str, str]:
    """Presentation attributes < stylesheet rules < ``style=""``, as CSS cascades them."""
    style: dict[str, str] = {}
    for key in ("stroke", "stroke-opacity", "visibility", "display", "color"):
        value = _attr(elem, key)
        if value is not None:
            style[key] = value.strip()
    for rule in rules:
        if rule.matches(elem):
            style.update(rule.decls)
    style.update(_parse_style_attr(elem.get("style")))
    for key in [k for k, v in style.items() if v.lower() == "inherit"]:
        del style[key]  # the parent's value shows through
    assignment = _attr(elem, "data-assignment")
    if assignment is not None:
        style["data-assignment"] = assignment.strip()
    return style


def _name(elem: Element, ctx: _Context) -> str:
    tag = _local(elem.tag)
    ctx.counters[tag] = ctx.counters.get(tag, 0) + 1
    ident = elem.get("id")
    return f"{tag}#{ident}" if ident else f"{tag} {ctx.counters[tag]}"


def _polylines(elem: Element, tag: str, name: str, ctx: _Context) -> Iterator[list[complex]]:
    """Each drawn stroke as a list of points (user units, before transform)."""
    try:
        if tag == "line":
            x1, y1, x2, y2 = (float(_attr(elem, k) or 0) for k in ("x1", "y1", "x2", "y2"))
            yield [complex(x1, y1), complex(x2, y2)]
        elif tag in ("polyline", "polygon"):
            nums = _numbers(elem.get("points"))
            pts = [complex(nums[i], nums[i + 1]) for i in range(0, len(nums) - 1, 2)]
            if tag == "polygon" and len(pts) > 2:
                pts.append(pts[0])
            yield pts
        elif tag == "rect":
            x, y = float(elem.get("x") or 0), float(elem.get("y") or 0)
            w, h = float(elem.get("width") or 0), float(elem.get("height") or 0)
            if w > 0 and h > 0:
                yield [complex(x, y), complex(x + w, y), complex(x + w, y + h),
                       complex(x, y + h), complex(x, y)]
        elif tag == "path":
            yield from _path_polylines(elem.get("d") or "", name, ctx)
    except ValueError:
        raise PatternError(f"{name}: malformed geometry attributes") from None


def _path_polylines(d: str, name: str, ctx: _Context) -> Iterator[list[complex]]:
    from svgpathtools import Line, parse_path

    try:
        path = parse_path(d)
    except Exception:  # svgpathtools raises bare errors on bad path data
        raise PatternError(f"{name}: cannot parse path data {d[:40]!r}") from None
    current: list[complex] = []
    curved = 0
    for segment in path:
        start = segment.start
        if current and abs(current[-1] - start) > 1e-9:
            yield current
            current = []
        if not current:
            current.append(start)
        if isinstance(segment, Line):
            current.append(segment.end)
            continue
        curved += 1
        length = segment.length(error=1e-4)
        pieces = max(2, min(256, int(math.ceil(math.sqrt(length / CURVE_TOLERANCE_MM)))))
        for k in range(1, pieces + 1):
            current.append(segment.point(k / pieces))
    if current:
        yield current
    if curved:
        ctx.warnings.append(
            f"{name}: {curved} curved segment(s) flattened into straight pieces; curved creases "
            "cannot be knitted as straight stitch lines"
        )


def _walk(elem: Element, matrix: Affine, inherited: dict[str, str], ctx: _Context) -> None:
    tag = _local(elem.tag)
    if tag in _SKIP:
        return
    style = dict(inherited)
    style.pop("display", None)
    style.update(_element_style(elem, ctx.rules))
    if style.get("display", "").lower() == "none":
        return
    matrix = matrix @ parse_transform(elem.get("transform"))
    if tag == "use":
        _walk_use(elem, matrix, style, ctx)
        return
    if tag in _SHAPES:
        _shape(elem, tag, matrix, style, ctx)
        return
    if tag in ("circle", "ellipse"):
        if style.get("stroke") not in (None, "none"):
            ctx.warnings.append(f"{_name(elem, ctx)}: a {tag} is not a straight crease; ignored")
        return
    if tag == "svg" and elem is not ctx.root:
        matrix = matrix @ _viewport(elem)
    child_style = {k: v for k, v in style.items() if k in _INHERITED}
    for child in elem:
        _walk(child, matrix, child_style, ctx)


def _walk_use(elem: Element, matrix: Affine, style: dict[str, str], ctx: _Context) -> None:
    href = _attr(elem, "href") or ""
    target = ctx.ids.get(href[1:]) if href.startswith("#") else None
    if target is None or ctx.use_depth > 20:
        return
    x, y = float(elem.get("x") or 0), float(elem.get("y") or 0)
    ctx.use_depth += 1
    inherited = {k: v for k, v in style.items() if k in _INHERITED}
    if _local(target.tag) == "symbol":
        for child in target:
            _walk(child, matrix @ _translate(x, y), inherited, ctx)
    else:
        _walk(target, matrix @ _translate(x, y), inherited, ctx)
    ctx.use_depth -= 1


def _shape(elem: Element, tag: str, matrix: Affine, style: dict[str, str], ctx: _Context) -> None:
    name = _name(elem, ctx)
    if style.get("visibility", "").lower() in ("hidden", "collapse"):
        return
    assignment = style.get("data-assignment")
    if assignment is not None:
        assignment = assignment.upper()
        if assignment not in ASSIGNMENTS:
            raise PatternError(
                f"{name}: data-assignment {assignment!r} is not one of {' '.join(ASSIGNMENTS)}"
            )
    stroke_text = style.get("stroke")
    if stroke_text is not None and stroke_text.lower() == "currentcolor":
        stroke_text = style.get("color", "black")
    if assignment is None:
        if stroke_text is None:
            return  # SVG's default stroke is none: not a drawn line
        try:
            rgb = parse_color(stroke_text)
        except ValueError:
            ctx.unknown.setdefault(stroke_text, []).append(name)
            return
        if rgb is None:
            return
        assignment = ctx.convention.assign(rgb)
        if assignment is None:
            ctx.unknown.setdefault(format_color(rgb), []).append(name)
            return
    fold_angle = None
    opacity = style.get("stroke-opacity")
    if opacity is not None and assignment in ("M", "V"):
        try:
            value = min(1.0, max(0.0, float(opacity)))
            fold_angle = 180.0 * value * (-1.0 if assignment == "M" else 1.0)
        except ValueError:
            pass
    strokes = list(_polylines(elem, tag, name, ctx))
    segment_count = sum(max(0, len(p) - 1) for p in strokes)
    index = 0
    for points in strokes:
        pts = np.array([[p.real, p.imag, 1.0] for p in points]).T
        xy = (matrix @ pts)[:2].T
        for k in range(len(xy) - 1):
            index += 1
            source = name if segment_count == 1 else f"{name} segment {index}"
            (x1, y1), (x2, y2) = xy[k], xy[k + 1]
            if not all(math.isfinite(v) for v in (x1, y1, x2, y2)):
                raise PatternError(f"{source}: coordinates are not finite numbers")
            if x1 == x2 and y1 == y2:
                continue
            ctx.creases.append(Crease(x1, y1, x2, y2, assignment, source, fold_angle))


def _viewport(elem: Element) -> Affine:
    """A nested <svg>: its x, y, width, height and viewBox, in its parent's user units."""
    def number(name: str, default: float) -> float:
        text = elem.get(name)
        if text is None or text.strip().endswith("%"):
            return default
        try:
            return float(_NUMBERS.findall(text)[0])
        except (IndexError, ValueError):
            raise PatternError(f"nested <svg>: cannot read {name}={text!r}") from None

    x, y = number("x", 0.0), number("y", 0.0)
    matrix = _translate(x, y)
    viewbox = _numbers(elem.get("viewBox"))
    if len(viewbox) == 4 and viewbox[2] > 0 and viewbox[3] > 0:
        vx, vy, vw, vh = viewbox
        sx, sy = number("width", vw) / vw, number("height", vh) / vh
        if "none" not in (elem.get("preserveAspectRatio") or ""):
            sx = sy = min(sx, sy)
        matrix = matrix @ np.diag([sx, sy, 1.0]) @ _translate(-vx, -vy)
    return matrix


def _root_matrix(root: Element, warnings: list[str]) -> Affine:
    """User units -> mm, from width/height and viewBox (preserveAspectRatio honoured)."""
    width = parse_length_mm(root.get("width"))
    height = parse_length_mm(root.get("height"))
    for label, value in (("width", width), ("height", height)):
        if value is not None and value <= 0:
            raise PatternError(f"the SVG's {label} is {root.get(label)!r}: it must be above zero")
    viewbox = _numbers(root.get("viewBox"))
    px = MM_PER_UNIT["px"]
    if width is None and height is None:
        warnings.append("the SVG gives no physical width or height (or only percentages): "
                        "read at 96 px per inch; size it with --width-mm if that is wrong")
    if len(viewbox) != 4 or viewbox[2] <= 0 or viewbox[3] <= 0:
        return np.diag([px, px, 1.0])
    vx, vy, vw, vh = viewbox
    if width is None and height is None:
        sx = sy = px
    else:
        sx = width / vw if width is not None else height / vh  # type: ignore[operator]
        sy = height / vh if height is not None else sx
        if "none" not in (root.get("preserveAspectRatio") or ""):
            sx = sy = min(sx, sy)
    return np.diag([sx, sy, 1.0]) @ _translate(-vx, -vy)


def parse_svg(data: bytes, *, name: str = "pattern.svg",
              convention: str = "origaknit") -> CreasePattern:
    """Parse SVG bytes into a crease pattern (mm, y up, lower-left at the origin)."""
    import defusedxml.ElementTree as SafeET
    from defusedxml import DefusedXmlException

    try:
        root = SafeET.fromstring(data)
    except DefusedXmlException:
        raise PatternError("XML entities and external references are refused") from None
    except ParseError as exc:
        raise PatternError(f"malformed SVG: {exc}") from None
    if _local(root.tag) != "svg":
        raise PatternError(f"not an SVG file (root element is <{_local(root.tag)}>)")
    style_text = "\n".join(
        "".join(el.itertext()) for el in root.iter() if _local(el.tag) == "style"
    )
    ids = {el.get("id"): el for el in root.iter() if el.get("id")}
    ignored: list[str] = []
    ctx = _Context(load_convention(convention), parse_stylesheet(style_text, ignored), ids,
                   [], {}, [], {}, root=root)
    if ignored:
        ctx.warnings.append("style rules with selectors origaknit does not read were ignored: "
                            + ", ".join(dict.fromkeys(ignored)))
    matrix = _root_matrix(root, ctx.warnings)
    _walk(root, matrix, {}, ctx)
    if ctx.unknown:
        listed = "; ".join(
            f"{color} ({', '.join(names[:3])}{' ...' if len(names) > 3 else ''})"
            for color, names in ctx.unknown.items()
        )
        raise PatternError(
            f"unknown stroke colour(s) {listed}; convention {ctx.convention.name} knows "
            f"{ctx.convention.describe()} (or set data-assignment=\"M\" etc. on the element)"
        )
    if not ctx.creases:
        raise PatternError("no creases found (no stroked line, polyline, polygon, rect or path)")
    return _to_y_up(ctx.creases, name, tuple(ctx.warnings))


def _to_y_up(creases: list[Crease], name: str, warnings: tuple[str, ...]) -> CreasePattern:
    """Flip y (SVG grows down) and move the lower-left corner of the drawing to the origin."""
    xy = np.array([(c.x1, c.y1, c.x2, c.y2) for c in creases])
    xmin = float(xy[:, [0, 2]].min())
    ymax = float(xy[:, [1, 3]].max())
    out = tuple(
        Crease(c.x1 - xmin, ymax - c.y1, c.x2 - xmin, ymax - c.y2, c.assignment, c.source,
               c.fold_angle)
        for c in creases
    )
    return CreasePattern(out, name=name, physical=True, warnings=warnings)
