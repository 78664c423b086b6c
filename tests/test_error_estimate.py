"""The strip result's discretisation-error estimate: honest AND useful (issue 25).

The estimate of the Richardson-extrapolated result (swath_fe.analysis.discretisation_errors)
is e = s(w) e_f + ERROR_FLOOR max |R_x|: e_f = max(|R_f - R_c| f(w), |R_x - R_f|)
is the fine level's error estimate, s = EXTRAPOLANT_ERROR_SCALE (0.2) where the
two levels are asymptotic (blend weight w = 1) and 1 where the result is the
fine level, and the floor 1e-4 of the response's largest value.

* Definition (default suite): e against the levels' own responses, recomputed
  here from ``strips_undamped.level(i)`` through the public damping and cut
  functions: e >= 0.2 max(|R_f - R_c| / 3, |R_x - R_f|) + 1e-4 max |R_x|
  everywhere, with equality where w = 1 (which kills a mutant that scales
  the estimate).
* Honest and useful (slow): against the same runs with 4x panels, on SWATH 4
  (tests/reference/swath4_4x.json) and on the short-strut SWATH built here
  (tests/helpers_short_strut.py), at every judged frequency (wavelengths above
  1.7 overall beams, 3 % from the gap resonances; the motion resonances
  included) and for every cut load and the sway, heave and roll: the actual
  error is at or below e at >= 99 % of the points, and the median of
  e / actual is <= 4.  Pitch and yaw are judged and printed but not asserted
  (NOT_ASSERTED: no two-level estimate bounds them on the short-strut SWATH).
"""

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from swath_fe.analysis import ERROR_FLOOR, EXTRAPOLANT_ERROR_SCALE, analyse, judged_frequencies
from swath_fe.conventions import COMPONENTS, STANDARD_CUTS
from swath_fe.cut_loads import cut_loads
from swath_fe.roll_damping import damp_strip

ROOT = Path(__file__).resolve().parents[1]
SWATH4_REF = ROOT / "tests" / "reference" / "swath4_4x.json"


def _responses(a):
    """name -> (value (n,) complex, estimate (n,) float) of every cut load and motion."""
    out = {f"{c}/{k}": (a.loads.total(c, k), a.loads.error(c, k)) for c in STANDARD_CUTS for k in COMPONENTS}
    out.update({f"motion/{m}": (a.motions[m], a.motions.error(m)) for m in a.motions.modes})
    return out


def _level_responses(a, i):
    """The responses of panel level i (0 coarse, 1 fine) through the analysis' own models."""
    h = a.hydrostatics
    st = a.strips_undamped.level(i)
    sd, m, _ = damp_strip(st, a.mass, a.settings.roll_damping, volume_zb=h.volume * h.vcb)
    ld = cut_loads(sd.solutions, a.mass.sections, m, x=st.x, dx=st.dx, cuts=a.settings.cuts)
    out = {f"{c}/{k}": ld.total(c, k) for c in STANDARD_CUTS for k in COMPONENTS}
    out.update({f"motion/{mm}": m[mm] for mm in m.modes})
    return out


def test_estimate_is_its_definition_against_the_levels():
    from swath_fe.config import load_example

    hull, s, m, _ = load_example(ROOT / "examples" / "swath4.toml", omega=np.linspace(0.4, 1.0, 7), adapt=False,
                                 workers=1, n_stations=12)
    a = analyse(hull, s, m)
    coarse, fine = _level_responses(a, 0), _level_responses(a, 1)
    w = np.min([sol.richardson_weight for sol in a.strips_undamped.solutions], axis=0)
    assert np.any(w >= 1.0)
    # the floor's scale: the largest |R_x| over the wavelengths above 1.7 overall beams
    from swath_fe.geometry import overall_beam

    long_ = a.wavelength > 1.7 * overall_beam(a.stations)
    assert long_.all()  # on these frequencies; see test_floor_ignores_the_short_waves
    for name, (x, e) in _responses(a).items():
        floor = 1e-4 * np.abs(x[long_]).max()
        # the constants written out: 0.2 times the fine level's estimate (the larger of
        # the Richardson term |R_f - R_c| / 3 and the change |R_x - R_f| the extrapolation made)
        base = 0.2 * np.maximum(np.abs(fine[name] - coarse[name]) / 3.0, np.abs(x - fine[name])) + floor
        assert np.all(e >= base * (1 - 1e-9)), name
        asym = w >= 1.0
        assert np.allclose(e[asym], base[asym], rtol=1e-9, atol=1e-12 * floor), name
    assert (EXTRAPOLANT_ERROR_SCALE, ERROR_FLOOR) == (0.2, 1e-4)


#: Pitch and yaw in beam seas are fore-aft cancellations (on SWATH 4 the sum of
#: |x f2| dx is about 250 times the yaw moment): their panel levels are not
#: in the asymptotic range at the default panelling, so their level difference
#: does not bound their error.  On the short-strut SWATH the yaw error (2.7 % at
#: worst) is a median 2 times the whole level difference |R_x - R_f|, so no
#: factor on it is honest there; they are judged and printed, not asserted.
NOT_ASSERTED = ("motion/pitch", "motion/yaw")


