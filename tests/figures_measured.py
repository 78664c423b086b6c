"""Measurements shared by the tests and benchmarks/validation_figures.py (issue 27, issue 25 point 5).

Each function measures one validation figure the way the named test judges it and
returns plain numbers (a dict of floats, errors as fractions unless the key says
otherwise).  The test asserts on the returned numbers; the script stores them in
docs/validation/figures.json, from which the manual's validation page is rendered.
So the page states what the test measures, and the two cannot drift apart.

Cost: every function here but the ones marked "slow" runs in a few seconds.
"""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = Path(__file__).resolve().parent / "reference"
G, B_TWIN = 9.81, 10.0


def omega_of_lam(lam_over_b, b=B_TWIN, g=G):
    """Deep-water frequency (rad/s) of wavelengths lambda / b."""
    return np.sqrt(2 * np.pi * g / (np.asarray(lam_over_b, dtype=float) * b))


# -- the Green function (tests/test_green.py) -------------------------------------------------------


GREEN_PV_CASES = ((-0.5, 0.7), (-1.2, -2.0), (-0.1, 3.0), (-2.0, 0.0), (-0.05, 0.02))


def green_principal_value(zeta: float, Y: float, K: float = 1.3) -> dict:
    """The principal-value integral recovered from G(y, z; xi, eta) against adaptive quadrature of
    its definition (theory.md section 2): ``pv`` (quadrature), ``pv_from_green``, ``imag_error``
    (relative error of Im G against -2 pi e^{K zeta} cos K Y)."""
    from scipy.integrate import quad

    from swath_fe.hydro.green import green

    def f(k):
        return np.exp(k * zeta) * np.cos(k * Y)

    a, _ = quad(f, 0, 3 * K, weight="cauchy", wvar=K, limit=400)
    b, _ = quad(lambda k: f(k) / (k - K), 3 * K, np.inf, limit=800)
    xi, eta = 0.0, -0.3
    y, z = xi + Y, zeta - eta
    Gv = green(y, z, xi, eta, K)
    r, r1 = np.hypot(Y, z - eta), np.hypot(Y, zeta)
    im_ref = -2 * np.pi * np.exp(K * zeta) * np.cos(K * Y)
    return {"pv": a + b, "pv_from_green": -(Gv.real - np.log(r / r1)) / 2,
            "imag_error": abs(Gv.imag - im_ref) / abs(im_ref)}


def green_panel_integrals() -> float:
    """Worst absolute difference of the panel integrals of G, dG/dn_P and dG/dn_q (wave part plus
    Rankine part) against adaptive quadrature of the point values: 5 panels, 6 field points (one on
    a free-surface panel, potentials only there)."""
    from scipy.integrate import quad

    from swath_fe.hydro.green import green, green_gradient
    from swath_fe.hydro.influence import WaveInfluence, rankine
    from swath_fe.hydro.section import PanelSet

    K = 0.8
    start = np.array([[1.0, 0.0], [1.0, -0.5], [1.3, -1.0], [0.0, 0.0], [2.0, -0.3]])
    end = np.array([[1.0, -0.5], [1.3, -1.0], [2.0, -1.1], [0.6, 0.0], [2.5, -0.2]])
    src = PanelSet(start, end, np.zeros(5, int))
    field = np.array([[1.15, -0.70], [0.5, -0.4], [1.6, -0.05], [2.2, -0.6], [1.0, -0.8], [0.3, 0.0]])
    nrm = np.array([[np.cos(a), np.sin(a)] for a in [1.2, 2.0, -0.7, 2.5, 0.1]])
    wi = WaveInfluence(field, src, field_normals=nrm, n_double=3)
    Sw, Dw, Kw = wi.evaluate(K)
    Sr, Dr, Kr = rankine(field[:5], nrm, src, self_diag=False, double_layer=True)
    nq = src.normals
    worst = 0.0
    for i in range(len(field)):
        for j in range(len(start)):
            a, b = start[j], end[j]
            L = np.hypot(*(b - a))

            def pt(s):
                return a + (b - a) * s / L

            def parts(fun):
                pts = None
                if (a[0] - field[i, 0]) * (b[0] - field[i, 0]) < 0:
                    pts = [L * (field[i, 0] - a[0]) / (b[0] - a[0])]
                kw = dict(limit=400, points=pts, epsabs=1e-13, epsrel=1e-12)
                return quad(lambda s: fun(s).real, 0, L, **kw)[0] + 1j * quad(lambda s: fun(s).imag, 0, L, **kw)[0]

            Gq = parts(lambda s: green(field[i, 0], field[i, 1], *pt(s), K))

            def dn(s):
                gy, gz = green_gradient(field[i, 0], field[i, 1], *pt(s), K)
                return nrm[i, 0] * gy + nrm[i, 1] * gz

            def dq(s):
                # reciprocity G(P; q) = G(q; P): the source-normal derivative
                q = pt(s)
                gy, gz = green_gradient(q[0], q[1], field[i, 0], field[i, 1], K)
                return nq[j, 0] * gy + nq[j, 1] * gz

            rank_S = Sr[i, j] if i < 5 else 0.0  # ln(r / r1) = 0 on z = 0
            worst = max(worst, abs(Sw[i, j] + rank_S - Gq))
            if i < 5:
                worst = max(worst, abs(Dw[i, j] + Dr[i, j] - parts(dn)))
            if j < 3:
                worst = max(worst, abs(Kw[i, j] + (Kr[i, j] if i < 5 else 0.0) - parts(dq)))
    return float(worst)


def green_radiation() -> dict:
    """Far field of G against the outgoing wave -2 pi i e^{K(z+eta)} e^{iK|y-xi|}: the remainder
    times (K r)^2, c(r), at K|y| = 50, 100, 200, 400 on both sides.  ``imag``: worst |Im c| (the
    wave part exact, phase included); ``decay_ratio_error``: worst |d(2r) / d(r) - 1/4| of the
    successive changes d of Re c (a (K r)^-2 local part); ``last_change``: the last change
    relative to c."""
    from swath_fe.hydro.green import green

    K, xi, eta, z = 0.5, 0.0, -1.0, -0.5
    y = np.array([100.0, 200.0, 400.0, 800.0, -100.0, -200.0, -400.0, -800.0])
    Gv = green(y, z, xi, eta, K)
    far = -2j * np.pi * np.exp(K * (z + eta)) * np.exp(1j * K * np.abs(y - xi))
    c = (Gv - far) * (K * y) ** 2
    cr = c.real.reshape(2, 4)
    d = np.abs(np.diff(cr, axis=1))
    return {"imag": float(np.max(np.abs(c.imag))),
            "decay_ratio_error": float(np.max(np.abs(d[:, 1:] / d[:, :-1] - 0.25))),
            "last_change": float(np.max(np.abs(cr[:, -1] - cr[:, -2]) / np.abs(cr[:, -1]))),
            "c_far": float(cr[0, -1])}


