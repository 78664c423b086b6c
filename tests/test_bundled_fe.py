"""The bundled example end to end on its whole-ship FE model (what `make run` writes).

One analysis of examples/swath4.toml and its load-case stage (as `swath-fe run` does)
feed every test here:

* the stage writes all four formats, maps every wetted face within the mapping's
  5 % tolerance (no warning) and balances every case;
* ccx runs the CalculiX deck as written; its support reactions, step by step, are
  compared with an independent integration of the deck's own *DLOAD and *CLOAD
  cards (tests/deck_check.py): balanced cases within 1 % of the pressure resultant,
  and an unbalanced variant (balance=False) equal to the residual the manifest
  reports, within 1 % of the pressure resultant.  The default suite runs three
  steps (the design case and two phases, ccx needs ~6 s of CPU per step on this
  model); the slow suite runs all of them;
* the Nastran deck's cards sum to the manifest's loads, force and moment; the bundled
  config writes the pressure as FORCE cards (``[output.nastran] pressure = "force"``);
* MYSTRAN solves the bundled cases as a Nastran deck (its ``pressure='force'`` form:
  MYSTRAN 18 misapplies PLOAD4 across subcases, see tests/test_mystran.py) with SPC
  forces equal to minus the applied loads within 1e-6 of the pressure resultant |P|,
  force and moment; an unbalanced variant makes the check able to fail.  The default
  suite solves a reduced set (the design case, phases 0 and 90 deg, the unbalanced
  variant) in one run; the slow suite all 13 subcases, the deck exactly as the run
  wrote it (all subcases in one MYSTRAN run, its applied loads checked against the
  deck's cards, |P| from the manifest), and the PLOAD4 form one subcase at a time.
"""

from __future__ import annotations

import json
import logging
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from conftest import ccx_or_skip, mystran_or_skip
from deck_check import ccx_step_reactions
from test_exporters import _nastran_float, parse_bdf

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "examples" / "swath4.toml"
#: Acceptance level of the issue: 1 % of the pressure resultant.
LEVEL = 0.01


class _Records(logging.Handler):
    def __init__(self):
        super().__init__(logging.WARNING)
        self.records = []

    def emit(self, record):
        self.records.append(record)


@pytest.fixture(scope="module")
def bundled(tmp_path_factory):
    from swath_fe.analysis import analyse
    from swath_fe.pipeline import load_case_stage
    from swath_fe.config import load_config

    out = tmp_path_factory.mktemp("bundled")
    cfg = load_config(CONFIG)
    rec = _Records()
    root = logging.getLogger()
    root.addHandler(rec)
    try:
        analysis = analyse(cfg.hull(), cfg.settings(), cfg.mass(), source=str(cfg.path))
        stage = load_case_stage(analysis, cfg, out, cfg.sea_states())
    finally:
        root.removeHandler(rec)
    manifest = json.loads(Path(stage.manifest).read_text())
    return {"out": out / "loadcases", "cfg": cfg, "analysis": analysis, "stage": stage, "manifest": manifest,
            "warnings": [r.getMessage() for r in rec.records]}


def test_bundled_run_writes_every_format_maps_every_face_and_balances(bundled):
    d = bundled["out"]
    stem = CONFIG.stem
    for name in (f"{stem}.h5", f"{stem}.inp", f"{stem}.bdf", f"{stem}_design_phase.xdmf"):
        assert (d / name).exists(), name
    assert len(list(d.glob("*.vtu"))) == len(bundled["manifest"]["cases"])
    assert not [w for w in bundled["warnings"] if "farther than" in w], bundled["warnings"]
    meta = bundled["manifest"]["metadata"]
    res = bundled["stage"].equilibrium_residuals
    assert len(res) == 13
    for r in res:
        assert r["balanced"] and r["relative_residual"] < 1e-12
        pre = r["pre_balance"]
        # the quality figure: residual before the balance, mostly surge (no surge in strip theory)
        # measured on the trimmed SWATH 4: force 1.9-6.2 %, moment 2.5-15.1 % (phase 0,
        # where the net pressure moment is small); bounds 1.3 x the measured worst, so a
        # mapping or mass change that doubles the imbalance fails
        assert 0 < pre["force_relative"] < 0.08 and pre["moment_relative"] < 0.20
        assert pre["surge_relative"] <= pre["force_relative"] + 1e-15
    assert meta["mapping_sections"]["far_after"] == 0
    assert meta["wetted_skin"].startswith("the faces of cell set 'WETTED'")
    # the manifest carries the same residuals as the summary
    for c, r in zip(bundled["manifest"]["cases"], res):
        assert c["name"] == r["case"] and c["definition"]["balance"]["pre_balance"] == r["pre_balance"]


