"""Where a chart's cells came from, as the chart file carries it: the creases (their ids in
the pattern file, their lines in mm, the stitch cells each claimed and kept), the crease that
made each cell, and every crease that claimed a cell, so that a chart read back from disk can
be explained and reported on as the one just compiled.

Written compactly, one text line per array (numbers separated by spaces): the crease of each
cell as runs ``start length crease`` over the cells (row 1 first, creases from 0; cells in no
run are panels), and the claims only where they are not just the cell's own crease
(``cell count crease...``), which is rare: cells where creases meet, and the few a rule
claimed but another stitch kept.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _text(values: np.ndarray | list[int]) -> str:
    return " ".join(str(int(v)) for v in values)


def _ints(text: str) -> np.ndarray:
    return np.array(text.split(), dtype=np.int64) if text.strip() else np.zeros(0, np.int64)


def index_runs(index: np.ndarray) -> np.ndarray:
    """The crease of each cell as runs ``start length crease`` over the cells taken row 1
    first, flattened; cells in no run are panels (crease -1)."""
    flat = index.ravel().astype(np.int64)
    starts = np.concatenate(([0], np.flatnonzero(np.diff(flat)) + 1))
    lengths = np.diff(np.concatenate((starts, [flat.size])))
    values = flat[starts]
    keep = values >= 0
    return np.stack([starts[keep], lengths[keep], values[keep]], axis=1).ravel()


def claim_exceptions(index: np.ndarray, cells: tuple[np.ndarray, np.ndarray] | None
                     ) -> list[int]:
    """The claims on each cell where they are not just the cell's own crease, flattened as
    ``cell count crease...`` by cell: cells where creases meet, cells claimed by another
    crease than the one that made them, and crease cells no rule claimed (count 0)."""
    flat = index.ravel().astype(np.int64)
    keys = ids = np.zeros(0, np.int64)
    if cells is not None:
        keys, ids = (np.asarray(a, np.int64) for a in cells)
    unique, first, counts = np.unique(keys, return_index=True, return_counts=True)
    plain = (counts == 1) & (ids[first] == flat[unique]) if len(keys) else np.zeros(0, bool)
    listed = {int(k): ids[f:f + n].tolist() for k, f, n in
              zip(unique[~plain].tolist(), first[~plain].tolist(), counts[~plain].tolist(),
                  strict=True)}
    for key in np.setdiff1d(np.flatnonzero(flat >= 0), unique).tolist():
        listed[int(key)] = []  # a crease cell no rule claimed
    return [n for key in sorted(listed) for n in (key, len(listed[key]), *listed[key])]


def encode(index: np.ndarray, cells: tuple[np.ndarray, np.ndarray] | None,
           sources: tuple[str, ...], lines: tuple[tuple[float, float, float, float, str], ...],
           claimed: np.ndarray | None, kept: np.ndarray | None) -> dict[str, Any]:
    """The chart file's ``creases`` section."""
    return {
        "sources": list(sources),
        "lines": [f"{x1:.3f} {y1:.3f} {x2:.3f} {y2:.3f} {letter}"
                  for x1, y1, x2, y2, letter in lines],
        "claimed": _text(claimed if claimed is not None else []),
        "kept": _text(kept if kept is not None else []),
        "index": _text(index_runs(index)),
        "claims": _text(claim_exceptions(index, cells)),
    }


def decode(doc: dict[str, Any], width: int, height: int) -> dict[str, Any]:
    """The chart's provenance fields from its file's ``creases`` section (the inverse of
    :func:`encode`); ``ValueError`` on a section that does not fit the chart."""
    sources = tuple(str(s) for s in doc["sources"])
    lines = []
    for line in doc["lines"]:
        x1, y1, x2, y2, letter = str(line).split()
        lines.append((float(x1), float(y1), float(x2), float(y2), letter))
    runs = _ints(doc["index"])
    if len(runs) % 3:
        raise ValueError("creases.index is not runs of three numbers")
    flat = np.full(width * height, -1, np.int32)
    for start, length, crease in runs.reshape(-1, 3).tolist():
        if not (0 <= start and start + length <= flat.size and 0 <= crease < len(sources)):
            raise ValueError("creases.index runs outside the chart or its creases")
        flat[start:start + length] = crease
    claims = _ints(doc["claims"]).tolist()
    listed: dict[int, list[int]] = {}
    k = 0
    while k < len(claims):
        key, count = claims[k], claims[k + 1]
        listed[key] = claims[k + 2:k + 2 + count]
        k += 2 + count
    own = np.flatnonzero(flat >= 0)
    own = own[~np.isin(own, np.array(list(listed), dtype=np.int64))]
    extra = [(key, crease) for key, group in listed.items() for crease in group]
    keys = np.concatenate([own, np.array([e[0] for e in extra], np.int64)]).astype(np.int64)
    ids = np.concatenate([flat[own].astype(np.int64),
                          np.array([e[1] for e in extra], np.int64)])
    order = np.lexsort((ids, keys))
    return {
        "crease_index": flat.reshape(height, width),
        "crease_cells": (keys[order], ids[order]),
        "crease_sources": sources,
        "crease_lines": tuple(lines),
        "crease_claimed": _ints(doc["claimed"]) if doc["claimed"] else None,
        "crease_kept": _ints(doc["kept"]) if doc["kept"] else None,
    }
