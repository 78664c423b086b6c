"""The validation figures of the README and the manual, from one command.

Usage::

    python benchmarks/validation_figures.py                 # the cheap figures (seconds)
    python benchmarks/validation_figures.py --slow RUN_DIR  # also the ccx and strip/3D tables
    python benchmarks/validation_figures.py --write         # ... and store them

``--write`` stores every figure in ``docs/validation/figures.json``. The manual's
validation page is rendered from that file (``docs/_ext/swath_fe_docs.py``) and the
README's validation table is rendered from it by :func:`readme_table`;
``tests/test_docs.py`` checks that the README holds exactly that table, and
recomputes the cheap figures to check that the stored file is current.

The slow figures read the output directory of

    swath-fe run examples/swath4.toml --compare --out RUN_DIR

(its ``summary.json`` holds the strip/3D peak table; its CalculiX deck is run with
ccx here, step by step, and the support reactions compared with an independent
integration of the deck's own load cards, ``tests/deck_check.py``). A figure not
recomputed keeps its stored value and the date it was measured.

Each figure is ``{value, unit, digits, reference, source}``; ``digits`` is the
precision the README and the manual state (significant digits).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import importlib.util
import json
import math
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "plugins", ROOT / "tests"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

FIGURES = ROOT / "docs" / "validation" / "figures.json"
RHO, G = 1025.0, 9.81


def _fig(value, unit, digits, reference, source, **extra) -> dict:
    return {"value": float(value), "unit": unit, "digits": int(digits), "reference": reference,
            "source": source, **extra}


def _scaled_err(x, ref):
    return np.max(np.abs(x - ref), axis=0) / np.max(np.abs(ref), axis=0)


# -- cheap figures: each one a few seconds ---------------------------------------------------------


def green_free_surface() -> dict:
    """Residual of G_z - K G on z = 0, analytic gradient and 4th-order finite differences."""
    from swath_fe.hydro.green import green, green_gradient

    K, xi, eta = 0.7, 0.4, -0.8
    y = np.linspace(-5, 5, 11)
    z0, h = np.zeros_like(y), 1e-3
    g0 = green(y, z0, xi, eta, K)
    gz = (25 * g0 - 48 * green(y, z0 - h, xi, eta, K) + 36 * green(y, z0 - 2 * h, xi, eta, K)
          - 16 * green(y, z0 - 3 * h, xi, eta, K) + 3 * green(y, z0 - 4 * h, xi, eta, K)) / (12 * h)
    _, gz_an = green_gradient(y, z0, xi, eta, K)
    src = "swath_fe.hydro.green; tests/test_green.py::test_free_surface_condition"
    return {
        "green_free_surface_analytic": _fig(np.max(np.abs(gz_an - K * g0)), "", 1, "exact (round-off)", src,
                                            kind="roundoff"),
        "green_free_surface_fd": _fig(np.max(np.abs(gz - K * g0)), "", 1, "exact (finite-difference truncation)",
                                      src, kind="roundoff"),
    }


def ursell_circle() -> dict:
    """Half-immersed circle, default panelling, Ka = 0.05-2.5: worst relative error of A and B."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import half_circle

    out = {}
    for mode, k in (("heave", 1), ("sway", 0)):
        ref = json.loads((ROOT / "tests" / "reference" / f"ursell_circle_{mode}.json").read_text())
        ka = np.array(ref["ka"])
        sel = (ka >= 0.05) & (ka <= 2.5)
        w = np.sqrt(ka[sel] * G)
        s = solve(Section(half_circle(1.0)), w)
        ca = s.added_mass[:, k, k] / (RHO * np.pi / 2)
        cb = s.damping[:, k, k] / (RHO * w * np.pi / 2)
        src = "tests/reference/ursell_circle.py (Ursell 1949 multipoles, M = 80); tests/test_hydro.py"
        out[f"ursell_{mode}_added_mass"] = _fig(
            100 * np.max(np.abs(ca / np.array(ref["added_mass_coefficient"])[sel] - 1)), "%", 2,
            "Ursell multipoles", src)
        out[f"ursell_{mode}_damping"] = _fig(
            100 * np.max(np.abs(cb / np.array(ref["damping_coefficient"])[sel] - 1)), "%", 2,
            "Ursell multipoles", src)
    return out


def benchmark_twin() -> dict:
    """Energy flux, Haskind and diffraction energy of the benchmark twin (tests/test_hydro.py's set)."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut

    lam = np.concatenate([np.linspace(1.0, 1.4, 5), np.linspace(1.8, 20.0, 25)])
    w = np.sqrt(2 * np.pi * G / (lam * 10.0))
    s = solve(Section(circle_strut(), mirror=True), w)
    b = np.diagonal(s.damping, axis1=1, axis2=2)
    bff = np.diagonal(s.damping_far_field, axis1=1, axis2=2)
    T = 1 + s.diffraction_amplitude[:, 0]
    R = s.diffraction_amplitude[:, 1]
    src = "benchmark twin section (circles r = 1 m at y = +/-4 m, 0.6 m struts), lambda/B = 1-20; tests/test_hydro.py"
    return {
        "twin_energy_flux": _fig(100 * np.max(_scaled_err(bff, b)), "%", 2, "far-field amplitudes", src),
        "twin_haskind": _fig(100 * np.max(_scaled_err(s.excitation_haskind, s.excitation)), "%", 2,
                             "Haskind relation", src),
        "twin_diffraction_energy": _fig(100 * np.max(np.abs(np.abs(T) ** 2 + np.abs(R) ** 2 - 1)), "%", 2,
                                        "exact: |T|^2 + |R|^2 = 1", src),
    }


def mirrored_twin() -> dict:
    """The mirrored twin against the two bodies solved as one section (same panels)."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut

    demi = circle_strut()
    w = np.sqrt(2 * np.pi * G / (np.array([1.2, 2.5, 4.0, 9.0, 18.0]) * 10.0))
    s1 = solve(Section(demi, mirror=True), w)
    s2 = solve(Section([demi, demi * np.array([-1.0, 1.0])]), w)
    worst = max(np.max(np.abs(getattr(s1, n) - getattr(s2, n))) / np.max(np.abs(getattr(s2, n)))
                for n in ("added_mass", "damping", "excitation", "excitation_haskind", "froude_krylov"))
    return {"mirrored_twin": _fig(worst, "", 1, "same panels unmirrored", "tests/test_hydro.py", kind="roundoff")}


def table4() -> dict:
    """The three Table-4 example hulls: worst relative difference of the ten compared quantities."""
    spec = importlib.util.spec_from_file_location("generate_swath", ROOT / "examples" / "generate_swath.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    worst = max(abs(err) for ship in ("swath_cva", "swath1", "swath4")
                for *_, err in gen.compare(ROOT / "examples" / f"{ship}.toml"))
    # the strip model's volume: sum of the 40 station areas times their strip widths
    vol = 0.0
    for ship in ("swath_cva", "swath1", "swath4", "catamaran"):
        hull, cfg = gen.load_config_hull(ROOT / "examples" / f"{ship}.toml")
        strip = sum(s.area * s.dx for s in hull.stations(cfg["stations"]["n"]))
        vol = max(vol, abs(strip / hull.hydrostatics().volume - 1))
    return {"table4_hulls": _fig(100 * worst, "%", 2, "DTNSRDC 77-0061 Table 4 (tests/reference/table4.json)",
                                 "examples/generate_swath.py --check; tests/test_geometry.py"),
            "strip_volume": _fig(100 * vol, "%", 2, "the mesh's volume",
                                 "tests/test_geometry.py::test_strip_volume_matches_mesh")}


