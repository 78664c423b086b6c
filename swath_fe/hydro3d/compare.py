"""Strip theory against 3D: frequency choice, peak table, figures, summary.

:func:`run_compare` takes a finished strip :class:`~swath_fe.analysis.Analysis`,
chooses the 3D frequencies from it (:func:`choose_frequencies`,
dense around the strip peaks of the midpoint M and V2), runs the 3D backend
on the same mass model and cuts, and returns an :class:`~swath_fe.hydro3d.analysis3d.Analysis3D`.
:func:`peak_table` sets the two side by side: for each cut and component the
peak magnitude, its wavelength in overall beams and the strip / 3D ratio of
the peaks; peaks of the 3D curve are refined by a parabola in log wavelength
through the three samples around the largest one.

Wavelengths are given over the maximum OVERALL beam of the wetted hull
(theory.md section 6).

May import numpy, matplotlib (lazily), the ground floor and :mod:`.analysis3d`.
"""

from __future__ import annotations

import base64
import io
import math

import numpy as np

from ..conventions import COMPONENTS, frequency_of_wavelength, wavelength
from ..geometry import overall_beam
from .analysis3d import Analysis3D, analyse_3d

MOTION_MODES = ("sway", "heave", "roll")


def choose_frequencies(omega, curves, n: int, *, g: float = 9.81, b_overall: float,
                       lambda_range=(1.5, 25.0)) -> np.ndarray:
    """``n`` frequencies for the 3D solution, placed where the strip result
    needs them: equal steps of a measure that adds, over log wavelength, a
    uniform part and the arc length of each normalised strip curve |H| /
    max |H| (so the points crowd where the strip loads change fast and around
    their peaks), over lambda / B_overall in ``lambda_range``.

    Parameters
    ----------
    omega : (m,) float, rad/s: the strip grid
    curves : sequence of (m,) complex: strip transfer functions to follow
    """
    omega = np.asarray(omega, dtype=float)
    lam = wavelength(omega, g)
    lo, hi = (v * b_overall for v in lambda_range)
    order = np.argsort(lam)
    lam = lam[order]
    s = np.log(lam)
    keep = (lam >= lo * 0.999) & (lam <= hi * 1.001)
    measure = np.zeros(s.size)
    span = s[keep][-1] - s[keep][0] if keep.sum() > 1 else 1.0
    steps = np.zeros(s.size - 1)
    for c in curves:
        a = np.abs(np.asarray(c))[order]
        a = a / max(a[keep].max() if keep.any() else a.max(), 1e-300)
        steps += np.abs(np.diff(a))
    steps = np.where(keep[1:] & keep[:-1], steps + 0.6 * len(curves) * np.diff(s) / span, 0.0)
    measure[1:] = np.cumsum(steps)
    if measure[-1] <= 0:
        lam_new = np.geomspace(lo, hi, n)
    else:
        targets = np.linspace(measure[keep][0], measure[keep][-1], n)
        lam_new = np.exp(np.interp(targets, measure, s))
    return np.unique(np.sort(frequency_of_wavelength(lam_new, g)))


def run_compare(analysis, mass_cfg, *, n_frequencies: int = 24, workers=None, scheduler=None, callback=None,
                lambda_range=(1.5, 25.0), backend=None, omega=None, prefetch=None) -> Analysis3D:
    """The 3D backend on the strip analysis' hull, mass model and cuts, at
    ``n_frequencies`` frequencies chosen from the strip midpoint M and V2
    (or at ``omega``, rad/s, when given: e.g. :func:`peak_frequencies`);
    ``prefetch``: frequencies solved in the same batch for later
    :meth:`~swath_fe.hydro3d.analysis3d.Analysis3D.at` calls (see
    :func:`~swath_fe.hydro3d.analysis3d.analyse_3d`)."""
    hull = analysis.hull
    b = overall_beam(hull=hull)
    curves = [analysis.loads.total("crossdeck_midpoint", c) for c in ("M", "V2")]
    w = np.sort(np.asarray(omega, dtype=float)) if omega is not None else \
        choose_frequencies(analysis.omega, curves, n_frequencies, g=analysis.settings.g, b_overall=b,
                           lambda_range=lambda_range)
    return analyse_3d(hull, analysis.settings, mass_cfg, w, workers=workers, scheduler=scheduler, callback=callback,
                      cuts=analysis.settings.cuts, ship=analysis.mass, backend=backend, prefetch=prefetch)


