"""Issue 15: Table I as data, the fold report, and choosing the orientation that folds best."""

import json

import numpy as np
import pytest
from test_cli import run

import origaknit
from origaknit.analysis.orient import Weights, choose, rank
from origaknit.analysis.report import ReportError, knitted_as, load_table, predict
from origaknit.compiler import compile_drawing, read_source
from origaknit.emit.text import render_text
from origaknit.errors import FitError, UsageError
from origaknit.options import CompileOptions
from origaknit.pattern.model import CreasePattern
from origaknit.pattern.orientation import Orientation

from conftest import PATTERNS, square
from invariants import check_invariants

G = "3.2x4.1"

#: Table I of the paper, copied from its LaTeX source by hand (patterned fabric, R):
#: (material, fold, orientation) -> R. Checked against the shipped YAML, so a slip in either
#: transcription shows.
PAPER_PATTERNED_R = {
    ("acrylic", "M", "horizontal"): 1.29, ("acrylic", "M", "vertical"): 3.86,
    ("acrylic", "M", "slash"): 2.04, ("acrylic", "M", "backslash"): 1.50,
    ("acrylic", "V", "horizontal"): 2.83, ("acrylic", "V", "vertical"): 1.41,
    ("acrylic", "V", "slash"): 1.02, ("acrylic", "V", "backslash"): 1.54,
    ("fusible", "M", "horizontal"): 2.69, ("fusible", "M", "vertical"): 3.18,
    ("fusible", "M", "slash"): 1.13, ("fusible", "M", "backslash"): 2.17,
    ("fusible", "V", "horizontal"): 1.99, ("fusible", "V", "vertical"): 1.05,
    ("fusible", "V", "slash"): 4.56, ("fusible", "V", "backslash"): 1.71,
}
SAMPLES = {"horizontal": "horizontal", "vertical": "vertical", "slash": "slash",
           "backslash": "backslash"}


def options(**changes):
    return CompileOptions(gauge=G, **changes)


# -- 1. Table I as data ----------------------------------------------------------------------


def test_table_one_matches_the_paper():
    table = load_table()
    for (material, fold, orientation), r in PAPER_PATTERNED_R.items():
        assert table.condition(material, "patterned", fold, orientation).r == r
    # a few moments and the jersey rows, as printed
    assert table.condition("fusible", "patterned", "V", "slash").m_forward == 0.028
    assert table.condition("fusible", "patterned", "V", "slash").m_backward == 0.13
    assert table.condition("acrylic", "patterned", "M", "vertical").m_backward == 0.17
    assert table.condition("acrylic", "jersey", "M", "horizontal").r == 1.16
    assert table.condition("acrylic", "jersey", "V", "slash").r == 0.86
    assert table.condition("fusible", "jersey", "M", "vertical").r == 4.38
    assert table.condition("fusible", "jersey", "V", "vertical").r == 0.23
    assert table.tests_per_condition == 3 and table.unit == "N mm/mm"
    assert "Table I" in table.source


def test_table_r_is_the_backward_over_the_forward_moment_as_printed():
    """Every printed R is M_backward / M_forward to within 6 % (the paper's equation writes it
    the other way up): a transcription slip in any of the 96 numbers would break this."""
    for c in load_table().conditions.values():
        assert abs(c.m_backward / c.m_forward - c.r) <= 0.06 * c.r, c


# -- 2. The report ----------------------------------------------------------------------------


@pytest.mark.parametrize("fusible", [True, False], ids=["fusible", "acrylic"])
@pytest.mark.parametrize("fold", ["M", "V"])
@pytest.mark.parametrize("orientation", list(SAMPLES))
def test_report_of_each_single_crease_sample_equals_the_table(orientation, fold, fusible):
    name = f"{orientation}-{'mountain' if fold == 'M' else 'valley'}.svg"
    opts = options(fusible=fusible)
    report = predict(origaknit.compile(PATTERNS / name, options=opts), opts)
    (crease,) = report.creases
    material = "fusible" if fusible else "acrylic"
    assert (crease.orientation, crease.fold, crease.fusible) == (orientation, fold, fusible)
    assert crease.r == PAPER_PATTERNED_R[(material, fold, orientation)]
    condition = load_table().condition(material, "patterned", fold, orientation)
    assert crease.m_forward == condition.m_forward
    assert crease.length_mm == pytest.approx(100.0 if orientation in ("horizontal", "vertical")
                                             else 100.0 * 2 ** 0.5)
    assert crease.note == "" and crease.kept == crease.claimed > 0
    assert report.mean_r() == report.min_r() == crease.r


