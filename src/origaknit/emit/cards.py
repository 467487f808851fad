"""Selection outputs: the electronic selection image, and cards as text and as SVG at 1:1
for printing (with the reader that turns a card SVG back into its grid, for tests and tools)."""

from __future__ import annotations

import io
from typing import TYPE_CHECKING

import numpy as np

from ..errors import UsageError
from ..machine.plan import Plan
from ..machine.profile import Card, load_card
from ..machine.selection import Layout, card_layout, selection_image
from ..options import no_card_reader

if TYPE_CHECKING:
    from ..knit.chart import Chart
    from .job import RenderJob


def render_needles_png(plan: Plan, *, invert: bool = False, mirror: bool = False) -> bytes:
    """1-bit PNG, 1 px per needle in work, one row per main-carriage pass; black = selected."""
    from PIL import Image, PngImagePlugin

    layout = selection_image(plan, invert=invert, mirror=mirror)
    # mode "1": 0 = black, 255 = white
    pixels = np.where(layout.grid, 0, 255).astype(np.uint8)
    image = Image.fromarray(pixels, mode="L").convert("1")
    info = PngImagePlugin.PngInfo()
    info.add_text("origaknit-rows", ",".join(str(r) for r in layout.rows))
    info.add_text("origaknit-selection",
                  f"black=selected; selected={plan.machine.selected_means}; "
                  f"first_pass={plan.machine.first_pass}; knit_side={plan.machine.knit_side}; "
                  f"invert={invert}; mirror={mirror}")
    buffer = io.BytesIO()
    image.save(buffer, format="PNG", pnginfo=info)
    return buffer.getvalue()


def render_card(plan: Plan, kind: str, *, text: bool) -> bytes:
    machine = plan.machine
    if kind == "punchcard" and not machine.punchcard_reader:
        raise UsageError(no_card_reader(machine.name))
    key = (machine.punchcard or "punchcard24") if kind == "punchcard" else (machine.mylar or "ec1")
    card = load_card(key)
    layout = card_layout(plan, card)
    out = card_text(plan, card, layout) if text else card_svg(plan, card, layout)
    return out.encode("utf-8")


def card_text(plan: Plan, card: Card, layout: Layout) -> str:
    """The card as text: one line per card row, first row at the top, ``O`` marked."""
    k = card.overlap_rows
    mark = "O"
    lines = [
        f"{card.name} for {plan.chart.source}: {card.stitches} columns, "
        f"{len(layout.rows)} rows ({k} overlap rows at each end)",
        f"{mark} = {'punched hole' if card.kind == 'punchcard' else 'marked square'}, "
        f"which {'knits' if card.hole_means == 'knit' else 'selects the needle to tuck'} with "
        f"the Cam Lever on tuck; . = blank",
        f"repeat: {layout.period} stitch{'es' if layout.period != 1 else ''}"
        + (" (the card is punched mirrored: columns run right to left)" if card.mirror else ""),
        f"the reader reads {card.read_offset_rows} rows below the visible row: set the card so "
        "row 1 is read for the first pass" if card.read_offset_rows else
        "set the card so row 1 is read for the first pass",
    ]
    lines += [f"  {note}" for note in layout.notes]
    if not card.verified:
        lines.append("[unverified: card dimensions and reading from the profile; test a short "
                     "card first]")
    lines.append("")
    ruler = "".join(str((c + 1) % 10) for c in range(card.stitches))
    lines.append(f"      {ruler}")
    for index, (row, cells) in enumerate(zip(layout.rows, layout.grid, strict=True)):
        overlap = index < k or index >= len(layout.rows) - k
        label = f"{row:>4}" + ("*" if overlap else " ")
        lines.append(f"{label} {''.join(mark if v else '.' for v in cells)}")
    lines.append("")
    lines.append("* overlap row (the card's ends overlap here when it is joined into a loop)")
    return "\n".join(lines) + "\n"