def test_floor_ignores_the_short_waves():
    # A grid reaching below 1.7 overall beams (SWATH 4: 48 m): the floor's
    # scale is the response's largest value above that wavelength only, so
    # a short-wave spike (an ideal-flow gap resonance can make the yaw 300
    # times its long-wave maximum) does not set it.
    from swath_fe.geometry import overall_beam
    from swath_fe.config import load_example
    from swath_fe.conventions import frequency_of_wavelength

    hull, s, m, _ = load_example(ROOT / "examples" / "swath4.toml", omega=frequency_of_wavelength(
        np.array([30.0, 40.0, 90.0, 150.0]), 9.81), adapt=False, workers=1, n_stations=12)
    a = analyse(hull, s, m)
    coarse, fine = _level_responses(a, 0), _level_responses(a, 1)
    long_ = a.wavelength > 1.7 * overall_beam(a.stations)
    assert 0 < long_.sum() < long_.size
    w = np.min([sol.richardson_weight for sol in a.strips_undamped.solutions], axis=0)
    for name, (x, e) in _responses(a).items():
        ef = np.maximum(np.abs(fine[name] - coarse[name]) / 3.0, np.abs(x - fine[name]))
        want = (0.2 * w + 1 - w) * ef + 1e-4 * np.abs(x[long_]).max()
        assert np.allclose(e, want, rtol=1e-6, atol=0), name


def _judge(a, ref, skip=()):
    """(actual, estimate) relative to max(|H_4x|, 0.1 max |H_4x|), pooled over every response but ``skip``."""
    A, E = [], []
    for name, (x, e) in _responses(a).items():
        if name in skip:
            continue
        r = ref[name]
        den = np.maximum(np.abs(r), 0.1 * np.abs(r).max())
        A.append(np.abs(x - r) / den)
        E.append(e / den)
    return np.concatenate(A), np.concatenate(E)


def _figures(label, A, E):
    honest = float(np.mean(A <= E))
    useful = float(np.median(E / np.maximum(A, 1e-300)))
    print(f"{label}: {A.size} judged points; actual <= estimate at {honest:.1%}; median estimate / actual "
          f"{useful:.2f}; median actual {np.median(A):.2e}, worst actual {A.max():.2%}, worst estimate {E.max():.2%}")
    return honest, useful


@pytest.mark.slow
def test_estimate_is_honest_and_useful_on_swath4_and_a_short_strut_swath():
    import hashlib

    from swath_fe.config import load_example

    from helpers_short_strut import short_strut_case

    # SWATH 4 against its stored 4x-panel run (tests/reference/swath4_4x.py)
    doc = json.loads(SWATH4_REF.read_text())
    hull, settings, mass, cfg = load_example(ROOT / "examples" / "swath4.toml")
    assert hashlib.sha256((ROOT / "examples" / cfg["hull"]["file"]).read_bytes()).hexdigest() == doc["hull_sha256"]
    a = analyse(hull, replace(settings, omega=np.asarray(doc["omega"])), mass)
    ref = {k: np.asarray(v["real"]) + 1j * np.asarray(v["imag"]) for k, v in doc["responses"].items()}
    _figures("SWATH 4, every response", *_judge(a, ref))
    for name in NOT_ASSERTED:
        _figures(f"SWATH 4, {name}", *_judge(a, {name: ref[name]}, skip=set(ref) - {name}))
    h4, u4 = _figures("SWATH 4, loads, sway, heave, roll", *_judge(a, ref, NOT_ASSERTED))

    # the short-strut SWATH: its default run, then 4x panels on its judged
    # frequencies (every k-th, at most 36, and all within three half-widths of
    # a motion resonance: the selection of tests/reference/swath4_4x.py)
    hull, settings, mass = short_strut_case()
    d = analyse(hull, settings, mass)
    idx = np.nonzero(judged_frequencies(d.omega, d.stations, d.resonances))[0]
    keep = set(idx[:: max(1, int(np.ceil(idx.size / 36)))].tolist())
    for r in d.motion_resonances:
        keep |= set(idx[np.abs(d.omega[idx] - r.omega) < 3 * r.half_width].tolist())
    omega = d.omega[sorted(keep)]
    a = analyse(hull, replace(settings, omega=omega), mass)
    fine = analyse(hull, replace(settings, n_panels=4 * settings.n_panels, omega=omega), mass)
    ref = {k: v for k, (v, _) in _responses(fine).items()}
    _figures("short-strut SWATH, every response", *_judge(a, ref))
    for name in NOT_ASSERTED:
        _figures(f"short-strut SWATH, {name}", *_judge(a, {name: ref[name]}, skip=set(ref) - {name}))
    hs, us = _figures("short-strut SWATH, loads, sway, heave, roll", *_judge(a, ref, NOT_ASSERTED))
    assert h4 >= 0.99 and hs >= 0.99, (h4, hs)
    assert u4 <= 4.0 and us <= 4.0, (u4, us)
