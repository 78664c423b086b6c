"""The deep-water free-surface Green function of a long cylinder in oblique waves.

A potential Phi(x, y, z) = phi(y, z) exp(i kx x) that satisfies Laplace's
equation, the deep-water free-surface condition Phi_z = K Phi and radiates
outgoing waves has a section part phi that satisfies the modified Helmholtz
equation phi_yy + phi_zz = kx^2 phi with phi_z = K phi on z = 0, and radiates
as exp(K z +- i m0 y) with the section-plane wavenumber m0 = sqrt(K^2 - kx^2)
(0 <= kx < K).  For waves of heading beta, kx = K cos(beta) and m0 = K |sin beta|.

With the notation of :mod:`.green` (source q = (xi, eta), Y = y - xi,
zeta = z + eta, r and r1 the distances to the source and its image), the
Green function of that problem, normalised like the 2D one (it behaves as ln r
at the source), is::

    G_k = K0(kx r1) - K0(kx r)
          - 2 PV int_0^inf cos(m Y) exp(mu zeta) / (mu - K) dm
          - 2 pi i (K / m0) exp(K zeta) cos(m0 Y),       mu = sqrt(m^2 + kx^2)

(Fourier synthesis in y of the source -K0(kx r) and its image, with the
free-surface condition fixing the amplitude of each component; the residue
term makes the far field outgoing, G_k ~ -2 pi i (K/m0) exp(K zeta) exp(i m0 |Y|)).
This is the oblique-wave source of Ursell ("Slender oscillating ships at
zero forward speed", J. Fluid Mech. 14, 496-516) used by Bolton & Ursell
(1973, "The wave force on an infinitely long circular cylinder in an oblique
sea", J. Fluid Mech. 57, 241-256); at kx = 0 it is the 2D function of :mod:`.green` exactly
(K0(kx r1) - K0(kx r) -> ln(r / r1): the additive constants -ln(kx/2) - gamma of
the two K0 cancel, so no constant is left over in the limit).

Evaluation: the exact 2D function at the wavenumber m0 carries the logarithmic
singularities and the closed forms of :mod:`.green` and :mod:`.influence`;
the rest is a correction C that is smooth on the body (it is continuous, with
an |w| ln|w| term only at the image point w = zeta + i |Y| = 0 on the free
surface)::

    G_k = G_2D(m0) + C,
    C = [K0(kx r1) + ln r1] - [K0(kx r) + ln r]
        - 2 Re int_ray exp(i m |Y|) [exp(mu zeta)/(mu - K) - exp(m zeta)/(m - m0)] dm
        - 2 pi i rho exp(i m0 |Y|),      rho = (K/m0) exp(K zeta) - exp(m0 zeta).

The integral along the real m axis is moved onto the ray m = t exp(i alpha) of
the first quadrant (alpha the one of pi/8, pi/4, 3 pi/8 nearest to the
direction of steepest descent of exp(m w)): the integrand is analytic between them (the
branch points of mu are at +-i kx, the poles at +-m0), the pole at m0 passed
on the way gives the i pi residue that is folded into the last term.  On the
ray the integrand decays exponentially and does not oscillate, and the
trapezoidal rule in s = ln t converges geometrically (the nearest
singularities lie pi/8 or more off the real s axis).

May import numpy, scipy and :mod:`.green` only.
"""

from __future__ import annotations

import numpy as np
from scipy.special import k0, k1

from .green import green, green_gradient

EULER_GAMMA = 0.57721566490153286061
_H_STEP = 0.125  # trapezoid step in ln t: error ~ exp(-2 pi (pi/8) / h) ~ 3e-9
_T_DECAY = 42.0  # upper end: exp(-t |w| cos(pi/8)) below exp(-38)
_T_LOW = 1e-8  # lower end of t, in units of K (the integrand is finite at t = 0)
_CHUNK = 4000  # pairs per ray batch (memory: chunk x nodes complex)


def section_wavenumbers(K, beta_deg):
    """kx = K cos(beta) and m0 = K |sin beta| (1/m) of waves of heading beta (degrees)."""
    b = np.deg2rad(float(beta_deg))
    # Exact zeros at 90 and 0/180 degrees (cos(pi/2) is 6e-17 in floating point).
    c = 0.0 if float(beta_deg) % 180.0 == 90.0 else np.cos(b)
    s = 0.0 if float(beta_deg) % 180.0 == 0.0 else abs(np.sin(b))
    K = np.asarray(K, dtype=float)
    return K * abs(c), K * s


