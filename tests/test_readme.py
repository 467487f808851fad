"""The commands of the README and of docs/*.md, run as written.

The convention (the README's Development section states it for readers):

- every line of an ``sh`` block that starts with ``origaknit`` is run, in the order of its
  page, from the root of a fresh copy of the repository, so a page may use the files its
  earlier commands wrote;
- a comment ending in ``(exit N)`` gives the exit status the command must end with, otherwise
  it must end with 0;
- ``pattern.svg`` stands for a file of the reader's own: the copy has
  ``patterns/preliminary-base.svg`` there;
- a ``text`` block right after an ``sh`` block holds lines the block's last command prints,
  each of them word for word;
- the README's golden-chart block is run by test_golden_workflow.py, with its git line, in a
  git repository; here it is only checked to be the block that test reads.

The Quick start is also run as written from a ``git clone`` of this repository, with the
installed ``origaknit`` command, and every ``out/...`` file its text names must exist after it.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from click.testing import CliRunner

from origaknit.cli import main

from conftest import PATTERNS, ROOT

README = ROOT / "README.md"
PAGES = [README, *sorted((ROOT / "docs").glob("*.md"))]
#: The file a command shows for "your own pattern"; the test puts a shipped one there.
OWN_PATTERN = "pattern.svg"
GOLDEN_HEADING = "Golden charts for CI"
QUICK_START = "Quick start"
EXIT = re.compile(r"\(exit (\d+)\)\s*$")
FENCE = re.compile(r"^```(\w*)\n(.*?)^```\n", re.M | re.S)
#: Shell syntax a command line of the README may not use: the test runs it without a shell.
SHELL_ONLY = re.compile(r"[|&;<>`]|\$\(")


@dataclass
class Command:
    page: str
    heading: str
    line: str  # the command, its comment cut
    exit: int = 0
    prints: list[str] = field(default_factory=list)  # lines its output must hold

    def __str__(self) -> str:
        return f"{self.page} ({self.heading}): {self.line}"


def commands(page: Path, text: str | None = None) -> list[Command]:
    """The ``origaknit`` lines of the page's sh blocks, with what each must end with."""
    text = page.read_text("utf-8") if text is None else text
    found: list[Command] = []
    blocks = list(FENCE.finditer(text))
    for i, block in enumerate(blocks):
        if block.group(1) != "sh":
            continue
        headings = re.findall(r"^#+ (.+)$", text[:block.start()], re.M)
        heading = headings[-1] if headings else ""
        mine: list[Command] = []
        for raw in block.group(2).splitlines():
            line, _, comment = raw.partition("  #")
            line = line.strip()
            if not (line == "origaknit" or line.startswith("origaknit ")):
                continue
            status = EXIT.search(comment)
            mine.append(Command(page.name, heading, line, int(status.group(1)) if status else 0))
        after = blocks[i + 1] if i + 1 < len(blocks) else None
        if (mine and after is not None and after.group(1) == "text"
                and not text[block.end():after.start()].strip()):
            mine[-1].prints = [ln for ln in after.group(2).splitlines() if ln.strip()]
        found += mine
    return found


def section(text: str, heading: str) -> str:
    """The text of the ``## heading`` section, up to the next heading of its level."""
    start = re.search(rf"^## {re.escape(heading)}\n", text, re.M)
    assert start, f"the README lost its {heading!r} section"
    end = re.search(r"^## ", text[start.end():], re.M)
    return text[start.start():start.end() + (end.start() if end else len(text))]


