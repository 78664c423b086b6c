"""The run configuration: schema, defaults, errors and builders (swath_fe.config)."""

from __future__ import annotations

import dataclasses
import json
import math
import re
from pathlib import Path

import jsonschema
import pytest

from helpers_cases import MINIMAL_TOML
from swath_fe.statistics import seastates as spectra
from swath_fe.analysis import AnalysisSettings
from swath_fe.config import SCHEMA_PATH, Config, config_schema, load_config, validate_data
from swath_fe.mass import MassConfig

ROOT = Path(__file__).resolve().parent.parent
# run configs; sweep files ([sweep] only) are checked in test_example_sweep.py
EXAMPLES = sorted(p for p in (ROOT / "examples").glob("*.toml") if "[hull]" in p.read_text())
MINIMAL = {"hull": {"file": "hull.stl"}, "mass": {"z_g": 0.0}, "crossdeck": {"neutral_axis_height": 3.0}}


def write_config(tmp_path: Path, text: str, *, hull: bool = True) -> Path:
    """A config file in tmp_path (with an empty placeholder hull file unless hull=False)."""
    if hull:
        (tmp_path / "hull.stl").write_bytes(b"solid x\nendsolid x\n")
    path = tmp_path / "case.toml"
    path.write_text(text, encoding="utf-8")
    return path


BASE_TOML = MINIMAL_TOML


def _walk(schema, root, where="config"):
    """Yield (key path, property schema, required?) for every documented key."""
    node = schema
    if "$ref" in node:
        node = root["$defs"][node["$ref"].split("/")[-1]]
    required = set(node.get("required", ()))
    for key, sub in node.get("properties", {}).items():
        yield f"{where}.{key}", sub, key in required, node
        s = root["$defs"][sub["$ref"].split("/")[-1]] if "$ref" in sub else sub
        if s.get("type") == "object" and s.get("additionalProperties") is False:
            yield from _walk(s, root, f"{where}.{key}")
        if s.get("type") == "array" and "$ref" in s.get("items", {}):
            yield from _walk(s["items"], root, f"{where}.{key}[]")


# ---------------------------------------------------------------- the schema
def test_schema_is_valid_draft_2020_12():
    schema = json.loads(SCHEMA_PATH.read_text())
    assert schema["$schema"].endswith("draft/2020-12/schema")
    jsonschema.Draft202012Validator.check_schema(schema)


def test_every_key_is_documented_with_units_and_default():
    root = config_schema()
    keys = list(_walk(root, root))
    assert len(keys) > 30
    for where, sub, required, parent in keys:
        assert sub.get("description") or "$ref" in sub, f"{where}: no description"
        s = root["$defs"][sub["$ref"].split("/")[-1]] if "$ref" in sub else sub
        if s.get("type") in ("object", "array") and not s.get("units"):
            assert required or "default" in s, f"{where}: no default"
            continue
        assert "units" in s, f"{where}: no units"
        assert required or "default" in s, f"{where}: optional key without a documented default"
    # Every table closes its set of keys, except the free-form metadata tables and
    # [output], whose further keys are exporter option tables [output.<format>]
    # (checked against the exporter's declared options: tests/test_exporter_options.py).
    for name, table in root["properties"].items():
        if table.get("type") == "object" and name != "output":
            assert table["additionalProperties"] is (name in ("reference", "generator")), name
    assert root["properties"]["output"]["additionalProperties"]["type"] == "object"
    assert root["additionalProperties"] is False


def test_schema_defaults_are_the_library_defaults():
    root = config_schema()["properties"]
    s = AnalysisSettings(neutral_axis_height=1.0)
    assert root["stations"]["properties"]["n"]["default"] == s.n_stations
    assert root["stations"]["properties"]["n_panels"]["default"] == s.n_panels
    fr = root["frequencies"]["properties"]
    assert tuple(fr["lambda_over_bm"]["default"]) == tuple(s.lambda_over_bm)
    assert fr["n"]["default"] == s.n_frequencies
    assert fr["adapt"]["default"] is s.adapt
    assert fr["gap_damping"]["default"] == s.gap_damping
    assert root["environment"]["properties"]["rho"]["default"] == s.rho
    assert root["environment"]["properties"]["g"]["default"] == s.g
    mass_keys = set(root["mass"]["properties"])
    assert mass_keys == {f.name for f in dataclasses.fields(MassConfig)}
    assert root["mass"]["properties"]["allow_mass_mismatch"]["default"] is MassConfig(z_g=0.0).allow_mass_mismatch


