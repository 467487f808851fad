"""Emitters: JSON round trip, text layout, PNG cells read back, atomic writes."""

import io
import json

import numpy as np
import pytest
from PIL import Image

import origaknit
from origaknit.emit import parse_formats, write_outputs
from origaknit.emit.png import COLOURS, render_png
from origaknit.emit.text import render_text
from origaknit.errors import OrigaknitError, UsageError
from origaknit.knit.chart import Chart, read_chart

from conftest import GAUGE, PATTERNS


@pytest.fixture(scope="module")
def base():
    return origaknit.compile(PATTERNS / "preliminary-base.svg", GAUGE)


def test_json_document_shape(base):
    doc = json.loads(base.to_json())
    assert list(doc)[:5] == ["format", "version", "source", "gauge", "size"]
    assert doc["format"] == "origaknit.chart" and doc["version"] == 1
    assert doc["gauge"] == {"stitches_per_cm": 3.2, "rows_per_cm": 4.1}
    assert doc["size"] == {"stitches": 48, "rows": 62}
    assert len(doc["stitches"]) == 62 and all(len(r) == 48 for r in doc["stitches"])
    assert set("".join(doc["stitches"])) <= set("kptlr.")
    assert set("".join(doc["yarns"])) <= set("af.")
    assert set("".join(doc["units"])) <= set("12.")
    assert set(doc["legend"]) == {"stitches", "yarns", "units"}


def test_json_round_trip(base, tmp_path):
    path = write_outputs(base, tmp_path, "base", ["json"])[0]
    back = read_chart(path)
    for layer in ("stitches", "yarns", "units"):
        assert np.array_equal(getattr(back, layer), getattr(base, layer))
    assert back.to_json() == base.to_json()


def test_reading_a_bad_chart_names_the_problem(tmp_path):
    path = tmp_path / "x.chart.json"
    path.write_text('{"format": "origaknit.chart", "version": 1, "size": {"stitches": 2, '
                    '"rows": 1}, "gauge": {"stitches_per_cm": 1, "rows_per_cm": 1}, '
                    '"stitches": ["kkk"], "yarns": ["aa"], "units": [".."]}')
    with pytest.raises(OrigaknitError, match=r"stitches\[0\]"):
        read_chart(path)
    with pytest.raises(OrigaknitError, match="newer"):
        Chart.from_dict({"format": "origaknit.chart", "version": 99})


def test_text_chart_layout(base):
    text = render_text(base)
    lines = text.splitlines()
    chart_lines = [ln for ln in lines if ln[:2].strip().isdigit() and len(ln) > 50]
    assert len(chart_lines) == 62
    assert chart_lines[0].startswith("62 ") and chart_lines[0].endswith(" 62")
    assert chart_lines[-1].startswith(" 1 ") and chart_lines[-1].endswith("  1")
    assert "key:" in text and "T   tuck" in text
    ruler = lines[lines.index(chart_lines[-1]) + 1]
    assert ruler.strip().startswith("|........|")


def decode_png(data):
    """Read the chart back from a PNG: the most common palette colour of each cell."""
    image = Image.open(io.BytesIO(data))
    x0, y0, c, w, h = (int(v) for v in image.text["origaknit"].split(","))
    pixels = np.asarray(image.convert("RGB"))[y0:y0 + h * c, x0:x0 + w * c]
    cells = pixels.reshape(h, c, w, c, 3)[:, 2:-2, :, 2:-2].transpose(0, 2, 1, 3, 4)
    cells = cells.reshape(h, w, -1, 3)
    names = list(COLOURS)
    palette = np.array([COLOURS[n] for n in names])
    votes = np.stack([np.all(cells == p, axis=-1).sum(axis=-1) for p in palette], axis=-1)
    return np.array(names)[votes.argmax(axis=-1)][::-1]  # image top row is the last row


def expected_colours(chart):
    s, y = chart.stitches, chart.yarns
    out = np.full(s.shape, "knit", dtype=object)
    out[(s == "k") & (y == "f")] = "fusible"
    out[s == "p"] = "purl"
    out[s == "t"] = "tuck"
    out[s == "l"] = "left"
    out[s == "r"] = "right"
    out[s == "."] = "outside"
    return out


