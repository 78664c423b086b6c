"""Code_Aster exporter: the mesh in MED with groups, and a ``.comm`` command file, one static solve per case.

Files, for ``basename = B``:

* ``B.med`` -- the shell mesh (TRIA3, QUAD4), written through meshio, with

  - cell groups: every cell set of the mesh (upper case, at most 24 characters),
    ``LOADED`` (the faces loaded in some case) and ``P<element id>`` per loaded face
    (``PRES_REP`` gives one pressure per group, and the wave pressure differs from face
    to face);
  - node groups: ``SUPPORTS`` (the 3-2-1 support nodes of every connected component,
    :func:`swath_fe_plugins.fe_decks.plan_supports`), ``S<node id>`` per support node
    and ``N<node id>`` per node with a nodal force in some case;
  - per case ``k`` (1-based, in case order) a cell field ``PRES_<k>`` (Pa, the case's
    face pressure, positive into the hull) and a node field ``FORC_<k>`` (N, 3
    components), for checking the loads in a MED viewer (ParaVis) -- the command file
    does not read them.
* ``B.comm`` -- ``LIRE_MAILLAGE`` (unit 20), ``AFFE_MODELE`` (``DKT`` plates),
  ``DEFI_MATERIAU`` (steel by default), ``AFFE_CARA_ELEM`` (``COQUE``, ``EPAIS`` per
  thickness group), the supports as ``DDL_IMPO``, then per case an ``AFFE_CHAR_MECA``
  with ``PRES_REP`` per loaded face group and ``FORCE_NODALE`` per loaded node, a
  ``MECA_STATIQUE``, ``REAC_NODA`` and the summed support reactions in a table
  (``POST_RELEVE_T``, printed to unit 8, the ``.resu``).
* ``B.export`` -- the ``run_aster`` job description (``B.comm``, ``B.med`` on unit 20,
  results to ``B.mess``, ``B.resu`` and ``B_result.med``).

Run it with ``run_aster B.export`` (Code_Aster 15 and later; ``as_run B.export`` for
older installations) in the output directory.

Size.  MED stores a group as a family of the cells in exactly the same groups, so each
per-face group is an HDF5 group of its own, about 3 kB: measured, the bundled whole-ship
model (4,504 loaded faces, 13 cases) gives a 20 MB ``.med`` in 15 s, the SWATH 1 hull
mesh as its own target (48,208 loaded faces) 160 MB in about 4 minutes on a busy 2-core
machine.  Node groups for FORCE_NODALE cost the same.  Above 10,000 such groups the
exporter warns.  (Reading the pressure from a
MED field instead, ``LIRE_CHAMP`` into an ``EVOL_CHAR``, would avoid the groups, but no
Code_Aster here could confirm that route.)

Sign.  For plates and shells ``PRES_REP`` acts against the element normal (given by the
node order), so a positive ``PRES`` pushes from the normal's side.  The element normals
point out of the hull and ``face_pressure`` is positive INTO the hull, so the file
carries ``PRES = +face_pressure``.  (From the Code_Aster documentation of
AFFE_CHAR_MECA, U4.44.01; no Code_Aster is available here to run it.)

``tests/test_abaqus_ansys_aster.py`` reads ``B.med`` back with ``medcoupling`` (SALOME's
MED library, independent of meshio), checks the groups and the pressure fields, and
integrates the ``.comm`` file's ``PRES_REP`` and ``FORCE_NODALE`` values against the
manifest.

May import h5py, meshio, numpy, :mod:`swath_fe.exporters`, :mod:`swath_fe.files`,
:mod:`swath_fe.loadcases.container` and :mod:`.fe_decks`.
"""

from __future__ import annotations

import logging
import re
from pathlib import Path
from typing import Any, Mapping, Sequence

import h5py
import meshio
import numpy as np

from swath_fe.exporters import Exporter
from swath_fe.files import atomic_path
from swath_fe.loadcases.container import MESHIO_TYPES, LoadCaseSet

from .fe_decks import LOADED, SUPPORTS, document_deck_options, loaded_faces, plan_supports, thickness_groups
from .fe_decks import material as material_props, warn_once

LOG = logging.getLogger(__name__)

#: Code_Aster group names have at most 24 characters.
GROUP_LEN = 24
MESH_UNIT = 20
#: Above this many per-face and per-node groups the MED file gets large: warn.
MANY_FACE_GROUPS = 10_000
_DOF = ("DX", "DY", "DZ")


