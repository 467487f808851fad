"""The stitch grid laid over the sheet: one cell per stitch, at the measured gauge."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .errors import OrigaknitError
from .gauge import Gauge, round_half_up
from .sheet import Sheet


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
        stitches = round_half_up(sheet.width_mm / 10.0 * gauge.stitches_per_cm)
        rows = round_half_up(sheet.height_mm / 10.0 * gauge.rows_per_cm)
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
