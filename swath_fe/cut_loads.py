"""Cross-structure loads by free-body cuts (theory.md section 4).

For a cut C that splits a section into parts P (the port side: the part that
holds the port demihull) and Q (the rest), the force and moment that Q
exerts on P, about the cut point c, are

    V_P = sum_{mass in P} m (a - g_b)  -  int_{wetted contour of P} p n dl,
    M_P = the moments of the same about c: (y - y_c) f_z - (z - z_c) f_y,

with a = -w^2 s the rigid-body acceleration, g_b the dynamic part of gravity
in body axes (-g xi4 in y) and p the total linear pressure (incident,
diffracted, radiated, and the hydrostatic change -rho g (xi3 + y xi4)).
Computed from Q instead, the estimate of the same load is -V_Q; the two agree
exactly when the motions solve the equations of :mod:`swath_fe.motions`, and
their mean (V_P - V_Q) / 2 is the report's averaged (Ogilvie) form, which is
what the results hold.

Cuts (h: cross-deck neutral axis height):

* ``crossdeck_midpoint``: y = 0, z = h.
* ``deck(y)``: along the cross deck at y (0 < y < strut centreline), z = h;
  ``crossdeck_strut_junction`` is the deck cut at the strut's inboard face.
* ``strut(z)``: a horizontal cut through the port strut at height z, at the
  strut centreline; ``strut_waterline`` is z = 0.

Every load is split by source: ``incident`` (Froude-Krylov), ``diffracted``,
and the sectional ``sway``, ``heave`` and ``roll`` motions (each with its
inertia, gravity, radiation and hydrostatic parts).  In the strip model the
sectional motions are the local ones, sway + x yaw, heave - x pitch, roll.

Components: ``V2`` (horizontal force, the sideload), ``V3`` (vertical
shear), ``M`` (transverse, splitting, bending moment), per unit wave
amplitude; per unit length for each station and integrated over the length.

The frequency-free part of each station's loads (pressure weights, mass,
gravity and hydrostatic unit loads at every cut) does not change between the
adaptive grid's batches, the damped and undamped copies of a section or the
sea states' linearisations; it is built once and cached on the bytes of the
panels, contour, section mass and cuts (:func:`station_cuts`).

May import numpy, the ground floor, :mod:`swath_fe.hydro` and :mod:`swath_fe.motions`;
never the analysis, load cases or CLI above it.
"""

from __future__ import annotations

import dataclasses
import logging
from dataclasses import dataclass, field

import numpy as np

from .caching import BoundedCache, array_digest
from .conventions import COMPONENTS, GLOBAL_COMPONENTS, GLOBAL_SOURCES, SOURCES, STANDARD_CUTS
from .motions import MODES_2D, Motions, hydrostatic_elements, mode_shapes_2d

LOG = logging.getLogger(__name__)



@dataclass(frozen=True)
class Cut:
    """A cut through the section.

    Attributes
    ----------
    name : str
    kind : {'midpoint', 'deck', 'strut', 'junction'}
    value : float
        y of a deck cut, z of a strut cut (m); ignored for 'midpoint' and
        'junction' (the strut's inboard waterline face at each station).
    """

    name: str
    kind: str
    value: float = 0.0

    @staticmethod
    def standard(junction_y: float | None = None):
        """The three report locations.  ``junction_y``: the deck cut at the
        strut's inboard face, m; one value for every station so that the
        integrated loads balance (default: each station's own face)."""
        j = Cut("crossdeck_strut_junction", "junction") if junction_y is None else \
            Cut("crossdeck_strut_junction", "deck", float(junction_y))
        return (Cut("crossdeck_midpoint", "midpoint"), j, Cut("strut_waterline", "strut", 0.0))

    @staticmethod
    def along_deck(y):
        return tuple(Cut(f"deck_y={v:.6g}", "deck", float(v)) for v in np.atleast_1d(y))

    @staticmethod
    def along_strut(z):
        return tuple(Cut(f"strut_z={v:.6g}", "strut", float(v)) for v in np.atleast_1d(z))


def _gen_about(pos, f, c):
    """(n, 3): (f_y, f_z, (y - y_c) f_z - (z - z_c) f_y)."""
    return np.stack([f[..., 0], f[..., 1], (pos[..., 0] - c[0]) * f[..., 1] - (pos[..., 1] - c[1]) * f[..., 0]], axis=-1)