def test_weak_crease_is_listed_with_the_remedies_the_table_supports():
    opts = options(fusible=False)
    report = predict(origaknit.compile(PATTERNS / "slash-valley.svg", options=opts), opts)
    (crease,) = report.weak
    assert crease.r == 1.02
    assert any("fusible panels on" in r and "R 4.56" in r for r in crease.remedies)
    # turned over and rotated a quarter turn, a / valley is knitted as a / mountain: the best
    # other orientation in the same material (acrylic patterned R 2.04)
    assert any("--orient 90 --flip" in r and "/ mountain: R 2.04" in r for r in crease.remedies)
    text = report.to_markdown()
    assert "## Weak creases (R below 1.3)" in text and "R 4.56" in text
    assert "not measurements" in text  # a prediction is never shown as a measurement


def test_weak_threshold_is_the_users():
    opts = options(weak_below=2.5)
    report = predict(origaknit.compile(PATTERNS / "horizontal-valley.svg", options=opts), opts)
    assert [c.r for c in report.weak] == [1.99]
    assert not predict(origaknit.compile(PATTERNS / "horizontal-valley.svg", options=options()),
                       options()).weak


def test_short_creases_and_lost_stitches_are_not_characterised():
    # a 1.5 mm mountain spans under 4 stitches; a short diagonal crossing a purl column
    # loses most of its twist pairs to it (diagonal x straight -> straight)
    pattern = square((50, 0, 50, 100, "V"), (20, 50, 21.5, 50, "M"),
                     (46, 40, 54, 52, "M"))
    opts = options()
    chart = origaknit.compile(pattern, options=opts)
    report = predict(chart, opts)
    notes = {c.source: c.note for c in report.creases}
    assert "fewer than 4" in notes["crease 6 (mountain)"]
    assert "lost at intersections" in notes["crease 7 (mountain)"]
    assert notes["crease 5 (valley)"] == ""
    assert len(report.characterised) == 1 and report.mean_r() == 1.05
    text = report.to_markdown()
    assert "## Not characterised" in text and "lost at intersections" in text


def test_crease_survival_counts_come_from_the_stitching_stage():
    # two crossing straight creases: the horizontal valley's tuck unit at the crossing
    # becomes purl, so it keeps one unit fewer than it claimed
    chart = origaknit.compile(square((0, 50, 100, 50, "V"), (50, 0, 50, 100, "V")), G)
    check_invariants(chart)
    h, v = 4, 5
    assert chart.crease_claimed[h] == chart.width and chart.crease_kept[h] == chart.width - 1
    assert chart.crease_kept[v] == chart.crease_claimed[v] == chart.height


def test_a_chart_read_back_reports_as_compiled(tmp_path):
    """The chart file carries its creases, so its fold report is the compiled chart's."""
    chart = origaknit.compile(PATTERNS / "vertical-valley.svg", G)
    (tmp_path / "c.json").write_text(chart.to_json())
    back = origaknit.read_chart(tmp_path / "c.json")
    assert predict(back).to_json() == predict(chart).to_json()
    assert back.explain(20, 21) == chart.explain(20, 21)


def test_report_needs_the_creases_of_a_chart_file_without_them(tmp_path):
    import json

    doc = origaknit.compile(PATTERNS / "vertical-valley.svg", G).to_dict()
    del doc["creases"]  # as chart files written before they carried their creases
    (tmp_path / "c.json").write_text(json.dumps(doc))
    with pytest.raises(ReportError, match="report on the pattern file"):
        predict(origaknit.read_chart(tmp_path / "c.json"))


def test_report_format_writes_markdown_and_its_json_twin(tmp_path):
    result = run("compile", str(PATTERNS / "preliminary-base.svg"), "-g", G, "-f", "report",
                 "-o", str(tmp_path))
    assert result.exit_code == 0, result.output
    text = (tmp_path / "preliminary-base.report.md").read_text()
    doc = json.loads((tmp_path / "preliminary-base.report.json").read_text())
    assert text.startswith("# Fold report: preliminary-base.svg")
    assert doc["format"] == "origaknit.fold-report" and len(doc["creases"]) == 4
    assert doc["summary"]["weak"] == 2 and doc["summary"]["min_r"] == 1.05
    assert sum(b["share"] for b in doc["distribution"]) == pytest.approx(1.0)
    # deterministic
    run("compile", str(PATTERNS / "preliminary-base.svg"), "-g", G, "-f", "report", "-o",
        str(tmp_path / "again"))
    assert (tmp_path / "again" / "preliminary-base.report.md").read_text() == text


