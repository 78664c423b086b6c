"""Two-level Richardson extrapolation of section solutions, and its error estimate.

The potential formulation converges at second order in the panel size h
(observed order 2.0-2.1 on the benchmark twin section for A, B, F and the
demihull loads, 100/200/400/800 panels per body).  Any quantity q that is a
linear functional of the panel pressures then behaves as
q(h) = q* + C h^2 + o(h^2), so from a coarse level (h_c = 2 h) and the fine
level (h),

    q_x = q_f + (q_f - q_c) / (2^p - 1),   p = 2,

removes the leading error term, and

    e = |q_f - q_c| / (2^p - 1)

estimates the error of the fine level.  It is reported as the error of q_x:
conservative, since q_x is the more accurate of the two in the asymptotic
range (on the benchmark twin the actual error of q_x is 2-10 times smaller
than e).

Near a sharp gap resonance the two levels' poles sit at slightly different
frequencies (about 0.2 % apart at 100 panels per body, many half-widths for
Q ~ 1e3-1e7), and their difference is no longer the small h^2 term that the
formula assumes: extrapolated there, the response would get two poles.  The
levels are compared on the diffraction far-field amplitude (per unit wave
amplitude, so of order one everywhere): where it differs by more than
``R_LO`` the extrapolation is blended out linearly, and beyond ``R_HI`` the
solution is the fine level's, with the whole level difference as its error
estimate.  On the benchmark twin the amplitude difference is 0.01-0.02 away
from the resonances and 0.45 at one; the blend therefore acts only within a
few tens of half-widths of a pole.

The extrapolated :class:`SectionSolution` carries the extrapolated integrated
quantities (added mass, damping, exciting forces, far-field amplitudes), the
fine level's panels and pressures, its error estimates in ``error`` and the
two raw levels in ``levels``, from which any other linear functional of the
pressures (the cut loads of :mod:`swath_fe.cut_loads`, demihull forces) is
extrapolated the same way (:func:`combine`).

May import numpy only.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

ORDER = 2.0
R_LO = 0.08
R_HI = 0.2

# Integrated quantities that are extrapolated (all linear in the pressures or
# potentials of one level).
EXTRAPOLATED = ("added_mass", "damping", "excitation", "excitation_haskind", "froude_krylov",
                "radiated_amplitude", "diffraction_amplitude")


def richardson_factor(order: float = ORDER) -> float:
    """1 / (2^p - 1): the fraction of the level difference added to the fine level."""
    return 1.0 / (2.0**order - 1.0)


def blend_weight(coarse, fine) -> np.ndarray:
    """(n_omega,) float in [0, 1]: 1 where the two levels are in the asymptotic
    range (full extrapolation), 0 near a resonance pole (fine level only).

    The indicator is the largest difference of the diffraction far-field
    amplitudes (per unit wave amplitude) between the levels.
    """
    r = np.max(np.abs(fine.diffraction_amplitude - coarse.diffraction_amplitude), axis=1)
    return np.clip((R_HI - r) / (R_HI - R_LO), 0.0, 1.0)


def combine(q_fine, q_coarse, weight, order: float = ORDER):
    """Extrapolated value and error estimate of a linear functional.

    Parameters
    ----------
    q_fine, q_coarse : (n_omega, ...) array
        The quantity on the fine and on the coarse level.
    weight : (n_omega,) float
        :func:`blend_weight`.

    Returns
    -------
    value : (n_omega, ...) same dtype
        q_f + w (q_f - q_c) / (2^p - 1).
    error : (n_omega, ...) float
        |q_f - q_c| (w / (2^p - 1) + 1 - w): the Richardson estimate where the
        levels are asymptotic, the whole level difference where not.
    """
    c = richardson_factor(order)
    d = np.asarray(q_fine) - np.asarray(q_coarse)
    w = np.asarray(weight, dtype=float).reshape((-1,) + (1,) * (d.ndim - 1))
    return q_fine + (w * c) * d, np.abs(d) * (w * c + 1.0 - w)


def error_factor(weight, order: float = ORDER) -> np.ndarray:
    """(n_omega,) float: error estimate per unit level difference, w / (2^p - 1) + 1 - w."""
    w = np.asarray(weight, dtype=float)
    return w * richardson_factor(order) + 1.0 - w


def extrapolate(coarse, fine, order: float = ORDER):
    """Richardson-extrapolated solution of one section from two panel levels.

    Parameters
    ----------
    coarse, fine : SectionSolution
        The same section and frequencies, the coarse level with twice the
        panel size (:meth:`Section.coarsened`).
    order : float, default 2
        Convergence order of the solver.

    Returns
    -------
    SectionSolution
        Extrapolated integrated quantities (see the module docstring), the
        fine level's panels, the pressures of :func:`consistent_pressure`,
        ``error`` (estimated absolute
        errors of the extrapolated quantities, same shapes, float),
        ``levels = (coarse, fine)`` and ``richardson_weight``.
    """
    if not np.array_equal(coarse.omega, fine.omega):
        raise ValueError("extrapolate: the two levels are on different frequency grids")
    w = blend_weight(coarse, fine)
    vals, errs = {}, {}
    for name in EXTRAPOLATED:
        vals[name], errs[name] = combine(getattr(fine, name), getattr(coarse, name), w, order)
    vals["pressure"] = consistent_pressure(coarse, fine, w, order)
    opts = dict(fine.options)
    opts["richardson"] = {"order": float(order), "coarse_body_panels": int(coarse.options.get("n_body_panels", 0)),
                          "fine_body_panels": int(fine.options.get("n_body_panels", 0))}
    return replace(fine, **vals, error=errs, levels=(coarse, fine), richardson_weight=w, options=opts)


def force_weights(panels) -> np.ndarray:
    """(n_panels, 6) float: generalized normals (n2, n3, n4) L over the whole
    section, then over the y > 0 panels."""
    gn = panels.generalized_normals() * panels.lengths[:, None]
    pos = np.asarray(panels.positive_side, dtype=float)[:, None]
    return np.concatenate([gn, gn * pos], axis=1)


def consistent_pressure(coarse, fine, weight, order: float = ORDER) -> np.ndarray:
    """(n_omega, 5, n_panels) complex: the fine level's panel pressures with
    the smallest correction that makes their integrals the extrapolated ones.

    The constraints are the generalized forces (n2, n3, n4) of each potential
    over the whole section and over the y > 0 demihull, which also fix every
    deck cut (midpoint, junction, any y; their pressure part is a linear
    combination of these).  Minimizing int dp^2 dl under them gives
    dp = a . (n2, n3, n4) (+ the same on the demihull): a smooth field.
    With it the pressure resultant equals the extrapolated added mass,
    damping and exciting force, so load cases built from the pressures
    balance the motions solved from those coefficients, and their deck
    section loads equal the reported cut loads.
    """
    Wf = force_weights(fine.panels)
    Wc = force_weights(coarse.panels)
    tf = fine.pressure @ Wf  # (n_omega, 5, 6)
    tc = coarse.pressure @ Wc
    target = combine(tf, tc, weight, order)[0]
    G = Wf / fine.panels.lengths[:, None]  # the correction's shape functions
    A = Wf.T @ G  # (6, 6), singular when a column vanishes (no y > 0 panel, symmetry)
    lam = (target - tf) @ np.linalg.pinv(A, rcond=1e-12).T
    return fine.pressure + lam @ G.T
