"""Solver decks that run as written: connected components, supports per component,
the shell pressure offset, and ccx's reactions against the deck's own load cards.

Reference numbers are exact: a statically determinate support of a rigid-body-free
component carries minus the net load applied to that component (Newton), which
:func:`deck_check.deck_loads` integrates independently from the ``*DLOAD`` and
``*CLOAD`` cards.  ccx prints 7 significant digits, hence the 1e-6 tolerances; the
issue's acceptance level is 1 % of the pressure resultant.
"""

from __future__ import annotations

import numpy as np
import pytest

import swath_fe.exporters as ex
from swath_fe.loadcases import LoadCase, LoadCaseSet, TargetMesh
from swath_fe.loadcases.balance import balance_acceleration
from swath_fe_plugins.fe_decks import connected_components, plan_supports
from swath_fe_plugins.calculix import read_ccx_node_forces, read_ccx_reactions
import figures_measured as fm
from conftest import ccx_or_skip
from deck_check import deck_loads, run_ccx
from test_exporters import box_mesh

RTOL = 1e-6


@pytest.fixture(scope="module")
def ccx():
    return ccx_or_skip()


def two_boxes():
    """Two closed boxes 3 m apart in y (two demihulls without a cross deck)."""
    mesh, label = box_mesh(divisions=(4, 2, 2), thickness=0.01)
    n = mesh.n_nodes
    pts = np.vstack([mesh.points + [0, 1.5, 0], mesh.points + [0, -1.5, 0]])
    cells = [(t, np.vstack([c, c + n])) for t, c in mesh.cells]
    return TargetMesh(points=pts, cells=cells, thickness=np.concatenate([mesh.thickness] * 2)), np.vstack([label] * 2)


def wave_cases(mesh, *, balanced: bool, seed=1):
    """Wave-like pressure below z = 0 and nodal forces: balanced by a rigid-body
    acceleration of uniform nodal masses, or an arbitrary unbalanced set."""
    rng = np.random.default_rng(seed)
    c = mesh.face_centres
    # masses on the lower nodes only, so the supports can sit on unloaded ones
    m = np.where(mesh.points[:, 2] < 0, 50.0, 0.0)
    cases = []
    for k, ph in enumerate((0.0, 90.0, 200.0)):
        p = np.where(c[:, 2] < 0, 1e4 * np.cos(1.3 * c[:, 1] - np.radians(ph)) * np.exp(0.5 * c[:, 2]) + 2e3, 0.0)
        fp = -(p[:, None] * mesh.face_vector_areas)
        if balanced:
            a0, al = balance_acceleration(mesh.points, m, np.zeros(3), fp.sum(axis=0),
                                           np.cross(c, fp).sum(axis=0))
            F = -m[:, None] * (a0[None, :] + np.cross(al[None, :], mesh.points))
        else:
            F = np.zeros((mesh.n_nodes, 3))
            low = np.flatnonzero(mesh.points[:, 2] < 0)
            F[rng.choice(low, 5, replace=False)] = rng.normal(0, 2e3, (5, 3))
        cases.append(LoadCase(f"p{k}", {"type": "static"}, p, F))
    return LoadCaseSet(mesh=mesh, cases=cases)


