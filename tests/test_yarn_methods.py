"""How the fusible yarn goes in (``--yarns``): intarsia, plated and laid-in knit the same chart
cell for cell, each is modelled on the bed (its strands, their paths and lengths), and auto
keeps the quickest with every method's figures."""

import copy
import json
from functools import cache

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given
from hypothesis import strategies as st

import origaknit
from origaknit.cli import main
from origaknit.knit import chart as C
from origaknit.knit.chart import Chart
from origaknit.knit.stitching import narrow_fusible
from origaknit.machine.bed import replay
from origaknit.machine.plan import YARN_METHODS, build_plan

from conftest import GAUGE, PATTERNS

SHIPPED = sorted([*PATTERNS.glob("*.svg"), *(PATTERNS / "library").glob("*.svg")])
FLAGSHIPS = {"preliminary-base": PATTERNS / "preliminary-base.svg",
             "miura-ori": PATTERNS / "library" / "miura-ori.svg",
             "yoshimura": PATTERNS / "library" / "yoshimura.svg",
             "kresling": PATTERNS / "library" / "kresling.svg"}
#: strands laid by hand in one row at most, as the issue measured them on today's charts
MOST = {"plated": {"preliminary-base": 5, "miura-ori": 7, "yoshimura": 14, "kresling": 14},
        "laid-in": {"preliminary-base": 4, "miura-ori": 6, "yoshimura": 13, "kresling": 13}}


@cache
def chart_of(path):
    return origaknit.compile(path, GAUGE)


@cache
def plan_of(path, yarns, machine="sk840"):
    plan = build_plan(chart_of(path), machine, yarns=yarns)
    return plan, plan.to_json()


def failures(doc):
    out = {}
    for c in replay(doc).errors:
        out.setdefault(c.kind, set()).add(c.row)
    return out


@pytest.mark.parametrize("machine", ["sk840", "sk840-noribber"])
@pytest.mark.parametrize("svg", SHIPPED, ids=lambda p: p.stem)
def test_every_method_knits_the_same_chart(svg, machine):
    chart = chart_of(svg)
    for method in YARN_METHODS:
        plan, text = plan_of(svg, method, machine)
        assert plan.yarn_method == method
        result = replay(json.loads(text))
        assert result.errors == [], (method, [c.text() for c in result.errors[:2]])
        stitches, yarns = plan.expected_layers()
        assert np.array_equal(result.yarns, chart.yarns), method
        assert np.array_equal(result.stitches, stitches), method


@pytest.mark.parametrize("name", FLAGSHIPS)
def test_strands_per_row_at_or_under_the_measured_figures(name):
    for method, most in MOST.items():
        plan, _ = plan_of(FLAGSHIPS[name], method)
        assert plan.summary().strands_max <= most[name]
    intarsia, _ = plan_of(FLAGSHIPS[name], "intarsia")
    laid_in, _ = plan_of(FLAGSHIPS[name], "laid-in")
    # laid in on the main carriage: no carriage change, no AG24 row, no hand tuck
    assert laid_in.summary().carriage_changes == 0
    assert all(p.carriage == "main" for p in laid_in.passes)
    assert "hand tucks" not in laid_in.burden()
    assert laid_in.summary().strands_max < intarsia.summary().strands_max


def test_plated_rows_lay_one_main_strand_and_fusible_strands_over_it():
    plan, text = plan_of(FLAGSHIPS["miura-ori"], "plated")
    doc = json.loads(text)
    row = next(p for p in doc["passes"] if p["carriage"] == "intarsia")
    yarns = [b["yarn"] for b in row["blocks"]]
    assert yarns.count("main") == 1 and set(yarns) == {"main", "fusible"}
    main = next(b for b in row["blocks"] if b["yarn"] == "main")
    assert main["needles"] == row["needles_in_work"]  # across the whole row
    # no interlocking crossings: the main yarn is continuous
    assert all(b.crossings == 0 for b in plan.balls)


