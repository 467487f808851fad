"""Needle selection: the image, the punchcard and the EC1 sheet read back as the chart's tucks."""

import io
import re

import numpy as np
import pytest
from click.testing import CliRunner
from PIL import Image

import origaknit
from origaknit.cli import main
from origaknit.emit.cards import read_card_svg, render_card, render_needles_png
from origaknit.gauge import Gauge
from origaknit.knit.chart import Chart
from origaknit.machine.plan import build_plan as _build_plan
from origaknit.machine.profile import load_card
from origaknit.machine.selection import SelectionError, horizontal_period

from conftest import GAUGE, PATTERNS


def build_plan(chart, *args, **options):
    """Plans by the paper's method (a ball per block, AG24 rows): these tests are about its
    mechanics; the other yarn methods have their own tests."""
    options.setdefault("yarns", "intarsia")
    return _build_plan(chart, *args, **options)

#: A profile with a punchcard reader (the SK840 has none)
CARD_MACHINE = "sk280"


def tuck_chart(width, period=None, offsets=(0,), rows=8, pattern=None):
    """Tuck units on rows 2-3 and 6-7 at needles where (stitch - offset) % period == 0."""
    s = np.full((rows, width), "k", dtype="<U1")
    u = np.full((rows, width), ".", dtype="<U1")
    for lower in range(1, rows - 1, 4):
        cols = (np.array(pattern) if pattern is not None else
                np.array([c for c in range(width) if any((c - o) % period == 0 for o in offsets)]))
        s[lower, cols] = s[lower + 1, cols] = "t"
        u[lower, cols], u[lower + 1, cols] = "1", "2"
    y = np.full((rows, width), "a", dtype="<U1")
    return Chart("tucks.svg", Gauge(3.0, 4.0), s, y, u)


def tucks_of(chart, plan=None):
    """The chart's tucks; with ``plan``, less the end needles it knits instead (they are
    selected in the needles image)."""
    tucks = (chart.stitches == "t") & (chart.units == "1")
    for r, c in (plan.edge_knits if plan is not None else ()):
        tucks[r, c] = False
    return tucks


def read_needles(data):
    image = Image.open(io.BytesIO(data))
    assert image.mode == "1"
    rows = [int(r) for r in image.text["origaknit-rows"].split(",")]
    black = np.asarray(image.convert("L")) == 0
    return black, rows


@pytest.mark.parametrize("invert, mirror", [(False, False), (True, False), (False, True)])
def test_needles_png_reads_back_as_the_tuck_rows(invert, mirror):
    chart = origaknit.compile(PATTERNS / "horizontal-valley.svg", GAUGE, fusible=False)
    plan = build_plan(chart)
    black, rows = read_needles(render_needles_png(plan, invert=invert, mirror=mirror))
    assert black.shape == (chart.height, chart.width) and black.shape[1] <= 200
    assert rows == list(range(chart.height, 0, -1))  # bottom row of the image = first pass
    selected = black[::-1]
    if mirror:
        selected = selected[:, ::-1]
    if invert:
        selected = ~selected
    # documented polarity: black = selected = knits with cam T; the tucking needles are white
    assert np.array_equal(~selected, tucks_of(chart, plan))


def test_needles_png_holds_only_main_carriage_rows():
    chart = origaknit.compile(PATTERNS / "preliminary-base.svg", GAUGE)
    plan = build_plan(chart)
    black, rows = read_needles(render_needles_png(plan))
    main_rows = [p.row for p in plan.passes if p.carriage == "main"]
    assert sorted(rows) == main_rows
    for image_row, row in zip(black, rows, strict=True):
        # columns as the knitter sees the bed: the image's left is chart stitch W
        assert np.array_equal(~image_row[::-1], tucks_of(chart, plan)[row - 1])
    doc = plan.to_dict()
    assert [p["selection_row"] for p in doc["passes"] if p["carriage"] == "intarsia"] == \
        [None] * (chart.height - len(main_rows))


def test_no_main_carriage_rows_means_no_selection():
    chart = origaknit.compile(PATTERNS / "vertical-mountain.svg", GAUGE)  # all intarsia
    with pytest.raises(SelectionError, match="nothing reads a selection"):
        render_needles_png(build_plan(chart))


def card_grid_from_text(text):
    return np.array([[ch == "O" for ch in m.group(1)]
                     for m in re.finditer(r"^ *\d+[* ] ([O.]+)$", text, re.M)])


@pytest.mark.parametrize("width, period", [(48, 1), (60, 2), (72, 3), (96, 4), (66, 6),
                                           (80, 8), (100, 12), (120, 24)])
