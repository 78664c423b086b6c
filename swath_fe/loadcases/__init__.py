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
