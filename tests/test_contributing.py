"""One of each change the README's Contributing section describes, made as a contributor
would: an output format added to the registry with its renderer, and a machine profile whose
differences from the SK840 are data only (a YAML file that extends it)."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from origaknit import formats
from origaknit.cli import main
from origaknit.formats import Format

from conftest import GAUGE, PATTERNS


def counts_file(chart, job) -> bytes:
    """A new format's renderer: the chart's cells by stitch kind, one per line."""
    return "".join(f"{code} {n}\n" for code, n in chart.counts().items()).encode("utf-8")


@pytest.fixture
def counts_format():
    formats.register(Format("counts", ".counts.txt", counts_file, "cells by stitch kind"))
    yield
    formats.unregister("counts")


def test_a_new_format_is_one_registry_entry_and_its_renderer(counts_format,
                                                              tmp_path: Path) -> None:
    result = CliRunner().invoke(main, ["compile", str(PATTERNS / "preliminary-base.svg"),
                                       "-g", GAUGE, "-f", "json,counts", "-o", str(tmp_path),
                                       "-q"])
    assert result.exit_code == 0, result.output
    text = (tmp_path / "preliminary-base.counts.txt").read_text(encoding="utf-8")
    assert "p 62\n" in text and "t 94\n" in text


def test_a_machine_whose_differences_are_data(tmp_path: Path) -> None:
    profile = tmp_path / "my-sk840.yaml"
    profile.write_text("extends: sk840\nname: My SK840 (a 180-needle bed)\nneedles: 180\n",
                       encoding="utf-8")
    result = CliRunner().invoke(main, ["compile", str(PATTERNS / "preliminary-base.svg"),
                                       "-g", GAUGE, "-f", "instructions", "--machine",
                                       str(profile), "-o", str(tmp_path), "-q"])
    assert result.exit_code == 0, result.output
    text = (tmp_path / "preliminary-base.instructions.md").read_text(encoding="utf-8")
    assert "**Machine:** My SK840 (a 180-needle bed)" in text
    wide = ["compile", str(PATTERNS / "preliminary-base.svg"), "-g", GAUGE, "--width-mm",
            "600", "-o", str(tmp_path / "wide")]  # 192 stitches: on 200 needles, not on 180
    assert CliRunner().invoke(main, wide).exit_code == 0
    refused = CliRunner().invoke(main, [*wide, "--machine", str(profile)])
    assert refused.exit_code == 1 and "180" in refused.output


def test_a_carriage_that_selects_one_pass_ahead_is_data(tmp_path: Path) -> None:
    """A machine whose carriage selects the next row's needles as it knits this one (as
    Brother's electronic carriages do) is one profile value: the set-up's last free pass
    then selects the first row, and the instructions say so."""
    profile = tmp_path / "ahead.yaml"
    profile.write_text("extends: sk840\nname: An SK840 whose carriage selects ahead\n"
                       "selection_image:\n  lead: 1\n", encoding="utf-8")
    result = CliRunner().invoke(main, ["compile", str(PATTERNS / "preliminary-base.svg"),
                                       "-g", GAUGE, "-f", "instructions,plan", "--machine",
                                       str(profile), "-o", str(tmp_path), "-q"])
    assert result.exit_code == 0, result.output
    text = (tmp_path / "preliminary-base.instructions.md").read_text(encoding="utf-8")
    assert "selects one pass ahead, so the controller must show selection row 1" in text
    assert "before the last free pass, which selects its needles" in text
    assert '"lead": 1' in (tmp_path / "preliminary-base.plan.json").read_text(encoding="utf-8")
    wrong = tmp_path / "two-ahead.yaml"
    wrong.write_text("extends: sk840\nselection_image:\n  lead: 2\n", encoding="utf-8")
    bad = CliRunner().invoke(main, ["compile", str(PATTERNS / "preliminary-base.svg"), "-g",
                                    GAUGE, "--machine", str(wrong), "-o", str(tmp_path)])
    assert bad.exit_code in (1, 2) and "lead must be 0 or 1" in bad.output
