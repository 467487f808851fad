"""Knitout: every file the tests write is knitted on the virtual knitting machine of the
knitout-interpreter package, and the fabric it makes is read back from its knit graph (loops,
their needles, stitch edges and loop crossings), not from the knitout text, and compared with
the chart cell by cell."""

from __future__ import annotations

import functools
import re
import sys
import typing
import warnings
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pytest

import origaknit
from origaknit.emit.knitout import ROW_MARK, render_knitout
from origaknit.errors import FitError, KnitoutError, OrigaknitError, UsageError
from origaknit.gauge import Gauge
from origaknit.knit import chart as C
from origaknit.knit.chart import Chart
from origaknit.machine.vbed import VBed, known_vbeds, load_vbed

from conftest import GAUGE, PATTERNS, fold_twin, svg_patterns

# the interpreter needs Python 3.11 or newer (its pyproject says so); the test extra installs it
pytest.importorskip("knitout_interpreter")

from knitout_interpreter.knitout_errors.Knitout_Error import (  # noqa: E402
    Incomplete_Knitout_Line_Error,
)
from knitout_interpreter.knitout_execution import Knitout_Executer  # noqa: E402
from knitout_interpreter.knitout_execution_structures.Knitout_Knitting_Machine import (  # noqa: E402
    Knitout_Knitting_Machine,
    Knitout_Machine_Specification,
)
from knitout_interpreter.knitout_language.Knitout_Parser import Knitout_Parser  # noqa: E402
from knitout_interpreter.knitout_operations.Knitout_Line import Knitout_Comment_Line  # noqa: E402

LIBRARY = sorted((PATTERNS / "library").glob("*.svg"))
SHIPPED = svg_patterns() + LIBRARY
#: patterns the Kniterate-like profile refuses: their yarn blocks need more than its six
#: intarsia carriers (the Kniterate back end cannot plate two carriers in one stitch)
TOO_MANY_BLOCKS = {"miura-ori.svg", "kresling.svg"}
#: header lines the interpreter (0.1.8) cannot take, stripped for the check: ``;;Width:`` has
#: no action in its grammar (an "incomplete line"), ``;;Machine:`` knows only SWG091N2, and it
#: has no extension operations (``x-stitch-number``); the knitout specification asks readers
#: to ignore unknown extensions, which is what stripping them does. The virtual machine is
#: built from the v-bed profile instead of the header.
UNREAD = (";;Width:", ";;Machine:", "x-")
#: the only warning allowed: the virtual machine models a machine with a yarn-inserting hook
#: and calls a carrier brought in with ``in`` (the Kniterate has no hook) "loose"
ALLOWED_WARNINGS = {"In_Loose_Carrier_Warning"}


@pytest.fixture(scope="module", autouse=True)
def _fast_protocol_checks() -> Iterator[None]:
    """The virtual machine checks its loops and needles against runtime Protocols at every
    step, and Python works out each answer from the instance's attributes every time (3.11
    also recomputes the Protocol's members). The classes it checks hold those attributes on
    the class, so the answer is the type's: kept per (Protocol, type). With the members cached
    too (as 3.12 does by itself) these tests run about three times faster; compared on every
    shipped pattern on both profiles, no fabric changes."""
    meta = typing._ProtocolMeta  # type: ignore[attr-defined]
    original_check = meta.__instancecheck__
    original_attrs = typing._get_protocol_attrs  # type: ignore[attr-defined]
    answers: dict[tuple[type, type], bool] = {}

    def check(cls: type, instance: object) -> bool:
        key = (cls, type(instance))
        answer = answers.get(key)
        if answer is None:
            answer = answers[key] = original_check(cls, instance)
        return answer

    if sys.version_info < (3, 12):
        typing._get_protocol_attrs = functools.lru_cache(maxsize=None)(original_attrs)  # type: ignore
    meta.__instancecheck__ = check
    try:
        yield
    finally:
        meta.__instancecheck__ = original_check
        typing._get_protocol_attrs = original_attrs  # type: ignore[attr-defined]


