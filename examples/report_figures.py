"""Figures analogous to DTNSRDC 77-0061 (Curphey & Lee 1977), Figs. 2-23, and a summary.

Usage::

    python examples/report_figures.py --out out/figures [--ships swath_cva swath1 swath4]

For each ship the strip-model analysis (:func:`swath_fe.analysis.analyse`) runs
once; a short explicit-frequency run (no adaptation) adds a low-frequency tail
down to ``--omega-min`` so that the Pierson-Moskowitz statistics at large Hs
and the long-period roll resonance are inside the grid.  Then:

* ``<ship>_<M|V2|V3>_midpoint.png``: amplitude (left scale by the ship weight,
  right scale by rho g ...; theory.md section 6) and phase (deg, relative to the
  crest at the centreline) at the cross-deck midpoint, strip-wise 3D and the
  report's 2D model (Figs. 2-7, 10-12, 17-19);
* ``<ship>_motions.png``: heave / A, roll / (K A), sway / A (Figs. 8-9, 14-16);
* ``<ship>_M_three_locations.png``: M at the midpoint, the deck/strut
  junction and the strut at the waterline (Fig. 13 is SWATH 4's);
* ``<ship>_M_along_structure.png``: M along the cross deck and down the
  strut at the diffraction peak and at the roll peak, the latter also
  without the heel of the masses' weight (the report's Tables 1-3 form);
  the summary prints Fig. 13's side-by-side table;
* ``<ship>_M_decomposition.png``: Froude-Krylov, restrained body
  (incident + diffracted) and total (Fig. 23 is SWATH CVA's);
* ``significant_amplitudes_pm.png``: significant amplitudes of M, V2, V3
  against Hs in Pierson-Moskowitz seas for all ships (Figs. 20-22);
* ``summary.txt`` and ``summary.json``: the closing metrics of
  :func:`swath_fe.curphey_lee_scales.closing_metrics`.

Near-trapped gap resonances (2D modes of the representative section, found by
:func:`swath_fe.hydro.resonance.find_resonances`) are drawn as red dotted lines
with their Q on every transfer-function plot.  They are real solutions of the
2D problem but are damped in reality by 3D leakage and viscosity, so the
spectral statistics drop the samples within a few widths of them.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
if str(HERE.parent) not in sys.path:
    sys.path.insert(0, str(HERE.parent))

SHIPS = {
    "swath_cva": "swath_cva.toml",
    "swath1": "swath1.toml",
    "swath4": "swath4.toml",
}
MID = "crossdeck_midpoint"
CUT_LABELS = {
    "crossdeck_midpoint": "cross-deck midpoint",
    "crossdeck_strut_junction": "cross-deck / strut junction",
    "strut_waterline": "strut at the waterline",
}
COMP_NAMES = {"M": "transverse bending moment M", "V2": "transverse force (sideload) V2",
              "V3": "vertical shear V3"}
LEFT_LABEL = {"M": r"$|M| / (\Delta A)$", "V2": r"$|V_2| / (\Delta A / L)$", "V3": r"$|V_3| / (\Delta A / L)$"}
RIGHT_LABEL = {"M": r"$|M| / (\rho g A_p d A)$", "V2": r"$|V_2| / (\rho g A_p A)$",
               "V3": r"$|V_3| / (\rho g A_w A)$"}
X_MAX_LOADS = 12.0  # lambda / B_m (overall beam): the report's load figures end at 5-12
N_WIDTHS = 5.0
RES_LABEL = "2D near-trapped gap mode (Q)"


# ---------------------------------------------------------------------------
# Running the analyses
# ---------------------------------------------------------------------------


class ShipResult:
    """One ship's analysis plus the low-frequency tail, concatenated for plotting."""

    def __init__(self, key, analysis, tail, cfg):
        from swath_fe.curphey_lee_scales import ReportScales, closing_metrics
        from swath_fe.geometry import overall_beam

        self.key = key
        self.a = analysis
        self.tail = tail
        self.cfg = cfg
        self.ref = cfg.get("reference", {})
        self.name = self.ref.get("name", key)
        self.g = analysis.settings.g
        self.scales = ReportScales.from_analysis(analysis, reference=self.ref or None)
        self.b_m = analysis.b_m
        self.b_overall = overall_beam(analysis.stations)
        self.b_demihull = analysis.b_demihull
        self.metrics = closing_metrics(analysis, reference=self.ref or None, scales=self.scales, n_widths=N_WIDTHS)
        parts = [tail, analysis] if tail is not None else [analysis]
        self.omega = np.concatenate([p.omega for p in parts])
        order = np.argsort(self.omega)
        self.omega = self.omega[order]
        self._order = order
        self._parts = parts
        self.lob = 2 * np.pi * self.g / self.omega**2 / self.b_m
        self.separation = float(self.ref.get("hull_separation", float("nan")))

    def _cat(self, fn):
        return np.concatenate([fn(p) for p in self._parts])[self._order]

    def load(self, cut, comp, model="strip"):
        attr = "loads" if model == "strip" else "loads_2d"
        return self._cat(lambda p: getattr(p, attr).total(cut, comp))

    def sources(self, cut, comp, model="strip"):
        attr = "loads" if model == "strip" else "loads_2d"
        keys = getattr(self.a, attr).by_source(cut, comp).keys()
        return {k: self._cat(lambda p, k=k: getattr(p, attr).by_source(cut, comp)[k]) for k in keys}

    def loads_with(self, cuts, *, body_axes_gravity=True):
        """Strip-model CutLoads at extra ``cuts`` over the concatenated grid
        (``body_axes_gravity=False``: the report's Tables 1-3, without the
        heel of the masses' weight; see :func:`swath_fe.cut_loads.cut_loads`)."""
        from swath_fe.cut_loads import cut_loads

        parts = []
        for p in self._parts:
            parts.append(cut_loads(p.strips.solutions, p.mass.sections, p.motions, x=np.asarray(p.strips.x),
                                   dx=np.asarray(p.strips.dx), cuts=cuts, body_axes_gravity=body_axes_gravity))
        return parts

    def total_of(self, parts, cut, comp):
        return np.concatenate([ld.total(cut, comp) for ld in parts])[self._order]

    def motion(self, mode, model="strip"):
        attr = "motions" if model == "strip" else "motions_2d"
        return self._cat(lambda p: getattr(p, attr)[mode])

    def undamped(self, mode):
        """Strip-model RAO of one mode in potential flow only (no viscous roll damping)."""
        from swath_fe.motions import solve_strip

        def one(p):
            base = p.strips_undamped if p.strips_undamped is not None else p.strips
            h = p.hydrostatics
            return solve_strip(base, p.mass, volume_zb=h.volume * h.vcb)[mode]

        if not hasattr(self, "_undamped"):
            self._undamped = {}
        if mode not in self._undamped:
            self._undamped[mode] = self._cat(one)
        return self._undamped[mode]


