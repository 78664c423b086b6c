"""Nastran exporter: SOL 101 deck, one SUBCASE per load case.

One file ``<basename>.bdf``: executive and case control (``SOL 101``, ``SPC = 1``,
one ``SUBCASE`` per case with ``LOAD = <sid>``), then the bulk data: ``GRID``,
``CTRIA3``/``CQUAD4``, ``PSHELL`` per thickness, ``MAT1`` (steel by default),
``SPC1`` 3-2-1 supports, and per case ``PLOAD4`` per loaded element plus ``FORCE``
per loaded node, all with the case's load set id.

Real numbers are written in large-field format (``GRID*``, 16-character fields,
10 significant digits) so coordinates and loads keep their precision; cards with
integers only use small-field format.

Sign of the pressure: a ``PLOAD4`` on a CTRIA3/CQUAD4 with the direction fields
blank acts along the element normal given by the right-hand rule on G1-G2-G3
(positive pressure along +normal).  The element node order here is the container's,
whose normals point out of the hull, while ``face_pressure`` is positive INTO the
hull, so ``PLOAD4`` carries ``P = -face_pressure``.  ``tests/test_exporters.py``
reads the deck back with an independent parser and checks that the sum of PLOAD4
(along +normal) and FORCE equals the container's ``-sum(p n A) + sum(F)``; MYSTRAN
(``tests/test_mystran.py``) solves the deck and confirms the +normal convention on
CTRIA3 and CQUAD4 in large-field format.

``pressure='force'`` writes each case's pressure as nodal FORCE cards instead of
PLOAD4 (each face's force shared among its nodes with the container's resultant and
moment, see :func:`pressure_nodal_forces`), added to the case's own nodal forces.  MYSTRAN 18.0 needs this for decks with more
than one subcase: it applies the PLOAD4 pressures of the LAST subcase to every
subcase (docs/guide/mystran.md).  A config sets it with ``[output.nastran] pressure =
"force"`` (declared in :attr:`NastranExporter.config_options`); the bundled example does.

May import numpy, :mod:`swath_fe.exporters`, :mod:`swath_fe.files`,
:mod:`swath_fe.loadcases.container` and :mod:`.fe_decks`.
"""

from __future__ import annotations

import logging
import textwrap
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from swath_fe.files import atomic_path
from swath_fe.exporters import Exporter, ExporterOption
from swath_fe.loadcases.container import LoadCaseSet

from .fe_decks import document_deck_options, material, plan_supports, thickness_groups

LOG = logging.getLogger(__name__)

SPC_SID = 1
#: Load set ids are LOAD_SID_BASE + case index (1-based), away from the SPC set id.
LOAD_SID_BASE = 100
MID = 1
#: Values of the exporter's ``pressure`` option.
PRESSURE_CARDS = ("pload4", "force")


def _real16(x: float) -> str:
    # 16 characters exactly, always with a decimal point and an exponent.
    return f"{x:16.9E}"


def _field16(v: Any) -> str:
    if v is None:
        return " " * 16
    if isinstance(v, (float, np.floating)):
        return _real16(float(v))
    return f"{v!s:<16}"[:16]


def _field8(v: Any) -> str:
    if v is None:
        return " " * 8
    s = str(v)
    if len(s) > 8:
        raise ValueError(f"value {v!r} does not fit an 8-character Nastran field")
    return f"{s:<8}"


def _card(fields: Sequence[Any], *, first: str, cont: str, per_line: int, field) -> list[str]:
    """Lines of one fixed-format card: ``first`` then ``per_line`` fields (``field(v)``)
    on the first line, ``cont`` and the next ones on each continuation line."""
    fields = list(fields)
    return [((first if k == 0 else cont) + "".join(field(v) for v in fields[k:k + per_line])).rstrip()
            for k in range(0, max(len(fields), 1), per_line)]


