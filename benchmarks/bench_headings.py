"""Benchmark: the cost of the heading axis in the strip analysis (issue 22, "Cost: strip").

Runs :func:`swath_fe.analysis.analyse` on SWATH 4 (examples/swath4.toml, its
own stations, panels and adaptive grid) with ``headings = (90,)`` and with the
seven headings 0, 30, ..., 180 under each ``oblique_model`` ("exact": the
long-cylinder problem, the default; "strip": the Salvesen-Tuck-Faltinsen
approximation, whose headings share the sections' 2D matrices), back to back
in this process, and prints the wall and CPU time of each and their ratio to
the beam-sea run (the issue asks for at most 1.5).

Usage: python benchmarks/bench_headings.py [--stations N] [--quick] [--floor]
  --quick: 12 stations and the base grid without adaptation (a smoke run)
  --floor: where the exact problem's cost lies, in one process (workers = 1, after a
           warm-up run): the seven headings exact, then again with its correction
           C = G_k - G_2D(m0) replaced by zeros (a timing floor only: those results
           are not the long-cylinder problem's), and under the strip approximation
"""

from __future__ import annotations

import argparse
import resource
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
SEVEN = (0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0)


def _timed(fn):
    c0 = time.process_time()
    ch0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    out = fn()
    ch1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = time.process_time() - c0 + (ch1.ru_utime - ch0.ru_utime) + (ch1.ru_stime - ch0.ru_stime)
    return out, time.perf_counter() - t0, cpu


LOADS = ("M", "V2", "Mpitch", "Myaw")


def _peaks(a) -> dict:
    """{heading: {load: max |H| over the headings' grid outside the gap spikes}} at the centreplane cut."""
    cut = "crossdeck_midpoint"
    out = {}
    for b in a.headings:
        r = a.heading(b)
        keep = ~a.gap_spike_mask(np.asarray(r.loads.omega), heading=b)
        row = {}
        for n in LOADS:
            h = r.loads.global_total(n) if n in ("Mpitch", "Myaw") else r.loads.total(cut, n)
            row[n] = float(np.abs(np.asarray(h)[keep]).max())
        out[b] = row
    return out


def _ratio(s: float, e: float, scale: float) -> str:
    """strip / exact, or "~0" where both vanish (below 1e-6 of the load's largest peak over the headings)."""
    return "~0" if max(s, e) < 1e-6 * scale else f"{s / e:.3f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--stations", type=int, default=None)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--models", nargs="+", default=["exact", "strip"], choices=["exact", "strip"],
                    help="oblique_model values to time at seven headings (default both)")
    ap.add_argument("--floor", action="store_true",
                    help="time the exact headings with their correction term free (in one process)")
    args = ap.parse_args()
    if args.floor:
        return floor(args)
    from swath_fe.analysis import analyse
    from swath_fe.config import load_config
    from swath_fe.procpool import single_thread_blas

    cfg = load_config(ROOT / "examples" / "swath4.toml")
    kw = {}
    if args.quick:
        kw.update(n_stations=12, adapt=False)
    if args.stations:
        kw["n_stations"] = args.stations
    hull, mass = cfg.hull(), cfg.mass()
    rows = []
    peaks = {}
    with single_thread_blas():
        for hs, model in [((90.0,), "exact")] + [(SEVEN, m) for m in args.models]:
            st = cfg.settings(headings=hs, oblique_model=model, **kw)
            a, wall, cpu = _timed(lambda: analyse(hull, st, mass))
            rows.append((hs, model, wall, cpu))
            if len(hs) > 1:
                peaks[model] = _peaks(a)
            label = ", ".join(f"{h:g}" for h in hs) + ("" if len(hs) == 1 else f" ({model})")
            print(f"headings {label:<36s} wall {wall:6.1f} s  CPU (with workers) {cpu:6.1f} s  "
                  f"{a.omega.size} frequencies, {len(a.stations)} stations", flush=True)
    (_, _, w1, c1) = rows[0]
    for hs, model, w7, c7 in rows[1:]:
        print(f"7 headings ({model}) / 1 heading: wall {w7 / w1:.2f}, CPU {c7 / c1:.2f}  (target: at most 1.5)")
    if {"exact", "strip"} <= set(peaks):
        print("\nthe strip approximation's peaks / the exact long-cylinder problem's, per load and heading "
              "(centreplane cut; gap spikes screened as in the summary):")
        print("| heading | " + " | ".join(LOADS) + " |")
        print("| --- |" + " --- |" * len(LOADS))
        for b in SEVEN:
            if b == 90.0:
                continue
            print(f"| {b:g} | " + " | ".join(_ratio(peaks["strip"][b][n], peaks["exact"][b][n],
                                                    max(r[n] for r in peaks["exact"].values())) for n in LOADS) + " |")

class _FreeCorrection:
    """Stands in for swath_fe.hydro.oblique._CorrectionIntegrals with zero matrices: the exact
    problem's cost without its correction C (what the section matrices at m0, their factorisation and
    everything downstream cost; a timing floor, not a result)."""

    def __init__(self, field, src, nb, cos_beta, method):
        self.m, self.n, self.nb = field.shape[0], src.n, nb
        self.plan = type("Plan", (), {"n": 1})()

    def matrices(self, K, m0):
        return (np.zeros((len(K), self.m, self.n), dtype=complex), np.zeros((len(K), self.m, self.nb), dtype=complex))


def floor(args) -> None:
    """--floor: see the module docstring."""
    import swath_fe.hydro.oblique as oblique
    from swath_fe.analysis import analyse
    from swath_fe.config import load_config
    from swath_fe.procpool import single_thread_blas

    cfg = load_config(ROOT / "examples" / "swath4.toml")
    kw = dict(workers=1)
    if args.quick:
        kw.update(n_stations=12, adapt=False)
    if args.stations:
        kw["n_stations"] = args.stations
    hull, mass = cfg.hull(), cfg.mass()
    with single_thread_blas():
        def run(hs, model="exact"):
            return _timed(lambda: analyse(hull, cfg.settings(headings=hs, oblique_model=model, **kw), mass))[1:]

        run((90.0,))  # warm-up: the first analysis in a process pays its lazy imports and tables
        w1, c1 = run((90.0,))
        print(f"90 alone (one process, warm): wall {w1:.1f} s, CPU {c1:.1f} s", flush=True)
        rows = [("7 headings, exact", run(SEVEN))]
        real = oblique._CorrectionIntegrals
        oblique._CorrectionIntegrals = _FreeCorrection
        try:
            rows.append(("7 headings, exact with C = 0 (timing floor)", run(SEVEN)))
        finally:
            oblique._CorrectionIntegrals = real
        rows.append(("7 headings, strip approximation", run(SEVEN, "strip")))
        for label, (w, c) in rows:
            print(f"{label:<46s} wall {w:6.1f} s  CPU {c:6.1f} s  / 90 alone: wall {w / w1:.2f}, CPU {c / c1:.2f}",
                  flush=True)


if __name__ == "__main__":
    main()
