"""Nodal distribution: point loads and masses moved to FE mesh nodes, face values averaged at nodes.

:func:`distribute_points` (closed form) and :func:`distribute_lp` (non-negative linear
programme, its fallback) give weights that move a point load to nearby nodes keeping its
sum and first moment, so force and moment (a mass: total and CG) are exact.
:func:`nodal_pressures` averages face values at the nodes.

Imports: numpy, scipy and :mod:`.container`.
"""

from __future__ import annotations

import numpy as np

from .container import TargetMesh


class _NodeHull:
    """The convex hull of the target's nodes, for the points the nodes cannot
    enclose (qhull, computed on first use)."""

    def __init__(self, nodes: np.ndarray):
        self.nodes = nodes
        self._done = False
        self.eq = None
        self.vertices = None

    def outside(self, p: np.ndarray, tol: float) -> bool | None:
        """Whether p lies outside the hull (None: the nodes span no volume)."""
        if not self._done:
            from scipy.spatial import ConvexHull, QhullError

            self._done = True
            try:
                h = ConvexHull(self.nodes)
                self.eq, self.vertices = h.equations, np.asarray(h.vertices)
            except (QhullError, ValueError):  # a flat or degenerate node cloud
                pass
        if self.eq is None:
            return None
        return bool(np.max(self.eq[:, :3] @ p + self.eq[:, 3]) > tol)


def distribute_lp(points: np.ndarray, nodes: np.ndarray, *, k0: int = 16, k_max: int = 2048):
    """Weights that move point loads to mesh nodes preserving sum and first moment.

    For each point p the weights w_j >= 0 on nearby nodes satisfy ``sum w_j = 1`` and
    ``sum w_j (r_j - r_p) = 0`` while minimizing the spread ``sum w_j |r_j - r_p|^2``
    (a small linear programme; candidates are the k nearest nodes, doubled until the
    point lies in their convex hull).  A force F at p moved as ``w_j F`` then keeps
    both its resultant and its moment about any point exactly; a mass m moved as
    ``w_j m`` keeps total mass and first moments (CG) exactly, and raises the second
    moments by the spread.  Points outside the convex hull of all nodes (a deck mass
    above a wetted-hull target) get the non-negative least-squares weights instead,
    which put the point at its projection on that hull, and their first-moment
    error is reported.

    Cost: a point outside the nodes' convex hull is recognised by the hull's
    facet equations (qhull, once) and its least-squares weights are solved over
    the hull's vertices only, the same weights as over every node; doubling k
    up to all nodes, with a linear programme at each step, took minutes on a
    1 M-face target.  Inside the hull, k stops at ``k_max``; beyond it the
    hull's vertices join the candidates, which then enclose the point.

    Returns
    -------
    W : scipy.sparse.csr_matrix (n_points, n_nodes)
    moment_error : (n_points,) float, m: |sum w_j r_j - r_p|
    """
    from scipy.optimize import linprog, nnls
    from scipy.sparse import csr_matrix
    from scipy.spatial import cKDTree

    tree = cKDTree(nodes)
    n = nodes.shape[0]
    hull = _NodeHull(nodes)
    tol = 1e-9 * max(1.0, float(np.ptp(nodes, axis=0).max()))
    b = np.array([1.0, 0.0, 0.0, 0.0])

    def lp(p, nb):
        d = nodes[nb] - p
        res = linprog(np.sum(d * d, axis=1), A_eq=np.vstack([np.ones(nb.size), d.T]), b_eq=b, bounds=(0, None),
                      method="highs")
        return res.x if res.status == 0 else None

    rows, cols, vals = [], [], []
    err = np.zeros(points.shape[0])
    for i, p in enumerate(points):
        k = min(k0, n)
        nb = np.atleast_1d(tree.query(p, k=k)[1])
        w = lp(p, nb)
        out = None if w is not None else hull.outside(p, tol)
        if out:
            nb = hull.vertices
        elif w is None:
            while w is None and k < min(k_max, n):
                k = min(2 * k, n)
                nb = np.atleast_1d(tree.query(p, k=k)[1])
                w = lp(p, nb)
            if w is None and out is False:
                # Inside the hull, but the nearest nodes do not enclose the point
                # (a concave region): with the hull's vertices they do.
                nb = np.union1d(nb, hull.vertices)
                w = lp(p, nb)
        if w is None:
            d = nodes[nb] - p
            scale = 1e3 * max(1.0, float(np.max(np.abs(d))))
            w, _ = nnls(np.vstack([scale * np.ones(nb.size), d.T]), np.array([scale, 0.0, 0.0, 0.0]))
            w = w / w.sum() if w.sum() > 0 else np.full(nb.size, 1.0 / nb.size)
        keep = w > 1e-14
        w = w[keep] / w[keep].sum()
        nb = nb[keep]
        err[i] = float(np.linalg.norm(w @ (nodes[nb] - p)))
        rows.append(np.full(nb.size, i))
        cols.append(nb)
        vals.append(w)
    W = csr_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(points.shape[0], n))
    return W, err


