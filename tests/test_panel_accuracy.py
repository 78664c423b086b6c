"""Accuracy of the default strip panelling (README, ``[stations] n_panels``).

The claim: ``n_panels`` (DEFAULT_STRIP_PANELS) panels on the largest demihull
section give the demihull loads to the accuracy the README quotes.  Measured
here on SWATH 4's largest section (the example hull): the force (f_y, f_z,
moment) of each potential's pressure on the port demihull at 16 wavelengths
spanning the default grid, against the Richardson limit of 2N and 4N panels
(N the default), each entry scaled by its largest value over the band (as
the README's other scaled errors).

Measured on this section with N = 60 on one panel level (no Richardson),
the strip panel rule (swath_fe.geometry.station_sections: edge counts
(12, 40, 12) at N, (20, 84, 20) at 2N, (36, 164, 36) at 4N), against the
2N/4N Richardson limit: Froude-Krylov 0.12 %, diffraction 1.8 %, radiation
up to 3.8 % (the heave potential's horizontal force, the hardest entry).
The previous rule (length shares re-rounded, at least 3 per edge) gave
0.17, 2.6 and 5.6 %.
"""

from pathlib import Path

import inspect

import numpy as np

from swath_fe.analysis import DEFAULT_STRIP_PANELS
from swath_fe.config import load_config
from swath_fe.geometry import station_sections
from swath_fe.hydro import solve

# One panel level: the plain discrete problem on the panels the loads
# integrate over (solvers that Richardson-extrapolate by default take
# richardson=False for it).
SINGLE_LEVEL = {"richardson": False} if "richardson" in inspect.signature(solve).parameters else {}

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
#: README: "about 6 % on demihull loads" at the default; enforced with this margin.
README_FIGURE = 0.06


def demihull_forces(section, omega):
    s = solve(section, omega, **SINGLE_LEVEL)
    return np.stack([s.force(k, s.panels.positive_side) for k in range(5)], axis=1)  # (n_omega, 5, 3)


def test_default_strip_panelling_accuracy_on_the_largest_swath4_section():
    hull = load_config(EXAMPLES / "swath4.toml").hull()
    stations = hull.stations(40)
    rep = max(stations, key=lambda s: s.area)
    beam = max(float(np.ptp(np.asarray(c)[:, 0])) for c in rep.contours)  # demihull beam, m
    lam = np.geomspace(2.0, 150.0, 16) * beam  # the wavelengths of the default grid, m
    w = np.sqrt(2 * np.pi * 9.81 / lam)
    n = DEFAULT_STRIP_PANELS
    wet = [s for s in stations if s.kind != "dry"]
    # the strip panel rule itself (the analysis' sections), at N, 2N and 4N
    f1, f2, f4 = (demihull_forces(station_sections([rep], k, reference=wet)[0], w) for k in (n, 2 * n, 4 * n))
    print("strip rule on the largest section:", [station_sections([rep], k, reference=wet)[0].edge_counts
                                                  for k in (n, 2 * n, 4 * n)])
    # Richardson limit for second-order convergence (the potential
    # formulation's order, test_hydro.py; here the per-entry observed order
    # from N/2N/4N is 1.1-2.6, pre-asymptotic, and 1.8-3.8 from 2N/4N/8N; the
    # 2N/4N limit agreed with an 8N solution to 0.13 % when this was written).
    f_inf = f4 + (f4 - f2) / 3.0
    scale = np.abs(f_inf).max(axis=0, keepdims=True)
    live = scale > 1e-8 * scale.max()  # entries that vanish by symmetry carry only noise

    def scaled(d):
        return np.where(live, np.abs(d) / np.where(live, scale, 1.0), 0.0).max(axis=0)  # (5, 3)

    err = scaled(f1 - f_inf)
    # The reference must be far better than the level it judges: its own
    # error estimate |f4 - f2| / 3 below a tenth of the error found.
    assert scaled(f4 - f2).max() / 3 < 0.1 * err.max()
    print("one-level error (% of each entry's maximum):", np.round(100 * err, 2))
    assert err.max() < 1.2 * README_FIGURE, np.round(100 * err, 2)
    # Froude-Krylov (potential 0) is an integral of a smooth field: far better.
    assert err[0].max() < 0.005, np.round(100 * err, 2)
