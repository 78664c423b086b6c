"""Nondimensional scales and headline metrics of DTNSRDC 77-0061 (theory.md sections 6-7).

Curphey & Lee (1977) plot every cross-deck load with two vertical scales:

* left (normalised by the ship's weight Delta, in N):
  ``M / (Delta A)`` and ``V2 / (Delta A / L)``, ``V3 / (Delta A / L)``;
* right (normalised by a hydrostatic force of the demihull):
  ``M / (rho g A_p d A)``, ``V2 / (rho g A_p A)``, ``V3 / (rho g A_w A)``,

with ``A`` the wave amplitude, ``A_p`` the side-projected submerged area of one
demihull, ``A_w`` the waterplane area, ``d = H/2 + h`` (half draft plus the
height of the cross-deck neutral axis above the waterline), and ``L`` a ship
length.  Motions: ``heave / A`` and ``roll / (K A)`` (wave slope, ``K = w^2/g``).

Which L and which A_w
---------------------
The report's printed twin-axis tick pairs fix the conventions.  For SWATH CVA
(Table 4: Delta = 101 000 LT, LOA 850 ft, LWL 751 ft, A_p = 53 250 ft^2,
A_w = 23 660 ft^2, H = 69.5 ft, h = 68.2 ft) Fig. 2 pairs left 2.0 with right
1.296, Fig. 4 left 10 / 20 with right 0.785 / 1.570 and Fig. 7 pairs right
0.883 / 1.767 with left 5 / 10.  With ``V = Delta / (rho g)`` these ratios are
``V / (A_p d)``, ``V / (L A_p)`` and ``V / (L A_w)``, and all three agree, to
the same common 0.5 % (the report's rho g), only with ``d = H/2 + h``,
``A_p`` per demihull, ``A_w`` = the printed (two-strut) waterplane area and
**L = length overall**; the waterline length would be 12 % off.  So
:func:`report_length` returns the overall length by default; pass
``convention="waterline"`` for the LWL form of theory.md section 6.

The abscissa: the report's lambda / B_m peaks "at wavelengths roughly three
to four times the maximum overall beam" and its SWATH 4 roll resonance sits at
lambda / B_m ~ 17; both read naturally only if B_m in the figures is the
overall beam (hull separation plus demihull beam), and that is the
convention of theory.md section 6: ``Analysis.b_m`` and
``Analysis.lambda_over_bm`` use the overall beam.  The metrics below also give
the wavelengths in demihull beams (``*_lambda_over_bdemihull``).

Everything here is a pure function (no analysis is run); :func:`closing_metrics`
reads an existing :class:`swath_fe.analysis.Analysis`.

May import numpy and :mod:`swath_fe.geometry` (the beams, for :func:`closing_metrics`,
which reads an analysis without importing :mod:`swath_fe.analysis`); nothing imports it
but the CLI, the report and the figure scripts.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = [
    "COMPONENT_UNITS",
    "ReportScales",
    "moment_arm",
    "ship_weight",
    "report_length",
    "left_scale",
    "right_scale",
    "wave_number",
    "heave_nondim",
    "roll_nondim",
    "section_draft",
    "resonance_mask",
    "diffraction_peak",
    "closing_metrics",
]

#: Dimensional unit of each load component per unit wave amplitude.
COMPONENT_UNITS = {"M": "N m/m", "V2": "N/m", "V3": "N/m"}


def _component(component: str) -> str:
    if component not in COMPONENT_UNITS:
        raise ValueError(f"component must be one of {tuple(COMPONENT_UNITS)}, got {component!r}")
    return component


def moment_arm(draft: float, neutral_axis_height: float) -> float:
    """``d = H/2 + h``, m: half draft plus the neutral-axis height above the waterline."""
    return 0.5 * float(draft) + float(neutral_axis_height)


def ship_weight(displacement_kg: float, g: float = 9.81) -> float:
    """Delta, N: the weight of a displacement given as a mass in kg."""
    return float(displacement_kg) * float(g)


def report_length(reference: dict, convention: str = "overall") -> float:
    """The ship length L of the left scales, m, from a config's [reference] table.

    ``convention`` is 'overall' (length_overall; what the report's figures use,
    see the module docstring) or 'waterline' (length_waterline).
    """
    key = {"overall": "length_overall", "waterline": "length_waterline"}.get(convention)
    if key is None:
        raise ValueError(f"convention must be 'overall' or 'waterline', got {convention!r}")
    return float(reference[key])


def left_scale(component: str, weight: float, length: float, amplitude: float = 1.0) -> float:
    """Divisor of the left scale: ``Delta A`` for M (N m), ``Delta A / L`` for V2, V3 (N)."""
    c = _component(component)
    if c == "M":
        return float(weight) * amplitude
    return float(weight) * amplitude / float(length)


def right_scale(component: str, *, side_area: float, waterplane_area: float, d: float,
                rho: float = 1025.0, g: float = 9.81, amplitude: float = 1.0) -> float:
    """Divisor of the right scale.

    ``rho g A_p d A`` for M (N m), ``rho g A_p A`` for V2 and ``rho g A_w A``
    for V3 (N); ``side_area`` = A_p (one demihull), ``waterplane_area`` = A_w.
    """
    c = _component(component)
    rg = float(rho) * float(g) * amplitude
    if c == "M":
        return rg * float(side_area) * float(d)
    if c == "V2":
        return rg * float(side_area)
    return rg * float(waterplane_area)


def wave_number(omega, g: float = 9.81):
    """Deep-water wave number K = w^2 / g, 1/m."""
    return np.asarray(omega, dtype=float) ** 2 / g


def heave_nondim(rao, amplitude: float = 1.0):
    """Heave / A (the RAO is per metre of wave amplitude already)."""
    return np.asarray(rao) / amplitude


def roll_nondim(rao, omega, g: float = 9.81, amplitude: float = 1.0):
    """Roll / (K A): roll angle (rad per m) over the wave slope."""
    return np.asarray(rao) / (wave_number(omega, g) * amplitude)


@dataclass(frozen=True)
class ReportScales:
    """The quantities behind both scales for one ship (SI).

    Attributes
    ----------
    weight : float, N (Delta)
    length : float, m (L of the left scales)
    side_area : float, m^2 (A_p, one demihull)
    waterplane_area : float, m^2 (A_w, both struts)
    d : float, m (H/2 + h)
    rho, g : float
    length_convention : str
    """

    weight: float
    length: float
    side_area: float
    waterplane_area: float
    d: float
    rho: float = 1025.0
    g: float = 9.81
    length_convention: str = "overall"

    @classmethod
    def from_reference(cls, reference: dict, *, rho: float = 1025.0, g: float = 9.81,
                       convention: str = "overall") -> "ReportScales":
        """From a config's [reference] table (Table 4 in SI; displacement in kg)."""
        return cls(
            weight=ship_weight(reference["displacement"], g),
            length=report_length(reference, convention),
            side_area=float(reference["demihull_projected_side_area"]),
            waterplane_area=float(reference["waterplane_area"]),
            d=moment_arm(reference["draft"], reference["neutral_axis_height"]),
            rho=rho, g=g, length_convention=convention,
        )

    @classmethod
    def from_analysis(cls, analysis, *, reference: dict | None = None,
                      convention: str = "overall") -> "ReportScales":
        """From the computed model: weight, A_p, A_w from its hydrostatics, d from
        its sections and neutral axis; L from ``reference`` (Table 4) when given,
        else from the mesh's particulars."""
        hy = analysis.hydrostatics
        g = analysis.settings.g
        if reference is not None:
            length = report_length(reference, convention)
        else:
            p = analysis.hull.particulars(n=40)
            length = p.length_overall if convention == "overall" else p.length_waterline
        return cls(
            weight=ship_weight(hy.displacement, g), length=float(length),
            side_area=float(hy.side_area_demihull), waterplane_area=float(hy.waterplane_area),
            d=moment_arm(section_draft(analysis.stations), analysis.settings.neutral_axis_height),
            rho=analysis.settings.rho, g=g, length_convention=convention,
        )

    def left(self, component: str) -> float:
        return left_scale(component, self.weight, self.length)

    def right(self, component: str) -> float:
        return right_scale(component, side_area=self.side_area, waterplane_area=self.waterplane_area,
                           d=self.d, rho=self.rho, g=self.g)

    def right_over_left(self, component: str) -> float:
        """Factor turning a left-scale value into the right-scale value."""
        return self.left(component) / self.right(component)

    def as_dict(self) -> dict:
        return asdict(self)


