"""origaknit: compile origami crease patterns into knit charts for folding fabric.

Library first::

    import origaknit
    chart = origaknit.compile("miura.svg", gauge="3.2x4.1")
    print(chart.width, chart.height, chart.counts())

Heavy modules load on first use, so ``origaknit --help`` answers fast.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

if TYPE_CHECKING:
    from .compiler import compile, orientations
    from .emit import write_outputs
    from .errors import OrigaknitError
    from .gauge import Gauge
    from .io import read_pattern
    from .knit.chart import Chart, read_chart
    from .knit.rules import load_rules
    from .machine.plan import build_plan, plan_layers
    from .options import CompileOptions
    from .pattern.model import Crease, CreasePattern

_LAZY = {
    "compile": "compiler",
    "orientations": "compiler",
    "Chart": "knit.chart",
    "read_chart": "knit.chart",
    "Gauge": "gauge",
    "Crease": "pattern.model",
    "CreasePattern": "pattern.model",
    "OrigaknitError": "errors",
    "read_pattern": "io",
    "load_rules": "knit.rules",
    "write_outputs": "emit",
    "CompileOptions": "options",
    "build_plan": "machine.plan",
    "plan_layers": "machine.plan",
}

__all__ = [
    "__version__", "compile", "orientations", "Chart", "read_chart", "Gauge", "Crease",
    "CreasePattern", "OrigaknitError", "read_pattern", "load_rules", "write_outputs",
    "CompileOptions", "build_plan", "plan_layers",
]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'origaknit' has no attribute {name!r}")
    from importlib import import_module

    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value
