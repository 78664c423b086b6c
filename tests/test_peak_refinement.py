"""The adaptive grid's peak step (issue 9 point 3): :func:`swath_fe.frequency_grid.peak_vertices`.

Exact solutions: a Lorentzian |H|^2 = a / ((w - w0)^2 + G^2) is an exact
parabola in 1/|H|^2, so one vertex from any three samples around its sampled
maximum lands on w0; a smooth non-Lorentzian maximum (a resonance pole on a
sloping diffraction background, as the SWATH loads beside the heave resonance)
converges to its top under repeated vertices.
"""

import numpy as np
import pytest

from swath_fe.frequency_grid import peak_vertices


def lorentz(w, w0=0.63, q=49.0):
    g = w0 / (2 * q)
    return 1.0 / np.sqrt((w - w0) ** 2 + g**2)


def test_one_vertex_lands_on_a_lorentzian_peak():
    w = np.linspace(0.5, 0.8, 14)  # spacing 0.023 rad/s, 3.6 half-widths
    v = peak_vertices(w, lorentz(w))
    assert len(v) == 1
    assert v[0] == pytest.approx(0.63, abs=1e-12)
    # sampled there, the peak is resolved: nothing more to add
    w2 = np.sort(np.append(w, v))
    assert peak_vertices(w2, lorentz(w2)) == []


def _refine(f, w, passes=8):
    for _ in range(passes):
        v = peak_vertices(w, f(w), gain=2e-3)
        if not v:
            break
        w = np.unique(np.concatenate([w, v]))
    return w


def test_a_peak_on_a_sloping_background_reaches_its_top():
    # a pole (Q = 49, the SWATH 4 strip heave resonance's) beside a broad
    # maximum: the sum peaks 0.8 half-widths off the pole, not a Lorentzian
    p = 0.64 - 0.0065j

    def f(w):
        return np.abs(np.exp(-((w - 0.6) / 0.12) ** 2) * (1.0 + 0.3j) + 0.004 / (w - p))

    fine = np.linspace(0.4, 0.9, 200001)
    top = f(fine).max()
    w = np.linspace(0.4, 0.9, 23)
    assert f(w).max() < 0.96 * top  # the coarse grid misses the top by more than 4 %
    w = _refine(f, w)
    assert f(w).max() == pytest.approx(top, rel=2e-3)
    assert w.size <= 23 + 6  # a few points, not a dense fill (4 here)


def test_small_maxima_and_excluded_bands_are_left_alone():
    w = np.linspace(0.5, 0.8, 14)
    h = lorentz(w) + 0.5 * lorentz(w, w0=0.75, q=200.0) * 0.001  # a second maximum at 0.1 % of the first
    assert len(peak_vertices(w, h)) == 1
    assert peak_vertices(w, lorentz(w), exclude=[(0.63, 0.63 / 98)]) == []
    assert peak_vertices(w[:2], lorentz(w[:2])) == []
