"""Free-body cut loads against closed-form, hand-derived values (theory.md section 4).

The balance and symmetry tests of ``test_motions_loads.py`` cannot see a
wrong moment reference point: moving the point shifts the loads from P and
from Q alike.  Here every standard cut (midpoint, cross-deck/strut junction,
deck cuts at any y, strut cuts above, at and below the waterline) is checked
against loads derived by hand about the documented reference point:

* midpoint and deck cuts at y: (y, h), h the cross-deck neutral axis height;
* strut cuts at z: (y_s, z), y_s the strut centreline.

The case is a twin SWATH section built of rectangles (prismatic), with

* a prescribed linear pressure p = a + b y + c z (complex, different for
  each of the five sources) in place of the solver's pressures, so that the
  pressure resultants follow from the divergence theorem over the port
  demihull's region D below the cut (area and centroid of rectangles) and
  the lid Lambda that closes D (the waterline, or the strut cut):

      int_Gamma p n dl       = -A grad p + (0, int_Lambda p dy),
      int_Gamma p n.u dl     = -A [-b (z_A - z_c) + c (y_A - y_c)]
                               + int_Lambda p (y - y_c) dy,

  with n into the body, u = (-(z - z_c), y - y_c) and Gamma the wetted
  contour of D (the moment of (f_y, f_z) at (y, z) about c is
  (y - y_c) f_z - (z - z_c) f_y = f . u);
* the hydrostatic pressure change -rho g (xi3 + y xi4) (the same formulas);
* a hand-built mass model (point lump, strut and deck line masses) whose
  moments are integrated exactly;
* prescribed motions, so that nothing depends on the solver or on the
  equations of motion.

Then the load that Q exerts on P is V_P = m_P a - F_pressure,P - F_gravity,P
(a = -w^2 e for unit motion e, gravity -g xi4 in y in body axes), and the
averaged (Ogilvie) value the results hold is (V_P - V_Q) / 2 = V_P - V_all / 2.

Tolerance: the library integrates the dynamic pressure by the midpoint rule
on flat panels.  That is exact for the force of a linear pressure; for the
moment the error on a panel of length L is exactly (grad p . t) L^3 / 12
(the moment arm n.u grows at unit rate along the panel), so the test allows
the sum of |grad p| L^3 / 12 over P's panels, plus round-off.
"""

import inspect
from dataclasses import replace

import numpy as np
import pytest

from swath_fe.hydro import Section, solve

# One panel level: the plain discrete problem on the panels the loads
# integrate over (solvers that Richardson-extrapolate by default take
# richardson=False for it).
SINGLE_LEVEL = {"richardson": False} if "richardson" in inspect.signature(solve).parameters else {}
from swath_fe.conventions import SOURCES
from swath_fe.cut_loads import Cut, cut_loads
from swath_fe.mass import SectionMass
from swath_fe.motions import solve_2d

RHO, G = 1025.0, 9.81

# Port demihull of a rectangular SWATH section (m): strut of thickness 0.6
# centred at y = 4 from z = -1 to the waterline, main hull box y 3..5, z -3..-1.
YS, T = 4.0, 0.6
HULL = (3.0, 5.0, -3.0, -1.0)  # y0, y1, z0, z1
STRUT = (YS - T / 2, YS + T / 2, -1.0, 0.0)
H_DECK = 3.0
CONTOUR = np.array([[3.7, 0.0], [3.7, -1.0], [3.0, -1.0], [3.0, -3.0], [5.0, -3.0], [5.0, -1.0],
                    [4.3, -1.0], [4.3, 0.0]])

# Hand-built mass per unit length (kg/m): lump of one main hull at the box
# centre, strut line mass from the hull top to the deck, deck line mass.
M_HULL, M_STRUT, M_DECK = 3000.0, 400.0, 250.0
MASS = SectionMass(hull=M_HULL, hull_centre=(4.0, -2.0), strut=M_STRUT, strut_y=YS, strut_bottom=-1.0,
                   strut_top=H_DECK, deck=M_DECK, deck_half_span=YS, h=H_DECK, twin=True)

OMEGA = np.array([0.6, 1.3])
RAO = np.array([[0.7 + 0.2j, -0.4 + 1.1j, 0.05 - 0.3j],
                [-0.2 + 0.9j, 0.8 - 0.1j, -0.12 + 0.07j]])  # (n_omega, sway/heave/roll), prescribed
# Linear pressure coefficients (a, b, c) per source, complex (Pa, Pa/m, Pa/m).
RNG = np.random.default_rng(1977)
COEF = RNG.normal(size=(len(OMEGA), 5, 3)) + 1j * RNG.normal(size=(len(OMEGA), 5, 3))
COEF *= np.array([1e4, 2e3, 3e3])

DECK_Y = (0.0, 1.0, 2.5, 3.7)  # 3.7: the junction (the strut's inboard waterline face)
STRUT_Z = (-0.6, -0.2, 0.0, 1.5)