def twin_2d_cuts() -> dict:
    """Free-body cuts of the benchmark twin in the report's 2D model (tests/test_motions_loads.py's case):
    the load on P from P against from Q, and the midpoint symmetry rules."""
    from swath_fe.conventions import COMPONENTS, SOURCES
    from swath_fe.cut_loads import Cut, cut_loads
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut
    from swath_fe.mass import MassConfig, build_ship_mass, section_layout
    from swath_fe.motions import solve_2d

    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=60)
    ship = build_ship_mass([section_layout([c], sec.area, True)], [0.0], [1.0], MassConfig(z_g=0.3),
                           displacement=RHO * sec.area, x_b=0.0, h=3.0)
    w = np.sqrt(2 * np.pi * G / (np.array([1.2, 2.5, 4.0, 7.0, 12.0, 18.0, 40.0]) * 10.0))
    sol = solve(sec, w)
    sm = ship.sections[0]
    mot = solve_2d(sol, sm)
    cuts = Cut.standard() + Cut.along_deck([1.0, 2.5]) + Cut.along_strut([-0.6, -0.2, 1.5])
    loads = cut_loads([sol], [sm], mot, cuts=cuts, length=1.0)
    scale = np.abs(loads.from_p).max(axis=1, keepdims=True)
    pq = float(np.max(np.abs(loads.from_p - loads.from_q) / scale))
    per = loads.integrated[loads.index("crossdeck_midpoint")]  # (n_omega, 5, 3)
    V2, M = COMPONENTS.index("V2"), COMPONENTS.index("M")
    sym = max(float(np.max(np.abs(per[:, SOURCES.index(k), [V2, M]]))) for k in ("sway", "roll")) / np.abs(per).max()
    V3 = COMPONENTS.index("V3")
    sym3 = float(np.max(np.abs(per[:, SOURCES.index("heave"), V3]))) / np.abs(per).max()
    src = "benchmark twin, 2D model, standard, deck and strut cuts; tests/test_motions_loads.py"
    return {"cuts_p_against_q": _fig(pq, "", 1, "equations of motion", src, kind="roundoff"),
            "midpoint_symmetry": _fig(sym, "", 1, "exact", src, kind="roundoff"),
            "midpoint_symmetry_v3": _fig(sym3, "", 1, "exact", src, kind="roundoff")}


def _twin_ship(n=1, L=1.0, n_panels=60):
    from swath_fe.hydro import Section
    from swath_fe.hydro.shapes import circle_strut
    from swath_fe.mass import MassConfig, build_ship_mass, section_layout

    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=n_panels)
    dx = np.full(n, L / n)
    x = (np.arange(n) + 0.5) * L / n - L / 2 if n > 1 else np.array([0.0])
    ship = build_ship_mass([section_layout([c], sec.area, True)] * n, x, dx, MassConfig(z_g=0.3),
                           displacement=RHO * sec.area * L, x_b=0.0, h=3.0)
    return sec, ship, x, dx


def long_waves_and_prismatic_strip() -> dict:
    """Long-wave limits of the 2D motions (lambda/B = 2e4) and the strip model of a prismatic twin
    against the 2D model times its length (tests/test_motions_loads.py's cases)."""
    from swath_fe.cut_loads import Cut, cut_loads
    from swath_fe.hydro import solve
    from swath_fe.hydro.strips import solve_stations
    from swath_fe.motions import solve_2d, solve_strip

    sec, ship, _, _ = _twin_ship()
    w = np.sqrt(2 * np.pi * G / np.array([2e4 * 10.0]))
    mot = solve_2d(solve(sec, w), ship.sections[0])
    K = w**2 / G
    lw = max(abs(abs(mot["heave"][0]) - 1), abs(abs(mot["sway"][0]) - 1), abs(mot["roll"][0] / (1j * K[0]) - 1))

    L = 30.0
    sec, ship, x, dx = _twin_ship(6, L, 48)
    w = np.sqrt(2 * np.pi * G / (np.array([1.2, 2.5, 4.0, 7.0, 12.0, 18.0, 40.0]) * 10.0))
    strips = solve_stations([sec] * 6, x, dx, w, workers=1)
    m3 = solve_strip(strips, ship)
    m2 = solve_2d(strips.solutions[0], ship.sections[0], length=L)
    cuts = Cut.standard() + Cut.along_deck([1.0, 2.5]) + Cut.along_strut([-0.6, -0.2, 1.5])
    l3 = cut_loads(strips.solutions, ship.sections, m3, x=x, dx=dx, cuts=cuts)
    l2 = cut_loads([strips.solutions[0]], [ship.sections[0]], m2, length=L, cuts=cuts)
    src = "benchmark twin (2D model; strip model: 6 identical stations over 30 m); tests/test_motions_loads.py"
    return {
        "long_wave_limits": _fig(100 * lw, "%", 1, "exact: heave and sway RAO 1, roll RAO the wave slope", src),
        "prismatic_strip_raos": _fig(np.max(np.abs(m3.rao[:, :3] - m2.rao)) / np.abs(m2.rao).max(), "", 1,
                                     "2D model times the length (exact)", src, kind="roundoff"),
        "prismatic_strip_loads": _fig(np.max(np.abs(l3.integrated - l2.integrated)) / np.abs(l2.integrated).max(),
                                      "", 1, "2D model times the length (exact)", src, kind="roundoff"),
    }


def panel_mesh_swath4() -> dict:
    """The 3D backend's own wetted panel mesh of SWATH 4 (default panel count) against the hull's
    hydrostatics: volume, waterplane area, z_B, and x_B in fractions of the wetted length."""
    from swath_fe.config import load_config
    from swath_fe.hydro3d.mesh import DEFAULT_PANELS, build_panel_mesh

    hull = load_config(ROOT / "examples" / "swath4.toml", check_plugins=False).hull()
    h = hull.hydrostatics()
    pm = build_panel_mesh(hull, DEFAULT_PANELS).hydrostatics()
    length = float(np.ptp(hull.wetted_extent))
    src = f"swath_fe.hydro3d.mesh.build_panel_mesh, {DEFAULT_PANELS} panels asked; tests/test_hydro3d.py"
    return {
        "panel_mesh_volume": _fig(100 * abs(pm["volume"] / h.volume - 1), "%", 1, "the hull's hydrostatics", src),
        "panel_mesh_waterplane": _fig(100 * abs(pm["waterplane_area"] / h.waterplane_area - 1), "%", 1,
                                      "the hull's hydrostatics", src),
        "panel_mesh_zb": _fig(100 * abs(pm["vcb"] / h.vcb - 1), "%", 1, "the hull's hydrostatics", src),
        "panel_mesh_xb": _fig(100 * abs(pm["lcb"] - h.lcb) / length, "% of L", 1, "the hull's hydrostatics", src),
    }


# -- the figures the tests enforce: measured by tests/figures_measured.py, the functions the tests
#    assert on (so the page states what the test measures) ---------------------------------------


def green_integrals() -> dict:
    """The Green function's closed form and panel integrals against quadrature, and its far field
    against the outgoing wave (tests/test_green.py)."""
    import figures_measured as fm

    pv = max(abs(r["pv_from_green"] - r["pv"]) / max(abs(r["pv"]), 1e-10)
             for r in (fm.green_principal_value(z, y) for z, y in fm.GREEN_PV_CASES))
    rad = fm.green_radiation()
    src = "tests/figures_measured.py; tests/test_green.py"
    return {
        "green_principal_value": _fig(pv, "", 1, "adaptive quadrature of the principal-value integral", src,
                                      kind="roundoff"),
        "green_panel_integrals": _fig(fm.green_panel_integrals(), "", 1,
                                      "adaptive quadrature of the point values", src, kind="roundoff"),
        "green_radiation_wave": _fig(rad["imag"], "", 1, "outgoing wave (exact amplitude and phase)", src,
                                     kind="roundoff"),
        "green_radiation_decay": _fig(rad["decay_ratio_error"], "", 1,
                                      "local part decaying as (K r)^-2: changes fall 4x per doubling of r", src),
    }


def gap_lid() -> dict:
    """The dissipative gap lid as its damping vanishes (tests/test_hydro.py)."""
    import figures_measured as fm

    r = fm.gap_lid_limit()
    src = "benchmark twin, lambda/B = 1.2, 2.5, 6; tests/figures_measured.py; tests/test_hydro.py"
    return {"gap_lid_change": _fig(r["change_1e-06"], "", 2, "no lid (the plain problem)", src),
            "gap_lid_linearity": _fig(r["linearity"], "", 3, "100 (linear in eps)", src)}


