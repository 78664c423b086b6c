#!/usr/bin/env python
"""Parametric twin-hull generator: the report's SWATH CVA, SWATH 1, SWATH 4 and a catamaran.

Writes ``examples/<ship>.stl`` (binary STL, one closed watertight surface per
ship) and ``examples/<ship>.toml`` (the run configuration), deterministically:
rerunning the script rewrites byte-identical files.

    python examples/generate_swath.py            # write the STL and TOML files
    python examples/generate_swath.py --check    # also compare with Table 4

Source of the targets: DTNSRDC report 77-0061 (Curphey & Lee 1977), Table 4,
transcribed in ``shared/data/table4.json`` (imperial units, copied into
``TABLE4`` below; 1 ft = 0.3048 m, 1 long ton = 1016.047 kg, rho = 1025 kg/m^3).

Geometry of a SWATH (all assumptions; Table 4 gives only the integral values)
---------------------------------------------------------------------------
* Axes: x forward, y to port, z up.  The STL is in "CAD" placement: x = 0 at
  the aft end of the hull, keel (lowest point) at z = 0; the configs move it
  with ``translate = [-L/2, 0, 0]`` and ``draft = T`` so that the origin is at
  mid-length on the calm waterline.
* Main hull (one per side, centre at y = +-s/2): elliptic cross sections of
  beam B_m (Table 4 "maximum beam") and depth D, centred at z_c = -T + D/2, so
  the keel is at the draft T.  D is not in Table 4; it is solved so that the
  maximum sectional area of hull + strut below the waterline equals Table 4's
  "maximum sectional area" (the report's hull was roughly circular; with the
  printed B_m, T and area a circle does not fit, an ellipse of D < B_m does).
* Longitudinally the ellipse semi-axes are scaled by r_y(x), r_z(x): parallel
  middle body; an ellipsoidal nose of length L_n (r_y = r_z = sqrt(1 - s^2));
  a tapered tail of length L_t with r_z = 1 - (1 - e_z) s^2 and
  r_y = (1 - s^2)^k (the beam tapers faster than the depth, as on a SWATH
  hull with a fin-like tail; e_z = 0 gives a pointed tail, e_z > 0 a vertical
  knife-edge end).  k is fixed per ship (``SHAPE``); L_n, L_t and e_z are
  solved so that the displacement and the demihull projected side area match
  Table 4 AND the ship is trimmed: the longitudinal centre of buoyancy (LCB)
  lies on the centre of flotation (LCF, at mid-length since the strut is
  centred there).  An untrimmed fit (a short nose and a long tail) put the
  LCB 2-7 % of L ahead of the LCF, which no designer would accept and which
  couples heave and pitch through the hydrostatics.  The trimmed fit gives a
  longer, fuller nose and a shorter tail with a knife-edge end.
* Strut (one per side): vertical walls, waterplane half-thickness
  t(s)/2 = b0/2 (e + (1 - e)(1 - s^2)^q) over the strut length L_s = Table 4's
  waterline length, centred on the hull's mid-length, with blunt ends of
  thickness e b0 (e = 0.05).  b0 = Table 4 "waterline beam"; q is solved so
  that the waterplane area matches Table 4, read as the total of both struts
  (see table4.json notes).  The strut runs from the hull centre plane z_c up
  to the cross deck.
* Cross deck: a box over the strut length, spanning both struts plus an
  overhang of b0/4 outboard, centred on Table 4's neutral-axis height h with a
  depth of 0.6 h.  It is above water and does not affect any hydrostatic value.
* Overall length = hull length (the deck is shorter); hull separation = centre
  line to centre line of the main hulls.
* The surface is built as one closed surface: per station the outline of
  (hull ellipses U struts U deck) is computed in 2D, consecutive outlines are
  stitched, the planar faces where the strut/deck region begins and ends are
  ear-clipped, and the nose/tail tips collapse to a point/line.  No boolean
  union is needed and nothing overlaps.
* Faceting: ellipses are polygons with vertices on the ellipse (inscribed), so
  areas are about 0.1 % low; the fit is done on the exact shape and the check
  is done on the mesh.

Catamaran (no Table-4 counterpart)
----------------------------------
Two Wigley demihulls, y = +-(B/2)(1 - (2x/L)^2)(1 - (z/T)^2) below the
waterline, vertical topsides above it, a flat deck at the freeboard; L = 60 m,
B = 8 m, T = 3 m, separation 24 m.  The two demihulls are separate closed
bodies (no cross deck): a union of two disjoint watertight bodies is itself
watertight and nothing is counted twice.

Mass and cross-deck data in the configs
---------------------------------------
Total mass = displaced mass (the ``total_mass`` key is omitted); z_G = Table
4's VCG above the waterline; x_G = the LCB measured on the written mesh (the
ship floats level).  Table 4 gives no radii of gyration.  Roll is
left to the mass model (its default split: 20 % of each section's mass in the
struts, the cross-deck share set by z_G), which keeps z_G and the roll inertia
consistent; pitch 0.25 x L_oa and yaw 0.26 x L_oa are assumed.
"""

