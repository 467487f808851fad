"""Batch compiles, project files, and golden-chart checks, as a lab's CI would run them."""

import json
import shutil

import pytest
from click.testing import CliRunner
from PIL import Image

from origaknit.cli import main

from conftest import PATTERNS, write


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


@pytest.fixture
def library(tmp_path):
    """A pattern folder mixing good, bad and nested files."""
    root = tmp_path / "lib"
    (root / "nested" / "deeper").mkdir(parents=True)
    shutil.copy(PATTERNS / "horizontal-mountain.svg", root / "b-horizontal.svg")
    shutil.copy(PATTERNS / "vertical-valley.svg", root / "nested" / "a-vertical.svg")
    shutil.copy(PATTERNS / "fold" / "slash-valley.fold", root / "nested" / "deeper" / "slash.fold")
    write(root, "a-broken.svg", "<svg><line")
    write(root, "notes.txt", "not a pattern")
    return root


def files(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())


def test_folder_batch_mirrors_the_tree_reports_and_fails(library, tmp_path):
    out = tmp_path / "out"
    result = run("compile", library, "-r", "-g", "3.2x4.1", "-o", out, "-j", "1",
                 "--format", "json")
    assert result.exit_code == 1
    assert files(out) == ["b-horizontal.chart.json", "nested/a-vertical.chart.json",
                          "nested/deeper/slash.chart.json"]
    lines = result.output.splitlines()
    assert any("a-broken.svg: malformed SVG" in ln for ln in lines)
    table = [ln for ln in lines if ln.startswith(str(library))]
    assert [ln.split()[0].rsplit("/", 1)[-1] for ln in table] == [
        "a-broken.svg", "b-horizontal.svg", "a-vertical.svg", "slash.fold"]
    assert table[0].split()[-1] == "failed" and table[1].split()[-1] == "ok"
    assert "3 compiled, 1 failed" in result.output


def test_without_recursion_only_the_top_folder(library, tmp_path):
    result = run("compile", library, "-g", "3.2x4.1", "-o", tmp_path / "out", "-f", "json")
    assert files(tmp_path / "out") == ["b-horizontal.chart.json"]
    assert result.exit_code == 1  # a-broken.svg


def test_fail_fast_stops_the_batch(library, tmp_path):
    result = run("compile", library, "-r", "-g", "3.2x4.1", "-o", tmp_path / "out", "-j", "1",
                 "--fail-fast", "-f", "json")
    assert result.exit_code == 1
    assert not (tmp_path / "out").exists() or files(tmp_path / "out") == []
    assert "3 not tried" in result.output


def test_globs_are_expanded(library, tmp_path):
    result = run("compile", str(library / "**" / "*.svg"), "-g", "3.2x4.1", "-o",
                 tmp_path / "out", "-f", "json")
    assert files(tmp_path / "out") == ["b-horizontal.chart.json", "nested/a-vertical.chart.json"]
    assert result.exit_code == 1