def irregular_frequency() -> dict:
    """(slow: minutes) A box across its first irregular frequency, with and without the removal (tests/test_hydro.py)."""
    import figures_measured as fm

    r = fm.irregular_frequency_box()
    src = "rectangle b = 2 m, d = 1 m, K b / pi = coth(pi d / b) +-2 %; tests/figures_measured.py; tests/test_hydro.py"
    return {"irregular_with_removal": _fig(100 * max(r["sway_with"], r["heave_with"]), "%", 2,
                                           "200-panel solution", src),
            "irregular_without_removal": _fig(100 * r["heave_without"], "%", 2, "200-panel solution", src),
            "irregular_smoothness": _fig(max(r["sway_smoothness"], r["heave_smoothness"]), "", 1,
                                         "smooth (second difference)", src)}


def twin_convergence() -> dict:
    """The benchmark twin's observed order, default / 200 / 400 panels (tests/test_hydro.py)."""
    import figures_measured as fm

    r = fm.observed_order_twin()
    orders = [v for k, v in r.items() if k.startswith("order_")]
    src = "benchmark twin, lambda/B = 1.2-18; tests/figures_measured.py; tests/test_hydro.py"
    return {"twin_order_min": _fig(min(orders), "", 3, "2 (the formulation's order)", src),
            "twin_order_max": _fig(max(orders), "", 3, "2 (the formulation's order)", src),
            "twin_default_vs_limit": _fig(100 * max(v for k, v in r.items() if k.startswith("error_")), "%", 2,
                                          "Richardson limit of default/200/400 panels", src)}


_Q_NAMES = {"added_mass": "A", "damping": "B", "excitation": "F", "demihull_loads": "demihull loads"}


def twin_against_converged() -> dict:
    """The benchmark twin's default solution and its error estimate against the 400/800-panel
    reference, and the gap-resonance locations (tests/test_accuracy.py)."""
    import figures_measured as fm

    ref = fm.twin_reference()
    r = fm.twin_accuracy(ref)
    src = "tests/reference/twin_converged.py (400/800 panels per body); tests/figures_measured.py; tests/test_accuracy.py"
    out = {}
    for q in fm.TWIN_QUANTITIES:
        for f in ("worst", "median", "fine_worst"):
            out[f"twin_{f}_{q}"] = _fig(100 * r[f"{f}_{q}"], "%", 2, "400/800-panel Richardson limit", src)
        out[f"twin_honesty_{q}"] = _fig(r[f"honesty_{q}"], "", 2, "<= 1", src)
        out[f"twin_vacuity_{q}"] = _fig(r[f"vacuity_{q}"], "", 2, "<= 1", src)
    out["twin_two_level_estimate"] = _fig(max(r[f"two_level_{q}"] for q in fm.TWIN_QUANTITIES[:3]), "", 2,
                                          "<= 1 would be sharp", src)
    return out


def twin_resonance_locations() -> dict:
    """(slow: minutes) The finder's gap-resonance locations of the benchmark twin against the
    reference's (tests/test_accuracy.py)."""
    import figures_measured as fm

    loc = fm.twin_resonance_locations()
    src = "tests/reference/twin_converged.py; tests/figures_measured.py; tests/test_accuracy.py"
    ref = "the reference's resonances (400/800 panels)"
    return {"twin_resonance_extrapolated": _fig(100 * loc["extrapolated_worst"], "%", 2, ref, src),
            "twin_resonance_one_level_min": _fig(100 * loc["one_level_min"], "%", 2, ref, src),
            "twin_resonance_one_level_max": _fig(100 * loc["one_level_worst"], "%", 2, ref, src),
            "twin_resonance_error_over_estimate": _fig(loc["error_over_estimate"], "", 2, "<= 2", src)}


def odd_gap_resonance() -> dict:
    """(slow: minutes) The benchmark twin's odd gap mode at the default panelling, against its converged location and
    a pole fitted to the solver's response (tests/test_resonance.py)."""
    import figures_measured as fm

    sec, res = fm.twin_resonances()
    r = fm.odd_gap_mode(res)
    fit = fm.odd_mode_pole_fit(sec, res)
    src = "benchmark twin, default panelling; tests/figures_measured.py; tests/test_resonance.py"
    ref = f"converged lambda/B = {fm.ODD_LAM_CONVERGED}, Q = {fm.ODD_Q_CONVERGED} (141/200/283 panels)"
    return {"odd_mode_lambda": _fig(r["lambda_over_b"], "", 5, ref, src),
            "odd_mode_lambda_error": _fig(100 * r["lambda_error"], "%", 2, ref, src),
            "odd_mode_q": _fig(r["q"], "", 4, ref, src),
            "odd_mode_q_error": _fig(100 * r["q_error"], "%", 2, ref, src),
            "odd_mode_fit_residual": _fig(fit["residual"], "", 1, "least-squares pole fit", src, kind="roundoff"),
            "odd_mode_fit_half_width": _fig(100 * fit["half_width"], "%", 2, "least-squares pole fit", src)}


def strip_panelling() -> dict:
    """SWATH 4's largest section at the default strip panelling, one level (tests/test_panel_accuracy.py)."""
    import figures_measured as fm

    r = fm.strip_panelling_swath4()
    src = (f"SWATH 4's largest section, {r['n_panels']} panels (strip panel rule), richardson=False; "
           "tests/figures_measured.py; tests/test_panel_accuracy.py")
    ref = "Richardson limit of 2N/4N panels, same rule"
    return {"strip_panel_radiation": _fig(100 * r["radiation"], "%", 2, ref, src),
            "strip_panel_diffraction": _fig(100 * r["diffraction"], "%", 2, ref, src),
            "strip_panel_froude_krylov": _fig(100 * r["froude_krylov"], "%", 2, ref, src)}


def cut_loads_hand() -> dict:
    """Every standard, deck and strut cut against hand values (tests/test_cut_loads_closed_form.py)."""
    import figures_measured as fm

    r = fm.cut_loads_closed_form()
    src = "box-section twin, prescribed pressure, mass and motions; tests/figures_measured.py; " \
          "tests/test_cut_loads_closed_form.py"
    ref = "closed-form hand values"
    return {"cuts_hand_force": _fig(r["force_error"], "", 1, ref, src, kind="roundoff"),
            "cuts_hand_moment_over_bound": _fig(r["moment_over_bound"], "", 1, "<= 1 (the midpoint rule's exact bound)",
                                                src, kind="roundoff"),
            "cuts_hand_moment_bound": _fig(r["moment_bound"], "", 1, ref, src)}


def prismatic_pipeline() -> dict:
    """The strip pipeline on the prismatic twin mesh: strip against 2D times length, cut balance
    (tests/test_analysis.py), mapped pressure and balanced load cases (tests/test_loadcases.py)."""
    import figures_measured as fm
    from test_loadcases import structured_mesh

    a = fm.prismatic_analysis()
    r = fm.prismatic_mesh_hull(a)
    src = "prismatic twin mesh (4 stations, 40 panels); tests/figures_measured.py; tests/test_analysis.py"
    out = {"mesh_strip_raos": _fig(r["raos"], "", 1, "2D model times the length (exact)", src, kind="roundoff"),
           "mesh_strip_loads": _fig(r["loads"], "", 1, "2D model times the length (exact)", src, kind="roundoff"),
           "mesh_cuts_p_against_q": _fig(r["p_against_q"], "", 1, "equations of motion", src, kind="roundoff")}
    b = fm.prismatic_analysis(adapt=False, n_frequencies=16)
    mesh = structured_mesh()
    err = np.max([fm.mapped_pressure(b, mesh, m) for m in ("2d", "strip")], axis=0)
    src = "prismatic twin, structured FE mesh; tests/figures_measured.py; tests/test_loadcases.py"
    for k, name in enumerate(("sway", "heave", "roll")):
        out[f"mapped_pressure_{name}"] = _fig(100 * err[k], "%", 2, "section forces times length", src)
    _, _, rf, rm = fm.balanced_mesh_mass_cases(b)
    out["balanced_cases_residual"] = _fig(max(rf, rm), "", 1, "equilibrium", src, kind="roundoff")
    return out


