"""Shared fixtures: the shipped patterns, a pattern builder, and the golden-file switch."""

from __future__ import annotations

import os
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

# Compiled modules are cached while the suite runs even where the environment says
# PYTHONDONTWRITEBYTECODE=1 (this machine's does): every command a test starts would compile
# origaknit's modules from source again, and pytest would rewrite every test module again.
os.environ.pop("PYTHONDONTWRITEBYTECODE", None)
sys.dont_write_bytecode = False

ROOT = Path(__file__).resolve().parent.parent
PATTERNS = ROOT / "patterns"
GOLDEN = Path(__file__).resolve().parent / "golden"
GAUGE = "3.2x4.1"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-golden", action="store_true", default=False,
        help="rewrite tests/golden/ from the current compiler instead of comparing",
    )


@pytest.fixture
def update_golden(request: pytest.FixtureRequest) -> bool:
    return bool(request.config.getoption("--update-golden"))


def check_golden(golden: Path, text: str, update: bool, *, as_json: bool = False) -> None:
    """Compare ``text`` with a golden file (JSON by content), or rewrite it when updating."""
    import difflib
    import json

    if update:
        golden.write_text(text, encoding="utf-8")
        return
    assert golden.exists(), f"missing {golden.name}: run pytest --update-golden"
    expected = golden.read_text(encoding="utf-8")
    same = json.loads(expected) == json.loads(text) if as_json else expected == text
    if not same:
        diff = "".join(difflib.unified_diff(expected.splitlines(True), text.splitlines(True),
                                            golden.name, "now", n=1))
        pytest.fail(f"{golden.name} changed (pytest --update-golden to accept):\n{diff[:6000]}")


def svg_patterns() -> list[Path]:
    return sorted(PATTERNS.glob("*.svg"))


def fold_twin(svg: Path) -> Path:
    return PATTERNS / "fold" / f"{svg.stem}.fold"


def square(*creases: tuple[float, float, float, float, str], size: float = 100.0):
    """A square sheet (border edges) with the given creases, in mm, y up."""
    from origaknit.pattern.model import CreasePattern

    border = [(0, 0, size, 0), (size, 0, size, size), (size, size, 0, size), (0, size, 0, 0)]
    segments = border + [c[:4] for c in creases]
    letters = ["B"] * 4 + [c[4] for c in creases]
    return CreasePattern.from_segments(segments, letters, name="test")


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture(autouse=True)
def _work_in_a_scratch_folder(tmp_path_factory: pytest.TempPathFactory,
                              monkeypatch: pytest.MonkeyPatch) -> None:
    """Every test runs in a scratch folder, so nothing a command writes by default (the
    current folder) lands in the repository."""
    monkeypatch.chdir(tmp_path_factory.mktemp("cwd"))


@pytest.fixture(autouse=True, scope="session")
def _ctrl_c_reaches_the_tests() -> Iterator[None]:
    """The Ctrl-C tests need SIGINT to reach Python and the commands they start. A shell
    that runs the suite as a background job (``pytest &`` in a script) starts it with SIGINT
    ignored, and an ignored signal stays ignored in every process started from it; Python's
    own handler is put back for the run."""
    import signal

    previous = signal.getsignal(signal.SIGINT)
    if previous == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def pytest_terminal_summary(terminalreporter: pytest.TerminalReporter,
                            config: pytest.Config) -> None:
    """Say which order the tests ran in (``-q`` hides pytest-randomly's header line), so that
    a failure that depends on it can be run again in the same order."""
    seed = getattr(config.option, "randomly_seed", None)
    if config.pluginmanager.hasplugin("randomly") and isinstance(seed, int):
        terminalreporter.write_line(f"tests ran in random order: repeat it with -p randomly "
                                    f"--randomly-seed={seed} (-p no:randomly: file order)")
