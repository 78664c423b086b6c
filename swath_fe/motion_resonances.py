"""Poles of the equations of motion: where a motion resonates, its Q and its dominant mode.

:func:`motion_resonances` finds the damped poles of a :class:`~swath_fe.motions.Motions`'
equations on its frequency grid and names each after the mode that holds most of its
energy (each pole once); :class:`MotionResonance` is one of them.

Imports numpy and :mod:`swath_fe.motions`.
"""

from __future__ import annotations

from dataclasses import dataclass
import math

import numpy as np

from .motions import Motions


@dataclass(frozen=True)
class MotionResonance:
    """A resonance of the equations of motion (heave, roll, pitch).

    Attributes
    ----------
    mode : str
        The restored mode it is named after (see ``Motions.natural_periods``).
    model : str
        'strip' or '2d'.
    omega : float, rad/s
        Re(w_p), where the response peaks.
    q_factor : float
        Re(w_p) / (-2 Im(w_p)); inf for an undamped pole.
    pole : complex, rad/s
        The complex pole w_p = w_r - i w_r / (2 Q) of the equations of motion,
        with A(w) and B(w) interpolated on the frequency grid.
    """

    mode: str
    model: str
    omega: float
    q_factor: float
    pole: complex

    @property
    def half_width(self) -> float:
        """-Im(w_p), rad/s."""
        return -self.pole.imag

    @property
    def period(self) -> float:
        """2 pi / omega, s."""
        return 2 * np.pi / self.omega


def _interp_matrix(omega, arr, w):
    """Linear interpolation in omega of (n_omega, n, n) coefficients at w."""
    i = int(np.clip(np.searchsorted(omega, w) - 1, 0, omega.size - 2))
    t = (w - omega[i]) / (omega[i + 1] - omega[i])
    return (1 - t) * arr[i] + t * arr[i + 1]


def _energy_share(shape, C, modes, restored, name) -> float:
    """Share of mode ``name`` in the potential energy |X_i|^2 C_ii of a
    mode shape (n,) complex over the restored modes (indices ``restored``)."""
    if name not in modes:
        return 0.0
    e = np.abs(shape) ** 2 * np.abs(np.diag(C))
    tot = float(e[restored].sum())
    return float(e[modes.index(name)]) / tot if tot > 0 else 0.0


def motion_resonances(motions: Motions, *, q_min: float = 2.0) -> list:
    """Poles of the equations of motion near the undamped natural frequencies.

    For each natural period inside the grid, the quadratic eigenvalue
    problem [lambda^2 (M + A) + lambda B + C] X = 0, lambda = -i w, is solved
    with A and B interpolated at the current Re(w) (they vary on the scale
    of w, the poles are sharp), and iterated to a fixed point.  The
    eigenvalue followed is the one nearest the natural frequency.

    Two natural periods can lead to the same pole (strongly coupled modes:
    on a catamaran the roll and pitch starts both end on one pole).  Each
    pole is listed once, named after the restored mode that holds most of
    its potential energy, |X_i|^2 C_ii over heave, roll and pitch (the rule
    of :func:`swath_fe.motions.coupled_periods`).

    Returns
    -------
    list of MotionResonance (Q >= q_min), sorted by frequency
    """
    w_grid = motions.omega
    M, C = motions.mass_matrix, motions.restoring
    n = M.shape[0]
    modes = tuple(motions.modes)
    restored = [i for i, m in enumerate(modes) if m in ("heave", "roll", "pitch")]
    out = []
    for name, T in motions.natural_periods.items():
        if not np.isfinite(T):
            continue
        wn = 2 * np.pi / T
        if not (w_grid[0] < wn < w_grid[-1]):
            continue
        target = complex(wn)
        pole = shape = None
        for _ in range(8):
            Mt = M + _interp_matrix(w_grid, motions.added_mass, target.real)
            B = _interp_matrix(w_grid, motions.damping, target.real)
            try:
                Minv = np.linalg.inv(Mt)
            except np.linalg.LinAlgError:
                break  # a singular total mass (an added-mass spike): no pole from here
            L = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ C, -Minv @ B]])
            vals, vecs = np.linalg.eig(L)
            om = 1j * vals
            pos = np.flatnonzero(om.real > 0)
            if pos.size == 0:
                break
            # follow the pole of this mode: among the poles whose potential
            # energy is mostly in it, the nearest (a nearest-only rule jumps
            # to a neighbouring mode's pole when two lie close, e.g. the
            # catamaran's heave and pitch at 1.57 and 1.52 rad/s)
            own = [k for k in pos if _energy_share(vecs[:n, k], C, modes, restored, name) > 0.5]
            cand = np.array(own if own else pos)
            j = int(cand[np.argmin(np.abs(om[cand] - target))])
            new = complex(om[j])
            done = abs(new - target) < 1e-10 * abs(new)
            target = pole = new
            shape = vecs[:n, j]
            if done:
                break
        if pole is None or not (w_grid[0] < pole.real < w_grid[-1]):
            continue
        q = math.inf if pole.imag >= 0 else pole.real / (-2 * pole.imag)
        if q < q_min:
            continue
        if restored:
            energy = np.abs(shape[restored]) ** 2 * np.abs(np.diag(C)[restored])
            dominant = modes[restored[int(np.argmax(energy))]] if energy.max() > 0 else name
        else:
            dominant = name
        if any(abs(pole - r.pole) <= 1e-6 * abs(pole) for r in out):
            continue  # the same pole from another mode's start
        out.append(MotionResonance(mode=dominant, model=motions.model, omega=float(pole.real), q_factor=float(q),
                                   pole=pole))
    out.sort(key=lambda r: r.omega)
    return out