def ccx_small_decks() -> dict:
    """Small decks run by ccx: two unconnected bodies, the shell pressure offset
    (tests/test_deck_checks.py). Needs ccx."""
    import figures_measured as fm

    ccx = shutil.which("ccx")
    if ccx is None:
        raise SystemExit("validation_figures: ccx (CalculiX) is not on PATH; the deck figures need it")
    src = "ccx 2.20; tests/figures_measured.py; tests/test_deck_checks.py"
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for bal in (True, False):
            r = fm.two_components_reactions(ccx, Path(tmp) / f"b{bal}", bal)
            name = "balanced" if bal else "unbalanced"
            out[f"two_bodies_{name}"] = _fig(r["component_error"], "", 1, "each body's net load", src,
                                             kind="roundoff")
        out["box_unbalanced_reactions"] = _fig(fm.box_unbalanced_reactions(ccx, Path(tmp)), "", 1,
                                               "minus the applied resultant", src.replace("test_deck_checks",
                                                                                          "test_calculix"),
                                               kind="roundoff")
        for t in (0.01, 0.05):
            r = fm.shell_offset_error(ccx, Path(tmp) / f"t{t}", t)
            mm = int(round(t * 1000))
            out[f"shell_offset_{mm}mm"] = _fig(r["offset"], "", 1, "exact resultant", src, kind="roundoff")
            out[f"shell_no_offset_{mm}mm"] = _fig(100 * r["no_offset"], "%", 2, f"t/(2R) = {100 * t / 4:g} %", src)
    return out


def prism_strip_runs() -> dict:
    """(slow: minutes) The prismatic twin's strip run against 4x panels, and its grid refinement at
    every resonance (tests/test_accuracy.py)."""
    import figures_measured as fm

    a, ref = fm.prism_runs()
    r = fm.prism_accuracy(a, ref)
    g = fm.prism_grid_refinement(a)
    src = "prismatic twin (4 stations), default panelling; tests/figures_measured.py; tests/test_accuracy.py"
    ref4 = "the same run with 4x panels"
    return {"prism_honesty": _fig(r["honesty"], "", 2, ref4, src),
            "prism_worst_far": _fig(100 * r["worst_far"], "%", 2, ref4, src),
            "prism_median_far_min": _fig(100 * r["median_far_min"], "%", 1, ref4, src),
            "prism_median_far_max": _fig(100 * r["median_far_max"], "%", 1, ref4, src),
            "prism_worst_near": _fig(100 * r["worst_near"], "%", 2, ref4, src),
            "prism_refinement_worst": _fig(100 * g["worst"], "%", 2, "25 more points across each resonance", src),
            "prism_refinement_peaks": _fig(g["checked"], "", len(str(g["checked"])), "25 more points across each resonance", src)}


#: the SWATH 4 responses the validation page lists (response name, label)
SWATH4_ROWS = (("crossdeck_midpoint/V2", "midpoint V2"), ("crossdeck_midpoint/M", "midpoint M"),
               ("crossdeck_midpoint/V3", "midpoint V3"), ("motion/sway", "sway"), ("motion/heave", "heave"),
               ("motion/roll", "roll"), ("motion/pitch", "pitch"), ("motion/yaw", "yaw"))


def swath4_strip_accuracy() -> dict:
    """(slow: minutes) SWATH 4's default strip run against 4x panels (tests/test_accuracy.py, slow)."""
    import figures_measured as fm

    r = fm.swath4_accuracy(*fm.swath4_against_4x())
    src = "examples/swath4.toml at the defaults; tests/reference/swath4_4x.py; tests/figures_measured.py; " \
          "tests/test_accuracy.py (slow)"
    ref4 = "the same run with 4x panels"
    out = {"swath4_honesty": _fig(r["honesty"], "", 2, ref4, src),
           "swath4_worst": _fig(100 * r["worst"], "%", 2, ref4, src),
           "swath4_estimate_over_actual_min": _fig(r["estimate_over_actual_min"], "", 2, ref4, src),
           "swath4_estimate_over_actual_max": _fig(r["estimate_over_actual_max"], "", 2, ref4, src),
           "swath4_frequencies": _fig(r["n_frequencies"], "", len(str(r["n_frequencies"])), ref4, src)}
    other = [k for k in r["worst_by_response"] if not k.startswith(("crossdeck_midpoint/", "motion/"))]
    out["swath4_other_cuts_worst"] = _fig(100 * max(r["worst_by_response"][k] for k in other), "%", 2, ref4, src)
    for name, _ in SWATH4_ROWS:
        key = name.replace("crossdeck_", "").replace("/", "_")
        out[f"swath4_worst_{key}"] = _fig(100 * r["worst_by_response"][name], "%", 2, ref4, src)
    return out


def swath4_grid_refinement() -> dict:
    """(slow: minutes) SWATH 4's adaptive grid at every resonance (tests/test_accuracy.py, slow)."""
    import figures_measured as fm

    r = fm.swath4_grid_refinement()
    src = "examples/swath4.toml at the defaults; tests/figures_measured.py; tests/test_accuracy.py (slow)"
    ref = "25 more points across each resonance"
    return {"swath4_refinement_worst": _fig(100 * r["worst"], "%", 2, ref, src, response=r["worst_response"]),
            "swath4_refinement_peaks": _fig(r["checked"], "", len(str(r["checked"])), ref, src),
            "swath4_roll_q": _fig(r["roll_q"], "", 2, ref, src)}


#: the hulls and response groups of :func:`error_estimate_honesty`: (label in figures_measured, key part)
ESTIMATE_HULLS = (("SWATH 4", "swath4"), ("short-strut SWATH", "short_strut"))
ESTIMATE_GROUPS = (("every response", "every"), ("loads, sway, heave, roll", "loads_motions"),
                   ("motion/pitch", "pitch"), ("motion/yaw", "yaw"))


def error_estimate_honesty() -> dict:
    """(slow: minutes) The strip error estimate against the same run with 4x panels on SWATH 4 and
    the short-strut SWATH (tests/test_error_estimate.py, slow): per hull and response group, the
    share of points where actual <= estimate (``estimate_<hull>_<group>_honest``, %), the median
    estimate / actual (``..._median``) and the number of points (``..._points``)."""
    import figures_measured as fm

    r = fm.error_estimate_honesty()
    src = ("examples/swath4.toml (tests/reference/swath4_4x.json) and the short-strut SWATH "
           "(tests/helpers_short_strut.py) at the defaults; tests/figures_measured.py; "
           "tests/test_error_estimate.py::test_estimate_is_honest_and_useful_on_swath4_and_a_short_strut_swath (slow)")
    ref4 = "the same run with 4x panels"
    out = {}
    for hull, h in ESTIMATE_HULLS:
        for group, g in ESTIMATE_GROUPS:
            f = r[hull][group]
            key = f"estimate_{h}_{g}"
            out[f"{key}_honest"] = _fig(100 * f["honest"], "%", 3, ref4, src)
            out[f"{key}_median"] = _fig(f["median_ratio"], "", 3, ref4, src)
            out[f"{key}_points"] = _fig(f["points"], "", len(str(f["points"])), ref4, src)
    return out


