"""Where each strip / 3D ratio of the modelling-error block was taken (issue 25, build 2).

``modelling_error_block`` labels each load's ratio "at the peak" only when
the strip peak over the whole diffraction range (1.5-10 overall beams) and
the 3D maximum both lie inside the 3D wavelengths; otherwise it gives the
ratio at the 3D frequency nearest the strip peak, with that wavelength, and
says the peak lies outside the 3D window.

The "3D" analysis here is the strip analysis itself sampled at a few of its
own grid frequencies (a stand-in with the attributes the block reads), so
the reference is exact: the ratio of a model to itself at one of its own
frequencies is 1, and the labels depend only on where the window lies
relative to the strip peak, which the test places.  No 3D solver runs.
"""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def strip():
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example
    from swath_fe.conventions import frequency_of_wavelength
    from swath_fe.hydro3d.compare import overall_beam

    hull, s, m, _ = load_example(ROOT / "examples" / "swath4.toml", omega=np.array([1.0]), adapt=False,
                                 workers=1, n_stations=12)
    b = overall_beam(hull=hull)
    # 1.6-9.5 overall beams, log-uniform: the diffraction range of the peak finders
    w = np.sort(frequency_of_wavelength(np.geomspace(1.6, 9.5, 28) * b, s.g))
    hull, s, m, _ = load_example(ROOT / "examples" / "swath4.toml", omega=w, adapt=False, workers=1, n_stations=12)
    return analyse(hull, s, m), b


class _Self3D:
    """The strip analysis at the grid points ``idx``, dressed as an Analysis3D."""

    def __init__(self, a, idx, b):
        idx = np.asarray(idx)
        self.omega = a.omega[idx]
        self.b_overall = b
        self.hydro = SimpleNamespace(backend="self", g=a.settings.g)
        self.seconds = 0.0
        self._a, self._idx = a, idx
        self.loads = SimpleNamespace(cuts=a.loads.cuts, total=lambda c, k: a.loads.total(c, k)[idx])
        self.motions = {m: a.motions[m][idx] for m in a.motions.modes}

    @property
    def lambda_over_b(self):
        from swath_fe.conventions import wavelength

        return wavelength(self.omega, self.hydro.g) / self.b_overall


def _peak_index(a, b, cut, comp):
    from swath_fe.conventions import wavelength
    from swath_fe.hydro3d.compare import PEAK_RANGE_MAX, gap_exclusions, window_peak

    lam = wavelength(a.omega, a.settings.g) / b
    _, lam_p = window_peak(lam, a.loads.total(cut, comp), 1.5, PEAK_RANGE_MAX, gap_exclusions(a, b))
    return int(np.argmin(np.abs(lam - lam_p))), lam_p, lam


def test_ratio_is_labelled_at_the_peak_only_when_the_peak_is_inside_the_window(strip):
    from swath_fe.cli import format_summary_table  # noqa: F401  (the printed table uses modelling_error_lines)
    from swath_fe.hydro3d.compare import modelling_error_block, modelling_error_lines, modelling_error_section

    a, b = strip
    cut, comp = "crossdeck_midpoint", "M"
    k, lam_p, lam = _peak_index(a, b, cut, comp)
    order = np.argsort(lam)  # grid indices by increasing wavelength
    pos = int(np.nonzero(order == k)[0][0])
    assert 3 <= pos <= lam.size - 4, "the midpoint M peak must be an interior maximum of this grid"

    # (1) a window around the peak: "at the peak"
    around = order[pos - 2: pos + 3]
    blk = modelling_error_block(a, _Self3D(a, around, b))
    row = next(r for r in blk["loads"] if (r["location"], r["component"]) == (cut, comp))
    assert row["ratio_taken"] == "peak" and row["peak_in_range"]
    assert row["strip_peak_lambda_over_b"] == pytest.approx(lam_p, rel=1e-12)
    # both "models" are the same curve; the 3D one is sampled at 5 of its points only
    # (its parabola through them), so the ratio is 1 to the parabola's accuracy
    assert row["ratio_at_peak"] == pytest.approx(1.0, abs=0.02)

    # (2) a window entirely on the short-wave side, its longest wave two grid
    # points below the peak: the strip's largest sample inside the window is
    # at the window's end, the peak outside it
    short = order[pos - 6: pos - 1]
    blk = modelling_error_block(a, _Self3D(a, short, b))
    row = next(r for r in blk["loads"] if (r["location"], r["component"]) == (cut, comp))
    assert row["ratio_taken"] == "nearest_3d" and not row["peak_in_range"] and row["ratio_at_peak"] is None
    # the nearest 3D frequency is the window's longest wave; there strip / "3D" = 1 (the same model,
    # Analysis.at at a grid frequency is the grid's value)
    from swath_fe.conventions import wavelength

    j = order[pos - 2]
    assert row["nearest_3d_lambda_over_b"] == pytest.approx(lam[j], rel=1e-12)
    assert row["nearest_3d_wavelength"] == pytest.approx(wavelength(a.omega[j], a.settings.g), rel=1e-12)
    assert row["ratio_nearest_3d"] == pytest.approx(1.0, rel=1e-6)
    # the printed table and the report say where
    text = "\n".join(modelling_error_lines(blk))
    assert f"{cut} {comp} peak outside the 3D window (strip peak at lambda/B {lam_p:.3g}); 1.000 at the nearest 3D " \
           f"frequency, lambda {row['nearest_3d_wavelength']:.1f} m" in text
    assert f"{cut} {comp} 1.000 at the peak" not in text
    title, html = modelling_error_section(blk)
    assert "peak outside the 3D window (strip peak at lambda/B" in html

    # (3) every load: "at the peak" exactly where its strip peak (whole range) lies inside the window
    for r in blk["loads"]:
        lo, hi = lam[short].min(), lam[short].max()
        lp = r["strip_peak_lambda_over_b"]
        if r["ratio_taken"] == "peak":
            assert lo < lp < hi, r
        else:
            assert lp is None or not (lo * 1.01 < lp < hi * 0.99), r


