"""Abaqus exporter: a static shell deck with surface-based pressures, one ``*STEP`` per case.

Files, for ``basename = B``:

* ``B_abaqus.inp`` -- the model (``*NODE``, ``*ELEMENT`` S3/S4/S4R, element sets,
  ``*MATERIAL``, ``*SHELL SECTION`` per thickness, 3-2-1 ``*BOUNDARY`` supports for
  each connected component, exactly as the calculix exporter writes them: see
  :mod:`swath_fe_plugins.calculix` and :func:`swath_fe_plugins.fe_decks.plan_supports`),
  the element-based surfaces below, and one ``*STEP`` / ``*STATIC`` per case that
  ``*INCLUDE``s the case's loads and prints the support reactions (``*NODE PRINT``,
  ``RF``, ``TOTALS=YES``);
* ``B_abaqus_<case>.loads.inp`` per case -- ``*DSLOAD, OP=NEW`` surface pressures and
  ``*CLOAD, OP=NEW`` nodal forces.

Run it with ``abaqus job=B_abaqus`` (or ``ccx -i B_abaqus``: CalculiX reads this subset,
and ``tests/test_abaqus_ansys_aster.py`` runs it).

Surfaces.  ``*DSLOAD`` gives one magnitude per surface, and the wave pressure differs
from face to face, so every face loaded in some case gets its own element-based surface
``P<element id>`` (face ``SPOS``); ``LOADED`` is their union (for post-processing and
user loads), and every cell set of the mesh becomes an ``*ELSET``.

Sign.  A positive ``*DSLOAD ... P`` on an element-based surface acts AGAINST the
surface normal, and the ``SPOS`` face of a shell has the element normal (right-hand
rule on the node order), which points out of the hull.  The container's
``face_pressure`` is positive INTO the hull, so the deck carries ``P = +face_pressure``
(the calculix exporter's ``*DLOAD ... P`` has the opposite sign, see the project's
fe-notes).

Inertia.  The container's inertia and gravity loads are nodal forces on its lumped
nodal masses; they are written as ``*CLOAD``.  ``*DLOAD GRAV``/``CENTRIF`` would
integrate the FE model's own shell density instead, whose mass and its distribution
are not those the loads were balanced with, so they are not used.

Shell offset: ``*SHELL SECTION, OFFSET=0.5`` by default (option ``offset``): the nodes
lie on the SPOS (water) face of the plating and the plating inside the meshed surface,
as for moulded lines, which run along the inside of the shell plating.  Abaqus applies a
shell pressure on the reference surface (the nodes) whatever the offset; ccx expands the
shell into a solid layer and applies ``*DSLOAD`` on the layer's SPOS face, which then
lies on the nodes, so its resultant is the meshed surface's.  Measured with ccx on the
bundled whole-ship model (its own plating thicknesses): reaction error 5e-8 of |P| at OFFSET=0.5 against
6.1e-3 at -0.5, where the loaded face lies t outside the curved hull.

May import numpy, :mod:`swath_fe.exporters`, :mod:`swath_fe.files`,
:mod:`swath_fe.loadcases.container`, :mod:`.fe_decks` and :mod:`.calculix`.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np

from swath_fe.exporters import Exporter
from swath_fe.files import atomic_path
from swath_fe.loadcases.container import LoadCaseSet

from .calculix import FLOAT, ids_lines, model_deck_text
from .fe_decks import document_deck_options, loaded_faces, plan_supports
from .fe_decks import material as material_props

LOG = logging.getLogger(__name__)

LOADED_SURFACE = "LOADED"
#: Abaqus's preselected output-database requests, at the end of every step.
ODB_OUTPUT = ("*OUTPUT, FIELD, VARIABLE=PRESELECT", "*OUTPUT, HISTORY, VARIABLE=PRESELECT")


def deck_name(basename: str) -> str:
    """File name of the Abaqus model deck (job name ``<basename>_abaqus``)."""
    return f"{basename}_abaqus.inp"


def loads_filename(basename: str, case_name: str) -> str:
    """File name of the include holding one case's loads."""
    return f"{basename}_abaqus_{case_name}.loads.inp"


def surface_name(element_id: int) -> str:
    """Name of the one-face surface of an element: ``P<element id>``."""
    return f"P{int(element_id)}"


