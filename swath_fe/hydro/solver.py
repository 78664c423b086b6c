"""Frank close-fit source method for one section at zero speed in beam waves.

The potentials (theory.md section 2, e^{-i w t}):

* incident   phi_I = -i (g / w) exp(K z + i K y)   (unit wave amplitude)
* diffraction phi_D with d phi_D/dn = -d phi_I/dn on the body
* radiation  phi_k, k = sway, heave, roll, with d phi_k/dn = -i w n_k

are sums of constant-strength source panels with the free-surface Green
function of :mod:`.green`, or (default) found from Green's identity with the
same Green function and panels.  Mirrored (twin) sections are solved on one
demihull as an even and an odd problem.  Irregular frequencies of
surface-piercing bodies are removed with the interior waterplane, and an
optional dissipative lid on the free surface between hulls imposes
phi_z = K (1 + i eps) phi on the total potential there.

May import numpy, scipy, the ground floor and the hydro modules section, influence and
richardson.
"""

from __future__ import annotations

import logging
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..validators import frequencies, positive
from .influence import WaveInfluence, rankine
from .section import PanelSet, Section

LOG = logging.getLogger(__name__)

POTENTIALS = ("incident", "diffraction", "sway", "heave", "roll")
MODES = ("sway", "heave", "roll")


class PanelResolutionWarning(UserWarning):
    """Panels are coarse for the shortest wavelength asked for."""


@dataclass(frozen=True)
class Panels:
    """The panels of the whole section (both demihulls when mirrored).

    Attributes
    ----------
    start, end : (n_panels, 2) float, m
    midpoints : (n_panels, 2) float, m
        Collocation points (y, z), where the pressures are given.
    normals : (n_panels, 2) float
        Unit normals (n2, n3) pointing INTO the body.
    lengths : (n_panels,) float, m
    body : (n_panels,) int
        Index of the body (contour) each panel belongs to; the mirror image of
        body k keeps index k.
    positive_side : (n_panels,) bool
        Panels of the body or bodies at y > 0 (for a mirrored section: the
        given demihull; otherwise bodies lying entirely in y > 0).
    """

    start: np.ndarray
    end: np.ndarray
    midpoints: np.ndarray
    normals: np.ndarray
    lengths: np.ndarray
    body: np.ndarray
    positive_side: np.ndarray

    @property
    def n(self) -> int:
        return self.lengths.size

    def generalized_normals(self) -> np.ndarray:
        """(n_panels, 3) float: (n2, n3, n4 = y n3 - z n2) about the origin."""
        y, z = self.midpoints.T
        n2, n3 = self.normals.T
        return np.column_stack([n2, n3, y * n3 - z * n2])


