"""The free-surface Green function and its panel integrals.

References: the closed form is checked against direct quadrature of the
principal-value integral of theory.md section 2; the special function
u(w) = exp(w) E1(w) against scipy.special.exp1; the panel integrals against
adaptive quadrature of the point values.
"""

import numpy as np
import pytest
from scipy.special import exp1

from swath_fe.hydro.green import ScaledU, green, green_gradient, u_and_ulog

import figures_measured as fm


def test_u_matches_scipy_over_the_second_quadrant():
    rng = np.random.default_rng(1)
    r = 10 ** rng.uniform(-4, 2.5, 20000)
    th = rng.uniform(np.pi / 2, np.pi, r.size)
    w = np.concatenate([r * np.exp(1j * th), -r[:500] + 0j, 1j * r[:500]])
    ref = np.exp(w) * exp1(w.real + 1j * np.maximum(w.imag, 1e-300))
    u, v = u_and_ulog(w)
    assert np.max(np.abs(u - ref) / np.abs(ref)) < 1e-11
    assert np.allclose(v, ref + np.log(w.real + 1j * np.maximum(w.imag, 0.0)), rtol=1e-10, atol=1e-12)
    # The regular part at the origin is -gamma.
    assert u_and_ulog(np.array([0j]))[1][0] == pytest.approx(-0.5772156649015329)


def test_scaled_u_matches_the_pointwise_function():
    # ScaledU (the influence coefficients' batched u(K Z), with ln Z and the
    # lattice angles precomputed) against scipy, over all three regions of
    # the scheme, and its regular part at Z = 0.
    rng = np.random.default_rng(2)
    r = 10 ** rng.uniform(-3, 1.0, 4000)  # |K Z| up to 600 (scipy overflows beyond)
    th = rng.uniform(np.pi / 2, np.pi, r.size)
    Z = np.concatenate([r * np.exp(1j * th), -r[:100] + 0j, 1j * r[:100], [0j]])
    K = np.array([0.03, 0.7, 5.0, 60.0])
    U = ScaledU(Z)(K)
    w = K[:, None] * Z[None, :-1]
    ref = np.exp(w) * exp1(w.real + 1j * np.maximum(w.imag, 1e-300))
    assert np.max(np.abs(U[:, :-1] - ref) / np.abs(ref)) < 1e-11
    assert np.allclose(U[:, -1], -0.5772156649015329 - np.log(K), rtol=1e-14)


@pytest.mark.parametrize("zeta,Y", fm.GREEN_PV_CASES)
def test_principal_value_integral_closed_form(zeta, Y):
    # G = ln(r/r1) - 2 PV - 2 pi i exp(K zeta) cos(K Y): PV recovered from G against quadrature
    # (tests/figures_measured.py, which the validation page reports: measured 1e-10 at worst).
    r = fm.green_principal_value(zeta, Y)
    assert r["pv_from_green"] == pytest.approx(r["pv"], rel=1e-9, abs=1e-10)
    assert r["imag_error"] < 1e-12


def test_free_surface_condition():
    K, xi, eta = 0.7, 0.4, -0.8
    y = np.linspace(-5, 5, 11)
    h = 1e-3
    z0 = np.zeros_like(y)
    # G_z - K G = 0 on z = 0 (one-sided difference from below, 4th order:
    # truncation ~h^4 |G_zzzzz| ~ 1e-12 at h = 1e-3, round-off ~1e-16/h).
    # Measured residual: 3.1e-12 (|G| ~ 3.6).
    gz = (25 * green(y, z0, xi, eta, K) - 48 * green(y, z0 - h, xi, eta, K) + 36 * green(y, z0 - 2 * h, xi, eta, K)
          - 16 * green(y, z0 - 3 * h, xi, eta, K) + 3 * green(y, z0 - 4 * h, xi, eta, K)) / (12 * h)
    res = gz - K * green(y, z0, xi, eta, K)
    assert np.max(np.abs(res)) < 1e-11
    # The analytic gradient on z = 0 satisfies it to round-off (measured 4.5e-16).
    gy, gz_an = green_gradient(y, z0, xi, eta, K)
    assert np.max(np.abs(gz_an - K * green(y, z0, xi, eta, K))) < 1e-14


def test_radiation_condition_outgoing():
    # Far away G is the outgoing wave -2 pi i e^{K(z+eta)} e^{iK|y - xi|} plus
    # a local (non-wave) part that decays like (K r)^-2.  An error in the
    # wave's amplitude or phase would leave an O(1) remainder; check that the
    # remainder times (K r)^2 tends to a constant (measured -0.75 here, with
    # an O((K r)^-2) correction: -0.74777, -0.74944, -0.74986 at K|y| = 50,
    # 100, 200) on both sides (tests/figures_measured.py).
    r = fm.green_radiation()
    assert r["imag"] < 1e-9  # the wave part is exact, phase included
    assert r["decay_ratio_error"] < 0.01  # successive changes fall 4x per doubling of r
    assert r["last_change"] < 2e-4  # measured 1.4e-4
    assert r["c_far"] == pytest.approx(-0.75, abs=1e-3)


def test_panel_integrals_against_quadrature():
    # Panel integrals of G, dG/dn_P and dG/dn_q (wave + Rankine parts) against
    # adaptive quadrature of the point values, 5 panels x 6 field points, one on
    # a free-surface panel (tests/figures_measured.py; measured 6e-15).
    assert fm.green_panel_integrals() < 1e-9
