"""Compile options: one frozen object that the CLI, ``origaknit.yaml`` and library callers all
build, and that the compiler and every emitter read.

Each option is declared once in :data:`OPTIONS` (its command-line name, default, converter and
help), so a default, a check and its wording live in one place. Converters accept what a
YAML file gives (text, numbers, booleans, lists) as well as Python values, and refuse anything
else with one line that names the option.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, fields, replace
from typing import TYPE_CHECKING, Any

from .errors import OrigaknitError, UsageError, clipped, quoted
from .formats import PROPORTIONS, parse_formats
from .gauge import Gauge

if TYPE_CHECKING:
    from .knit.rules import Rules

#: The machine profile compile and the plan use when none is named: the paper's set-up.
DEFAULT_MACHINE = "sk840"
#: The v-bed profile knitout is written for when none is named.
DEFAULT_VBED = "kniterate"
#: The SVG colour convention used when none is named.
DEFAULT_CONVENTION = "origaknit"
#: What ``compile`` writes when no ``--format`` is given.
DEFAULT_FORMATS = ("json", "txt", "png")
#: Expected R below which a crease folds weakly (``--weak-below``).
DEFAULT_WEAK_BELOW = 1.3


def _text(value: Any) -> str:
    if isinstance(value, os.PathLike):
        return str(os.fspath(value))
    if not isinstance(value, (str, int, float)) or isinstance(value, bool):
        raise ValueError("must be text")
    return str(value)


def _positive(value: Any) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError("must be a number above zero")
    if not (math.isfinite(value) and value > 0):
        raise ValueError("must be a number above zero")
    return float(value)


#: Largest --width-mm (10 m) and --scale (a million): past them no sheet fits any bed, and
#: the geometry would overflow before the chart's size is checked.
MAX_WIDTH_MM, MAX_SCALE = 10_000.0, 1e6


def _bounded(most: float, unit: str) -> Callable[[Any], float | None]:
    """A positive number up to ``most``."""

    def convert(value: Any) -> float | None:
        number = _positive(value)
        if number is not None and number > most:
            raise ValueError(f"must be a number above zero and at most {most:g}{unit}")
        return number

    return convert


def _stitches(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != int(value) \
            or not 1 <= value <= 200:
        raise ValueError("must be a whole number of stitches, 1 to 200")
    return int(value)


def _flag(value: Any) -> bool:
    if not isinstance(value, bool):
        raise ValueError("must be true or false")
    return value


def _gauge(value: Any) -> Gauge | None:
    if value is None or isinstance(value, Gauge):
        return value
    return Gauge.parse(_text(value))


def _formats(value: Any) -> tuple[str, ...]:
    if isinstance(value, (list, tuple)):
        return parse_formats([_text(v) for v in value])
    return parse_formats(_text(value))


def _rules(value: Any) -> str | Rules | None:
    """A rule file's path, or a rule table built in code (kept as it is)."""
    if value is None or hasattr(value, "stitch_for"):
        return value
    return _text(value)


def _choice(*choices: str) -> Callable[[Any], str | None]:
    def convert(value: Any) -> str | None:
        if value is None:
            return None
        text = _text(value).strip().lower()
        if text not in choices:
            raise ValueError(f"must be one of {', '.join(choices)}")
        return text

    return convert


def _proportions(value: Any) -> str:
    text = _text(value).strip().lower()
    if text not in PROPORTIONS:
        raise ValueError(f"must be {' or '.join(PROPORTIONS)}")
    return text


#: The Stitch Dial of a Silver Reed carriage runs from 0 to 10.
TENSION_DIAL = (0.0, 10.0)


def _tension(value: Any) -> str | None:
    """A dial setting, kept as written (``5``, ``5.2``); refused outside the dial."""
    if value is None:
        return None
    text = _text(value).strip()
    try:
        dial = float(text)
    except ValueError:
        raise ValueError("must be the Stitch Dial's number, 0 to 10 (e.g. 5 or 5.2)") from None
    low, high = TENSION_DIAL
    if not (math.isfinite(dial) and low <= dial <= high):
        raise ValueError("must be the Stitch Dial's number, 0 to 10 (e.g. 5 or 5.2)")
    return text


