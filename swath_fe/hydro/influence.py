"""Panel influence coefficients of the free-surface Green function.

For constant-strength straight panels every part of G is integrated in closed
form along the source panel:

* the Rankine part ln r - ln r1 by the classical segment formulas in the
  panel's local frame (frequency independent, computed once);
* the wave part Re[Hr(Z)] + i Re[Hi(Z)] (see :mod:`.green`) through the
  antiderivatives of the analytic functions Hr, Hi along the panel, where
  Z = (z + eta) + i |y - xi| is linear in the arc length on each side of the
  point where y - xi changes sign.  Since d u(KZ)/dZ = K u(KZ) - 1/Z,
  the antiderivative of u(KZ) is (u(KZ) + ln Z) / K, so one evaluation of u
  per (field point, panel vertex) gives both the potential and its gradient,
  exactly, including the logarithmic behaviour near the waterline.

Per frequency the work is a few elementwise passes over the (field point,
vertex) pairs; everything frequency independent (the arguments Z and their
logarithms, panel direction factors, the split points) is prepared once per
geometry in :class:`WaveInfluence`.

May import numpy and the hydro modules :mod:`.green` and :mod:`.section` only.
"""

from __future__ import annotations

import numpy as np

from .green import ScaledU
from .section import PanelSet


def _seg_F(x, c):
    """Antiderivative of ln sqrt(x^2 + c^2) in x."""
    r2 = x * x + c * c
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = np.where(r2 > 0, 0.5 * x * np.log(r2), 0.0)
        t2 = np.where(c != 0, c * np.arctan(x / np.where(c != 0, c, 1.0)), 0.0)
    return t1 - x + t2


_GL_X, _GL_W = np.polynomial.legendre.leggauss(20)
NEAR_FACTOR = 3.0  # pairs closer than this many panel lengths use the arc


def _arc_pairs(P, nP, src: PanelSet, i, j, reflect: bool):
    """Integrals over the panels' arcs of ln|P - q| and of its two derivatives.

    Each panel j is the parabolic arc through its end points and its apex
    colloc_j (curvature kappa_j); ``reflect`` mirrors the arc in z = 0 (the
    image of the free-surface Green function).  Gauss-Legendre quadrature: the
    pairs given are near but never coincident.

    Returns
    -------
    S : (n_pairs,) float
        int ln|P - q| ds.
    D : (n_pairs,) float or None
        int d/dn_P ln|P - q| ds (field normal nP; None if nP is None).
    K : (n_pairs,) float
        int d/dn_q ln|P - q| ds with n_q the arc's own normal (before any
        reflection; for ``reflect`` it is the derivative with respect to the
        un-reflected source point, as the image term needs).
    """
    c = src.lengths[j]
    t = src.tangents[j]
    nrm = src.normals[j]
    kap = src.curvature[j]
    mid = 0.5 * (src.start[j] + src.end[j])
    x = 0.5 * c[:, None] * _GL_X[None, :]
    off = 0.5 * kap[:, None] * (0.25 * c[:, None] ** 2 - x**2)
    qy = mid[:, None, 0] + x * t[:, None, 0] - off * nrm[:, None, 0]
    qz = mid[:, None, 1] + x * t[:, None, 1] - off * nrm[:, None, 1]
    # n(x) ds = (n - kappa x t) dx on the parabola.
    ny = nrm[:, None, 0] - kap[:, None] * x * t[:, None, 0]
    nz = nrm[:, None, 1] - kap[:, None] * x * t[:, None, 1]
    if reflect:
        qz = -qz
        nz = -nz  # d/d(eta) of the image point is -d/dz
    wgt = 0.5 * c[:, None] * _GL_W[None, :]
    ds = np.sqrt(1.0 + (kap[:, None] * x) ** 2) * wgt
    dy = P[i, 0, None] - qy
    dz = P[i, 1, None] - qz
    r2 = dy * dy + dz * dz
    S = np.sum(0.5 * np.log(r2) * ds, axis=1)
    D = np.sum((dy * nP[i, 0, None] + dz * nP[i, 1, None]) / r2 * ds, axis=1) if nP is not None else None
    K = -np.sum((dy * ny + dz * nz) / r2 * wgt, axis=1)
    return S, D, K


