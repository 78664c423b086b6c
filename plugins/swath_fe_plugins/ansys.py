"""ANSYS MAPDL exporter: the model as a blocked CDB archive, one load-step file per case.

Files, for ``basename = B``:

* ``B.cdb`` -- the model in the blocked archive format ``CDWRITE`` writes: ``ET,1,181``
  (SHELL181, full integration), ``MP`` (steel by default), a ``SECTYPE``/``SECDATA``
  shell section per thickness with ``SECOFFSET,BOT``, ``NBLOCK`` (nodes), ``EBLOCK``
  (elements; a triangle is a SHELL181 with nodes I, J, K, K), ``CMBLOCK`` element
  components (every cell set, ``LOADED`` = the faces loaded in some case) and node
  components ``SUPPORTS`` (``SUPP_C<k>`` per connected component when there are
  several), and the 3-2-1 supports of each component as ``D`` commands
  (:func:`swath_fe_plugins.fe_decks.plan_supports`);
* ``B.s01``, ``B.s02``, ... -- one load-step file per case, in the order of the cases,
  as ``LSWRITE`` writes them: ``SFEDELE``/``FDELE`` (so no case inherits the previous
  one's loads), then ``SFE,<elem>,2,PRES,0,<p>,<p>,<p>,<p>`` per loaded element and
  ``F,<node>,FX|FY|FZ,<value>`` per nonzero nodal force component;
* ``B_solve.mac`` -- the driver: reads the archive, then for each case reads its
  load-step file, solves a static step and prints the support reactions (``PRRSOL``
  with ``FSUM``-style totals, ``/OUTPUT`` to ``B_reactions.out``).

Run it in MAPDL with ``/INPUT,'B_solve','mac'`` in the output directory, or
``ansys -b -i B_solve.mac -o B_solve.out``; the load steps alone also run with
``/FILNAME,B`` and ``LSSOLVE,1,<n>``.

Sign.  SHELL181's pressure face 2 is the TOP face (the +normal side, the normal given
by the right-hand rule on I-J-K) and a positive pressure on it acts in the -normal
direction.  The element normals point out of the hull (into the water) and
``face_pressure`` is positive INTO the hull, so the files carry ``SFE ... face 2 =
+face_pressure``.  ``SECOFFSET,BOT`` puts the nodes on the bottom (dry) face of the
plating, the plating outside the meshed surface, as the calculix exporter's default.

No MAPDL is available here: ``tests/test_abaqus_ansys_aster.py`` reads ``B.cdb`` back
with ``mapdl-archive`` (the PyAnsys archive reader), parses the load-step files and
integrates their loads against the manifest.

May import numpy, :mod:`swath_fe.exporters`, :mod:`swath_fe.files`,
:mod:`swath_fe.loadcases.container` and :mod:`.fe_decks`.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from swath_fe.exporters import Exporter
from swath_fe.files import atomic_path
from swath_fe.loadcases.container import LoadCaseSet

from .fe_decks import LOADED, SUPPORTS, document_deck_options, loaded_faces, plan_supports, thickness_groups
from .fe_decks import material as material_props

LOG = logging.getLogger(__name__)

#: MAPDL component names: at most 32 characters, a letter first.
COMPONENT_LEN = 32
#: Largest number of cases (load-step files ``.s01`` .. ``.s999``).
MAX_CASES = 999
_DOF = ("UX", "UY", "UZ")
_FORCE = ("FX", "FY", "FZ")


def _real(x: float) -> str:
    # Fortran E21.13E3 of the NBLOCK format line: 14 significant digits, 3-digit exponent.
    m, e = f"{x:.13E}".split("E")
    return f"{m}E{int(e):+04d}".rjust(21)


def _value(x: float) -> str:
    # free-format command field: 13 significant digits (the loads are checked to 1e-9)
    return f"{x:.12e}"


def load_step_filename(basename: str, index: int) -> str:
    """File name of load step ``index`` (1-based): ``<basename>.s01``, like ``LSWRITE``."""
    return f"{basename}.s{index:02d}"


def component_name(name: str) -> str:
    """A cell-set name as a MAPDL component name (upper case, ``[A-Z0-9_]``, a letter first)."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name).upper()
    if not s[:1].isalpha():
        s = "C_" + s
    return s[:COMPONENT_LEN]


