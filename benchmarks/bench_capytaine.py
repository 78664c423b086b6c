"""Benchmark: the 3D backend (Capytaine) on SWATH 4 at the default panels.

Prints
  * the mesh build time and size;
  * where one frequency's time goes (``--profile``): Green-function
    assembly of the influence matrices S and D (hull + lid, y-symmetric
    blocks), their LU factorisation, the seven problems' right-hand sides
    and back-substitutions, the incident pressure and the project's own
    post-processing (forces and coefficients from the panel pressures);
  * seconds per frequency in one process (all seven potentials: incident,
    diffraction and five radiation modes, direct method, lid), wall and
    ``os.times()`` CPU, after a warm-up frequency;
  * with ``--convergence``: the midpoint M, V2 and the roll RAO at the
    default panels against 4,500 (4,864 panels), at lambda/B_overall = 3,
    3.5, 4 and 6 (the evidence for the default in swath_fe.hydro3d.mesh);
  * the whole compare run (strip analysis + 3D at the adaptive frequencies)
    on 2 local worker processes, as ``swath-fe run --compare`` does it, with
    the CPU time of this process and its workers;
  * the load average, since the machine is shared: the CPU seconds are the
    figure to compare across runs, the wall time depends on the other jobs.

Targets (issue 14): under 5 s per frequency per process; the compare run
under 4 minutes on 2 workers.

Usage: python benchmarks/bench_capytaine.py [--panels N] [--frequencies N] [--workers W]
                                            [--profile] [--convergence] [--skip-compare]
"""

from __future__ import annotations

import argparse
import math
import os
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _cpu(children: bool = False) -> float:
    t = os.times()
    return t.user + t.system + ((t.children_user + t.children_system) if children else 0.0)


def _load() -> str:
    return f"load average {' '.join(f'{v:.2f}' for v in os.getloadavg())} on {os.cpu_count()} CPUs"


def profile(be, omega: float) -> None:
    """Time the stages of one frequency with Capytaine's own engine calls."""
    import capytaine as cpt
    from capytaine.tools.block_circulant_matrices import lu_decompose

    from swath_fe.hydro3d.backend import MODES, from_pressures
    from swath_fe.hydro3d.capytaine_backend import DOF_NAMES

    body, solver = be._setup()
    eng, m = solver.engine, body.mesh_including_lid
    kw = dict(body=body, omega=omega, rho=be.rho, g=be.g, water_depth=np.inf)
    pbs = [cpt.DiffractionProblem(wave_direction=math.pi / 2, **kw)]
    pbs += [cpt.RadiationProblem(radiating_dof=DOF_NAMES[k], **kw) for k in MODES]
    gfp = dict(free_surface=pbs[0].free_surface, water_depth=pbs[0].water_depth, wavenumber=pbs[0].wavenumber)
    stages = []

    def stage(name, fn):
        c, t = _cpu(), time.perf_counter()
        r = fn()
        stages.append((name, time.perf_counter() - t, _cpu() - c))
        return r

    S, D = stage("Green function (S, D)", lambda: eng.build_matrices(
        m, m, **gfp, adjoint_double_layer=False, diagonal_term_in_double_layer=True))
    luD = stage("LU of D", lambda: lu_decompose(D))
    eng.last_computed_matrices = (S, luD)
    out = np.zeros((7, body.mesh.nb_faces), complex)

    def solves():
        for k, p in enumerate(pbs):
            out[1 + k] = np.asarray(solver.solve(p, keep_details=True, _check_wavelength=False).pressure)[body.hull_mask]

    stage("7 problems: S @ bc, back-substitution", solves)
    stage("incident pressure", lambda: cpt.bem.airy_waves.airy_waves_pressure(body.mesh.faces_centers, pbs[0]))
    stage("forces + coefficients (ours)", lambda: from_pressures("c", np.array([omega]), out[None], be.panels,
                                                                  be.rho, be.g, [0.0], {}))
    tot = sum(s[2] for s in stages)
    print(f"profile of one frequency ({m.nb_faces} faces with the lid, {type(m).__name__}):")
    for name, wall, cpu in stages:
        print(f"  {name:40s} wall {wall:6.2f} s  CPU {cpu:6.2f} s  ({100 * cpu / tot:4.1f} % of CPU)")


