"""Tests of swath_fe.statistics (seastates, response): wave spectra, response statistics, analytic resonances.

Layers: closed forms and independent quadrature (scipy.integrate.quad, written
here without the library's quadrature), published constants (ITTC 1978,
DNV-RP-C205 fits for JONSWAP), invariances (scaling of H), seeded Monte-Carlo
checks of the extreme-value formulas, and error paths.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy import integrate, special

from swath_fe.statistics import (
    PM_ALPHA,
    PM_BETA,
    Bretschneider,
    HsSweep,
    Jonswap,
    PiersonMoskowitz,
    PoleTerm,
    SpectralGridWarning,
    SpectralResonance,
    response_moments,
    response_statistics,
    significant_amplitude_vs_hs,
)

G = 9.81

SPECTRA = {
    "pm": PiersonMoskowitz(2.5),
    "pm_wind": PiersonMoskowitz.from_wind_speed(15.0),
    "bretschneider_tp": Bretschneider(3.0, 9.0),
    "bretschneider_tz": Bretschneider.from_tz(4.0, 7.5),
    "ittc_t1": Bretschneider.from_t1(1.5, 5.0),
    "jonswap": Jonswap(3.0, 9.0),
    "jonswap_g1": Jonswap(2.0, 8.0, gamma=1.0),
    "jonswap_g7": Jonswap(5.0, 12.0, gamma=7.0, sigma_a=0.05, sigma_b=0.12),
}


def quad_moment(spectrum, n, lo=0.0, hi=math.inf):
    """Independent adaptive quadrature of int w^n S(w) dw."""
    wp = 2.0 * math.pi / spectrum.tp

    def f(w):
        return float(spectrum(np.array([w]))[0]) * w**n

    cuts = [lo] + [c for c in (0.7 * wp, wp, 1.3 * wp, 3.0 * wp) if lo < c < hi] + [hi]
    return sum(
        integrate.quad(f, a, b, epsabs=0.0, epsrel=1e-12, limit=500)[0] for a, b in zip(cuts[:-1], cuts[1:])
    )


# ---------------------------------------------------------------------------
# Spectra
# ---------------------------------------------------------------------------


@pytest.mark.parametrize("name", SPECTRA)
def test_hs_is_four_sqrt_m0(name):
    s = SPECTRA[name]
    assert 4.0 * math.sqrt(quad_moment(s, 0)) == pytest.approx(s.hs, rel=1e-6)
    assert 4.0 * math.sqrt(s.moment(0)) == pytest.approx(s.hs, rel=1e-12)


@pytest.mark.parametrize("name", SPECTRA)
@pytest.mark.parametrize("n", [-1, 1, 2, 3])
def test_moments_vs_quadrature(name, n):
    s = SPECTRA[name]
    assert s.moment(n) == pytest.approx(quad_moment(s, n), rel=1e-8)


def test_moment_four_diverges():
    assert math.isinf(PiersonMoskowitz(2.0).moment(4))
    assert math.isinf(Jonswap(2.0, 8.0).moment(4))


def test_pm_closed_form():
    """PM: S = alpha g^2 w^-5 exp(-beta (g/(U w))^4), Hs = 2 sqrt(alpha/beta) U^2/g (Pierson & Moskowitz 1964)."""
    u = 12.0
    pm = PiersonMoskowitz.from_wind_speed(u)
    w = np.linspace(0.2, 4.0, 50)
    expected = PM_ALPHA * G**2 / w**5 * np.exp(-PM_BETA * (G / (u * w)) ** 4)
    np.testing.assert_allclose(pm(w), expected, rtol=1e-12)
    assert pm.hs == pytest.approx(0.2093 * u**2 / G, rel=1e-3)
    assert pm.wind_speed == pytest.approx(u, rel=1e-12)
    # the classic "3.11 / Hs^2" form: S(w) w^5 / (alpha g^2) = exp(-c / (Hs^2 w^4)) with c = 3.11
    hs = 3.0
    c = -np.log(PiersonMoskowitz(hs)(w) * w**5 / (PM_ALPHA * G**2)) * hs**2 * w**4
    np.testing.assert_allclose(c, 3.11, rtol=3e-3)


def test_pm_periods_analytic():
    """m_n = (A/4) B^{(n-4)/4} Gamma(1-n/4): Tz = 2 pi (pi B)^{-1/4}, Tp = 2 pi (0.8 B)^{-1/4}."""
    hs = 4.0
    pm = PiersonMoskowitz(hs)
    b = 4.0 * PM_ALPHA * G**2 / hs**2
    assert pm.tz == pytest.approx(2.0 * math.pi / (math.pi * b) ** 0.25, rel=1e-12)
    assert pm.tp == pytest.approx(2.0 * math.pi / (0.8 * b) ** 0.25, rel=1e-12)
    assert pm.tz == pytest.approx(2 * math.pi * math.sqrt(quad_moment(pm, 0) / quad_moment(pm, 2)), rel=1e-8)
    assert pm.t1 == pytest.approx(2 * math.pi * quad_moment(pm, 0) / quad_moment(pm, 1), rel=1e-8)
    assert pm.tz / pm.tp == pytest.approx(0.7104, abs=1e-4)
    assert pm.t1 / pm.tp == pytest.approx(0.7718, abs=1e-4)
    # omega_p = 0.40 sqrt(g / Hs) is the textbook PM peak
    assert pm.peak_frequency == pytest.approx(0.40 * math.sqrt(G / hs), rel=5e-3)


def test_pm_is_bretschneider_with_its_own_tp():
    pm = PiersonMoskowitz(3.5)
    w = np.geomspace(0.1, 10.0, 200)
    np.testing.assert_allclose(pm(w), Bretschneider(3.5, pm.tp)(w), rtol=1e-12)


def test_ittc_constants():
    """ITTC (1978): S = 173 Hs^2 T1^-4 w^-5 exp(-691 T1^-4 w^-4); Tz form 4 pi^3, 16 pi^3."""
    hs, t1, tz = 2.0, 6.0, 5.5
    w = np.linspace(0.3, 4.0, 80)
    s1 = Bretschneider.from_t1(hs, t1)
    # the rounded ITTC constants agree within their rounding wherever the spectrum matters
    ittc = 173.0 * hs**2 / t1**4 / w**5 * np.exp(-691.0 / (t1**4 * w**4))
    keep = s1(w) > 1e-2 * s1(w).max()
    np.testing.assert_allclose(s1(w)[keep], ittc[keep], rtol=3e-3)
    a, b = 172.79, 691.17  # b = (2 pi / Gamma(3/4))^4, a = b / 4
    assert (2 * math.pi / special.gamma(0.75)) ** 4 == pytest.approx(b, abs=0.005)
    one_decimal = a * hs**2 / t1**4 / w**5 * np.exp(-b / (t1**4 * w**4))
    np.testing.assert_allclose(s1(w)[keep], one_decimal[keep], rtol=3e-4)
    assert s1.t1 == pytest.approx(t1, rel=1e-12)
    sz = Bretschneider.from_tz(hs, tz)
    np.testing.assert_allclose(
        sz(w), 4 * math.pi**3 * hs**2 / tz**4 / w**5 * np.exp(-16 * math.pi**3 / (tz**4 * w**4)), rtol=1e-12
    )
    assert sz.tz == pytest.approx(tz, rel=1e-12)
    assert 2 * math.pi * math.sqrt(quad_moment(sz, 0) / quad_moment(sz, 2)) == pytest.approx(tz, rel=1e-8)


@pytest.mark.parametrize("hs,tp", [(1.0, 5.0), (3.0, 9.0), (8.0, 14.0)])
def test_jonswap_gamma_one_is_bretschneider(hs, tp):
    w = np.geomspace(0.05, 20.0, 300)
    np.testing.assert_allclose(Jonswap(hs, tp, gamma=1.0)(w), Bretschneider(hs, tp)(w), rtol=1e-10, atol=1e-290)


@pytest.mark.parametrize("gamma", [1.0, 2.0, 3.3, 5.0])
def test_jonswap_periods_vs_published_fits(gamma):
    """DNV-RP-C205 (2010) sec. 3.5.5 fits: Tz/Tp, T1/Tp and the normalization 1 - 0.287 ln(gamma)."""
    s = Jonswap(2.0, 10.0, gamma=gamma)
    tz_fit = 0.6673 + 0.05037 * gamma - 0.006230 * gamma**2 + 0.0003341 * gamma**3
    t1_fit = 0.7303 + 0.04936 * gamma - 0.006556 * gamma**2 + 0.0003610 * gamma**3
    assert s.tz / s.tp == pytest.approx(tz_fit, rel=3e-3)
    assert s.t1 / s.tp == pytest.approx(t1_fit, rel=3e-3)
    # Normalization factor relative to the Bretschneider amplitude, measured away from the peak.
    w = 3.0 * s.peak_frequency
    c = float(s(np.array([w]))[0] / Bretschneider(2.0, 10.0)(np.array([w]))[0])
    assert c == pytest.approx(1.0 - 0.287 * math.log(gamma), rel=1.5e-2)


@pytest.mark.parametrize("name", SPECTRA)
def test_peak_period_is_tp(name):
    s = SPECTRA[name]
    w = np.linspace(0.3 * s.peak_frequency, 3.0 * s.peak_frequency, 200_001)
    w_peak = w[np.argmax(s(w))]
    assert 2.0 * math.pi / w_peak == pytest.approx(s.tp, rel=2e-5)


def test_spectrum_nonpositive_frequency_is_zero():
    for s in SPECTRA.values():
        out = s(np.array([-1.0, 0.0, 1e-3]))
        np.testing.assert_array_equal(out, 0.0)


def test_partial_moment_closed_form_vs_quad():
    s = Bretschneider(3.0, 8.0)
    for n in (0, 2, 4):
        assert s.partial_moment(n, 0.4, 3.0) == pytest.approx(quad_moment(s, n, 0.4, 3.0), rel=1e-9)
    j = Jonswap(3.0, 8.0)
    assert j.partial_moment(0, 0.5, 2.0) == pytest.approx(quad_moment(j, 0, 0.5, 2.0), rel=1e-9)
    assert s.energy_fraction_outside(0.0, math.inf) == pytest.approx(0.0, abs=1e-14)


# ---------------------------------------------------------------------------
# Parameter validation
# ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "factory,match",
    [
        (lambda: PiersonMoskowitz(-1.0), r"PiersonMoskowitz: hs must be positive.*hs=-1\.0"),
        (lambda: PiersonMoskowitz(float("nan")), r"hs=nan"),
        (lambda: PiersonMoskowitz.from_wind_speed(0.0), r"u19_5=0\.0"),
        (lambda: Bretschneider(2.0, 0.0), r"Bretschneider: tp must be positive.*tp=0\.0"),
        (lambda: Bretschneider(2.0, math.inf), r"tp=inf"),
        (lambda: Bretschneider.from_tz(2.0, -3.0), r"tz=-3\.0"),
        (lambda: Bretschneider.from_t1(2.0, "x"), r"t1 must be a positive finite number, got 'x'"),
        (lambda: Jonswap(2.0, 8.0, gamma=0.5), r"Jonswap: gamma must be >= 1, got gamma=0\.5"),
        (lambda: Jonswap(2.0, 8.0, sigma_b=-0.1), r"sigma_b=-0\.1"),
        (lambda: Jonswap(0.0, 8.0), r"Jonswap: hs must be positive.*hs=0\.0"),
        (lambda: SpectralResonance(1.0, -5.0), r"Resonance: q_factor.*q_factor=-5\.0"),
        (lambda: PoleTerm(1.0 + 0.01j, 1.0), r"Im < 0"),
    ],
)
def test_bad_parameters_raise(factory, match):
    with pytest.raises(ValueError, match=match):
        factory()


def test_bad_grids_raise():
    s = Bretschneider(2.0, 8.0)
    w = np.linspace(0.2, 4.0, 20)
    with pytest.raises(ValueError, match=r"H has shape \(19,\) but omega has shape \(20,\)"):
        response_statistics(w, np.ones(19), s)
    with pytest.raises(ValueError, match="strictly increasing"):
        response_statistics(w[::-1], np.ones(20), s)
    bad = np.ones(20)
    bad[3] = np.nan
    with pytest.raises(ValueError, match=r"H\[3\]=nan"):
        response_statistics(w, bad, s)
    with pytest.raises(ValueError, match=r"duration=5\.0 s must exceed Tz"):
        response_statistics(w, np.ones(20), s, duration=5.0)
    with pytest.raises(TypeError, match="PoleTerm"):
        response_statistics(w, np.ones(20), s, resonances=[SpectralResonance(1.0, 100.0)])


# ---------------------------------------------------------------------------
# Response statistics
# ---------------------------------------------------------------------------

WIDE = np.geomspace(0.02, 60.0, 400)


@pytest.mark.parametrize("name", SPECTRA)
def test_unit_transfer_function_gives_wave_statistics(name):
    s = SPECTRA[name]
    st = response_statistics(WIDE, np.ones_like(WIDE), s)
    assert st.significant_amplitude == pytest.approx(s.hs / 2.0, rel=1e-5)
    assert st.significant_double_amplitude == pytest.approx(s.hs, rel=1e-5)
    assert st.m0 == pytest.approx(s.partial_moment(0, WIDE[0], WIDE[-1]), rel=1e-9)
    a, b = WIDE[0], WIDE[-1]
    assert st.tz == pytest.approx(2 * math.pi * math.sqrt(s.partial_moment(0, a, b) / s.partial_moment(2, a, b)),
                                  rel=1e-8)
    assert st.tz == pytest.approx(s.tz, rel=2e-4)  # m2 truncated at 60 rad/s
    assert st.t1 == pytest.approx(s.t1, rel=1e-4)
    assert st.m4 == pytest.approx(s.partial_moment(4, WIDE[0], WIDE[-1]), rel=1e-8)
    assert 0.0 < st.bandwidth < 1.0
    assert st.resonant_fraction == 0.0


def test_coarse_nonuniform_grid_smooth_peak():
    """A Q = 10 oscillator sampled on 60 nonuniform points vs adaptive quadrature of the exact product."""
    s = Jonswap(3.0, 8.0)
    wn, q = 1.1, 10.0

    def h(w):
        return 1.0 / (1.0 - (w / wn) ** 2 - 1j * w / (wn * q))

    w = np.sort(np.concatenate([np.linspace(0.2, 3.0, 40), np.random.default_rng(7).uniform(0.5, 1.8, 20)]))
    exact = [
        integrate.quad(lambda x, n=n: abs(h(x)) ** 2 * float(s(np.array([x]))[0]) * x**n, w[0], w[-1],
                       points=[wn, s.peak_frequency], epsabs=0.0, epsrel=1e-11, limit=500)[0]
        for n in (0, 2)
    ]
    m = response_moments(w, h(w), s, orders=(0, 2))
    np.testing.assert_allclose(m, exact, rtol=1e-3)
    # the shape-preserving and linear interpolants are less accurate on this coarse grid
    for kind, tol in (("pchip", 1e-2), ("linear", 5e-2)):
        np.testing.assert_allclose(response_moments(w, h(w), s, orders=(0, 2), interpolation=kind), exact, rtol=tol)
    # and all converge on a finer grid
    wf = np.linspace(0.2, 3.0, 600)
    for kind in ("cubic", "pchip", "linear"):
        np.testing.assert_allclose(response_moments(wf, h(wf), s, orders=(0, 2), interpolation=kind), exact,
                                   rtol=2e-4)


@pytest.mark.parametrize("c", [3.0, -0.5, 2.0 - 1.5j])
def test_scaling_of_transfer_function(c):
    s = PiersonMoskowitz(3.0)
    w = np.linspace(0.2, 5.0, 120)
    h = np.exp(1j * w) / (1.0 + w**2)
    a = response_statistics(w, h, s)
    b = response_statistics(w, c * h, s)
    assert b.significant_amplitude == pytest.approx(abs(c) * a.significant_amplitude, rel=1e-12)
    assert b.tz == pytest.approx(a.tz, rel=1e-12)
    assert b.bandwidth == pytest.approx(a.bandwidth, rel=1e-10)


def test_magnitude_and_complex_agree():
    s = Bretschneider(2.0, 7.0)
    w = np.linspace(0.3, 4.0, 90)
    h = (1.0 + 0.3j * w) / (1.0 - w**2 + 0.2j * w)
    assert response_statistics(w, h, s).m0 == pytest.approx(response_statistics(w, np.abs(h), s).m0, rel=1e-12)


def test_grid_warning():
    s = Bretschneider(3.0, 10.0)  # w_p = 0.63 rad/s
    narrow = np.linspace(0.55, 1.2, 50)
    with pytest.warns(SpectralGridWarning, match="outside the frequency grid"):
        response_statistics(narrow, np.ones(50), s)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        response_statistics(np.linspace(0.2, 6.0, 50), np.ones(50), s)


def test_significant_amplitude_vs_hs():
    hs = np.array([1.0, 2.0, 4.0, 6.0])
    sweep = significant_amplitude_vs_hs(WIDE, np.ones_like(WIDE), PiersonMoskowitz, hs, duration=10800.0)
    assert isinstance(sweep, HsSweep)
    np.testing.assert_allclose(sweep.significant_amplitude, hs / 2.0, rtol=1e-4)
    np.testing.assert_allclose(sweep.tz, [PiersonMoskowitz(v).tz for v in hs], rtol=5e-4)
    assert sweep.mpm.shape == (4,) and np.all(np.diff(sweep.mpm) > 0)
    # fixed spectral shape: the response is linear in Hs; with PM it is not (Tp ~ sqrt(Hs))
    w = np.linspace(0.2, 4.0, 100)
    h = 1.0 / (1.0 - (w / 1.0) ** 2 - 0.2j * w)
    fixed = significant_amplitude_vs_hs(w, h, lambda v: Jonswap(v, 8.0), hs)
    np.testing.assert_allclose(fixed.significant_amplitude / hs, fixed.significant_amplitude[0] / hs[0], rtol=1e-12)
    pm = significant_amplitude_vs_hs(w, h, PiersonMoskowitz, hs, energy_tolerance=1.0)
    assert np.ptp(pm.significant_amplitude / hs) > 0.1 * pm.significant_amplitude[0]


# ---------------------------------------------------------------------------
# Extreme values
# ---------------------------------------------------------------------------


def grid_moment(spectrum, n, lo, hi):
    """Independent quadrature of int_lo^hi w^n S(w) dw (scipy.integrate.quad)."""
    return integrate.quad(lambda w: float(spectrum(np.array([w]))[0]) * w**n, lo, hi,
                          epsabs=0.0, epsrel=1e-11, limit=500)[0]


def test_mpm_and_ochi_from_independent_moments():
    """Longuet-Higgins (1952) MPM sqrt(2 m0 ln N), N = T / Tz, and Ochi's (1973)
    bandwidth-corrected form sqrt(2 m0 ln(2 sqrt(1 - e^2) / (1 + sqrt(1 - e^2)) N)),
    e^2 = 1 - m2^2 / (m0 m4), with the moments from an independent quadrature
    over the grid (a unit transfer function: the wave elevation itself)."""
    s = Jonswap(3.0, 9.0)
    lo, hi, T = 0.2, 5.0, 3 * 3600.0
    w = np.linspace(lo, hi, 2001)
    st = response_statistics(w, np.ones_like(w), s, duration=T)
    m0, m2, m4 = (grid_moment(s, n, lo, hi) for n in (0, 2, 4))
    tz = 2 * math.pi * math.sqrt(m0 / m2)
    assert st.m0 == pytest.approx(m0, rel=1e-5) and st.tz == pytest.approx(tz, rel=1e-5)
    n = T / tz
    assert st.n_cycles == pytest.approx(n, rel=1e-5)
    assert st.mpm == pytest.approx(math.sqrt(2.0 * m0 * math.log(n)), rel=1e-5)
    q = math.sqrt(m2**2 / (m0 * m4))
    assert st.bandwidth == pytest.approx(math.sqrt(1 - q * q), rel=1e-4)
    assert st.mpm_ochi == pytest.approx(math.sqrt(2.0 * m0 * math.log(2 * q / (1 + q) * n)), rel=1e-5)
    assert st.mpm_ochi < st.mpm


def test_mpm_vs_monte_carlo_rayleigh():
    """The library's MPM is the mode of the largest of N Rayleigh amplitudes
    (sigma^2 = m0, N = T / Tz cycles), and P(max < MPM) = (1 - 1/N)^N ~ 1/e:
    checked against a seeded Monte-Carlo sample of such maxima."""
    s = PiersonMoskowitz(2.0)
    w = np.linspace(0.25, 6.0, 400)
    st = response_statistics(w, np.ones_like(w), s, duration=st_duration(s, 1000))
    n = int(round(st.n_cycles))
    assert n == 1000
    rng = np.random.default_rng(20240611)
    trials = 20_000
    maxima = np.sqrt(-2.0 * st.m0 * np.log(rng.random((trials, n)))).max(axis=1)
    assert np.mean(maxima < st.mpm) == pytest.approx((1 - 1 / n) ** n, abs=0.012)  # 3 sigma of a 20 000 sample
    hist, edges = np.histogram(maxima, bins=60)
    mode_mc = 0.5 * (edges[np.argmax(hist)] + edges[np.argmax(hist) + 1])
    assert mode_mc == pytest.approx(st.mpm, rel=0.05)  # bin width ~3 %


def st_duration(spectrum, cycles):
    """Duration (s) holding ``cycles`` zero up-crossing periods of the grid-truncated spectrum."""
    m0, m2 = grid_moment(spectrum, 0, 0.25, 6.0), grid_moment(spectrum, 2, 0.25, 6.0)
    return cycles * 2 * math.pi * math.sqrt(m0 / m2)


def test_mpm_vs_time_domain_simulation():
    """Seeded random-phase simulation of the JONSWAP elevation: the MPM over T is exceeded in
    about 1 - 1/e of the records (Rice's up-crossing rate of a high level, Poisson arrivals)."""
    rng = np.random.default_rng(12345)
    s = Jonswap(3.0, 9.0)
    lo, hi = 0.25, 4.0
    grid = np.linspace(lo, hi, 100)
    duration, dt = 3600.0, 0.25
    st = response_statistics(grid, np.ones_like(grid), s, duration=duration)
    n_t = int(duration / dt)
    dw = 2 * math.pi / (n_t * dt)
    k = np.arange(n_t // 2 + 1)
    wk = k * dw
    band = (wk >= lo) & (wk <= hi)
    amp = np.where(band, np.sqrt(2.0 * s(wk) * dw), 0.0)
    exceed = []
    for _ in range(6):
        phases = rng.uniform(0.0, 2 * math.pi, (100, k.size))
        coef = 0.5 * n_t * amp * np.exp(1j * phases)
        eta = np.fft.irfft(coef, n=n_t, axis=1)
        exceed.append(eta.max(axis=1) > st.mpm)
    frac = np.mean(np.concatenate(exceed))
    # variance of the synthetic record equals the grid-truncated m0
    assert np.sum(amp**2) / 2 == pytest.approx(st.m0, rel=2e-3)
    assert frac == pytest.approx(1.0 - 1.0 / math.e, abs=0.08)


# ---------------------------------------------------------------------------
# Near-trapped resonances (issue 4 part 7)
# ---------------------------------------------------------------------------

SPEC_RES = Bretschneider(3.0, 7.0)
A_GRID, B_GRID = 0.2, 4.0


def h_background(w):
    return 1.0 / (1.0 - (w / 1.6) ** 2 - 0.5j * w / 1.6)


def brute_force_moment(h, poles, n, a=A_GRID, b=B_GRID, spectrum=SPEC_RES):
    """Adaptive quadrature, with w = w_r + Gamma tan(theta) in a window around each pole."""

    def f(w):
        return abs(h(w)) ** 2 * float(spectrum(np.array([w]))[0]) * w**n

    pieces, cuts = 0.0, [a]
    for p in sorted(poles, key=lambda p: p.omega_r):
        g, wr = p.half_width, p.omega_r
        half = min(1e3 * g, 0.5 * (wr - cuts[-1]), 0.5 * (b - wr))
        th = math.atan(half / g)
        pieces += integrate.quad(lambda t: f(wr + g * math.tan(t)) * g / math.cos(t) ** 2, -th, th,
                                 epsabs=0.0, epsrel=1e-10, limit=1000)[0]
        pieces += integrate.quad(f, cuts[-1], wr - half, epsabs=0.0, epsrel=1e-10, limit=1000)[0]
        cuts.append(wr + half)
    return pieces + integrate.quad(f, cuts[-1], b, epsabs=0.0, epsrel=1e-10, limit=1000)[0]


def make_pole(wr, q, scale=0.4, phase=1.0 + 0.7j):
    # |R| ~ sqrt(Gamma) keeps the pole's share of m0 O(1) whatever Q
    gamma = wr / (2 * q)
    return PoleTerm.from_resonance(SpectralResonance(wr, q), residue=scale * math.sqrt(gamma) * phase)


@pytest.mark.parametrize("q", [1e3, 1e6])
def test_resonance_coarse_grid_matches_brute_force(q):
    pole = make_pole(0.95, q)

    def h(w):
        return h_background(w) + pole(w)

    w = np.linspace(A_GRID, B_GRID, 100)  # spacing 0.038 rad/s >> Gamma
    assert np.min(np.abs(w - pole.omega_r)) > 10 * pole.half_width
    for n in (0, 2):
        exact = brute_force_moment(h, [pole], n)
        m = response_moments(w, h(w), SPEC_RES, orders=(n,), resonances=[pole])[0]
        assert m == pytest.approx(exact, rel=1e-4)
        # the naive quadrature of the same samples misses the peak badly
        naive = response_moments(w, h(w), SPEC_RES, orders=(n,))[0]
        assert abs(naive / exact - 1.0) > 0.1
    st = response_statistics(w, h(w), SPEC_RES, resonances=[pole])
    assert 0.2 < st.resonant_fraction < 0.5
    # leading-order closed form of the pole's own share: pi |R|^2 S(w_r) / Gamma
    lead = math.pi * abs(pole.residue) ** 2 * float(SPEC_RES(np.array([pole.omega_r]))[0]) / pole.half_width
    only_pole = response_moments(w, np.zeros_like(w), SPEC_RES, orders=(0,), resonances=[pole],
                                 subtract_poles=False)[0]
    assert only_pole == pytest.approx(lead, rel=2e-3)


def test_resonance_grid_point_on_peak_and_background_input():
    pole = make_pole(1.1, 1e5, phase=-0.3 + 1.0j)

    def h(w):
        return h_background(w) + pole(w)

    w = np.sort(np.concatenate([np.linspace(A_GRID, B_GRID, 80), [pole.omega_r]]))
    exact = brute_force_moment(h, [pole], 0)
    total = response_moments(w, h(w), SPEC_RES, orders=(0,), resonances=[pole])[0]
    assert total == pytest.approx(exact, rel=1e-4)
    bg = response_moments(w, h_background(w), SPEC_RES, orders=(0,), resonances=[pole], subtract_poles=False)[0]
    assert bg == pytest.approx(total, rel=1e-10)


def test_two_resonances_and_peak_parametrization():
    p1 = make_pole(0.8, 2e3)
    res2 = SpectralResonance(1.3, 5e4)
    peak2 = 30.0 * (0.2 - 1.0j)
    p2 = PoleTerm.from_resonance(res2, peak=peak2)
    assert p2(np.array([res2.omega]))[0] == pytest.approx(peak2, rel=1e-12)
    assert p2.q_factor == pytest.approx(5e4)

    def h(w):
        return h_background(w) + p1(w) + p2(w)

    w = np.geomspace(A_GRID, B_GRID, 70)
    for n in (0, 2):
        exact = brute_force_moment(h, [p1, p2], n)
        m = response_moments(w, h(w), SPEC_RES, orders=(n,), resonances=[p1, p2])[0]
        assert m == pytest.approx(exact, rel=1e-4)


def test_resonance_just_outside_grid():
    """A pole just beyond the last grid point contributes its in-range tail only (arctan, not pi)."""
    pole = make_pole(2.0, 1e3)
    gamma = pole.half_width
    b = pole.omega_r - 0.5 * gamma

    def h(w):
        return h_background(w) + pole(w)

    w = np.linspace(A_GRID, b, 60)

    def f(x):
        return abs(h(x)) ** 2 * float(SPEC_RES(np.array([x]))[0])

    exact = integrate.quad(f, A_GRID, b - 200 * gamma, epsabs=0, epsrel=1e-11, limit=500)[0] + integrate.quad(
        f, b - 200 * gamma, b, epsabs=0, epsrel=1e-11, limit=500)[0]
    m = response_moments(w, h(w), SPEC_RES, orders=(0,), resonances=[pole], energy_tolerance=1.0)[0]
    assert m == pytest.approx(exact, rel=1e-4)


def test_duck_typed_resonance_object():
    class Found:  # what a resonance finder might return
        omega = 0.9
        q_factor = 800.0

    p = PoleTerm.from_resonance(Found(), residue=0.01)
    assert p.omega_p == pytest.approx(complex(0.9, -0.9 / 1600.0))
    with pytest.raises(ValueError, match="exactly one of residue= or peak="):
        PoleTerm.from_resonance(Found())