@dataclass(frozen=True)
class SectionSolution:
    """Hydrodynamic solution of one section, per unit length and unit wave amplitude.

    Modes are ordered (sway, heave, roll) about the origin (centreplane, calm
    waterline); potentials ordered as :data:`POTENTIALS`.

    Attributes
    ----------
    omega : (n_omega,) float, rad/s
    wavenumber : (n_omega,) float, 1/m   (K = w^2 / g)
    added_mass : (n_omega, 3, 3) float
        kg/m, kg m/m (sway-roll), kg m^2/m (roll-roll).
    damping : (n_omega, 3, 3) float
        Same units divided by s.
    excitation : (n_omega, 3) complex, N/m and N m/m per m of wave amplitude
        Froude-Krylov plus diffraction, from the diffraction potential.
    excitation_haskind : (n_omega, 3) complex
        The same from the radiation potentials (Haskind relation).
    froude_krylov : (n_omega, 3) complex
    pressure : (n_omega, 5, n_panels) complex, Pa
        i w rho phi at the panel midpoints, per unit wave amplitude for the
        incident and diffraction potentials and per unit motion amplitude
        (m, m, rad) for sway, heave and roll.  The hydrostatic term
        -rho g (xi3 + y xi4) is NOT included (theory.md section 2).
    radiated_amplitude : (n_omega, 3, 2) complex, m per unit motion
        Far-field wave elevation amplitude of each radiation potential toward
        y -> +inf (index 0) and y -> -inf (index 1):  eta ~ a exp(+-i K y).
    diffraction_amplitude : (n_omega, 2) complex
        The same for the diffraction potential (per unit wave amplitude).
    panels : Panels
    rho, g : float
    options : dict
        Solver options used (irregular-frequency removal, gap damping, ...).
    segments : (start, end) of (m, 2) float arrays, m
        The section's own contour segments (whole section, normals into the
        bodies), on which the hydrostatic terms are integrated.
    error : dict of str to float array
        For a Richardson-extrapolated solution (``solve(..., richardson=True)``,
        the default): the estimated absolute discretisation error of each
        extrapolated quantity (``added_mass``, ``damping``, ``excitation``,
        ``excitation_haskind``, ``froude_krylov``, ``radiated_amplitude``,
        ``diffraction_amplitude``), same shape and units as the quantity
        (see :mod:`swath_fe.hydro.richardson`).  Empty for one level.
    levels : tuple
        ``(coarse, fine)``: the two single-level solutions behind an
        extrapolated one (the fine level's panels and pressures are this
        solution's); empty for one level.
    richardson_weight : (n_omega,) float or None
        1 where the levels were extrapolated, 0 where (near a resonance
        pole) the fine level is used; None for one level.
    estimate_level : SectionSolution or None
        For a three-level solution (a nested section, the default
        panelling): the coarsest level (a quarter of the fine level's
        panels), which enters the error estimates only; None otherwise.
    estimate_weight : (n_omega,) float or None
        :func:`~swath_fe.hydro.richardson.blend_weight` of the coarsest and
        the coarse level; None without ``estimate_level``.
    """

    omega: np.ndarray
    wavenumber: np.ndarray
    added_mass: np.ndarray
    damping: np.ndarray
    excitation: np.ndarray
    excitation_haskind: np.ndarray
    froude_krylov: np.ndarray
    pressure: np.ndarray
    radiated_amplitude: np.ndarray
    diffraction_amplitude: np.ndarray
    panels: Panels
    rho: float
    g: float
    options: dict = field(default_factory=dict)
    segments: tuple = ()
    error: dict = field(default_factory=dict)
    levels: tuple = ()
    richardson_weight: np.ndarray | None = None
    estimate_level: "SectionSolution | None" = None
    estimate_weight: np.ndarray | None = None

    _PER_OMEGA = ("omega", "wavenumber", "added_mass", "damping", "excitation", "excitation_haskind",
                  "froude_krylov", "pressure", "radiated_amplitude", "diffraction_amplitude")

    def merged(self, other: "SectionSolution") -> "SectionSolution":
        """This solution and another of the same section at other frequencies,
        on the union of the frequency grids (sorted)."""
        from dataclasses import replace

        if bool(self.levels) != bool(other.levels):
            raise ValueError("merged: cannot merge an extrapolated solution with a single-level one")
        w = np.concatenate([self.omega, other.omega])
        order = np.argsort(w, kind="stable")
        keep = np.concatenate([[True], np.diff(w[order]) > 0])
        idx = order[keep]
        kw = {k: np.concatenate([getattr(self, k), getattr(other, k)])[idx] for k in self._PER_OMEGA}
        if self.levels:
            kw["levels"] = tuple(a.merged(b) for a, b in zip(self.levels, other.levels))
            kw["error"] = {k: np.concatenate([v, other.error[k]])[idx] for k, v in self.error.items()}
            kw["richardson_weight"] = np.concatenate([self.richardson_weight, other.richardson_weight])[idx]
        if (self.estimate_level is None) != (other.estimate_level is None):
            raise ValueError("merged: cannot merge a three-level solution with a two-level one")
        if self.estimate_level is not None:
            kw["estimate_level"] = self.estimate_level.merged(other.estimate_level)
            kw["estimate_weight"] = np.concatenate([self.estimate_weight, other.estimate_weight])[idx]
        return replace(self, **kw)

    def take(self, indices) -> "SectionSolution":
        """The same solution at the grid points ``indices`` (an index array
        into :attr:`omega`, in the order given): every per-frequency array,
        the panel levels, error estimates and blend weights."""
        from dataclasses import replace

        idx = np.asarray(indices, dtype=int)
        kw = {k: np.asarray(getattr(self, k))[idx] for k in self._PER_OMEGA}
        if self.levels:
            kw["levels"] = tuple(lv.take(idx) for lv in self.levels)
            kw["error"] = {k: np.asarray(v)[idx] for k, v in self.error.items()}
            kw["richardson_weight"] = np.asarray(self.richardson_weight)[idx]
        if self.estimate_level is not None:
            kw["estimate_level"] = self.estimate_level.take(idx)
            kw["estimate_weight"] = np.asarray(self.estimate_weight)[idx]
        return replace(self, **kw)

    @property
    def potential(self) -> np.ndarray:
        """(n_omega, 5, n_panels) complex: phi = p / (i w rho), m^2/s per unit amplitude."""
        return self.pressure / (1j * self.omega[:, None, None] * self.rho)

    @property
    def damping_far_field(self) -> np.ndarray:
        """(n_omega, 3, 3) float: damping from the radiated wave energy flux.

        B_jk = rho g^2 / (2 w^3) Re sum_{+,-} a_j conj(a_k); equals
        :attr:`damping` when no energy is dissipated (energy conservation).
        """
        a = self.radiated_amplitude
        s = np.einsum("wjs,wks->wjk", a, np.conj(a)).real
        return self.rho * self.g**2 / (2 * self.omega[:, None, None] ** 3) * s

    def force(self, which: int | str, mask: np.ndarray | None = None) -> np.ndarray:
        """Force of one potential's pressure on a set of panels.

        Parameters
        ----------
        which : int or str
            Potential index or name (see :data:`POTENTIALS`).
        mask : (n_panels,) bool, optional
            Panels to integrate over (default all), e.g. ``panels.positive_side``
            for the demihull at y > 0.  For an extrapolated solution the
            whole section and ``panels.positive_side`` are extrapolated
            (each level integrates over its own panels, see
            :meth:`force_error`); any other mask gives the fine level's force.

        Returns
        -------
        (n_omega, 3) complex
            Integral of p (n2, n3, n4) dl: N/m, N/m, N m/m.
        """
        if self.levels:
            pair = self._level_forces(which, mask)
            if pair is not None:
                from .richardson import combine

                return combine(pair[1], pair[0], self.richardson_weight)[0]
        return self._force_one(which, mask)

    def force_error(self, which: int | str, mask: np.ndarray | None = None) -> np.ndarray:
        """(n_omega, 3) float: estimated absolute error of :meth:`force`
        (the Richardson estimate of :mod:`swath_fe.hydro.richardson`: from
        three levels when the solution has an ``estimate_level``).

        Raises
        ------
        ValueError
            For a single-level solution, or a mask other than the whole
            section or ``panels.positive_side``.
        """
        pair = self._level_forces(which, mask) if self.levels else None
        if pair is None:
            raise ValueError("force_error: needs an extrapolated solution (solve(..., richardson=True)) and "
                             "mask None or panels.positive_side")
        from .richardson import combine, three_level_error

        if self.estimate_level is not None:
            (qc,) = self._level_forces(which, mask, (self.estimate_level,))
            return three_level_error(pair[1], pair[0], qc, self.richardson_weight, self.estimate_weight)[0]
        return combine(pair[1], pair[0], self.richardson_weight)[1]

    def _level_forces(self, which, mask, levels=None):
        levels = self.levels if levels is None else levels
        if mask is None:
            return tuple(lv._force_one(which, None) for lv in levels)
        m = np.asarray(mask, dtype=bool)
        if m.shape == self.panels.positive_side.shape and np.array_equal(m, self.panels.positive_side):
            return tuple(lv._force_one(which, lv.panels.positive_side) for lv in levels)
        return None

    def _force_one(self, which, mask):
        k = POTENTIALS.index(which) if isinstance(which, str) else int(which)
        gn = self.panels.generalized_normals() * self.panels.lengths[:, None]
        if mask is not None:
            gn = gn * np.asarray(mask, dtype=float)[:, None]
        return self.pressure[:, k, :] @ gn


