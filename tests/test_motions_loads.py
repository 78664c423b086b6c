"""Mass model, motions (2D and strip-wise 3D) and free-body cut loads.

Physics checks (theory.md sections 3, 4 and 8):
* the free-body cut balances: the load on P computed from P and from Q agree
  when the motions solve the equations (exact: same discrete sums);
* midpoint symmetry: sway and roll do not enter V2 and M, heave not V3;
* long-wave limits: heave RAO -> 1, sway RAO -> 1 (horizontal orbit), roll
  RAO -> wave slope K A;
* the strip model of a prismatic, fore-aft symmetric hull equals the 2D
  model times the length;
* the 2D restoring matrix is the textbook one (C33 = rho g W,
  C44 = rho g (I_wl + V z_B) - m g z_G).
"""

import numpy as np
import pytest

from swath_fe.hydro import Section, solve
from swath_fe.hydro.shapes import circle_strut
from swath_fe.hydro.strips import solve_stations
from swath_fe.conventions import COMPONENTS, SOURCES
from swath_fe.cut_loads import Cut, cut_loads
from swath_fe.mass import MassConfig, build_ship_mass, section_layout
from swath_fe.motions import solve_2d, solve_strip

RHO, G = 1025.0, 9.81
B = 10.0
H_DECK = 3.0


def omega_of(lam_over_b):
    return np.sqrt(2 * np.pi * G / (np.asarray(lam_over_b, dtype=float) * B))


LAM = np.array([1.2, 2.5, 4.0, 7.0, 12.0, 18.0, 40.0])


@pytest.fixture(scope="module")
def twin2d():
    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=60)
    lay = section_layout([c], sec.area, True)
    ship = build_ship_mass([lay], [0.0], [1.0], MassConfig(z_g=0.3), displacement=RHO * sec.area,
                           x_b=0.0, h=H_DECK)
    sol = solve(sec, omega_of(LAM))
    sm = ship.sections[0]
    return sec, sol, sm, solve_2d(sol, sm)


CUTS = Cut.standard() + Cut.along_deck([1.0, 2.5]) + Cut.along_strut([-0.6, -0.2, 1.5])


def test_free_body_cuts_balance_in_the_2d_model(twin2d):
    sec, sol, sm, mot = twin2d
    loads = cut_loads([sol], [sm], mot, cuts=CUTS, length=1.0)
    scale = np.abs(loads.from_p).max(axis=1, keepdims=True)
    # The same discrete sums on both sides: round-off (measured 1.1e-14).
    assert np.max(np.abs(loads.from_p - loads.from_q) / scale) < 1e-12


def test_cuts_do_not_balance_when_the_motions_are_wrong(twin2d):
    # The check above can fail: perturb the roll motion and it does.
    from dataclasses import replace

    sec, sol, sm, mot = twin2d
    bad = replace(mot, rao=mot.rao * np.array([1.0, 1.0, 1.05]))
    loads = cut_loads([sol], [sm], bad, cuts=CUTS, length=1.0)
    scale = np.abs(loads.from_p).max(axis=1, keepdims=True)
    assert np.max(np.abs(loads.from_p - loads.from_q) / scale) > 1e-3


def test_midpoint_symmetry(twin2d):
    sec, sol, sm, mot = twin2d
    loads = cut_loads([sol], [sm], mot, length=1.0)
    i = loads.index("crossdeck_midpoint")
    per = loads.integrated[i]  # (n_omega, 5, 3)
    scale = np.abs(per).max()
    V2, V3, M = (COMPONENTS.index(c) for c in ("V2", "V3", "M"))
    for s in ("sway", "roll"):
        k = SOURCES.index(s)
        assert np.max(np.abs(per[:, k, [V2, M]])) < 1e-14 * scale  # measured 3e-17
    assert np.max(np.abs(per[:, SOURCES.index("heave"), V3])) < 1e-14 * scale  # measured 0
    # ... and they do enter off the midpoint.
    j = loads.index("crossdeck_strut_junction")
    assert np.max(np.abs(loads.integrated[j][:, SOURCES.index("roll"), M])) > 1e-3 * scale


