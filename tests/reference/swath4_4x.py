"""Reference run of the SWATH 4 example with 4x panels, for the strip-run
accuracy and error-estimate tests (tests/test_accuracy.py, slow).

``examples/swath4.toml`` with the defaults except ``n_panels`` = 4 x 60 on
the largest section (so every station gets four times its default count:
Richardson from 120 and 240 panels), on the frequencies of the default
adaptive grid with wavelengths above 1.7 overall beams and farther than
3 % from a gap resonance (a subset: see main()), which are stored with the
results (and the hull file's hash: regenerate when it changes).  Values at a frequency do
not depend on the grid, so the default run evaluated at these frequencies is
the default run.

Writes swath4_4x.json next to this file (about 5 minutes on one core):

    .venv/bin/python tests/reference/swath4_4x.py
"""

import json
import os
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np  # noqa: E402

from swath_fe.analysis import analyse  # noqa: E402
from swath_fe.accuracy import judged_frequencies  # noqa: E402
from swath_fe.geometry import overall_beam  # noqa: E402
from swath_fe.config import load_example  # noqa: E402
from swath_fe.conventions import COMPONENTS, STANDARD_CUTS  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]


JUDGED_BEAMS = 1.7  # = swath_fe.accuracy.JUDGED_OVERALL_BEAMS


def sha256_file(path):
    import hashlib

    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def responses(a):
    out = {f"{c}/{k}": a.loads.total(c, k) for c in STANDARD_CUTS for k in COMPONENTS}
    out.update({f"motion/{m}": a.motions[m] for m in a.motions.modes})
    return out


def main():
    cfg_path = ROOT / "examples" / "swath4.toml"
    hull, settings, mass, cfg = load_example(cfg_path)
    hull_sha = sha256_file(cfg_path.parent / cfg["hull"]["file"])  # of the hull actually read
    default = analyse(hull, settings, mass)
    # Only judged frequencies (wavelengths above 1.7 overall beams, farther
    # than 3 % from a gap resonance): every k-th of them (at most 36) and
    # all within three half-widths of a motion resonance, which keeps the 4x
    # run affordable on a shared machine.
    b_overall = overall_beam(default.stations)
    judged = judged_frequencies(default.omega, default.stations, default.resonances)
    idx = np.nonzero(judged)[0]
    keep = set(idx[:: max(1, int(np.ceil(idx.size / 36)))].tolist())
    for r in default.motion_resonances:
        keep |= set(idx[np.abs(default.omega[idx] - r.omega) < 3 * r.half_width].tolist())
    omega = default.omega[sorted(keep)]
    fine = analyse(hull, replace(settings, n_panels=4 * settings.n_panels, omega=omega), mass)
    doc = {
        "hull_sha256": hull_sha,
        "b_overall": b_overall,
        "judged_beams": JUDGED_BEAMS,
        "omega": omega.tolist(),
        "n_panels": fine.settings.n_panels,
        "b_m": default.b_m,
        "gap_resonances": [r.location for r in default.resonances],
        "responses": {k: {"real": v.real.tolist(), "imag": v.imag.tolist()} for k, v in responses(fine).items()},
    }
    path = Path(__file__).with_name("swath4_4x.json")
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(doc) + "\n")
    tmp.replace(path)
    print(f"wrote {path} ({default.omega.size} frequencies, {fine.settings.n_panels} panels)")


if __name__ == "__main__":
    main()
