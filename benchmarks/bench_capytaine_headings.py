"""Benchmark: the cost of further wave headings in the 3D backend (issue 22 point 3).

On SWATH 4 at the default panels, for each of 2 frequencies (lambda / B_overall
= 3 and 4), solves the frequency with 1, 2, 5 and 7 headings (``solve_one``:
diffraction at the first heading, the five radiation modes, then the further
headings, all on the influence matrices and LU factors Capytaine caches for the
frequency) and prints

  * the wall and CPU time of the frequency for each number of headings;
  * the ratio of each extra heading to the one-heading frequency,
    (t_n - t_1) / ((n - 1) t_1), from the CPU times of the whole calls (the
    minimum of ``--repeat`` calls; a difference of two noisy times, so on a
    loaded machine it scatters by the variation of the 1-heading time itself);
  * the same ratio measured inside the 7-heading call (``last_timing``: the CPU
    of each further diffraction problem against the whole one-heading work,
    first problem plus radiation), which is not blurred by the variation of
    the Green-function assembly between calls: the acceptance is judged on it;
  * the load average (the machine is shared: CPU seconds compare across runs).

Acceptance (issue 22): each extra heading adds at most 15 % to a frequency's solve.

Usage: python benchmarks/bench_capytaine_headings.py [--panels N] [--repeat R]
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
HEADINGS = [90.0, 0.0, 45.0, 135.0, 180.0, 30.0, 150.0]
COUNTS = (1, 2, 5, 7)
LIMIT = 0.15


def _cpu() -> float:
    t = os.times()
    return t.user + t.system


def _load() -> str:
    return f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())} on {os.cpu_count()} CPUs"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--panels", type=int, default=None, help="target face count (default: the package default)")
    ap.add_argument("--repeat", type=int, default=1, help="calls per heading count (the minimum CPU is kept)")
    args = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")

    from swath_fe.config import load_config
    from swath_fe.geometry import overall_beam
    from swath_fe.hydro3d.capytaine_backend import CapytaineBackend
    from swath_fe.hydro3d.mesh import DEFAULT_PANELS

    panels = args.panels or DEFAULT_PANELS
    cfg = load_config(ROOT / "examples" / "swath4.toml")
    hull = cfg.hull()
    be = CapytaineBackend(hull, panels=panels)
    b = overall_beam(hull=hull)
    lam = np.array([3.0, 4.0])
    omega = np.sqrt(2 * np.pi * 9.81 / (lam * b))
    be.solve_one(float(omega[0]) * 1.05)  # warm-up: body, tabulated Green function
    print(f"SWATH 4, {be.panels.n} panels + {2 * len(be.mesh.lid_faces)} lid panels, headings {HEADINGS} deg")
    worst = 0.0
    for lb, w in zip(lam, omega):
        wall, cpu, inner, spread = {}, {}, None, {}
        for n in COUNTS:
            best, seen = None, []
            for _ in range(max(1, args.repeat)):
                # a cold cache for each call: Capytaine's engine keeps the matrices (and LU)
                # of the last frequency, which would make a repeated frequency almost free
                eng = be._solver.engine
                eng.last_computed_inputs, eng.last_computed_matrices = None, None
                _, t, c = be.solve_one(float(w), headings=HEADINGS[:n])
                seen.append(c)
                if best is None or c < best[1]:
                    best = (t, c)
                if n == COUNTS[-1]:
                    inner = dict(be.last_timing)
            wall[n], cpu[n] = best
            spread[n] = (min(seen), max(seen))
        print(f"lambda/B = {lb:g} (omega {w:.4f} rad/s):")
        for n in COUNTS:
            ratio = (cpu[n] - cpu[1]) / ((n - 1) * cpu[1]) if n > 1 else float("nan")
            extra = f"; per extra heading {100 * ratio:5.2f} % of the 1-heading frequency" if n > 1 else ""
            rep = f" (CPU of {args.repeat} calls {spread[n][0]:.2f}..{spread[n][1]:.2f} s)" if args.repeat > 1 else ""
            print(f"  {n} heading{'s' if n > 1 else ' '}: wall {wall[n]:6.2f} s, CPU {cpu[n]:6.2f} s{rep}{extra}")
        base = inner["first_problem"] + inner["radiation"]
        r = np.asarray(inner["extra_headings"]) / base
        print(f"  inside the 7-heading call: first problem (Green function + LU + solve) {inner['first_problem']:.2f} s "
              f"CPU, 5 radiation problems {inner['radiation']:.2f} s, each further heading "
              + ", ".join(f"{v:.3f}" for v in inner["extra_headings"])
              + f" s = {100 * r.min():.2f}..{100 * r.max():.2f} % of the 1-heading work")
        worst = max(worst, float(r.max()))
    print(_load())
    print(f"largest cost of an extra heading: {100 * worst:.2f} % of a frequency's 1-heading solve "
          f"(acceptance: at most {100 * LIMIT:.0f} %): {'PASS' if worst <= LIMIT else 'FAIL'}")


if __name__ == "__main__":
    t0 = time.perf_counter()
    main()
    print(f"benchmark wall time {time.perf_counter() - t0:.1f} s")