def fe_segment_ccx() -> dict:
    """(slow: a minute) CalculiX on the SWATH 4 hull segment of examples/fe_segment.py
    (tests/test_fe_end_to_end.py)."""
    import figures_measured as fm

    ccx = shutil.which("ccx")
    if ccx is None:
        raise SystemExit("validation_figures: ccx (CalculiX) is not on PATH; the segment figures need it")
    with tempfile.TemporaryDirectory() as tmp:
        r = fm.fe_segment(ccx, Path(tmp))
    src = "examples/fe_segment.py, 6 m segment of SWATH 4; tests/figures_measured.py; tests/test_fe_end_to_end.py"
    out = {"segment_reactions": _fig(100 * r["reaction_ratio"], "%", 2, "pressure resultant", src)}
    for k in ("V2", "V3", "M"):
        out[f"segment_section_{k}"] = _fig(100 * r["rel_error_ccx_vs_2d"][k], "%", 2,
                                           "computed loads (2D model)", src)
    return out


def xdmf_series() -> dict:
    """The XDMF phase series read back by vtkXdmfReader (tests/test_xdmf_vtk.py). Needs vtk."""
    import figures_measured as fm

    with tempfile.TemporaryDirectory() as tmp:
        r = fm.xdmf_series(Path(tmp))
    src = "closed box, 6 phases; tests/figures_measured.py; tests/test_xdmf_vtk.py"
    return {"xdmf_integrals": _fig(max(r["pressure"], r["force"]), "", 1, "sum p A and the pressure resultant",
                                   src, kind="roundoff")}


def bundled_unbalanced() -> dict:
    """(slow: a minute) The bundled whole-ship deck's unbalanced variant solved by ccx
    (tests/test_bundled_fe.py)."""
    import figures_measured as fm
    from swath_fe.analysis import analyse
    from swath_fe.config import load_config

    ccx = shutil.which("ccx")
    if ccx is None:
        raise SystemExit("validation_figures: ccx (CalculiX) is not on PATH; the deck figures need it")
    cfg = load_config(ROOT / "examples" / "swath4.toml")
    a = analyse(cfg.hull(), cfg.settings(), cfg.mass(), source=str(cfg.path))
    with tempfile.TemporaryDirectory() as tmp:
        r = fm.bundled_unbalanced(a, cfg, ccx, Path(tmp))
    src = "examples/swath4.toml's FE model, design wave, balance=False; tests/figures_measured.py; tests/test_bundled_fe.py"
    return {"bundled_unbalanced_reaction": _fig(100 * r["reaction"], "%", 3, "the residual the manifest reports",
                                                src),
            "bundled_unbalanced_reported": _fig(100 * r["reported"], "%", 3, "the residual the manifest reports",
                                                src),
            "bundled_unbalanced_error": _fig(r["error"], "", 1, "the residual the manifest reports", src,
                                             kind="roundoff")}


CHEAP = (green_free_surface, ursell_circle, benchmark_twin, mirrored_twin, table4, twin_2d_cuts,
         long_waves_and_prismatic_strip, panel_mesh_swath4, green_integrals, gap_lid, twin_convergence,
         twin_against_converged, strip_panelling, cut_loads_hand, prismatic_pipeline, ccx_small_decks, xdmf_series)
#: the figures of tests that take minutes: ``--checks`` recomputes them; otherwise each keeps its
#: stored value and the date it was measured
SLOW_CHECKS = (irregular_frequency, odd_gap_resonance, twin_resonance_locations, prism_strip_runs,
               swath4_strip_accuracy, swath4_grid_refinement, fe_segment_ccx, bundled_unbalanced,
               error_estimate_honesty)


# -- slow figures: from a `swath-fe run examples/swath4.toml --compare` directory -------------------

#: the strip/3D peak-table rows shown: (location, component)
PEAK_ROWS = (("crossdeck_midpoint", "M"), ("crossdeck_midpoint", "V2"), ("crossdeck_midpoint", "V3"),
             ("crossdeck_strut_junction", "M"), ("crossdeck_strut_junction", "V3"), ("strut_waterline", "M"),
             ("strut_waterline", "V3"), ("motions", "sway"), ("motions", "heave"), ("motions", "roll"))


def strip_3d_table(run_dir: Path) -> dict:
    summary = json.loads((run_dir / "summary.json").read_text())
    rows = {(r["location"], r["component"]): r for r in summary["hydro3d"]["peaks"]}
    out = {}
    src = f"swath-fe run examples/swath4.toml --compare: summary.json hydro3d.peaks"
    for loc, comp in PEAK_ROWS:
        r = rows[(loc, comp)]
        key = f"strip3d_{loc}_{comp}"
        for field, digits in (("strip_peak", 4), ("strip_lambda_over_b", 3), ("peak_3d", 4),
                              ("lambda_over_b_3d", 3), ("ratio", 3)):
            out[f"{key}_{field}"] = _fig(r[field], "", digits, "Capytaine 3D panel method", src)
    return out


def ccx_table(run_dir: Path) -> dict:
    from deck_check import deck_loads, run_ccx
    from swath_fe_plugins.calculix import read_ccx_reactions

    ccx = shutil.which("ccx")
    if ccx is None:
        raise SystemExit("validation_figures: ccx (CalculiX) is not on PATH; the ccx table needs it")
    deck_dir = run_dir / "loadcases"
    manifest = json.loads((deck_dir / "manifest.json").read_text())
    inp = deck_dir / f"{manifest['basename']}.inp"  # the deck; the cases' loads are *INCLUDEd files beside it
    names = [c["name"] for c in manifest["cases"]]
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp) / "loadcases"
        shutil.copytree(deck_dir, work)  # the deck and its *INCLUDEd case files; ccx writes beside them
        dat = run_ccx(ccx, work, inp.stem)
        reactions = read_ccx_reactions(dat)
        steps, _ = deck_loads(work / inp.name)
    src = "ccx 2.20 on the CalculiX deck of `make run` (examples/swath4.toml); tests/test_bundled_fe.py"
    for i, (name, st) in enumerate(zip(names, steps), start=1):
        p = float(np.linalg.norm(st.pressure_force))
        r = reactions[i]
        out[f"ccx_step{i:02d}_pressure_resultant"] = _fig(p, "N", 4, name, src)
        out[f"ccx_step{i:02d}_reaction"] = _fig(np.linalg.norm(r) / p, "", 2, "balanced: 0", src, kind="roundoff")
        out[f"ccx_step{i:02d}_reaction_plus_load"] = _fig(np.linalg.norm(r + st.force) / p, "", 2,
                                                          "the deck's own load cards", src, kind="roundoff")
    return out


# -- rendering ---------------------------------------------------------------------------------------

#: what each cheap figure measures, as the manual's validation page names it
LABELS = {
    "green_free_surface_analytic": "Green function: free-surface condition G_z - K G on z = 0, analytic gradient",
    "green_free_surface_fd": "Green function: the same by 4th-order finite differences (h = 1e-3)",
    "ursell_heave_added_mass": "half-immersed circle, Ka = 0.05-2.5, default panelling: heave added mass, worst",
    "ursell_heave_damping": "half-immersed circle: heave damping, worst",
    "ursell_sway_added_mass": "half-immersed circle: sway added mass, worst",
    "ursell_sway_damping": "half-immersed circle: sway damping, worst",
    "twin_energy_flux": "benchmark twin: damping against the radiated energy flux (scaled by the maximum), worst mode",
    "twin_haskind": "benchmark twin: Haskind against the direct exciting force (scaled), worst mode",
    "twin_diffraction_energy": "benchmark twin: diffraction energy |T|^2 + |R|^2 - 1, worst",
    "mirrored_twin": "mirrored twin against the two bodies solved unmirrored (relative, worst coefficient)",
    "table4_hulls": "Table-4 example hulls: dimensions, displacement, areas, worst of 30",
    "strip_volume": "strip volume against the mesh volume, 40 stations, the four example hulls, worst",
    "cuts_p_against_q": "free-body cuts: the load on P computed from P against from Q, 2D model (relative)",
    "midpoint_symmetry": "midpoint symmetry: sway and roll parts of V2 and M (relative to the largest load)",
    "long_wave_limits": "long waves (lambda/B = 2e4): heave and sway RAO -> 1, roll -> wave slope, worst",
    "prismatic_strip_raos": "strip model of a prismatic twin against the 2D model times the length: RAOs",
    "prismatic_strip_loads": "the same: integrated cut loads",
    "panel_mesh_volume": "3D panel mesh of SWATH 4 (default size): volume",
    "panel_mesh_waterplane": "3D panel mesh of SWATH 4: waterplane area",
    "panel_mesh_zb": "3D panel mesh of SWATH 4: z_B",
    "panel_mesh_xb": "3D panel mesh of SWATH 4: x_B",
}
#: the strip/3D rows' names
PEAK_LABELS = {"crossdeck_midpoint": "midpoint", "crossdeck_strut_junction": "junction",
               "strut_waterline": "strut waterline", "motions": ""}
