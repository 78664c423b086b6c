"""Short-crested seas: the cos-2s spreading and the response moments over directions (issue 22 point 5).

References: the normalisation and form of the cos-2s spreading are
Longuet-Higgins, Cartwright and Smith (1963); the integrals of the test
functions are computed independently by adaptive quadrature (scipy.integrate.quad)
or in closed form (s = 1: D = (1 + cos d) / (2 pi)).  The transfer function of
the convergence checks is an analytic slender twin in oblique waves (a
Froude-Krylov-like sinc(K L cos b / 2) of length L = 60 m), whose heading
dependence is as rapid as a ship's at these wavelengths.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from swath_fe.statistics.response import response_moments
from swath_fe.statistics.seastates import make_spectrum
from swath_fe.statistics.spreading import (DEFAULT_DIRECTIONS, CosineSpreading, directional_mean,
                                           short_crested_moments)

SPECTRUM = make_spectrum("jonswap", 4.0, tp=9.0)
W = np.linspace(0.2, 3.0, 1500)  # rad/s
L, G = 60.0, 9.81


def transfer(theta_deg, even=0.3, odd=1.0):
    """(..., n_w): an odd (sway-like, sin b) plus an even (heave-like) part of a
    slender body of length L, per m of wave amplitude."""
    b = np.radians(np.asarray(theta_deg, dtype=float))[..., None]
    K = W**2 / G
    return (odd * np.sin(b) + even) * np.sinc(K * L * np.cos(b) / (2 * np.pi)) * np.exp(-3.0 * K)


def lc_moments(theta_deg, **kw):
    """Long-crested m0, m2 at headings (..., 2), by the trapezoidal rule on the fine W grid."""
    h2 = np.abs(transfer(theta_deg, **kw)) ** 2
    S = SPECTRUM(W)
    return np.stack([np.trapezoid(h2 * S * W**n, W, axis=-1) for n in (0, 2)], axis=-1)


def reference(sp: CosineSpreading, **kw):
    """int D(d) m(theta_m + d) dd by adaptive quadrature (d in deg -> rad)."""
    return np.array([integrate.quad(lambda d: sp.density(sp.mean_heading + d) * lc_moments(sp.mean_heading + d, **kw)[k]
                                    * math.pi / 180, -180, 180, epsabs=0, epsrel=1e-12, limit=500)[0] for k in (0, 1)])


@pytest.mark.parametrize("s", [0.0, 0.5, 1.0, 2.5, 5.0, 10.0, 40.0])
def test_spreading_integrates_to_one(s):
    sp = CosineSpreading(30.0, s, 1)
    total, _ = integrate.quad(lambda d: sp.density(30.0 + np.degrees(d)), -math.pi, math.pi, epsabs=0, epsrel=1e-13)
    assert total == pytest.approx(1.0, abs=1e-12)


def test_spreading_closed_form_s1():
    d = np.linspace(-180, 180, 37)
    sp = CosineSpreading(0.0, 1.0)
    np.testing.assert_allclose(sp.density(d), (1 + np.cos(np.radians(d))) / (2 * math.pi), rtol=1e-14, atol=1e-16)


@pytest.mark.parametrize("s", [0.0, 0.7, 1.0, 2.0, 5.0, 10.0, 37.5])
def test_weights_sum_to_one_exactly(s):
    for n in (1, 2, 3, 4, 5, 8, 13, 25, 41, 100):
        th, w = CosineSpreading(123.4, s, n).directions()
        assert math.fsum(w) == 1.0 and np.all(w >= 0) and th.shape == (n,)
        assert np.all((th >= 0) & (th < 360)) and th[0] == pytest.approx(123.4, abs=1e-12)


@pytest.mark.parametrize("s", [1, 2, 5, 10])
def test_weights_integrate_polynomials_in_cos_exactly(s):
    """For integer s, sum_k w_k cos^m(d_k) equals int D(d) cos^m(d) dd to
    round-off whenever n >= s + m + 1 (D f is a trigonometric polynomial of
    degree s + m), and not when n is well below it.  The integral: 200-point
    Gauss-Legendre on [-pi, pi] (exact to round-off for this entire integrand)."""
    sp = CosineSpreading(0.0, s)
    x, gw = np.polynomial.legendre.leggauss(200)
    for m in range(5):
        exact = math.pi * gw @ (sp.density(np.degrees(math.pi * x)) * np.cos(math.pi * x) ** m)
        for n in (s + m + 1, s + m + 2, 25, 41):
            th, w = CosineSpreading(0.0, s, n).directions()
            assert abs(w @ np.cos(np.radians(th)) ** m - exact) < 2e-14, (s, m, n)
        if m >= 2:
            th, w = CosineSpreading(0.0, s, (s + m) // 2).directions()
            assert abs(w @ np.cos(np.radians(th)) ** m - exact) > 1e-6, (s, m)  # the check can fail


def test_one_direction_is_the_long_crested_sea_exactly():
    """n = 1: the short-crested moments are response_moments at the mean heading, bitwise."""
    grid = np.arange(0.0, 360.0, 15.0)
    H = transfer(grid).T  # (n_w, n_h)
    for mean in (0.0, 45.0, 90.0, 150.0):
        for s in (1.0, 10.0):
            got = short_crested_moments(W, grid, H, SPECTRUM, CosineSpreading(mean, s, 1))
            lc = response_moments(W, H[:, int(np.argmin(np.abs(grid - mean)))], SPECTRUM)
            assert np.array_equal(got, lc), (mean, s)


#: relative error of m0 and m2 (the larger) at the default 25 directions, measured
#: against the adaptive reference (see docs/guide/short_crested.md): s = 1, 2, 5, 10
MEASURED_AT_DEFAULT = {1: 2.4e-4, 2: 2.7e-4, 5: 3.0e-4, 10: 3.0e-4}


@pytest.mark.parametrize("s", [1, 2, 5, 10])
def test_many_directions_converge(s):
    """Moments over n = 5..41 directions (exact long-crested moments at each
    direction) against the adaptive reference: the error at 41 directions is
    below 1e-5 and at least 1000 times smaller than at 5, and the error at the
    default number (25) is under 5e-4 (measured in MEASURED_AT_DEFAULT)."""
    tm = 60.0
    ref = reference(CosineSpreading(tm, s))
    err = {}
    for n in range(5, 42, 2):
        th, w = CosineSpreading(tm, s, n).directions()
        err[n] = np.abs((w @ lc_moments(th)) / ref - 1).max()
    assert err[41] < 1e-5 and err[41] < 1e-3 * err[5], err
    assert err[DEFAULT_DIRECTIONS] < 5e-4 and err[DEFAULT_DIRECTIONS] == pytest.approx(MEASURED_AT_DEFAULT[s], rel=0.1)


def test_heading_interpolation_accuracy():
    """Moments known on a 15-deg grid, interpolated at the 25 directions:
    periodic cubic within 3e-4 of the exact moments at the directions, linear
    within 4e-3 (measured 1.1e-4 and 2.7e-3), at s = 1..10 about 60 deg."""
    grid = np.arange(0.0, 360.0, 15.0)
    mg = lc_moments(grid)
    for s in (1, 2, 5, 10):
        th, w = CosineSpreading(60.0, s).directions()
        exact = w @ lc_moments(th)
        cub = directional_mean(grid, mg, th, w)
        lin = directional_mean(grid, mg, th, w, interpolation="linear")
        assert np.abs(cub / exact - 1).max() < 3e-4 and np.abs(lin / exact - 1).max() < 4e-3, s


@pytest.mark.parametrize("part", [{"even": 1.0, "odd": 0.0}, {"even": 0.0, "odd": 1.0}])
def test_symmetric_hull_uses_the_mirror_headings(part):
    """A response even or odd under y -> -y has the same |H|^2 at theta and
    360 - theta: the grid 0..180 with symmetric=True gives the full grid's
    moments to round-off, for a sea from the starboard side (mean 300 deg)."""
    half, full = np.arange(0.0, 181.0, 15.0), np.arange(0.0, 360.0, 15.0)
    th, w = CosineSpreading(300.0, 2.0).directions()
    a = directional_mean(half, lc_moments(half, **part), th, w, symmetric=True)
    b = directional_mean(full, lc_moments(full, **part), th, w)
    np.testing.assert_allclose(a, b, rtol=1e-12)
    with pytest.raises(ValueError, match="gap of the heading grid"):
        directional_mean(half, lc_moments(half, **part), th, w)  # without the mirror: no data there


def test_headings_wrap():
    """Directions beyond [0, 360) wrap: a mean of 350 deg spreads over 350 +- d."""
    grid = np.arange(0.0, 360.0, 10.0)
    mg = lc_moments(grid)
    th, w = CosineSpreading(350.0, 3.0, 9).directions()
    assert np.all(th < 360) and np.any(th < 90)
    a = directional_mean(grid, mg, th, w)
    b = directional_mean(grid, mg, th - 360.0, w)
    np.testing.assert_array_equal(a, b)
    assert CosineSpreading(-10.0, 3.0).mean_heading == 350.0


def test_bad_input_is_named():
    for kw, msg in ((dict(mean_heading=float("nan"), s=1), "mean_heading"), (dict(mean_heading=0, s=-1), "s = -1"),
                    (dict(mean_heading=0, s=1, n_directions=0), "n_directions = 0"),
                    (dict(mean_heading=0, s=1, n_directions=2.5), "n_directions = 2.5")):
        with pytest.raises(ValueError, match=msg):
            CosineSpreading(**kw)
    grid = np.array([0.0, 90.0, 90.0])
    with pytest.raises(ValueError, match="more than once"):
        directional_mean(grid, np.ones((3, 2)), [0.0], [1.0])
    with pytest.raises(ValueError, match="outside"):
        directional_mean([0.0, 400.0], np.ones((2, 2)), [0.0], [1.0])
    with pytest.raises(ValueError, match="must be"):
        short_crested_moments(W, [0.0, 90.0], np.ones((W.size, 3)), SPECTRUM, CosineSpreading(0, 1))