# -- the section solver (tests/test_hydro.py) -------------------------------------------------------


def gap_lid_limit() -> dict:
    """The dissipative gap lid with damping eps against the plain problem (no lid), benchmark twin at
    lambda/B = 1.2, 2.5, 6: the relative change of A and B at eps = 1e-6 and 1e-4 (O(eps))."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut

    sec = Section(circle_strut(), mirror=True)
    w = omega_of_lam([1.2, 2.5, 6.0])
    s0 = solve(sec, w)
    out = {"plain_gap_panels": s0.options["n_gap_panels"], "plain_gap_damping": s0.options["gap_damping"]}
    for eps in (1e-6, 1e-4):
        s = solve(sec, w, gap_damping=eps)
        out[f"lid_gap_panels_{eps:g}"] = s.options["n_gap_panels"]
        out[f"change_{eps:g}"] = max(np.abs(s.added_mass - s0.added_mass).max() / np.abs(s0.added_mass).max(),
                                     np.abs(s.damping - s0.damping).max() / np.abs(s0.damping).max())
    out["linearity"] = out["change_0.0001"] / out["change_1e-06"]  # 100 if the change is linear in eps
    return out


def irregular_frequency_box() -> dict:
    """A surface-piercing rectangle (b = 2 m, d = 1 m) across its first irregular frequency
    (K b / pi = coth(pi d / b), +-2 %, 201 points): the largest deviation of A_22 and A_33 from a
    200-panel solution with the irregular-frequency removal (``with``) and without (``without``,
    heave: the spike), and the largest second difference of A with removal (``smoothness``,
    relative to max |A|)."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import rectangle as _rect

    b, d = 2.0, 1.0
    w_irr = np.sqrt(G * np.pi / b / np.tanh(np.pi * d / b))
    w = w_irr * np.linspace(0.98, 1.02, 201)
    sec = Section(_rect(b, d))
    with_lid = solve(sec, w)
    without = solve(sec, w, irregular_removal=False)
    ref = solve(Section(_rect(b, d), n_panels=200), w)
    out = {}
    for k, mode in ((0, "sway"), (1, "heave")):
        a_ref = ref.added_mass[:, k, k]
        scale = np.abs(a_ref).max()
        out[f"{mode}_with"] = float(np.max(np.abs(with_lid.added_mass[:, k, k] - a_ref)) / scale)
        out[f"{mode}_without"] = float(np.max(np.abs(without.added_mass[:, k, k] - a_ref)) / scale)
        a = with_lid.added_mass[:, k, k]
        out[f"{mode}_smoothness"] = float(np.max(np.abs(np.diff(a, 2))) / np.abs(a).max())
    return out


