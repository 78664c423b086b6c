"""Conventions shared by every stage: time and phase, load components, standard cuts,
length units, and the deep-water dispersion relation.

Ground floor of the package: this module imports nothing of swath_fe, and every
module may import it.  The texts below are written verbatim into the output files
(HDF5 attributes, manifests), so changing one changes the files.

Sources: ``../shared/docs/theory.md`` section 1 (axes, signs, e^{-i omega t}, the phase
reference) and section 4 (the cuts of DTNSRDC 77-0061, Curphey & Lee 1977).
"""

from __future__ import annotations

import math

import numpy as np

#: Time convention of every complex amplitude in the project (theory.md section 1).
TIME_CONVENTION = "x(t) = Re[X exp(-i omega t)]"
#: Phase reference of every load case (theory.md section 1).
PHASE_REFERENCE = "wave crest at y = 0 (incident wave eta = A cos(K y - omega t))"
#: Phase reference of transfer functions, which are per unit wave amplitude.
PHASE_REFERENCE_PER_UNIT_AMPLITUDE = PHASE_REFERENCE + ", per unit wave amplitude A = 1 m"

#: Sources a cut load is split into (incident, diffracted, and the three radiation modes).
SOURCES = ("incident", "diffracted", "sway", "heave", "roll")
#: Load components at a cut: sideload V2 (N), vertical shear V3 (N), splitting moment M (N m).
COMPONENTS = ("V2", "V3", "M")
#: The report's three standard cuts, from the centre plane outwards.
STANDARD_CUTS = ("crossdeck_midpoint", "crossdeck_strut_junction", "strut_waterline")

#: Length units a hull file or an FE target mesh may be given in, as metres per unit.
LENGTH_UNITS = {"m": 1.0, "dm": 0.1, "cm": 0.01, "mm": 0.001, "km": 1000.0, "in": 0.0254, "ft": 0.3048, "yd": 0.9144}

#: Standard gravity, m/s^2 (the project's default g).
G = 9.81


def wavenumber(omega, g: float = G):
    """Deep-water wave number K = omega^2 / g (rad/m) of omega (rad/s); scalar or array."""
    return np.asarray(omega, dtype=float) ** 2 / g if np.ndim(omega) else float(omega) ** 2 / g


def wavelength(omega, g: float = G):
    """Deep-water wavelength 2 pi g / omega^2 (m) of omega (rad/s); scalar or array."""
    if np.ndim(omega):
        return 2 * np.pi * g / np.asarray(omega, dtype=float) ** 2
    return 2 * math.pi * g / float(omega) ** 2


def frequency_of_wavelength(lam, g: float = G):
    """Inverse of :func:`wavelength`: omega = sqrt(2 pi g / lambda) (rad/s) of lambda (m)."""
    if np.ndim(lam):
        return np.sqrt(2 * np.pi * g / np.asarray(lam, dtype=float))
    return math.sqrt(2 * math.pi * g / float(lam))