def _panel_exp_integral(ps: PanelSet, K, sign: float) -> np.ndarray:
    """(n,) complex (or (n_k, n) for an (n_k,) K): integral over each panel
    of exp(K eta - i sign K xi) ds."""
    K = np.asarray(K, dtype=float)[..., None]
    a = K * ps.start[:, 1] - 1j * sign * K * ps.start[:, 0]
    b = K * ps.end[:, 1] - 1j * sign * K * ps.end[:, 0]
    L = ps.lengths
    slope = (b - a) / L
    ea = np.exp(a)
    small = np.abs(b - a) < 1e-8
    with np.errstate(divide="ignore", invalid="ignore"):
        val = ea * np.expm1(b - a) / slope
    return np.where(small, L * ea * (1 + 0.5 * (b - a)), val)


class SectionProblem:
    """Frequency-independent set-up of the linear systems of one section.

    Two formulations share the panels, the Green function and the symmetry:

    ``"potential"`` (default): Green's second identity with the unknown
        potential on the body, pi phi - int phi dG/dn_q = -int G dphi/dn.  It
        involves only the exterior flow, so it converges at second order even
        at the re-entrant strut/hull junctions.  Irregular frequencies are
        removed by extinction conditions (the representation vanishes inside
        the body) at points of the interior waterplane, solved in the least
        squares sense with the body equations.
    ``"source"``: Frank's close-fit source distribution (the report's
        method), phi = int Q G.  Its source strengths also carry the
        fictitious interior flow, whose singularities at re-entrant
        junctions make it converge only at first order there.  Irregular
        frequencies are removed by an interior lid with sources of its own
        on which phi_z = 0.
    """

    def __init__(self, section: Section, *, irregular_removal: bool, gap_damping: float, formulation: str):
        self.section = section
        self.mirror = section.mirror
        self.formulation = formulation
        body = section.panels
        lids = section.interior_lids if (irregular_removal and section.surface_piercing) else PanelSet.concat([])
        gaps = section.gap_lids() if gap_damping > 0 else PanelSet.concat([])
        self.nb, self.nl, self.ng = body.n, lids.n, gaps.n
        self.body = body
        self.gap_damping = float(gap_damping)
        self.normals = body.normals
        nb = self.nb
        if formulation == "source":
            # Unknowns: source strengths on body, lid and gap panels.
            self.src = PanelSet.concat([body, lids, gaps])
            field = self.src.midpoints.copy()
            field[nb:, 1] = 0.0
            self.rank = rankine(field[:nb], self.normals, body, self_diag=True)
            self.wave = [WaveInfluence(field, self.src, field_normals=self.normals)]
            if self.mirror:
                self.msrc = self.src.mirrored()
                self.mrank = rankine(field[:nb], self.normals, body.mirrored(), self_diag=False)
                self.wave.append(WaveInfluence(field, self.msrc, field_normals=self.normals))
            self.gap_rows = slice(nb + self.nl, nb + self.nl + self.ng)
        elif formulation == "potential":
            # Unknowns: potential on body and gap panels, and an auxiliary
            # source layer on the interior waterplane (zero for the exact
            # solution) whose extinction rows make the system regular at the
            # irregular frequencies while keeping it square.
            self.src = PanelSet.concat([body, gaps, lids])
            field = self.src.midpoints.copy()
            field[nb:, 1] = 0.0
            self.rank = rankine(field[:nb], None, body, self_diag=True, double_layer=True)
            self.wave = [WaveInfluence(field, self.src, n_double=nb)]
            if self.mirror:
                self.msrc = self.src.mirrored()
                self.mrank = rankine(field[:nb], None, body.mirrored(), self_diag=False, double_layer=True)
                self.wave.append(WaveInfluence(field, self.msrc, n_double=nb))
            self.gap_rows = slice(nb, nb + self.ng)
        else:
            raise ValueError(f"formulation must be 'potential' or 'source', got {formulation!r}")
        self.field = field

    def chunk_size(self, max_elements: int = 60_000) -> int:
        """Wavenumbers per batch that keep the batched (n_k, m, n) influence
        arrays below ``max_elements`` entries each."""
        return min(w.chunk_size(max_elements) for w in self.wave)

    def influence_many(self, Ks):
        """:meth:`influence` for each wavenumber of ``Ks``, in order (a
        generator; the wave parts are evaluated in batches)."""
        Ks = np.asarray(Ks, dtype=float)
        step = self.chunk_size()
        for a in range(0, Ks.size, step):
            mats = self.influence_batch(Ks[a:a + step])
            for t in range(min(step, Ks.size - a)):
                yield [(S[t], X[t]) for S, X in mats]

    def influence_batch(self, Ks):
        """:meth:`influence` at several wavenumbers at once: the same list
        with arrays of a leading (n_k,) axis."""
        Ks = np.atleast_1d(np.asarray(Ks, dtype=float))
        nb = self.nb
        out = []
        for w_inf, rank in zip(self.wave, [self.rank] + ([self.mrank] if self.mirror else [])):
            S, D, Kd = w_inf.evaluate(Ks)
            S[:, :nb, :nb] += rank[0]
            if self.formulation == "source":
                D[:, :, :nb] += rank[1]
                out.append((S, D))
            else:
                Kd[:, :nb, :nb] += rank[2]
                out.append((S, Kd))
        if not self.mirror:
            return out
        (Sd, Xd), (Sm, Xm) = out
        Sd_minus = Sd - Sm
        Xd_minus = Xd - Xm
        Sd += Sm
        Xd += Xm
        return [(Sd, Xd), (Sd_minus, Xd_minus)]

    def influence(self, K: float, pre=None):
        """Influence matrices for each symmetry class at wavenumber K.

        Returns a list with one entry (unmirrored) or two (even, odd) of
        (S, D_or_K): S (m, n) complex single layer at every field point, and
        the adjoint D (nb, n) for the source formulation or the double layer
        K (m, nb) for the potential formulation.  ``pre``: the wave parts
        already evaluated at K (one (S, D, Kd) per WaveInfluence).
        """
        if pre is None:
            return [(S[0], X[0]) for S, X in self.influence_batch(np.array([float(K)]))]
        nb = self.nb
        out = []
        for k, rank in enumerate([self.rank] + ([self.mrank] if self.mirror else [])):
            S, D, Kd = pre[k]
            S[:nb, :nb] += rank[0]
            if self.formulation == "source":
                D[:, :nb] += rank[1]
                out.append((S, D))
            else:
                Kd[:nb, :nb] += rank[2]
                out.append((S, Kd))
        if not self.mirror:
            return out
        (Sd, Xd), (Sm, Xm) = out
        return [(Sd + Sm, Xd + Xm), (Sd - Sm, Xd - Xm)]

    @staticmethod
    def _k(K, S, extra: int = 2):
        """K as an array broadcasting against the leading axes of S."""
        return np.asarray(K, dtype=float).reshape(S.shape[:-2] + (1,) * extra)

    def assemble(self, mats, K) -> np.ndarray:
        """Square system matrix of one symmetry class at wavenumber K (or
        (n_k,) matrices for batched ``mats`` and an (n_k,) K)."""
        S, X = mats
        nb, nl, ng = self.nb, self.nl, self.ng
        Kx = self._k(K, S)
        eps_k = 1j * self.gap_damping * Kx
        n = nb + nl + ng
        lead = S.shape[:-2]
        A = np.empty(lead + (n, n), dtype=complex)
        if self.formulation == "source":
            A[..., :nb, :] = X
            if nl:
                # Interior lid: phi_z = 0 from below.  A surface source layer
                # gives phi_z - K phi = -2 pi sigma there, so 2 pi sigma - K phi
                # = 0.  (phi = 0 would clash with the body's potential at the
                # waterline corners; the interior problem phi = 0 on the body,
                # phi_z = 0 on the lid has only the trivial solution.)
                d = np.arange(nb, nb + nl)
                A[..., nb:nb + nl, :] = -Kx * S[..., nb:nb + nl, :]
                A[..., d, d] += 2 * np.pi
            if ng:
                # Gap lid: phi_z = K (1 + i eps) phi on the total potential:
                # 2 pi sigma + i eps K phi = -i eps K phi_I.
                rows = self.gap_rows
                d = np.arange(rows.start, rows.stop)
                A[..., rows, :] = eps_k * S[..., rows, :]
                A[..., d, d] += 2 * np.pi
            return A
        # Potential formulation; unknowns [phi_body, phi_gap, sigma_lid].
        np.negative(X, out=A[..., :, :nb])
        d = np.arange(nb)
        A[..., d, d] += np.pi
        g = slice(nb, nb + ng)
        np.multiply(eps_k, S[..., :, g], out=A[..., :, g])
        d = np.arange(nb, nb + ng)
        A[..., d, d] += 2 * np.pi
        np.negative(S[..., :, nb + ng :], out=A[..., :, nb + ng :])
        return A

    def rhs(self, mats, K, v_body, phiI_gap) -> np.ndarray:
        """Right-hand sides (n, ncol) for body normal velocities v_body
        (nb, ncol) and incident potentials at the gap points (ng, ncol)
        (each with the leading (n_k,) axis of batched ``mats``)."""
        S, _ = mats
        nb, nl, ng = self.nb, self.nl, self.ng
        eps_k = 1j * self.gap_damping * self._k(K, S)
        ncol = v_body.shape[-1]
        if self.formulation == "source":
            R = np.zeros(S.shape[:-2] + (nb + nl + ng, ncol), dtype=complex)
            R[..., :nb, :] = v_body
            if ng:
                R[..., self.gap_rows, :] = -eps_k * phiI_gap
            return R
        R = -(S[..., :, :nb] @ v_body)
        if ng:
            R -= eps_k * (S[..., :, nb : nb + ng] @ phiI_gap)
        return R

    def solve_class(self, mats, K, sign, v_body, phiI_gap, E, Em):
        """Solve one symmetry class for several right-hand sides.

        Parameters
        ----------
        mats : (S, D_or_K) of :meth:`influence` (or :meth:`influence_batch`:
            then every array below and the results carry its leading (n_k,)
            axis, and K is (n_k,))
        K : float, 1/m
        sign : +1 (even or unmirrored) or -1 (odd); mirror images carry sign.
        v_body : (nb, ncol) complex
            Normal velocity d phi/dn on the (half) body panels.
        phiI_gap : (ng, ncol) complex
            Incident potential at the gap points for the damping-lid terms
            (zero columns for radiation problems).
        E, Em : (2, n_src) complex
            Far-field panel integrals exp(K eta -+ i K xi) of the source
            panels and of their mirror images (Em None when unmirrored).

        Returns
        -------
        phi_body : (nb, ncol) complex, potential at the body collocation points
        C : (2, ncol) complex, far-field amplitudes phi ~ C exp(K z +- i K y)
        """
        S, _ = mats
        x = np.linalg.solve(self.assemble(mats, K), self.rhs(mats, K, v_body, phiI_gap))
        if self.formulation == "source":
            phi = S[..., : self.nb, :] @ x
            C = -2j * np.pi * (E @ x)
            if Em is not None:
                C = C + sign * (-2j * np.pi) * (Em @ x)
            return phi, C
        C = self._far_field(E, x, v_body, phiI_gap, K, self.src)
        if Em is not None:
            C = C + sign * self._far_field(Em, x, v_body, phiI_gap, K, self.msrc)
        return x[..., : self.nb, :], C

    def _far_field(self, E, x, v_body, phiI_gap, K, src):
        """C = (1/2 pi) [int_B (phi dG_far/dn_q - G_far v) + int_i sigma G_far]
        + gap-lid term, with G_far = -2 pi i exp(K z +- i K y) exp(K eta -+ i K xi)."""
        nb, ng = self.nb, self.ng
        nq = src.normals[:nb]
        Kx = self._k(K, E)
        # fac[..., k, :] = K (n_eta - i sgn_k n_xi) for the two directions.
        sgn = np.array([1.0, -1.0])[:, None]
        fac = Kx * (nq[None, :, 1] - 1j * sgn * nq[None, :, 0])
        Eb = E[..., :, :nb]
        out = -1j * ((Eb * fac) @ x[..., :nb, :]) + 1j * (Eb @ v_body)
        out -= 1j * (E[..., :, nb + ng :] @ x[..., nb + ng :, :])
        if ng:
            out -= self.gap_damping * Kx * (E[..., :, nb : nb + ng] @ (x[..., nb : nb + ng, :] + phiI_gap))
        return out


