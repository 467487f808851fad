"""Nothing lost, nothing hangs: hostile YAML, bounded work and messages, interrupted writes,
killed and hanging workers, golden folders that must not be pruned.

Each case is small enough to run in CI in well under a second (the bombs at a size that
proves the bound); ``benchmarks/bench_hostile.py`` times the full-size inputs.
"""

from __future__ import annotations

import pytest
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from origaknit.cli import main
from origaknit.errors import OrigaknitError

from conftest import PATTERNS, write

BASE = PATTERNS / "preliminary-base.svg"
#: a refusal must fit on a line a person reads
SHORT = 400


def run(*args):
    return CliRunner().invoke(main, [str(a) for a in args], catch_exceptions=False)


def one_line(output: str) -> str:
    """The single error line of a refused command (and no traceback)."""
    lines = [ln for ln in output.splitlines() if ln.strip()]
    assert "Traceback" not in output
    errors = [ln for ln in lines if ln.startswith("origaknit: error:")]
    assert len(errors) == 1, output
    assert len(errors[0]) < SHORT, errors[0][:SHORT]
    return errors[0]


# --- YAML: every file the user hands over -------------------------------------------------

def bomb(levels: int = 9) -> str:
    """Nested aliases: 9 ** levels strings from a few hundred bytes."""
    parts = ['&a0 ["lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol", "lol"]']
    parts += [f"&a{k} [" + ", ".join([f"*a{k - 1}"] * 9) + "]" for k in range(1, levels)]
    return "[" + ", ".join(parts) + "]"


def _rules(path):
    from origaknit.knit.rules import load_rules

    return load_rules(path)


def _convention(path):
    from origaknit.io.colors import load_convention

    return load_convention(str(path))


def _machine(path):
    from origaknit.machine.profile import load_machine

    return load_machine(str(path))


def _project(path):
    from origaknit.cli.project import load_project

    return load_project(path)


READERS = {"rules": _rules, "convention": _convention, "machine": _machine,
           "project": _project}
HOSTILE_YAML = {
    "alias bomb": (f"tension: {bomb()}\n", "alias bomb"),
    "deep nesting": ("a: " + "[" * 5_000 + "]" * 5_000 + "\n", "levels deep"),
    "deep mapping": ("".join("  " * k + f"k{k}:\n" for k in range(300)), "levels deep"),
    "self alias": ("a: &x [1, *x]\n", "refers to the value that contains it"),
    "bad date": ("a: 2024-13-45\n", "malformed YAML: month must be in 1..12"),
    "huge integer": ("a: " + "9" * 5_000 + "\n", "too many digits"),
    "list": ("- 1\n- 2\n", "must be a YAML mapping"),
    "tabs": ("a:\n\t- b\n", "malformed YAML at line 2"),
}


@pytest.mark.parametrize("reader", sorted(READERS))
@pytest.mark.parametrize("case", sorted(HOSTILE_YAML))
def test_hostile_yaml_is_refused_in_one_short_line(reader, case, tmp_path):
    text, wording = HOSTILE_YAML[case]
    path = write(tmp_path, f"{case.replace(' ', '-')}.yaml", text)
    with pytest.raises(OrigaknitError, match=wording) as caught:
        READERS[reader](path)
    assert len(str(caught.value)) < SHORT and "\n" not in str(caught.value)


def test_aliases_within_the_bound_still_work(tmp_path):
    path = write(tmp_path, "origaknit.yaml",
                 "gauge: &g 3.2x4.1\npatterns:\n  a.svg: {gauge: *g}\n")
    project = _project(path)
    assert project.patterns[0][1]["gauge"] == project.defaults["gauge"]