def _trim_deck(src: Path, dst_dir: Path, keep_steps) -> Path:
    """Copy of a deck with only some *STEP blocks (the includes are copied too)."""
    text = src.read_text()
    head, *steps = re.split(r"(?m)^(?=\*\* step \d+: case )", text)
    keep = [steps[k - 1] for k in keep_steps]
    dst_dir.mkdir(parents=True, exist_ok=True)
    for block in keep:
        inc = re.search(r"\*INCLUDE, INPUT=(\S+)", block).group(1)
        shutil.copy(src.parent / inc, dst_dir / inc)
    out = dst_dir / src.name
    out.write_text(head + "".join(keep))
    return out


def _check_steps(ccx_exe, deck: Path, cases, reported, *, balanced: bool):
    """ccx on ``deck``; compare per step with the deck's own cards and ``reported``
    residuals (manifest); return rows (case, |P| N, reaction / |P|, error / |P|)."""
    pairs = ccx_step_reactions(ccx_exe, deck)
    assert len(pairs) == len(cases)
    rows = []
    for case, (st, R) in zip(cases, pairs):
        P = float(np.linalg.norm(st.pressure_force))
        res = np.asarray(reported[case]["residual_force"])
        # the deck states the reported loads (independent integration of its cards) ...
        assert np.allclose(st.force, res, rtol=0, atol=1e-7 * P), (case, st.force, res)
        # ... and ccx carries exactly minus their net force on its supports
        err = float(np.linalg.norm(R + res)) / P
        assert err < LEVEL, (case, R, res, P)
        if balanced:
            assert np.linalg.norm(R) < LEVEL * P, (case, R, P)
        rows.append((case, P, float(np.linalg.norm(R)) / P, err))
    return rows


@pytest.fixture(scope="module")
def ccx():
    return ccx_or_skip()


def test_bundled_deck_reactions_three_steps(bundled, ccx, tmp_path):
    names = [r["case"] for r in bundled["stage"].equilibrium_residuals]
    keep = [1, 2, 5]  # the design case, phases 0 and 90 deg
    deck = _trim_deck(bundled["out"] / f"{CONFIG.stem}.inp", tmp_path / "ccx", keep)
    rows = _check_steps(ccx, deck, [names[k - 1] for k in keep],
                        {r["case"]: r for r in bundled["stage"].equilibrium_residuals}, balanced=True)
    for r in rows:
        print("ccx step %-32s |P| %.4g N  |R|/|P| %.2e  error %.2e" % r)


@pytest.mark.slow
def test_bundled_deck_reactions_every_step(bundled, ccx, tmp_path):
    names = [r["case"] for r in bundled["stage"].equilibrium_residuals]
    deck = _trim_deck(bundled["out"] / f"{CONFIG.stem}.inp", tmp_path / "ccx", range(1, len(names) + 1))
    rows = _check_steps(ccx, deck, names, {r["case"]: r for r in bundled["stage"].equilibrium_residuals},
                        balanced=True)
    for r in rows:
        print("ccx step %-32s |P| %.4g N  |R|/|P| %.2e  error %.2e" % r)


def test_unbalanced_variant_reactions_equal_the_reported_residual(bundled, ccx, tmp_path):
    # the design wave of the midpoint M at 1e8 N m, balance=False, solved by ccx
    # (tests/figures_measured.py, whose figures the validation page reports)
    import figures_measured as fm

    r = fm.bundled_unbalanced(bundled["analysis"], bundled["cfg"], ccx, tmp_path)
    assert r["reported"] > 0.005  # a really unbalanced case (measured 2.0 %): the test can fail
    # the deck states the reported loads (independent integration of its cards) ...
    assert r["cards"] < 1e-7, r
    # ... and ccx carries exactly minus their net force on its supports
    assert r["error"] < LEVEL, r
    assert r["reaction"] == pytest.approx(r["reported"], abs=LEVEL)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    assert manifest["cases"][0]["name"] == r["case"]
    print("unbalanced ccx step %-24s |P| %.4g N  |R|/|P| %.4f (reported residual %.4f)  error %.2e"
          % (r["case"], r["pressure_resultant"], r["reaction"], r["reported"], r["error"]))