def _checked_inputs(section, omega, rho, g, gap_damping, formulation):
    """(omega array, rho, g, gap damping) of :func:`solve`'s inputs; ValueError naming a bad one."""
    if not isinstance(section, Section):
        raise ValueError(f"section must be a swath_fe.hydro.Section, got {type(section).__name__}")
    if formulation not in ("potential", "source"):
        raise ValueError(f"formulation must be 'potential' or 'source', got {formulation!r}")
    return frequencies(omega), positive("rho", rho), positive("g", g), gap_damping_value(gap_damping)


def gap_damping_value(gap_damping) -> float:
    """``gap_damping`` as a float, ValueError naming it unless it is a finite number >= 0."""
    try:
        eps = float(gap_damping)
    except (TypeError, ValueError):
        raise ValueError(f"gap_damping must be a number >= 0, got {gap_damping!r}") from None
    if not (math.isfinite(eps) and eps >= 0):
        raise ValueError(f"gap_damping must be finite and >= 0, got {gap_damping!r}")
    return eps


def solve(
    section: Section,
    omega,
    *,
    rho: float = 1025.0,
    g: float = 9.81,
    irregular_removal: bool = True,
    gap_damping: float = 0.0,
    formulation: str = "potential",
    callback=None,
    richardson: bool = True,
    error_levels: int = 3,
) -> SectionSolution:
    """Solve the radiation and diffraction problems of one section.

    Parameters
    ----------
    section : Section
    omega : float or (n_omega,) array_like, rad/s
        Wave frequencies, each finite and > 0.
    rho : float, kg/m^3
    g : float, m/s^2
    irregular_removal : bool, default True
        Remove irregular frequencies of surface-piercing bodies with the
        interior waterplane (see the formulations below).
    gap_damping : float, default 0
        Dimensionless coefficient eps of the dissipative lid on the free
        surface between surface-piercing hulls, phi_z = K (1 + i eps) phi
        applied to the total potential.  0 is the undamped potential-flow
        problem; values of order 0.01-0.1 represent the 3D leakage and viscous
        damping of gap resonances that 2D theory lacks.
    formulation : {"potential", "source"}
        ``"potential"`` (default): Green's identity for the potential on the
        body.  ``"source"``: Frank's source distribution as in the report.
        Both use the same panels, Green function and twin-hull symmetry; see
        :class:`SectionProblem` for why the default converges faster.
    callback : callable, optional
        Called as ``callback(i, n_omega)`` after each frequency (progress bars).
    richardson : bool, default True
        Also solve the section with twice the panel size
        (:meth:`Section.coarsened`) and return the Richardson extrapolation
        of the two levels with its error estimate
        (:func:`swath_fe.hydro.richardson.extrapolate`).  When the section
        nests a level with four times the panel size (``section.nests(4)``,
        the default panelling) and ``error_levels`` is 3, that level is
        solved too, for the three-level error estimate of the extrapolant.
        Cost: about 1.3 (two levels) and 1.45 (three) times one level.
        False: the single level of ``section``'s panels.
    error_levels : {3, 2}, default 3
        2: skip the coarsest level and keep the two-level estimate (the strip
        stations, whose motions and loads carry their own two-level estimate:
        :func:`swath_fe.hydro.strips.solve_stations`).

    Returns
    -------
    SectionSolution
    """
    w, rho, g, eps = _checked_inputs(section, omega, rho, g, gap_damping, formulation)
    if error_levels not in (2, 3):
        raise ValueError(f"error_levels must be 2 or 3, got {error_levels!r}")

    if richardson:
        from .richardson import extrapolate

        kw = dict(rho=rho, g=g, irregular_removal=irregular_removal, gap_damping=eps, formulation=formulation,
                  richardson=False)
        coarse = solve(section.coarsened(2), w, **kw)
        fine = solve(section, w, callback=callback, **kw)  # progress counts the fine level
        coarsest = solve(section.coarsened(4), w, **kw) if (error_levels == 3 and section.nests(4)) else None
        return extrapolate(coarse, fine, coarsest=coarsest)
    return _solve_level(section, w, rho, g, irregular_removal, eps, formulation, callback, ())[0]


