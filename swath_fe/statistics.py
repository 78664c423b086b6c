"""Irregular-sea statistics of the cross-structure loads.

The load transfer functions of an :class:`swath_fe.analysis.Analysis` are
combined with wave spectra (:mod:`swath_fe.spectra`).  Near-trapped gap
resonances are treated analytically: for each resonance the analysis
reports (pole w_p from the section solver's resonance finder), the residue R
of each load's transfer function is fitted to the samples the adaptive grid
placed across the resonance, H ~ R / (w - w_p) + a + b (w - w_r), and the
pole term is integrated in closed form by
:func:`swath_fe.spectra.response_statistics`.  A grid that steps over the
resonance then gives the same spectral moments as one that resolves it.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np

from .cut_loads import COMPONENTS, STANDARD_CUTS
from .spectra import Bretschneider, Jonswap
from .spectra import PiersonMoskowitz, PoleTerm, response_statistics

LOG = logging.getLogger(__name__)

SPECTRA = {"pierson-moskowitz": PiersonMoskowitz, "bretschneider": Bretschneider, "jonswap": Jonswap}


@dataclass(frozen=True)
class SeaState:
    """One sea state.

    Attributes
    ----------
    spectrum : {'pierson-moskowitz', 'bretschneider', 'jonswap'}
    hs : float, m
    tp : float or None, s (Bretschneider and JONSWAP)
    gamma : float (JONSWAP peak enhancement, default 3.3)
    duration : float, s (for the most probable maximum; default 3 h)
    """

    spectrum: str
    hs: float
    tp: float | None = None
    gamma: float = 3.3
    duration: float = 3 * 3600.0

    @classmethod
    def from_parameters(cls, params: dict, *, duration: float | None = None) -> "SeaState":
        """From a config entry ``{spectrum, hs, tp, gamma, duration_hours}``
        (:class:`swath_fe.config.SeaState.parameters`)."""
        dur = duration if duration is not None else 3600.0 * float(params.get("duration_hours", 3.0))
        return cls(spectrum=params["spectrum"], hs=float(params["hs"]), tp=params.get("tp"),
                   gamma=float(params.get("gamma", 3.3)), duration=float(dur))

    def build(self):
        if self.spectrum not in SPECTRA:
            raise ValueError(f"sea state: unknown spectrum {self.spectrum!r}; choose from {sorted(SPECTRA)}")
        if self.spectrum == "pierson-moskowitz":
            return PiersonMoskowitz(self.hs)
        if self.tp is None:
            raise ValueError(f"sea state: the {self.spectrum} spectrum needs tp (s), got None")
        if self.spectrum == "bretschneider":
            return Bretschneider(self.hs, self.tp)
        return Jonswap(self.hs, self.tp, self.gamma)

    @property
    def label(self) -> str:
        s = f"{self.spectrum} Hs={self.hs:g} m"
        return s + (f" Tp={self.tp:g} s" if self.tp is not None else "")


def fit_pole_terms(omega, H, resonances, *, span: float = 3.0) -> list:
    """Residues of the resonances' poles in a sampled transfer function.

    Parameters
    ----------
    omega : (n,) float, rad/s
    H : (n,) complex
    resonances : sequence of objects with ``pole`` (complex) and ``omega``
    span : float
        Samples within ``span`` half-widths of each pole are used.

    Returns
    -------
    list of PoleTerm (resonances with fewer than 4 samples nearby are
    skipped: the grid did not resolve them and they are left out)
    """
    omega = np.asarray(omega, dtype=float)
    H = np.asarray(H, dtype=complex)
    out = []
    for r in resonances:
        wp = complex(r.pole)
        gam = -wp.imag
        if not gam > 0:
            continue
        near = np.abs(omega - wp.real) <= span * gam
        if near.sum() < 4:
            LOG.info("resonance at %.6g rad/s: %d samples across it, no pole term", wp.real, near.sum())
            continue
        w = omega[near]
        A = np.column_stack([1.0 / (w - wp), np.ones_like(w), w - wp.real])
        coef, *_ = np.linalg.lstsq(A, H[near], rcond=None)
        if abs(coef[0]) > 0:
            out.append(PoleTerm(wp, complex(coef[0])))
    return out


def load_statistics(analysis, sea_states, *, cuts=STANDARD_CUTS, components=COMPONENTS, model: str = "strip"):
    """Statistics of the integrated loads in irregular seas (each sea state
    with its own stochastic linearisation of the roll damping).

    Parameters
    ----------
    analysis : Analysis
    sea_states : sequence of SeaState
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
        spec = ss.build()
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


def significant_amplitude_vs_hs(analysis, hs_values, *, cut="crossdeck_midpoint", component="M", model="strip"):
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
