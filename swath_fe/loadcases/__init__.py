"""Load cases on an FE target mesh: the container handed to the exporters.

The data types live in :mod:`swath_fe.loadcases.container`; the physics that fills
them (pressure mapping, inertia loads, balancing, design waves) belongs in sibling
modules of this package.
"""

from swath_fe.loadcases.container import (
    PHASE_REFERENCE,
    TIME_CONVENTION,
    Equilibrium,
    LoadCase,
    LoadCaseSet,
    TargetMesh,
    default_metadata,
    equilibrium_residual,
)

__all__ = [
    "PHASE_REFERENCE",
    "TIME_CONVENTION",
    "Equilibrium",
    "LoadCase",
    "LoadCaseSet",
    "TargetMesh",
    "default_metadata",
    "equilibrium_residual",
]

# Wave cases, pressure mapping and inertia loads, FE mesh readers.
from swath_fe.loadcases.cases import WaveCase, design_wave, phase_set, regular_cases, response_at  # noqa: E402
from swath_fe.loadcases.cases import SteepWaveWarning, design_frequency, long_term_design_wave  # noqa: E402
from swath_fe.loadcases.distribution import nodal_pressures  # noqa: E402
from swath_fe.loadcases.inertia import inertia_loads  # noqa: E402
from swath_fe.loadcases.mapping import build_load_cases  # noqa: E402
from swath_fe.loadcases.pressure import pressure_transfer  # noqa: E402
from swath_fe.loadcases.readers import read_target_mesh  # noqa: E402
from swath_fe.loadcases.spectral import spectral_frequencies, spectral_load_cases  # noqa: E402
from swath_fe.loadcases.container import SpectralData, SpectralLoadCaseSet  # noqa: E402

__all__ += ["long_term_design_wave", "SteepWaveWarning", "design_frequency"]
__all__ += ["WaveCase", "design_wave", "phase_set", "regular_cases", "response_at", "build_load_cases",
            "inertia_loads", "nodal_pressures", "pressure_transfer", "read_target_mesh"]
__all__ += ["spectral_load_cases", "spectral_frequencies", "SpectralData", "SpectralLoadCaseSet"]
