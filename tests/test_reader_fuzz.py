"""Hostile and broken input: mutated real files, random bytes, truncation, deep nesting, and
the size limits. Whatever the bytes, the only exception that escapes ``read_pattern`` is
origaknit's own (OrigaknitError): the CLI prints it on one line, never a traceback.
"""

from __future__ import annotations

import html
import json
import re
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from origaknit.errors import OrigaknitError, PatternError
from origaknit.io import limits as L
from origaknit.io import read_pattern

CORPUS = Path(__file__).resolve().parent / "corpus"
SEEDS = {
    ext: sorted(p for p in CORPUS.rglob(f"*{ext}") if p.stat().st_size <= 20_000)
    for ext in (".svg", ".fold", ".cp", ".opx")
}
FUZZ = settings(max_examples=50, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
_TMP = tempfile.TemporaryDirectory(prefix="origaknit-fuzz-")


def read_bytes_as(data: bytes, ext: str) -> None:
    """Write ``data`` to a file with this extension and read it: OrigaknitError or a pattern."""
    path = Path(_TMP.name) / f"fuzz{ext}"
    path.write_bytes(data)
    try:
        read_pattern(path, convention="origaknit")
    except OrigaknitError:
        pass


@st.composite
def mutated(draw: st.DrawFn, ext: str) -> bytes:
    """A corpus file of this format, damaged the way files get damaged."""
    data = bytearray(draw(st.sampled_from(SEEDS[ext])).read_bytes())
    kind = draw(st.sampled_from(["flip", "truncate", "splice", "random"]))
    if kind == "random":
        return draw(st.binary(max_size=2000))
    if kind == "truncate":
        return bytes(data[: draw(st.integers(0, len(data)))])
    for _ in range(draw(st.integers(1, 8))):
        at = draw(st.integers(0, max(0, len(data) - 1)))
        if kind == "flip" and data:
            data[at] = draw(st.integers(0, 255))
        else:  # splice in bytes that parsers trip over
            junk = draw(st.sampled_from([b"<", b">", b"\"", b"{", b"]", b"-", b"e999", b"NaN",
                                         b"\x00", b"\xff\xfe", b"&x;", b"1e309", b"9" * 400,
                                         b"<g>" * 50, b"[" * 50, b"inf", b","]))
            data[at:at] = junk
    return bytes(data)


@pytest.mark.parametrize("ext", sorted(SEEDS))
def test_mutated_files_raise_only_origaknit_errors(ext: str) -> None:
    assert SEEDS[ext], f"no {ext} seed files in the corpus"

    @FUZZ
    @given(mutated(ext))
    def run(data: bytes) -> None:
        read_bytes_as(data, ext)

    run()


JSON = st.recursive(
    st.none() | st.booleans() | st.integers(-10, 10**400) | st.floats() | st.text(max_size=4),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=3), inner,
                                                                max_size=3),
    max_leaves=12)
FOLD_FIELDS = ["vertices_coords", "edges_vertices", "edges_assignment", "edges_foldAngle",
               "edges_foldAngles", "faces_vertices", "frame_classes", "frame_unit", "file_spec",
               "file_frames", "frame_parent", "frame_inherit", "file_creator"]


@FUZZ
@given(seed=st.sampled_from(SEEDS[".fold"]), field=st.sampled_from(FOLD_FIELDS),
       index=st.integers(0, 5), value=JSON, whole=st.booleans())
def test_fold_fields_of_any_type(seed: Path, field: str, index: int, value: object,
                                 whole: bool) -> None:
    doc = json.loads(seed.read_text("utf-8"))
    target = doc
    if field in ("frame_parent", "frame_inherit") and doc.get("file_frames"):
        target = doc["file_frames"][index % len(doc["file_frames"])]
    current = target.get(field)
    if not whole and isinstance(current, list) and current:
        current[index % len(current)] = value  # one element of the field
    else:
        target[field] = value
    read_bytes_as(json.dumps(doc, allow_nan=True).encode(), ".fold")


TOKENS = ["", "x", "1e999", "NaN", "-0", "inherit", "none", "url(#a)", "currentColor",
          "matrix(1,2)", "rotate(1e308)", "scale(0)", "translate(1e308, 1e308)", "#", "rgb(",
          "100%", "1e308px", "0 0 0 0", "M 0 0 A 1e308 0 0 1 1 5 5", "Z", "m1 1 z z",
          "M0 0 Q 1e308 1e308 1 1", "#l0", "0.5", "skewX(90)", "hidden", "5,5", "-1 -1 -1 -1"]


@FUZZ
@given(seed=st.sampled_from(SEEDS[".svg"] + SEEDS[".opx"]), picks=st.lists(
    st.tuples(st.integers(0, 10**6), st.sampled_from(TOKENS) | st.text(max_size=8)),
    min_size=1, max_size=5), convention=st.sampled_from(["origaknit", "print", "flat-folder",
                                                         "rabbit-ear", "origami-simulator"]))
def test_xml_attribute_and_text_values_of_any_kind(seed: Path, picks: list[tuple[int, str]],
                                                   convention: str) -> None:
    text = seed.read_text("utf-8", errors="replace")
    for at, value in picks:
        spans = [m.span(1) for pattern in (r'="([^"]*)"', r">([^<]*)<")
                 for m in re.finditer(pattern, text)]
        start, end = spans[at % len(spans)]
        text = text[:start] + html.escape(value) + text[end:]
    path = Path(_TMP.name) / f"attr{seed.suffix}"
    path.write_text(text, encoding="utf-8")
    try:
        read_pattern(path, convention=convention)
    except OrigaknitError:
        pass


