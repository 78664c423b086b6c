"""Natural periods: uncoupled heave against Table 4, coupled roots separately.

Reference: DTNSRDC 77-0061 (Curphey & Lee 1977), Table 4, "heave period"
T_H = 19.8 / 10.0 / 10.25 s for SWATH CVA / SWATH 1 / SWATH 4 (transcribed in
``shared/data/table4.json`` and copied into ``swath_fe.generator.TABLE4``).
The table's T_H is the uncoupled heave period 2 pi sqrt((m + A33) / (rho g
A_wp)) (table4.json notes): the example hulls match Table 4's displacement and
waterplane to 0.1 %, so the strip model's uncoupled heave period must be
within 5 % of T_H.  Measured at 40 stations / 60 panels (converged to 0.1 %:
80 stations or 90 panels move it by < 0.1 %): +1.6 %, +4.2 %, -2.2 %.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.config import load_example
from swath_fe.generator import TABLE4
from swath_fe.geometry import Hull
from swath_fe.mass import MassConfig

from helpers_geometry import PrismaticTwin

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
SHARED = Path("/work/shared/data/table4.json")


def _table4_heave_period(key):
    t = TABLE4[key]["heave_period"]
    if SHARED.is_file():  # the transcription the generator copies
        ships = json.loads(SHARED.read_text())["ships"]
        assert ships[TABLE4[key]["name"]]["heave_period"] == t
    return t


@pytest.mark.parametrize("key", ["swath_cva", "swath1", "swath4"])
def test_uncoupled_heave_period_matches_table4(key):
    t4 = _table4_heave_period(key)
    w_n = 2 * math.pi / t4
    # a few frequencies around Table 4's heave frequency are enough: the
    # root is found where C33 / (M33 + A33(w)) = w^2 on this grid
    omega = w_n * np.geomspace(0.8, 1.25, 7)
    hull, st, mc, cfg = load_example(EXAMPLES / f"{key}.toml", omega=omega, adapt=False, workers=1)
    assert st.n_stations == 40
    a = analyse(hull, st, mc)
    m = a.motions
    t = m.natural_periods["heave"]
    assert not any("heave natural period (uncoupled) outside" in n for n in m.notes)
    assert t == pytest.approx(t4, rel=0.05), (key, t, t4)
    # the definition: w_n^2 (M33 + A33(w_n)) = C33, with A33 interpolated
    wn = 2 * math.pi / t
    a33 = np.interp(wn, m.omega, m.added_mass[:, 1, 1])
    assert wn**2 * (m.mass_matrix[1, 1] + a33) == pytest.approx(m.restoring[1, 1], rel=2e-3)
    # restoring is the 3D waterplane's (strips at 40 stations: within 1 %)
    assert m.restoring[1, 1] == pytest.approx(a.settings.rho * a.settings.g * a.hydrostatics.waterplane_area, rel=0.01)
    assert math.isfinite(m.coupled_natural_periods["heave"])


def test_uncoupled_equals_coupled_heave_when_heave_decouples():
    # A prismatic, fore-aft symmetric twin: heave couples with nothing (no
    # pitch coupling by symmetry, none with sway-roll by port-starboard
    # symmetry), so the coupled heave root IS the uncoupled period; roll is
    # coupled with sway, and the two roll periods differ.
    tw = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=120)
    v, f = tw.mesh()
    hull = Hull.from_mesh(v, f, source="prismatic twin")
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_panels=40, omega=np.geomspace(0.3, 2.5, 40),
                          adapt=False, workers=1)
    a = analyse(hull, st, MassConfig(z_g=-1.0))
    for m in (a.motions, a.motions_2d):
        assert m.natural_periods["heave"] == pytest.approx(m.coupled_natural_periods["heave"], rel=1e-6)
        assert abs(m.natural_periods["roll"] / m.coupled_natural_periods["roll"] - 1) > 1e-3
    assert a.motions.natural_periods["heave"] == pytest.approx(a.motions_2d.natural_periods["heave"], rel=1e-9)