def test_serial_and_parallel_runs_write_identical_bytes(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    assert run("compile", PATTERNS, "-r", "-g", "3.2x4.1", "-o", a, "-j", "1").exit_code == 0
    assert run("compile", PATTERNS, "-r", "-g", "3.2x4.1", "-o", b, "-j", "2").exit_code == 0
    assert files(a) == files(b) and len(files(a)) == 66  # 22 patterns x 3 outputs
    for name in files(a):
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_two_inputs_writing_one_name_are_refused_before_compiling(tmp_path):
    shutil.copy(PATTERNS / "slash-valley.svg", tmp_path / "x.svg")
    shutil.copy(PATTERNS / "fold" / "slash-valley.fold", tmp_path / "x.fold")
    result = run("compile", tmp_path, "-g", "3.2x4.1", "-o", tmp_path / "out")
    assert result.exit_code == 2
    assert "x.fold" in result.output and "x.svg" in result.output
    assert not (tmp_path / "out").exists()


def test_project_file_defaults_overrides_and_command_line(tmp_path):
    shutil.copy(PATTERNS / "horizontal-mountain.svg", tmp_path / "h.svg")
    shutil.copy(PATTERNS / "vertical-valley.svg", tmp_path / "v.svg")
    write(tmp_path, "origaknit.yaml",
          "gauge: 2x2\nformat: [json]\npatterns:\n  v.svg: {width-mm: 50}\n")
    out = tmp_path / "out"
    result = run("compile", tmp_path, "-o", out)
    assert result.exit_code == 0, result.output
    h = json.loads((out / "h.chart.json").read_text())
    v = json.loads((out / "v.chart.json").read_text())
    assert h["size"] == {"stitches": 20, "rows": 20}
    assert v["size"] == {"stitches": 10, "rows": 10}
    assert files(out) == ["h.chart.json", "v.chart.json"]
    # the command line wins
    result = run("compile", tmp_path / "v.svg", "-g", "1x1", "-o", out)
    assert json.loads((out / "v.chart.json").read_text())["size"] == {"stitches": 5, "rows": 5}
    config = run("config", tmp_path / "v.svg", "--fusible")
    assert config.exit_code == 0
    lines = {ln.split()[0]: ln for ln in config.output.splitlines()[1:]}
    assert "2x2" in lines["gauge"] and "origaknit.yaml" in lines["gauge"]
    assert "50" in lines["width-mm"] and "patterns: v.svg" in lines["width-mm"]
    assert "command line" in lines["fusible"]
    assert "default" in lines["machine"]


def test_unknown_project_keys_are_errors_naming_the_key(tmp_path):
    shutil.copy(PATTERNS / "horizontal-mountain.svg", tmp_path / "h.svg")
    write(tmp_path, "origaknit.yaml", "gauge: 2x2\ncolour: red\n")
    result = run("compile", tmp_path / "h.svg", "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "origaknit.yaml: unknown key 'colour'" in result.output
    write(tmp_path, "origaknit.yaml", "patterns:\n  h.svg: {gauge: 2x2, flop: maybe}\n")
    result = run("compile", tmp_path / "h.svg", "-o", tmp_path / "out")
    assert "unknown key 'flop' in patterns: h.svg" in result.output
    write(tmp_path, "origaknit.yaml", "patterns:\n  h.svg: {gauge: 2x2, flip: maybe}\n")
    result = run("compile", tmp_path / "h.svg", "-o", tmp_path / "out")
    assert "flip must be true or false, got 'maybe'" in result.output


def test_missing_gauge_says_where_to_set_it(tmp_path):
    result = run("compile", PATTERNS / "slash-valley.svg", "-o", tmp_path)
    assert result.exit_code == 2 and "origaknit.yaml" in result.output


@pytest.fixture(scope="module")
def _goldens_made(tmp_path_factory):
    """Fresh goldens of every shipped pattern, written once for this module's tests."""
    folder = tmp_path_factory.mktemp("golden-made") / "golden"
    result = run("check", folder, PATTERNS, "-r", "-g", "3.2x4.1", "--update")
    assert result.exit_code == 0 and "check: 22 new" in result.output
    return folder


@pytest.fixture
def golden(_goldens_made, tmp_path):
    """A golden folder of every shipped pattern, as check --update writes it (a fresh copy
    for each test)."""
    return shutil.copytree(_goldens_made, tmp_path / "golden", symlinks=True)


def test_check_passes_on_fresh_goldens(golden):
    result = run("check", golden, PATTERNS, "-r", "-g", "3.2x4.1", "-q")
    assert result.exit_code == 0
    assert result.output.strip() == "check: 22 same"


def test_check_catches_an_edited_golden_at_the_right_cell(golden, tmp_path):
    path = golden / "horizontal-mountain.chart.json"
    doc = json.loads(path.read_text())
    row = doc["stitches"][20]  # row 21: the purl row
    doc["stitches"][20] = row[:7] + "k" + row[8:]
    doc["new_optional_field"] = {"ignored": True}
    path.write_text(json.dumps(doc))
    (golden / "vertical-valley.chart.json").write_text(
        (golden / "vertical-valley.chart.json").read_text().replace('"stitches"', '"stitches"'))
    out = tmp_path / "diffs"
    result = run("check", golden, PATTERNS, "-r", "-g", "3.2x4.1", "-o", out, "-q")
    assert result.exit_code == 1
    assert "horizontal-mountain.svg: chart changed (1 cell)" in result.output
    assert "row 21, stitch 8, needle R9: knit -> purl" in result.output
    assert "changed cells by kind: knit -> purl: 1" in result.output
    assert "21 same, 1 changed" in result.output
    with Image.open(out / "horizontal-mountain.diff.png") as picture:  # closed: no file
        assert picture.size[0] > 100                                    # left open after
    # --update rewrites the changed golden only, then the check passes
    updated = run("check", golden, PATTERNS, "-r", "-g", "3.2x4.1", "--update")
    assert updated.exit_code == 0 and "check: 1 updated, 21 unchanged" in updated.output
    assert run("check", golden, PATTERNS, "-r", "-g", "3.2x4.1").exit_code == 0


def test_check_tells_missing_extra_and_failing(golden, tmp_path):
    lib = tmp_path / "lib"
    lib.mkdir()
    shutil.copy(PATTERNS / "slash-valley.svg", lib / "slash-valley.svg")
    write(lib, "horizontal-mountain.svg", "<svg")  # used to compile, now broken
    shutil.copy(PATTERNS / "vertical-valley.svg", lib / "new-pattern.svg")
    result = run("check", golden, lib, "-g", "3.2x4.1", "-q")
    assert result.exit_code == 1
    out = result.output
    assert "horizontal-mountain.svg: no longer compiles:" in out
    assert "new-pattern.svg: new, no golden" in out
    assert "vertical-valley.chart.json: extra golden" in out
    # a check of one folder (not recursive) covers the golden folder's top level only
    assert "1 same, 1 new (no golden), 1 no longer compiles, 7 extra golden" in out
    write(lib, "another.svg", "<svg")  # new and broken: it never compiled
    assert "another.svg: does not compile (new, no golden):" in run(
        "check", golden, lib, "-g", "3.2x4.1", "-q").output


def test_check_without_golden_folder_is_a_usage_error(tmp_path):
    result = run("check", tmp_path / "nope", PATTERNS, "-g", "3.2x4.1")
    assert result.exit_code == 2 and "--update" in result.output


@pytest.mark.parametrize("update", [(), ("--update",)])
def test_check_with_a_file_for_golden_folder_says_so(tmp_path, update):
    afile = tmp_path / "goldens"
    afile.write_text("x")
    result = run("check", afile, PATTERNS, "-g", "3.2x4.1", *update)
    assert result.exit_code == 2
    assert "is a file, not a golden folder" in result.output and "create it" not in result.output


def test_diff_two_charts(golden, tmp_path):
    a = golden / "horizontal-mountain.chart.json"
    b = golden / "horizontal-valley.chart.json"
    result = run("diff", a, a)
    assert result.exit_code == 0 and "same" in result.output
    result = run("diff", a, b, "--png", tmp_path / "d.png")
    assert result.exit_code == 1
    assert "chart changed (96 cells)" in result.output
    # stitch changes first, then the yarn-only ones
    assert ("changed cells by kind: knit -> tuck: 32, purl -> tuck: 32, knit + fusible -> knit: 32"
            in result.output)
    listed = [ln for ln in result.output.splitlines() if ln.startswith("  row ")]
    assert len(listed) == 20 and all(ln.endswith("-> tuck") for ln in listed)
    assert (tmp_path / "d.png").exists()
    result = run("diff", a, tmp_path / "missing.chart.json")
    assert result.exit_code == 2 and "missing.chart.json: no such file" in result.output


def test_updating_part_of_a_library_keeps_the_other_goldens(golden):
    before = sorted(p.name for p in golden.rglob("*.chart.json"))
    result = run("check", golden, PATTERNS / "horizontal-valley.svg", "-g", "3.2x4.1", "--update")
    assert result.exit_code == 0
    assert sorted(p.name for p in golden.rglob("*.chart.json")) == before
    one = run("check", golden, PATTERNS / "horizontal-valley.svg", "-g", "3.2x4.1")
    assert one.exit_code == 0 and "extra" not in one.output


def test_prune_removes_only_goldens_check_wrote(tmp_path):
    lib = tmp_path / "lib"
    shutil.copytree(PATTERNS, lib)
    golden = tmp_path / "golden"
    assert run("check", golden, lib, "-r", "-g", "3.2x4.1", "--update").exit_code == 0
    (golden / "odd.chart.json").mkdir()
    (golden / "mine.chart.json").write_text("{}")  # the user's, not check's
    (lib / "slash-valley.svg").unlink()  # its golden is now extra
    keep = run("check", golden, lib, "-r", "-g", "3.2x4.1", "--update")
    assert keep.exit_code == 0 and "slash-valley.chart.json: extra golden" in keep.output
    assert "mine.chart.json" not in keep.output
    dry = run("check", golden, lib, "-r", "-g", "3.2x4.1", "--update", "--prune", "--dry-run")
    assert dry.exit_code == 0 and "slash-valley.chart.json: would be removed" in dry.output
    assert (golden / "slash-valley.chart.json").exists()
    pruned = run("check", golden, lib, "-r", "-g", "3.2x4.1", "--update", "--prune")
    assert pruned.exit_code == 0 and "slash-valley.chart.json: removed" in pruned.output
    assert not (golden / "slash-valley.chart.json").exists()
    assert (golden / "mine.chart.json").exists() and (golden / "odd.chart.json").is_dir()
    assert run("check", golden, lib, "-g", "3.2x4.1", "--prune").exit_code == 2


def test_project_globs_stay_within_a_folder_unless_doubled(tmp_path):
    (tmp_path / "sub").mkdir()
    shutil.copy(PATTERNS / "horizontal-mountain.svg", tmp_path / "top.svg")
    shutil.copy(PATTERNS / "horizontal-mountain.svg", tmp_path / "sub" / "deep.svg")
    write(tmp_path, "origaknit.yaml", 'gauge: 2x2\npatterns:\n  "*.svg": {tension: "5"}\n'
          '  "**/deep.svg": {width-mm: 50}\n')
    def settings(path):
        out = run("config", path).output.splitlines()[1:]
        return {ln.split()[0]: ln for ln in out}

    top, deep = settings(tmp_path / "top.svg"), settings(tmp_path / "sub" / "deep.svg")
    assert "5" in top["tension"].split()[1] and "(not" in deep["tension"]
    assert "50" in deep["width-mm"] and "(not" in top["width-mm"]


def test_check_names_needles_where_the_plan_puts_them(golden, tmp_path):
    path = golden / "horizontal-mountain.chart.json"
    doc = json.loads(path.read_text())
    row = doc["stitches"][20]
    doc["stitches"][20] = row[:7] + "k" + row[8:]
    path.write_text(json.dumps(doc))
    result = run("check", golden, PATTERNS / "horizontal-mountain.svg", "-g", "3.2x4.1",
                 "--first-needle", "R40", "-o", tmp_path / "diffs", "-q")
    assert "row 21, stitch 8, needle R33: knit -> purl" in result.output