@FUZZ
@given(depth=st.integers(1, 3000), wrapper=st.sampled_from(["g", "svg", "a", "switch"]))
def test_deeply_nested_svg_groups(depth: int, wrapper: str) -> None:
    inner = '<line x1="0" y1="0" x2="10" y2="0" stroke="red"/>'
    data = (f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">'
            f'{f"<{wrapper}>" * depth}{inner}{f"</{wrapper}>" * depth}</svg>').encode()
    read_bytes_as(data, ".svg")


def test_deep_nesting_is_refused_with_one_line() -> None:
    depth = L.MAX_DEPTH + 5
    data = ('<svg xmlns="http://www.w3.org/2000/svg">' + "<g>" * depth
            + '<line x2="1" stroke="red"/>' + "</g>" * depth + "</svg>").encode()
    with pytest.raises(PatternError, match=f"nested more than {L.MAX_DEPTH} levels"):
        read_bytes_as_strict(data, ".svg")
    with pytest.raises(PatternError, match="nested too deeply"):
        read_bytes_as_strict(b"[" * 100_000, ".fold")


def read_bytes_as_strict(data: bytes, ext: str) -> None:
    path = Path(_TMP.name) / f"strict{ext}"
    path.write_bytes(data)
    read_pattern(path)


def test_a_use_bomb_is_stopped(monkeypatch: pytest.MonkeyPatch) -> None:
    """Ten levels of ten <use> each would draw 10^10 lines."""
    from origaknit.io import svg

    monkeypatch.setattr(svg, "MAX_ELEMENTS", 2_000)
    defs = ['<line id="l0" x2="1" stroke="red"/>']
    for level in range(1, 11):
        uses = "".join(f'<use href="#l{level - 1}" y="{k}"/>' for k in range(10))
        defs.append(f'<g id="l{level}">{uses}</g>')
    data = ('<svg xmlns="http://www.w3.org/2000/svg"><defs>' + "".join(defs)
            + '</defs><use href="#l10"/></svg>').encode()
    with pytest.raises(PatternError, match="expands to more than 2,000 elements"):
        read_bytes_as_strict(data, ".svg")


def test_too_many_elements_is_refused_before_the_walk() -> None:
    lines = '<line x2="1" stroke="red"/>' * (L.MAX_ELEMENTS + 1)
    data = f'<svg xmlns="http://www.w3.org/2000/svg">{lines}</svg>'.encode()
    with pytest.raises(PatternError, match="more than 200,000 elements"):
        read_bytes_as_strict(data, ".svg")


def test_oversized_files_are_refused_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "huge.fold"
    with path.open("wb") as handle:  # sparse: no 50 MB written
        handle.truncate(L.MAX_FILE_BYTES + 1)
    with pytest.raises(PatternError, match=r"the file is 50\.0 MB; origaknit reads pattern "
                                           r"files up to 50\.0 MB") as info:
        read_pattern(path)
    assert str(info.value).startswith(str(path))
    with pytest.raises(PatternError, match="up to 50.0 MB"):
        L.check_size(L.MAX_FILE_BYTES + 1)


def test_too_many_segments_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(L, "MAX_SEGMENTS", 10)
    cp = "".join(f"2 0 {i} 1 {i}\n" for i in range(20)).encode()
    with pytest.raises(PatternError, match="more than 10 crease pieces"):
        read_bytes_as_strict(cp, ".cp")


@pytest.mark.parametrize(
    "data, ext",
    [
        (b'<?xml version="1.0" encoding="klingon"?><svg/>', ".svg"),
        (b'<?xml version="1.0" encoding="utf-16"?><svg/>', ".svg"),
        (b"\xff\xfe<\x00s\x00", ".opx"),
        (b'{"vertices_coords": [[1' + b"0" * 5000 + b', 0]]}', ".fold"),
        (b'{"vertices_coords": [[1' + b"0" * 400 + b', 0], [0, 0]], "edges_vertices": [[0, 1]]}',
         ".fold"),
        (b'<svg xmlns="http://www.w3.org/2000/svg"><path d="M0 0 A 0 0 0 0 0 1e308 1e308" '
         b'stroke="red"/></svg>', ".svg"),
        (b'<svg xmlns="http://www.w3.org/2000/svg"><use href="#a" x="ab"/><g id="a"><line '
         b'x2="1" stroke="red"/></g></svg>', ".svg"),
        (b'<svg xmlns="http://www.w3.org/2000/svg"><line x2="1" stroke="rgb(1e999,0,0)"/></svg>',
         ".svg"),
        (b'<svg xmlns="http://www.w3.org/2000/svg"><polyline points="" stroke="red"/></svg>',
         ".svg"),
        (b'{"file_frames": [' + b",".join(b'{"frame_inherit": true, "frame_parent": %d}' % i
                                          for i in range(3000)) + b"]}", ".fold"),
    ],
)
def test_known_traps_raise_nothing_but_origaknit_errors(data: bytes, ext: str) -> None:
    read_bytes_as(data, ext)