#: The wavelength window of :func:`peak_frequencies`, in units of the strip
#: peak's wavelength: the 3D peak of the midpoint M lay at 0.86-0.88 of it on
#: SWATH 4 (trimmed and before trimming), 0.92 on SWATH 1 and 0.77 on the
#: short-strut SWATH (docs/guide/strip_vs_3d.md), so the window reaches below that.
PEAK_WINDOW = (0.7, 1.12)


def peak_frequencies(analysis, n: int, *, cut: str = "crossdeck_midpoint", component: str = "M",
                     window=PEAK_WINDOW) -> np.ndarray:
    """``n`` frequencies (rad/s) for a cheap 3D check of the strip peak: uniform
    in log wavelength over ``window`` times the wavelength of the strip peak
    of ``cut``/``component`` (its diffraction peak over 1.5-10 overall beams,
    the 2D gap resonances' bands skipped, as :func:`peak_table` reads it)."""
    if n < 2:
        raise ValueError(f"[hydro] n_frequencies must be >= 2 for compare_frequencies = 'peak', got {n}")
    b = overall_beam(hull=analysis.hull)
    g = analysis.settings.g
    lam = wavelength(analysis.omega, g) / b
    excl = [(wavelength(r.omega + 10 * r.half_width, g) / b, wavelength(max(r.omega - 10 * r.half_width, 1e-9), g) / b)
            for r in analysis.resonances]
    _, lam_peak = window_peak(lam, analysis.loads.total(cut, component), 1.5, PEAK_RANGE_MAX, excl)
    if not math.isfinite(lam_peak):
        raise ValueError(f"no strip peak of {cut}/{component} over 1.5-{PEAK_RANGE_MAX:g} overall beams")
    lam_new = np.geomspace(window[0] * lam_peak, window[1] * lam_peak, int(n)) * b
    return np.sort(frequency_of_wavelength(lam_new, g))


def window_peak(lam_over_b, values, lo, hi, exclude=()):
    """(peak |H|, lambda/B at the peak) over lo <= lambda/B <= hi; the
    largest sample, refined by a parabola in log(lambda) through its
    neighbours when it is an interior maximum.  ``exclude``: (lo, hi)
    intervals of lambda/B to skip (narrow 2D gap resonances)."""
    x = np.asarray(lam_over_b, dtype=float)
    a = np.abs(np.asarray(values))
    order = np.argsort(x)
    x, a = x[order], a[order]
    keep = (x >= lo) & (x <= hi)
    for e0, e1 in exclude:
        keep &= ~((x >= e0) & (x <= e1))
    idx = np.nonzero(keep)[0]
    if idx.size == 0:
        return float("nan"), float("nan")
    i = idx[np.argmax(a[idx])]
    if 0 < i < x.size - 1 and keep[i - 1] and keep[i + 1]:
        s = np.log(x[i - 1:i + 2])
        c = np.polyfit(s, a[i - 1:i + 2], 2)
        if c[0] < 0:
            sp = -c[1] / (2 * c[0])
            if s[0] <= sp <= s[2]:
                return float(np.polyval(c, sp)), float(math.exp(sp))
    return float(a[i]), float(x[i])


PEAK_RANGE_MAX = 10.0  # lambda / B_overall: the diffraction-peak region


def gap_exclusions(analysis, b: float) -> list:
    """(lo, hi) intervals of lambda / ``b`` (m / m) within ten half-widths of
    each 2D gap resonance of the strip ``analysis``: the strip samples the
    peak finders skip (:func:`window_peak`'s ``exclude``)."""
    g = analysis.settings.g
    return [(wavelength(r.omega + 10 * r.half_width, g) / b, wavelength(max(r.omega - 10 * r.half_width, 1e-9), g) / b)
            for r in analysis.resonances]