# ---------------------------------------------------------------------------
# Geometry read from an Analysis
# ---------------------------------------------------------------------------


def section_draft(stations) -> float:
    """Draft H, m: depth of the lowest wetted point below the waterline."""
    return -min(float(np.asarray(c, dtype=float)[:, 1].min()) for st in stations for c in st.contours)


# ---------------------------------------------------------------------------
# Peak location away from near-trapped gap resonances
# ---------------------------------------------------------------------------


def resonance_mask(omega, resonances, n_widths: float = 5.0, rel_band: float = 0.0):
    """(n,) bool: True where omega lies within ``n_widths`` half-widths of a
    resonance, or within ``rel_band`` of its frequency (the tails of a
    high-Q pole with a large residue reach far beyond a few widths).

    A resonance is anything with ``omega`` and either ``half_width`` or
    ``q_factor`` (half width = omega / (2 Q)).
    """
    w = np.asarray(omega, dtype=float)
    mask = np.zeros(w.shape, dtype=bool)
    for r in resonances:
        hw = getattr(r, "half_width", None)
        if hw is None:
            hw = r.omega / (2.0 * r.q_factor)
        mask |= np.abs(w - r.omega) <= max(n_widths * abs(hw), rel_band * r.omega)
    return mask


def running_median(x, width: int) -> np.ndarray:
    """Running median of ``x`` ((n,) float) over ``width`` (odd) points, the
    ends padded with zeros: what ``scipy.signal.medfilt(x, width)`` returns,
    without importing scipy.signal (0.4-0.9 s of every run's start-up for
    this one call)."""
    x = np.asarray(x, dtype=float)
    if width % 2 != 1 or width < 1:
        raise ValueError(f"running_median: width must be a positive odd integer, got {width!r}")
    h = width // 2
    padded = np.concatenate([np.zeros(h), x, np.zeros(h)])
    return np.median(np.lib.stride_tricks.sliding_window_view(padded, width), axis=-1)