class _SectionCut:
    """Unit loads on part P of one section for one cut (frequency-free parts).

    Holds per-panel generalized weights of the dynamic pressure on P, the
    hydrostatic unit loads, and the mass unit loads, each about the cut
    point, for both P and its complement Q.
    """

    def __init__(self, sol, sm, cut: Cut, rho: float, g: float, gravity: bool = True):
        pan = sol.panels
        port = pan.positive_side
        y_inner = self._inner_face(pan)
        y_s = sm.strut_y if sm.strut > 0 else sm.hull_centre[0]
        if cut.kind == "midpoint":
            c = (0.0, sm.h)
            ycut, zcut = 0.0, None
        elif cut.kind in ("deck", "junction"):
            yv = y_inner if cut.kind == "junction" else cut.value
            c = (yv, sm.h)
            ycut, zcut = yv, None
        elif cut.kind == "strut":
            c = (y_s, cut.value)
            ycut, zcut = None, cut.value
        else:
            raise ValueError(f"unknown cut kind {cut.kind!r} (cut {cut.name!r})")
        self.c = c
        # -- mass elements, with line masses split at the cut --------------
        y, z, m, kind = sm.split_elements(y_cut=ycut if cut.kind != "midpoint" else None, z_cut=zcut)
        if cut.kind == "midpoint":
            inP = y > 0
        elif cut.kind in ("deck", "junction"):
            # P: port demihull, its strut and the deck outboard of the cut.
            inP = np.where(kind == 2, y > ycut, y > 0)
        else:
            # P: the port main hull and the port strut below the cut.
            inP = (y > 0) & ((kind == 0) | ((kind == 1) & (z < zcut)))
        self.mass = (y, z, m, inP)
        # -- dynamic pressure: per-panel generalized weights on P and Q ----
        nL = pan.normals * pan.lengths[:, None]
        pos = pan.midpoints
        W = _gen_about(pos, nL, c)
        fracP = port.astype(float)
        if cut.kind == "strut" and zcut < 0:
            fracP, W, Wq = self._split_panels(pan, port, zcut, c)
        else:
            Wq = W * (1 - fracP)[:, None]
            W = W * fracP[:, None]
        self.WP, self.WQ = W, Wq
        # -- hydrostatic pressure on the contour (two Gauss points per
        # segment, segments split at a strut cut) ----------------------------
        sa, sb = sol.segments
        if cut.kind == "strut" and zcut < 0:
            cross = (sa[:, 0] > 0) & ((sa[:, 1] - zcut) * (sb[:, 1] - zcut) < 0)
            t = (zcut - sa[cross, 1]) / (sb[cross, 1] - sa[cross, 1])
            pm = sa[cross] + t[:, None] * (sb[cross] - sa[cross])
            sa = np.concatenate([sa[~cross], sa[cross], pm])
            sb = np.concatenate([sb[~cross], pm, sb[cross]])
        hs_pos, hs_w = hydrostatic_elements((sa, sb))
        if cut.kind == "strut" and zcut < 0:
            inPh = (hs_pos[:, 0] > 0) & (hs_pos[:, 1] < zcut)
        else:
            inPh = hs_pos[:, 0] > 0
        gen = _gen_about(hs_pos, hs_w, c)
        # unit hydrostatic pressures: heave -rho g, roll -rho g y
        unit = np.stack([np.zeros(len(hs_pos)), -rho * g * np.ones(len(hs_pos)), -rho * g * hs_pos[:, 0]], axis=1)
        self.HP = np.einsum("nk,nc->kc", unit * inPh[:, None], gen)  # (3 modes, 3 comps)
        self.HQ = np.einsum("nk,nc->kc", unit * (~inPh)[:, None], gen)
        # -- mass unit loads -------------------------------------------------
        e = mode_shapes_2d(y, z)  # (n, 3 modes, 2)
        gen_e = _gen_about(np.stack([y, z], axis=-1)[:, None, :], e, c)  # (n, 3 modes, 3 comps)
        self.IP = np.einsum("n,nkc->kc", m * inP, gen_e)
        self.IQ = np.einsum("n,nkc->kc", m * ~inP, gen_e)
        # gravity in body axes per unit roll: -m g_b = (m g, 0)
        fg = np.stack([g * m, np.zeros_like(m)], axis=-1)
        gen_g = _gen_about(np.stack([y, z], axis=-1), fg, c)
        self.GP = np.zeros((3, 3))
        self.GQ = np.zeros((3, 3))
        if gravity:
            self.GP[2] = (gen_g * inP[:, None]).sum(axis=0)
            self.GQ[2] = (gen_g * ~inP[:, None]).sum(axis=0)

    @staticmethod
    def _inner_face(pan):
        port = pan.positive_side
        ends = np.concatenate([pan.start[port], pan.end[port]])
        on_wl = np.abs(ends[:, 1]) < 1e-9
        if on_wl.any():
            return float(ends[on_wl, 0].min())
        return float(ends[:, 0].min())

    @staticmethod
    def _split_panels(pan, port, zcut, c):
        """Per-panel weights on P (below zcut, port side) and Q, splitting the
        panels that cross the cut; the pieces' force points are shifted like
        the panel's collocation point so P + Q is exactly the whole panel."""
        a, b = pan.start, pan.end
        nL = pan.normals * pan.lengths[:, None]
        W = _gen_about(pan.midpoints, nL, c)
        frac = np.zeros(pan.n)
        WP = np.zeros_like(W)
        WQ = W.copy()
        for k in np.nonzero(port)[0]:
            za, zb = a[k, 1], b[k, 1]
            if max(za, zb) <= zcut:
                frac[k] = 1.0
                WP[k], WQ[k] = W[k], 0.0
            elif min(za, zb) < zcut:
                t = (zcut - za) / (zb - za)
                pm = a[k] + t * (b[k] - a[k])
                shift = pan.midpoints[k] - 0.5 * (a[k] + b[k])
                below, above = ((a[k], pm), (pm, b[k])) if za < zcut else ((pm, b[k]), (a[k], pm))
                for (sa, sb), tgt in ((below, "P"), (above, "Q")):
                    f = np.hypot(*(sb - sa)) / pan.lengths[k]
                    w = _gen_about((0.5 * (sa + sb) + shift)[None], (f * nL[k])[None], c)[0]
                    if tgt == "P":
                        WP[k] = w
                    else:
                        WQ[k] = w
                frac[k] = np.hypot(*(below[1] - below[0])) / pan.lengths[k]
        return frac, WP, WQ

    def unit_loads(self, sol, side: str):
        """(n_omega, 5 sources, 3 comps) complex loads on P per unit source
        amplitude (wave amplitude for incident/diffracted, motion for modes).

        ``side`` 'P' gives V_P; 'Q' gives the force P exerts on Q from Q's
        free body (so the estimate of the load on P is its negative).
        """
        W, H, I, G = (self.WP, self.HP, self.IP, self.GP) if side == "P" else (self.WQ, self.HQ, self.IQ, self.GQ)
        w2 = (sol.omega**2)[:, None, None]
        p = sol.pressure  # (n_omega, 5, n_panels)
        out = -(p @ W)  # (n_omega, 5, 3)
        out[:, 2:5, :] += -w2 * I[None] + G[None] - H[None]
        return out


