"""Richardson extrapolation of section solutions from two panel levels, and
its two- or three-level error estimate.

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

Three levels (the default panelling): the two-level estimate above is
that of the fine level, and the extrapolant is far better than its fine
level (on the benchmark twin at the default panelling 6 times in the
worst error and 35 times in the median), so that estimate is too
pessimistic to be useful.  With a third, coarsest level
(a quarter of the panels, exactly nested, :meth:`Section.coarsened`) there
are two extrapolants, x_f from (n/2, n) and x_c from (n/4, n/2).  Their
error converges at the next order q of the expansion, so

    e = |x_f - x_c| / (2^q - 1),   q = EXTRAPOLANT_ORDER = 3,

estimates the error of x_f itself (:func:`three_level_error`).  q is
measured: on the benchmark twin (nested levels 25 ... 400 panels per body,
against tests/reference/twin_converged.json) the extrapolants' worst errors
(floor 10 %) fall 2.7, 0.49, 0.056 % (orders 2.5 and 3.1) and their medians
0.065, 0.0049, 0.0012 % (3.7, 2.0 at the reference's own error) from
50/25 to 200/100 panels; q = 3 is the lower middle (a smaller q makes a
larger estimate).  The estimate relies on the raw levels converging at
``ORDER``: per quantity, the observed order log2(sum |q_m - q_c| /
sum |q_f - q_m|) over the asymptotic frequencies must lie in ``ORDER_GUARD``
(measured 1.90-2.10 for every quantity of the benchmark default), else the
quantity falls back to the two-level estimate.  Near a resonance pole
either pair may leave the asymptotic range (:func:`blend_weight`); there
the estimate is blended to the two-level one with the weight w_f w_c, so
it stays the whole level difference at a pole.

The extrapolated :class:`SectionSolution` carries the extrapolated integrated
quantities (added mass, damping, exciting forces, far-field amplitudes), the
fine level's panels and pressures, its error estimates in ``error`` and the
two raw levels in ``levels``, from which any other linear functional of the
pressures (the cut loads of :mod:`swath_fe.cut_loads`, demihull forces) is
extrapolated the same way (:func:`combine`).  The coarsest level of a
three-level solution is ``estimate_level`` (with its pair's blend weight
``estimate_weight``): it enters the error estimates only, never the values.

May import numpy only.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

ORDER = 2.0
EXTRAPOLANT_ORDER = 3.0
ORDER_GUARD = (1.5, 2.5)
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


def observed_order(q_fine, q_mid, q_coarsest, asymptotic) -> float:
    """log2(sum |q_m - q_c| / sum |q_f - q_m|) over the frequencies
    ``asymptotic`` ((n_omega,) bool) and every entry: the observed
    convergence order of the raw levels (2 for the solver's h^2 law); nan
    when the differences vanish there."""
    a = np.asarray(asymptotic, dtype=bool)
    num = float(np.sum(np.abs(np.asarray(q_mid) - np.asarray(q_coarsest))[a]))
    den = float(np.sum(np.abs(np.asarray(q_fine) - np.asarray(q_mid))[a]))
    if not (num > 0 and den > 0):
        return float("nan")
    return float(np.log2(num / den))


def three_level_error(q_fine, q_mid, q_coarsest, w_fine, w_coarse, order: float = ORDER):
    """Error estimate of the extrapolant ``combine(q_fine, q_mid, w_fine)[0]``
    from a third, coarsest level (see the module docstring).

    Parameters
    ----------
    q_fine, q_mid, q_coarsest : (n_omega, ...) array
        The quantity on the n, n/2 and n/4 panel levels (nested).
    w_fine, w_coarse : (n_omega,) float
        :func:`blend_weight` of the pairs (n/2, n) and (n/4, n/2).

    Returns
    -------
    error : (n_omega, ...) float
        t |x_f - x_c| / (2^q - 1) + (1 - t) e_2, t = w_f w_c, with e_2 the
        two-level estimate of :func:`combine`; e_2 everywhere when the
        observed order of the raw levels lies outside ``ORDER_GUARD``.
    order_observed : float
        :func:`observed_order` over the frequencies with t = 1.
    """
    x_f, e2 = combine(q_fine, q_mid, w_fine, order)
    x_c, _ = combine(q_mid, q_coarsest, w_coarse, order)
    t = np.asarray(w_fine, dtype=float) * np.asarray(w_coarse, dtype=float)
    p = observed_order(q_fine, q_mid, q_coarsest, t >= 1.0)
    if not (ORDER_GUARD[0] <= p <= ORDER_GUARD[1]):
        return e2, p
    t = t.reshape((-1,) + (1,) * (e2.ndim - 1))
    e3 = np.abs(x_f - x_c) / (2.0**EXTRAPOLANT_ORDER - 1.0)
    return t * e3 + (1.0 - t) * e2, p


def error_factor(weight, order: float = ORDER) -> np.ndarray:
    """(n_omega,) float: error estimate per unit level difference, w / (2^p - 1) + 1 - w."""
    w = np.asarray(weight, dtype=float)
    return w * richardson_factor(order) + 1.0 - w


def extrapolate(coarse, fine, order: float = ORDER, coarsest=None, names=EXTRAPOLATED):
    """Richardson-extrapolated solution of one section from two panel levels.

    Parameters
    ----------
    coarse, fine : SectionSolution
        The same section and frequencies, the coarse level with twice the
        panel size (:meth:`Section.coarsened`).
    order : float, default 2
        Convergence order of the solver.
    coarsest : SectionSolution, optional
        A third level with four times the panel size, nested in the others:
        the error estimates are then those of :func:`three_level_error`.
    names : sequence of str
        The attributes extrapolated (default :data:`EXTRAPOLATED`; a solution
        of another problem, e.g. :class:`swath_fe.hydro.oblique.ObliqueSolution`,
        names its own); ``pressure`` always gets the consistent correction.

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
    for name in names:
        vals[name], errs[name] = combine(getattr(fine, name), getattr(coarse, name), w, order)
    vals["pressure"] = consistent_pressure(coarse, fine, w, order)
    opts = dict(fine.options)
    opts["richardson"] = {"order": float(order), "coarse_body_panels": int(coarse.options.get("n_body_panels", 0)),
                          "fine_body_panels": int(fine.options.get("n_body_panels", 0))}
    extra = {}
    if coarsest is not None:
        if not np.array_equal(coarsest.omega, fine.omega):
            raise ValueError("extrapolate: the coarsest level is on a different frequency grid")
        wc = blend_weight(coarsest, coarse)
        observed = {}
        for name in names:
            errs[name], observed[name] = three_level_error(getattr(fine, name), getattr(coarse, name),
                                                           getattr(coarsest, name), w, wc, order)
        opts["richardson"].update(coarsest_body_panels=int(coarsest.options.get("n_body_panels", 0)),
                                  extrapolant_order=EXTRAPOLANT_ORDER, observed_order=observed)
        extra = dict(estimate_level=coarsest, estimate_weight=wc)
    return replace(fine, **vals, error=errs, levels=(coarse, fine), richardson_weight=w, options=opts, **extra)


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