def observed_order_twin() -> dict:
    """Observed convergence order of the benchmark twin (A, B, F, demihull loads), default panelling
    (100 per body) / 200 / 400 panels, lambda/B = 1.2-18: the order of each whole set, and the
    default's worst error against the per-entry Richardson limit (scaled by each entry's maximum)."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut

    w = omega_of_lam([1.2, 2.5, 4.0, 7.0, 12.0, 18.0])
    res = []
    for n in (None, 200, 400):
        s = solve(Section(circle_strut(), mirror=True, n_panels=n), w)
        pos = s.panels.positive_side
        res.append({"added_mass": s.added_mass, "damping": s.damping, "excitation": s.excitation,
                    "demihull_loads": np.stack([s.force(k, pos) for k in range(5)], axis=1)})
    out = {}
    for key in res[0]:
        f1, f2, f3 = (r[key] for r in res)
        out[f"order_{key}"] = float(np.log2(np.linalg.norm(f2 - f1) / np.linalg.norm(f3 - f2)))
        with np.errstate(divide="ignore", invalid="ignore"):
            p = np.clip(np.nan_to_num(np.log2(np.abs(f2 - f1) / np.abs(f3 - f2)), nan=1.0), 1.0, 3.0)
        f_inf = f3 + (f3 - f2) / (2**p - 1)
        scale = np.max(np.abs(f_inf), axis=0, keepdims=True)
        live = scale > 1e-8 * np.max(scale)  # entries that vanish by symmetry carry only noise
        out[f"error_{key}"] = float(np.max(np.where(live, np.abs(f1 - f_inf) / np.where(live, scale, 1.0), 0.0)))
    return out


# -- the benchmark twin against its converged reference (tests/test_accuracy.py) ---------------------

TWIN_QUANTITIES = ("added_mass", "damping", "excitation", "demihull_loads")


def _decode(v):
    if isinstance(v, dict):
        return np.asarray(v["real"]) + 1j * np.asarray(v["imag"])
    return np.asarray(v)


def twin_reference() -> dict:
    """tests/reference/twin_converged.json (400/800 panels per body, Richardson), with ``judged``:
    the wavelengths farther than 3 % from a gap resonance of the reference."""
    d = json.loads((REFERENCE / "twin_converged.json").read_text())
    out = {k: _decode(d[k]) for k in TWIN_QUANTITIES}
    out["lam"] = np.asarray(d["lambda_over_b"])
    out["b"], out["g"] = d["b"], d["g"]
    out["resonances"] = d["resonances"]
    lam_res = np.array([2 * np.pi * d["g"] / r["omega"] ** 2 / d["b"] for r in d["resonances"]])
    out["judged"] = np.all(np.abs(out["lam"][:, None] / lam_res[None, :] - 1.0) > 0.03, axis=1)
    return out


def twin_default(ref: dict):
    """The default solution of the benchmark twin on the reference's wavelengths (Richardson from 50
    and 100 panels per body, the three-level error estimate with 25): (solution, values, estimates)."""
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut

    w = np.sqrt(2 * np.pi * ref["g"] / (ref["lam"] * ref["b"]))
    s = solve(Section(circle_strut(), mirror=True), w)
    pos = s.panels.positive_side
    val = {"added_mass": s.added_mass, "damping": s.damping, "excitation": s.excitation,
           "demihull_loads": np.stack([s.force(k, pos) for k in range(5)], axis=1)}
    err = {"added_mass": s.error["added_mass"], "damping": s.error["damping"], "excitation": s.error["excitation"],
           "demihull_loads": np.stack([s.force_error(k, pos) for k in range(5)], axis=1)}
    return s, val, err


def _flat(a, n):
    return np.asarray(a).reshape(n, -1)


def _live_scale(r):
    scale = np.max(np.abs(r), axis=0)
    return scale, scale > 1e-6 * scale.max()  # entries that vanish by symmetry carry only noise


def floor_error(x, r):
    """|x - r| / max(|r|, 0.1 max |r|) per live entry: (n_judged, n_live)."""
    scale, live = _live_scale(r)
    return (np.abs(x - r) / np.maximum(np.abs(r), 0.1 * scale))[:, live]


def twin_accuracy(ref: dict | None = None, default=None) -> dict:
    """The benchmark twin's default solution against the 400/800-panel reference, per quantity
    (A, B, F, demihull loads) at the judged wavelengths:

    * ``worst_<q>``, ``median_<q>``: error with a floor of 10 % of the maximum;
    * ``fine_worst_<q>``, ``fine_median_<q>``: the same for its 100-panel level alone;
    * ``honesty_<q>``: max actual error / (2 x estimate + 0.5 % of the maximum) (<= 1: honest);
    * ``vacuity_<q>``: max estimate / (20 x actual error + 0.5 % of the maximum) (<= 1: not vacuous);
    * ``two_level_<q>`` (A, B, F): the same ratio for the two-level estimate of the same solution.
    """
    from swath_fe.hydro.richardson import combine

    ref = twin_reference() if ref is None else ref
    s, val, err = twin_default(ref) if default is None else default
    fine = s.levels[1]
    pos = fine.panels.positive_side
    fine_val = {"added_mass": fine.added_mass, "damping": fine.damping, "excitation": fine.excitation,
                "demihull_loads": np.stack([fine.force(k, pos) for k in range(5)], axis=1)}
    n, j = ref["lam"].size, ref["judged"]
    out = {}
    for key in TWIN_QUANTITIES:
        r, x, e = _flat(ref[key], n)[j], _flat(val[key], n)[j], _flat(err[key], n)[j]
        ex_, ef = floor_error(x, r), floor_error(_flat(fine_val[key], n)[j], r)
        out[f"worst_{key}"], out[f"median_{key}"] = float(ex_.max()), float(np.median(ex_))
        out[f"fine_worst_{key}"], out[f"fine_median_{key}"] = float(ef.max()), float(np.median(ef))
        scale, live = _live_scale(r)
        actual = np.abs(x - r)[:, live]
        out[f"honesty_{key}"] = float(np.max(actual / (2 * e[:, live] + 0.005 * scale[live])))
        out[f"vacuity_{key}"] = float(np.max(e[:, live] / (20 * actual + 0.005 * scale[live])))
        if key != "demihull_loads":
            coarse = s.levels[0]
            e2 = combine(getattr(fine, key), getattr(coarse, key), s.richardson_weight)[1]
            out[f"two_level_{key}"] = float(np.max(_flat(e2, n)[j][:, live] / (20 * actual + 0.005 * scale[live])))
    return out


def twin_resonance_locations(ref: dict | None = None) -> dict:
    """The finder's gap resonances of the benchmark twin (default panelling, each reference
    resonance's +-1 % window scanned) against the reference's: the worst relative frequency error
    of the extrapolated location and of the single 100-panel level, the count found, and the worst
    actual error over the finder's own location estimate."""
    from swath_fe.hydro import Section
    from swath_fe.hydro.resonance import find_resonances
    from swath_fe.hydro.shapes import circle_strut

    ref = twin_reference() if ref is None else ref
    sec = Section(circle_strut(), mirror=True)
    ext, one, cover, found_all = [], [], [], []
    for c in ref["resonances"]:
        found = [r for r in find_resonances(sec, 0.99 * c["omega"], 1.01 * c["omega"], n_scan=8)
                 if r.symmetry == c["symmetry"]]
        found_all.append(len(found))
        r = found[0]
        ext.append(abs(r.omega_extrapolated / c["omega"] - 1))
        one.append(abs(r.omega / c["omega"] - 1))
        cover.append(abs(r.omega_extrapolated - c["omega"]) / r.omega_error)
    return {"extrapolated_worst": max(ext), "one_level_min": min(one), "one_level_worst": max(one),
            "min_found": min(found_all), "max_found": max(found_all), "error_over_estimate": max(cover),
            "one_level_worse_everywhere": float(all(o > e for o, e in zip(one, ext)))}


# -- the odd gap mode (tests/test_resonance.py) ---------------------------------------------------

#: The odd gap mode of the benchmark twin, converged in the panelling (tests/test_resonance.py:
#: find_resonances on 100, 141, 200, 283 panels per demihull, Richardson from the three finest;
#: test_gap_resonance_convergence, slow, re-measures it).
ODD_LAM_CONVERGED, ODD_Q_CONVERGED = 1.57304, 3957.7


def twin_resonances():
    """(section, resonances) of the benchmark twin, default panelling, lambda/B = 0.35-20."""
    from swath_fe.hydro import Section
    from swath_fe.hydro.resonance import find_resonances
    from swath_fe.hydro.shapes import circle_strut

    sec = Section(circle_strut(), mirror=True)
    return sec, find_resonances(sec, omega_of_lam(20.0), omega_of_lam(0.35), n_scan=96)


def odd_gap_mode(resonances) -> dict:
    """The odd mode near lambda/B = 1.57 found at the default panelling: its lambda/B and Q, and
    their relative errors against the converged values."""
    odd = [r for r in resonances if r.symmetry == "odd" and 1.4 < r.wavelength / B_TWIN < 1.8]
    r = odd[0]
    lam, q = r.wavelength / B_TWIN, r.q_factor
    return {"n_odd": len(odd), "lambda_over_b": lam, "q": q, "lambda_error": lam / ODD_LAM_CONVERGED - 1,
            "q_error": q / ODD_Q_CONVERGED - 1, "omega": r.omega, "half_width": r.half_width}


def fit_pole(w, f, w0):
    """Least-squares fit of R / (w - w_p) + a + b (w - w0) to the response f(w): (w_p, worst
    residual relative to max |f|)."""
    from scipy.optimize import least_squares

    scale = np.abs(f).max()

    def res(p):
        R, wp, a, b = p[0] + 1j * p[1], p[2] + 1j * p[3], p[4] + 1j * p[5], p[6] + 1j * p[7]
        r = (R / (w - wp) + a + b * (w - w0) - f) / scale
        return np.concatenate([r.real, r.imag])

    k = np.argmax(np.abs(f))
    half = (w[-1] - w[0]) / 20
    sol = least_squares(res, [scale * half, 0, w[k], -half, 0, 0, 0, 0], x_scale="jac")
    return sol.x[2] + 1j * sol.x[3], float(np.max(np.abs(sol.fun)))


