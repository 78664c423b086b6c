"""Helpers shared by the FE-deck exporters (CalculiX, Abaqus, Nastran, ANSYS, Code_Aster):
model checks, supports, sections, material, and the documentation of their common options.

Before a solver deck is written, :func:`plan_supports` checks the model: it counts
the connected components of the shell mesh (faces sharing a node belong to one
component) and gives EACH component its own statically determinate 3-2-1 support.
Supports that restrain only the assembly as a whole leave every other component a
rigid-body mechanism: CalculiX's SPOOLES then factors the singular matrix without a
word and prints reactions and displacements that mean nothing.  When a component
cannot be supported (fewer than three non-collinear nodes, or user-given support
nodes that miss it) the exporter refuses with an error naming the components.

May import numpy, scipy and :mod:`swath_fe.loadcases.container` only.
"""

from __future__ import annotations

import itertools
import logging
import weakref
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

import numpy as np

from swath_fe.loadcases.container import LoadCaseSet, TargetMesh

LOG = logging.getLogger(__name__)

#: Default shell material: structural steel, SI units.
STEEL: Mapping[str, float] = {"E": 2.1e11, "nu": 0.3, "rho": 7850.0}
#: Thickness used when the mesh carries none (m).
DEFAULT_THICKNESS = 0.01
#: Relative tolerance for grouping equal thicknesses into one section.
THICKNESS_RTOL = 1e-9
#: Name of the element component / group of the faces loaded in some case (ANSYS,
#: Code_Aster) and of the node component / group of the support nodes.
LOADED = "LOADED"
SUPPORTS = "SUPPORTS"

#: The ``Options`` entries every FE deck exporter shares (numpydoc, indented as in a
#: class docstring); :func:`document_deck_options` puts them in place of
#: ``{deck_options}``.
DECK_OPTIONS_DOC = """\
    thickness : float, m, optional
        Shell thickness for every element (default: the mesh's, else 0.01 m).
    material : dict, optional
        Overrides of ``E`` (Pa), ``nu``, ``rho`` (kg/m^3); default steel.
    supports : (3 k,) int, optional
        0-based node indices of the 3-2-1 supports, three per connected component
        (default: chosen automatically per component, :func:`swath_fe_plugins.fe_decks.plan_supports`).
    multi_component : {'support', 'refuse'}
        A mesh of several unconnected parts: support each one determinately
        (default) or refuse with an error naming them."""


def document_deck_options(cls):
    """Class decorator: the class docstring's line ``{deck_options}`` becomes
    :data:`DECK_OPTIONS_DOC` (so the shared options are documented once)."""
    doc = cls.__doc__ or ""
    if "    {deck_options}" not in doc:
        raise ValueError(f"{cls.__qualname__}: the docstring has no '{{deck_options}}' line")
    cls.__doc__ = doc.replace("    {deck_options}", DECK_OPTIONS_DOC)
    return cls


# Messages already warned about, per mesh or case set: every deck exporter calls the
# same checks on the same model, and a run that writes five decks must not print the
# same warning five times.
_WARNED: "weakref.WeakKeyDictionary[Any, set[str]]" = weakref.WeakKeyDictionary()


def warn_once(owner: Any, message: str, *, logger: logging.Logger | None = None) -> None:
    """Log ``message`` as a warning the first time for ``owner``, at INFO level after that.

    Parameters
    ----------
    owner : TargetMesh or LoadCaseSet
        The object the warning is about (held weakly): the deck exporters of one
        export share it, so the warning is printed once, not once per deck.
    message : str
    logger : logging.Logger, optional
        Default this module's.
    """
    log = logger or LOG
    seen = _WARNED.setdefault(owner, set())
    if message in seen:
        log.info("%s (warned above)", message)
        return
    seen.add(message)
    log.warning("%s", message)