def card_svg(plan: Plan, card: Card, layout: Layout) -> str:
    """The card at 1:1 for printing and punching (width and height in mm)."""
    rows = len(layout.rows)
    px, py = card.column_pitch_mm, card.row_pitch_mm
    width = 2 * card.side_margin_mm + card.stitches * px
    height = 2 * card.end_margin_mm + rows * py
    r = card.hole_diameter_mm / 2
    offset = f", read {card.read_offset_rows} rows below view" if card.read_offset_rows else ""
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_f(width)}mm" height="{_f(height)}mm" '
        f'viewBox="0 0 {_f(width)} {_f(height)}">',
        f"  <title>{_esc(card.name)}: {_esc(plan.chart.source)}</title>",
        f'  <rect x="0" y="0" width="{_f(width)}" height="{_f(height)}" fill="none" '
        'stroke="#000000" stroke-width="0.2"/>',
        f'  <text x="{_f(card.side_margin_mm)}" y="{_f(card.end_margin_mm * 0.6)}" '
        f'font-size="3" font-family="sans-serif">{_esc(plan.chart.source)}: row 1 first'
        f"{offset}</text>",
        '  <g id="holes" fill="#000000">',
    ]
    k = card.overlap_rows
    for i in range(rows):
        cy = card.end_margin_mm + (i + 0.5) * py
        for j in np.flatnonzero(layout.grid[i]).tolist():
            cx = card.side_margin_mm + (j + 0.5) * px
            if card.kind == "punchcard":
                out.append(f'    <circle cx="{_f(cx)}" cy="{_f(cy)}" r="{_f(r)}"/>')
            else:
                out.append(f'    <rect x="{_f(cx - r)}" y="{_f(cy - r)}" width="{_f(2 * r)}" '
                           f'height="{_f(2 * r)}"/>')
    out.append("  </g>")
    out.append('  <g id="row-numbers" font-size="2.5" font-family="sans-serif">')
    for i, row in enumerate(layout.rows):
        cy = card.end_margin_mm + (i + 0.5) * py + 0.9
        mark = "*" if i < k or i >= rows - k else ""
        out.append(f'    <text x="1" y="{_f(cy)}">{row}{mark}</text>')
    out.append("  </g>")
    first = k  # the grid row of row 1
    cy = card.end_margin_mm + first * py
    out.append(f'  <line id="row-1" x1="0" y1="{_f(cy)}" x2="{_f(width)}" y2="{_f(cy)}" '
               'stroke="#ff0000" stroke-width="0.3"/>')
    out += _notes_svg(card, layout, rows)
    if card.read_offset_rows and first + card.read_offset_rows < rows:
        cy = card.end_margin_mm + (first + card.read_offset_rows) * py
        out.append(f'  <line id="window" x1="0" y1="{_f(cy)}" x2="{_f(width)}" '
                   f'y2="{_f(cy)}" stroke="#0000ff" stroke-width="0.3" '
                   'stroke-dasharray="1,1"/>')
        out.append(f'  <text x="{_f(width - card.side_margin_mm + 1)}" y="{_f(cy - 0.5)}" '
                   'font-size="2" font-family="sans-serif">window</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _notes_svg(card: Card, layout: Layout, rows: int) -> list[str]:
    """The layout's notes (the pattern width to set, where column 1 is ...) printed in the
    margin below the last row, as the instructions tell the knitter to read them there."""
    if not layout.notes:
        return []
    top = card.end_margin_mm + rows * card.row_pitch_mm
    pitch = min(3.0, (card.end_margin_mm - 1.0) / len(layout.notes))
    size = min(2.5, pitch * 0.85)
    out = [f'  <g id="notes" font-size="{_f(size)}" font-family="sans-serif">']
    for i, note in enumerate(layout.notes):
        y = top + (i + 1) * pitch - 0.3
        out.append(f'    <text x="{_f(card.side_margin_mm)}" y="{_f(y)}">{_esc(note)}</text>')
    out.append("  </g>")
    return out


def read_card_svg(text: str, card: Card) -> np.ndarray:
    """Marked cells back from a card SVG: the inverse of :func:`card_svg` (for tests/tools)."""
    import re

    holes = re.findall(r'<(?:circle cx="([\d.]+)" cy="([\d.]+)" r="[\d.]+"|rect x="([\d.]+)" '
                       r'y="([\d.]+)" width="[\d.]+" height="[\d.]+")/>', text)
    rows = len(re.findall(r"<text x=\"1\"", text))
    grid = np.zeros((rows, card.stitches), dtype=bool)
    r = card.hole_diameter_mm / 2
    for cx, cy, rx, ry in holes:
        x = float(cx) if cx else float(rx) + r
        y = float(cy) if cy else float(ry) + r
        j = int((x - card.side_margin_mm) // card.column_pitch_mm)
        i = int((y - card.end_margin_mm) // card.row_pitch_mm)
        grid[i, j] = True
    return grid


def _f(value: float) -> str:
    return f"{value:.3f}".rstrip("0").rstrip(".")


def _esc(text: str) -> str:
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def needles_file(chart: Chart, job: RenderJob) -> bytes:
    """``-f needles``: the selection image, inverted or mirrored as the options say."""
    return render_needles_png(job.plan(chart), invert=job.options.selection_invert,
                              mirror=job.options.selection_mirror)


def punchcard_file(chart: Chart, job: RenderJob) -> bytes:
    """``-f punchcard``: the card to punch."""
    return render_card(job.plan(chart), "punchcard", text=False)


def punchcard_text(chart: Chart, job: RenderJob) -> bytes:
    """The punchcard's companion: the same card as text."""
    return render_card(job.plan(chart), "punchcard", text=True)


def ec1_file(chart: Chart, job: RenderJob) -> bytes:
    """``-f ec1``: the EC1 mylar sheet."""
    return render_card(job.plan(chart), "ec1", text=False)