def test_project_file_bomb_through_the_command_line(tmp_path):
    import shutil

    shutil.copy(BASE, tmp_path / "base.svg")
    write(tmp_path, "origaknit.yaml", f"tension: {bomb()}\n")
    result = run("compile", tmp_path / "base.svg", "-g", "3.2x4.1", "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "alias bomb" in one_line(result.output)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("option", ["--rules", "--convention", "--machine"])
def test_deep_yaml_options_are_refused_without_a_traceback(option, tmp_path):
    path = write(tmp_path, "deep.yaml", "[" * 5_000 + "]" * 5_000 + "\n")
    result = run("compile", BASE, "-g", "3.2x4.1", option, path, "-o", tmp_path / "out")
    assert result.exit_code in (1, 2)
    assert "levels deep" in one_line(result.output)


@pytest.mark.parametrize("text, key", [
    ("", "mapping"), ("- a\n- b\n", "mapping"), ("needles: 0\n", "needles"),
    ("needles: -4\n", "needles"), ("needles: 200\nneedle_pitch_mm: .nan\n", "needle_pitch_mm"),
    ("needles: 200\nneedle_pitch_mm: 0\n", "needle_pitch_mm"),
    ("needles: 2.5\n", "needles"), ("needles: true\n", "needles"),
    ("needles: 200\nneedle_pitch_mm: 4.5\nlimits: {max_balls_per_row: -1}\n",
     "limits.max_balls_per_row"),
    ("needles: 200\nneedle_pitch_mm: 4.5\nlimits: [1, 2]\n", "limits"),
])
def test_machine_profile_numbers_are_refused_naming_the_key(text, key, tmp_path):
    path = write(tmp_path, "bed.yaml", text)
    with pytest.raises(OrigaknitError, match=key) as caught:
        _machine(path)
    assert len(str(caught.value)) < SHORT


YAML_PIECES = st.sampled_from([
    "a", "b:", " ", "\n", "  ", "- ", "&x ", "*x", "[", "]", "{", "}", ",", ":", "<<: ", "!!str ",
    "!!binary ", "!!python/object ", "'", '"', "#", "|", ">", "?", "1e999", ".nan", "2024-13-45",
    "needles: ", "gauge: ", "patterns:", "stitches:", "colors:", "0", "-1", "~", "\t", "%YAML",
    "---", "...", "\\", "\x00", "\ufeff", "9" * 30,
])


@pytest.mark.parametrize("reader", sorted(READERS))
def test_fuzzed_yaml_raises_only_origaknit_errors(reader, tmp_path):
    @settings(max_examples=60, deadline=None, derandomize=True,
              suppress_health_check=[HealthCheck.function_scoped_fixture])
    @given(st.lists(YAML_PIECES, max_size=40).map("".join))
    def read(text: str) -> None:
        path = tmp_path / "fuzz.yaml"
        path.write_text(text, encoding="utf-8", errors="surrogatepass")
        try:
            READERS[reader](path)
        except OrigaknitError as exc:
            assert len(str(exc)) < 2 * SHORT

    read()


# --- bounded work: inputs that used to take minutes -----------------------------------------

def _reference_glob(pattern: str):
    """The project-file glob as a backtracking regex: the meaning glob_match must keep."""
    import re

    out, i = [], 0
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out.append("(?:.*/)?")
            i += 3
        elif pattern.startswith("**", i):
            out.append(".*")
            i += 2
        elif pattern[i] in "*?":
            out.append("[^/]*" if pattern[i] == "*" else "[^/]")
            i += 1
        else:
            out.append(re.escape(pattern[i]))
            i += 1
    return re.compile("".join(out))


@settings(max_examples=400, deadline=None, derandomize=True)
@given(st.text("ab/*?", max_size=8), st.text("ab/", max_size=8))
def test_project_globs_match_as_before_without_backtracking(pattern, path):
    from origaknit.cli.project import glob_match

    assert glob_match(pattern, path) == bool(_reference_glob(pattern).fullmatch(path))


def test_a_glob_key_of_stars_is_matched_at_once(tmp_path):
    from origaknit.cli.project import glob_match

    long_path = "a-rather-long-folder-name/" * 20 + "pattern.svg"
    assert not glob_match("*" * 26 + "Z", long_path)  # exponential as a regex
    assert glob_match("**" * 13 + ".svg", long_path)
    (tmp_path / "deep").mkdir()
    write(tmp_path / "deep", "p.svg", BASE.read_text())
    write(tmp_path, "origaknit.yaml", 'gauge: 3.2x4.1\npatterns:\n  "' + "*" * 26 + 'Z": '
          "{fusible: false}\n")
    result = run("config", tmp_path / "deep" / "p.svg")
    assert result.exit_code == 0 and "fusible" in result.output


SVG_HEAD = ('<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
            'viewBox="0 0 100 100">')
SQUARE = '<rect x="0" y="0" width="100" height="100" stroke="black" fill="none"/>'


def svg(body: str) -> bytes:
    return f"{SVG_HEAD}{SQUARE}{body}</svg>".encode()


def test_a_style_without_braces_is_read_around():
    from origaknit.io.svg import parse_svg

    body = "<style>" + ".a " * 10_000 + "</style>" + \
        '<line x1="0" y1="50" x2="100" y2="50" stroke="red"/>'
    pattern = parse_svg(svg(body))
    assert [c.assignment for c in pattern.creases].count("M") == 1
    (warning,) = [w for w in pattern.warnings if "malformed CSS" in w]
    assert len(warning) < SHORT


def test_rules_that_would_cost_too_many_selector_tests_are_refused():
    from origaknit.errors import PatternError
    from origaknit.io.svg import parse_svg

    rules = "".join(f"line:nth-child({k}) {{ stroke: red }}" for k in range(2_500))
    lines = '<line x1="0" y1="50" x2="100" y2="50"/>' * 1_000
    with pytest.raises(PatternError, match="too costly") as caught:
        parse_svg(svg(f"<style>{rules}</style>{lines}"))
    assert len(str(caught.value)) < SHORT


def test_many_rules_apply_through_the_id_class_and_tag_index():
    from origaknit.io.svg import parse_svg

    rules = "".join(f".c{k} {{ stroke: red }} #e{k} {{ stroke: blue }}" for k in range(2_000))
    rules += "line { stroke-opacity: 0.5 }" * 2_000  # one distinct selector, matched once
    # the id rule wins over the class rule on the horizontal lines; the others get the class
    lines = "".join(f'<line id="e{k}" class="c{k}" x1="0" y1="{k / 20:g}" x2="100" '
                    f'y2="{k / 20:g}"/>' for k in range(1, 2_000, 2))
    lines += "".join(f'<line class="c{k}" x1="{k / 20:g}" y1="0" x2="{k / 20:g}" y2="100"/>'
                     for k in range(0, 2_000, 2))
    creases = parse_svg(svg(f"<style>{rules}</style>{lines}")).creases
    letters = [c.assignment for c in creases]
    assert letters.count("V") == 1_000 and letters.count("M") == 1_000
    assert {c.fold_angle for c in creases if c.assignment == "M"} == {-90.0}


def test_unappliable_selectors_are_listed_in_one_short_warning():
    from origaknit.io.svg import parse_svg

    rules = "".join(f"line.c{k}:hover {{ stroke: red }}" for k in range(5_000))
    pattern = parse_svg(svg(f"<style>{rules}</style>"
                            '<line x1="0" y1="50" x2="100" y2="50" stroke="red"/>'))
    (warning,) = [w for w in pattern.warnings if "style rules" in w]
    assert len(warning) < SHORT and "and 4995 more" in warning


def test_duplicate_lines_merge_into_one_crease():
    import origaknit
    from origaknit.io.oripa import parse_cp

    border = "1 0 0 100 0\n1 100 0 100 100\n1 100 100 0 100\n1 0 100 0 0\n"
    pattern = parse_cp((border + "2 0 50 100 50\n" * 20_000).encode())
    chart = origaknit.compile(pattern, gauge="3.2x4.1", width_mm=100)
    assert chart.cleanup[0] == "20000 collinear pieces merged into 1 crease(s)"
    assert chart.counts()["p"] == chart.width  # one purl row, once


def test_alternating_dashes_on_one_line_give_one_bounded_warning():
    import origaknit
    from origaknit.io.oripa import parse_cp

    border = "1 0 0 100 0\n1 100 0 100 100\n1 100 100 0 100\n1 0 100 0 0\n"
    # overlapping mountain and valley dashes: each pair clashes, none merges
    dashes = "".join(f"2 {k * 0.1:.2f} 50 {k * 0.1 + 0.06:.2f} 50\n"
                     f"3 {k * 0.1 + 0.03:.2f} 50 {k * 0.1 + 0.09:.2f} 50\n" for k in range(1_000))
    chart = origaknit.compile(parse_cp((border + dashes).encode()), gauge="3.2x4.1",
                              width_mm=100)
    (clash,) = [w for w in chart.warnings if "lie on the same line" in w]
    assert len(clash) < SHORT and "more" in clash


def test_inherited_fold_geometry_is_read_once(monkeypatch):
    import json

    from origaknit.errors import PatternError
    from origaknit.io import fold

    calls = []
    real = fold._read_coords
    monkeypatch.setattr(fold, "_read_coords", lambda frame: calls.append(1) or real(frame))
    doc = {"vertices_coords": [[k, k * k % 7, k % 3] for k in range(500)],
           "edges_vertices": [[k, k + 1] for k in range(499)],
           "file_frames": [{"frame_parent": k, "frame_inherit": True} for k in range(2_000)]}
    with pytest.raises(PatternError, match="only a folded form") as caught:
        fold.parse_fold(json.dumps(doc).encode())
    assert len(calls) == 1 and len(str(caught.value)) < SHORT


def test_a_huge_attribute_is_parsed_in_large_chunks(monkeypatch):
    from defusedxml.ElementTree import DefusedXMLParser

    from origaknit.io.limits import parse_xml

    feeds = []
    real = DefusedXMLParser.feed
    monkeypatch.setattr(DefusedXMLParser, "feed",
                        lambda self, data: feeds.append(len(data)) or real(self, data))
    parse_xml(svg('<line data-note="' + "x" * 4_000_000 + '"/>'), "SVG")
    assert len(feeds) <= 5  # 16 KB chunks made expat rescan the attribute 250 times


def test_path_data_beyond_the_bound_is_refused_while_parsing():
    from origaknit.errors import PatternError
    from origaknit.io.limits import MAX_GEOMETRY_CHARS, parse_xml

    with pytest.raises(PatternError, match="split the drawing") as caught:
        parse_xml(svg('<path d="M0 0' + " h1" * (MAX_GEOMETRY_CHARS // 3 + 1) + '"/>'), "SVG")
    assert len(str(caught.value)) < SHORT


def test_a_long_cp_is_counted_before_creases_are_built(monkeypatch):
    from origaknit.errors import PatternError
    from origaknit.io import limits, oripa

    built = []
    monkeypatch.setattr(limits, "MAX_SEGMENTS", 1_000)
    real = oripa.Crease
    monkeypatch.setattr(oripa, "Crease", lambda *a, **k: built.append(1) or real(*a, **k))
    with pytest.raises(PatternError, match="more than 1,000 crease pieces"):
        oripa.parse_cp(b"# comment\n" + b"2 0 0 1 1\n" * 5_000)
    assert not built


def test_many_bad_lines_make_one_short_message():
    from origaknit.errors import PatternError
    from origaknit.io.oripa import parse_cp

    with pytest.raises(PatternError, match="10000 line") as caught:
        parse_cp(b"2 0 0 1 x\n" * 10_000)
    assert "and 9995 more" in str(caught.value) and len(str(caught.value)) < SHORT


def test_fold_values_are_clipped_in_messages():
    import json

    from origaknit.errors import PatternError
    from origaknit.io.fold import parse_fold

    doc = {"vertices_coords": [[0, 0], [1] * 1_000_000], "edges_vertices": [[0, 1]]}
    with pytest.raises(PatternError) as caught:
        parse_fold(json.dumps(doc).encode())
    assert len(str(caught.value)) < SHORT


def test_every_message_and_warning_line_is_bounded():
    from origaknit.errors import LINE_CHARS, OrigaknitError, bounded

    error = OrigaknitError("bad " + "x" * 1_000_000 + " fix it")
    assert len(str(error)) <= LINE_CHARS and str(error).endswith("fix it")
    assert bounded("short") == "short"


# --- golden folders: nothing but check's own goldens is ever deleted ------------------------

def _tree(folder):
    return sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file())


@pytest.fixture(scope="module")
def _project_made(tmp_path_factory):
    """The lab's folder as :func:`project` hands it out, made once for this module's tests."""
    import os
    import shutil

    root = tmp_path_factory.mktemp("lab-made") / "lab"
    (root / "patterns").mkdir(parents=True)
    for name in ("slash-valley.svg", "horizontal-mountain.svg", "vertical-valley.svg"):
        shutil.copy(PATTERNS / name, root / "patterns" / name)
    here = os.getcwd()
    os.chdir(root)
    try:
        assert run("compile", "patterns", "-g", "3.2x4.1", "-o", "out", "-q").exit_code == 0
        assert run("compile", "patterns", "-g", "3.2x4.1", "-o", "patterns",
                   "-q").exit_code == 0
        assert run("check", "tests/golden", "patterns", "-g", "3.2x4.1",
                   "--update").exit_code == 0
    finally:
        os.chdir(here)
    (root / "notes").mkdir()
    (root / "notes" / "keep.chart.json").write_text("{}")
    return root


@pytest.fixture
def project(_project_made, tmp_path, monkeypatch):
    """A lab's folder: patterns, charts compiled into out/ and into patterns/, goldens in
    tests/golden, and an unrelated chart file of the user's in notes/ (a fresh copy for each
    test of the one compiled for the module)."""
    import shutil

    root = shutil.copytree(_project_made, tmp_path / "lab", symlinks=True)
    monkeypatch.chdir(root)
    return root


@pytest.mark.parametrize("args", [
    (".", "patterns", "-r"),  # the reproduction: golden folder around everything
    ("patterns",),            # GOLDEN_DIR left out: patterns/ taken for it
    ("patterns", "patterns"),
    ("patterns/golden", "patterns"),
    ("tests/golden", "patterns", "-o", "tests/golden/diffs"),
])
def test_prune_never_touches_patterns_outputs_or_user_files(project, args):
    before = _tree(project)
    result = run("check", *args, "-g", "3.2x4.1", "--update", "--prune")
    assert result.exit_code == 2
    assert "golden folder" in one_line(result.output)
    assert _tree(project) == before


def test_prune_deletes_only_listed_goldens_and_names_them(project):
    (project / "patterns" / "vertical-valley.svg").unlink()
    (project / "tests" / "golden" / "keep.chart.json").write_text("{}")  # the user's own
    before = _tree(project)
    dry = run("check", "tests/golden", "patterns", "-g", "3.2x4.1", "--update", "--prune",
              "--dry-run")
    assert dry.exit_code == 0 and _tree(project) == before
    assert "tests/golden/vertical-valley.chart.json: would be removed" in dry.output
    result = run("check", "tests/golden", "patterns", "-g", "3.2x4.1", "--update", "--prune")
    assert result.exit_code == 0
    assert "tests/golden/vertical-valley.chart.json: removed" in result.output
    assert set(before) - set(_tree(project)) == {"tests/golden/vertical-valley.chart.json"}
    manifest = (project / "tests" / "golden" / "origaknit-goldens.txt").read_text()
    assert "vertical-valley" not in manifest and "slash-valley.chart.json" in manifest


def test_a_manifest_cannot_point_prune_outside_the_golden_folder(project):
    golden = project / "tests" / "golden"
    with (golden / "origaknit-goldens.txt").open("a") as manifest:
        manifest.write("../../out/slash-valley.chart.json\n/etc/passwd\nnotes.txt\n")
    before = _tree(project)
    assert run("check", golden, "patterns", "-g", "3.2x4.1", "--update",
               "--prune").exit_code == 0
    assert _tree(project) == before


def test_a_corrupt_golden_is_that_golden_s_failure_and_the_check_goes_on(project):
    golden = project / "tests" / "golden"
    (golden / "slash-valley.chart.json").write_text('{"format": "origaknit.chart", '
                                                    '"version": 1, "size": {"stitches": '
                                                    '1e999, "rows": 1}}')
    (golden / "vertical-valley.chart.json").write_text("[" * 100_000)
    result = run("check", golden, "patterns", "-g", "3.2x4.1")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert "slash-valley.svg: bad golden:" in result.output
    assert "vertical-valley.svg: bad golden:" in result.output
    assert "check: 1 same, 2 bad golden" in result.output
    fixed = run("check", golden, "patterns", "-g", "3.2x4.1", "--update")
    assert "check: 2 updated, 1 unchanged" in fixed.output
    assert run("check", golden, "patterns", "-g", "3.2x4.1").exit_code == 0


def test_check_without_o_writes_no_diff_picture_anywhere(project):
    golden = project / "tests" / "golden" / "slash-valley.chart.json"
    golden.write_text(golden.read_text().replace('"k', '"p', 1))
    before = _tree(project)
    result = run("check", "tests/golden", "patterns", "-g", "3.2x4.1", "-q")
    assert result.exit_code == 1 and "check -o DIR draws the changed cells" in result.output
    assert _tree(project) == before


# --- diff: 2 for what is not a chart, 1 for charts that differ ------------------------------

@pytest.mark.parametrize("content, what", [
    (b'<?xml version="1.0"?><svg/>', "an SVG file, not a chart"),
    (b"\x89PNG\r\n\x1a\n....", "a PNG image, not a chart"),
    (b"hello", "not JSON (Expecting value at line 1), not a chart"),
    (b'{"vertices_coords": []}', "a FOLD crease pattern, not a chart"),
    (b'{"format": "origaknit.plan"}', "a origaknit.plan document, not a chart"),
    (b"[1, 2]", "JSON but not a chart document"),
    (b'{"format": "origaknit.chart", "version": 1e999}', "is not a chart version"),
    (b'{"format": "origaknit.chart", "version": 1, "size": {"stitches": 1e999, "rows": 1}}',
     "malformed chart document"),
    (b"[" * 100_000, "malformed JSON"),
])
def test_diff_of_what_is_not_a_chart_says_what_it_is_and_exits_2(content, what, tmp_path):
    chart = PATTERNS.parent / "tests" / "golden" / "slash-valley.chart.json"
    other = tmp_path / "thing.json"
    other.write_bytes(content)
    result = run("diff", chart, other)
    assert result.exit_code == 2
    line = one_line(result.output)
    assert str(other) in line and what in line


# --- interrupted writes: all outputs new or all as they were --------------------------------

FORMATS = "json,txt,png,instructions,plan"


def _outputs(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _leftovers(folder):
    """Hidden files: temporary files, backups and journals of a replacement."""
    return [p.name for p in folder.rglob(".*")]


@pytest.fixture(scope="module")
def _outputs_made(tmp_path_factory):
    """Last run's five outputs of the preliminary base, made once for this module's tests."""
    import shutil

    folder = tmp_path_factory.mktemp("written")
    out = folder / "out"
    first = folder / "a" / "base.svg"
    first.parent.mkdir()
    shutil.copy(BASE, first)
    assert run("compile", first, "-g", "3.2x4.1", "-f", FORMATS, "-o", out, "-q",
               "--timeout", "0").exit_code == 0
    # the selection files its instructions brought along: the second pattern makes none,
    # and files a run does not write are not what these tests are about
    for name in ("base.needles.png", "base.ec1.svg"):
        (out / name).unlink()
    return out


@pytest.fixture
def written(_outputs_made, tmp_path):
    """An output folder holding last run's five outputs of the preliminary base (a fresh
    copy for each test), and a pattern whose outputs differ from them (same stem, another
    sheet)."""
    import shutil

    out = shutil.copytree(_outputs_made, tmp_path / "out")
    second = tmp_path / "b" / "base.svg"
    second.parent.mkdir()
    shutil.copy(PATTERNS / "slash-valley.svg", second)
    return out, second


def _fault_at_rename(monkeypatch, when, action):
    """Make the ``when``-th rename of the outputs do ``action`` (a signal or an error)."""
    import os
    import signal

    from origaknit.io import atomic

    calls = []
    real = os.replace

    def replace(src, dst):
        calls.append(dst)
        if len(calls) == when:
            if action in (signal.SIGINT, signal.SIGTERM):
                signal.raise_signal(action)
            else:
                raise action
        return real(src, dst)

    monkeypatch.setattr(atomic.os, "replace", replace)
    return calls


@pytest.mark.parametrize("sig, status", [("SIGINT", 130), ("SIGTERM", 143)])
def test_a_signal_during_the_renames_lets_them_finish(written, monkeypatch, sig, status):
    import signal

    out, pattern = written
    _fault_at_rename(monkeypatch, 3, getattr(signal, sig))
    result = run("compile", pattern, "-g", "3.2x4.1", "-f", FORMATS, "-o", out, "-q",
                 "--timeout", "0")
    assert result.exit_code == status and "Traceback" not in result.output
    assert "outputs are all new or all as they were" in result.output
    monkeypatch.undo()
    fresh = out.parent / "fresh"
    run("compile", pattern, "-g", "3.2x4.1", "-f", FORMATS, "-o", fresh, "-q", "--timeout", "0")
    assert _outputs(out) == _outputs(fresh) and not _leftovers(out)


@pytest.mark.parametrize("error", [PermissionError(13, "Permission denied"),
                                   RuntimeError("a bug")])
def test_a_failed_rename_puts_every_earlier_output_back(written, monkeypatch, error):
    out, pattern = written
    before = _outputs(out)
    _fault_at_rename(monkeypatch, 3, error)
    result = run("compile", pattern, "-g", "3.2x4.1", "-f", FORMATS, "-o", out, "-q",
                 "--timeout", "0")
    assert result.exit_code == 1 and "Traceback" not in result.output
    assert _outputs(out) == before and not _leftovers(out)


def _interrupt_after(monkeypatch, name, call=2):
    """Make the ``call``-th call of ``name`` in the atomic writer return and then raise
    KeyboardInterrupt, as a Ctrl-C that arrives during the call does: Python runs the handler
    as soon as the call returns (``os.open`` of a temporary file: the file exists, its
    descriptor was never handed back; ``_write_temp``: the file is written, the caller has
    not stored its name yet)."""
    import os

    from origaknit.io import atomic

    calls = []
    real = os.open if name == "os.open" else getattr(atomic, name)

    def interrupted(*args, **kwargs):
        result = real(*args, **kwargs)
        if name != "os.open" or str(args[0]).endswith(".tmp"):
            calls.append(args)
            if len(calls) == call:
                if name == "os.open":
                    os.close(result)
                raise KeyboardInterrupt
        return result

    if name == "os.open":
        monkeypatch.setattr(atomic.os, "open", interrupted)
    else:
        monkeypatch.setattr(atomic, name, interrupted)


@pytest.mark.parametrize("name", ["os.open", "_write_temp"])
def test_ctrl_c_as_a_temporary_file_is_made_leaves_no_file(written, monkeypatch, name):
    out, pattern = written
    before = _outputs(out)
    _interrupt_after(monkeypatch, name)
    result = run("compile", pattern, "-g", "3.2x4.1", "-f", FORMATS, "-o", out, "-q",
                 "--timeout", "0")
    assert result.exit_code == 130 and "Traceback" not in result.output
    assert _outputs(out) == before and not _leftovers(out)


KILL_AT_RENAME = """
import os, signal, sys
real, calls = os.replace, []
def replace(src, dst):
    calls.append(dst)
    if len(calls) == int(sys.argv[1]):
        os.kill(os.getpid(), signal.SIGKILL)
    return real(src, dst)
os.replace = replace
from origaknit.cli import main
main(sys.argv[2:])
"""


@pytest.mark.parametrize("when", [1, 3, 5])
def test_after_a_sigkill_the_next_run_undoes_the_half_done_replacement(written, when):
    import subprocess
    import sys

    out, pattern = written
    before = _outputs(out)
    killed = subprocess.run(
        [sys.executable, "-c", KILL_AT_RENAME, str(when), "compile", str(pattern), "-g",
         "3.2x4.1", "-f", FORMATS, "-o", str(out), "-q", "--timeout", "0"],
        capture_output=True, timeout=120)
    assert killed.returncode == -9
    assert _leftovers(out)  # a journal, backups and temporary files
    other = out.parent / "other.svg"
    other.write_bytes(PATTERNS.joinpath("vertical-valley.svg").read_bytes())
    assert run("compile", other, "-g", "3.2x4.1", "-o", out, "-q").exit_code == 0
    assert not _leftovers(out)
    after = _outputs(out)
    assert {k: v for k, v in after.items() if k.startswith("base.")} == before


@pytest.mark.skipif(not __import__("shutil").which("strace"), reason="needs strace")
def test_ctrl_c_injected_at_the_third_rename_by_strace(written):
    import subprocess
    import sys

    out, pattern = written
    probe = subprocess.run(["strace", "-o", "/dev/null", "true"], capture_output=True)
    if probe.returncode != 0:
        pytest.skip("strace cannot trace here")
    def command(into):
        return [sys.executable, "-m", "origaknit", "compile", str(pattern), "-g", "3.2x4.1",
                "-f", FORMATS, "-o", str(into), "-q", "-j", "1", "--timeout", "0"]

    traced = subprocess.run(["strace", "-f", "-o", "/dev/null", "-e",
                             "inject=rename,renameat,renameat2:signal=SIGINT:when=3",
                             *command(out)], capture_output=True, text=True, timeout=120)
    assert traced.returncode == 130, traced.stderr
    assert "Traceback" not in traced.stderr and not _leftovers(out)
    fresh = out.parent / "fresh"
    subprocess.run(command(fresh), check=True)
    assert _outputs(out) == _outputs(fresh)


# --- batches: a hanging or killed worker costs only its own file ----------------------------

FAULTS = """
import os, signal, sys
import origaknit.compiler as compiler
real = compiler.compile
def compile(source, *args, **kwargs):
    fault = os.environ.get("FAULT_" + os.path.basename(str(source)).split(".")[0])
    if fault == "hang":
        if "HANGING_FD" in os.environ:  # tell the test this worker hangs now
            os.write(int(os.environ["HANGING_FD"]), b"hanging")
        signal.pause()  # until a signal stops the worker
    elif fault == "kill":
        os.kill(os.getpid(), signal.SIGKILL)
    elif fault == "memory":
        raise MemoryError
    return real(source, *args, **kwargs)
compiler.compile = compile
from origaknit.cli import main
main(sys.argv[1:])
"""


@pytest.fixture
def library(tmp_path):
    import shutil

    lib = tmp_path / "lib"
    lib.mkdir()
    svgs = sorted(PATTERNS.glob("*.svg"))
    for k in range(12):
        shutil.copy(svgs[k % len(svgs)], lib / f"p{k:02d}.svg")
    return lib


def faulty(args, faults, cwd, *, timeout=120, **popen):
    import os
    import subprocess
    import sys

    env = {**os.environ, **{f"FAULT_{name}": fault for name, fault in faults.items()}}
    return subprocess.run([sys.executable, "-c", FAULTS, *map(str, args)], env=env, cwd=cwd,
                          capture_output=True, text=True, timeout=timeout, **popen)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_a_killed_worker_fails_its_file_and_the_batch_goes_on(library, tmp_path, jobs):
    result = faulty(["compile", library, "-g", "3.2x4.1", "-o", tmp_path / "out", "-j", jobs],
                    {"p03": "kill", "p07": "memory"}, tmp_path)
    assert result.returncode == 1 and "Traceback" not in result.stderr + result.stdout
    assert "p03.svg: the worker compiling it was killed by SIGKILL" in result.stderr
    assert "p07.svg: out of memory while compiling it" in result.stderr
    assert "10 compiled, 2 failed" in result.stdout
    assert len(list((tmp_path / "out").glob("*.chart.json"))) == 10


def test_a_hanging_file_is_stopped_at_the_timeout_and_the_batch_goes_on(library, tmp_path):
    result = faulty(["compile", library, "-g", "3.2x4.1", "-o", tmp_path / "out", "-j", "2",
                     "--timeout", "2"], {"p05": "hang"}, tmp_path)
    assert result.returncode == 1
    assert "p05.svg: stopped after 2 s (--timeout)" in result.stderr
    assert "11 compiled, 1 failed" in result.stdout


def test_check_reports_a_killed_worker_as_that_pattern_s_failure(library, tmp_path):
    golden = tmp_path / "golden"
    assert faulty(["check", golden, library, "-g", "3.2x4.1", "--update"], {},
                  tmp_path).returncode == 0
    result = faulty(["check", golden, library, "-g", "3.2x4.1", "-j", "2", "--timeout", "2"],
                    {"p02": "kill", "p04": "hang"}, tmp_path)
    assert result.returncode == 1 and "Traceback" not in result.stderr
    assert "p02.svg: no longer compiles: the worker compiling it was killed by SIGKILL" \
        in result.stdout
    assert "p04.svg: no longer compiles: stopped after 2 s" in result.stdout
    assert "check: 10 same, 2 no longer compiles" in result.stdout


def test_ctrl_c_stops_a_parallel_batch_with_status_130_and_no_debris(library, tmp_path):
    import os
    import select
    import signal
    import subprocess
    import sys

    hanging, told = os.pipe()  # the worker compiling p06 writes to it as it starts to hang
    env = {**os.environ, "FAULT_p06": "hang", "HANGING_FD": str(told)}
    process = subprocess.Popen(
        [sys.executable, "-c", FAULTS, "compile", str(library), "-g", "3.2x4.1", "-o",
         str(tmp_path / "out"), "-j", "2"], env=env, cwd=tmp_path, start_new_session=True,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, pass_fds=(told,))
    os.close(told)
    try:
        # mid-batch: p06 went to the first worker to finish one of p00-p05, so at least
        # five are written; one worker hangs and the other compiles and writes the next
        assert select.select([hanging], [], [], 60)[0], "no worker reached p06"
        assert os.read(hanging, 16) == b"hanging", process.communicate(timeout=60)
    finally:
        os.close(hanging)
    assert len(list((tmp_path / "out").glob("p0[0-5].chart.json"))) >= 5
    os.killpg(process.pid, signal.SIGINT)  # as a terminal's Ctrl-C does
    out, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err + out
    assert not _leftovers(tmp_path / "out")
    if __import__("shutil").which("pgrep"):  # no worker outlives the run
        survivors = subprocess.run(["pgrep", "-s", str(process.pid)], capture_output=True)
        assert survivors.stdout.strip() == b""


def test_bad_timeouts_are_usage_errors():
    for value in ("-1", "nan", "inf"):
        result = run("compile", BASE, "-g", "3.2x4.1", "--timeout", value)
        assert result.exit_code == 2 and "--timeout" in one_line(result.output)


# --- file names and folders the batch meets ---------------------------------------------------

def test_a_glob_through_a_symlink_to_outside_compiles(tmp_path, monkeypatch):
    import shutil

    outside = tmp_path / "outside"
    outside.mkdir()
    shutil.copy(BASE, outside / "base.svg")
    (tmp_path / "lib").mkdir()
    (tmp_path / "lib" / "shared").symlink_to(outside)
    monkeypatch.chdir(tmp_path)
    result = run("compile", "lib/**/*.svg", "-g", "3.2x4.1", "-o", "out", "--timeout", "0")
    assert result.exit_code == 0 and (tmp_path / "out" / "shared" / "base.chart.json").exists()


def test_a_file_name_that_is_not_utf8_compiles(tmp_path, monkeypatch):
    import os
    import shutil

    folder = os.fsencode(tmp_path / "lib")
    os.mkdir(folder)
    shutil.copy(BASE, os.path.join(folder, b"base\xff.svg"))
    result = run("compile", os.fsdecode(folder), "-g", "3.2x4.1", "-o", tmp_path / "out")
    assert result.exit_code == 0 and "internal error" not in result.output
    import json

    (chart,) = (tmp_path / "out").glob("*.chart.json")
    assert json.loads(chart.read_text("utf-8"))["source"] == "base\ufffd.svg"


def test_thousands_of_unknown_colours_make_one_short_line():
    from origaknit.errors import PatternError
    from origaknit.io.svg import parse_svg

    lines = "".join(f'<line x1="0" y1="{k / 50:g}" x2="100" y2="{k / 50:g}" '
                    f'stroke="#{k:06x}"/>' for k in range(1_000, 4_000))
    with pytest.raises(PatternError, match=r"; and \d+ more; convention") as caught:
        parse_svg(svg(lines))
    assert len(str(caught.value)) < 2 * SHORT


@pytest.mark.parametrize("attribute, text", [("style", "stroke:red;" * 50_000),
                                             ("transform", "translate(1) " * 10_000)])
def test_css_and_transforms_beyond_their_bound_are_refused_while_parsing(attribute, text):
    from origaknit.errors import PatternError
    from origaknit.io.limits import parse_xml

    with pytest.raises(PatternError, match=f"<line> {attribute} holds"):
        parse_xml(svg(f'<line {attribute}="{text}"/>'), "SVG")
