"""Issue 13: what a newcomer trips over. One section per item of the issue."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

import origaknit
from origaknit.cli import main
from origaknit.errors import PatternError

from conftest import GAUGE, PATTERNS, square, write

BASE = PATTERNS / "preliminary-base.svg"


def run(*args: str):
    return CliRunner().invoke(main, list(args), catch_exceptions=False)


def svg(body: str) -> str:
    return ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
            f'viewBox="0 0 100 100">{body}</svg>')


# --- 1. a file with no creases is an error that says what was read and what was ignored --

DOODLE = svg('<circle cx="50" cy="50" r="20" stroke="black" fill="none"/>'
             '<text x="10" y="10">hello</text>'
             '<path d="M 10 90 Q 50 10 90 90" stroke="black" fill="none"/>')


def test_a_doodle_is_refused_naming_what_was_read_and_ignored(tmp_path):
    path = write(tmp_path, "doodle.svg", DOODLE)
    result = run("compile", str(path), "-g", GAUGE, "-o", str(tmp_path / "out"))
    assert result.exit_code == 1
    line = result.output.strip().splitlines()[-1]
    assert line.startswith(f"origaknit: error: {path}: no creases found")
    assert "border (B) edges" in line and "1 circle" in line and "1 text element" in line
    assert "convention origaknit" in line and "#ff0000" in line
    assert not (tmp_path / "out").exists()


def test_a_bare_outline_is_refused_not_knitted_plain():
    with pytest.raises(PatternError, match=r"no creases found.*read 4 border \(B\) edges"):
        origaknit.compile(square(), GAUGE)


def test_an_empty_svg_says_there_is_no_straight_stroke(tmp_path):
    path = write(tmp_path, "empty.svg", svg('<rect width="10" height="10" fill="red"/>'))
    with pytest.raises(PatternError, match=r"read no straight stroke; ignored 1 shape without"):
        origaknit.compile(path, GAUGE)


def test_flat_and_unassigned_creases_still_compile_with_a_warning():
    chart = origaknit.compile(square((0, 50, 100, 50, "F")), GAUGE)
    assert any("nothing folds" in w for w in chart.warnings)


def test_lint_shows_the_reader_warnings_with_or_without_a_gauge(tmp_path):
    path = write(tmp_path, "doodle.svg", DOODLE)
    for extra in ([], ["-g", GAUGE]):
        result = run("lint", str(path), *extra)
        assert result.exit_code == 1, extra
        assert "no problems found" not in result.output
        assert "warning: path 1: " not in result.output  # named inside the warning
        assert "curves flattened" in result.output and "circle 1" in result.output
        assert result.output.count("error: no creases found") == 1


# --- 2. explain credits the crease whose rule produced the stitch, and names all that met --

def test_explain_at_the_preliminary_base_centre_names_the_valley_and_all_four():
    chart = origaknit.compile(BASE, GAUGE)
    text = chart.explain(31, 25)
    assert text.startswith("row 31, stitch 25: purl, from line#vertical (valley)")
    for name in ("diagonal-1", "diagonal-2", "horizontal", "vertical"):
        assert f"line#{name}" in text.split("meeting here:")[1]


@pytest.mark.parametrize("path", [BASE, *sorted((PATTERNS / "library").glob("*.svg")),
                                  *sorted((PATTERNS / "library").glob("*.fold"))],
                         ids=lambda p: p.name)
def test_every_stitch_is_credited_to_a_crease_whose_rule_makes_it(path):
    import numpy as np

    from origaknit.knit.rules import load_rules
    from origaknit.pattern.geometry import classify

    chart = origaknit.compile(path, GAUGE)
    rules = load_rules()
    lines = np.array([c[:4] for c in chart.crease_lines])
    letters = [c[4] for c in chart.crease_lines]
    orientation = classify(lines, rules.straight_tolerance_deg)
    code = {"purl": "p", "tuck": "t", "left_twist": "l", "right_twist": "r", "none": "k"}
    wanted = np.array([code[rules.stitch_for(o, a)] if a in "MV" else "" for o, a in
                       zip(orientation, letters, strict=True)])
    special = np.isin(chart.stitches, list("ptlr"))
    assert np.all(chart.crease_index[special] >= 0)
    assert np.array_equal(wanted[chart.crease_index[special]], chart.stitches[special])


# --- 3. an output asked for by name and not written makes the exit status 1 ---------------

def test_a_requested_output_that_cannot_be_made_fails_the_run(tmp_path):
    out = tmp_path / "out"
    result = run("compile", str(BASE), "-g", GAUGE, "-f", "punchcard,instructions",
                 "-o", str(out), "--machine", "sk280")
    assert result.exit_code == 1
    assert sorted(p.name for p in out.iterdir()) == ["preliminary-base.instructions.md"]
    assert "error: " + str(BASE) + ": punchcard not written: the tuck selection" in result.output
    assert "not written (asked for): punchcard (" in result.output


def test_a_batch_table_shows_the_missing_outputs(tmp_path):
    result = run("compile", str(BASE), str(PATTERNS / "horizontal-valley.svg"), "-g", GAUGE,
                 "-f", "json,punchcard", "-o", str(tmp_path), "--machine", "sk280")
    assert result.exit_code == 1
    table = result.output.splitlines()
    assert any(line.startswith(str(BASE)) and line.endswith("no punchcard") for line in table)
    assert any("horizontal-valley.svg" in line and line.endswith(" ok") for line in table)
    assert "2 compiled (1 without every output asked for), 0 failed" in result.output


def test_the_library_reports_skipped_formats():
    chart = origaknit.compile(BASE, GAUGE)
    skipped: dict[str, str] = {}
    written = origaknit.write_outputs(chart, "out", "base", "json,punchcard", skipped=skipped,
                                      options=origaknit.CompileOptions(machine="sk280"))
    assert [p.name for p in written] == ["base.chart.json"]
    assert list(skipped) == ["punchcard"] and "period" in skipped["punchcard"]


# --- 6. options that surprise ------------------------------------------------------------

def test_quiet_prints_errors_only(tmp_path):
    valley = str(PATTERNS / "library" / "kresling.svg")  # many yarns in a row: a warning
    loud = run("compile", valley, "-g", GAUGE, "-o", str(tmp_path), "-f", "instructions")
    quiet = run("compile", valley, "-g", GAUGE, "-o", str(tmp_path), "-f", "instructions", "-q")
    assert "warning:" in loud.output
    assert quiet.exit_code == 0 and quiet.output == ""


def test_repeated_format_options_add_up(tmp_path):
    result = run("compile", str(BASE), "-g", GAUGE, "-o", str(tmp_path), "-f", "json",
                 "-f", "png,txt")
    assert result.exit_code == 0
    assert sorted(p.suffix for p in tmp_path.iterdir()) == [".json", ".png", ".txt"]


def test_an_output_dir_that_looks_like_a_file_name_is_refused(tmp_path):
    result = run("compile", str(BASE), "-g", GAUGE, "-o", str(tmp_path / "mychart.json"))
    assert result.exit_code == 2 and "looks like a file name" in result.output
    assert not (tmp_path / "mychart.json").exists()
    (tmp_path / "made.png").mkdir()  # a folder that exists is taken at its word
    assert run("compile", str(BASE), "-g", GAUGE, "-o", str(tmp_path / "made.png")).exit_code == 0


def test_a_folder_without_r_says_how_many_subfolders_it_skipped(tmp_path):
    result = run("compile", str(PATTERNS), "-g", GAUGE, "-o", str(tmp_path), "-f", "json")
    assert result.exit_code == 0
    assert (f"note: {PATTERNS}: 2 subfolders with pattern files skipped (fold, library); add -r"
            in result.output)
    recursive = run("compile", str(PATTERNS), "-g", GAUGE, "-o", str(tmp_path), "-f", "json",
                    "-r", "-j", "1")
    assert "skipped" not in recursive.output


def test_a_missing_file_without_a_suffix_is_no_such_file(tmp_path):
    result = run("compile", str(tmp_path / "nothing"), "-g", GAUGE, "-o", str(tmp_path))
    assert result.exit_code == 1
    assert result.output.strip() == f"origaknit: error: {tmp_path / 'nothing'}: no such file"


def test_an_implausible_gauge_is_a_warning():
    chart = origaknit.compile(BASE, "0.1x0.1")
    assert chart.warnings[0].startswith("gauge 0.1x0.1 per cm makes a stitch 100.0 mm wide")
    assert not any(w.startswith("gauge") for w in origaknit.compile(BASE, GAUGE).warnings)


# --- 7. generate: flags in errors, a kind's --help, a default output ---------------------

def test_generate_errors_name_the_flag():
    result = run("generate", "miura-ori", "--cells-x", "1")
    assert result.exit_code == 2
    assert "miura-ori: --cells-x must be a whole number of at least 2" in result.output
    assert "cells_x" not in result.output


def test_generate_kind_help_lists_its_parameters():
    result = run("generate", "kresling", "--help")
    assert result.exit_code == 0
    assert "--storey-height" in result.output and "--twist" in result.output
    assert "miura-ori" not in result.output


def test_generate_writes_kind_svg_without_o_and_stdout_with_dash(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run("generate", "preliminary-base")
    assert result.exit_code == 0 and (tmp_path / "preliminary-base.svg").is_file()
    out = CliRunner().invoke(main, ["generate", "single-fold", "-o", "-"])
    assert out.exit_code == 0 and out.stdout.startswith("<?xml")
    assert "standard output: single-fold" in out.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["preliminary-base.svg"]


# --- 8. smaller: units in info, the README's project keys, ORIPA named, formats as text ---

def test_info_names_the_files_unit_and_conversion(tmp_path):
    from origaknit.tools.info import describe

    path = write(tmp_path, "px.svg", '<svg xmlns="http://www.w3.org/2000/svg" width="500" '
                 'height="500"><line x1="0" y1="0" x2="500" y2="500" stroke="red"/></svg>')
    assert describe(path)["units"] == "px (96 per inch): 1 user unit = 0.2646 mm (width=\"500\")"
    assert describe(PATTERNS / "fold" / "preliminary-base.fold")["units"].startswith("mm (frame")


def test_the_readme_lists_every_project_file_key_and_oripa():
    from origaknit.cli.project import PROJECT_FILE
    from origaknit.options import OPTIONS

    readme = (PATTERNS.parent / "README.md").read_text("utf-8")
    section = readme[readme.index(f"A project file `{PROJECT_FILE}`"):]
    section = section[:section.index("\n\n")]
    missing = [o.name for o in OPTIONS if f"`{o.name}`" not in section]
    assert not missing
    assert "ORIPA" in readme.split("\n\n")[1]
    assert "ORIPA" in run("--help").output


def test_write_outputs_takes_formats_as_text(tmp_path):
    chart = origaknit.compile(BASE, GAUGE)
    assert [p.name for p in origaknit.write_outputs(chart, tmp_path, "x", "png")] == [
        "x.chart.png"]
    assert [p.suffix for p in origaknit.write_outputs(chart, tmp_path, "y", "json,txt")] == [
        ".json", ".txt"]


def test_one_pair_of_merged_creases_reads_as_one_pair():
    from origaknit.knit.stitching import pair_name

    assert pair_name("edge 24 + edge 25", "edge 27 + edge 72") == \
        "(edge 24 + edge 25) and (edge 27 + edge 72)"
    chart = origaknit.compile(square((0, 50, 100, 50, "M"), (0, 50.4, 100, 50.4, "M")), GAUGE)
    assert any(w.startswith("1 pair of parallel creases falls in the same") for w in
               chart.warnings)


# --- 9. layer and group names decide the assignment, after data-assignment ----------------

INKSCAPE = ('<svg xmlns="http://www.w3.org/2000/svg" '
            'xmlns:inkscape="http://www.inkscape.org/namespaces/inkscape" width="100mm" '
            'height="100mm" viewBox="0 0 100 100">'
            '<g inkscape:groupmode="layer" inkscape:label="Border"><rect width="100" '
            'height="100" stroke="#000" fill="none"/></g>'
            '<g inkscape:groupmode="layer" inkscape:label="Valley folds">'
            '<line id="h" x1="0" y1="50" x2="100" y2="50" stroke="#e6332a"/></g>'
            '<g inkscape:groupmode="layer" inkscape:label="MOUNTAINS"><g id="g7">'
            '<line id="d" x1="0" y1="0" x2="100" y2="100" stroke="blue"/></g>'
            '<line id="x" x1="100" y1="0" x2="0" y2="100" stroke="blue" data-assignment="V"/>'
            '</g></svg>')


def test_inkscape_layer_names_beat_the_colours_and_conflicts_are_reported(tmp_path):
    from origaknit.io import read_pattern

    pattern = read_pattern(write(tmp_path, "layers.svg", INKSCAPE))
    assigned = {c.source: c.assignment for c in pattern.creases}
    assert (assigned["line#h"], assigned["line#d"], assigned["line#x"]) == ("V", "M", "V")
    assert dict(pattern.reading.decided_by) == {"layer name": 6, "data-assignment": 1}
    conflict = [w for w in pattern.warnings if "layer or group name wins" in w]
    assert len(conflict) == 1 and "'MOUNTAINS' drawn #0000ff (a valley" in conflict[0]
    assert "#e6332a" not in conflict[0]  # a colour of no assignment conflicts with nothing


def test_illustrator_layer_ids_and_data_names(tmp_path):
    from origaknit.io import read_pattern

    body = ('<rect width="100" height="100" stroke="#000" fill="none"/>'
            '<g id="Valley_1_"><line x1="0" y1="50" x2="100" y2="50" stroke="red"/></g>'
            '<g id="Layer_3" data-name="Mountain folds"><line x1="50" y1="0" x2="50" y2="100" '
            'stroke="#333"/></g>'
            '<g id="mountains-and-valleys"><line x1="0" y1="0" x2="100" y2="100" '
            'stroke="red"/></g>')
    pattern = read_pattern(write(tmp_path, "ai.svg", svg(body)))
    assert [c.assignment for c in pattern.creases][-3:] == ["V", "M", "M"]  # two names: colour


def test_info_says_which_source_decided(tmp_path):
    result = run("info", str(write(tmp_path, "layers.svg", INKSCAPE)))
    assert "assigned by: layer name 6, data-assignment 1" in result.output


# --- 10. guide lines in printed diagrams ----------------------------------------------------

PRINTED = svg('<g stroke="#cccccc" stroke-width="0.2">'
              + "".join(f'<line x1="{v}" y1="0" x2="{v}" y2="100"/>'
                        f'<line x1="0" y1="{v}" x2="100" y2="{v}"/>' for v in (25, 50, 75))
              + '</g><g stroke="black" stroke-width="0.8" fill="none">'
              '<rect width="100" height="100" stroke-width="1.5"/>'
              '<line id="valley" x1="0" y1="50" x2="100" y2="50" stroke-dasharray="4 2"/>'
              '<line x1="0" y1="25" x2="100" y2="25"/><line x1="0" y1="75" x2="100" y2="75"/>'
              '<line id="hair" x1="25" y1="0" x2="25" y2="100" stroke="black" '
              'stroke-width="0.1"/></g>')


def test_print_ignores_guides_lighter_or_thinner_than_the_creases(tmp_path):
    path = write(tmp_path, "box-pleat.svg", PRINTED)
    chart = origaknit.compile(path, GAUGE, convention="print")
    from origaknit.io import read_pattern

    pattern = read_pattern(path, convention="print")
    letters = sorted(c.assignment for c in pattern.creases)
    assert letters == ["B"] * 4 + ["M", "M", "V"]  # the grid and the hairline are gone
    guides = [w for w in pattern.warnings if "guide line" in w]
    assert len(guides) == 1 and guides[0].startswith("7 guide line piece(s)")
    rows = {int(r) for r in np.nonzero(chart.stitches == "t")[0]}  # the valley's tucks stay
    assert rows


def test_print_keeps_a_uniform_diagram_whole(tmp_path):
    from origaknit.io import read_pattern

    body = ('<rect width="100" height="100" stroke="#444" fill="none"/>'
            '<line x1="0" y1="50" x2="100" y2="50" stroke="#444" stroke-dasharray="3"/>'
            '<line x1="50" y1="0" x2="50" y2="100" stroke="#444"/>')
    pattern = read_pattern(write(tmp_path, "plain.svg", svg(body)), convention="print")
    assert not any("guide" in w for w in pattern.warnings) and len(pattern.creases) == 6


# --- 11. needle numbers on the chart PNG; heavy lines keep 2-row symbols whole ------------

def test_needles_are_named_as_the_plan_places_the_chart():
    from origaknit.emit.png import _needle_labels, placement_for
    from origaknit.options import CompileOptions

    chart = origaknit.compile(BASE, GAUGE)
    centred = placement_for(chart)
    assert (centred.needle(1), centred.needle(48)) == ("R24", "L24")
    moved = placement_for(chart, CompileOptions(gauge=GAUGE, first_needle="R40"))
    assert (moved.needle(1), moved.needle(48)) == ("R40", "L8")
    labels = _needle_labels(centred, 48, 5, 20, lambda text: 7.0 * len(text))
    assert [centred.needle(s) for s in labels] == [
        "R24", "R20", "R15", "R10", "R5", "R1", "L1", "L5", "L10", "L15", "L20", "L24"]
    tight = _needle_labels(centred, 48, 5, 8, lambda text: 7.0 * len(text))
    assert len(tight) < len(labels)  # small cells: fewer labels, none overlapping


def test_the_heavy_row_line_does_not_cut_a_tuck_unit():
    """A horizontal valley whose tuck units sit on rows 10 and 11, across the heavy line."""
    import io

    from PIL import Image

    from origaknit.emit.png import COLOURS, HEAVY, render_png

    chart = origaknit.compile(square((0, 25.6, 100, 25.6, "V")), GAUGE)
    rows = sorted({int(r) for r in np.nonzero(chart.units == "1")[0]})
    assert rows == [9]  # lower cells on row 10 (index 9): the unit spans the 10|11 line
    image = Image.open(io.BytesIO(render_png(chart)))
    x0, y0, c, w, h = (int(v) for v in image.text["origaknit"].split(","))
    pixels = np.asarray(image.convert("RGB"))
    line_y = y0 + (h - 10) * c  # the boundary between rows 10 and 11
    inside = np.concatenate([pixels[line_y, x0 + j * c + 3: x0 + (j + 1) * c - 3]
                             for j in range(w)])  # each unit's width, off the column lines
    assert not np.all(inside == HEAVY, axis=-1).any()
    assert np.all(inside == COLOURS["tuck"], axis=-1).sum() > len(inside) // 3
    above = pixels[y0 + (h - 20) * c, x0 + 2: x0 + w * c - 2]  # no units there: heavy
    assert np.all(above == HEAVY, axis=-1).all()


# --- 12. the preview at true proportions; the chart at gauge proportions ------------------

def test_png_cells_at_gauge_proportions_read_back():
    import io

    from PIL import Image

    from origaknit.emit.png import render_png
    from origaknit.options import CompileOptions

    chart = origaknit.compile(BASE, GAUGE)
    image = Image.open(io.BytesIO(render_png(chart, options=CompileOptions(
        gauge=GAUGE, png_proportions="gauge"))))
    x0, y0, cw, w, h, ch = (int(v) for v in image.text["origaknit"].split(","))
    assert (cw, ch) == (14, 11)  # a row is 0.78 of a stitch at 3.2 x 4.1
    assert abs(w * cw / (h * ch) - 150.0 / 151.2) < 0.05  # the piece as knitted: square
    cells = np.asarray(image.convert("RGB"))[y0:y0 + h * ch, x0:x0 + w * cw]
    centre = cells[(h - 31) * ch + ch // 2, 24 * cw + cw // 2 - 3]  # row 31, stitch 25: purl
    assert tuple(centre) == (255, 214, 51)


def test_png_proportions_is_a_checked_option(tmp_path):
    bad = run("compile", str(BASE), "-g", GAUGE, "--png-proportions", "round", "-o",
              str(tmp_path))
    assert bad.exit_code == 2 and "--png-proportions must be square or gauge" in bad.output
    good = run("compile", str(BASE), "-g", GAUGE, "--png-proportions", "gauge", "-f",
               "png,preview", "-o", str(tmp_path))
    assert good.exit_code == 0


def test_the_preview_draws_a_square_sheet_square_with_flat_creases_in_the_key():
    import io

    from PIL import Image

    from origaknit.emit.preview import STYLE, legend, render_preview

    chart = origaknit.compile(square((0, 50, 100, 50, "V"), (0, 20, 100, 80, "F"),
                                     size=150.0), GAUGE)
    assert [words for _, words in legend(chart)] == ["valley", "flat", "border"]
    from origaknit.emit.png import render_png

    pixels = np.asarray(Image.open(io.BytesIO(render_preview(chart))).convert("RGB"))
    chart_width = Image.open(io.BytesIO(render_png(chart))).width
    left = pixels[:, : pixels.shape[1] - chart_width]
    black = np.all(left == STYLE["B"][0], axis=-1)
    ys, xs = np.nonzero(black[60:-50])  # the sheet's outline, below the key and above the bar
    assert abs((xs.max() - xs.min()) - (ys.max() - ys.min())) <= 3
    grey = np.all(left == STYLE["F"][0], axis=-1)
    assert grey[:60].any()  # the key's flat sample


# --- 13. the diff picture: was and now side by side, units outlined whole, a key ----------

def test_the_diff_picture_shows_was_and_now_and_keeps_units_whole(tmp_path):
    import io

    from PIL import Image

    from origaknit.analysis.chart_diff import compare
    from origaknit.emit.diff_png import OUTLINE, render_diff_png
    from origaknit.emit.png import COLOURS, render_image

    was = origaknit.compile(BASE, GAUGE)
    rules = write(tmp_path, "alternate.yaml", "tuck: {needles: alternate}\n")
    now = origaknit.compile(BASE, GAUGE, rules=str(rules))
    diff = compare(was, now)
    single, (x0, y0, c, w, h) = render_image(was, "a note")  # as each panel is drawn
    picture = np.asarray(Image.open(io.BytesIO(render_diff_png(diff))).convert("RGB"))
    assert picture.shape[1] == 2 * single.width + 24
    right = single.width + 24  # the "now" panel's left edge
    # stitch 2 lost its tuck unit (rows 31-32): tuck in the was panel, knit in the now panel
    row31, stitch2 = y0 + (h - 31) * c + c // 2, x0 + c + 3  # beside the tuck's loop
    assert tuple(picture[row31, stitch2]) == COLOURS["tuck"]
    assert tuple(picture[row31, right + stitch2]) == COLOURS["knit"]
    # the outline goes round the unit, never between its two cells
    between = y0 + (h - 31) * c  # the line between rows 31 and 32
    for left in (0, right):
        assert tuple(picture[between, left + stitch2]) != OUTLINE
        assert tuple(picture[y0 + (h - 32) * c + 1, left + stitch2]) == OUTLINE  # unit's top
    # the key shows the outline
    assert np.all(picture[-40:] == OUTLINE, axis=-1).any()