class _Shifted3D(_Self3D):
    """A stand-in "3D" whose curves are the strip model's stretched in
    wavelength: its value at lambda is the strip value at ``stretch`` lambda
    (Analysis.at, exact), so its peak lies at 1 / ``stretch`` of the strip's,
    as the 3D peaks do on the project's hulls (docs/guide/strip_vs_3d.md:
    the strip peak at a 14-30 % longer wavelength)."""

    def __init__(self, a, lam_over_b, b, stretch):
        from swath_fe.conventions import frequency_of_wavelength

        g = a.settings.g
        self.omega = np.sort(frequency_of_wavelength(np.asarray(lam_over_b) * b, g))
        self.b_overall = b
        self.hydro = SimpleNamespace(backend="self", g=g)
        self.seconds = 0.0
        r = a.at(frequency_of_wavelength(stretch * self.lambda_over_b * b, g))
        self.loads = SimpleNamespace(cuts=a.loads.cuts, total=r.loads.total)
        self.motions = {m: r.motions[m] for m in r.motions.modes}


def test_a_3d_peak_inside_the_window_does_not_make_a_strip_peak_outside_it_at_the_peak(strip):
    # The case the label was wrong in: the 3D peak inside the window, the strip
    # peak beyond its long-wave end, with a strip grid sample more than 1 % inside
    # that end (so the window's largest strip sample looked like an interior peak).
    from swath_fe.conventions import wavelength
    from swath_fe.hydro3d.compare import modelling_error_block, modelling_error_lines

    a, b = strip
    cut, comp = "crossdeck_midpoint", "M"
    k, lam_p, lam = _peak_index(a, b, cut, comp)
    below = lam[lam < lam_p].max()  # the strip sample just short of the peak
    hi = 1.025 * below
    assert below < hi / 1.01 and hi < 0.99 * lam_p, (below, hi, lam_p)
    stretch = 1.2
    fake = _Shifted3D(a, np.geomspace(0.7 * lam_p, hi, 5), b, stretch)
    assert fake.lambda_over_b.min() < lam_p / stretch < fake.lambda_over_b.max()  # the "3D" peak is inside
    blk = modelling_error_block(a, fake)
    row = next(r for r in blk["loads"] if (r["location"], r["component"]) == (cut, comp))
    assert row["ratio_taken"] == "nearest_3d" and row["ratio_at_peak"] is None
    j = int(np.argmax(fake.lambda_over_b))  # the 3D frequency nearest the strip peak: the window's end
    assert row["nearest_3d_lambda_over_b"] == pytest.approx(fake.lambda_over_b[j], rel=1e-12)
    want = abs(a.at([fake.omega[j]]).loads.total(cut, comp)[0]) / abs(fake.loads.total(cut, comp)[j])
    assert row["ratio_nearest_3d"] == pytest.approx(want, rel=1e-9)
    assert want != pytest.approx(1.0, abs=1e-3)  # the two curves differ there
    text = "\n".join(modelling_error_lines(blk))
    assert f"{cut} {comp} peak outside the 3D window" in text
    assert f"{cut} {comp} {row['ratio_nearest_3d']:.3f} at the nearest 3D frequency" not in text  # the label first
    lam_j = wavelength(fake.omega[j], a.settings.g)
    assert f"at the nearest 3D frequency, lambda {lam_j:.1f} m" in text
