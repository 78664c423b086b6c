#!/usr/bin/env python
"""Ursell multipole reference for a half-immersed circular cylinder.

This script is an independent (panel-free) reference computation of the
frequency-domain heave and sway added mass and damping of a half-immersed
circular cylinder of radius ``a`` (axis in the calm free surface) in deep
water, by Ursell's multipole expansion (F. Ursell 1949, "On the heaving
motion of a circular cylinder on the surface of a fluid", Q. J. Mech. Appl.
Math. 2, 218-231; sway/roll: Ursell 1949, "On the rolling motion of
cylinders in the surface of a fluid", Q. J. Mech. Appl. Math. 2, 335-353).

Running ``python tests/reference/ursell_circle.py`` regenerates
``ursell_circle_heave.json`` and ``ursell_circle_sway.json`` next to this
file (deterministically: no random numbers, fixed grids) and prints the
verification of the wave-source potential, the truncation-convergence
table and the cross-checks (energy relation, high-frequency limit, low-
frequency limit, Galerkin vs. least squares).

Coordinates and conventions
---------------------------
* ``y`` horizontal, ``z`` vertically upwards, calm free surface ``z = 0``,
  fluid in ``z < 0``.  Polar coordinates ``y = r sin(theta)``,
  ``z = -r cos(theta)``; ``theta`` is measured from the downward vertical,
  the wetted half circle is ``r = a, -pi/2 <= theta <= pi/2``.
* Time factor ``exp(-i w t)``: every physical quantity is
  ``Q(t) = Re[q exp(-i w t)]``.  Wavenumber ``K = w**2 / g`` (deep water),
  free-surface condition ``phi_z = K phi`` on ``z = 0``.
* Motion ``xi(t) = Re[xi exp(-i w t)]`` (heave: mode 3, along +z; sway:
  mode 2, along +y).  The velocity potential is written
  ``phi = (-i w xi) * a * varphi`` with ``varphi`` the non-dimensional
  potential per unit body velocity, so that on the body
  ``d varphi / d r = n_j`` (``n`` the normal pointing out of the body into
  the fluid: ``n_y = sin(theta)``, ``n_z = -cos(theta)``).
* Radiation force ``F_j = -i w rho \\int phi n_j ds`` (pressure
  ``p = i w rho phi``), and added mass ``A`` / damping ``B`` are defined by
  ``F = (w**2 A + i w B) xi`` (i.e. ``F = -A xi'' - B xi'``), hence
  ``A + i B / w = -rho a**2 \\int varphi n_j dtheta``.
* Non-dimensional coefficients (both modes, same normalisation)::

      Ca = A / (rho pi a**2 / 2),     Cb = B / (rho w pi a**2 / 2),
      Ca + i Cb = -(2/pi) \\int_{-pi/2}^{pi/2} varphi n_j dtheta.

Method
------
With ``a = 1`` (all lengths scaled by ``a``; ``K`` then means ``Ka``):

* Heave (potential even in ``y``): a wave source at the origin plus the
  wave-free multipoles ``P_m`` (m = 1..M)::

      varphi = a_0 G(r, theta) + sum_m a_m P_m,
      P_m = cos(2m theta)/r**(2m) + K/(2m-1) cos((2m-1) theta)/r**(2m-1).

* Sway (potential odd in ``y``): a wave dipole ``D = dG/dy`` plus the odd
  wave-free multipoles::

      Q_m = sin((2m+1) theta)/r**(2m+1) + K/(2m) sin(2m theta)/r**(2m).

  Both families satisfy the free-surface condition exactly: with the
  analytic variable ``w = -z + i y = r exp(i theta)`` one has
  ``d/dz Re w**-n = n Re w**-(n+1)`` (likewise for ``Im``), and on
  ``theta = +-pi/2`` the two terms of each multipole give ``phi_z = K phi``
  identically (see :func:`check_free_surface`).
* The free-surface wave source (unit strength ``G ~ -ln r`` near the
  origin, outgoing)::

      G = PV \\int_0^inf exp(k z) cos(k y) / (k - K) dk
          + i pi exp(K z) cos(K y)
        ~ i pi exp(K z + i K |y|)          (|y| -> inf).

  Its real part is evaluated in closed form: with ``zeta = z + i y`` the
  principal-value integral is ``Re H(zeta)``, ``H = -exp(K zeta)
  Ei(-K zeta)``, where ``-K zeta = K r exp(-i theta)`` stays in the right
  half-plane so the principal branch of ``Ei`` applies.  ``Ei`` is summed
  from its convergent power series ``gamma + ln(K r) - i theta +
  sum w**n/(n n!)`` (used for ``|K r| <= 8``) or from
  ``Ei(w) = -E1(-w) - i pi`` (``Im w < 0``) with ``scipy.special.exp1``.
  Derivatives use ``H' = K H - 1/zeta``, ``H'' = K H' + 1/zeta**2``.
  Both forms are verified against direct quadrature of the PV integral
  with ``scipy.integrate.quad(weight='cauchy')`` plus a QAWF Fourier tail
  (:func:`verify_source`).
* The body condition ``d varphi/dr = n_j`` on ``r = 1`` is imposed in the
  least-squares sense on ``0 < theta < pi/2`` (symmetry), with Gauss-
  Legendre nodes and square-root weights, i.e. a discrete approximation of
  the continuous L2 minimisation (the quadrature is far finer than the
  expansion).  A Galerkin variant (square system; test functions ``1``
  (heave) or ``sin(theta)`` (sway) plus the radial derivatives of the
  ``M`` multipoles on ``r = 1``) is used as a cross-check.
* Far field: only the source/dipole radiates, ``varphi ~ C_+- exp(K z +-
  i K y)`` for ``y -> +-inf``, with ``C = i pi a_0`` (heave) and
  ``C_+- = -+ pi K a_0`` (sway).  Equating the mean work done by the body,
  ``B w**2 |xi|**2 / 2``, to the energy flux ``rho w |C|**2 |w xi|**2 / 4``
  carried to each side (deep water, ``c_g = g/(2w)``) gives, per unit
  *velocity* amplitude, ``B = rho w a**2 (|C_+|**2 + |C_-|**2) / 2``, i.e.
  ``Cb = (|C_+|**2 + |C_-|**2) / pi``.  (Per unit *displacement* amplitude,
  ``C' = -i w C``: ``B = rho (|C'_+|**2 + |C'_-|**2) / (2 w)``.)  The
  far-field wave-amplitude ratio is ``A_bar = |eta|/|xi| = K a |C|``.
"""