def seeded_float(doc):
    """Drop a fusible ball's cut and rejoin: its strand is carried over crease cells."""
    seeded = copy.deepcopy(doc)
    cut = next((p, op) for p in seeded["passes"] for op in p["operations"]
               if op["kind"] == "cut_ball" and "fusible" in op["reason"])
    p, op = cut
    p["operations"].remove(op)
    rejoin_row = seeded["passes"][op["rejoin_row"] - 1]
    rejoin = next(o for o in rejoin_row["operations"]
                  if o["kind"] == "rejoin" and o["ball"] == op["ball"])
    rejoin_row["operations"].remove(rejoin)  # carried instead, from where it hangs
    rejoin_row["operations"].append({"kind": "carry", "when": "before", "ball": op["ball"],
                                     "needles": [op["needles"][0], rejoin["needles"][0]]})
    for q in seeded["passes"][p["row"]:op["rejoin_row"] - 1]:  # parked out of the way
        if q["carriage"] == "main" and not q.get("blocks"):
            q["operations"].insert(0, {"kind": "park_yarns", "when": "before",
                                       "needles": op["needles"], "balls": [op["ball"]],
                                       "parked": True, "method": "park_yarns"})
            break
    nxt = seeded["passes"][op["rejoin_row"] - 1]
    nxt["operations"].insert(0, {"kind": "park_yarns", "when": "before",
                                 "needles": op["needles"], "balls": [op["ball"]],
                                 "parked": False, "method": "unpark_yarns"})
    return seeded


@pytest.mark.parametrize("method", YARN_METHODS)
def test_each_method_refuses_a_fusible_float_across_a_crease(method):
    _, text = plan_of(FLAGSHIPS["miura-ori"], method)
    doc = json.loads(text)
    assert replay(doc).ok
    assert "fusible over crease" in failures(seeded_float(doc))


@pytest.mark.parametrize("method", YARN_METHODS)
def test_each_method_refuses_a_missing_strand(method):
    _, text = plan_of(FLAGSHIPS["miura-ori"], method)
    doc = json.loads(text)
    seeded = copy.deepcopy(doc)
    if method == "laid-in":
        # the panels' needles left in B: the laid strand is not knitted in
        for p in seeded["passes"]:
            p["operations"] = [op for op in p["operations"]
                               if not (op["kind"] == "position" and op["to"] == "D")]
        assert "strand missing" in failures(seeded)
        return
    # a ball that was cut is laid again without being joined
    p = next(p for p in seeded["passes"]
             if any(op["kind"] == "rejoin" for op in p["operations"]))
    p["operations"] = [op for op in p["operations"] if op["kind"] != "rejoin"]
    assert "rejoin" in failures(seeded)


def test_auto_keeps_the_quickest_and_says_why_with_every_method():
    chart = chart_of(FLAGSHIPS["yoshimura"])
    auto = build_plan(chart, yarns="auto")
    choice = auto.yarn_choice
    assert choice is not None and choice.method == auto.yarn_method
    times = {m.method: m.seconds for m in choice.methods}
    assert set(times) == set(YARN_METHODS)
    assert times[choice.method] == min(times.values())
    assert choice.method in choice.reason
    doc = auto.to_dict()
    assert doc["yarns"]["option"] == "auto" and len(doc["yarns"]["methods"]) == 3
    from origaknit.emit.instructions import render_instructions

    text = render_instructions(auto)
    assert "| `--yarns` | strands laid per row (max, mean) |" in text
    assert f"| {choice.method} (chosen) |" in text


def test_a_profile_enabling_only_intarsia_keeps_it(tmp_path):
    profile = tmp_path / "mine.yaml"
    profile.write_text("extends: sk840\nyarn_methods: [intarsia]\n", encoding="utf-8")
    plan = build_plan(chart_of(FLAGSHIPS["preliminary-base"]), str(profile), yarns="auto")
    assert plan.yarn_method == "intarsia"