def test_report_command_prints_markdown_or_json():
    result = run("report", str(PATTERNS / "slash-valley.svg"), "-g", G, "--no-fusible")
    assert result.exit_code == 0, result.output
    assert "expected R 1.02" in result.output and "fusible panels on" in result.output
    result = run("report", str(PATTERNS / "slash-valley.svg"), "-g", G, "--json")
    assert json.loads(result.output)[0]["creases"][0]["expected"]["r"] == 4.56


def test_report_command_goes_on_after_a_bad_file(tmp_path):
    bad = tmp_path / "bad.svg"
    bad.write_text("<svg")
    result = run("report", str(bad), str(PATTERNS / "vertical-valley.svg"), "-g", G)
    assert result.exit_code == 1
    assert "bad.svg:" in result.output and "Traceback" not in result.output
    assert "# Fold report: vertical-valley.svg" in result.output


# -- 3. Orientation ----------------------------------------------------------------------------


def test_rotation_turns_counter_clockwise_and_exactly():
    p = CreasePattern.from_segments([(1.0, 0.0, 2.5, 0.1)], ["M"])
    (c,) = p.rotated(1).creases
    assert (c.x1, c.y1, c.x2, c.y2) == (-0.0, 1.0, -0.1, 2.5)  # the x axis turns to y
    back = p.rotated(1).rotated(1).rotated(1).rotated(1).creases[0]
    assert (back.x1, back.y1, back.x2, back.y2) == (1.0, 0.0, 2.5, 0.1)
    assert p.rotated(2).creases[0].x2 == -2.5 and p.rotated(3).creases[0].y2 == -2.5


CROSS = square((0, 30, 100, 30, "M"), (70, 0, 70, 100, "V"), (0, 0, 100, 100, "M"),
               (0, 100, 100, 0, "V"))


@pytest.mark.parametrize("how", Orientation.all(), ids=lambda o: o.label())
def test_each_orientation_maps_every_crease_class_and_assignment(how):
    opts = options()
    drawn = {c.source.split(" (")[0]: (c.orientation, c.fold)
             for c in predict(origaknit.compile(CROSS, options=opts), opts).creases}
    chart = origaknit.compile(CROSS, options=options(orient=str(how.degrees),
                                                     flip=how.turned_over))
    check_invariants(chart)
    assert chart.orientation == how
    knitted = {c.source.split(" (")[0]: (c.orientation, c.fold)
               for c in predict(chart, opts).creases}
    assert knitted == {k: knitted_as(*v, how) for k, v in drawn.items()}


@pytest.mark.parametrize("how", Orientation.all(), ids=lambda o: o.label())
def test_each_orientation_lays_the_drawings_bottom_edge_where_its_words_say(how):
    # a mountain 15 mm above the drawing's bottom edge, on a 10 x 10 chart of 10 mm cells
    chart = origaknit.compile(square((0, 15, 100, 15, "M")), "1x1", orient=str(how.degrees),
                              flip=how.turned_over)
    check_invariants(chart)
    assert chart.orientation == how
    side = next(s for s in ("bottom", "top", "left", "right") if how.edge_at(s) == "bottom")
    line = {"bottom": chart.stitches[1, :], "top": chart.stitches[-2, :],
            "left": chart.stitches[:, 1], "right": chart.stitches[:, -2]}[side]
    across = side in ("bottom", "top")
    # a mountain is a purl row or a tuck column; turned over it is a valley: tuck row, purl
    # column
    assert set(line[2:-2]) == {"p" if across != how.turned_over else "t"}, (side, line)


def test_a_quarter_turn_makes_verticals_horizontal_and_turning_over_swaps_folds():
    assert knitted_as("vertical", "V", Orientation(1)) == ("horizontal", "V")
    assert knitted_as("slash", "M", Orientation(1)) == ("backslash", "M")
    assert knitted_as("vertical", "V", Orientation(0, True)) == ("vertical", "M")
    assert knitted_as("slash", "V", Orientation(0, True)) == ("backslash", "M")
    assert knitted_as("horizontal", "M", Orientation(2)) == ("horizontal", "M")


