"""Irregular-sea statistics of the cross-structure cut loads of an analysis.

The load transfer functions of an :class:`swath_fe.analysis.Analysis` are
combined with the sea states of :mod:`swath_fe.statistics.seastates`.
Near-trapped gap resonances are treated analytically: for each resonance the
analysis reports (pole w_p from the section solver's resonance finder), the
residue R of each load's transfer function is fitted to the samples the
adaptive grid placed across the resonance
(:func:`swath_fe.statistics.response.fit_pole_terms`), and the pole term is
integrated in closed form by
:func:`swath_fe.statistics.response.response_statistics`.  A grid that steps
over the resonance then gives the same spectral moments as one that resolves
it.

Holds :func:`load_statistics` (every cut and component in every sea state) and
:func:`load_amplitude_vs_hs` (one load's significant amplitude against Hs in
Pierson-Moskowitz seas, the report's Figs. 20-22).

May import: numpy, :mod:`swath_fe.conventions` and the two other modules of
this package.  The analysis is taken as an argument (its ``loads``,
``loads_2d``, ``resonances`` and ``sea_state_model``), never imported: the
package sits below the pipeline.
"""

from __future__ import annotations

import numpy as np

from swath_fe.conventions import COMPONENTS, STANDARD_CUTS

from .response import fit_pole_terms, response_statistics
from .seastates import PiersonMoskowitz

__all__ = ["load_statistics", "load_amplitude_vs_hs"]


def load_statistics(analysis, sea_states, *, cuts=STANDARD_CUTS, components=COMPONENTS, model: str = "strip"):
    """Statistics of the integrated loads in irregular seas (each sea state
    with its own stochastic linearisation of the roll damping).

    Parameters
    ----------
    analysis : Analysis
    sea_states : sequence of SeaState (:class:`swath_fe.statistics.seastates.SeaState`)
    cuts, components : names
    model : 'strip' (default) or '2d'

    Returns
    -------
    dict
        ``{sea_state.label: {cut: {component: ResponseStatistics}}}``; each
        ResponseStatistics has m0, significant_amplitude (2 sqrt(m0)), tz,
        mpm (most probable maximum over the sea state's duration), ...
    """
    omega = (analysis.loads if model == "strip" else analysis.loads_2d).omega
    out = {}
    for ss in sea_states:
        spec = ss.spectrum
        # the quadratic roll damping linearised for this sea state
        _, loads, _ = analysis.sea_state_model(spec, model)
        per = {}
        for cut in cuts:
            per[cut] = {}
            for comp in components:
                H = loads.total(cut, comp)
                poles = fit_pole_terms(omega, H, analysis.resonances)
                per[cut][comp] = response_statistics(omega, H, spec, resonances=poles, duration=ss.duration)
        out[ss.label] = per
    return out


def load_amplitude_vs_hs(analysis, hs_values, *, cut="crossdeck_midpoint", component="M", model="strip"):
    """(n_hs,) float: significant amplitudes 2 sqrt(m0) of one load in
    Pierson-Moskowitz seas of the given significant wave heights (the
    report's Figs. 20-22)."""
    out = []
    for hs in np.atleast_1d(hs_values):
        spec = PiersonMoskowitz(float(hs))
        _, loads, _ = analysis.sea_state_model(spec, model)  # roll damping linearised for this sea
        H = loads.total(cut, component)
        poles = fit_pole_terms(loads.omega, H, analysis.resonances)
        out.append(response_statistics(loads.omega, H, spec, resonances=poles).significant_amplitude)
    return np.array(out)