def peak_table(analysis, a3: Analysis3D, *, lambda_max: float = PEAK_RANGE_MAX) -> list[dict]:
    """Rows {location, component, strip_peak, strip_lambda_over_b, peak_3d,
    lambda_over_b_3d, ratio} for every cut and component, and for the sway,
    heave and roll RAOs (location 'motions'), over the 3D wavelengths up to
    ``lambda_max`` overall beams (the diffraction peak; the roll resonance
    beyond it is compared by its natural period instead: both models damp it
    with the same viscous model, but its peak depends on how near a 3D
    frequency falls to it).  Strip samples within ten half-widths of a 2D gap
    resonance are skipped."""
    b = a3.b_overall
    g = analysis.settings.g
    lam_s = wavelength(analysis.omega, g) / b
    lam_3 = a3.lambda_over_b
    lo, hi = float(lam_3.min()), min(float(lam_3.max()), float(lambda_max))
    excl = gap_exclusions(analysis, b)
    rows = []

    def add(loc, comp, hs, h3):
        ps, ls = window_peak(lam_s, hs, lo, hi, excl)
        p3, l3 = window_peak(lam_3, h3, lo, hi)
        rows.append({"location": loc, "component": comp, "strip_peak": ps, "strip_lambda_over_b": ls,
                     "peak_3d": p3, "lambda_over_b_3d": l3, "ratio": ps / p3 if p3 > 0 else float("nan")})

    for cut in a3.loads.cuts:
        for comp in COMPONENTS:
            add(cut.name, comp, analysis.loads.total(cut.name, comp), a3.loads.total(cut.name, comp))
    for m in MOTION_MODES:
        add("motions", m, analysis.motions[m], a3.motions[m])
    return rows


#: The loads of the strip / 3D comparison at every heading: the centreplane cut's M and V2, and its
#: global loads (issue 22).
HEADING_LOADS = ("M", "V2", "Mpitch", "Myaw")


def heading_peak_table(analysis, a3: Analysis3D, *, cut: str = "crossdeck_midpoint",
                       lambda_max: float = PEAK_RANGE_MAX) -> list[dict]:
    """Strip against 3D at every heading both analyses computed.

    Rows {heading, load, strip_peak, strip_lambda_over_b, peak_3d, lambda_over_b_3d, ratio,
    max_error_over_max_3d} for :data:`HEADING_LOADS` at ``cut`` (the centreplane cut): the peaks over
    the 3D wavelengths up to ``lambda_max`` overall beams (strip on the headings' grid, its 2D gap
    resonances skipped; 3D on its grid), their ratio, and the strip error against 3D over the 3D
    frequencies, max |H_strip - H_3d| / max |H_3d|, with the strip solved exactly there
    (:meth:`swath_fe.analysis.Analysis.at`).  Empty when the strip analysis has no headings.
    """
    hr = analysis.heading_responses
    heads_3d = [float(h) for h in getattr(a3, "headings", [90.0])]
    if hr is None:
        return []
    b = a3.b_overall
    g = analysis.settings.g
    lam3 = a3.lambda_over_b
    lo, hi = float(lam3.min()), min(float(lam3.max()), float(lambda_max))
    excl = gap_exclusions(analysis, b)

    def h(loads, comp):
        return loads.global_total(comp) if comp in ("V1", "Mpitch", "Myaw") else loads.total(cut, comp)

    rows: list = []
    both = [float(beta) for beta in hr.headings if float(beta) in heads_3d]
    # the strip model solved exactly at the 3D frequencies, every heading in one go
    ats = analysis.at_headings(a3.omega, both) if both else {}
    for beta in both:
        r = hr.heading(beta)
        r3 = a3.heading(beta)
        at = ats[beta]
        lam_s = wavelength(r.motions.omega, g) / b
        # the heading's own gap spikes (the beam sea's bands moved with the heading) are not peaks
        off = ~analysis.gap_spike_mask(r.motions.omega, heading=beta)
        for comp in HEADING_LOADS:
            ps, ls = window_peak(lam_s, h(r.loads, comp) * off, lo, hi, excl)
            h3 = h(r3.loads, comp)
            p3, l3 = window_peak(lam3, h3, lo, hi)
            err = float(np.abs(h(at.loads, comp) - h3).max() / max(float(np.abs(h3).max()), 1e-300))
            # a peak on the window's edge is the window's largest value, not the load's peak
            edge = any(abs(v - e) <= 1e-6 * e for v in (ls, l3) for e in (lo, hi) if math.isfinite(v))
            rows.append({"heading": float(beta), "load": comp, "strip_peak": ps, "strip_lambda_over_b": ls,
                         "peak_3d": p3, "lambda_over_b_3d": l3, "ratio": ps / p3 if p3 > 0 else float("nan"),
                         "max_error_over_max_3d": err, "vanishes": False, "window_edge": bool(edge)})
    # a load that vanishes at a heading by the hull's symmetry (Mpitch in head and following seas on a
    # centreplane-symmetric twin): both peaks are round-off or mesh asymmetry, and their ratio means nothing
    for comp in HEADING_LOADS:
        own = [r for r in rows if r["load"] == comp]
        top = max([r["peak_3d"] for r in own if math.isfinite(r["peak_3d"])] + [0.0])
        for r in own:
            if top > 0 and r["peak_3d"] < VANISHING * top and r["strip_peak"] < VANISHING * top:
                r.update(vanishes=True, ratio=float("nan"), max_error_over_max_3d=float("nan"))
    return rows