def run_ship(key, omega_min, tail=True):
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example

    cfg_path = HERE / SHIPS[key]
    hull, settings, mass_cfg, cfg = load_example(cfg_path)
    t0 = time.perf_counter()
    a = analyse(hull, settings, mass_cfg, source=str(cfg_path))
    t1 = time.perf_counter()
    tail_a = None
    w_lo = float(a.omega.min())
    if tail and omega_min < 0.98 * w_lo:
        n = max(4, int(math.ceil(math.log(w_lo / omega_min) / 0.05)))
        w = list(np.geomspace(omega_min, w_lo, n + 1)[:-1])
        # Resolve a natural frequency that falls below the main grid.
        for model in (a.motions, a.motions_2d):
            for mode in ("heave", "roll"):
                t = model.natural_periods.get(mode, float("nan"))
                if math.isfinite(t) and omega_min < 2 * np.pi / t < w_lo:
                    wn = 2 * np.pi / t
                    w += list(wn * (1 + np.array([-0.04, -0.02, -0.01, -0.005, 0.0, 0.005, 0.01, 0.02, 0.04])))
        w = np.unique(np.array([v for v in w if omega_min <= v < w_lo * 0.999]))
        _, s2, _, _ = load_example(cfg_path, omega=w, adapt=False)
        tail_a = analyse(hull, s2, mass_cfg, source=str(cfg_path))
    t2 = time.perf_counter()
    print(f"{key}: analysis {t1 - t0:.1f} s ({a.omega.size} frequencies), tail {t2 - t1:.1f} s "
          f"({0 if tail_a is None else tail_a.omega.size} frequencies)", flush=True)
    return ShipResult(key, a, tail_a, cfg)


# ---------------------------------------------------------------------------
# Plot helpers
# ---------------------------------------------------------------------------


def phase_deg(h, x):
    """Phase in degrees, wrapped to +-180 deg about the long-wave value (rounded to 90 deg)."""
    ph = np.degrees(np.angle(h))
    c = 90.0 * round(float(ph[np.argmax(x)]) / 90.0)
    return (ph - c + 180.0) % 360.0 - 180.0 + c, c


def _with_breaks(x, y):
    """Insert NaN where a wrapped phase jumps by more than 180 deg."""
    y = np.asarray(y, dtype=float)
    idx = np.flatnonzero(np.abs(np.diff(y)) > 180.0) + 1
    return np.insert(np.asarray(x, dtype=float), idx, np.nan), np.insert(y, idx, np.nan)


def mark_resonances(ax, ship, *, annotate=True, x_max=None):
    """Red dotted lines at the 2D near-trapped gap resonances, annotated with Q."""
    first = True
    for k, r in enumerate(sorted(ship.a.resonances, key=lambda r: r.omega)):
        x = 2 * np.pi * ship.g / r.omega**2 / ship.b_m
        if x_max is not None and x > x_max:
            continue
        ax.axvline(x, color="tab:red", ls=":", lw=1.0, label=RES_LABEL if first else None)
        first = False
        if annotate:
            ax.annotate(f"Q={r.q_factor:.1e}\n({r.symmetry})", xy=(x, 1.0), xycoords=("data", "axes fraction"),
                        xytext=(2, -2 - 22 * k), textcoords="offset points", fontsize=7, color="tab:red",
                        ha="left", va="top")


def mark_natural(ax, ship, modes=("heave", "roll"), x_max=None):
    """Lines at the natural periods (heave dash-dot, roll dashed): grey strip 3D, tan 2D."""
    styles = {"heave": "-.", "roll": "--"}
    for mot, tag, color in ((ship.a.motions, "strip 3D", "0.45"), (ship.a.motions_2d, "2D", "burlywood")):
        for mode in modes:
            t = mot.natural_periods.get(mode, float("nan"))
            if not math.isfinite(t):
                continue
            x = ship.g * t**2 / (2 * np.pi) / ship.b_m
            if x_max is not None and x > x_max:
                continue
            ax.axvline(x, color=color, ls=styles[mode], lw=0.9,
                       label=f"{mode} natural, {tag} (T = {t:.1f} s)")


def robust_top(ship, x, curves, x_max):
    """Upper y-limit ignoring the samples next to the 2D near-trapped gap modes."""
    from swath_fe.curphey_lee_scales import resonance_mask

    keep = ~resonance_mask(_omega_of(ship, x), ship.a.resonances, N_WIDTHS)
    keep &= ~ship.a.gap_spike_mask(_omega_of(ship, x))  # every station's gap bands
    keep &= x <= x_max
    top = max(float(np.nanmax(np.abs(c)[keep])) for c in curves)
    return 1.12 * top


def _omega_of(ship, lob):
    return np.sqrt(2 * np.pi * ship.g / (np.asarray(lob) * ship.b_m))


def overall_axis(ax, ship):
    """Top axis in units of one demihull's maximum beam (the scale the project used before)."""
    f = ship.b_m / ship.b_demihull
    sec = ax.secondary_xaxis("top", functions=(lambda x: x * f, lambda x: x / f))
    sec.set_xlabel(r"$\lambda / b_{demihull}$  (demihull max. beam %.2f m)" % ship.b_demihull, fontsize=8)
    sec.tick_params(labelsize=8)
    return sec


def right_axis(ax, factor, label):
    sec = ax.secondary_yaxis("right", functions=(lambda y: y * factor, lambda y: y / factor))
    sec.set_ylabel(label)
    return sec


def save(fig, path):
    from swath_fe.files import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png")
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path


def _xlab(ship):
    return (r"wavelength / max. overall beam  $\lambda/B_m$  ($B_m$ = separation + demihull beam = %.2f m)"
            % ship.b_m)


# ---------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------


