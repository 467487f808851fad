"""Stroke colours -> crease assignments, by a named convention loaded from package data."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache, lru_cache
from importlib import resources

import yaml

from ..errors import PatternError, UsageError
from ..model import ASSIGNMENTS

RGB = tuple[int, int, int]

_HEX = re.compile(r"^#([0-9a-fA-F]{3,4}|[0-9a-fA-F]{6}|[0-9a-fA-F]{8})$")
_RGB_FUNC = re.compile(r"^rgba?\(\s*([^)]*)\)$", re.IGNORECASE)


def parse_color(text: str) -> RGB | None:
    """Parse an SVG/CSS colour; ``None`` for ``none``/``transparent``.

    Raises ``ValueError`` for text that is not a colour at all.
    """
    value = text.strip()
    low = value.lower()
    if low in ("none", "transparent", ""):
        return None
    match = _HEX.match(value)
    if match:
        digits = match.group(1)
        if len(digits) in (3, 4):
            return tuple(int(d * 2, 16) for d in digits[:3])  # type: ignore[return-value]
        return tuple(int(digits[i : i + 2], 16) for i in (0, 2, 4))  # type: ignore[return-value]
    match = _RGB_FUNC.match(value)
    if match:
        parts = [p for p in re.split(r"[\s,/]+", match.group(1).strip()) if p]
        if len(parts) not in (3, 4):
            raise ValueError(f"not a colour: {text!r}")
        channels = []
        for part in parts[:3]:
            if part.endswith("%"):
                channels.append(round(float(part[:-1]) * 2.55))
            else:
                channels.append(round(float(part)))
        return tuple(min(255, max(0, c)) for c in channels)  # type: ignore[return-value]
    from PIL import ImageColor

    try:
        rgb = ImageColor.getrgb(low)
    except ValueError:
        raise ValueError(f"not a colour: {text!r}") from None
    return tuple(rgb[:3])  # type: ignore[return-value]


def format_color(rgb: RGB) -> str:
    return "#{:02x}{:02x}{:02x}".format(*rgb)


@dataclass(frozen=True)
class Convention:
    """A named colour map; ``assign`` answers the assignment for a stroke colour or None."""

    name: str
    description: str
    tolerance: float
    colors: tuple[tuple[RGB, str], ...]

    def assign(self, rgb: RGB) -> str | None:
        return _nearest(self, rgb)

    def _nearest(self, rgb: RGB) -> str | None:
        best: tuple[float, str] | None = None
        for ref, letter in self.colors:
            dist = sum((a - b) ** 2 for a, b in zip(rgb, ref, strict=False)) ** 0.5
            if dist <= self.tolerance and (best is None or dist < best[0]):
                best = (dist, letter)
        return best[1] if best else None

    def describe(self) -> str:
        parts = [f"{format_color(rgb)}={letter}" for rgb, letter in self.colors]
        return ", ".join(parts)


@lru_cache(maxsize=4096)
def _nearest(convention: Convention, rgb: RGB) -> str | None:
    """Patterns reuse a handful of colours thousands of times: match each once."""
    return convention._nearest(rgb)


@cache
def load_convention(name: str) -> Convention:
    text = resources.files("origaknit").joinpath("data/conventions.yaml").read_text("utf-8")
    table = yaml.safe_load(text)
    if name not in table:
        raise UsageError(
            f"unknown convention {name!r}; known: {', '.join(sorted(table))}"
        )
    entry = table[name]
    colors: list[tuple[RGB, str]] = []
    for letter, values in entry["colors"].items():
        if letter not in ASSIGNMENTS:
            raise PatternError(f"convention {name}: unknown assignment {letter!r}")
        for value in values:
            rgb = parse_color(str(value))
            if rgb is None:
                raise PatternError(f"convention {name}: colour {value!r} is not a colour")
            colors.append((rgb, letter))
    return Convention(name, str(entry.get("description", "")).strip(),
                      float(entry.get("tolerance", 0)), tuple(colors))
