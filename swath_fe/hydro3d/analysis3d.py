"""Motions and free-body cut loads from a backend's panel pressures.

The same physics as :mod:`swath_fe.motions` and :mod:`swath_fe.cut_loads`, read
from a :class:`~swath_fe.hydro3d.backend.HydroResult` instead of strip
sections, so a 3D panel solution feeds the same cuts, source split, result
objects (:class:`~swath_fe.motions.Motions`, :class:`~swath_fe.cut_loads.CutLoads`)
and everything that consumes them (statistics, report, load cases):

* mass: the strip mass model's elements (:class:`swath_fe.mass.ShipMass`;
  hull lump, strut line, deck line per station, times the strip width),
  moving with the local sway xi2 + x xi6, heave xi3 - x xi5 and roll xi4;
  pitch and yaw inertia from the ship's radii of gyration;
* gravity in body axes: -g xi4 in y and g xi5 in x per unit mass;
* hydrostatic pressure -rho g (xi3 + y xi4 - x xi5) on the panels, integrated
  exactly on the backend's hydrostatic quadrature (so the longitudinal
  normals of the 3D mesh give the pitch restoring that strips lack);
* dynamic pressures of the incident, diffracted and five radiation
  potentials on the panels (collocation points, areas, normals).

Equations of motion (modes 2..6): [-w^2 (M + A) - i w B + C] xi = F, with
C = G - H.  The cut loads are then exactly balanced: the P and Q free bodies
agree to round-off (a test), as in the strip model.

Viscous roll damping (:func:`damp_roll_3d`): potential flow leaves the roll
resonance almost undamped, so the strip model's cross-flow drag model of
:mod:`swath_fe.roll_damping` is applied to the 3D panels: the drag pressure
i w beta |n4| n4 xi4 (n4 = y n3 - z n2 of each panel's unit normal) on every
panel, B2 = (1/4) rho C_D sum |n4|^3 dA over the wetted surface (the strip
model's sum dx oint |n4|^3 dl, which it equals on strip panels), linearised
per frequency on the 3D roll amplitude at the reference wave amplitude
(:func:`swath_fe.roll_damping.linearise_regular`).  It is added to the roll
radiation pressure and to the damping matrix, so the motions, the cut loads
(still balanced) and the pressure mapped onto an FE mesh see the same damping.
The vertical (heave and pitch) drag of the same module is applied the same
way, one element per panel (:func:`vertical_drag_shape`): i w beta_p |n3| n3
on the heave potential and -x_p times it on pitch's, beta_p linearised on
the panel's vertical velocity w A |xi3 - x_p xi5|.
``Analysis3D.hydro`` stays the backend's potential-flow solution.

Free-body cuts (theory.md section 4): P is the port side of the cut with its
inertia, and the load is (V_P - V_Q) / 2.  The pressure part of P is every
port panel for the midpoint and deck cuts, and the port panels below the cut
for a strut cut (whole panels, by collocation point: exact for the
waterline cut z = 0).  The moment reference of a strut cut is the strut
centreline of the panel's station.

Sources: ``incident``, ``diffracted``, and the modes; the five-source split of
:class:`CutLoads` (``by_source``) puts yaw with sway and pitch with heave (the
local sway and heave of the strip model); ``by_potential`` keeps all seven.
Distribution along x: every panel, hydrostatic point and mass element is
binned into the strip of its station; ``per_length`` is the bin's load over
its width.

May import numpy, the ground floor, :mod:`swath_fe.geometry`, :mod:`swath_fe.mass`,
:mod:`swath_fe.motions`, :mod:`swath_fe.cut_loads`, :mod:`swath_fe.roll_damping`
and the hydro3d modules.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field, replace

import numpy as np

from ..conventions import COMPONENTS, wavelength
from ..cut_loads import Cut, CutLoads
from ..geometry import overall_beam
from ..mass import MassConfig, build_ship_mass, section_layout
from ..motions import (MODES_3D, Motions, coupled_periods, period_notes, uncoupled_periods, mode_shapes_2d,
                       transfer_matrix)
from ..roll_damping import (HEAVE, PITCH, ROLL, critical_roll_damping, linear_b1, linearise_coupled,
                            vertical_damping)
from .backend import MODES, POTENTIALS, HydroResult, generalized_normals, mode_shapes

LOG = logging.getLogger(__name__)


def _station_masses(ship):
    """Per station: (y, z, m per unit length) of its mass elements."""
    return [sm.elements() for sm in ship.sections]


def mass_and_gravity(ship, g: float):
    """(M, G): 5x5 rigid-body mass matrix about the origin and the gravity-
    in-body-axes restoring terms, modes 2..6, from the strip mass elements
    (identical to :func:`swath_fe.motions.strip_matrices`' M and gravity)."""
    M = np.zeros((5, 5))
    G = np.zeros((5, 5))
    for x, dx, (y, z, m) in zip(ship.x, ship.dx, _station_masses(ship)):
        T = transfer_matrix(x)
        e = mode_shapes_2d(y, z)
        Ms = np.einsum("n,nid,njd->ij", m, e, e)
        Gs = np.zeros((3, 3))
        Gs[:, 2] = g * np.einsum("n,ni->i", m, e[:, :, 0])
        M += dx * T.T @ Ms @ T
        G += dx * T.T @ Gs @ T
    Mfull = ship.mass_matrix()
    M[3, 3] = Mfull[3, 3]
    M[4, 4] = Mfull[4, 4]
    G[3, 3] += -g * ship.total_mass * ship.z_g
    return M, G


def _hs_unit(points, rho, g):
    """(m, 5): hydrostatic pressure per unit mode, -rho g e_z."""
    return -rho * g * mode_shapes(points)[:, :, 2]


def hydrostatic_matrix(panels, rho: float, g: float) -> np.ndarray:
    """H (5, 5): generalized force i of the hydrostatic pressure of unit mode j."""
    gn = generalized_normals(panels.hs_points, panels.hs_weights)
    return gn.T @ _hs_unit(panels.hs_points, rho, g)


def solve_motions(hydro: HydroResult, ship, *, extra_pitch_restoring: float = 0.0) -> Motions:
    """Motions (modes 2..6) from a backend's coefficients and the mass model.

    ``extra_pitch_restoring`` (N m): added to C55, e.g. rho g V z_B for strip
    panels, whose normals have no x component.
    """
    rho, g = hydro.rho, hydro.g
    M, G = mass_and_gravity(ship, g)
    H = hydrostatic_matrix(hydro.panels, rho, g)
    C = G - H
    C[3, 3] += extra_pitch_restoring
    w = hydro.omega
    Z = -(w**2)[:, None, None] * (M + hydro.added_mass) - 1j * w[:, None, None] * hydro.damping + C
    rao = np.linalg.solve(Z, hydro.excitation[..., None])[..., 0]
    # natural_periods: each mode uncoupled (as Table 4's T_H); the coupled roots separately
    coupled, extra = coupled_periods(w, M, hydro.added_mass, C, MODES_3D)
    nat, extra_u = uncoupled_periods(w, M, hydro.added_mass, C, MODES_3D)
    return Motions(omega=w, modes=MODES_3D, rao=rao, natural_periods=nat, model=hydro.backend, mass_matrix=M,
                   restoring=C, added_mass=hydro.added_mass, damping=hydro.damping, excitation=hydro.excitation,
                   length=float(np.sum(ship.dx)), coupled_natural_periods=coupled,
                   notes=period_notes(extra, extra_u))


def roll_drag_shape(panels):
    """Shape of the cross-flow drag pressure on 3D panels (the 3D form of
    :func:`swath_fe.roll_damping.contour_roll_shape`).

    Returns
    -------
    s : (n_panels,) float, m^2: |n4| n4, n4 = y n3 - z n2 of the unit normal
        (into the body); the drag pressure per unit beta and unit roll motion
        is i w s
    D : (5, 5) float, m^4: damping per unit beta, modes 2..6; only the roll
        column is nonzero, D[i, roll] = sum s n_i dA (generalized normals), and
        D[roll, roll] = sum |n4|^3 dA
    """
    c, n = panels.centres, panels.normals
    n4 = c[:, 1] * n[:, 2] - c[:, 2] * n[:, 1]
    s = np.abs(n4) * n4
    D = np.zeros((5, 5))
    D[:, ROLL] = generalized_normals(c, n * panels.areas[:, None]).T @ s
    return s, D


def vertical_drag_shape(panels):
    """The vertical cross-flow drag on 3D panels (the 3D form of
    :func:`swath_fe.roll_damping.contour_heave_shape`), one element per panel.

    Returns
    -------
    s : (n_panels,) float: |n3| n3 of the unit normal (into the body); the drag
        pressure per unit beta and unit local heave h = xi3 - x xi5 is i w s
    E : (n_panels, 5, 5) float, m^2: damping per unit beta of each panel,
        E[p, i, j] = s_p n_i,p dA_p t_p,j (generalized normals times area)
    t : (n_panels, 5) float: the local heave row (0, 1, 0, -x_p, 0)
    """
    c, n = panels.centres, panels.normals
    s = np.abs(n[:, 2]) * n[:, 2]
    gn = generalized_normals(c, n * panels.areas[:, None])  # (n, 5)
    t = np.zeros((panels.n, 5))
    t[:, HEAVE] = 1.0
    t[:, PITCH] = -c[:, 0]
    return s, (gn * s[:, None])[:, :, None] * t[:, None, :], t


def damp_roll_3d(hydro: HydroResult, ship, cfg, *, amplitude: float | None = None,
                 extra_pitch_restoring: float = 0.0):
    """The 3D solution with the viscous roll damping (module docstring).

    Parameters
    ----------
    hydro : HydroResult (potential flow)
    ship : ShipMass
    cfg : RollDampingConfig or None (None or disabled: no damping)
    amplitude : float, m, optional
        Wave amplitude of the linearisation (default ``cfg.reference_amplitude``).
    extra_pitch_restoring : float, N m
        As in :func:`solve_motions`.

    Returns
    -------
    (HydroResult, Linearisation or None)
        The solution with i w beta |n4| n4 added to the roll pressure
        (pressure[:, 4]) and beta D to the damping's roll column, beta (n_omega,)
        per frequency; and the linearisation (``rao`` the damped motions,
        ``b_crit`` the critical damping of the 3D uncoupled roll).  ``hydro``
        itself and None when the damping is off.
    """
    if cfg is None or not cfg.enabled:
        return hydro, None
    rho, g = hydro.rho, hydro.g
    M, G = mass_and_gravity(ship, g)
    C = G - hydrostatic_matrix(hydro.panels, rho, g)
    C[3, 3] += extra_pitch_restoring
    w = hydro.omega
    s, D = roll_drag_shape(hydro.panels)
    Z0 = -(w**2)[:, None, None] * (M + hydro.added_mass) - 1j * w[:, None, None] * hydro.damping + C
    b1 = linear_b1(cfg, M, hydro.added_mass, C, w)
    amp = float(cfg.reference_amplitude if amplitude is None else amplitude)
    sv, E, t = vertical_drag_shape(hydro.panels)
    lin = linearise_coupled(cfg, Z0, hydro.excitation, D, E, t, w, rho=rho, amplitude=amp, b1=b1)
    lin = replace(lin, b_crit=critical_roll_damping(M, hydro.added_mass, C, w))
    p = hydro.pressure.copy()
    p[:, 2 + ROLL, :] += 1j * (w * lin.beta)[:, None] * s[None, :]
    B = hydro.damping.copy()
    B[:, :, ROLL] += lin.beta[:, None] * D[None, :, ROLL]
    if lin.vertical is not None:
        # per panel: i w beta_p |n3| n3 on the heave potential and -x_p times it on pitch's
        vb = lin.vertical.beta.T  # (n_omega, n_panels)
        p[:, 2 + HEAVE, :] += 1j * w[:, None] * vb * sv[None, :]
        p[:, 2 + PITCH, :] += 1j * w[:, None] * vb * (sv * t[:, PITCH])[None, :]
        B = B + vertical_damping(lin.vertical.beta, E)
    info = dict(hydro.info, roll_damping={"b1": float(lin.b1), "b2": float(lin.b2), "amplitude": amp})
    return replace(hydro, pressure=p, damping=B, info=info), lin


@dataclass(frozen=True)
class CutLoads3D(CutLoads):
    """:class:`CutLoads` of a panel backend, plus the seven-potential split.

    Attributes
    ----------
    integrated_potentials : (n_cut, n_omega, 7, 3) complex
        By :data:`POTENTIALS` (incident, diffracted, sway, heave, roll, pitch,
        yaw), N and N m.
    """

    integrated_potentials: np.ndarray = field(default=None)

    def by_potential(self, cut: str, component: str) -> dict:
        """{potential: (n_omega,) complex}, all seven."""
        k = COMPONENTS.index(component)
        i = self.index(cut)
        return {s: self.integrated_potentials[i, :, j, k] for j, s in enumerate(POTENTIALS)}


def _gen_about(y, z, fy, fz, yc, zc):
    """(n, 3): (f_y, f_z, (y - y_c) f_z - (z - z_c) f_y)."""
    return np.stack([fy, fz, (y - yc) * fz - (z - zc) * fy], axis=-1)


def _bins(x, edges):
    return np.clip(np.searchsorted(edges, x, side="right") - 1, 0, len(edges) - 2)


def _bin_weights(x, extent, edges):
    """(n_bins, n) share of each item in each strip: the overlap of its x
    range with the strip over its length (a panel straddling a boundary is
    split in proportion), or all of it in the strip of x when the range is
    empty or unknown.  Columns sum to one, so integrals are unchanged."""
    nb = len(edges) - 1
    W = np.zeros((nb, x.size))
    W[_bins(x, edges), np.arange(x.size)] = 1.0
    if extent is None:
        return W
    a, b = extent[:, 0], extent[:, 1]
    L = b - a
    ok = L > 1e-12 * max(1.0, float(np.nanmax(np.abs(extent))))
    lo = np.maximum(a[None, :], edges[:-1, None])
    hi = np.minimum(b[None, :], edges[1:, None])
    ov = np.clip(hi - lo, 0.0, None) / np.where(ok, L, 1.0)[None, :]
    W[:, ok] = ov[:, ok]
    return W


def _mass_parts(sm, cut: Cut, y_s: float):
    """Mass elements of one station split into P and Q, as in
    :class:`swath_fe.cut_loads._SectionCut`: returns (y, z, m, inP, c)."""
    if cut.kind == "midpoint":
        y, z, m, kind = sm.split_elements()
        return y, z, m, y > 0, (0.0, sm.h)
    if cut.kind == "deck":
        yv = float(cut.value)
        y, z, m, kind = sm.split_elements(y_cut=yv)
        return y, z, m, np.where(kind == 2, y > yv, y > 0), (yv, sm.h)
    if cut.kind == "strut":
        zc = float(cut.value)
        y, z, m, kind = sm.split_elements(z_cut=zc)
        return y, z, m, (y > 0) & ((kind == 0) | ((kind == 1) & (z < zc))), (y_s, zc)
    raise ValueError(f"3D cut loads: cut {cut.name!r} of kind {cut.kind!r} is not supported; "
                     "give the junction as a deck cut (Cut.standard(junction_y=...))")


def cut_loads_3d(hydro: HydroResult, ship, motions: Motions, cuts) -> CutLoads3D:
    """Free-body cut loads from the panel pressures (module docstring).

    Returns
    -------
    CutLoads3D with per_length (n_cut, n_st, n_omega, 5, 3) on the strip
    stations of ``ship`` and integrated (n_cut, n_omega, 5, 3).
    """
    cuts = tuple(cuts)
    pan = hydro.panels
    rho, g = hydro.rho, hydro.g
    w = hydro.omega
    nw = w.size
    if not np.array_equal(motions.omega, w):
        raise ValueError("cut_loads_3d: motions and hydrodynamics are on different frequency grids")
    xs, dxs = np.asarray(ship.x, dtype=float), np.asarray(ship.dx, dtype=float)
    nst = xs.size
    edges = np.concatenate([[xs[0] - dxs[0] / 2], xs + dxs / 2])
    edges[0], edges[-1] = -np.inf, np.inf
    b_pan = _bins(pan.centres[:, 0], edges)
    b_hs = _bins(pan.hs_points[:, 0], edges)
    onehot_pan = _bin_weights(pan.centres[:, 0], pan.x_extent, edges)
    onehot_hs = _bin_weights(pan.hs_points[:, 0], pan.hs_x_extent, edges)
    strut_y = np.array([sm.strut_y if sm.strut > 0 else sm.hull_centre[0] for sm in ship.sections])
    xi = motions.rao  # (nw, 5)
    w2 = (w**2)[:, None, None]
    hs_unit = _hs_unit(pan.hs_points, rho, g)  # (m, 5)
    fA = pan.normals * pan.areas[:, None]
    per7 = np.zeros((len(cuts), nst, nw, 7, 3), dtype=complex)
    fp = np.zeros((len(cuts), nw, 3), dtype=complex)
    fq = np.zeros((len(cuts), nw, 3), dtype=complex)
    for ci, cut in enumerate(cuts):
        # reference point of each panel / point: its station's cut point
        parts = [_mass_parts(sm, cut, strut_y[s]) for s, sm in enumerate(ship.sections)]
        cy = np.array([p[4][0] for p in parts])
        cz = np.array([p[4][1] for p in parts])
        if cut.kind == "strut":
            inP_pan = pan.port & (pan.centres[:, 2] < cut.value)
            inP_hs = pan.hs_port & (pan.hs_points[:, 2] < cut.value)
        else:
            inP_pan, inP_hs = pan.port, pan.hs_port
        Wp = _gen_about(pan.centres[:, 1], pan.centres[:, 2], fA[:, 1], fA[:, 2], cy[b_pan], cz[b_pan])
        Wh = _gen_about(pan.hs_points[:, 1], pan.hs_points[:, 2], pan.hs_weights[:, 1], pan.hs_weights[:, 2],
                        cy[b_hs], cz[b_hs])
        out = {}
        for side, mp, mh in (("P", inP_pan, inP_hs), ("Q", ~inP_pan, ~inP_hs)):
            # dynamic pressure, per station: (nst, nw, 7, 3)
            dyn = -np.einsum("wkn,nc,sn->swkc", hydro.pressure, Wp * mp[:, None], onehot_pan, optimize=True)
            # hydrostatic per unit mode: (nst, 5, 3)
            H = np.einsum("mj,mc,sm->sjc", hs_unit, Wh * mh[:, None], onehot_hs, optimize=True)
            # mass and gravity per unit mode: (nst, nw, 5, 3)
            IG = np.zeros((nst, nw, 5, 3))
            for s, (y, z, m, inP, c) in enumerate(parts):
                sel = inP if side == "P" else ~inP
                e = mode_shapes_2d(y, z)  # (n, 3 local, 2)
                gen_e = _gen_about(y[:, None], z[:, None], e[..., 0], e[..., 1], c[0], c[1])  # (n, 3, 3)
                I3 = np.einsum("n,nlc->lc", m * sel, gen_e)
                G3 = np.zeros((3, 3))
                G3[2] = (_gen_about(y, z, g * m, 0 * m, c[0], c[1]) * sel[:, None]).sum(axis=0)
                T = transfer_matrix(xs[s])  # (3 local, 5 modes)
                IG[s] = dxs[s] * np.einsum("lj,wlc->wjc", T, -w2 * I3[None] + G3[None])
            unit = dyn.copy()
            unit[:, :, 2:, :] += IG - H[:, None]
            unit[:, :, 2:, :] *= xi[None, :, :, None]
            out[side] = unit if side == "P" else -unit
        per7[ci] = 0.5 * (out["P"] + out["Q"])
        fp[ci] = out["P"].sum(axis=(0, 2))
        fq[ci] = out["Q"].sum(axis=(0, 2))
    # seven potentials -> five sources (yaw with sway, pitch with heave)
    per5 = per7[:, :, :, :5].copy()
    per5[:, :, :, 2] += per7[:, :, :, 6]
    per5[:, :, :, 3] += per7[:, :, :, 5]
    integ5 = per5.sum(axis=1)
    integ7 = per7.sum(axis=1)
    per_length = per5 / dxs[None, :, None, None, None]
    return CutLoads3D(omega=w, cuts=cuts, x=xs, per_length=per_length, integrated=integ5, from_p=fp, from_q=fq,
                      model=hydro.backend, length=float(np.sum(dxs)), integrated_potentials=integ7)


# ---------------------------------------------------------------- pipeline
@dataclass(frozen=True)
class Analysis3D:
    """A 3D backend's analysis of one hull.

    Attributes
    ----------
    hydro : HydroResult
        The backend's potential-flow solution (no viscous roll pressure).
    mesh : PanelMesh
    mass : ShipMass
    motions : Motions
        With the viscous roll damping (``roll_damping``), as are ``loads``.
    loads : CutLoads3D
    omega : (n_omega,) float, rad/s
    b_overall : float, m
    seconds : float
        Wall time of the 3D solution (all frequencies), s.
    workers : int
    roll_damping : RollDampingConfig or None
        The viscous roll damping applied (None: potential flow only).
    roll_linearisation : Linearisation or None
        Its regular-wave linearisation on the analysis' frequencies.
    """

    hydro: HydroResult
    mesh: object
    mass: object
    motions: Motions
    loads: CutLoads3D
    omega: np.ndarray
    b_overall: float
    seconds: float
    workers: int
    notes: tuple = ()
    backend: object = None
    roll_damping: object = None
    roll_linearisation: object = None
    # frequencies solved after the analysis (design waves, load cases): omega's bits -> HydroResult
    _solved: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def lambda_over_b(self) -> np.ndarray:
        return wavelength(self.omega, self.hydro.g) / self.b_overall

    def at(self, omega) -> Response3D:
        """The 3D solution, motions and cut loads at any frequencies.

        Frequencies of the analysis (to 1e-12 relative) are taken from it;
        others are solved by the analysis' backend (one Capytaine solution
        each, kept for later requests), with the same panels, mass model and
        cuts.  The viscous roll damping is linearised at these frequencies
        (:func:`damp_roll_3d`, per frequency), and motions and cut loads are
        recomputed from the panel pressures (:func:`solve_motions`,
        :func:`cut_loads_3d`), so an on-grid answer equals the analysis' own
        (to the linearisation's tolerance).

        Parameters
        ----------
        omega : float or (n,) float, rad/s, finite and > 0

        Returns
        -------
        Response3D, in the order of ``omega``
        """
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.ndim != 1 or w.size == 0 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(f"omega must be a non-empty 1-D array of finite frequencies > 0 rad/s, got {omega!r}")
        known = self.hydro
        for h in self._solved.values():
            known = known.merged(h)
        near = np.abs(known.omega[None, :] - w[:, None]) <= 1e-12 * w[:, None]
        missing = np.unique(w[~near.any(axis=1)])
        if missing.size:
            if self.backend is None:
                raise ValueError(f"the 3D analysis has no backend to solve {missing.size} more frequencies")
            LOG.info("3D backend: solving %d frequencies off the 3D grid", missing.size)
            h = self.backend.solve(missing)
            self._solved[missing.tobytes()] = h
            known = known.merged(h)
        idx = np.array([int(np.argmin(np.abs(known.omega - v))) for v in w])
        hyd = known.select(idx)
        damped, _ = damp_roll_3d(hyd, self.mass, self.roll_damping)
        mot = solve_motions(damped, self.mass)
        loads = cut_loads_3d(damped, self.mass, mot, self.loads.cuts)
        return Response3D(w.copy(), hyd, mot, loads, not missing.size, damped_hydro=damped)


@dataclass(frozen=True)
class Response3D:
    """A 3D analysis at given frequencies (what :meth:`Analysis3D.at` returns).

    Attributes
    ----------
    omega : (n,) float, rad/s, in the order asked for
    hydro : HydroResult at ``omega`` (potential flow)
    motions : Motions; ``rao`` (n, 5) complex, modes sway .. yaw
    loads : CutLoads3D
    on_grid : bool
        Every frequency was one of the analysis' own.
    damped_hydro : HydroResult or None
        ``hydro`` with the viscous roll pressure and damping, which the
        motions and loads come from (None: no damping).
    """

    omega: np.ndarray
    hydro: HydroResult
    motions: Motions
    loads: CutLoads3D
    on_grid: bool
    damped_hydro: HydroResult | None = None

    @property
    def pressure_hydro(self) -> HydroResult:
        """The solution whose pressures the motions and loads come from (for
        the FE mapping): ``damped_hydro``, or ``hydro`` without damping."""
        return self.hydro if self.damped_hydro is None else self.damped_hydro


def analyse_3d(hull, settings, mass_cfg: MassConfig, omega, *, source: str = "hull", workers: int | None = None,
               scheduler=None, callback=None, cuts=None, ship=None, backend=None,
               roll_damping="settings", prefetch=None) -> Analysis3D:
    """The 3D path: panel mesh, Capytaine at ``omega``, motions, cut loads.

    Parameters
    ----------
    hull : Hull
    settings : AnalysisSettings
        rho, g, n_stations (mass model), neutral_axis_height, panels_3d.
    mass_cfg : MassConfig
    omega : (n,) float, rad/s
    workers, scheduler, callback : see :meth:`CapytaineBackend.solve`
    cuts : tuple of Cut, optional
        Default: the standard cuts with the junction of the largest station.
    ship : ShipMass, optional
        The strip analysis' mass model (default: built here the same way).
    backend : object with ``solve``, optional
        Default: :class:`~swath_fe.hydro3d.capytaine_backend.CapytaineBackend`.
    roll_damping : "settings", RollDampingConfig or None
        The viscous roll damping: "settings" (default) ``settings.roll_damping``,
        the strip model's; None: potential flow only.
    prefetch : sequence of float, rad/s, optional
        Frequencies the caller will ask :meth:`Analysis3D.at` for later (e.g. the
        design wave's): solved in the same batch as ``omega`` (on two workers, five
        frequencies and a sixth take the same three rounds) and kept for ``at``, not
        added to the grid.  Each frequency's solution is independent of the others,
        so the answers are those of a later solve.
    """
    from ..geometry import KIND_DRY

    stations = tuple(s for s in hull.stations(n=settings.n_stations) if s.kind != KIND_DRY)
    hyd = hull.hydrostatics(z_g=float(mass_cfg.z_g), rho=settings.rho)
    if ship is None:
        x = np.array([s.x for s in stations])
        dx = np.array([s.dx for s in stations])
        layouts = [section_layout(st.contours, st.area, st.mirror) for st in stations]
        ship = build_ship_mass(layouts, x, dx, mass_cfg, displacement=hyd.displacement, x_b=hyd.lcb,
                               h=settings.neutral_axis_height, rho=settings.rho, source=source)
    if cuts is None:
        rep = int(np.argmax([s.area for s in stations]))
        pts = np.vstack([np.asarray(c) for c in stations[rep].contours])
        wl = pts[np.abs(pts[:, 1]) < 1e-9]
        y_j = float(wl[:, 0].min()) if wl.size else float(pts[:, 0].min())
        cuts = Cut.standard(junction_y=y_j)
    if backend is None:
        from .capytaine_backend import CapytaineBackend

        backend = CapytaineBackend(hull, panels=settings.panels_3d, rho=settings.rho, g=settings.g)
    t0 = time.perf_counter()
    grid = np.sort(np.atleast_1d(np.asarray(omega, dtype=float)))
    extra = np.zeros(0) if prefetch is None else np.unique(np.asarray(prefetch, dtype=float).reshape(-1))
    if extra.size:
        extra = extra[np.min(np.abs(extra[:, None] - grid[None, :]), axis=1) > 1e-12 * extra]
    res = backend.solve(np.concatenate([grid, extra]), workers=workers, scheduler=scheduler, callback=callback)
    solved_later = None
    if extra.size:
        on_grid = np.array([np.min(np.abs(grid - v)) <= 1e-12 * v for v in res.omega])
        res, solved_later = res.select(np.flatnonzero(on_grid)), res.select(np.flatnonzero(~on_grid))
    secs = time.perf_counter() - t0
    # the string "settings" (the default) takes the strip model's; anything else is used as given
    rd = getattr(settings, "roll_damping", None) if isinstance(roll_damping, str) else roll_damping
    damped, lin = damp_roll_3d(res, ship, rd)
    mot = solve_motions(damped, ship)
    loads = cut_loads_3d(damped, ship, mot, cuts)
    a3 = Analysis3D(hydro=res, mesh=getattr(backend, "mesh", None), mass=ship, motions=mot, loads=loads,
                      omega=res.omega, b_overall=overall_beam(hull=hull), seconds=secs,
                      workers=1 if workers is None else int(workers), notes=tuple(mot.notes), backend=backend,
                      roll_damping=rd if lin is not None else None, roll_linearisation=lin)
    if solved_later is not None:
        a3._solved[solved_later.omega.tobytes()] = solved_later
    return a3