@pytest.fixture(scope="module", autouse=True)
def _loops_hashed_by_their_id() -> Iterator[None]:
    """A loop on the virtual machine hashes its id, its yarn (which hashes the yarn's
    properties) and its needle at every set and graph lookup, a quarter of the run. Two loops
    that are equal have the same id (its ``__eq__`` asks the base loop's, which compares ids),
    so hashing the id alone, as the base loop does, gives every lookup the same answer;
    compared on every shipped pattern on both profiles and both fusible methods, the fabric,
    the loops per course and the warnings are the same."""
    from knit_graphs.Loop import Loop
    from virtual_knitting_machine.machine_constructed_knit_graph.Machine_Knit_Loop import (
        Machine_Knit_Loop,
    )

    original = Machine_Knit_Loop.__hash__
    Machine_Knit_Loop.__hash__ = Loop.__hash__  # type: ignore[method-assign]
    try:
        yield
    finally:
        Machine_Knit_Loop.__hash__ = original  # type: ignore[method-assign]


@functools.cache
def _parser() -> Knitout_Parser:
    return Knitout_Parser()


@dataclass
class Knitted:
    """What the virtual machine made, read back into chart layers (row 0 = chart row 1)."""

    stitches: np.ndarray
    yarns: np.ndarray
    loops_per_course: list[int]
    warnings: list[str] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)


def knit(text: str, bed: VBed, width: int) -> Knitted:
    """Execute ``text`` on a virtual machine built from ``bed`` and read the fabric back.

    The program runs one section at a time (a section starts at each comment line), so the
    loops each ``; row n`` section forms are known to be that chart row's; which stitch each
    is, and its yarn, comes from the knit graph.
    """
    first = int(re.search(r"stitch 1 \(left\) = f(\d+)", text).group(1))
    panel = {int(n) for n in re.findall(r"^; thread carrier (\d+): main \+ heat-fusible",
                                        text, re.M)}
    plated = {int(n) for n in re.findall(r"^; thread carrier (\d+): heat-fusible", text, re.M)}
    kept = [line for line in text.splitlines() if not line.startswith(UNREAD)]
    program = _parser().parse_knitout_to_instructions("\n".join(kept))
    strands = 2 if plated else 1
    machine = Knitout_Knitting_Machine(Knitout_Machine_Specification(
        needle_count=bed.needles + bed.lowest_needle, carrier_count=max(bed.carriers),
        maximum_rack=bed.racking_limit,
        # the machine warns when a needle holds this many loops (counted per yarn strand)
        maximum_loop_hold=bed.tuck_loops_per_needle * strands + 1))
    sections: list[tuple[str, list]] = [("", [])]
    for line in program:
        if type(line) is Knitout_Comment_Line:
            sections.append((line.comment or "", [line]))
        else:
            sections[-1][1].append(line)
    rows: dict[int, range] = {}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        for label, lines in sections:
            if len(lines) <= 1 and not label.startswith(ROW_MARK[2:]):
                continue
            last = machine.knit_graph.last_loop
            start = 0 if last is None else last.loop_id + 1
            Knitout_Executer(lines, machine)
            last = machine.knit_graph.last_loop
            end = 0 if last is None else last.loop_id + 1
            if label.startswith(ROW_MARK[2:]):
                rows[int(label.split()[1]) - 1] = range(start, end)
    noted = [f"{type(w.message).__name__}: {str(w.message).strip()}" for w in caught
             if type(w.message).__name__ not in ALLOWED_WARNINGS]
    return _read_back(machine, rows, first, width, panel, plated, noted)