def test_sources_add_up_to_the_total(twin2d):
    sec, sol, sm, mot = twin2d
    loads = cut_loads([sol], [sm], mot, length=1.0)
    tot = loads.integrated.sum(axis=2)
    assert np.allclose(tot, 0.5 * (loads.from_p + loads.from_q), rtol=1e-12, atol=1e-9 * np.abs(tot).max())


def test_restoring_matrix_is_the_hydrostatic_one(twin2d):
    sec, sol, sm, mot = twin2d
    C = mot.restoring
    W, V = sec.waterline_breadth, sec.area
    m, mz, _ = sm.moments()
    # Polygon values of the panelled contour (the solver's geometry).
    assert C[1, 1] == pytest.approx(RHO * G * W, rel=1e-10)
    # rho g (I_wl + V z_B) from the panels (polygon) against the contour;
    # C44 is a small difference of large terms, so compare the buoyancy part.
    buoy = C[2, 2] + G * mz
    assert buoy == pytest.approx(RHO * G * (sec.waterline_inertia + V * sec.centroid[1]), rel=1e-2)
    # No sway restoring: m g and the buoyancy of the panelled contour cancel
    # to its discretization (the polygon's area against the contour's).
    assert m == pytest.approx(RHO * V, rel=1e-9)
    assert abs(C[0, 2]) < 1e-2 * RHO * G * V


def test_long_wave_limits_of_the_motions():
    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=60)
    lay = section_layout([c], sec.area, True)
    ship = build_ship_mass([lay], [0.0], [1.0], MassConfig(z_g=0.3), displacement=RHO * sec.area, x_b=0.0, h=H_DECK)
    lam = np.array([2e3, 2e4]) * B
    w = np.sqrt(2 * np.pi * G / lam)
    mot = solve_2d(solve(sec, w), ship.sections[0])
    K = w**2 / G
    assert np.abs(mot["heave"]) == pytest.approx([1, 1], abs=2e-3)
    assert np.abs(mot["sway"]) == pytest.approx([1, 1], abs=2e-3)
    ratio = mot["roll"] / (1j * K)  # wave slope i K A at y = 0
    assert ratio[-1] == pytest.approx(1, abs=2e-3)
    assert abs(ratio[-1] - 1) < abs(ratio[0] - 1) + 1e-12


def test_strip_model_of_a_prismatic_hull_equals_the_2d_model_times_length():
    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=48)
    n, L = 6, 30.0
    dx = np.full(n, L / n)
    x = (np.arange(n) + 0.5) * L / n - L / 2
    lays = [section_layout([c], sec.area, True)] * n
    w = omega_of(LAM)
    strips = solve_stations([sec] * n, x, dx, w, workers=1)
    assert strips.n_unique == 1
    ship = build_ship_mass(lays, x, dx, MassConfig(z_g=0.3), displacement=RHO * sec.area * L, x_b=0.0, h=H_DECK)
    m3 = solve_strip(strips, ship)
    m2 = solve_2d(strips.solutions[0], ship.sections[0], length=L)
    # Round-off: measured 3.0e-15 (RAOs), 1.6e-16 (pitch, yaw), 1.5e-16 (loads).
    assert np.max(np.abs(m3.rao[:, :3] - m2.rao)) < 1e-13 * np.abs(m2.rao).max()
    assert np.max(np.abs(m3.rao[:, 3:])) < 1e-13  # no pitch or yaw in beam seas
    l3 = cut_loads(strips.solutions, ship.sections, m3, x=x, dx=dx, cuts=CUTS)
    l2 = cut_loads([strips.solutions[0]], [ship.sections[0]], m2, length=L, cuts=CUTS)
    assert np.max(np.abs(l3.integrated - l2.integrated)) < 1e-13 * np.abs(l2.integrated).max()
    assert np.max(np.abs(l3.from_p - l3.from_q)) < 1e-12 * np.abs(l3.from_p).max()  # measured 2.4e-15
    assert m3.natural_periods["heave"] == pytest.approx(m2.natural_periods["heave"], rel=1e-9)


