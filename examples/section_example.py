"""Hydrodynamics of the benchmark SWATH twin section, with its gap resonances.

Solves the twin section of circular main hulls (radius 1 m, axis 2 m deep,
centres at y = +/-4 m, 0.6 m struts) over lambda / B = 1 .. 20, locates the
near-trapped gap resonances, and writes a figure of the added mass, damping
and exciting forces, plus a JSON summary, to ``--out``.

Run: ``.venv/bin/python examples/section_example.py --out out/section``
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from swath_fe.files import atomic_path, write_text_atomic  # noqa: E402
from swath_fe.hydro import MODES, Section, solve  # noqa: E402
from swath_fe.hydro.resonance import find_resonances  # noqa: E402
from swath_fe.hydro.shapes import circle_strut  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("out/section"))
    args = ap.parse_args(argv)
    g, B = 9.81, 10.0
    sec = Section(circle_strut(), mirror=True)
    lam = np.geomspace(1.0, 20.0, 200) * B
    w = np.sqrt(2 * np.pi * g / lam)
    sol = solve(sec, w)
    res = find_resonances(sec, w.min(), w.max())
    # Resolve each resonance on the plot with a few points across its width.
    extra = np.concatenate([r.omega + np.linspace(-3, 3, 13) * r.half_width for r in res]) if res else np.zeros(0)
    if extra.size:
        s2 = solve(sec, extra)
        lam2 = 2 * np.pi * g / extra**2

    fig, axes = plt.subplots(3, 3, figsize=(12, 9), sharex=True)
    for i, m in enumerate(MODES):
        for row, (data, label) in enumerate(
            ((sol.added_mass[:, i, i], "added mass"), (sol.damping[:, i, i], "damping"), (np.abs(sol.excitation[:, i]), "|exciting force|"))
        ):
            ax = axes[row, i]
            ax.plot(lam / B, data, "-", lw=1.2, label="grid")
            if extra.size:
                d2 = (s2.added_mass[:, i, i], s2.damping[:, i, i], np.abs(s2.excitation[:, i]))[row]
                ax.plot(lam2 / B, d2, ".", ms=3, label="at resonances")
            ax.set_xscale("log")
            ax.set_title(f"{m} {label}")
            ax.grid(True, which="both", alpha=0.3)
    for r in res:
        for ax in axes.flat:
            ax.axvline(r.wavelength / B, color="r", lw=0.6, alpha=0.5)
    for ax in axes[-1]:
        ax.set_xlabel("wavelength / overall beam")
    fig.suptitle("Benchmark twin section: per unit length and wave amplitude (red: gap resonances)")
    fig.tight_layout()
    args.out.mkdir(parents=True, exist_ok=True)
    with atomic_path(args.out / "section_coefficients.png") as tmp:
        fig.savefig(tmp, dpi=110)
    plt.close(fig)
    summary = {
        "section": "benchmark twin: R = 1 m, axis depth 2 m, hull centres +/-4 m, strut 0.6 m",
        "n_panels_whole_section": int(sol.panels.n),
        "n_frequencies": int(w.size),
        "resonances": [
            {"omega": r.omega, "wavelength_over_B": r.wavelength / B, "q_factor": r.q_factor, "symmetry": r.symmetry}
            for r in res
        ],
        "max_energy_error": float(
            np.max(np.abs(np.diagonal(sol.damping_far_field - sol.damping, axis1=1, axis2=2)))
            / np.max(np.abs(np.diagonal(sol.damping, axis1=1, axis2=2)))
        ),
    }
    write_text_atomic(args.out / "section_summary.json", json.dumps(summary, indent=2) + "\n")
    print(f"{'lambda/B':>10} {'omega [rad/s]':>14} {'Q':>12} {'symmetry':>9}")
    for r in res:
        print(f"{r.wavelength / B:10.4f} {r.omega:14.6f} {r.q_factor:12.4g} {r.symmetry:>9}")
    print(f"wrote {args.out / 'section_coefficients.png'} and {args.out / 'section_summary.json'}")


if __name__ == "__main__":
    main()