#: A heading's peak below this share of the load's largest peak over the headings, in both models, is a
#: load that vanishes there by symmetry (:func:`heading_peak_table`).
VANISHING = 1e-3


def motions_at_peak(analysis, a3: Analysis3D, *, cut: str = "crossdeck_midpoint", component: str = "M",
                    lambda_max: float = PEAK_RANGE_MAX) -> dict:
    """At the 3D frequency of the largest |component| (up to ``lambda_max``):
    {lambda_over_b, mode: {strip, d3, ratio}} for sway, heave and roll, the
    strip RAO interpolated in omega."""
    lam = a3.lambda_over_b
    sel = np.nonzero(lam <= lambda_max)[0]
    k = sel[np.argmax(np.abs(a3.loads.total(cut, component))[sel])]
    w = a3.omega[k]
    out = {"lambda_over_b": float(lam[k]), "omega": float(w)}
    for m in MOTION_MODES:
        hs = analysis.motions[m]
        v = abs(np.interp(w, analysis.omega, hs.real) + 1j * np.interp(w, analysis.omega, hs.imag))
        v3 = abs(a3.motions[m][k])
        out[m] = {"strip": float(v), "d3": float(v3), "ratio": float(v / v3) if v3 > 0 else None}
    return out


def at_frequencies(analysis, a3: Analysis3D, cut: str = "crossdeck_midpoint") -> list[dict]:
    """Strip against 3D at each 3D frequency for one cut: |H| of both and
    their ratio, and the phase difference (deg), for M, V2, V3; the strip
    value is interpolated in omega (real and imaginary parts)."""
    out = []
    for comp in COMPONENTS:
        hs = analysis.loads.total(cut, comp)
        hs3 = np.interp(a3.omega, analysis.omega, hs.real) + 1j * np.interp(a3.omega, analysis.omega, hs.imag)
        h3 = a3.loads.total(cut, comp)
        for k, w in enumerate(a3.omega):
            out.append({"component": comp, "omega": float(w), "lambda_over_b": float(a3.lambda_over_b[k]),
                        "strip": float(abs(hs3[k])), "d3": float(abs(h3[k])),
                        "ratio": float(abs(hs3[k]) / abs(h3[k])) if abs(h3[k]) > 0 else float("nan"),
                        "phase_deg": float(np.degrees(np.angle(hs3[k] * np.conj(h3[k]))))})
    return out


def summary_block(analysis, a3: Analysis3D) -> dict:
    """The ``hydro3d`` entry of summary.json: both backends' transfer
    functions at the 3D frequencies, the peak table and the cost."""
    def cplx(z):
        z = np.asarray(z)
        return {"abs": [float(v) for v in np.abs(z)], "phase_deg": [float(v) for v in np.degrees(np.angle(z))]}

    loads = {}
    for cut in a3.loads.cuts:
        loads[cut.name] = {}
        for comp in COMPONENTS:
            hs = analysis.loads.total(cut.name, comp)
            hs3 = np.interp(a3.omega, analysis.omega, hs.real) + 1j * np.interp(a3.omega, analysis.omega, hs.imag)
            loads[cut.name][comp] = {"strip": cplx(hs3), "capytaine": cplx(a3.loads.total(cut.name, comp))}
    motions = {}
    for m in MOTION_MODES:
        hs = analysis.motions[m]
        hs3 = np.interp(a3.omega, analysis.omega, hs.real) + 1j * np.interp(a3.omega, analysis.omega, hs.imag)
        motions[m] = {"strip": cplx(hs3), "capytaine": cplx(a3.motions[m])}
    hyd = a3.mesh.hydrostatics() if a3.mesh is not None else {}
    return {
        "backends": ["strip", a3.hydro.backend],
        "b_overall": float(a3.b_overall),
        "panels": int(a3.hydro.panels.n),
        "method": a3.hydro.info.get("method"),
        "omega": [float(v) for v in a3.omega],
        "lambda_over_b_overall": [float(v) for v in a3.lambda_over_b],
        "loads": loads,
        "motions": motions,
        "natural_periods": {k: (float(v) if math.isfinite(v) else None) for k, v in a3.motions.natural_periods.items()},
        "natural_periods_strip": {k: (float(v) if math.isfinite(v) else None)
                                  for k, v in analysis.motions.natural_periods.items()},
        "motions_at_peak": motions_at_peak(analysis, a3),
        "peaks": [{k: (float(v) if isinstance(v, float) and math.isfinite(v) else (v if not isinstance(v, float) else None))
                   for k, v in r.items()} for r in peak_table(analysis, a3)],
        "headings": [{k: (float(v) if isinstance(v, float) and math.isfinite(v) else (v if not isinstance(v, float) else None))
                      for k, v in r.items()} for r in heading_peak_table(analysis, a3)],
        "mesh_hydrostatics": {k: float(v) for k, v in hyd.items()},
        "seconds": float(a3.seconds),
        "seconds_per_frequency": float(np.mean(a3.hydro.seconds)) if a3.hydro.seconds.size else None,
        "workers": int(a3.workers),
    }


