"""The example hulls are trimmed designs: LCB on the LCF, LCG = LCB.

A ship floats level when its centre of gravity is over its centre of
buoyancy; a designer also puts the LCB near the centre of flotation so that
heave and pitch do not couple through the hydrostatics.  The issue's bound:
|LCB - LCF| <= 1 % of L.  The written meshes (float32 STL, faceted) give
0.002 % or less; the generator's exact shape gives 0 by construction.
"""

import tomllib
from pathlib import Path

import pytest

from swath_fe.generator import exact_properties, fit_swath
from swath_fe.geometry import Hull

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def _hull(cfg_path):
    cfg = tomllib.loads(cfg_path.read_text())
    h = cfg["hull"]
    hull = Hull.from_file(cfg_path.parent / h["file"], units=h["units"], scale=h["scale"],
                          translate=tuple(h["translate"]), draft=h["draft"], twin=h["twin"])
    return hull, cfg


@pytest.mark.parametrize("key", ["swath_cva", "swath1", "swath4", "catamaran"])
def test_example_hull_is_trimmed_and_lcg_is_lcb(key):
    hull, cfg = _hull(EXAMPLES / f"{key}.toml")
    hs = hull.hydrostatics(rho=cfg["environment"]["rho"])
    L = cfg["reference"]["length_overall"]
    assert abs(hs.lcb - hs.lcf) <= 0.01 * L
    assert abs(hs.lcb - hs.lcf) <= 1e-4 * L  # what the fit achieves on the mesh
    assert cfg["mass"]["x_g"] == pytest.approx(hs.lcb, abs=1e-3)


@pytest.mark.parametrize("key", ["swath_cva", "swath1", "swath4"])
def test_generator_fit_puts_the_lcb_on_the_lcf(key):
    pr = exact_properties(fit_swath(key))
    assert abs(pr["lcb"] - pr["lcf"]) < 1e-6 * fit_swath(key).length