def odd_mode_pole_fit(sec, resonances) -> dict:
    """The finder's odd-mode pole against a pole fitted to the solver's sway radiation force on 33
    points across +-8 half-widths (one panel level, the discrete problem the finder solves):
    ``residual`` of the fit, ``centre`` (|Re w_p - w| / half-width), ``half_width`` (relative
    difference of -Im w_p and the finder's half-width), ``peak_over_off`` (the peak against the
    response 3 % off resonance)."""
    from swath_fe.hydro import solve

    r = next(x for x in resonances if x.symmetry == "odd" and 1.4 < x.wavelength / B_TWIN < 1.8)
    width = r.half_width
    w = r.omega + np.linspace(-8, 8, 33) * width
    s = solve(sec, w, richardson=False)
    f = s.added_mass[:, 0, 0] * w**2 + 1j * w * s.damping[:, 0, 0]
    wp, resid = fit_pole(w, f, r.omega)
    off = solve(sec, [r.omega * 0.97], richardson=False)
    f_off = abs(off.added_mass[0, 0, 0] * w[0] ** 2 + 1j * w[0] * off.damping[0, 0, 0])
    return {"residual": resid, "centre": abs(wp.real - r.omega) / width, "half_width": -wp.imag / width - 1,
            "peak_over_off": float(np.abs(f).max() / f_off)}


# -- the default strip panelling on SWATH 4's largest section (tests/test_panel_accuracy.py) ---------


def strip_panelling_swath4() -> dict:
    """Demihull force (f_y, f_z, moment) of each potential's pressure on SWATH 4's largest section, the
    strip panel rule at N = DEFAULT_STRIP_PANELS on one level (richardson=False), 16 wavelengths of
    2-150 demihull beams, against the Richardson limit of 2N and 4N (same rule), each entry scaled by
    its maximum: ``froude_krylov``, ``diffraction``, ``radiation`` (worst of the five radiation
    potentials), and ``reference_error`` (the limit's own estimate |f4 - f2| / 3, same scaling)."""
    from swath_fe.analysis import DEFAULT_STRIP_PANELS
    from swath_fe.config import load_config
    from swath_fe.geometry import station_sections
    from swath_fe.hydro import solve

    hull = load_config(ROOT / "examples" / "swath4.toml", check_plugins=False).hull()
    stations = hull.stations(40)
    rep = max(stations, key=lambda s: s.area)
    beam = max(float(np.ptp(np.asarray(c)[:, 0])) for c in rep.contours)
    w = np.sqrt(2 * np.pi * G / (np.geomspace(2.0, 150.0, 16) * beam))
    n = DEFAULT_STRIP_PANELS
    wet = [s for s in stations if s.kind != "dry"]

    def forces(k):
        s = solve(station_sections([rep], k, reference=wet)[0], w, richardson=False)
        return np.stack([s.force(i, s.panels.positive_side) for i in range(5)], axis=1)  # (n_w, 5, 3)

    f1, f2, f4 = (forces(k) for k in (n, 2 * n, 4 * n))
    f_inf = f4 + (f4 - f2) / 3.0  # second-order Richardson limit
    scale = np.abs(f_inf).max(axis=0, keepdims=True)
    live = scale > 1e-8 * scale.max()

    def scaled(d):
        return np.where(live, np.abs(d) / np.where(live, scale, 1.0), 0.0).max(axis=0)  # (5, 3)

    err = scaled(f1 - f_inf)
    # potentials 0 (Froude-Krylov), 1 (diffraction), 2-4 (sway, heave, roll radiation)
    return {"froude_krylov": float(err[0].max()), "diffraction": float(err[1].max()),
            "radiation": float(err[2:].max()), "worst": float(err.max()),
            "reference_error": float(scaled(f4 - f2).max() / 3), "n_panels": n}


# -- free-body cuts (tests/test_cut_loads_closed_form.py, tests/test_motions_loads.py) -------------


def cut_loads_closed_form() -> dict:
    """Every standard, deck and strut cut of the box-section case against the hand values
    (prescribed linear pressure, hand-built mass, prescribed motions): the worst force error
    relative to the loads, the worst moment error over its exact midpoint-rule bound, and that
    bound relative to the loads."""
    import test_cut_loads_closed_form as t

    from swath_fe.cut_loads import cut_loads

    sol, mot = t.make_box_case()
    pan = sol.panels
    f_err, m_ratio, m_bound = 0.0, 0.0, 0.0
    for cut in t.CUTS:
        loads = cut_loads([sol], [t.MASS], mot, cuts=(cut,), length=1.0)
        rects, lids, parts, c = t.port_part(cut)
        all_r, all_l, all_p = t.whole_section()
        port = pan.positive_side
        if cut.kind == "strut" and cut.value < 0:
            port = port & (np.minimum(pan.start[:, 1], pan.end[:, 1]) < cut.value)
        for iw in range(len(t.OMEGA)):
            vp = t.hand_loads(iw, rects, lids, parts, c)
            avg = vp - 0.5 * t.hand_loads(iw, all_r, all_l, all_p, c)
            got = loads.per_length[0, 0, iw]
            scale = np.abs(vp).max()
            grad = np.abs(t.COEF[iw, :, 1:]).max(axis=1) * np.abs(np.concatenate([[1, 1], t.RAO[iw]]))
            m_tol = 2 * (grad * np.sum(pan.lengths[port] ** 3) / 12 + 1e-11 * scale)
            f_err = max(f_err, float(np.abs(got[:, :2] - avg[:, :2]).max() / scale))
            m_ratio = max(m_ratio, float(np.max(np.abs(got[:, 2] - avg[:, 2]) / m_tol)))
            m_bound = max(m_bound, float(m_tol.max() / 2 / np.abs(vp[:, :2]).max()))
    return {"force_error": f_err, "moment_over_bound": m_ratio, "moment_bound": m_bound}


def twin_2d_v3_symmetry() -> float:
    """The heave part of V3 at the midpoint in the 2D model of the benchmark twin, relative to the
    largest load (exactly 0: heave is symmetric, V3 antisymmetric)."""
    from swath_fe.conventions import COMPONENTS, SOURCES
    from swath_fe.cut_loads import Cut, cut_loads
    from swath_fe.hydro import Section, solve
    from swath_fe.hydro.shapes import circle_strut
    from swath_fe.mass import MassConfig, build_ship_mass, section_layout
    from swath_fe.motions import solve_2d

    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=60)
    ship = build_ship_mass([section_layout([c], sec.area, True)], [0.0], [1.0], MassConfig(z_g=0.3),
                           displacement=1025.0 * sec.area, x_b=0.0, h=3.0)
    sol = solve(sec, omega_of_lam([1.2, 2.5, 4.0, 7.0, 12.0, 18.0, 40.0]))
    mot = solve_2d(sol, ship.sections[0])
    loads = cut_loads([sol], [ship.sections[0]], mot, cuts=Cut.standard(), length=1.0)
    per = loads.integrated[loads.index("crossdeck_midpoint")]
    return float(np.abs(per[:, SOURCES.index("heave"), COMPONENTS.index("V3")]).max() / np.abs(per).max())