def test_strip_cuts_balance_on_a_tapered_hull():
    # A hull whose sections differ along x: only the integrated loads
    # balance (each strip passes shear to its neighbours), and they must.
    n = 6
    x = np.linspace(-12.5, 12.5, n)
    dx = np.full(n, 5.0)
    secs, lays = [], []
    for k, xi in enumerate(x):
        r = 1.0 - 0.04 * k
        c = circle_strut(radius=r, strut_thickness=0.5)
        s = Section(c, mirror=True, n_panels=40)
        secs.append(s)
        lays.append(section_layout([c], s.area, True))
    vol = sum(s.area for s in secs) * 5.0
    ship = build_ship_mass(lays, x, dx, MassConfig(z_g=0.5), displacement=RHO * vol, x_b=0.0, h=H_DECK)
    strips = solve_stations(secs, x, dx, omega_of([2.5, 7.0, 18.0]), workers=1)
    mot = solve_strip(strips, ship)
    assert np.max(np.abs(mot.rao[:, 3:])) > 1e-6  # pitch/yaw couple in
    loads = cut_loads(strips.solutions, ship.sections, mot, x=x, dx=dx, cuts=Cut.standard(junction_y=3.75))
    scale = np.abs(loads.from_p).max(axis=1, keepdims=True)
    assert np.max(np.abs(loads.from_p - loads.from_q) / scale) < 1e-12  # measured 1.0e-14


@pytest.mark.parametrize(
    "kw,match",
    [
        (dict(total_mass=1.2), r"differs from the displacement .* by \+20\.00%"),
        (dict(z_g=float("nan")), r"mass\.z_g must be finite, got nan"),
        (dict(total_mass=-1.0), r"mass\.total_mass must be > 0 kg"),
        (dict(z_g=50.0), r"mass\.z_g = 50\.0 m .*outside \[0, 1\]"),
        (dict(strut_fraction=1.5), r"mass\.strut_fraction must be in \[0, 1\], got 1\.5"),
    ],
)
def test_mass_model_errors(kw, match):
    c = circle_strut()
    sec = Section(c, mirror=True)
    lay = section_layout([c], sec.area, True)
    disp = RHO * sec.area
    base = dict(z_g=0.3)
    if "total_mass" in kw:
        kw = dict(kw, total_mass=kw["total_mass"] * disp)
    base.update(kw)
    with pytest.raises(ValueError, match=match):
        build_ship_mass([lay], [0.0], [1.0], MassConfig(**base), displacement=disp, x_b=0.0, h=H_DECK, source="test.toml")


def test_mass_mismatch_can_be_allowed():
    c = circle_strut()
    sec = Section(c, mirror=True)
    lay = section_layout([c], sec.area, True)
    disp = RHO * sec.area
    ship = build_ship_mass([lay], [0.0], [1.0], MassConfig(z_g=0.3, total_mass=1.2 * disp, allow_mass_mismatch=True),
                           displacement=disp, x_b=0.0, h=H_DECK)
    assert ship.total_mass == pytest.approx(1.2 * disp)


def test_mass_split_reproduces_z_g_and_roll_radius():
    c = circle_strut()
    sec = Section(c, mirror=True)
    lay = section_layout([c], sec.area, True)
    disp = RHO * sec.area
    ship = build_ship_mass([lay], [0.0], [1.0], MassConfig(z_g=0.3), displacement=disp, x_b=0.0, h=H_DECK)
    assert ship.z_g == pytest.approx(0.3, abs=1e-12)
    k = np.sqrt(ship.inertia_cg[0] / ship.total_mass)
    ship2 = build_ship_mass([lay], [0.0], [1.0], MassConfig(z_g=0.3, radius_of_gyration_roll=1.02 * k),
                            displacement=disp, x_b=0.0, h=H_DECK)
    assert np.sqrt(ship2.inertia_cg[0] / ship2.total_mass) == pytest.approx(1.02 * k, rel=1e-10)
    assert ship2.z_g == pytest.approx(0.3, abs=1e-12)
