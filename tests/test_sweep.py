"""Design spirals: variants, caching by content hash, failures, Dask."""

import json

import numpy as np
import pytest

from conftest import distributed_or_skip
from swath_fe.sweep import evaluate_variant, load_sweep, run_sweep, variant_hash

SWEEP = """
[sweep]
base = "swath4"
z_g = 0.97536
neutral_axis_height = 6.4008
[sweep.parameters]
separation = [{seps}]
[sweep.settings]
n_stations = 8
n_panels = 24
n_frequencies = 16
adapt = false
[[sweep.sea_states]]
spectrum = "pierson-moskowitz"
hs = 4.0
"""


def write(tmp_path, text, name="sweep.toml"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


@pytest.fixture(scope="module")
def dask_sweep(tmp_path_factory):
    distributed_or_skip()
    d = tmp_path_factory.mktemp("sweep")
    spec = load_sweep(write(d, SWEEP.format(seps="20.0, 22.86, 24.0, 26.0")))
    rows = run_sweep(spec, d / "out", dask_workers=2)
    return spec, rows, d


@pytest.mark.filterwarnings("ignore::swath_fe.statistics.SpectralGridWarning")
def test_four_variant_sweep_on_a_dask_local_cluster(dask_sweep):
    spec, rows, d = dask_sweep
    assert len(rows) == 4 and all("error" not in r for r in rows), [r.get("error") for r in rows]
    peaks = np.array([r["results"]["peak_M"] for r in rows])
    assert np.all(np.isfinite(peaks)) and np.all(peaks > 0)
    # Wider hull spacing changes the loads: the variants really differ.
    assert len(set(np.round(peaks, 3))) == 4
    out = d / "out"
    assert (out / "sweep.csv").read_text().count("\n") == 5
    assert (out / "sweep.h5").exists() and (out / "tradeoff.png").exists()
    sig = rows[0]["results"]["significant"]["pierson-moskowitz Hs=4 m"]
    assert set(sig) == {"M", "V2", "V3"}


@pytest.mark.filterwarnings("ignore::swath_fe.statistics.SpectralGridWarning")
def test_rerun_skips_cached_variants_and_records_failures(dask_sweep, tmp_path):
    spec, rows, d = dask_sweep
    again = run_sweep(spec, d / "out", workers=1)
    assert all(r.get("cached") for r in again)
    assert [r["results"]["peak_M"] for r in again] == [r["results"]["peak_M"] for r in rows]
    # A failing variant (an unstable CG) is recorded and the others still run.
    bad = SWEEP.format(seps="20.0, 26.0").replace("z_g = 0.97536", "z_g = 30.0")
    res = run_sweep(load_sweep(write(tmp_path, bad)), tmp_path / "out", workers=1)
    assert all("GM_T" in r["error"] for r in res)
    table = (tmp_path / "out" / "sweep.csv").read_text()
    assert "failed" in table and "GM_T" in table


def test_hash_depends_on_the_inputs(tmp_path):
    spec = load_sweep(write(tmp_path, SWEEP.format(seps="20.0, 26.0")))
    a, b = spec.variants
    assert variant_hash(a) != variant_hash(b)
    assert variant_hash(a) == variant_hash(json.loads(json.dumps(a)))


@pytest.mark.parametrize(
    "text,match",
    [
        ("[sweep]\nbase='swath4'\nz_g=1.0\nneutral_axis_height=6.0\ncolour='red'\n", r"unknown key sweep\.colour"),
        ("[sweep]\nbase='swath4'\nz_g=1.0\nneutral_axis_height=6.0\n[sweep.parameters]\nwingspan=[1.0]\n",
         r"sweep\.parameters\.wingspan is not a generator parameter"),
        ("[sweep]\nbase='swath4'\nz_g=1.0\nneutral_axis_height=6.0\n[sweep.parameters]\nseparation='wide'\n",
         r"sweep\.parameters\.separation must be a non-empty list of numbers, got 'wide'"),
        ("[sweep]\nbase='swath4'\nneutral_axis_height=6.0\n[sweep.parameters]\nseparation=[20.0]\n", r"sweep\.z_g"),
        ("[sweep]\nbase='swath4'\nz_g=1.0\nneutral_axis_height=6.0\n", "no variants"),
    ],
)
def test_bad_sweep_files(tmp_path, text, match):
    with pytest.raises(ValueError, match=match):
        load_sweep(write(tmp_path, text))


def test_evaluate_variant_never_raises():
    r = evaluate_variant({"name": "broken", "base": "no-such-ship", "parameters": {"separation": 1.0},
                          "z_g": 0.0, "neutral_axis_height": 1.0})
    assert "error" in r and r["name"] == "broken"
