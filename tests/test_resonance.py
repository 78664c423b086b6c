"""Near-trapped gap resonances: the finder against an independent pole fit.

The benchmark twin section (see test_hydro.py) has an odd (antisymmetric)
standing wave between the struts at lambda / B ~ 1.57 that leaks weakly under
the hulls, and sharper ones at shorter waves.  The finder's pole is checked
against a least-squares fit of R / (w - w_p) + a + b (w - w0) to the solver's
own radiation force on a fine grid: the response of the solver must show the
pole the finder reports.
"""

import numpy as np
import pytest

from swath_fe.hydro import Section
from swath_fe.hydro.resonance import Resonance, find_resonances
from swath_fe.hydro.shapes import circle_strut

import figures_measured as fm

G = 9.81
B = 10.0


def omega_of(lam_over_b):
    return np.sqrt(2 * np.pi * G / (np.asarray(lam_over_b, dtype=float) * B))


@pytest.fixture(scope="module")
def twin_resonances():
    return fm.twin_resonances()


fit_pole = fm.fit_pole


# The odd gap mode of the benchmark twin, converged in the panelling.
# Measured with find_resonances on 100, 141, 200 and 283 panels per demihull
# (refinement sqrt(2)):
#   lambda/B = 1.569881, 1.571525, 1.572296, 1.572676
#   Q        = 3980.24,  3967.28,  3962.30,  3959.90
# Observed orders 2.2 and 2.0 (lambda), 2.8 and 2.1 (Q); Richardson limits
# from the three finest: lambda/B = 1.57304, Q = 3957.7 (the coarser triple
# gives 1.57298 and 3959.2: that difference is the limits' uncertainty).
# The default (100 panels) is off by -0.0032 in lambda/B (0.20 %) and +22.5
# in Q (0.57 %); the test allows twice those discretisation errors.
# test_gap_resonance_convergence (slow) re-measures the limit from 100/141/200.
LAM_CONVERGED, Q_CONVERGED = fm.ODD_LAM_CONVERGED, fm.ODD_Q_CONVERGED
LAM_TOL, Q_TOL = 2 * 0.0032, 2 * 22.5
LEVELS = (100, 141, 200)


def test_finder_reports_the_gap_resonances(twin_resonances):
    _, res = twin_resonances
    assert all(isinstance(r, Resonance) for r in res)
    r = fm.odd_gap_mode(res)  # the validation page's figures (tests/figures_measured.py)
    assert r["n_odd"] == 1
    assert abs(r["lambda_over_b"] - LAM_CONVERGED) < LAM_TOL, r
    assert abs(r["q"] - Q_CONVERGED) < Q_TOL, r
    # Sharper modes at shorter waves (Q up to 1e7 and more).
    assert max(x.q_factor for x in res) > 1e6
    assert {x.symmetry for x in res} == {"even", "odd"}


def test_finder_pole_matches_a_fit_to_the_response(twin_resonances):
    # The finder's pole is the one of the discrete problem on these panels
    # (one level; the extrapolated default response blends levels near it),
    # fitted on 33 points across +-8 half-widths (tests/figures_measured.py).
    r = fm.odd_mode_pole_fit(*twin_resonances)
    assert r["residual"] < 1e-4  # a clean simple pole
    assert r["centre"] < 0.05
    assert abs(r["half_width"]) < 0.02
    # The peak is orders of magnitude above the response off resonance.
    assert r["peak_over_off"] > 30


def test_damping_lid_lowers_the_quality_factor(twin_resonances):
    sec, res = twin_resonances
    r = next(x for x in res if x.symmetry == "odd" and 1.4 < x.wavelength / B < 1.8)
    damped = find_resonances(sec, 0.97 * r.omega, 1.03 * r.omega, n_scan=12, gap_damping=0.02, q_min=1.0)
    assert damped, "the damped resonance is still a pole"
    assert min(abs(d.omega - r.omega) for d in damped) < 0.01 * r.omega
    assert max(d.q_factor for d in damped) < 0.2 * r.q_factor


def test_single_body_has_no_gap_resonance():
    from swath_fe.hydro.shapes import half_circle

    sec = Section(half_circle())
    assert find_resonances(sec, 0.5, 4.0, n_scan=24) == []


def test_bad_band_is_rejected():
    sec = Section(circle_strut(), mirror=True)
    with pytest.raises(ValueError, match="omega_max"):
        find_resonances(sec, 2.0, 1.0)
    with pytest.raises(ValueError, match="omega_min must be finite and > 0"):
        find_resonances(sec, 0.0, 1.0)


def test_finder_does_not_depend_on_the_scan_density(twin_resonances):
    # A broad pole near a sharp one once hid it (a dedupe tolerance taken from
    # the broad pole's width); every sharp pole must be found at any density.
    sec, res = twin_resonances
    lo, hi = omega_of(2.0), omega_of(0.35)
    ref = {(r.symmetry, round(r.omega, 6)) for r in res if lo <= r.omega <= hi}
    for n in (40, 57):
        got = {(r.symmetry, round(r.omega, 6)) for r in find_resonances(sec, lo, hi, n_scan=n)}
        assert got == ref, n


@pytest.mark.slow
def test_gap_resonance_convergence():
    # How LAM_CONVERGED and Q_CONVERGED were measured: the odd mode on three
    # panellings refined by sqrt(2), the observed order from the three, and
    # the Richardson limit with that order.
    lam, q = [], []
    for n in LEVELS:
        sec = Section(circle_strut(), mirror=True, n_panels=n)
        (r,) = [x for x in find_resonances(sec, omega_of(1.8), omega_of(1.4), n_scan=12) if x.symmetry == "odd"]
        lam.append(r.wavelength / B)
        q.append(r.q_factor)
    for v, ref, tol in ((lam, LAM_CONVERGED, 2e-4 * LAM_CONVERGED), (q, Q_CONVERGED, 1e-3 * Q_CONVERGED)):
        d1, d2 = v[1] - v[0], v[2] - v[1]
        assert d1 * d2 > 0  # monotone convergence
        p = np.log(d1 / d2) / np.log(np.sqrt(2.0))
        assert 1.8 < p < 3.2, p
        limit = v[2] + d2 / (d1 / d2 - 1)
        assert abs(limit - ref) < tol, (limit, ref)