def test_bundled_nastran_loads_sum_to_the_manifest(bundled):
    text = (bundled["out"] / f"{CONFIG.stem}.bdf").read_text()
    cards = parse_bdf(text)
    grids = {int(f[0]): np.array([_nastran_float(v) for v in f[2:5]]) for f in cards["GRID"]}
    elems = {int(f[0]): [int(v) for v in f[2:6] if v] for f in cards.get("CQUAD4", [])}
    elems |= {int(f[0]): [int(v) for v in f[2:5] if v] for f in cards.get("CTRIA3", [])}
    sids = re.findall(r"^\s*LOAD = (\d+)", text, flags=re.M)
    res = bundled["stage"].equilibrium_residuals
    assert len(sids) == len(res)
    assert sum(line.startswith("SPC1") for line in text.splitlines()) == 3  # one component, 3-2-1
    # the config asks for the pressure as FORCE cards: the manifest records it, no PLOAD4 is written
    (nastran,) = [e for e in bundled["manifest"]["exports"] if e["format"] == "nastran"]
    assert nastran["options"] == {"pressure": "force"} == bundled["cfg"].data["output"]["nastran"]
    assert "PLOAD4" not in cards and len(cards["FORCE"]) > len(grids)
    ref = np.asarray(bundled["manifest"]["reference_point"])
    length = float(np.ptp(np.array(list(grids.values())), axis=0).max())
    for sid, r in zip(sids, res):
        fn = np.zeros(3)
        mn = np.zeros(3)
        for f in cards["FORCE"]:
            if f[0] == sid:
                F = _nastran_float(f[3]) * np.array([_nastran_float(v) for v in f[4:7]])
                fn += F
                mn += np.cross(grids[int(f[1])] - ref, F)
        # pressure and inertia in the same cards: their sum is the manifest's pressure + nodal
        # load, force and moment (10 significant digits per card: to 1e-9 of the gross load)
        assert np.allclose(fn, np.add(r["pressure_force"], r["nodal_force"]), rtol=0, atol=1e-9 * r["load_scale"])
        assert np.allclose(mn, np.add(r["pressure_moment"], r["nodal_moment"]), rtol=0,
                           atol=1e-9 * r["load_scale"] * length)


def test_element_sets_keep_file_order_whatever_the_hash_seed():
    """The deck a run writes must not depend on PYTHONHASHSEED: the element sets read from
    the bundled model come out in the order of the file (a set union used to reorder them
    from run to run, so two identical runs wrote different .inp/.vtu files)."""
    import os
    import subprocess
    import sys
    root = Path(__file__).resolve().parents[1]
    code = ("from swath_fe.loadcases.readers import read_target_mesh;"
            "print(list(read_target_mesh('examples/swath4_fe.inp').cell_sets))")
    outs = []
    for seed in ("1", "2", "3"):
        env = dict(os.environ, PYTHONHASHSEED=seed)
        r = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                           check=True, cwd=root)
        outs.append(r.stdout)
    assert outs[0] == outs[1] == outs[2]
    names = eval(outs[0])
    text = (root / "examples/swath4_fe.inp").read_text().upper()
    first_seen = [text.index(f"ELSET={n.upper()}") for n in names]
    assert first_seen == sorted(first_seen), names


# --------------------------------------------------------------------------------------
# MYSTRAN
# --------------------------------------------------------------------------------------
#: Issue 24's acceptance level for MYSTRAN: SPC forces = -(applied) within 1e-6 of |P|.
MYSTRAN_LEVEL = 1e-6
#: The SPC moment, relative to |P| times the model length: MYSTRAN's CQUAD4 is not in
#: moment equilibrium on warped elements (tests/test_mystran.py: 3e-4 on a box with 2 %
#: random warping, 2e-9 flat); measured on the bundled model 4.4e-6.
MYSTRAN_MOMENT_LEVEL = 2e-5


@pytest.fixture(scope="module")
def mystran():
    return mystran_or_skip()


def _bundled_cases(bundled):
    from swath_fe_plugins.hdf5_loadcases import read_hdf5

    return read_hdf5(bundled["out"] / f"{CONFIG.stem}.h5")


