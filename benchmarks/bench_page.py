"""Benchmark: the knitting page (``--format html``) of the 200 x 1000 benchmark chart.

What it measures
----------------
The Miura-like 200 x 1000 pattern of ``bench_compile.py`` (built in code) is compiled once,
then, best and median of ``--repeat`` runs (default 3):

* plan    ``build_plan`` with its bed replay (what every plan format costs)
* report  the fold report's ``predict`` (the page's expected R per crease)
* page    ``render_page`` of that plan and report (the page alone, plan given)

and the sizes of ``plan.json`` and the page. In headless Chromium (Debian's ``chromium``, driven
by Playwright's Python package; skipped when either is missing): the time from opening the page
to its first drawn row, and the milliseconds per row step (50 steps, inside the page).

Targets: writing the page takes at most the time of its plan; the page is at most twice the size
of plan.json; in the browser the page opens within 3 s and a row step takes under 50 ms (no lag
at the machine). PASS/MISS is printed per target; the exit status is 0 either way (1 only if the
benchmark itself breaks).

How to run
----------
    python benchmarks/bench_page.py              # table
    python benchmarks/bench_page.py --repeat 5   # more runs
    python benchmarks/bench_page.py --json       # machine-readable results on stdout
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_compile import GAUGE, build_pattern, measure  # noqa: E402

import origaknit  # noqa: E402
from origaknit.analysis.report import predict  # noqa: E402
from origaknit.emit.page import render_page  # noqa: E402
from origaknit.machine.plan import build_plan  # noqa: E402
from origaknit.options import CompileOptions  # noqa: E402

OPEN_S, STEP_MS, SIZE_RATIO = 3.0, 50.0, 2.0


def browser_timings(page: Path) -> dict[str, float] | None:
    """Seconds to open the page and draw its first row, and ms per row step, in Chromium."""
    executable = shutil.which("chromium") or shutil.which("chromium-browser")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        return None
    if executable is None:
        return None
    with sync_playwright() as driver:
        browser = driver.chromium.launch(executable_path=executable, args=[
            "--no-sandbox", "--disable-gpu", "--disable-background-networking"])
        tab = browser.new_page(viewport={"width": 1280, "height": 900})
        start = time.perf_counter()
        tab.goto(page.as_uri())
        tab.wait_for_selector("html[data-ready]")
        opened = time.perf_counter() - start
        step = tab.evaluate("""() => { const next = document.getElementById("next");
            const t0 = performance.now();
            for (let i = 0; i < 50; i++) next.click();
            return (performance.now() - t0) / 50; }""")
        browser.close()
    return {"open_s": opened, "step_ms": float(step)}


def run(repeat: int) -> dict[str, Any]:
    options = CompileOptions.of(None, gauge=GAUGE)
    chart = origaknit.compile(build_pattern(), options=options)
    if (chart.width, chart.height) != (200, 1000):
        raise SystemExit(f"the benchmark chart is {chart.width} x {chart.height}, not 200 x 1000")
    plan_t, plan = measure(lambda: build_plan(chart, options=options), repeat)
    report_t, report = measure(lambda: predict(chart, options), repeat)
    page_t, page = measure(lambda: render_page(plan, report), repeat)
    plan_bytes = len(plan.to_json().encode("utf-8"))
    out: dict[str, Any] = {
        "chart": [chart.width, chart.height],
        "rows": len(plan.passes),
        "seconds": {name: {"best": min(t), "median": statistics.median(t)}
                    for name, t in (("plan", plan_t), ("report", report_t), ("page", page_t))},
        "bytes": {"plan.json": plan_bytes, "page": len(page)},
    }
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "bench.knit.html"
        path.write_bytes(page)
        out["browser"] = browser_timings(path)
    return out


def targets(res: dict[str, Any]) -> list[tuple[str, bool]]:
    s, b = res["seconds"], res["bytes"]
    checks = [("page written in at most the plan's time", s["page"]["best"] <= s["plan"]["best"]),
              (f"page at most {SIZE_RATIO:g}x plan.json", b["page"] <= SIZE_RATIO * b["plan.json"])]
    if res["browser"] is not None:
        checks += [(f"opens within {OPEN_S:g} s", res["browser"]["open_s"] <= OPEN_S),
                   (f"a row step under {STEP_MS:g} ms", res["browser"]["step_ms"] < STEP_MS)]
    return checks


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    res = run(max(1, args.repeat))
    res["targets"] = {name: ok for name, ok in targets(res)}
    if args.json:
        print(json.dumps(res, indent=1))
        return 0
    print(f"knitting page of the {res['chart'][0]} x {res['chart'][1]} chart "
          f"({res['rows']} rows), best of {args.repeat}")
    for name, t in res["seconds"].items():
        print(f"  {name:8s} {t['best'] * 1000:8.0f} ms  (median {t['median'] * 1000:.0f} ms)")
    b = res["bytes"]
    print(f"  plan.json {b['plan.json'] / 1e6:.2f} MB, page {b['page'] / 1e6:.2f} MB "
          f"({b['page'] / b['plan.json']:.2f}x)")
    if res["browser"] is None:
        print("  browser: skipped (no chromium or no playwright)")
    else:
        print(f"  browser: opens in {res['browser']['open_s']:.2f} s, "
              f"{res['browser']['step_ms']:.1f} ms a row step")
    for name, ok in res["targets"].items():
        print(f"  {'PASS' if ok else 'MISS'}  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