def test_rotating_a_long_sheet_changes_its_width_and_keeps_width_mm_the_drawings():
    pattern = CreasePattern.from_segments(
        [(0, 0, 100, 0), (100, 0, 100, 40), (100, 40, 0, 40), (0, 40, 0, 0), (50, 0, 50, 40)],
        ["B", "B", "B", "B", "V"])
    flat = origaknit.compile(pattern, G, width_mm=200)
    upright = origaknit.compile(pattern, G, width_mm=200, orient="90")
    assert (flat.width, flat.height) == (64, 33)
    assert (upright.width, upright.height) == (26, 82)  # 80 mm across, 200 mm up
    assert upright.sheet_mm == pytest.approx((80.0, 200.0))


def test_vertical_valley_on_r_alone_is_knitted_as_a_vertical_mountain():
    opts = options(orient="best", weights="r=1")
    chosen = choose(read_source(PATTERNS / "vertical-valley.svg", opts), opts, compile_drawing)
    assert chosen.orientation == Orientation(0, turned_over=True)
    (crease,) = chosen.report.creases
    assert (crease.orientation, crease.fold, crease.r) == ("vertical", "M", 3.18)
    # the default orientation is the vertical valley of R 1.05
    (drawn,) = predict(origaknit.compile(PATTERNS / "vertical-valley.svg", G), options()).creases
    assert drawn.r == 1.05


def test_raising_the_time_weight_moves_the_choice_to_fewer_hand_operations():
    # by the paper's method, where a tuck column on AG24 rows is tucked by hand
    opts = options(weights="r=1,time=20", yarns="intarsia")
    ranking = rank(read_source(PATTERNS / "vertical-valley.svg", opts), opts, compile_drawing)
    by_r = rank(read_source(PATTERNS / "vertical-valley.svg", opts),
                options(weights="r=1", yarns="intarsia"), compile_drawing)
    fast, folding = ranking.chosen, by_r.chosen
    assert folding.plan.burden().get("hand tucks", 0) > 0  # a tuck column on AG24 rows
    assert fast.manual() < folding.manual() and fast.seconds() < folding.seconds()
    assert fast.seconds() == min(c.seconds() for c in ranking.candidates)
    # the quickest is the tuck row knitted by cam T: the valley laid horizontal
    (crease,) = fast.report.creases
    assert (crease.orientation, crease.fold) == ("horizontal", "V")
    # no hand work in the rows but the selection set up once, the end needles pushed to C
    # for the tuck row and the fusible strand taken out of the feeder once
    assert fast.orientation == Orientation(1)
    assert fast.plan.burden() == {"main yarn cuts": 1, "main yarn joins": 2,
                                  "needles pushed to C": 2, "selection set-ups": 1}


LONG = CreasePattern.from_segments(
    [(0, 0, 700, 0), (700, 0, 700, 40), (700, 40, 0, 40), (0, 40, 0, 0), (350, 0, 350, 40)],
    ["B", "B", "B", "B", "V"], name="long")


def test_an_orientation_that_does_not_fit_the_bed_is_never_chosen():
    opts = options(weights="r=1")
    ranking = rank(read_source(LONG, opts), opts, compile_drawing)
    wide = [c for c in ranking.candidates if c.orientation.quarter_turns % 2 == 0]
    assert all(not c.usable and c.problem.startswith("does not fit") for c in wide)
    assert ranking.chosen.usable and ranking.chosen.orientation.quarter_turns % 2 == 1
    # on R alone the vertical mountain (3.18) would win, had it fitted: the best that fits is
    # the valley laid horizontal and turned over, a horizontal mountain (2.69)
    assert ranking.chosen.report.mean_r() == 2.69
    table = ranking.table()
    assert "does not fit: the chart is 224 stitches wide" in table
    assert table.count("*") == 1


def test_no_orientation_that_fits_is_one_line_fit_error():
    huge = CreasePattern.from_segments(
        [(0, 0, 700, 0), (700, 0, 700, 700), (700, 700, 0, 700), (0, 700, 0, 0),
         (0, 350, 700, 350)], ["B"] * 4 + ["M"], name="huge")
    with pytest.raises(FitError, match="in no orientation"):
        origaknit.compile(huge, G, orient="best")


