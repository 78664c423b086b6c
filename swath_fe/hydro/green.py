"""The deep-water free-surface Green function in 2D and its special function.

For a source at q = (xi, eta), eta <= 0, and a field point (y, z), z <= 0, with
Y = y - xi, zeta = z + eta, r = |P - q| and r1 = |P - q'| (q' = (xi, -eta), the
image above the free surface), the Green function used throughout is

    G = ln(r / r1) - 2 PV int_0^inf exp(k zeta) cos(k Y) / (k - K) dk
        - 2 pi i exp(K zeta) cos(K Y)

(theory.md section 2).  It satisfies G_z = K G on z = 0 and, for exp(-i w t), the
radiation condition G ~ -2 pi i exp(K zeta) exp(i K |Y|) as |Y| -> inf.

With Z = zeta + i |Y| (second quadrant of the complex plane) and
u(w) = exp(w) E1(w), the principal-value integral has the closed form

    PV int = Re[u(K Z)] - pi exp(K zeta) sin(K |Y|),

so that G = ln(r / r1) + Re[Hr(Z)] + i Re[Hi(Z)] with the functions, analytic
in the upper half plane of Z,

    Hr(Z) = -2 u(K Z) - 2 pi i exp(K Z),      Hi(Z) = -2 pi exp(K Z).

``tests/test_green.py`` checks this closed form against direct quadrature and
checks the free-surface and radiation conditions.

scipy's complex ``exp1`` runs at under a million values per second here, far
too slow for the hundreds of thousands of panel-pair evaluations one
frequency needs, so ``u`` is evaluated with our own vectorized scheme:

* |w| < 1/4: the convergent series E1(w) = -gamma - ln w - sum (-w)^n / (n n!);
* 1/4 <= |w| <= 48: Taylor polynomials about a fixed log-polar lattice of
  centres w0 in the closed second quadrant.  u satisfies u' = u - 1/w, so its
  Taylor coefficients follow from u(w0) alone by the recurrence
  c_{n+1} = (c_n - (-1)^n / w0^(n+1)) / (n + 1); every point lies within
  0.03 |w0| of its centre (radial ratio 1.05, 41 angles), so 9 terms give
  ~4e-13 relative accuracy (checked against scipy on 2e5 random points);
* |w| > 48: the asymptotic series u ~ sum (-1)^n n! / w^(n+1) (the Stokes term
  i pi exp(w) near the negative real axis is below exp(-48)).

On the negative real axis (Y = 0) the value is the limit from Im w > 0, which
is what the |Y| convention requires.

:class:`ScaledU` is the same scheme for the panel influence coefficients,
which need u(K Z) on a fixed set of arguments Z at many wavenumbers K: ln Z
and the lattice angle are computed once, so that no complex logarithm or
exponential is taken per frequency (numpy's complex log and exp cost 20-50 ns
a value, several times a whole Taylor step).

May import numpy and scipy only.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import exp1 as _scipy_exp1

EULER_GAMMA = 0.57721566490153286061

# Lattice of Taylor centres: radii 1/4 .. 48 (ratio 1.05), angles pi/2 .. pi.
_R_MIN, _R_MAX, _R_RATIO = 0.25, 48.0, 1.05
_N_ANG = 41
_N_TAYLOR = 9
_N_SERIES = 12
_N_ASYMP = 14


def _build_lattice():
    n_rad = int(math.ceil(math.log(_R_MAX / _R_MIN) / math.log(_R_RATIO))) + 1
    radii = _R_MIN * _R_RATIO ** np.arange(n_rad)
    angles = np.linspace(0.5 * np.pi, np.pi, _N_ANG)
    w0 = (radii[:, None] * np.exp(1j * angles[None, :])).ravel()
    # Centres on the negative real axis sit on scipy's branch cut: evaluate
    # just above it, which is the branch the |Y| convention uses.
    w0 = np.where(np.abs(w0.imag) < 1e-12, w0.real + 1e-300j, w0)
    u0 = np.exp(w0) * _scipy_exp1(w0)
    coef = np.empty((w0.size, _N_TAYLOR), dtype=complex)
    coef[:, 0] = u0
    inv = 1.0 / w0
    pw = inv.copy()  # 1 / w0^(n+1)
    for n in range(_N_TAYLOR - 1):
        coef[:, n + 1] = (coef[:, n] - (-1) ** n * pw) / (n + 1)
        pw = pw * inv
    return radii, angles, w0, coef


_RADII, _ANGLES, _W0, _COEF = _build_lattice()
_N_RAD = _RADII.size
_COEF_T = np.ascontiguousarray(_COEF.T)  # (n_taylor, n_centres): one gather per Horner step
_LOG_RMIN = math.log(_R_MIN)
_INV_LOG_RATIO = 1.0 / math.log(_R_RATIO)
_ANG_SCALE = (_N_ANG - 1) / (0.5 * np.pi)
_SERIES_COEF = np.array([(-1.0) ** n / (n * math.factorial(n)) for n in range(1, _N_SERIES + 1)])
_ASYMP_COEF = np.array([(-1.0) ** n * math.factorial(n) for n in range(_N_ASYMP)])


def _series_sum(w):
    """sum_{n>=1} (-1)^n w^n / (n n!)  (so that E1 = -gamma - ln w - sum)."""
    acc = np.full(w.shape, _SERIES_COEF[-1], dtype=complex)
    for c in _SERIES_COEF[-2::-1]:
        acc = acc * w + c
    return acc * w


def u_and_ulog(w):
    """Evaluate u(w) = exp(w) E1(w) and v(w) = u(w) + ln(w) in the second quadrant.

    Parameters
    ----------
    w : (...) complex
        Arguments with Re w <= 0 and Im w >= 0 (values slightly outside are
        tolerated).  Points on the negative real axis take the limit from above.

    Returns
    -------
    u : (...) complex
        exp(w) E1(w); ``inf`` at w = 0.
    v : (...) complex
        u(w) + ln(w), finite at w = 0 where it equals -gamma.
    """
    w = np.asarray(w, dtype=complex)
    # Force Im w >= +0 so that the principal logarithm is the branch from above.
    w = w.real + 1j * np.abs(w.imag)
    r = np.abs(w)
    u = np.empty(w.shape, dtype=complex)
    v = np.empty(w.shape, dtype=complex)

    small = r < _R_MIN
    if small.any():
        ws = w[small]
        ew = np.exp(ws)
        s = _series_sum(ws)
        with np.errstate(divide="ignore", invalid="ignore"):
            lw = np.log(ws)
            u[small] = ew * (-EULER_GAMMA - lw - s)
            # v = exp(w)(-gamma - S) + (1 - exp(w)) ln w, finite at w = 0.
            one_minus = -np.expm1(ws)
            v_s = ew * (-EULER_GAMMA - s) + np.where(ws == 0, 0.0, one_minus * lw)
        v[small] = v_s

    large = r > _R_MAX
    if large.any():
        wl = w[large]
        inv = 1.0 / wl
        acc = np.full(wl.shape, _ASYMP_COEF[-1], dtype=complex)
        for c in _ASYMP_COEF[-2::-1]:
            acc = acc * inv + c
        ul = acc * inv
        u[large] = ul
        v[large] = ul + np.log(wl)

    mid = ~(small | large)
    if mid.any():
        wm = w[mid]
        lr = np.log(r[mid])
        th = np.arctan2(wm.imag, wm.real)
        ir = np.clip(np.rint((lr - _LOG_RMIN) * _INV_LOG_RATIO).astype(np.intp), 0, _N_RAD - 1)
        ia = np.clip(np.rint((th - 0.5 * np.pi) * _ANG_SCALE).astype(np.intp), 0, _N_ANG - 1)
        idx = ir * _N_ANG + ia
        dw = wm - _W0[idx]
        acc = _COEF_T[-1][idx]
        for n in range(_N_TAYLOR - 2, -1, -1):
            acc *= dw
            acc += _COEF_T[n][idx]
        u[mid] = acc
        # ln w from |w| and arg w already at hand.
        v[mid] = acc + (lr + 1j * th)
    return u, v


class ScaledU:
    """u(K Z) for a fixed set of arguments Z and many wavenumbers K.

    The influence coefficients need u at w = K Z for the same geometric
    arguments Z = zeta + i |Y| at every frequency.  Everything that does not
    depend on K is computed here once: |Z|, ln Z (so that ln w = ln K + ln Z
    needs no complex logarithm per frequency, the single most expensive
    operation of :func:`u_and_ulog`) and the angular index of the Taylor
    lattice (arg w = arg Z).  The scheme, its regions and its accuracy are
    those of :func:`u_and_ulog`.

    Parameters
    ----------
    Z : (N,) complex, m
        Arguments with Re Z <= 0 and Im Z >= 0 (the sign of Im Z is dropped).
    """

    def __init__(self, Z):
        Z = np.asarray(Z, dtype=complex).ravel()
        self.Z = Z.real + 1j * np.abs(Z.imag)
        self.N = self.Z.size
        self.absZ = np.abs(self.Z)
        self.zero = np.flatnonzero(self.absZ == 0)
        with np.errstate(divide="ignore"):
            logabs = np.log(self.absZ)
        self.logabs = logabs
        arg = np.arctan2(self.Z.imag, self.Z.real)
        self.lnZ = logabs + 1j * arg
        # ln Z with 0 where Z = 0 (see __call__).
        self.lnZ0 = np.where(self.absZ == 0, 0.0, self.lnZ)
        self.iang = np.clip(np.rint((arg - 0.5 * np.pi) * _ANG_SCALE).astype(np.intp), 0, _N_ANG - 1)

    def __call__(self, K, E=None):
        """u(K Z), with the regular part at Z = 0.

        Parameters
        ----------
        K : (n_k,) float, 1/m (> 0)
        E : (n_k, N) complex, optional
            exp(K Z) if already at hand (the series region needs it).

        Returns
        -------
        U : (n_k, N) complex
            u(K Z) where Z != 0.  Where Z = 0 (u is infinite there) it holds
            v(0) - ln K = -gamma - ln K instead, so that U + :attr:`lnZ0` is
            v(K Z) - ln K = u(K Z) + ln Z everywhere (v of :func:`u_and_ulog`).
        """
        K = np.atleast_1d(np.asarray(K, dtype=float))
        nk, N = K.size, self.N
        logK = np.log(K)
        r = (K[:, None] * self.absZ[None, :]).ravel()
        w = (K[:, None] * self.Z[None, :]).ravel()
        U = np.empty(nk * N, dtype=complex)
        small = np.flatnonzero(r < _R_MIN)
        large = np.flatnonzero(r > _R_MAX)
        mid = np.flatnonzero((r >= _R_MIN) & (r <= _R_MAX))
        if small.size:
            ws = w[small]
            ew = np.exp(ws) if E is None else E.reshape(-1)[small]
            lnw = (logK[:, None] + self.lnZ[None, :]).reshape(-1)[small]
            if self.zero.size:  # placeholders: the values at Z = 0 are set below
                lnw = np.where(ws == 0, 0.0, lnw)
            acc = np.full(ws.shape, _SERIES_COEF[-1], dtype=complex)
            for c in _SERIES_COEF[-2::-1]:
                acc *= ws
                acc += c
            acc *= ws
            acc += EULER_GAMMA
            acc += lnw
            acc *= ew
            U[small] = -acc
        if mid.size:
            wm = w[mid]
            lr = np.log(r[mid])
            ir = np.rint((lr - _LOG_RMIN) * _INV_LOG_RATIO).astype(np.intp)
            np.clip(ir, 0, _N_RAD - 1, out=ir)
            idx = ir * _N_ANG
            idx += np.broadcast_to(self.iang, (nk, N)).reshape(-1)[mid]
            dw = wm - _W0[idx]
            acc = _COEF_T[-1][idx]
            tmp = np.empty_like(acc)
            for n in range(_N_TAYLOR - 2, -1, -1):
                acc *= dw
                np.take(_COEF_T[n], idx, out=tmp)
                acc += tmp
            U[mid] = acc
        if large.size:
            inv = 1.0 / w[large]
            acc = np.full(inv.shape, _ASYMP_COEF[-1], dtype=complex)
            for c in _ASYMP_COEF[-2::-1]:
                acc *= inv
                acc += c
            acc *= inv
            U[large] = acc
        U = U.reshape(nk, N)
        if self.zero.size:
            U[:, self.zero] = (-EULER_GAMMA - logK)[:, None]
        return U


def u_function(w):
    """u(w) = exp(w) E1(w) for Re w <= 0, Im w >= 0 (see :func:`u_and_ulog`)."""
    return u_and_ulog(w)[0]


def green(y, z, xi, eta, K):
    """Point value of the free-surface Green function G(P; q).

    Parameters
    ----------
    y, z : array_like, m
        Field point (broadcast together with the source point).
    xi, eta : array_like, m
        Source point, eta <= 0.
    K : float, 1/m
        Deep-water wavenumber w^2 / g.

    Returns
    -------
    G : ndarray complex
        ln(r/r1) - 2 PV int ... - 2 pi i exp(K zeta) cos(K Y), dimensionless.
    """
    y, z, xi, eta = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (y, z, xi, eta)))
    Y = y - xi
    zeta = z + eta
    r = np.hypot(Y, z - eta)
    r1 = np.hypot(Y, zeta)
    Z = zeta + 1j * np.abs(Y)
    u = u_function(K * Z)
    ekz = np.exp(K * Z)
    with np.errstate(divide="ignore"):
        rank = np.log(r) - np.log(r1)
    return rank + np.real(-2.0 * u - 2j * np.pi * ekz) + 1j * np.real(-2.0 * np.pi * ekz)


def green_gradient(y, z, xi, eta, K):
    """Gradient (dG/dy, dG/dz) of :func:`green` with respect to the field point.

    Returns
    -------
    gy, gz : ndarray complex, 1/m
    """
    y, z, xi, eta = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (y, z, xi, eta)))
    Y = y - xi
    zeta = z + eta
    Z = zeta + 1j * np.abs(Y)
    sig = np.where(Y < 0, -1.0, 1.0)
    u = u_function(K * Z)
    ekz = np.exp(K * Z)
    # d/dZ of u(KZ) is K u(KZ) - 1/Z.
    dHr = -2.0 * (K * u - 1.0 / Z) - 2j * np.pi * K * ekz
    dHi = -2.0 * np.pi * K * ekz
    # Rankine part: d ln r / dy = Y / r^2 etc.
    r2 = Y**2 + (z - eta) ** 2
    r12 = Y**2 + zeta**2
    gy_rank = Y / r2 - Y / r12
    gz_rank = (z - eta) / r2 - zeta / r12
    gy = gy_rank + np.real(1j * sig * dHr) + 1j * np.real(1j * sig * dHi)
    gz = gz_rank + np.real(dHr) + 1j * np.real(dHi)
    return gy, gz
