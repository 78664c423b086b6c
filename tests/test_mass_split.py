"""The mass split (swath_fe.mass) and what it does to the off-midpoint loads.

References:
* DTNSRDC 77-0061 (Curphey & Lee 1977), "Formulation of off-centerline
  loads": the mass per unit length is uniform along the cross deck (m_d) and
  along the strut (m_s), the main-hull mass sits on the main hull's
  centreline; the report gives no split.  The default closure here is
  m_s = m_d (``mass.strut_deck_mass_ratio = 1``) with z_G matched.
* theory.md section 4: the free-body cut with the weight in body axes
  (-g xi4 in y per unit mass).  The report's Tables 1-3 carry the deck and
  strut masses' inertia along the cross deck and strut (omega^2 m terms)
  but not the heel of their weight.
* The report's text on Fig. 13 (SWATH 4): "On the strut, the moment is
  reduced; however, the secondary peak remains unchanged."

The closed forms below are derived from the section's own line masses:
hull and strut on y = b, the deck uniform over |y| < b at z = h, so the
half-section's centre of mass is at y = b (1 - f_deck / 2); and between the
deck cut at the strut centreline (b, h) and the strut cut at the waterline
(b, 0) only the dry strut (0 < z < h) changes sides, so (the midpoint V2
having no roll part by symmetry)

    M(b, 0) - M(b, h) = -h V2(b, h) + sum over the dry strut of z f_y,

whose roll part is xi4 [m_d b h (g + omega^2 h) + m_s h^2 (g / 2 + omega^2 h / 3)]:
the weight heel (g) and the inertia (omega^2) of the deck between the
midpoint and the strut and of the strut above the waterline.  At the roll
resonance omega^2 h / g is small, so the drop is the weight heel, the term
the report's tables leave out.
"""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from swath_fe.hydro import Section, solve
from swath_fe.hydro.shapes import circle_strut, rectangle
from swath_fe.cut_loads import Cut, cut_loads
from swath_fe.mass import DEFAULT_STRUT_DECK_MASS_RATIO, MassConfig, build_ship_mass, section_layout
from swath_fe.motions import solve_2d

RHO, G = 1025.0, 9.81
H = 3.0  # cross-deck neutral axis height, m
Z_G = 0.3
EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
# 2 to 40 overall beams of the benchmark twin (B_m = 8.6 m), the roll
# resonance region included
OMEGA = np.sqrt(2 * np.pi * G / (np.array([2.0, 4.0, 8.0, 14.0, 20.0, 30.0, 40.0]) * 8.6))


def _one_station(contour, mass_cfg):
    sec = Section(contour, mirror=True, n_panels=60)
    lay = section_layout([contour], sec.area, True)
    ship = build_ship_mass([lay], [0.0], [1.0], mass_cfg, displacement=RHO * sec.area, x_b=0.0, h=H)
    return sec, lay, ship


@pytest.fixture(scope="module")
def twin_solution():
    sec = Section(circle_strut(), mirror=True, n_panels=60)
    return solve(sec, OMEGA)


@pytest.mark.parametrize("ratio", [0.25, DEFAULT_STRUT_DECK_MASS_RATIO, 4.0])
def test_default_split_closed_form(ratio):
    # benchmark twin: circular hulls r = 1 m at (+-4, -2) m, 0.6 m struts
    sec, lay, ship = _one_station(circle_strut(), MassConfig(z_g=Z_G, strut_deck_mass_ratio=ratio))
    sm = ship.sections[0]
    b, zb, zh = lay.strut_y, lay.strut_bottom, lay.hull_centre[1]
    Ls = H - zb
    assert b == pytest.approx(4.0) and lay.hull_centre[0] == pytest.approx(4.0, abs=1e-9)
    # the closure itself: strut mass per unit height = ratio x deck mass per unit span
    assert sm.strut == pytest.approx(ratio * sm.deck, rel=1e-12)
    # z_G = (1 - f_s - f_d) z_h + f_s (z_b + h) / 2 + f_d h with f_s = ratio f_d L_s / b
    fd = (Z_G - zh) / (ratio * Ls / b * (0.5 * (zb + H) - zh) + H - zh)
    assert ship.deck_fraction == pytest.approx(fd, rel=1e-10)
    assert ship.strut_fraction == pytest.approx(ratio * fd * Ls / b, rel=1e-10)
    assert ship.z_g == pytest.approx(Z_G, abs=1e-12)
    assert sm.total == pytest.approx(RHO * sec.area, rel=1e-12)
    # the half-section's centre of mass (the report's y-bar of Eq. 3)
    y, z, m = sm.elements()
    port = y > 0
    assert np.sum(m[port] * y[port]) / np.sum(m[port]) == pytest.approx(b * (1 - fd / 2), rel=1e-12)


def test_explicit_fractions_and_roll_radius_still_rule():
    _, _, ship = _one_station(circle_strut(), MassConfig(z_g=Z_G, strut_fraction=0.1, deck_fraction=0.3))
    assert (ship.strut_fraction, ship.deck_fraction) == pytest.approx((0.1, 0.3), rel=1e-12)
    _, _, base = _one_station(circle_strut(), MassConfig(z_g=Z_G))
    k = 1.01 * np.sqrt(base.inertia_cg[0] / base.total_mass)
    _, _, ship = _one_station(circle_strut(), MassConfig(z_g=Z_G, radius_of_gyration_roll=k))
    assert np.sqrt(ship.inertia_cg[0] / ship.total_mass) == pytest.approx(k, rel=1e-10)
    assert ship.z_g == pytest.approx(Z_G, abs=1e-12)
    with pytest.raises(ValueError, match=r"mass\.strut_deck_mass_ratio must be >= 0, got -1"):
        MassConfig(z_g=Z_G, strut_deck_mass_ratio=-1)


