"""A newcomer's first hour: charts that keep too little of their pattern say so (and fail under
--strict), output that reads, refusals that point at the fix."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

import origaknit
from origaknit.cli import main
from origaknit.knit.fidelity import MIN_KEPT, TARGET_KEPT

from conftest import GAUGE, PATTERNS

BASE = str(PATTERNS / "preliminary-base.svg")


def run(*args: str, cwd: Path | None = None):
    import os

    old = os.getcwd()
    if cwd is not None:
        os.chdir(cwd)
    try:
        return CliRunner().invoke(main, list(args), catch_exceptions=False)
    finally:
        os.chdir(old)


def maze_svg(size: int = 12) -> str:
    """A maze-like drawing of 1 mm walls on a ``size`` mm sheet: far finer than a stitch."""
    walls = []
    for i in range(1, size):
        for j in range(size):
            colour = "#ff0000" if (i * j) % 2 else "#0000ff"
            if (i + j) % 3 == 0:
                walls.append(f'<line x1="{j}" y1="{i}" x2="{j + 1}" y2="{i}" stroke="{colour}"/>')
            elif (i + j) % 3 == 1:
                walls.append(f'<line x1="{i}" y1="{j}" x2="{i}" y2="{j + 1}" stroke="{colour}"/>')
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}mm" height="{size}mm" '
            f'viewBox="0 0 {size} {size}"><path d="M0 0H{size}V{size}H0Z" stroke="#000000" '
            f'fill="none"/>{"".join(walls)}</svg>')


@pytest.fixture
def maze(tmp_path: Path) -> Path:
    path = tmp_path / "maze.svg"
    path.write_text(maze_svg(), encoding="utf-8")
    return path


def kept_warning(warnings) -> str:
    found = [w for w in warnings if "too little to fold as the pattern" in w]
    assert len(found) == 1, warnings
    return found[0]


def test_a_maze_finer_than_a_stitch_warns_with_a_computed_width(maze):
    chart = origaknit.compile(maze, GAUGE)
    assert not chart.fidelity.faithful and chart.fidelity.kept < MIN_KEPT
    text = kept_warning(chart.warnings)
    assert f"at {GAUGE} and 12 mm wide the chart keeps" in text
    width = float(re.search(r"at --width-mm ([\d.]+) it would keep (\d+)%", text).group(1))
    share = int(re.search(r"it would keep (\d+)%", text).group(1))
    # the width quoted is measured, not guessed: compiled there, the chart keeps that share
    wider = origaknit.compile(maze, GAUGE, width_mm=width)
    assert wider.fidelity.kept >= TARGET_KEPT and round(wider.fidelity.kept * 100) == share
    assert not [w for w in wider.warnings if "too little" in w]


def test_shipped_patterns_keep_their_creases():
    for path in sorted(PATTERNS.glob("*.svg")) + sorted((PATTERNS / "library").glob("*.svg")):
        chart = origaknit.compile(path, GAUGE)
        assert chart.fidelity.faithful, (path, chart.fidelity)


def test_a_fine_grid_gets_a_wider_sheet_or_the_widest_the_bed_takes():
    from origaknit.tools.generate import generate

    fine = generate("miura-ori", cells_x=40, cells_y=8, cell_width=2, cell_height=2)
    text = kept_warning(origaknit.compile(fine, GAUGE, width_mm=30).warnings)
    assert re.search(r"; at --width-mm \d+ it would keep \d+%", text), text
    finest = generate("miura-ori", cells_x=100, cells_y=4, cell_width=2, cell_height=2)
    text = kept_warning(origaknit.compile(finest, GAUGE, width_mm=100).warnings)
    assert "even at --width-mm 626, the widest the sk840's 200 needles take, it would keep" \
        in text and text.endswith("simplify the pattern or knit a part of it")


def test_compile_warns_and_strict_fails(maze, tmp_path):
    out = tmp_path / "out"
    result = run("compile", str(maze), "-g", GAUGE, "-o", str(out), "-f", "json")
    assert result.exit_code == 0, result.output
    assert "too little to fold as the pattern" in result.output
    assert "pattern kept: keeps" in result.output
    strict = run("compile", str(maze), "-g", GAUGE, "-o", str(out), "-f", "json", "--strict")
    assert strict.exit_code == 1
    assert "keeps too little of its pattern (--strict" in strict.output


def test_strict_in_the_project_file(maze, tmp_path):
    (tmp_path / "origaknit.yaml").write_text(f"gauge: {GAUGE}\nstrict: true\n")
    result = run("compile", str(maze), "-o", str(tmp_path / "out"), "-f", "json")
    assert result.exit_code == 1
    assert run("compile", str(maze), "-o", str(tmp_path / "out"), "-f", "json",
               "--no-strict").exit_code == 0


def test_the_batch_table_shows_what_the_chart_keeps(maze, tmp_path):
    result = run("compile", str(maze), BASE, "-g", GAUGE, "-o", str(tmp_path / "out"),
                 "-f", "json", "-j", "1")
    assert result.exit_code == 0, result.output
    line = next(x for x in result.output.splitlines() if x.startswith(str(maze)) and "x" in x
                and "warning" not in x)
    assert re.search(r"keeps \d+%$", line), line
    assert re.search(r"preliminary-base.svg .* ok$", result.output, re.M)
    assert "1 keeping too little of the pattern" in result.output


def test_check_update_warns_of_a_noisy_golden_and_strict_refuses_it(maze, tmp_path):
    golden = tmp_path / "golden"
    result = run("check", str(golden), str(maze), "-g", GAUGE, "--update")
    assert result.exit_code == 0, result.output
    assert "golden stores it as it is" in result.output
    assert (golden / "maze.chart.json").is_file()
    plain = run("check", str(golden), str(maze), "-g", GAUGE)
    assert plain.exit_code == 0 and "keeps" in plain.output
    strict = run("check", str(golden), str(maze), "-g", GAUGE, "--strict")
    assert strict.exit_code == 1 and "1 keeping too little (--strict)" in strict.output
    other = tmp_path / "other"
    refused = run("check", str(other), str(maze), "-g", GAUGE, "--update", "--strict")
    assert refused.exit_code == 1 and "golden not stored" in refused.output
    assert not (other / "maze.chart.json").exists()


def grid_of_mountains(lines: int = 40, size: float = 100.0) -> str:
    """Mountains only, crossing at every vertex: each vertex breaks Maekawa."""
    step = size / (lines + 1)
    body = "".join(
        f'<line x1="{k * step}" y1="0" x2="{k * step}" y2="{size}" stroke="#ff0000"/>'
        f'<line x1="0" y1="{k * step}" x2="{size}" y2="{k * step}" stroke="#ff0000"/>'
        for k in range(1, lines + 1))
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{size}mm" height="{size}mm" '
            f'viewBox="0 0 {size} {size}"><path d="M0 0H{size}V{size}H0Z" stroke="#000000" '
            f'fill="none"/>{body}</svg>')


def test_lint_groups_thousands_of_findings_into_a_few_lines(tmp_path):
    path = tmp_path / "grid.svg"
    path.write_text(grid_of_mountains(), encoding="utf-8")
    result = run("lint", str(path))
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert len(lines) <= 30, result.output
    assert f"{path}: warning: maekawa: 1,600 findings" in lines
    assert "  ... and 1,597 more (-v lists them all)" in lines
    assert lines[-1] == "lint: 1 file, 0 errors, 1,600 warnings in 1 check"
    assert len(run("lint", str(path), "-v").output.splitlines()) == 1 + 1600 + 1
    assert run("lint", str(path), "-q").output == ""


def test_lint_quiet_keeps_the_errors(tmp_path):
    bad = tmp_path / "x.svg"
    bad.write_text("<svg")
    result = run("lint", str(bad), BASE, "-q")
    assert result.exit_code == 1
    assert result.output.startswith(f"{bad}: error: ") and result.output.count("\n") == 1


@pytest.mark.parametrize("command", [["compile", BASE, "-g", GAUGE], ["lint", BASE]])
def test_quiet_and_verbose_together_are_a_usage_error(command):
    result = run(*command, "-q", "-v")
    assert result.exit_code == 2 and "give -q or -v, not both" in result.output


MIURA = str(PATTERNS / "library" / "miura-ori.svg")
KRESLING = str(PATTERNS / "library" / "kresling.svg")


def test_instructions_come_with_the_selection_files_they_name(tmp_path):
    result = run("compile", MIURA, "-g", GAUGE, "-f", "instructions", "-o", str(tmp_path))
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "miura-ori.ec1.svg", "miura-ori.instructions.md", "miura-ori.needles.png"]
    page = (tmp_path / "miura-ori.instructions.md").read_text()
    assert "`miura-ori.needles.png`" in page and "`miura-ori.ec1.svg`" in page
    assert "not written" not in page


def test_a_named_selection_file_that_cannot_be_made_is_marked_not_written(tmp_path):
    result = run("compile", KRESLING, "-g", GAUGE, "-f", "instructions", "-o", str(tmp_path),
                 "--yarns", "laid-in")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "kresling.instructions.md", "kresling.needles.png"]
    page = (tmp_path / "kresling.instructions.md").read_text()
    assert "(`kresling.ec1.svg`; not written: the tuck selection does not repeat" in page
    assert "ec1.svg, which the instructions name, not written:" in result.output
    # asked for by name beside the instructions, the needles image is its route: exit 0
    both = run("compile", KRESLING, "-g", GAUGE, "-f", "instructions,ec1", "-o",
               str(tmp_path / "both"), "--yarns", "laid-in")
    assert both.exit_code == 0 and "ec1 not written" in both.output


def test_instructions_without_tuck_rows_name_no_selection_file(tmp_path):
    result = run("compile", str(PATTERNS / "vertical-valley.svg"), "-g", GAUGE, "-f",
                 "instructions", "-o", str(tmp_path))
    assert result.exit_code == 0
    assert [p.name for p in tmp_path.iterdir()] == ["vertical-valley.instructions.md"]


def test_a_misspelt_folder_is_no_such_file_even_with_a_project_gauge(tmp_path):
    folder = tmp_path / "patterns"
    folder.mkdir()
    (folder / "x.svg").write_text(Path(BASE).read_text())
    (folder / "origaknit.yaml").write_text(f"gauge: {GAUGE}\n")
    result = run("compile", "patern/x.svg", "-o", "out", cwd=tmp_path)
    assert result.exit_code == 1
    assert result.output == "origaknit: error: patern/x.svg: no such file\n"
    assert run("compile", "patterns/x.svg", "-o", "out", cwd=tmp_path).exit_code == 0


def test_a_project_pattern_key_matching_no_file_is_a_warning(tmp_path):
    folder = tmp_path / "patterns"
    (folder / "fold").mkdir(parents=True)
    (folder / "x.svg").write_text(Path(BASE).read_text())
    (folder / "origaknit.yaml").write_text(
        f"gauge: {GAUGE}\npatterns:\n  x.svg: {{width-mm: 120}}\n  y.svg: {{width-mm: 90}}\n"
        "  'fold/*.fold': {fusible: false}\n  '*.svg': {fusible: true}\n")
    result = run("compile", "patterns/x.svg", "-o", "out", "-f", "json", cwd=tmp_path)
    assert result.exit_code == 0, result.output
    warnings = [line for line in result.output.splitlines() if "matches no pattern file" in line]
    assert [w.split("patterns: ")[1].split(" ")[0] for w in warnings] == ["'y.svg'",
                                                                         "'fold/*.fold'"]
    quiet = run("compile", "patterns/x.svg", "-o", "out", "-f", "json", "-q", cwd=tmp_path)
    assert quiet.output == ""


def test_explain_prints_stitch_yarn_creases_and_rule():
    result = run("explain", BASE, "31", "25", "-g", GAUGE)
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == "row 31, stitch 25: purl"
    assert lines[1] == "  yarn: main yarn only"
    assert lines[2] == "  crease: line#vertical (valley)"
    assert lines[3].startswith("  creases meeting here: line#diagonal-1 (mountain)")
    assert lines[4] == ("  rule: a vertical valley takes purl (stitches.vertical.V in the "
                        "rule table)")
    panel = run("explain", BASE, "2", "3", "-g", GAUGE).output
    assert "crease: none; a panel cell" in panel


def test_explain_on_a_chart_file_names_its_crease_and_rule(tmp_path):
    """The chart file carries its creases: explaining a cell of it reads as explaining the
    pattern; a chart file without them (written before they were) says the crease is
    unknown rather than calling a purl cell a panel."""
    import json

    assert run("compile", BASE, "-g", GAUGE, "-o", str(tmp_path), "-f", "json").exit_code == 0
    chart = str(tmp_path / "preliminary-base.chart.json")
    result = run("explain", chart, "31", "25")
    assert result.exit_code == 0
    assert "row 31, stitch 25: purl" in result.output
    assert "crease: line#vertical (valley)" in result.output
    assert "rule: a vertical valley takes purl" in result.output
    assert result.output == run("explain", BASE, "31", "25", "-g", GAUGE).output
    doc = json.loads(Path(chart).read_text(encoding="utf-8"))
    del doc["creases"]
    old = tmp_path / "old.chart.json"
    old.write_text(json.dumps(doc), encoding="utf-8")
    result = run("explain", str(old), "31", "25")
    assert "crease: unknown: a chart read back from its JSON file" in result.output
    assert "panel" not in result.output
    from origaknit.knit.chart import read_chart

    text = read_chart(old).explain(31, 25)
    assert "panel" not in text and "unknown" in text
    outside = run("explain", chart, "99", "1")
    assert outside.exit_code == 2 and "outside the 48 x 62 chart" in outside.output
    with_gauge = run("explain", chart, "1", "1", "-g", GAUGE)
    assert with_gauge.exit_code == 2 and "applies to a pattern file" in with_gauge.output


CORPUS = Path(__file__).resolve().parent / "corpus"


def test_info_describes_a_file_of_unknown_colours_and_names_the_convention():
    result = run("info", str(CORPUS / "origaknit" / "rabbit-ear-export.svg"))
    assert result.exit_code == 0, result.output
    assert "  format: SVG, convention rabbit-ear" in result.output
    assert "compile refuses it with convention origaknit: unknown stroke colour(s)" in \
        result.output
    assert "  reads with --convention rabbit-ear (described above)" in result.output
    assert "creases: 4 border" in result.output


def test_info_describes_an_inner_cut_and_the_convention_without_it():
    import json

    path = str(CORPUS / "flat-folder" / "triangle_pleats_unassigned.svg")
    result = run("info", path, "--convention", "origami-simulator")
    assert result.exit_code == 0, result.output
    assert "creases: 3 border, 9 cut" in result.output
    assert "compile refuses it with convention origami-simulator: cut (C) inside the sheet" in \
        result.output
    assert result.output.rstrip().endswith("reads with --convention flat-folder")
    (doc,) = json.loads(run("info", path, "--json").output)
    assert doc["refused"]["fix"] == "--convention flat-folder"


@pytest.fixture
def project_tree(tmp_path: Path) -> Path:
    """A repository with patterns/ (one subfolder) and goldens made by
    ``check golden patterns -r``."""
    (tmp_path / "patterns" / "fold").mkdir(parents=True)
    for name in ("preliminary-base.svg", "slash-valley.svg"):
        (tmp_path / "patterns" / name).write_text((PATTERNS / name).read_text())
    (tmp_path / "patterns" / "fold" / "slash-valley.fold").write_text(
        (PATTERNS / "fold" / "slash-valley.fold").read_text())
    made = run("check", "golden", "patterns", "-r", "-g", GAUGE, "--update", cwd=tmp_path)
    assert made.exit_code == 0, made.output
    return tmp_path


def test_check_where_no_golden_matches_says_what_they_look_made_from(project_tree):
    result = run("check", "golden", "-g", GAUGE, cwd=project_tree)
    assert result.exit_code == 1
    assert ("the goldens look made from `check golden patterns -r` (the same patterns, "
            "checked from another folder)") in result.output
    inside = run("check", "../golden", "-g", GAUGE, cwd=project_tree / "patterns")
    assert "the goldens look made from `check golden patterns -r`" not in inside.output
    assert run("check", "golden", "patterns", "-r", "-g", GAUGE,
               cwd=project_tree).output.endswith("check: 3 same\n")


def test_prune_refuses_to_remove_every_golden_without_force(project_tree):
    golden = project_tree / "golden"
    before = sorted(p.relative_to(golden).as_posix() for p in golden.rglob("*.chart.json"))
    result = run("check", "golden", "-g", GAUGE, "--update", "--prune", cwd=project_tree)
    assert result.exit_code == 2
    assert "--prune would remove every golden in golden (3)" in result.output
    assert "`check golden patterns -r`" in result.output and "--force" in result.output
    assert sorted(p.relative_to(golden).as_posix() for p in golden.rglob("*.chart.json")) == \
        before
    forced = run("check", "golden", "-g", GAUGE, "--update", "--prune", "--force",
                 cwd=project_tree)
    assert forced.exit_code == 0 and "removed" in forced.output
    assert run("check", "golden", "-g", GAUGE, "--force", cwd=project_tree).exit_code == 2


def test_the_curve_warning_says_what_is_knitted():
    from origaknit.io import read_pattern

    pattern = read_pattern(CORPUS / "origami-simulator" / "wavy_pleats.svg",
                           convention="origami-simulator")
    (warning,) = [w for w in pattern.warnings if "curves flattened" in w]
    assert "each piece is knitted as a straight stitch line" in warning
    assert "cannot be knitted" not in warning


def test_a_plain_diff_picture_names_charts_a_and_b_not_a_golden(tmp_path, monkeypatch):
    import origaknit.emit.diff_png as diff_png

    for name in ("slash-valley", "slash-mountain"):
        assert run("compile", str(PATTERNS / f"{name}.svg"), "-g", GAUGE, "-o", str(tmp_path),
                   "-f", "json").exit_code == 0
    seen = []
    real = diff_png.render_diff_png

    def spy(diff, names=("A", "B")):
        seen.append(diff_png.titles(diff, names))
        return real(diff, names)

    monkeypatch.setattr(diff_png, "render_diff_png", spy)
    result = run("diff", str(tmp_path / "slash-valley.chart.json"),
                 str(tmp_path / "slash-mountain.chart.json"), "--png", str(tmp_path / "d.png"))
    assert result.exit_code == 1 and (tmp_path / "d.png").is_file()
    ((a, b),) = seen
    assert a.startswith("A (slash-valley.chart.json): ") and "golden" not in a + b
    assert b.startswith("B (slash-mountain.chart.json): ")
    assert diff_png.GOLDEN_NAMES[0] == "was (the golden chart)"


def test_a_run_that_writes_no_file_says_wrote_nothing(tmp_path):
    result = run("compile", str(PATTERNS / "vertical-valley.svg"), "-g", GAUGE, "-f", "needles",
                 "-o", str(tmp_path))
    assert result.exit_code == 1
    assert "  wrote nothing\n" in result.output
    assert not re.search(r"wrote\s*$", result.output, re.M)


@pytest.mark.parametrize("args, hint", [
    (["-f", "instrucions"], "unknown format instrucions (did you mean 'instructions'?)"),
    (["--convention", "rabit-ear"], "(did you mean 'rabbit-ear'?)"),
    (["--machine", "sk480"], "unknown machine 'sk480' (did you mean 'sk840'?)"),
    (["--vbed", "kniterat", "-f", "knitout"], "(did you mean 'kniterate'?)"),
])
def test_misspelt_names_say_did_you_mean(args, hint, tmp_path):
    result = run("compile", BASE, "-g", GAUGE, "-o", str(tmp_path), *args)
    assert result.exit_code == 2 and hint in result.output
    assert result.output.count("\n") == 1


def test_a_name_close_to_nothing_gets_no_guess():
    result = run("compile", BASE, "-g", GAUGE, "--machine", "brother")
    assert result.exit_code == 2 and "did you mean" not in result.output


def _commands(group, path=()):
    import click

    for name, command in sorted(group.commands.items()):
        if isinstance(command, click.Group):
            yield from _commands(command, (*path, name))
        else:
            yield (*path, name), command


def test_every_option_of_every_command_has_help_text():
    import click

    missing = [f"{' '.join(path)} {'/'.join(p.opts)}"
               for path, command in _commands(main) for p in command.params
               if isinstance(p, click.Option) and not p.hidden and not (p.help or "").strip()]
    assert missing == []
    assert len(list(_commands(main))) >= 10


@pytest.mark.parametrize("option", [["--orient", "90"], ["--flip"], ["-f", "json"]])
def test_orient_refuses_the_options_it_would_ignore(option):
    result = run("orient", BASE, "-g", GAUGE, *option)
    assert result.exit_code == 2
    assert "is not an orient option" in result.output and result.output.count("\n") == 1


def test_shell_completion_as_the_readme_documents_it():
    readme = (Path(__file__).resolve().parent.parent / "README.md").read_text()
    assert 'eval "$(_ORIGAKNIT_COMPLETE=bash_source origaknit)"' in readme
    script = CliRunner().invoke(main, [], prog_name="origaknit",
                                env={"_ORIGAKNIT_COMPLETE": "bash_source"})
    assert script.exit_code == 0 and "_origaknit_completion()" in script.output
    words = CliRunner().invoke(main, [], prog_name="origaknit",
                               env={"_ORIGAKNIT_COMPLETE": "bash_complete",
                                    "COMP_WORDS": "origaknit expl", "COMP_CWORD": "1"})
    assert "explain" in words.output


def test_the_knitting_page_comes_with_the_selection_files_it_names(tmp_path):
    result = run("compile", KRESLING, "-g", GAUGE, "-f", "html", "-o", str(tmp_path),
                 "--yarns", "laid-in")
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "kresling.knit.html", "kresling.needles.png"]
    page = (tmp_path / "kresling.knit.html").read_text()
    assert "kresling.ec1.svg" in page and "not written: the tuck selection" in page
