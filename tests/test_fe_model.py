"""The bundled whole-ship FE model (examples/build_fe_model.py -> examples/swath4_fe.inp).

Checks that need no hydrodynamics: the committed mesh is what the script builds
from the config's generator parameters (so it cannot go stale when the generator
changes), it is one connected structure of mostly quads, its wetted skin is
outward-oriented and lies on the generator's hull surface.  The mapping and solver checks on it are in test_bundled_fe.py.
"""

from __future__ import annotations

import sys
import tomllib
from pathlib import Path

import numpy as np
import pytest

from swath_fe.loadcases import read_target_mesh
from swath_fe_plugins.fe_decks import connected_components

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "examples"))
import build_fe_model as bfm  # noqa: E402

CONFIG = ROOT / "examples" / "swath4.toml"


@pytest.fixture(scope="module")
def built():
    return bfm.build_fe_model(bfm.params_from_config(CONFIG))


@pytest.fixture(scope="module")
def committed():
    cfg = tomllib.loads(CONFIG.read_text())
    return read_target_mesh(CONFIG.parent / cfg["load_cases"]["target_mesh"])


def test_config_uses_the_committed_model_in_all_formats():
    cfg = tomllib.loads(CONFIG.read_text())
    assert cfg["load_cases"]["target_mesh"] == "swath4_fe.inp"
    assert set(cfg["output"]["formats"]) == {"hdf5", "meshio", "calculix", "nastran"}
    assert (CONFIG.parent / "swath4_fe.inp").stat().st_size < 10e6


def test_committed_mesh_is_what_the_script_builds(built, committed):
    assert committed.n_nodes == built.n_nodes and committed.n_faces == built.n_faces
    # the file numbers nodes and elements 1.. in the builder's order
    order = np.argsort(committed.node_ids)
    assert np.array_equal(committed.node_ids[order], np.arange(1, built.n_nodes + 1))
    assert np.allclose(committed.points[order], built.points, rtol=0, atol=1e-9)

    def by_label(mesh, node_labels):
        out, thick = {}, {}
        for (_, conn, sl) in mesh.iter_blocks():
            for e, row, t in zip(mesh.element_ids[sl], conn, mesh.thickness[sl]):
                out[int(e)] = tuple(int(node_labels[n]) for n in row)
                thick[int(e)] = float(t)
        return out, thick

    faces_c, t_c = by_label(committed, committed.node_ids)
    faces_b, t_b = by_label(built, np.arange(1, built.n_nodes + 1))
    assert faces_c == faces_b
    assert all(abs(t_c[e] - t_b[e]) < 1e-12 for e in t_b)
    assert committed.density == built.density
    assert {k.upper() for k in built.cell_sets} == set(committed.cell_sets) - {"E_QUAD", "E_TRI"}
    for k, v in built.cell_sets.items():
        assert np.array_equal(np.sort(committed.element_ids[committed.cell_sets[k.upper()]]), np.sort(v) + 1), k


def test_one_connected_structure_of_mostly_quads(committed):
    assert len(connected_components(committed)) == 1
    q = bfm.quality(committed) if "WETTED" in committed.cell_sets else None
    assert q["quad_share"] > 0.9 and q["components"] == 1
    assert q["aspect_p95"] < 6.0 and q["warp_max"] < 0.05
    for part in ("HULL", "STRUT", "DECK_BOTTOM", "DECK_TOP", "DECK_SIDE", "BULKHEAD", "STRUT_END", "END_CAP"):
        assert committed.cell_sets[part].size > 0, part


def test_wetted_skin_is_closed_outward_and_on_the_hull(built):
    """Hull plating normals point away from the hull axis (into the water), its nodes
    lie on the generator's ellipses, and the strut walls at y_c +- t(x)/2."""
    p = bfm.params_from_config(CONFIG)
    m = built
    wet = m.cell_sets["WETTED"]
    c, n = m.face_centres[wet], m.face_normals[wet]
    hull = np.isin(wet, m.cell_sets["hull"])
    yc = np.sign(c[:, 1]) * 0.5 * p.separation
    radial = np.column_stack([c[:, 1] - yc, c[:, 2] - p.zc])
    assert np.all(np.sum(n[hull][:, 1:] * radial[hull], axis=1) > 0)
    # hull plating nodes lie on the generator's ellipses
    nodes = np.unique(np.concatenate([conn[np.isin(np.arange(sl.start, sl.stop), m.cell_sets["hull"])].ravel()
                                      for _, conn, sl in m.iter_blocks()]))
    x, y, z = m.points[nodes].T
    ay, az = p.radii(x)
    r = ((np.abs(y) - 0.5 * p.separation) / ay) ** 2 + ((z - p.zc) / az) ** 2
    assert np.allclose(r, 1.0, atol=1e-9)
    # strut walls at y_c +- t(x)/2
    strut = np.isin(wet, m.cell_sets["strut"])
    ts = p.strut_thickness(c[strut, 0])
    assert np.all(np.abs(np.abs(np.abs(c[strut, 1]) - 0.5 * p.separation) - 0.5 * ts) < 0.02 * p.strut_beam)


def test_fe_script_rejects_unknown_generator_keys(tmp_path):
    cfg = tmp_path / "x.toml"
    cfg.write_text("[generator]\nlength = 10.0\nbogus = 1\n")
    with pytest.raises(ValueError, match=r"x.toml: \[generator\] keys \['bogus'\]"):
        bfm.params_from_config(cfg)
