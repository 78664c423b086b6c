"""The strip analysis' frequency grid: the base grid and where the adaptive steps add points.

:func:`base_grid` (uniform in log wavelength over lambda / B_m), the peak finders the
adaptive grid refines with (:func:`scored_candidates`, :func:`refine_peaks`,
:func:`narrow_peaks`) and :func:`peak_vertices` (the vertex of the parabola in
1/|H|^2, exact on a Lorentzian).  Pure functions of arrays; :func:`swath_fe.analysis.analyse`
runs the steps.

Imports numpy and :mod:`swath_fe.conventions`.
"""

from __future__ import annotations

import math

import numpy as np

from .conventions import frequency_of_wavelength


def base_grid(b_m: float, settings) -> np.ndarray:
    lo, hi = settings.lambda_over_bm
    lam = np.geomspace(hi, lo, settings.n_frequencies) * b_m
    return frequency_of_wavelength(lam, settings.g)


def peak_vertices(omega, mag, *, floor: float = 0.1, gain: float = 2e-3, exclude=(), near=None) -> list:
    """Frequencies that would raise the sampled local maxima of |H| by more than ``gain``.

    Around each sampled local maximum k of ``mag`` that reaches ``floor`` of its
    largest value, 1/|H|^2 is fitted by the parabola through the samples k-1,
    k, k+1 (exact for a Lorentzian peak, |H|^2 = a / ((w - w0)^2 + G^2), and a
    good local model of any smooth maximum).  Its vertex predicts the peak's
    frequency and height; where the predicted height exceeds the sampled one by
    more than ``gain`` (relative), the vertex is returned: one more sample there
    moves the sampled maximum onto the peak.  A peak whose samples already sit
    within ``gain`` of its top gives nothing, so repeated calls stop.

    Parameters
    ----------
    omega : (n,) float, rad/s, increasing and distinct
    mag : (n,) float, |H| on ``omega``
    floor : float
        Only maxima of at least ``floor`` times max |H|.
    gain : float
        Relative height gain below which a peak counts as resolved.
    exclude : iterable of (omega_0, half_width)
        Frequency bands (within ten half-widths) left alone: the gap
        resonances, which have their own points.
    near : iterable of (omega_0, half_width), optional
        Only the largest maximum and the maxima within four half-widths of
        one of these (the motion resonances) are refined; None: every maximum.

    Returns
    -------
    list of float, rad/s
    """
    omega = np.asarray(omega, dtype=float)
    mag = np.asarray(mag, dtype=float)
    out = []
    if omega.size < 3:
        return out
    top = float(mag.max())
    k_top = int(np.argmax(mag))
    for k in range(1, omega.size - 1):
        m = mag[k]
        if not (m >= mag[k - 1] and m >= mag[k + 1]) or m < floor * top or m <= 0:
            continue
        if any(abs(omega[k] - w0) < 10 * hw for w0, hw in exclude):
            continue
        if near is not None and k != k_top and not any(abs(omega[k] - w0) < 4 * hw for w0, hw in near):
            continue
        x = omega[k - 1:k + 2] - omega[k]
        c = np.polyfit(x, 1.0 / np.maximum(mag[k - 1:k + 2], 1e-300) ** 2, 2)
        if c[0] <= 0:
            continue
        v = -c[1] / (2 * c[0])
        low = c[2] - c[1] ** 2 / (4 * c[0])  # the parabola's minimum: 1 / peak^2
        if not (x[0] < v < x[2]) or low <= 0:
            continue
        if 1.0 / math.sqrt(low) > (1.0 + gain) * m:
            out.append(float(omega[k] + v))
    return out


def scored_candidates(omega, response, *, jump: float = 0.2):
    """(score, omega) pairs of :func:`refine_peaks`, scores in units of the
    response's largest magnitude (so candidates of different responses compare)."""
    omega = np.asarray(omega)
    mag = np.abs(np.asarray(response))
    top = max(float(mag.max()), 1e-300)
    scored = []
    for i in range(omega.size - 1):
        big = max(mag[i], mag[i + 1], 1e-300)
        ch = abs(mag[i + 1] - mag[i]) / big
        if ch > jump:
            scored.append((ch * big, 0.5 * (omega[i] + omega[i + 1])))
    for i in range(1, omega.size - 1):
        if mag[i] >= mag[i - 1] and mag[i] >= mag[i + 1] and min(mag[i - 1], mag[i + 1]) < 0.5 * mag[i]:
            h = 0.25 * min(omega[i + 1] - omega[i], omega[i] - omega[i - 1])
            scored += [(mag[i], omega[i] - h), (mag[i], omega[i] + h)]
    return [(sc / top, w) for sc, w in scored]


def refine_peaks(omega, response, *, jump: float = 0.2, max_new: int = 40):
    """Frequencies to add where a sampled magnitude |response| (n_omega,) is
    not resolved: midpoints of intervals over which it changes by more than
    ``jump`` of the larger end, and quarter-spacing points around every local
    maximum whose neighbours fall below half of it.  Returns the new
    frequencies (at most ``max_new``, the largest changes first)."""
    scored = sorted(scored_candidates(omega, response, jump=jump), key=lambda t: -t[0])
    return np.array(sorted({w for _, w in scored[:max_new]}))


def narrow_peaks(omega, response, resonances=(), *, ratio: float = 0.5) -> list:
    """Sharp local maxima of |response| the grid does not resolve.

    A peak whose neighbours are both below ``ratio`` of it is fitted with a
    Lorentzian |H|^2 = a / ((w - w0)^2 + G^2) through its three samples; the
    quality factor is w0 / (2 G).  Peaks within ten half-widths of a known
    resonance are skipped (they are resolved and reported there).

    Returns
    -------
    list of dict with omega, q_factor, peak
    """
    omega = np.asarray(omega)
    mag2 = np.abs(np.asarray(response)) ** 2
    out = []
    for i in range(1, omega.size - 1):
        if not (mag2[i] >= mag2[i - 1] and mag2[i] >= mag2[i + 1]):
            continue
        if max(mag2[i - 1], mag2[i + 1]) >= ratio**2 * mag2[i]:
            continue
        if any(abs(omega[i] - r.omega) < 10 * r.half_width for r in resonances):
            continue
        # 1/|H|^2 is a parabola in w for a Lorentzian.
        c = np.polyfit(omega[i - 1:i + 2], 1.0 / mag2[i - 1:i + 2], 2)
        if c[0] <= 0:
            continue
        w0 = -c[1] / (2 * c[0])
        g2 = (np.polyval(c, w0)) / c[0]
        if g2 <= 0:
            continue
        out.append({"omega": float(w0), "q_factor": float(w0 / (2 * math.sqrt(g2))), "peak": float(np.sqrt(mag2[i]))})
    return out
