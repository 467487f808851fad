"""The stitch grid laid over the sheet: one cell per stitch, at the measured gauge."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import FitError, OrigaknitError
from ..gauge import Gauge, round_half_up
from ..pattern.sheet import Sheet

#: The tallest chart origaknit plans: 10,000 rows is about 24 m of fabric at 4 rows per cm.
MAX_ROWS = 10_000
#: Checked before the machine's needle count, so that absurd sizes never allocate a grid.
MAX_CELLS_PER_SIDE = 100_000


def _count(value: float) -> str:
    return f"{value:.0f}" if value < 1e6 else f"{value:.3g}"


def _mm(value: float) -> str:
    return f"{value:.1f} mm" if value < 1e6 else f"{value / 1000:.3g} m"


@dataclass(frozen=True)
class Grid:
    """``stitches`` x ``rows`` cells spanning the sheet's bounding box exactly.

    Cell (row i, stitch j), both from 0, covers x in [j*cell_w, (j+1)*cell_w) and y in
    [i*cell_h, (i+1)*cell_h), measured from the sheet's lower-left corner. Rounding the counts
    stretches cells by under half a stitch over the whole width, the least distortion possible.
    """

    stitches: int
    rows: int
    cell_w: float
    cell_h: float

    @classmethod
    def over(cls, sheet: Sheet, gauge: Gauge) -> Grid:
        wide = sheet.width_mm / 10.0 * gauge.stitches_per_cm
        tall = sheet.height_mm / 10.0 * gauge.rows_per_cm
        if not (wide < MAX_CELLS_PER_SIDE and tall < MAX_ROWS + 0.5):
            raise FitError(
                f"the sheet ({_mm(sheet.width_mm)} x {_mm(sheet.height_mm)}) makes a chart of "
                f"{_count(wide)} stitches x {_count(tall)} rows; origaknit knits at most "
                f"{MAX_ROWS} rows: check the file's units, or size it with --width-mm")
        stitches = round_half_up(wide)
        rows = round_half_up(tall)
        if stitches < 1 or rows < 1:
            raise OrigaknitError(
                f"the sheet ({sheet.width_mm:.1f} x {sheet.height_mm:.1f} mm) is smaller than one "
                f"stitch at gauge {gauge}; enlarge it with --width-mm or --scale"
            )
        return cls(stitches, rows, sheet.width_mm / stitches, sheet.height_mm / rows)

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        """Cell-centre x (per stitch) and y (per row), in mm from the lower-left corner."""
        return ((np.arange(self.stitches) + 0.5) * self.cell_w,
                (np.arange(self.rows) + 0.5) * self.cell_h)
