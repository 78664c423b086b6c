"""The section's incident and diffraction problems in oblique waves at zero speed.

A long cylinder of constant section in waves of heading beta (theory.md
section 1: the direction the waves travel toward, from +x toward +y) has the
incident potential

    phi_I = -i (g / w) exp(K z + i K y sin beta) exp(i kx x),   kx = K cos beta,

and, the body being uniform in x, a diffraction potential of the same x
phase, phi_D = phi_d(y, z) exp(i kx x).  The section part solves the exact
two-dimensional problem of the long cylinder (docs/theory/oblique.md):
phi_yy + phi_zz = kx^2 phi, phi_z = K phi on z = 0, outgoing waves
exp(K z +- i m0 y) with m0 = K |sin beta|, and d phi_d/dn = -d phi_I/dn on the
section contour.  It is solved with the panels, the potential formulation
(Green's identity), the interior-lid extinction rows and the twin-hull
symmetry of :mod:`.solver`, with the oblique-wave Green function of
:mod:`.green_oblique` in place of the 2D one.  At beta = 90 degrees kx = 0 and
the Green function, the panels, the matrices and the linear systems are those
of :func:`.solver.solve` (the correction is skipped, not evaluated), so the
result equals the beam-sea one to round-off.

Symmetry: G_k depends on |y - xi|, so a mirrored (twin) section is still solved
on one demihull as an even and an odd problem.  The incident wave is not
symmetric about y = 0 at any heading: its body condition is split into the
even part (cos(K y sin beta)) and the odd part (i sin(K y sin beta)), each
solved in its class, and the diffraction potential on the image demihull is
even part minus odd part.  Heave radiation is even, sway and roll odd.

Head and following seas: the long-cylinder problem is singular there
(m0 -> 0); ``model="auto"`` takes the Salvesen-Tuck-Faltinsen strip model
within 1.15 deg of them and the exact problem elsewhere.  beta and
180 - beta are one section problem, and on a mirrored section so are -beta
and 180 + beta (its y-mirror): :func:`oblique_key` names the problem that
serves a heading and :func:`for_heading` turns its solution into that
heading's.

The radiation problems of strip theory do not depend on the heading (they
are the 2D problems of :func:`.solver.solve`, kx = 0); the radiation
potentials returned here are those of the same oblique problem (a section
oscillating with the x phase exp(i kx x)), which the Haskind relation needs.

May import numpy, the ground floor and the hydro modules section, solver,
green_oblique, influence and richardson.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..validators import frequencies, positive
from .green_oblique import METHODS, CorrectionPlan, section_wavenumbers
from .section import PanelSet, Section
from .richardson import extrapolate
from .solver import (POTENTIALS, Panels, SectionProblem, gap_damping_value, incident_wave_conditions,
                     section_panels, solve_waves)

N_GAUSS = 2  # points per panel for the smooth correction C (2 -> 6 changes the forces by < 1.4e-6)
_GX, _GW = np.polynomial.legendre.leggauss(N_GAUSS)


@dataclass(frozen=True)
class ObliqueSolution:
    """One section in waves of one heading: per unit length and unit wave amplitude.

    Every complex amplitude is the section value at x = 0; at station x it is
    multiplied by :meth:`x_phase` (the incident wave's exp(i K x cos beta)).
    Modes (sway, heave, roll) about the origin (centreplane, calm waterline).

    Attributes
    ----------
    omega : (n_omega,) float, rad/s
    wavenumber : (n_omega,) float, 1/m   K = w^2 / g
    heading : float, degrees   (theory.md: toward which the waves travel)
    kx : (n_omega,) float, 1/m   K cos beta, the axial wavenumber
    m0 : (n_omega,) float, 1/m   K |sin beta|, the section-plane wavenumber of the scattered waves
        (of the exact problem; the "strip" model scatters at K)
    pressure : (n_omega, 5, n_panels) complex, Pa
        i w rho phi at the panel midpoints for the potentials of
        :data:`~.solver.POTENTIALS`: incident and diffraction per unit wave
        amplitude; sway, heave and roll per unit motion amplitude (m, m, rad)
        of the oblique radiation problems (motion with the x phase exp(i kx x);
        for the Haskind relation, not the heading-independent radiation of
        strip theory).
    froude_krylov : (n_omega, 3) complex, N/m, N/m, N m/m per m of wave amplitude
    excitation : (n_omega, 3) complex
        Froude-Krylov plus diffraction, from the diffraction pressure.
    excitation_haskind : (n_omega, 3) complex
        The same from the oblique radiation potentials (Haskind relation).
    diffraction_amplitude : (n_omega, 2) complex
        Far-field wave elevation of the diffraction potential per unit wave
        amplitude toward y -> +inf (index 0) and y -> -inf (index 1):
        eta_D ~ a exp(+-i m0 y) exp(i kx x) (with the "strip" model the
        scattered waves have the wavenumber K instead of m0).  For the exact
        model the energy flux across y is conserved: |R|^2 + |T|^2 = 1 with
        T = 1 + a (down-wave side) and R = a (up-wave side).
    panels : Panels
    rho, g : float
    options : dict
    error : dict of str to float array
        For ``richardson=True``: the estimated absolute error of each
        extrapolated quantity (``excitation``, ``excitation_haskind``,
        ``froude_krylov``, ``diffraction_amplitude``), as
        :func:`.richardson.extrapolate` gives them; empty for one level.
    levels : tuple
        ``(coarse, fine)`` single-level solutions behind an extrapolated one.
    richardson_weight : (n_omega,) float or None
        :func:`.richardson.blend_weight` of the two levels.
    """

    omega: np.ndarray
    wavenumber: np.ndarray
    heading: float
    kx: np.ndarray
    m0: np.ndarray
    pressure: np.ndarray
    froude_krylov: np.ndarray
    excitation: np.ndarray
    excitation_haskind: np.ndarray
    diffraction_amplitude: np.ndarray
    panels: Panels
    rho: float
    g: float
    options: dict
    error: dict = field(default_factory=dict)
    levels: tuple = ()
    richardson_weight: np.ndarray | None = None

    def x_phase(self, x) -> np.ndarray:
        """(n_omega, n_x) complex: exp(i K x cos beta) at stations x (m), the
        factor that takes every amplitude of this solution from x = 0 to x."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        c = 0.0 if self.heading % 180.0 == 90.0 else math.cos(math.radians(self.heading))
        return np.exp(1j * (self.wavenumber * c)[:, None] * x[None, :])

    def force(self, which, mask=None) -> np.ndarray:
        """(n_omega, 3) complex: integral of one potential's pressure times
        (n2, n3, n4) dl over the panels (all, or ``mask``), N/m, N/m, N m/m."""
        k = POTENTIALS.index(which) if isinstance(which, str) else int(which)
        gn = self.panels.generalized_normals() * self.panels.lengths[:, None]
        if mask is not None:
            gn = gn * np.asarray(mask, dtype=float)[:, None]
        return self.pressure[:, k, :] @ gn


def _gauss_points(ps: PanelSet, n: int):
    """(n, N_GAUSS, 2) chord points and (n, N_GAUSS) weights (m) of each panel."""
    a, b = ps.start[:n], ps.end[:n]
    t = 0.5 * (1.0 + _GX)
    q = a[:, None, :] + t[None, :, None] * (b - a)[:, None, :]
    w = 0.5 * _GW[None, :] * ps.lengths[:n, None]
    return q, w


class _CorrectionIntegrals:
    """Panel integrals of the correction C = G_k - G_2D(m0) from one source
    panel set, for every frequency of one heading.

    Parameters
    ----------
    field : (m, 2) float, m   collocation points
    src : PanelSet   source panels (the first nb are the body's)
    nb : int
    cos_beta : float   |cos beta| = kx / K
    method : str   :data:`.green_oblique.METHODS`
    """

    def __init__(self, field, src: PanelSet, nb: int, cos_beta: float, method: str):
        m, n = field.shape[0], src.n
        q, w = _gauss_points(src, n)
        P = np.broadcast_to(field[:, None, None, :], (m, n, N_GAUSS, 2))
        Q = np.broadcast_to(q[None], (m, n, N_GAUSS, 2))
        self.plan = CorrectionPlan(P[..., 0], P[..., 1], Q[..., 0], Q[..., 1], cos_beta, method=method)
        self.shape = (m, n, N_GAUSS)
        self.w = w
        self.nb = nb
        self.nrm = src.normals[:nb]

    def matrices(self, K, m0):
        """S (n_K, m, n) complex, m: int C ds over each source panel, and
        Kd (n_K, m, nb) complex: int dC/dn_q ds over the body panels, n_q the
        panel normal (into the body), as in :class:`.influence.WaveInfluence`;
        at the wavenumbers K and m0 (n_K,)."""
        C, Cy, _, Ceta = self.plan.parts(K, m0, z_derivative=False)
        shape = (len(K),) + self.shape
        nb, w = self.nb, self.w
        # d/dn_q = n_xi d/dxi + n_eta d/deta, and dC/dxi = -dC/dy.
        w_xi = -w[:nb] * self.nrm[:, None, 0]
        w_eta = w[:nb] * self.nrm[:, None, 1]
        S = np.empty((len(K),) + self.shape[:2], dtype=complex)
        Kd = np.empty((len(K), self.shape[0], nb), dtype=complex)
        for k in range(2):  # real, imaginary part
            Ck, Cyk, Cek = C[k].reshape(shape), Cy[k].reshape(shape), Ceta[k].reshape(shape)
            s_k = np.einsum("kmng,ng->kmn", Ck, w)
            d_k = np.einsum("kmng,ng->kmn", Cyk[:, :, :nb], w_xi) + np.einsum("kmng,ng->kmn", Cek[:, :, :nb], w_eta)
            if k == 0:
                S.real, Kd.real = s_k, d_k
            else:
                S.imag, Kd.imag = s_k, d_k
        return S, Kd


_FREQ_CHUNK = 8  # frequencies whose correction integrals are evaluated together
_CHUNK_VALUES = 2_000_000  # at most this many (frequency, pair) values per array of a chunk (16 MB)


def _heading(beta) -> float:
    try:
        b = float(beta)
    except (TypeError, ValueError):
        raise ValueError(f"heading beta must be a number of degrees, got {beta!r}") from None
    if not math.isfinite(b):
        raise ValueError(f"heading beta must be finite, got {beta!r}")
    return b % 360.0


#: The exact model needs |sin beta| at least this (1.15 deg off head or following seas, where the
#: long-cylinder problem is singular); ``model="auto"`` takes the strip model nearer them.
MIN_SIN_HEADING = 0.02
MODELS = ("exact", "strip", "auto")


def _sin_heading(b: float) -> float:
    """sin(beta) of a heading b in [0, 360) degrees, exact at 0, 90, 180 and 270."""
    if b % 180.0 == 0.0:
        return 0.0
    if b % 180.0 == 90.0:
        return 1.0 if b == 90.0 else -1.0
    return math.sin(math.radians(b))


def resolved_model(model: str, beta) -> str:
    """The section model :func:`solve_oblique` uses at heading beta (degrees):
    ``model`` itself, or for ``"auto"`` ``"exact"`` where |sin beta| >=
    :data:`MIN_SIN_HEADING` and ``"strip"`` nearer head and following seas."""
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if model != "auto":
        return model
    return "exact" if abs(_sin_heading(_heading(beta))) >= MIN_SIN_HEADING else "strip"


EXTRAPOLATED = ("excitation", "excitation_haskind", "froude_krylov", "diffraction_amplitude")
_MIRROR_SIGN = np.array([-1.0, 1.0, -1.0])  # (sway, heave, roll) under y -> -y


def oblique_key(beta, mirror: bool = False) -> float:
    """The canonical heading (degrees) whose section solution serves heading beta.

    kx enters the section problem as kx^2 and the incident wave's section
    part exp(K z + i K y sin beta) is the same for beta and 180 - beta, so
    both are one section problem; only :meth:`ObliqueSolution.x_phase`
    differs.  The key is beta folded onto [0, 90] and [270, 360).  With
    ``mirror=True`` (a section mirrored about y = 0, ``Section(mirror=True)``)
    -beta is its y-mirror image too, and the key is in [0, 90].
    """
    b = _heading(beta)
    if 90.0 < b < 270.0:
        b = (180.0 - b) % 360.0
    if mirror and b >= 270.0:
        b = 360.0 - b
    return float(b)


def for_heading(sol: ObliqueSolution, beta) -> ObliqueSolution:
    """The solution at heading beta from the solution ``sol`` of the same
    section problem (:func:`oblique_key`): relabelled (heading, hence
    x_phase), and for a mirrored section whose key is reached through
    -beta also mirrored in y (the two demihulls' incident and diffraction
    pressures swapped, sway and roll forces of opposite sign, the far-field
    amplitudes toward +y and -y swapped; the radiation potentials, which
    depend on kx^2 only, unchanged).  Richardson levels are converted too.

    Raises
    ------
    ValueError
        If beta is not served by ``sol`` (its key differs).
    """
    mirror = bool(sol.options.get("mirror", False))
    b = _heading(beta)
    if not math.isclose(oblique_key(b, mirror), oblique_key(sol.heading, mirror), rel_tol=0.0, abs_tol=1e-9):
        raise ValueError(f"for_heading: the solution at {sol.heading!r} deg does not serve heading {beta!r} deg "
                         f"(section problems {oblique_key(sol.heading, mirror)!r} and {oblique_key(b, mirror)!r} "
                         f"deg{', mirrored section' if mirror else ''})")
    levels = tuple(for_heading(lv, b) for lv in sol.levels)
    if _sin_heading(b) * _sin_heading(sol.heading) >= 0.0:
        return replace(sol, heading=b, levels=levels)
    n = sol.pressure.shape[-1] // 2
    pressure = sol.pressure.copy()
    pressure[:, :2] = np.concatenate([sol.pressure[:, :2, n:], sol.pressure[:, :2, :n]], axis=-1)
    error = dict(sol.error)
    if "diffraction_amplitude" in error:
        error["diffraction_amplitude"] = error["diffraction_amplitude"][:, ::-1].copy()
    return replace(sol, heading=b, levels=levels, pressure=pressure,
                   froude_krylov=sol.froude_krylov * _MIRROR_SIGN, excitation=sol.excitation * _MIRROR_SIGN,
                   excitation_haskind=sol.excitation_haskind * _MIRROR_SIGN,
                   diffraction_amplitude=sol.diffraction_amplitude[:, ::-1].copy(), error=error)


def solve_oblique(section: Section, omega, beta, *, rho: float = 1025.0, g: float = 9.81,
                  irregular_removal: bool = True, gap_damping: float = 0.0, model: str = "exact",
                  richardson: bool = False, ray_method: str = "table") -> ObliqueSolution:
    """Incident, diffraction and exciting forces of a section at heading beta.

    Parameters
    ----------
    section : Section
        Any section :func:`.solver.solve` takes (mirrored twin hulls included).
    omega : float or (n_omega,) array_like, rad/s
    beta : float, degrees
        Wave heading (toward which the waves travel, from +x toward +y); 90
        is the beam sea of :func:`.solver.solve`.  |sin beta| must be at least
        :data:`MIN_SIN_HEADING` (model "exact"): the long-cylinder problem is singular
        at head and following seas (m0 -> 0, the scattered waves' amplitude
        grows as 1 / sin beta; docs/theory/oblique.md).
    rho, g : float
    irregular_removal : bool, default True
        Extinction rows on the interior waterplane, as :func:`.solver.solve`.
    gap_damping : float, default 0
        The dissipative lid between surface-piercing hulls of
        :func:`.solver.solve` (phi_z = K (1 + i eps) phi on the total
        potential), with the oblique incident wave's section part.
    model : {"exact", "strip", "auto"}
        ``"exact"`` (default): the long-cylinder problem with the oblique
        Green function.  ``"strip"``: the zero-speed strip approximation of
        Salvesen, Tuck & Faltinsen (1970): the incident wave's body
        condition at heading beta, but the 2D Laplace problem with the
        scattered waves at K (the kx^2 term neglected; docs/theory/oblique.md
        gives its error on a long twin); it holds at every heading, 0 and 180
        included (kx = K, m0 = 0 in the x phase; the section problem at K).
        ``"auto"`` (for the strip pipeline): ``"exact"`` where the heading
        has |sin beta| >= :data:`MIN_SIN_HEADING`, ``"strip"`` within 1.15 deg
        of head and following seas, where the long-cylinder problem is
        singular (:func:`resolved_model`; ``options["model"]`` records the
        one used).
    richardson : bool, default False
        Also solve ``section.coarsened(2)`` and return the Richardson
        extrapolation of the integrated quantities (:data:`EXTRAPOLATED`),
        the consistent panel pressures and the error estimates, exactly as
        :func:`.solver.solve` with ``error_levels=2`` does (so that at
        90 deg the two agree to round-off).

    Returns
    -------
    ObliqueSolution

    Raises
    ------
    ValueError
        On a bad section, frequency or heading, naming the value.
    """
    return solve_oblique_group(section, omega, (beta,), rho=rho, g=g, irregular_removal=irregular_removal,
                               gap_damping=gap_damping, model=model, richardson=richardson,
                               ray_method=ray_method)[0]


def problem_group(model: str, beta) -> tuple:
    """The key of the section matrices heading beta (degrees) is solved with
    under ``model`` (:data:`MODELS`): headings with equal keys share them
    (:func:`solve_oblique_group`).  The strip model solves every heading with
    the 2D matrices at K, so all its headings share ``("strip",)``; the exact
    problem's Green function depends on kx = K |cos beta|, so its headings
    share only with the same |cos beta|."""
    m = resolved_model(model, beta)
    if m == "strip":
        return ("strip",)
    return ("exact", round(abs(math.cos(math.radians(_heading(beta)))), 12))


def solve_oblique_group(section: Section, omega, betas, *, rho: float = 1025.0, g: float = 9.81,
                        irregular_removal: bool = True, gap_damping: float = 0.0, model: str = "exact",
                        richardson: bool = False, ray_method: str = "table") -> tuple:
    """:func:`solve_oblique` at several headings that share the section's
    matrices (one :func:`problem_group`): each frequency's influence matrices,
    corrections and LU factorisation are built once and serve every heading's
    incident wave as one more right-hand side (the strip model's headings, all
    at the 2D matrices at K, cost little more than one).

    Parameters
    ----------
    betas : sequence of float, degrees, all of one :func:`problem_group`
    (the others as :func:`solve_oblique`)

    Returns
    -------
    tuple of ObliqueSolution, one per heading of ``betas``, in their order;
    each equal to :func:`solve_oblique` at that heading to round-off.

    Raises
    ------
    ValueError
        On a bad section, frequency or heading, or headings of different groups.
    """


    if not isinstance(section, Section):
        raise ValueError(f"section must be a swath_fe.hydro.Section, got {type(section).__name__}")
    w = frequencies(omega)
    rho = positive("rho", rho)
    g = positive("g", g)
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if ray_method not in METHODS:
        raise ValueError(f"ray_method must be one of {METHODS}, got {ray_method!r}")
    try:
        raw = list(betas)
    except TypeError:
        raise ValueError(f"headings must be a sequence of degrees, got {betas!r}") from None
    if not raw:
        raise ValueError("solve_oblique_group: no heading given")
    bs = [_heading(beta) for beta in raw]
    eps = gap_damping_value(gap_damping)
    requested, model = model, resolved_model(model, bs[0])
    groups = {problem_group(requested, b) for b in bs}
    if len(groups) > 1:
        raise ValueError(f"solve_oblique_group: headings {raw!r} deg need different section matrices "
                         f"(groups {sorted(groups)!r}); solve each group on its own")
    for beta, b in zip(raw, bs):
        if model == "exact" and abs(_sin_heading(b)) < MIN_SIN_HEADING:
            raise ValueError(f"heading beta = {beta!r} deg is within {math.degrees(math.asin(MIN_SIN_HEADING)):.2f} "
                             "deg of head or following seas, where the long-cylinder problem is singular "
                             "(|sin beta| must be >= MIN_SIN_HEADING; model='auto' takes the strip model there)")
    if richardson:
        kw = dict(rho=rho, g=g, irregular_removal=irregular_removal, gap_damping=eps, model=requested, richardson=False,
                  ray_method=ray_method)
        coarse = solve_oblique_group(section.coarsened(2), w, bs, **kw)
        fine = solve_oblique_group(section, w, bs, **kw)
        return tuple(extrapolate(c, f, names=EXTRAPOLATED) for c, f in zip(coarse, fine))
    b = bs[0]  # the matrices' heading (every heading of the group has its |cos beta|, or the strip model's K)
    nh = len(bs)
    s_bs = [_sin_heading(v) for v in bs]
    prob = SectionProblem(section, irregular_removal=irregular_removal, gap_damping=eps, formulation="potential")
    nb = prob.nb
    mirror = prob.mirror
    body = prob.body
    y_h, z_h = body.midpoints.T
    n2h, n3h = body.normals.T
    n4h = y_h * n3h - z_h * n2h
    K_all = w**2 / g
    kx_all, m0_all = section_wavenumbers(K_all, b)
    if model == "strip":
        # The section problem of the strip approximation: 2D Laplace (kx = 0
        # in the field equation), scattered waves at K; the x phase stays.
        kx_field, m0_field = np.zeros_like(K_all), K_all
    else:
        kx_field, m0_field = kx_all, m0_all
    full = section.full_panels()
    nw, nfull = w.size, full.n
    # the radiation potentials (sway, heave, roll) are the group's; incident and diffraction per heading
    phi_rad = np.zeros((nw, 3, nfull), dtype=complex)
    phi_dif = np.zeros((nh, nw, nfull), dtype=complex)
    nl, ng = prob.nl, prob.ng

    def part(a, b_):  # panels a:b_ of the unknowns' panel set, then their images
        sets = [PanelSet(ps.start[a:b_], ps.end[a:b_], ps.body[a:b_]) for ps in ([prob.src, prob.msrc] if mirror
                                                                                 else [prob.src])]
        return PanelSet.concat(sets)

    gaps, lids = part(nb, nb + ng), part(nb + ng, nb + ng + nl)
    # The diffraction problems' potential on the gap lid and their interior-lid layer.
    phi_gap = np.zeros((nh, nw, gaps.n), dtype=complex)
    sigma = np.zeros((nh, nw, lids.n), dtype=complex)
    yg = prob.field[prob.gap_rows, 0] if ng else np.zeros(0)
    oblique = model == "exact" and bool(np.any(kx_field > 0.0))
    if oblique:
        cos_b = abs(math.cos(math.radians(b)))
        ops = [_CorrectionIntegrals(prob.field, prob.src, nb, cos_b, ray_method)]
        if mirror:
            ops.append(_CorrectionIntegrals(prob.field, prob.msrc, nb, cos_b, ray_method))
        # Fewer frequencies a chunk on large sections, to bound the pair arrays' memory.
        n_chunk = max(1, min(_FREQ_CHUNK, _CHUNK_VALUES // max(op.plan.n for op in ops)))
    else:
        n_chunk = _FREQ_CHUNK
    for iw in range(nw):
        om, K = w[iw], K_all[iw]
        j = iw % n_chunk
        if j == 0:  # the 2D matrices and the corrections of the next few frequencies at once
            sl = slice(iw, min(iw + n_chunk, nw))
            infl = prob.influence_batch(m0_field[sl])
            if oblique:
                chunk = [op.matrices(K_all[sl], m0_field[sl]) for op in ops]
        mats = [(S[j], X[j]) for S, X in infl]
        if oblique:
            Cd = (chunk[0][0][j], chunk[0][1][j])
            if mirror:
                Cm = (chunk[1][0][j], chunk[1][1][j])
                mats = [(mats[0][0] + Cd[0] + Cm[0], mats[0][1] + Cd[1] + Cm[1]),
                        (mats[1][0] + Cd[0] - Cm[0], mats[1][1] + Cd[1] - Cm[1])]
            else:
                mats = [(mats[0][0] + Cd[0], mats[0][1] + Cd[1])]
        c = -1j * g / om
        ekz = np.exp(K * z_h)
        zg = np.zeros(yg.shape, dtype=complex)
        # Per heading: the diffraction potential's body condition -d phi_I / dn and the incident
        # potential at the gap points (z = 0), even and odd parts on a mirrored section
        inc = [incident_wave_conditions(c, K, ekz, y_h, n2h, n3h, yg, 1.0, s_b, mirror=mirror) for s_b in s_bs]
        if not mirror:
            V = np.stack([-1j * om * n2h, -1j * om * n3h, -1j * om * n4h] + [v for ((v, _),) in inc], axis=-1)
            x, xg, sg = _solve(prob, mats[0], K, V, np.stack([zg, zg, zg] + [gv for ((_, gv),) in inc], axis=-1))
            phi_rad[iw] = x[:, :3].T
            phi_dif[:, iw] = x[:, 3:].T
            phi_gap[:, iw], sigma[:, iw] = xg[:, 3:].T, sg[:, 3:].T
        else:
            xe, ge, se = _solve(prob, mats[0], K, np.stack([-1j * om * n3h] + [e[0] for e, _ in inc], axis=-1),
                                np.stack([zg] + [e[1] for e, _ in inc], axis=-1))
            xo, go, so = _solve(prob, mats[1], K, np.stack([-1j * om * n2h, -1j * om * n4h] + [o[0] for _, o in inc],
                                                           axis=-1),
                                np.stack([zg, zg] + [o[1] for _, o in inc], axis=-1))
            sigma[:, iw, :nl], sigma[:, iw, nl:] = (se[:, 1:] + so[:, 2:]).T, (se[:, 1:] - so[:, 2:]).T
            phi_gap[:, iw, :ng], phi_gap[:, iw, ng:] = (ge[:, 1:] + go[:, 2:]).T, (ge[:, 1:] - go[:, 2:]).T
            phi_rad[iw, 1, :nb], phi_rad[iw, 1, nb:] = xe[:, 0], xe[:, 0]
            phi_rad[iw, 0, :nb], phi_rad[iw, 0, nb:] = xo[:, 0], -xo[:, 0]
            phi_rad[iw, 2, :nb], phi_rad[iw, 2, nb:] = xo[:, 1], -xo[:, 1]
            phi_dif[:, iw, :nb] = (xe[:, 1:] + xo[:, 2:]).T
            phi_dif[:, iw, nb:] = (xe[:, 1:] - xo[:, 2:]).T

    panels = section_panels(section)
    yF, zF = panels.midpoints.T
    gn = panels.generalized_normals() * panels.lengths[:, None]
    n2, n3 = panels.normals.T
    out = []
    for k, (bk, s_b) in enumerate(zip(bs, s_bs)):
        phi = np.empty((nw, 5, nfull), dtype=complex)
        phi[:, 2:5] = phi_rad
        phi[:, 1] = phi_dif[k]
        ky_all = K_all * s_b
        phi[:, 0, :] = (-1j * g / w)[:, None] * np.exp(K_all[:, None] * zF + 1j * ky_all[:, None] * yF)
        pressure = 1j * (w * rho)[:, None, None] * phi
        fk = pressure[:, 0, :] @ gn
        excitation = fk + pressure[:, 1, :] @ gn
        dphiI = phi[:, 0, :] * K_all[:, None] * (n3[None, :] + 1j * s_b * n2[None, :])
        haskind = fk + rho * np.einsum("wjp,wp->wj", phi[:, 2:5, :] * panels.lengths, dphiI)
        # The incident potential at the whole gap lid's points (z = 0).
        phiI_gaps = (-1j * g / w)[:, None] * np.exp(1j * ky_all[:, None] * gaps.midpoints[None, :, 0])
        amp = _far_field(section.full_panels(), phi[:, 1, :], -dphiI, lids, sigma[k], gaps,
                         eps * (phi_gap[k] + phiI_gaps), w, K_all, m0_field, g)
        out.append(ObliqueSolution(
            omega=w, wavenumber=K_all, heading=bk, kx=section_wavenumbers(K_all, bk)[0],
            m0=section_wavenumbers(K_all, bk)[1], pressure=pressure, froude_krylov=fk,
            excitation=excitation, excitation_haskind=haskind, diffraction_amplitude=amp, panels=panels, rho=rho, g=g,
            options={"model": model, "model_requested": requested, "formulation": "potential",
                     "irregular_removal": bool(irregular_removal), "gap_damping": eps, "n_gap_panels": ng,
                     "n_body_panels": nb, "n_lid_panels": prob.nl, "mirror": mirror, "n_gauss": N_GAUSS,
                     "ray_method": ray_method},
        ))
    return tuple(out)


def strip_keys(headings, mirror: bool, model: str = "auto") -> tuple:
    """The canonical headings (:func:`oblique_key`, deg, ascending) of the
    headings (deg) that ``model`` solves by the strip approximation on a
    section (``mirror``: a mirrored twin section); 90 and 270 (beam seas,
    the section's own problem) are left out."""
    keys = {oblique_key(b, mirror) for b in headings
            if _heading(b) % 180.0 != 90.0 and resolved_model(model, b) == "strip"}
    return tuple(sorted(keys))


def solve_strip_headings(section: Section, omega, headings, *, rho: float = 1025.0, g: float = 9.81,
                         irregular_removal: bool = True, gap_damping: float = 0.0, richardson: bool = True,
                         model: str = "auto", error_levels: int = 2):
    """The beam sea of a section and, on the same matrices, the strip
    approximation at the headings that ``model`` solves by it.

    The zero-speed strip approximation's section problem is the 2D problem at
    K with the incident wave's body condition at the heading: it shares the
    beam sea's influence matrices, the dominant cost, so each heading is one
    more right-hand side (:func:`swath_fe.hydro.solver.solve_waves`).

    Parameters
    ----------
    headings : sequence of float, deg: every heading of the analysis (those
        not solved by the strip approximation, and beam seas, are skipped)
    model : :data:`MODELS`, as :func:`solve_oblique`
    error_levels : 2 (the strip stations' levels; anything else is refused)
    (the others as :func:`swath_fe.hydro.solver.solve`)

    Returns
    -------
    (SectionSolution, dict): the section's beam-sea solution (bitwise that of
    :func:`swath_fe.hydro.solver.solve` with ``error_levels=2``) and
    ``{canonical heading: ObliqueSolution}`` (:func:`strip_keys`), each equal
    to :func:`solve_oblique` there with ``model="strip"`` to round-off.
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    if error_levels != 2:
        raise ValueError(f"solve_strip_headings: the strip stations' two panel levels only (error_levels=2), "
                         f"got {error_levels!r}")
    keys = strip_keys(headings, bool(section.mirror), model)
    from .solver import solve

    if not keys:
        return solve(section, omega, rho=rho, g=g, irregular_removal=irregular_removal, gap_damping=gap_damping,
                     richardson=richardson, error_levels=2), {}
    sines = [_sin_heading(b) for b in keys]
    sol, levels = solve_waves(section, omega, sines, rho=rho, g=g, irregular_removal=irregular_removal,
                              gap_damping=gap_damping, richardson=richardson)
    sol_levels = sol.levels if richardson else (sol,)
    per_level = [[_strip_solution(lv, wc, k, b, irregular_removal) for k, b in enumerate(keys)]
                 for lv, wc in zip(sol_levels, levels)]
    if not richardson:
        return sol, dict(zip(keys, per_level[0]))
    return sol, {b: extrapolate(c, f, names=EXTRAPOLATED) for b, c, f in zip(keys, *per_level)}


def _strip_solution(level, waves, k: int, beta: float, irregular_removal: bool) -> ObliqueSolution:
    """The ObliqueSolution of the strip approximation at heading ``beta`` from
    one level's beam-sea solution (its panels and 2D radiation potentials)
    and the extra wave ``k`` of :class:`~swath_fe.hydro.solver.WaveColumns`."""
    w, K_all, rho, g = level.omega, level.wavenumber, level.rho, level.g
    s_b = waves.sines[k]
    panels = level.panels
    yF, zF = panels.midpoints.T
    pressure = np.empty_like(level.pressure)
    pressure[:, 2:5] = level.pressure[:, 2:5]
    phi_i = (-1j * g / w)[:, None] * np.exp(K_all[:, None] * zF + 1j * (K_all * s_b)[:, None] * yF)
    pressure[:, 0] = 1j * (w * rho)[:, None] * phi_i
    pressure[:, 1] = 1j * (w * rho)[:, None] * waves.phi[k]
    gn = panels.generalized_normals() * panels.lengths[:, None]
    fk = pressure[:, 0, :] @ gn
    n2, n3 = panels.normals.T
    dphiI = phi_i * K_all[:, None] * (n3[None, :] + 1j * s_b * n2[None, :])
    phi_rad = level.pressure[:, 2:5] / (1j * (w * rho))[:, None, None]
    haskind = fk + rho * np.einsum("wjp,wp->wj", phi_rad * panels.lengths, dphiI)
    kx, m0 = section_wavenumbers(K_all, beta)
    opts = level.options
    return ObliqueSolution(
        omega=w, wavenumber=K_all, heading=float(beta), kx=kx, m0=m0, pressure=pressure, froude_krylov=fk,
        excitation=fk + pressure[:, 1, :] @ gn, excitation_haskind=haskind,
        diffraction_amplitude=waves.amplitude[k], panels=panels, rho=rho, g=g,
        options={"model": "strip", "model_requested": "strip", "formulation": opts.get("formulation", "potential"),
                 "irregular_removal": bool(irregular_removal), "gap_damping": opts.get("gap_damping", 0.0),
                 "n_gap_panels": opts.get("n_gap_panels", 0), "n_body_panels": opts.get("n_body_panels"),
                 "n_lid_panels": opts.get("n_lid_panels"), "mirror": opts.get("mirror", False),
                 "n_gauss": N_GAUSS, "ray_method": "table", "shared_with_beam_sea": True},
    )


def _solve(prob: SectionProblem, mats, K: float, v_body, phiI_gap):
    """The body potential (nb, ncol), the gap-lid potential (ng, ncol) and the
    interior-lid layer (nl, ncol) of one symmetry class, for body normal
    velocities v_body (nb, ncol) and incident potentials phiI_gap (ng, ncol)
    at the gap points."""
    A = prob.assemble(mats, K)
    R = prob.rhs(mats, K, v_body, phiI_gap)
    x = np.linalg.solve(A, R)
    nb, ng = prob.nb, prob.ng
    return x[:nb], x[nb:nb + ng], x[nb + ng:]


def _far_field(full: PanelSet, phi, v, lids: PanelSet, sigma, gaps: PanelSet, gap_term, w, K, m0, g) -> np.ndarray:
    """(n_omega, 2) complex: far-field elevation amplitudes toward +y and -y
    of a potential with body values phi (n_omega, n) and normal derivative v
    (n_omega, n) on the whole section's panels.

    Green's identity with the far field of the oblique Green function,
    G ~ -2 pi i (K/m0) exp(K (z + eta)) exp(+-i m0 (y - xi)), gives
    phi ~ C exp(K z +- i m0 y) with
    C = (K/m0) {-i sum_j [phi_j (K n_eta -+ i m0 n_xi) - v_j] I_j - i sum_l sigma_l I_l
                - K sum_g gap_term_g I_g},
    I = int exp(K eta -+ i m0 xi) ds over a body panel j, an interior-lid
    panel l (the auxiliary layer of the extinction rows, sigma (n_omega,
    n_lid)) or a gap-lid panel g (gap_term = eps (phi + phi_I) there, the
    damping lid's source); the elevation amplitude is i w C / g.
    """
    out = np.empty((w.size, 2), dtype=complex)
    for k, sgn in enumerate((1.0, -1.0)):
        def integral(ps):
            return _exp_integral(ps, K, -sgn * m0)

        nrm = full.normals
        fac = K[:, None] * nrm[None, :, 1] - 1j * sgn * m0[:, None] * nrm[None, :, 0]
        C = -1j * np.sum((phi * fac - v) * integral(full), axis=1)
        if lids.n:
            C = C - 1j * np.sum(sigma * integral(lids), axis=1)
        if gaps.n:
            C = C - K * np.sum(gap_term * integral(gaps), axis=1)
        out[:, k] = 1j * w * (K / m0) * C / g
    return out


def _exp_integral(ps: PanelSet, K, ky) -> np.ndarray:
    """(n_omega, n) complex: int exp(K eta + i ky xi) ds over each straight
    panel, exactly (the exponent is linear along the panel), for (n_omega,)
    arrays K and ky."""
    K = np.asarray(K, dtype=float)[:, None]
    ky = np.asarray(ky, dtype=float)[:, None]
    a = K * ps.start[:, 1] + 1j * ky * ps.start[:, 0]
    d = K * (ps.end[:, 1] - ps.start[:, 1]) + 1j * ky * (ps.end[:, 0] - ps.start[:, 0])
    L = ps.lengths
    ea = np.exp(a)
    small = np.abs(d) < 1e-8
    with np.errstate(divide="ignore", invalid="ignore"):
        val = ea * np.expm1(d) * L / d
    return np.where(small, L * ea * (1 + 0.5 * d), val)


