r"""Short-crested seas: cos-2s directional spreading and the response moments over directions.

A short-crested sea is a sum of long-crested seas of independent random
phases, one per direction theta, with the spectrum
``S(w, theta) = S(w) D(theta - theta_m)``.  The response spectrum of a linear
response with the transfer function ``H(w, theta)`` is then
``S_R(w) = S(w) int D(theta - theta_m) |H(w, theta)|^2 dtheta``, so each
response moment is the spreading-weighted mean of the long-crested moments::

    m_n = int D(theta - theta_m) m_n^LC(theta) dtheta ~ sum_k w_k m_n^LC(theta_k).

Spreading (the form used, and only this one): the cos-2s distribution of
Longuet-Higgins, Cartwright and Smith (1963)::

    D(d; s) = C(s) cos^{2s}(d / 2),  -pi < d <= pi,  d = theta - theta_m,
    C(s) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2))
         = 2^{2s - 1} Gamma(s + 1)^2 / (pi Gamma(2s + 1))

per radian, integrating to one over the circle; s >= 0 (s = 0 is isotropic;
s = 1 is ``(1 + cos d) / (2 pi)``; wind seas s ~ 1..10, swell larger).  It is
not DNV-RP-C205's ``cos^n(d)`` form on |d| <= pi / 2, which is narrower for the
same exponent (``cos^{2s}(d/2)`` falls to one half at d = 2 arccos(2^{-1/(2s)})).

Directions: ``n`` equally spaced over the whole circle, d_k = 360 k / n deg
(k = -(n-1)//2 .. n//2, so d = 0 is always one of them), with weights
``w_k = D(d_k) / sum_j D(d_j)`` -- the periodic trapezoidal rule, normalised.
The largest weight is set to ``1 - fsum(others)`` so that the weights sum to
one exactly (``math.fsum``).  For integer s, D is a trigonometric polynomial
of degree s, and the rule integrates ``D f`` exactly for any trigonometric
polynomial f (e.g. a polynomial in cos d) of degree <= n - 1 - s; for the
weights alone (f = 1) that makes the normalisation a round-off change once
n > s.  One direction (n = 1) is the long-crested sea at theta_m, exactly.

Headings (deg) are the project's (theory.md): the direction the waves travel
toward, from +x toward +y.  The long-crested moments are known on a heading
grid; they are interpolated in heading, periodic with period 360 deg (any
direction is reduced modulo 360 first, so theta_m + d beyond [0, 360) wraps),
by a periodic cubic spline clipped at zero (moments are non-negative), or
piecewise linearly (``interpolation="linear"``; also used when the grid has
fewer than three headings).  With ``symmetric=True`` (a hull symmetric about
its centreplane y = 0, and a response that is even or odd under that mirror:
motions, centreplane cut loads) the grid is completed with the mirror headings
360 - theta, at which |H|^2 and every moment are the same.  A direction of
positive weight in a gap of the grid wider than ``max_gap_deg`` (90 by
default) is an error: the grid does not describe it.

May import numpy, scipy and :mod:`swath_fe.statistics.response` only.

References
----------
.. [LHCS63] Longuet-Higgins, M. S., Cartwright, D. E. and Smith, N. D. (1963).
   Observations of the directional spectrum of sea waves using the motions of a
   floating buoy. In: Ocean Wave Spectra, Prentice-Hall, 111-136.
.. [M75] Mitsuyasu, H. et al. (1975). Observations of the directional spectrum of
   ocean waves using a cloverleaf buoy. J. Phys. Oceanogr. 5, 750-760 (the
   cos-2s form with frequency-dependent s).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.special import gammaln

from .response import response_moments

__all__ = ["DEFAULT_DIRECTIONS", "CosineSpreading", "directional_mean", "short_crested_moments"]

#: Default number of directions of a spreading: 25 directions, 14.4 deg apart
#: (see docs/guide/short_crested.md for the convergence measured).
DEFAULT_DIRECTIONS = 25


@dataclass(frozen=True)
class CosineSpreading:
    """cos-2s spreading about a mean heading (see the module docstring).

    Parameters
    ----------
    mean_heading : float, deg
        theta_m, the mean direction the waves travel toward (any finite value;
        reduced modulo 360).
    s : float
        Spreading exponent, finite and >= 0.
    n_directions : int
        Number of directions, >= 1.
    """

    mean_heading: float
    s: float
    n_directions: int = DEFAULT_DIRECTIONS

    def __post_init__(self):
        try:
            th, s = float(self.mean_heading), float(self.s)
        except (TypeError, ValueError):
            raise ValueError(f"spreading: mean_heading = {self.mean_heading!r} and s = {self.s!r} must be numbers") from None
        if not math.isfinite(th):
            raise ValueError(f"spreading: mean_heading = {self.mean_heading!r} deg must be finite")
        if not (math.isfinite(s) and s >= 0.0):
            raise ValueError(f"spreading: s = {self.s!r} must be finite and >= 0")
        n = self.n_directions
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
            raise ValueError(f"spreading: n_directions = {n!r} must be an integer >= 1")
        object.__setattr__(self, "mean_heading", th % 360.0)
        object.__setattr__(self, "s", s)
        object.__setattr__(self, "n_directions", int(n))

    @property
    def normalisation(self) -> float:
        """C(s) = Gamma(s + 1) / (2 sqrt(pi) Gamma(s + 1/2)), per radian."""
        return math.exp(gammaln(self.s + 1.0) - gammaln(self.s + 0.5)) / (2.0 * math.sqrt(math.pi))

    def density(self, theta) -> np.ndarray:
        """D(theta - theta_m) per radian at headings ``theta`` (deg, any shape)."""
        d = np.radians(np.asarray(theta, dtype=float) - self.mean_heading)
        return self.normalisation * np.abs(np.cos(d / 2.0)) ** (2.0 * self.s)

    def directions(self) -> tuple[np.ndarray, np.ndarray]:
        """Headings (n,) deg in [0, 360) and weights (n,) summing to one
        exactly (``math.fsum``), the mean heading first."""
        n = self.n_directions
        k = np.arange(-((n - 1) // 2), n // 2 + 1)
        k = k[np.argsort(np.abs(k), kind="stable")]  # 0 first
        d = 360.0 * k / n
        D = np.abs(np.cos(np.radians(d) / 2.0)) ** (2.0 * self.s)
        w = D / D.sum()
        big = int(np.argmax(w))
        w[big] = 1.0 - math.fsum(np.delete(w, big))
        return (self.mean_heading + d) % 360.0, w


def _grid(headings, values, symmetric: bool) -> tuple[np.ndarray, np.ndarray]:
    h = np.atleast_1d(np.asarray(headings, dtype=float))
    v = np.asarray(values, dtype=float)
    if h.ndim != 1 or h.size == 0:
        raise ValueError(f"short-crested seas: headings = {headings!r}: expected a non-empty list in degrees")
    bad = h[~(np.isfinite(h) & (h >= 0.0) & (h < 360.0))]
    if bad.size:
        raise ValueError(f"short-crested seas: heading {bad[0]!r} deg is outside [0, 360) or not finite")
    if np.unique(h).size != h.size:
        raise ValueError(f"short-crested seas: headings {h.tolist()} deg: a heading appears more than once")
    if v.shape[:1] != h.shape or not np.all(np.isfinite(v)):
        raise ValueError(f"short-crested seas: values of shape {v.shape} must be finite, one row per heading "
                         f"({h.size} headings)")
    if symmetric:
        m = (360.0 - h) % 360.0
        new = np.array([not np.any(np.abs(h - x) < 1e-9) for x in m])
        h, v = np.concatenate([h, m[new]]), np.concatenate([v, v[new]])
    order = np.argsort(h)
    return h[order], v[order]


def directional_mean(headings, values, directions, weights, *, symmetric: bool = False,
                     interpolation: str = "cubic", max_gap_deg: float = 90.0) -> np.ndarray:
    """``sum_k w_k v(theta_k)``: values known on a heading grid, interpolated
    in heading (periodic) at the ``directions`` and weighted.

    Parameters
    ----------
    headings : (n_h,) float, deg
        The grid: distinct, in [0, 360).
    values : (n_h, ...) float
        Non-negative quantities per heading (long-crested moments, |H|^2).
    directions : (n,) float, deg
        Any finite headings (reduced modulo 360).
    weights : (n,) float
        Quadrature weights (e.g. :meth:`CosineSpreading.directions`).
    symmetric : bool
        Complete the grid with the mirror headings 360 - theta (same values).
    interpolation : {"cubic", "linear"}
        Periodic cubic spline clipped at zero, or piecewise linear.
    max_gap_deg : float
        A direction of positive weight may not lie in a wider gap of the grid.

    Returns
    -------
    (...) float
    """
    if interpolation not in ("cubic", "linear"):
        raise ValueError(f"short-crested seas: interpolation = {interpolation!r}: expected 'cubic' or 'linear'")
    h, v = _grid(headings, values, symmetric)
    th = np.mod(np.atleast_1d(np.asarray(directions, dtype=float)), 360.0)
    w = np.atleast_1d(np.asarray(weights, dtype=float))
    if th.shape != w.shape or not np.all(np.isfinite(th)):
        raise ValueError(f"short-crested seas: {th.size} directions and {w.size} weights; both must be finite")
    flat = v.reshape(h.size, -1)
    x = np.concatenate([h, [h[0] + 360.0]])
    # the grid gap each direction falls in (headings on the grid need none)
    on = np.abs((th[:, None] - h[None, :] + 180.0) % 360.0 - 180.0) < 1e-9
    j = np.searchsorted(x, np.where(th < h[0], th + 360.0, th), side="right") - 1
    gap = np.diff(x)[np.clip(j, 0, h.size - 1)]
    lost = (w > 0) & ~on.any(axis=1) & ((gap > max_gap_deg) | (h.size == 1))
    if np.any(lost):
        k = int(np.argmax(lost))
        raise ValueError(f"short-crested seas: direction {th[k]:g} deg (weight {w[k]:.3g}) lies in a "
                         f"{gap[k]:g} deg gap of the heading grid {h.tolist()} (max_gap_deg = {max_gap_deg:g}); "
                         "give more headings, or symmetric=True for a hull symmetric about y = 0")
    if h.size == 1:
        out = np.repeat(flat, th.size, axis=0)
    else:
        y = np.concatenate([flat, flat[:1]])
        t = np.where(th < h[0], th + 360.0, th)
        if interpolation == "cubic" and h.size >= 3:
            from scipy.interpolate import CubicSpline

            out = np.maximum(CubicSpline(x, y, axis=0, bc_type="periodic")(t), 0.0)
        else:
            out = np.stack([np.interp(t, x, y[:, c]) for c in range(y.shape[1])], axis=1)
        # grid headings exactly (the spline's value at a knot can differ by an ulp)
        hit = on.any(axis=1)
        out[hit] = flat[np.argmax(on[hit], axis=1)]
    return (w @ out).reshape(v.shape[1:])


def short_crested_moments(omega, headings, H, spectrum, spreading: CosineSpreading, *,
                          orders: Sequence[float] = (0, 1, 2, 4), symmetric: bool = False,
                          heading_interpolation: str = "cubic", resonances: Sequence[Any] | None = None,
                          max_gap_deg: float = 90.0, **options) -> np.ndarray:
    """Response moments in a short-crested sea.

    The long-crested moments of each grid heading (:func:`swath_fe.statistics.response.response_moments`,
    with its frequency quadrature) are averaged over the spreading's
    directions by :func:`directional_mean`.

    Parameters
    ----------
    omega : (N,) float, rad/s
    headings : (n_h,) float, deg
        The heading grid of ``H`` (distinct, in [0, 360)).
    H : (N, n_h) complex, [R] per m of wave amplitude
        Transfer function at each heading.
    spectrum : WaveSpectrum
        The point spectrum S(w) of the sea state.
    spreading : CosineSpreading
    orders : sequence of float
    symmetric, heading_interpolation, max_gap_deg
        See :func:`directional_mean`.
    resonances : sequence of sequences of PoleTerm, optional
        One list of pole terms per heading (their residues depend on it).
    **options
        Passed to ``response_moments`` (``interpolation``, ``subtract_poles``, ...).

    Returns
    -------
    (len(orders),) float, [R]^2 (rad/s)^n
    """
    H = np.asarray(H)
    h = np.atleast_1d(np.asarray(headings, dtype=float))
    if H.ndim != 2 or H.shape[1] != h.size:
        raise ValueError(f"short-crested seas: H of shape {H.shape} must be (n_omega, {h.size}) for the "
                         f"{h.size} headings")
    if resonances is not None and len(resonances) != h.size:
        raise ValueError(f"short-crested seas: {len(resonances)} lists of resonances for {h.size} headings")
    if not isinstance(spreading, CosineSpreading):
        raise ValueError(f"short-crested seas: spreading must be a CosineSpreading, got {type(spreading).__name__}")
    m = np.stack([response_moments(omega, H[:, j], spectrum, orders=orders,
                                   resonances=() if resonances is None else resonances[j], **options)
                  for j in range(h.size)])
    theta, w = spreading.directions()
    return directional_mean(h, m, theta, w, symmetric=symmetric, interpolation=heading_interpolation,
                            max_gap_deg=max_gap_deg)
