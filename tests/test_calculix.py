"""Run Debian's CalculiX (``ccx``) on decks written by the calculix exporter.

These tests prove the ``*DLOAD`` pressure sign (``P = -face_pressure``), the
``OP=NEW`` step independence, the 3-2-1 supports and the reaction parser:

(a) a closed box under uniform pressure on all outer faces is self-balanced, so the
    support reactions vanish (relative to the resultant on one face);
(b) the same box under unbalanced loads (pressure on the top, a wave-like pressure
    field, nodal forces) has support reactions equal to minus the applied resultant,
    force and moment, within 1e-6 relative.  With the sign wrong the reactions would
    have the opposite sign.

ccx is installed by ``.ci/run`` in CI (``apt-get install -y calculix-ccx``).  Without
it the tests skip locally, but fail in CI (``CI=true``) so a missing solver is loud.
"""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import swath_fe.exporters as ex
from swath_fe.loadcases import LoadCase, LoadCaseSet
from swath_fe_plugins.calculix import read_ccx_node_forces, read_ccx_reactions
from conftest import ccx_or_skip
from test_exporters import TOP, box_mesh, make_case_set

#: The .dat file prints 7 significant digits; 1e-6 relative is just above that.
RTOL = 1e-6


@pytest.fixture(scope="module")
def ccx():
    return ccx_or_skip()


def run_ccx(ccx_exe: str, case_set: LoadCaseSet, out_dir: Path, *, basename: str = "job", **options):
    """Export, run ccx in ``out_dir`` and return (reactions per step, node forces per step)."""
    ex.export(case_set, out_dir, formats=["calculix"], basename=basename, options={"calculix": options})
    proc = subprocess.run([ccx_exe, "-i", basename], cwd=out_dir, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and "Job finished" in proc.stdout, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "ERROR" not in proc.stdout, proc.stdout[-3000:]
    dat = out_dir / f"{basename}.dat"
    return read_ccx_reactions(dat), read_ccx_node_forces(dat)


@pytest.fixture(scope="module")
def box():
    return box_mesh(divisions=(8, 4, 4), thickness=0.01)


def test_self_balanced_closed_box_has_zero_reactions(ccx, box, tmp_path):
    mesh, label = box
    outer = label[:, 1] != 0
    p0 = 2.0e4
    cs = LoadCaseSet(mesh=mesh, cases=[LoadCase(name="uniform", definition={"type": "static", "pressure_Pa": p0},
                                                face_pressure=np.where(outer, p0, 0.0))])
    assert np.abs(cs["uniform"].residual_force).max() < 1e-9 * p0
    reactions, _ = run_ccx(ccx, cs, tmp_path)
    assert set(reactions) == {1}
    one_face = p0 * 2.0 * 1.0  # resultant on the top face, N
    assert np.linalg.norm(reactions[1]) < RTOL * one_face, reactions[1]
    # The supports sat on unloaded bulkhead nodes (otherwise ccx's RF misses their load).
    deck = (tmp_path / "job.inp").read_text()
    assert "nodes carry load: False" in deck


@pytest.mark.parametrize("offset", [0.0, -0.5])
def test_unbalanced_loads_reactions_equal_minus_resultant(ccx, box, tmp_path, offset):
    mesh, label = box
    base = make_case_set(mesh, label, phases=(0.0, 120.0), seed=3)
    top = (label == TOP).all(axis=1)
    # A case that would NOT cancel if OP=NEW were missing (it follows a larger one).
    small = LoadCase(name="top_small", definition={"type": "static", "pressure_Pa": 10.0},
                     face_pressure=np.where(top, 10.0, 0.0))
    cs = LoadCaseSet(mesh=mesh, cases=[*base.cases, small], reference_point=base.reference_point)
    reactions, node_forces = run_ccx(ccx, cs, tmp_path, quad_element="S4", offset=offset)
    assert sorted(reactions) == list(range(1, len(cs) + 1))
    # With OFFSET=-0.5 the plating's mid-surface lies t/2 outside the nodes, and the
    # reactions act there: their moment about the reference point moves by up to
    # |R| t/2 (the box is flat, so the force is exact either way).
    lever = 1e-5 if offset == 0.0 else 0.5 * 0.01
    nid_to_index = {int(n): i for i, n in enumerate(mesh.node_ids)}
    for step, case in enumerate(cs.cases, start=1):
        eq = case.equilibrium
        applied = eq.residual_force
        assert np.linalg.norm(applied) > 1e-3 * eq.load_scale  # really unbalanced
        R = reactions[step]
        assert np.allclose(R, -applied, rtol=0, atol=RTOL * np.linalg.norm(applied)), (case.name, R, applied)
        # The moment of the individual support reactions balances the applied moment.
        rf = node_forces[step]
        assert len(rf) == 3
        M = sum(np.cross(mesh.points[nid_to_index[n]] - cs.reference_point, f) for n, f in rf.items())
        arm = np.ptp(mesh.points, axis=0).max()
        assert np.allclose(M, -eq.residual_moment, rtol=0, atol=max(RTOL * arm * 10, lever) * np.linalg.norm(applied)), \
            case.name
    # Sign spelled out on the top case: 1e4 Pa into the hull on 2 m^2 pushes down,
    # so the supports push up with 2e4 N.
    k = cs.case_names.index("top_static") + 1
    assert reactions[k] == pytest.approx([0.0, 0.0, 2.0e4], abs=RTOL * 2.0e4)


def test_explicit_supports_and_s4r(ccx, box, tmp_path):
    mesh, label = box
    cs = make_case_set(mesh, label, phases=(45.0,), with_forces=False)
    from swath_fe_plugins.fe_decks import choose_supports

    auto = choose_supports(cs)
    reactions, _ = run_ccx(ccx, cs, tmp_path, quad_element="S4R", supports=list(auto.nodes))
    for step, case in enumerate(cs.cases, start=1):
        applied = case.residual_force
        assert np.allclose(reactions[step], -applied, rtol=0, atol=RTOL * np.linalg.norm(applied))


def test_read_ccx_reactions_parses_dat_blocks(tmp_path):
    # Layout of ccx 2.20's .dat (no step headers; one block per step at total time k).
    dat = tmp_path / "x.dat"
    dat.write_text(
        "\n forces (fx,fy,fz) for set SUPPORTS and time  0.1000000E+01\n\n"
        "         1  1.000000E+00 -2.000000E+00  3.000000E+00\n"
        "        50 -1.000000E+00  0.000000E+00  1.000000E+00\n\n"
        " total force (fx,fy,fz) for set SUPPORTS and time  0.1000000E+01\n\n"
        "        0.000000E+00 -2.000000E+00  4.000000E+00\n\n"
        " total force (fx,fy,fz) for set SUPPORTS and time  0.2000000E+01\n\n"
        "        1.500000E+04  2.500000E-08 -3.000000E+00\n"
    )
    r = read_ccx_reactions(dat)
    assert set(r) == {1, 2}
    assert np.array_equal(r[1], [0.0, -2.0, 4.0]) and np.array_equal(r[2], [1.5e4, 2.5e-8, -3.0])
    nf = read_ccx_node_forces(dat)
    assert set(nf) == {1} and np.array_equal(nf[1][50], [-1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="no 'total force' block for set OTHER"):
        read_ccx_reactions(dat, nset="OTHER")
