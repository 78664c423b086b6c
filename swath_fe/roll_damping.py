"""Viscous roll damping: a linear part and a quadratic (cross-flow drag) part.

Potential flow leaves the sway-roll resonance of a SWATH almost undamped
(half-power width ~0.02 %, Q in the thousands), so roll, V3 and the
off-midpoint M peaks would be unphysical.  Every strip-theory and panel code
used in design adds viscous roll damping; this module adds it in a form that
keeps the free-body cuts and the exported load cases in equilibrium.

Model
-----
The viscous roll moment is  B1 phi' + B2 |phi'| phi'  (ITTC Recommended
Procedure 7.5-02-07-04.5, "Numerical estimation of roll damping", 2011,
section 3.1: linear plus quadratic roll damping coefficients), with

* **linear part** ``linear_fraction`` zeta1 of the critical roll damping of
  the model's own uncoupled roll: B1 = 2 zeta1 sqrt(C44 (M44 + A44(w_n4))),
  about the origin (centreplane, calm waterline).
* **quadratic part** from cross-flow drag of the wetted contour: each wetted
  element moving with the normal velocity v_n = n4 phi' (n4 = y n3 - z n2)
  carries the drag pressure p = -(1/4) rho C_D |v_n| v_n.  The factor 1/4
  makes it the Morison drag (1/2) rho C_D D U^2 of a flat plate normal to
  the flow (both faces counted); for a circular cylinder it gives 2/3 of
  it.  Summed over the contour, B2 = (1/4) rho C_D sum_x dx oint |n4|^3 dl.

Equivalent linearisation (ITTC 7.5-02-07-04.5 section 3.2; for random
excitation the standard stochastic linearisation): the quadratic term is
replaced by B_eq phi' with

* regular waves of amplitude A:  B_eq = B1 + (8 / (3 pi)) w phi_a B2, where
  the roll amplitude phi_a = A |phi(w)| itself depends on B_eq; solved per
  frequency (a monotone scalar equation, by bisection);
* irregular seas:  B_eq = B1 + sqrt(8 / pi) sigma_phi' B2, with sigma_phi'
  the standard deviation of the roll velocity in that sea state; one scalar
  per sea state, solved the same way.

The equivalent pressure  p = i w beta |n4| n4 xi4  (beta = B_eq / oint |n4|^3)
is added to each station's roll radiation pressure, and beta oint |n4| n4 n_i
to its damping matrix, so the motions, the cut loads (whose P and Q sides
still balance exactly) and the pressure mapped onto an FE mesh all see the
same damping.  The drag acts only on the roll velocity (not on sway, nor
relative to the wave orbital velocity): it is roll damping, nothing else.

Default and where it comes from
-------------------------------
``linear_fraction = 0``: at zero speed the linear viscous components
(skin friction; hull lift needs forward speed) are small beside eddy making
(ITTC 7.5-02-07-04.5, section 2), and the wave-making part is in the
potential flow already.  ``drag_coefficient = 1.0``: the Morison drag
coefficient of a circular cylinder in oscillatory flow at supercritical
Reynolds number and Keulegan-Carpenter number below 10, C_D = 1.45 x 0.65 =
0.94 for a smooth cylinder (DNV Classification Notes No. 30.5, 2000,
section 6.1.10), rounded to 1.0.  It is NOT a measured SWATH value: it rests
on the cross-flow assumption for the demihulls (the roll KC number of a
SWATH's lower hull is about 1-3), and measured cylinder drag coefficients
scatter widely at such KC.  Use roll-decay data of the actual design when
available.  ``drag_coefficient = 0`` and ``linear_fraction = 0`` give the
undamped potential-flow result, which the report (``report.html``) states.

Heave and pitch (issue 25)
--------------------------
The same pressure law on the vertical velocity: each station's contour
(each panel in 3D) moving with v_n = n3 (xi3 - x xi5)' carries
-(1/4) rho C_D,v |v_n| v_n, C_D,v = ``heave_pitch_drag_coefficient``
(default 1.0, the roll part's value: the same hulls moving vertically).  It
is linearised per station, on the station's own vertical velocity
(:func:`linearise_vertical_regular`, :func:`linearise_vertical_irregular`,
beta_e = (1/4) rho C_D (8 / 3 pi) w A |h_e| or (1/4) rho C_D sqrt(8 / pi)
sigma_e), together with the roll (:func:`linearise_coupled`); the pressure
goes on each station's heave potential, so the strip sums damp heave and
pitch and the cuts stay balanced.  The vertical strut walls (n3 = 0) carry
none.  See docs/guide/heave_pitch_damping.md.

May import numpy, the ground floor (:mod:`swath_fe.caching`), :mod:`swath_fe.hydro.richardson` and
:mod:`swath_fe.motions`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .caching import BoundedCache, array_digest

DEFAULT_LINEAR_FRACTION = 0.0
DEFAULT_DRAG_COEFFICIENT = 1.0
DEFAULT_REFERENCE_AMPLITUDE = 1.0  # m: the transfer functions are per unit wave amplitude
REGULAR_FACTOR = 8.0 / (3.0 * math.pi)
STOCHASTIC_FACTOR = math.sqrt(8.0 / math.pi)
ROLL = 2  # index of roll among the section modes (sway, heave, roll) and the strip modes 2..6
HEAVE = 1  # index of heave among the same
PITCH = 3  # index of pitch among the strip modes 2..6
DEFAULT_HEAVE_PITCH_DRAG_COEFFICIENT = DEFAULT_DRAG_COEFFICIENT  # the same hull moving vertically (module docstring)


@dataclass(frozen=True)
class RollDampingConfig:
    """Viscous roll damping inputs (config table ``[roll_damping]``).

    Attributes
    ----------
    linear_fraction : float
        zeta1, fraction of the critical damping of the uncoupled roll (>= 0).
    drag_coefficient : float
        Cross-flow drag coefficient C_D of the wetted contour (>= 0): the
        quadratic coefficient B2 = (1/4) rho C_D sum dx oint |n4|^3 dl.
    reference_amplitude : float, m
        Wave amplitude at which the regular-wave transfer functions are
        linearised (> 0).
    heave_pitch_drag_coefficient : float
        C_D of the vertical cross-flow drag (>= 0): the pressure
        -(1/4) rho C_D |v_n| v_n of the local vertical velocity
        v_n = n3 (xi3 - x xi5)' on every wetted contour (heave and pitch
        damping, :func:`linearise_vertical_regular`); 0 switches it off.
    tolerance : float
        Relative tolerance of the roll amplitude / roll velocity std.
    max_iterations : int
        Bisection steps allowed.
    """

    linear_fraction: float = DEFAULT_LINEAR_FRACTION
    drag_coefficient: float = DEFAULT_DRAG_COEFFICIENT
    reference_amplitude: float = DEFAULT_REFERENCE_AMPLITUDE
    tolerance: float = 1e-6
    max_iterations: int = 200
    heave_pitch_drag_coefficient: float = DEFAULT_HEAVE_PITCH_DRAG_COEFFICIENT

    def __post_init__(self):
        for name in ("linear_fraction", "drag_coefficient", "reference_amplitude", "tolerance",
                     "heave_pitch_drag_coefficient"):
            v = getattr(self, name)
            try:
                f = float(v)
            except (TypeError, ValueError):
                raise ValueError(f"roll_damping.{name} must be a number, got {v!r}") from None
            if not math.isfinite(f) or f < 0:
                raise ValueError(f"roll_damping.{name} must be finite and >= 0, got {v!r}")
        if not float(self.reference_amplitude) > 0:
            raise ValueError(f"roll_damping.reference_amplitude must be > 0 m, got {self.reference_amplitude!r}")
        if not float(self.tolerance) > 0:
            raise ValueError(f"roll_damping.tolerance must be > 0, got {self.tolerance!r}")
        if int(self.max_iterations) < 1:
            raise ValueError(f"roll_damping.max_iterations must be >= 1, got {self.max_iterations!r}")

    @property
    def enabled(self) -> bool:
        return self.linear_fraction > 0 or self.drag_coefficient > 0 or self.vertical_enabled

    @property
    def vertical_enabled(self) -> bool:
        """The heave and pitch cross-flow drag is on."""
        return float(self.heave_pitch_drag_coefficient) > 0

    @property
    def depends_on_sea_state(self) -> bool:
        """A quadratic (drag) part is on, so each sea state has its own linearisation."""
        return float(self.drag_coefficient) > 0 or self.vertical_enabled

    def vertical_beta(self, rho: float) -> float:
        """(1/4) rho C_D of the vertical drag, Pa s^2 / m^2 (see :meth:`quadratic_beta`)."""
        return 0.25 * rho * float(self.heave_pitch_drag_coefficient)

    def quadratic_beta(self, rho: float) -> float:
        """(1/4) rho C_D, Pa s^2 / m^2: beta per unit linearised normal speed."""
        return 0.25 * rho * float(self.drag_coefficient)


UNDAMPED = RollDampingConfig(linear_fraction=0.0, drag_coefficient=0.0, heave_pitch_drag_coefficient=0.0)


#: Frequency-free panel sums of the drag pressure (:func:`_panel_terms`), one
#: entry per distinct panel set: every linearisation (each adaptive-grid batch,
#: each sea state) damps the same sections again.  Keyed on the bytes of the
#: panel arrays they are computed from, so another section, level or hull
#: never gets them; least recently used out.
PANEL_TERMS_CACHE_SIZE = 1024
_PANEL_TERMS = BoundedCache(PANEL_TERMS_CACHE_SIZE)


def _panels_key(panels) -> bytes:
    """Digest of what :func:`_panel_terms` reads: collocation points, normals,
    lengths, body indices and sides of the panels (dtypes and shapes included)."""
    return array_digest((panels.midpoints, panels.normals, panels.lengths, panels.body, panels.positive_side))


def _panel_terms(panels, mode: int = ROLL) -> dict:
    """The frequency-free terms of the drag pressure on one panel set, cached.

    ``mode`` is the section mode whose normal velocity drives the drag
    (ROLL: |n4| n4; HEAVE: |n3| n3).

    Returns a dict of read-only arrays: ``s`` (n,) and ``d`` (3,) of
    :func:`contour_roll_shape`; ``res6`` (6,), s @ force_weights; ``Wf``
    (n, 6) the force weights, ``G`` (n, 6) = Wf / L, ``pinvT`` (6, 6) the
    transposed pseudo-inverse of Wf^T G (rcond 1e-12) and ``GT`` (6, n)
    complex, C order: G^T as the complex matmul reads it (the same numbers
    numpy casts to at each call, without the cast).
    """
    key = _panels_key(panels) if mode == ROLL else _panels_key(panels) + bytes([mode])
    hit = _PANEL_TERMS.get(key)
    if hit is not None:
        return hit
    from .hydro.richardson import force_weights

    n = panels.generalized_normals()  # (n_panels, 3)
    # the real contour only (not the 2D model's virtual waterplane panels)
    s = np.where(panels.body >= 0, np.abs(n[:, mode]) * n[:, mode], 0.0)
    d = np.einsum("p,pi,p->i", s, n, panels.lengths)
    Wf = force_weights(panels)
    G = Wf / panels.lengths[:, None]
    A = Wf.T @ G
    out = {"s": s, "d": d, "res6": s @ Wf, "Wf": Wf, "G": G, "pinvT": np.linalg.pinv(A, rcond=1e-12).T,
           "GT": np.ascontiguousarray(G.T.astype(complex))}
    for a in out.values():
        a.setflags(write=False)
    return _PANEL_TERMS.put(key, out)


def clear_panel_terms_cache() -> None:
    """Forget every cached :func:`_panel_terms` entry (tests, memory)."""
    _PANEL_TERMS.clear()


def contour_roll_shape(sol):
    """Shape of the drag pressure on a section's panels.

    Returns
    -------
    s : (n_panels,) float, m^2: |n4| n4 (the pressure per unit beta and
        unit roll velocity is -s; as a radiation-type pressure per unit roll
        motion it is i w beta s)
    d : (3,) float, m^4: sum_p s_p n_i,p L_p for i = sway, heave, roll (the
        damping column per unit beta); d[2] = oint |n4|^3 dl
    """
    t = _panel_terms(sol.panels)
    return t["s"], t["d"]


def contour_heave_shape(sol):
    """Shape of the vertical drag pressure on a section's panels (the heave
    form of :func:`contour_roll_shape`).

    Returns
    -------
    s : (n_panels,) float: |n3| n3 (the pressure per unit beta and unit
        local heave motion is i w beta s; 0 on vertical strut walls)
    d : (3,) float, m: sum_p s_p n_i,p L_p for i = sway, heave, roll (the
        heave damping column per unit beta); d[1] = oint |n3|^3 dl
    """
    t = _panel_terms(sol.panels, HEAVE)
    return t["s"], t["d"]


def roll_damping_column(sol, mode: int = ROLL) -> np.ndarray:
    """(n_omega, 3) float: the damping column (sway, heave, roll) per unit
    beta that :func:`with_roll_damping` adds (for a Richardson-extrapolated
    solution the same combination of its levels' columns as its loads use);
    ``mode`` HEAVE: the column of the vertical drag (:func:`with_drags`)."""
    d = _panel_terms(sol.panels, mode)["d"]
    levels = getattr(sol, "levels", None)
    if levels:
        from .hydro.richardson import combine

        dc, df = (np.broadcast_to(_panel_terms(lv.panels, mode)["d"], (sol.omega.size, 3)) for lv in levels)
        return combine(df, dc, sol.richardson_weight)[0]
    return np.broadcast_to(d, (sol.omega.size, 3)).copy()


def with_roll_damping(sol, beta):
    """A copy of a SectionSolution with the equivalent viscous roll pressure added.

    Parameters
    ----------
    sol : SectionSolution
    beta : float or (n_omega,) float, Pa s / m^2 per (rad/s)... i.e. N s / m^4
        Equivalent linear drag factor (beta = B_eq / oint |n4|^3 dl).

    Returns
    -------
    SectionSolution whose roll pressure has i w beta |n4| n4 added and whose
    damping column 'roll' has beta * d added (exactly the same panel sums).
    """
    return with_drags(sol, ((ROLL, beta),))


def with_drags(sol, terms):
    """A copy of a SectionSolution with equivalent drag pressures added.

    Parameters
    ----------
    sol : SectionSolution
    terms : sequence of (mode, beta)
        ``mode`` ROLL (pressure i w beta |n4| n4 on the roll potential) or
        HEAVE (i w beta |n3| n3 on the heave potential); ``beta`` float or
        (n_omega,) float, the equivalent linear drag factor.

    Returns
    -------
    SectionSolution whose pressures and damping columns carry the terms (the
    same object when every beta vanishes).
    """
    terms = _nonzero_terms(sol, terms)
    if not terms:
        return sol
    levels = getattr(sol, "levels", None)
    if levels:
        # A Richardson-extrapolated solution: its cut loads are combined from
        # the two levels' own pressures (swath_fe.cut_loads), so the levels carry
        # the drag pressure too, and the damping increment is the same
        # combination of the levels' increments.
        levels = tuple(with_drags(lv, terms) for lv in levels)
    p = sol.pressure.copy()
    B = sol.damping.copy()
    for mode, beta in terms:
        terms_f = _panel_terms(sol.panels, mode)
        s = terms_f["s"]
        dB = _damping_increment(sol, mode, beta)
        p[:, 2 + mode, :] += 1j * (sol.omega * beta * np.ones_like(beta))[:, None] * s[None, :]
        if levels:
            # the smallest smooth correction (a . (n2, n3, n4), on the whole
            # section and on its y > 0 part) making the fine panels' resultants the
            # combination of the levels' ones, as hydro.richardson.consistent_pressure does
            from .hydro.richardson import combine

            t6 = combine(*(np.broadcast_to(_panel_terms(lv.panels, mode)["res6"], (sol.omega.size, 6))
                           for lv in (levels[1], levels[0])), sol.richardson_weight)[0]
            resid = 1j * (sol.omega * beta)[:, None] * (t6 - s @ terms_f["Wf"])  # (n_omega, 6)
            p[:, 2 + mode, :] += (resid @ terms_f["pinvT"]) @ terms_f["GT"]
        B[:, :, mode] += dB
    if levels:
        return replace(sol, pressure=p, damping=B, levels=levels)
    return replace(sol, pressure=p, damping=B)


def _nonzero_terms(sol, terms):
    """``terms`` of :func:`with_drags` as (mode, (n_omega,) beta), those whose beta vanishes left out."""
    terms = [(int(m), np.broadcast_to(np.asarray(b, dtype=float), sol.omega.shape)) for m, b in terms]
    return [(m, b) for m, b in terms if np.any(b)]


def _damping_increment(sol, mode, beta):
    """(n_omega, 3) float: the damping column ``mode`` that the drag ``beta`` adds
    (for an extrapolated solution the combination of its levels' increments)."""
    dB = beta[:, None] * _panel_terms(sol.panels, mode)["d"][None, :]
    levels = getattr(sol, "levels", None)
    if levels:
        from .hydro.richardson import combine

        dc, df = (beta[:, None] * _panel_terms(lv.panels, mode)["d"][None, :] for lv in levels)
        dB = combine(df, dc, sol.richardson_weight)[0]
    return dB


def drag_damping(sol, terms):
    """(n_omega, 3, 3) float: the damping of :func:`with_drags` (``sol``,
    ``terms``) without building its pressures, the same bits."""
    B = sol.damping.copy()
    for mode, beta in _nonzero_terms(sol, terms):
        B[:, :, mode] += _damping_increment(sol, mode, beta)
    return B


def _solve(Z0, F, D, omega, beta):
    """RAOs of [Z0 - i w beta D] xi = F for beta (n_omega,); D (k, k) or (n_omega, k, k)."""
    D = np.asarray(D)
    Z = Z0 - 1j * (omega * beta)[:, None, None] * (D if D.ndim == 3 else D[None])
    return np.linalg.solve(Z, F[..., None])[..., 0]


@dataclass(frozen=True)
class Linearisation:
    """Result of an equivalent linearisation.

    Attributes
    ----------
    beta : (n_omega,) float, N s / m^4 (a constant array for a sea state)
    b_eq : (n_omega,) float, N m s: equivalent linear roll damping B1 + ...
    b1 : float, N m s;  b2 : float, N m s^2
    amplitude : (n_omega,) float, rad (regular) or the roll-velocity std, rad/s (irregular)
    residual : float: max relative residual of the fixed point
    iterations : int
    rao : (n_omega, n_modes) complex: the damped RAOs
    b_crit : float, N m s: critical damping of the uncoupled roll (0 if unknown)
    vertical : VerticalLinearisation or None
        The heave and pitch drag's linearisation solved with it (None: off).
    """

    beta: np.ndarray
    b_eq: np.ndarray
    b1: float
    b2: float
    amplitude: np.ndarray
    residual: float
    iterations: int
    rao: np.ndarray
    b_crit: float = 0.0
    vertical: object = None


def linear_b1(cfg: RollDampingConfig, M, A, C, omega) -> float:
    """B1 = 2 zeta1 sqrt(C44 (M44 + A44(w_n))) of the uncoupled roll, N m s (0 if C44 <= 0)."""
    if cfg.linear_fraction <= 0:
        return 0.0
    return float(cfg.linear_fraction) * critical_roll_damping(M, A, C, omega)


def critical_roll_damping(M, A, C, omega) -> float:
    """2 sqrt(C44 (M44 + A44(w_n))), N m s: the critical damping of the
    uncoupled roll about the origin, with A44 at its natural frequency
    (interpolated on the grid; the nearer end's value when beyond it).
    0 when C44 <= 0."""
    c44 = float(C[ROLL, ROLL])
    if c44 <= 0:
        return 0.0
    f = c44 / (M[ROLL, ROLL] + A[:, ROLL, ROLL]) - omega**2
    k = np.flatnonzero(f[:-1] * f[1:] <= 0)
    if k.size:
        j = int(k[0])
        t = f[j] / (f[j] - f[j + 1]) if f[j] != f[j + 1] else 0.0
        a44 = A[j, ROLL, ROLL] + t * (A[j + 1, ROLL, ROLL] - A[j, ROLL, ROLL])
    else:
        a44 = A[0 if f[0] < 0 else -1, ROLL, ROLL]
    inertia = M[ROLL, ROLL] + a44
    if inertia <= 0:  # the root was taken at a gap resonance (A44 < -I44 there): use the body inertia
        inertia = M[ROLL, ROLL]
    return 2.0 * math.sqrt(c44 * inertia)


def linearise_regular(cfg: RollDampingConfig, Z0, F, D, omega, *, rho: float, amplitude: float, b1: float):
    """Equivalent linearisation in regular waves of amplitude ``amplitude`` (m).

    Solves, per frequency, phi_a = A |xi4(w; beta(phi_a))| with
    beta = (B1 + (8 / 3 pi) w phi_a B2) / J, J = D[roll, roll] = sum dx oint |n4|^3,
    by bisection on phi_a (the residual phi_a - A |xi4| increases with phi_a
    for a damping that lowers the roll).

    Parameters
    ----------
    Z0 : (n_omega, k, k) complex: the undamped impedance -w^2 (M + A) - i w B + C
    F : (n_omega, k) complex: excitation per unit wave amplitude
    D : (k, k) or (n_omega, k, k) float: damping per unit beta (column roll only nonzero)
    omega : (n_omega,) float
    """
    J = np.asarray(D)[..., ROLL, ROLL] * np.ones_like(omega)  # (n_omega,)
    if np.any(J <= 0):
        raise ValueError("roll damping: the wetted contour has no roll lever (oint |n4|^3 dl = 0)")
    kq = cfg.quadratic_beta(rho) * REGULAR_FACTOR  # beta per unit (w phi_a)
    b2 = float(cfg.quadratic_beta(rho) * np.mean(J))
    beta1 = b1 / J

    def amp(phi):
        return amplitude * np.abs(_solve(Z0, F, D, omega, beta1 + kq * omega * phi)[:, ROLL])

    lo = np.zeros_like(omega)
    hi = amp(lo)
    if kq == 0:
        beta = beta1 * np.ones_like(omega)
        rao = _solve(Z0, F, D, omega, beta)
        a = amplitude * np.abs(rao[:, ROLL])
        return Linearisation(beta, beta * J, b1, b2, a, 0.0, 0, rao)
    # bracket: g(hi) = hi - amp(hi) >= 0 (grow hi where the damped roll exceeds it)
    for _ in range(60):
        g = hi - amp(hi)
        bad = g < 0
        if not bad.any():
            break
        hi = np.where(bad, 2 * hi + 1e-12, hi)
    it = 0
    scale = np.maximum(hi, 1e-300)
    while it < cfg.max_iterations and np.max((hi - lo) / scale) > cfg.tolerance:
        mid = 0.5 * (lo + hi)
        g = mid - amp(mid)
        lo = np.where(g < 0, mid, lo)
        hi = np.where(g < 0, hi, mid)
        it += 1
    phi = 0.5 * (lo + hi)
    beta = beta1 + kq * omega * phi
    rao = _solve(Z0, F, D, omega, beta)
    a = amplitude * np.abs(rao[:, ROLL])
    res = float(np.max(np.abs(a - phi) / np.maximum(a, 1e-300)))
    return Linearisation(beta, beta * J, b1, b2, a, res, it, rao)


def roll_velocity_std(omega, rao_roll, spectrum_values) -> float:
    """sigma of the roll velocity, rad/s: sqrt(int w^2 |xi4|^2 S(w) dw) (trapezoidal)."""
    return float(math.sqrt(max(np.trapezoid((omega * np.abs(rao_roll)) ** 2 * spectrum_values, omega), 0.0)))


def linearise_irregular(cfg: RollDampingConfig, Z0, F, D, omega, spectrum_values, *, rho: float, b1: float):
    """Stochastic linearisation for one sea state.

    Solves sigma = sigma_phi'(beta(sigma)) with beta = (B1 + sqrt(8/pi) sigma B2) / J
    by bisection on sigma; ``spectrum_values`` (n_omega,) is the wave
    spectrum S(w) in m^2 s on the same grid.
    """
    J = np.asarray(D)[..., ROLL, ROLL] * np.ones_like(omega)  # (n_omega,)
    if np.any(J <= 0):
        raise ValueError("roll damping: the wetted contour has no roll lever (oint |n4|^3 dl = 0)")
    kq = cfg.quadratic_beta(rho) * STOCHASTIC_FACTOR
    b2 = float(cfg.quadratic_beta(rho) * np.mean(J))
    beta1 = b1 / J

    def sig(s):
        return roll_velocity_std(omega, _solve(Z0, F, D, omega, beta1 + kq * s * np.ones_like(omega))[:, ROLL],
                                 spectrum_values)

    lo, hi = 0.0, sig(0.0)
    it = 0
    if kq > 0 and hi > 0:
        for _ in range(60):
            if hi - sig(hi) >= 0:
                break
            hi = 2 * hi
        while it < cfg.max_iterations and (hi - lo) > cfg.tolerance * hi:
            mid = 0.5 * (lo + hi)
            if mid - sig(mid) < 0:
                lo = mid
            else:
                hi = mid
            it += 1
        s = 0.5 * (lo + hi)
    else:
        s = hi
    beta = beta1 + kq * s * np.ones_like(omega)
    rao = _solve(Z0, F, D, omega, beta)
    sr = roll_velocity_std(omega, rao[:, ROLL], spectrum_values)
    res = abs(sr - s) / max(sr, 1e-300) if kq > 0 else 0.0
    return Linearisation(beta, beta * J, b1, b2, np.full_like(omega, sr), float(res), it, rao)


# ---------------------------------------------------------------------------
# Heave and pitch: vertical cross-flow drag, distributed along the hull
# ---------------------------------------------------------------------------


@dataclass(frozen=True)
class VerticalLinearisation:
    """The equivalent linearisation of the vertical (heave and pitch) drag.

    The drag acts on elements (strip stations, 3D panels, or the 2D model's
    one section) at positions x_e, each moving vertically with the local heave
    h_e = t_e . xi (t_e the row of (xi3 - x_e xi5) in the modes).

    Attributes
    ----------
    beta : (n_e, n_omega) float, Pa s / m: the equivalent drag factor of
        each element (constant in omega for a sea state)
    velocity : (n_e, n_omega) float, m/s: the local vertical velocity it was
        linearised on, w A |h_e| (regular) or its standard deviation (irregular)
    iterations : int
    residual : float: max relative change of the velocity in the last step
    rao : (n_omega, n_modes) complex: the damped RAOs
    """

    beta: np.ndarray
    velocity: np.ndarray
    iterations: int
    residual: float
    rao: np.ndarray


def vertical_damping(beta, E) -> np.ndarray:
    """(n_omega, k, k) float: sum_e beta_e E_e, the damping of the vertical drag.

    beta (n_e, n_omega); E (n_e, k, k) or (n_e, n_omega, k, k), damping per
    unit beta of each element."""
    E = np.asarray(E)
    if E.ndim == 3:
        k = E.shape[1]
        return (np.asarray(beta).T @ E.reshape(E.shape[0], -1)).reshape(-1, k, k)
    return np.einsum("ew,ewij->wij", beta, E)


VERTICAL_TOLERANCE = 1e-13  # relative change of the velocities at which the vertical fixed point stops


def _vertical_fixed_point(Z, F, E, t, omega, velocity_of, k_lin, cfg):
    """Solve U = velocity_of(xi(beta = k_lin U)) for the element velocities U.

    A damped iteration in log U, U <- sqrt(U U_new): for a response that
    falls as a power -a (0 <= a <= 1) of the damping this contracts by
    (1 - a) / 2 per step, and at an undamped pole (a = 1) it is exact in one
    step, so it needs no bracket like the scalar roll bisection.
    """
    w = np.asarray(omega, dtype=float)

    def rao_of(U):  # U (n_omega, n_e)
        B = vertical_damping((k_lin * U).T, E)
        return np.linalg.solve(Z - 1j * w[:, None, None] * B, F[..., None])[..., 0]

    rao = np.linalg.solve(Z, F[..., None])[..., 0]
    U = velocity_of(rao @ t.T)
    res, it = 0.0, 0
    # converged to round-off, not to cfg.tolerance: a stopping test that an
    # input's last bit can move would make the answer jump by the tolerance
    # (the design wave's transfer function and Analysis3D.at of the same
    # frequency then differed by 1e-10)
    tol = min(float(cfg.tolerance), VERTICAL_TOLERANCE)
    for it in range(1, int(cfg.max_iterations) + 1):
        floor = 1e-12 * max(float(np.max(U)), 1e-300)
        Ua = np.maximum(U, floor)
        rao = rao_of(Ua)
        Un = np.maximum(velocity_of(rao @ t.T), floor)
        res = float(np.max(np.abs(Un / Ua - 1.0)))
        U = np.sqrt(Ua * Un)
        if res <= tol:
            break
    rao = rao_of(U)
    return U, rao, it, res


def linearise_vertical_regular(cfg: RollDampingConfig, Z, F, E, t, omega, *, rho: float, amplitude: float):
    """Equivalent linearisation of the vertical drag in regular waves.

    Per element and frequency beta_e = (1/4) rho C_D (8 / 3 pi) U_e with
    U_e = w A |t_e . xi| the local vertical velocity amplitude: the work of
    -(1/4) rho C_D |v| v over a cycle equals that of beta_e v (ITTC
    7.5-02-07-04.5 section 3.2, the same as the roll part).

    Parameters
    ----------
    Z : (n_omega, k, k) complex: the impedance with every other damping
    F : (n_omega, k) complex
    E : (n_e, k, k) or (n_e, n_omega, k, k) float: damping per unit beta
    t : (n_e, k) float: local heave per unit mode
    omega : (n_omega,) float; amplitude : float, m

    Returns
    -------
    VerticalLinearisation
    """
    w = np.asarray(omega, dtype=float)
    k_lin = cfg.vertical_beta(rho) * REGULAR_FACTOR
    U, rao, it, res = _vertical_fixed_point(Z, F, E, t, w, lambda h: amplitude * w[:, None] * np.abs(h), k_lin, cfg)
    return VerticalLinearisation(k_lin * U.T, U.T, it, res, rao)


def linearise_vertical_irregular(cfg: RollDampingConfig, Z, F, E, t, omega, spectrum_values, *, rho: float):
    """Stochastic linearisation of the vertical drag for one sea state:
    beta_e = (1/4) rho C_D sqrt(8 / pi) sigma_e with sigma_e the standard
    deviation of the element's vertical velocity, sqrt(int w^2 |t_e . xi|^2 S dw)
    (trapezoidal); arguments as :func:`linearise_vertical_regular`,
    ``spectrum_values`` (n_omega,) S(w) in m^2 s."""
    w = np.asarray(omega, dtype=float)
    S = np.asarray(spectrum_values, dtype=float)
    k_lin = cfg.vertical_beta(rho) * STOCHASTIC_FACTOR

    def sigma(h):  # h (n_omega, n_e) -> (n_omega, n_e), the same std at every frequency
        var = np.trapezoid((w[:, None] * np.abs(h)) ** 2 * S[:, None], w, axis=0)
        return np.broadcast_to(np.sqrt(np.maximum(var, 0.0)), h.shape)

    U, rao, it, res = _vertical_fixed_point(Z, F, E, t, w, sigma, k_lin, cfg)
    return VerticalLinearisation(k_lin * U.T, U.T, it, res, rao)


def linearise_coupled(cfg: RollDampingConfig, Z0, F, D, E, t, omega, *, rho: float, b1: float, amplitude=None,
                      spectrum_values=None):
    """The roll linearisation (:func:`linearise_regular` or
    :func:`linearise_irregular`) together with the vertical one.

    Each is solved with the other's current damping in the impedance, in
    turn, until the roll beta no longer changes (for a hull symmetric about
    its centreplane roll and heave-pitch do not couple in these terms, and
    the second pass confirms the first).  With the vertical drag off this is
    the roll linearisation alone, unchanged.

    Parameters
    ----------
    Z0, F, D, omega : as :func:`linearise_regular`
    E, t : as :func:`linearise_vertical_regular` (ignored when the vertical drag is off)
    amplitude : float, m (regular) or spectrum_values (n_omega,) (irregular)

    Returns
    -------
    Linearisation, with ``vertical`` set when the vertical drag is on
    """
    w = np.asarray(omega, dtype=float)

    def roll(Z):
        if spectrum_values is None:
            return linearise_regular(cfg, Z, F, D, w, rho=rho, amplitude=amplitude, b1=b1)
        return linearise_irregular(cfg, Z, F, D, w, spectrum_values, rho=rho, b1=b1)

    lin = roll(Z0)
    if not cfg.vertical_enabled:
        return lin
    Dm = np.asarray(D)
    vert = None
    for _ in range(8):
        Zr = Z0 - 1j * (w * lin.beta)[:, None, None] * (Dm if Dm.ndim == 3 else Dm[None])
        if spectrum_values is None:
            vert = linearise_vertical_regular(cfg, Zr, F, E, t, w, rho=rho, amplitude=amplitude)
        else:
            vert = linearise_vertical_irregular(cfg, Zr, F, E, t, w, spectrum_values, rho=rho)
        new = roll(Z0 - 1j * w[:, None, None] * vertical_damping(vert.beta, E))
        same = np.allclose(new.beta, lin.beta, rtol=10 * cfg.tolerance, atol=0.0)
        lin = new
        if same:
            break
    # lin.rao: solved with both dampings (the roll's Z carried the vertical one)
    return replace(lin, vertical=vert)


# ---------------------------------------------------------------------------
# Applying it to the report's two models
# ---------------------------------------------------------------------------


class DampedStations:
    """The damped copies of a station list, each built when it is asked for.

    ``stations[i]`` is what :func:`_damp_all` holds at i (the same
    :func:`with_drags` of the same arrays, so the same bits), built anew at
    each access and held by nobody here.  A caller that takes each station
    once, in turn (:func:`swath_fe.cut_loads.cut_loads`), so holds one station's damped
    pressures (n_omega, 5, n_panels) complex, and its levels', at a time
    instead of every station's: on SWATH 4's grid 4 MB against 170 MB.
    Each access gives a new object, so nothing may key a cache on ``id()``
    of a station taken from it (a freed station's id is reused).
    """

    def __init__(self, solutions, beta, vertical=None):
        self._solutions = tuple(solutions)
        self._beta = beta
        self._vertical = vertical

    def __len__(self) -> int:
        return len(self._solutions)

    def _terms(self, i):
        if self._vertical is not None:
            return ((ROLL, self._beta), (HEAVE, self._vertical[i]))
        return ((ROLL, self._beta),)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return tuple(self[k] for k in range(len(self))[i])
        return with_drags(self._solutions[i], self._terms(i))

    def for_motions(self) -> tuple:
        """The stations with their damped damping (:func:`drag_damping`) and
        their potential-flow pressures, shared, not copied: what
        :func:`swath_fe.motions.solve_strip` reads (added mass, damping,
        excitation), without building the damped pressures a second time.
        Not for anything that reads the pressures."""
        return tuple(replace(s, damping=drag_damping(s, self._terms(i))) for i, s in enumerate(self._solutions))

    def __iter__(self):
        return (self[i] for i in range(len(self)))


def _damp_all(solutions, beta, vertical=None):
    """Damped copies of a station list, identical sections staying shared;
    ``vertical`` (n_st, n_omega): each station's vertical drag beta too."""
    if vertical is not None:
        return tuple(with_drags(s, ((ROLL, beta), (HEAVE, vertical[i]))) for i, s in enumerate(solutions))
    cache = {}
    out = []
    for s in solutions:
        if id(s) not in cache:
            cache[id(s)] = with_roll_damping(s, beta)
        out.append(cache[id(s)])
    return tuple(out)


def strip_vertical_terms(strips):
    """The vertical drag's elements of the strip model: one per station.

    Returns
    -------
    E : (n_st, n_omega, 5, 5) float: dx T^T d T per unit beta, d the
        station's heave drag column (:func:`roll_damping_column` with HEAVE)
    t : (n_st, 5) float: the local heave row of T(x), (0, 1, 0, -x, 0)
    """
    from .motions import transfer_matrix

    n_w = strips.omega.size
    E = np.zeros((len(strips.solutions), n_w, 5, 5))
    t = np.zeros((len(strips.solutions), 5))
    cache = {}
    for i, (x, dx, sol) in enumerate(zip(strips.x, strips.dx, strips.solutions)):
        if id(sol) not in cache:
            cache[id(sol)] = roll_damping_column(sol, HEAVE)
        T = transfer_matrix(x)
        # d3 has only its heave column: T^T d3 T = (T^T col) outer (T row heave)
        E[i] = dx * np.einsum("ai,wa,j->wij", T, cache[id(sol)], T[HEAVE])
        t[i] = T[HEAVE]
    return E, t


def strip_damping_matrix(strips) -> np.ndarray:
    """(n_omega, 5, 5) float: the strip model's damping per unit beta, sum dx T^T d T (modes 2..6)."""
    from .motions import transfer_matrix

    D = np.zeros((strips.omega.size, 5, 5))
    cache = {}
    for x, dx, sol in zip(strips.x, strips.dx, strips.solutions):
        if id(sol) not in cache:
            cache[id(sol)] = roll_damping_column(sol)
        d3 = np.zeros((strips.omega.size, 3, 3))
        d3[:, :, ROLL] = cache[id(sol)]
        T = transfer_matrix(x)
        D += dx * np.einsum("ai,wab,bj->wij", T, d3, T)
    return D


@dataclass(frozen=True)
class StripTerms:
    """The undamped strip model's terms that every linearisation of its roll
    damping starts from (what :func:`strip_terms` returns).

    Attributes
    ----------
    M, C : (5, 5) float: mass and restoring (modes 2..6)
    A, B : (n_omega, 5, 5) float: added mass and damping
    F : (n_omega, 5) complex: excitation per unit wave amplitude
    D : (n_omega, 5, 5) float: damping per unit beta (:func:`strip_damping_matrix`)
    E, t : the vertical drag's elements (:func:`strip_vertical_terms`)
    """

    M: np.ndarray
    C: np.ndarray
    A: np.ndarray
    B: np.ndarray
    F: np.ndarray
    D: np.ndarray
    E: np.ndarray | None = None
    t: np.ndarray | None = None


def strip_terms(strips, ship, *, volume_zb=None) -> StripTerms:
    """:class:`StripTerms` of undamped strips (see :func:`damp_strip`): the
    same for every sea state, so a caller that linearises many can build
    them once."""
    from .motions import strip_matrices

    sol0 = strips.solutions[0]
    M, C, A, B, F = strip_matrices(strips, ship, rho=sol0.rho, g=sol0.g, volume_zb=volume_zb)
    E, t = strip_vertical_terms(strips)
    out = StripTerms(M, C, A, B, F, strip_damping_matrix(strips), E, t)
    for a in (out.M, out.C, out.A, out.B, out.F, out.D, out.E, out.t):
        a.setflags(write=False)  # shared by every linearisation that is given them
    return out


def damp_strip(strips, ship, cfg: RollDampingConfig, *, volume_zb=None, amplitude=None, spectrum_values=None,
               terms: StripTerms | None = None, lazy: bool = False):
    """The strip model with viscous roll damping.

    Parameters
    ----------
    strips : StripSolution (undamped)
    ship : ShipMass
    cfg : RollDampingConfig
    volume_zb : float, optional (see :func:`swath_fe.motions.solve_strip`)
    amplitude : float, m, optional
        Regular waves of this amplitude (default ``cfg.reference_amplitude``).
    spectrum_values : (n_omega,) float, optional
        Wave spectrum S(w) on the grid: stochastic linearisation instead.
    terms : StripTerms, optional
        ``strip_terms(strips, ship, volume_zb=volume_zb)`` when the caller
        has it (default: computed here); it must be of these strips, ship
        and volume_zb.
    lazy : bool
        The damped sections as :class:`DampedStations`, each built when it
        is asked for: for a caller that only takes the motions and passes
        the sections once to :func:`swath_fe.cut_loads.cut_loads` (a sea
        state's linearisation), which then never holds every station's
        damped pressures at once.  The numbers are the same bits.

    Returns
    -------
    (StripSolution with damped sections, Motions, Linearisation or None when
    the damping is off)
    """
    from .motions import impedance, solve_strip

    if not cfg.enabled:
        return strips, solve_strip(strips, ship, volume_zb=volume_zb), None
    rho = strips.solutions[0].rho
    if terms is None:
        terms = strip_terms(strips, ship, volume_zb=volume_zb)
    M, C, A, B, F, D = terms.M, terms.C, terms.A, terms.B, terms.F, terms.D
    w = strips.omega
    b1 = linear_b1(cfg, M, A, C, w)
    Z0 = impedance(w, M, A, B, C)
    E, t = (terms.E, terms.t) if terms.E is not None else strip_vertical_terms(strips)
    if spectrum_values is None:
        lin = linearise_coupled(cfg, Z0, F, D, E, t, w, rho=rho, b1=b1,
                                amplitude=float(cfg.reference_amplitude if amplitude is None else amplitude))
    else:
        lin = linearise_coupled(cfg, Z0, F, D, E, t, w, rho=rho, b1=b1,
                                spectrum_values=np.asarray(spectrum_values, dtype=float))
    lin = replace(lin, b_crit=critical_roll_damping(M, A, C, w))
    vb = None if lin.vertical is None else lin.vertical.beta
    if lazy:
        stations = DampedStations(strips.solutions, lin.beta, vb)
        damped = replace(strips, solutions=stations)
        # the motions read the damping only: the damped pressures are built
        # once, when the caller's cut_loads takes each station
        mot = solve_strip(replace(strips, solutions=stations.for_motions()), ship, volume_zb=volume_zb)
        return damped, mot, lin
    damped = replace(strips, solutions=_damp_all(strips.solutions, lin.beta, vb))
    mot = solve_strip(damped, ship, volume_zb=volume_zb)
    return damped, mot, lin


def damp_2d(sol, sm, cfg: RollDampingConfig, *, length: float, amplitude=None, spectrum_values=None):
    """The report's 2D model with viscous roll damping (per unit length; see :func:`damp_strip`).

    Returns
    -------
    (damped SectionSolution, Motions, Linearisation or None)
    """
    from .motions import impedance, matrices_2d, solve_2d

    if not cfg.enabled:
        return sol, solve_2d(sol, sm, length=length), None
    M, C = matrices_2d(sol, sm, sol.rho, sol.g)
    D = np.zeros((sol.omega.size, 3, 3))
    D[:, :, ROLL] = roll_damping_column(sol)
    w = sol.omega
    b1 = linear_b1(cfg, M, sol.added_mass, C, w)
    Z0 = impedance(w, M, sol.added_mass, sol.damping, C)
    # the vertical drag: one element, the section itself, moving with the 2D heave
    E = np.zeros((1, w.size, 3, 3))
    E[0, :, :, HEAVE] = roll_damping_column(sol, HEAVE)
    t = np.zeros((1, 3))
    t[0, HEAVE] = 1.0
    if spectrum_values is None:
        lin = linearise_coupled(cfg, Z0, sol.excitation, D, E, t, w, rho=sol.rho, b1=b1,
                                amplitude=float(cfg.reference_amplitude if amplitude is None else amplitude))
    else:
        lin = linearise_coupled(cfg, Z0, sol.excitation, D, E, t, w, rho=sol.rho, b1=b1,
                                spectrum_values=np.asarray(spectrum_values, dtype=float))
    lin = replace(lin, b_crit=critical_roll_damping(M, sol.added_mass, C, w))
    ds = with_roll_damping(sol, lin.beta) if lin.vertical is None else \
        with_drags(sol, ((ROLL, lin.beta), (HEAVE, lin.vertical.beta[0])))
    return ds, solve_2d(ds, sm, length=length), lin