def large_card(name: str, fields: Sequence[Any]) -> list[str]:
    """Lines of a large-field card ``NAME*`` (4 fields of 16 characters a line)."""
    return _card(fields, first=f"{name + '*':<8}", cont=f"{'*':<8}", per_line=4, field=_field16)


def _column16(col) -> list[str]:
    """The 16-character fields of one column of many large-field cards, as
    :func:`_field16` writes them: ``None`` (blank), a (n,) int array, or a (n,)
    float array (``tolist`` gives Python ints and floats, whose formatting is
    the same as the numpy scalars')."""
    if col is None:
        return None
    a = np.asarray(col)
    if a.dtype.kind == "f":
        return [f"{x:16.9E}" for x in a.tolist()]
    if a.dtype.kind in "iu":
        return [f"{x!s:<16}"[:16] for x in a.tolist()]
    raise TypeError(f"large-field column of dtype {a.dtype} (expected int or float)")


def large_cards(name: str, columns: Sequence[Any]) -> list[str]:
    """Lines of n large-field cards ``NAME*``, their fields given column-wise.

    The same text as ``large_card(name, row)`` for every row, built a column
    at a time (the deck's GRID, PLOAD4 and FORCE cards number about 10^5).

    Parameters
    ----------
    name : str
    columns : sequence of (None, or (n,) int array, or (n,) float array)
        Field k of every card; None is a blank field.

    Returns
    -------
    list of str: the cards' lines, card after card.
    """
    cols = [_column16(c) for c in columns]
    n = next((len(c) for c in cols if c is not None), 0)
    if n == 0:
        return []
    if any(c is not None and len(c) != n for c in cols):
        raise ValueError(f"large_cards {name}: columns of different lengths")
    blank = [" " * 16] * n
    cols = [blank if c is None else c for c in cols]
    groups = []
    for k in range(0, max(len(cols), 1), 4):
        head = f"{name + '*':<8}" if k == 0 else f"{'*':<8}"
        groups.append([(head + "".join(t)).rstrip() for t in zip(*cols[k:k + 4])])
    if len(groups) == 1:
        return groups[0]
    return [line for card in zip(*groups) for line in card]


def small_card(name: str, fields: Sequence[Any]) -> list[str]:
    """Lines of a small-field card (8 fields of 8 characters a line)."""
    return _card(fields, first=f"{name:<8}", cont=f"{'+':<8}", per_line=8, field=_field8)


@document_deck_options
class NastranExporter(Exporter):
    """Nastran SOL 101 bulk data with PLOAD4 face pressures and FORCE nodal loads.

    Options
    -------
    {deck_options}
    pressure : {'pload4', 'force'}
        How the face pressure is written: PLOAD4 per loaded element (default), or
        nodal FORCE cards carrying the same resultant force and moment (for MYSTRAN
        18, which misapplies PLOAD4 in decks of several subcases).

    Pressure: PLOAD4 acts on the element's reference (grid) surface, so the
    resultant is the meshed surface's exactly; no offset is needed for the loads
    (ccx needs ``*SHELL SECTION, OFFSET``, see the calculix exporter).
    """

    name = "nastran"
    extensions = (".bdf",)
    description = "Nastran SOL 101 deck: GRID, CTRIA3/CQUAD4, PSHELL, MAT1, PLOAD4 + FORCE, one SUBCASE per case"
    config_options = (
        ExporterOption("pressure", "face pressure as PLOAD4 per element, or as nodal FORCE cards of the same "
                       "resultant and moment (for MYSTRAN 18)", choices=PRESSURE_CARDS, default="pload4"),
    )

    def export(self, case_set: LoadCaseSet, out_dir: Path, *, basename: str, thickness: float | None = None,
               material: Mapping[str, Any] | None = None, supports: Sequence[int] | None = None,
               multi_component: str = "support", pressure: str = "pload4") -> list[Path]:
        if pressure not in PRESSURE_CARDS:
            raise ValueError(f"nastran: option pressure must be one of {', '.join(PRESSURE_CARDS)}, got {pressure!r}")
        path = Path(out_dir) / f"{basename}.bdf"
        parts = deck_parts(case_set, basename=basename, thickness=thickness, mat_overrides=material,
                            supports=supports, multi_component=multi_component, pressure=pressure)
        with atomic_path(path) as tmp:
            # written as it is made, case by case: memory does not grow with the number of cases
            with open(tmp, "w", encoding="ascii") as fh:
                for text in parts:
                    fh.write(text)
        LOG.info("nastran: wrote %s (%d subcases)", path, len(case_set))
        return [path]