def _read_back(machine, rows: dict[int, range], first: int, width: int, panel: set[int],
               plated: set[int], noted: list[str]) -> Knitted:
    graph = machine.knit_graph
    height = len(rows)
    stitches = np.full((height, width), C.NO_STITCH, dtype="<U1")
    yarns = np.full((height, width), C.NO_YARN, dtype="<U1")
    out = Knitted(stitches, yarns, [len(rows[r]) for r in range(height)], noted)
    row_of = {i: r for r, ids in rows.items() for i in ids}

    def column(loop) -> int:
        return loop.source_needle.position - first

    def main_strand(loop) -> bool:  # a plated fusible loop is not the stitch itself
        return loop.yarn.carrier.carrier_id not in plated

    cells: dict[tuple[int, int], object] = {}
    for r, ids in rows.items():
        for i in ids:
            loop = graph.get_loop(i)
            c = column(loop)
            if not 0 <= c < width:
                out.problems.append(f"row {r + 1}: a loop on needle {c + first}, off the chart")
                continue
            if not main_strand(loop):
                yarns[r, c] = C.FUSIBLE
                continue
            if (r, c) in cells:
                out.problems.append(f"row {r + 1}, stitch {c + 1}: two loops")
            cells[r, c] = loop
            if yarns[r, c] != C.FUSIBLE:
                yarns[r, c] = C.FUSIBLE if loop.yarn.carrier.carrier_id in panel else C.MAIN
    parents = {cell: [p for p in loop.parent_loops if main_strand(p)]
               for cell, loop in cells.items()}
    for (r, c), loop in cells.items():
        if not loop.source_needle.is_front:
            stitches[r, c] = C.PURL  # formed on the back bed: a purl seen from the front
        elif not parents[r, c]:
            stitches[r, c] = C.TUCK  # laid in beside the needle's loop, pulled through nothing
        elif any(row_of.get(p.loop_id) == r - 1 and not p.parent_loops for p in parents[r, c]):
            stitches[r, c] = C.TUCK  # knits off the tuck loop of the row below
        else:
            stitches[r, c] = C.KNIT
    crossing = {"+": C.RIGHT_TWIST, "-": C.LEFT_TWIST}  # Over_Right: the left loop on top
    for (r, c) in sorted(cells):
        if stitches[r, c] not in (C.KNIT, C.PURL):
            continue
        own = [p for p in parents[r, c] if column(p) == c]
        from_right = [p for p in parents[r, c] if column(p) == c + 1]
        from_left = [p for p in parents.get((r, c + 1), []) if column(p) == c]
        if not own and from_right and from_left:  # the two wales swapped: a twist
            code = crossing.get(str(graph.braid_graph.get_crossing(from_left[0], from_right[0])),
                                "?")
            stitches[r, c] = stitches[r, c + 1] = code
        elif not own and parents[r, c] and stitches[r, c] not in (C.LEFT_TWIST, C.RIGHT_TWIST):
            out.problems.append(f"row {r + 1}, stitch {c + 1}: pulled through another wale's "
                                "loop only")
    return out


def assert_knits_as_charted(chart: Chart, bed: VBed | str) -> Knitted:
    bed = bed if isinstance(bed, VBed) else load_vbed(bed)
    text = render_knitout(chart, bed).decode("utf-8")
    made = knit(text, bed, chart.width)
    assert not made.warnings, made.warnings[:3]
    assert not made.problems, made.problems[:3]
    in_work = [int(np.count_nonzero(row != C.NO_STITCH)) for row in chart.stitches]
    stitches = [int(np.count_nonzero(row != C.NO_STITCH)) for row in made.stitches]
    assert stitches == in_work, "stitches per course differ from the chart"
    plated = [n + int(np.count_nonzero(y == C.FUSIBLE))
              for n, y in zip(in_work, made.yarns, strict=True)]
    assert made.loops_per_course in (in_work, plated), "loops per course differ from the chart"
    _same(chart.stitches, made.stitches, "stitch")
    _same(chart.yarns, made.yarns, "yarn")
    return made


def _same(expected: np.ndarray, got: np.ndarray, what: str) -> None:
    bad = np.argwhere(expected != got)
    if len(bad):
        listed = ", ".join(f"row {r + 1} stitch {c + 1}: chart {expected[r, c]} knitted "
                           f"{got[r, c]}" for r, c in bad[:5])
        pytest.fail(f"{len(bad)} {what} cells differ: {listed}")


@functools.cache
def compiled(path: Path, fusible: bool = True) -> Chart:
    return origaknit.compile(path, gauge=GAUGE, fusible=fusible)


# -- every shipped pattern, on both shipped profiles ---------------------------------------

