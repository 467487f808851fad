"""info and lint take their options as compile does: the flags over the nearest project
file's settings, and --no-project to ignore it."""

from __future__ import annotations

import shutil
from pathlib import Path

from click.testing import CliRunner

from origaknit.cli import main

from conftest import PATTERNS


def _folder(tmp_path: Path) -> Path:
    sub = tmp_path / "sub"
    sub.mkdir()
    shutil.copy(PATTERNS / "preliminary-base.svg", sub)
    (sub / "origaknit.yaml").write_text("gauge: 3.2x4.1\n", encoding="utf-8")
    return sub / "preliminary-base.svg"


def test_info_and_lint_read_the_project_file(tmp_path: Path) -> None:
    pattern = _folder(tmp_path)
    info = CliRunner().invoke(main, ["info", str(pattern)])
    assert info.exit_code == 0, info.output
    assert "chart at 3.2x4.1: 48 stitches x 62 rows" in info.output
    bare = CliRunner().invoke(main, ["info", "--no-project", str(pattern)])
    assert bare.exit_code == 0 and "chart at" not in bare.output
    flag = CliRunner().invoke(main, ["info", "-g", "2x2", str(pattern)])
    assert "chart at 2x2" in flag.output  # the flag wins over the project file
    lint = CliRunner().invoke(main, ["lint", str(pattern)])
    assert lint.exit_code == 0 and "lint: 1 file" in lint.output


def test_info_and_lint_take_a_folder(tmp_path: Path) -> None:
    pattern = _folder(tmp_path)
    shutil.copy(PATTERNS / "vertical-valley.svg", pattern.parent)
    info = CliRunner().invoke(main, ["info", str(pattern.parent)])
    assert info.exit_code == 0, info.output
    assert info.output.count("chart at 3.2x4.1") == 2
    lint = CliRunner().invoke(main, ["lint", str(pattern.parent)])
    assert "lint: 2 files" in lint.output