def distribute_points(points: np.ndarray, nodes: np.ndarray, *, k0: int = 24):
    """Weights that move point loads to mesh nodes preserving sum and first moment.

    For each point p the weights on its ``k0`` nearest nodes are the
    minimum-norm solution of ``sum w_j = 1`` and ``sum w_j (r_j - r_p) = 0``
    (closed form, all points at once).  A force F at p moved as ``w_j F`` keeps
    its resultant and its moment about any point exactly; a mass moved as
    ``w_j m`` keeps total mass and CG.  Inside the nodes' cloud the weights are
    positive like an interpolation; for a point outside it (a deck mass above a
    hull-only target) some are negative, which still keeps force and moment
    exact.  Where the nearest nodes do not span 3D (all on one plate), the
    constraints cannot all hold in closed form and those points fall back to
    the non-negative linear programme of :func:`distribute_lp`.

    Returns
    -------
    W : scipy.sparse.csr_matrix (n_points, n_nodes)
    moment_error : (n_points,) float, m: |sum w_j r_j - r_p|
    """
    from scipy.sparse import csr_matrix
    from scipy.spatial import cKDTree

    points = np.asarray(points, dtype=float)
    nodes = np.asarray(nodes, dtype=float)
    n = nodes.shape[0]
    k = int(min(k0, n))
    _, nb = cKDTree(nodes).query(points, k=k)
    nb = nb.reshape(points.shape[0], k)
    d = nodes[nb] - points[:, None, :]  # (m, k, 3)
    D = np.concatenate([np.ones(d.shape[:2] + (1,)), d], axis=2)  # (m, k, 4)
    b = np.array([1.0, 0.0, 0.0, 0.0])
    # w = D pinv(D^T D) b, per point.
    G = np.einsum("mki,mkj->mij", D, D)
    y = np.einsum("mij,j->mi", np.linalg.pinv(G, rcond=1e-12), b)
    w = np.einsum("mki,mi->mk", D, y)
    err = np.linalg.norm(np.einsum("mk,mkc->mc", w, d), axis=1)
    scale = max(1.0, float(np.ptp(nodes, axis=0).max()))
    bad = (np.abs(w.sum(axis=1) - 1.0) > 1e-9) | (err > 1e-9 * scale)
    rows = np.repeat(np.arange(points.shape[0]), k)
    W = csr_matrix((w.ravel(), (rows, nb.ravel())), shape=(points.shape[0], n)).tolil()
    if bad.any() and k < n:
        # Wider neighbourhoods first (cheap), the linear programme last.
        Wk, ek = distribute_points(points[bad], nodes, k0=min(4 * k, n)) if k0 < 96 else (None, None)
        if Wk is not None:
            Wk = Wk.tolil()
            idx = np.nonzero(bad)[0]
            for r, i in enumerate(idx):
                W.rows[i], W.data[i] = Wk.rows[r], Wk.data[r]
            err[idx] = ek
            bad[idx] = False
    if bad.any():
        Wb, eb = distribute_lp(points[bad], nodes)
        Wb = Wb.tolil()
        for r, i in enumerate(np.nonzero(bad)[0]):
            W.rows[i], W.data[i] = Wb.rows[r], Wb.data[r]
        err[bad] = eb
    return W.tocsr(), err


def nodal_pressures(mesh: TargetMesh, face_pressure) -> np.ndarray:
    """Area-weighted average of face values at the nodes: (n_nodes, ...) like the input."""
    p = np.asarray(face_pressure)
    if p.shape[0] != mesh.n_faces:
        raise ValueError(f"face_pressure has {p.shape[0]} rows but the mesh has {mesh.n_faces} faces")
    A = mesh.face_areas
    num = np.zeros((mesh.n_nodes,) + p.shape[1:], dtype=p.dtype)
    den = np.zeros(mesh.n_nodes)
    for _, conn, sl in mesh.iter_blocks():
        for c in range(conn.shape[1]):
            np.add.at(num, conn[:, c], (A[sl] * p[sl].T).T if p.ndim > 1 else A[sl] * p[sl])
            np.add.at(den, conn[:, c], A[sl])
    den = np.where(den > 0, den, 1.0)
    return (num.T / den).T