def group_name(name: str) -> str:
    """A cell-set name as a Code_Aster group name (upper case, ``[A-Z0-9_]``, a letter first, <= 24)."""
    s = re.sub(r"[^A-Za-z0-9_]", "_", name).upper()
    if not s[:1].isalpha():
        s = "G_" + s
    return s[:GROUP_LEN]


def face_group(element_id: int) -> str:
    """Cell group of one loaded face: ``P<element id>``."""
    return f"P{int(element_id)}"


def node_group(node_id: int, prefix: str = "N") -> str:
    """Node group of one node: ``N<node id>`` (loaded) or ``S<node id>`` (support)."""
    return f"{prefix}{int(node_id)}"


def _r(x: float) -> str:
    return repr(float(x))


@document_deck_options
class CodeAsterExporter(Exporter):
    """MED mesh with face and node groups, a ``.comm`` with PRES_REP/FORCE_NODALE and MECA_STATIQUE per case.

    Options
    -------
    {deck_options}
    """

    name = "code_aster"
    extensions = (".med", ".comm", ".export")
    description = "Code_Aster: MED mesh with groups + .comm (PRES_REP per face group, FORCE_NODALE, MECA_STATIQUE per case)"

    def export(self, case_set: LoadCaseSet, out_dir: Path, *, basename: str, thickness: float | None = None,
               material: Mapping[str, Any] | None = None, supports: Sequence[int] | None = None,
               multi_component: str = "support") -> list[Path]:
        out_dir = Path(out_dir)
        sup = plan_supports(case_set, nodes=supports, multi_component=multi_component, exporter="code_aster")
        mesh = case_set.mesh
        faces = loaded_faces(case_set)
        forced = np.zeros(mesh.n_nodes, dtype=bool)
        for case in case_set.cases:
            forced |= np.any(np.asarray(case.nodal_force) != 0.0, axis=1)
        tgroups = thickness_groups(mesh, thickness=thickness)
        groups = _cell_groups(case_set, faces, tgroups)
        n_groups = faces.size + int(forced.sum())
        if n_groups > MANY_FACE_GROUPS:
            warn_once(case_set, f"code_aster: {faces.size} loaded faces and {int(forced.sum())} loaded nodes, one MED "
                                "group each: the .med grows by about 3 kB per group and takes minutes to write "
                                "(measured: 48,208 faces, 160 MB, 4 min); a coarser target mesh keeps it small",
                      logger=LOG)
        med = out_dir / f"{basename}.med"
        with atomic_path(med) as tmp:
            _write_med(tmp, case_set, groups, supports=sup, forced=np.flatnonzero(forced))
        comm = out_dir / f"{basename}.comm"
        with atomic_path(comm) as tmp:
            tmp.write_text(_comm(case_set, basename=basename, supports=sup, mat=material_props(case_set, material),
                                 tgroups=tgroups, faces=faces), encoding="ascii")
        export = out_dir / f"{basename}.export"
        with atomic_path(export) as tmp:
            tmp.write_text(_export_file(basename), encoding="ascii")
        LOG.info("code_aster: wrote %s, %s (%d cases, %d face groups)", med, comm, len(case_set), faces.size)
        return [med, comm, export]



def _cell_groups(cs: LoadCaseSet, faces: np.ndarray, tgroups: Sequence[tuple[float, np.ndarray]]) -> dict[str, np.ndarray]:
    """``{group name: (k,) global face indices}``: LOADED, the cell sets and, with more
    than one shell thickness, ``T<k>`` per thickness group."""
    mesh = cs.mesh
    out: dict[str, np.ndarray] = {LOADED: np.asarray(faces)}
    if len(tgroups) > 1:
        out.update({f"T{k}": np.asarray(idx) for k, (_, idx) in enumerate(tgroups, start=1)})
    for name, idx in mesh.cell_sets.items():
        g = group_name(name)
        if g in out or re.fullmatch(r"P\d+|T\d+", g):
            raise ValueError(f"code_aster: cell set {name!r} maps to the group name {g!r}, which is taken")
        if len(idx):
            out[g] = np.sort(np.asarray(idx))
    return out