def _deck(cs: LoadCaseSet, *, basename: str, thickness: float | None, mat_overrides: Mapping[str, Any] | None,
          supports: Sequence[int] | None, multi_component: str = "support", pressure: str = "pload4") -> str:
    """The whole deck as one string (see :func:`deck_parts`)."""
    return "".join(deck_parts(cs, basename=basename, thickness=thickness, mat_overrides=mat_overrides,
                               supports=supports, multi_component=multi_component, pressure=pressure))


def deck_parts(cs: LoadCaseSet, *, basename: str, thickness: float | None,
                mat_overrides: Mapping[str, Any] | None, supports: Sequence[int] | None,
                multi_component: str = "support", pressure: str = "pload4"):
    """The deck's text in pieces: the model, then one piece per case's load set
    (``pressure``: PLOAD4 cards, or nodal FORCE cards, see :class:`NastranExporter`)."""
    mesh = cs.mesh
    nid, eid = mesh.node_ids, mesh.element_ids
    mat = material(cs, mat_overrides)
    sup = plan_supports(cs, nodes=supports, multi_component=multi_component, exporter="nastran")
    comments = [f"swath-fe load cases {basename}: {len(cs)} subcase(s); units m, N, Pa, kg",
                f"time convention {cs.metadata.get('convention', '')}",
                f"phase reference: {cs.metadata.get('phase_reference', '')}",
                "PLOAD4 P = -face_pressure: PLOAD4 acts along the element normal (G1-G2-G3),",
                "face_pressure is positive into the hull, element normals point out of it",
                f"{len(sup.components)} connected component(s), each on 3-2-1 SPC1 supports; "
                f"support nodes carry load: {sup.loaded}"]
    if pressure == "force":
        comments[3:5] = ["pressure written as nodal FORCE cards (each face's -face_pressure A n shared",
                         "by its nodes, same resultant and moment), added to the nodal forces; no PLOAD4"]
    # Fixed-format decks stop at column 80, comments included: wrap at word boundaries.
    L = [f"$ {part}" for line in comments for part in textwrap.wrap(line, width=78, break_on_hyphens=False)]
    L += ["SOL 101", "CEND", f"TITLE = swath-fe load cases {basename}", "ECHO = NONE",
         f"SPC = {SPC_SID}", "DISPLACEMENT = ALL", "SPCFORCES = ALL", "OLOAD = ALL"]
    for k, case in enumerate(cs.cases):
        L += [f"SUBCASE {k + 1}", f"  LABEL = {case.name}"[:72], f"  LOAD = {LOAD_SID_BASE + k + 1}"]
    L += ["BEGIN BULK", "PARAM,AUTOSPC,YES"]
    pts = np.asarray(mesh.points, dtype=float)
    L += large_cards("GRID", [np.asarray(nid, dtype=np.int64), None, pts[:, 0], pts[:, 1], pts[:, 2]])
    L += large_card("MAT1", [MID, float(mat["E"]), None, float(mat["nu"]), float(mat["rho"])])
    pid = np.zeros(mesh.n_faces, dtype=np.int64)
    for k, (t, idx) in enumerate(thickness_groups(mesh, thickness=thickness)):
        pid[idx] = k + 1
        # MID2 = MID3 = MID: bending and transverse shear from the same material.
        L += large_card("PSHELL", [k + 1, MID, float(t), MID, None, MID])
    for cell_type, conn, sl in mesh.iter_blocks():
        card = "CTRIA3" if cell_type == "tri" else "CQUAD4"
        for e, p, row in zip(eid[sl], pid[sl], conn):
            L += small_card(card, [int(e), int(p), *(int(nid[n]) for n in row)])
    for s in sup.supports:
        for node, dofs in zip(s.nodes, s.dofs):
            L += small_card("SPC1", [SPC_SID, "".join(str(d) for d in dofs), int(nid[node])])
    yield "\n".join(L) + "\n"
    for k, case in enumerate(cs.cases):
        L = []
        sid = LOAD_SID_BASE + k + 1
        L.append(f"$ load set {sid}: case {case.name}")
        p = np.asarray(case.face_pressure, dtype=float)
        F = np.asarray(case.nodal_force, dtype=float)
        if pressure == "force":
            F = F + pressure_nodal_forces(mesh, p)
        else:
            nz = np.flatnonzero(p != 0.0)
            L += large_cards("PLOAD4", [np.full(nz.size, sid, dtype=np.int64), np.asarray(eid, dtype=np.int64)[nz],
                                        -p[nz]])
        mag = np.linalg.norm(F, axis=1)
        loaded = np.flatnonzero(mag > 0.0)
        u = F[loaded] / mag[loaded, None]  # the unit direction of each loaded node's force
        L += large_cards("FORCE", [np.full(loaded.size, sid, dtype=np.int64), np.asarray(nid, dtype=np.int64)[loaded],
                                   np.zeros(loaded.size, dtype=np.int64), mag[loaded], u[:, 0], u[:, 1], u[:, 2]])
        if not loaded.size and not np.any(p != 0.0):
            # A SUBCASE must reference an existing load set, even for an empty case.
            L += large_card("FORCE", [sid, int(nid[0]), 0, 0.0, 1.0, 0.0, 0.0])
        yield "\n".join(L) + "\n"
    yield "ENDDATA\n"