from __future__ import annotations

import json
import os
import warnings

import numpy as np
from scipy.integrate import IntegrationWarning, quad
from scipy.special import exp1

HERE = os.path.dirname(os.path.abspath(__file__))

#: Truncation used for the tabulated reference values.
M_REF = 80
#: Number of Gauss-Legendre collocation nodes on 0 < theta < pi/2.
N_NODES = 800

#: Ka grid of the tables: nearly geometric (step/Ka <= ~0.125) on
#: [0.02, 0.15) where the heave added mass varies like ln(Ka), then
#: uniform steps 0.025 / 0.05 / 0.1 up to 3.0.  Dense enough that a
#: not-a-knot cubic spline reproduces Ca and Cb to ~1e-5 relative
#: (checked at all interval midpoints by the script).
KA_GRID = np.round(
    np.concatenate(
        [
            [0.02, 0.022, 0.024, 0.026, 0.028, 0.03, 0.033, 0.036, 0.04,
             0.044, 0.048, 0.052, 0.056, 0.06, 0.065, 0.07, 0.075, 0.08,
             0.09, 0.1, 0.11, 0.12, 0.13, 0.14],
            np.arange(0.15, 1.0 + 1e-9, 0.025),
            np.arange(1.05, 2.0 + 1e-9, 0.05),
            np.arange(2.1, 3.0 + 1e-9, 0.1),
        ]
    ),
    4,
)
assert np.all(np.diff(KA_GRID) > 0)


