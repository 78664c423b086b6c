"""Section pressures and motions of an analysis at the frequencies of the load cases.

:class:`FrequencyData` is what the pressure mapping, the inertia loads and the load-case
assembly of this package take from an analysis.  Its section pressures and motions are
the analysis' own answer at the requested frequencies
(:meth:`swath_fe.analysis.Analysis.at`, cached): the stored solutions on the grid, at
any other frequency the stations solved exactly with the analysis' panels, settings and
mass model (no interpolation in frequency).  With ``model='3d'`` it carries the 3D
backend's panel solution and motions instead
(:meth:`swath_fe.hydro3d.analysis3d.Analysis3D.at`).

Imports: numpy, :func:`swath_fe.analysis.check_model` and :mod:`.cases` (public names).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from swath_fe.analysis import check_model

from .cases import check_load_case_model


@dataclass(frozen=True)
class SectionPressure:
    """The parts of a SectionSolution the mapping needs, at the requested frequencies."""

    pressure: np.ndarray  # (n_omega, 5, n_panels)
    panels: Any


@dataclass(frozen=True)
class FrequencyData:
    """Section pressures and motions of an analysis at given frequencies.

    Attributes
    ----------
    omega : (n,) float, rad/s
    model : 'strip', '2d' or '3d'
    x : (n_st,) float, station positions, m (empty for '3d')
    solutions : tuple of SectionPressure (identical sections share one object; empty for '3d')
    rao : (n, 5) complex: (xi2, xi3, xi4, xi5, xi6); pitch and yaw are 0 in 2D
    loads : CutLoads or None
    resolved : bool (the stations, or the 3D frequencies, were re-solved)
    rho, g : float
    hydro3d : HydroResult or None
        '3d': the 3D panel solution at ``omega`` whose pressures the motions
        and cut loads come from (with the viscous roll pressure when the roll
        is damped).
    """

    omega: np.ndarray
    model: str
    x: np.ndarray
    solutions: tuple
    rao: np.ndarray
    loads: Any
    resolved: bool
    rho: float
    g: float
    hydro3d: Any = None


def _shared_sols(solutions) -> tuple:
    """The mapping's view of section solutions; identical sections stay one object."""
    cache: dict[int, SectionPressure] = {}
    for s in solutions:
        if id(s) not in cache:
            cache[id(s)] = SectionPressure(np.asarray(s.pressure), s.panels)
    return tuple(cache[id(s)] for s in solutions)


def frequency_data(analysis, omega=None, *, model: str = "strip", with_loads: bool = False,
                   analysis_3d=None) -> FrequencyData:
    """Section pressures, motions (and cut loads) of ``analysis`` at ``omega``.

    ``omega`` None means the analysis grid.  The answer is the analysis' own
    (:meth:`swath_fe.analysis.Analysis.at`, cached): on the grid the stored
    solutions, anywhere else the stations solved exactly (see the module docstring).
    With ``model='3d'``: the 3D analysis' answer
    (:meth:`swath_fe.hydro3d.analysis3d.Analysis3D.at`; ``omega`` None means
    its grid), its panel solution in ``hydro3d``.
    """
    check_load_case_model(model, analysis_3d)
    if model == "3d":
        w = np.asarray(analysis_3d.omega, dtype=float).copy() if omega is None else omega
        r = analysis_3d.at(w)
        return FrequencyData(r.omega, model, np.zeros(0), (), np.asarray(r.motions.rao, dtype=complex),
                             r.loads if with_loads else None, not r.on_grid, float(r.hydro.rho), float(r.hydro.g),
                             hydro3d=r.pressure_hydro)
    check_model(model)
    st = analysis.settings
    w = np.asarray(analysis.omega, dtype=float).copy() if omega is None else omega
    r = analysis.at(w, model=model)
    return FrequencyData(r.omega, model, np.asarray(analysis.strips.x, dtype=float), _shared_sols(r.strips.solutions),
                         _rao5(r.motions.rao, model), r.loads if with_loads else None, not r.on_grid,
                         float(st.rho), float(st.g))


def _rao5(rao: np.ndarray, model: str) -> np.ndarray:
    rao = np.asarray(rao, dtype=complex)
    if model == "strip":
        return rao
    out = np.zeros((rao.shape[0], 5), dtype=complex)
    out[:, :3] = rao
    return out


def as_points(points, what="points") -> np.ndarray:
    """``points`` as an (n, 3) float array; ValueError naming ``what`` if its shape is
    not (n, 3) or a coordinate is not finite."""
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{what} must have shape (n, 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        bad = int(np.flatnonzero(~np.isfinite(p).all(axis=1))[0])
        raise ValueError(f"{what} has non-finite coordinates at row {bad}: {p[bad].tolist()}")
    return p
