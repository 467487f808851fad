"""Issue 18, the text a knitter reads: the gauge swatch (item 9), the finish order (item 10),
the unavailable AYAB route, the EC1 sheet's pattern-width note, and ec1 refused beside a
written needles image."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

import origaknit
from origaknit.cli import main
from origaknit.emit.instructions import render_instructions
from origaknit.machine.plan import build_plan
from origaknit.machine.profile import load_machine

from conftest import GAUGE, PATTERNS

BASE = PATTERNS / "preliminary-base.svg"


def run(*args: str):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def instructions(pattern=BASE, machine: str = "sk840") -> str:
    chart = origaknit.compile(pattern, GAUGE)
    return render_instructions(build_plan(chart, machine))


# --- AYAB: not a route, said in one line from the profile's data ---------------------------

def test_ayab_is_not_offered_as_a_route_and_the_instructions_say_why():
    for key in ("sk840", "sk840-noribber"):
        machine = load_machine(key)
        assert not any("AYAB" in r.name or "silverduino" in r.name for r in machine.routes)
        (ayab,) = machine.unavailable_routes
        assert ayab.name == "AYAB" and "ayab-hardware issue 75" in ayab.source
    text = instructions()
    selection = text.split("## Needle selection", 1)[1].split("\n## ", 1)[0]
    lines = [line for line in selection.splitlines() if "AYAB" in line]
    assert len(lines) == 1
    assert lines[0].startswith("- AYAB does not drive Silver Reed machines yet")
    assert "silverduino" in lines[0] and "not offered" in lines[0]
    assert "**AYAB" not in text and "AYAB Start needle" not in text
    # a punchcard machine has no electronic route to look for
    assert load_machine("sk280").unavailable_routes == ()


# --- the EC1 sheet carries the pattern-width note the instructions refer to ----------------

def test_the_ec1_sheet_prints_the_pattern_width_to_set(tmp_path):
    import re

    from origaknit.emit.cards import read_card_svg, render_card
    from origaknit.machine.profile import load_card

    chart = origaknit.compile(BASE, GAUGE)
    plan = build_plan(chart)
    svg = render_card(plan, "ec1", text=False).decode()
    texts = re.findall(r"<text [^>]*>([^<]*)</text>", svg)
    assert f"set the reader's pattern width to {chart.width} stitches" in texts
    assert "set the pattern width the sheet's note gives" in render_instructions(plan)
    # the notes are not read back as rows or squares
    grid = read_card_svg(svg, load_card("ec1"))
    assert len(grid) == sum(p.carriage == "main" for p in plan.passes)


# --- ec1 refused beside a written needles image: one line why, exit 0 ----------------------

KRESLING = PATTERNS / "library" / "kresling.svg"


def test_ec1_refused_beside_a_written_needles_image_is_a_note_and_exit_0(tmp_path):
    out = tmp_path / "out"
    # laid in on the main carriage, Kresling's tuck rows read the selection: the needles
    # image is written, and its 67 stitches do not repeat within an EC1 sheet's 60
    result = run("compile", KRESLING, "-g", GAUGE, "-f", "instructions,plan,needles,ec1",
                 "-o", out, "--yarns", "laid-in")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == [
        "kresling.instructions.md", "kresling.needles.png", "kresling.plan.json"]
    notes = [line for line in result.output.splitlines() if "ec1 not written" in line]
    assert len(notes) == 1 and notes[0].startswith(f"origaknit: note: {KRESLING}: ")
    assert "needs a period of at most 60" in notes[0]
    assert notes[0].endswith("needles written instead")
    assert "not written (asked for)" not in result.output and "error" not in result.output
    # nothing usable for the selection written: still exit 1 (with the instructions, the
    # needles image they name comes along and is that route)
    alone = run("compile", KRESLING, "-g", GAUGE, "-f", "json,ec1", "-o",
                tmp_path / "alone", "--yarns", "laid-in")
    assert alone.exit_code == 1
    assert "not written (asked for): ec1 (" in alone.output
    # in a batch table, the status says what was left out
    batch = run("compile", KRESLING, BASE, "-g", GAUGE, "-f", "needles,ec1", "-o",
                tmp_path / "batch", "--yarns", "laid-in")
    assert batch.exit_code == 0, batch.output
    assert any(line.startswith(str(KRESLING)) and line.endswith("ok, no ec1")
               for line in batch.output.splitlines())
    assert "2 compiled, 0 failed" in batch.output


def test_a_punchcard_refused_beside_a_needles_image_no_route_reads_still_fails(tmp_path):
    # the sk280's only route is its card reader: its needles image is no route
    result = run("compile", BASE, "-g", GAUGE, "-f", "needles,punchcard", "-o", tmp_path,
                 "--machine", "sk280")
    assert result.exit_code == 1
    assert "not written (asked for): punchcard (" in result.output


# --- item 10: the finish order, and heat-setting as a method -------------------------------

def test_the_finish_hangs_the_loops_before_the_ravel_cord_comes_out():
    text = instructions()
    finish = text.split("## Finish", 1)[1]
    step = next(line for line in finish.splitlines() if "ravel cord" in line)
    hang = step.index("picking up the sinker loops of the first main-yarn row")
    pull = step.index("pull the ravel cord out")
    bind = step.index("cast those loops off")
    assert hang < pull < bind
    assert "purl side facing you" in step and "the first row, L24-R24" in step


def test_heat_setting_is_a_method_with_a_ladder_tried_on_the_swatch():
    text = instructions()
    (line,) = [line for line in text.splitlines() if line.startswith("- Heat-set")]
    assert "press cloth" in line and "no steam" in line and "pressure" in line
    assert "start at 85 C and step it up 10 C at a time" in line
    assert "the lowest that sets the panels" in line and "on the panel swatch first" in line
    assert "[unverified: swatch first]" in line
    assert "85 C for 60 s" not in text


# --- item 9: the gauge swatches ----------------------------------------------------------

def test_the_swatch_command_plans_a_panel_swatch_on_the_ag24_and_a_crease_swatch(tmp_path):
    import json

    from origaknit.machine.bed import replay

    result = run("swatch", "-o", tmp_path, "--tension", "5", "--crease-tension", "4")
    assert result.exit_code == 0, result.output
    panel = json.loads((tmp_path / "gauge-swatch-panel.plan.json").read_text())
    crease = json.loads((tmp_path / "gauge-swatch-crease.plan.json").read_text())
    for doc in (panel, crease):
        assert doc["size"] == {"stitches": 70, "rows": 104} and replay(doc).ok
    # the panel swatch is knitted as the panels are: on the AG24, main + fusible laid in the
    # hooks each row, at its own Stitch Dial
    assert {p["carriage"] for p in panel["passes"]} == {"intarsia"}
    assert {b["yarn"] for p in panel["passes"] for b in p["blocks"]} == {"main+fusible"}
    assert panel["tension"] == "5"
    # the crease swatch: main yarn alone, on the main carriage, at its own Stitch Dial
    assert {(p["carriage"], p["yarn"]) for p in crease["passes"]} == {("main", "main")}
    assert crease["tension"] == "4"
    text = (tmp_path / "gauge-swatch-panel.instructions.md").read_text()
    measuring = text.split("## Measuring the gauge", 1)[1]
    assert "knitted with the AG24 intarsia carriage as the panels are" in measuring
    assert "Do not steam it and do not iron it" in measuring and "steam it if" not in text
    # the manual's 40 stitches x 60 rows: markers on the 21st needles either side of 0,
    # contrast rows 21-22 and 83-84
    assert "L21 and R21" in measuring and "rows 21-22 and 83-84 in contrast yarn" in measuring
    assert "--stitches 40 --rows 60" in measuring and "--tension 5" in measuring
    assert "Only after measuring, find the heat-setting temperature" in measuring
    assert "Heat-set the fusible" not in text
    crease_text = (tmp_path / "gauge-swatch-crease.instructions.md").read_text()
    assert "the crease yarn (main yarn alone), knitted with the main carriage" in crease_text
    assert "--tension 4" in crease_text and "Do not steam it" in crease_text


def test_the_measuring_area_is_the_manuals_and_sits_inside_any_swatch_size():
    import pytest

    from origaknit.errors import UsageError
    from origaknit.tools.swatch import gauge_swatch

    swatch = gauge_swatch()
    (s0, s1), (r0, r1) = swatch.measure
    assert s1 - s0 - 1 == 40 and r1 - (r0 + 2) == 60 and swatch.marker_row == 52
    small = gauge_swatch(50, 72)
    (s0, s1), (r0, r1) = small.measure
    assert s0 > 4 and s1 <= 50 - 4 and r0 > 4 and r1 + 1 <= 72 - 4
    with pytest.raises(UsageError, match="40 x 60 measuring area"):
        gauge_swatch(49, 104)


def test_gauge_still_turns_the_manuals_counts_into_a_gauge():
    result = run("gauge", "--stitches", 40, "--rows", 60, "--width-cm", 12.5,
                 "--height-cm", 14.6, "--tension", 5)
    assert result.exit_code == 0 and "--gauge 3.2x4.11 --tension 5" in result.output


def test_a_needles_image_nothing_reads_is_not_written(tmp_path):
    # by intarsia Kresling's inner tucks are all on AG24 rows and its main-carriage rows
    # tuck only at the end needles, which knit: an all-black image would select nothing
    result = run("compile", KRESLING, "-g", GAUGE, "-f", "needles", "-o", tmp_path,
                 "--yarns", "intarsia")
    assert result.exit_code == 1
    assert "not written (asked for): needles (the only tucks on main-carriage rows are at " \
           "the end needles" in result.output
    assert not (tmp_path / "kresling.needles.png").exists()
    # a chart whose tuck rows are all on the AG24 says how to have them selected
    from origaknit.machine.selection import SelectionError, selection_image

    chart = origaknit.compile(PATTERNS / "vertical-mountain.svg", GAUGE)
    with pytest.raises(SelectionError, match="--yarns laid-in"):
        selection_image(build_plan(chart, yarns="intarsia"))
