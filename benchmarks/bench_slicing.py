#!/usr/bin/env python
"""Benchmark: cut 100 stations of a ~200k-face SWATH hull (target < 2 s).

The hull is SWATH 4 from ``examples/generate_swath.py`` at a fine resolution,
built in memory.  Two timings, best of 3 each:

* ``slice_mesh``: the raw vectorised cut of the triangle mesh (loops per plane);
* ``Hull.stations(100)``: the full station records (wetted contours cut at
  z = 0, cleaned, split per demihull, with sectional properties).

Run: ``python benchmarks/bench_slicing.py``
"""

from __future__ import annotations

import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "examples"))

import numpy as np  # noqa: E402

import generate_swath as gen  # noqa: E402
from swath_fe.geometry import Hull, slice_mesh  # noqa: E402

N_STATIONS = 100
TARGET_S = 2.0


def best_of(fun, n: int = 3) -> float:
    best = np.inf
    for _ in range(n):
        t0 = time.perf_counter()
        fun()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> int:
    p = replace(gen.fit_swath("swath4"), n_arc=120, n_top=9, n_strut_stations=260,
                n_aft_stations=70, n_fwd_stations=60)
    t0 = time.perf_counter()
    v, f = gen.build_swath(p)
    t_build = time.perf_counter() - t0
    hull = Hull.from_mesh(v, f, source="swath4-fine")
    xs = np.array([s.x for s in hull.stations(N_STATIONS)])
    t_slice = best_of(lambda: slice_mesh(hull.vertices, hull.faces, xs, axis=0))
    # a fresh hull each time would re-measure the load-time checks; stations()
    # itself caches nothing between calls except the reference area
    hull.stations(N_STATIONS)
    t_st = best_of(lambda: hull.stations(N_STATIONS))
    print(f"mesh: {hull.faces.shape[0]} faces, {hull.vertices.shape[0]} vertices (built in {t_build:.2f} s)")
    print(f"slice_mesh, {N_STATIONS} planes:        {t_slice:.3f} s (best of 3)")
    print(f"Hull.stations({N_STATIONS}) full records:  {t_st:.3f} s (best of 3)  target < {TARGET_S} s")
    return 0 if t_st < TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