@dataclass(frozen=True)
class CutLoads:
    """Section loads at cuts, per unit wave amplitude.

    Attributes
    ----------
    omega : (n_omega,) float, rad/s
    cuts : tuple of Cut
    x : (n_st,) float, m
        Station positions (a single 0.0 for the 2D model).
    per_length : (n_cut, n_st, n_omega, 5, 3) complex
        Averaged loads per unit length by source (:data:`SOURCES`) and
        component (:data:`COMPONENTS`): N/m for V2, V3 and N m/m for M.
    integrated : (n_cut, n_omega, 5, 3) complex
        Integrated over the length (strip model) or times the equivalent
        length (2D model): N and N m.
    from_p, from_q : (n_cut, n_omega, 3) complex
        The integrated total computed from the P and the Q free bodies.
    model : str
    length : float, m
    """

    omega: np.ndarray
    cuts: tuple
    x: np.ndarray
    per_length: np.ndarray
    integrated: np.ndarray
    from_p: np.ndarray
    from_q: np.ndarray
    model: str
    length: float
    notes: tuple = field(default_factory=tuple)
    integrated_error: np.ndarray | None = None
    #: (n_omega, n_global_sources, 3) complex or None: the global loads at the centreplane cut
    #: (:data:`~swath_fe.conventions.GLOBAL_COMPONENTS`: N, N m, N m per m of wave amplitude) by source
    #: (:data:`~swath_fe.conventions.GLOBAL_SOURCES`), about :attr:`global_reference`.
    global_loads: np.ndarray | None = None
    #: (3,) float, m: the reference point R = (x_R, 0, h) of :attr:`global_loads`.
    global_reference: tuple | None = None
    #: (n_omega, 3) float or None: the estimated absolute discretisation error of :meth:`global_total`.
    global_error: np.ndarray | None = None

    def take(self, indices, omega=None) -> "CutLoads":
        """The same loads at the grid points ``indices`` (an index array into :attr:`omega`); ``omega``
        (rad/s) relabels them (the frequencies asked for, within round-off of the grid's)."""
        w = self.omega[indices] if omega is None else np.asarray(omega, dtype=float).copy()
        pick = indices
        return dataclasses.replace(
            self, omega=w, per_length=self.per_length[:, :, pick], integrated=self.integrated[:, pick],
            from_p=self.from_p[:, pick], from_q=self.from_q[:, pick],
            integrated_error=None if self.integrated_error is None else self.integrated_error[:, pick],
            global_loads=None if self.global_loads is None else self.global_loads[pick],
            global_error=None if self.global_error is None else self.global_error[pick])

    def global_total(self, component: str) -> np.ndarray:
        """(n_omega,) complex: one global load (V1, Mpitch or Myaw) at the centreplane cut, all sources.

        Raises
        ------
        ValueError
            When the loads carry no global loads, or for an unknown component.
        """
        return self._global(component).sum(axis=1)

    def global_by_source(self, component: str) -> dict:
        """{source: (n_omega,) complex} of one global load (:data:`GLOBAL_SOURCES`)."""
        g = self._global(component)
        return {s: g[:, j] for j, s in enumerate(GLOBAL_SOURCES)}

    def _global(self, component: str) -> np.ndarray:
        if component not in GLOBAL_COMPONENTS:
            raise ValueError(f"no global load named {component!r}; the global loads are {list(GLOBAL_COMPONENTS)}")
        if self.global_loads is None:
            raise ValueError("these loads carry no global loads (V1, Mpitch, Myaw): they were computed without a "
                             "centreplane cut")
        return self.global_loads[:, :, GLOBAL_COMPONENTS.index(component)]

    def index(self, cut: str) -> int:
        names = [c.name for c in self.cuts]
        if cut not in names:
            raise ValueError(f"no cut named {cut!r}; the cuts are {names}")
        return names.index(cut)

    def total(self, cut: str, component: str) -> np.ndarray:
        """(n_omega,) complex: integrated total of one component at one cut."""
        return self.integrated[self.index(cut), :, :, COMPONENTS.index(component)].sum(axis=1)

    def error(self, cut: str, component: str) -> np.ndarray:
        """(n_omega,) float: estimated absolute discretisation error of
        :meth:`total` (same units), from the two panel levels behind the
        Richardson-extrapolated section solutions (see
        :func:`swath_fe.accuracy.discretisation_errors`).

        Raises
        ------
        ValueError
            When the loads carry no estimate (single-level section solutions).
        """
        if self.integrated_error is None:
            raise ValueError("these loads carry no discretisation-error estimate: they were computed from "
                             "single-level section solutions (solve(..., richardson=False))")
        return self.integrated_error[self.index(cut), :, COMPONENTS.index(component)]

    def by_source(self, cut: str, component: str) -> dict:
        """{source: (n_omega,) complex} integrated contributions."""
        k = COMPONENTS.index(component)
        i = self.index(cut)
        return {s: self.integrated[i, :, j, k] for j, s in enumerate(SOURCES)}