def _chord_part(P, nc, a, tt, L, self_diag, nq):
    """Closed-form chord integrals; see :func:`rankine`.  ``nq``: complex
    normals of the source panels for the double layer (None: skip)."""
    loc = (P[:, None] - a[None, :]) / tt[None, :]
    X, C = loc.real, loc.imag
    S = _seg_F(X, C) - _seg_F(X - L[None, :], C)
    if nc is None and nq is None:
        return S, None, None
    r2a = X * X + C * C
    r2b = (X - L) ** 2 + C * C
    with np.errstate(divide="ignore", invalid="ignore"):
        dX = 0.5 * np.log(r2a / r2b)
    ang = np.angle((X - L + 1j * C) / (X + 1j * C))
    if self_diag:
        ii = np.arange(P.size)
        dX[ii, ii] = 0.0
        ang[ii, ii] = 0.0
    grad = (dX + 1j * ang) * tt[None, :]  # complex gradient (d/dy + i d/dz) of int ln r ds
    D = np.real(nc[:, None] * np.conj(grad)) if nc is not None else None
    # d/dn_q ln|P - q| = -n_q . grad_P ln|P - q|.
    K = -np.real(nq[None, :] * np.conj(grad)) if nq is not None else None
    return S, D, K


def rankine(field: np.ndarray, normals: np.ndarray | None, src: PanelSet, *, self_diag: bool, double_layer=False):
    """Integrals over each source panel of ln r - ln r1 and of its derivatives.

    Far from the field point the panels are their chords (closed forms); near
    it (within ``NEAR_FACTOR`` panel lengths) they are arcs through the
    collocation point (quadrature), and the self-influence of a curved panel
    is the principal value -kappa L / 2 (plus the jump for the adjoint).

    Parameters
    ----------
    field : (m, 2) float, m
        Field points (y, z).
    normals : (m, 2) float or None
        Unit normals at the field points for the adjoint derivative D
        (None: skip it).
    src : PanelSet
        Source panels (n).
    self_diag : bool
        The field points are the collocation points of ``src`` (m == n): the
        diagonal of D is the fluid-side limit (normals into the body, fluid on
        the other side), -pi - kappa L / 2; the diagonal of K is the principal
        value -kappa L / 2 (the jump belongs to the integral equation).
    double_layer : bool
        Also return K, the integral of d/dn_q (ln r - ln r1), with n_q the
        source panel's normal (into the body).

    Returns
    -------
    S : (m, n) float
        int ln(r / r1) ds, m.
    D : (m, n) float or None
        d/dn_P of S (dimensionless).
    K : (m, n) float or None (only if ``double_layer``)
    """
    P = field[:, 0] + 1j * field[:, 1]
    qa = src.start[:, 0] + 1j * src.start[:, 1]
    t = src.tangents[:, 0] + 1j * src.tangents[:, 1]
    L = src.lengths
    nc = normals[:, 0] + 1j * normals[:, 1] if normals is not None else None
    nq = src.normals[:, 0] + 1j * src.normals[:, 1] if double_layer else None
    S1, D1, K1 = _chord_part(P, nc, qa, t, L, self_diag, nq)
    # Image ln|P - conj(q)|: its q-normal derivative uses the reflected normal.
    S2, D2, K2 = _chord_part(P, nc, np.conj(qa), np.conj(t), L, False, np.conj(nq) if nq is not None else None)
    curved = src.curvature != 0
    if curved.any():
        mids = 0.5 * (src.start + src.end)
        for reflect, Sx, Dx, Kx in ((False, S1, D1, K1), (True, S2, D2, K2)):
            mref = mids * np.array([1.0, -1.0]) if reflect else mids
            dist = np.hypot(field[:, None, 0] - mref[None, :, 0], field[:, None, 1] - mref[None, :, 1])
            near = (dist < NEAR_FACTOR * L[None, :]) & curved[None, :]
            if self_diag and not reflect:
                np.fill_diagonal(near, False)
            i, j = np.nonzero(near)
            if i.size:
                s_arc, d_arc, k_arc = _arc_pairs(field, normals, src, i, j, reflect)
                Sx[i, j] = s_arc
                if Dx is not None:
                    Dx[i, j] = d_arc
                if Kx is not None:
                    Kx[i, j] = k_arc
    if self_diag:
        ii = np.arange(P.size)
        # Self potential: the arc is flat to second order about its apex.
        S1[ii, ii] = L * (np.log(0.5 * L) - 1.0)
        if D1 is not None:
            D1[ii, ii] = -np.pi - 0.5 * src.curvature * L
        if K1 is not None:
            K1[ii, ii] = -0.5 * src.curvature * L
    S = S1 - S2
    D = D1 - D2 if D1 is not None else None
    if double_layer:
        return S, D, K1 - K2
    return S, D