def test_filled_defaults_validate_and_do_not_mutate_the_input():
    given = json.loads(json.dumps(MINIMAL))
    data = validate_data(given, source="x.toml")
    assert given == MINIMAL
    assert data["stations"] == {"n": 40, "n_panels": 60, "richardson": True, "tolerance": 0.02}
    assert data["output"]["formats"] == ["hdf5"]
    assert [s["spectrum"] for s in data["sea_states"]] == ["pierson-moskowitz"] * 3
    assert all("gamma" not in s and s["duration_hours"] == 3.0 for s in data["sea_states"])
    assert "draft" not in data["hull"]  # a null default is "computed", not filled
    stripped = {k: v for k, v in data.items()}
    for ss in stripped["sea_states"]:
        ss.pop("name")
    jsonschema.Draft202012Validator(config_schema()).validate(stripped)


# ---------------------------------------------------------------- examples
@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_examples_are_valid(path):
    cfg = load_config(path)
    assert cfg.hull_file == (path.parent / cfg.data["hull"]["file"]).resolve()
    s = cfg.settings()
    assert s.neutral_axis_height == cfg.data["crossdeck"]["neutral_axis_height"]
    assert s.n_stations == 40
    assert cfg.mass().z_g == cfg.data["mass"]["z_g"]
    assert len(cfg.sea_states()) == 3
    assert cfg.data["reference"]["name"]


def test_four_examples_found():
    assert {p.stem for p in EXAMPLES} >= {"swath_cva", "swath1", "swath4", "catamaran"}


# ---------------------------------------------------------------- errors
@pytest.mark.parametrize(
    "extra, key",
    [
        ("[mass]\nz_g = 0.0\nzg = 1.5\n", "mass.zg"),
        ("colour = 'red'\n", "colour"),
        ("[[sea_states]]\nspectrum = 'jonswap'\nhs = 2.0\ntp = 8.0\nperiod = 3\n", "sea_states[0].period"),
        ("[frequencies]\nomegas = [1.0, 2.0]\n", "frequencies.omegas"),
    ],
)
def test_unknown_key_is_rejected_with_its_path(tmp_path, extra, key):
    text = BASE_TOML.replace("[mass]\nz_g = 0.0\n", "") if extra.startswith("[mass]") else BASE_TOML
    if extra.startswith("colour"):
        text = extra + text
    else:
        text = text + extra
    path = write_config(tmp_path, text)
    with pytest.raises(ValueError, match="unknown key " + re.escape(key)) as ei:
        load_config(path)
    assert str(path) in str(ei.value)


def test_unknown_key_suggests_the_close_one(tmp_path):
    path = write_config(tmp_path, BASE_TOML.replace("z_g = 0.0", "z_g = 0.0\nradius_of_gyration_rol = 3.0"))
    with pytest.raises(ValueError, match=r"did you mean mass\.radius_of_gyration_roll\?"):
        load_config(path)


@pytest.mark.parametrize(
    "extra, pattern",
    [
        ("[environment]\nrho = -1025.0\n", r"environment\.rho = -1025\.0: must be > 0"),
        ("[environment]\ng = 0\n", r"environment\.g = 0: must be > 0"),
        ("[stations]\nn = 2\n", r"stations\.n = 2: must be >= 4"),
        ("[stations]\nn = 'forty'\n", r"stations\.n = 'forty': expected an integer"),
        ("[frequencies]\nlambda_over_bm = [60.0, 2.0]\n", r"frequencies\.lambda_over_bm = \[60\.0, 2\.0\]"),
        ("[frequencies]\nomega = [0.5, -1.0]\n", r"frequencies\.omega\[1\] = -1\.0: must be > 0"),
        ("[frequencies]\nn = 0\n", r"frequencies\.n = 0: must be >= 2"),
        ("[[sea_states]]\nspectrum = 'pm'\nhs = 2.0\n", r"sea_states\[0\]\.spectrum = 'pm': must be one of"),
        ("[[sea_states]]\nspectrum = 'pierson-moskowitz'\nhs = -2.0\n", r"sea_states\[0\]\.hs = -2\.0: must be > 0"),
        ("[[sea_states]]\nspectrum = 'pierson-moskowitz'\nhs = 2.0\ntp = 7.0\n",
         r"sea_states\[0\]\.tp = 7\.0 is not allowed for spectrum 'pierson-moskowitz'"),
        ("[[sea_states]]\nspectrum = 'bretschneider'\nhs = 2.0\n",
         r"missing required key sea_states\[0\]\.tp for spectrum 'bretschneider'"),
        ("[output]\nformats = ['nosuchformat']\n", r"output\.formats\[0\] = 'nosuchformat': no such exporter; installed: .*hdf5"),
        ("[crossdeck]\nneutral_axis_height = 5.0\nbox_bottom = 6.0\nbox_top = 4.0\n", r"crossdeck\.box_top = 4\.0"),
    ],
)
def test_bad_value_names_key_and_value(tmp_path, extra, pattern):
    text = BASE_TOML
    if extra.startswith("[crossdeck]"):
        text = text.replace("[crossdeck]\nneutral_axis_height = 3.0\n", "")
    path = write_config(tmp_path, text + extra)
    with pytest.raises(ValueError, match=pattern) as ei:
        load_config(path)
    assert str(ei.value).startswith(str(path))
    assert "\n" not in str(ei.value)