class _StationCuts:
    """The frequency-free parts of every cut of one single-level section, side
    by side: the P sides of cuts 0 .. n-1, then their Q sides.

    Attributes
    ----------
    W : (n_panels, 6 n_cut) float, read-only: pressure weights (:class:`_SectionCut` WP, WQ)
    I, G, H : (3 modes, 6 n_cut) float, read-only: mass, gravity and hydrostatic unit loads
    """

    def __init__(self, sol, sm, cuts, rho: float, g: float, gravity: bool = True):
        parts = [_SectionCut(sol, sm, cut, rho, g, gravity) for cut in cuts]
        self.n_cut = len(parts)

        def side_by_side(p_name, q_name):
            a = np.concatenate([getattr(sc, p_name) for sc in parts] + [getattr(sc, q_name) for sc in parts], axis=1)
            a.setflags(write=False)
            return a

        self.W = side_by_side("WP", "WQ")
        self.I = side_by_side("IP", "IQ")
        self.G = side_by_side("GP", "GQ")
        self.H = side_by_side("HP", "HQ")

    def unit_loads(self, sol) -> np.ndarray:
        """(n_omega, 5 sources, 6 n_cut) complex: :meth:`_SectionCut.unit_loads`
        of every cut, P sides then Q sides, from one product of the pressures
        with all the weights (each column of a matrix product is its own sum
        over the panels, so the numbers are those of one cut at a time)."""
        w2 = (sol.omega**2)[:, None, None]
        out = -(sol.pressure @ self.W)  # (n_omega, 5, 6 n_cut)
        out[:, 2:5, :] += -w2 * self.I[None] + self.G[None] - self.H[None]
        return out


