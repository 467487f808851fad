"""Where chart stitches sit on the needle bed, and what the needles are called.

The chart is drawn as seen from the front (knit side); the knitter faces the purl side, so
chart stitch 1 (left, seen from the front) sits at the knitter's right. Needles are named
L100..L1, R1..R100 from the knitter's left to right; there is no needle 0. By default a chart is
centred on 0, an odd width putting the extra stitch on the left of 0.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from ..errors import FitError
from ..options import needle_index


def needle_name(index: int) -> str:
    if index == 0:
        raise ValueError("there is no needle 0")
    return f"L{-index}" if index < 0 else f"R{index}"


def needle_runs(columns: Iterable[int], names: tuple[str, ...] | list[str]) -> list[str]:
    """Chart stitches (0-based) as runs of needles from the knitter's left ("L24-L2",
    "R1-R24"); ``names`` is the needle of each chart stitch, stitch 1 first."""
    cols = sorted(set(columns), reverse=True)
    runs: list[list[int]] = []
    for c in cols:
        if runs and runs[-1][-1] == c + 1:
            runs[-1].append(c)
        else:
            runs.append([c])
    return [names[r[0]] if len(r) == 1 else f"{names[r[0]]}-{names[r[-1]]}" for r in runs]


@dataclass(frozen=True)
class Placement:
    """Chart stitch s (1 = left seen from the front) -> needle, for a chart ``width`` wide."""

    width: int
    first: int  # signed needle index of chart stitch 1 (the knitter's rightmost needle)
    needles: int = 200

    @classmethod
    def centred(cls, width: int, needles: int = 200, first_needle: str | None = None) -> Placement:
        if first_needle is not None:
            first = needle_index(first_needle)
        else:
            right = width // 2  # an odd width puts the extra stitch left of 0
            first = right if right > 0 else -1
        placement = cls(width, first, needles)
        placement.check()
        return placement

    def index(self, stitch: int) -> int:
        """Signed needle index of chart stitch ``stitch`` (counted from 1)."""
        value = self.first - (stitch - 1)
        if self.first > 0 and value <= 0:
            value -= 1  # jump over the missing needle 0
        return value

    def needle(self, stitch: int) -> str:
        return needle_name(self.index(stitch))

    def check(self) -> None:
        half = self.needles // 2
        lo, hi = self.index(self.width), self.index(1)
        if hi > half or lo < -half:
            raise FitError(
                f"{self.width} stitches from needle {needle_name(hi)} run past the bed "
                f"(L{half}..R{half})"
            )
