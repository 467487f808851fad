"""Machine profiles (YAML data shipped in the package): what a chart must fit."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from importlib import resources

import yaml

from .errors import UsageError


@dataclass(frozen=True)
class Machine:
    key: str
    name: str
    needles: int
    needle_pitch_mm: float


def known_machines() -> list[str]:
    folder = resources.files("origaknit").joinpath("data/machines")
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


@cache
def load_machine(key: str = "sk840") -> Machine:
    if key not in known_machines():
        raise UsageError(f"unknown machine {key!r}; known: {', '.join(known_machines())}")
    text = resources.files("origaknit").joinpath(f"data/machines/{key}.yaml").read_text("utf-8")
    data = yaml.safe_load(text)
    return Machine(key, str(data["name"]), int(data["needles"]), float(data["needle_pitch_mm"]))
