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

import figures_measured as fm
from swath_fe.analysis import DEFAULT_STRIP_PANELS

#: README: "about 6 % on demihull loads" at the default; enforced with this margin.
README_FIGURE = 0.06


def test_default_strip_panelling_accuracy_on_the_largest_swath4_section():
    # the strip panel rule itself (the analysis' sections), at N, 2N and 4N; Richardson limit for
    # second-order convergence (the potential formulation's order, test_hydro.py; here the
    # per-entry observed order from N/2N/4N is 1.1-2.6, pre-asymptotic, and 1.8-3.8 from 2N/4N/8N;
    # the 2N/4N limit agreed with an 8N solution to 0.13 % when this was written).
    # Measured by tests/figures_measured.py, which the validation page reports.
    r = fm.strip_panelling_swath4()
    assert r["n_panels"] == DEFAULT_STRIP_PANELS
    # The reference must be far better than the level it judges: its own
    # error estimate |f4 - f2| / 3 below a tenth of the error found.
    assert r["reference_error"] < 0.1 * r["worst"], r
    assert r["worst"] < 1.2 * README_FIGURE, r
    # Froude-Krylov (potential 0) is an integral of a smooth field: far better.
    assert r["froude_krylov"] < 0.005, r
