"""Irregular seas and short-term statistics: one sea-state model, one statistics package.

Modules (each imports only those before it, numpy, scipy and swath_fe.conventions)::

    ``seastates``            wave spectra (:class:`PiersonMoskowitz`,
                             :class:`Bretschneider`, :class:`Jonswap`), the one
                             spectrum factory :func:`make_spectrum` and the one
                             sea-state model :class:`SeaState`
    ``response``             statistics of any linear response: resonance poles
                             (:class:`SpectralResonance`, :class:`PoleTerm`,
                             :func:`fit_pole_terms`), quadrature, moments,
                             :func:`response_statistics`, Hs sweeps
    ``spreading``            short-crested seas: the cos-2s directional
                             spreading (:class:`CosineSpreading`) and the
                             moments over directions (:func:`short_crested_moments`)
    ``long_term_statistics`` long-term statistics over a scatter diagram
                             (:class:`WaveClimate`, :func:`long_term` ->
                             :class:`LongTermResult`)
    ``cut_load_statistics``  the cut loads of an analysis in its sea states
                             (:func:`load_statistics`, :func:`load_amplitude_vs_hs`)

This ``__init__`` only re-exports the public names.
"""

from __future__ import annotations

from . import cut_load_statistics, long_term_statistics, response, seastates, spreading
from .cut_load_statistics import *  # noqa: F401,F403  (re-export: the names of its __all__)
from .response import *  # noqa: F401,F403
from .long_term_statistics import *  # noqa: F401,F403
from .spreading import *  # noqa: F401,F403
from .seastates import *  # noqa: F401,F403

__all__ = [*seastates.__all__, *response.__all__, *cut_load_statistics.__all__, *long_term_statistics.__all__,
           *spreading.__all__]
