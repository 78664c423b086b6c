"""Fast unit tests of swath_fe.curphey_lee_scales (no hydrodynamic analysis is run)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from swath_fe import curphey_lee_scales as rs
from swath_fe.geometry import demihull_max_beam, overall_beam

LT = 1016.047  # kg per long ton
FT = 0.3048


def cva_reference():
    """Table 4 SWATH CVA, converted to SI as in examples/swath_cva.toml."""
    return {
        "length_overall": 850 * FT, "length_waterline": 751 * FT, "draft": 69.5 * FT,
        "displacement": 101000 * LT, "waterplane_area": 23660 * FT**2,
        "demihull_projected_side_area": 53250 * FT**2, "neutral_axis_height": 68.2 * FT,
        "heave_period": 19.8,
    }


def test_moment_arm_and_weight():
    assert rs.moment_arm(8.0, 3.0) == pytest.approx(7.0)
    assert rs.ship_weight(1000.0, g=9.81) == pytest.approx(9810.0)


def test_scales_dimensions_and_values():
    w, L = 2.0e7, 100.0
    assert rs.left_scale("M", w, L) == pytest.approx(w)            # N m per m of A
    assert rs.left_scale("V2", w, L) == pytest.approx(w / L)       # N per m of A
    assert rs.left_scale("V3", w, L, amplitude=2.0) == pytest.approx(2 * w / L)
    kw = dict(side_area=500.0, waterplane_area=200.0, d=10.0, rho=1000.0, g=10.0)
    assert rs.right_scale("M", **kw) == pytest.approx(1e4 * 500 * 10)
    assert rs.right_scale("V2", **kw) == pytest.approx(1e4 * 500)
    assert rs.right_scale("V3", **kw) == pytest.approx(1e4 * 200)
    with pytest.raises(ValueError):
        rs.left_scale("X", w, L)


def test_report_tick_pairs_swath_cva():
    """The report's twin-axis tick pairs (Figs. 2, 4, 7) for SWATH CVA, to 1 %.

    Fig. 2: left 2.0 <-> right 1.296; Fig. 4: left 20 <-> right 1.570;
    Fig. 7: left 10 <-> right 1.767 -- with L = length overall, d = H/2 + h,
    A_p per demihull and A_w of both struts.  (The report's rho g is ~0.5 %
    below 1025 x 9.81, hence the tolerance.)
    """
    s = rs.ReportScales.from_reference(cva_reference())
    assert 2.0 * s.right_over_left("M") == pytest.approx(1.296, rel=0.01)
    assert 20.0 * s.right_over_left("V2") == pytest.approx(1.570, rel=0.01)
    assert 10.0 * s.right_over_left("V3") == pytest.approx(1.767, rel=0.01)
    lwl = rs.ReportScales.from_reference(cva_reference(), convention="waterline")
    assert 20.0 * lwl.right_over_left("V2") > 1.1 * 1.570  # the LWL would not match
    with pytest.raises(ValueError):
        rs.report_length(cva_reference(), "beam")


def test_motion_nondim():
    w = np.array([0.5, 1.0])
    K = w**2 / 9.81
    np.testing.assert_allclose(rs.wave_number(w), K)
    np.testing.assert_allclose(rs.roll_nondim(K * 2.0, w), [2.0, 2.0])
    np.testing.assert_allclose(rs.heave_nondim(np.array([1 + 1j])), [1 + 1j])


def test_geometry_helpers():
    c = np.array([[8.0, 0.0], [8.0, -5.0], [12.0, -6.0], [14.0, 0.0]])
    st = SimpleNamespace(contours=(c,), mirror=True)
    # B_m of a twin = hull separation (2 x 11 m) + demihull beam (6 m), theory.md section 6
    assert overall_beam([st]) == pytest.approx(28.0)
    assert demihull_max_beam([st]) == pytest.approx(6.0)
    assert rs.section_draft([st]) == pytest.approx(6.0)
    mono = SimpleNamespace(contours=(c,), mirror=False)
    assert overall_beam([mono]) == pytest.approx(6.0)
    # an unmirrored station with both demihulls: the breadth of its contours together
    # (y from -14 to 14), not of one contour (the removed curphey_lee_scales.overall_beam
    # gave 6 m here)
    both = SimpleNamespace(contours=(c, c * np.array([-1.0, 1.0])), mirror=False)
    assert overall_beam([both]) == pytest.approx(28.0)
    assert demihull_max_beam([both]) == pytest.approx(6.0)
    with pytest.raises(TypeError, match="exactly one"):
        overall_beam()


def test_resonance_mask_and_peak():
    w = np.linspace(0.5, 1.5, 201)
    broad = 1.0 / ((w - 1.2) ** 2 + 0.05**2)
    spike_w = 0.8
    r = SimpleNamespace(omega=spike_w, q_factor=1e4)  # half width 4e-5 rad/s
    h = broad.copy()
    i_spike = int(np.argmin(np.abs(w - spike_w)))
    w[i_spike] = spike_w
    h[i_spike] = 1e9
    mask = rs.resonance_mask(w, [r], n_widths=5)
    assert mask[i_spike] and mask.sum() == 1
    i = rs.diffraction_peak(w, h, [r])
    assert w[i] == pytest.approx(1.2)
    # An isolated one-point spike is skipped even when no resonance names it
    # (a near-trapped mode of another station); the raw maximum is the spike.
    assert int(np.argmax(h)) == i_spike
    assert w[rs.diffraction_peak(w, h)] == pytest.approx(1.2)
    r2 = SimpleNamespace(omega=1.0, half_width=0.1, q_factor=5.0)
    assert rs.resonance_mask(np.array([1.4, 1.5, 1.6]), [r2], n_widths=5).tolist() == [True, True, False]


def _fake_analysis():
    """A tiny stand-in for Analysis with analytic loads: M = d V2 exactly, V3 = V2 / 10."""
    g = 9.81
    b_m = 30.0  # the overall beam of the contour below (theory.md section 6)
    lam = np.geomspace(2, 60, 120) * b_m
    w = np.sqrt(2 * np.pi * g / lam)[::-1]
    lob = 2 * np.pi * g / w**2 / b_m
    v2 = 1e6 / (1 + ((lob - 20.0) / 3.0) ** 2)
    contour = np.array([[10.0, 0.0], [10.0, -8.0], [15.0, -8.0], [15.0, 0.0]])
    st = SimpleNamespace(contours=(contour,), mirror=True)
    h = 6.0
    d = 8.0 / 2 + h

    class Loads:
        def __init__(self, scale):
            self.s = scale

        def by_source(self, cut, comp):
            base = {"V2": v2, "M": d * v2, "V3": v2 / 10}[comp] * self.s
            return {"incident": 0.2 * base, "diffracted": 0.7 * base, "sway": 0 * base,
                    "heave": 0.1 * base, "roll": 0 * base}

        def total(self, cut, comp):
            return sum(self.by_source(cut, comp).values())

    mot = SimpleNamespace(natural_periods={"heave": 9.0, "roll": 20.0})
    return SimpleNamespace(
        settings=SimpleNamespace(g=g, rho=1025.0, neutral_axis_height=h), omega=w, b_m=b_m, stations=(st,),
        resonances=(SimpleNamespace(omega=float(np.sqrt(2 * np.pi * g / (20.0 * b_m))), q_factor=1e3,
                                    symmetry="even"),),
        loads=Loads(1.0), loads_2d=Loads(1.0), motions=mot, motions_2d=mot,
    )


def test_closing_metrics_on_synthetic_analysis():
    a = _fake_analysis()
    m = rs.closing_metrics(a, reference={"heave_period": 10.0})
    assert m["d_half_draft_plus_h"] == pytest.approx(10.0)
    assert m["b_overall"] == pytest.approx(30.0) and m["b_m"] == pytest.approx(30.0)
    assert m["b_demihull"] == pytest.approx(5.0)
    # the peak at lambda/B_m = 20 lies at the (fake) resonance: the closing
    # metrics skip 3 % of frequency around it (6 % in wavelength), so the
    # peak is found at the edge of that band
    assert m["peak_M_lambda_over_bm"] == pytest.approx(20.0, rel=0.08)
    assert m["M_over_V2_over_d"] == pytest.approx(1.0)
    assert m["V2_over_V3_at_M_peak"] == pytest.approx(10.0)
    assert m["heave_share_of_M_at_peak"] == pytest.approx(0.1)
    assert m["heave_period_table4"] == 10.0
    assert m["roll_lambda_over_bm"] == pytest.approx(9.81 * 400 / (2 * math.pi) / 30.0)
    assert math.isnan(rs.closing_metrics(a)["heave_period_table4"])


def test_running_median_is_scipy_medfilt():
    # diffraction_peak's spike filter: the same values as scipy.signal.medfilt
    # (zero-padded ends), which it no longer imports
    import warnings

    from scipy.signal import medfilt

    from swath_fe.curphey_lee_scales import running_median

    rng = np.random.default_rng(3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # medfilt warns when the kernel exceeds the data
        for n in (1, 2, 4, 5, 6, 31, 197):
            x = rng.random(n) * 10.0
            for width in (1, 3, 5):
                np.testing.assert_array_equal(running_median(x, width), medfilt(x, width))
    with pytest.raises(ValueError, match="odd"):
        running_median(np.ones(4), 4)