def _unbalanced_design_case(bundled, mesh):
    from swath_fe.loadcases import LoadCase, build_load_cases, design_wave

    dw = design_wave(bundled["analysis"], cut="crossdeck_midpoint", component="M", level=1.0e8)
    cs = build_load_cases(bundled["analysis"], mesh, [dw], balance=False)
    c = cs.cases[0]
    eq = c.equilibrium
    # really unbalanced (measured 2.0 % of |P|): the check can fail
    assert np.linalg.norm(eq.residual_force) > 0.005 * np.linalg.norm(eq.pressure_force)
    return LoadCase(name="unbalanced_" + c.name, definition=dict(c.definition), face_pressure=c.face_pressure,
                    nodal_force=c.nodal_force)


def _check_mystran(exe, cs, out_dir, *, pressure="force", subcases=None):
    """Run MYSTRAN on the nastran deck of ``cs``; per subcase assert SPC force and
    moment = -(the case's applied resultant) within MYSTRAN_LEVEL of |P|; return rows."""
    import swath_fe.exporters as ex
    from swath_fe_plugins.mystran import read_f06_table, run_mystran, support_resultant

    ex.export(cs, out_dir, formats=["nastran"], basename="mys", options={"nastran": {"pressure": pressure}})
    spc = read_f06_table(run_mystran(exe, out_dir / "mys.bdf"), "spc")
    assert sorted(spc) == list(range(1, len(cs) + 1))
    grids = {int(n): x for n, x in zip(cs.mesh.node_ids, cs.mesh.points)}
    length = float(np.ptp(cs.mesh.points, axis=0).max())
    rows = []
    for k, case in enumerate(cs.cases, start=1):
        F, M = support_resultant(spc[k], grids, cs.reference_point)
        eq = case.equilibrium
        P = float(np.linalg.norm(eq.pressure_force))
        ef = float(np.linalg.norm(F + eq.residual_force)) / P
        em = float(np.linalg.norm(M + eq.residual_moment)) / (P * length)
        assert ef < MYSTRAN_LEVEL and em < MYSTRAN_MOMENT_LEVEL, (case.name, F, eq.residual_force, M, eq.residual_moment)
        rows.append((case.name, P, float(np.linalg.norm(F)) / P, ef, em))
    return rows


def test_mystran_solves_the_bundled_cases_balanced(bundled, mystran, tmp_path):
    from swath_fe.loadcases import LoadCaseSet

    cs = _bundled_cases(bundled)
    keep = [cs.cases[k] for k in (0, 1, 4)]  # the design case, phases 0 and 90 deg
    red = LoadCaseSet(mesh=cs.mesh, cases=[*keep, _unbalanced_design_case(bundled, cs.mesh)],
                      metadata=dict(cs.metadata), reference_point=cs.reference_point)
    rows = _check_mystran(mystran, red, tmp_path)
    assert rows[-1][2] > 0.005  # the unbalanced subcase has reactions, equal to minus its residual
    for r in rows:
        print("mystran subcase %-40s |P| %.4g N  |SPC|/|P| %.2e  force error %.1e  moment error %.1e" % r)


@pytest.mark.slow
def test_mystran_solves_every_bundled_subcase(bundled, mystran, tmp_path):
    rows = _check_mystran(mystran, _bundled_cases(bundled), tmp_path)
    assert len(rows) == 13
    for r in rows:
        print("mystran subcase %-40s |P| %.4g N  |SPC|/|P| %.2e  force error %.1e  moment error %.1e" % r)


@pytest.mark.slow
def test_mystran_reads_the_bundled_pload4_deck_one_subcase_at_a_time(bundled, mystran, tmp_path):
    """The PLOAD4 form of the bundled deck (the exporter's default, which the bundled
    config overrides), one subcase per MYSTRAN run (the multi-subcase PLOAD4 bug does not
    apply): the same balance."""
    from swath_fe.loadcases import LoadCaseSet

    cs = _bundled_cases(bundled)
    for k in (0, 4):
        one = LoadCaseSet(mesh=cs.mesh, cases=[cs.cases[k]], metadata=dict(cs.metadata),
                          reference_point=cs.reference_point)
        (row,) = _check_mystran(mystran, one, tmp_path / str(k), pressure="pload4")
        print("mystran PLOAD4 subcase %-33s |P| %.4g N  |SPC|/|P| %.2e  force error %.1e  moment error %.1e" % row)


