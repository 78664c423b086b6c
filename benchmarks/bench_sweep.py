"""Benchmark of a design spiral: 16 SWATH 4 variants on 1 and on 2 workers.

Variants: hull separation x strut beam (4 x 4) of the parametric generator,
each analysed with 24 stations, 48 panels and 60 frequencies (no adaptation).  Prints
the wall times and the speed-up of 2 local processes over 1 (target >= 1.7)
and, when dask.distributed is installed, of a 2-worker LocalCluster.

Run: ``.venv/bin/python benchmarks/bench_sweep.py``
"""

import tempfile
import time
import warnings
from pathlib import Path

from swath_fe.sweep import load_sweep, run_sweep

SWEEP = """
[sweep]
base = "swath4"
z_g = 0.97536
neutral_axis_height = 6.4008
[sweep.parameters]
separation = [21.0, 22.86, 24.0, 26.0]
strut_beam = [2.3, 2.4384, 2.6, 2.8]
[sweep.settings]
n_stations = 24
n_panels = 48
n_frequencies = 60
adapt = false
[[sweep.sea_states]]
spectrum = "pierson-moskowitz"
hs = 4.0
"""


def timed(spec, **kw):
    with tempfile.TemporaryDirectory() as d:  # a fresh cache: nothing skipped
        t = time.perf_counter()
        rows = run_sweep(spec, d, **kw)
        dt = time.perf_counter() - t
    failed = [r for r in rows if "error" in r]
    if failed:
        raise SystemExit(f"{len(failed)} variants failed: {failed[0]['error']}")
    return dt


def main():
    warnings.simplefilter("ignore")
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "spiral.toml"
        p.write_text(SWEEP, encoding="utf-8")
        spec = load_sweep(p)
    n = len(spec.variants)
    t1 = timed(spec, workers=1)
    t2 = timed(spec, workers=2)
    print(f"{'sweep of ' + str(n) + ' variants':<32}{'time [s]':>10}{'speed-up':>10}")
    print(f"{'1 local process':<32}{t1:>10.2f}{1.0:>10.2f}")
    print(f"{'2 local processes':<32}{t2:>10.2f}{t1 / t2:>10.2f}")
    try:
        import distributed  # noqa: F401

        td = timed(spec, dask_workers=2)
        print(f"{'dask LocalCluster, 2 workers':<32}{td:>10.2f}{t1 / td:>10.2f}")
    except ImportError:
        print("dask.distributed not installed: LocalCluster not timed")
    print("target: speed-up >= 1.7 on 2 workers")


if __name__ == "__main__":
    main()
