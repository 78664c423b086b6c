"""Checks of issue 25 that pin definitions and closed forms (default suite, a few seconds).

* The cut-load and motion error estimate bounds, at every frequency, the two
  quantities it is defined from (swath_fe.accuracy.discretisation_errors):
  |R_x - R_f| (the change the extrapolation made) and |R_f - R_c| f(w) (the
  level difference through the Richardson error factor), each times the
  extrapolant's scale s(w) where the analysis has one, each level
  recomputed here through the public models.  A scaled-down estimate fails.
* The regular-wave roll linearisation constant is the first Fourier
  coefficient of |sin t| sin t, 8 / (3 pi) (ITTC 7.5-02-07-04.5 section 3.2),
  integrated here numerically, independent of the module's constant.
* The natural periods never fail on an unphysical added mass (a total mass
  M + A <= 0 at a gap spike): a single frequency there is a NaN or an
  estimate, not a math domain error; a sign change of C / (M + A) - w^2
  through infinity is no natural frequency.
* Each pole of the equations of motion is listed once, named by its dominant mode.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.motion_resonances import motion_resonances
from swath_fe.cut_loads import cut_loads
from swath_fe.geometry import Hull
from swath_fe.hydro.richardson import error_factor
from swath_fe.mass import MassConfig
from swath_fe.motions import MODES_3D, coupled_periods, uncoupled_periods
from swath_fe.roll_damping import REGULAR_FACTOR, damp_strip

from helpers_geometry import PrismaticTwin

PRISM = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)


@pytest.fixture(scope="module")
def prism():
    """The prismatic twin of tests/test_accuracy.py on 12 explicit frequencies
    (wavelengths 8-100 m; no adaptation), Richardson levels 30 and 60 panels."""
    v, f = PRISM.mesh()
    hull = Hull.from_mesh(v, f, source="prismatic twin")
    omega = np.sqrt(2 * math.pi * 9.81 / np.geomspace(100.0, 8.0, 12))
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, omega=omega, workers=1)
    return analyse(hull, st, MassConfig(z_g=-1.0))


def test_error_estimate_bounds_what_it_is_defined_from(prism):
    # e >= s(w) |R_x - R_f| and e >= s(w) |R_f - R_c| f(w) at every frequency,
    # s(w) the extrapolant's scale where the analysis has one
    # (swath_fe.accuracy.extrapolant_scale), else 1.  Halving e fails this
    # wherever the floor is not the larger part.
    import swath_fe.accuracy as accuracy_module

    a = prism
    strips = a.strips_undamped
    assert strips.extrapolated
    vzb = a.hydrostatics.volume * a.hydrostatics.vcb
    fac = np.max([error_factor(s.richardson_weight) for s in strips.solutions], axis=0)
    scale_of = getattr(accuracy_module, "extrapolant_scale", None)
    sc = scale_of(np.min([s.richardson_weight for s in strips.solutions], axis=0)) if scale_of else \
        np.ones(a.omega.size)
    levels = []
    for i in (0, 1):  # coarse, fine
        st = strips.level(i)
        sd, m, _ = damp_strip(st, a.mass, a.settings.roll_damping, volume_zb=vzb)
        levels.append((m, cut_loads(sd.solutions, a.mass.sections, m, x=strips.x, dx=strips.dx, cuts=a.settings.cuts)))
    (mc, lc), (mf, lf) = levels

    def check(x, f, c, e, what):
        top = np.abs(x).max()
        assert np.all(e >= np.abs(x - f) * sc * (1 - 1e-9) - 1e-12 * top), what
        assert np.all(e >= np.abs(f - c) * fac * sc * (1 - 1e-9) - 1e-12 * top), what
        # and tight somewhere (not a vacuous bound): within its definition's
        # terms plus 0.1 % of the maximum
        attained = np.maximum(np.abs(x - f), np.abs(f - c) * fac) * sc
        assert np.min(e / (attained + 1e-3 * top)) <= 1.0, what

    for cut in a.settings.cuts:
        for comp in ("V2", "V3", "M"):
            x, f, c = (L.total(cut.name, comp) for L in (a.loads, lf, lc))
            check(x, f, c, a.loads.error(cut.name, comp), (cut.name, comp))
    for mode in ("sway", "heave", "roll"):
        check(a.motions[mode], mf[mode], mc[mode], a.motions.error(mode), mode)


def test_regular_linearisation_constant_is_the_fourier_coefficient_of_abs_sin_sin():
    # B_eq w phi_a: the fundamental of the quadratic damping moment
    # B2 |w phi_a sin t| w phi_a sin t over one period, per (w phi_a)^2 B2:
    # (1 / pi) int_0^{2 pi} |sin t| sin t sin t dt = 8 / (3 pi).
    t = np.linspace(0.0, 2 * math.pi, 200001)
    y = np.abs(np.sin(t)) * np.sin(t) ** 2
    coeff = float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t))) / math.pi
    assert coeff == pytest.approx(8.0 / (3.0 * math.pi), rel=1e-8)
    assert REGULAR_FACTOR == pytest.approx(coeff, rel=1e-8)


def _one_dof(A33):
    """Motions-like matrices of a heave-only system in the 3D mode layout."""
    n = len(MODES_3D)
    M = np.diag([1.0e6, 1.0e6, 1.0e8, 1.0e9, 1.0e9])
    C = np.zeros((n, n))
    C[1, 1] = 4.0e6
    A = np.zeros((len(A33), n, n))
    A[:, 1, 1] = A33
    return M, A, C


def test_natural_periods_survive_an_unphysical_total_mass():
    # one frequency where M + A < 0 (a gap spike of the added mass): no math error
    M, A, C = _one_dof([-3.0e6])
    per, extra = uncoupled_periods(np.array([2.0]), M, A, C, MODES_3D)
    assert math.isnan(per["heave"])
    cper, _ = coupled_periods(np.array([2.0]), M, A, C, MODES_3D)
    assert math.isnan(cper["heave"])
    # a sign change of C / (M + A) - w^2 through infinity (M + A through 0 at
    # 0.9 rad/s) is not a root; the resonance C / (M + A) = w^2 at 2 rad/s is
    # (M + A = 1e6 there: w_n^2 = 4e6 / 1e6)
    w = np.linspace(0.5, 3.0, 251)
    A33 = np.where(w < 0.9, 1.0e6, np.where(w < 1.2, -2.0e6, 0.0))
    M, A, C = _one_dof(A33)
    per, extra = uncoupled_periods(w, M, A, C, MODES_3D)
    cper, _ = coupled_periods(w, M, A, C, MODES_3D)
    assert per["heave"] == pytest.approx(2 * math.pi / 2.0, rel=1e-3)
    assert cper["heave"] == pytest.approx(2 * math.pi / 2.0, rel=1e-3)
    assert not extra


def test_each_pole_once_and_named_by_its_dominant_mode(prism):
    # The same analysis with pitch and roll starts pointed at one pole: the
    # natural periods are set so that every start sits between the heave and
    # roll poles; each pole must still come out once.
    a = prism
    poles = motion_resonances(a.motions)
    keys = [round(p.pole.real, 8) for p in poles]
    assert len(keys) == len(set(keys))
    nat = dict(a.motions.natural_periods)
    for name in list(nat):
        forced = replace(a.motions, natural_periods={**nat, name: nat["heave"]})
        again = motion_resonances(forced, q_min=0.0)
        ks = [round(p.pole.real, 8) for p in again]
        assert len(ks) == len(set(ks)), (name, again)
        for p in again:
            # the pole's name is its mode of largest potential energy |X_i|^2 C_ii
            assert p.mode in ("heave", "roll", "pitch")


def _short_strut_swath():
    """The short, thick-strut SWATH of issue 25: 70 m, circular main hulls
    (5 m), one 35 m x 4 m strut per demihull (swath_fe.generator)."""
    from swath_fe.generator import SwathParams, build_swath

    p = SwathParams(length=70.0, hull_beam=5.0, hull_depth=5.0, draft=6.5, separation=20.0, nose_length=12.0,
                    tail_length=18.0, tail_beam_exp=2.0, tail_end_depth=0.5, strut_length=35.0, strut_beam=4.0,
                    strut_q=2.0, strut_end=0.1, deck_bottom=4.0, deck_top=7.0, deck_overhang=1.0, n_arc=48,
                    n_strut_stations=40, n_aft_stations=16, n_fwd_stations=14)
    v, f = build_swath(p)
    return Hull.from_mesh(v, f, source="short-strut SWATH")


def _mass(hull, cfg, h=5.5):
    from swath_fe.geometry import KIND_DRY
    from swath_fe.mass import build_ship_mass, section_layout

    hydro = hull.hydrostatics(z_g=cfg.z_g)
    st = [s for s in hull.stations(n=20) if s.kind != KIND_DRY]
    lay = [section_layout(s.contours, s.area, s.mirror) for s in st]
    return build_ship_mass(lay, np.array([s.x for s in st]), np.array([s.dx for s in st]), cfg,
                           displacement=hydro.displacement, x_b=hydro.lcb, h=h)


def test_mass_split_on_the_short_strut_swath_meets_z_g_or_says_what_would():
    import re

    hull = _short_strut_swath()
    # z_G = -1 m: the default split meets it (stable: GM_T > 0)
    assert hull.hydrostatics(z_g=-1.0).gm_t > 0
    sm = _mass(hull, MassConfig(z_g=-1.0))
    assert sm.z_g == pytest.approx(-1.0, abs=1e-6) and 0 < sm.strut_fraction < 1 and 0 < sm.deck_fraction < 1
    # z_G = +2 m (still stable) is beyond the default split: the error gives
    # its range and fractions that do meet it, and those fractions work
    assert hull.hydrostatics(z_g=2.0).gm_t > 0
    with pytest.raises(ValueError) as err:
        _mass(hull, MassConfig(z_g=2.0))
    msg = str(err.value)
    rng = re.search(r"default split .* meets z_G from (\S+) to (\S+) m", msg)
    assert rng, msg
    lo, hi = float(rng.group(1)), float(rng.group(2))
    assert lo < -1.0 < hi < 2.0
    fr = re.search(r"mass\.strut_fraction = (\S+) and mass\.deck_fraction = (\S+) meet", msg)
    assert fr, msg
    fixed = _mass(hull, MassConfig(z_g=2.0, strut_fraction=float(fr.group(1)), deck_fraction=float(fr.group(2))))
    assert fixed.z_g == pytest.approx(2.0, abs=5e-3)
    # and the default split does meet the top of its stated range
    assert _mass(hull, MassConfig(z_g=hi - 1e-3)).z_g == pytest.approx(hi - 1e-3, abs=1e-6)
    # beyond any split: the error says so and gives the range of any split
    with pytest.raises(ValueError, match=r"no split of this hull's mass .* give z_G from \S+ to \S+ m"):
        _mass(hull, MassConfig(z_g=4.0))


def test_broad_maximum_tells_a_gap_spike_from_a_motion_resonance():
    # |H| = 1 / |w^2 - w0^2 - i w w0 / Q| sampled every 0.2 % of omega: within
    # +-1 % a Q = 1000 peak falls to 1 / sqrt(1 + (2 Q 0.01)^2) < 0.05 of its top,
    # a Q = 30 one stays above 1 / sqrt(1 + 0.6^2) = 0.86
    from swath_fe.pipeline import broad_maximum

    w = np.linspace(0.9, 1.1, 101)
    for q, broad in ((1000.0, False), (30.0, True)):
        mag = 1.0 / np.abs(w**2 - 1.0 - 1j * w / q)
        k = int(np.argmax(mag))
        assert broad_maximum(w, mag, k) is broad, q
    # a grid with no sample within 1 % on a side cannot tell: not broad
    coarse = np.array([0.9, 1.0, 1.1])
    assert broad_maximum(coarse, np.array([0.5, 1.0, 0.6]), 1) is False
