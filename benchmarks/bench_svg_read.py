"""Benchmark: the cost of reading SVG elements, side by side with an earlier reader.

    python benchmarks/bench_svg_read.py [--lines 120000] [--against REV] [--repeat 3]

Writes one SVG of ``--lines`` short ``<line>`` creases (alternating red and blue, no
transforms) and times ``origaknit.io.svg.parse_svg`` on it in a fresh process, best of
``--repeat``. With ``--against REV`` the reader of that git revision is checked out into a
temporary worktree and timed on the same file, so both numbers come from one machine under
one load.
"""

from __future__ import annotations

import argparse
import random
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TIMER = """
import sys, time
from origaknit.io.svg import parse_svg
data = open(sys.argv[1], "rb").read()
best = min(__import__("timeit").repeat(lambda: parse_svg(data), number=1,
                                      repeat=int(sys.argv[2])))
print(f"{best:.2f}")
"""


def write_lines(path: Path, count: int) -> None:
    rng = random.Random(1)
    parts = ['<svg xmlns="http://www.w3.org/2000/svg" width="200mm" height="200mm" '
             'viewBox="0 0 200 200"><rect x="0" y="0" width="200" height="200" '
             'stroke="black" fill="none"/>']
    for i in range(count):
        x, y = rng.uniform(0, 199), rng.uniform(0, 200)
        parts.append(f'<line x1="{x:.3f}" y1="{y:.3f}" x2="{x + 0.5:.3f}" y2="{y:.3f}" '
                     f'stroke="{"red" if i % 2 else "blue"}"/>')
    path.write_text("".join(parts) + "</svg>", encoding="utf-8")


def timed(source: Path, svg: Path, repeat: int) -> float:
    done = subprocess.run([sys.executable, "-c", TIMER, str(svg), str(repeat)],
                          env={"PYTHONPATH": str(source)}, capture_output=True, text=True,
                          check=True)
    return float(done.stdout.strip())


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=120_000)
    parser.add_argument("--against", metavar="REV", help="also time this revision's reader")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        svg = Path(tmp) / "lines.svg"
        write_lines(svg, args.lines)
        now = timed(ROOT / "src", svg, args.repeat)
        print(f"this reader: {args.lines:,} <line> elements in {now:.2f} s "
              f"({now / args.lines * 1e6:.1f} us each)")
        if args.against:
            old = Path(tmp) / "old"
            subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", "-q",
                            str(old), args.against], check=True)
            try:
                then = timed(old / "src", svg, args.repeat)
            finally:
                subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force",
                                str(old)], check=True)
            print(f"{args.against}: {then:.2f} s ({then / args.lines * 1e6:.1f} us each); "
                  f"{then / now:.1f} x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
