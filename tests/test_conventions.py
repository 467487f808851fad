"""SVG conventions: the shipped presets, user colour maps, and the SVG styling they read
(opacity, dash patterns, CSS transforms)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from origaknit.errors import PatternError, UsageError
from origaknit.io.colors import known_conventions, load_convention, parse_color
from origaknit.io.svg import parse_svg, parse_transform

from conftest import write


def svg(body: str, head: str = 'width="100mm" height="100mm" viewBox="0 0 100 100"') -> bytes:
    return f'<svg xmlns="http://www.w3.org/2000/svg" {head}>{body}</svg>'.encode()


def line(y: float, **attrs: str) -> str:
    extra = " ".join(f'{k.replace("_", "-")}="{v}"' for k, v in attrs.items())
    return f'<line x1="10" y1="{y}" x2="90" y2="{y}" {extra}/>'


def letters(data: bytes, convention: str) -> list[str]:
    return [c.assignment for c in parse_svg(data, convention=convention).creases]


def test_the_shipped_presets() -> None:
    assert known_conventions() == ["flat-folder", "origaknit", "origami-simulator", "print",
                                   "rabbit-ear"]
    for name in known_conventions():
        assert load_convention(name).description
    with pytest.raises(UsageError, match="unknown convention 'inkscape'; known: flat-folder"):
        load_convention("inkscape")


@pytest.mark.parametrize(
    "convention, colours, expected",
    [
        ("origami-simulator", ["#000", "red", "#00f", "lime", "green", "#ff0", "magenta"],
         "BMVCCFU"),
        ("rabbit-ear", ["black", "crimson", "royalblue", "lightgray", "gold", "limegreen",
                        "orchid", "#f00", "#00f", "#888", "#ff0", "#0f0", "#f0f"],
         "BMVFJCUMVFJCU"),
        ("flat-folder", ["red", "#FF0000", "blue", "gray", "#808080", "black", "#00FF00",
                         "orange", "url(#gradient)"], "MMVFFBUUU"),
        ("origaknit", ["#fe0000", "rgb(250,5,5)", "hsl(240, 100%, 50%)",
                       "hsla(120, 100%, 50%, 0.5)", "cyan", "grey"], "MMVCJF"),
    ],
)
def test_preset_colours(convention: str, colours: list[str], expected: str) -> None:
    body = "".join(line(5 + 5 * i, stroke=c) for i, c in enumerate(colours))
    assert "".join(letters(svg(body), convention)) == expected


def test_yellow_is_flat_for_origami_simulator_but_join_for_rabbit_ear() -> None:
    body = line(10, stroke="#ffff00")
    assert letters(svg(body), "origami-simulator") == ["F"]
    assert letters(svg(body), "rabbit-ear") == ["J"]


def test_unmatched_colours_are_listed_once_with_the_convention() -> None:
    body = line(10, stroke="#888") + line(20, stroke="#888") + line(30, stroke="orange")
    with pytest.raises(PatternError) as info:
        parse_svg(svg(body), convention="origami-simulator")
    message = str(info.value)
    assert message.count("#888888") == 1 and "#ffa500" in message
    assert "convention origami-simulator knows #000000=B" in message
    assert "choose another --convention" in message


def test_data_assignment_wins_in_any_case() -> None:
    body = line(10, stroke="crimson", data_assignment="v") + line(20, data_assignment="b")
    assert letters(svg(body), "rabbit-ear") == ["V", "B"]
    assert letters(svg(body), "print") == ["V", "B"]


def test_fold_angles_by_convention() -> None:
    body = (line(10, stroke="red", opacity="0.5") + line(20, stroke="blue", stroke_opacity="0.5")
            + line(30, stroke="blue", opacity="0.5", stroke_opacity="50%")
            + line(40, stroke="red", data_foldAngle="-45"))
    def angles(convention: str) -> list[float | None]:
        return [c.fold_angle for c in parse_svg(svg(body), convention=convention).creases]
    # Origami Simulator's importer multiplies opacity and stroke-opacity
    assert angles("origami-simulator") == [-90.0, 90.0, 45.0, -45.0]
    # origaknit reads stroke-opacity only
    assert angles("origaknit") == [None, 90.0, 90.0, -45.0]


def test_print_reads_dashes_and_finds_the_outline_on_the_bounding_box() -> None:
    body = ('<style>.v { stroke-dasharray: 4 2 }</style>'
            '<rect x="0" y="0" width="100" height="100" stroke="black" fill="none"/>'
            + line(20, stroke="black", stroke_dasharray="5,5")
            + '<g stroke-dasharray="3"><line x1="20" y1="0" x2="20" y2="100" stroke="#222"/></g>'
            + line(40, stroke="red", **{"class": "v"})
            + line(50, stroke="black", style="stroke-dasharray: 1 1")
            + line(60, stroke="black", stroke_dasharray="none")
            + line(70, stroke="black", stroke_dasharray="0 0")
            + line(80, stroke="none", stroke_dasharray="2")
            + '<line x1="0" y1="0" x2="100" y2="100" stroke="blue"/>')
    assert letters(svg(body), "print") == ["B"] * 4 + ["V", "V", "V", "V", "M", "M", "M"]


def test_print_outline_needs_data_assignment_when_it_is_not_the_bounding_box() -> None:
    body = ('<polygon points="50,0 100,50 50,100 0,50" stroke="black" fill="none" '
            'data-assignment="B"/><line x1="50" y1="0" x2="50" y2="100" stroke="black"/>')
    assert letters(svg(body), "print") == ["B"] * 4 + ["M"]
    no_outline = '<line x1="0" y1="0" x2="100" y2="100" stroke="black"/>'
    assert letters(svg(no_outline), "print") == ["M"]  # a diagonal is never the outline


def test_a_printed_diagram_in_a_colour_convention_is_pointed_to_print() -> None:
    body = ('<rect x="0" y="0" width="100" height="100" stroke="black"/>'
            + line(50, stroke="black", stroke_dasharray="4"))
    pattern = parse_svg(svg(body))
    assert any("use --convention print" in w for w in pattern.warnings)
    assert not parse_svg(svg(body), convention="print").warnings


def test_a_user_colour_map_file(tmp_path: Path) -> None:
    path = write(tmp_path, "house.yaml", "description: our house colours\ntolerance: 20\n"
                 "extends: origami-simulator\ncolors:\n  M: ['#ff8000']\n  F: ['red']\n")
    convention = load_convention(str(path))
    assert convention.name == "house.yaml" and convention.description == "our house colours"
    body = line(10, stroke="#ff7f00") + line(20, stroke="#f00") + line(30, stroke="#00f")
    assert letters(svg(body), str(path)) == ["M", "F", "V"]  # the user's red wins
    # edited: read again
    path.write_text("colors: {V: ['#ff8000']}\notherwise: U\n", encoding="utf-8")
    os.utime(path, ns=(1, 1))
    assert letters(svg(body), str(path)) == ["V", "U", "U"]


def test_the_shipped_table_layout_works_as_a_user_file(tmp_path: Path) -> None:
    path = write(tmp_path, "one.yml", "mine:\n  tolerance: 10\n  colors:\n    V: ['#123456']\n")
    assert letters(svg(line(10, stroke="#123457")), str(path)) == ["V"]


@pytest.mark.parametrize(
    "text, match",
    [
        ("colours: {M: [red]}\n", "unknown key.*colours"),
        ("colors: {Q: [red]}\n", "colors: 'Q' is not an assignment"),
        ("colors: {M: [reddish]}\n", "colors M: 'reddish' is not a colour"),
        ("colors: {M: [red]}\ntolerance: -1\n", "tolerance must be a number >= 0"),
        ("colors: {M: [red]}\nextends: inkscape\n", "extends 'inkscape' is not a shipped"),
        ("colors: {M: [red]}\nfold_angle: alpha\n", "fold_angle must be one of"),
        ("colors: {M: [red]}\noutline: circle\n", "outline must be bounding-box"),
        ("dashes: {solid: M}\n", "dashes must be"),
        ("description: nothing\n", "needs colors"),
        ("colors: [\n", "malformed YAML at line"),
        ("- a list\n", "must be a YAML mapping"),
    ],
)
def test_user_colour_map_errors_name_the_file_and_key(tmp_path: Path, text: str,
                                                       match: str) -> None:
    path = write(tmp_path, "bad.yaml", text)
    with pytest.raises(UsageError, match=match) as info:
        load_convention(str(path))
    assert str(path) in str(info.value)


def test_a_missing_colour_map_file() -> None:
    with pytest.raises(UsageError, match="cannot read convention file"):
        load_convention("no/such/colours.yaml")


@pytest.mark.parametrize("text", ["rgb(1e999, 0, 0)", "rgb(nan, 0, 0)", "hsl(1e999, 1%, 1%)",
                                  "hsl(x, 1%, 1%)", "rgb(1,2)", "#12345", "nocolour"])
def test_bad_colours_are_value_errors(text: str) -> None:
    with pytest.raises(ValueError):
        parse_color(text)


def test_named_and_functional_colours() -> None:
    assert parse_color("RoyalBlue") == (65, 105, 225)
    assert parse_color("rgba(0, 0, 0, 1)") == (0, 0, 0)
    assert parse_color("hsl(0, 0%, 50%)") == (128, 128, 128)
    assert parse_color("hsl(0.5turn, 100%, 50%)") == (0, 255, 255)


def test_css_transforms_from_style_rules_override_the_attribute() -> None:
    """Rabbit Ear's backslash-07.svg scales and mirrors shapes from <style>."""
    body = ('<style>rect { transform: scale(0.1, 0.1) } .mirror { transform: matrix(-1, 0, 0, '
            '1, 100, 0) }</style>'
            '<rect x="0" y="0" width="1000" height="1000" stroke="black" transform="scale(3)"/>'
            '<line class="mirror" x1="0" y1="0" x2="10" y2="0" stroke="red"/>'
            '<line style="transform: translateX(5px) rotate(0.25turn)" x1="0" y1="0" x2="10" '
            'y2="0" stroke="blue"/>')
    p = parse_svg(svg(body))
    border = [c for c in p.creases if c.assignment == "B"]
    assert max(c.x2 for c in border) == pytest.approx(100.0)  # 1000 x 0.1, not x 3
    mountain = next(c for c in p.creases if c.assignment == "M")
    assert sorted((mountain.x1, mountain.x2)) == pytest.approx([90.0, 100.0])
    valley = next(c for c in p.creases if c.assignment == "V")
    assert (valley.x1, valley.x2) == pytest.approx((5.0, 5.0))  # turned vertical


@pytest.mark.parametrize(
    "text, point",
    [
        ("rotate(90deg)", (0, 1)), ("rotate(1.5707963rad)", (0, 1)), ("translate(2px)", (3, 0)),
        ("translateY(2)", (1, 2)), ("scaleX(3)", (3, 0)), ("scale(2, 3) translate(1, 1)", (4, 3)),
        ("skew(45deg)", (1, 0)), ("none", (1, 0)), ("translate(1in)", (97, 0)),
    ],
)
def test_transform_functions_and_units(text: str, point: tuple[float, float]) -> None:
    result = parse_transform(text) @ [1, 0, 1]
    assert tuple(result[:2]) == pytest.approx(point, abs=1e-6)


@pytest.mark.parametrize("text", ["rotate(10px)", "translate(1, 2, 3)", "scale()",
                                  "translate(5%)", "matrix(1 2 3)", "wobble(1)"])
def test_malformed_transforms(text: str) -> None:
    with pytest.raises(PatternError):
        parse_transform(text)
