"""Viscous heave and pitch damping (the vertical cross-flow drag of swath_fe.roll_damping).

* The regular-wave linearisation against an independent scalar solve of the
  closed form: for a section symmetric about its centreplane heave does not
  couple with sway and roll, so |xi3| = A |F3| / |Z33 - i w beta J| with
  beta = (1/4) rho C_D (8 / (3 pi)) w |xi3| A, J = oint |n3|^3 dl (the
  work-equivalent linearisation of |v| v, ITTC 7.5-02-07-04.5 section 3.2),
  solved here with scipy's brentq and the constants written out as numbers.
* The stochastic linearisation converges on the vertical velocity's standard
  deviation, and a higher sea state damps more.
* The strip model (one element per station, local heave xi3 - x xi5, so pitch
  is damped too) and the 3D form (one element per panel,
  swath_fe.hydro3d.analysis3d.vertical_drag_shape) are the same model: on the
  strip backend's panels they give the same damping matrix, motions and cut
  loads (SWATH 4, 12 stations).
* The damped sections keep the free-body cuts in balance.
* Bad input is a clear error.
"""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from swath_fe.cut_loads import cut_loads
from swath_fe.hydro import Section
from swath_fe.hydro.shapes import circle_strut
from swath_fe.hydro.strips import solve_stations
from swath_fe.mass import MassConfig, build_ship_mass, section_layout
from swath_fe.motions import solve_2d
from swath_fe.roll_damping import HEAVE, RollDampingConfig, damp_2d, damp_strip, roll_damping_column
from swath_fe.statistics import PiersonMoskowitz

RHO, G = 1025.0, 9.81
L = 30.0
ROOT = Path(__file__).resolve().parents[1]
VERTICAL_ONLY = dict(linear_fraction=0.0, drag_coefficient=0.0)


def _setup(omega, n_st=1):
    c = circle_strut()
    sec = Section(c, mirror=True, n_panels=60)
    x = np.linspace(-L / 2 + L / (2 * n_st), L / 2 - L / (2 * n_st), n_st)
    dx = np.full(n_st, L / n_st)
    strips = solve_stations([sec] * n_st, x, dx, omega, workers=1)
    lay = [section_layout([c], sec.area, True)] * n_st
    ship = build_ship_mass(lay, x, dx, MassConfig(z_g=0.5), displacement=RHO * sec.area * L, x_b=0.0, h=3.0)
    return strips, ship


@pytest.fixture(scope="module")
def heave_grid():
    """Frequencies across the 2D heave resonance of the benchmark twin section."""
    strips, ship = _setup(np.geomspace(0.3, 2.0, 30))
    m0 = solve_2d(strips.solutions[0], ship.sections[0], length=L)
    wn = 2 * math.pi / m0.coupled_natural_periods["heave"]
    w = np.unique(np.concatenate([np.geomspace(0.6 * wn, 1.5 * wn, 24), wn * (1 + np.linspace(-0.02, 0.02, 9))]))
    strips, ship = _setup(w)
    return strips, ship, wn


def test_regular_heave_linearisation_is_the_closed_form(heave_grid):
    strips, ship, wn = heave_grid
    sol, sm = strips.solutions[0], ship.sections[0]
    amp = 1.5
    cfg = RollDampingConfig(**VERTICAL_ONLY, heave_pitch_drag_coefficient=1.2, reference_amplitude=amp)
    _, mot, lin = damp_2d(sol, sm, cfg, length=L)
    assert lin.vertical is not None and lin.vertical.residual < 1e-6
    m0 = solve_2d(sol, sm, length=L)  # undamped: its impedance (Motions' matrices are times L)
    J = L * roll_damping_column(sol, HEAVE)[:, 1]
    k = 0.25 * RHO * 1.2 * 0.8488263631567751  # (1/4) rho C_D 8 / (3 pi)
    rel = []
    for i, w in enumerate(sol.omega):
        z33 = -w**2 * (m0.mass_matrix[1, 1] + m0.added_mass[i, 1, 1]) - 1j * w * m0.damping[i, 1, 1] \
            + m0.restoring[1, 1]
        f3 = abs(m0.excitation[i, 1])

        def g(a):
            return a - amp * f3 / abs(z33 - 1j * w * (k * w * a) * J[i])

        a = brentq(g, 0.0, amp * f3 / abs(z33) * 1.01, xtol=1e-14, rtol=1e-12)
        rel.append(abs(amp * abs(mot["heave"][i]) - a) / a)
    assert max(rel) < 1e-5, max(rel)
    # and the damping did something where it should: the heave peak at
    # least 20 % below potential flow's at the resonance
    assert np.abs(mot["heave"]).max() < 0.8 * np.abs(m0["heave"]).max()
    # roll and sway untouched (they do not couple with heave on this section)
    assert np.allclose(mot.rao[:, [0, 2]], m0.rao[:, [0, 2]], rtol=1e-9, atol=1e-12)