from __future__ import annotations

import argparse
import math
import sys
from dataclasses import asdict
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from swath_fe.geometry import Hull  # noqa: E402
from swath_fe.generator import (  # noqa: E402,F401  (the shapes live in the library)
    ACCEPT, DECK_DEPTH, FT, G, LONG_TON, MIN_RING, RHO, SHAPE, STRUT_END, TABLE4,
    CatamaranParams, SwathParams, build_catamaran, build_swath, fit_swath, table4_si, to_cad,
)

def _write_stl(path: Path, v: np.ndarray, f: np.ndarray) -> None:
    import trimesh

    mesh = trimesh.Trimesh(v, f, process=False)
    data = trimesh.exchange.stl.export_stl(mesh)
    path.write_bytes(data)


def _fmt(x) -> str:
    if isinstance(x, str):
        return '"' + x.replace('"', '\\"') + '"'
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_fmt(e) for e in x) + "]"
    if isinstance(x, int):
        return str(x)
    return repr(float(f"{float(x):.12g}"))


def _toml(tables: dict, header: str) -> str:
    lines = [header.rstrip(), ""]
    for name, tab in tables.items():
        lines.append(f"[{name}]")
        for k, val in tab.items():
            if k.startswith("#"):
                lines.append(f"# {val}")
            else:
                lines.append(f"{k} = {_fmt(val)}")
        lines.append("")
    return "\n".join(lines)


def radii_of_gyration(length_overall: float, overall_beam: float) -> dict:
    """Assumed pitch and yaw radii of gyration (Table 4 has none), m.  Roll
    follows from the mass model's split (``overall_beam`` is unused)."""
    return dict(
        radius_of_gyration_pitch=0.25 * length_overall,
        radius_of_gyration_yaw=0.26 * length_overall,
    )


def swath_config(key: str, p: SwathParams, x_g: float) -> str:
    ref = table4_si(key)
    mass = {"#0": "total_mass (kg) omitted: defaults to the displaced mass; x_g = the mesh's LCB (trimmed)",
            "x_g": x_g, "z_g": ref["vcg_above_waterline"]}
    mass["#1"] = "radii of gyration: Table 4 gives none; roll from the mass model's split, pitch 0.25 L, yaw 0.26 L (assumed)"
    mass.update(radii_of_gyration(ref["length_overall"], ref["hull_separation"] + ref["demihull_beam_max"]))
    refd = {"source": "DTNSRDC 77-0061 Table 4, converted to SI (1 ft = 0.3048 m, 1 LT = 1016.047 kg)"}
    for k in ("name", "model", "scale_ratio", "length_overall", "length_waterline", "draft",
              "demihull_beam_waterline", "demihull_beam_max", "hull_separation", "displacement",
              "waterplane_area", "demihull_projected_side_area", "demihull_max_sectional_area",
              "neutral_axis_height", "vcg_above_waterline", "gm_transverse", "heave_period"):
        refd[k] = ref[k]
    refd["#0"] = "waterplane_area is the total of both struts; side and sectional areas are per demihull"
    if key == "swath1":
        refd["#1"] = "gm_transverse 87.55 ft as printed is suspect (geometry gives BM ~ 33 ft): derive GM from geometry and z_g"
        refd["gm_transverse_suspect"] = True
    tables = {
        "hull": {
            "file": f"{key}.stl", "units": "m", "scale": 1.0,
            "#0": "the STL has x = 0 at the aft end and the keel at z = 0",
            "translate": [-p.length / 2, 0.0, 0.0], "draft": p.draft, "twin": True,
        },
        "stations": {"n": 40},
        "environment": {"rho": RHO, "g": G},
        "mass": mass,
        "crossdeck": {"neutral_axis_height": ref["neutral_axis_height"],
                      "#0": "deck box in the mesh, m above the waterline",
                      "box_bottom": p.deck_bottom, "box_top": p.deck_top},
        "reference": refd,
        "generator": {"#0": "shape parameters written by examples/generate_swath.py (m)",
                      **{k: v for k, v in asdict(p).items()}},
    }
    if key == "swath4":
        # `make run`'s example: a cheap 3D check of the strip peak, so the run
        # states its modelling error beside the discretisation error (issue 25)
        tables["hydro"] = {"#0": "3D check of the modelling error: 5 Capytaine frequencies around the strip peak of the midpoint M",
                           "compare": True, "compare_frequencies": "peak", "n_frequencies": 5}
    if key in FE_MODELS:
        tables["load_cases"] = {"#0": "the whole-ship FE shell model built by examples/build_fe_model.py from [generator]",
                                "target_mesh": f"{key}_fe.inp"}
        tables["output"] = {"formats": ["hdf5", "meshio", "calculix", "nastran"]}
        # the deck then solves balanced in MYSTRAN too (it applies the last subcase's
        # PLOAD4 to every subcase); same resultant and moment per face (docs/guide/mystran.md)
        tables["output.nastran"] = {
            "#0": "pressure as nodal FORCE cards: MYSTRAN 18 misreads PLOAD4 in decks of several subcases",
            "pressure": "force"}
    return _toml(tables, f"# {ref['name']}: configuration written by examples/generate_swath.py; edit the script, not this file.")