# --------------------------------------------------------------------------
# Wave source
# --------------------------------------------------------------------------
def _ei_lower(w):
    """Exponential integral ``Ei(w)`` for ``Re w > 0, Im w <= 0``.

    Parameters
    ----------
    w : ndarray of complex
        Argument ``K r exp(-i theta)`` with ``|theta| <= pi/2``.

    Returns
    -------
    ndarray of complex
        Principal-branch ``Ei(w) = gamma + ln w + sum_{n>=1} w**n/(n n!)``.
        For ``|w| <= 8`` the power series is summed (119 terms; the
        largest term is at most ``e**8``, so the relative rounding error
        stays ~1e-14 in this range, which covers every table entry
        ``Ka <= 3`` on ``r = 1``); for larger ``|w|`` the identity
        ``Ei(w) = -E1(-w) - i pi`` (valid for ``Im w < 0``, checked against
        the series by :func:`verify_source`) is used with
        ``scipy.special.exp1``.
    """
    w = np.asarray(w, dtype=complex)
    out = np.empty_like(w)
    small = np.abs(w) <= 8.0
    ws = w[small]
    if ws.size:
        term = np.ones_like(ws)
        tot = np.zeros_like(ws)
        for n in range(1, 120):
            term = term * ws / n
            tot = tot + term / n
        out[small] = np.euler_gamma + np.log(ws) + tot
    wl = w[~small]
    if wl.size:
        out[~small] = -exp1(-wl) - 1j * np.pi
    return out


def _H(K, r, theta):
    """Analytic function ``H(zeta) = -exp(K zeta) Ei(-K zeta)``.

    ``zeta = z + i y = -r exp(-i theta)``.  ``Re H`` is the principal value
    integral ``PV int_0^inf exp(k z) cos(k y)/(k - K) dk``.

    Returns
    -------
    H, zeta : ndarray of complex
    """
    zeta = -r * np.exp(-1j * theta)
    wv = -K * zeta
    return -np.exp(K * zeta) * _ei_lower(wv), zeta


def source(K, r, theta):
    """Outgoing unit wave source at the origin and its radial derivative.

    Parameters
    ----------
    K : float
        Non-dimensional wavenumber ``Ka``.
    r, theta : ndarray
        Field point (``r > 0``, ``|theta| <= pi/2``), lengths scaled by a.

    Returns
    -------
    G, G_r : ndarray of complex
        ``G = PV int exp(kz)cos(ky)/(k-K) dk + i pi exp(Kz) cos(Ky)`` and
        ``dG/dr``; ``G ~ -ln r`` at the origin,
        ``G ~ i pi exp(Kz + iK|y|)`` at infinity.
    """
    H, zeta = _H(K, r, theta)
    dzdr = -np.exp(-1j * theta)
    Hp = K * H - 1.0 / zeta
    E = np.exp(K * zeta)  # Re E = exp(Kz) cos(Ky)
    G = H.real + 1j * np.pi * E.real
    G_r = (Hp * dzdr).real + 1j * np.pi * (K * E * dzdr).real
    return G, G_r


def dipole(K, r, theta):
    """Outgoing horizontal wave dipole ``D = dG/dy`` and ``dD/dr``.

    Returns
    -------
    D, D_r : ndarray of complex
        ``D ~ -y/r**2`` near the origin, ``D ~ -pi K sgn(y) exp(Kz+iK|y|)``
        at infinity.
    """
    H, zeta = _H(K, r, theta)
    dzdr = -np.exp(-1j * theta)
    Hp = K * H - 1.0 / zeta
    Hpp = K * Hp + 1.0 / zeta**2
    E = np.exp(K * zeta)
    # d/dy = i d/dzeta for analytic functions of zeta = z + i y
    D = (1j * Hp).real + 1j * np.pi * (1j * K * E).real
    D_r = (1j * Hpp * dzdr).real + 1j * np.pi * (1j * K**2 * E * dzdr).real
    return D, D_r


