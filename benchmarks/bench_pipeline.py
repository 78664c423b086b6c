"""Benchmark of the whole pipeline on the SWATH 4 example, as `swath-fe run` does it.

Config -> hull -> 40 stations -> section hydrodynamics (100 frequencies, no
adaptation) -> motions -> loads -> statistics -> load cases and exports ->
summary.json, results.h5 and the HTML report.  Target: under 10 s on this
2-core machine.  The adaptive default grid is timed too, for comparison.

Besides the wall time, the CPU time of this process (the main process: the
stages after the section solutions run here) and of its worker processes
(the section solutions) is printed: on a shared machine the CPU seconds of
the main process vary less than the wall time.

Run: ``.venv/bin/python benchmarks/bench_pipeline.py``
"""

import os
import resource
import tempfile
import time
from pathlib import Path

from swath_fe.cli import main as cli

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "swath4.toml"


def _cpu(who) -> float:
    r = resource.getrusage(who)
    return r.ru_utime + r.ru_stime


def main():
    rows = []
    for label, extra in (("fixed grid, 100 frequencies", ["--no-adapt"]), ("adaptive grid (default)", [])):
        with tempfile.TemporaryDirectory() as d:
            c0, k0 = _cpu(resource.RUSAGE_SELF), _cpu(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            code = cli(["run", str(EXAMPLE), "--out", d, "--quiet", *extra])
            dt = time.perf_counter() - t
            cpu, kids = _cpu(resource.RUSAGE_SELF) - c0, _cpu(resource.RUSAGE_CHILDREN) - k0
            files = sorted(p.name for p in Path(d).rglob("*") if p.is_file())
        if code != 0:
            raise SystemExit(f"swath-fe run failed with status {code}")
        rows.append((label, dt, cpu, kids, len(files)))
    print()
    print(f"{'SWATH 4 pipeline (swath-fe run)':<34}{'time [s]':>10}{'main CPU [s]':>14}{'workers CPU [s]':>17}"
          f"{'files':>7}")
    for label, dt, cpu, kids, n in rows:
        print(f"{label:<34}{dt:>10.2f}{cpu:>14.2f}{kids:>17.2f}{n:>7d}")
    print(f"load average at the end: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("target: fixed grid < 10 s on this 2-core machine")


if __name__ == "__main__":
    main()
