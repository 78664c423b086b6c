#!/usr/bin/env python
"""Timing of swath_fe.statistics.response: response statistics on a 100-frequency grid.

Run: ``.venv/bin/python benchmarks/bench_spectra.py``. Prints the mean wall time
per call of :func:`response_statistics` (no pole, two poles) and of a 20-point
Hs sweep with the Pierson-Moskowitz spectrum, as used for the report's Figs. 20-22.
"""

from __future__ import annotations

import time

import numpy as np

from swath_fe.statistics import (
    Jonswap,
    PiersonMoskowitz,
    PoleTerm,
    SpectralResonance,
    response_statistics,
    significant_amplitude_vs_hs,
)


def _timeit(fn, repeat: int) -> float:
    fn()
    t0 = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - t0) / repeat


def main() -> None:
    w = np.linspace(0.2, 4.0, 100)
    h = 1.0 / (1.0 - (w / 1.2) ** 2 - 0.3j * w)
    poles = [
        PoleTerm.from_resonance(SpectralResonance(0.9, 1e4), peak=20.0),
        PoleTerm.from_resonance(SpectralResonance(1.7, 1e6), peak=-5.0j),
    ]
    h_total = h + sum(p(w) for p in poles)
    spec = Jonswap(3.0, 8.0)
    t_plain = _timeit(lambda: response_statistics(w, h, spec, duration=10800.0), 50)
    t_poles = _timeit(lambda: response_statistics(w, h_total, spec, resonances=poles, duration=10800.0), 50)
    hs = np.linspace(0.5, 10.0, 20)
    t_sweep = _timeit(lambda: significant_amplitude_vs_hs(w, h, PiersonMoskowitz, hs, energy_tolerance=1.0), 5)
    print(f"response_statistics, 100 frequencies:           {1e3 * t_plain:7.2f} ms")
    print(f"response_statistics, 100 frequencies, 2 poles:  {1e3 * t_poles:7.2f} ms")
    print(f"significant_amplitude_vs_hs, 20 Hs (PM):        {1e3 * t_sweep:7.2f} ms")


if __name__ == "__main__":
    main()
