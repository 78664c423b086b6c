"""The report's 2D model: the midship section with the ship's mass and restoring.

Curphey & Lee (1977) predict the loads from one section's 2D equations of
motion.  Here that section is the MIDSHIP section (the station nearest the
centre of flotation among the stations whose area is within 2 % of the
largest: the parallel middle body of a SWATH), and its per-unit-length
model is made consistent with the ship:

* length L_2d = V / A_mid (displaced volume over the midship section's area,
  the "displacement-preserving" length): the added mass A_33 L_2d of the
  midship section then approximates the strip sum of the hull's added mass,
  which scales with the sections' areas;
* mass per unit length Delta / L_2d (= rho A_mid, the section's displaced
  mass: the section floats);
* restoring per unit length rho g A_wp / L_2d: the ship's waterplane area
  (both struts) over the same length.  The midship section's own waterline
  breadth W_mid would give rho g W_mid, which for a SWATH (whose struts are
  widest amidships and whose hull runs beyond the struts) is 19-50 % too
  large; the waterline breadth is therefore scaled by
  kappa = A_wp / (L_2d W_mid).

The scaling is carried by a virtual waterplane: on each strut (demihull) a
horizontal pseudo-panel just below the waterline, centred on its waterline,
of breadth |kappa - 1| b and normal up (kappa > 1) or down (kappa < 1).  It
carries the hydrostatic pressure -rho g (xi3 + y xi4) and the incident-wave
pressure rho g e^{i K y} (so that the long-wave heave RAO stays 1) and no
radiation or diffraction pressure, and it is part of the section's contour
segments and panels, so the equations of motion, the free-body cuts (which
still balance exactly) and the hydrostatic moments all see the same
waterplane.  The hydrodynamic coefficients (added mass, damping, diffraction)
are the midship section's own.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .cut_loads import cut_loads
from .roll_damping import damp_2d

PSEUDO_BODY = -1  # body index of the virtual-waterplane panels
DEPTH = 1e-6  # m below the waterline: the pseudo-panels belong to the strut below a waterline cut
AREA_BAND = 0.02  # stations within 2 % of the largest area count as "largest"


def midship_index(stations, x_ref: float) -> int:
    """Index of the midship station: nearest ``x_ref`` (the LCF, m) among the
    stations whose area is within ``AREA_BAND`` of the largest."""
    areas = np.array([s.area for s in stations])
    xs = np.array([s.x for s in stations])
    cand = np.flatnonzero(areas >= (1 - AREA_BAND) * areas.max())
    return int(cand[np.argmin(np.abs(xs[cand] - x_ref))])


def waterline_intervals(sol) -> list:
    """[(y0, y1), ...]: the section's waterline intervals (one per strut), m."""
    pan = sol.panels
    keep = pan.body >= 0
    ends = np.concatenate([pan.start[keep], pan.end[keep]])
    y = np.unique(np.round(ends[np.abs(ends[:, 1]) < 1e-9, 0], 9))
    if y.size % 2:
        raise ValueError(f"2D model: odd number of waterline points {y.tolist()} on the midship section")
    return [(float(y[i]), float(y[i + 1])) for i in range(0, y.size, 2)]


