"""info and lint: what a designer learns about a pattern before knitting it."""

import json

import pytest
from click.testing import CliRunner

from origaknit.cli import main
from origaknit.pattern.model import CreasePattern
from origaknit.tools.lint import interior_vertices, kawasaki, lint, maekawa

from conftest import PATTERNS, square, write


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def test_preliminary_base_breaks_maekawa_at_its_centre():
    from origaknit.io import read_pattern

    vertices = interior_vertices(read_pattern(PATTERNS / "preliminary-base.svg"))
    assert len(vertices) == 1
    (v,) = vertices
    assert (v.x, v.y) == pytest.approx((75.0, 75.0))
    assert maekawa(v) == 0 and kawasaki(v) == pytest.approx(0.0)


def test_a_flat_foldable_vertex_passes_and_a_bent_one_fails_kawasaki():
    # a degree-4 vertex: three mountains and a valley with Kawasaki's angles
    good = square((50, 50, 100, 50, "M"), (50, 50, 50, 100, "M"), (50, 50, 0, 50, "M"),
                  (50, 50, 50, 0, "V"))
    assert [f.check for f in lint(good)] == []
    bent = square((50, 50, 100, 60, "M"), (50, 50, 50, 100, "M"), (50, 50, 0, 50, "M"),
                  (50, 50, 50, 0, "V"))
    assert [f.check for f in lint(bent)] == ["kawasaki"]


def test_size_and_threshold_checks():
    from origaknit.gauge import Gauge

    p = square((10, 10, 11, 10, "M"), (0, 40, 100, 40, "V"), (0, 41, 100, 41, "M"),
               (0, 0, 100, 41.5, "M"), (20, 0, 20, 100, "U"))
    checks = {f.check: f.message for f in lint(p, Gauge.parse("3.2x4.1"))}
    assert {"short", "close", "threshold", "unassigned"} <= set(checks)
    assert "22.5 deg" in checks["threshold"]


def test_info_reports_what_was_read(tmp_path):
    result = run("info", PATTERNS / "fold" / "preliminary-base.fold", "-g", "3.2x4.1")
    assert result.exit_code == 0
    assert "format: FOLD" in result.output and "sheet: 150.0 x 150.0 mm" in result.output
    assert "16 collinear pieces merged into 8 crease(s)" in result.output
    assert "48 stitches x 62 rows" in result.output
    out = run("info", PATTERNS / "slash-valley.svg", "--json")
    (doc,) = json.loads(out.output)
    assert doc["creases"] == {"border": 4, "valley": 1}
    assert doc["orientation"] == {"slash": {"mountain": 0, "valley": 1}}
    unit = write(tmp_path, "u.fold", '{"vertices_coords": [[0,0],[1,0],[1,1],[0,1]], '
                 '"edges_vertices": [[0,1],[1,2],[2,3],[3,0]], "edges_assignment": '
                 '["B","B","B","B"]}')
    assert "units: none" in run("info", unit).output


def test_lint_exit_status_counts_only_errors(tmp_path):
    result = run("lint", PATTERNS / "preliminary-base.svg", "-g", "3.2x4.1")
    assert result.exit_code == 0 and "warning: vertex at (75.00, 75.00) mm" in result.output
    too_wide = run("lint", PATTERNS / "preliminary-base.svg", "-g", "3.2x4.1",
                   "--width-mm", "800")
    assert too_wide.exit_code == 1 and "error: the chart is" in too_wide.output
    bad = run("lint", write(tmp_path, "x.svg", "<svg"), "--json")
    assert bad.exit_code == 1
    assert json.loads(bad.output)[0]["findings"][0]["level"] == "error"


def test_pattern_builder_round_trip_for_vertices():
    p = CreasePattern.from_segments([(0, 0, 1, 0)], ["M"])
    assert interior_vertices(p) == []


def test_lint_sizes_the_pattern_and_reports_sheet_errors(tmp_path):
    unit = write(tmp_path, "u.fold", '{"vertices_coords": [[0,0],[1,0],[1,1],[0,1],[0,0.5],'
                 '[1,0.5]], "edges_vertices": [[0,1],[1,5],[5,2],[2,3],[3,4],[4,0],[4,5]], '
                 '"edges_assignment": ["B","B","B","B","B","B","M"]}')
    sized = run("lint", unit, "--width-mm", "100", "-g", "3.2x4.1")
    assert sized.exit_code == 0 and "shorter than one stitch" not in sized.output
    unsized = run("lint", unit)
    assert "no physical units" in unsized.output
    cut = write(tmp_path, "cut.fold", '{"frame_unit": "mm", "vertices_coords": [[0,0],[40,0],'
                '[40,40],[0,40],[10,20],[30,20]], "edges_vertices": [[0,1],[1,2],[2,3],[3,0],'
                '[4,5]], "edges_assignment": ["B","B","B","B","C"]}')
    result = run("lint", cut)
    assert result.exit_code == 1 and "error: cut (C) inside the sheet" in result.output


def test_flip_with_mirror_is_a_usage_error(tmp_path):
    result = run("compile", PATTERNS / "slash-valley.svg", "-g", "3.2x4.1", "--flip",
                 "--mirror", "-o", tmp_path)
    assert result.exit_code == 2 and "not both" in result.output