@document_deck_options
class AbaqusExporter(Exporter):
    """Static Abaqus deck: ``*DSLOAD`` on element-based surfaces and ``*CLOAD``, one step per case.

    Options
    -------
    {deck_options}
    quad_element : {'S4', 'S4R'}
        Element type of quadrilaterals (default 'S4'); triangles are S3.
    offset : float
        ``*SHELL SECTION, OFFSET`` as a fraction of the thickness (default 0.5: nodes on
        the SPOS face, see the module docstring).
    node_file : bool
        Add ``*NODE FILE`` U and ``*EL FILE`` S output (default True).
    odb_output : bool
        Add ``*OUTPUT, FIELD`` and ``*OUTPUT, HISTORY`` with ``VARIABLE=PRESELECT`` to
        every step, Abaqus's default output database requests (default True; ccx warns
        that it does not know them and goes on).
    """

    name = "abaqus"
    extensions = (".inp",)
    description = "Abaqus static shell deck: *DSLOAD on element-based *SURFACEs + *CLOAD, one *STEP per case"

    def export(self, case_set: LoadCaseSet, out_dir: Path, *, basename: str, thickness: float | None = None,
               material: Mapping[str, Any] | None = None, quad_element: str = "S4",
               supports: Sequence[int] | None = None, node_file: bool = True, multi_component: str = "support",
               offset: float = 0.5, odb_output: bool = True) -> list[Path]:
        if quad_element not in ("S4", "S4R"):
            raise ValueError(f"abaqus: quad_element must be 'S4' or 'S4R', got {quad_element!r}")
        offset = float(offset)
        if not -0.5 <= offset <= 0.5:
            raise ValueError(f"abaqus: offset must lie in [-0.5, 0.5] (fraction of the thickness), got {offset!r}")
        out_dir = Path(out_dir)
        sup = plan_supports(case_set, nodes=supports, multi_component=multi_component, exporter="abaqus")
        mat = material_props(case_set, material)
        faces = loaded_faces(case_set)
        eid = np.asarray(case_set.mesh.element_ids)
        written = []
        for case in case_set.cases:
            path = out_dir / loads_filename(basename, case.name)
            with atomic_path(path) as tmp:
                tmp.write_text(_loads_text(case_set, case, faces), encoding="ascii")
            written.append(path)
        surf = ["** element-based surfaces: one per loaded face (*DSLOAD takes one magnitude per surface), "
                f"face SPOS = element normal; {LOADED_SURFACE} is their union"]
        for e in eid[faces].tolist():
            surf += [f"*SURFACE, NAME={surface_name(e)}, TYPE=ELEMENT", f"{e}, SPOS"]
        surf += [f"*ELSET, ELSET={LOADED_SURFACE}_E"] + ids_lines(eid[faces])
        surf += [f"*SURFACE, NAME={LOADED_SURFACE}, TYPE=ELEMENT", f"{LOADED_SURFACE}_E, SPOS"]
        deck = out_dir / deck_name(basename)
        text = model_deck_text(
            case_set, basename=basename, supports=sup, mat=mat, thickness=thickness, quad_element=quad_element,
            node_file=node_file, offset=offset, surfaces=surf, loads_name=loads_filename,
            sign_note="*DSLOAD P = +face_pressure on SPOS surfaces (face_pressure positive into the hull)",
            step_extra=ODB_OUTPUT if odb_output else ())
        with atomic_path(deck) as tmp:
            tmp.write_text(text, encoding="ascii")
        LOG.info("abaqus deck %s: %d steps, %d surfaces, supports at nodes %s", deck, len(case_set), faces.size,
                 sup.nodes)
        return [deck, *written]



def _loads_text(case_set: LoadCaseSet, case: Any, faces: np.ndarray) -> str:
    """The ``*DSLOAD``/``*CLOAD`` include of one case; ``faces`` (k,) are the faces with surfaces."""
    mesh = case_set.mesh
    eid = np.asarray(mesh.element_ids)
    p = np.asarray(case.face_pressure)
    nz = faces[p[faces] != 0.0]
    if nz.size == 0:
        nz = faces[:1]  # OP=NEW still has to clear the previous step's pressures
    lines = [f"** loads of case {case.name}; *DSLOAD P = +face_pressure (positive into the hull, "
             "against the SPOS normal)", "*DSLOAD, OP=NEW"]
    lines += [f"{surface_name(e)}, P, {FLOAT.format(v)}" for e, v in zip(eid[nz].tolist(), p[nz].tolist())]
    lines.append("*CLOAD, OP=NEW")
    F = np.asarray(case.nodal_force)
    nid = np.asarray(mesh.node_ids)
    rows, cols = np.nonzero(F)
    cl = [f"{n}, {d}, {FLOAT.format(v)}" for n, d, v in zip(nid[rows].tolist(), (cols + 1).tolist(), F[rows, cols].tolist())]
    lines += cl or [f"{nid[0]}, 1, {FLOAT.format(0.0)}"]
    return "\n".join(lines) + "\n"
