"""FE mesh readers are discovered through the ``swath_fe.readers`` entry points, like
the exporters: the first-party four are registered in pyproject.toml, a third-party
reader adds an extension, and a broken or misnamed plugin is skipped with a warning
naming it.  The meshio comparison in the readers' module docstring is checked too."""

from __future__ import annotations

import textwrap
from importlib.metadata import EntryPoint
from pathlib import Path

import numpy as np
import pytest

from swath_fe.loadcases import readers as rd

ROOT = Path(__file__).resolve().parents[1]

PLUGIN = '''
import numpy as np
from swath_fe.loadcases.container import TargetMesh
from swath_fe.loadcases.readers import MeshReader

def _read(path, *, ignore_other_elements=False):
    # "x y z" per line; every three points form a triangle
    pts = np.loadtxt(path, ndmin=2)
    tri = np.arange(len(pts)).reshape(-1, 3)
    return TargetMesh(points=pts, cells=(("tri", tri),))

XYZ_READER = MeshReader("xyz", (".xyz",), _read, "triangles as point triples")
CLAIMS_INP = MeshReader("inp2", (".inp",), _read, "tries to take over .inp")
NOT_A_READER = 42
'''


@pytest.fixture
def fake_readers(monkeypatch, tmp_path):
    (tmp_path / "third_party_reader.py").write_text(textwrap.dedent(PLUGIN))
    monkeypatch.syspath_prepend(str(tmp_path))
    real = list(rd.entry_points(group=rd.ENTRY_POINT_GROUP))
    state = {"eps": list(real)}
    monkeypatch.setattr(rd, "entry_points", lambda *, group: list(state["eps"]))

    def set_extra(*extra):
        state["eps"] = real + [EntryPoint(name=n, value=v, group=rd.ENTRY_POINT_GROUP) for n, v in extra]
        return rd.list_readers(refresh=True)

    yield set_extra
    rd._READERS = None


def test_first_party_readers_are_entry_points():
    names = {ep.name for ep in rd.entry_points(group=rd.ENTRY_POINT_GROUP)}
    assert {"calculix", "nastran", "gmsh", "vtu"} <= names
    found = rd.list_readers(refresh=True)
    assert {s: r.name for s, r in found.items()} == {
        ".inp": "calculix", ".bdf": "nastran", ".nas": "nastran", ".dat": "nastran", ".msh": "gmsh", ".vtu": "vtu"}


def test_third_party_reader_adds_an_extension(fake_readers, tmp_path):
    found = fake_readers(("xyz", "third_party_reader:XYZ_READER"))
    assert found[".xyz"].name == "xyz"
    f = tmp_path / "two.xyz"
    f.write_text("0 0 0\n1 0 0\n0 1 0\n1 1 0\n2 1 0\n1 2 0\n")
    tm = rd.read_target_mesh(f)
    assert tm.points.shape == (6, 3)


@pytest.mark.parametrize("value, needle", [("third_party_reader:NOT_A_READER", "not a"),
                                           ("no_such_module_xyz:R", "failed to load"),
                                           ("third_party_reader:CLAIMS_INP", "keeps")])
def test_bad_reader_plugin_warns_with_its_name(fake_readers, value, needle):
    with pytest.warns(UserWarning, match=needle) as rec:
        found = fake_readers(("bad", value))
    assert any("'bad'" in str(w.message) for w in rec)
    assert found[".inp"].name == "calculix"  # the first-party reader keeps its extension


def test_unknown_extension_names_the_file_and_the_supported_ones(tmp_path):
    f = tmp_path / "mesh.stp"
    f.write_text("x")
    with pytest.raises(ValueError, match=r"mesh\.stp.*unknown mesh format '\.stp'.*\.inp.*\.vtu"):
        rd.read_target_mesh(f)


INCLUDE_MAIN = """*NODE
1, 0., 0., 0.
2, 1., 0., 0.
3, 1., 1., 0.
4, 0., 1., 0.
5, 2., 0., 0.
6, 2., 1., 0.
*ELEMENT, TYPE=S4, ELSET=A
1, 1, 2, 3, 4
*INCLUDE, INPUT=b.inp
*SHELL SECTION, ELSET=A, MATERIAL=M
0.01
*SHELL SECTION, ELSET=B, MATERIAL=M
0.02
*MATERIAL, NAME=M
*DENSITY
7850.
"""
INCLUDE_B = """*ELEMENT, TYPE=S4, ELSET=B
2, 2, 5, 6, 3
"""


def test_own_inp_parser_reads_what_meshio_cannot(tmp_path):
    """The reason the .inp reader is our own (module docstring): with an element block
    in an *INCLUDE'd file meshio 5.3.5 calls sys.exit, and it never returns shell
    thickness or density.  Ours returns both, per element, from the cards."""
    meshio = pytest.importorskip("meshio")
    (tmp_path / "a.inp").write_text(INCLUDE_MAIN)
    (tmp_path / "b.inp").write_text(INCLUDE_B)
    with pytest.raises(BaseException) as exc:  # SystemExit in meshio 5.3.5, or a ReadError
        meshio.read(tmp_path / "a.inp")
    assert exc.type in (SystemExit,) or "Error" in exc.type.__name__
    tm = rd.read_target_mesh(tmp_path / "a.inp")
    assert tm.points.shape == (6, 3)
    assert np.allclose(np.sort(tm.thickness), [0.01, 0.02])
    assert tm.density == 7850.0