def test_stochastic_vertical_linearisation_converges_and_higher_seas_damp_more(heave_grid):
    strips, ship, wn = heave_grid
    cfg = RollDampingConfig(**VERTICAL_ONLY, heave_pitch_drag_coefficient=1.0)
    sig, peak = [], []
    for hs in (1.0, 4.0):
        S = PiersonMoskowitz(hs)(strips.omega)
        damped, mot, lin = damp_strip(strips, ship, cfg, spectrum_values=S)
        v = lin.vertical
        assert v.residual < 1e-6
        # the std it was linearised on is the damped motions' own (one station at x = 0: the heave)
        s = math.sqrt(np.trapezoid((strips.omega * np.abs(mot["heave"])) ** 2 * S, strips.omega))
        assert s == pytest.approx(float(v.velocity[0, 0]), rel=1e-5)
        assert np.allclose(v.beta, 0.25 * RHO * 1.0 * math.sqrt(8 / math.pi) * s, rtol=1e-5)
        sig.append(s)
        peak.append(np.abs(mot["heave"]).max())
    assert sig[1] > sig[0] and peak[1] < peak[0]


def test_pitch_is_damped_by_the_stations_local_heave():
    # Four stations along a 30 m prismatic twin: the linearisation's velocity
    # at each station is w A |xi3 - x xi5| of the damped motions, and a
    # pure-pitch check: the damping added to B55 is sum beta_i x_i^2 dx_i J_i.
    w = np.geomspace(0.5, 1.5, 12)
    strips, ship = _setup(w, n_st=4)
    cfg = RollDampingConfig(**VERTICAL_ONLY, heave_pitch_drag_coefficient=1.0)
    _, mot, lin = damp_strip(strips, ship, cfg)
    v = lin.vertical
    x = np.asarray(strips.x)
    h = mot["heave"][None, :] - x[:, None] * mot["pitch"][None, :]  # (n_st, n_omega)
    assert np.allclose(v.velocity, w[None, :] * 1.0 * np.abs(h), rtol=1e-5)
    _, mot0, _ = damp_strip(strips, ship, RollDampingConfig(**VERTICAL_ONLY, heave_pitch_drag_coefficient=0.0))
    J = roll_damping_column(strips.solutions[0], HEAVE)[:, 1]
    dB55 = mot.damping[:, 3, 3] - mot0.damping[:, 3, 3]
    assert np.allclose(dB55, np.sum(v.beta * (x**2 * np.asarray(strips.dx))[:, None], axis=0) * J, rtol=1e-9)
    assert np.all(dB55 > 0)


def test_vertically_damped_cut_loads_balance(heave_grid):
    strips, ship, wn = heave_grid
    damped, mot, lin = damp_strip(strips, ship, RollDampingConfig())
    assert lin.vertical is not None
    loads = cut_loads(damped.solutions, ship.sections, mot, x=strips.x, dx=strips.dx)
    assert np.max(np.abs(loads.from_p - loads.from_q)) < 1e-6 * np.abs(loads.from_p).max()