def _h(r, kx):
    """h(r) = -K0(kx r) - ln r and dh/dr = kx K1(kx r) - 1/r (regular at r = 0)."""
    x = kx * r
    small = x < 1e-3
    with np.errstate(divide="ignore", invalid="ignore"):
        xs = np.where(small, 1.0, x)
        rs = np.where(small, 1.0, r)
        h = np.where(small, 0.0, -k0(xs) - np.log(rs))
        dh = np.where(small, 0.0, kx * k1(xs) - 1.0 / rs)
        # Series: K0(x) = -(ln(x/2) + gamma)(1 + x^2/4) + x^2/4 + O(x^4 ln x);
        # K1(x) = 1/x + (x/2)(ln(x/2) + gamma - 1/2) + O(x^3 ln x).
        xl = np.where(small, x, 1.0)
        L = np.log(0.5 * xl) + EULER_GAMMA
        h_s = np.log(0.5 * kx) + EULER_GAMMA + 0.25 * xl**2 * (L - 1.0)
        dh_s = kx * 0.5 * xl * (L - 0.5)
    h = np.where(small, h_s, h)
    dh = np.where(small, dh_s, dh)
    return h, dh


def _ray(Ya, zeta, K, kx, m0):
    """The ray integral D and its derivatives in |Y| and zeta.

    Parameters
    ----------
    Ya : (N,) float, m   |y - xi| >= 0
    zeta : (N,) float, m   z + eta <= 0; |zeta + i Ya| > 0
    K, kx, m0 : float, 1/m

    Returns
    -------
    D, D_Y, D_zeta : (N,) float (1, 1/m, 1/m)
        D = -2 Re int_ray exp(i m Ya) [exp(mu zeta)/(mu - K) - exp(m zeta)/(m - m0)] dm.

    The ray angle of each pair is the one of (pi/8, pi/4, 3 pi/8) nearest to
    the steepest-descent direction pi - arg(zeta + i Ya), so that everything
    that depends on the node only (m, mu and the two pole factors) is
    computed once per angle and the pairs cost two complex exponentials a
    node; the pairs are sorted by |zeta + i Ya| so that each batch stops at
    the node where its slowest-decaying pair has decayed.
    """
    N = Ya.size
    D = np.empty(N)
    DY = np.empty(N)
    DZ = np.empty(N)
    w = zeta + 1j * Ya
    aw = np.abs(w)
    angles = np.array([1.0, 2.0, 3.0]) * np.pi / 8
    ia = np.argmin(np.abs((np.pi - np.angle(w))[:, None] - angles[None, :]), axis=1)
    s_lo = np.log(_T_LOW * K)
    s_top = np.log(_T_DECAY / (np.cos(np.pi / 8) * max(aw.min(), 1e-300)))
    s = np.arange(s_lo, s_top + _H_STEP, _H_STEP)
    t = np.exp(s)
    for k, alpha in enumerate(angles):
        sel = np.flatnonzero(ia == k)
        if not sel.size:
            continue
        sel = sel[np.argsort(aw[sel])[::-1]]  # largest |w| first: the shortest node ranges
        e = np.exp(1j * alpha)
        m = t * e
        mu = np.sqrt(m * m + kx * kx)
        wt = _H_STEP * t * e  # dm = t e^{i alpha} ds (trapezoid; the ends are negligible)
        inv1 = wt / (mu - K)
        inv2 = wt / (m - m0)
        V1 = np.stack([inv1, 1j * m * inv1, mu * inv1], axis=1)
        V2 = np.stack([inv2, 1j * m * inv2, m * inv2], axis=1)
        for a in range(0, sel.size, _CHUNK):
            idx = sel[a:a + _CHUNK]
            n = int(np.searchsorted(s, np.log(_T_DECAY / (np.cos(np.pi / 8) * aw[idx].min())))) + 1
            n = min(n, s.size)
            z = zeta[idx, None]
            y = Ya[idx, None]
            E1 = np.exp(mu[None, :n] * z + 1j * m[None, :n] * y)
            E2 = np.exp(m[None, :n] * (z + 1j * y))
            R = -2.0 * (E1 @ V1[:n] - E2 @ V2[:n]).real
            D[idx], DY[idx], DZ[idx] = R[:, 0], R[:, 1], R[:, 2]
    return D, DY, DZ