def _png(fig) -> str:
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode("ascii")


def figure_compare(analysis, a3: Analysis3D, cut: str = "crossdeck_midpoint") -> str:
    """PNG (base64): |M|, |V2|, |V3| at one cut and |sway|, |heave|, |roll|
    against lambda / B_overall, strip (line) and 3D (markers)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    b = a3.b_overall
    lam_s = wavelength(analysis.omega, analysis.settings.g) / b
    lo, hi = a3.lambda_over_b.min(), a3.lambda_over_b.max()
    sel = (lam_s >= lo) & (lam_s <= hi)
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))
    units = {"M": "N m / m", "V2": "N / m", "V3": "N / m", "sway": "m / m", "heave": "m / m", "roll": "rad / m"}
    for ax, comp in zip(axes[0], COMPONENTS):
        ax.plot(lam_s[sel], np.abs(analysis.loads.total(cut, comp))[sel], "-", label="strip")
        ax.plot(a3.lambda_over_b, np.abs(a3.loads.total(cut, comp)), "o-", ms=3, label="3D (Capytaine)")
        ax.set_title(f"{comp} at {cut}", fontsize=9)
        ax.set_ylabel(f"|{comp}| [{units[comp]}]")
    for ax, m in zip(axes[1], MOTION_MODES):
        ax.plot(lam_s[sel], np.abs(analysis.motions[m])[sel], "-", label="strip")
        ax.plot(a3.lambda_over_b, np.abs(a3.motions[m]), "o-", ms=3, label="3D (Capytaine)")
        ax.set_title(m, fontsize=9)
        ax.set_ylabel(f"|{m}| [{units[m]}]")
    for ax in axes.ravel():
        ax.set_xscale("log")
        ax.set_xlabel("wavelength / overall beam")
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    from ..report import fixed_layout  # margins in inches: tight_layout measured every tick label first

    fixed_layout(fig, top=0.36, hgap=0.75)
    return _png(fig)


def report_sections(analysis, a3: Analysis3D) -> list[tuple[str, str]]:
    """(title, html) sections for the run report: the peak table and the
    overlay figures of the three standard cuts."""
    import html as _html

    rows = "".join(
        f"<tr><td>{_html.escape(r['location'])}</td><td>{r['component']}</td><td>{r['strip_peak']:.4g}</td>"
        f"<td>{r['strip_lambda_over_b']:.3g}</td><td>{r['peak_3d']:.4g}</td><td>{r['lambda_over_b_3d']:.3g}</td>"
        f"<td>{r['ratio']:.3f}</td></tr>" for r in peak_table(analysis, a3))
    table = ("<p>Strip theory against the 3D panel method (Capytaine, direct method, "
             f"{a3.hydro.panels.n} panels, {a3.omega.size} frequencies, {a3.seconds:.0f} s). Peaks over "
             f"&lambda;/B<sub>overall</sub> = {a3.lambda_over_b.min():.2g} .. {a3.lambda_over_b.max():.2g} "
             f"(B<sub>overall</sub> = {a3.b_overall:.4g} m); ratio = strip / 3D.</p>"
             "<table><tr><th>location</th><th>component</th><th>strip peak</th><th>&lambda;/B</th>"
             "<th>3D peak</th><th>&lambda;/B</th><th>ratio</th></tr>" + rows + "</table>")
    nat3, nats = a3.motions.natural_periods, analysis.motions.natural_periods
    table += ("<p>Natural periods, strip / 3D: " + ", ".join(
        f"{k} {nats.get(k, float('nan')):.3g} / {nat3.get(k, float('nan')):.3g} s" for k in ("heave", "roll", "pitch"))
        + ".</p>")
    mp = motions_at_peak(analysis, a3)
    table += (f"<p>Motions at the 3D peak of the midpoint M (&lambda;/B = {mp['lambda_over_b']:.3g}), strip / 3D: "
              + ", ".join(f"{m} {mp[m]['ratio']:.3f}" for m in MOTION_MODES) + ".</p>")
    hrows = heading_peak_table(analysis, a3)
    if hrows:
        table += ("<p>At every heading (centreplane cut; Mpitch and Myaw about the reference point; error = "
                  "max |strip - 3D| / max |3D| over the 3D frequencies; * a peak on the edge of the 3D window "
                  "is the window's largest value, not the load's peak):</p><table><tr><th>heading [deg]</th>"
                  "<th>load</th><th>strip peak</th><th>&lambda;/B</th><th>3D peak</th><th>&lambda;/B</th>"
                  "<th>ratio</th><th>error</th></tr>" + "".join(
                      f"<tr><td>{r['heading']:g}</td><td>{r['load']}{' *' if r['window_edge'] else ''}</td>"
                      f"<td>{r['strip_peak']:.4g}</td>"
                      f"<td>{r['strip_lambda_over_b']:.3g}</td><td>{r['peak_3d']:.4g}</td>"
                      f"<td>{r['lambda_over_b_3d']:.3g}</td>"
                      + ("<td colspan='2'>vanishes by symmetry</td>" if r["vanishes"] else
                         f"<td>{r['ratio']:.3f}</td><td>{r['max_error_over_max_3d']:.3f}</td>")
                      + "</tr>" for r in hrows) + "</table>")
    out = [("Strip theory against 3D: peaks", table)]
    for cut in a3.loads.cuts:
        b64 = figure_compare(analysis, a3, cut.name)
        out.append((f"Strip theory against 3D: {cut.name}",
                    f"<img alt='strip against 3D at {_html.escape(cut.name)}' src='data:image/png;base64,{b64}'/>"))
    return out


# ---------------------------------------------------------------------------
# The modelling error in the error budget (issue 25)
# ---------------------------------------------------------------------------

#: Strip / 3D peak ratios measured on hulls of the project (the 3D backend at
#: its default 3,084-panel mesh, both with the default viscous damping; see
#: docs/guide/strip_vs_3d.md for the runs): what a run without a 3D check is
#: told about the modelling error it does not know.
MEASURED_RANGE = (
    "measured strip / 3D peak ratios on the project's hulls: SWATH 4 midpoint M 0.90 (its peak at a 14 % longer "
    "wavelength), SWATH 1 1.08 (9 % longer), the Wigley catamaran 0.97, SWATH 4 before trimming 0.84, "
    "a 70 m short-strut SWATH 0.90 "
    "(30 % longer) but its total M "
    "1.19 (strip heave far too large near the peak); at a fixed wavelength near the peak the strip M is 30 % low "
    "to 55 % high (docs/guide/strip_vs_3d.md)")


def modelling_error_block(analysis, a3, design: dict | None = None) -> dict:
    """The ``modelling_error`` entry of summary.json.

    With a 3D analysis: per global load (every cut and component), the
    strip / 3D ratio of the peaks (each its own model's peak over the 3D
    wavelengths up to :data:`PEAK_RANGE_MAX` overall beams, :func:`peak_table`;
    None, with ``peak_in_range`` false, where either maximum lies at an end
    of those wavelengths, or where the strip peak over the whole diffraction
    range, 1.5-10 overall beams, lies outside them, e.g. a V3 peak at the
    heave resonance outside a ``compare_frequencies = "peak"`` window).
    ``ratio_taken`` says where the load's ratio was taken: 'peak' (both
    peaks inside the 3D wavelengths), 'nearest_3d' (the ratio of the two
    models at the 3D frequency nearest the strip peak, ``ratio_nearest_3d``
    at ``nearest_3d_wavelength`` m, the strip model solved there exactly) or
    'none' (no strip peak over 1.5-10 overall beams);
    and of the transfer functions at the design wave's frequency (both models
    solved there exactly: :meth:`Analysis.at` and :meth:`Analysis3D.at`),
    and which model the design wave came from.  Without one: that the strip
    result's modelling error is unknown, with :data:`MEASURED_RANGE`.

    Parameters
    ----------
    analysis : Analysis (strip)
    a3 : Analysis3D or None
    design : dict or None
        The design wave: ``omega`` (rad/s), ``model``, ``cut``, ``component``.
    """
    dw = None
    if design is not None:
        w_d = float(design["omega"])
        dw = {"omega": w_d, "wavelength": float(wavelength(w_d, analysis.settings.g)),
              "lambda_over_bm": float(wavelength(w_d, analysis.settings.g) / analysis.b_m),
              "model": str(design["model"]), "cut": str(design["cut"]), "component": str(design["component"])}
    if a3 is None:
        return {"measured": False, "design_wave": dw,
                "note": "the modelling error of the strip result is unknown: no 3D run was made "
                        "([hydro] compare = true runs one; compare_frequencies = \"peak\" makes it cheap); "
                        + MEASURED_RANGE}
    rows = {(r["location"], r["component"]): r for r in peak_table(analysis, a3)}
    lam_3 = a3.lambda_over_b
    lo, hi = float(lam_3.min()), min(float(lam_3.max()), PEAK_RANGE_MAX)
    g = analysis.settings.g
    lam_s = wavelength(analysis.omega, g) / a3.b_overall
    excl = gap_exclusions(analysis, a3.b_overall)

    def inside(v):
        # a maximum at an end of the 3D wavelengths is that end's value, not a peak
        return v is not None and math.isfinite(v) and lo * (1 + EDGE) < v < hi * (1 - EDGE)

    at_s = at_3 = None
    if dw is not None:
        at_s = analysis.at([dw["omega"]]).loads
        at_3 = a3.at([dw["omega"]]).loads
    # each load's strip peak over the whole diffraction range (1.5-10 overall
    # beams, the strip grid), not only inside the 3D window: the window's
    # largest strip sample is not the peak when the peak lies beyond an end
    # (a strip sample can lie more than EDGE inside the end)
    full = {(c.name, k): window_peak(lam_s, analysis.loads.total(c.name, k), 1.5, PEAK_RANGE_MAX, excl)[1]
            for c in a3.loads.cuts for k in COMPONENTS}
    nearest = {key: int(np.argmin(np.abs(np.log(lam_3 / v)))) for key, v in full.items() if math.isfinite(v)}
    # the strip model solved exactly at those 3D frequencies (no interpolation on the strip grid)
    need = sorted(set(nearest.values()))
    near_loads = analysis.at(a3.omega[need]).loads if need else None
    loads = []
    for cut in a3.loads.cuts:
        for comp in COMPONENTS:
            key = (cut.name, comp)
            r = rows[key]
            both = inside(full[key]) and inside(r["strip_lambda_over_b"]) and inside(r["lambda_over_b_3d"])
            entry = {"location": cut.name, "component": comp,
                     "ratio_at_peak": _finite(r["ratio"]) if both else None, "peak_in_range": bool(both),
                     "strip_lambda_over_b": _finite(r["strip_lambda_over_b"]),
                     "lambda_over_b_3d": _finite(r["lambda_over_b_3d"]), "ratio_at_design_wave": None,
                     "strip_peak_lambda_over_b": _finite(full[key]),
                     "ratio_taken": "peak" if both else ("nearest_3d" if key in nearest else "none"),
                     "ratio_nearest_3d": None, "nearest_3d_lambda_over_b": None, "nearest_3d_wavelength": None}
            if not both and key in nearest:
                k = nearest[key]
                i = need.index(k)
                h3 = abs(complex(a3.loads.total(cut.name, comp)[k]))
                hs = abs(complex(near_loads.total(cut.name, comp)[i]))
                entry.update(ratio_nearest_3d=_finite(hs / h3) if h3 > 0 else None,
                             nearest_3d_lambda_over_b=float(lam_3[k]),
                             nearest_3d_wavelength=float(wavelength(a3.omega[k], g)))
            if at_s is not None:
                h3 = abs(complex(at_3.total(cut.name, comp)[0]))
                entry["ratio_at_design_wave"] = _finite(abs(complex(at_s.total(cut.name, comp)[0])) / h3) \
                    if h3 > 0 else None
            loads.append(entry)
    lam = a3.lambda_over_b
    return {"measured": True, "backend": str(a3.hydro.backend), "n_frequencies_3d": int(a3.omega.size),
            "lambda_over_b_3d": [float(lam.min()), float(lam.max())], "b_overall": float(a3.b_overall),
            "seconds_3d": float(a3.seconds), "design_wave": dw, "loads": loads}


EDGE = 0.01  # relative: a peak this close to an end of the 3D wavelengths is not inside them


def _finite(v):
    v = float(v)
    return v if math.isfinite(v) else None


def modelling_error_lines(block: dict) -> list[str]:
    """Plain-text lines of a ``modelling_error`` block (the printed table and the report)."""
    out = []
    dw = block.get("design_wave")
    if dw is not None:
        out.append(f"design wave: {dw['component']} at {dw['cut']}, omega {dw['omega']:.4f} rad/s "
                   f"(lambda/B_m {dw['lambda_over_bm']:.3f}), from the {dw['model']} model")
    if not block["measured"]:
        out.append("modelling error: " + block["note"])
        return out
    lo, hi = block["lambda_over_b_3d"]
    out.append(f"modelling error (strip / 3D, {block['backend']} at {block['n_frequencies_3d']} frequencies, "
               f"lambda/B_overall {lo:.2f}-{hi:.2f}, {block['seconds_3d']:.0f} s): "
               + "; ".join(f"{r['location']} {r['component']} " + ratio_where(r)
                           + (f", {_fmt(r['ratio_at_design_wave'])} at the design wave"
                              if r["ratio_at_design_wave"] is not None else "")
                           for r in block["loads"]))
    return out


def ratio_where(r: dict) -> str:
    """Where one load's strip / 3D ratio of a ``modelling_error`` block was
    taken, as text: "0.912 at the peak", "peak outside the 3D window (strip
    peak at lambda/B 3.1); 1.05 at the nearest 3D frequency, lambda 98.2 m
    (lambda/B 2.73)", or "peak outside the 3D window" alone."""
    if r.get("peak_in_range"):
        return f"{_fmt(r['ratio_at_peak'])} at the peak"
    out = "peak outside the 3D window"
    lam_p = r.get("strip_peak_lambda_over_b")
    if lam_p is not None:
        out += f" (strip peak at lambda/B {lam_p:.3g})"
    if r.get("nearest_3d_wavelength") is not None:
        out += (f"; {_fmt(r['ratio_nearest_3d'])} at the nearest 3D frequency, lambda "
                f"{r['nearest_3d_wavelength']:.1f} m (lambda/B {r['nearest_3d_lambda_over_b']:.3g})")
    return out


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.3f}"