# ---------------------------------------------------------------- hand formulas
def pressure_load(coef, rects, lids, c):
    """(f_y, f_z, M about c) of p = a + b y + c z on the wetted contour of the
    region made of ``rects`` (y0, y1, z0, z1) closed by ``lids`` (y0, y1, z);
    normals into the body."""
    a, b, cz = coef
    yc, zc = c
    F = np.zeros(2, dtype=complex)
    M = 0.0 + 0.0j
    for y0, y1, z0, z1 in rects:
        A = (y1 - y0) * (z1 - z0)
        yA, zA = 0.5 * (y0 + y1), 0.5 * (z0 + z1)
        F -= A * np.array([b, cz])
        M -= A * (-b * (zA - zc) + cz * (yA - yc))
    for y0, y1, zl in lids:
        q = a + cz * zl
        d1, d2, d3 = y1 - y0, (y1**2 - y0**2) / 2, (y1**3 - y0**3) / 3
        F[1] += q * d1 + b * d2
        M += q * (d2 - yc * d1) + b * (d3 - yc * d2)
    return np.array([F[0], F[1], M])


def mass_moments(parts):
    """Exact (m, m y, m z, m y^2, m z^2) of point lumps ('pt', y, z, m) and
    line masses ('y', y0, y1, z, mu) along y, ('z', z0, z1, y, mu) along z."""
    out = np.zeros(5)
    for p in parts:
        if p[0] == "pt":
            _, y, z, m = p
            out += m * np.array([1, y, z, y * y, z * z])
        else:
            kind, s0, s1, fixed, mu = p
            if s1 <= s0:
                continue
            L, S1, S2 = s1 - s0, (s1**2 - s0**2) / 2, (s1**3 - s0**3) / 3
            if kind == "y":
                out += mu * np.array([L, S1, fixed * L, S2, fixed**2 * L])
            else:
                out += mu * np.array([L, fixed * L, S1, fixed**2 * L, S2])
    return out


def mode_loads(w, mm, c):
    """(3 modes, 3 comps): inertia -w^2 sum m e plus gravity (roll) of the
    masses with moments mm, about c, per unit motion."""
    m, my, mz, myy, mzz = mm
    yc, zc = c
    out = np.zeros((3, 3))
    out[0] = [-w**2 * m, 0.0, w**2 * (mz - zc * m)]  # sway e = (1, 0)
    out[1] = [0.0, -w**2 * m, -w**2 * (my - yc * m)]  # heave e = (0, 1)
    out[2] = [w**2 * mz, -w**2 * my, -w**2 * (myy - yc * my + mzz - zc * mz)]  # roll e = (-z, y)
    out[2] += [G * m, 0.0, -G * (mz - zc * m)]  # -F_gravity: (m g xi4, 0) at each mass
    return out


def hand_loads(w_index, rects, lids, mass_parts, c):
    """(5 sources, 3 comps): V_P per unit wave amplitude, times the motions."""
    w = OMEGA[w_index]
    coef = COEF[w_index].copy()
    coef[3, 0] += -RHO * G  # hydrostatic change per unit heave: -rho g
    coef[4, 1] += -RHO * G  # per unit roll: -rho g y
    out = np.array([-pressure_load(coef[k], rects, lids, c) for k in range(5)])
    out[2:] += mode_loads(w, mass_moments(mass_parts), c)
    amp = np.concatenate([[1.0, 1.0], RAO[w_index]])
    return out * amp[:, None]


def mirror(rects, lids, parts):
    r = [(-y1, -y0, z0, z1) for y0, y1, z0, z1 in rects]
    lv = [(-y1, -y0, z) for y0, y1, z in lids]
    p = []
    for q in parts:
        if q[0] == "pt":
            p.append(("pt", -q[1], q[2], q[3]))
        elif q[0] == "y":
            p.append(("y", -q[2], -q[1], q[3], q[4]))
        else:
            p.append(("z", q[1], q[2], -q[3], q[4]))
    return r, lv, p


PORT_RECTS = [HULL, STRUT]
PORT_LID = [(STRUT[0], STRUT[1], 0.0)]
HULL_LUMP = ("pt", 4.0, -2.0, M_HULL)
STRUT_LINE = ("z", -1.0, H_DECK, YS, M_STRUT)


def whole_section():
    r, lv, p = mirror(PORT_RECTS, PORT_LID, [HULL_LUMP, STRUT_LINE])
    return PORT_RECTS + r, PORT_LID + lv, [HULL_LUMP, STRUT_LINE] + p + [("y", -YS, YS, H_DECK, M_DECK)]


