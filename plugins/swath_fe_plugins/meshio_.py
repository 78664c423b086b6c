"""meshio exporter: a VTU file per case and an XDMF time series per phase-resolved set.

Files, for ``basename = B``:

* ``B_<case>.vtu`` per case -- cell data ``pressure`` (Pa, positive into the hull),
  ``normal`` (unit outward face normal, so the sign can be checked in ParaView),
  ``thickness`` (m, if known) and ``set_<name>`` (0/1 mask per face set); point data
  ``force`` (N, nodal inertia/gravity loads).
* ``B_<series>.xdmf`` per phase-resolved set (cases whose definitions share a
  ``series`` and have ``phase_deg``) -- the same fields with the phase angle in
  degrees as XDMF "time", for animating a load cycle in ParaView.  Data are inline
  (XDMF ``XML`` format) so each series is one self-contained file: meshio 5.3.5's
  HDF variant writes its ``.h5`` next to the current working directory, not next
  to the ``.xdmf``, which breaks atomic writing and relative references.

meshio cannot write complex arrays: only the real instantaneous values of the
cases are exported; the complex transfer functions go to the ``hdf5`` exporter.
"""

from __future__ import annotations

import logging
from pathlib import Path

import meshio
import numpy as np

from swath_fe._io import atomic_path
from swath_fe.exporters import Exporter
from swath_fe.loadcases.container import LoadCase, LoadCaseSet

LOG = logging.getLogger(__name__)


def _cell_fields(case_set: LoadCaseSet, case: LoadCase) -> dict[str, np.ndarray]:
    mesh = case_set.mesh
    out = {"pressure": case.face_pressure, "normal": mesh.face_normals}
    if mesh.thickness is not None:
        out["thickness"] = mesh.thickness
    # VTU/XDMF have no face sets: carry each as a 0/1 mask for ParaView's threshold filter.
    for name, idx in mesh.cell_sets.items():
        mask = np.zeros(mesh.n_faces, dtype=np.int32)
        mask[idx] = 1
        out[f"set_{name}"] = mask
    return out


class MeshioExporter(Exporter):
    """VTU per case plus XDMF series over phase, through meshio.

    Options
    -------
    vtu : bool
        Write the per-case VTU files (default True).
    xdmf : bool
        Write one XDMF time series per phase-resolved set (default True).
    binary : bool
        Binary (compressed) VTU; False writes ASCII (default True).
    """

    name = "meshio"
    extensions = (".vtu", ".xdmf")
    description = "VTU per case and an XDMF series over phase (ParaView), real values only"

    def export(self, case_set: LoadCaseSet, out_dir: Path, *, basename: str, vtu: bool = True, xdmf: bool = True,
               binary: bool = True) -> list[Path]:
        out_dir = Path(out_dir)
        mesh = case_set.mesh
        written: list[Path] = []
        if vtu:
            for case in case_set.cases:
                path = out_dir / f"{basename}_{case.name}.vtu"
                m = mesh.to_meshio(cell_data=_cell_fields(case_set, case), point_data={"force": case.nodal_force},
                                   cell_sets=False)
                with atomic_path(path) as tmp:
                    meshio.write(tmp, m, file_format="vtu", binary=binary)
                written.append(path)
        if xdmf:
            cells = [(b.type, b.data) for b in mesh.to_meshio(cell_sets=False).cells]
            for series, cases in case_set.phase_series().items():
                path = out_dir / f"{basename}_{series}.xdmf"
                with atomic_path(path) as tmp:
                    with meshio.xdmf.TimeSeriesWriter(tmp, data_format="XML") as writer:
                        writer.write_points_cells(np.array(mesh.points), cells)
                        for case in cases:
                            cd = {k: [np.asarray(v)[sl] for _, _, sl in mesh.iter_blocks()]
                                  for k, v in _cell_fields(case_set, case).items()}
                            writer.write_data(float(case.definition["phase_deg"]),
                                              point_data={"force": np.array(case.nodal_force)}, cell_data=cd)
                written.append(path)
                LOG.info("meshio: series %s over %d phases -> %s", series, len(cases), path)
        return written