def diffraction_peak(omega, response, resonances=(), n_widths: float = 5.0, rel_band: float = 0.0,
                     exclude=None) -> int:
    """Index of the broad diffraction peak of |response|: the largest value
    outside the resonance neighbourhoods (see :func:`resonance_mask`), outside
    ``exclude`` ((n,) bool, e.g. :meth:`swath_fe.analysis.Analysis.gap_spike_mask`:
    the bands of every station's gap resonances) and away from isolated
    spikes (points more than 1.5 times the 5-point running median)."""
    mag = np.abs(np.asarray(response))
    keep = ~resonance_mask(omega, resonances, n_widths, rel_band)
    if exclude is not None:
        keep &= ~np.asarray(exclude, dtype=bool)
    if not keep.any():
        raise ValueError("every frequency lies within a resonance neighbourhood")
    idx = np.flatnonzero(keep)
    if idx.size >= 5:
        spike = mag[idx] > 1.5 * running_median(mag[idx], 5)
        if (~spike).any():
            idx = idx[~spike]
    return int(idx[np.argmax(mag[idx])])


def _lam(g, w):
    return 2.0 * math.pi * g / w**2


def closing_metrics(analysis, *, reference: dict | None = None, scales: ReportScales | None = None,
                    n_widths: float = 5.0, cut: str = "crossdeck_midpoint") -> dict:
    """The report's closing checks (theory.md section 7) for one analysed ship.

    Parameters
    ----------
    analysis : swath_fe.analysis.Analysis
    reference : dict, optional
        The config's [reference] table (Table 4 in SI) for the printed heave
        period; ``heave_period_table4`` is NaN without it.
    scales : ReportScales, optional
        Adds the peak amplitudes on the left and right scales
        (``peak_M_left``, ``peak_M_right``, ``peak_V2_left``, ...).
    n_widths : float
        Points within this many half-widths of a near-trapped resonance of the
        representative section are ignored when locating the diffraction peak.
    cut : str

    Returns
    -------
    dict of plain floats: for the strip 3D model (keys without suffix) and the
    2D model (``*_2d``): lambda/B_m (B_m the overall beam) and lambda/b_demihull of the
    V2 and M peaks, of the restrained-body (incident + diffracted) M peak;
    |M|/|V2| at the M peak against d = H/2 + h (and the same ratio of the
    restrained-body loads at their M peak); |V2|/|V3| at the M peak;
    natural periods (heave strip/2D/Table 4, roll strip/2D) and the heave and
    roll natural wavelengths in units of B_m.
    """
    a = analysis
    g = a.settings.g
    w = np.asarray(a.omega, dtype=float)
    b_m = float(a.b_m)
    b_dh = float(getattr(a, "b_demihull", float("nan")))
    if not math.isfinite(b_dh):
        from .geometry import demihull_max_beam

        b_dh = demihull_max_beam(a.stations)
    draft = section_draft(a.stations)
    h = float(a.settings.neutral_axis_height)
    d = moment_arm(draft, h)
    out = {
        "b_m": b_m, "b_overall": b_m, "b_demihull": b_dh, "draft": draft, "neutral_axis_height": h, "d_half_draft_plus_h": d,
        "n_widths_excluded": float(n_widths),
        "gap_resonances": [
            {"omega": float(r.omega), "q_factor": float(r.q_factor), "lambda_over_bm": _lam(g, r.omega) / b_m,
             "symmetry": str(getattr(r, "symmetry", ""))} for r in a.resonances
        ],
    }
    for suffix, loads in (("", a.loads), ("_2d", a.loads_2d)):
        # the strip model's sum holds every station's gap poles (their
        # bands), the 2D model the midship section's own resonances only
        spikes = a.gap_spike_mask(w, "strip" if suffix == "" else "2d") if hasattr(a, "gap_spike_mask") else None
        m = loads.total(cut, "M")
        v2 = loads.total(cut, "V2")
        v3 = loads.total(cut, "V3")
        src = loads.by_source(cut, "M")
        restrained = src["incident"] + src["diffracted"]
        # Exclude 3 % of frequency around each resonance: a high-Q pole with
        # a large residue keeps its tail above the diffraction peak well
        # beyond a few half-widths.
        im = diffraction_peak(w, m, a.resonances, n_widths, rel_band=0.03, exclude=spikes)
        iv = diffraction_peak(w, v2, a.resonances, n_widths, rel_band=0.03, exclude=spikes)
        ir = diffraction_peak(w, restrained, a.resonances, n_widths, rel_band=0.03, exclude=spikes)
        for key, i in (("M", im), ("V2", iv), ("M_restrained", ir)):
            lam = _lam(g, w[i])
            out[f"peak_{key}_lambda_over_bm{suffix}"] = lam / b_m
            out[f"peak_{key}_lambda_over_bdemihull{suffix}"] = lam / b_dh
        out[f"peak_M_amplitude{suffix}"] = float(abs(m[im]))
        out[f"peak_V2_amplitude{suffix}"] = float(abs(v2[iv]))
        arm = float(abs(m[im]) / abs(v2[im]))
        out[f"M_over_V2_at_M_peak{suffix}"] = arm
        out[f"M_over_V2_over_d{suffix}"] = arm / d
        if scales is not None:
            for key, val in (("M", abs(m[im])), ("V2", abs(v2[iv]))):
                out[f"peak_{key}_left{suffix}"] = float(val / scales.left(key))
                out[f"peak_{key}_right{suffix}"] = float(val / scales.right(key))
        v2r = loads.by_source(cut, "V2")
        v2r = v2r["incident"] + v2r["diffracted"]
        out[f"M_over_V2_over_d_restrained{suffix}"] = float(abs(restrained[ir]) / abs(v2r[ir]) / d)
        out[f"V2_over_V3_at_M_peak{suffix}"] = float(abs(v2[im]) / abs(v3[im]))
        # Heave's share of M at the peak (the report: small).
        out[f"heave_share_of_M_at_peak{suffix}"] = float(abs(src["heave"][im]) / abs(m[im]))
    for suffix, mot in (("", a.motions), ("_2d", a.motions_2d)):
        for mode in ("heave", "roll"):
            t = float(mot.natural_periods.get(mode, float("nan")))
            out[f"{mode}_period{suffix}"] = t
            out[f"{mode}_lambda_over_bm{suffix}"] = (g * t**2 / (2 * math.pi)) / b_m if math.isfinite(t) else float("nan")
    out["heave_period_table4"] = float(reference["heave_period"]) if reference and "heave_period" in reference \
        else float("nan")
    return out