@dataclass(frozen=True)
class WaveColumns:
    """Diffraction problems of extra incident waves solved with a section's beam-sea matrices.

    The incident wave exp(K z + i K y s) for each s of ``sines`` (s = sin beta
    of a heading beta: the zero-speed strip approximation's incident wave in
    the section plane, :func:`swath_fe.hydro.oblique.solve_strip_headings`),
    on the same panels, matrices and frequencies as the beam sea of one
    :class:`SectionSolution` level.

    Attributes
    ----------
    sines : tuple of float, each in [-1, 1]
    phi : (n_s, n_omega, n_panels) complex, m^2/s per m of wave amplitude
        The diffraction potential at the whole section's panel midpoints.
    amplitude : (n_s, n_omega, 2) complex
        Its far-field wave elevation amplitudes toward +y and -y, per unit
        wave amplitude (as :attr:`SectionSolution.diffraction_amplitude`).
    """

    sines: tuple
    phi: np.ndarray
    amplitude: np.ndarray


def solve_waves(section: Section, omega, sines, *, rho: float = 1025.0, g: float = 9.81,
                irregular_removal: bool = True, gap_damping: float = 0.0, formulation: str = "potential",
                callback=None, richardson: bool = True):
    """:func:`solve` (two panel levels, ``error_levels=2``, when ``richardson``)
    and, with each level's own matrices, the diffraction problems of the
    incident waves of ``sines`` (:class:`WaveColumns`).

    The extra problems are separate right-hand sides of the same systems,
    solved after the beam sea's (so the SectionSolution is bitwise that of
    :func:`solve`); the influence matrices, the dominant cost, are built once.

    Returns
    -------
    (SectionSolution, tuple of WaveColumns): the solution as :func:`solve`
    returns it, and the extra problems per level (coarse, fine; one level
    without ``richardson``).
    """
    w, rho, g, eps = _checked_inputs(section, omega, rho, g, gap_damping, formulation)
    sn = tuple(float(v) for v in sines)
    if not sn or not all(math.isfinite(v) and -1.0 <= v <= 1.0 for v in sn):
        raise ValueError(f"solve_waves: sines must be a non-empty sequence of numbers in [-1, 1], got {sines!r}")
    args = (rho, g, irregular_removal, eps, formulation)
    if not richardson:
        sol, waves = _solve_level(section, w, *args, callback, sn)
        return sol, (waves,)
    from .richardson import extrapolate

    coarse, wc = _solve_level(section.coarsened(2), w, *args, None, sn)
    fine, wf = _solve_level(section, w, *args, callback, sn)
    return extrapolate(coarse, fine), (wc, wf)