def catamaran_config(p: CatamaranParams, x_g: float) -> str:
    mass = {"#0": "total_mass (kg) omitted: defaults to the displaced mass; x_g = the mesh's LCB (trimmed)",
            "x_g": x_g, "z_g": 2.0,
            "#1": "z_g and radii of gyration assumed (no source data)"}
    mass.update(radii_of_gyration(p.length, p.separation + p.beam))
    tables = {
        "hull": {"file": "catamaran.stl", "units": "m", "scale": 1.0,
                 "#0": "the STL has x = 0 at the aft end and the keel at z = 0",
                 "translate": [-p.length / 2, 0.0, 0.0], "draft": p.draft, "twin": True},
        "stations": {"n": 40},
        "environment": {"rho": RHO, "g": G},
        "mass": mass,
        "crossdeck": {"neutral_axis_height": p.freeboard + 1.0,
                      "#0": "no cross deck in the mesh; assumed 1 m above the demihull decks"},
        "reference": {"source": "none: Wigley catamaran defined by the generator",
                      "name": "Wigley catamaran", "length_overall": p.length, "length_waterline": p.length,
                      "draft": p.draft, "demihull_beam_waterline": p.beam, "demihull_beam_max": p.beam,
                      "hull_separation": p.separation,
                      "displacement": RHO * 2 * (4.0 / 9.0) * p.length * p.beam * p.draft},
        "generator": {**asdict(p)},
    }
    return _toml(tables, "# Wigley catamaran: configuration written by examples/generate_swath.py; edit the script, not this file.")


SHIPS = ("swath_cva", "swath1", "swath4")
#: Ships whose config uses a whole-ship FE model (examples/build_fe_model.py) as the load-case target.
FE_MODELS = ("swath4",)


def generate(outdir: Path = HERE) -> dict[str, Path]:
    """Write every example STL and TOML; return the config paths."""
    outdir.mkdir(parents=True, exist_ok=True)
    paths = {}
    for key in SHIPS:
        p = fit_swath(key)
        v, f = build_swath(p)
        _write_stl(outdir / f"{key}.stl", to_cad(v, p.length, p.draft), f)
        # the LCB of the file as read back (float32 STL), so that LCG = LCB exactly
        paths[key] = outdir / f"{key}.toml"
        paths[key].write_text(swath_config(key, p, 0.0), encoding="utf-8")
        paths[key].write_text(swath_config(key, p, _mesh_lcb(paths[key])), encoding="utf-8")
    c = CatamaranParams()
    v, f = build_catamaran(c)
    _write_stl(outdir / "catamaran.stl", to_cad(v, c.length, c.draft), f)
    paths["catamaran"] = outdir / "catamaran.toml"
    paths["catamaran"].write_text(catamaran_config(c, 0.0), encoding="utf-8")
    paths["catamaran"].write_text(catamaran_config(c, _mesh_lcb(paths["catamaran"])), encoding="utf-8")

    # build_fe_model.py lies next to this script; load it from there, whether
    # this file runs as a script or is imported by path (the tests), and
    # whatever sys.path holds
    import importlib.util

    spec = importlib.util.spec_from_file_location("build_fe_model", Path(__file__).with_name("build_fe_model.py"))
    build_fe_model = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, build_fe_model)  # its dataclasses look their module up there
    build_fe_model = sys.modules[spec.name]
    if build_fe_model.__spec__ is spec:
        spec.loader.exec_module(build_fe_model)

    for key in FE_MODELS:
        build_fe_model.main(["--config", str(paths[key])])
    for key, cfg in paths.items():
        # the STL is float32: make sure the file, as read back, is still closed
        hull, _ = load_config_hull(cfg)
        if not hull.watertight:
            raise RuntimeError(f"{cfg.with_suffix('.stl')} is not watertight after writing")
    return paths


def _mesh_lcb(config: Path) -> float:
    """LCB of the hull of a config (m from mid-length), rounded to 0.1 mm."""
    hull, cfg = load_config_hull(config)
    return round(float(hull.hydrostatics(rho=cfg["environment"]["rho"]).lcb), 4)


