import pytest
from hypothesis import given
from hypothesis import strategies as st

from origaknit.errors import UsageError
from origaknit.gauge import Gauge, round_half_up


@pytest.mark.parametrize(
    "text, expected",
    [
        ("3.2x4.1", (3.2, 4.1)),
        ("3.2X4.1", (3.2, 4.1)),
        (" 3 x 4 ", (3.0, 4.0)),
        ("32x41/10cm", (3.2, 4.1)),
        ("32x41 / 10 cm", (3.2, 4.1)),
        ("28x36/4in", (28 / 10.16, 36 / 10.16)),
        ("10x10", (10.0, 10.0)),
    ],
)
def test_gauge_forms(text, expected):
    gauge = Gauge.parse(text)
    assert gauge.stitches_per_cm == pytest.approx(expected[0], abs=1e-6)
    assert gauge.rows_per_cm == pytest.approx(expected[1], abs=1e-6)


@pytest.mark.parametrize("text", ["3,2x", "0x4", "3.2", "x4", "3.2x4.1/10", "-3x4", "abc", ""])
def test_bad_gauges_are_usage_errors(text):
    with pytest.raises(UsageError):
        Gauge.parse(text)


def test_bare_gauge_above_ten_per_cm_suggests_per_10cm():
    with pytest.raises(UsageError, match="32x41/10cm"):
        Gauge.parse("32x41")


def test_gauge_cell_sizes():
    gauge = Gauge.parse("3.2x4.1")
    assert gauge.stitch_mm == pytest.approx(3.125)
    assert gauge.row_mm == pytest.approx(10 / 4.1)
    assert str(gauge) == "3.2x4.1"


def test_round_half_up_is_not_bankers():
    assert round_half_up(12.5) == 13
    assert round_half_up(2.5) == 3
    assert round_half_up(15.0 * 4.1) == 62  # 61.4999... in binary floating point
    assert round_half_up(2.4) == 2


@given(st.floats(0.5, 9.9), st.floats(0.5, 9.9))
def test_per_cm_and_per_10cm_agree(s, r):
    a = Gauge.parse(f"{s:.2f}x{r:.2f}")
    b = Gauge.parse(f"{s * 10:.1f}x{r * 10:.1f}/10cm")
    assert a.stitches_per_cm == pytest.approx(b.stitches_per_cm, abs=1e-3)
    assert a.rows_per_cm == pytest.approx(b.rows_per_cm, abs=1e-3)


def test_zero_length_and_mixed_scales_are_usage_errors():
    with pytest.raises(UsageError, match="above zero"):
        Gauge.parse("3.2x4.1/0cm")
    with pytest.raises(UsageError, match="both counts per cm") as info:
        Gauge.parse("13.3x4")
    assert "13.3x4/10cm" not in str(info.value)
