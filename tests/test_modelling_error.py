"""The modelling error in the error budget (issue 25): strip against 3D in the run's outputs.

On a small twin (tests/helpers_cases.py; 600 3D panels):

* with ``[hydro] compare = true, compare_frequencies = "peak"`` the 3D
  frequencies lie within 0.7-1.12 times the wavelength of the strip peak of
  the midpoint M; summary.json's ``modelling_error`` (schema-valid) gives,
  per cut and component, the strip / 3D ratio of the peaks (the hydro3d
  peak table's) and at the design wave (checked here against both models
  solved at the design frequency, ``Analysis.at`` and ``Analysis3D.at``), and
  the design wave's model; the printed table and the report show them;
* without a 3D run the summary says the modelling error is unknown and
  gives the measured range.
"""

import json
import sys
from pathlib import Path

import jsonschema
import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

pytest.importorskip("capytaine")


def _case(tmp_path, extra=""):
    from helpers_cases import write_twin_stl
    from test_cli import make_case

    stl = write_twin_stl(tmp_path / "hull.stl")
    return make_case(tmp_path, stl, extra=extra)


def test_peak_check_gives_the_strip_3d_ratios_at_the_peak_and_the_design_wave(tmp_path):
    from swath_fe.cli import format_summary_table
    from swath_fe.config import load_config
    from swath_fe.conventions import wavelength
    from swath_fe.geometry import overall_beam
    from swath_fe.hydro3d.compare import PEAK_WINDOW, window_peak
    from swath_fe.pipeline import SUMMARY_SCHEMA_PATH, run

    cfg = _case(tmp_path, "\n[hydro]\npanels = 600\nn_frequencies = 4\ncompare = true\n"
                          "compare_frequencies = \"peak\"\n")
    res = run(load_config(cfg), tmp_path / "out", overrides={"workers": 1})
    doc = res.summary
    jsonschema.Draft202012Validator(json.loads(Path(SUMMARY_SCHEMA_PATH).read_text())).validate(doc)
    a, a3 = res.analysis, res.analysis_3d
    # the 3D frequencies: around the strip peak
    b = overall_beam(hull=a.hull)
    _, lam_peak = window_peak(wavelength(a.omega, a.settings.g) / b, a.loads.total("crossdeck_midpoint", "M"), 1.5, 10.0,
                        [(wavelength(r.omega + 10 * r.half_width, a.settings.g) / b,
                          wavelength(r.omega - 10 * r.half_width, a.settings.g) / b) for r in a.resonances])
    assert a3.omega.size == 4
    assert np.allclose([a3.lambda_over_b.min(), a3.lambda_over_b.max()],
                       [PEAK_WINDOW[0] * lam_peak, PEAK_WINDOW[1] * lam_peak], rtol=1e-9)
    me = doc["modelling_error"]
    assert me["measured"] is True and me["n_frequencies_3d"] == 4
    dw = me["design_wave"]
    assert dw["model"] == "strip" and (dw["cut"], dw["component"]) == ("crossdeck_midpoint", "M")
    peaks = {(r["location"], r["component"]): r for r in doc["hydro3d"]["peaks"]}
    s_at, d_at = a.at([dw["omega"]]).loads, a3.at([dw["omega"]]).loads
    assert len(me["loads"]) == 9
    assert [(r["location"], r["component"]) for r in me["loads"]][:3] == [("crossdeck_midpoint", c) for c in
                                                                          ("V2", "V3", "M")]
    for r in me["loads"]:
        want_peak = peaks[(r["location"], r["component"])]["ratio"]
        assert (r["ratio_at_peak"] is None) == (want_peak is None or not r["peak_in_range"])
        if r["ratio_at_peak"] is not None:
            assert r["ratio_at_peak"] == pytest.approx(want_peak, rel=1e-12)
            lo, hi = a3.lambda_over_b.min(), a3.lambda_over_b.max()
            assert lo < r["lambda_over_b_3d"] < hi and lo < r["strip_lambda_over_b"] < hi
        want = abs(s_at.total(r["location"], r["component"])[0]) / abs(d_at.total(r["location"], r["component"])[0])
        assert r["ratio_at_design_wave"] == pytest.approx(want, rel=1e-9)
    text = format_summary_table(doc)
    assert "design wave: M at crossdeck_midpoint" in text and "from the strip model" in text
    assert "modelling error (strip / 3D, capytaine at 4 frequencies" in text
    html = (tmp_path / "out" / "report.html").read_text()
    assert "Modelling error: strip theory against 3D" in html


def test_without_a_3d_run_the_modelling_error_is_unknown(tmp_path):
    from swath_fe.cli import format_summary_table
    from swath_fe.config import load_config
    from swath_fe.pipeline import run

    cfg = _case(tmp_path)
    doc = run(load_config(cfg), tmp_path / "out", overrides={"workers": 1}).summary
    me = doc["modelling_error"]
    assert me["measured"] is False and "unknown" in me["note"] and "SWATH 4 midpoint M 0.90" in me["note"]
    assert me["design_wave"]["model"] == "strip"
    assert "modelling error: the modelling error of the strip result is unknown" in format_summary_table(doc)


def test_bad_compare_frequencies_is_a_clear_error(tmp_path):
    from swath_fe.config import load_config

    cfg = _case(tmp_path, "\n[hydro]\ncompare = true\ncompare_frequencies = \"middle\"\n")
    with pytest.raises(ValueError, match=r"hydro\.compare_frequencies.*middle"):
        load_config(cfg)
