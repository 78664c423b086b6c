"""Physics checks of the 2D section solver (theory.md section 8).

Where a check compares coefficients that pass through zero over the band
(the heave damping of a SWATH section vanishes twice), errors are measured
against the largest magnitude of that coefficient over the frequency set:
``scaled error = |x - x_ref| / max_omega |x_ref|``.

The benchmark twin section (issue 2): circular main hulls of radius 1 m,
axis 2 m deep, centres at y = +/-4 m, 0.6 m struts; overall beam B = 10 m.
It has a near-trapped (odd) gap resonance at lambda / B ~ 1.57 with Q ~ 4e3,
which the frequency sets here stay clear of (see test_resonance.py).
"""

import json
from pathlib import Path

import numpy as np
import pytest

from swath_fe.hydro import Section, solve
from swath_fe.hydro.shapes import circle, circle_strut, half_circle, rectangle

import figures_measured as fm

RHO, G = 1025.0, 9.81
REF = Path(__file__).parent / "reference"
B_TWIN = 10.0


def omega_of(lam_over_b, b=B_TWIN):
    return np.sqrt(2 * np.pi * G / (np.asarray(lam_over_b, dtype=float) * b))


# lambda / B from 1 to 20, clear of the gap resonance at 1.57 (its width is
# ~1e-4 of the frequency; 1.45-1.70 keeps its tails below 1e-3).
LAM_TWIN = np.concatenate([np.linspace(1.0, 1.4, 5), np.linspace(1.8, 20.0, 25)])


@pytest.fixture(scope="module")
def twin():
    sec = Section(circle_strut(), mirror=True)
    return sec, solve(sec, omega_of(LAM_TWIN))


@pytest.fixture(scope="module")
def twin_source():
    sec = Section(circle_strut(), mirror=True)
    return sec, solve(sec, omega_of(LAM_TWIN), formulation="source")


def scaled_err(x, ref, axis=0):
    return np.max(np.abs(x - ref), axis=axis) / np.max(np.abs(ref), axis=axis)


# -- symmetry and positivity -----------------------------------------------------


@pytest.mark.parametrize("formulation", ["potential", "source"])
def test_added_mass_and_damping_symmetric_and_damping_positive(formulation):
    w = omega_of([1.2, 2.5, 4, 7, 12, 18])
    asym = []
    for n in (72, 144):
        sec = Section([rectangle(1.0, 1.5, y0=-2.0), circle(0.8, 2.0, y0=1.5)], n_panels=n)
        s = solve(sec, w, formulation=formulation)
        A, Bd = s.added_mass, s.damping
        asym.append(max(np.abs(A - A.transpose(0, 2, 1)).max() / np.abs(A).max(),
                        np.abs(Bd - Bd.transpose(0, 2, 1)).max() / np.abs(Bd).max()))
        lam_min = min(np.linalg.eigvalsh(0.5 * (b + b.T)).min() for b in Bd)
        assert lam_min > -1e-6 * np.abs(Bd).max()
    # Reciprocity holds exactly for the continuous problem; the discrete
    # asymmetry is a discretization error that falls with refinement.
    assert asym[0] < 2e-3
    assert asym[1] < 0.6 * asym[0]


# -- energy, Haskind ---------------------------------------------------------------


def test_damping_equals_radiated_energy_flux(twin):
    _, s = twin
    b = np.diagonal(s.damping, axis1=1, axis2=2)
    bff = np.diagonal(s.damping_far_field, axis1=1, axis2=2)
    # Measured 6.2e-5, 1.4e-4, 1.3e-4 (sway, heave, roll; README: 0.014 %) with
    # the default Richardson-extrapolated solution (one level: 4.1e-4).
    assert np.all(scaled_err(bff, b) < 4.5e-4), scaled_err(bff, b)


def test_diffraction_conserves_energy(twin):
    _, s = twin
    T = 1 + s.diffraction_amplitude[:, 0]
    R = s.diffraction_amplitude[:, 1]
    assert np.max(np.abs(np.abs(T) ** 2 + np.abs(R) ** 2 - 1)) < 3e-3  # measured 1.05e-3 (README 0.11 %)