class WaveInfluence:
    """Frequency-dependent (wave) part of the influence coefficients.

    Built once per (field points, source panels) geometry; :meth:`evaluate`
    then costs one u-evaluation per (field point, panel vertex) pair plus one
    per pair whose panel straddles the field point's y.

    What does not depend on the frequency is done here once: the arguments
    Z, their logarithms and Taylor-lattice angles (:class:`.green.ScaledU`),
    the direction factors of each panel end.  Per frequency, exp(K Z) is
    separable, exp(K (z + eta)) exp(+-i K (y - xi)) with the sign of y - xi,
    so it costs one exponential per field point and per vertex and an outer
    product instead of a complex exponential per pair.

    Parameters
    ----------
    field : (m, 2) float, m
        Field points.
    src : PanelSet
        Source panels (n).
    field_normals : (m_grad, 2) float, optional
        Normals of the first m_grad field points, for the adjoint derivative D
        (source formulation).
    n_double : int, default 0
        The first ``n_double`` source panels also get the double-layer kernel
        K (derivative along the source panel's normal; potential formulation).
    """

    def __init__(self, field: np.ndarray, src: PanelSet, *, field_normals=None, n_double: int = 0):
        self.m = field.shape[0]
        self.mg = 0 if field_normals is None else field_normals.shape[0]
        self.n = src.n
        self.nk = int(n_double)
        # Unique vertices: panels that join end-to-start share one.
        verts = np.concatenate([src.start, src.end])
        key = np.round(verts / (1e-12 + np.abs(verts).max()), 12)
        _, first, inv = np.unique(key, axis=0, return_index=True, return_inverse=True)
        inv = inv.ravel()
        self.verts = verts[first]
        nv = self.verts.shape[0]
        self.ia = inv[: src.n]
        self.ib = inv[src.n :]
        tan = src.tangents
        Yv = field[:, 0:1] - self.verts[None, :, 0]
        self.Zv = (field[:, 1:2] + self.verts[None, :, 1]) + 1j * np.abs(Yv)
        # exp(K Z) = exp(K (z + i y)) exp(K (eta - i xi)), conjugated where y < xi.
        self._pf = field[:, 1] + 1j * field[:, 0]
        self._qv = self.verts[:, 1] - 1j * self.verts[:, 0]
        self._neg = Yv < 0
        Ya, Yb = Yv[:, self.ia], Yv[:, self.ib]
        sa = np.sign(Ya)
        sb = np.sign(Yb)
        sa = np.where(sa == 0, sb, sa)
        sb = np.where(sb == 0, sa, sb)
        sa = np.where(sa == 0, 1.0, sa)
        sb = np.where(sb == 0, 1.0, sb)
        # 1/d for each side: d = dZ/ds = t_eta - i sigma t_xi (|d| = 1).
        ca = 1.0 / (tan[None, :, 1] - 1j * sa * tan[None, :, 0])
        cb = 1.0 / (tan[None, :, 1] - 1j * sb * tan[None, :, 0])
        self.cb = cb
        if self.mg:
            nrm = field_normals
            # d/dn_P Re H(Z) = Re[(n_z + i sigma n_y) H'(Z)].
            ga = (nrm[:, 1:2] + 1j * sa[: self.mg] * nrm[:, 0:1]) * ca[: self.mg]
            self.gb = (nrm[:, 1:2] + 1j * sb[: self.mg] * nrm[:, 0:1]) * cb[: self.mg]
        if self.nk:
            nq = src.normals[: self.nk]
            k = slice(0, self.nk)
            # d/dn_q Re H(Z) = Re[(n_eta - i sigma n_xi) H'(Z)].
            ka = (nq[None, :, 1] - 1j * sa[:, k] * nq[None, :, 0]) * ca[:, k]
            self.kb = (nq[None, :, 1] - 1j * sb[:, k] * nq[None, :, 0]) * cb[:, k]
        # Pairs whose panel straddles y = y_P: the factors differ between the
        # panel's ends.  The dense part uses the b-end factor for the whole
        # panel, (F_b - F_a) c_b; the split pairs add (F_a - F_s)(c_b - c_a)
        # with F_s the antiderivative at the split point.
        split = sa != sb
        i, j = np.nonzero(split)
        self.split_idx = (i, j)
        self._split_a = i * nv + self.ia[j]  # flat (field, vertex) index of the a-end
        frac = Ya[i, j] / (Ya[i, j] - Yb[i, j])
        eta_s = src.start[j, 1] + frac * (src.end[j, 1] - src.start[j, 1])
        self.Zs = (field[i, 1] + eta_s) + 0j
        # One u-evaluation pass for the vertices and the split points.
        self._u = ScaledU(np.concatenate([self.Zv.ravel(), self.Zs]))
        # Flat (field, vertex) indices of each pair's panel ends.
        rows = np.arange(self.m)[:, None] * nv
        self._fa = rows + self.ia[None, :]
        self._fb = rows + self.ib[None, :]
        # The potential needs V = u + ln Z = U + lnZ0 (ScaledU): the ln Z part
        # of its panel differences is frequency independent.
        lnZ0 = self._u.lnZ0
        self._dlnz = ((lnZ0[self._fb] - lnZ0[self._fa]) * cb).real
        self._dlnz_s = lnZ0[self._split_a] - lnZ0[self.m * nv:]
        self.dc_s = cb[i, j] - ca[i, j]
        gmask = i < self.mg
        self._gmask = gmask
        self.split_g = (i[gmask], j[gmask])
        if self.mg:
            self.dg_s = self.gb[i[gmask], j[gmask]] - ga[i[gmask], j[gmask]]
        kmask = j < self.nk
        self._kmask = kmask
        self.split_k = (i[kmask], j[kmask])
        if self.nk:
            self.dk_s = self.kb[i[kmask], j[kmask]] - ka[i[kmask], j[kmask]]

    def _exp(self, K):
        """(n_k, m, n_verts) complex: exp(K Z) at every (field point, vertex)."""
        Kc = K[:, None]
        E = np.exp(Kc * self._pf)[:, :, None] * np.exp(Kc * self._qv)[:, None, :]
        np.negative(E.imag, where=self._neg[None], out=E.imag)
        return E

    def evaluate(self, K):
        """Wave parts of the influence matrices at wavenumber(s) K (1/m).

        Several wavenumbers are evaluated in one pass (a leading axis), which
        amortizes numpy's per-call overhead over the small matrices of strip
        sections; :meth:`chunk_size` bounds the memory.

        Parameters
        ----------
        K : float or (n_k,) float array, 1/m

        Returns
        -------
        S : (m, n) complex, m  (or (n_k, m, n) for an array K)
            Potential (single layer).
        D : (m_grad, n) complex or None  (same leading axis)
            Adjoint normal derivative at the first m_grad field points.
        Kd : (m, n_double) complex or None  (same leading axis)
            Double layer of the first n_double source panels.
        """
        scalar = np.ndim(K) == 0
        Kb = np.atleast_1d(np.asarray(K, dtype=float))
        step = self.chunk_size()
        if Kb.size <= step:
            S, D, Kd = self._evaluate(Kb)
        else:
            # Sub-batches small enough for the temporaries to stay in cache
            # (larger batches are several times slower per element).
            S, D, Kd = self._evaluate(Kb[:step])
            out = [(np.empty((Kb.size,) + a.shape[1:], dtype=a.dtype) if a is not None else None) for a in (S, D, Kd)]
            for o, a in zip(out, (S, D, Kd)):
                if o is not None:
                    o[:step] = a
            for a in range(step, Kb.size, step):
                for o, x in zip(out, self._evaluate(Kb[a:a + step])):
                    if o is not None:
                        o[a:a + step] = x
            S, D, Kd = out
        if scalar:
            return S[0], (None if D is None else D[0]), (None if Kd is None else Kd[0])
        return S, D, Kd

    def _evaluate(self, Kb):
        nK = Kb.size
        Kc = Kb[:, None, None]
        E = self._exp(Kb)
        nz = self.m * self.verts.shape[0]
        Ef = E.reshape(nK, nz)
        Es = np.exp(Kb[:, None] * self.Zs.real)
        U = self._u(Kb, E=np.concatenate([Ef, Es], axis=1))
        # Potential: the antiderivatives of Hr/K and Hi/K are
        # (-2 V - 2 pi i E) / K and -2 pi E / K (V = u + ln Z), so with the
        # direction factor c of the panel (see __init__)
        # S = -2/K Re[(V_b - V_a) c] - (2 pi i / K) (E_b - E_a) c.
        dE = np.take(Ef, self._fb, axis=1)
        dE -= np.take(Ef, self._fa, axis=1)
        dU = np.take(U, self._fb, axis=1)
        dU -= np.take(U, self._fa, axis=1)
        S = (dE * self.cb) * (-2j * np.pi / Kc)
        S += (-2.0 / Kc) * ((dU * self.cb).real + self._dlnz)
        # Derivatives: Hr = -2 U - 2 pi i E and Hi = -2 pi E themselves,
        # Re[Hr f] + i Re[Hi f] = -2 Re[U f] - 2 pi i E f.
        D = Kd = None
        mg, nk = self.mg, self.nk
        if mg:
            D = (-2.0 * (dU[:, :mg, :] * self.gb).real) - 2j * np.pi * (dE[:, :mg, :] * self.gb)
        if nk:
            Kd = (-2.0 * (dU[:, :, :nk] * self.kb).real) - 2j * np.pi * (dE[:, :, :nk] * self.kb)
        if self.Zs.size:
            i, j = self.split_idx
            Us = U[:, nz:]
            Ea = Ef[:, self._split_a]
            dUs = U[:, self._split_a] - Us
            dEs = Ea - Es
            S[:, i, j] += (-2.0 / Kb[:, None]) * ((dUs + self._dlnz_s) * self.dc_s).real \
                - (2j * np.pi / Kb[:, None]) * (dEs * self.dc_s)
            for M_, mask, (ii, jj), jump in ((D, self._gmask, self.split_g, getattr(self, "dg_s", None)),
                                             (Kd, self._kmask, self.split_k, getattr(self, "dk_s", None))):
                if M_ is None or not mask.any():
                    continue
                M_[:, ii, jj] += -2.0 * (dUs[:, mask] * jump).real - 2j * np.pi * (dEs[:, mask] * jump)
        return S, D, Kd

    def chunk_size(self, max_elements: int = 25_000) -> int:
        """Wavenumbers per :meth:`evaluate` call that keep each batched
        (n_k, m, n) array below ``max_elements`` entries."""
        return max(1, int(max_elements // max(1, self.m * max(self.n, self.verts.shape[0]))))
