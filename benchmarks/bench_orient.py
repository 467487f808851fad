"""Benchmark: the fold report and the choice of orientation, on the 200 x 1000 chart and on
the shipped library.

What it measures
----------------
* report    ``origaknit.analysis.report.predict`` on the 200 x 1000 chart of
  ``bench_compile.py`` (thousands of creases), and the Markdown and JSON it renders.
* orient    ``origaknit.analysis.orient.rank`` on that pattern (the eight orientations; the four
  quarter-turned ones are 780 stitches wide and are refused before their grid is laid), and
  the same work done by hand: ``origaknit.compile`` + ``build_plan`` + ``predict`` for each
  orientation that fits, so the ranking's own overhead shows.
* library   ``rank`` on each pattern of ``patterns/library`` (all eight orientations fit).

Targets: the report of the 200 x 1000 chart under 0.25 s; ranking no more than 10 % slower
than compiling, planning and reporting each orientation one by one (the ranking adds nothing
but the scoring). Best and median of ``--repeat`` runs (default 3). PASS/MISS is printed per
target; the exit status is 0 either way.

How to run
----------
    python benchmarks/bench_orient.py
    python benchmarks/bench_orient.py --repeat 5 --json
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from pathlib import Path
from typing import Any

from bench_compile import GAUGE, build_pattern, measure

import origaknit
from origaknit.analysis.orient import rank
from origaknit.analysis.report import predict
from origaknit.compiler import compile_drawing, read_source
from origaknit.errors import FitError
from origaknit.machine.plan import build_plan
from origaknit.options import CompileOptions
from origaknit.pattern.orientation import Orientation

LIBRARY = Path(__file__).resolve().parent.parent / "patterns" / "library"
REPORT_TARGET_S = 0.25
RANK_OVERHEAD = 1.10


def _by_hand(pattern: Any, options: CompileOptions) -> int:
    fitted = 0
    for how in Orientation.all():
        try:
            chart = origaknit.compile(pattern, options=CompileOptions.of(
                options, orient=str(how.degrees), flip=how.turned_over))
        except FitError:
            continue
        build_plan(chart, options=options)
        predict(chart, options)
        fitted += 1
    return fitted


def run(repeat: int) -> dict[str, Any]:
    options = CompileOptions(gauge=GAUGE)
    pattern = build_pattern()
    chart = origaknit.compile(pattern, options=options)
    assert (chart.width, chart.height) == (200, 1000), (chart.width, chart.height)
    out: dict[str, Any] = {"chart": f"{chart.width} x {chart.height}",
                           "creases": len(chart.crease_sources)}

    def stage(name: str, fn: Any) -> Any:
        times, result = measure(fn, repeat)
        out[name] = {"best": min(times), "median": statistics.median(times)}
        return result

    report = stage("report (predict)", lambda: predict(chart, options))
    stage("report Markdown + JSON", lambda: (report.to_markdown(), report.to_json()))
    ranking = stage("orient (rank, 8 orientations)",
                    lambda: rank(read_source(pattern, options), options, compile_drawing))
    out["fitting orientations"] = sum(1 for c in ranking.candidates if c.usable)
    stage("by hand (compile + plan + report each)", lambda: _by_hand(pattern, options))
    for path in sorted(LIBRARY.glob("*.svg")):
        stage(f"orient {path.name}",
              lambda p=path: rank(read_source(p, options), options, compile_drawing))
    out["characterised creases"] = len(report.characterised)
    out["weak creases"] = len(report.weak)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per stage (default 3)")
    parser.add_argument("--json", action="store_true", help="print results as JSON")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    res = run(args.repeat)
    report_ok = res["report (predict)"]["best"] <= REPORT_TARGET_S
    ratio = (res["orient (rank, 8 orientations)"]["best"]
             / res["by hand (compile + plan + report each)"]["best"])
    res["targets"] = {"report": report_ok, "rank overhead": ratio <= RANK_OVERHEAD,
                      "rank / by hand": round(ratio, 3)}
    if args.json:
        json.dump(res, sys.stdout, indent=2)
        print()
        return 0
    print(f"chart {res['chart']}, {res['creases']} creases "
          f"({res['characterised creases']} characterised, {res['weak creases']} weak), "
          f"{res['fitting orientations']} of 8 orientations fit")
    for name, value in res.items():
        if isinstance(value, dict) and "best" in value:
            print(f"  {name:<45} best {value['best'] * 1000:8.0f} ms   median "
                  f"{value['median'] * 1000:8.0f} ms")
    print(f"  report under {REPORT_TARGET_S * 1000:.0f} ms: "
          f"{'PASS' if report_ok else 'MISS'}")
    print(f"  rank at most {RANK_OVERHEAD - 1:.0%} slower than the work by hand: {ratio:.2f} "
          f"{'PASS' if ratio <= RANK_OVERHEAD else 'MISS'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