@pytest.mark.parametrize("pattern", SHIPPED, ids=lambda p: p.name)
def test_shipped_patterns_knit_as_charted_on_the_generic_vbed(pattern: Path) -> None:
    assert_knits_as_charted(compiled(pattern), "generic")


@pytest.mark.parametrize("pattern", SHIPPED, ids=lambda p: p.name)
def test_shipped_patterns_knit_as_charted_on_the_kniterate(pattern: Path) -> None:
    chart = compiled(pattern)
    if pattern.name in TOO_MANY_BLOCKS:
        with pytest.raises(KnitoutError, match="needs more intarsia carriers than the 6"):
            render_knitout(chart, "kniterate")
        chart = compiled(pattern, fusible=False)  # main yarn only still knits
    assert_knits_as_charted(chart, "kniterate")


@pytest.mark.parametrize("svg", svg_patterns(), ids=lambda p: p.name)
def test_fold_twins_write_the_same_knitout(svg: Path) -> None:
    """The FOLD twins give the same chart, so the same knitout but for the source's name in
    the header: knitting the SVG's is knitting theirs."""
    def body(path: Path) -> list[str]:
        lines = render_knitout(compiled(path), "kniterate").decode().splitlines()
        return [line for line in lines if not line.startswith("; origaknit ")]

    assert body(fold_twin(svg)) == body(svg)


def test_each_fusible_method_on_each_profile() -> None:
    chart = compiled(PATTERNS / "preliminary-base.svg")
    assert_knits_as_charted(chart, load_vbed("generic").with_fusible("intarsia"))
    made = assert_knits_as_charted(chart, load_vbed("kniterate").with_fusible("plating"))
    assert made.loops_per_course[5] > chart.width  # the plated fusible loops are there too


def test_every_structure_is_exercised() -> None:
    """The shipped patterns between them hold every stitch and shaping the emitter writes."""
    counts = {code: sum(compiled(p).counts()[code] for p in SHIPPED) for code in "pltr"}
    assert all(counts.values()), counts
    widths = [np.count_nonzero(compiled(PATTERNS / "library" / "kaleidocycle.svg").stitches
                               != C.NO_STITCH, axis=1)]
    assert np.any(np.diff(widths[0]) > 0) and np.any(np.diff(widths[0]) < 0)


# -- shaping, edges and the limits of the profile ----------------------------------------

def _chart(rows: list[str], yarns: list[str] | None = None, units: list[str] | None = None,
           name: str = "test") -> Chart:
    """A chart from text rows, row 1 first."""
    width = len(rows[0])
    s = np.array([list(r) for r in rows], dtype="<U1")
    y = np.array([list(r) for r in yarns], dtype="<U1") if yarns else \
        np.where(s == C.NO_STITCH, C.NO_YARN, C.MAIN)
    u = np.array([list(r) for r in units], dtype="<U1") if units else \
        np.full(s.shape, C.NO_UNIT, dtype="<U1")
    assert s.shape == (len(rows), width)
    return Chart(name, Gauge(3.2, 4.1), s, y, u)


def test_two_stitch_decreases_and_increases_at_both_edges() -> None:
    chart = _chart(
        [".kkkkkkkkkkkk.", "...kkkkpkkk...", ".....kkpkk....", "...kkkkpkkkk..",
         ".kkkkkkkkkkkkk", "kkkkkkkkkkkkkk", "..kkkkkkkkkk.."],
        units=None)
    assert_knits_as_charted(chart, "kniterate")
    assert_knits_as_charted(chart, "generic")


def test_twists_and_tucks_at_the_edges() -> None:
    rows = ["kkkkkkkk", "lltttkrr", "kktttkkk", "rrkkkkll", "kkkkkkkk"]
    units = ["........", "12111.12", "..222...", "12....12", "........"]
    chart = _chart(rows, units=units)
    made = assert_knits_as_charted(chart, "generic")
    assert made.stitches[1, 0] == C.LEFT_TWIST and made.stitches[3, 0] == C.RIGHT_TWIST