def test_components_are_counted_and_named():
    mesh, _ = two_boxes()
    comps = connected_components(mesh)
    assert len(comps) == 2
    assert [c.faces.size for c in comps] == [mesh.n_faces // 2] * 2
    assert sorted(np.concatenate([c.nodes for c in comps]).tolist()) == list(range(mesh.n_nodes))
    assert "component 1" in comps[0].describe(mesh) and "y 1..2" in comps[0].describe(mesh)
    one, _ = box_mesh(divisions=(4, 2, 2))
    assert len(connected_components(one)) == 1


def test_refuse_names_the_components_and_bad_supports_are_errors():
    mesh, _ = two_boxes()
    cs = wave_cases(mesh, balanced=False)
    for fmt in ("calculix", "nastran"):
        exporter = ex.get_exporter(fmt)()
        with pytest.raises(ValueError, match=rf"{fmt}: the model has 2 unconnected parts.*component 1: 48 elements"
                                             r".*component 2: 48 elements"):
            exporter.export(cs, ".", basename="x", multi_component="refuse")
        with pytest.raises(ValueError, match=r"3 nodes per connected component, 6 in all; got 3 for 2"):
            exporter.export(cs, ".", basename="x", supports=[0, 1, 2])
    plan = plan_supports(cs)
    assert len(plan.supports) == 2 and not plan.loaded
    # supports inside their own component, on nodes no load touches
    for comp, sup in zip(plan.components, plan.supports):
        assert set(sup.nodes) <= set(comp.nodes.tolist())


@pytest.mark.parametrize("balanced", [True, False])
def test_two_components_each_supported_reactions_match_deck_cards(ccx, tmp_path, balanced):
    r = fm.two_components_reactions(ccx, tmp_path, balanced)  # the validation page's figure
    deck = (tmp_path / "job.inp").read_text()
    assert "2 connected component(s)" in deck and "NSET=SUPPORTS_C2" in deck
    assert sum(line.startswith("SPC1") for line in (tmp_path / "job.bdf").read_text().splitlines()) == 6
    assert r["n_components"] == 2
    # the deck's cards state the container's loads (independent integration)
    assert r["cards"] < 1e-9, r
    # the supports carry minus the deck's net load; each component on its own supports
    # carries minus its own net load (ccx prints 7 digits)
    assert r["total_error"] < RTOL, r
    assert r["component_error"] < 10 * RTOL, r
    if balanced:
        assert r["reaction"] < 0.01, r
        assert r["component_share"] > 0.05, r  # the parts alone are not balanced


def curved_panel(t):
    """Quarter cylinder R = 2 m, 2 m long, outward normals; the last quarter unloaded."""
    R, nth, nx = 2.0, 16, 8
    th = np.linspace(0, np.pi / 2, nth + 1)
    xs = np.linspace(0, 2, nx + 1)
    pts = np.array([[x, R * np.cos(a), -R * np.sin(a)] for x in xs for a in th])
    q = [[i * (nth + 1) + j, (i + 1) * (nth + 1) + j, (i + 1) * (nth + 1) + j + 1, i * (nth + 1) + j + 1]
         for i in range(nx) for j in range(nth)]
    mesh = TargetMesh(points=pts, cells=[("quad", q)], thickness=np.full(len(q), t))
    assert np.all(np.sum(mesh.face_normals[:, 1:] * mesh.face_centres[:, 1:], axis=1) > 0)
    p = np.where(mesh.face_centres[:, 0] < 1.5, 1e4, 0.0)
    return LoadCaseSet(mesh=mesh, cases=[LoadCase("u", {"type": "static"}, p)])


@pytest.mark.parametrize("t", [0.01, 0.05])
def test_shell_offset_puts_the_pressure_on_the_meshed_surface(ccx, tmp_path, t):
    """Without the offset ccx applies P on the face at -t/2 and the resultant is off by
    about t/(2R) (0.24 % at 10 mm, 1.2 % at 50 mm, measured; 95 % of t/(2R) here, as a
    quarter of the panel is unloaded); with
    OFFSET=-0.5 that face is the meshed surface and the resultant is exact."""
    r = fm.shell_offset_error(ccx, tmp_path, t)  # the validation page's figure
    assert r["offset"] < 1e-5, r
    assert r["no_offset"] == pytest.approx(t / (2 * 2.0), rel=0.1), r  # the error the offset removes


def test_loaded_supports_are_accounted(ccx, tmp_path):
    """Every node loaded: the supports must carry load.  ccx's RF of a support node is
    its internal force, so it includes the load at that node; the deck records that
    load, and RF - load equals minus the applied total."""
    mesh, _ = box_mesh(divisions=(4, 2, 2), bulkhead=False, thickness=0.01)
    F = np.tile([30.0, -20.0, 10.0], (mesh.n_nodes, 1))
    cs = LoadCaseSet(mesh=mesh, cases=[LoadCase("f", {"type": "static"}, np.zeros(mesh.n_faces), F)])
    plan = plan_supports(cs)
    assert plan.loaded
    ex.export(cs, tmp_path, formats=["calculix"], basename="j")
    assert "nodes carry load: True" in (tmp_path / "j.inp").read_text()
    r = read_ccx_reactions(run_ccx(ccx, tmp_path, "j"))[1]
    at_supports = plan.loads_at_supports["f"]
    assert np.allclose(at_supports, 3 * F[0])
    assert np.allclose(r - at_supports, -F.sum(axis=0), atol=1e-6 * np.abs(F).sum())
    nf = read_ccx_node_forces(tmp_path / "j.dat")[1]
    assert len(nf) == 3
