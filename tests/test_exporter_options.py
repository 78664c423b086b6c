"""Exporter options from the config: ``[output.<format>]`` tables (issue 24).

An exporter declares the options a config may set (``Exporter.config_options``, a tuple of
``swath_fe.exporters.ExporterOption``); ``load_config`` (so ``swath-fe validate``, before
any analysis) refuses a key the exporter does not declare, a value outside its choices or
of another type, a table of an exporter that is not installed and a table of one that
``output.formats`` does not request, each message naming the file, the key and the value.
The run passes the table to the exporter as keyword options.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

import swath_fe.exporters as ex
from swath_fe.config import config_schema, exporter_options, load_config
from swath_fe.files import atomic_path

from test_config import BASE_TOML, write_config
from test_exporters import box_mesh, make_case_set

ROOT = Path(__file__).resolve().parents[1]


def _with_output(text: str) -> str:
    return BASE_TOML + text


@pytest.mark.parametrize(
    "extra, pattern",
    [
        # a value outside the choices: the schema's enum (first-party) names key and value
        ("[output]\nformats = ['nastran']\n[output.nastran]\npressure = 'PLOAD2'\n",
         r"output\.nastran\.pressure = 'PLOAD2': must be one of 'pload4', 'force'"),
        ("[output]\nformats = ['nastran']\n[output.nastran]\npressure = 1\n",
         r"output\.nastran\.pressure = 1: expected a string"),
        ("[output]\nformats = ['nastran']\n[output.nastran]\npresure = 'force'\n",
         r"unknown key output\.nastran\.presure = 'force' \(did you mean output\.nastran\.pressure\?\)"),
        # an exporter that declares no option
        ("[output]\nformats = ['calculix']\n[output.calculix]\nthickness = 0.01\n",
         r"output\.calculix\.thickness = 0\.01: exporter 'calculix' has no option 'thickness'; "
         r"it takes no options from the config"),
        # options of a format that is not requested would be silently unused
        ("[output]\nformats = ['hdf5']\n[output.nastran]\npressure = 'force'\n",
         r"output\.nastran = \{'pressure': 'force'\}: options of an exporter that output\.formats = \['hdf5'\] "
         r"does not request"),
        ("[output]\nformats = ['hdf5']\n[output.nosuch]\nx = 1\n",
         r"output\.nosuch = \{'x': 1\}: no exporter named 'nosuch' for these options; installed: .*nastran"),
        # a misspelt key of [output] itself is still an unknown key, not "expected an object"
        ("[output]\nformat = 'hdf5'\n", r"unknown key output\.format = 'hdf5' \(did you mean output\.formats\?\)"),
    ],
)
def test_bad_exporter_option_names_file_key_and_value(tmp_path, extra, pattern):
    path = write_config(tmp_path, _with_output(extra))
    with pytest.raises(ValueError, match=pattern) as ei:
        load_config(path)
    assert str(ei.value).startswith(str(path)) and "\n" not in str(ei.value)


def test_validate_refuses_a_bad_option_before_any_analysis(tmp_path, capsys):
    from swath_fe.cli import main

    path = write_config(tmp_path, _with_output("[output]\nformats = ['nastran']\n[output.nastran]\npressure = 'x'\n"))
    code = main(["validate", str(path)])
    err = capsys.readouterr().err
    assert code == 2 and "output.nastran.pressure = 'x': must be one of 'pload4', 'force'" in err


def test_good_options_reach_the_exporter_and_defaults_stay_out(tmp_path):
    path = write_config(tmp_path, _with_output("[output]\nformats = ['hdf5', 'nastran']\n"
                                               "[output.nastran]\npressure = 'force'\n"))
    assert exporter_options(load_config(path)) == {"nastran": {"pressure": "force"}}
    # no table: the schema's documented defaults, which are the exporter's own
    path = write_config(tmp_path, _with_output("[output]\nformats = ['hdf5', 'nastran']\n"))
    assert exporter_options(load_config(path)) == {"nastran": {"pressure": "pload4"}}


def test_the_bundled_example_writes_nastran_pressure_as_force_cards():
    cfg = load_config(ROOT / "examples" / "swath4.toml")
    assert "nastran" in cfg.data["output"]["formats"]
    assert exporter_options(cfg)["nastran"] == {"pressure": "force"}


def test_schema_documents_exactly_the_first_party_declarations():
    """Every first-party exporter's declared options are the schema's
    ``output.<format>`` table (choices = enum, default = default) and the schema
    documents no option that an exporter does not declare: the config reference
    page (generated from the schema) stays true."""
    out = config_schema()["properties"]["output"]["properties"]
    exporters = ex.list_exporters(refresh=True)
    documented = {k for k in out if k != "formats"}
    declaring = {name for name, cls in exporters.items() if cls.config_options}
    assert documented == declaring and "nastran" in declaring
    for name in declaring:
        table = out[name]
        assert table["additionalProperties"] is False and table["description"]
        opts = {o.name: o for o in exporters[name].config_options}
        assert set(table["properties"]) == set(opts), name
        for key, o in opts.items():
            node = table["properties"][key]
            assert node["description"] and node["default"] == o.default, (name, key)
            if o.choices is not None:
                assert node["enum"] == list(o.choices), (name, key)


# --------------------------------------------------------------------------------------
# a third-party exporter declares its own options
# --------------------------------------------------------------------------------------
class _ScaledCsv(ex.Exporter):
    """A stand-in third-party plugin: writes each case's pressure times ``scale`` in
    ``unit``; both declared, so a config may set them."""

    name = "scaled_csv"
    extensions = (".csv",)
    description = "test plugin with two declared options"
    config_options = (
        ex.ExporterOption("unit", "pressure unit", choices=("Pa", "kPa"), default="Pa"),
        ex.ExporterOption("scale", "factor on the pressure", types=(int, float), default=1.0),
    )

    def export(self, case_set, out_dir, *, basename, unit="Pa", scale=1.0):
        div = {"Pa": 1.0, "kPa": 1e3}[unit]
        path = Path(out_dir) / f"{basename}.csv"
        with atomic_path(path) as tmp:
            tmp.write_text("\n".join(",".join(repr(float(v) * scale / div) for v in c.face_pressure)
                                     for c in case_set.cases) + "\n")
        return [path]


@pytest.fixture
def third_party(monkeypatch):
    monkeypatch.setitem(ex._CACHE, "exporters", {**ex.list_exporters(), "scaled_csv": _ScaledCsv})
    monkeypatch.setitem(ex._CACHE, "autoload", not ex._autoload_disabled())
    yield
    ex._CACHE["exporters"] = None


def test_a_third_party_plugin_declares_and_gets_its_own_options(third_party, tmp_path):
    path = write_config(tmp_path, _with_output("[output]\nformats = ['scaled_csv']\n"
                                               "[output.scaled_csv]\nunit = 'kPa'\nscale = 2\n"))
    opts = exporter_options(load_config(path))
    assert opts == {"scaled_csv": {"unit": "kPa", "scale": 2}}
    mesh, label = box_mesh(divisions=(2, 2, 2), n_tri_faces=0)
    cs = make_case_set(mesh, label, phases=(0.0,))
    rep = ex.export(cs, tmp_path / "out", formats=["scaled_csv"], basename="b", options=opts)
    first = [float(v) for v in rep.files["scaled_csv"][0].read_text().splitlines()[0].split(",")]
    assert first == pytest.approx([2.0 * p / 1e3 for p in cs.cases[0].face_pressure], rel=1e-15)
    manifest = json.loads(rep.manifest.read_text())
    assert manifest["exports"][0]["options"] == {"unit": "kPa", "scale": 2}


@pytest.mark.parametrize("table, pattern", [
    ("unit = 'MPa'", r"output\.scaled_csv\.unit = 'MPa': must be one of 'Pa', 'kPa'"),
    ("scale = 'two'", r"output\.scaled_csv\.scale = 'two': expected int or float, got str"),
    ("scale = true", r"output\.scaled_csv\.scale = True: expected int or float, got bool"),
    ("offset = 1.0", r"output\.scaled_csv\.offset = 1\.0: exporter 'scaled_csv' has no option 'offset'; "
                     r"it takes scale, unit"),
])
def test_a_third_party_plugins_bad_option_is_refused(third_party, tmp_path, table, pattern):
    path = write_config(tmp_path, _with_output(f"[output]\nformats = ['scaled_csv']\n[output.scaled_csv]\n{table}\n"))
    with pytest.raises(ValueError, match=re.escape(str(path)) + ": " + pattern):
        load_config(path)


# --------------------------------------------------------------------------------------
# the deck exporters' shared option documentation (plugins/swath_fe_plugins/fe_decks.py)
# --------------------------------------------------------------------------------------
def test_deck_exporters_document_the_shared_options_once():
    """The options every FE deck exporter takes are documented by one text
    (fe_decks.DECK_OPTIONS_DOC), put into each class docstring: each exporter's
    docstring has it, no placeholder is left, and each documented option is a
    keyword of its export method."""
    import inspect

    from swath_fe_plugins import fe_decks

    entries = [ln.split(":")[0].strip() for ln in fe_decks.DECK_OPTIONS_DOC.splitlines() if not ln.startswith(" " * 8)]
    assert entries == ["thickness", "material", "supports", "multi_component"]
    for name in ("abaqus", "ansys", "code_aster", "nastran"):
        cls = ex.get_exporter(name)
        assert fe_decks.DECK_OPTIONS_DOC in cls.__doc__ and "{deck_options}" not in cls.__doc__, name
        params = inspect.signature(cls.export).parameters
        assert all(params[e].kind is inspect.Parameter.KEYWORD_ONLY for e in entries), name

    class NoPlaceholder:
        """Options
        -------
        """

    with pytest.raises(ValueError, match="NoPlaceholder: the docstring has no '{deck_options}' line"):
        fe_decks.document_deck_options(NoPlaceholder)
