"""Benchmark of the 2D section solver on the project's benchmark twin section.

Twin circular main hulls (radius 1 m, axis 2 m deep, centres at y = +/-4 m),
each with a 0.6 m strut to the waterline; overall beam B = 10 m.  100
frequencies spanning lambda / B = 1 .. 20, all five potentials with panel
pressures.  (a) default: Richardson extrapolation of the default panelling
(100 per body, nested) and its coarse level (50 per body), with the
three-level error estimate (its coarsest level, 25 per body, solved too);
(a2) the same with the two-level estimate (``error_levels=2``, no coarsest
level); (a1) the default panelling alone (one level, ``richardson=False``);
(b) the default rule with twice the panels, extrapolated, three levels.
One process; prints the best wall time of a few repeats.

Run: ``.venv/bin/python benchmarks/bench_section.py``
"""

import time

import numpy as np
from swath_fe.hydro import Section, solve
from swath_fe.hydro.shapes import circle_strut


def best_of(fn, repeat=3):
    best = np.inf
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    B, g = 10.0, 9.81
    lam = np.linspace(1.0, 20.0, 100) * B
    w = np.sqrt(2 * np.pi * g / lam)
    print(f"{'case':<26}{'panels (whole)':>16}{'unknowns/class':>16}{'wall time [s]':>15}{'per freq [ms]':>15}")
    cases = (("(a) default", None, {}), ("(a2) two-level estimate", None, {"error_levels": 2}),
             ("(a1) one level", None, {"richardson": False}), ("(b) twice the panels", 200, {}))
    for label, n, kw in cases:
        sec = Section(circle_strut(), mirror=True, n_panels=n, level_multiple=4)
        s = solve(sec, w, **kw)
        t = best_of(lambda: solve(sec, w, **kw))
        unknowns = s.options["n_body_panels"] + s.options["n_lid_panels"] + s.options["n_gap_panels"]
        print(f"{label:<26}{s.panels.n:>16d}{unknowns:>16d}{t:>15.3f}{1e3 * t / w.size:>15.2f}")
    print("target for (a): < 1.0 s in one process on this 2-core machine")


if __name__ == "__main__":
    main()