def effective_waterplane(sol, kappa: float):
    """A copy of ``sol`` whose waterline breadth is scaled by ``kappa`` (see the module docstring).

    Returns
    -------
    SectionSolution with len(intervals) pseudo-panels appended (body index
    ``PSEUDO_BODY``); pressures of the incident wave on them, zero for the
    other potentials; excitation and Froude-Krylov forces updated with their
    panel sums; contour segments extended.
    """
    kappa = float(kappa)
    if not np.isfinite(kappa) or kappa <= 0:
        raise ValueError(f"2D model: waterplane scale kappa must be > 0, got {kappa!r}")
    if abs(kappa - 1.0) < 1e-12:
        return sol
    iv = waterline_intervals(sol)
    if not iv:
        return sol
    up = kappa > 1
    a, b = [], []
    for y0, y1 in iv:
        yc, half = 0.5 * (y0 + y1), 0.5 * abs(kappa - 1.0) * (y1 - y0)
        lo, hi = np.array([yc - half, -DEPTH]), np.array([yc + half, -DEPTH])
        # left normal of (start -> end) points into the body: +z for lo -> hi
        a.append(lo if up else hi)
        b.append(hi if up else lo)
    a, b = np.array(a), np.array(b)
    d = b - a
    L = np.hypot(d[:, 0], d[:, 1])
    nrm = np.column_stack([-d[:, 1], d[:, 0]]) / L[:, None]
    mid = 0.5 * (a + b)
    pan = sol.panels
    new_pan = replace(
        pan,
        start=np.vstack([pan.start, a]), end=np.vstack([pan.end, b]), midpoints=np.vstack([pan.midpoints, mid]),
        normals=np.vstack([pan.normals, nrm]), lengths=np.concatenate([pan.lengths, L]),
        body=np.concatenate([pan.body, np.full(L.size, PSEUDO_BODY)]),
        positive_side=np.concatenate([pan.positive_side, mid[:, 0] > 0]),
    )
    K = sol.wavenumber
    pI = sol.rho * sol.g * np.exp(K[:, None] * mid[None, :, 1] + 1j * K[:, None] * mid[None, :, 0])  # (n_omega, n_new)
    extra = np.zeros((sol.omega.size, 5, L.size), dtype=complex)
    extra[:, 0, :] = pI
    gen = np.column_stack([nrm[:, 0], nrm[:, 1], mid[:, 0] * nrm[:, 1] - mid[:, 1] * nrm[:, 0]]) * L[:, None]
    dF = pI @ gen  # (n_omega, 3)
    sa, sb = sol.segments
    levels = getattr(sol, "levels", None)
    extra_kw = {}
    if levels:
        # Richardson levels: the cut loads combine the levels' own panels,
        # so each level gets the same virtual waterplane (the same dF on both)
        extra_kw["levels"] = tuple(effective_waterplane(lv, kappa) for lv in levels)
    return replace(
        sol, **extra_kw, panels=new_pan, pressure=np.concatenate([sol.pressure, extra], axis=2),
        excitation=sol.excitation + dF, excitation_haskind=sol.excitation_haskind + dF,
        froude_krylov=sol.froude_krylov + dF,
        segments=(np.vstack([sa, a]), np.vstack([sb, b])),
        options={**sol.options, "waterplane_scale": kappa},
    )


def model_inputs(station, sol, sm, *, volume: float, displacement: float, waterplane_area: float):
    """The 2D model's section solution, section mass, length and waterplane scale.

    Parameters
    ----------
    station : Station (the midship one);  sol : SectionSolution;  sm : SectionMass
    volume : float, m^3; displacement : float, kg; waterplane_area : float, m^2 (3D hydrostatics)

    Returns
    -------
    (SectionSolution with the virtual waterplane, SectionMass scaled to
    Delta / L_2d, L_2d in m, kappa)
    """
    length = float(volume / station.area)
    w_mid = sum(y1 - y0 for y0, y1 in waterline_intervals(sol))
    kappa = float(waterplane_area / (length * w_mid)) if w_mid > 0 else 1.0
    f = (displacement / length) / sm.total
    sm2 = replace(sm, hull=sm.hull * f, strut=sm.strut * f, deck=sm.deck * f)
    return effective_waterplane(sol, kappa), sm2, length, kappa


def model_2d(stations, strips, ship, hydro, rep, settings, *, spectrum_values=None):
    """The report's 2D model (:mod:`swath_fe.model2d`): the midship section
    ``rep`` with the ship's mass Delta / L_2d and restoring rho g A_wp / L_2d
    per unit length, L_2d = V / A_mid, and the viscous roll damping.

    Returns
    -------
    (Motions, CutLoads, Linearisation or None, kappa): kappa is the
    waterline-breadth scale A_wp / (L_2d W_mid)
    """
    sol2, sm2, length_eq, kappa = model_inputs(stations[rep], strips.solutions[rep], ship.sections[rep],
                                               volume=hydro.volume, displacement=ship.total_mass,
                                               waterplane_area=hydro.waterplane_area)
    ds, mot2, lin2 = damp_2d(sol2, sm2, settings.roll_damping, length=length_eq, spectrum_values=spectrum_values)
    loads2 = cut_loads([ds], [sm2], mot2, length=length_eq, cuts=settings.cuts)
    return mot2, loads2, lin2, kappa