def test_punchcard_reads_back_as_the_repeat(width, period):
    chart = tuck_chart(width, period)
    plan = build_plan(chart, CARD_MACHINE)
    card = load_card("punchcard24")
    assert horizontal_period(tucks_of(chart), width) == period
    for text in (render_card(plan, "punchcard", text=True).decode(),
                 render_card(plan, "punchcard", text=False).decode()):
        grid = card_grid_from_text(text) if "<svg" not in text else read_card_svg(text, card)
        k = card.overlap_rows
        body = grid[k: len(grid) - k]
        holes = body[:, ::-1] if card.mirror else body  # the card is punched mirrored
        tucks = ~holes  # a hole knits, a blank tucks
        expected = tucks_of(chart)[:, :24] if period != width else tucks_of(chart)
        assert np.array_equal(tucks[: chart.height], np.tile(expected[:, :period],
                                                             (1, 24 // period)))
        assert len(body) >= card.min_rows  # repeated to the card's minimum length
        assert np.array_equal(grid[:k], body[-k:]) and np.array_equal(grid[-k:], body[:k])


def test_ec1_sheet_reads_back_and_takes_any_period_up_to_60():
    chart = tuck_chart(100, 5)  # 5 does not divide 24, but the EC1 takes a width setting
    plan = build_plan(chart, CARD_MACHINE)
    card = load_card("ec1")
    grid = read_card_svg(render_card(plan, "ec1", text=False).decode(), card)
    marked = grid[:, ::-1] if card.mirror else grid
    tucks = ~marked if card.hole_means == "knit" else marked
    assert np.array_equal(tucks[: chart.height, :60], np.tile(tucks_of(chart)[:, :5], (1, 12)))
    with pytest.raises(SelectionError, match="repeats every 5 stitches.*dividing 24"):
        render_card(plan, "punchcard", text=False)


def test_periods_larger_than_the_card_and_no_period_are_refused():
    wide = tuck_chart(90, 30)
    with pytest.raises(SelectionError, match="repeats every 30 stitches.*--format needles"):
        render_card(build_plan(wide, CARD_MACHINE), "punchcard", text=True)
    rng = np.random.default_rng(1)
    random_cols = np.flatnonzero(rng.random(80) < 0.3)
    none = tuck_chart(80, pattern=random_cols)
    assert horizontal_period(tucks_of(none), 80) in (None, 80)
    with pytest.raises(SelectionError, match="does not repeat"):
        render_card(build_plan(none), "ec1", text=False)


def test_a_narrow_chart_fits_the_card_whole():
    chart = tuck_chart(20, pattern=[0, 3, 4, 11, 19])
    text = render_card(build_plan(chart, CARD_MACHINE), "punchcard", text=True).decode()
    grid = card_grid_from_text(text)
    card = load_card("punchcard24")
    body = grid[card.overlap_rows:]
    body = body[:, ::-1] if card.mirror else body
    assert np.array_equal(~body[: chart.height, :20], tucks_of(chart))


@pytest.mark.parametrize("kind, key", [("punchcard", "punchcard24"), ("ec1", "ec1")])
def test_cards_print_at_one_to_one(kind, key):
    chart = tuck_chart(48, 2)
    text = render_card(build_plan(chart, CARD_MACHINE), kind, text=False).decode()
    card = load_card(key)
    width = float(re.search(r'width="([\d.]+)mm"', text).group(1))
    height = float(re.search(r'height="([\d.]+)mm"', text).group(1))
    rows = len(read_card_svg(text, card))
    assert width == pytest.approx(2 * card.side_margin_mm + card.stitches * card.column_pitch_mm)
    assert height == pytest.approx(2 * card.end_margin_mm + rows * card.row_pitch_mm)
    assert re.search(r'viewBox="0 0 ([\d.]+) ([\d.]+)"', text).groups() == (
        f"{width:g}", f"{height:g}")


def test_cli_formats(tmp_path):
    result = CliRunner().invoke(main, [
        "compile", str(PATTERNS / "horizontal-valley.svg"), "-g", GAUGE, "--no-fusible",
        "-o", str(tmp_path), "-f", "needles,punchcard,ec1,instructions", "--machine", "sk280"])
    assert result.exit_code == 0, result.output
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["horizontal-valley.ec1.svg", "horizontal-valley.instructions.md",
                     "horizontal-valley.needles.png", "horizontal-valley.punchcard.svg",
                     "horizontal-valley.punchcard.txt"]
    text = (tmp_path / "horizontal-valley.instructions.md").read_text()
    assert "insert it with row 1 at the reading position and lock it" in text
    # a format the pattern cannot make is left out with an error (issue 13, item 3: exit
    # status 1); the others are written
    skipped = CliRunner().invoke(main, [
        "compile", str(PATTERNS / "vertical-mountain.svg"), "-g", GAUGE, "-o",
        str(tmp_path / "x"), "-f", "json,punchcard", "-q", "--machine", "sk280",
        "--yarns", "intarsia"])
    assert skipped.exit_code == 1
    assert "punchcard not written: no row is knitted with the main carriage" in \
        skipped.output
    assert [p.name for p in (tmp_path / "x").iterdir()] == ["vertical-mountain.chart.json"]