def test_haskind_equals_direct_exciting_force(twin, twin_source):
    _, s = twin
    # Measured 8.2e-5, 1.1e-4, 1.2e-4 (README: 0.012 %; one level: 3.6e-4).
    assert np.all(scaled_err(s.excitation_haskind, s.excitation) < 4e-4)
    # The report's source formulation converges at first order on the struts
    # (its source strengths carry the interior flow), so at the same panels
    # its two exciting forces agree less closely.
    _, s = twin_source
    assert np.all(scaled_err(s.excitation_haskind, s.excitation) < 3e-2)  # measured 1.8e-2 (heave)


def test_energy_and_haskind_on_single_and_submerged_bodies():
    w = np.sqrt(np.array([0.1, 0.5, 1.0, 1.5, 2.0]) * G)
    for sec in (Section(half_circle()), Section(circle(1.0, 2.0))):
        s = solve(sec, w)
        b = np.diagonal(s.damping, axis1=1, axis2=2)[:, :2]
        bff = np.diagonal(s.damping_far_field, axis1=1, axis2=2)[:, :2]
        # Measured at most 4.1e-5 (energy) and 2.7e-5 (Haskind).
        assert np.all(scaled_err(bff, b) < 1.2e-4)
        assert np.all(scaled_err(s.excitation_haskind[:, :2], s.excitation[:, :2]) < 8e-5)


# -- long-wave limits -----------------------------------------------------------------


def test_long_wave_limits(twin):
    sec = Section(circle_strut(), mirror=True)
    K = np.array([1e-4, 1e-3])
    w = np.sqrt(K * G)
    s = solve(sec, w)
    W, V = sec.waterline_breadth, sec.area
    # Heave: the exciting force tends to the hydrostatic value rho g W.
    assert s.excitation[:, 1] / s.froude_krylov[:, 1] == pytest.approx([1, 1], abs=0.02)
    assert s.froude_krylov[0, 1] / (RHO * G * W) == pytest.approx(1, abs=1e-3)
    # Roll: the Froude-Krylov moment tends to rho g (I_wl + V z_B) times the
    # wave slope i K (the wave surface tilts the waterplane).
    m = RHO * G * (sec.waterline_inertia + V * sec.centroid[1])
    assert (s.froude_krylov[0, 2] / (1j * K[0] * m)).real == pytest.approx(1, abs=0.02)
    # Sway: mass plus added mass times the fluid acceleration -i w^2 (G. I.
    # Taylor's long-wave limit).
    ratio = s.excitation[:, 0] / ((RHO * V + s.added_mass[:, 0, 0]) * (-1j * w**2))
    assert ratio[0] == pytest.approx(1, abs=2e-3)
    assert abs(ratio[0] - 1) < abs(ratio[1] - 1)


# -- exact solution: the half-immersed circle ------------------------------------------


@pytest.mark.parametrize("formulation", ["potential", "source"])
@pytest.mark.parametrize("mode", ["heave", "sway"])
def test_half_immersed_circle_against_ursell_multipoles(formulation, mode):
    # Reference: tests/reference/ursell_circle.py (Ursell 1949 multipole
    # expansion, M = 80 terms, ~1e-6 accurate; see tests/reference/README.md).
    ref = json.loads((REF / f"ursell_circle_{mode}.json").read_text())
    ka = np.array(ref["ka"])
    sel = (ka >= 0.05) & (ka <= 2.5)
    a = 1.0
    w = np.sqrt(ka[sel] * G / a)
    s = solve(Section(half_circle(a)), w, formulation=formulation)
    k = {"sway": 0, "heave": 1}[mode]
    ca = s.added_mass[:, k, k] / (RHO * np.pi * a**2 / 2)
    cb = s.damping[:, k, k] / (RHO * w * np.pi * a**2 / 2)
    # Tolerances: 3x the measured maximum errors over Ka 0.05-2.5 (README).
    # Measured (Ca, Cb) with the default Richardson-extrapolated solution:
    # potential heave 1.05e-4, 8.2e-4; sway 7.1e-4, 1.8e-4;
    # source heave 3.7e-4, 2.9e-3; sway 2.4e-3, 1.05e-3.
    tol = {("potential", "heave"): (3.2e-4, 2.5e-3), ("potential", "sway"): (2.1e-3, 6e-4),
           ("source", "heave"): (1.1e-3, 8.7e-3), ("source", "sway"): (7.3e-3, 3.1e-3)}[formulation, mode]
    assert np.max(np.abs(ca / np.array(ref["added_mass_coefficient"])[sel] - 1)) < tol[0]
    assert np.max(np.abs(cb / np.array(ref["damping_coefficient"])[sel] - 1)) < tol[1]