def correction(y, z, xi, eta, K, kx, m0=None):
    """C = G_k - G_2D(m0) and its derivatives (see the module docstring).

    Parameters
    ----------
    y, z : (N,) float, m   field points
    xi, eta : (N,) float, m   source points (eta <= 0; the pair never at the
        image point zeta = Y = 0)
    K : float, 1/m   (> 0)
    kx : float, 1/m   (0 <= kx < K)
    m0 : float, optional   sqrt(K^2 - kx^2) (computed if omitted)

    Returns
    -------
    C, C_y, C_z, C_eta : (N,) complex
        The correction and its derivatives with respect to the field point's
        y and z and the source point's eta (the derivative in xi is -C_y).
        All zero for kx = 0.
    """
    y, z, xi, eta = (np.asarray(a, dtype=float).ravel() for a in np.broadcast_arrays(y, z, xi, eta))
    N = y.size
    if kx == 0.0:
        zero = np.zeros(N, dtype=complex)
        return zero, zero.copy(), zero.copy(), zero.copy()
    if not (0.0 < kx < K):
        raise ValueError(f"correction: kx must be in [0, K) = [0, {K!r}), got {kx!r}")
    m0 = float(np.sqrt(K * K - kx * kx)) if m0 is None else float(m0)
    Y = y - xi
    Ya = np.abs(Y)
    sg = np.where(Y < 0, -1.0, 1.0)
    dz = z - eta
    zeta = z + eta
    r = np.hypot(Y, dz)
    r1 = np.hypot(Y, zeta)
    h0, dh0 = _h(r, kx)
    h1, dh1 = _h(r1, kx)
    with np.errstate(divide="ignore", invalid="ignore"):
        cr_y = np.where(r > 0, Y / r, 0.0)
        cr_z = np.where(r > 0, dz / r, 0.0)
        c1_y = np.where(r1 > 0, Y / r1, 0.0)
        c1_z = np.where(r1 > 0, zeta / r1, 0.0)
    # Rs = h(r) - h(r1) = [K0(kx r1) + ln r1] - [K0(kx r) + ln r].
    Rs = h0 - h1
    Rs_y = dh0 * cr_y - dh1 * c1_y
    Rs_z = dh0 * cr_z - dh1 * c1_z
    Rs_eta = -dh0 * cr_z - dh1 * c1_z
    D, DY, DZ = _ray(Ya, zeta, K, kx, m0)
    eK = np.exp(K * zeta)
    e0 = np.exp(m0 * zeta)
    rho = (K / m0) * eK - e0
    rho_z = (K * K / m0) * eK - m0 * e0
    ph = np.exp(1j * m0 * Ya)
    T = -2j * np.pi * rho * ph
    T_Y = T * (1j * m0)
    T_z = -2j * np.pi * rho_z * ph
    C = Rs + D + T
    C_y = Rs_y + sg * (DY + T_Y)
    C_z = Rs_z + DZ + T_z
    C_eta = Rs_eta + DZ + T_z
    return C, C_y, C_z, C_eta


def green_oblique(y, z, xi, eta, K, kx):
    """Point value of the oblique-wave Green function G_k(P; q).

    Parameters
    ----------
    y, z, xi, eta : array_like, m   (broadcast together; eta <= 0)
    K : float, 1/m   deep-water wavenumber w^2 / g
    kx : float, 1/m   axial wavenumber, 0 <= kx < K

    Returns
    -------
    G : ndarray complex (the broadcast shape), dimensionless
    """
    arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (y, z, xi, eta)))
    shape = arrs[0].shape
    m0 = float(np.sqrt(K * K - kx * kx))
    G2 = green(*arrs, m0)
    C = correction(*arrs, K, kx, m0)[0]
    return G2 + C.reshape(shape)


def green_oblique_gradient(y, z, xi, eta, K, kx):
    """(dG_k/dy, dG_k/dz) with respect to the field point, 1/m (see :func:`green_oblique`)."""
    arrs = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (y, z, xi, eta)))
    shape = arrs[0].shape
    m0 = float(np.sqrt(K * K - kx * kx))
    gy, gz = green_gradient(*arrs, m0)
    _, cy, cz, _ = correction(*arrs, K, kx, m0)
    return gy + cy.reshape(shape), gz + cz.reshape(shape)
