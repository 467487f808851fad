"""Gauge: stitches and rows per centimetre, parsed from what knitters write."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .errors import UsageError, quoted

_NUMBER = r"(\d+(?:\.\d+)?)"
_GAUGE = re.compile(
    rf"^\s*{_NUMBER}\s*[x×X]\s*{_NUMBER}\s*(?:/\s*{_NUMBER}?\s*(cm|in|mm)\s*)?$"
)
_PER_CM = {"cm": 1.0, "mm": 0.1, "in": 2.54}

#: Above this many stitches per cm a bare number is almost surely "per 10 cm".
MAX_BARE_PER_CM = 10.0
#: A relaxed jersey stitch is between these many needle pitches wide, and a row between
#: these many pitches tall, on any yarn a machine can knit: standard gauge (4.5 mm) with fine
#: yarn gives 28-37 stitches and 36-44 rows per 10 cm, 0.6-0.8 and 0.5-0.6 pitches. Outside,
#: the gauge is almost surely mistyped (0.1x0.1, or per inch taken for per cm). [inferred]
PLAUSIBLE_STITCH_PITCHES = (0.4, 2.0)
PLAUSIBLE_ROW_PITCHES = (0.25, 2.0)


@dataclass(frozen=True)
class Gauge:
    """Relaxed stitch size, measured on a plain jersey swatch of the real yarn."""

    stitches_per_cm: float
    rows_per_cm: float

    def __post_init__(self) -> None:
        for name in ("stitches_per_cm", "rows_per_cm"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise UsageError(f"gauge {name.replace('_', ' ')} must be positive, got {value}")

    @property
    def stitch_mm(self) -> float:
        """Width of one stitch (one wale) in mm."""
        return 10.0 / self.stitches_per_cm

    @property
    def row_mm(self) -> float:
        """Height of one row (one course) in mm."""
        return 10.0 / self.rows_per_cm

    def __str__(self) -> str:
        return f"{_fmt(self.stitches_per_cm)}x{_fmt(self.rows_per_cm)}"

    @classmethod
    def parse(cls, text: str | Gauge) -> Gauge:
        """Read ``3.2x4.1`` (per cm) or ``32x41/10cm`` (per 10 cm; also ``/4in``)."""
        if isinstance(text, Gauge):
            return text
        match = _GAUGE.match(str(text))
        if not match:
            raise UsageError(
                f"gauge {quoted(text)} is not STITCHESxROWS per cm (e.g. 3.2x4.1) "
                "or per 10 cm (e.g. 32x41/10cm)"
            )
        stitches, rows, length, unit = match.groups()
        s, r = float(stitches), float(rows)
        if unit is None:
            if s > MAX_BARE_PER_CM and r > MAX_BARE_PER_CM:
                raise UsageError(
                    f"gauge {quoted(text)} is more than {MAX_BARE_PER_CM:g} per cm; if you counted "
                    f"over 10 cm, write {stitches}x{rows}/10cm"
                )
            if s > MAX_BARE_PER_CM or r > MAX_BARE_PER_CM:
                raise UsageError(
                    f"gauge {quoted(text)}: more than {MAX_BARE_PER_CM:g} per cm is not a knitting "
                    "gauge; give both counts per cm (3.2x4.1) or both per 10 cm (32x41/10cm)"
                )
        else:
            span_cm = (float(length) if length else 1.0) * _PER_CM[unit]
            if span_cm <= 0:
                raise UsageError(
                    f"gauge {quoted(text)}: the length counted over must be above zero")
            s, r = s / span_cm, r / span_cm
        if s <= 0 or r <= 0:
            raise UsageError(f"gauge {quoted(text)}: stitches and rows must both be above zero")
        return cls(round(s, 6), round(r, 6))


def implausible(gauge: Gauge, pitch_mm: float, machine: str) -> str | None:
    """A warning when ``gauge`` is far from anything a machine of this needle pitch knits."""
    (slo, shi), (rlo, rhi) = PLAUSIBLE_STITCH_PITCHES, PLAUSIBLE_ROW_PITCHES
    if slo <= gauge.stitch_mm / pitch_mm <= shi and rlo <= gauge.row_mm / pitch_mm <= rhi:
        return None
    return (f"gauge {gauge} per cm makes a stitch {gauge.stitch_mm:.1f} mm wide and a row "
            f"{gauge.row_mm:.1f} mm tall, far from what the {machine} (needle pitch "
            f"{pitch_mm:g} mm) knits ({slo * pitch_mm:.1f}-{shi * pitch_mm:.1f} mm wide, "
            f"{rlo * pitch_mm:.1f}-{rhi * pitch_mm:.1f} mm tall): check the gauge (stitches "
            "and rows per cm, e.g. 3.2x4.1, or per 10 cm, 32x41/10cm)")


def _fmt(value: float) -> str:
    return f"{value:.4f}".rstrip("0").rstrip(".")


def round_half_up(value: float) -> int:
    """Counts of stitches and rows round half up, so 12.5 stitches is 13 on every platform."""
    return int(math.floor(value + 0.5 + 1e-9))
