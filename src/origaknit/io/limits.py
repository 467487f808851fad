"""Size limits every reader enforces before heavy work, and the one safe way to parse XML.

A pattern file is small: the largest real crease patterns are a few MB. The limits keep a
hostile or broken file (a multi-GB dump, a million nested groups, a ``<use>`` bomb) from
exhausting memory or the recursion limit; each is refused with a one-line PatternError.
"""

from __future__ import annotations

import io
from xml.etree.ElementTree import Element, ParseError

from ..errors import PatternError

#: Largest pattern file read at all (bytes).
MAX_FILE_BYTES = 50 * 1024 * 1024
#: Most XML elements in one SVG or .opx file, and most shapes an SVG may draw after
#: ``<use>`` references are expanded.
MAX_ELEMENTS = 200_000
#: Deepest element nesting (``<use>`` expansions count as levels): the SVG walk recurses.
MAX_DEPTH = 200
#: Most straight crease pieces one file may produce (curves flattened, edges, lines).
MAX_SEGMENTS = 1_000_000


def _megabytes(size: int) -> str:
    return f"{size / (1024 * 1024):.1f} MB"


def check_size(size: int) -> None:
    """Refuse a file above :data:`MAX_FILE_BYTES` before reading or parsing it."""
    if size > MAX_FILE_BYTES:
        raise PatternError(
            f"the file is {_megabytes(size)}; origaknit reads pattern files up to "
            f"{_megabytes(MAX_FILE_BYTES)} (is it really a crease pattern?)"
        )


def check_segments(count: int) -> None:
    if count > MAX_SEGMENTS:
        raise PatternError(
            f"the file has more than {MAX_SEGMENTS:,} crease pieces; origaknit reads at most "
            f"{MAX_SEGMENTS:,} (simplify the pattern, or flatten curves less finely)"
        )


def parse_xml(data: bytes, kind: str) -> Element:
    """Parse XML through defusedxml, counting elements and depth while the tree is built.

    Entities and external references are refused (defusedxml); the element and depth limits
    stop the parse as soon as they are crossed, so a huge file never becomes a huge tree.
    """
    import defusedxml.ElementTree as SafeET
    from defusedxml import DefusedXmlException

    check_size(len(data))
    count = depth = 0
    root: Element | None = None
    try:
        for event, elem in SafeET.iterparse(io.BytesIO(data), events=("start", "end")):
            if event == "end":
                depth -= 1
                continue
            if root is None:
                root = elem
            count += 1
            depth += 1
            if count > MAX_ELEMENTS:
                raise PatternError(
                    f"the {kind} has more than {MAX_ELEMENTS:,} elements; origaknit reads at "
                    f"most {MAX_ELEMENTS:,}")
            if depth > MAX_DEPTH:
                raise PatternError(
                    f"the {kind}'s elements are nested more than {MAX_DEPTH} levels deep")
    except DefusedXmlException:
        raise PatternError("XML entities and external references are refused") from None
    except ParseError as exc:
        raise PatternError(f"malformed {kind}: {exc}") from None
    except (LookupError, ValueError, UnicodeError) as exc:  # unknown or lying encoding
        raise PatternError(f"malformed {kind}: {exc}") from None
    if root is None:
        raise PatternError(f"malformed {kind}: no root element")
    return root