# -- the strip pipeline on the prismatic twin mesh (tests/test_analysis.py, tests/test_loadcases.py) --


def prismatic_twin():
    """The prismatic twin mesh of tests/test_analysis.py and tests/test_loadcases.py."""
    from helpers_geometry import PrismaticTwin

    return PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)


def prismatic_analysis(adapt: bool = True, n_frequencies: int = 40):
    """``analyse`` of the prismatic twin hull mesh (4 stations, 40 panels, lambda = 6-120 m)."""
    from swath_fe.analysis import AnalysisSettings, analyse
    from swath_fe.geometry import Hull
    from swath_fe.mass import MassConfig

    twin = prismatic_twin()
    v, f = twin.mesh()
    hull = Hull.from_mesh(v, f, source="prismatic twin")
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_panels=40, n_frequencies=n_frequencies,
                          lambda_over_bm=(0.4, 8.0), workers=1, adapt=adapt)
    return analyse(hull, st, MassConfig(z_g=-1.0))


def prismatic_mesh_hull(a) -> dict:
    """The strip model of the prismatic twin mesh ``a`` (an Analysis) against its own 2D model
    times the length (RAOs, integrated loads; exact), and the balance of its free-body cuts (load
    on P from P against from Q), all relative to the largest value."""
    L = a.loads
    return {"raos": float(np.max(np.abs(a.motions.rao[:, :3] - a.motions_2d.rao)) / np.abs(a.motions_2d.rao).max()),
            "loads": float(np.abs(a.loads.integrated - a.loads_2d.integrated).max()
                           / np.abs(a.loads_2d.integrated).max()),
            "p_against_q": float(np.max(np.abs(L.from_p - L.from_q)) / np.abs(L.from_p).max()),
            "n_unique": a.strips.n_unique}


def mapped_pressure(a, mesh, model: str) -> np.ndarray:
    """The hull pressure mapped onto the structured FE mesh of tests/test_loadcases.py, integrated
    (sway, heave force and roll moment), against the section solver's forces times the length:
    (3,) worst error of each component over the grid, scaled by its largest value."""
    from test_loadcases import _integrate, _section_forces

    from swath_fe.loadcases import pressure_transfer

    P = pressure_transfer(a, mesh.face_centres, mesh.face_normals, model=model)
    got, ref = _integrate(mesh, P), _section_forces(a, model)
    return np.abs(got - ref).max(axis=0) / np.abs(ref).max(axis=0)


def balanced_mesh_mass_cases(a):
    """Balanced load cases with the steel shell's own masses (t = 12 mm) on the structured mesh,
    re-solved off the grid at 1.3 rad/s: (case set, nodal pressures, worst relative residual
    force, worst relative residual moment)."""
    from test_loadcases import structured_mesh

    from swath_fe.loadcases import build_load_cases, regular_cases
    from swath_fe.loadcases.balance import pressure_resultant_residual

    m = structured_mesh(thickness=np.full(structured_mesh().n_faces, 0.012), density=7850.0)
    wcs = regular_cases(omega=1.3, phases_deg=(0.0, 90.0), amplitude=1.5)
    cs, nodal = build_load_cases(a, m, wcs, model="strip", masses="mesh", balance=True, nodal=True,
                                 reference_point=(0.0, 0.0, -2.0))
    res = [pressure_resultant_residual(c) for c in cs]
    return cs, nodal, max(r[0] for r in res), max(r[1] for r in res)


# -- solver decks run by ccx (tests/test_deck_checks.py) ---------------------------------------------


def two_components_reactions(ccx: str, work: Path, balanced: bool) -> dict:
    """Two unconnected closed boxes, each on its own 3-2-1 supports, three wave-like cases
    (balanced by a rigid-body acceleration, or not), exported to ``work`` as job.inp and job.bdf:
    the worst difference of each component's ccx reactions from minus its own net load
    (``component_error``), and of the total from minus the deck's load cards (``total_error``),
    both relative to the pressure resultant |P|; the worst total reaction / |P| (``reaction``);
    the deck cards' loads against the container's (``cards``, relative to the load scale); the
    smallest net load of one component / |P| (``component_share``)."""
    import swath_fe.exporters as ex
    from deck_check import deck_loads, run_ccx
    from swath_fe_plugins.calculix import read_ccx_reactions
    from swath_fe_plugins.fe_decks import plan_supports
    from test_deck_checks import two_boxes, wave_cases

    mesh, _ = two_boxes()
    cs = wave_cases(mesh, balanced=balanced)
    ex.export(cs, work, formats=["calculix", "nastran"], basename="job")
    dat = run_ccx(ccx, work, "job")
    total = read_ccx_reactions(dat)
    per = [read_ccx_reactions(dat, nset=f"SUPPORTS_C{k}") for k in (1, 2)]
    steps, _ = deck_loads(work / "job.inp")
    plan = plan_supports(cs)
    comp_err = tot_err = reaction = cards = 0.0
    share = np.inf
    for k, (case, st) in enumerate(zip(cs.cases, steps), start=1):
        P = np.linalg.norm(st.pressure_force)
        # the deck's cards state the container's loads (independent integration)
        cards = max(cards, float(np.abs(st.force - case.residual_force).max() / case.equilibrium.load_scale))
        tot_err = max(tot_err, float(np.abs(total[k] + st.force).max() / P))
        reaction = max(reaction, float(np.linalg.norm(total[k]) / P))
        for comp, r in zip(plan.components, per):
            sel = np.isin(np.arange(mesh.n_faces), comp.faces)
            f_comp = -(case.face_pressure[sel, None] * mesh.face_vector_areas[sel]).sum(axis=0) \
                + np.asarray(case.nodal_force)[comp.nodes].sum(axis=0)
            comp_err = max(comp_err, float(np.abs(r[k] + f_comp).max() / P))
            share = min(share, float(np.linalg.norm(f_comp) / P))
    return {"component_error": comp_err, "total_error": tot_err, "reaction": reaction, "cards": cards,
            "component_share": share, "n_components": len(plan.components)}


def shell_offset_error(ccx: str, work: Path, t: float) -> dict:
    """A curved shell (quarter cylinder R = 2 m, 3/4 under 1e4 Pa) of thickness t: |ccx reaction +
    applied resultant| / |resultant| with the shell's OFFSET = -0.5 (``offset``) and without
    (``no_offset``, about t / (2 R))."""
    import swath_fe.exporters as ex
    from deck_check import run_ccx
    from swath_fe_plugins.calculix import read_ccx_reactions
    from test_deck_checks import curved_panel

    cs = curved_panel(t)
    applied = cs.cases[0].residual_force
    out = {}
    for off, name in ((0.0, "no_offset"), (-0.5, "offset")):
        d = Path(work) / f"o{off}"
        d.mkdir(parents=True, exist_ok=True)
        ex.export(cs, d, formats=["calculix"], basename="j", options={"calculix": {"offset": off}})
        r = read_ccx_reactions(run_ccx(ccx, d, "j"))[1]
        out[name] = float(np.linalg.norm(r + applied) / np.linalg.norm(applied))
    out["t_over_2r"] = t / 4.0
    return out