@dataclass(frozen=True)
class Supports:
    """Statically determinate 3-2-1 supports.

    Attributes
    ----------
    nodes : (3,) int
        0-based node indices A, B, C.
    dofs : tuple of tuple of int
        Constrained translational DOFs (1 = x, 2 = y, 3 = z) at A (all three),
        B (two) and C (one).
    loaded : bool
        True when no unloaded nodes could be found, so a support carries load; the
        solver's printed reaction (ccx's RF) then includes the load at those nodes.
    condition : float
        Smallest singular value of the dimensionless 6 x 6 rigid-body constraint
        matrix (0 = mechanism); larger is better conditioned.
    """

    nodes: tuple[int, int, int]
    dofs: tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...]]
    loaded: bool
    condition: float


@dataclass(frozen=True)
class Component:
    """One connected part of the shell mesh.

    Attributes
    ----------
    index : int
        0-based, in order of the smallest element id.
    faces : (k,) int
        Global face indices.
    nodes : (m,) int
        0-based node indices of those faces.
    """

    index: int
    faces: np.ndarray
    nodes: np.ndarray

    def describe(self, mesh: TargetMesh) -> str:
        """One-phrase description naming the component: size, element ids, extent (m)."""
        eid = np.asarray(mesh.element_ids)[self.faces]
        lo, hi = mesh.points[self.nodes].min(axis=0), mesh.points[self.nodes].max(axis=0)
        box = ", ".join(f"{a} {l:.3g}..{h:.3g}" for a, l, h in zip("xyz", lo, hi))
        return (f"component {self.index + 1}: {self.faces.size} elements (ids {int(eid.min())}..{int(eid.max())}), "
                f"{self.nodes.size} nodes, {box} m")


