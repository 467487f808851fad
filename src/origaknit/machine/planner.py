"""Planners: how a chart becomes a machine's work, one planner per kind of machine, each fed
by its profile.

- the flatbed planner (:class:`.flatbed.FlatbedPlanner`), for the SK840 family: carriage
  passes with their settings, yarns laid by hand and manual operations (a :class:`.model.Plan`,
  replayed on the bed model by :func:`.plan.build_plan`);
- the v-bed planner (:class:`.vbed_plan.VbedPlanner`), for knitout machines: the machine's
  own operations pass by pass (a :class:`.vbed_plan.VbedPlan`).

A profile says which kind it is by its type: a machine profile (:class:`.profile.Machine`) is
a flatbed, a v-bed profile (:class:`.vbed.VBed`) a v-bed.
"""

from __future__ import annotations

from typing import Protocol

from .flatbed import FlatbedPlanner
from .profile import Machine
from .vbed import VBed
from .vbed_plan import VbedPlanner


class Planner(Protocol):
    """What every planner offers: its kind, and a ``plan`` method taking a chart and its
    profile (with the kind's own settings as keywords)."""

    kind: str


PLANNERS: dict[type, type] = {Machine: FlatbedPlanner, VBed: VbedPlanner}


def planner_for(profile: Machine | VBed) -> Planner:
    """The planner of ``profile``'s kind of machine."""
    for kind, planner in PLANNERS.items():
        if isinstance(profile, kind):
            return planner()  # type: ignore[no-any-return]
    raise TypeError(f"no planner for a {type(profile).__name__}")