# -- strip runs against 4x panels (tests/test_accuracy.py; the SWATH 4 ones are slow) ---------------


def responses(a) -> dict:
    """name -> (value (n_omega,) complex, error estimate (n_omega,) float) of an Analysis: M, V2, V3
    at the standard cuts and every motion."""
    from swath_fe.conventions import COMPONENTS, STANDARD_CUTS

    out = {f"{c}/{k}": (a.loads.total(c, k), a.loads.error(c, k)) for c in STANDARD_CUTS for k in COMPONENTS}
    out.update({f"motion/{m}": (a.motions[m], a.motions.error(m)) for m in a.motions.modes})
    return out


def prism_runs():
    """The prismatic twin strip run at the default panelling (Richardson from 30 and 60 panels)
    and the same run with 4x panels (120/240) on the same frequencies: (default, 4x)."""
    from swath_fe.analysis import AnalysisSettings, analyse
    from swath_fe.geometry import Hull
    from swath_fe.mass import MassConfig

    v, f = prismatic_twin().mesh()
    hull = Hull.from_mesh(v, f, source="prismatic twin")
    # wavelengths 6-120 m (B_m = 15 m, the overall beam): the heave resonance inside, the roll
    # resonance beyond
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_frequencies=40, lambda_over_bm=(0.4, 8.0),
                          workers=1)
    mass = MassConfig(z_g=-1.0)
    a = analyse(hull, st, mass)
    return a, analyse(hull, replace(st, n_panels=4 * st.n_panels, omega=a.omega), mass)


def prism_accuracy(a, ref) -> dict:
    """The prismatic twin's default run ``a`` against the 4x run ``ref``, every response but pitch
    and yaw (zero by symmetry), at the judged frequencies (above 1.7 overall beams, 3 % from the
    gap resonances): ``honesty`` max |x - x_4x| / (2 e + 0.5 % of max |x_4x|); ``worst_far`` the
    error (floor 10 %) farther than 3 % from a motion resonance; ``median_far`` the medians' range;
    ``worst_near`` the error inside those bands (the Q-limited heave peak); ``n_far``."""
    from swath_fe.accuracy import judged_frequencies

    j = judged_frequencies(a.omega, a.stations, a.resonances)
    lam = a.wavelength
    far = j.copy()
    for r in a.motion_resonances:
        far &= np.abs(lam / (2 * np.pi * G / r.omega**2) - 1.0) > 0.03
    r4 = responses(ref)
    hon, err, med, near = {}, {}, {}, {}
    for name, (x, e) in responses(a).items():
        if name in ("motion/pitch", "motion/yaw"):
            continue  # zero by the fore-aft symmetry of the prismatic hull (rounding noise)
        r = r4[name][0]
        top = np.abs(r[j]).max()
        d = np.abs(x - r)
        hon[name] = float(np.max(d[j] / (2 * e[j] + 0.005 * top)))
        rel = d / np.maximum(np.abs(r), 0.1 * top)
        err[name], med[name] = float(np.max(rel[far])), float(np.median(rel[far]))
        near[name] = float(np.max(rel[j & ~far])) if (j & ~far).any() else 0.0
    return {"honesty": max(hon.values()), "worst_far": max(err.values()), "median_far_min": min(med.values()),
            "median_far_max": max(med.values()), "worst_near": max(near.values()), "n_far": int(far.sum()),
            "worst_far_by_response": err, "honesty_by_response": hon}


def prism_grid_refinement(a) -> dict:
    """Peak heights of every response at every reported resonance of the prismatic twin run ``a``
    (gap and motion resonances), the default grid against the grid with 25 more points across each
    (+-3 half-widths): ``worst`` relative change, ``checked`` peaks (tests/test_accuracy.py's rule:
    a peak is the refined curve's largest value within one half-width, above 10 % of the maximum;
    the default grid's height is its largest sample within one half-width of it)."""
    from swath_fe.analysis import analyse
    from swath_fe.mass import MassConfig

    res = [(r.omega, r.half_width) for r in a.resonances if a.omega[0] < r.omega < a.omega[-1]]
    res += [(r.omega, r.half_width) for r in a.motion_resonances]
    extra = np.concatenate([w + hw * np.linspace(-3, 3, 25) for w, hw in res])
    b = analyse(a.hull, replace(a.settings, omega=np.union1d(a.omega, extra)), MassConfig(z_g=-1.0))
    ra, rb = responses(a), responses(b)
    checked, worst, unsampled = 0, 0.0, 0
    for w, hw in res:
        for name in ra:
            if name in ("motion/pitch", "motion/yaw"):
                continue
            mb = np.abs(rb[name][0])
            peaks = [k for k in range(1, b.omega.size - 1) if abs(b.omega[k] - w) <= hw
                     and mb[k] >= mb[np.abs(b.omega - b.omega[k]) <= hw].max() and mb[k] >= 0.1 * mb.max()]
            for k in peaks:
                near = np.abs(a.omega - b.omega[k]) <= hw
                if not near.any():
                    unsampled += 1  # a peak the default grid has no sample on
                    continue
                checked += 1
                worst = max(worst, abs(np.abs(ra[name][0][near]).max() / mb[k] - 1.0))
    return {"worst": worst, "checked": checked, "unsampled": unsampled,
            "motion_resonances": sorted({(r.mode, r.model) for r in a.motion_resonances}),
            "min_q": min(r.q_factor for r in a.motion_resonances)}


SWATH4_REF = REFERENCE / "swath4_4x.json"


def swath4_against_4x():
    """(slow, minutes) The SWATH 4 default run on the reference's frequencies, and the 4x-panel
    reference (tests/reference/swath4_4x.py): (Analysis, {response: 4x value})."""
    import hashlib

    from swath_fe.analysis import analyse
    from swath_fe.config import load_example

    if not SWATH4_REF.exists():
        raise FileNotFoundError(f"{SWATH4_REF}: the 4x-panel SWATH 4 reference is missing: run "
                                ".venv/bin/python tests/reference/swath4_4x.py (about 5 CPU minutes)")
    doc = json.loads(SWATH4_REF.read_text())
    hull, settings, mass, cfg = load_example(ROOT / "examples" / "swath4.toml")
    digest = hashlib.sha256((ROOT / "examples" / cfg["hull"]["file"]).read_bytes()).hexdigest()
    if digest != doc["hull_sha256"]:
        raise ValueError(f"{SWATH4_REF}: hull_sha256 does not match the SWATH 4 hull: rerun tests/reference/swath4_4x.py")
    a = analyse(hull, replace(settings, omega=np.asarray(doc["omega"])), mass)
    return a, {name: _decode(v) for name, v in doc["responses"].items()}