def pv_integral_quad(K, y, z):
    """Direct quadrature of ``PV int_0^inf exp(kz) cos(ky)/(k-K) dk``.

    Used only to verify :func:`source`.  ``[0, 2K]`` is done with
    ``quad(weight='cauchy')``; the tail ``[2K, inf)`` with the QAWF Fourier
    integrator (``weight='cos'/'sin'``) after shifting the origin.
    """
    L = 2.0 * K
    L2 = L + 20.0
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", IntegrationWarning)
        pv, _ = quad(lambda k: np.exp(k * z) * np.cos(k * y), 0.0, L,
                     weight="cauchy", wvar=K, epsabs=1e-14, epsrel=1e-13,
                     limit=500)
        mid, _ = quad(lambda k: np.exp(k * z) * np.cos(k * y) / (k - K), L, L2,
                      epsabs=1e-14, epsrel=1e-13, limit=2000)
        h = lambda t: np.exp((t + L2) * z) / (t + L2 - K)  # noqa: E731
        if y == 0.0:
            c, _ = quad(h, 0.0, np.inf, epsabs=1e-14, epsrel=1e-13, limit=500)
            s = 0.0
        else:
            c, _ = quad(h, 0.0, np.inf, weight="cos", wvar=y, epsabs=1e-14,
                        limlst=1000)
            s, _ = quad(h, 0.0, np.inf, weight="sin", wvar=y, epsabs=1e-14,
                        limlst=1000)
    return pv + mid + c * np.cos(y * L2) - s * np.sin(y * L2)


# --------------------------------------------------------------------------
# Multipoles
# --------------------------------------------------------------------------
def multipoles(K, M, r, theta, mode):
    """Wave-free multipoles and their radial derivatives.

    Parameters
    ----------
    K : float
        ``Ka``.
    M : int
        Number of multipoles.
    r, theta : ndarray
        Field points.
    mode : {"heave", "sway"}

    Returns
    -------
    P, P_r : ndarray, shape (len(theta), M)
        Heave: ``cos(2m t)/r^(2m) + K/(2m-1) cos((2m-1)t)/r^(2m-1)``;
        sway: ``sin((2m+1)t)/r^(2m+1) + K/(2m) sin(2m t)/r^(2m)``;
        ``m = 1..M``.
    """
    r = np.asarray(r, float)[:, None] * np.ones((1, M))
    t = np.asarray(theta, float)[:, None]
    m = np.arange(1, M + 1)[None, :]
    if mode == "heave":
        n1, n2, c2, f = 2 * m, 2 * m - 1, K / (2 * m - 1), np.cos
    else:
        n1, n2, c2, f = 2 * m + 1, 2 * m, K / (2 * m), np.sin
    P = f(n1 * t) * r ** (-n1) + c2 * f(n2 * t) * r ** (-n2)
    P_r = -n1 * f(n1 * t) * r ** (-n1 - 1) - c2 * n2 * f(n2 * t) * r ** (-n2 - 1)
    return P, P_r


def check_free_surface(K=1.3, M=8):
    """Max residual of ``phi_z - K phi`` on ``z = 0`` for all basis functions.

    ``phi_z`` is taken by a one-sided second-order finite difference (step
    1e-5, fluid side) at several ``y > 1`` on the free surface, for the
    source/dipole and ``M`` multipoles of both families; the residual is
    relative to ``max(1, |K phi|)`` and is therefore O(1e-9) (finite-
    difference truncation), not O(1).
    """
    ys = np.array([1.0, 1.7, 3.2, 6.0])
    h = 1e-5
    res = 0.0
    for mode in ("heave", "sway"):
        def basis(y, z):
            r = np.hypot(y, z)
            th = np.arctan2(y, -z)
            P, _ = multipoles(K, M, r, th, mode)
            S = (source if mode == "heave" else dipole)(K, r, th)[0]
            return np.column_stack([S, P])
        f0 = basis(ys, 0.0 * ys - 1e-300)
        fm = basis(ys, -h + 0 * ys)
        fmm = basis(ys, -2 * h + 0 * ys)
        # one-sided 2nd-order derivative at z = 0 (fluid side)
        fz = (3 * f0 - 4 * fm + fmm) / (2 * h)
        res = max(res, np.max(np.abs(fz - K * f0) / np.maximum(1.0, np.abs(K * f0))))
    return res