def _solve_level(section: Section, w, rho, g, irregular_removal, eps, formulation, callback, sines):
    """One panel level of :func:`solve`, and the extra incident waves of
    ``sines`` (a :class:`WaveColumns`, or None for none)."""
    prob = SectionProblem(section, irregular_removal=irregular_removal, gap_damping=eps, formulation=formulation)
    body = prob.body
    nb, ng = prob.nb, prob.ng
    mirror = prob.mirror
    full = section.full_panels()
    nfull = full.n
    y_h, z_h = body.midpoints.T
    n2h, n3h = body.normals.T
    n4h = y_h * n3h - z_h * n2h
    gap_pts = prob.field[prob.gap_rows] if ng else np.zeros((0, 2))

    K_all = w**2 / g
    lam_min = 2 * np.pi / K_all.max()
    if body.lengths.max() > lam_min / 5:
        warnings.warn(
            f"largest panel ({body.lengths.max():.3g} m) exceeds a fifth of the shortest wavelength "
            f"({lam_min:.3g} m); refine the panelling (n_panels or panel_size)",
            PanelResolutionWarning,
            stacklevel=3,
        )

    nw = w.size
    phi = np.zeros((nw, 5, nfull), dtype=complex)
    rad_amp = np.zeros((nw, 3, 2), dtype=complex)
    dif_amp = np.zeros((nw, 2), dtype=complex)
    ns = len(sines)
    phi_x = np.zeros((ns, nw, nfull), dtype=complex)
    amp_x = np.zeros((ns, nw, 2), dtype=complex)

    nh = nb  # half (or whole, unmirrored) body panels
    step = prob.chunk_size()
    for a in range(0, nw, step):
        sl = slice(a, min(a + step, nw))
        om, K = w[sl], K_all[sl]
        mats = prob.influence_batch(K)
        o1, K1 = om[:, None], K[:, None]
        c = (-1j * g / om)[:, None]
        ekz = np.exp(K1 * z_h)
        cosy, siny = np.cos(K1 * y_h), np.sin(K1 * y_h)
        E = np.stack([_panel_exp_integral(prob.src, K, +1.0), _panel_exp_integral(prob.src, K, -1.0)], axis=1)
        Em = (
            np.stack([_panel_exp_integral(prob.msrc, K, +1.0), _panel_exp_integral(prob.msrc, K, -1.0)], axis=1)
            if mirror
            else None
        )
        ekg = np.exp(K1 * gap_pts[:, 1])
        gI_e = c * ekg * np.cos(K1 * gap_pts[:, 0])
        gI_o = c * ekg * 1j * np.sin(K1 * gap_pts[:, 0])
        zero_g = np.zeros((K.size, ng), dtype=complex)
        if not mirror:
            # Columns: sway, heave, roll, diffraction.
            dI = c * K1 * ekz * (cosy + 1j * siny) * (n3h + 1j * n2h)
            V = np.stack([-1j * o1 * n2h, -1j * o1 * n3h, -1j * o1 * n4h, -dI], axis=-1)
            G = np.stack([zero_g, zero_g, zero_g, gI_e + gI_o], axis=-1)
            ph, C = prob.solve_class(mats[0], K, 1.0, V, G, E, None)
            phi[sl, 2], phi[sl, 3], phi[sl, 4], phi[sl, 1] = np.moveaxis(ph, -1, 0)
            Cp, Cm = C[:, 0], C[:, 1]
        else:
            dIe = c * K1 * ekz * (n3h * cosy - n2h * siny)
            dIo = c * K1 * ekz * (1j * n3h * siny + 1j * n2h * cosy)
            Ve = np.stack([-1j * o1 * n3h, -dIe], axis=-1)
            Ge = np.stack([zero_g, gI_e], axis=-1)
            Vo = np.stack([-1j * o1 * n2h, -1j * o1 * n4h, -dIo], axis=-1)
            Go = np.stack([zero_g, zero_g, gI_o], axis=-1)
            pe, Ce = prob.solve_class(mats[0], K, 1.0, Ve, Ge, E, Em)
            po, Co = prob.solve_class(mats[1], K, -1.0, Vo, Go, E, Em)
            # Whole section: half panels, then their mirror images.
            phi[sl, 3, :nh] = pe[:, :, 0]
            phi[sl, 3, nh:] = pe[:, :, 0]
            phi[sl, 2, :nh] = po[:, :, 0]
            phi[sl, 2, nh:] = -po[:, :, 0]
            phi[sl, 4, :nh] = po[:, :, 1]
            phi[sl, 4, nh:] = -po[:, :, 1]
            phi[sl, 1, :nh] = pe[:, :, 1] + po[:, :, 2]
            phi[sl, 1, nh:] = pe[:, :, 1] - po[:, :, 2]
            # Columns in the order sway, heave, roll, diffraction.
            Cp = np.stack([Co[:, 0, 0], Ce[:, 0, 0], Co[:, 0, 1], Ce[:, 0, 1] + Co[:, 0, 2]], axis=-1)
            Cm = np.stack([Co[:, 1, 0], Ce[:, 1, 0], Co[:, 1, 1], Ce[:, 1, 1] + Co[:, 1, 2]], axis=-1)

        amp_p = (1j * om / g)[:, None] * Cp
        amp_m = (1j * om / g)[:, None] * Cm
        rad_amp[sl, :, 0] = amp_p[:, :3]
        rad_amp[sl, :, 1] = amp_m[:, :3]
        dif_amp[sl, 0] = amp_p[:, 3]
        dif_amp[sl, 1] = amp_m[:, 3]
        if ns:
            # The extra incident waves exp(K z + i K s y): separate systems on the same matrices, so the
            # beam sea's columns above are bitwise those of a solve without them.
            ph_x, C_x = _extra_waves(prob, mats, K, c, K1, ekz, gap_pts, sines, E, Em, mirror)
            phi_x[:, sl] = ph_x
            amp_x[:, sl] = (1j * om / g)[None, :, None] * C_x
        if callback is not None:
            for iw in range(sl.start, sl.stop):
                callback(iw + 1, nw)

    panels = _full_panels(section, full)
    yF, zF = panels.midpoints.T
    phi[:, 0, :] = (-1j * g / w)[:, None] * np.exp(K_all[:, None] * zF + 1j * K_all[:, None] * yF)
    pressure = 1j * (w * rho)[:, None, None] * phi

    gn = panels.generalized_normals() * panels.lengths[:, None]  # (n, 3)
    # F_i = sum p_k n_i dl = (w^2 A + i w B) for the radiation potentials.
    Frad = np.einsum("wkp,pi->wik", pressure[:, 2:5, :], gn)
    added_mass = Frad.real / w[:, None, None] ** 2
    damping = Frad.imag / w[:, None, None]
    fk = pressure[:, 0, :] @ gn
    excitation = fk + pressure[:, 1, :] @ gn
    # Haskind: F_j = F_FK + rho int phi_j d(phi_I)/dn dl.
    n2, n3 = panels.normals.T
    dphiI = phi[:, 0, :] * K_all[:, None] * (n3 + 1j * n2)[None, :]
    haskind = fk + rho * np.einsum("wjp,wp->wj", phi[:, 2:5, :] * panels.lengths, dphiI)

    waves = WaveColumns(sines=tuple(sines), phi=phi_x, amplitude=amp_x) if ns else None
    return SectionSolution(
        omega=w,
        wavenumber=K_all,
        added_mass=added_mass,
        damping=damping,
        excitation=excitation,
        excitation_haskind=haskind,
        froude_krylov=fk,
        pressure=pressure,
        radiated_amplitude=rad_amp,
        diffraction_amplitude=dif_amp,
        panels=panels,
        rho=rho,
        g=g,
        segments=section.contour_segments(),
        options={
            "formulation": formulation,
            "irregular_removal": bool(irregular_removal),
            "gap_damping": eps,
            "n_body_panels": nb,
            "n_lid_panels": prob.nl,
            "n_gap_panels": ng,
            "mirror": mirror,
        },
    ), waves


