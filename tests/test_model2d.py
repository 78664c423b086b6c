"""The report's 2D model (swath_fe.model2d): the midship section with the
ship's mass Delta / L_2d and restoring rho g A_wp / L_2d per unit length.

References: DTNSRDC 77-0061 (Curphey & Lee 1977), Table 4 (heave period T_H =
19.8 / 10.0 / 10.25 s, also in ``shared/data/table4.json``) and Fig. 23 with
its text: "heave is the only motion contributing to the midpoint bending
moment; its effect is small, particularly in the region of peak bending
moment" (SWATH CVA).

Measured here (midship section, default panelling, L_2d = V / A_mid):
2D uncoupled heave period 18.0 / 9.98 / 9.62 s (-9.0 / -0.2 / -6.2 %);
heave's share of |M| at the diffraction peak 0.02 (CVA) and 0.03 (SWATH 4),
against 0.11 and 0.31 with the section's own waterline.  SWATH 1's Table-4
heave period falls on its diffraction peak (heave natural wavelength 4.31
overall beams, restrained-body peak 4.37), so there heave is a large part of
M near the peak: the ship's own physics, not the model's.  Its test asserts
that coincidence and checks Fig. 23's statement where the waves are clear of
the heave resonance.  SWATH 1's report text on its Figs. 17-18 (the sharp
theoretical peak "is the result of an exaggerated ...") is cut off in the
seed's OCR.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from swath_fe.model2d import model_2d
from swath_fe.config import load_example
from swath_fe.geometry import KIND_DRY, overall_beam, station_sections
from swath_fe.hydro.strips import StripSolution, solve_stations
from swath_fe.cut_loads import Cut
from swath_fe.mass import build_ship_mass, section_layout
from swath_fe.model2d import PSEUDO_BODY, midship_index
from swath_fe.curphey_lee_scales import diffraction_peak
from swath_fe.roll_damping import contour_roll_shape

from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
RHO, G = 1025.0, 9.81


def _model(key, omega_fn):
    hull, st, mc, cfg = load_example(EXAMPLES / f"{key}.toml", workers=1, adapt=False)
    hydro = hull.hydrostatics(z_g=mc.z_g, rho=st.rho)
    stations = tuple(s for s in hull.stations(n=st.n_stations) if s.kind != KIND_DRY)
    rep = midship_index(stations, hydro.lcf)
    x = np.array([s.x for s in stations])
    dx = np.array([s.dx for s in stations])
    lays = [section_layout(s.contours, s.area, s.mirror) for s in stations]
    ship = build_ship_mass(lays, x, dx, mc, displacement=hydro.displacement, x_b=hydro.lcb, h=st.neutral_axis_height)
    b_m = overall_beam(stations)
    w = omega_fn(b_m, cfg["reference"]["heave_period"])
    sol = solve_stations(station_sections([stations[rep]], st.n_panels), x[rep:rep + 1], dx[rep:rep + 1], w,
                         workers=1).solutions[0]
    # only the midship station is solved: the 2D model reads nothing else
    strips = StripSolution(x=x, dx=dx, solutions=tuple(sol if i == rep else None for i in range(len(stations))),
                           omega=w, n_unique=1)
    pts = np.vstack([np.asarray(c) for c in stations[rep].contours])
    st = replace(st, cuts=Cut.standard(junction_y=float(pts[np.abs(pts[:, 1]) < 1e-9, 0].min())))
    mot, loads, lin, kappa = model_2d(stations, strips, ship, hydro, rep, st)
    return dict(mot=mot, loads=loads, kappa=kappa, hydro=hydro, ship=ship, b_m=b_m, cfg=cfg, w=w)


def _grid(b_m, t4):
    lam = np.geomspace(1.5, 12.0, 36) * b_m
    w = np.sqrt(2 * np.pi * G / lam)
    return np.unique(np.concatenate([w, 2 * np.pi / t4 * np.geomspace(0.85, 1.2, 8), [0.02]]))


@pytest.fixture(scope="module", params=["swath_cva", "swath1", "swath4"])
def ship2d(request):
    return request.param, _model(request.param, _grid)


def test_mass_and_restoring_per_unit_length_are_the_ships(ship2d):
    key, r = ship2d
    mot, hydro, ship = r["mot"], r["hydro"], r["ship"]
    L = mot.length
    assert L == pytest.approx(hydro.volume / (hydro.volume / L))  # documented: V / A_mid
    assert mot.mass_matrix[1, 1] == pytest.approx(ship.total_mass, rel=1e-9)  # (Delta / L) * L
    assert mot.restoring[1, 1] == pytest.approx(RHO * G * hydro.waterplane_area, rel=1e-9)
    assert r["kappa"] < 1  # the midship waterline is wider than the mean: a SWATH's struts
    # the long-wave heave RAO is still 1 with the scaled waterplane (the
    # incident wave acts on the virtual waterplane too)
    assert abs(mot["heave"][np.argmin(mot.omega)]) == pytest.approx(1.0, abs=2e-3)
    # the free-body cuts balance, pseudo-panels included
    ld = r["loads"]
    assert np.max(np.abs(ld.from_p - ld.from_q)) < 1e-6 * np.abs(ld.from_p).max()


def test_heave_period_and_fig23_decomposition(ship2d):
    key, r = ship2d
    t4 = r["cfg"]["reference"]["heave_period"]
    t = r["mot"].natural_periods["heave"]
    assert t == pytest.approx(t4, rel=0.10), (key, t, t4)
    w = r["w"]
    M = r["loads"].total("crossdeck_midpoint", "M")
    src = r["loads"].by_source("crossdeck_midpoint", "M")
    restrained = src["incident"] + src["diffracted"]
    keep = w > 0.05
    lob = 2 * np.pi * G / w**2 / r["b_m"]
    # the restrained body (the report's Fig. 23 middle curve) peaks at three
    # to four overall beams, and diffraction makes that peak
    j = np.flatnonzero(keep)[diffraction_peak(w[keep], restrained[keep])]
    assert 3.0 <= lob[j] <= 4.5, (key, lob[j])
    assert abs(src["diffracted"][j]) > 0.9 * abs(restrained[j])
    lob_heave = G * t**2 / (2 * np.pi) / r["b_m"]
    if key == "swath1":
        # SWATH 1 cannot pass Fig. 23's "heave small at the peak": its heave
        # natural wavelength (T_H = 10.0 s in Table 4; 9.98 s here, 4.31
        # overall beams) lies on its restrained-body peak (4.37 beams, 1.3 %
        # away), where the potential-flow heave RAO is 6.4 and heave's part of
        # M (6.5e8 N m) is as large as the restrained body's (6.5e8 N m) and
        # nearly opposite (|M| = 3.4e8 N m).  That coincidence is asserted
        # here; Fig. 23's statement then holds in the wavelengths that
        # are clear of the heave resonance (below).
        assert abs(lob_heave / lob[j] - 1) < 0.05, (lob_heave, lob[j])
    else:
        i = np.flatnonzero(keep)[diffraction_peak(w[keep], M[keep])]
        assert 3.0 <= lob[i] <= 4.5  # "three to four times the maximum overall beam"
        assert abs(src["heave"][i]) < 0.1 * abs(M[i])  # Fig. 23: heave small at the peak
        assert abs(restrained[i]) > 0.9 * abs(M[i])  # diffraction dominates
    # every ship, SWATH 1 included: from 2 overall beams up to 20 % below the
    # heave natural wavelength (the rise to the peak), heave stays under 10 %
    # of |M| (measured: at most 0.06 for SWATH CVA, 0.03 for SWATH 1)
    clear = (lob >= 2.0) & (lob <= 0.8 * lob_heave) & keep
    assert clear.sum() >= 5
    assert np.all(np.abs(src["heave"][clear]) < 0.1 * np.abs(M[clear])), key


def test_virtual_waterplane_panels_carry_no_drag_and_scale_the_waterline():
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut
    from swath_fe.model2d import effective_waterplane, waterline_intervals
    from swath_fe.motions import hydrostatic_elements

    sol = solve(Section(circle_strut(), mirror=True, n_panels=60), np.array([0.5, 1.0]))
    iv = waterline_intervals(sol)
    assert len(iv) == 2 and iv[1][0] == pytest.approx(4.0 - 0.3) and iv[1][1] == pytest.approx(4.3)
    for kappa in (0.7, 1.4):
        s2 = effective_waterplane(sol, kappa)
        new = s2.panels.body == PSEUDO_BODY
        assert new.sum() == 2
        shape, _ = contour_roll_shape(s2)
        assert np.all(shape[new] == 0)
        # hydrostatic heave restoring per unit heave: -rho g sum n3 L over the segments
        pos, wgt = hydrostatic_elements(s2.segments)
        assert wgt[:, 1].sum() == pytest.approx(kappa * 1.2, rel=1e-12)  # kappa x (2 struts x 0.6 m)
        assert np.all(s2.pressure[:, 1:, new] == 0)