@pytest.mark.parametrize("name", ["preliminary-base", "vertical-mountain", "slash-valley"])
def test_png_cells_read_back_as_the_chart(name):
    chart = origaknit.compile(PATTERNS / f"{name}.svg", GAUGE)
    decoded = decode_png(render_png(chart))
    assert decoded.shape == chart.stitches.shape
    assert np.array_equal(decoded, expected_colours(chart))


def test_png_of_a_non_rectangular_sheet_marks_outside_cells():
    from origaknit.pattern.model import CreasePattern

    tri = CreasePattern.from_segments([(0, 0, 60, 0), (60, 0, 0, 60), (0, 60, 0, 0),
                                       (0, 20, 40, 20)], ["B", "B", "B", "M"], name="tri")
    chart = origaknit.compile(tri, "2x2")
    assert np.count_nonzero(chart.stitches == ".") > 0
    assert np.array_equal(decode_png(render_png(chart)), expected_colours(chart))


def test_png_is_deterministic(base):
    assert render_png(base) == render_png(base)


def test_formats_are_checked():
    assert parse_formats("json, PNG") == ("json", "png")
    with pytest.raises(UsageError, match="pdf"):
        parse_formats("json,pdf")


def test_a_failing_emitter_leaves_nothing(base, tmp_path, monkeypatch):
    import origaknit.emit as emit

    def broken(chart, ctx):
        raise RuntimeError("disk on fire")

    original = emit.renderer
    monkeypatch.setattr(emit, "renderer", lambda name: broken if name == "png" else original(name))
    with pytest.raises(RuntimeError):
        write_outputs(base, tmp_path, "base", ["json", "png"])
    assert list(tmp_path.iterdir()) == []


def test_outputs_are_all_replaced_or_none(base, tmp_path):
    first = write_outputs(base, tmp_path, "base", ["json", "txt"])
    before = {p.name: p.read_bytes() for p in first}
    (tmp_path / "base.chart.png").mkdir()  # a folder where the PNG should go
    other = origaknit.compile(PATTERNS / "slash-valley.svg", GAUGE)
    with pytest.raises(OrigaknitError, match="is a folder"):
        write_outputs(other, tmp_path, "base", ["json", "txt", "png"])
    assert {p.name: p.read_bytes() for p in first} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "base.chart.json", "base.chart.png", "base.chart.txt"]


def test_outputs_have_ordinary_permissions(base, tmp_path):
    import os

    mask = os.umask(0o022)
    try:
        path = write_outputs(base, tmp_path, "base", ["json"])[0]
    finally:
        os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o644


def test_png_bytes_are_identical_across_processes(tmp_path):
    import hashlib
    import subprocess
    import sys

    code = ("import hashlib, origaknit; from origaknit.emit.png import render_png; "
            f"c = origaknit.compile({str(PATTERNS / 'preliminary-base.svg')!r}, '3.2x4.1'); "
            "print(hashlib.sha256(render_png(c)).hexdigest())")
    runs = {subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                           check=True).stdout.strip() for _ in range(2)}
    chart = origaknit.compile(PATTERNS / "preliminary-base.svg", GAUGE)
    assert runs == {hashlib.sha256(render_png(chart)).hexdigest()}


def test_preview_draws_the_creases_at_the_chart_scale(base):
    from origaknit.emit.preview import STYLE, render_preview

    chart_png = Image.open(io.BytesIO(render_png(base)))
    x0, y0, c, w, h = (int(v) for v in chart_png.text["origaknit"].split(","))
    image = np.asarray(Image.open(io.BytesIO(render_preview(base))).convert("RGB"))
    assert image.shape[1] > chart_png.width and image.shape[0] == chart_png.height
    blue = np.all(image == STYLE["V"][0], axis=-1)
    red = np.all(image == STYLE["M"][0], axis=-1)
    rows = np.flatnonzero(blue.sum(axis=1) > w * c / 4)  # the dashed horizontal valley
    assert len(rows) and abs(rows.mean() - (y0 + h * c / 2)) <= c
    assert red.sum() > 2 * h * c  # two diagonals