PEAK_UNITS = {"M": "N m/m", "V2": "N/m", "V3": "N/m", "sway": "m/m", "heave": "m/m", "roll": "rad/m"}


def _md(text: str) -> str:
    """``text`` as Markdown table-cell text: pipes escaped everywhere, emphasis and math marks
    outside `code spans` (whose text is literal)."""
    parts = str(text).split("`")
    for i in range(0, len(parts), 2):
        parts[i] = parts[i].replace("*", "\\*").replace("_", "\\_").replace("$", "\\$")
    return "`".join(parts).replace("|", "\\|")


def page_tables(figures: dict) -> dict[str, str]:
    """The manual's generated validation tables (MyST Markdown), by name: ``checks``,
    ``strip3d``, ``ccx`` and ``tests``. A figure missing from ``figures`` leaves its row out."""
    checks = ["| check | reference | measured |", "| --- | --- | --- |"]
    for key, label in LABELS.items():
        if key in figures:
            f = figures[key]
            checks.append(f"| {_md(label)} | {_md(f['reference'])} | {fmt(f)} |")
    sources = sorted({figures[k]["source"] for k in LABELS if k in figures})
    checks += ["", "Sources: " + "; ".join(_md(x) for x in sources) + "."]
    dates = sorted({figures[k].get("measured", "") for k in LABELS if k in figures} - {""})
    if dates:
        checks.append(f"Measured {', '.join(dates)}.")
    strip3d = ["| location, component | strip peak | at lambda/B | 3D peak | at lambda/B | ratio |",
               "| --- | --- | --- | --- | --- | --- |"]
    for loc, comp in PEAK_ROWS:
        key = f"strip3d_{loc}_{comp}"
        if f"{key}_ratio" not in figures:
            continue
        unit = PEAK_UNITS.get(comp, "")
        name = f"{PEAK_LABELS[loc]} {comp}".strip() if loc != "motions" else f"{comp} RAO"
        g = {k: figures[f"{key}_{k}"] for k in ("strip_peak", "strip_lambda_over_b", "peak_3d", "lambda_over_b_3d",
                                                "ratio")}
        strip3d.append(f"| {name} | {fmt(g['strip_peak'])} {unit} | {fmt(g['strip_lambda_over_b'])} "
                       f"| {fmt(g['peak_3d'])} {unit} | {fmt(g['lambda_over_b_3d'])} | {fmt(g['ratio'])} |")
    ccx = ["| step | case | pressure resultant \\|P\\| | \\|reaction\\| / \\|P\\| | \\|reaction + deck load\\| / \\|P\\| |",
           "| --- | --- | --- | --- | --- |"]
    step = 1
    while f"ccx_step{step:02d}_pressure_resultant" in figures:
        p = figures[f"ccx_step{step:02d}_pressure_resultant"]
        ccx.append(f"| {step} | `{p['reference']}` | {fmt(p)} | {fmt(figures[f'ccx_step{step:02d}_reaction'])} "
                   f"| {fmt(figures[f'ccx_step{step:02d}_reaction_plus_load'])} |")
        step += 1
    measured = {k: v.get("measured", "") for k, v in figures.items()}
    return {"checks": "\n".join(checks) + "\n",
            "strip3d": "\n".join(strip3d) + f"\n\nMeasured {measured.get('strip3d_crossdeck_midpoint_M_ratio', '')}.\n",
            "ccx": "\n".join(ccx) + f"\n\nMeasured {measured.get('ccx_step01_reaction', '')}.\n",
            "tests": tests_table(figures)}



def _estimate_cells(group: str) -> str:
    """The validation page's template of one response group of :func:`error_estimate_honesty`, both hulls."""
    return " / ".join(f"{{estimate_{h}_{group}_honest}} of {{estimate_{h}_{group}_points}} (median "
                      f"{{estimate_{h}_{group}_median}})" for _, h in ESTIMATE_HULLS)