def pressure_nodal_forces(mesh, face_pressure: np.ndarray) -> np.ndarray:
    """Nodal forces equivalent to a face pressure, face by face.

    Each face's pressure force ``-p A n`` (the container's: the vector area of a quad is
    half the cross product of its diagonals) is shared among its nodes with weights
    whose weighted mean position is the face centre the container uses: 1/3 each for
    a triangle; for a quad split into triangles (0, 1, 2) and (0, 2, 3) of areas a1 and
    a2, 1/3 to nodes 0 and 2 and a1 / (3 (a1 + a2)), a2 / (3 (a1 + a2)) to nodes 1 and 3
    (the area-weighted centroid).  So the forces have exactly the container's
    resultant and moment about any point, also on warped quads; on a planar quad the
    moment is that of the exact pressure resultant, as a Nastran PLOAD4 gives it.

    Parameters
    ----------
    mesh : TargetMesh
    face_pressure : (n_faces,) float, Pa
        Positive into the hull (against the outward face normal).

    Returns
    -------
    (n_nodes, 3) float, N
    """
    p = np.asarray(face_pressure, dtype=float)
    out = np.zeros((mesh.n_nodes, 3))
    pts = np.asarray(mesh.points, dtype=float)
    fp = -p[:, None] * mesh.face_vector_areas  # (n_faces, 3)
    for cell_type, conn, sl in mesh.iter_blocks():
        if cell_type == "tri":
            w = np.full(conn.shape, 1.0 / 3.0)
        else:
            x = pts[conn]
            a1 = 0.5 * np.linalg.norm(np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]), axis=1)
            a2 = 0.5 * np.linalg.norm(np.cross(x[:, 2] - x[:, 0], x[:, 3] - x[:, 0]), axis=1)
            tot = np.where(a1 + a2 > 0, a1 + a2, 1.0)
            w = np.column_stack([np.full(a1.size, 1 / 3), a1 / (3 * tot), np.full(a1.size, 1 / 3), a2 / (3 * tot)])
        share = w[:, :, None] * fp[sl][:, None, :]
        np.add.at(out, conn.ravel(), share.reshape(-1, 3))
    return out