@pytest.mark.parametrize("ratio", [0.0, 1.0, 4.0])
def test_cuts_balance_for_the_split(twin_solution, ratio):
    _, _, ship = _one_station(circle_strut(), MassConfig(z_g=Z_G, strut_deck_mass_ratio=ratio))
    sm = ship.sections[0]
    mot = solve_2d(twin_solution, sm)
    cuts = Cut.standard() + Cut.along_deck([1.0, 2.5, 4.0]) + Cut.along_strut([-0.6, 1.5])
    loads = cut_loads([twin_solution], [sm], mot, cuts=cuts, length=1.0)
    scale = np.abs(loads.from_p).max(axis=1, keepdims=True)
    assert np.max(np.abs(loads.from_p - loads.from_q) / scale) < 1e-12  # round-off (measured ~1e-14)


@pytest.mark.parametrize("ratio", [0.0, 1.0, 4.0])
def test_junction_to_waterline_roll_moment_is_the_dry_structure(twin_solution, ratio):
    _, lay, ship = _one_station(circle_strut(), MassConfig(z_g=Z_G, strut_deck_mass_ratio=ratio))
    sm = ship.sections[0]
    b = lay.strut_y
    mot = solve_2d(twin_solution, sm)
    cuts = (Cut("deck_at_strut", "deck", b), Cut("strut_waterline", "strut", 0.0))
    w2 = OMEGA**2
    xi4 = mot["roll"]
    for gravity, g in ((True, G), (False, 0.0)):
        loads = cut_loads([twin_solution], [sm], mot, cuts=cuts, length=1.0, body_axes_gravity=gravity)
        drop = loads.by_source("strut_waterline", "M")["roll"] - loads.by_source("deck_at_strut", "M")["roll"]
        expect = xi4 * (sm.deck * b * H * (g + w2 * H) + sm.strut * H**2 * (g / 2 + w2 * H / 3))
        scale = np.abs(loads.by_source("deck_at_strut", "M")["roll"])
        assert np.max(np.abs(drop - expect) / scale) < 1e-9  # measured ~1e-13


def test_catamaran_stations_have_no_strut_and_match_z_g():
    # wall-sided demihulls, 2 m beam, 1.5 m draft, centred on y = +-4 m
    c = rectangle(2.0, 1.5, y0=4.0)
    sec, lay, ship = _one_station(c, MassConfig(z_g=Z_G))
    assert lay.pierces and lay.strut_y is None and lay.waterline_y == pytest.approx(4.0)
    assert lay.hull_centre == pytest.approx((4.0, -0.75), abs=1e-12)
    sm = ship.sections[0]
    assert sm.strut == 0 and ship.strut_fraction == 0
    # hull lump at z_h = -0.75 m, deck at h: z_G = (1 - f_d) z_h + f_d h
    fd = (Z_G + 0.75) / (H + 0.75)
    assert ship.deck_fraction == pytest.approx(fd, rel=1e-12)
    assert sm.deck_half_span == pytest.approx(4.0)
    y, z, m = sm.elements()
    port = y > 0
    assert np.sum(m[port] * y[port]) / np.sum(m[port]) == pytest.approx(4.0 * (1 - fd / 2), rel=1e-12)
    # the free-body cuts balance on the catamaran section too
    sol = solve(sec, OMEGA)
    mot = solve_2d(sol, sm)
    loads = cut_loads([sol], [sm], mot, cuts=Cut.standard() + Cut.along_deck([2.0]), length=1.0)
    scale = np.abs(loads.from_p).max(axis=1, keepdims=True)
    assert np.max(np.abs(loads.from_p - loads.from_q) / scale) < 1e-12
    with pytest.raises(ValueError, match=r"mass\.radius_of_gyration_roll = 3\.0 m cannot be matched: the demihulls "
                                         r"have no strut"):
        _one_station(c, MassConfig(z_g=Z_G, radius_of_gyration_roll=3.0))


def test_catamaran_example_analyses():
    # examples/catamaran.toml failed in the mass split before ("no
    # surface-piercing station"); a coarse run of the same config
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example

    w = np.array([0.6, 1.1, 1.6])
    hull, st, mc, cfg = load_example(EXAMPLES / "catamaran.toml", omega=w, adapt=False, n_stations=12, workers=1)
    a = analyse(hull, st, mc, source="catamaran.toml")
    assert a.mass.strut_fraction == 0 and 0 < a.mass.deck_fraction < 1
    assert a.mass.z_g == pytest.approx(cfg["mass"]["z_g"], abs=1e-9)
    ld = a.loads
    assert np.all(np.isfinite(ld.integrated))
    assert np.max(np.abs(ld.from_p - ld.from_q)) < 1e-7 * np.abs(ld.from_p).max()  # measured 8e-9


@pytest.mark.slow
def test_catamaran_example_runs_end_to_end(tmp_path):
    import subprocess
    import sys

    out = tmp_path / "cat"
    r = subprocess.run([sys.executable, "-m", "swath_fe.cli", "run", str(EXAMPLES / "catamaran.toml"), "--out", str(out)],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    assert (out / "summary.json").is_file() and (out / "results.h5").is_file()
    assert "mass split: strut 0.000" in r.stdout
