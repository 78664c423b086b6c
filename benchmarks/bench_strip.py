"""Benchmark of the strip-wise analysis of the SWATH 4 example.

40 stations, 100 frequencies (lambda / B_m = 2 .. 150, no adaptation), all
stages after the hull is loaded: slicing, 2D section solutions (distinct
sections only, in a process pool), mass model, strip-wise 3D motions and the
loads at the three standard cuts.  Then the same with the default adaptive
grid (resonance finder and peak refinement) for comparison.

Run: ``.venv/bin/python benchmarks/bench_strip.py``
"""

import time
from pathlib import Path

from swath_fe.analysis import analyse
from swath_fe.config import load_example

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "swath4.toml"


def main():
    hull, settings, mass_cfg, _ = load_example(EXAMPLE, adapt=False, n_stations=40, n_frequencies=100)
    analyse(hull, settings, mass_cfg)  # warm-up (imports, worker start-up paths)
    rows = []
    for label, kw in (("fixed grid, 100 frequencies", dict(adapt=False)), ("adaptive grid (default)", dict(adapt=True))):
        hull, settings, mass_cfg, _ = load_example(EXAMPLE, n_stations=40, n_frequencies=100, **kw)
        t = time.perf_counter()
        a = analyse(hull, settings, mass_cfg)
        dt = time.perf_counter() - t
        rows.append((label, len(a.stations), a.strips.n_unique, a.omega.size, a.strips.solutions[0].panels.n, dt))
    print(f"{'SWATH 4 strip analysis':<30}{'stations':>9}{'distinct':>9}{'freqs':>7}{'panels':>8}{'time [s]':>10}")
    for r in rows:
        print(f"{r[0]:<30}{r[1]:>9d}{r[2]:>9d}{r[3]:>7d}{r[4]:>8d}{r[5]:>10.2f}")
    print("target: fixed grid < 5 s on this 2-core machine")


if __name__ == "__main__":
    main()
