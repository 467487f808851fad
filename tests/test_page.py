"""The knitting page (``--format html``): self-contained, deterministic, and followed in a real
browser (headless Chromium) row by row against the plan it was written from.

The browser tests need Debian's ``chromium`` (``.ci/run`` installs it) and Playwright's Python
package, which drives that browser without downloading one. Outside CI they are skipped when
either is missing; in CI (``CI=true``) a missing browser fails them.
"""

from __future__ import annotations

import json
import os
import re
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from origaknit.cli import main as cli_main

from conftest import GAUGE, PATTERNS

BASE = PATTERNS / "preliminary-base.svg"
IN_CI = os.environ.get("CI", "").lower() in ("1", "true", "yes")
#: under pytest-xdist the page's tests run in one worker, which launches the browser once
pytestmark = pytest.mark.xdist_group("browser")


def compile_page(out: Path, *extra: str, source: Path = BASE) -> tuple[Path, dict]:
    """Compile ``source`` with the page and the plan; the page's path and plan.json."""
    result = CliRunner().invoke(cli_main, ["compile", str(source), "-g", GAUGE, "-f",
                                           "plan,html", "-o", str(out), "-q", *extra])
    assert result.exit_code == 0, result.output
    plan = json.loads((out / f"{source.stem}.plan.json").read_text(encoding="utf-8"))
    return out / f"{source.stem}.knit.html", plan


@pytest.fixture(scope="module")
def base_page(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict]:
    return compile_page(tmp_path_factory.mktemp("page"))


def page_data(page: Path) -> dict:
    text = page.read_text(encoding="utf-8")
    found = re.search(r'<script id="plan-data" type="application/json">(.*?)</script>', text,
                      re.S)
    assert found
    return json.loads(found.group(1))


# -- the file ---------------------------------------------------------------------------------
def test_page_is_self_contained(base_page: tuple[Path, dict]) -> None:
    page, plan = base_page
    text = page.read_text(encoding="utf-8")
    for outside in ("http://", "https://", "<link", " src=", "@import", "url(", "fetch(",
                    "XMLHttpRequest", "WebSocket"):
        assert outside not in text, outside
    assert "default-src 'none'" in text  # and the page forbids itself any request
    size = page.stat().st_size
    plan_size = (page.parent / "preliminary-base.plan.json").stat().st_size
    assert size <= 2 * plan_size


def test_page_rows_follow_the_plan(base_page: tuple[Path, dict]) -> None:
    page, plan = base_page
    data = page_data(page)
    assert data["source"] == plan["source"] == "preliminary-base.svg"
    assert len(data["rows"]) == len(plan["passes"])
    for row, p in zip(data["rows"], plan["passes"], strict=True):
        assert row["rc"] == p["rc"]
        assert (row["from"], row["to"]) == (("COR", "COL") if p["direction"] == "right-to-left"
                                            else ("COL", "COR"))
        balls = sorted(b["ball"] for b in p.get("blocks", []))
        assert sorted(y["ball"] for y in row["yarns"]) == balls
        assert len(row["crosses"]) == sum(op["kind"] == "cross" for op in p["operations"])
    assert data["size"] == {"stitches": 48, "rows": 62}
    assert len(data["layers"]["stitches"]) == 48 * 62


def test_page_is_deterministic_and_hashed_by_its_plan(tmp_path: Path) -> None:
    first, _ = compile_page(tmp_path / "a")
    again, _ = compile_page(tmp_path / "b")
    other, _ = compile_page(tmp_path / "c", "--yarns", "intarsia")
    assert first.read_bytes() == again.read_bytes()
    assert page_data(first)["hash"] == page_data(again)["hash"]
    assert page_data(first)["hash"] != page_data(other)["hash"]


