"""Benchmark of the whole pipeline on the SWATH 4 example, as `swath-fe run` does it.

Config -> hull -> 40 stations -> section hydrodynamics (100 frequencies, no
adaptation) -> motions -> loads -> statistics -> load cases and exports ->
summary.json, results.h5 and the HTML report.  Target: under 10 s on this
2-core machine.  The adaptive default grid is timed too, for comparison.

Run: ``.venv/bin/python benchmarks/bench_pipeline.py``
"""

import tempfile
import time
from pathlib import Path

from swath_fe.cli import main as cli

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "swath4.toml"


def main():
    rows = []
    for label, extra in (("fixed grid, 100 frequencies", ["--no-adapt"]), ("adaptive grid (default)", [])):
        with tempfile.TemporaryDirectory() as d:
            t = time.perf_counter()
            code = cli(["run", str(EXAMPLE), "--out", d, "--quiet", *extra])
            dt = time.perf_counter() - t
            files = sorted(p.name for p in Path(d).rglob("*") if p.is_file())
        if code != 0:
            raise SystemExit(f"swath-fe run failed with status {code}")
        rows.append((label, dt, len(files)))
    print()
    print(f"{'SWATH 4 pipeline (swath-fe run)':<34}{'time [s]':>10}{'files':>7}")
    for label, dt, n in rows:
        print(f"{label:<34}{dt:>10.2f}{n:>7d}")
    print("target: fixed grid < 10 s on this 2-core machine")


if __name__ == "__main__":
    main()
