"""The section in oblique waves (swath_fe.hydro.oblique): the exact problem of a
long cylinder, phi(y, z) exp(i K x cos beta), with the oblique-wave Green
function (docs/theory/oblique.md).

References: the beam-sea solver (swath_fe.hydro.solve) at 90 deg; the
symmetries of a section symmetric about its centreplane (y -> -y takes beta
to -beta; kx enters the problem as kx^2 only, so beta and 180 - beta give the
same section problem; the incident wave's y-dependence exp(i K y sin beta)
makes sway and roll vanish as sin beta at head and following seas); the
Haskind relation, which holds for the exact oblique problem with the
radiation potentials of the same kx (both solve the same modified Helmholtz
problem, so Green's identity pairs them); and Capytaine 3D at mid-length of a
480 m prismatic twin (tests/reference/oblique_long_twin.py).
"""

import json
from pathlib import Path

import numpy as np
import pytest

from swath_fe.hydro import Section, solve
from swath_fe.hydro.oblique import solve_oblique
from swath_fe.hydro.shapes import circle, circle_strut, half_circle, rectangle

G = 9.81
REF = Path(__file__).parent / "reference"


def omega_of(lam_over_b, b=10.0):
    return np.sqrt(2 * np.pi * G / (np.asarray(lam_over_b, dtype=float) * b))


W_TWIN = omega_of([2.5, 4.0, 8.0])


@pytest.fixture(scope="module")
def twin():
    return Section(circle_strut(), mirror=True, n_panels=40)


@pytest.mark.parametrize("removal", [True, False])
def test_beam_sea_equals_the_2d_solver_to_round_off(twin, removal):
    # At 90 deg kx = 0: same panels, Green function, matrices and systems as
    # solve() (the correction is skipped).  Measured: identical (0.0).
    asym = Section([rectangle(1.0, 1.5, y0=-2.0), circle(0.8, 2.0, y0=1.5)], n_panels=30)
    for sec in (twin, asym):
        ref = solve(sec, W_TWIN, richardson=False, irregular_removal=removal)
        ob = solve_oblique(sec, W_TWIN, 90.0, irregular_removal=removal)
        scale = np.abs(ref.pressure).max()
        assert np.max(np.abs(ob.pressure[:, :2] - ref.pressure[:, :2])) <= 1e-12 * scale
        assert np.max(np.abs(ob.excitation - ref.excitation)) <= 1e-12 * np.abs(ref.excitation).max()
        # The oblique radiation potentials at kx = 0 are the 2D ones.
        assert np.max(np.abs(ob.pressure[:, 2:] - ref.pressure[:, 2:])) <= 1e-12 * scale
        assert np.allclose(ob.x_phase([0.0, 50.0]), 1.0)


def test_mirror_and_reverse_headings_of_a_symmetric_section():
    # A half circle, not mirrored (the full contour): y -> -y takes beta to
    # -beta (sway and roll change sign, heave does not); beta and 180 - beta
    # are the same section problem (kx^2), only the x phase differs.
    sec = Section(half_circle(), n_panels=40)
    w = np.array([1.0, 2.0])
    f30 = solve_oblique(sec, w, 30.0)
    f330 = solve_oblique(sec, w, 330.0)
    f150 = solve_oblique(sec, w, 150.0)
    scale = np.abs(f30.excitation).max()
    sign = np.array([-1.0, 1.0, -1.0])
    assert np.max(np.abs(f330.excitation - sign * f30.excitation)) < 1e-9 * scale
    assert np.max(np.abs(f150.excitation - f30.excitation)) < 1e-9 * scale
    assert np.allclose(f150.x_phase([10.0]), np.conj(f30.x_phase([10.0])))


def test_head_and_following_seas_give_no_sway_or_roll(twin):
    # Sway and roll vanish as sin beta toward 0 and 180 deg (the incident
    # wave's odd part is i sin(K y sin beta)): halving beta halves them
    # (measured ratios 0.50-0.51 at 2.5 -> 1.25 deg); heave does not vanish.
    w = omega_of([3.0, 8.0])
    for b0 in (0.0, 180.0):
        f = [solve_oblique(twin, w, b0 + d).excitation for d in (2.5, 1.25)]
        ratio = np.abs(f[1]) / np.abs(f[0])
        assert np.all(np.abs(ratio[:, [0, 2]] - np.sin(np.radians(1.25)) / np.sin(np.radians(2.5))) < 0.03), ratio
        assert np.all(np.abs(f[1][:, 1]) > 0.2 * np.abs(f[0][:, 1]))
    with pytest.raises(ValueError, match="head or following seas"):
        solve_oblique(twin, w, 180.0)
    with pytest.raises(ValueError, match="heading"):
        solve_oblique(twin, w, float("nan"))


@pytest.mark.parametrize("beta", [30.0, 45.0, 60.0, 120.0, 150.0, 300.0])
def test_haskind_at_every_heading(beta):
    # |F_diffraction - F_Haskind| converges at second order with the panels
    # like the beam-sea solver's (measured at 45 deg: heave 1.5e-2 -> 3.9e-3 of
    # its value, sway 2.0e-4 -> 5.5e-5 from 60 to 120 panels per body; here
    # 30 -> 60 relative to the largest modal force).
    errs = []
    for n in (30, 60):
        sec = Section(circle_strut(), mirror=True, n_panels=n)
        o = solve_oblique(sec, W_TWIN, beta)
        scale = np.abs(o.excitation).max(axis=0)
        errs.append(np.max(np.abs(o.excitation - o.excitation_haskind) / scale))
    assert errs[1] < 5e-3
    assert errs[0] / errs[1] > 3.0, errs
