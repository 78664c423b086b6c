"""Reference run of the short-strut SWATH (tests/helpers_short_strut.py) with
4x panels at five frequencies, for the default-suite check of the pitch and
yaw error estimate (tests/test_error_estimate.py).

The frequencies are the five of the slow test's 89 judged points (its
selection rule: tests/test_error_estimate.py, the short-strut part) where the
run estimate of pitch and yaw (swath_fe.accuracy.moment_mode_errors) is
tightest and decides the estimate: pitch at 284.8 and 285.1 m (estimate 1.75
times the actual error) and yaw at 102.4, 107.2 and 112.3 m (1.1-1.3 times),
as measured on 2026-12-24.  Values at a frequency do not depend on the grid,
so the default run evaluated at these frequencies is the default run.

Writes short_strut_4x.json next to this file (about a minute on one core):

    .venv/bin/python tests/reference/short_strut_4x.py
"""

import json
import os
import sys
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from swath_fe.analysis import analyse  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

OMEGA = [0.46499441, 0.46521286, 0.74075043, 0.75818105, 0.77602182]  # rad/s


def main():
    from helpers_short_strut import PARAMS, Z_G, short_strut_case

    hull, settings, mass = short_strut_case()
    fine = analyse(hull, replace(settings, n_panels=4 * settings.n_panels, omega=np.asarray(OMEGA)), mass)
    doc = {
        "hull": "tests/helpers_short_strut.py",
        "params": {k: float(v) for k, v in vars(PARAMS).items()} if hasattr(PARAMS, "__dict__") else repr(PARAMS),
        "z_g": Z_G,
        "omega": list(map(float, fine.omega)),
        "n_panels": fine.settings.n_panels,
        "motions": {m: {"real": fine.motions[m].real.tolist(), "imag": fine.motions[m].imag.tolist()}
                    for m in ("pitch", "yaw")},
    }
    path = HERE / "short_strut_4x.json"
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(doc, indent=1) + "\n")
    tmp.replace(path)
    print(f"wrote {path} ({fine.omega.size} frequencies, {fine.settings.n_panels} panels)")


if __name__ == "__main__":
    main()