# --------------------------------------------------------------------------
# Solver
# --------------------------------------------------------------------------
def _nodes(n=N_NODES):
    x, w = np.polynomial.legendre.leggauss(n)
    th = (x + 1.0) * np.pi / 4.0  # map to (0, pi/2)
    return th, w * np.pi / 4.0


def solve(K, M, mode="heave", method="lsq", n_nodes=N_NODES):
    """Solve the radiation problem for one ``Ka``.

    Parameters
    ----------
    K : float
        ``Ka = w**2 a / g``.
    M : int
        Number of wave-free multipoles.
    mode : {"heave", "sway"}
    method : {"lsq", "galerkin"}
        ``lsq``: weighted least squares of the body condition at Gauss
        nodes (continuous L2 fit).  ``galerkin``: project the residual onto
        the radial derivatives of the multipoles (m = 1..M) and onto
        ``1`` (heave) / ``sin(theta)`` (sway): a square system.

    Returns
    -------
    dict
        ``Ca``, ``Cb`` (pressure integration), ``Cb_energy`` (far-field
        wave amplitude), ``Abar`` (wave-amplitude ratio ``|eta|/|xi|``),
        ``residual`` (RMS body-condition error), ``coef`` (a_0..a_M).
    """
    th, wq = _nodes(n_nodes)
    r = np.ones_like(th)
    P, P_r = multipoles(K, M, r, th, mode)
    if mode == "heave":
        S, S_r = source(K, r, th)
        rhs = -np.cos(th)          # n_z
        nj = -np.cos(th)
    else:
        S, S_r = dipole(K, r, th)
        rhs = np.sin(th)           # n_y
        nj = np.sin(th)
    A = np.column_stack([S_r, P_r.astype(complex)])
    if method == "lsq":
        sw = np.sqrt(wq)[:, None]
        # column scaling for conditioning
        scale = 1.0 / np.linalg.norm(sw * A, axis=0)
        c, *_ = np.linalg.lstsq(sw * A * scale, sw[:, 0] * rhs, rcond=None)
        c = c * scale
    else:
        if mode == "heave":
            T = np.column_stack([np.ones_like(th), P_r])
        else:
            T = np.column_stack([np.sin(th), P_r])
        Gm = (T * wq[:, None]).T @ A
        c = np.linalg.solve(Gm, (T * wq[:, None]).T @ rhs)
    phi = np.column_stack([S, P]) @ c
    res = np.sqrt(np.sum(wq * np.abs(A @ c - rhs) ** 2) / np.sum(wq * rhs**2))
    # Ca + i Cb = -(2/pi) int_{-pi/2}^{pi/2} varphi n_j = -(4/pi) int_0^{pi/2}
    F = -(4.0 / np.pi) * np.sum(wq * phi * nj)
    a0 = c[0]
    if mode == "heave":
        Cp = Cm = 1j * np.pi * a0
    else:
        Cp, Cm = -np.pi * K * a0, np.pi * K * a0
    Cb_e = (abs(Cp) ** 2 + abs(Cm) ** 2) / np.pi
    return dict(Ca=F.real, Cb=F.imag, Cb_energy=Cb_e, Abar=K * abs(Cp),
                residual=res, coef=c)


