"""The free-surface Green function and its panel integrals.

References: the closed form is checked against direct quadrature of the
principal-value integral of theory.md section 2; the special function
u(w) = exp(w) E1(w) against scipy.special.exp1; the panel integrals against
adaptive quadrature of the point values.
"""

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.special import exp1

from swath_fe.hydro.green import ScaledU, green, green_gradient, u_and_ulog
from swath_fe.hydro.influence import WaveInfluence, rankine
from swath_fe.hydro.section import PanelSet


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


@pytest.mark.parametrize("zeta,Y", [(-0.5, 0.7), (-1.2, -2.0), (-0.1, 3.0), (-2.0, 0.0), (-0.05, 0.02)])
def test_principal_value_integral_closed_form(zeta, Y):
    K = 1.3

    def f(k):
        return np.exp(k * zeta) * np.cos(k * Y)

    a, _ = quad(f, 0, 3 * K, weight="cauchy", wvar=K, limit=400)
    b, _ = quad(lambda k: f(k) / (k - K), 3 * K, np.inf, limit=800)
    pv = a + b
    # G = ln(r/r1) - 2 PV - 2 pi i exp(K zeta) cos(K Y): recover PV from G.
    xi, eta = 0.0, -0.3
    y, z = xi + Y, zeta - eta
    G = green(y, z, xi, eta, K)
    r = np.hypot(Y, z - eta)
    r1 = np.hypot(Y, zeta)
    pv_from_G = -(G.real - np.log(r / r1)) / 2
    assert pv_from_G == pytest.approx(pv, rel=1e-9, abs=1e-10)
    assert G.imag == pytest.approx(-2 * np.pi * np.exp(K * zeta) * np.cos(K * Y), rel=1e-12)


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
    # 100, 200) on both sides.
    K, xi, eta = 0.5, 0.0, -1.0
    z = -0.5
    y = np.array([100.0, 200.0, 400.0, 800.0, -100.0, -200.0, -400.0, -800.0])
    G = green(y, z, xi, eta, K)
    far = -2j * np.pi * np.exp(K * (z + eta)) * np.exp(1j * K * np.abs(y - xi))
    c = (G - far) * (K * y) ** 2
    assert np.max(np.abs(c.imag)) < 1e-9  # the wave part is exact, phase included
    c = c.real.reshape(2, 4)
    d = np.abs(np.diff(c, axis=1))  # successive changes fall 4x per doubling of r
    assert np.all(d[:, 1:] / d[:, :-1] == pytest.approx(0.25, abs=0.01))
    assert np.all(np.abs(c[:, -1] - c[:, -2]) < 2e-4 * np.abs(c[:, -1]))  # measured 1.4e-4


def test_panel_integrals_against_quadrature():
    K = 0.8
    start = np.array([[1.0, 0.0], [1.0, -0.5], [1.3, -1.0], [0.0, 0.0], [2.0, -0.3]])
    end = np.array([[1.0, -0.5], [1.3, -1.0], [2.0, -1.1], [0.6, 0.0], [2.5, -0.2]])
    src = PanelSet(start, end, np.zeros(5, int))
    # The last field point lies on the free-surface panel 3 (a lid point):
    # only potentials are asked there, as in the solver.
    field = np.array([[1.15, -0.70], [0.5, -0.4], [1.6, -0.05], [2.2, -0.6], [1.0, -0.8], [0.3, 0.0]])
    nrm = np.array([[np.cos(a), np.sin(a)] for a in [1.2, 2.0, -0.7, 2.5, 0.1]])
    wi = WaveInfluence(field, src, field_normals=nrm, n_double=3)
    Sw, Dw, Kw = wi.evaluate(K)
    Sr, Dr, Kr = rankine(field[:5], nrm, src, self_diag=False, double_layer=True)
    nq = src.normals
    worst = 0.0
    for i in range(len(field)):
        for j in range(len(start)):
            a, b = start[j], end[j]
            L = np.hypot(*(b - a))

            def pt(s):
                return a + (b - a) * s / L

            def parts(fun):
                pts = None
                if (a[0] - field[i, 0]) * (b[0] - field[i, 0]) < 0:
                    pts = [L * (field[i, 0] - a[0]) / (b[0] - a[0])]
                kw = dict(limit=400, points=pts, epsabs=1e-13, epsrel=1e-12)
                re = quad(lambda s: fun(s).real, 0, L, **kw)[0]
                im = quad(lambda s: fun(s).imag, 0, L, **kw)[0]
                return re + 1j * im

            G = parts(lambda s: green(field[i, 0], field[i, 1], *pt(s), K))

            def dn(s):
                gy, gz = green_gradient(field[i, 0], field[i, 1], *pt(s), K)
                return nrm[i, 0] * gy + nrm[i, 1] * gz

            def dq(s):
                # Reciprocity G(P; q) = G(q; P): the source-normal derivative.
                q = pt(s)
                gy, gz = green_gradient(q[0], q[1], field[i, 0], field[i, 1], K)
                return nq[j, 0] * gy + nq[j, 1] * gz

            rank_S = Sr[i, j] if i < 5 else 0.0  # ln(r / r1) = 0 on z = 0
            worst = max(worst, abs(Sw[i, j] + rank_S - G))
            if i < 5:
                worst = max(worst, abs(Dw[i, j] + Dr[i, j] - parts(dn)))
            if j < 3:
                rank_K = Kr[i, j] if i < 5 else 0.0
                worst = max(worst, abs(Kw[i, j] + rank_K - parts(dq)))
    assert worst < 1e-9