#: "Figures measured by the tests": (check, reference, measured (``{key}`` is a stored figure,
#: printed at its precision), what the test enforces, the test)
TEST_ROWS = (
    ("Green function: closed form (principal-value integral), 5 points", "adaptive quadrature",
     "{green_principal_value} (relative)", "1e-9", "test_green.py"),
    ("Green function: panel integrals of G, dG/dn_P, dG/dn_q (5 panels, 6 points)", "adaptive quadrature",
     "{green_panel_integrals}", "1e-9", "test_green.py"),
    ("Green function: radiation condition, remainder times (K r)^2 at K r = 50-400", "outgoing wave",
     "wave part exact to {green_radiation_wave}; changes fall 4x per doubling of r within {green_radiation_decay}",
     "1e-9; 0.01", "test_green.py"),
    ("gap lid: eps -> 0 gives the plain problem (benchmark twin)", "no lid",
     "change {gap_lid_change} at eps = 1e-6; x {gap_lid_linearity} from eps = 1e-6 to 1e-4 (linear: 100)",
     "1e-5, and 100 within 5 %", "test_hydro.py"),
    ("irregular frequency of a box (K b / pi = coth(pi d / b), +-2 %, 201 points)", "200-panel solution",
     "with removal {irregular_with_removal} (second difference {irregular_smoothness}); without: "
     "{irregular_without_removal} (the spike, heave)", "3 %; spike > 5 % and 3x", "test_hydro.py"),
    ("default panelling of the benchmark twin (nested, Richardson), default / 200 / 400 panels",
     "their Richardson limit", "observed order {twin_order_min}-{twin_order_max}; default within "
     "{twin_default_vs_limit}", "order > 1.5; 1 %", "test_hydro.py"),
    ("default panelling of the benchmark twin: A, B, F, demihull loads at lambda/B = 0.35-20 outside 3 % "
     "bands of the gap resonances, error with a floor of 10 % of the maximum",
     "400/800-panel Richardson limit (`tests/reference/twin_converged.py`)",
     "worst / median: A {twin_worst_added_mass} / {twin_median_added_mass}, B {twin_worst_damping} / "
     "{twin_median_damping}, F {twin_worst_excitation} / {twin_median_excitation}, demihull loads "
     "{twin_worst_demihull_loads} / {twin_median_demihull_loads}; the 100-panel level alone: "
     "{twin_fine_worst_added_mass}, {twin_fine_worst_damping}, {twin_fine_worst_excitation}, "
     "{twin_fine_worst_demihull_loads} worst",
     "2 % worst; worst below 0.4 x and median below 0.25 x the single level's", "test_accuracy.py"),
    ("honesty of the twin's three-level error estimate: actual / (2 x estimate + 0.5 % of the maximum)",
     "same", "A {twin_honesty_added_mass}, B {twin_honesty_damping}, F {twin_honesty_excitation}, demihull "
     "loads {twin_honesty_demihull_loads}; not vacuous: estimate / (20 x actual + 0.5 %) {twin_vacuity_added_mass}, "
     "{twin_vacuity_damping}, {twin_vacuity_excitation}, {twin_vacuity_demihull_loads}; the two-level estimate "
     "would reach {twin_two_level_estimate}", "1; 1 (three-level < 0.2, two-level > 1)", "test_accuracy.py"),
    ("gap-resonance locations of the twin, default finder (extrapolated from 50/100 panels)", "same",
     "frequency within {twin_resonance_extrapolated}; one level {twin_resonance_one_level_min}-"
     "{twin_resonance_one_level_max}; actual error {twin_resonance_error_over_estimate} x the finder's estimate",
     "0.05 %; 2 x", "test_accuracy.py"),
    ("odd gap mode of the twin, default panelling, one level", "converged lambda/B = 1.57304, Q = 3957.7 "
     "(141/200/283 panels)", "lambda/B {odd_mode_lambda} ({odd_mode_lambda_error}), Q {odd_mode_q} "
     "({odd_mode_q_error})", "0.0064 in lambda/B, 45 in Q", "test_resonance.py"),
    ("the same pole against a least-squares pole fit to the solver's response (33 points, +-8 half-widths)",
     "fit", "fit residual {odd_mode_fit_residual}; half-width within {odd_mode_fit_half_width}",
     "1e-4; 2 %", "test_resonance.py"),
    ("default strip panelling (60, the strip panel rule), one level, SWATH 4's largest section: demihull "
     "force of each potential", "Richardson limit from 120/240 panels (same rule)",
     "radiation {strip_panel_radiation}, diffraction {strip_panel_diffraction}, Froude-Krylov "
     "{strip_panel_froude_krylov}", "7.2 %, and 0.5 % for Froude-Krylov", "test_panel_accuracy.py"),
    ("strip run, prismatic twin, default panelling, all cuts, components and motions, above 1.7 overall "
     "beams outside 3 % of the gap resonances", "the same run with 4x panels",
     "honesty {prism_honesty}; worst {prism_worst_far} (medians {prism_median_far_min}-"
     "{prism_median_far_max}) away from the motion resonances, {prism_worst_near} inside their 3 % bands",
     "honesty 1; 2 % away from the motion resonances", "test_accuracy.py"),
    ("grid refinement at every resonance (gap and motion), prismatic twin", "25 more points across each",
     "peak heights change {prism_refinement_worst} at worst ({prism_refinement_peaks} peaks)", "1 %",
     "test_accuracy.py"),
    ("SWATH 4 at the defaults (slow): every peak within 3 half-widths of a gap or motion resonance, "
     "damped roll resonance (Q = {swath4_roll_q}) included", "25 more points across each resonance",
     "worst {swath4_refinement_worst}, {swath4_refinement_peaks} peaks", "1 %", "test_accuracy.py (slow)"),
    ("SWATH 4 strip run at the defaults (slow), all cuts, components and the five motions, "
     "{swath4_frequencies} judged frequencies, motion resonances included",
     "the same run with 4x panels (`tests/reference/swath4_4x.py`)",
     "honesty {swath4_honesty} at worst; the estimate a median {swath4_estimate_over_actual_min}-"
     "{swath4_estimate_over_actual_max} x the actual error; worst error (floor 10 %): midpoint V2 "
     "{swath4_worst_midpoint_V2}, M {swath4_worst_midpoint_M}, V3 {swath4_worst_midpoint_V3}; junction and "
     "strut-waterline cuts {swath4_other_cuts_worst}; sway {swath4_worst_motion_sway}, heave "
     "{swath4_worst_motion_heave}, roll {swath4_worst_motion_roll}, pitch {swath4_worst_motion_pitch}, yaw "
     "{swath4_worst_motion_yaw}", "honesty 1; 2 %", "test_accuracy.py (slow)"),
    ("strip error estimate honest and useful (slow): SWATH 4 / the short-strut SWATH at the defaults, every "
     "cut load and motion at every judged frequency (above 1.7 overall beams, 3 % from the gap resonances, "
     "motion resonances included); errors relative to max(|H_4x|, 0.1 max |H_4x|)",
     "the same run with 4x panels",
     "points with actual <= estimate: every response " + _estimate_cells("every") + "; loads, sway, heave, roll "
     + _estimate_cells("loads_motions") + "; pitch alone " + _estimate_cells("pitch") + "; yaw alone "
     + _estimate_cells("yaw"),
     "99 %, median estimate / actual <= 4; pitch, yaw alone 98.5 %, median <= 4", "test_error_estimate.py (slow)"),
    ("free-body cuts of every standard, deck and strut cut: V2, V3, M about the documented points",
     "closed-form hand values (prescribed pressure, mass, motions)",
     "force {cuts_hand_force}; moment {cuts_hand_moment_over_bound} x the midpoint rule's exact bound "
     "({cuts_hand_moment_bound} of the loads)", "the bound; 1e-11 for forces", "test_cut_loads_closed_form.py"),
    ("midpoint symmetry: heave out of V3 (2D model)", "exact", "{midpoint_symmetry_v3}", "1e-14",
     "test_motions_loads.py"),
    ("strip model of a mesh hull (prismatic twin) against its 2D model times length", "exact",
     "RAOs {mesh_strip_raos}, loads {mesh_strip_loads}", "1e-12", "test_analysis.py"),
    ("free-body cuts from P and from Q, strip model of the mesh hull", "equations of motion",
     "{mesh_cuts_p_against_q}", "1e-11", "test_analysis.py"),
    ("mapped hull pressure integrated over a prismatic twin FE mesh (2D and strip)",
     "section forces times length", "sway {mapped_pressure_sway}, heave {mapped_pressure_heave}, roll "
     "{mapped_pressure_roll}", "2.5 %", "test_loadcases.py"),
    ("balanced load cases with the shell's own masses: pressure plus inertia", "equilibrium",
     "{balanced_cases_residual}", "1e-12", "test_loadcases.py"),
    ("CalculiX, SWATH 4 segment (`examples/fe_segment.py`): support reactions", "pressure resultant",
     "{segment_reactions}", "0.8 %", "test_fe_end_to_end.py"),
    ("CalculiX midspan section V2, V3, M of the segment", "computed loads (2D model)",
     "{segment_section_V2}, {segment_section_V3}, {segment_section_M}", "2 %", "test_fe_end_to_end.py"),
    ("the bundled whole-ship deck, an unbalanced variant (design wave, balance=False)",
     "the residual the manifest reports", "ccx reactions {bundled_unbalanced_reaction} of the pressure resultant "
     "against {bundled_unbalanced_reported} reported; difference {bundled_unbalanced_error}", "1 %",
     "test_bundled_fe.py"),
    ("exporters: *DLOAD sign and OP=NEW, an unbalanced closed box (4 cases)", "minus the applied resultant",
     "{box_unbalanced_reactions}", "1e-6", "test_calculix.py"),
    ("two unconnected bodies, each on its own 3-2-1 supports (balanced / unbalanced cases)",
     "each body's net load", "{two_bodies_balanced} / {two_bodies_unbalanced} of the pressure resultant",
     "1e-5", "test_deck_checks.py"),
    ("shell pressure offset, curved shell R = 2 m, t = 10 and 50 mm", "exact resultant",
     "{shell_offset_10mm}, {shell_offset_50mm} with OFFSET=-0.5; without: {shell_no_offset_10mm}, "
     "{shell_no_offset_50mm} (t/(2R): 0.25, 1.25 %)", "1e-5; without: t/(2R) within 10 %", "test_deck_checks.py"),
    ("XDMF series read by vtkXdmfReader, whole dataset integrated per step", "sum p A and the pressure resultant",
     "{xdmf_integrals}", "1e-12", "test_xdmf_vtk.py"),
)


def _fill(template: str, figures: dict) -> str | None:
    """``template`` with every ``{key}`` replaced by the stored figure; None if one is missing."""
    import re

    keys = re.findall(r"\{(\w+)\}", template)
    if any(k not in figures for k in keys):
        return None
    return re.sub(r"\{(\w+)\}", lambda m: fmt(figures[m.group(1)]), template)


def tests_table(figures: dict) -> str:
    """The manual's table of the figures the tests enforce (MyST Markdown), from ``figures``;
    a row with a figure not stored says so."""
    import re

    lines = ["| check | reference | measured | test enforces | test, measured |", "| --- | --- | --- | --- | --- |"]
    for check, ref, measured, enforces, test in TEST_ROWS:
        keys = re.findall(r"\{(\w+)\}", check + measured)
        got = _fill(measured, figures)
        dates = sorted({figures[k].get("measured", "") for k in keys if k in figures} - {""})
        label = _fill(check, figures) or re.sub(r"\{\w+\}", "?", check)
        lines.append(f"| {_md(label)} | {_md(ref)} | {_md(got) if got else 'not stored yet'} | {_md(enforces)} "
                     f"| `tests/{test.split()[0]}`{' (slow)' if 'slow' in test else ''}, {', '.join(dates)} |")
    return "\n".join(lines) + "\n"