def load_config_hull(config: Path) -> tuple[Hull, dict]:
    """Load the hull of a config file (the [hull] table), returning (hull, config dict)."""
    import tomllib

    cfg = tomllib.loads(Path(config).read_text(encoding="utf-8"))
    h = cfg["hull"]
    hull = Hull.from_file(
        Path(config).parent / h["file"], units=h.get("units", "m"), scale=h.get("scale", 1.0),
        translate=h.get("translate", (0, 0, 0)), draft=h.get("draft"), twin=h.get("twin"),
    )
    return hull, cfg


TRIM_TOL = 0.01  # |LCB - LCF| / L accepted for a trimmed example hull

COMPARED = (
    ("length_overall", "L_oa", "m"),
    ("length_waterline", "L_wl", "m"),
    ("draft", "draft", "m"),
    ("demihull_beam_waterline", "b_wl demihull", "m"),
    ("demihull_beam_max", "B_max demihull", "m"),
    ("hull_separation", "separation", "m"),
    ("displacement", "displacement", "t"),
    ("waterplane_area", "A_wp total", "m2"),
    ("demihull_projected_side_area", "A_side demihull", "m2"),
    ("demihull_max_sectional_area", "A_max demihull", "m2"),
)


def measured(hull: Hull, rho: float = RHO) -> dict:
    """The Table-4 quantities measured on a hull mesh (SI; displacement in kg)."""
    hs = hull.hydrostatics(rho=rho)
    pa = hull.particulars()
    return dict(
        length_overall=pa.length_overall, length_waterline=pa.length_waterline, draft=pa.draft,
        demihull_beam_waterline=pa.beam_waterline_demihull, demihull_beam_max=pa.beam_max_demihull,
        hull_separation=pa.hull_separation, displacement=hs.displacement,
        waterplane_area=hs.waterplane_area, demihull_projected_side_area=hs.side_area_demihull,
        demihull_max_sectional_area=pa.max_section_area_demihull,
    )


def compare(config: Path) -> list[tuple[str, str, float, float, float]]:
    """Rows (label, unit, Table 4, mesh, relative error) for one ship config."""
    hull, cfg = load_config_hull(config)
    ref = cfg["reference"]
    got = measured(hull, cfg["environment"]["rho"])
    rows = []
    for key, label, unit in COMPARED:
        r, g = ref[key], got[key]
        scale = 1e-3 if unit == "t" else 1.0
        rows.append((label, unit, r * scale, g * scale, g / r - 1))
    return rows


def check(paths: dict[str, Path]) -> bool:
    ok = True
    for key in SHIPS:
        rows = compare(paths[key])
        print(f"\n{TABLE4[key]['name']}  ({paths[key].name})")
        print(f"  {'quantity':<18}{'unit':>5}{'Table 4':>14}{'mesh':>14}{'error':>9}")
        for label, unit, r, g, e in rows:
            flag = "" if abs(e) <= ACCEPT else "  <-- exceeds 3 %"
            ok &= abs(e) <= ACCEPT
            print(f"  {label:<18}{unit:>5}{r:>14.2f}{g:>14.2f}{100 * e:>8.2f}%{flag}")
        hull, cfg = load_config_hull(paths[key])
        hs = hull.hydrostatics(z_g=cfg["mass"]["z_g"])
        gm_ref = cfg["reference"]["gm_transverse"]
        note = " (printed value suspect)" if cfg["reference"].get("gm_transverse_suspect") else ""
        hs0 = hull.hydrostatics(rho=cfg["environment"]["rho"])
        trim = (hs0.lcb - hs0.lcf) / cfg["reference"]["length_overall"]
        ok &= abs(trim) <= TRIM_TOL and abs(cfg["mass"]["x_g"] - hs0.lcb) <= 1e-3
        print(f"  trim: LCB {hs0.lcb:+.3f} m, LCF {hs0.lcf:+.3f} m, LCB - LCF = {100 * trim:+.3f} % of L "
              f"(tolerance {100 * TRIM_TOL:.0f} %); config x_g = {cfg['mass']['x_g']:+.4f} m"
              + ("" if abs(trim) <= TRIM_TOL else "  <-- exceeds"))
        print(f"  info: GM_T from geometry and z_g = {hs.gm_t:.2f} m; Table 4 {gm_ref:.2f} m{note}; "
              f"BM_T = {hs.bm_t:.2f} m, z_B = {hs.vcb:.2f} m, faces = {hull.faces.shape[0]}")
    return ok


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=HERE, help="output directory (default: examples/)")
    ap.add_argument("--check", action="store_true", help="print the Table-4 comparison")
    args = ap.parse_args(argv)
    paths = generate(args.out)
    for k, pth in paths.items():
        stl = pth.with_suffix(".stl")
        print(f"wrote {stl} ({stl.stat().st_size / 1e6:.2f} MB) and {pth.name}")
    if args.check:
        return 0 if check(paths) else 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