def test_orient_best_records_the_orientation_in_the_chart_and_instructions(tmp_path):
    result = run("compile", str(PATTERNS / "vertical-valley.svg"), "-g", G, "--orient", "best",
                 "-f", "json,instructions", "-o", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert "orientation: turned over" in result.output
    doc = json.loads((tmp_path / "vertical-valley.chart.json").read_text())
    assert doc["orientation"]["rotated_degrees"] == 0 and doc["orientation"]["turned_over"]
    assert origaknit.read_chart(tmp_path / "vertical-valley.chart.json").orientation == \
        Orientation(0, True)
    text = (tmp_path / "vertical-valley.instructions.md").read_text()
    assert "- **Orientation:** turned over about its vertical axis" in text
    assert "its right edge is at stitch 1" in text


def test_orient_by_hand_says_which_edge_is_knitted_first(tmp_path):
    result = run("compile", str(PATTERNS / "vertical-valley.svg"), "-g", G, "--orient", "90",
                 "-f", "json,instructions", "-o", str(tmp_path))
    assert result.exit_code == 0, result.output
    text = (tmp_path / "vertical-valley.instructions.md").read_text()
    assert ("rotated 90 degrees counter-clockwise (seen from the knit side): the drawing's "
            "left edge is knitted first (row 1)") in text
    assert "orientation: rotated 90 degrees" in result.output
    assert "orientation: rotated 90 degrees" in render_text(
        origaknit.compile(PATTERNS / "vertical-valley.svg", G, orient="90"))
    chart = origaknit.read_chart(tmp_path / "vertical-valley.chart.json")
    assert chart.orientation == Orientation(1)
    assert set(np.unique(chart.stitches)) == {"k", "t"}  # the valley is now a tuck row


def test_default_orientation_is_not_recorded():
    doc = origaknit.compile(PATTERNS / "vertical-valley.svg", G).to_dict()
    assert "orientation" not in doc
    flipped = origaknit.compile(PATTERNS / "vertical-valley.svg", G, flip=True).to_dict()
    assert flipped["orientation"]["turned_over"] and flipped["orientation"]["rotated_degrees"] == 0
    best_is_default = origaknit.compile(PATTERNS / "vertical-mountain.svg", G, orient="best",
                                        weights="r=1")
    assert best_is_default.orientation.default
    assert "orientation" not in best_is_default.to_dict()


def test_orient_command_prints_the_eight_and_marks_the_best():
    result = run("orient", str(PATTERNS / "vertical-valley.svg"), "-g", G, "--weights", "r=1")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    marked = [line for line in lines if line.startswith("*")]
    assert len(marked) == 1 and "0 turned over" in marked[0] and "3.18" in marked[0]
    assert sum(1 for line in lines if " yes " in line) == 8
    assert "best: 0 turned over (--orient 0 --flip, or --orient best)" in result.output
    doc = json.loads(run("orient", str(PATTERNS / "vertical-valley.svg"), "-g", G,
                         "--json").output)
    assert len(doc[0]["orientations"]) == 8 and doc[0]["best"] == "0 turned over"


def test_weights_and_orient_are_checked_in_one_line():
    assert str(Weights.parse("r=1")) == "r=1,min=0,weak=0,time=0"
    assert Weights.parse({"time": 2}).time == 2.0 and Weights().min_r == 0.5
    for bad in ("r", "speed=1", "r=-1", "r=x"):
        with pytest.raises(UsageError, match="--weights"):
            Weights.parse(bad)
    result = run("orient", str(PATTERNS / "vertical-valley.svg"), "-g", G, "--weights", "r=x")
    assert result.exit_code == 2 and "--weights: r must be a number" in result.output
    result = run("compile", str(PATTERNS / "vertical-valley.svg"), "-g", G, "--orient", "best",
                 "--flip")
    assert result.exit_code == 2 and "--orient best chooses the face too" in result.output
    result = run("compile", str(PATTERNS / "vertical-valley.svg"), "-g", G, "--orient", "45")
    assert result.exit_code == 2 and "Traceback" not in result.output


def test_project_file_sets_orient_and_weights(tmp_path):
    (tmp_path / "v.svg").write_text((PATTERNS / "vertical-valley.svg").read_text())
    (tmp_path / "origaknit.yaml").write_text(
        "gauge: 3.2x4.1\norient: best\nweights: {r: 1, time: 20}\nweak-below: 1.1\n")
    result = run("config", str(tmp_path / "v.svg"))
    assert "orient            best" in result.output
    assert "r=1,min=0,weak=0,time=20" in result.output and "1.1" in result.output
    result = run("compile", str(tmp_path / "v.svg"), "-f", "json", "-o", str(tmp_path / "out"))
    assert result.exit_code == 0, result.output
    doc = json.loads((tmp_path / "out" / "v.chart.json").read_text())
    assert doc["orientation"]["rotated_degrees"] == 90
