"""2D linear potential-flow section solver (Frank close-fit, twin-hull symmetry).

Public API::

    Section(points, *, mirror=False, n_panels=None, panel_size=None, ...)
    solve(section, omega, *, rho=1025.0, g=9.81, irregular_removal=True,
          gap_damping=0.0) -> SectionSolution
    find_resonances(section, omega_min, omega_max, ...) -> list[Resonance]
    solve_oblique(section, omega, beta, *, rho=1025.0, g=9.81,
                  irregular_removal=True) -> ObliqueSolution   (any heading)

The package imports numpy, scipy and the ground floor (:mod:`swath_fe.conventions`,
:mod:`swath_fe.validators`, :mod:`swath_fe.procpool`) only: nothing of the project above
it.
"""

from .oblique import ObliqueSolution, solve_oblique
from .section import Section
from .solver import MODES, POTENTIALS, PanelResolutionWarning, Panels, SectionSolution, solve

__all__ = [
    "MODES",
    "ObliqueSolution",
    "POTENTIALS",
    "PanelResolutionWarning",
    "Panels",
    "Section",
    "SectionSolution",
    "solve",
    "solve_oblique",
]