def test_3d_vertical_drag_on_strip_panels_is_the_strip_models():
    """The per-panel 3D form of the vertical drag on the strip backend's
    panels: the same damping matrix, motions and cut loads as the strip
    model's per-station form (SWATH 4, 12 stations, one panel level)."""
    from swath_fe.analysis import analyse
    from swath_fe.config import load_example
    from swath_fe.hydro3d.analysis3d import cut_loads_3d, damp_roll_3d, solve_motions
    from swath_fe.hydro3d.backend import strip_result

    hull, s, m, _ = load_example(ROOT / "examples" / "swath4.toml", omega=np.linspace(0.4, 0.9, 6), adapt=False,
                                 workers=1, n_stations=12, richardson=False)
    a = analyse(hull, s, m)
    assert s.roll_damping.vertical_enabled and a.roll_linearisation.vertical is not None
    extra = s.rho * s.g * a.hydrostatics.volume * a.hydrostatics.vcb
    damped, lin = damp_roll_3d(strip_result(a.strips_undamped), a.mass, s.roll_damping, extra_pitch_restoring=extra)
    scale = np.abs(a.motions.damping).max()
    assert np.abs(damped.damping - a.motions.damping).max() < 1e-8 * scale
    # the heave and pitch rows really carry it (more than 1 % of the potential damping there)
    und = strip_result(a.strips_undamped).damping
    assert np.all(damped.damping[:, 1, 1] > 1.01 * und[:, 1, 1])
    mot = solve_motions(damped, a.mass, extra_pitch_restoring=extra)
    assert np.abs(mot.rao - a.motions.rao).max() < 1e-8 * np.abs(a.motions.rao).max()
    Lc = cut_loads_3d(damped, a.mass, mot, a.settings.cuts)
    assert np.abs(Lc.integrated - a.loads.integrated).max() < 1e-8 * np.abs(a.loads.integrated).max()


@pytest.mark.parametrize("value", [-0.5, float("nan"), "x"])
def test_bad_vertical_drag_coefficient_is_a_clear_error(value):
    with pytest.raises(ValueError, match=r"roll_damping\.heave_pitch_drag_coefficient"):
        RollDampingConfig(heave_pitch_drag_coefficient=value)


def test_vertical_drag_off_is_the_roll_model_alone(heave_grid):
    strips, ship, wn = heave_grid
    on = RollDampingConfig(heave_pitch_drag_coefficient=0.0)
    _, mot, lin = damp_strip(strips, ship, on)
    assert lin.vertical is None and not on.vertical_enabled
    from swath_fe.motions import solve_strip

    assert np.allclose(mot.rao[:, 1], solve_strip(strips, ship).rao[:, 1], rtol=1e-9)


@pytest.mark.parametrize("cfg", [RollDampingConfig(), RollDampingConfig(heave_pitch_drag_coefficient=0.0)],
                         ids=["roll-and-vertical", "roll-only"])
def test_lazy_damped_stations_give_the_same_bits_and_hold_no_station(cfg):
    # damp_strip(lazy=True), as a sea state's linearisation uses it
    # (Analysis.sea_state_model): the damped sections are built one at a time
    # when cut_loads takes them, never held together; every number must be the
    # bits of the eager copies'.
    w = np.geomspace(0.5, 1.5, 12)
    strips, ship = _setup(w, n_st=4)
    S = PiersonMoskowitz(3.0)(strips.omega)
    eager, mot, lin = damp_strip(strips, ship, cfg, spectrum_values=S)
    lazy, mot_l, lin_l = damp_strip(strips, ship, cfg, spectrum_values=S, lazy=True)
    assert (lin.vertical is None) == (cfg.heave_pitch_drag_coefficient == 0.0)
    assert np.array_equal(mot.rao, mot_l.rao) and np.array_equal(lin.beta, lin_l.beta)
    assert len(lazy.solutions) == len(eager.solutions) == 4
    assert lazy.solutions[1] is not lazy.solutions[1]  # built at each access, kept by nobody
    assert np.array_equal(lazy.solutions[-1].pressure, eager.solutions[3].pressure)
    assert [np.array_equal(a.pressure, b.pressure) for a, b in zip(lazy.solutions[1:3], eager.solutions[1:3])] == \
        [True, True]
    for a, b in zip(eager.solutions, lazy.solutions):
        assert np.array_equal(a.pressure, b.pressure) and np.array_equal(a.damping, b.damping)
    assert not np.array_equal(eager.solutions[0].pressure, strips.solutions[0].pressure)  # the drag is in
    ld = cut_loads(eager.solutions, ship.sections, mot, x=strips.x, dx=strips.dx)
    ld_l = cut_loads(lazy.solutions, ship.sections, mot_l, x=strips.x, dx=strips.dx)
    assert np.array_equal(ld.per_length, ld_l.per_length) and np.array_equal(ld.global_loads, ld_l.global_loads)