def test_a_decrease_beyond_the_racking_limit_is_refused() -> None:
    chart = _chart(["kkkkkkkkkkkk", "......kkkkkk"])
    with pytest.raises(KnitoutError, match="row 2 narrows by 6 stitches at the left edge"):
        render_knitout(chart, "kniterate")


def test_stacked_tucks_beyond_the_profile_are_refused() -> None:
    chart = _chart(["kkkk", "kttk", "kttk", "kttk", "kkkk"],
                   units=["....", ".11.", ".11.", ".11.", "...."])
    strict = replace(load_vbed("kniterate"), tuck_loops_per_needle=2)
    with pytest.raises(KnitoutError, match="row 3: needle f\\d+ would hold 3 loops"):
        render_knitout(chart, strict)


def test_a_row_in_two_pieces_is_refused() -> None:
    with pytest.raises(KnitoutError, match="row 2 is not one run of stitches"):
        render_knitout(_chart(["kkkkkk", "kk..kk"]), "generic")


def test_a_chart_wider_than_the_bed_is_refused_in_one_line() -> None:
    chart = _chart(["k" * 253])
    with pytest.raises(FitError, match="253 stitches wide, more than the 252 needles"):
        render_knitout(chart, "kniterate")


# -- the check itself must be able to fail ---------------------------------------------------

def _knitted_after(chart: Chart, change, bed: str = "generic") -> Knitted:
    text = render_knitout(chart, bed).decode()
    changed = change(text)
    assert changed != text
    return knit(changed, load_vbed(bed), chart.width)


def test_the_check_sees_a_twist_crossed_the_wrong_way() -> None:
    chart = compiled(PATTERNS / "slash-valley.svg")  # left twists

    def right_loop_last(t: str) -> str:  # put the left stitch's loop back first instead
        return re.sub(r"rack -1\n((?:xfer b\d+ f\d+\n)+)rack 1\n((?:xfer b\d+ f\d+\n)+)",
                      r"rack 1\n\2rack -1\n\1", t)

    made = _knitted_after(chart, right_loop_last)
    assert np.count_nonzero(made.stitches == C.RIGHT_TWIST) == chart.counts()["l"]


def test_the_check_sees_a_missing_purl_transfer() -> None:
    chart = compiled(PATTERNS / "vertical-valley.svg")  # a purl column
    made = _knitted_after(chart, lambda t: re.sub(r"knit ([-+]) b(\d+)", r"knit \1 f\2", t))
    assert not np.any(made.stitches == C.PURL)
    assert made.warnings  # knitting an empty front needle, the loop left on the back


def test_the_check_sees_a_tuck_knitted() -> None:
    chart = compiled(PATTERNS / "horizontal-valley.svg")  # a band of tuck units

    def knit_the_tucks(t: str) -> str:
        head, mark, rows = t.partition(f"\n{ROW_MARK}1 ")
        return head + mark + rows.replace("tuck ", "knit ")

    made = _knitted_after(chart, knit_the_tucks, "kniterate")
    assert not np.any(made.stitches == C.TUCK)


# -- the file ---------------------------------------------------------------------------------

def test_header_and_conventions() -> None:
    chart = compiled(PATTERNS / "preliminary-base.svg")
    text = render_knitout(chart, "kniterate").decode()
    lines = text.splitlines()
    assert lines[:6] == [";!knitout-2", ";;Machine: Kniterate", ";;Gauge: 7", ";;Width: 252",
                         ";;Carriers: 1 2 3 4 5 6", ";;Position: Keep"]
    assert "; seen from the front of the machine the fabric shows its front" in text
    assert "stitch 1 (left) = f103, stitch 48 (right) = f150" in text  # centred on 252
    assert text.count(f"\n{ROW_MARK}") == chart.height
    assert "inhook" not in text and "releasehook" not in text  # the Kniterate has no hook
    assert "; unverified profile values" in text
    generic = render_knitout(chart, "generic").decode()
    assert "inhook 1" in generic and "releasehook 1" in generic and "outhook 1" in generic
    assert "x-stitch-number" not in generic


