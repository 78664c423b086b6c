"""Tutorial 1: the SWATH 4 run, and its results read back from results.h5.

Run it from the repository root::

    python docs/tutorials/swath4_results.py --out out/tutorial_swath4            # the full run (`make run`)
    python docs/tutorials/swath4_results.py --out out/tutorial_swath4 --quick    # a reduced grid, seconds

The test suite runs it with ``--quick`` (tests/test_docs.py).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import h5py
import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def quick_config(out_dir: Path) -> Path:
    """examples/swath4.toml on a reduced grid (8 stations, one panel level, 14 frequencies,
    no adaptation; the 3D check on 600 panels at 4 frequencies), written into ``out_dir``:
    what the test suite runs."""
    text = (ROOT / "examples" / "swath4.toml").read_text()
    text = text.replace('file = "swath4.stl"', f'file = "{ROOT / "examples" / "swath4.stl"}"')
    text = text.replace('target_mesh = "swath4_fe.inp"', f'target_mesh = "{ROOT / "examples" / "swath4_fe.inp"}"')
    text = text.replace("[stations]\nn = 40", "[stations]\nn = 8\nrichardson = false")
    text = text.replace("[hydro]\n", "[hydro]\npanels = 600\n").replace("n_frequencies = 5", "n_frequencies = 4")
    text += "\n[frequencies]\nn = 14\nadapt = false\n"
    out_dir.mkdir(parents=True, exist_ok=True)
    path = out_dir / "swath4_quick.toml"
    path.write_text(text)
    return path


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path("out/tutorial_swath4"))
    ap.add_argument("--quick", action="store_true", help="a reduced grid (seconds, for the tests)")
    args = ap.parse_args(argv)

    # [run]
    from swath_fe.config import load_config
    from swath_fe.pipeline import run

    config = quick_config(args.out.parent) if args.quick else ROOT / "examples" / "swath4.toml"
    cfg = load_config(config)
    result = run(cfg, args.out)
    # [run]

    # [read-back]
    with h5py.File(args.out / "results.h5", "r") as f:
        omega = f["frequencies/omega"][()]                    # (n,) rad/s
        lam_bm = f["frequencies/lambda_over_bm"][()]          # (n,) wavelength / overall beam
        loads = f["loads/strip"]
        cuts = list(loads.attrs["cuts"])                      # cut names
        components = list(loads.attrs["components"])          # V2, V3, M
        integrated = loads["integrated"][()]                  # (n_cut, n, 5 sources, 3) complex, N and N m per m
        rao = f["motions/strip/rao"][()]                      # (n, 5) sway, heave, roll, pitch, yaw
        modes = list(f["motions/strip"].attrs["modes"])
    # [read-back]

    # [peak]
    total = integrated.sum(axis=2)                            # the sum over the five sources
    M = total[cuts.index("crossdeck_midpoint"), :, components.index("M")]
    k = int(np.argmax(np.abs(M)))
    print(f"midpoint M peak {abs(M[k]):.4g} N m per m of wave amplitude at omega = {omega[k]:.3f} rad/s "
          f"(lambda / B_m = {lam_bm[k]:.2f})")
    print(f"roll RAO there: {abs(rao[k, modes.index('roll')]):.4g} rad/m")
    # [peak]

    # [summary]
    summary = json.loads((args.out / "summary.json").read_text())
    peak = summary["loads"]["crossdeck_midpoint"]["M"]
    # the reported peak skips the samples inside the bands of the 2D gap resonances, so on a
    # coarse grid it can be another sample than the plain maximum above
    print(f"summary.json: midpoint M peak {peak['peak']:.4g} N m/m at lambda / B_m = {peak['lambda_over_bm_peak']:.2f}")
    for st in peak["statistics"]:
        print(f"  {st['sea_state']}: significant {st['significant_amplitude']:.3g} N m, "
              f"most probable maximum {st['mpm']:.3g} N m, Tz {st['tz']:.2f} s")
    # [summary]
    return {"omega": omega, "M": M, "summary": summary, "result": result}


if __name__ == "__main__":
    main()
    sys.exit(0)
