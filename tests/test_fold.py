"""The FOLD reader: frames, units, assignments and errors that name the field."""

import json

import pytest

from origaknit.errors import PatternError
from origaknit.io.fold import parse_fold


def fold(**fields) -> bytes:
    doc = {
        "file_spec": 1.1,
        "frame_unit": "mm",
        "vertices_coords": [[0, 0], [100, 0], [100, 100], [0, 100]],
        "edges_vertices": [[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]],
        "edges_assignment": ["B", "B", "B", "B", "M"],
    }
    doc.update(fields)
    return json.dumps({k: v for k, v in doc.items() if v is not None}).encode()


def test_reads_edges_with_y_flipped_like_svg():
    p = parse_fold(fold())
    diagonal = [c for c in p.creases if c.assignment == "M"][0]
    # (0,0) is the top-left corner in FOLD's drawing convention: it becomes y = 100 (top)
    assert (diagonal.x1, diagonal.y1, diagonal.x2, diagonal.y2) == (0, 100, 100, 0)
    assert diagonal.source == "edge 4"
    assert p.physical


def test_frame_unit_scales_to_mm():
    p = parse_fold(fold(frame_unit="cm"))
    assert max(c.x2 for c in p.creases) == pytest.approx(1000)


@pytest.mark.parametrize("unit", ["unit", None])
def test_unitless_files_are_not_physical(unit):
    assert not parse_fold(fold(frame_unit=unit)).physical


def test_assignment_from_fold_angle_when_letters_missing():
    p = parse_fold(fold(edges_assignment=None, edges_foldAngle=[0, 0, 0, 0, -180]))
    assert [c.assignment for c in p.creases] == ["U", "U", "U", "U", "M"]
    p = parse_fold(fold(edges_assignment=None, edges_foldAngles=[0, 0, 0, 0, 90]))
    assert p.creases[-1].assignment == "V"


def test_first_crease_pattern_frame_is_used():
    frame = {"frame_classes": ["creasePattern"], "frame_inherit": True,
             "edges_assignment": ["B", "B", "B", "B", "V"]}
    data = fold(frame_classes=["foldedForm"],
                file_frames=[{"frame_classes": ["foldedForm"]}, frame])
    assert parse_fold(data).creases[-1].assignment == "V"


@pytest.mark.parametrize(
    "fields, match",
    [
        ({"edges_vertices": [[0, 1], [1, 9]], "edges_assignment": ["B", "M"]},
         r"edges_vertices\[1\].*vertex 9"),
        ({"vertices_coords": [[0, 0], [1, "x"], [2, 2], [3, 3]]}, r"vertices_coords\[1\]"),
        ({"edges_assignment": ["B", "B", "B", "B", "Q"]}, r"edges_assignment\[4\]"),
        ({"edges_assignment": ["B"]}, "as long as"),
        ({"vertices_coords": [[0, 0, 5], [100, 0, 0], [100, 100, 0], [0, 100, 0]]},
         "3D and not flat"),
        ({"frame_unit": "furlong"}, "frame_unit"),
        ({"frame_unit": ["mm"]}, "frame_unit must be a string"),
        ({"edges_vertices": [], "edges_assignment": []}, "no creases"),
        ({"vertices_coords": None}, "no vertices_coords"),
    ],
)
def test_errors_name_the_field_and_index(fields, match):
    with pytest.raises(PatternError, match=match):
        parse_fold(fold(**fields))


def test_flat_3d_sheets_are_read_in_their_plane():
    # Origami Simulator: a flat sheet in the x-z plane, drawn with (x, z) as SVG's (x, y)
    xz = parse_fold(fold(vertices_coords=[[0, 0, 0], [100, 0, 0], [100, 0, 100], [0, 0, 100]]))
    assert xz.creases[-1].describe() == "edge 4 (mountain)"
    assert sorted((c.x1, c.y1) for c in xz.creases) == sorted(
        (c.x1, c.y1) for c in parse_fold(fold()).creases)
    flat = parse_fold(fold(vertices_coords=[[0, 0, 3], [100, 0, 3], [100, 100, 3], [0, 100, 3]]))
    assert len(flat.creases) == 5


def test_fold_angle_sign_contradicting_the_letter_warns():
    p = parse_fold(fold(edges_foldAngle=[0, 0, 0, 0, 90]))
    assert p.creases[-1].assignment == "M" and "edge 4" in p.warnings[0]


def test_malformed_json():
    with pytest.raises(PatternError, match="malformed FOLD JSON"):
        parse_fold(b"{not json")
    with pytest.raises(PatternError, match="JSON object"):
        parse_fold(b"[1, 2]")


def test_non_finite_coordinates():
    data = fold().replace(b"[100, 0]", b"[NaN, 0]")
    with pytest.raises(PatternError, match="not finite"):
        parse_fold(data)