def test_mass_z_g_type_error(tmp_path):
    path = write_config(tmp_path, BASE_TOML.replace("z_g = 0.0", "z_g = 'high'"))
    with pytest.raises(ValueError, match=r"mass\.z_g = 'high': expected a number"):
        load_config(path)


def test_missing_required_key(tmp_path):
    path = write_config(tmp_path, BASE_TOML.replace("z_g = 0.0", "x_g = 0.0"))
    with pytest.raises(ValueError, match=r"missing required key mass\.z_g"):
        load_config(path)


def test_missing_hull_file_names_the_file(tmp_path):
    path = write_config(tmp_path, BASE_TOML.replace("hull.stl", "meshes/absent.stl"), hull=False)
    with pytest.raises(ValueError, match=r"hull\.file = 'meshes/absent\.stl': no such file .*absent\.stl"):
        load_config(path)


def test_missing_config_and_bad_toml(tmp_path):
    with pytest.raises(ValueError, match=r"config file .*nope\.toml.*no such file"):
        load_config(tmp_path / "nope.toml")
    path = write_config(tmp_path, "[hull\nfile = 1\n")
    with pytest.raises(ValueError, match=rf"{path}: invalid TOML"):
        load_config(path)


def test_several_errors_in_one_message(tmp_path):
    path = write_config(tmp_path, BASE_TOML + "[environment]\nrho = -1.0\ng = -9.81\n")
    with pytest.raises(ValueError, match=r"environment\.g = -9\.81.*; environment\.rho = -1\.0"):
        load_config(path)


def test_duplicate_sea_state_names(tmp_path):
    ss = "[[sea_states]]\nspectrum = 'pierson-moskowitz'\nhs = 2.0\n"
    path = write_config(tmp_path, BASE_TOML + ss + ss)
    with pytest.raises(ValueError, match=r"sea_states\[1\]\.name = 'PM Hs=2 m' repeats sea_states\[0\]"):
        load_config(path)


# ---------------------------------------------------------------- builders
def test_builders(tmp_path):
    text = BASE_TOML + """
[stations]
n = 8
n_panels = 30
[environment]
rho = 1000.0
g = 9.8
[frequencies]
omega = [1.2, 0.4, 0.8]
gap_damping = 0.01
[[sea_states]]
spectrum = "jonswap"
hs = 3.0
tp = 9.0
duration_hours = 1.0
[[sea_states]]
name = "storm"
spectrum = "bretschneider"
hs = 6.0
tp = 12.0
[[sea_states]]
spectrum = "pierson-moskowitz"
hs = 4.0
"""
    cfg = load_config(write_config(tmp_path, text))
    assert isinstance(cfg, Config)
    with pytest.raises(dataclasses.FrozenInstanceError):
        cfg.path = tmp_path  # type: ignore[misc]
    s = cfg.settings(workers=1, adapt=False)
    assert (s.n_stations, s.n_panels, s.rho, s.g, s.gap_damping, s.workers, s.adapt) == (8, 30, 1000.0, 9.8, 0.01, 1, False)
    assert list(s.omega) == [0.4, 0.8, 1.2]
    assert cfg.mass() == MassConfig(z_g=0.0)
    j, b, p = cfg.sea_states()
    assert isinstance(j.spectrum, spectra.Jonswap) and j.spectrum.gamma == 3.3 and j.duration == 3600.0
    assert j.name == "JONSWAP Hs=3 m Tp=9 s gamma=3.3"
    assert isinstance(b.spectrum, spectra.Bretschneider) and b.name == "storm" and b.duration == 3 * 3600.0
    assert isinstance(p.spectrum, spectra.PiersonMoskowitz) and p.spectrum.g == 9.8
    assert math.isclose(4 * math.sqrt(p.spectrum.moment(0)), 4.0, rel_tol=1e-9)
    assert len(cfg.sha256) == 64


def test_hull_builder(tmp_path):
    import trimesh
    from helpers_geometry import PrismaticTwin

    v, f = PrismaticTwin(n_arc=24).mesh()
    trimesh.Trimesh(v, f, process=False).export(tmp_path / "hull.stl")
    path = tmp_path / "case.toml"
    path.write_text(BASE_TOML.replace('file = "hull.stl"', 'file = "hull.stl"\ntwin = true\ntranslate = [1.0, 0.0, 0.0]'),
                    encoding="utf-8")
    hull = load_config(path).hull()
    assert hull.twin
    assert hull.source.endswith("hull.stl")
    assert math.isclose(hull.vertices[:, 0].mean(), 1.0, abs_tol=1e-9)