def _cmblock(name: str, kind: str, ids: np.ndarray) -> list[str]:
    # CMBLOCK lists ids (a negative id closes a range from the previous one; not used)
    ids = np.asarray(ids, dtype=np.int64)
    lines = [f"CMBLOCK,{name},{kind},{ids.size:8d}", "(8i10)"]
    lines += ["".join(f"{int(i):10d}" for i in ids[k:k + 8]) for k in range(0, ids.size, 8)]
    return lines


@document_deck_options
class AnsysExporter(Exporter):
    """MAPDL blocked archive (``.cdb``) with SHELL181, and one ``SFE``/``F`` load-step file per case.

    Options
    -------
    {deck_options}
    """

    name = "ansys"
    #: ``.sNN`` stands for the numbered load-step files .s01, .s02, ...
    extensions = (".cdb", ".mac", ".sNN")
    description = "ANSYS MAPDL blocked archive (.cdb, SHELL181) + one SFE/F load-step file per case (.sNN)"

    def export(self, case_set: LoadCaseSet, out_dir: Path, *, basename: str, thickness: float | None = None,
               material: Mapping[str, Any] | None = None, supports: Sequence[int] | None = None,
               multi_component: str = "support") -> list[Path]:
        if len(case_set) > MAX_CASES:
            raise ValueError(f"ansys: {len(case_set)} cases, more than the {MAX_CASES} load-step files .s01..")
        out_dir = Path(out_dir)
        sup = plan_supports(case_set, nodes=supports, multi_component=multi_component, exporter="ansys")
        faces = loaded_faces(case_set)
        written = []
        for k, case in enumerate(case_set.cases, start=1):
            path = out_dir / load_step_filename(basename, k)
            with atomic_path(path) as tmp:
                tmp.write_text(_load_step(case_set, case, k), encoding="ascii")
            written.append(path)
        cdb = out_dir / f"{basename}.cdb"
        with atomic_path(cdb) as tmp:
            tmp.write_text(_archive(case_set, basename=basename, supports=sup, mat=material_props(case_set, material),
                                    thickness=thickness, wetted=faces), encoding="ascii")
        mac = out_dir / f"{basename}_solve.mac"
        with atomic_path(mac) as tmp:
            tmp.write_text(_driver(case_set, basename, n_comp=len(sup.components)), encoding="ascii")
        LOG.info("ansys: wrote %s, %s and %d load-step files", cdb, mac, len(written))
        # the manifest lists them in the order a user runs them
        return [cdb, mac, *written]