def incident_wave_conditions(c, K, ekz, y, n2, n3, gy, ekg, s, *, mirror: bool):
    """Right-hand sides of the diffraction problem of the incident wave phi_I = c exp(K z + i K s y).

    ``s`` = sin beta (the section-plane wave of heading beta; 1 is the beam sea toward +y), ``c`` =
    -i g / omega.  The body condition is -d phi_I / dn at the body panels (midpoints ``y``, normals
    ``n2``, ``n3``, ``ekz`` = exp(K z) there); the gap lid takes phi_I itself (``gy``, ``ekg`` = exp(K z)
    there).  Arguments broadcast (a scalar K and (n,) panels, or (n_k, 1) and (n_k, n)).

    Returns
    -------
    ((V, G),) for a section without mirror symmetry, or ((V_even, G_even), (V_odd, G_odd)) on the half
    panels of one mirrored about y = 0.
    """
    ky = s * K
    if not mirror:
        return ((-(c * K * ekz * np.exp(1j * ky * y) * (n3 + 1j * s * n2)), c * ekg * np.exp(1j * ky * gy)),)
    cosy, siny = np.cos(ky * y), np.sin(ky * y)
    return ((-(c * K * ekz * (n3 * cosy - s * n2 * siny)), c * ekg * np.cos(ky * gy)),
            (-(c * K * ekz * (1j * n3 * siny + 1j * s * n2 * cosy)), c * ekg * 1j * np.sin(ky * gy)))


