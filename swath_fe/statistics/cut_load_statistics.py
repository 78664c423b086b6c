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

May import: numpy, :mod:`swath_fe.conventions`, :mod:`swath_fe.response_models`
(every model through one interface: its grid, ``sea_state_model`` and the
poles to integrate in closed form) and the two other modules of this package.
"""

from __future__ import annotations

import numpy as np

from swath_fe.conventions import COMPONENTS, STANDARD_CUTS
from swath_fe.response_models import response_model

from .response import fit_pole_terms, response_statistics
from .seastates import PiersonMoskowitz

__all__ = ["load_statistics", "load_amplitude_vs_hs"]


def load_statistics(analysis, sea_states, *, cuts=STANDARD_CUTS, components=COMPONENTS, model: str = "strip"):
    """Statistics of the integrated loads in irregular seas (each sea state
    with its own stochastic linearisation of the roll damping).

    Parameters
    ----------
    analysis : Analysis or ResponseModel
    sea_states : sequence of SeaState (:class:`swath_fe.statistics.seastates.SeaState`)
    cuts, components : names
    model : 'strip' (default) or '2d' (:func:`swath_fe.response_models.response_model`;
        a ResponseModel given as ``analysis`` is used as it is)

    Returns
    -------
    dict
        ``{sea_state.label: {cut: {component: ResponseStatistics}}}``; each
        ResponseStatistics has m0, significant_amplitude (2 sqrt(m0)), tz,
        mpm (most probable maximum over the sea state's duration), ...
    """
    rm = response_model(analysis, model)
    omega = rm.omega
    out = {}
    for ss in sea_states:
        spec = ss.spectrum
        # the quadratic roll damping linearised for this sea state
        loads = rm.sea_state_loads(spec)
        per = {}
        for cut in cuts:
            per[cut] = {}
            for comp in components:
                H = loads.total(cut, comp)
                poles = fit_pole_terms(omega, H, rm.pole_resonances)
                per[cut][comp] = response_statistics(omega, H, spec, resonances=poles, duration=ss.duration)
        out[ss.label] = per
    return out


def load_amplitude_vs_hs(analysis, hs_values, *, cut="crossdeck_midpoint", component="M", model="strip"):
    """(n_hs,) float: significant amplitudes 2 sqrt(m0) of one load in
    Pierson-Moskowitz seas of the given significant wave heights (the
    report's Figs. 20-22)."""
    rm = response_model(analysis, model)
    out = []
    for hs in np.atleast_1d(hs_values):
        spec = PiersonMoskowitz(float(hs))
        loads = rm.sea_state_loads(spec)  # roll damping linearised for this sea
        H = loads.total(cut, component)
        poles = fit_pole_terms(loads.omega, H, rm.pole_resonances)
        out.append(response_statistics(loads.omega, H, spec, resonances=poles).significant_amplitude)
    return np.array(out)