def modelling_error_section(block: dict) -> tuple[str, str]:
    """(title, html) of the report's modelling-error section."""
    import html as _html

    dw = block.get("design_wave")
    head = ""
    if dw is not None:
        head = (f"<p>Design wave: {_html.escape(dw['component'])} at {_html.escape(dw['cut'])}, "
                f"&omega; = {dw['omega']:.4f} rad/s (&lambda;/B<sub>m</sub> = {dw['lambda_over_bm']:.3f}), "
                f"from the <b>{_html.escape(dw['model'])}</b> model.</p>")
    if not block["measured"]:
        return ("Modelling error", head + f"<p>{_html.escape(block['note'])}.</p>")
    rows = "".join(f"<tr><td>{_html.escape(r['location'])}</td><td>{r['component']}</td>"
                   f"<td>{_html.escape(ratio_where(r))}</td><td>{_fmt(r['ratio_at_design_wave'])}</td></tr>"
                   for r in block["loads"])
    lo, hi = block["lambda_over_b_3d"]
    return ("Modelling error: strip theory against 3D",
            head + f"<p>Strip / 3D ({_html.escape(block['backend'])}, {block['n_frequencies_3d']} frequencies over "
            f"&lambda;/B<sub>overall</sub> = {lo:.2f}-{hi:.2f}, {block['seconds_3d']:.0f} s). The discretisation "
            "error estimates of the strip result do not include this; see docs/guide/strip_vs_3d.md.</p>"
            "<table><tr><th>location</th><th>component</th><th>strip / 3D: at the peaks, or where</th>"
            "<th>strip / 3D at the design wave</th></tr>" + rows + "</table>")