def fig_midpoint_component(ship, comp, out):
    import matplotlib.pyplot as plt

    s = ship.scales
    lsc = s.left(comp)
    keep = ship.lob <= X_MAX_LOADS * 1.02
    x = ship.lob[keep]
    h3 = ship.load(MID, comp)[keep]
    h2 = ship.load(MID, comp, "2d")[keep]
    fig, (ax, axp) = plt.subplots(2, 1, figsize=(9, 8.2), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    ax.plot(x, np.abs(h3) / lsc, "-", color="tab:blue", lw=1.6, label="strip-wise 3D")
    ax.plot(x, np.abs(h2) / lsc, "--", color="tab:orange", lw=1.3, label="2D model (largest section x equiv. length)")
    mark_resonances(ax, ship, x_max=X_MAX_LOADS)
    mark_natural(ax, ship, x_max=X_MAX_LOADS)
    ax.set_ylabel(LEFT_LABEL[comp] + "   (left scale)")
    right_axis(ax, s.right_over_left(comp), RIGHT_LABEL[comp] + "   (right scale)")
    ax.set_ylim(0, robust_top(ship, x, [h3 / lsc, h2 / lsc], X_MAX_LOADS))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    overall_axis(ax, ship)
    d = s.d
    ax.set_title(f"{ship.name}: amplitude and phase of the {COMP_NAMES[comp]}\n"
                 f"at the cross-deck midpoint, regular beam waves (L = {s.length:.1f} m LOA, "
                 f"d = H/2 + h = {d:.2f} m)", fontsize=10)
    p3, c = phase_deg(h3, x)
    xs, ps = _with_breaks(x, p3)
    axp.plot(xs, ps, "-", color="tab:blue", lw=1.3, label="strip-wise 3D")
    p2 = (np.degrees(np.angle(h2)) - c + 180.0) % 360.0 - 180.0 + c
    xs, ps = _with_breaks(x, p2)
    axp.plot(xs, ps, "--", color="tab:orange", lw=1.1, label="2D model")
    mark_resonances(axp, ship, annotate=False, x_max=X_MAX_LOADS)
    axp.set_ylabel("phase (deg)\nre. wave crest at centreline")
    axp.set_ylim(c - 185, c + 185)
    axp.set_yticks(np.arange(c - 180, c + 181, 90))
    axp.grid(alpha=0.3)
    axp.set_xlabel(_xlab(ship))
    axp.set_xlim(0, X_MAX_LOADS)
    fig.tight_layout()
    return save(fig, out / f"{ship.key}_{comp}_midpoint.png")


def fig_motions(ship, out):
    import matplotlib.pyplot as plt
    from swath_fe.curphey_lee_scales import heave_nondim, roll_nondim

    x = ship.lob
    x_max = max(X_MAX_LOADS, min(1.25 * ship.metrics.get("roll_lambda_over_bm", 0.0) if
                                 math.isfinite(ship.metrics.get("roll_lambda_over_bm", float("nan"))) else 0.0, 40.0))
    keep = x <= x_max * 1.02
    fig, axs = plt.subplots(3, 1, figsize=(9, 10), sharex=True)
    if roll_scale(ship) == "A/b":
        # the report's Fig. 14 (SWATH 4): roll angle over wave amplitude / hull separation b
        roll_row = ("roll", r"roll / (A / b)   (b = hull separation %.2f m; report Fig. 14)" % ship.separation,
                    lambda h, w: np.asarray(h) * ship.separation)
    else:
        roll_row = ("roll", r"roll / (K A)   (K A = wave slope)", lambda h, w: roll_nondim(h, w, ship.g))
    rows = [
        ("heave", r"heave / A", lambda h, w: heave_nondim(h)),
        roll_row,
        ("sway", r"sway / A", lambda h, w: heave_nondim(h)),
    ]
    for ax, (mode, lab, f) in zip(axs, rows):
        c3 = np.abs(f(ship.motion(mode), ship.omega))[keep]
        c2 = np.abs(f(ship.motion(mode, "2d"), ship.omega))[keep]
        ax.plot(x[keep], c3, "-", color="tab:blue", lw=1.5, label="strip-wise 3D (viscous roll damping)")
        ax.plot(x[keep], c2, "--", color="tab:orange", lw=1.2, label="2D model")
        curves = [c3, c2]
        if mode == "roll":
            cu = np.abs(f(ship.undamped("roll"), ship.omega))[keep]
            ax.plot(x[keep], cu, ":", color="0.4", lw=1.0, label="strip-wise 3D, potential flow only")
        ax.set_ylim(0, robust_top(ship, x[keep], curves, x_max))
        mark_resonances(ax, ship, annotate=(mode == "heave"), x_max=x_max)
        mark_natural(ax, ship, x_max=x_max)
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    top = overall_axis(axs[0], ship)
    np2 = ship.a.motions_2d.natural_periods
    np3 = ship.a.motions.natural_periods
    axs[0].set_title(f"{ship.name}: motions in regular beam waves (zero speed)\n"
                     f"natural periods: heave {np3['heave']:.2f} s strip / {np2['heave']:.2f} s 2D "
                     f"(Table 4: {ship.ref.get('heave_period', float('nan')):.2f} s); "
                     f"roll {np3['roll']:.1f} s strip / {np2['roll']:.1f} s 2D", fontsize=10)
    top.set_xlabel(top.get_xlabel())
    axs[-1].set_xlabel(_xlab(ship))
    axs[-1].set_xlim(0, x_max)
    fig.tight_layout()
    return save(fig, out / f"{ship.key}_motions.png")


def roll_scale(ship) -> str:
    """The report's roll scale: A/b for SWATH 4 (Fig. 14), the wave slope K A otherwise (Fig. 9)."""
    return "A/b" if ship.key == "swath4" else "KA"


def fig_three_locations(ship, out):
    import matplotlib.pyplot as plt

    s = ship.scales
    rl = ship.metrics.get("roll_lambda_over_bm", float("nan"))
    x_max = max(X_MAX_LOADS, min(1.25 * rl, 40.0)) if math.isfinite(rl) else X_MAX_LOADS
    keep = ship.lob <= x_max * 1.02
    x = ship.lob[keep]
    fig, ax = plt.subplots(figsize=(9, 6))
    colors = {"crossdeck_midpoint": "tab:blue", "crossdeck_strut_junction": "tab:green", "strut_waterline": "tab:purple"}
    styles = {"crossdeck_midpoint": "-", "crossdeck_strut_junction": ":", "strut_waterline": "--"}
    curves = []
    for cut in CUT_LABELS:
        c3 = np.abs(ship.load(cut, "M"))[keep] / s.left("M")
        c2 = np.abs(ship.load(cut, "M", "2d"))[keep] / s.left("M")
        curves += [c3, c2]
        ax.plot(x, c3, styles[cut], color=colors[cut], lw=1.7, label=f"{CUT_LABELS[cut]} (strip 3D)")
        ax.plot(x, c2, styles[cut], color=colors[cut], lw=0.8, alpha=0.6, label=f"{CUT_LABELS[cut]} (2D model)")
    mark_resonances(ax, ship, x_max=x_max)
    mark_natural(ax, ship, x_max=x_max)
    ax.set_ylabel(LEFT_LABEL["M"] + "   (left scale)")
    right_axis(ax, s.right_over_left("M"), RIGHT_LABEL["M"] + "   (right scale)")
    ax.set_ylim(0, robust_top(ship, x, curves, x_max))
    ax.set_xlim(0, x_max)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper right", ncol=1)
    overall_axis(ax, ship)
    ax.set_xlabel(_xlab(ship))
    ax.set_title(f"{ship.name}: transverse bending moment at three locations, regular beam waves\n"
                 "(cf. report Fig. 13; roll resonance shows off the midpoint only)", fontsize=10)
    fig.tight_layout()
    return save(fig, out / f"{ship.key}_M_three_locations.png")


def decomposition_at_peak(ship, model):
    """Shares of |M| at the midpoint M diffraction peak: incident, diffracted,
    restrained body, heave (the report's Fig. 23 components)."""
    from swath_fe.curphey_lee_scales import diffraction_peak

    src = ship.sources(MID, "M", model)
    total = sum(src.values())
    w = ship.omega
    keep = ship.lob <= X_MAX_LOADS
    idx = np.flatnonzero(keep)
    # every station's gap bands for the strip model, the midship's own resonances for the 2D one
    spikes = ship.a.gap_spike_mask(w[keep], "strip" if model == "strip" else "2d")
    i = idx[diffraction_peak(w[keep], total[keep], ship.a.resonances, N_WIDTHS, rel_band=0.03, exclude=spikes)]
    m = abs(total[i])
    return {"lambda_over_bm": float(ship.lob[i]), "M_over_Delta_A": float(m / ship.scales.left("M")),
            "incident": float(abs(src["incident"][i]) / m), "diffracted": float(abs(src["diffracted"][i]) / m),
            "restrained": float(abs(src["incident"][i] + src["diffracted"][i]) / m),
            "heave": float(abs(src["heave"][i]) / m)}


def fig_decomposition(ship, out):
    import matplotlib.pyplot as plt

    s = ship.scales
    keep = ship.lob <= X_MAX_LOADS * 1.02
    x = ship.lob[keep]
    fig, axs = plt.subplots(1, 2, figsize=(14, 6), sharey=True)
    for ax, model, tag in ((axs[0], "strip", "strip-wise 3D"), (axs[1], "2d", "2D model (midship section)")):
        src = ship.sources(MID, "M", model)
        fk = src["incident"]
        restrained = src["incident"] + src["diffracted"]
        total = sum(src.values())
        ax.plot(x, np.abs(fk)[keep] / s.left("M"), "--", color="tab:gray", lw=1.5,
                label="undisturbed incident wave (Froude-Krylov)")
        ax.plot(x, np.abs(restrained)[keep] / s.left("M"), "-", color="tab:green", lw=1.5,
                label="incident + diffracted wave (restrained body)")
        ax.plot(x, np.abs(total)[keep] / s.left("M"), "-", color="tab:blue", lw=2.0,
                label="total (restrained body + motion)")
        ax.plot(x, np.abs(src["heave"])[keep] / s.left("M"), ":", color="tab:orange", lw=1.3,
                label="heave contribution alone")
        mark_resonances(ax, ship, x_max=X_MAX_LOADS, annotate=(model == "strip"))
        mark_natural(ax, ship, modes=("heave",), x_max=X_MAX_LOADS)
        d = decomposition_at_peak(ship, model)
        ax.set_title(f"{tag}: at the M peak (lambda/B_m = {d['lambda_over_bm']:.2f}) heave is "
                     f"{100 * d['heave']:.0f} % of |M|, restrained body {100 * d['restrained']:.0f} %", fontsize=9)
        ax.set_xlim(0, X_MAX_LOADS)
        ax.grid(alpha=0.3)
        ax.set_xlabel(_xlab(ship))
        overall_axis(ax, ship)
    axs[0].set_ylabel(LEFT_LABEL["M"] + "   (left scale)")
    right_axis(axs[1], s.right_over_left("M"), RIGHT_LABEL["M"] + "   (right scale)")
    src = ship.sources(MID, "M")
    axs[0].set_ylim(0, robust_top(ship, x, [np.abs(c)[keep] / s.left("M") for c in
                                            (src["incident"], src["incident"] + src["diffracted"], sum(src.values()))],
                                  X_MAX_LOADS))
    axs[0].legend(fontsize=8, loc="upper right")
    fig.suptitle(f"{ship.name}: decomposition of the midpoint bending moment (cf. report Fig. 23, SWATH CVA: "
                 "heave small at the peak)", fontsize=10)
    fig.tight_layout()
    return save(fig, out / f"{ship.key}_M_decomposition.png")


def significant_amplitudes(ship, hs):
    """{comp: (significant amplitudes (k,), max energy fraction outside the grid)}."""
    from swath_fe.curphey_lee_scales import resonance_mask
    from swath_fe.statistics import PiersonMoskowitz, SpectralGridWarning, significant_amplitude_vs_hs

    keep = ~resonance_mask(ship.omega, ship.a.resonances, N_WIDTHS)
    w = ship.omega[keep]
    res = {}
    outside = np.array([PiersonMoskowitz(float(h)).energy_fraction_outside(float(w[0]), float(w[-1])) for h in hs])
    for comp in ("M", "V2", "V3"):
        H = ship.load(MID, comp)[keep]
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", SpectralGridWarning)
            sweep = significant_amplitude_vs_hs(w, H, PiersonMoskowitz, hs, interpolation="pchip")
        res[comp] = sweep.significant_amplitude
    return res, outside


def fig_significant(ships, out, hs):
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(2, 3, figsize=(14, 8.5))
    units = {"M": ("MN m", 1e6), "V2": ("MN", 1e6), "V3": ("MN", 1e6)}
    markers = {"swath_cva": "o", "swath1": "s", "swath4": "^"}
    table = {}
    for ship in ships:
        sig, outside = significant_amplitudes(ship, hs)
        table[ship.key] = {"hs": list(map(float, hs)), **{k: list(map(float, v)) for k, v in sig.items()},
                           "wave_energy_outside_grid": list(map(float, outside)),
                           "max_wave_energy_outside_grid": float(outside.max())}
        bad = outside > 0.05
        delta1 = 0.5 * ship.scales.weight  # demihull weight
        for j, comp in enumerate(("M", "V2", "V3")):
            u, f = units[comp]
            mk = markers.get(ship.key, "o")
            nd = delta1 * ship.scales.d if comp == "M" else delta1
            for i, sc in ((0, f), (1, nd)):
                ln, = axs[i, j].plot(hs, sig[comp] / sc, "-" + mk, ms=4, label=ship.name)
                if bad.any():
                    axs[i, j].plot(hs[bad], sig[comp][bad] / sc, mk, ms=7, mfc="white", mec=ln.get_color())
    for j, comp in enumerate(("M", "V2", "V3")):
        u, _ = units[comp]
        axs[0, j].set_title(f"significant amplitude of {comp} at the cross-deck midpoint", fontsize=10)
        axs[0, j].set_ylabel(f"significant amplitude of {comp} ({u})")
        nd = r"$\Delta_1 d$" if comp == "M" else r"$\Delta_1$"
        axs[1, j].set_ylabel(f"significant {comp} / {nd}")
        for i in range(2):
            axs[i, j].set_xlabel("significant wave height Hs (m)")
            axs[i, j].grid(alpha=0.3)
            axs[i, j].plot([], [], "o", ms=7, mfc="white", mec="k", label="> 5 % of wave energy outside grid")
            axs[i, j].legend(fontsize=7)
            axs[i, j].set_ylim(bottom=0)
            axs[i, j].set_xlim(0, hs[-1])
            sec = axs[i, j].secondary_xaxis("top", functions=(lambda x: x / 0.3048, lambda x: x * 0.3048))
            sec.set_xlabel("Hs (ft)", fontsize=8)
    fig.suptitle("Significant amplitudes (2 sqrt(m0)) in Pierson-Moskowitz beam seas, strip-wise 3D "
                 "(cf. report Figs. 20-22)\n"
                 r"lower row: $\Delta_1$ = demihull weight, d = H/2 + h; samples within "
                 f"{N_WIDTHS:g} widths of 2D near-trapped gap modes dropped; open markers: grid truncates "
                 "> 5 % of the wave energy (short waves); roll damping linearised at the reference wave amplitude "
                 "(the CLI statistics re-linearise it per sea state)", fontsize=10)
    fig.tight_layout()
    save(fig, out / "significant_amplitudes_pm.png")
    return table


# ---------------------------------------------------------------------------
# Summary
# ---------------------------------------------------------------------------

SUMMARY_ROWS = [
    ("B_m (max. overall beam), m", "b_m", "{:.2f}"),
    ("demihull max. beam, m", "b_demihull", "{:.2f}"),
    ("d = H/2 + h, m", "d_half_draft_plus_h", "{:.2f}"),
    ("V2 diffraction peak, lambda/B_m (strip)", "peak_V2_lambda_over_bm", "{:.2f}"),
    ("V2 diffraction peak, lambda/B_m (2D)", "peak_V2_lambda_over_bm_2d", "{:.2f}"),
    ("M diffraction peak, lambda/B_m (strip)", "peak_M_lambda_over_bm", "{:.2f}"),
    ("M diffraction peak, lambda/B_m (2D)", "peak_M_lambda_over_bm_2d", "{:.2f}"),
    ("M peak, lambda/b_demihull (strip)", "peak_M_lambda_over_bdemihull", "{:.2f}"),
    ("V2 peak, lambda/b_demihull (strip)", "peak_V2_lambda_over_bdemihull", "{:.2f}"),
    ("restrained-body M peak, lambda/B_m (strip)", "peak_M_restrained_lambda_over_bm", "{:.2f}"),
    ("restrained-body M peak, lambda/b_demihull", "peak_M_restrained_lambda_over_bdemihull", "{:.2f}"),
    ("restrained-body M peak, lambda/B_m (2D)", "peak_M_restrained_lambda_over_bm_2d", "{:.2f}"),
    ("|M|/|V2| at M peak, m (strip)", "M_over_V2_at_M_peak", "{:.2f}"),
    ("  ... / (H/2 + h) (strip)", "M_over_V2_over_d", "{:.3f}"),
    ("  ... / (H/2 + h) (2D)", "M_over_V2_over_d_2d", "{:.3f}"),
    ("  restrained body: M/V2/(H/2+h) (strip)", "M_over_V2_over_d_restrained", "{:.3f}"),
    ("  restrained body: M/V2/(H/2+h) (2D)", "M_over_V2_over_d_restrained_2d", "{:.3f}"),
    ("|V2|/|V3| at M peak (strip)", "V2_over_V3_at_M_peak", "{:.1f}"),
    ("|V2|/|V3| at M peak (2D)", "V2_over_V3_at_M_peak_2d", "{:.1f}"),
    ("heave share |M_heave|/|M| at M peak", "heave_share_of_M_at_peak", "{:.2f}"),
    ("peak M, right scale M/(rho g A_p d A)", "peak_M_right", "{:.3f}"),
    ("peak V2, right scale V2/(rho g A_p A)", "peak_V2_right", "{:.3f}"),
    ("peak M, left scale M/(Delta A)", "peak_M_left", "{:.4f}"),
    ("heave period strip 3D, s", "heave_period", "{:.2f}"),
    ("heave period 2D, s", "heave_period_2d", "{:.2f}"),
    ("heave period Table 4, s", "heave_period_table4", "{:.2f}"),
    ("heave natural lambda/B_m (strip)", "heave_lambda_over_bm", "{:.1f}"),
    ("heave natural lambda/B_m (2D)", "heave_lambda_over_bm_2d", "{:.1f}"),
    ("roll period strip 3D, s", "roll_period", "{:.2f}"),
    ("roll period 2D, s", "roll_period_2d", "{:.2f}"),
    ("roll natural lambda/B_m (strip)", "roll_lambda_over_bm", "{:.1f}"),
]


def summary_text(ships, sig_table):
    names = [s.name for s in ships]
    w0 = max(len(r[0]) for r in SUMMARY_ROWS) + 2
    lines = ["Closing metrics (DTNSRDC 77-0061 section 7 checks), cross-deck midpoint, regular beam waves",
             f"diffraction peaks located ignoring points within {N_WIDTHS:g} half-widths of the 2D near-trapped "
             "gap resonances", "",
             "".ljust(w0) + "".join(n.rjust(12) for n in names)]
    for label, key, fmt in SUMMARY_ROWS:
        vals = []
        for s in ships:
            v = s.metrics.get(key, float("nan"))
            vals.append(fmt.format(v).rjust(12))
        lines.append(label.ljust(w0) + "".join(vals))
    lines.append("")
    lines.append("2D near-trapped gap resonances of the representative section (lambda/B_m, Q, symmetry):")
    for s in ships:
        rs = ", ".join(f"{r['lambda_over_bm']:.2f} (Q={r['q_factor']:.2g}, {r['symmetry']})"
                       for r in s.metrics["gap_resonances"]) or "none"
        lines.append(f"  {s.name}: {rs}")
    lines.append("")
    lines.append("Significant amplitudes in Pierson-Moskowitz seas (strip 3D), MN m / MN:")
    for s in ships:
        t = sig_table[s.key]
        for hs_pick in (3.0, 6.0, 9.0, 12.0):
            if hs_pick in t["hs"]:
                i = t["hs"].index(hs_pick)
                lines.append(f"  {s.name:10s} Hs = {hs_pick:4.1f} m: M {t['M'][i] / 1e6:9.1f}   "
                             f"V2 {t['V2'][i] / 1e6:7.2f}   V3 {t['V3'][i] / 1e6:7.2f}")
        lines.append(f"  {s.name:10s} (largest PM energy fraction outside the grid: "
                     f"{t['max_wave_energy_outside_grid']:.2%}, at Hs = {t['hs'][int(np.argmax(t['wave_energy_outside_grid']))]:g} m)")
    lines.append("")
    lines.append("Scales: L = length overall (the report's figures' convention; see swath_fe.curphey_lee_scales), "
                 "A_p = one demihull's side area, A_w = both struts' waterplane.")
    for s in ships:
        sc = s.scales
        lines.append(f"  {s.name}: Delta = {sc.weight / 1e6:.2f} MN, L = {sc.length:.2f} m, "
                     f"A_p = {sc.side_area:.1f} m^2, A_w = {sc.waterplane_area:.1f} m^2, d = {sc.d:.2f} m")
    return "\n".join(lines) + "\n"


#: Values the report prints (DTNSRDC 77-0061): Table 4's heave periods, the
#: twin-axis tick pairs of the SWATH CVA figures (left -> right scale, read
#: from the OCR in shared/seed: Fig. 2 M 2.0 -> 1.296; Fig. 4 V2 10 -> 0.785,
#: 20 -> 1.570; Fig. 6 V3 5 -> 0.883, 10 -> 1.767), the text's peak position
#: (3-4 overall beams; SWATH 4 "about 4", Fig. 13 text) and SWATH 4's roll
#: resonance (lambda/B_m about 17).
REPORT_TICKS = {"swath_cva": [("Fig. 2", "M", 2.0, 1.296), ("Fig. 4", "V2", 10.0, 0.785), ("Fig. 4", "V2", 20.0, 1.570),
                              ("Fig. 6", "V3", 5.0, 0.883), ("Fig. 6", "V3", 10.0, 1.767)]}
REPORT_PEAK = {"swath_cva": (3.0, 4.0), "swath1": (3.0, 4.0), "swath4": (3.0, 4.0)}
REPORT_ROLL_LAMBDA = {"swath4": 17.0}
#: SWATH 1's Fig. 17 (M): the OCR keeps the right-scale ticks 0.819 and 1.638
#: (a factor 2) but no left tick; they are compared as left 1.0 and 2.0, an
#: assumption the printout states.
REPORT_TICKS_ASSUMED = {"swath1": [("Fig. 17", "M", 1.0, 0.819), ("Fig. 17", "M", 2.0, 1.638)]}
#: The report's conclusions (p. 52 of the seed OCR): "2 < Amplitude of peak
#: bending moment [/ (Delta A)] < ..." (the upper bound is not legible), and
#: "Significant amplitude of bending moment [/ (Delta_1 d)] < 0.5", Delta_1 one
#: hull's displacement, d from middraft to the neutral axis; Figs. 20-22 run
#: to Hs = 30 ft.
REPORT_PEAK_M_MIN = 2.0
REPORT_SIG_M_MAX = 0.5
REPORT_HS_MAX = 30 * 0.3048


def roll_peaks(ship):
    """Peak of the strip model's roll RAO, damped and potential-flow only, in
    the report's roll scale, with its lambda/B_m."""
    fac = (lambda h: np.abs(h) * ship.separation) if roll_scale(ship) == "A/b" else \
        (lambda h: np.abs(h) / (ship.omega**2 / ship.g))
    out = {}
    for tag, h in (("damped", ship.motion("roll")), ("undamped", ship.undamped("roll"))):
        v = fac(h)
        k = int(np.argmax(v))
        out[tag] = {"peak": float(v[k]), "lambda_over_bm": float(ship.lob[k])}
    out["scale"] = "roll / (A/b)" if roll_scale(ship) == "A/b" else "roll / (K A)"
    return out


def comparison(ships, sig_table=None):
    """Side-by-side: the report's printed values against the computed ones (text and dict).

    ``sig_table``: :func:`fig_significant`'s table (Figs. 20-22), for the
    conclusions' bound on the significant bending moment."""
    lines = ["Report (DTNSRDC 77-0061) against computed, B_m = maximum overall beam", ""]
    data = {}
    for sh in ships:
        m, d = sh.metrics, {}
        t4 = sh.ref.get("heave_period", float("nan"))
        np3, np2 = sh.a.motions.natural_periods, sh.a.motions_2d.natural_periods
        c3 = sh.a.motions.coupled_natural_periods
        lo, hi = REPORT_PEAK.get(sh.key, (float("nan"),) * 2)
        lines.append(f"{sh.name}")
        lines.append(f"  M diffraction peak, lambda/B_m     report {lo:g}-{hi:g}   strip {m['peak_M_lambda_over_bm']:.2f}"
                     f"   2D {m['peak_M_lambda_over_bm_2d']:.2f}")
        lines.append(f"  V2 diffraction peak, lambda/B_m    report {lo:g}-{hi:g}   strip {m['peak_V2_lambda_over_bm']:.2f}"
                     f"   2D {m['peak_V2_lambda_over_bm_2d']:.2f}")
        lines.append(f"  |M|/|V2| / (H/2 + h) at the peak   report ~1      strip {m['M_over_V2_over_d']:.3f}"
                     f"   2D {m['M_over_V2_over_d_2d']:.3f}")
        lines.append(f"  heave period, s (Table 4 {t4:g})   strip uncoupled {np3['heave']:.2f} ({100 * (np3['heave'] / t4 - 1):+.1f} %)"
                     f", coupled {c3.get('heave', float('nan')):.2f}; 2D {np2['heave']:.2f} ({100 * (np2['heave'] / t4 - 1):+.1f} %)")
        rp = roll_peaks(sh)
        rl = m.get("roll_lambda_over_bm", float("nan"))
        ref_rl = REPORT_ROLL_LAMBDA.get(sh.key)
        lines.append(f"  roll natural lambda/B_m (uncoupled, strip) {rl:.1f}" + (f"   report ~{ref_rl:g}" if ref_rl else "")
                     + f";  coupled roll period {c3.get('roll', float('nan')):.2f} s")
        lines.append(f"  roll peak, {rp['scale']}: damped {rp['damped']['peak']:.3g} at lambda/B_m {rp['damped']['lambda_over_bm']:.1f};"
                     f" potential flow only {rp['undamped']['peak']:.3g} (grid-limited)")
        for model in ("strip", "2d"):
            dd = decomposition_at_peak(sh, model)
            d[f"fig23_{model}"] = dd
            lines.append(f"  Fig. 23 decomposition at the M peak ({model:5s}): incident {dd['incident']:.2f}, diffracted "
                         f"{dd['diffracted']:.2f}, restrained {dd['restrained']:.2f}, heave {dd['heave']:.2f} of |M|"
                         + ("   (report, SWATH CVA: heave small)" if model == "2d" else ""))
        if sh.key in REPORT_TICKS:
            for fig, comp, left, right in REPORT_TICKS[sh.key]:
                got = left * sh.scales.right_over_left(comp)
                lines.append(f"  {fig} tick pair, {comp}: left {left:g} -> right report {right:.3f}, computed {got:.3f}"
                             f" ({100 * (got / right - 1):+.1f} %)")
        for fig, comp, left, right in REPORT_TICKS_ASSUMED.get(sh.key, []):
            got = left * sh.scales.right_over_left(comp)
            lines.append(f"  {fig} right tick {right:.3f} (left tick not legible, taken as {left:g}): computed "
                         f"{got:.3f} ({100 * (got / right - 1):+.1f} %)")
        pk = m.get("peak_M_left", float("nan"))
        lines.append(f"  peak M / (Delta A) (Figs. 2, 10, 17)  report conclusions > {REPORT_PEAK_M_MIN:g}   strip {pk:.2f}")
        d["peak_M_over_delta_a"] = pk
        if sig_table is not None and sh.key in sig_table:
            t = sig_table[sh.key]
            hs = np.asarray(t["hs"])
            sel = hs <= REPORT_HS_MAX + 1e-9
            nd = np.asarray(t["M"])[sel] / (0.5 * sh.scales.weight * sh.scales.d)
            k = int(np.argmax(nd))
            lines.append(f"  significant M / (Delta_1 d), Hs <= 30 ft (Fig. 20)  report conclusions < {REPORT_SIG_M_MAX:g}"
                         f"   strip max {nd[k]:.3f} at Hs = {hs[sel][k]:g} m")
            d["significant_M_over_delta1_d_max"] = float(nd[k])
        j = fig13_ratio(sh)
        f13_lines, f13 = fig13_text(sh)
        lines.extend(f13_lines)
        d.update(roll_peaks=rp, fig13=j, fig13_locations=f13)
        data[sh.key] = d
        lines.append("")
    return "\n".join(lines) + "\n", data


#: What the report says about its Fig. 13 (SWATH 4, M at three locations),
#: from the text on pp. 49-50 of the seed OCR (shared/seed): the diffraction
#: peak "is evident at lambda/B = 4"; "the roll resonance occurring at
#: lambda/B = 17 has no effect on the moment at midpoint"; at the junction "a
#: secondary peak due to roll motion occurs ... with the primary peak almost
#: unaffected"; "On the strut, the moment is reduced; however, the secondary
#: peak remains unchanged".  The figure's OCR keeps only its abscissa ticks
#: (4, 8, ..., 24 overall beams), no ordinate values.
REPORT_FIG13 = {
    "crossdeck_midpoint": (4.0, 17.0, "primary peak at ~4; no roll peak"),
    "crossdeck_strut_junction": (4.0, 17.0, "roll peak appears; primary ~unaffected"),
    "strut_waterline": (4.0, 17.0, "moment reduced; roll peak 'unchanged'"),
}


def _roll_window(ship, half_width=0.10):
    """Frequencies within +-10 % of the roll resonance: the coupled sway-roll
    root (where the damped roll RAO peaks; the uncoupled roll period lies
    10-20 % off it), else the uncoupled one."""
    tn = ship.a.motions.coupled_natural_periods.get("roll", float("nan"))
    if not math.isfinite(tn):
        tn = ship.a.motions.natural_periods.get("roll", float("nan"))
    w = ship.omega
    if not math.isfinite(tn):
        return np.ones(w.size, bool)
    return np.abs(w - 2 * np.pi / tn) < half_width * 2 * np.pi / tn


def report_form_loads(ship):
    """The standard cuts' loads without the heel of the masses' weight (the
    report's Tables 1-3 form), cached on the ship."""
    if not hasattr(ship, "_report_form"):
        ship._report_form = ship.loads_with(ship.a.settings.cuts, body_axes_gravity=False)
    return ship._report_form


def fig13_table(ship):
    """Per standard cut: the diffraction (primary) peak of M and the roll
    (secondary) peak, the largest |M| within +-10 % of the coupled roll
    frequency, in Delta A, strip model; the roll peak also in the report's
    inertia-only form."""
    from swath_fe.curphey_lee_scales import diffraction_peak

    s = ship.scales.left("M")
    near = _roll_window(ship)
    keep = ship.lob <= X_MAX_LOADS
    idx = np.flatnonzero(keep)
    rep = report_form_loads(ship)
    out = {}
    for cut in CUT_LABELS:
        m = ship.load(cut, "M")
        i = idx[diffraction_peak(ship.omega[keep], m[keep], ship.a.resonances, N_WIDTHS, rel_band=0.03,
                                 exclude=ship.a.gap_spike_mask(ship.omega[keep]))]
        a = np.abs(m)
        r = np.flatnonzero(near)[int(np.argmax(a[near]))]
        mr = np.abs(ship.total_of(rep, cut, "M"))
        rr = np.flatnonzero(near)[int(np.argmax(mr[near]))]
        out[cut] = {"primary_lambda_over_bm": float(ship.lob[i]), "primary": float(a[i] / s),
                    "roll_lambda_over_bm": float(ship.lob[r]), "roll": float(a[r] / s),
                    "roll_report_form": float(mr[rr] / s)}
    j = out["crossdeck_strut_junction"]
    for cut in CUT_LABELS:
        out[cut]["roll_over_junction"] = out[cut]["roll"] / j["roll"]
        out[cut]["roll_over_junction_report_form"] = out[cut]["roll_report_form"] / j["roll_report_form"]
    return out


def fig13_text(ship):
    t = fig13_table(ship)
    lines = [f"  Fig. 13 (the report's is SWATH 4's): M / (Delta A) at three locations, strip 3D; 'report form' = "
             "without the heel of the weight (m g xi4) of the deck and strut between the midpoint and the cut, "
             "which the report's Tables 1-3 leave out",
             "    location                     primary peak        roll resonance +-10 % (max) "
             "report form: near roll, /junction   report (text; lambda/B_m)",
             "                                 lambda/B_m  M/DA    lambda/B_m  M/DA  /junction"]
    for cut, lab in CUT_LABELS.items():
        d = t[cut]
        lo, rl, says = REPORT_FIG13[cut]
        lines.append(f"    {lab:28s} {d['primary_lambda_over_bm']:6.2f} {d['primary']:8.3f}   "
                     f"{d['roll_lambda_over_bm']:6.1f} {d['roll']:8.3f}   {d['roll_over_junction']:8.2f}        "
                     f"{d['roll_report_form']:8.3f} {d['roll_over_junction_report_form']:6.2f}            "
                     f"~{lo:g} / ~{rl:g}: {says}")
    lines.append("    (the report's Fig. 13 ordinate ticks are not legible in the OCR: only its positions and the "
                 "text's ratios compare)")
    return lines, t


def fig_along_structure(ship, out):
    """|M| along the cross deck (midpoint -> junction) and down the strut
    (deck -> strut bottom) at the diffraction peak and at the roll peak,
    the latter also in the report's inertia-only form (Fig. 13's three
    locations marked)."""
    import matplotlib.pyplot as plt
    from swath_fe.cut_loads import Cut

    a = ship.a
    cuts = a.settings.cuts
    y_j = float(cuts[1].value) if cuts[1].kind == "deck" else float(ship.a.mass.sections[a.representative].strut_y)
    h = float(a.settings.neutral_axis_height)
    sm = a.mass.sections[a.representative]
    z_bot = float(sm.strut_bottom) if sm.strut > 0 else -0.5 * h
    b = float(sm.strut_y) if sm.strut > 0 else float(sm.hull_centre[0])
    ys = np.linspace(0.0, y_j, 9)[1:-1]
    zs = np.linspace(h, z_bot, 13)
    # the deck line mass ends on the strut centreline b, where the strut cuts begin
    extra = (cuts[0],) + Cut.along_deck(ys) + (cuts[1],) + Cut.along_deck([b]) + Cut.along_strut(zs)
    s_coord = np.concatenate([[0.0], ys, [y_j, b], b + (h - zs)])
    body = ship.loads_with(extra)
    rep = ship.loads_with(extra, body_axes_gravity=False)
    t = fig13_table(ship)
    ip = int(np.argmin(np.abs(ship.lob - t["crossdeck_midpoint"]["primary_lambda_over_bm"])))
    ir = int(np.argmin(np.abs(ship.lob - t["crossdeck_strut_junction"]["roll_lambda_over_bm"])))
    sc = ship.scales.left("M")
    prim = np.array([abs(ship.total_of(body, c.name, "M")[ip]) for c in extra]) / sc
    roll = np.array([abs(ship.total_of(body, c.name, "M")[ir]) for c in extra]) / sc
    roll_rep = np.array([abs(ship.total_of(rep, c.name, "M")[ir]) for c in extra]) / sc
    fig, axs = plt.subplots(1, 2, figsize=(13, 5.5))
    axs[0].plot(s_coord, prim, "-o", ms=3, color="tab:blue",
                label=f"diffraction peak, lambda/B_m = {ship.lob[ip]:.2f}")
    axs[1].plot(s_coord, roll, "-o", ms=3, color="tab:green",
                label=f"roll peak, lambda/B_m = {ship.lob[ir]:.1f} (body axes: weight heel included)")
    axs[1].plot(s_coord, roll_rep, "--s", ms=3, color="tab:olive",
                label="roll peak, the report's form (inertia only, no weight heel)")
    for ax in axs:
        for x, lab in ((0.0, "midpoint"), (y_j, "junction"), (b, "strut centreline"), (b + h, "strut at waterline")):
            ax.axvline(x, color="0.6", ls=":", lw=0.9)
            ax.annotate(lab, xy=(x, 0.02), xycoords=("data", "axes fraction"), rotation=90, fontsize=7,
                        ha="right", va="bottom", color="0.35")
        ax.set_xlabel("path, m: deck y (midpoint to strut centreline b), then b + (h - z) down the strut",
                      fontsize=8)
        ax.set_ylabel(LEFT_LABEL["M"])
        ax.set_ylim(bottom=0)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    axs[0].set_title("at the diffraction (primary) peak", fontsize=9)
    axs[1].set_title("at the roll (secondary) peak", fontsize=9)
    fig.suptitle(f"{ship.name}: transverse bending moment along the cross deck and the strut, strip 3D "
                 "(cf. report Fig. 13: midpoint, junction, strut at the waterline)", fontsize=10)
    fig.tight_layout()
    return save(fig, out / f"{ship.key}_M_along_structure.png")


def fig13_ratio(ship):
    """Roll-resonance peak of M at the junction and at the strut waterline (strip, Delta A)."""
    near = _roll_window(ship)
    out = {}
    for cut in ("crossdeck_strut_junction", "strut_waterline"):
        out[cut.replace("crossdeck_strut_", "")] = float(np.abs(ship.load(cut, "M"))[near].max() / ship.scales.left("M"))
    out["ratio"] = out["strut_waterline"] / out["junction"]
    return out


def _jsonable(o):
    if isinstance(o, dict):
        return {k: _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, (np.floating, np.integer)):
        return _jsonable(o.item())
    return o


def main(argv=None):
    import matplotlib

    matplotlib.use("Agg")
    from swath_fe.files import write_text_atomic

    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--out", default="out/figures", type=Path)
    p.add_argument("--ships", nargs="+", default=list(SHIPS), choices=list(SHIPS))
    p.add_argument("--hs", nargs=3, type=float, default=(1.0, 12.0, 0.5), metavar=("MIN", "MAX", "STEP"),
                   help="Hs range for the Pierson-Moskowitz statistics, m")
    p.add_argument("--omega-min", type=float, default=0.15,
                   help="lowest frequency of the low-frequency tail run, rad/s")
    p.add_argument("--no-tail", action="store_true", help="skip the low-frequency tail run")
    args = p.parse_args(argv)
    t0 = time.perf_counter()
    out = args.out
    out.mkdir(parents=True, exist_ok=True)
    ships = [run_ship(k, args.omega_min, tail=not args.no_tail) for k in args.ships]
    written = []
    for ship in ships:
        for comp in ("M", "V2", "V3"):
            written.append(fig_midpoint_component(ship, comp, out))
        written.append(fig_motions(ship, out))
        written.append(fig_three_locations(ship, out))
        written.append(fig_along_structure(ship, out))
        written.append(fig_decomposition(ship, out))
    hs = np.arange(args.hs[0], args.hs[1] + 1e-9, args.hs[2])
    sig = fig_significant(ships, out, hs)
    written.append(out / "significant_amplitudes_pm.png")
    text = summary_text(ships, sig)
    comp_text, comp_data = comparison(ships, sig)
    text = text + "\n" + comp_text
    write_text_atomic(out / "summary.txt", text)
    payload = {
        "source": "examples/report_figures.py",
        "n_widths_excluded_around_gap_resonances": N_WIDTHS,
        "length_convention": "overall",
        "ships": {s.key: {"name": s.name, "metrics": s.metrics, "scales": s.scales.as_dict(),
                          "natural_periods_strip": s.a.motions.natural_periods,
                          "natural_periods_2d": s.a.motions_2d.natural_periods,
                          "natural_periods_coupled_strip": s.a.motions.coupled_natural_periods,
                          "report_comparison": comp_data[s.key],
                          "notes": list(s.a.notes), "significant_amplitudes_pm": sig[s.key]} for s in ships},
    }
    write_text_atomic(out / "summary.json", json.dumps(_jsonable(payload), indent=2) + "\n")
    print(text)
    missing = [str(p) for p in written if not (Path(p).is_file() and Path(p).stat().st_size > 0)]
    if missing:
        raise RuntimeError(f"figures missing or empty: {', '.join(missing)}")
    print("figures: " + ", ".join(Path(p).name for p in written))
    print(f"wrote {len(written)} figures, summary.txt and summary.json to {out} in "
          f"{time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