def convergence(hull, cfg, lam_over_b) -> None:
    from swath_fe.conventions import frequency_of_wavelength
    from swath_fe.geometry import overall_beam
    from swath_fe.hydro3d.analysis3d import analyse_3d
    from swath_fe.hydro3d.capytaine_backend import CapytaineBackend
    from swath_fe.hydro3d.mesh import DEFAULT_PANELS

    st = cfg.settings(workers=1)
    w = frequency_of_wavelength(np.asarray(lam_over_b) * overall_beam(hull=hull), st.g)
    got = {}
    for n in (DEFAULT_PANELS, 4500):
        be = CapytaineBackend(hull, panels=n, rho=st.rho, g=st.g)
        a3 = analyse_3d(hull, st, cfg.mass(), w, workers=1, backend=be)
        got[n] = (be.panels.n, a3)
    print(f"convergence: {got[DEFAULT_PANELS][0]} panels against {got[4500][0]}, "
          f"relative difference of |H| at lambda/B = {', '.join(f'{v:g}' for v in lam_over_b)}:")
    a, b = got[DEFAULT_PANELS][1], got[4500][1]
    for comp in ("M", "V2"):
        for label, fn in (("total", lambda x: x.loads.total("crossdeck_midpoint", comp)),
                          ("restrained", lambda x: sum(x.loads.by_potential("crossdeck_midpoint", comp)[s]
                                                       for s in ("incident", "diffracted")))):
            r = np.abs(fn(a)) / np.abs(fn(b)) - 1
            print(f"  midpoint {comp:2s} {label:10s} " + " ".join(f"{v:+.4f}" for v in r))
    r = np.abs(a.motions["roll"]) / np.abs(b.motions["roll"]) - 1
    print("  roll RAO            " + " ".join(f"{v:+.4f}" for v in r))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--panels", type=int, default=None, help="target face count (default: the package default)")
    ap.add_argument("--frequencies", type=int, default=24, help="3D frequencies of the compare run")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--convergence", action="store_true")
    ap.add_argument("--skip-compare", action="store_true")
    args = ap.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")

    from swath_fe.analysis import analyse
    from swath_fe.config import load_config
    from swath_fe.hydro3d.capytaine_backend import CapytaineBackend
    from swath_fe.hydro3d.compare import peak_table, run_compare
    from swath_fe.hydro3d.mesh import DEFAULT_PANELS, build_panel_mesh

    panels = args.panels or DEFAULT_PANELS
    cfg = load_config(ROOT / "examples" / "swath4.toml")
    hull = cfg.hull()
    t = time.perf_counter()
    pm = build_panel_mesh(hull, panels)
    t_mesh = time.perf_counter() - t
    print(f"mesh: {2 * pm.n_faces} panels + {2 * len(pm.lid_faces)} lid panels, {pm.n_stations} cuts, "
          f"built in {t_mesh:.2f} s (target {panels})")
    be = CapytaineBackend(hull, panels=panels, mesh=pm)
    w = np.sqrt(2 * np.pi * 9.81 / (np.array([3.0, 3.5, 4.0, 5.0]) * 28.35))
    t, c = time.perf_counter(), _cpu()
    be.solve_one(float(w[0]))
    t_first, c_first = time.perf_counter() - t, _cpu() - c
    if args.profile:
        profile(be, float(w[1]) * 1.01)
    res = be.solve(w[1:], workers=1)
    cpu = np.asarray(res.info["cpu_seconds"])
    print(f"1 process: first frequency {t_first:.1f} s wall, {c_first:.1f} s CPU (with set-up); then "
          f"{np.mean(res.seconds):.1f} s wall per frequency (min {res.seconds.min():.1f}, max {res.seconds.max():.1f}), "
          f"{cpu.mean():.2f} s CPU per frequency (min {cpu.min():.2f}, max {cpu.max():.2f})")
    print(_load())
    if args.convergence:
        convergence(hull, cfg, [3.0, 3.5, 4.0, 6.0])
    if args.skip_compare:
        return
    t, c = time.perf_counter(), _cpu(children=True)
    a = analyse(hull, cfg.settings(workers=args.workers), cfg.mass())
    t_strip = time.perf_counter() - t
    c_strip = _cpu(children=True) - c
    backend = CapytaineBackend(hull, panels=panels, mesh=pm)
    a3 = run_compare(a, cfg.mass(), n_frequencies=args.frequencies, workers=args.workers, backend=backend)
    t_all = time.perf_counter() - t
    c_3d = _cpu(children=True) - c - c_strip
    cpu3 = np.asarray(a3.hydro.info["cpu_seconds"])
    print(f"compare run, {args.workers} workers: strip {t_strip:.1f} s wall ({c_strip:.1f} s CPU), 3D {a3.seconds:.1f} s "
          f"wall for {a3.omega.size} frequencies ({a3.seconds * args.workers / a3.omega.size:.1f} s wall per frequency "
          f"per process; {cpu3.mean():.2f} s CPU per frequency in the workers, {c_3d:.1f} s CPU in all), "
          f"total {t_all:.1f} s wall")
    print(_load())
    for r in peak_table(a, a3):
        if r["location"] in ("crossdeck_midpoint", "motions"):
            print(f"  {r['location']:20s} {r['component']:5s} strip {r['strip_peak']:.4g} at lambda/B "
                  f"{r['strip_lambda_over_b']:.3g}; 3D {r['peak_3d']:.4g} at {r['lambda_over_b_3d']:.3g}; "
                  f"ratio {r['ratio']:.3f}")


if __name__ == "__main__":
    main()