def swath4_accuracy(a, ref) -> dict:
    """SWATH 4's default run against 4x panels at every reference frequency, every response:
    ``honesty`` / ``honesty_by_response`` max |x - x_4x| / (2 e + 0.5 % of max |x_4x|);
    ``worst`` / ``worst_by_response`` error with a floor of 10 % of the maximum; ``median_by_response``;
    ``estimate_over_actual_median`` (min, max over responses) the median ratio estimate / actual."""
    hon, err, med, ratio = {}, {}, {}, {}
    for name, (x, e) in responses(a).items():
        r = ref[name]
        top = np.abs(r).max()
        d = np.abs(x - r)
        hon[name] = float(np.max(d / (2 * e + 0.005 * top)))
        rel = d / np.maximum(np.abs(r), 0.1 * top)
        err[name], med[name] = float(np.max(rel)), float(np.median(rel))
        live = d > 1e-6 * top
        ratio[name] = float(np.median(e[live] / d[live])) if live.any() else np.inf
    finite = [v for v in ratio.values() if np.isfinite(v)]
    return {"honesty": max(hon.values()), "worst": max(err.values()), "honesty_by_response": hon,
            "worst_by_response": err, "median_by_response": med, "estimate_over_actual_min": min(finite),
            "estimate_over_actual_max": max(finite), "n_frequencies": int(a.omega.size)}


def swath4_grid_refinement() -> dict:
    """(slow, minutes) tests/test_accuracy.py::test_swath4_grid_refinement_keeps_every_resonance_peak:
    SWATH 4 at the defaults, every peak (local maximum of the refined curve above 10 % of the
    maximum) within +-3 half-widths of a gap or motion resonance, the default grid's largest sample
    within one half-width against the refined grid (25 more points across each resonance):
    ``worst`` relative change, ``worst_response``, ``checked`` peaks, ``unsampled`` peaks, and the
    strip roll resonance's ``roll_q``."""
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example

    hull, settings, mass, _ = load_example(ROOT / "examples" / "swath4.toml")
    a = analyse(hull, settings, mass)
    roll = next(r for r in a.motion_resonances if r.mode == "roll" and r.model == "strip")
    res = [(r.omega, r.half_width) for r in a.resonances if a.omega[0] < r.omega < a.omega[-1]]
    res += [(r.omega, r.half_width) for r in a.motion_resonances]
    extra = np.concatenate([w + hw * np.linspace(-3, 3, 25) for w, hw in res])
    b = analyse(hull, replace(settings, omega=np.union1d(a.omega, extra)), mass)
    ra, rb = responses(a), responses(b)
    checked, unsampled, worst = 0, 0, {}
    for w, hw in res:
        for name in ra:
            mb = np.abs(rb[name][0])
            peaks = [k for k in range(1, b.omega.size - 1) if abs(b.omega[k] - w) <= 3 * hw
                     and mb[k] >= mb[k - 1] and mb[k] >= mb[k + 1] and mb[k] >= 0.1 * mb.max()]
            for k in peaks:
                near = np.abs(a.omega - b.omega[k]) <= hw
                if not near.any():
                    unsampled += 1
                    continue
                checked += 1
                worst[name] = max(worst.get(name, 0.0), abs(np.abs(ra[name][0][near]).max() / mb[k] - 1.0))
    top = max(worst, key=worst.get)
    return {"worst": worst[top], "worst_response": top, "checked": checked, "unsampled": unsampled,
            "roll_q": roll.q_factor, "motion_resonances": sorted({(r.mode, r.model) for r in a.motion_resonances})}


# -- the error estimate: honest and useful (tests/test_error_estimate.py, slow; issue 25) ------------


#: the strip motions whose estimate is swath_fe.accuracy.moment_mode_errors (fore-aft moments in
#: beam seas), judged alone as well as pooled
MOMENT_MODES = ("motion/pitch", "motion/yaw")


def estimate_against(a, ref: dict, names) -> dict:
    """The error estimate of the run ``a`` against the reference ``ref`` ({response: (n_omega,)
    complex}), pooled over the responses ``names`` at every frequency of ``a``: errors relative to
    max(|H_ref|, 0.1 max |H_ref|) per response. ``honest`` the share of points where actual <=
    estimate, ``median_ratio`` the median estimate / actual, ``points``, ``honest_points``,
    ``median_actual``, ``worst_actual``, ``worst_estimate`` (fractions)."""
    got = responses(a)
    A, E = [], []
    for name in names:
        x, e = got[name]
        r = ref[name]
        den = np.maximum(np.abs(r), 0.1 * np.abs(r).max())
        A.append(np.abs(x - r) / den)
        E.append(e / den)
    A, E = np.concatenate(A), np.concatenate(E)
    ok = A <= E
    return {"honest": float(np.mean(ok)), "median_ratio": float(np.median(E / np.maximum(A, 1e-300))),
            "points": int(A.size), "honest_points": int(ok.sum()), "median_actual": float(np.median(A)),
            "worst_actual": float(A.max()), "worst_estimate": float(E.max())}


def estimate_groups(a, ref: dict) -> dict:
    """:func:`estimate_against` for ``every response``, ``loads, sway, heave, roll`` (all but pitch
    and yaw), ``motion/pitch`` and ``motion/yaw`` alone, and ``by_response`` (each alone)."""
    names = list(ref)
    rest = [n for n in names if n not in MOMENT_MODES]
    out = {"every response": estimate_against(a, ref, names), "loads, sway, heave, roll": estimate_against(a, ref, rest)}
    out.update({m: estimate_against(a, ref, [m]) for m in MOMENT_MODES})
    out["by_response"] = {n: estimate_against(a, ref, [n]) for n in names}
    return out


def short_strut_against_4x():
    """(slow, minutes) The short-strut SWATH (tests/helpers_short_strut.py) at its defaults on its
    judged frequencies (every k-th, at most 36, and all within three half-widths of a motion
    resonance: the selection of tests/reference/swath4_4x.py), and the same run with 4x panels
    there: (Analysis, {response: 4x value})."""
    from swath_fe.accuracy import judged_frequencies
    from swath_fe.analysis import analyse

    from helpers_short_strut import short_strut_case

    hull, settings, mass = short_strut_case()
    d = analyse(hull, settings, mass)
    idx = np.nonzero(judged_frequencies(d.omega, d.stations, d.resonances))[0]
    keep = set(idx[:: max(1, int(np.ceil(idx.size / 36)))].tolist())
    for r in d.motion_resonances:
        keep |= set(idx[np.abs(d.omega[idx] - r.omega) < 3 * r.half_width].tolist())
    omega = d.omega[sorted(keep)]
    a = analyse(hull, replace(settings, omega=omega), mass)
    fine = analyse(hull, replace(settings, n_panels=4 * settings.n_panels, omega=omega), mass)
    return a, {k: v for k, (v, _) in responses(fine).items()}