def test_page_names_every_crease_cell(base_page: tuple[Path, dict]) -> None:
    data = page_data(base_page[0])
    creases = data["creases"]
    ids = {c["id"] for c in creases}
    assert "line#horizontal (valley)" in ids
    horizontal = next(c for c in creases if c["id"] == "line#horizontal (valley)")
    assert horizontal["class"] == "horizontal" and horizontal["stitch"] == "tuck"
    assert horizontal["r"] is not None
    # every crease cell of the chart is in a run; no panel cell is
    width = data["size"]["stitches"]
    covered = set()
    runs = data["cells"]["index"]
    for start, length, _ in zip(runs[::3], runs[1::3], runs[2::3], strict=True):
        covered.update(range(start, start + length))
    stitches = data["layers"]["stitches"]
    for cell, code in enumerate(stitches):
        if code in "ptlr":
            assert cell in covered, (cell // width + 1, cell % width + 1)


def test_page_script_and_style_escape_the_data(tmp_path: Path) -> None:
    """A crease id from the file that looks like markup stays text."""
    svg = tmp_path / "tricky.svg"
    svg.write_text(
        '<svg xmlns="http://www.w3.org/2000/svg" width="100mm" height="100mm" '
        'viewBox="0 0 100 100">'
        '<rect x="0" y="0" width="100" height="100" fill="none" stroke="black"/>'
        '<line id="a&lt;/script&gt;&lt;b" x1="0" y1="50" x2="100" y2="50" stroke="red"/>'
        '</svg>', encoding="utf-8")
    page, _ = compile_page(tmp_path, source=svg)
    text = page.read_text(encoding="utf-8")
    assert text.count("</script>") == 2
    assert any("</script><b" in c["id"] for c in page_data(page)["creases"])


# -- in a real browser ----------------------------------------------------------------------
def _chromium() -> str | None:
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    return None


@pytest.fixture(scope="module")
def browser():
    executable = _chromium()
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        sync_playwright = None
    if executable is None or sync_playwright is None:
        missing = "Chromium (apt-get install chromium)" if executable is None else "playwright"
        if IN_CI:
            pytest.fail(f"the page's browser tests need {missing}: .ci/run installs it")
        pytest.skip(f"no {missing}")
    with sync_playwright() as driver:
        launched = driver.chromium.launch(
            executable_path=executable,
            args=["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update",
                  "--disable-sync"])
        yield launched
        launched.close()


class Watched:
    """A page in its own browser context with every request but the page file refused and
    counted, and every console error and uncaught exception kept."""

    def __init__(self, browser, path: Path) -> None:
        self.context = browser.new_context(viewport={"width": 1280, "height": 900})
        self.page = self.context.new_page()
        self.path = path
        self.requests: list[str] = []
        self.errors: list[str] = []
        self.page.on("console", lambda m: self.errors.append(m.text)
                     if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.route("**/*", self._route)

    def _route(self, route) -> None:
        url = route.request.url
        if url == self.path.as_uri():
            route.continue_()
        else:
            self.requests.append(url)
            route.abort()

    def open(self) -> Watched:
        self.page.goto(self.path.as_uri())
        self.page.wait_for_selector("html[data-ready]")
        return self

    def reload(self) -> None:
        self.page.reload()
        self.page.wait_for_selector("html[data-ready]")

    def shown(self) -> dict[str, str]:
        return self.page.evaluate("""() => Object.fromEntries(
            ["step-title", "step-rc", "step-dir", "step-carriage", "step-yarns",
             "step-crosses", "step-lines", "ahead", "balls"].map(
                id => [id, document.getElementById(id).textContent]))""")

    def close(self) -> None:
        assert self.errors == [], self.errors
        assert self.requests == [], self.requests
        self.context.close()


def _rc(n: int) -> str:
    return f"RC{n:03d}"


def test_stepping_every_row_with_the_keyboard_follows_plan_json(browser, base_page) -> None:
    page_path, plan = base_page
    view = Watched(browser, page_path).open()
    shown = view.shown()
    assert shown["step-title"] == "Before row 1"
    carriages = {"main": "main carriage", "intarsia": "AG24 intarsia carriage"}
    for p in plan["passes"]:
        view.page.keyboard.press("Space" if p["row"] % 2 else "ArrowRight")
        shown = view.shown()
        assert shown["step-title"] == f"Row {p['row']} of {len(plan['passes'])}"
        assert shown["step-rc"] == f"{_rc(p['rc'][0])} \u2192 {_rc(p['rc'][1])}"
        sides = ("COR", "COL") if p["direction"] == "right-to-left" else ("COL", "COR")
        assert shown["step-dir"] == f"{sides[0]} \u2192 {sides[1]}"
        assert shown["step-carriage"].startswith(carriages[p["carriage"]])
        for block in p.get("blocks", []):
            assert f"ball {block['ball']}:" in shown["step-yarns"]
        crosses = [op for op in p["operations"] if op["kind"] == "cross"]
        for op in crosses:
            assert f"{op['first']['from']} over {op['first']['to']}" in shown["step-crosses"]
        if p["settings"]["cam"] == "tuck":
            assert "Cam Lever on tuck" in shown["step-carriage"]
    view.page.keyboard.press("Space")
    assert view.shown()["step-title"] == f"All {len(plan['passes'])} rows knitted"
    view.page.keyboard.press("ArrowLeft")
    assert view.shown()["step-title"].startswith(f"Row {len(plan['passes'])} ")
    view.close()


def test_progress_survives_a_reload_and_undo_goes_back(browser, base_page) -> None:
    view = Watched(browser, base_page[0]).open()
    for _ in range(5):
        view.page.keyboard.press("Space")
    assert view.shown()["step-title"].startswith("Row 5 ")
    view.page.fill("#jump-rc-input", "30")
    view.page.press("#jump-rc-input", "Enter")
    assert view.shown()["step-title"].startswith("Row 31 ")  # at RC030, row 31 is next
    view.reload()
    assert view.shown()["step-title"].startswith("Row 31 ")
    view.page.keyboard.press("u")
    assert view.shown()["step-title"].startswith("Row 5 ")
    view.page.fill("#jump-row-input", "12")
    view.page.click("#jump-row button")
    assert view.shown()["step-title"].startswith("Row 12 ")
    view.page.on("dialog", lambda d: d.accept())
    view.page.click("#reset")
    assert view.shown()["step-title"] == "Before row 1"
    view.close()


def test_a_new_plan_for_the_same_file_starts_again(browser, tmp_path: Path) -> None:
    page_path, _ = compile_page(tmp_path)
    view = Watched(browser, page_path).open()
    for _ in range(8):
        view.page.keyboard.press("Space")
    assert view.shown()["step-title"].startswith("Row 8 ")
    compile_page(tmp_path, "--yarns", "intarsia")  # the same file, planned again
    view.reload()
    assert view.shown()["step-title"] == "Before row 1"
    notice = view.page.text_content("#notice")
    assert "different plan for preliminary-base.svg" in notice and "row 8" in notice
    view.close()


def test_inspecting_a_cell_names_its_crease_and_rule(browser, base_page) -> None:
    view = Watched(browser, base_page[0]).open()
    canvas = view.page.locator("#chart-canvas")
    left, top, cw, ch = (float(v) for v in canvas.get_attribute("data-cells").split(","))
    rows = base_page[1]["size"]["rows"]

    def point(row: int, stitch: int) -> str:
        canvas.click(position={"x": left + (stitch - 0.5) * cw, "y": top + (rows - row + 0.5) * ch})
        return view.page.text_content("#inspect")

    text = point(31, 1)  # the horizontal valley: a row of tuck
    assert "Row 31, stitch 1" in text and "needle R24" in text and "tuck" in text
    assert "line#horizontal (valley)" in text
    assert "rule: horizontal valley \u2192 tuck" in text and "expected R" in text
    assert "Panel" in point(10, 24)
    # the chart's own cursor: arrow keys from the pointed cell
    canvas.focus()
    view.page.keyboard.press("ArrowRight")
    assert "Row 10, stitch 25" in view.page.text_content("#inspect")
    assert "purl" in view.page.text_content("#inspect")
    view.page.keyboard.press("Enter")  # mark the crease's cells
    assert view.page.is_enabled("#clear-mark")
    view.page.check("#opt-lines")
    view.page.check("#opt-gauge")
    view.close()


CONTRAST = """() => {
  function rgb(text) { return text.match(/[\\d.]+/g).map(Number); }
  function lum(c) {
    const [r, g, b] = c.slice(0, 3).map(v => { v /= 255;
      return v <= 0.03928 ? v / 12.92 : Math.pow((v + 0.055) / 1.055, 2.4); });
    return 0.2126 * r + 0.7152 * g + 0.0722 * b;
  }
  function background(el) {
    for (; el; el = el.parentElement) {
      const c = rgb(getComputedStyle(el).backgroundColor);
      if (c.length < 4 || c[3] > 0) return c;
    }
    return [255, 255, 255];
  }
  const out = [];
  for (const el of document.querySelectorAll("body *")) {
    if (!el.offsetParent || el.closest("[hidden]") || ["CANVAS", "SCRIPT"].includes(el.tagName))
      continue;
    const own = [...el.childNodes].some(n => n.nodeType === 3 && n.textContent.trim());
    if (!own || el.disabled) continue;
    const fg = rgb(getComputedStyle(el).color), bg = background(el);
    const [a, b] = [lum(fg), lum(bg)].sort((x, y) => y - x);
    out.push([el.tagName + (el.id ? "#" + el.id : ""), (a + 0.05) / (b + 0.05)]);
  }
  return out;
}"""


def test_text_passes_wcag_aa_and_focus_is_visible(browser, base_page) -> None:
    view = Watched(browser, base_page[0]).open()
    view.page.keyboard.press("Space")
    view.page.click("#tab-plan")  # the whole plan shown too
    pairs = view.page.evaluate(CONTRAST)
    assert len(pairs) > 50
    low = [(name, round(ratio, 2)) for name, ratio in pairs if ratio < 4.5]
    assert low == []
    # keyboard only: every control is reached with Tab and shows where the focus is
    seen = set()
    for _ in range(14):
        view.page.keyboard.press("Tab")
        focus = view.page.evaluate("""() => { const el = document.activeElement,
            s = getComputedStyle(el); return [el.id || el.tagName, s.outlineStyle,
            parseFloat(s.outlineWidth)]; }""")
        if focus[0] == "BODY":  # past the last control, the focus leaves the page
            continue
        seen.add(focus[0])
        assert focus[1] != "none" and focus[2] >= 2, focus
    assert {"prev", "next", "undo", "jump-row-input", "reset", "opt-gauge",
            "chart-canvas"} <= seen
    view.close()


def test_the_print_style_keeps_the_current_and_next_rows(browser, base_page) -> None:
    view = Watched(browser, base_page[0]).open()
    for _ in range(3):
        view.page.keyboard.press("Space")
    view.page.emulate_media(media="print")
    shown = view.page.evaluate("""() => ["current", "next-card", "chart", "ahead-card"].map(
        id => getComputedStyle(document.getElementById(id)).display !== "none")""")
    assert shown == [True, True, False, False]
    assert view.page.text_content("#next-title").startswith("Next: row 4 ")
    view.close()


def test_ahead_and_hanging_balls_follow_an_intarsia_plan(browser, tmp_path: Path) -> None:
    """Miura-ori in the paper's intarsia: carriage changes, set-ups and balls parked over
    main-carriage rows, each shown where plan.json puts it."""
    page_path, plan = compile_page(tmp_path, "--yarns", "intarsia",
                                   source=PATTERNS / "library" / "miura-ori.svg")
    passes = plan["passes"]
    view = Watched(browser, page_path).open()
    first_change = next(p for p in passes if any(op["kind"] == "change_carriage"
                                                 for op in p["operations"]))
    assert f"before row {first_change['row']}, to the AG24" in view.page.text_content("#ahead")
    main_row = next(p for p in passes[1:] if p["carriage"] == "main")
    view.page.fill("#jump-row-input", str(main_row["row"]))
    view.page.press("#jump-row-input", "Enter")
    ahead = view.page.text_content("#ahead")
    later = next(p for p in passes[main_row["row"]:]
                 if any(op["kind"] == "change_carriage" for op in p["operations"]))
    assert f"Next carriage change: before row {later['row']}" in ahead
    table = view.page.evaluate("""() => [...document.querySelectorAll('#balls tbody tr')]
        .map(tr => [...tr.cells].map(td => td.textContent))""")
    shown = {int(cells[0]): cells for cells in table}
    here = main_row["row"]
    hanging = {b["ball"] for b in plan["balls"] if b["first_row"] < here <= b["last_row"]}
    assert set(shown) == hanging and hanging
    for ball in hanging:
        knitted = [p["row"] for p in passes[:here - 1]
                   if any(b["ball"] == ball for b in p.get("blocks", []))]
        assert shown[ball][2].endswith(f"(after row {max(knitted)})")
        assert shown[ball][3] == "rests"  # a main-carriage row knits no ball
    view.close()