#: Frequency-free parts of the cut loads (:class:`_StationCuts`), shared by
#: every call with the same section geometry: the adaptive grid's batches, the
#: sea states' linearisations and the damped and undamped copies of one
#: section all rebuild the same ones.  Keyed on the bytes of every input they
#: are built from (see :func:`_station_cuts_key`), so a different hull,
#: station, panel level, mass or cut can never get another's; least recently
#: used out.
SECTION_CUT_CACHE_SIZE = 1024
_SECTION_CUTS = BoundedCache(SECTION_CUT_CACHE_SIZE)


def _geometry_key(sol) -> tuple:
    """What the cut weights take from a single-level solution: the panels (end
    points, collocation points, normals, lengths, bodies, sides) and the
    contour segments."""
    pan = sol.panels
    return len(sol.segments), array_digest([pan.start, pan.end, pan.midpoints, pan.normals, pan.lengths, pan.body,
                                       pan.positive_side, *sol.segments])


def _mass_key(sm) -> tuple:
    """Every field of a section mass (a dataclass of numbers), and its type."""
    return type(sm).__qualname__, array_digest([np.asarray(getattr(sm, f.name), dtype=float) for f in dataclasses.fields(sm)])


def _station_cuts_key(sol, sm, cuts, rho, g, gravity, mass_key=None) -> tuple:
    """What a :class:`_StationCuts` depends on: the geometry of the solution,
    the section mass, the cuts (kind and value), rho, g and the gravity switch."""
    return (_geometry_key(sol), mass_key if mass_key is not None else _mass_key(sm),
            tuple((c.kind, float(c.value)) for c in cuts), float(rho), float(g), bool(gravity))


def station_cuts(sol, sm, cuts, rho: float, g: float, gravity: bool = True, *, mass_key=None) -> _StationCuts:
    """The frequency-free unit-load parts of one single-level section at
    ``cuts``, built once per distinct geometry, mass and cuts (cached, see
    :data:`_SECTION_CUTS`).  Shared between callers: its arrays are read-only.
    ``mass_key``: :func:`_mass_key` of ``sm`` when the caller has it."""
    try:
        key = _station_cuts_key(sol, sm, cuts, rho, g, gravity, mass_key)
    except (TypeError, ValueError):  # a mass model that is not a dataclass of numbers: not cached
        return _StationCuts(sol, sm, cuts, rho, g, gravity)
    hit = _SECTION_CUTS.get(key)
    if hit is not None:
        return hit
    return _SECTION_CUTS.put(key, _StationCuts(sol, sm, cuts, rho, g, gravity))


def clear_section_cut_cache() -> None:
    """Forget every cached :class:`_StationCuts` (tests, memory)."""
    _SECTION_CUTS.clear()


