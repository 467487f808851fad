"""Benchmark: batch-compile the shipped pattern library at -j 1 and -j 2.

    python benchmarks/bench_batch.py [--repeat 3] [--copies 4]

Runs the real command (`origaknit compile patterns -r -j N`, all outputs: JSON, text, PNG) in a
fresh process each time, so the times include interpreter start-up and the imports each worker
pays. `--copies` multiplies the library (copies under a temporary folder) to see how the
parallel speed-up grows with batch size. Prints best and median wall time per setting and
checks that the outputs of -j 1 and -j 2 are byte-identical.
"""

from __future__ import annotations

import argparse
import filecmp
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def library(copies: int, into: Path) -> Path:
    if copies == 1:
        return ROOT / "patterns"
    for k in range(copies):
        shutil.copytree(ROOT / "patterns", into / f"copy{k}")
    return into


def timed(cmd: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def same_tree(a: Path, b: Path) -> bool:
    names_a = sorted(p.relative_to(a) for p in a.rglob("*") if p.is_file())
    names_b = sorted(p.relative_to(b) for p in b.rglob("*") if p.is_file())
    if names_a != names_b:
        return False
    return all(filecmp.cmp(a / n, b / n, shallow=False) for n in names_a)


def main() -> int:
    parser = argparse.ArgumentParser(description="batch compile timings")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--copies", type=int, default=1)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp_path = Path(tmp)
        source = library(args.copies, tmp_path / "lib")
        count = sum(1 for p in source.rglob("*") if p.suffix in (".svg", ".fold"))
        print(f"library: {count} patterns ({args.copies} cop{'y' if args.copies == 1 else 'ies'}"
              f" of patterns/), all formats, {args.repeat} runs each")
        outs = {}
        for jobs in (1, 2):
            out = tmp_path / f"out-j{jobs}"
            cmd = [sys.executable, "-m", "origaknit", "compile", str(source), "-r", "-q",
                   "--gauge", "3.2x4.1", "-o", str(out), "-j", str(jobs)]
            times = [timed(cmd) for _ in range(args.repeat)]
            outs[jobs] = out
            print(f"  -j {jobs}: best {min(times):.2f} s, median {statistics.median(times):.2f} s"
                  f" ({min(times) / count * 1000:.0f} ms per pattern)")
        identical = same_tree(outs[1], outs[2])
        print(f"  outputs of -j 1 and -j 2 byte-identical: {'yes' if identical else 'NO'}")
    return 0 if identical else 1


if __name__ == "__main__":
    sys.exit(main())
