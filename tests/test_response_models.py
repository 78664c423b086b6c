"""The one interface to every model's transfer functions (swath_fe.response_models, issue 21).

* The strip and 2D models answer with the analysis' own numbers: the grid's loads
  and motions are the analysis' (the same objects), ``at`` on the grid equals them
  bit for bit and off the grid equals ``Analysis.at`` (the same solve).
* The peak search's skipped points are exactly those within the given half-widths
  of a gap resonance (and, for the strip model, the bands of other stations);
  the 2D model adds no band; a model without poles skips nothing.
* Asking for a model by name is checked once: unknown names and '3d' without a
  3D analysis are refused with a message that says how to get one.
* No stage after the hydrodynamics compares a model's name with a literal: the
  AST of every module of swath_fe.loadcases and swath_fe.statistics is searched
  (the regression guard of issue 21's first acceptance line).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from helpers_geometry import PrismaticTwin
from swath_fe.analysis import AnalysisSettings, analyse
from swath_fe.geometry import Hull
from swath_fe.mass import MassConfig
from swath_fe.response_models import Model2D, ResponseModel, StripModel, response_model

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def analysis():
    twin = PrismaticTwin(length=40.0, yc=6.0, zc=-4.0, radius=1.5, width=0.8, top=4.0, n_arc=60)
    v, f = twin.mesh()
    st = AnalysisSettings(neutral_axis_height=3.0, n_stations=4, n_panels=30, n_frequencies=12,
                          lambda_over_bm=(0.5, 8.0), workers=1, adapt=False)
    return analyse(Hull.from_mesh(v, f, source="prismatic twin"), st, MassConfig(z_g=-1.0))


def test_strip_and_2d_models_answer_with_the_analysis_numbers(analysis):
    s, d = response_model(analysis), response_model(analysis, "2d")
    assert isinstance(s, StripModel) and isinstance(d, Model2D)
    assert s.loads is analysis.loads and s.motions is analysis.motions
    assert d.loads is analysis.loads_2d and d.motions is analysis.motions_2d
    np.testing.assert_array_equal(s.omega, analysis.omega)
    on = s.at(analysis.omega[[2, 5]])
    assert on.on_grid
    np.testing.assert_array_equal(on.loads.total("crossdeck_midpoint", "M"),
                                  analysis.loads.total("crossdeck_midpoint", "M")[[2, 5]])
    w = 0.5 * (analysis.omega[3] + analysis.omega[4])
    off = s.at([w])
    assert not off.on_grid
    np.testing.assert_array_equal(off.loads.total("crossdeck_midpoint", "M"),
                                  analysis.at([w]).loads.total("crossdeck_midpoint", "M"))
    assert off.solution is analysis.at([w]).strips  # the sections the mapping reads
    # the 2D model's motions have three modes; on five they are padded with zeros
    r5 = d.rao5(d.motions.rao)
    assert r5.shape == (analysis.omega.size, 5)
    np.testing.assert_array_equal(r5[:, :3], d.motions.rao)
    assert not r5[:, 3:].any()
    assert s.pressure_kind == d.pressure_kind == "sections"
    m_pts, m = s.mass_points()
    assert m.sum() == pytest.approx(analysis.mass.total_mass, rel=1e-12)


@dataclass
class _Pole:
    omega: float
    half_width: float
    q_factor: float = 100.0

    @property
    def pole(self):
        return complex(self.omega, -self.half_width)


class _Poles(ResponseModel):
    """A model with given poles and no bands (only what peak_search_mask reads)."""

    name = "poles"

    def __init__(self, poles):
        self._poles = tuple(poles)

    @property
    def pole_resonances(self):
        return self._poles


def test_peak_search_skips_exactly_the_points_near_a_pole():
    w = np.linspace(1.0, 2.0, 101)
    allowed, skipped = _Poles([_Pole(1.5, 0.01)]).peak_search_mask(w, 3.0)
    near = np.abs(w - 1.5) <= 0.03
    np.testing.assert_array_equal(allowed, ~near)
    assert skipped == [{"omega": 1.5, "half_width": 0.01, "q_factor": 100.0, "n_points": int(near.sum())}]
    allowed, skipped = _Poles([]).peak_search_mask(w, 3.0)
    assert allowed.all() and skipped == []


def test_the_2d_model_adds_no_band_and_the_strip_model_adds_the_analysis_bands(analysis):
    w = analysis.omega
    assert not response_model(analysis, "2d").band_mask(w).any()
    np.testing.assert_array_equal(response_model(analysis).band_mask(w), analysis.gap_spike_mask(w, "strip"))


def test_model_names_are_checked_once(analysis):
    with pytest.raises(ValueError, match="model must be one of"):
        response_model(analysis, "panel")
    with pytest.raises(ValueError, match=r"model '3d' needs the 3D backend's analysis \(analysis_3d="):
        response_model(analysis, "3d")
    s = response_model(analysis)
    assert response_model(s) is s and response_model(s, "strip") is s
    with pytest.raises(ValueError, match="model '2d' asked of the 'strip' model"):
        response_model(s, "2d")


#: Packages below the pipeline that must take a ResponseModel and never ask which model made it.
NO_MODEL_BRANCH = ("loadcases", "statistics")


def _model_name_comparisons(path: Path) -> list[str]:
    """Lines of ``path`` that compare something named ``model`` (or ``.model``) with a
    literal model name."""
    names = {"strip", "2d", "3d"}
    out = []
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if not isinstance(node, ast.Compare):
            continue
        sides = [node.left, *node.comparators]
        named = any((isinstance(s, ast.Name) and s.id == "model") or (isinstance(s, ast.Attribute) and s.attr == "model")
                    for s in sides)
        literal = any(isinstance(s, ast.Constant) and s.value in names for s in sides) or any(
            isinstance(s, (ast.Tuple, ast.List)) and any(isinstance(e, ast.Constant) and e.value in names for e in s.elts)
            for s in sides)
        if named and literal:
            where = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
            out.append(f"{where}:{node.lineno}: {ast.unparse(node)}")
    return out


def test_no_stage_below_the_pipeline_branches_on_the_model():
    bad = [line for pkg in NO_MODEL_BRANCH for f in sorted((ROOT / "swath_fe" / pkg).rglob("*.py"))
           for line in _model_name_comparisons(f)]
    assert not bad, "compare a model's name instead of asking the ResponseModel:\n" + "\n".join(bad)


def test_the_branch_search_finds_a_planted_branch(tmp_path):
    f = tmp_path / "planted.py"
    f.write_text("def f(model, a):\n    if model == '3d':\n        return a.model in ('strip', '2d')\n")
    assert len(_model_name_comparisons(f)) == 2


class _StripAsPanels:
    """A 3D backend stand-in: the strip analysis' own sections as panels
    (swath_fe.hydro3d.backend.strip_result), each frequency solved on its own, as
    Capytaine's are (so a frequency's answer does not depend on its batch); records
    each solve."""

    def __init__(self, analysis):
        self.analysis, self.calls = analysis, []

    def solve(self, omega, *, workers=None, callback=None, scheduler=None):
        from swath_fe.hydro3d.backend import strip_result

        w = np.sort(np.atleast_1d(np.asarray(omega, dtype=float)))
        self.calls.append(w)
        out = None
        for v in w:
            h = strip_result(self.analysis.at([v]).strips)
            out = h if out is None else out.merged(h)
        return out


def test_a_prefetched_3d_frequency_is_solved_in_the_first_batch_and_answers_as_a_later_solve(analysis):
    """The pipeline's 3D check solves the design wave's frequency with its own
    (analyse_3d's prefetch): the grid stays the asked one, the later at() solves
    nothing and answers bit for bit as the solve it replaces."""
    from swath_fe.hydro3d.analysis3d import analyse_3d

    grid = analysis.omega[[3, 5, 7]]
    w_d = 0.5 * (analysis.omega[5] + analysis.omega[6])
    later, first = _StripAsPanels(analysis), _StripAsPanels(analysis)
    mass = MassConfig(z_g=-1.0)
    a_late = analyse_3d(analysis.hull, analysis.settings, mass, grid, ship=analysis.mass, backend=later)
    a_pre = analyse_3d(analysis.hull, analysis.settings, mass, grid, ship=analysis.mass, backend=first,
                       prefetch=[w_d, grid[1]])  # a grid frequency asked again is not solved twice
    assert len(first.calls) == 1 and np.array_equal(first.calls[0], np.sort(np.r_[grid, w_d]))
    np.testing.assert_array_equal(a_pre.omega, a_late.omega)
    np.testing.assert_array_equal(a_pre.loads.integrated, a_late.loads.integrated)
    r_late, r_pre = a_late.at([w_d]), a_pre.at([w_d])
    assert len(later.calls) == 2 and len(first.calls) == 1  # only the late one solved again
    np.testing.assert_array_equal(r_pre.loads.integrated, r_late.loads.integrated)
    np.testing.assert_array_equal(r_pre.motions.rao, r_late.motions.rao)