# -- the symmetry machinery ---------------------------------------------------------------


@pytest.mark.parametrize("formulation", ["potential", "source"])
def test_mirrored_twin_equals_the_two_bodies_solved_as_one(formulation):
    demi = circle_strut()
    image = demi * np.array([-1.0, 1.0])
    w = omega_of([1.2, 2.5, 4.0, 9.0, 18.0])
    s1 = solve(Section(demi, mirror=True), w, formulation=formulation)
    s2 = solve(Section([demi, image]), w, formulation=formulation)
    # Same panels, in the same places (the image contour is panelled in the
    # opposite direction, so compare by position).
    m1, m2 = s1.panels.midpoints, s2.panels.midpoints
    order = np.lexsort((m2[:, 1], m2[:, 0]))[np.argsort(np.lexsort((m1[:, 1], m1[:, 0])))]
    assert np.allclose(m1, m2[order], atol=1e-12)
    for name in ("added_mass", "damping", "excitation", "excitation_haskind", "froude_krylov"):
        a, b = getattr(s1, name), getattr(s2, name)
        # Same discrete problem, so equal to round-off: measured <= 4.8e-14.
        assert np.max(np.abs(a - b)) <= 1e-13 * np.max(np.abs(b)), name
    p1, p2 = s1.pressure, s2.pressure[:, :, order]
    assert np.max(np.abs(p1 - p2)) <= 1e-13 * np.max(np.abs(p2))  # measured 3.2e-14


# -- panel convergence -------------------------------------------------------------------


def _demihull_loads(s):
    """(n_omega, 5, 3): force of each potential's pressure on the y > 0 demihull."""
    return np.stack([s.force(k, s.panels.positive_side) for k in range(5)], axis=1)


def test_default_panelling_within_one_percent_of_converged():
    # Default (100 per body, nested, Richardson) / 200 / 400 panels at lambda/B = 1.2-18: the
    # observed order of each whole set, then a Richardson limit per entry with its own observed
    # order (clipped to [1, 3]; 1 is conservative); the default within 1 % of it, each entry scaled
    # by its maximum (tests/figures_measured.py: orders 1.6-3.5, error 0.026 % at worst).
    assert Section(circle_strut(), mirror=True).panels.n == Section(circle_strut(), mirror=True, n_panels=100,
                                                                    level_multiple=4).panels.n
    r = fm.observed_order_twin()
    for key in ("added_mass", "damping", "excitation", "demihull_loads"):
        assert r[f"order_{key}"] > 1.5, (key, r)
        assert r[f"error_{key}"] < 0.01, (key, r)


# -- irregular frequencies ----------------------------------------------------------------


def test_irregular_frequency_spikes_without_removal_and_not_with_it():
    # A surface-piercing rectangle of beam b and draft d has its first
    # irregular frequency where its interior sloshes with phi = 0 on the walls:
    # K b / pi = coth(pi d / b).  The spike is narrow: scan densely
    # (tests/figures_measured.py: 201 points over +-2 %, against 200 panels).
    r = fm.irregular_frequency_box()
    for mode in ("sway", "heave"):
        assert r[f"{mode}_with"] < 0.03, r
        # With removal the coefficients are smooth across the irregular frequency.
        assert r[f"{mode}_smoothness"] < 1e-3, r
    # The first interior mode is symmetric about the centreline, so it spoils
    # the heave (even) problem.
    assert r["heave_without"] > 3 * r["heave_with"] and r["heave_without"] > 0.05, r  # the spike