def _extra_waves(prob: SectionProblem, mats, K, c, K1, ekz, gap_pts, sines, E, Em, mirror):
    """The diffraction problems of the incident waves exp(K z + i K s y), s in
    ``sines``, on one frequency batch's matrices: the potential on the whole
    section's panels (n_s, n_k, n_panels) and the far-field coefficients
    (n_s, n_k, 2) of :meth:`SectionProblem.solve_class`."""
    y_h, z_h = prob.body.midpoints.T
    n2h, n3h = prob.body.normals.T
    ekg = np.exp(K1 * gap_pts[:, 1])
    parts = [incident_wave_conditions(c, K1, ekz, y_h, n2h, n3h, gap_pts[:, 0], ekg, s, mirror=mirror)
             for s in sines]

    def stacked(sym, k):  # (n_k, n, n_s): one column per incident wave
        return np.stack([p[sym][k] for p in parts], axis=-1)

    if not mirror:
        ph, C = prob.solve_class(mats[0], K, 1.0, stacked(0, 0), stacked(0, 1), E, None)
        return np.moveaxis(ph, -1, 0), np.moveaxis(C, -1, 0)
    pe, Ce = prob.solve_class(mats[0], K, 1.0, stacked(0, 0), stacked(0, 1), E, Em)
    po, Co = prob.solve_class(mats[1], K, -1.0, stacked(1, 0), stacked(1, 1), E, Em)
    ph = np.concatenate([pe + po, pe - po], axis=1)  # (n_k, 2 nb, n_s): half panels, then their images
    return np.moveaxis(ph, -1, 0), np.moveaxis(Ce + Co, -1, 0)


def _full_panels(section: Section, full: PanelSet) -> Panels:
    if section.mirror:
        nh = section.panels.n
        pos = np.zeros(full.n, dtype=bool)
        pos[:nh] = True
    else:
        ymin = {k: float(b.vertices[:, 0].min()) for k, b in enumerate(section.bodies)}
        pos = np.array([ymin[int(k)] > 0 for k in full.body], dtype=bool)
    return Panels(
        start=full.start,
        end=full.end,
        midpoints=full.midpoints,
        normals=full.normals,
        lengths=full.lengths,
        body=full.body,
        positive_side=pos,
    )


def section_panels(section: Section) -> Panels:
    """The :class:`Panels` of the whole section (the given panels, then their
    mirror images for a mirrored section), as every solution of it carries."""
    return _full_panels(section, section.full_panels())