def test_the_interpreter_still_refuses_the_width_header() -> None:
    """Why the check strips ``;;Width:``: drop the stripping once this fails."""
    with pytest.raises(Incomplete_Knitout_Line_Error):
        _parser().parse_knitout_to_instructions(";!knitout-2\n;;Width: 252\n")


def test_seams_are_notes() -> None:
    chart = compiled(PATTERNS / "library" / "yoshimura.svg")
    text = render_knitout(chart, "kniterate").decode()
    assert f"; seams, sewn after knitting ({len(chart.joins)} join edges):" in text


def test_same_chart_same_bytes() -> None:
    chart = compiled(PATTERNS / "library" / "kaleidocycle.svg")
    assert render_knitout(chart, "kniterate") == render_knitout(chart, "kniterate")


def test_cli_writes_stem_k(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from origaknit.cli import main

    runner = CliRunner()
    result = runner.invoke(main, ["compile", str(PATTERNS / "vertical-valley.svg"), "-g", GAUGE,
                                  "-f", "knitout", "--vbed", "generic", "-o", str(tmp_path)])
    assert result.exit_code == 0, result.output
    written = tmp_path / "vertical-valley.k"
    assert written.read_text().startswith(";!knitout-2\n;;Machine: SWG091N2\n")
    wide = runner.invoke(main, ["compile", str(PATTERNS / "library" / "miura-ori.svg"), "-g",
                                GAUGE, "-f", "knitout,json", "-o", str(tmp_path / "m")])
    assert wide.exit_code == 1
    assert "needs more intarsia carriers" in wide.output and "Traceback" not in wide.output
    assert not (tmp_path / "m").exists() or not any((tmp_path / "m").iterdir())
    bad = runner.invoke(main, ["compile", str(PATTERNS / "vertical-valley.svg"), "-g", GAUGE,
                               "-f", "knitout", "--vbed", "nope", "-o", str(tmp_path)])
    assert bad.exit_code == 2 and "unknown v-bed 'nope'" in bad.output


# -- profiles ---------------------------------------------------------------------------------

def test_shipped_profiles_load() -> None:
    assert known_vbeds() == ["generic", "kniterate"]
    kniterate = load_vbed("kniterate")
    assert (kniterate.needles, kniterate.gauge, kniterate.carriers) == (252, 7, (1, 2, 3, 4, 5, 6))
    assert kniterate.yarn_in == "in" and not kniterate.sliders
    assert kniterate.fusible_method == "intarsia"
    assert load_vbed("generic").fusible_method == "plating"


def test_a_users_profile_file(tmp_path: Path) -> None:
    text = (Path(origaknit.__file__).parent / "data" / "vbeds" / "kniterate.yaml").read_text()
    path = tmp_path / "mine.yaml"
    path.write_text(text.replace("needles: 252", "needles: 40"))
    assert load_vbed(str(path)).needles == 40
    with pytest.raises(FitError, match="more than the 40 needles"):
        render_knitout(compiled(PATTERNS / "preliminary-base.svg"), str(path))
    path.write_text(text.replace("yarn_in: in", "yarn_in: sideways"))
    with pytest.raises(OrigaknitError, match="malformed v-bed profile \\(yarn_in must be"):
        load_vbed(str(path))
    path.write_text("name: [")
    with pytest.raises(OrigaknitError, match="mine.yaml: malformed YAML at line 1"):
        load_vbed(str(path))
    with pytest.raises(UsageError, match="cannot read v-bed profile: no such file"):
        load_vbed(str(tmp_path / "missing.yaml"))


def test_a_project_file_picks_the_vbed(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from origaknit.cli import main

    pattern = tmp_path / "sample.svg"
    pattern.write_bytes((PATTERNS / "vertical-valley.svg").read_bytes())
    (tmp_path / "origaknit.yaml").write_text(f"gauge: {GAUGE}\nformat: knitout\nvbed: generic\n")
    result = CliRunner().invoke(main, ["compile", str(pattern), "-o", str(tmp_path / "out")])
    assert result.exit_code == 0, result.output
    assert ";;Machine: SWG091N2" in (tmp_path / "out" / "sample.k").read_text()