def needle_index(name: str) -> int:
    """``"L3"`` -> -3, ``"R12"`` -> 12 (signed, no zero; left is negative)."""
    text = name.strip().upper()
    if len(text) < 2 or text[0] not in "LR" or not text[1:].isdigit() or int(text[1:]) == 0:
        raise UsageError(f"needle {quoted(name)} is not L1..L100 or R1..R100")
    number = int(text[1:])
    return -number if text[0] == "L" else number


def _needle(value: Any) -> str | None:
    if value is None:
        return None
    text = _text(value)
    needle_index(text)
    return text


#: The weights' names as ``--weights`` spells them, and their attributes.
WEIGHT_NAMES = {"r": "r", "min": "min_r", "weak": "weak", "time": "time"}


@dataclass(frozen=True)
class Weights:
    """How much each term counts in an orientation's score (``--weights``; the score is
    described in :mod:`origaknit.analysis.orient`)."""

    r: float = 1.0
    min_r: float = 0.5
    weak: float = 0.2
    time: float = 0.1

    @classmethod
    def parse(cls, value: str | Mapping[str, Any]) -> Weights:
        """``"r=1,time=2"`` or ``{"r": 1, "time": 2}``; terms left out weigh 0, so
        ``r=1`` scores on mean R alone."""
        if isinstance(value, Mapping):
            items = [(str(k), v) for k, v in value.items()]
        elif isinstance(value, str):
            items = []
            for part in (p.strip() for p in value.split(",") if p.strip()):
                name, sep, number = part.partition("=")
                if not sep:
                    raise UsageError(f"--weights: {clipped(part)!r} is not NAME=NUMBER "
                                     "(e.g. r=1,min=0.5,weak=0.2,time=0.1)")
                items.append((name.strip().lower(), number.strip()))
        else:
            raise UsageError("--weights must be text like r=1,time=0.5 or a mapping")
        if not items:
            raise UsageError("--weights names no term; give e.g. r=1,min=0.5,weak=0.2,time=0.1")
        given: dict[str, float] = {}
        for name, number in items:
            if name not in WEIGHT_NAMES:
                raise UsageError(f"--weights: unknown term {clipped(name)!r}; known: "
                                 f"{', '.join(WEIGHT_NAMES)}")
            try:
                weight = float(number)
            except (TypeError, ValueError):
                raise UsageError(f"--weights: {name} must be a number, got "
                                 f"{clipped(str(number))!r}") from None
            if isinstance(number, bool) or not math.isfinite(weight) or weight < 0:
                raise UsageError(f"--weights: {name} must be a number of 0 or more, got "
                                 f"{clipped(str(number))!r}")
            given[WEIGHT_NAMES[name]] = weight
        return cls(**{f.name: given.get(f.name, 0.0) for f in fields(cls)})

    def __str__(self) -> str:
        return ",".join(f"{name}={getattr(self, attr):g}" for name, attr in WEIGHT_NAMES.items())

    def score(self, mean_r: float | None, min_r: float | None, weak: int,
              hours: float) -> float:
        """The documented score; a term without a value (no characterised crease) counts 0."""
        return (self.r * (mean_r or 0.0) + self.min_r * (min_r or 0.0) - self.weak * weak
                - self.time * hours)


def _weights(value: Any) -> Any:
    if value is None or isinstance(value, Weights):
        return value
    return Weights.parse(value)


@dataclass(frozen=True)
class Option:
    """One compile option: its name on the command line and in ``origaknit.yaml``."""

    name: str  # as on the command line, without the dashes
    attribute: str  # the CompileOptions field
    convert: Callable[[Any], Any]
    #: a path relative to the project file's folder (always, or when it ends in .yaml)
    path: str = "no"  # "no", "always" or "yaml"