def error_estimate_honesty() -> dict:
    """(slow, minutes) tests/test_error_estimate.py::test_estimate_is_honest_and_useful_on_swath4_and_a_short_strut_swath:
    the strip error estimate at the defaults against the same run with 4x panels, on SWATH 4
    (tests/reference/swath4_4x.json, :func:`swath4_against_4x`) and on the short-strut SWATH
    (:func:`short_strut_against_4x`): {"SWATH 4": groups, "short-strut SWATH": groups}, each
    :func:`estimate_groups`."""
    return {"SWATH 4": estimate_groups(*swath4_against_4x()),
            "short-strut SWATH": estimate_groups(*short_strut_against_4x())}


# -- CalculiX on real models (slow: an analysis and ccx runs) --------------------------------------


def fe_segment(ccx: str, work: Path) -> dict:
    """(slow) examples/fe_segment.py end to end (tests/test_fe_end_to_end.py): a 6 m shell segment
    of SWATH 4's largest station under the 2D model's design wave, solved by ccx: its summary dict
    (``reaction_ratio``: support reactions / pressure resultant; ``rel_error_ccx_vs_2d``: the
    midspan section V2, V3, M against the 2D model)."""
    import sys

    sys.path.insert(0, str(ROOT / "examples"))
    import fe_segment as fs

    analysis = fs.run_analysis(ROOT / "examples" / "swath4.toml", n_frequencies=60)
    return fs.end_to_end(analysis, Path(work), length=6.0, ccx=ccx)


def box_unbalanced_reactions(ccx: str, work: Path) -> float:
    """tests/test_calculix.py's unbalanced closed box (wave-like pressure at two phases, nodal forces,
    a top-pressure case, a small case after a large one): the worst |ccx reaction + applied
    resultant| / |applied resultant| over the steps (the *DLOAD sign and OP=NEW; ccx prints 7
    digits)."""
    from test_calculix import run_ccx
    from test_exporters import TOP, box_mesh, make_case_set

    from swath_fe.loadcases import LoadCase, LoadCaseSet

    mesh, label = box_mesh(divisions=(8, 4, 4), thickness=0.01)
    base = make_case_set(mesh, label, phases=(0.0, 120.0), seed=3)
    top = (label == TOP).all(axis=1)
    small = LoadCase(name="top_small", definition={"type": "static", "pressure_Pa": 10.0},
                     face_pressure=np.where(top, 10.0, 0.0))
    cs = LoadCaseSet(mesh=mesh, cases=[*base.cases, small], reference_point=base.reference_point)
    reactions, _ = run_ccx(ccx, cs, Path(work), quad_element="S4")
    return max(float(np.linalg.norm(reactions[k] + c.equilibrium.residual_force)
                     / np.linalg.norm(c.equilibrium.residual_force)) for k, c in enumerate(cs.cases, start=1))


def xdmf_series(work: Path) -> dict:
    """tests/test_xdmf_vtk.py's phase series read back by VTK's vtkXdmfReader, the whole dataset
    integrated at every step: worst |int p dA - sum p A| and |-int p n dA - pressure resultant|
    relative to sum |p| A, the area's relative error, and the cell count over the mesh's."""
    import vtk
    from test_exporters import box_mesh, make_case_set
    from test_xdmf_vtk import _integrate, _n_cells

    import swath_fe.exporters as ex

    mesh, label = box_mesh(divisions=(6, 4, 4), thickness=0.008, n_tri_faces=2)
    case_set = make_case_set(mesh, label, phases=(0.0, 60.0, 120.0, 180.0, 240.0, 300.0))
    ex.get_exporter("meshio")().export(case_set, Path(work), basename="b")
    series = case_set.phase_series()["wave"]
    reader = vtk.vtkXdmfReader()
    reader.SetFileName(str(Path(work) / "b_wave.xdmf"))
    reader.UpdateInformation()
    times = list(reader.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS()))
    area = mesh.face_areas
    out = {"pressure": 0.0, "force": 0.0, "area": 0.0, "cells": 0.0, "steps": len(times),
           "times_match": float(times == [c.definition["phase_deg"] for c in series])}
    for t, case in zip(times, series):
        reader.UpdateTimeStep(t)
        data = reader.GetOutputDataObject(0)
        p_int, pn_int, a_int = _integrate(data)
        scale = float(np.abs(case.face_pressure) @ area)
        out["pressure"] = max(out["pressure"], abs(p_int - float(case.face_pressure @ area)) / scale)
        out["force"] = max(out["force"], float(np.abs(-pn_int - case.equilibrium.pressure_force).max()) / scale)
        out["area"] = max(out["area"], abs(a_int / area.sum() - 1))
        out["cells"] = max(out["cells"], _n_cells(data) / mesh.n_faces)
    return out


def bundled_unbalanced(analysis, cfg, ccx: str, work: Path) -> dict:
    """tests/test_bundled_fe.py's unbalanced variant of the bundled whole-ship deck (the design wave
    of the midpoint M at 1e8 N m, balance=False) solved by ccx: ``reaction`` |R| / |P| against the
    ``reported`` pre-balance residual of the manifest, and ``error`` |R + reported residual| / |P|."""
    import swath_fe.exporters as ex
    from deck_check import deck_loads, run_ccx
    from swath_fe.loadcases import build_load_cases, design_wave, read_target_mesh
    from swath_fe_plugins.calculix import read_ccx_reactions

    mesh = read_target_mesh(Path(cfg.path).parent / cfg.data["load_cases"]["target_mesh"])
    dw = design_wave(analysis, cut="crossdeck_midpoint", component="M", level=1.0e8)
    cs = build_load_cases(analysis, mesh, [dw], balance=False)
    ex.export(cs, Path(work), formats=["calculix"], basename="unbal")
    reactions = read_ccx_reactions(run_ccx(ccx, Path(work), "unbal"))
    steps, _ = deck_loads(Path(work) / "unbal.inp")
    case, st = cs.cases[0], steps[0]
    P = float(np.linalg.norm(st.pressure_force))
    res = np.asarray(case.equilibrium.to_dict()["residual_force"])
    return {"reaction": float(np.linalg.norm(reactions[1])) / P,
            "reported": case.definition["balance"]["pre_balance"]["force_relative"],
            "error": float(np.linalg.norm(reactions[1] + res)) / P, "cards": float(np.abs(st.force - res).max()) / P,
            "case": case.name, "pressure_resultant": P}
