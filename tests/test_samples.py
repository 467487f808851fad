"""The shipped patterns: golden charts, SVG/FOLD twins, and the paper's rules on each sample."""


import numpy as np
import pytest

import origaknit
from origaknit.emit.text import render_text

from conftest import GAUGE, GOLDEN, PATTERNS, check_golden, fold_twin, svg_patterns
from invariants import check_invariants

SAMPLES = [p for p in svg_patterns()]


def test_every_sample_has_a_fold_twin_and_goldens():
    assert len(SAMPLES) == 9
    for svg in SAMPLES:
        assert fold_twin(svg).exists(), svg.name
        for suffix in (".chart.json", ".chart.txt", ".instructions.md"):
            assert (GOLDEN / f"{svg.stem}{suffix}").exists(), f"{svg.stem}{suffix}"


@pytest.mark.parametrize("svg", SAMPLES, ids=lambda p: p.stem)
def test_svg_and_fold_twins_give_identical_charts(svg):
    a = origaknit.compile(svg, GAUGE)
    b = origaknit.compile(fold_twin(svg), GAUGE)
    check_invariants(a)
    assert a == b  # content: layers, size, gauge, joins
    da, db = a.to_dict(), b.to_dict()
    assert da.pop("source") == svg.name and db.pop("source") == fold_twin(svg).name
    da.pop("cleanup"), db.pop("cleanup")  # the FOLD twin's edges are merged first
    # the creases are named by each file's own ids ("rect#border segment 1", "edge 0")
    assert len(da.pop("creases")["sources"]) == len(db.pop("creases")["sources"])
    assert da == db


@pytest.mark.parametrize("svg", SAMPLES, ids=lambda p: p.stem)
def test_golden_charts(svg, update_golden):
    chart = origaknit.compile(svg, GAUGE)
    check_golden(GOLDEN / f"{svg.stem}.chart.json", chart.to_json(), update_golden,
                 as_json=True)  # content, not bytes
    check_golden(GOLDEN / f"{svg.stem}.chart.txt", render_text(chart), update_golden)


def test_compiles_are_byte_identical_run_to_run(tmp_path):
    from origaknit.emit import write_outputs

    svg = PATTERNS / "preliminary-base.svg"
    first = write_outputs(origaknit.compile(svg, GAUGE), tmp_path / "a", "x")
    second = write_outputs(origaknit.compile(svg, GAUGE), tmp_path / "b", "x")
    for a, b in zip(first, second, strict=True):
        assert a.read_bytes() == b.read_bytes(), a.name


def sample(name):
    chart = origaknit.compile(PATTERNS / f"{name}.svg", GAUGE)
    check_invariants(chart)
    return chart


def test_samples_knit_at_the_outline_size_not_the_page():
    chart = sample("horizontal-mountain")  # 100 mm outline on a 120 mm page
    assert (chart.width, chart.height) == (32, 41)
    assert chart.sheet_mm == (100.0, 100.0)


def test_horizontal_samples():
    m = sample("horizontal-mountain")
    assert [int(r) for r in np.flatnonzero((m.stitches == "p").all(axis=1))] == [20]
    assert np.count_nonzero(m.stitches != "k") == 32
    v = sample("horizontal-valley")
    tuck_rows = [int(r) for r in np.flatnonzero((v.stitches == "t").all(axis=1))]
    assert tuck_rows == [20, 21] and "".join(v.units[20]) == "1" * 32


def test_vertical_samples():
    v = sample("vertical-valley")
    assert [int(c) for c in np.flatnonzero((v.stitches == "p").all(axis=0))] == [16]
    m = sample("vertical-mountain")
    column = "".join(m.stitches[:, 16])
    assert column == "t" * 40 + "k"  # 20 stacked units, the odd top row knit


@pytest.mark.parametrize(
    "name, code",
    [("slash-mountain", "r"), ("slash-valley", "l"), ("backslash-mountain", "l"),
     ("backslash-valley", "r")],
)
def test_diagonal_samples(name, code):
    chart = sample(name)
    kinds = set(np.unique(chart.stitches).tolist())
    assert kinds == {"k", code}
    pairs = np.argwhere((chart.stitches == code) & (chart.units == "1"))
    assert len(pairs) == 21  # every second row of 41
    slope_up = name.startswith("slash")
    cols = pairs[:, 1] if slope_up else pairs[::-1, 1]
    assert np.all(np.diff(cols) > 0)


def test_preliminary_base():
    chart = sample("preliminary-base")
    assert (chart.width, chart.height) == (48, 62)
    # valley centre lines: a tuck band across and a purl column up; they meet in purl
    assert "".join(chart.stitches[:, 24]) == "p" * 62
    band = [int(r) for r in np.flatnonzero((chart.stitches == "t").sum(axis=1) > 40)]
    assert band == [30, 31]
    # mountain diagonals: "/" right twists bottom-left, "\" left twists top-left
    left, right = chart.stitches[:, :20], chart.stitches[:, 28:]
    assert set(np.unique(left[:30]).tolist()) == {"k", "r"}   # below the band: "/" rises
    assert set(np.unique(left[32:]).tolist()) == {"k", "l"}   # above: "\" falls to the centre
    assert set(np.unique(right[:30]).tolist()) == {"k", "l"}
    assert set(np.unique(right[32:]).tolist()) == {"k", "r"}
    assert chart.stitches[0, 0] == "r" and chart.stitches[60, 0] == "l"
