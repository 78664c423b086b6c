"""The strip model's discretisation-error estimates: what the section panels cost in accuracy.

Every section is solved on nested panel levels (:mod:`swath_fe.hydro.richardson`);
:func:`discretisation_errors` turns the levels' differences into error estimates of
the motions and cut loads (extrapolant scale, neighbour envelope, floor), with
:func:`moment_mode_errors` for pitch and yaw (fore-aft cancellations: per-station
level differences carried through the motions' equations, summed within runs of one
section topology); :func:`estimated_accuracy` judges them at the wavelengths
:func:`judged_frequencies` keeps.  Derivation and measured honesty:
docs/guide/error_estimate.md.

Imports the stages below the analysis (geometry, motions, cut loads, roll damping,
the 2D model); :mod:`swath_fe.analysis` calls it.
"""

from __future__ import annotations

import numpy as np

from .conventions import COMPONENTS, wavelength
from .cut_loads import cut_loads
from .geometry import overall_beam
from .model2d import model_2d
from .motions import solve_2d, solve_strip
from .roll_damping import damp_strip


def discretisation_errors(strips, ship, motions, loads, motions_2d, loads_2d, *, rep: int, length_2d: float,
                          cuts, volume_zb=None, stations=None, hydro=None, settings=None, with_2d: bool = True):
    """Attach the estimated discretisation errors to the motions and loads.

    The section solutions are Richardson extrapolations of two panel levels
    (:mod:`swath_fe.hydro.richardson`).  The motions and cut loads are
    recomputed from each level's own section solutions (coarse R_c, fine
    R_f).  The error of the fine level is estimated as

        e_f = max(|R_f - R_c| f(w), |R_x - R_f|),

    with f(w) = w / 3 + 1 - w from the Richardson blend weight w (1/3 where
    the levels are asymptotic, 1 next to a resonance pole): the section
    estimate carried linearly through the strip sums, the equations of
    motion and the cuts, or the change the extrapolation made where the
    pipeline is not linear in the coefficients (near motion resonances).
    The extrapolated result R_x is far better than its fine level (against
    4x panels its error was a median 1/15 of e_f on SWATH 4), so its estimate is

        e = s(w) e_f + ERROR_FLOOR max |R_x|,

    s(w) = EXTRAPOLANT_ERROR_SCALE w + 1 - w (:func:`extrapolant_scale`),
    the maximum over the grid's wavelengths above JUDGED_OVERALL_BEAMS
    overall beams (all of them when ``stations`` is not given or none is).  The floor covers the frequencies where the
    two levels' curves cross (their difference passes near zero while the
    actual error does not), which the envelope over grid neighbours
    (:func:`neighbour_envelope`) covered before; unlike that envelope it does
    not depend on the grid's spacing.  Measured
    (issue 25, tests/test_error_estimate.py): for the cut loads, sway, heave
    and roll the actual error is below e at 99.5 % of the judged points on
    SWATH 4 and 99.9 % on the short-strut SWATH, with e a median 3.7 and 2.8
    times the actual error (it was 15-40 times with e_f).

    The strip pitch and yaw (:data:`MOMENT_MODES`) are fore-aft moments in
    beam seas, whose level difference does not bound their error (with e
    above, yaw was honest at 8.6 % of the short-strut hull's points): theirs
    is the larger of e and :func:`moment_mode_errors`, honest at
    100 / 98.9 % (pitch / yaw) of the judged points of SWATH 4 and of the
    short-strut hull, a median 3.95 / 3.12 and 3.66 / 3.18 times the actual
    error.

    ``with_2d`` False: the strip model's estimates only (the oblique
    headings, :mod:`swath_fe.headings`); ``motions_2d`` and ``loads_2d``
    come back unchanged.

    Returns
    -------
    (motions, loads, motions_2d, loads_2d) with ``rao_error`` and
    ``integrated_error`` set; unchanged when the solutions are single-level.
    """
    from dataclasses import replace

    from .hydro.richardson import error_factor

    if not strips.extrapolated:
        return motions, loads, motions_2d, loads_2d
    uniq = {id(s): s for s in strips.solutions}.values()
    fac = np.max([error_factor(s.richardson_weight) for s in uniq], axis=0)
    fac2 = error_factor(strips.solutions[rep].richardson_weight)
    lev = []
    for i in (0, 1):
        st = strips.level(i)
        if settings is not None:
            # each level through the same models as the result (viscous roll
            # damping, the report's 2D model of model_2d)
            sd, m, _ = damp_strip(st, ship, settings.roll_damping, volume_zb=volume_zb, lazy=True)
            ld = cut_loads(sd.solutions, ship.sections, m, x=strips.x, dx=strips.dx, cuts=cuts)
            m2, ld2 = model_2d(stations, st, ship, hydro, rep, settings)[:2] if with_2d else (None, None)
        else:
            m = solve_strip(st, ship, volume_zb=volume_zb)
            ld = cut_loads(st.solutions, ship.sections, m, x=strips.x, dx=strips.dx, cuts=cuts)
            m2 = solve_2d(st.solutions[rep], ship.sections[rep], length=length_2d) if with_2d else None
            ld2 = cut_loads([st.solutions[rep]], [ship.sections[rep]], m2, length=length_2d, cuts=cuts) \
                if with_2d else None
        lev.append((m, ld, m2, ld2))
    (mc, lc, m2c, l2c), (mf, lf, m2f, l2f) = lev

    # the floor's scale: each response's largest value over the judged
    # wavelengths (above JUDGED_OVERALL_BEAMS overall beams), not over the
    # short waves, where an ideal-flow gap-resonance spike can be 300 times
    # the response (SWATH 4's yaw)
    om = np.asarray(strips.omega, dtype=float)
    long_ = wavelength(om, strips.solutions[0].g) > JUDGED_OVERALL_BEAMS * overall_beam(stations) \
        if stations is not None else np.ones(om.size, dtype=bool)
    if not long_.any():
        long_ = np.ones(om.size, dtype=bool)

    def rao_err(x, f, c, fa, sc):
        fine = np.maximum(np.abs(f.rao - c.rao) * fa[:, None], np.abs(x.rao - f.rao))
        return fine * sc[:, None] + ERROR_FLOOR * np.abs(x.rao[long_]).max(axis=0)[None, :]

    def load_err(x, f, c, fa, sc):
        tot = [L.integrated.sum(axis=2) for L in (x, f, c)]  # (n_cut, n_omega, 3)
        fine = np.maximum(np.abs(tot[1] - tot[2]) * fa[None, :, None], np.abs(tot[0] - tot[1]))
        return fine * sc[None, :, None] + ERROR_FLOOR * np.abs(tot[0][:, long_]).max(axis=1)[:, None, :]

    def global_err(x, f, c, fa, sc):
        # the global loads at the centreplane cut (strip model), estimated like the cut loads
        if x.global_loads is None or f.global_loads is None or c.global_loads is None:
            return None
        tot = [L.global_loads.sum(axis=1) for L in (x, f, c)]  # (n_omega, 3)
        fine = np.maximum(np.abs(tot[1] - tot[2]) * fa[:, None], np.abs(tot[0] - tot[1]))
        return fine * sc[:, None] + ERROR_FLOOR * np.abs(tot[0][long_]).max(axis=0)[None, :]

    sc = extrapolant_scale(np.min([s.richardson_weight for s in uniq], axis=0))
    sc2 = extrapolant_scale(strips.solutions[rep].richardson_weight)
    mot_err = rao_err(motions, mf, mc, fac, sc)
    if stations is not None and motions.model == "strip":
        # pitch and yaw in beam seas: fore-aft cancellations, whose level
        # difference does not bound their error (moment_mode_errors); never
        # below the two-level estimate (a hull of one section topology has
        # one run, where the run sum is the cancelling signed sum itself)
        mom = moment_mode_errors(strips, motions, stations)
        for j, mode in enumerate(motions.modes):
            if mode in MOMENT_MODES:
                mot_err[:, j] = np.maximum(mot_err[:, j], mom[:, j])
    strip = (replace(motions, rao_error=mot_err),
             replace(loads, integrated_error=load_err(loads, lf, lc, fac, sc),
                     global_error=global_err(loads, lf, lc, fac, sc)))
    if not with_2d:
        return strip + (motions_2d, loads_2d)
    return strip + (replace(motions_2d, rao_error=rao_err(motions_2d, m2f, m2c, fac2, sc2)),
                    replace(loads_2d, integrated_error=load_err(loads_2d, l2f, l2c, fac2, sc2)))