def _write_med(path: Path, cs: LoadCaseSet, groups: Mapping[str, np.ndarray], *, supports: Any,
               forced: np.ndarray) -> None:
    mesh = cs.mesh
    eid = np.asarray(mesh.element_ids)
    nid = np.asarray(mesh.node_ids)
    # MED holds one block per cell type: faces in type order (tri, then quad)
    order = np.concatenate([np.arange(sl.start, sl.stop) for t in ("tri", "quad")
                            for ct, _, sl in mesh.iter_blocks() if ct == t])
    membership: list[list[str]] = [[] for _ in range(mesh.n_faces)]
    for g, idx in groups.items():
        for f in np.asarray(idx).tolist():
            membership[f].append(g)
    for f in groups[LOADED].tolist():
        membership[f].append(face_group(eid[f]))
    # families: one per distinct combination of groups; MED numbers cell families < 0
    fam_of: dict[tuple[str, ...], int] = {}
    cell_tag = np.zeros(mesh.n_faces, dtype=np.int64)
    for f, gs in enumerate(membership):
        if gs:
            cell_tag[f] = fam_of.setdefault(tuple(sorted(gs)), -(len(fam_of) + 1))
    node_members: list[list[str]] = [[] for _ in range(mesh.n_nodes)]
    for n in supports.nodes:
        node_members[n] += [SUPPORTS, node_group(nid[n], "S")]
    for n in forced.tolist():
        node_members[n].append(node_group(nid[n]))
    nfam: dict[tuple[str, ...], int] = {}
    node_tag = np.zeros(mesh.n_nodes, dtype=np.int64)
    for n, gs in enumerate(node_members):
        if gs:
            node_tag[n] = nfam.setdefault(tuple(sorted(set(gs))), len(nfam) + 1)
    blocks, tags = [], []
    for t in ("tri", "quad"):
        sel = np.concatenate([np.arange(sl.start, sl.stop) for ct, _, sl in mesh.iter_blocks() if ct == t] or
                             [np.zeros(0, dtype=np.int64)])
        if sel.size:
            conn = np.concatenate([c for ct, c, _ in mesh.iter_blocks() if ct == t])
            blocks.append((MESHIO_TYPES[t], conn))
            tags.append(cell_tag[sel])
    assert sum(len(b[1]) for b in blocks) == order.size
    cell_data: dict[str, list[np.ndarray]] = {"cell_tags": tags}
    point_data: dict[str, np.ndarray] = {"point_tags": node_tag}
    for k, case in enumerate(cs.cases, start=1):
        p = np.asarray(case.face_pressure, dtype=float)
        split = np.split(p[order], np.cumsum([len(b[1]) for b in blocks])[:-1])
        cell_data[f"PRES_{k}"] = split
        point_data[f"FORC_{k}"] = np.asarray(case.nodal_force, dtype=float)
    m = meshio.Mesh(points=np.asarray(mesh.points, dtype=float), cells=blocks, cell_data=cell_data,
                    point_data=point_data)
    m.cell_tags = {v: list(k) for k, v in fam_of.items()}
    m.point_tags = {v: list(k) for k, v in nfam.items()}
    meshio.write(path, m, file_format="med")
    _fix_med(path, cs)


def _fix_med(path: Path, cs: LoadCaseSet) -> None:
    """Rename meshio's families and name the field components.

    meshio names a family ``FAM_<num>_<all its group names>``, which passes MED's
    64-character name limit for a face in several groups; the name carries no
    meaning (the groups are stored under it), so it becomes ``FAM_<num>``.  Field
    components get names (``PRES``; ``FX FY FZ``) and units, which meshio leaves blank.
    """
    with h5py.File(path, "r+") as f:
        fas = f["FAS/mesh"]
        for kind in ("ELEME", "NOEUD"):
            if kind not in fas:
                continue
            g = fas[kind]
            for name in list(g):
                num = int(g[name].attrs["NUM"])
                g.move(name, f"FAM_{num}")
        for k in range(1, len(cs) + 1):
            for field, comps, unit in ((f"PRES_{k}", ("PRES",), "Pa"), (f"FORC_{k}", ("FX", "FY", "FZ"), "N")):
                if field in f["CHA"]:
                    fd = f["CHA"][field]
                    fd.attrs["NOM"] = np.bytes_("".join(f"{c:<16}" for c in comps))
                    fd.attrs["UNI"] = np.bytes_("".join(f"{unit:<16}" for _ in comps))