def connected_components(mesh: TargetMesh) -> list[Component]:
    """Connected components of the mesh: faces that share a node are connected.

    Returns
    -------
    list of Component
        Ordered by their smallest element id.  Nodes used by no face belong to none.
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components as _cc

    rows, cols = [], []
    for _, conn, _sl in mesh.iter_blocks():
        k = conn.shape[1]
        for c in range(k):
            rows.append(conn[:, c])
            cols.append(conn[:, (c + 1) % k])
    r, c = np.concatenate(rows), np.concatenate(cols)
    n = mesh.n_nodes
    graph = coo_matrix((np.ones(r.size, dtype=np.int8), (r, c)), shape=(n, n))
    _, label = _cc(graph, directed=False)
    face_label = np.empty(mesh.n_faces, dtype=np.int64)
    used = np.zeros(n, dtype=bool)
    for _, conn, sl in mesh.iter_blocks():
        face_label[sl] = label[conn[:, 0]]
        used[conn.ravel()] = True
    eid = np.asarray(mesh.element_ids)
    face_order = np.argsort(face_label, kind="stable")
    face_bounds = np.searchsorted(face_label[face_order], np.unique(face_label))
    face_groups = np.split(face_order, face_bounds[1:])
    node_ids = np.flatnonzero(used)
    node_order = node_ids[np.argsort(label[node_ids], kind="stable")]
    node_groups = np.split(node_order, np.searchsorted(label[node_order], np.unique(face_label))[1:])
    comps = [(int(eid[f].min()), f, nd) for f, nd in zip(face_groups, node_groups)]
    comps.sort(key=lambda t: t[0])
    return [Component(index=i, faces=f, nodes=nd) for i, (_, f, nd) in enumerate(comps)]


def loaded_nodes(case_set: LoadCaseSet) -> np.ndarray:
    """(n_nodes,) bool: nodes touched by a nonzero pressure or force in any case."""
    mesh = case_set.mesh
    loaded = np.zeros(mesh.n_nodes, dtype=bool)
    for case in case_set.cases:
        for _, conn, sl in mesh.iter_blocks():
            hit = case.face_pressure[sl] != 0.0
            loaded[conn[hit].ravel()] = True
        loaded |= np.any(case.nodal_force != 0.0, axis=1)
    return loaded


def loaded_faces(case_set: LoadCaseSet) -> np.ndarray:
    """(k,) int, sorted global face indices with a nonzero pressure in some case.

    The decks that name the loaded faces (one surface or group per face) use them;
    when no face is loaded, face 0 stands in, so an "all pressures off" card still
    has a target.
    """
    hit = np.zeros(case_set.mesh.n_faces, dtype=bool)
    for case in case_set.cases:
        hit |= np.asarray(case.face_pressure) != 0.0
    faces = np.flatnonzero(hit)
    return faces if faces.size else np.array([0], dtype=np.int64)


def _constraint_matrix(points: np.ndarray, nodes: Sequence[int], dofs: Sequence[Sequence[int]], scale: float) -> np.ndarray:
    # Row of a constraint (node at r, direction e) acting on a rigid motion
    # u = t + theta x r:  e.t + (r x e).theta ; r is made dimensionless by `scale`.
    centre = points[list(nodes)].mean(axis=0)
    rows = []
    for node, node_dofs in zip(nodes, dofs):
        r = (points[node] - centre) / scale
        for d in node_dofs:
            e = np.zeros(3)
            e[d - 1] = 1.0
            rows.append(np.concatenate([e, np.cross(r, e)]))
    return np.array(rows)


def choose_supports(case_set: LoadCaseSet, *, nodes: Sequence[int] | None = None,
                    among: np.ndarray | None = None, loaded: np.ndarray | None = None) -> Supports:
    """Pick 3-2-1 supports: three far-apart, non-collinear nodes, unloaded if possible.

    Parameters
    ----------
    case_set : LoadCaseSet
    nodes : (3,) int, optional
        0-based node indices to use instead of the automatic choice.
    among : (m,) int, optional
        Candidate nodes (one connected component, see :func:`plan_supports`);
        default every node.
    loaded : (n_nodes,) bool, optional
        Precomputed :func:`loaded_nodes`.

    Returns
    -------
    Supports
        The DOF assignment is the best-conditioned of the nine ways to give B two and
        C one global direction.

    Raises
    ------
    ValueError
        If the candidate nodes are collinear (no determinate support exists).
    """
    mesh = case_set.mesh
    pts = mesh.points
    loaded = loaded_nodes(case_set) if loaded is None else loaded
    pool = np.arange(mesh.n_nodes) if among is None else np.asarray(among, dtype=np.int64)
    if nodes is not None:
        abc = tuple(int(n) for n in nodes)
        if len(abc) != 3 or len(set(abc)) != 3:
            raise ValueError(f"support nodes must be three distinct node indices, got {nodes!r}")
        is_loaded = bool(loaded[list(abc)].any())
    else:
        cand = pool[~loaded[pool]]
        is_loaded = False
        if len(cand) < 3 or _collinear(pts[cand]):
            where = "" if among is None else f" in the component of node {int(pool[0])}"
            warn_once(case_set, f"no three non-collinear unloaded nodes{where}: supports will carry load, and the "
                                "solver's printed reactions (RF) will include the load at those nodes")
            cand = pool
            is_loaded = True
            if len(cand) < 3 or _collinear(pts[cand]):
                raise ValueError(f"the {len(cand)} nodes are collinear: no statically determinate 3-2-1 support")
        c = pts[cand]
        a = cand[np.argmax(np.linalg.norm(c - c.mean(axis=0), axis=1))]
        b = cand[np.argmax(np.linalg.norm(c - pts[a], axis=1))]
        ab = pts[b] - pts[a]
        area = np.linalg.norm(np.cross(c - pts[a], ab), axis=1)
        cc = cand[np.argmax(area)]
        abc = (int(a), int(b), int(cc))
    scale = max(float(np.ptp(pts[list(abc)], axis=0).max()), np.finfo(float).tiny)
    best = None
    for pair, single in itertools.product(((1, 2), (1, 3), (2, 3)), (1, 2, 3)):
        dofs = ((1, 2, 3), pair, (single,))
        sv = np.linalg.svd(_constraint_matrix(pts, abc, dofs, scale), compute_uv=False).min()
        if best is None or sv > best[0] + 1e-12:
            best = (sv, dofs)
    assert best is not None
    if best[0] < 1e-6:
        raise ValueError(f"support nodes {abc} are (nearly) collinear: no statically determinate 3-2-1 support")
    return Supports(nodes=abc, dofs=best[1], loaded=is_loaded, condition=float(best[0]))


@dataclass(frozen=True)
class SupportPlan:
    """Supports of every connected component of a deck's model.

    Attributes
    ----------
    components : tuple of Component
    supports : tuple of Supports
        One statically determinate 3-2-1 set per component, same order.
    loads_at_supports : dict
        ``{case name: (3,) N}``: the load applied at the support nodes in that case.
        ccx's ``RF`` of a node is its internal force, so the printed reaction total
        includes this load; the true reaction is ``RF - loads_at_supports``.  Nodal
        forces count exactly, the pressure of the elements around a loaded support
        node as an equal-share estimate.  Zero when every support node is unloaded
        (the automatic choice whenever three non-collinear unloaded nodes exist).
    """

    components: tuple
    supports: tuple
    loads_at_supports: dict

    @property
    def nodes(self) -> list[int]:
        """0-based support nodes of every component, in order."""
        return [n for s in self.supports for n in s.nodes]

    @property
    def loaded(self) -> bool:
        """True if any support node carries load."""
        return any(s.loaded for s in self.supports)

    def summary(self, mesh: TargetMesh) -> dict[str, Any]:
        """Plain-JSON description for decks and manifests (external node ids)."""
        nid = np.asarray(mesh.node_ids)
        return {
            "n_components": len(self.components),
            "components": [{"elements": int(c.faces.size), "nodes": int(c.nodes.size),
                            "support_nodes": [int(nid[n]) for n in s.nodes],
                            "support_dofs": [list(d) for d in s.dofs], "loaded": bool(s.loaded),
                            "condition": float(s.condition)}
                           for c, s in zip(self.components, self.supports)],
            "loads_at_support_nodes_N": {k: np.asarray(v).tolist() for k, v in self.loads_at_supports.items()},
        }


def plan_supports(case_set: LoadCaseSet, *, nodes: Sequence[int] | None = None,
                  multi_component: str = "support", exporter: str = "deck") -> SupportPlan:
    """Check the model and support each connected component statically determinately.

    Parameters
    ----------
    case_set : LoadCaseSet
    nodes : sequence of int, optional
        0-based support nodes given by the user: three per component, in component
        order (:func:`connected_components`), each triple inside its component.
    multi_component : {'support', 'refuse'}
        With more than one component: give each its own 3-2-1 supports (default),
        or refuse with an error naming them (for users who expect one connected
        structure and want to hear when it is not).
    exporter : str
        Name used in error messages.

    Returns
    -------
    SupportPlan

    Raises
    ------
    ValueError
        A component cannot be supported determinately, the user's nodes do not give
        three per component, or ``multi_component='refuse'`` and the model has more
        than one component.  The message names the components.
    """
    if multi_component not in ("support", "refuse"):
        raise ValueError(f"{exporter}: multi_component must be 'support' or 'refuse', got {multi_component!r}")
    mesh = case_set.mesh
    comps = connected_components(mesh)
    names = "; ".join(c.describe(mesh) for c in comps)
    if len(comps) > 1 and multi_component == "refuse":
        raise ValueError(f"{exporter}: the model has {len(comps)} unconnected parts, each a rigid-body mechanism "
                         f"under one set of supports ({names}); connect them (e.g. model the cross deck) "
                         "or let the exporter support each part (multi_component='support')")
    loaded = loaded_nodes(case_set)
    # Loads on nodes no element uses have no stiffness to go to.
    used = np.zeros(mesh.n_nodes, dtype=bool)
    for c in comps:
        used[c.nodes] = True
    if np.any(loaded & ~used):
        bad = np.asarray(mesh.node_ids)[np.flatnonzero(loaded & ~used)[:5]].tolist()
        raise ValueError(f"{exporter}: nodal forces on nodes that no element uses (first node ids {bad}): "
                         "the solver has no stiffness there")
    if nodes is not None:
        given = [int(n) for n in nodes]
        if len(given) != 3 * len(comps):
            raise ValueError(f"{exporter}: supports must give 3 nodes per connected component, "
                             f"{3 * len(comps)} in all; got {len(given)} for {len(comps)} component(s) ({names})")
    supports = []
    for k, comp in enumerate(comps):
        try:
            if nodes is not None:
                triple = given[3 * k:3 * k + 3]
                outside = [n for n in triple if not np.isin(n, comp.nodes)]
                if outside:
                    raise ValueError(f"support nodes {outside} are not in this component")
                supports.append(choose_supports(case_set, nodes=triple, loaded=loaded))
            else:
                supports.append(choose_supports(case_set, among=comp.nodes, loaded=loaded))
        except ValueError as exc:
            raise ValueError(f"{exporter}: cannot support {comp.describe(mesh)} statically determinately: {exc}") from None
    # ccx's RF at a support node is the internal nodal force at each of its DOFs, so
    # the printed "reaction" of a loaded support node includes the load applied at
    # that node (all three directions): record it, so that reaction = RF - this.
    # Nodal forces count exactly, the pressure of the elements around the node as an
    # equal-share lumped estimate; zero when the supports sit on unloaded nodes.
    sup_nodes = sorted({n for s in supports if s.loaded for n in s.nodes})
    share = []
    if sup_nodes:
        va = mesh.face_vector_areas
        for _, conn, sl in mesh.iter_blocks():
            for node in sup_nodes:
                hit = np.flatnonzero((conn == node).any(axis=1))
                share.append((sl.start + hit, 1.0 / conn.shape[1]))
    at_supports: dict[str, np.ndarray] = {}
    for case in case_set.cases:
        tot = np.asarray(case.nodal_force)[sup_nodes].sum(axis=0) if sup_nodes else np.zeros(3)
        for faces, w in share:
            tot = tot + w * (-case.face_pressure[faces, None] * va[faces]).sum(axis=0)
        at_supports[case.name] = tot
    if any(s.loaded for s in supports):
        warn_once(case_set, "support nodes carry load; a solver's printed reaction there (ccx's RF) includes that "
                            "load (the CalculiX and Abaqus deck headers record it per case: reaction = RF - load)")
    if len(comps) > 1:
        LOG.info("%s: %d connected components, each on its own 3-2-1 supports (%s)", exporter, len(comps), names)
    return SupportPlan(components=tuple(comps), supports=tuple(supports), loads_at_supports=at_supports)


def _collinear(c: np.ndarray) -> bool:
    if len(c) < 3:
        return True
    centred = c - c.mean(axis=0)
    sv = np.linalg.svd(centred, compute_uv=False)
    return bool(sv[1] <= 1e-9 * max(sv[0], np.finfo(float).tiny))


def thickness_groups(mesh: TargetMesh, *, thickness: float | None) -> list[tuple[float, np.ndarray]]:
    """Group faces by shell thickness: ``[(t in m, (k,) global face indices), ...]``.

    ``thickness`` (m) overrides the mesh's own; without either, DEFAULT_THICKNESS is
    used with a warning, since the loads do not depend on it but the stresses do.
    """
    if thickness is not None:
        if not thickness > 0:
            raise ValueError(f"thickness must be positive, got {thickness!r} m")
        return [(float(thickness), np.arange(mesh.n_faces))]
    if mesh.thickness is None:
        warn_once(mesh, f"mesh has no shell thickness; the decks use {DEFAULT_THICKNESS:g} m for every element")
        return [(DEFAULT_THICKNESS, np.arange(mesh.n_faces))]
    t = mesh.thickness
    order = np.argsort(t, kind="stable")
    groups: list[tuple[float, list[int]]] = []
    for i in order:
        if groups and abs(t[i] - groups[-1][0]) <= THICKNESS_RTOL * groups[-1][0]:
            groups[-1][1].append(int(i))
        else:
            groups.append((float(t[i]), [int(i)]))
    return [(ti, np.sort(np.array(idx))) for ti, idx in groups]


def material(case_set: LoadCaseSet, overrides: Mapping[str, Any] | None) -> dict[str, float]:
    """Material constants: steel defaults, the mesh's density, then user overrides."""
    mat = dict(STEEL)
    if case_set.mesh.density is not None:
        mat["rho"] = float(case_set.mesh.density)
    for k, v in dict(overrides or {}).items():
        if k not in STEEL:
            raise TypeError(f"unknown material constant {k!r}; known: {sorted(STEEL)}")
        mat[k] = float(v)
    return mat