def working_copy(into: Path) -> Path:
    """The repository's files as they stand (tracked, and new ones git does not ignore)."""
    listed = None
    if shutil.which("git") and (ROOT / ".git").exists():
        run = subprocess.run(["git", "ls-files", "-z", "-co", "--exclude-standard"], cwd=ROOT,
                             capture_output=True, check=False)
        if run.returncode == 0:
            listed = [name for name in run.stdout.decode().split("\0") if name]
    if listed is None:  # no git: the folders the pages use
        listed = [str(p.relative_to(ROOT)) for d in ("patterns", "docs", "examples")
                  for p in (ROOT / d).rglob("*") if p.is_file()]
        listed.append("README.md")
    for name in listed:
        source = ROOT / name
        if source.is_file() and not name.startswith("tests/"):
            (into / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, into / name)
    shutil.copy(PATTERNS / "preliminary-base.svg", into / OWN_PATTERN)
    return into


def check_run(command: Command, status: int, output: str) -> None:
    assert status == command.exit, (
        f"{command}\nexited {status}, expected {command.exit}:\n{output[-3000:]}")
    lines = output.splitlines()
    for wanted in command.prints:
        assert wanted in lines, f"{command}\ndid not print, as the page shows:\n{wanted}\n" \
                                f"it printed:\n{output[-3000:]}"


def in_process(command: Command, cwd: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    assert not SHELL_ONLY.search(command.line), (
        f"{command}: a page's origaknit line is one plain command (no pipes, redirections "
        "or substitutions), so that it runs the same with or without a shell")
    monkeypatch.chdir(cwd)
    result = CliRunner().invoke(main, shlex.split(command.line)[1:], prog_name="origaknit",
                                catch_exceptions=False)
    check_run(command, result.exit_code, result.output)


PAGE_COMMANDS = [(page, commands(page)) for page in PAGES]


@pytest.mark.parametrize("page", [p for p, c in PAGE_COMMANDS if c],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_every_command_of_the_page_runs_as_written(page, tmp_path, monkeypatch):
    copy = working_copy(tmp_path / "repo")
    ran = 0
    for command in commands(page):
        if page == README and command.heading == GOLDEN_HEADING:
            continue  # test_golden_workflow.py runs it, in a git repository
        in_process(command, copy, monkeypatch)
        ran += 1
    assert ran


def test_the_golden_block_is_the_one_the_golden_workflow_test_runs():
    from test_golden_workflow import readme_commands

    golden = [c.line for c in commands(README) if c.heading == GOLDEN_HEADING]
    assert golden and golden == [c for c in readme_commands() if c.startswith("origaknit")]


def test_the_convention_finds_what_it_should():
    page = Path("x.md")
    text = ("## A\n\n```sh\norigaknit a   # fine\npython -m pytest\n"
            "origaknit b -o out   # refused (exit 1)\n```\n\n```text\nline one\n\nline two\n```\n"
            "\n```text\norigaknit synopsis\n```\n\n## B\n\n```sh\norigaknit c\n```\n\nprose\n\n"
            "```text\nnot its output\n```\n")
    found = commands(page, text)
    assert [(c.heading, c.line, c.exit, c.prints) for c in found] == [
        ("A", "origaknit a", 0, []), ("A", "origaknit b -o out", 1, ["line one", "line two"]),
        ("B", "origaknit c", 0, [])]


def test_the_quick_start_runs_as_written_from_a_fresh_clone(tmp_path):
    """From a git clone, each line of the Quick start's sh blocks as a shell runs it, with the
    installed origaknit (the set-up's pip install is not in the Quick start; a pip line
    would be the one line skipped)."""
    if shutil.which("git") is None or not (ROOT / ".git").exists():
        pytest.skip("needs git and a git checkout")
    bin_dir = Path(sys.executable).parent
    if shutil.which("origaknit", path=str(bin_dir)) is None:
        pytest.skip("needs the origaknit command installed beside this Python")
    clone = tmp_path / "origaknit"
    cloned = subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)],
                            capture_output=True, text=True, check=False)
    assert cloned.returncode == 0, cloned.stderr
    text = section(README.read_text("utf-8"), QUICK_START)
    lines = [raw for block in FENCE.finditer(text) if block.group(1) == "sh"
             for raw in block.group(2).splitlines() if raw.strip()]
    by_line = {c.line: c for c in commands(README, text)}
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}"}
    outputs: dict[str, str] = {}
    for raw in lines:
        if re.match(r"\s*(python3? -m )?pip3? install", raw):
            continue
        run = subprocess.run(["bash", "-c", raw], cwd=clone, env=env, capture_output=True,
                             text=True, check=False, timeout=300)
        line = raw.partition("  #")[0].strip()
        command = by_line.get(line, Command(README.name, QUICK_START, line))
        check_run(command, run.returncode, run.stdout + run.stderr)
        outputs[line] = run.stdout + run.stderr
    assert len(outputs) >= 4
    # the gauge it prints is the gauge it compiles with
    gauge = next(out for line, out in outputs.items() if line.startswith("origaknit gauge"))
    given = re.search(r"--gauge (\S+) --tension (\S+)", gauge)
    assert given, gauge
    compile_line = next(line for line in outputs if line.startswith("origaknit compile"))
    assert f"--gauge {given.group(1)} --tension {given.group(2)}" in compile_line
    # every output file the Quick start's text names is there
    named = sorted(set(re.findall(r"`(out/[^`\s]+\.\w+)`", text)))
    assert len(named) >= 6, named
    missing = [name for name in named if not (clone / name).is_file()]
    assert not missing, f"the Quick start names files it did not write: {missing}"
    page = next(clone.glob("out/*.knit.html")).read_text("utf-8")
    assert "<html" in page and "miura" in page