def _unit_loads(sol, sm, cuts, gravity=True, mass_key=None):
    """(n_omega, 5, 6 n_cut) complex unit loads of one section at every cut:
    the P sides of the cuts (3 components each), then their Q sides.  For a
    Richardson-extrapolated solution they are extrapolated from the two
    levels' own panels and pressures, like every other linear functional of
    the pressures (the mass and hydrostatic terms are the same on both levels
    and pass through unchanged)."""
    if sol.levels:
        from .hydro.richardson import combine

        coarse, fine = (_unit_loads(lv, sm, cuts, gravity, mass_key) for lv in sol.levels)
        return combine(fine, coarse, sol.richardson_weight)[0]
    return station_cuts(sol, sm, cuts, sol.rho, sol.g, gravity, mass_key=mass_key).unit_loads(sol)


def cut_loads(solutions, masses, motions: Motions, *, x=None, dx=None, cuts=None, length=None,
              body_axes_gravity: bool = True) -> CutLoads:
    """Loads at cuts for every station.

    Parameters
    ----------
    solutions : sequence of SectionSolution
        One per station (a single one for the 2D model).
    masses : sequence of SectionMass
        The same stations' mass per unit length.
    motions : Motions
        From :func:`swath_fe.motions.solve_2d` (one station) or
        :func:`swath_fe.motions.solve_strip`.
    x, dx : (n_st,) float, m
        Station positions and strip widths (strip model).
    cuts : sequence of Cut, default :meth:`Cut.standard`
    length : float, m
        For the 2D model: the equivalent length that scales to ship loads.
    body_axes_gravity : bool
        True (theory.md section 4): the masses' weight in body axes, -g xi4
        in y, enters the cuts.  False drops it, for comparison only: that is
        the report's Tables 1-3, whose terms along the cross deck and the
        strut carry the masses' inertia (omega^2 m ...) but not the heel of
        their weight, m g xi4 (the averaged loads then miss it between the
        midpoint and the cut, and P and Q no longer balance).

    Returns
    -------
    CutLoads
    """
    if not hasattr(solutions, "__len__"):
        solutions = list(solutions)
    # a sequence stays one: each station is taken once, in turn (a lazy
    # roll_damping.DampedStations then holds one station's pressures at a time)
    masses = list(masses)
    cuts = tuple(cuts) if cuts is not None else Cut.standard()
    if len(solutions) != len(masses):
        raise ValueError(f"cut_loads: {len(solutions)} sections but {len(masses)} section masses")
    # motions of one section (sway, heave, roll): the section times an equivalent length
    two_d = tuple(motions.modes) == MODES_2D
    if two_d:
        xs = np.zeros(1)
        dxs = np.array([motions.length if length is None else float(length)])
    else:
        xs = np.asarray(x, dtype=float)
        dxs = np.asarray(dx, dtype=float)
    nw = motions.omega.size
    ncut, nst = len(cuts), len(solutions)
    per = np.zeros((ncut, nst, nw, 5, 3), dtype=complex)
    fp = np.zeros((ncut, nw, 3), dtype=complex)
    fq = np.zeros((ncut, nw, 3), dtype=complex)
    # the midpoint cut's unit loads, for the global loads (strip model only)
    mids = [i for i, c in enumerate(cuts) if c.kind == "midpoint"]
    mid_cut = mids[0] if (mids and not two_d) else -1
    unit_mid = [None] * nst if mid_cut >= 0 else None
    for s, (sol, sm) in enumerate(zip(solutions, masses)):
        if not np.array_equal(sol.omega, motions.omega):
            raise ValueError("cut_loads: section solutions and motions are on different frequency grids")
        eta = motions.local_2d(xs[s])  # (n_omega, 3)
        amp = np.concatenate([np.ones((nw, 2), dtype=complex), eta], axis=1)  # (n_omega, 5)
        try:
            mkey = _mass_key(sm)
        except (TypeError, ValueError):
            mkey = None
        unit = _unit_loads(sol, sm, cuts, body_axes_gravity, mkey)  # (n_omega, 5, 6 n_cut)
        for ci in range(ncut):
            unit_p, unit_q = unit[..., 3 * ci:3 * ci + 3], unit[..., 3 * (ncut + ci):3 * (ncut + ci) + 3]
            if ci == mid_cut:
                unit_mid[s] = 0.5 * (unit_p - unit_q)
            uP = unit_p * amp[:, :, None]
            uQ = -unit_q * amp[:, :, None]
            per[ci, s] = 0.5 * (uP + uQ)
            fp[ci] += dxs[s] * uP.sum(axis=1)
            fq[ci] += dxs[s] * uQ.sum(axis=1)
    integ = np.tensordot(dxs, per, axes=(0, 1))  # (n_cut, n_omega, 5, 3)
    glob, ref = (None, None) if two_d else strip_global_loads(unit_mid, cuts, motions, xs, dxs, masses)
    return CutLoads(omega=motions.omega, cuts=cuts, x=xs, per_length=per, integrated=integ, from_p=fp, from_q=fq,
                    model=motions.model, length=float(np.sum(dxs)), global_loads=glob, global_reference=ref)


