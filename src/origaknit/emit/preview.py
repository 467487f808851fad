"""The crease pattern beside its chart: the translation at a glance.

The crease pattern is drawn at its true proportions (one scale for x and y, with a mm scale
bar), as tall as the chart's cells, so a square sheet looks square; the chart beside it has
square cells, or cells at gauge proportions (``--png-proportions gauge``), which shows the
piece as it will come off the machine.
"""

from __future__ import annotations

import io
import math
from typing import TYPE_CHECKING

from PIL import Image, ImageDraw

from ..knit.chart import Chart
from .png import INK, PAPER, font, render_image

if TYPE_CHECKING:
    from ..options import CompileOptions
    from .job import RenderJob

STYLE = {  # assignment -> (colour, dashed, width factor)
    "M": ((220, 30, 30), False, 1.0),
    "V": ((30, 60, 220), True, 1.0),
    "B": ((0, 0, 0), False, 1.4),
    "J": ((0, 170, 190), False, 1.4),
    "C": ((0, 150, 0), False, 1.4),
    "F": ((150, 150, 150), True, 0.6),
    "U": ((200, 0, 200), True, 0.6),
}
#: Key order, and the words for each line style.
_KEY = (("M", "mountain"), ("V", "valley"), ("F", "flat"), ("U", "unassigned"),
        ("B", "border"), ("C", "cut"), ("J", "join (seam)"))
#: Scale-bar lengths to choose from (mm).
_BARS = (1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000)


def render_preview(chart: Chart, options: CompileOptions | None = None) -> bytes:
    chart_png, layout = render_image(chart, options=options)
    x0, y0, cw, w, h = layout[:5]
    ch = layout[5] if len(layout) > 5 else cw
    width_mm, height_mm = chart.sheet_mm
    body_h = ch * h
    scale = body_h / height_mm if height_mm else 1.0  # px per mm, the same across and up
    pad = 24
    drawing_w = max(1, round(width_mm * scale)) if width_mm else cw * w
    key = legend(chart)
    small = font(11)
    key_w = sum(28 + int(small.getlength(words)) + 14 for _, words in key)
    panel_w = max(drawing_w + 2 * pad, key_w + 2 * pad, 300)
    bar_top = y0 + body_h + 12
    height = max(chart_png.height, bar_top + 40)
    canvas = Image.new("RGB", (panel_w + chart_png.width, height), PAPER)
    canvas.paste(chart_png, (panel_w, 0))
    draw = ImageDraw.Draw(canvas)
    draw.text((pad, 12), "crease pattern at true proportions (mm)", fill=INK, font=font(14))
    line = max(2, min(cw, ch) // 5)
    kx, ky = pad, 36
    for letter, words in key:  # every kind of line drawn, flat creases too
        colour, dashed, factor = STYLE[letter]
        width = max(1, round(line * factor))
        if dashed:
            _dashed(draw, (kx, ky + 6), (kx + 22, ky + 6), colour, width, dash=5)
        else:
            draw.line([(kx, ky + 6), (kx + 22, ky + 6)], fill=colour, width=width)
        draw.text((kx + 28, ky + 6), words, fill=INK, font=small, anchor="lm")
        kx += 28 + int(small.getlength(words)) + 14
    left = pad + (panel_w - 2 * pad - drawing_w) / 2

    def point(x: float, y: float) -> tuple[float, float]:
        return left + x * scale, y0 + body_h - y * scale  # y up in the pattern, down here

    order = {"F": 0, "U": 1, "B": 2, "C": 2, "J": 3, "V": 4, "M": 5}
    for x1, y1, x2, y2, letter in sorted(chart.crease_lines, key=lambda k: order.get(k[4], 0)):
        colour, dashed, factor = STYLE.get(letter, STYLE["U"])
        a, b = point(x1, y1), point(x2, y2)
        width = max(1, round(line * factor))
        if dashed:
            _dashed(draw, a, b, colour, width, dash=max(6, 2 * min(cw, ch)))
        else:
            draw.line([a, b], fill=colour, width=width)
    stitch_mm = width_mm / w if w else 1.0
    row_mm = height_mm / h if h else 1.0
    for join in chart.joins:  # mark joins with rings so a seam reads even over an outline
        (s1, r1), (s2, r2) = join.start, join.end
        a = point(s1 * stitch_mm, r1 * row_mm)
        b = point(s2 * stitch_mm, r2 * row_mm)
        mid = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        draw.ellipse([mid[0] - 4, mid[1] - 4, mid[0] + 4, mid[1] + 4], outline=STYLE["J"][0],
                     width=2)
    _scale_bar(draw, left, bar_top, scale, drawing_w, small)
    buffer = io.BytesIO()
    canvas.save(buffer, format="PNG")
    return buffer.getvalue()


def legend(chart: Chart) -> list[tuple[str, str]]:
    """(assignment, words) for every kind of line the preview draws, flat creases too."""
    letters = {line[4] for line in chart.crease_lines}
    return [(letter, words) for letter, words in _KEY if letter in letters]


def _scale_bar(draw: ImageDraw.ImageDraw, left: float, top: float, scale: float,
               room: float, label_font: object) -> None:
    """A bar of a round number of mm, at most half the drawing's width, ticked at its ends
    and middle."""
    fitting = [mm for mm in _BARS if mm * scale <= max(room / 2, _BARS[0] * scale)]
    mm = fitting[-1] if fitting else _BARS[0]
    length = mm * scale
    draw.line([(left, top + 8), (left + length, top + 8)], fill=INK, width=2)
    for t in (0.0, 0.5, 1.0):
        x = left + t * length
        draw.line([(x, top + 2), (x, top + 14)], fill=INK, width=2 if t != 0.5 else 1)
    draw.text((left, top + 18), "0", fill=INK, font=label_font, anchor="mt")  # type: ignore[arg-type]
    draw.text((left + length, top + 18), f"{mm:g} mm", fill=INK, font=label_font,  # type: ignore[arg-type]
              anchor="mt")


def _dashed(draw: ImageDraw.ImageDraw, a: tuple[float, float], b: tuple[float, float],
            colour: tuple[int, int, int], width: int, dash: float) -> None:
    length = math.hypot(b[0] - a[0], b[1] - a[1])
    if length == 0:
        return
    steps = max(1, int(length // dash))
    for k in range(0, steps, 2):
        t0, t1 = k / steps, min(1.0, (k + 1) / steps)
        draw.line([(a[0] + (b[0] - a[0]) * t0, a[1] + (b[1] - a[1]) * t0),
                   (a[0] + (b[0] - a[0]) * t1, a[1] + (b[1] - a[1]) * t1)],
                  fill=colour, width=width)


def preview_file(chart: Chart, job: RenderJob) -> bytes:
    """``-f preview``."""
    return render_preview(chart, job.options)