def port_part(cut):
    """(rects, lids, mass parts, reference point) of P for a cut."""
    if cut.kind in ("midpoint", "deck", "junction"):
        y = 0.0 if cut.kind == "midpoint" else (STRUT[0] if cut.kind == "junction" else cut.value)
        return PORT_RECTS, PORT_LID, [HULL_LUMP, STRUT_LINE, ("y", y, YS, H_DECK, M_DECK)], (y, H_DECK)
    z = cut.value
    if z < 0:
        rects = [HULL, (STRUT[0], STRUT[1], -1.0, z)]
        lids = [(STRUT[0], STRUT[1], z)]
    else:
        rects, lids = PORT_RECTS, PORT_LID
    return rects, lids, [HULL_LUMP, ("z", -1.0, min(z, H_DECK), YS, M_STRUT)], (YS, z)


# ---------------------------------------------------------------- the case
def make_box_case():
    """(solution with the prescribed pressures, motions with the prescribed RAOs)."""
    sec = Section(CONTOUR, mirror=True, n_panels=200)
    sol = solve(sec, OMEGA, **SINGLE_LEVEL)
    pan = sol.panels
    y, z = pan.midpoints.T
    p = COEF[:, :, 0, None] + COEF[:, :, 1, None] * y + COEF[:, :, 2, None] * z
    sol = replace(sol, pressure=p)  # prescribed in place of the solver's
    mot = replace(solve_2d(sol, MASS), rao=RAO)  # prescribed motions
    return sol, mot


@pytest.fixture(scope="module")
def box_case():
    return make_box_case()


CUTS = (Cut.standard() + Cut.along_deck(DECK_Y[1:]) + Cut.along_strut(STRUT_Z))


def test_box_case_geometry_is_what_the_hand_formulas_assume(box_case):
    # The hand values use the rectangles' exact areas and the flat panels'
    # chord midpoints: check the section agrees (area 2 x (4 + 0.6) m^2).
    sol, _ = box_case
    pan = sol.panels
    assert np.allclose(pan.midpoints, 0.5 * (pan.start + pan.end), atol=1e-12)
    assert pan.positive_side.sum() == pan.n // 2
    assert np.all(pan.midpoints[pan.positive_side, 0] > 0)
    sa, sb = sol.segments
    area = 0.5 * np.sum(sa[:, 0] * sb[:, 1] - sb[:, 0] * sa[:, 1])  # normals into the body: CCW
    assert abs(area) == pytest.approx(2 * (4.0 + 0.6), rel=1e-12)
    assert MASS.total == pytest.approx(2 * (M_HULL + M_STRUT * (H_DECK + 1.0)) + 2 * YS * M_DECK, rel=1e-15)


@pytest.mark.parametrize("cut", CUTS, ids=lambda c: c.name)
def test_cut_loads_match_the_hand_values_about_the_documented_point(box_case, cut):
    sol, mot = box_case
    loads = cut_loads([sol], [MASS], mot, cuts=(cut,), length=1.0)
    rects, lids, parts, c = port_part(cut)
    all_r, all_l, all_p = whole_section()
    # Discretisation bound of the moment (module docstring): P's panels.
    pan = sol.panels
    port = pan.positive_side
    if cut.kind == "strut" and cut.value < 0:
        port = port & (np.minimum(pan.start[:, 1], pan.end[:, 1]) < cut.value)
    for iw in range(len(OMEGA)):
        vp = hand_loads(iw, rects, lids, parts, c)
        va = hand_loads(iw, all_r, all_l, all_p, c)
        avg = vp - 0.5 * va
        got = loads.per_length[0, 0, iw]  # (5 sources, 3 comps)
        scale = np.abs(vp).max()
        grad = np.abs(COEF[iw, :, 1:]).max(axis=1) * np.abs(np.concatenate([[1, 1], RAO[iw]]))
        m_tol = grad[:, None] * np.sum(pan.lengths[port] ** 3) / 12 + 1e-11 * scale
        f_tol = 1e-11 * scale
        for k, s in enumerate(SOURCES):
            tol = np.array([f_tol, f_tol, 2 * m_tol[k, 0]])  # averaged: P and the whole section
            err = np.abs(got[k] - avg[k])
            assert np.all(err <= tol), (s, got[k], avg[k], err, tol)
        # ... and the P free body alone (the sum over sources).
        err_p = np.abs(loads.from_p[0, iw] - vp.sum(axis=0))
        assert np.all(err_p <= np.array([f_tol, f_tol, m_tol[:, 0].sum()]) * 5), (loads.from_p[0, iw], vp.sum(axis=0))
    # The moment tolerance is small against what a wrong reference point
    # would change (h V2 at the deck cuts, y_s V3 at the strut cuts).
    assert m_tol.max() < 1e-3 * np.abs(vp[:, :2]).max()


def test_junction_cut_is_the_deck_cut_at_the_inboard_strut_face(box_case):
    sol, mot = box_case
    a = cut_loads([sol], [MASS], mot, cuts=(Cut.standard()[1],), length=1.0)
    b = cut_loads([sol], [MASS], mot, cuts=Cut.along_deck([STRUT[0]]), length=1.0)
    assert np.array_equal(a.per_length, b.per_length)