def global_reference_point(x, dx, h: float) -> tuple:
    """R = (x_R, 0, h), m: x_R the mid-length of the strips' extent (the first strip's aft edge to the last
    one's fore edge), h the cross-deck neutral axis height (:data:`GLOBAL_LOAD_REFERENCE`)."""
    x = np.asarray(x, dtype=float)
    dx = np.asarray(dx, dtype=float)
    return (0.5 * float(x[0] - 0.5 * dx[0] + x[-1] + 0.5 * dx[-1]), 0.0, float(h))


def deck_height(masses) -> float:
    """The cross-deck neutral axis height h of a mass model's sections, m (one value: the reference
    point of the global loads is at it); ValueError when it varies along x."""
    hs = np.array([float(sm.h) for sm in masses])
    if np.ptp(hs) > 1e-9 * max(1.0, float(np.abs(hs).max())):
        raise ValueError(f"global loads: the mass model's deck height h varies along x ({hs.min()} .. {hs.max()} m)")
    return float(hs[0])


def strip_global_loads(unit_mid, cuts, motions: Motions, x, dx, masses):
    """The global loads of strip theory at the centreplane cut, by global source.

    Strip theory has no x-forces (no surge, no pressure on the hull ends, no
    longitudinal inertia of the sections): V1 is zero, and the moments are those
    of the sections' V2 and V3 about R = (x_R, 0, h),

        Mpitch = -sum_s dx_s (x_s - x_R) V3_s,   Myaw = +sum_s dx_s (x_s - x_R) V2_s

    (the load on the port part, axes right-handed: a V3 upward forward of R
    turns it bow-up, a negative moment about +y).  The sectional sway and
    heave sources are split into the global modes by the local motions
    sway + x yaw and heave - x pitch (:func:`swath_fe.motions.transfer_matrix`).

    Parameters
    ----------
    unit_mid : (n_st, n_omega, 5, 3) complex or None
        The midpoint cut's averaged loads per unit length and per unit
        amplitude of each sectional source (wave amplitude; local sway,
        heave, roll), V2, V3, M.
    cuts : tuple of Cut
    motions : Motions, strip (modes sway, heave, roll, pitch, yaw)
    x, dx : (n_st,) float, m
    masses : sequence of SectionMass (their neutral axis height h)

    Returns
    -------
    (global_loads, reference): (n_omega, 8, 3) complex (:data:`GLOBAL_SOURCES` x :data:`GLOBAL_COMPONENTS`,
    N and N m per m of wave amplitude) and R (3,) m; (None, None) without a midpoint cut.
    """
    if unit_mid is None or tuple(motions.modes) != ("sway", "heave", "roll", "pitch", "yaw"):
        return None, None
    from .motions import transfer_matrix

    xi = np.asarray(motions.rao)  # (n_omega, 5)
    nw = xi.shape[0]
    ref = global_reference_point(x, dx, deck_height(masses))
    out = np.zeros((nw, len(GLOBAL_SOURCES), 3), dtype=complex)
    for s in range(len(unit_mid)):
        u = unit_mid[s][..., :2]  # (n_omega, 5 sectional sources, V2 V3)
        T = transfer_matrix(x[s])  # (3 local, 5 global)
        V = np.zeros((nw, len(GLOBAL_SOURCES), 2), dtype=complex)
        V[:, 0:2] = u[:, 0:2]  # incident, diffracted
        # global mode j (sources 3..7: sway .. yaw) through the local modes l
        V[:, 3:] = np.einsum("wlc,lj,wj->wjc", u[:, 2:5], T, xi)
        arm = (x[s] - ref[0]) * dx[s]
        out[:, :, 1] += -arm * V[:, :, 1]
        out[:, :, 2] += arm * V[:, :, 0]
    return out, ref