def slug(heading: str) -> str:
    """The anchor GitHub gives a heading."""
    text = re.sub(r"[`*]", "", heading).strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page: Path) -> set[str]:
    text = FENCE.sub("", page.read_text("utf-8"))
    seen: dict[str, int] = {}
    out = set()
    for heading in re.findall(r"^#+ (.+)$", text, re.M):
        base = slug(heading)
        n = seen.get(base, 0)
        seen[base] = n + 1
        out.add(base if n == 0 else f"{base}-{n}")
    return out


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_link_of_the_page_leads_somewhere(page):
    text = FENCE.sub("", page.read_text("utf-8"))
    broken = []
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+:", target):
            continue
        path, _, anchor = target.partition("#")
        into = (page.parent / path).resolve() if path else page
        if not into.exists():
            broken.append(target)
        elif anchor and (into.suffix != ".md" or anchor not in anchors(into)):
            broken.append(target)
    assert not broken


def test_the_contents_list_every_section_of_the_readme():
    text = README.read_text("utf-8")
    contents = section(text, "Contents")
    listed = set(re.findall(r"\]\(#([^)]+)\)", contents))
    body = FENCE.sub("", text)
    wanted = {slug(h) for h in re.findall(r"^#{2,3} (.+)$", body, re.M)
              if h not in ("Contents", "Set-up: two commands")}
    wanted -= {slug(h) for h in re.findall(r"^### (.+)$", section(body, "Troubleshooting"), re.M)}
    assert not wanted - listed


def test_the_readme_shows_every_compile_option():
    text = README.read_text("utf-8")
    synopsis = re.search(r"```text\norigaknit compile PATTERN\.\.\.(.*?)```", text, re.S)
    assert synopsis
    missing = []
    for param in main.commands["compile"].params:
        names = [*param.opts, *param.secondary_opts]
        if "--help" in names or not any(n.startswith("-") for n in names):
            continue
        if not any(re.search(rf"(?<![\w-]){re.escape(n)}(?![\w-])", synopsis.group(1))
                   for n in names):
            missing.append(names[-1])
    assert not missing


def test_the_set_up_says_how_long_the_tests_take_and_what_they_need():
    setup = section(README.read_text("utf-8"), "Set-up: two commands")
    assert "python -m pip install . && origaknit compile patterns/preliminary-base.svg" in setup
    assert "python -m pip install -e '.[test]' && python -m pytest" in setup
    assert "about 80 seconds" in setup and "Chromium" in setup