# --------------------------------------------------------------------------
# Checks
# --------------------------------------------------------------------------
def verify_source():
    """Max |closed form - quadrature| of the PV source integral on r = 1.

    Also checks the series/``exp1`` branches against each other, the
    far-field normalisation ``G -> i pi exp(Kz + iK|y|)`` (the local,
    non-wave part of ``G`` decays like ``(K r)**-2``, so the difference at
    ``K y = 300..1000`` is O(1e-5..1e-6)), and the analytic radial
    derivatives ``G_r``, ``D_r`` and ``D = dG/dy`` against central
    differences (step 1e-5, so agreement is O(1e-9)).

    Returns
    -------
    err_quad, err_branch, err_farfield, err_derivatives : float
    """
    err = 0.0
    for K in (0.02, 0.1, 0.5, 1.0, 2.0, 3.0):
        for th in (0.0, 0.3, 0.9, 1.3, 1.55, np.pi / 2 - 1e-4):
            y, z = np.sin(th), -np.cos(th)
            Gc = source(K, np.array([1.0]), np.array([th]))[0][0].real
            err = max(err, abs(Gc - pv_integral_quad(K, y, z)))
    # series vs exp1 (|w| <= 8 region, both formulas)
    w = 3.0 * np.exp(-1j * np.linspace(0.01, np.pi / 2, 7))
    e_ser = _ei_lower(w)
    e_e1 = -exp1(-w) - 1j * np.pi
    err_branch = np.max(np.abs(e_ser - e_e1) / np.abs(e_e1))
    # radial derivatives and dipole = dG/dy, by central differences
    h = 1e-5
    err_der = 0.0
    for K in (0.1, 1.0, 3.0):
        for th in (0.2, 0.8, 1.4):
            r0 = np.array([1.3])
            t0 = np.array([th])
            G, G_r = source(K, r0, t0)
            Gp = source(K, r0 + h, t0)[0]
            Gm = source(K, r0 - h, t0)[0]
            err_der = max(err_der, abs((Gp - Gm)[0] / (2 * h) - G_r[0]))
            D, D_r = dipole(K, r0, t0)
            Dp = dipole(K, r0 + h, t0)[0]
            Dm = dipole(K, r0 - h, t0)[0]
            err_der = max(err_der, abs((Dp - Dm)[0] / (2 * h) - D_r[0]))
            y0, z0 = r0 * np.sin(t0), -r0 * np.cos(t0)
            def G_at(y, z):
                return source(K, np.hypot(y, z), np.arctan2(y, -z))[0]
            dGdy = (G_at(y0 + h, z0) - G_at(y0 - h, z0)) / (2 * h)
            err_der = max(err_der, abs(dGdy[0] - D[0]))
    # far field
    K = 1.0
    y = np.array([300.0, 1000.0])
    z = -0.4
    r, th = np.hypot(y, z), np.arctan2(y, -z)
    G = source(K, r, th)[0]
    ff = 1j * np.pi * np.exp(K * z + 1j * K * y)
    err_ff = np.max(np.abs(G - ff))
    return err, err_branch, err_ff, err_der


def rigid_lid_phi0_limit(mode):
    """High-frequency (``phi = 0`` on ``z = 0``) limit of ``Ca``.

    Heave: the odd reflection of the heaving half circle is a rigid full
    circle heaving, so ``A = rho pi a**2 / 2`` and ``Ca -> 1``.
    Sway: ``phi = sum c_m sin(2m theta)/r**(2m)``; the Fourier solution
    gives ``Ca = (32/pi**2) sum m/(4m**2-1)**2 = 4/pi**2``.
    """
    return 1.0 if mode == "heave" else 4.0 / np.pi**2


SOURCE_TEXT = (
    "Independent computation (this script, tests/reference/ursell_circle.py) by "
    "Ursell's multipole expansion: F. Ursell (1949), 'On the heaving motion of a "
    "circular cylinder on the surface of a fluid', Q. J. Mech. Appl. Math. 2, "
    "218-231 (heave); F. Ursell (1949), 'On the rolling motion of cylinders in "
    "the surface of a fluid', Q. J. Mech. Appl. Math. 2, 335-353 (antisymmetric "
    "modes). No published numerical table could be located with the available "
    "search tools for a digit-level comparison; see README.md."
)

CONVENTIONS = {
    "geometry": "circle radius a, axis on calm free surface z=0, half immersed, deep water",
    "time_dependence": "Re[q exp(-i w t)]",
    "wavenumber": "Ka = w**2 a / g",
    "force_definition": "radiation force F = (w**2 A + i w B) xi, xi = Re[xi exp(-i w t)] "
                        "(F = -A xi'' - B xi'): positive added mass, positive damping",
    "added_mass_coefficient": "Ca = A / (rho pi a**2 / 2)",
    "damping_coefficient": "Cb = B / (rho w pi a**2 / 2)",
    "amplitude_ratio": "Abar = |far-field wave amplitude| / |motion amplitude| (per side)",
    "energy_relation": "B = rho (|C'_+|**2 + |C'_-|**2) / (2 w), phi ~ C'_+- exp(Kz +- iKy) "
                       "per unit displacement amplitude; equivalently Cb = 2 Abar**2 / (pi Ka**2)",
}


