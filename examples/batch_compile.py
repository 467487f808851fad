"""Compile every shipped pattern at one gauge with the library API, and print a table.

    python examples/batch_compile.py [--gauge 3.2x4.1] [--out out/library]

The command line does the same with `origaknit compile patterns -r --gauge 3.2x4.1 -o out`;
this script shows how a lab's own tooling can drive origaknit from Python instead.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import origaknit

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--gauge", default="3.2x4.1", help="stitches x rows per cm")
    parser.add_argument("--out", default="out/library", help="output folder")
    parser.add_argument("--patterns", default=str(ROOT / "patterns"), help="pattern folder")
    args = parser.parse_args()
    patterns = Path(args.patterns)
    failed = 0
    print(f"{'pattern':<40} {'chart':>9}  purl  tuck  twist  fusible")
    for path in sorted([*patterns.rglob("*.svg"), *patterns.rglob("*.fold")]):
        rel = path.relative_to(patterns)
        try:
            chart = origaknit.compile(path, gauge=args.gauge)
        except origaknit.OrigaknitError as exc:
            failed += 1
            print(f"{str(rel):<40} failed: {exc}", file=sys.stderr)
            continue
        stem = path.name.rsplit(".", 1)[0]
        origaknit.write_outputs(chart, Path(args.out) / rel.parent, stem, ["json", "png"])
        n = chart.counts()
        print(f"{str(rel):<40} {chart.width:>4} x {chart.height:<4}{n['p']:>5} {n['t']:>5} "
              f"{n['l'] + n['r']:>6} {n['fusible']:>8}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