#: The extrapolated result's error per unit error of its fine level, where the
#: two panel levels are asymptotic (issue 25): measured against 4x panels on
#: SWATH 4 and on the short-strut SWATH (tests/test_error_estimate.py, slow).
EXTRAPOLANT_ERROR_SCALE = 0.2


#: A floor of every estimate, relative to the response's largest value on the
#: grid: the part of the error that the level difference does not show (the
#: Froude-Krylov and hydrostatic quadratures, which converge faster than the
#: panel h^2 law; the 4x-panel reference's own error).
ERROR_FLOOR = 1e-4


#: The strip motions that are fore-aft moments of the section forces in beam
#: seas (their net is a small difference of large contributions, issue 25):
#: their estimate is :func:`moment_mode_errors`.
MOMENT_MODES = ("pitch", "yaw")


#: The extrapolated result's error of a fore-aft moment per unit of the
#: per-run estimate of :func:`moment_mode_errors` (issue 25): measured against
#: 4x panels on SWATH 4 and on the short-strut SWATH
#: (tests/test_error_estimate.py, slow; docs/guide/error_estimate.md).
MOMENT_RUN_FACTOR = 0.345


def topology_runs(stations) -> np.ndarray:
    """(n_st,) int: the index of each station's run, a maximal sequence of
    neighbouring stations of one section topology (waterline-piercing, with
    a strut, or fully submerged), numbered from 0 along x."""
    pierce = np.array([float(st.waterline_breadth) > 0.0 for st in stations])
    return np.concatenate([[0], np.cumsum(pierce[1:] != pierce[:-1])]).astype(int) if pierce.size else \
        np.zeros(0, dtype=int)