def _comm(cs: LoadCaseSet, *, basename: str, supports: Any, mat: Mapping[str, float],
          tgroups: Sequence[tuple[float, np.ndarray]], faces: np.ndarray) -> str:
    mesh = cs.mesh
    eid = np.asarray(mesh.element_ids)
    nid = np.asarray(mesh.node_ids)
    L = [f"# swath-fe load cases {basename}: {len(cs)} static case(s); units m, N, Pa, kg",
         f"# time convention {cs.metadata.get('convention', '')}",
         f"# phase reference: {cs.metadata.get('phase_reference', '')}",
         "# PRES_REP PRES = +face_pressure: positive into the hull, against the element normal (out of the hull)",
         "# run: run_aster " + f"{basename}.export",
         "DEBUT(LANG='EN')",
         f"mesh = LIRE_MAILLAGE(FORMAT='MED', UNITE={MESH_UNIT})"]
    if len(tgroups) == 1:
        cara = [f"    _F(TOUT='OUI', EPAIS={_r(tgroups[0][0])}),"]
    else:
        cara = []
        for k, (t, idx) in enumerate(tgroups, start=1):
            cara.append(f"    _F(GROUP_MA='T{k}', EPAIS={_r(t)}),")
    L += ["model = AFFE_MODELE(MAILLAGE=mesh, AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DKT'))",
          f"steel = DEFI_MATERIAU(ELAS=_F(E={_r(mat['E'])}, NU={_r(mat['nu'])}, RHO={_r(mat['rho'])}))",
          "mater = AFFE_MATERIAU(MAILLAGE=mesh, AFFE=_F(TOUT='OUI', MATER=steel))",
          "shell = AFFE_CARA_ELEM(MODELE=model, COQUE=(", *cara, "))",
          f"# {len(supports.components)} connected component(s), each on statically determinate 3-2-1 supports",
          "fixed = AFFE_CHAR_MECA(MODELE=model, DDL_IMPO=("]
    for s in supports.supports:
        for node, dofs in zip(s.nodes, s.dofs):
            L.append(f"    _F(GROUP_NO='{node_group(nid[node], 'S')}', " + ", ".join(f"{_DOF[d - 1]}=0.0" for d in dofs) + "),")
    L.append("))")
    for k, case in enumerate(cs.cases, start=1):
        p = np.asarray(case.face_pressure, dtype=float)
        F = np.asarray(case.nodal_force, dtype=float)
        nz = faces[p[faces] != 0.0]
        loaded = np.flatnonzero(np.any(F != 0.0, axis=1))
        L.append(f"# case {k}: {case.name}")
        args = []
        if nz.size:
            args.append("    PRES_REP=(\n" + "\n".join(f"        _F(GROUP_MA='{face_group(e)}', PRES={_r(v)}),"
                                                   for e, v in zip(eid[nz].tolist(), p[nz].tolist())) + "\n    ),")
        if loaded.size:
            args.append("    FORCE_NODALE=(\n" + "\n".join(
                f"        _F(GROUP_NO='{node_group(nid[n])}', FX={_r(F[n, 0])}, FY={_r(F[n, 1])}, FZ={_r(F[n, 2])}),"
                for n in loaded.tolist()) + "\n    ),")
        if not args:  # an empty case still needs a load to name in EXCIT
            args.append(f"    PRES_REP=_F(GROUP_MA='{face_group(eid[faces[0]])}', PRES=0.0),")
        L += [f"load_{k} = AFFE_CHAR_MECA(MODELE=model,", *args, ")",
              f"res_{k} = MECA_STATIQUE(MODELE=model, CHAM_MATER=mater, CARA_ELEM=shell,",
              f"                      EXCIT=(_F(CHARGE=fixed), _F(CHARGE=load_{k})))",
              f"res_{k} = CALC_CHAMP(reuse=res_{k}, RESULTAT=res_{k}, FORCE='REAC_NODA')",
              f"reac_{k} = POST_RELEVE_T(ACTION=_F(INTITULE='{case.name[:16]}', OPERATION='EXTRACTION', "
              f"GROUP_NO='{SUPPORTS}', RESULTAT=res_{k}, NOM_CHAM='REAC_NODA', RESULTANTE=('DX', 'DY', 'DZ')))",
              f"IMPR_TABLE(TABLE=reac_{k}, UNITE=8)",
              f"IMPR_RESU(FORMAT='MED', UNITE=80, RESU=_F(RESULTAT=res_{k}, NOM_RESU_MED='R{k}'))"]
    L.append("FIN()")
    return "\n".join(L) + "\n"


def _export_file(basename: str) -> str:
    return "\n".join([
        "P actions make_etude",
        "P mode interactif",
        "P version stable",
        f"F comm {basename}.comm D 1",
        f"F mmed {basename}.med D {MESH_UNIT}",
        f"F mess {basename}.mess R 6",
        f"F resu {basename}.resu R 8",
        f"F rmed {basename}_result.med R 80",
    ]) + "\n"