def _archive(cs: LoadCaseSet, *, basename: str, supports: Any, mat: Mapping[str, float],
             thickness: float | None, wetted: np.ndarray) -> str:
    mesh = cs.mesh
    nid = np.asarray(mesh.node_ids)
    eid = np.asarray(mesh.element_ids)
    L = [f"/COM, swath-fe load cases {basename}: model (SHELL181), {len(cs)} load-step file(s) {basename}.sNN",
         f"/COM, time convention {cs.metadata.get('convention', '')}"[:640],
         f"/COM, phase reference: {cs.metadata.get('phase_reference', '')}"[:640],
         "/COM, units m, N, Pa, kg; SFE face 2 (top, +normal side) PRES = +face_pressure (positive into the hull)",
         "/PREP7", "ET,1,181", "KEYOPT,1,3,2",
         f"MP,EX,1,{_value(mat['E'])}", f"MP,PRXY,1,{_value(mat['nu'])}", f"MP,DENS,1,{_value(mat['rho'])}"]
    secnum = np.zeros(mesh.n_faces, dtype=np.int64)
    for k, (t, idx) in enumerate(thickness_groups(mesh, thickness=thickness), start=1):
        secnum[idx] = k
        L += [f"SECTYPE,{k},SHELL", f"SECDATA,{_value(t)},1,0,3", "SECOFFSET,BOT"]
    # nodes: NBLOCK with 3 integer fields (number, solid-model refs) and x, y, z
    order = np.argsort(nid, kind="stable")
    L += [f"NBLOCK,6,SOLID,{int(nid.max()):9d},{mesh.n_nodes:9d}", "(3i9,6e21.13e3)"]
    pts = np.asarray(mesh.points, dtype=float)
    L += [f"{n:9d}{0:9d}{0:9d}" + "".join(_real(v) for v in row)
          for n, row in zip(nid[order].tolist(), pts[order].tolist())]
    L.append("N,R5.3,LOC,       -1,")
    # elements: EBLOCK SOLID records: mat, type, real, section, esys, birth/death,
    # solid-model ref, shape, node count, (unused), element number, nodes
    L += [f"EBLOCK,19,SOLID,{int(eid.max()):9d},{mesh.n_faces:9d}", "(19i9)"]
    for cell_type, conn, sl in mesh.iter_blocks():
        nodes = nid[conn]
        if cell_type == "tri":
            nodes = np.column_stack([nodes, nodes[:, 2]])  # I, J, K, K: the degenerate SHELL181
        for e, s, row in zip(eid[sl].tolist(), secnum[sl].tolist(), nodes.tolist()):
            L.append("".join(f"{v:9d}" for v in (1, 1, 1, s, 0, 0, 0, 0, 4, 0, e, *row)))
    L.append(f"{-1:9d}")
    used = {LOADED, SUPPORTS}
    for name, idx in mesh.cell_sets.items():
        cname = component_name(name)
        if cname in used:
            raise ValueError(f"ansys: cell set {name!r} maps to the component name {cname!r}, which is taken")
        used.add(cname)
        if len(idx):
            L += _cmblock(cname, "ELEM", np.sort(eid[np.asarray(idx)]))
    L += _cmblock(LOADED, "ELEM", np.sort(eid[wetted]))
    L += _cmblock(SUPPORTS, "NODE", np.sort(nid[supports.nodes]))
    if len(supports.components) > 1:
        for k, s in enumerate(supports.supports, start=1):
            L += _cmblock(f"SUPP_C{k}", "NODE", np.sort(nid[list(s.nodes)]))
    L.append(f"/COM, {len(supports.components)} connected component(s), each on statically determinate 3-2-1 "
             f"supports; support nodes carry load: {supports.loaded}")
    for s in supports.supports:
        for node, dofs in zip(s.nodes, s.dofs):
            L += [f"D,{int(nid[node])},{_DOF[d - 1]},0" for d in dofs]
    L.append("FINISH")
    return "\n".join(L) + "\n"


def _load_step(cs: LoadCaseSet, case: Any, index: int) -> str:
    mesh = cs.mesh
    nid = np.asarray(mesh.node_ids)
    eid = np.asarray(mesh.element_ids)
    p = np.asarray(case.face_pressure, dtype=float)
    L = [f"/COM, load step {index}: case {case.name}", "/COM, SFE face 2 PRES = +face_pressure (Pa); F in N",
         "SFEDELE,ALL,ALL,ALL", "FDELE,ALL,ALL"]
    nz = np.flatnonzero(p != 0.0)
    L += [f"SFE,{e},2,PRES,0,{v},{v},{v},{v}" for e, v in zip(eid[nz].tolist(), map(_value, p[nz].tolist()))]
    F = np.asarray(case.nodal_force, dtype=float)
    rows, cols = np.nonzero(F)
    L += [f"F,{n},{_FORCE[c]},{_value(v)}" for n, c, v in zip(nid[rows].tolist(), cols.tolist(), F[rows, cols].tolist())]
    return "\n".join(L) + "\n"


def _driver(cs: LoadCaseSet, basename: str, *, n_comp: int) -> str:
    L = [f"/COM, swath-fe: solve the {len(cs)} load case(s) of {basename} one static step each",
         "/CLEAR,NOSTART", f"/INPUT,'{basename}','cdb'", "/SOLU", "ANTYPE,STATIC", "OUTRES,ALL,ALL"]
    for k, case in enumerate(cs.cases, start=1):
        L += [f"/COM, load step {k}: case {case.name}", f"/INPUT,'{basename}','s{k:02d}'", "SOLVE"]
    L += ["FINISH", "/POST1", f"/OUTPUT,'{basename}_reactions','out'"]
    for k, case in enumerate(cs.cases, start=1):
        L += [f"SET,{k}", f"/COM, reactions of case {case.name} (load step {k}) at the supports",
              f"CMSEL,S,{SUPPORTS},NODE", "PRRSOL,F", "ALLSEL,ALL"]
    L += ["/OUTPUT", "FINISH"]
    return "\n".join(L) + "\n"