def test_yarns_on_the_command_line_and_in_the_project_file(tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["compile", str(FLAGSHIPS["preliminary-base"]), "-g",
                                       GAUGE, "-f", "plan", "-o", str(out), "-q",
                                       "--yarns", "plated"])
    assert result.exit_code == 0, result.output
    doc = json.loads((out / "preliminary-base.plan.json").read_text("utf-8"))
    assert doc["yarns"]["method"] == "plated"
    result = CliRunner().invoke(main, ["compile", str(FLAGSHIPS["preliminary-base"]), "-g",
                                       GAUGE, "--yarns", "woven"])
    assert result.exit_code == 2 and "Traceback" not in result.output
    project = tmp_path / "proj"
    project.mkdir()
    (project / "origaknit.yaml").write_text("gauge: 3.2x4.1\nyarns: laid-in\n", "utf-8")
    pattern = project / "base.svg"
    pattern.write_bytes(FLAGSHIPS["preliminary-base"].read_bytes())
    result = CliRunner().invoke(main, ["compile", str(pattern), "-f", "plan", "-o",
                                       str(project), "-q"])
    assert result.exit_code == 0, result.output
    doc = json.loads((project / "base.plan.json").read_text("utf-8"))
    assert doc["yarns"]["method"] == "laid-in" and doc["yarns"]["option"] == "laid-in"
    result = CliRunner().invoke(main, ["config", str(pattern)])
    assert "laid-in" in result.output


# --min-fusible ----------------------------------------------------------------------------



def runs(row):
    out, start = [], None
    for i, y in enumerate([*row, "."]):
        if y == C.FUSIBLE and start is None:
            start = i
        elif y != C.FUSIBLE and start is not None:
            out.append((start, i - start))
            start = None
    return out


@given(st.lists(st.text(alphabet="aaff.", min_size=1, max_size=30), min_size=1, max_size=8),
       st.integers(1, 8))
def test_narrow_fusible_blocks_go_to_main_and_the_rest_stay(rows, least):
    width = max(len(r) for r in rows)
    yarns = np.array([list(r.ljust(width, ".")) for r in rows], dtype="<U1")
    out = narrow_fusible(yarns, least)
    assert ((out == yarns) | ((yarns == C.FUSIBLE) & (out == C.MAIN))).all()
    for before, after in zip(yarns.tolist(), out.tolist(), strict=True):
        assert all(length >= least for _, length in runs(after))
        assert [r for r in runs(before) if r[1] >= least] == runs(after)


def test_min_fusible_in_the_chart_json_the_report_and_the_plan(tmp_path):
    path = FLAGSHIPS["yoshimura"]
    plain = chart_of(path)
    chart = origaknit.compile(path, GAUGE, min_fusible=3)
    assert chart.min_fusible == 3 and (chart.stitches == plain.stitches).all()
    assert (chart.yarns == C.FUSIBLE).sum() < (plain.yarns == C.FUSIBLE).sum()
    doc = json.loads(chart.to_json())
    assert doc["min_fusible"] == 3 and Chart.from_dict(doc).min_fusible == 3
    assert "min_fusible" not in json.loads(plain.to_json())  # the paper's chart unchanged
    from origaknit.analysis.report import predict

    text = predict(chart, origaknit.CompileOptions(gauge=GAUGE, min_fusible=3)).to_markdown()
    assert "--min-fusible 3" in text
    # over the profile's limit, the plan says which --min-fusible brings it under
    plated, _ = plan_of(path, "plated")
    (advice,) = [c for c in plated.checks if c.kind == "fewer strands"]
    assert "--min-fusible 2 brings every row to" in advice.message
    fewer = build_plan(chart, yarns="plated")
    assert fewer.summary().strands_max < plated.summary().strands_max
    assert not [c for c in fewer.checks if c.kind == "fewer strands"]
