"""Load cases on an FE target mesh from an analysis and wave cases: the assembly.

:func:`build_load_cases` puts the stages of this package together, in this order:

1. the target's wetted skin and orientation (:mod:`.orientation`);
2. the analysis' section pressures and motions at the cases' frequencies
   (:mod:`.section_data`);
3. the pressure on the faces' quadrature points (:mod:`.quadrature`,
   :mod:`.pressure`, which finds each point's contours with :mod:`.contour_search`),
   with extra sections where points lie far from the stations
   (:mod:`.mapping_sections`) and a refined rule on large faces;
4. the inertia loads of the mass model (:mod:`.inertia`), moved to the nodes
   (:mod:`.distribution`);
5. per case, the balance (inertia relief) and its pre-balance residual
   (:mod:`.balance`), and the :class:`~swath_fe.loadcases.container.LoadCase`.

The 3D model (``model='3d'``, with a 3D backend's
:class:`~swath_fe.hydro3d.analysis3d.Analysis3D` as ``analysis_3d``) takes the 3D panel
pressures and motions (see :mod:`.pressure`); the inertia formula, the mass model (the
strip analysis' mass elements, which the 3D motions are solved with), the balancing and
the exporters are the same.  No mapping sections are cut: the 3D panels cover the whole
wetted hull.

Imports: numpy, :mod:`swath_fe.hydro3d.fe_pressure` (its mapping rule) and its
siblings (one way: none of them imports this module).
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass
from typing import Any, Sequence

import numpy as np

from swath_fe.hydro3d.fe_pressure import MAPPING_RULE_3D

from .balance import balance_acceleration, pre_balance, residual_causes, warn_pre_balance
from .cases import as_case_list
from .load_targets import heading_fields, model_at
from .container import LoadCase, LoadCaseSet, TargetMesh
from .contour_search import DISTANCE_WARN_FRACTION, far_points, in_geometry_scope
from .distribution import distribute_points, nodal_pressures
from .inertia import inertia_forces, mesh_nodal_masses, rigid_displacement
from .mapping_sections import with_mapping_sections
from .orientation import orient_target, wetted_skin
from .pressure import MAPPING_RULE, MAPPING_RULE_OBLIQUE, pressure_at_points
from .quadrature import (
    LARGE_FACE_MAX_DIVISIONS,
    LARGE_FACE_SECTIONS,
    face_quadrature,
    large_face_divisions,
    large_face_moment_forces,
    refined_quadrature,
)
from .section_data import frequency_data

LOG = logging.getLogger(__name__)


def _warn_far_points(points: np.ndarray, far: np.ndarray, info: dict) -> None:
    """One warning for the target points still far from every contour, by end of the hull."""
    if not far.any():
        return
    x = points[far, 0]
    mid = 0.5 * (points[:, 0].min() + points[:, 0].max())
    where = "; ".join(f"{int(sel.sum())} at x = {x[sel].min():.4g} .. {x[sel].max():.4g} m"
                      for sel in (x < mid, x >= mid) if sel.any())
    LOG.warning("%d target points lie farther than %.0f%% of the section size from every section contour even "
                "after %d extra mapping sections (%s): they get the nearest contour's pressure. If the FE mesh is "
                "the hull itself, check that its units and position match the hull's (hull.units, "
                "load_cases.target_units, hull.translate); otherwise the mesh leaves the hull there (appendages, "
                "a different hull form)", int(far.sum()), 100 * DISTANCE_WARN_FRACTION, len(info.get("x", [])),
                where)


@dataclass(frozen=True)
class TargetFit:
    """The pressure source fitted to a target's quadrature points (what
    :func:`build_load_cases` maps with).

    Attributes
    ----------
    fd : FrequencyData (with the extra mapping sections, if any)
    qp, qf, qw : (n_q, 3) float m, (n_q,) int, (n_q,) float m^2
        Quadrature points, their faces and weights (refined on large faces).
    pq : (n_omega, n_q) complex, Pa per m: the pressure at ``qp``
    sections : dict, the ``mapping_sections`` record
    large_info : dict or None (the large faces' rule)
    large_div : (n_faces,) int, the refinement of each face (0: none)
    n_coarse : int, the points of ``qp`` before the refined ones
    r_nodes, r_shape : the refined points' nodes and shape functions (None without)
    """

    fd: Any
    qp: np.ndarray
    qf: np.ndarray
    qw: np.ndarray
    pq: np.ndarray
    sections: dict
    large_info: dict | None
    large_div: np.ndarray
    n_coarse: int = 0
    r_nodes: Any = None
    r_shape: Any = None


def _fit_sections(analysis, fd, mesh, skin, qp, qf, qw, pq, far) -> TargetFit:
    """Section pressures: extra sections where points lie far from the stations, and a
    refined rule on faces longer than the local section spacing (their pressure varies
    along them); new points far from the contours get sections of their own."""
    normals = mesh.face_normals
    n_coarse, r_nodes, r_shape, large_info = 0, None, None, None
    fd_mapped, extra_sections = with_mapping_sections(analysis, fd, qp, normals[qf], far=far)
    large_div = large_face_divisions(mesh, fd_mapped.x, faces=skin)
    if large_div.any():
        keep = large_div[qf] == 0
        rp, rfc, rw, r_nodes, r_shape = refined_quadrature(mesh, large_div)
        n_coarse = int(keep.sum())
        qp, qf, qw = np.vstack([qp[keep], rp]), np.concatenate([qf[keep], rfc]), np.concatenate([qw[keep], rw])
        far_r = far_points(fd_mapped, qp, normals[qf])
        if far_r.any():
            fd_mapped, more = with_mapping_sections(analysis, fd_mapped, qp, normals[qf], far=far_r)
            extra_sections["x"] = sorted(extra_sections["x"] + more["x"])
            extra_sections["far_after"] = more["far_after"]
        else:
            extra_sections["far_after"] = 0
        large_info = {"n_faces": int((large_div > 0).sum()), "n_points": int(rp.shape[0]),
                      "divisions_max": int(large_div.max()),
                      "rule": f"faces whose x extent holds >= {LARGE_FACE_SECTIONS} section positions: centroid "
                              "rule on n x n sub-triangles, n = 2 per section interval spanned "
                              f"(at most {LARGE_FACE_MAX_DIVISIONS})"}
    if fd_mapped is not fd or far.any() or large_div.any():
        pq, far_left = pressure_at_points(fd_mapped, qp, normals[qf], return_far=True)
        _warn_far_points(qp, far_left, extra_sections)
    return TargetFit(fd_mapped, qp, qf, qw, pq, extra_sections, large_info, large_div, n_coarse, r_nodes, r_shape)


def _fit_panels(analysis, fd, mesh, skin, qp, qf, qw, pq, far) -> TargetFit:
    """Panel pressures: the 3D panels cover the whole wetted hull, so no sections are
    added; points far from their panel are only counted and reported."""
    if far.any():
        LOG.warning("%d of %d target points lie farther than three panel sizes from their 3D panel",
                    int(far.sum()), far.size)
    return TargetFit(fd, qp, qf, qw, pq, {"x": [], "far_before": int(far.sum()), "far_after": int(far.sum())}, None,
                     np.zeros(mesh.n_faces, dtype=np.int64))


def _describe_sections(meta, rm, fd, far) -> None:
    """Nothing to add: the base metadata describes the section mapping."""


def _describe_panels(meta, rm, fd, far) -> None:
    h3 = fd.hydro3d
    meta["backend"] = str(h3.backend)
    meta["pressure_mapping"] = MAPPING_RULE_3D
    meta["inputs"]["n_panels_3d"] = int(h3.panels.n)
    meta["inputs"]["mass_model"] = "the strip analysis' mass elements (the 3D motions are solved with them)"
    meta.update(rm.provenance())
    meta["far_points"] = {"n": int(far.sum()), "n_points": int(far.size),
                          "rule": "wet points farther than three panel sizes from the centre of their panel"}


#: How each FrequencyData kind is fitted to a target and described in the metadata.
_FIT_TO_TARGET = {"sections": _fit_sections, "panels": _fit_panels}
_DESCRIBE = {"sections": _describe_sections, "panels": _describe_panels}


@in_geometry_scope  # the mapping's calls share the sections' contour geometries
def build_load_cases(analysis, target: TargetMesh, cases, *, model: str = "strip", masses: Any = "hydro",
                     balance: bool = True, nodal: bool = False, reference_point: Sequence[float] = (0.0, 0.0, 0.0),
                     include_static: bool = False, fix_normals: bool = True, metadata: dict | None = None,
                     wetted: Any = None, analysis_3d=None, heading: float | None = None):
    """Load cases on an FE target mesh from an analysis and wave cases.

    Parameters
    ----------
    analysis : Analysis
    target : TargetMesh
        Hull (or structure) surface, normals out of the hull into the water.  The
        wetted faces are those with a part below z = 0; each face's pressure is the
        mean of the pressure at the points ``(c + v_k)/2`` (c the centroid, v_k the
        vertices), each zero above the waterline, so a face that straddles the
        waterline gets its wetted share and a dry face gets exactly zero.  The
        normals of the wetted faces are checked against the section contours: all
        inward -> every face is reversed (``fix_normals``, recorded in the metadata
        as ``normals_flipped``; otherwise an error), mixed -> ValueError.
    cases : WaveCase or sequence of WaveCase
    model : {'strip', '2d', '3d'}
        '3d': the pressures and motions of ``analysis_3d`` (see the module
        docstring); the strip ``analysis`` still gives the orientation check
        of the target against its station contours.
    masses : {'hydro', 'mesh'} or (n_nodes,) array
        ``'hydro'``: the analysis' mass model (section mass elements times strip
        widths) as point masses; their inertia and dynamic gravity forces, computed
        at the mass points, are moved to nearby nodes with weights that keep sum and
        first moment (:func:`~swath_fe.loadcases.distribution.distribute_points`), so force and moment are exact.
        The same weights give the nodal masses used by ``balance`` and
        ``include_static``.  ``'mesh'``: the target's own masses
        (:func:`~swath_fe.loadcases.inertia.mesh_nodal_masses`); an array: nodal masses in kg.  With nodal
        masses the forces are ``m_j (-a(r_j) + g_b)``.
    balance : bool
        Inertia relief, the default: replace the motion accelerations by the
        rigid-body acceleration (6 dof about ``reference_point``) of the nodal masses
        that cancels the pressure resultant (and the gravity loads) exactly; the
        motion accelerations are kept in each case's definition.  Either way each
        case's definition records the PRE-balance residual (``balance.pre_balance``:
        pressure plus motion inertia, force and moment, and both relative to the
        pressure resultant), the quality figure of the hydrodynamics-to-mesh chain.
        Strip theory has no surge (and the 2D model no pitch or yaw), so the x force
        that the mapped pressure has on the hull's tapered ends, strut ends and
        nose is balanced by nothing in the motions: it appears in the pre-balance
        residual, and the balance turns it into a rigid-body surge acceleration of
        the nodal masses (inertia relief, as the free ship would respond).
    nodal : bool
        Also return nodal pressures (area-weighted averages, :func:`~swath_fe.loadcases.distribution.nodal_pressures`).
    reference_point : (3,) float, m
        Moment reference of the residuals, of ``translational_acceleration`` and of
        the balance.
    include_static : bool
        Add the static buoyancy pressure ``-rho g z`` on wetted faces and the static
        weight ``m_j (0, 0, -g)`` of the nodal masses (default off, see
        :mod:`swath_fe.loadcases.inertia`).
    fix_normals : bool
    metadata : dict, optional
        Merged into the set's metadata.
    wetted : None, str or array, optional
        The faces that can carry water pressure (the wetted skin of a structural
        model, whose internal plates below the waterline must stay dry): a cell-set
        name, a boolean mask or face indices.  None (default): the mesh's cell set
        named ``wetted`` (any case) if it has one, else every face.  Only skin faces
        with a part below z = 0 are loaded (see :func:`~swath_fe.loadcases.orientation.wetted_skin`).
    analysis_3d : Analysis3D, optional
        The 3D backend's analysis, for ``model='3d'``.
    heading : float, deg, optional
        The wave heading of the cases (one of the analysis' headings).  None
        (default): the cases' own ``definition['heading_deg']`` (90 when
        absent), which must be one heading for all of them.  At a heading
        with an x phase the pressure follows :data:`~swath_fe.loadcases.pressure.MAPPING_RULE_OBLIQUE`
        and the motions are that heading's; the set's metadata records the
        heading, its convention and the phase reference (crest at the origin).
        Cases of several headings: :func:`merge_load_case_sets` of one set per heading.

    Returns
    -------
    LoadCaseSet
        One LoadCase per wave case (its equilibrium computed by the container); the
        set holds the complex face-pressure transfer functions at the cases' unique
        frequencies.  With ``nodal=True``: ``(LoadCaseSet, {case name: (n_nodes,)
        nodal pressure})``.
    """
    wave_cases = as_case_list(cases)
    beta = cases_heading(wave_cases) if heading is None else float(heading)
    rm = model_at(analysis, model, analysis_3d, beta)
    analysis, model = rm.analysis, rm.name
    if not isinstance(target, TargetMesh):
        raise TypeError(f"target must be a TargetMesh, got {type(target).__name__}")
    ref = np.asarray(reference_point, dtype=float).reshape(3)
    skin, skin_rule = wetted_skin(target, wetted)
    mesh, flipped, orient_info = orient_target(analysis, target, fix_normals, skin=skin)
    omegas = np.unique(np.array([c.omega for c in wave_cases]))
    fd = frequency_data(rm, omegas)
    rho, g = fd.rho, fd.g

    # -- pressures: on the skin's quadrature points below the waterline -------------------
    qp, qf, qw = face_quadrature(mesh)
    on_skin = skin[qf]
    qp, qf, qw = qp[on_skin], qf[on_skin], qw[on_skin]
    normals = mesh.face_normals
    # One projection of every point serves both the far-point test and the pressure;
    # only where extra mapping sections are needed (or far points remain) is it redone.
    pq, far = pressure_at_points(fd, qp, normals[qf], return_far=True)  # (n_w, n_q)
    # faces with points far from the analysis' own station contours: their loads are not
    # in the strip model's motions (a cause of pre-balance residual, see residual_causes)
    far_faces = np.zeros(mesh.n_faces, dtype=bool)
    far_faces[qf[far]] = True
    fit = _FIT_TO_TARGET[fd.kind](analysis, fd, mesh, skin, qp, qf, qw, pq, far)
    fd, qp, qf, qw, pq = fit.fd, fit.qp, fit.qf, fit.qw, fit.pq
    extra_sections, large_info, large_div = fit.sections, fit.large_info, fit.large_div
    n_coarse, r_nodes, r_shape = fit.n_coarse, fit.r_nodes, fit.r_shape
    pq = np.where(qp[:, 2][None, :] <= 0.0, pq, 0.0)
    pf = np.zeros((omegas.size, mesh.n_faces), dtype=complex)
    for iw in range(omegas.size):
        pf[iw] = np.bincount(qf, weights=qw * pq[iw].real, minlength=mesh.n_faces) + \
            1j * np.bincount(qf, weights=qw * pq[iw].imag, minlength=mesh.n_faces)
    wetted = np.zeros(mesh.n_faces, dtype=bool)
    np.logical_or.at(wetted, qf, qp[:, 2] < 0.0)
    p_static = np.bincount(qf, weights=qw * np.where(qp[:, 2] < 0, -rho * g * qp[:, 2], 0.0),
                           minlength=mesh.n_faces)
    # A large face carries its mean pressure (exact resultant force) plus nodal forces of
    # zero sum that restore the moment of the pressure's variation over it.
    F_large = None if large_info is None else large_face_moment_forces(
        mesh, pq[:, n_coarse:], pf, qf[n_coarse:], qw[n_coarse:], r_nodes, r_shape)

    # -- masses and inertia --------------------------------------------------------------
    mass_info: dict[str, Any] = {}
    if isinstance(masses, str) and masses == "hydro":
        mp, mm = rm.mass_points()
        W, err = distribute_points(mp, mesh.points)
        node_m = W.T @ mm
        fi_pts = inertia_forces(fd, mp, mm)  # (n_w, n_p, 3)
        Fin = np.stack([np.column_stack([W.T @ fi_pts[iw, :, c] for c in range(3)]) for iw in range(omegas.size)])
        mass_info = {"option": "hydro", "total_mass_kg": float(mm.sum()), "n_mass_points": int(mm.size),
                     "first_moment_error_max_m": float(err.max()),
                     "rule": "analysis mass elements (SectionMass x dx) as point masses; their inertia forces moved "
                             "to nearby nodes with non-negative weights preserving sum and first moment"}
    else:
        if isinstance(masses, str):
            if masses != "mesh":
                raise ValueError(f"masses must be 'hydro', 'mesh' or an (n_nodes,) array, got {masses!r}")
            node_m, how = mesh_nodal_masses(mesh)
            mass_info = {"option": "mesh", "source": how}
        else:
            node_m = np.asarray(masses, dtype=float).reshape(-1)
            if node_m.size != mesh.n_nodes or not np.all(np.isfinite(node_m)) or np.any(node_m < 0):
                raise ValueError(f"masses array must hold {mesh.n_nodes} finite non-negative nodal masses (kg), "
                                 f"got {node_m.size} values")
            mass_info = {"option": "array"}
        mass_info["total_mass_kg"] = float(node_m.sum())
        Fin = inertia_forces(fd, mesh.points, node_m)
    mass_info["nodal_total_kg"] = float(node_m.sum())
    mass_info["analysis_total_mass_kg"] = float(analysis.mass.total_mass)
    s_ref, gb = rigid_displacement(fd, ref[None, :])  # (n_w, 1, 3), (n_w, 3)
    w2 = fd.omega**2
    acc_t = -w2[:, None] * s_ref[:, 0, :]
    acc_r = -w2[:, None] * fd.rao[:, [2, 3, 4]]

    # -- cases ---------------------------------------------------------------------------
    va = mesh.face_vector_areas
    cen = mesh.face_centres
    out_cases = []
    nodal_p = {}
    modes = ("sway", "heave", "roll", "pitch", "yaw")
    for wc in wave_cases:
        iw = int(np.argmin(np.abs(omegas - wc.omega)))
        f = wc.factor()
        p = (f * pf[iw]).real
        if include_static:
            p = p + p_static
        gvec = np.array([(f * g * fd.rao[iw, 3]).real, (-f * g * fd.rao[iw, 2]).real, -g])
        a_mot = (f * acc_t[iw]).real
        al_mot = (f * acc_r[iw]).real
        definition = dict(wc.definition)
        # The motion (unbalanced) inertia loads: their residual is the quality figure.
        F_mot = (f * Fin[iw]).real
        if include_static:
            F_mot = F_mot + node_m[:, None] * np.array([0.0, 0.0, -g])[None, :]
        fp_all = -(p[:, None] * va)
        Fp_sum, Mp_sum = fp_all.sum(axis=0), np.cross(cen - ref, fp_all).sum(axis=0)
        F_lg = None
        if F_large is not None:
            F_lg = (f * F_large[iw]).real
            Mp_sum = Mp_sum + np.cross(mesh.points - ref, F_lg).sum(axis=0)
        pre = pre_balance(Fp_sum, Mp_sum, F_mot.sum(axis=0), np.cross(mesh.points - ref, F_mot).sum(axis=0))
        if far_faces.any() or large_div.any():
            pre["causes"] = residual_causes(pre, fp_all, cen - ref, far_faces, large_div > 0,
                                             None if F_lg is None else np.cross(mesh.points - ref, F_lg).sum(axis=0))
        if balance:
            fp = -(p[:, None] * va)
            F_p, M_p = fp.sum(axis=0), np.cross(cen - ref, fp).sum(axis=0)
            if F_lg is not None:
                M_p = M_p + np.cross(mesh.points - ref, F_lg).sum(axis=0)
            gdyn = gvec.copy()
            if not include_static:
                gdyn[2] = 0.0
            fg = node_m[:, None] * gdyn[None, :]
            F_o = F_p + fg.sum(axis=0)
            M_o = M_p + np.cross(mesh.points - ref, fg).sum(axis=0)
            a0, al = balance_acceleration(mesh.points, node_m, ref, F_o, M_o)
            d = mesh.points - ref
            F = fg - node_m[:, None] * (a0[None, :] + np.cross(al[None, :], d))
            definition["balance"] = {"applied": True, "method": "inertia relief (rigid-body acceleration of the "
                                                                "nodal masses that cancels the resultant)",
                                     "pre_balance": pre,
                                     "motion_translational_acceleration": a_mot.tolist(),
                                     "motion_angular_acceleration": al_mot.tolist(),
                                     "balanced_translational_acceleration": a0.tolist(),
                                     "balanced_angular_acceleration": al.tolist()}
            acc_out, alpha_out = a0, al
        else:
            F = F_mot
            acc_out, alpha_out = a_mot, al_mot
            definition["balance"] = {"applied": False, "pre_balance": pre}
        if F_lg is not None:
            F = F + F_lg
        definition.update({
            "model": model,
            "masses": mass_info["option"],
            "include_static": bool(include_static),
            "reference_point": ref.tolist(),
            "motions": {k: {"re": float(fd.rao[iw, j].real), "im": float(fd.rao[iw, j].imag)}
                        for j, k in enumerate(modes) if k in rm.motions.modes},
            "frequency_source": "re-solved" if fd.resolved else "analysis grid",
        })
        out_cases.append(LoadCase(name=wc.name, definition=definition, face_pressure=p, nodal_force=F,
                                  translational_acceleration=acc_out, angular_acceleration=alpha_out,
                                  reference_point=ref, gravity=gvec))
        if nodal:
            nodal_p[wc.name] = nodal_pressures(mesh, p)

    meta = {
        "inputs": {
            "hull": str(getattr(analysis.hull, "source", "hull")),
            "n_stations": len(analysis.stations),
            "n_panels": int(analysis.settings.n_panels),
            "rho": rho, "g": g, "gap_damping": float(analysis.settings.gap_damping),
            "neutral_axis_height": float(analysis.settings.neutral_axis_height),
        },
        "model": model,
        "pressure_mapping": MAPPING_RULE,
        "inertia": "nodal forces m (-a + g_b), a = -omega^2 s rigid body, g_b = (g xi5, -g xi4, 0)",
        "static_loads_included": bool(include_static),
        "masses": mass_info,
        "balance": bool(balance),
        "wetted_faces": int(wetted.sum()),
        "wetted_skin": skin_rule,
        "mapping_sections": extra_sections,
        "normals_flipped": bool(flipped),
        "orientation_check": {k: v for k, v in orient_info.items() if k != "inward_faces"},
    }
    if large_info is not None:
        meta["large_faces"] = large_info
    if fd.heading != 90.0:
        meta.update(heading_fields(fd.heading))
        if fd.x_phased:
            meta["pressure_mapping"] = MAPPING_RULE_OBLIQUE
    _DESCRIBE[fd.kind](meta, rm, fd, far)
    if metadata:
        meta.update(metadata)
    case_set = LoadCaseSet(mesh=mesh, cases=tuple(out_cases), metadata=meta, reference_point=ref,
                           omega=omegas, face_pressure_complex=pf)
    warn_pre_balance(out_cases, extra_sections, large_info, fd.kind)
    for c in case_set.cases:
        eq = c.equilibrium
        pr = float(np.linalg.norm(eq.pressure_force))
        LOG.info("case %s: residual force %.3g N (%.3g of the pressure resultant %.3g N), moment %.3g N m",
                 c.name, float(np.linalg.norm(eq.residual_force)),
                 float(np.linalg.norm(eq.residual_force)) / pr if pr > 0 else 0.0, pr,
                 float(np.linalg.norm(eq.residual_moment)))
    return (case_set, nodal_p) if nodal else case_set


def cases_heading(cases) -> float:
    """The one heading (deg) of wave cases: their ``definition['heading_deg']`` (90 when
    absent); ValueError naming the cases when they hold several."""
    hs = {}
    for c in cases:
        hs.setdefault(float(c.definition.get("heading_deg", 90.0)), []).append(c.name)
    if len(hs) > 1:
        raise ValueError("the wave cases have several headings ("
                         + "; ".join(f"{h:g} deg: {names[:3]}" for h, names in hs.items())
                         + "): build one load-case set per heading and merge them (merge_load_case_sets)")
    return next(iter(hs)) if hs else 90.0


def merge_load_case_sets(sets, metadata: dict | None = None) -> LoadCaseSet:
    """One LoadCaseSet of the cases of several sets on the same mesh (one per heading).

    The cases keep their own definitions (each with its heading); case names must be
    distinct.  The metadata is the first set's, with ``headings_deg`` (every set's
    heading, in order), ``per_heading`` (each set's heading, mapping rule and
    mapping sections) and ``metadata`` merged over it.  The complex face
    pressures of the sets are stacked: row ``k`` of ``face_pressure_complex`` is at
    ``omega[k]`` and heading ``metadata['face_pressure_complex_headings_deg'][k]``.

    Raises
    ------
    ValueError
        No set, sets on different meshes or reference points, or a duplicated case name.
    """
    sets = list(sets)
    if not sets:
        raise ValueError("merge_load_case_sets: no load-case set given")
    if len(sets) == 1 and not metadata:
        return sets[0]
    first = sets[0]
    for s in sets[1:]:
        if s.mesh.n_nodes != first.mesh.n_nodes or s.mesh.n_faces != first.mesh.n_faces or \
                not np.array_equal(s.mesh.points, first.mesh.points):
            raise ValueError("merge_load_case_sets: the sets are on different meshes")
        if not np.array_equal(s.reference_point, first.reference_point):
            raise ValueError("merge_load_case_sets: the sets have different reference points")
    meta = dict(first.metadata)
    heads = [float(s.metadata.get("heading_deg", 90.0)) for s in sets]
    meta["headings_deg"] = heads
    meta["per_heading"] = [{"heading_deg": h, "pressure_mapping": s.metadata.get("pressure_mapping"),
                            "mapping_sections": s.metadata.get("mapping_sections"),
                            "cases": [c.name for c in s.cases]} for h, s in zip(heads, sets)]
    for k in ("heading", "heading_deg"):
        meta.pop(k, None)
    if any(h != 90.0 for h in heads):
        meta.update({k: v for k, v in heading_fields(next(h for h in heads if h != 90.0)).items()
                     if k in ("heading_convention", "phase_reference")})
    omega, pc, rows = None, None, []
    if all(s.omega is not None for s in sets):
        omega = np.concatenate([s.omega for s in sets])
        pc = np.vstack([s.face_pressure_complex for s in sets])
        rows = [h for h, s in zip(heads, sets) for _ in range(s.omega.size)]
        meta["face_pressure_complex_headings_deg"] = rows
    if metadata:
        meta.update(metadata)
    cases = [dataclasses.replace(c, equilibrium=None) for s in sets for c in s.cases]
    return LoadCaseSet(mesh=first.mesh, cases=tuple(cases), metadata=meta, reference_point=first.reference_point,
                       omega=omega, face_pressure_complex=pc)


__all__ = ["build_load_cases", "cases_heading", "merge_load_case_sets"]