def moment_mode_errors(strips, motions, stations) -> np.ndarray:
    """(n_omega, n_modes) float: the discretisation-error estimate of the
    strip motions for the fore-aft moments (used for :data:`MOMENT_MODES`).

    The motions solve Z R = F (5 x 5, modes 2-6), with Z and F strip sums
    over the stations.  A change of the section coefficients changes them by

        dR = Z^-1 sum_s dx_s T_s^T [dF_s + (w^2 dA_s + i w dB_s) T_s R]

    (linear, exact to first order; T_s = :func:`~swath_fe.motions.transfer_matrix`
    at x_s).  Per station the term in brackets is evaluated with the
    station's level difference (fine - coarse) times its two-level factor
    f(w) s(w) (:func:`~swath_fe.hydro.richardson.error_factor`,
    :func:`extrapolant_scale`): its extrapolated coefficients' error scale.
    For pitch and yaw the signed sum over all stations cancels fore against
    aft, as the moments themselves do, and the extrapolant's residual does
    not cancel the same way.  Within a run of one section topology
    (:func:`topology_runs`) the residual follows the level difference; between
    runs (strut against no strut) it does not.  So the contributions are
    summed signed within each run and by magnitude over the runs:

        e = MOMENT_RUN_FACTOR sum_runs |Z^-1 sum_{s in run} (...)|.

    (:func:`discretisation_errors` takes the larger of this and the
    two-level estimate.)  Z is the motions' own (with the viscous damping).  Returns zeros for
    single-level solutions.
    """
    from .hydro.richardson import error_factor
    from .motions import impedance, transfer_matrix

    w = np.asarray(motions.omega, dtype=float)
    out = np.zeros((w.size, len(motions.modes)))
    if not strips.extrapolated:
        return out
    Z = impedance(w, motions.mass_matrix, motions.added_mass, motions.damping, motions.restoring)
    R = motions.rao
    runs = topology_runs(stations)
    acc = np.zeros((runs.max() + 1 if runs.size else 0, w.size, len(motions.modes)), dtype=complex)
    w2 = (w**2)[:, None, None]
    for x, dx, sol, run in zip(strips.x, strips.dx, strips.solutions, runs):
        coarse, fine = sol.levels
        scale = (error_factor(sol.richardson_weight) * extrapolant_scale(sol.richardson_weight))[:, None]
        T = transfer_matrix(float(x))
        d_z = -w2 * (fine.added_mass - coarse.added_mass) - 1j * w[:, None, None] * (fine.damping - coarse.damping)
        r3 = (fine.excitation - coarse.excitation) - np.einsum("wab,wb->wa", d_z, R @ T.T)  # (n_omega, 3)
        acc[run] += float(dx) * (scale * r3) @ T
    dR = np.linalg.solve(Z[None], acc[..., None])[..., 0]  # (n_runs, n_omega, 5)
    return MOMENT_RUN_FACTOR * np.abs(dR).sum(axis=0)