OPTIONS: tuple[Option, ...] = (
    Option("gauge", "gauge", _gauge),
    Option("width-mm", "width_mm", _bounded(MAX_WIDTH_MM, " mm")),
    Option("scale", "scale", _bounded(MAX_SCALE, "")),
    Option("rules", "rules", _rules, path="always"),
    Option("format", "formats", _formats),
    Option("fusible", "fusible", _flag),
    Option("machine", "machine", _text, path="yaml"),
    Option("vbed", "vbed", _text, path="yaml"),
    Option("convention", "convention", _text, path="yaml"),
    Option("first-needle", "first_needle", _needle),
    Option("tension", "tension", _tension),
    Option("purl", "purl", _choice("auto", "ribber", "latch")),
    Option("tuck", "tuck", _choice("all", "alternate")),
    Option("yarns", "yarns", _choice("auto", "intarsia", "plated", "laid-in")),
    Option("min-fusible", "min_fusible", _stitches),
    Option("flip", "flip", _flag),
    Option("mirror", "mirror", _flag),
    Option("orient", "orient", _choice("0", "90", "180", "270", "best")),
    Option("weights", "weights", _weights),
    Option("weak-below", "weak_below", _positive),
    Option("selection-invert", "selection_invert", _flag),
    Option("selection-mirror", "selection_mirror", _flag),
    Option("png-proportions", "png_proportions", _proportions),
    Option("strict", "strict", _flag),
)
BY_NAME = {o.name: o for o in OPTIONS}
BY_ATTRIBUTE = {o.attribute: o for o in OPTIONS}


def convert(name: str, value: Any) -> Any:
    """``value`` as option ``name`` holds it; ``ValueError`` or ``UsageError`` if it cannot."""
    return BY_NAME[name].convert(value)


def problem(label: str, exc: Exception, value: Any) -> str:
    """The one wording of a refused option value: ``--width-mm must be ..., got -1``."""
    if isinstance(exc, OrigaknitError):
        return exc.message
    return f"{label} {exc}, got {quoted(value)}"