# -- the dissipative gap lid -----------------------------------------------------------------


def test_gap_damping_lid_gives_finite_peaks_that_converge_with_the_grid():
    sec = Section(circle_strut(), mirror=True)
    band = omega_of([1.75, 1.40])  # around the gap resonance at lambda / B ~ 1.57
    peaks = []
    for n in (60, 120, 240):
        w = np.linspace(band[0], band[1], n)
        s = solve(sec, w, gap_damping=0.05)
        f = np.abs(s.force("diffraction", s.panels.positive_side)[:, 0])
        peaks.append(f.max())
    peaks = np.array(peaks)
    assert np.all(np.isfinite(peaks))
    assert abs(peaks[2] - peaks[1]) < 0.01 * peaks[2]
    # The lid dissipates: radiated energy flux below the damping's power.
    s = solve(sec, omega_of([1.57, 2.0, 5.0]), gap_damping=0.05)
    b = np.diagonal(s.damping, axis1=1, axis2=2)
    bff = np.diagonal(s.damping_far_field, axis1=1, axis2=2)
    assert np.all(bff <= b * (1 + 1e-3))
    assert np.any(bff < 0.99 * b)


def test_gap_lid_tends_to_the_plain_problem_as_its_damping_vanishes():
    # With eps = 0 there is no gap lid at all (the default); with eps > 0 the
    # gap free surface is solved as extra unknowns with phi_z = K (1 + i eps) phi.
    # That formulation must reduce to the plain free-surface problem as
    # eps -> 0, linearly in eps (first-order perturbation), away from the
    # gap resonance.  Measured: relative change of B ~ 3.0 eps (tests/figures_measured.py).
    r = fm.gap_lid_limit()
    assert r["plain_gap_panels"] == 0 and r["plain_gap_damping"] == 0.0
    assert r["lid_gap_panels_1e-06"] > 0 and r["lid_gap_panels_0.0001"] > 0
    assert r["change_1e-06"] < 1e-5
    assert r["linearity"] == pytest.approx(100.0, rel=0.05)  # O(eps): no eps-independent offset


# -- outputs ---------------------------------------------------------------------------------


def test_solution_shapes_and_panels(twin):
    sec, s = twin
    n = s.panels.n
    nw = s.omega.size
    assert s.added_mass.shape == (nw, 3, 3) and s.damping.shape == (nw, 3, 3)
    assert s.excitation.shape == (nw, 3) and s.excitation_haskind.shape == (nw, 3)
    assert s.pressure.shape == (nw, 5, n)
    assert s.radiated_amplitude.shape == (nw, 3, 2)
    assert n == 2 * sec.panels.n and s.panels.positive_side.sum() == sec.panels.n
    assert np.all(s.panels.midpoints[s.panels.positive_side, 0] > 0)
    assert np.all(s.panels.midpoints[~s.panels.positive_side, 0] < 0)
    # Normals into the body: the heave normal is upward under the keel.
    keel = np.argmin(s.panels.midpoints[:, 1])
    assert s.panels.normals[keel, 1] > 0.99
    # The panelled contour closes with the waterline: sum n l = 0 in y, and
    # the vertical sum is the waterline breadth (divergence theorem).
    nl = s.panels.normals * s.panels.lengths[:, None]
    assert abs(nl[:, 0].sum()) < 1e-12
    assert nl[:, 1].sum() == pytest.approx(sec.waterline_breadth, rel=1e-12)


def test_panels_graded_toward_waterline_and_corners():
    sec = Section(circle_strut())
    L = sec.panels.lengths
    b = sec.bodies[0]
    # Panel ends exactly at the corners (strut/hull junctions) and ends.
    nodes = np.vstack([sec.panels.start, sec.panels.end[-1:]])
    for c in b.corners:
        assert np.min(np.hypot(*(nodes - b.vertices[c]).T)) < 1e-12
    assert L[0] < 0.5 * np.median(L) and L[-1] < 0.5 * np.median(L)
    # Algebraic grading: the end panels shrink faster than the mean size.
    L2 = Section(circle_strut(), n_panels=200, level_multiple=4).panels.lengths  # the default rule, doubled
    assert L2[0] / L[0] < 0.45