def extrapolant_scale(weight) -> np.ndarray:
    """(n_omega,) float: the factor on the fine level's error estimate that
    gives the extrapolated result's, EXTRAPOLANT_ERROR_SCALE w + 1 - w from the
    Richardson blend weight w (1 where the result is the fine level itself)."""
    w = np.asarray(weight, dtype=float)
    return EXTRAPOLANT_ERROR_SCALE * w + (1.0 - w)


def neighbour_envelope(err: np.ndarray, axis: int) -> np.ndarray:
    """The largest of each frequency's error estimate and its two grid neighbours'.

    The level difference of a response can pass close to zero at an isolated
    frequency while its actual error does not (the two levels' curves cross):
    on SWATH 4 the yaw RAO's estimate at 80 m was a third of its error
    against the 4x-panel run.  The envelope over neighbouring frequencies
    covers such crossings; where the estimate is smooth it changes nothing.

    Parameters
    ----------
    err : array, float
        Error estimates with frequency along ``axis`` (frequencies increasing).
    axis : int

    Returns
    -------
    array, same shape
    """
    e = np.moveaxis(np.asarray(err, dtype=float), axis, 0)
    if e.shape[0] < 2:
        return np.asarray(err, dtype=float)
    out = e.copy()
    out[1:] = np.maximum(out[1:], e[:-1])
    out[:-1] = np.maximum(out[:-1], e[1:])
    return np.moveaxis(out, 0, axis)


JUDGED_OVERALL_BEAMS = 1.7  # judged wavelengths: above this many overall beams (issue 9)


JUDGED_RESONANCE_BAND = 0.03  # ... and farther than this (relative, in wavelength) from a gap resonance


def judged_frequencies(omega, stations, resonances, g: float = 9.81) -> np.ndarray:
    """(n_omega,) bool: wavelengths above 1.7 overall beams and farther than
    3 % from every reported gap resonance (the accuracy criterion's band)."""
    lam = wavelength(np.asarray(omega), g)
    ok = lam > JUDGED_OVERALL_BEAMS * overall_beam(stations)
    for r in resonances:
        lam_r = wavelength(r.location, g)
        ok &= np.abs(lam / lam_r - 1.0) > JUDGED_RESONANCE_BAND
    return ok


