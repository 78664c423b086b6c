"""Benchmark: convergence of the short-crested moments with the number of directions (issue 22 point 5).

Prints, for the cos-2s spreading at s = 1, 2, 5 and 10 and n = 5..41
directions, the largest relative error of m0 and m2 against an adaptive
quadrature of the continuous integral, for the analytic slender twin of
tests/test_spreading.py (Froude-Krylov-like (sin b + 0.3) sinc(K L cos b / 2),
L = 60 m, JONSWAP Hs 4 m Tp 9 s, mean heading 60 deg), then the error added by
interpolating the long-crested moments from 5..45 deg heading grids at the
default number of directions.

Usage: python benchmarks/bench_spreading.py
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from test_spreading import lc_moments, reference  # noqa: E402  (the test's transfer function and reference)

from swath_fe.statistics.spreading import DEFAULT_DIRECTIONS, CosineSpreading, directional_mean  # noqa: E402


def main() -> None:
    tm, ss, ns = 60.0, (1, 2, 5, 10), list(range(5, 42, 2))
    print(f"relative error of m0, m2 (the larger) against the adaptive reference; default n = {DEFAULT_DIRECTIONS}")
    print("   n  " + "  ".join(f"s = {s:<4d}" for s in ss))
    refs = {s: reference(CosineSpreading(tm, s)) for s in ss}
    for n in ns:
        row = []
        for s in ss:
            th, w = CosineSpreading(tm, s, n).directions()
            row.append(np.abs((w @ lc_moments(th)) / refs[s] - 1).max())
        print(f"  {n:2d}  " + "  ".join(f"{e:8.1e}" for e in row) + ("   <- default" if n == DEFAULT_DIRECTIONS else ""))
    print(f"heading interpolation at n = {DEFAULT_DIRECTIONS} (error against the exact moments at the directions, "
          "largest over s = 1..10): cubic / linear")
    for step in (5, 10, 15, 30, 45):
        grid = np.arange(0.0, 360.0, step)
        mg = lc_moments(grid)
        errs = {"cubic": 0.0, "linear": 0.0}
        for s in ss:
            th, w = CosineSpreading(tm, s).directions()
            exact = w @ lc_moments(th)
            for k in errs:
                errs[k] = max(errs[k], np.abs(directional_mean(grid, mg, th, w, interpolation=k) / exact - 1).max())
        print(f"  grid {step:2d} deg: {errs['cubic']:.1e} / {errs['linear']:.1e}")


if __name__ == "__main__":
    main()