@dataclass(frozen=True)
class CompileOptions:
    """Everything a compile and its outputs depend on besides the pattern itself.

    Build it with keywords (``CompileOptions(gauge="3.2x4.1", fusible=False)``): values are
    converted and checked at once, so an object that exists is consistent. Loading the files
    it names (rules, machine profile, colour convention) waits for
    :func:`origaknit.compiler.check_options`, or for the compile that reads them.
    """

    gauge: Gauge | None = None
    width_mm: float | None = None
    scale: float | None = None
    rules: str | Rules | None = None
    formats: tuple[str, ...] = DEFAULT_FORMATS
    fusible: bool = True
    machine: str = DEFAULT_MACHINE
    #: the v-bed profile for ``--format knitout``
    vbed: str = DEFAULT_VBED
    convention: str = DEFAULT_CONVENTION
    first_needle: str | None = None
    tension: str | None = None
    #: how purl runs are worked: auto (the least work), ribber or latch
    purl: str | None = "auto"
    #: which needles tuck along a horizontal valley (None: the rule table's choice)
    tuck: str | None = None
    #: how the fusible yarn goes in with the main yarn: intarsia (a ball per block, the
    #: paper's), plated (AG24: one main strand, fusible strands over the panels), laid-in
    #: (main carriage: fusible strands laid in the panels' needles at D), or auto (the least
    #: time among those the machine profile enables)
    yarns: str = "auto"
    #: fusible blocks narrower than this many stitches along a row are knitted in the main
    #: yarn alone (1: the paper's chart)
    min_fusible: int = 1
    flip: bool = False
    mirror: bool = False
    #: rotation on the machine, degrees counter-clockwise seen from the knit side (after
    #: turning over with ``flip``), or "best" to choose both
    orient: str = "0"
    #: how ``--orient best`` scores an orientation (None: the documented defaults)
    weights: Any = None
    #: a crease whose expected R is below this folds weakly (report, orientation score)
    weak_below: float = DEFAULT_WEAK_BELOW
    selection_invert: bool = False
    selection_mirror: bool = False
    #: the chart PNG's and preview's cells: square, or at the gauge's proportions
    png_proportions: str = "square"
    #: a chart that keeps too little of its pattern (:mod:`origaknit.knit.fidelity`) fails
    #: the run (exit status 1) instead of only warning, for CI
    strict: bool = False
    #: where each value came from (``default``, ``command line``, a project file), for config
    origins: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)

    def __post_init__(self) -> None:
        for option in OPTIONS:
            value = getattr(self, option.attribute)
            try:
                converted = option.convert(value)
            except (ValueError, OrigaknitError) as exc:
                raise UsageError(problem(f"--{option.name}", exc, value)) from None
            object.__setattr__(self, option.attribute, converted)
        if self.width_mm is not None and self.scale is not None:
            raise UsageError("give --width-mm or --scale, not both")
        if self.orient is None:  # given as None: the default
            object.__setattr__(self, "orient", "0")
        if self.weak_below is None:
            object.__setattr__(self, "weak_below", DEFAULT_WEAK_BELOW)
        if self.orient == "best" and self.flip:
            raise UsageError("--orient best chooses the face too: leave out --flip, or give "
                             "--orient 0, 90, 180 or 270 with it")
        if self.flip and self.mirror:
            raise UsageError("give --flip or --mirror, not both (together they only swap "
                             "mountains and valleys in place)")

    @classmethod
    def of(cls, base: CompileOptions | None = None, **changes: Any) -> CompileOptions:
        """``base`` (or the defaults) with ``changes``; a change of None keeps the value."""
        unknown = sorted(k for k in changes if k not in BY_ATTRIBUTE)
        if unknown:
            raise UsageError(f"unknown compile option(s) {', '.join(unknown)}; known: "
                             f"{', '.join(BY_ATTRIBUTE)}")
        given = {k: v for k, v in changes.items() if v is not None}
        return replace(base, **given) if base is not None else cls(**given)

    def require_gauge(self) -> Gauge:
        """The gauge, or the one refusal every caller gives when there is none."""
        if self.gauge is None:
            raise UsageError("no gauge: give --gauge SxR (e.g. 3.2x4.1, from a swatch) or set "
                             "gauge in origaknit.yaml")
        return self.gauge

    def value(self, name: str) -> Any:
        """An option's value by its command-line name (``width-mm``)."""
        return getattr(self, BY_NAME[name].attribute)

    def describe(self) -> str:
        """Every option, its value and where it came from: what ``origaknit config`` prints."""
        width = max(len(o.name) for o in OPTIONS)
        lines = []
        for option in OPTIONS:
            lines.append(f"  {option.name:<{width}}  {shown(self.value(option.name)):<16} "
                         f"{self.origins.get(option.name, 'default')}")
        return "\n".join(lines)


def no_card_reader(machine: str) -> str:
    """The refusal of a punchcard for a machine that reads none."""
    return (f"the {machine} has no punchcard reader: ask for --format needles (a PNG for "
            "Ctrl+Knit or AYAB desktop) or --format ec1 (an EC1 mylar sheet) instead")


def shown(value: Any) -> str:
    """An option value as ``config`` prints it."""
    if value is None:
        return "(not set)"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, tuple):
        return ",".join(value)
    return str(value)


def from_names(values: Mapping[str, Any], origins: Mapping[str, str] | None = None,
               base: CompileOptions | None = None) -> CompileOptions:
    """Options from command-line names (``{"width-mm": 50}``), over ``base``."""
    unknown = [k for k in values if k not in BY_NAME]
    if unknown:
        raise UsageError(f"unknown option {unknown[0]}")
    changes = {BY_NAME[k].attribute: v for k, v in values.items()}
    options = CompileOptions.of(base, **changes)
    if origins is not None:
        object.__setattr__(options, "origins", dict(origins))
    return options