def mystran_on_written_deck(exe, loadcases: Path, work: Path) -> list[tuple]:
    """MYSTRAN on the Nastran deck a run wrote, as written, all subcases in one run.

    ``loadcases`` is the run's ``loadcases`` folder (its manifest.json and .bdf); the deck
    is copied to ``work`` (MYSTRAN writes its files beside it).  Per subcase (in the
    manifest's case order, checked against the deck's LABELs): MYSTRAN's applied loads
    (its OLOAD table) equal the deck's own FORCE cards grid by grid (so the loads of
    that subcase, not another's, were applied: the PLOAD4 bug showed there), and the SPC
    force equals minus the applied load, ``|SPC + applied| / |P| < MYSTRAN_LEVEL``, with
    the applied load and |P| = |pressure_force| from the manifest; the moment likewise
    below MYSTRAN_MOMENT_LEVEL of |P| times the model length.

    Returns rows (case, |P| N, |SPC|/|P|, force error / |P|, moment error / (|P| L)).
    """
    from swath_fe_plugins.mystran import read_f06_table, run_mystran, support_resultant

    manifest = json.loads((loadcases / "manifest.json").read_text())
    (nastran,) = [e for e in manifest["exports"] if e["format"] == "nastran"]
    (bdf,) = [f["path"] for f in nastran["files"]]
    work.mkdir(parents=True, exist_ok=True)
    deck = work / Path(bdf).name
    shutil.copy(loadcases / bdf, deck)
    text = deck.read_text()
    cards = parse_bdf(text)
    grids = {int(f[0]): np.array([_nastran_float(v) for v in f[2:5]]) for f in cards["GRID"]}
    labels = re.findall(r"^\s*LABEL = (.*)$", text, flags=re.M)
    sids = re.findall(r"^\s*LOAD = (\d+)", text, flags=re.M)
    cases = manifest["cases"]
    assert labels == [c["name"] for c in cases] and len(sids) == len(cases)
    f06 = run_mystran(exe, deck)
    spc, applied = read_f06_table(f06, "spc"), read_f06_table(f06, "applied")
    assert sorted(spc) == sorted(applied) == list(range(1, len(cases) + 1))
    ref = np.asarray(manifest["reference_point"])
    length = float(np.ptp(np.array(list(grids.values())), axis=0).max())
    rows = []
    for k, (case, sid) in enumerate(zip(cases, sids), start=1):
        eq = {key: np.asarray(v) for key, v in case["equilibrium"].items() if isinstance(v, list)}
        P = float(np.linalg.norm(eq["pressure_force"]))
        want: dict[int, np.ndarray] = {}
        for f in cards["FORCE"]:
            if f[0] == sid:
                g = int(f[1])
                want[g] = want.get(g, 0.0) + _nastran_float(f[3]) * np.array([_nastran_float(v) for v in f[4:7]])
        got = applied[k]
        big = max(float(np.abs(v).max()) for v in want.values())
        assert set(got) == set(want), (case["name"], len(got), len(want))
        # the F06 prints 7 significant digits
        assert max(float(np.abs(got[g][:3] - want[g]).max()) for g in want) < 1e-6 * big, case["name"]
        F, M = support_resultant(spc[k], grids, ref)
        ef = float(np.linalg.norm(F + eq["residual_force"])) / P
        em = float(np.linalg.norm(M + eq["residual_moment"])) / (P * length)
        assert ef < MYSTRAN_LEVEL and em < MYSTRAN_MOMENT_LEVEL, (case["name"], F, eq["residual_force"], M)
        rows.append((case["name"], P, float(np.linalg.norm(F)) / P, ef, em))
    return rows


@pytest.mark.slow
def test_mystran_solves_the_deck_the_bundled_config_writes(bundled, mystran, tmp_path):
    """Issue 24's acceptance line: the .bdf the bundled run wrote (the full frequency
    grid of examples/swath4.toml, 13 subcases: the design case and its phase set), as
    written, in one MYSTRAN run."""
    rows = mystran_on_written_deck(mystran, bundled["out"], tmp_path)
    assert len(rows) == len(bundled["manifest"]["cases"]) == 13
    for r in rows:
        print("mystran written-deck subcase %-28s |P| %.4g N  |SPC|/|P| %.2e  force error %.1e  moment error %.1e" % r)