def fmt(fig: dict) -> str:
    """A figure as the README and the manual print it: ``digits`` significant digits and its unit."""
    v, d = fig["value"], fig["digits"]
    if v == 0 or not math.isfinite(v):
        s = f"{v:g}"
    elif abs(v) >= 1e5 or abs(v) < 1e-3:
        s = f"{v:.{max(d - 1, 0)}e}".replace("e-0", "e-").replace("e+0", "e").replace("e+", "e")
    else:
        s = f"{v:.{max(d - 1 - math.floor(math.log10(abs(v))), 0)}f}"
    return f"{s} {fig['unit']}".strip()


#: the README's short table: (check, reference, [figure keys], link anchor on the validation page)
README_ROWS = (
    ("half-immersed circle, added mass / damping (heave)", "Ursell multipoles",
     ("ursell_heave_added_mass", "ursell_heave_damping")),
    ("benchmark twin: damping against radiated energy flux / Haskind", "exact relations",
     ("twin_energy_flux", "twin_haskind")),
    ("Table-4 hulls: dimensions, displacement, areas", "the report's Table 4", ("table4_hulls",)),
    ("SWATH 4 strip run at the defaults, every cut load and motion: worst discretisation error",
     "the same run with 4x panels", ("swath4_worst",)),
    ("strip error estimate, every cut load and motion: share of points with actual error <= estimate, SWATH 4 / "
     "short-strut SWATH", "the same run with 4x panels",
     ("estimate_swath4_every_honest", "estimate_short_strut_every_honest")),
    ("the same: median estimate / actual error, SWATH 4 / short-strut SWATH", "the same run with 4x panels",
     ("estimate_swath4_every_median", "estimate_short_strut_every_median")),
    ("SWATH 4 midpoint M peak, strip / 3D", "Capytaine 3D", ("strip3d_crossdeck_midpoint_M_ratio",)),
    ("SWATH 4 junction V3 peak, strip / 3D", "Capytaine 3D", ("strip3d_crossdeck_strut_junction_V3_ratio",)),
    ("bundled FE model: ccx support reactions / pressure resultant, design case", "balanced: 0",
     ("ccx_step01_reaction",)),
)
README_START = "<!-- validation table: generated by benchmarks/validation_figures.py --readme -->"
README_END = "<!-- end of validation table -->"


def readme_table(figures: dict) -> str:
    lines = [README_START, "", "| check | reference | measured |", "| --- | --- | --- |"]
    for check, ref, keys in README_ROWS:
        lines.append(f"| {check} | {ref} | {' / '.join(fmt(figures[k]) for k in keys)} |")
    lines += ["", README_END]
    return "\n".join(lines)


def agrees(stored: dict, new: dict) -> bool:
    """Is ``new`` the stored figure within its stated precision? Round-off figures (``kind``
    ``roundoff``) vary with the platform's arithmetic: they agree within a factor 10."""
    a, b = stored["value"], new["value"]
    if stored.get("kind") == "roundoff":
        return (a == b == 0) or (a > 0 and b > 0 and abs(math.log10(b / a)) <= 1) or max(a, b) < 1e-15
    return fmt(stored) == fmt(new) or abs(a - b) <= 0.5 * 10 ** (math.floor(math.log10(abs(a) or 1e-300))
                                                                - stored["digits"] + 1)


def compute(slow_dir: Path | None = None, checks: bool = False, only: list[str] | None = None) -> dict:
    """The figures: the cheap set, with ``checks`` the slow tests' set (:data:`SLOW_CHECKS`), with
    ``slow_dir`` the strip/3D and ccx tables; ``only``: just the named functions of either set."""
    figures = {}
    for f in CHEAP + SLOW_CHECKS:
        if (only and f.__name__ not in only) or (not only and f not in CHEAP and not checks):
            continue
        for k, v in f().items():
            figures[k] = {**v, "cheap": f in CHEAP}
    if slow_dir is not None:
        for f in (strip_3d_table, ccx_table):
            for k, v in f(slow_dir).items():
                figures[k] = {**v, "cheap": False}
    return figures


def write_compare_config(path: Path) -> Path:
    """The bundled SWATH 4 config for the validation's 3D comparison, written to ``path``.

    The bundled run checks the modelling error at 5 3D frequencies around the
    midpoint M peak only (``[hydro] compare_frequencies = "peak"``); the stored
    strip/3D figures take the full 3D grid: 24 frequencies spread over 1.5-25
    overall beams, denser around every strip peak (the V3 peaks sit at the heave
    and roll resonances, outside the M peak's window).  The hull and FE-mesh
    paths are made absolute, so the config runs from anywhere.
    """
    ex = ROOT / "examples"
    lines = []
    for line in (ex / "swath4.toml").read_text(encoding="utf-8").splitlines():
        key = line.split("=")[0].strip()
        if key in ("file", "target_mesh") and "=" in line:
            name = line.split("=", 1)[1].strip().strip('"')
            line = f'{key} = "{(ex / name).as_posix()}"'
        elif key == "compare_frequencies":
            line = 'compare_frequencies = "spread"'
        elif key == "n_frequencies" and line.strip() == "n_frequencies = 5":
            line = "n_frequencies = 24"
        lines.append(line)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--slow", type=Path, metavar="RUN_DIR",
                    help="output directory of `swath-fe run examples/swath4.toml --compare`")
    ap.add_argument("--checks", action="store_true",
                    help="also the figures of the slow tests (minutes: the SWATH 4 accuracy runs, the segment ccx run)")
    ap.add_argument("--only", nargs="+", metavar="NAME",
                    help="compute only these figure functions (cheap or slow, e.g. error_estimate_honesty); "
                         "the other figures keep their stored value and date")
    ap.add_argument("--write", action="store_true", help=f"store the figures in {FIGURES.relative_to(ROOT)}")
    ap.add_argument("--readme", action="store_true", help="print the README's validation table")
    ap.add_argument("--compare-config", type=Path, metavar="PATH",
                    help="write the config of the 3D comparison run (the full 3D grid) to PATH and stop")
    args = ap.parse_args(argv)
    if args.compare_config is not None:
        print(write_compare_config(args.compare_config))
        return 0
    stored = json.loads(FIGURES.read_text())["figures"] if FIGURES.exists() else {}
    if args.readme:
        print(readme_table(stored))
        return 0
    known = {f.__name__ for f in CHEAP + SLOW_CHECKS}
    if args.only and set(args.only) - known:
        ap.error(f"--only: no figure function {sorted(set(args.only) - known)}; the figure functions are "
                 f"{', '.join(sorted(known))}")
    today = _dt.date.today().isoformat()
    new = compute(args.slow, checks=args.checks, only=args.only)
    merged = dict(stored)
    for k, v in new.items():
        merged[k] = {**v, "measured": today}
        old = stored.get(k)
        flag = "" if old is None or agrees(old, v) else f"   (stored {fmt(old)})"
        print(f"{k:<48} {fmt(v):>14}{flag}")
    if args.write:
        FIGURES.parent.mkdir(parents=True, exist_ok=True)
        # re-read: another run may have stored other figures meanwhile; this one replaces its own
        merged = {**(json.loads(FIGURES.read_text())["figures"] if FIGURES.exists() else {}),
                  **{k: {**v, "measured": today} for k, v in new.items()}}
        text = json.dumps({"generated_by": "benchmarks/validation_figures.py", "figures": merged}, indent=1,
                          sort_keys=True)
        tmp = FIGURES.with_suffix(".json.tmp")
        tmp.write_text(text + "\n")
        tmp.replace(FIGURES)
        print(f"wrote {FIGURES.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