def _tabulate(mode, m_ref=M_REF, m_half=M_REF // 2):
    """Compute the table for one mode plus its internal error measures."""
    out = {k: [] for k in ("ca", "cb", "cbe", "ab", "conv", "gal")}
    for K in KA_GRID:
        s = solve(K, m_ref, mode)
        s2 = solve(K, m_half, mode)
        g = solve(K, m_ref, mode, method="galerkin")
        out["ca"].append(s["Ca"])
        out["cb"].append(s["Cb"])
        out["cbe"].append(s["Cb_energy"])
        out["ab"].append(s["Abar"])
        out["conv"].append(max(abs(s["Ca"] - s2["Ca"]) / abs(s["Ca"]),
                               abs(s["Cb"] - s2["Cb"]) / abs(s["Cb"])))
        out["gal"].append(max(abs(s["Ca"] - g["Ca"]) / abs(s["Ca"]),
                              abs(s["Cb"] - g["Cb"]) / abs(s["Cb"])))
    return {k: np.array(v) for k, v in out.items()}


def _interp_check(mode, tab):
    """Max relative error of cubic-spline interpolation at grid midpoints."""
    from scipy.interpolate import CubicSpline

    mid = 0.5 * (KA_GRID[1:] + KA_GRID[:-1])
    err = 0.0
    for key, col in (("Ca", "ca"), ("Cb", "cb")):
        cs = CubicSpline(KA_GRID, tab[col])
        exact = np.array([solve(K, M_REF // 2, mode)[key] for K in mid])
        err = max(err, np.max(np.abs(cs(mid) - exact) / np.abs(exact)))
    return err


def main():
    """Regenerate the JSON tables and print all checks."""
    print("== Verification of the wave-source potential ==")
    e1, e2, e3, e4 = verify_source()
    print(f"  closed form vs quad(weight='cauchy')+QAWF, r=1: max |diff| = {e1:.2e}")
    print(f"  Ei power series vs scipy exp1 (|w|=3):           max rel   = {e2:.2e}")
    print(f"  far field G vs i*pi*exp(Kz+iK|y|), Ky=300,1000:  max |diff| = {e3:.2e}")
    print(f"  analytic derivatives vs central differences:     max |diff| = {e4:.2e}")
    print(f"  free-surface condition residual (all basis fns):  {check_free_surface():.2e}")

    for mode in ("heave", "sway"):
        print(f"\n== {mode.upper()}: convergence in M (least squares, {N_NODES} Gauss nodes) ==")
        print(f"  {'Ka':>5} {'M':>4} {'Ca':>14} {'Cb':>14} {'Cb(energy)':>14} {'resid':>9}")
        for K in (0.1, 0.5, 1.0, 2.0, 3.0):
            for M in (10, 20, 40, 60, 80):
                s = solve(K, M, mode)
                print(f"  {K:5.2f} {M:4d} {s['Ca']:14.9f} {s['Cb']:14.9f} "
                      f"{s['Cb_energy']:14.9f} {s['residual']:9.2e}")
        tab = _tabulate(mode)
        en = float(np.max(np.abs(tab["cb"] - tab["cbe"]) / np.abs(tab["cb"])))
        conv, gal = float(np.max(tab["conv"])), float(np.max(tab["gal"]))
        interp = _interp_check(mode, tab)
        print(f"\n  grid of {len(KA_GRID)} Ka values in [{KA_GRID[0]}, {KA_GRID[-1]}], M = {M_REF}:")
        print(f"  max rel |Cb(pressure) - Cb(energy)|         = {en:.2e}")
        print(f"  max rel change M={M_REF // 2} -> M={M_REF}            = {conv:.2e}")
        print(f"  max rel |least squares - Galerkin| (M={M_REF})  = {gal:.2e}")
        print(f"  max rel cubic-spline error at grid midpoints = {interp:.2e}")
        lim = rigid_lid_phi0_limit(mode)
        print(f"  high-frequency limit (phi=0 on z=0): Ca(inf) = {lim:.6f}")
        hf = {}
        for K in (10.0, 20.0, 40.0, 80.0):
            s = solve(K, 80, mode, n_nodes=1200)
            hf[K] = s["Ca"]
            print(f"     Ka={K:6.1f}  Ca={s['Ca']:.6f}  Cb={s['Cb']:.3e}  resid={s['residual']:.1e}")
        rich = 2 * hf[80.0] - hf[40.0]
        print(f"     Richardson in 1/Ka (40, 80): Ca(inf) ~ {rich:.5f}  (exact {lim:.5f})")
        if mode == "sway":
            for K in (1e-4, 1e-3):
                s = solve(K, M_REF, mode)
                print(f"  low-frequency (phi_z=0 -> half of full-circle mass, Ca->1): "
                      f"Ka={K:g} Ca={s['Ca']:.6f} Cb={s['Cb']:.2e}")
        else:
            for K in (1e-6, 1e-4):
                s = solve(K, M_REF, mode)
                print(f"  low-frequency: Cb -> 8/pi = {8 / np.pi:.6f}; Ka={K:g}: "
                      f"Cb = {s['Cb']:.6f}, Ca = {s['Ca']:.4f} (log-divergent)")
        print(f"\n  {'Ka':>5} {'Ca':>10} {'Cb':>10} {'Abar':>10}")
        for K in (0.1, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0):
            i = int(np.argmin(np.abs(KA_GRID - K)))
            print(f"  {KA_GRID[i]:5.2f} {tab['ca'][i]:10.6f} {tab['cb'][i]:10.6f} "
                  f"{tab['ab'][i]:10.6f}")
        est = max(conv, gal, en)
        data = {
            "source": SOURCE_TEXT,
            "method": (
                f"{mode}: outgoing free-surface wave {'source' if mode == 'heave' else 'dipole (d/dy of source)'}"
                f" at the origin + {M_REF} Ursell wave-free multipoles "
                + ("cos(2m t)/r^2m + Ka/(2m-1) cos((2m-1)t)/r^(2m-1)" if mode == "heave"
                   else "sin((2m+1)t)/r^(2m+1) + Ka/(2m) sin(2m t)/r^2m")
                + "; PV source integral in closed form Re[-exp(K zeta) Ei(-K zeta)] "
                "(verified against scipy quad weight='cauchy' + QAWF to ~1e-15); body "
                f"condition by weighted least squares at {N_NODES} Gauss-Legendre nodes on "
                "0<theta<pi/2; force by Gauss quadrature of the pressure; double precision."
            ),
            "conventions": CONVENTIONS,
            "mode": mode,
            "ka": [float(k) for k in KA_GRID],
            "added_mass_coefficient": [float(f"{v:.10g}") for v in tab["ca"]],
            "damping_coefficient": [float(f"{v:.10g}") for v in tab["cb"]],
            "wave_amplitude_ratio": [float(f"{v:.10g}") for v in tab["ab"]],
            "truncation_M": M_REF,
            "estimated_accuracy": float(f"{est:.2g}"),
            "accuracy_evidence": {
                "max_rel_change_M_half_to_M": float(f"{conv:.3g}"),
                "max_rel_diff_lsq_vs_galerkin": float(f"{gal:.3g}"),
                "max_rel_diff_damping_pressure_vs_energy": float(f"{en:.3g}"),
                "max_rel_cubic_spline_midpoint_error": float(f"{interp:.3g}"),
                "observed_convergence": "algebraic, error ~ M**-3 (waterline corner)",
                "high_frequency_limit_Ca": lim,
            },
        }
        fn = os.path.join(HERE, f"ursell_circle_{mode}.json")
        with open(fn, "w") as fh:
            json.dump(data, fh, indent=1)
            fh.write("\n")
        print(f"  wrote {os.path.relpath(fn)}  (estimated accuracy {est:.1e} relative)")


if __name__ == "__main__":
    main()