# -- bad input ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "points,kw,match",
    [
        ([[0, 0], [0, -2], [2, -1], [-1, -1], [3, 0]], {}, "self-intersecting contour"),
        ([[0, 0], [0, -1], [1, -1], [1, 0.5]], {}, r"above the waterline.*0\.5"),
        ([[0, 0], [0, -1], [1, -1], [1, -0.2]], {}, "both ends on z = 0"),
        ([[0.5, 0], [0.5, -1], [2, -1], [2, 0]], {"mirror": True}, None),
        ([[0, 0], [0, -1], [2, -1], [2, 0]], {"mirror": True}, r"minimum y is 0"),
        ([[-1, 0], [-1, -1], [2, -1], [2, 0]], {"mirror": True}, r"touches or crosses the mirror plane"),
        ([[0, 0], [1, 0]], {}, "at least 3 vertices"),
        ([[0, 0], [np.nan, -1], [1, 0]], {}, r"vertex 1 is not finite.*nan"),
        ([[0, 0], [np.inf, -1], [1, 0]], {}, r"not finite.*inf"),
        ("abc", {}, "cannot be read"),
        ([[0, 0], [0, -1], [1, -1], [1, 0]], {"edge_counts": [[4, 4, 4]]}, None),
        ([[0, 0], [0, -1], [1, -1], [1, 0]], {"edge_counts": [[4, 4]]}, "contour 0 has 3 edges between corners, got 2"),
        ([[0, 0], [0, -1], [1, -1], [1, 0]], {"edge_counts": [[4, 0, 4]]}, "integer >= 1, got 0"),
        ([[0, 0], [0, -1], [1, -1], [1, 0]], {"edge_counts": [[4, 4, 4], [4]]}, "2 sequences given for 1 bodies"),
        ([[0, 0], [0, -1], [1, -1], [1, 0]], {"edge_counts": [[4, 6, 4]], "level_multiple": 4},
         "not all multiples of level_multiple 4"),
        ([[0, 0], [0, -1], [1, -1], [1, 0]], {"level_multiple": 0}, "level_multiple must be an integer >= 1, got 0"),
    ],
)
def test_bad_sections_raise_clear_errors(points, kw, match):
    if match is None:
        Section(np.array(points, dtype=float), **kw)  # valid: the control case
        return
    with pytest.raises(ValueError, match=match):
        Section(points if isinstance(points, str) else np.array(points, dtype=float), **kw)


@pytest.mark.parametrize(
    "omega,kw,match",
    [
        (0.0, {}, r"omega\[0\] = 0\.0"),
        ([1.0, -2.0], {}, r"omega\[1\] = -2\.0"),
        ([1.0, np.nan], {}, r"omega\[1\] = nan"),
        ([1.0, np.inf], {}, r"omega\[1\] = inf"),
        ([], {}, "non-empty"),
        (1.0, {"rho": -1}, "rho must be finite and > 0"),
        (1.0, {"g": np.nan}, "g must be finite and > 0"),
        (1.0, {"gap_damping": -0.1}, "gap_damping must be finite and >= 0"),
        (1.0, {"formulation": "panel"}, "formulation must be"),
        (1.0, {"error_levels": 4}, "error_levels must be 2 or 3, got 4"),
    ],
)
def test_bad_solver_input_raises_clear_errors(omega, kw, match):
    sec = Section(half_circle())
    with pytest.raises(ValueError, match=match):
        solve(sec, omega, **kw)


def test_coarse_panels_warn():
    from swath_fe.hydro import PanelResolutionWarning

    with pytest.warns(PanelResolutionWarning, match="shortest wavelength"):
        solve(Section(half_circle(), n_panels=8), [10.0])
