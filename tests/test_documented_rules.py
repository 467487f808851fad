"""Rules the README states that no other test pinned down: each test here fails if its rule
is dropped or turned around (the nearest project file, the ribber's set-up cost in
``--purl auto``, the length check when pairing seam edges)."""

from __future__ import annotations

from importlib import resources
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

import origaknit
from origaknit.cli import main
from origaknit.gauge import Gauge
from origaknit.knit.chart import Chart
from origaknit.machine.plan import build_plan
from origaknit.machine.profile import load_machine
from origaknit.pattern.model import Crease, CreasePattern
from origaknit.pattern.seams import seam_indices

from conftest import PATTERNS, write

# -- the nearest origaknit.yaml wins ----------------------------------------------------------


@pytest.fixture
def nested(tmp_path: Path) -> Path:
    """A project file in ``lab/`` and another in ``lab/sub/``, a pattern in each folder and
    one in ``lab/sub/deeper/`` (which has none)."""
    lab = tmp_path / "lab"
    for folder in (lab, lab / "sub", lab / "sub" / "deeper"):
        folder.mkdir(parents=True)
        write(folder, "p.svg", (PATTERNS / "vertical-valley.svg").read_text())
    write(lab, "origaknit.yaml", "gauge: 2x2\npurl: latch\n")
    write(lab / "sub", "origaknit.yaml", "gauge: 3x4\n")
    return lab


def test_the_nearest_project_file_wins(nested: Path) -> None:
    from origaknit.cli.project import find_project, options_for

    sub = nested / "sub"
    assert find_project(nested / "p.svg") == (nested / "origaknit.yaml").resolve()
    assert find_project(sub / "p.svg") == (sub / "origaknit.yaml").resolve()
    assert find_project(sub / "deeper" / "p.svg") == (sub / "origaknit.yaml").resolve()
    assert str(options_for(nested / "p.svg", {}).gauge) == "2x2"
    assert str(options_for(sub / "p.svg", {}).gauge) == "3x4"
    # the nearer file replaces the one above: a key only the upper file sets is not applied
    assert options_for(sub / "deeper" / "p.svg", {}).purl == "auto"
    assert options_for(nested / "p.svg", {}).purl == "latch"


def test_config_names_the_nearest_project_file(nested: Path) -> None:
    result = CliRunner().invoke(main, ["config", str(nested / "sub" / "deeper" / "p.svg")])
    assert result.exit_code == 0, result.output
    nearest = str((nested / "sub" / "origaknit.yaml").resolve())
    assert f"(project file {nearest})" in result.output.splitlines()[0]
    (gauge,) = [line.split() for line in result.output.splitlines()
                if line.split()[:1] == ["gauge"]]
    assert gauge == ["gauge", "3x4", nearest]


# -- --purl auto counts the ribber's set-up, once --------------------------------------------

def purl_columns(rows: int, columns: int = 1) -> Chart:
    """Main yarn only, all main-carriage rows: ``columns`` purl columns ``rows`` long."""
    s = np.array([list("k" + "pk" * columns)] * rows, dtype="<U1")
    return Chart("hand", Gauge(3.0, 4.0), s, np.full(s.shape, "a", dtype="<U1"),
                 np.full(s.shape, ".", dtype="<U1"))


def saving(rows: int) -> float:
    """Seconds the ribber saves on one purl run of ``rows`` rows, set-up left out: a latch
    re-form of every row against two transfers."""
    machine = load_machine("sk840")
    return (machine.time("reform") + rows * machine.time("reform_row")
            - 2 * machine.time("transfer"))


def test_the_ribber_must_save_more_than_its_set_up() -> None:
    setup = load_machine("sk840").time("ribber_setup")
    below = max(n for n in range(1, 1_000) if saving(n) <= setup)
    assert saving(below) > 0  # the ribber wins on this run's own operations...
    plan = build_plan(purl_columns(below))
    assert (plan.purl.ribber_runs, plan.purl.latch_runs) == (0, 1)  # ...but not its set-up
    assert "less work than raising the ribber" in plan.purl.reason
    assert not [op for p in plan.passes for op in p.operations if op.kind == "raise_ribber"]
    plan = build_plan(purl_columns(below + 1))
    assert (plan.purl.ribber_runs, plan.purl.latch_runs) == (1, 0)
    assert "long run(s) go on the ribber" in plan.purl.reason


def test_the_ribber_set_up_is_counted_once_for_all_runs() -> None:
    setup = load_machine("sk840").time("ribber_setup")
    rows = min(n for n in range(1, 1_000) if saving(n) > setup / 2)
    assert saving(rows) <= setup  # one such run alone is latched...
    assert build_plan(purl_columns(rows)).purl.ribber_runs == 0
    plan = build_plan(purl_columns(rows, columns=2))  # ...two share one set-up
    assert (plan.purl.ribber_runs, plan.purl.latch_runs) == (2, 0)


def test_the_set_up_cost_is_the_profile_s(tmp_path: Path) -> None:
    data = yaml.safe_load(resources.files("origaknit").joinpath(
        "data/machines/sk840.yaml").read_text())

    def ribber_runs(setup: float) -> int:
        data["times_s"]["ribber_setup"] = setup
        path = write(tmp_path, f"ribber-{setup:g}.yaml", yaml.safe_dump(data))
        return build_plan(chart, str(path)).purl.ribber_runs

    chart = purl_columns(10)  # a short run, latched with the shipped set-up time
    assert build_plan(chart).purl.ribber_runs == 0
    assert ribber_runs(0) == 1
    assert ribber_runs(saving(10) - 1) == 1
    assert ribber_runs(saving(10)) == 0  # a tie is not less work: no ribber


# -- seam edges pair only with an edge of the same length ------------------------------------

def join(x1: float, y1: float, x2: float, y2: float, name: str) -> Crease:
    return Crease(x1, y1, x2, y2, "J", name)


def test_join_edges_of_different_lengths_are_not_a_seam() -> None:
    left, right = join(0, 0, 0, 100, "left"), join(100, 40, 100, 100, "right")
    assert seam_indices([left, right]) == ()
    assert seam_indices([left, join(100, 0, 100, 100, "right")]) == ((0, 1),)
    # within the tolerance (1 % of the longer edge) they are one seam, beyond it not
    assert seam_indices([left, join(100, 0, 100, 100.5, "right")]) == ((0, 1),)
    assert seam_indices([left, join(100, 0, 100, 102, "right")]) == ()


def test_the_length_picks_each_edge_s_partner_among_parallel_ones() -> None:
    # four parallel joins, two long and two short: by length each has one partner
    joins = [join(0, 0, 0, 100, "a"), join(100, 0, 100, 40, "b"), join(200, 0, 200, 100, "c"),
             join(300, 0, 300, 40, "d")]
    assert seam_indices(joins) == ((0, 2), (1, 3))


def test_a_compiled_pattern_checks_only_seams_of_equal_length() -> None:
    # the right side is a boundary below y=40 and a join above it: 60 mm against the left's
    # 100 mm, so no seam; the crease that meets only the left join warns of nothing
    segments = [(0, 0, 100, 0, "B"), (100, 0, 100, 40, "B"), (100, 40, 100, 100, "J"),
                (100, 100, 0, 100, "B"), (0, 100, 0, 0, "J"), (0, 30, 100, 33, "M")]
    pattern = CreasePattern.from_segments([s[:4] for s in segments], [s[4] for s in segments],
                                          sources=[f"e{i}" for i in range(len(segments))])
    chart = origaknit.compile(pattern, "2x2")
    assert len(chart.joins) == 2
    assert not [w for w in chart.warnings if "seam" in w], chart.warnings