def estimated_accuracy(omega, stations, resonances, motions, loads, g: float = 9.81) -> dict:
    """Estimated relative discretisation error of every reported response.

    The error estimate (``error()``) relative to max(|H|, 0.1 max |H|), the
    maximum taken over the judged frequencies (:func:`judged_frequencies`).

    Returns
    -------
    dict: 'cut/component' and 'motion/mode' to {'worst', 'median',
    'wavelength_worst' (m), 'max' (the largest |H| over the judged frequencies)}
    """
    ok = judged_frequencies(omega, stations, resonances, g)
    lam = wavelength(np.asarray(omega), g)
    items = [(f"{c.name}/{k}", loads.total(c.name, k), loads.error(c.name, k)) for c in loads.cuts for k in COMPONENTS]
    items += [(f"motion/{m}", motions[m], motions.error(m)) for m in motions.modes]
    out = {}
    if not ok.any():
        return out
    for name, h, e in items:
        a = np.abs(h[ok])
        rel = e[ok] / np.maximum(a, 0.1 * max(a.max(), 1e-300))
        i = int(np.argmax(rel))
        out[name] = {"worst": float(rel[i]), "median": float(np.median(rel)), "wavelength_worst": float(lam[ok][i]),
                     "max": float(a.max())}
    return out


#: The estimate's median ratio to the actual error where it is tightest (issue 25): at the roll resonance
#: of SWATH CVA, the loads and the sway, heave and roll estimates were 1.52-1.67 times the error against
#: 4x panels (median 1.6; elsewhere 2.9-3.7, tests/test_error_estimate.py); the pitch and yaw estimate
#: (:func:`moment_mode_errors`) a median 3.1-4.0 times (2.35 at that resonance).
EXPECTED_RATIO = 1.6
EXPECTED_RATIO_MOMENT_MODES = 2.35

#: A response whose largest value is below this share of its scale is numerical noise and is not judged:
#: pitch and yaw (rad/m) times the half length against the largest heave and sway (m/m) -- e.g. the yaw
#: of a fore-aft symmetric catamaran in beam seas, 1e-7 rad/m, which halves with every panel refinement.
NEGLIGIBLE = 1e-4


def tolerance_messages(acc: dict, tolerance: float, motions, length: float) -> tuple[list, list]:
    """(warnings, notes): the responses of :func:`estimated_accuracy` whose error may exceed ``tolerance``.

    The estimate is an upper bound (the actual error is below it at 99 % of the measured points), so a
    response is a **warning** only where its expected error, the estimate over its median ratio to the
    actual error where that ratio is smallest (:data:`EXPECTED_RATIO`, :data:`EXPECTED_RATIO_MOMENT_MODES`),
    exceeds the tolerance; where only the bound does, it is a **note**.  Pitch and yaw of negligible size
    (:data:`NEGLIGIBLE`, their largest value over the judged frequencies) are skipped.  Each entry is
    "name worst% at wavelength m".
    """
    warn, note = [], []

    def largest(mode):  # over the judged frequencies where the accuracy has it
        d = acc.get(f"motion/{mode}", {})
        return float(d["max"]) if "max" in d else float(np.abs(motions[mode]).max())

    scale = max(largest(m) for m in ("sway", "heave") if m in motions.modes)
    for name, d in acc.items():
        if d["worst"] <= tolerance:
            continue
        mode = name.split("/", 1)[1] if name.startswith("motion/") else None
        if mode in MOMENT_MODES and largest(mode) * 0.5 * length < NEGLIGIBLE * scale:
            continue
        ratio = EXPECTED_RATIO_MOMENT_MODES if mode in MOMENT_MODES else EXPECTED_RATIO
        text = f"{name} {d['worst']:.1%} at {d['wavelength_worst']:.4g} m"
        (warn if d["worst"] / ratio > tolerance else note).append(text)
    return warn, note
