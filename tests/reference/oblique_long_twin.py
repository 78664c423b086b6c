"""3D reference for the oblique-wave section solver: a long prismatic twin in
Capytaine, sectional exciting forces per metre at mid-length.

The body: tests/helpers_geometry.PrismaticTwin (per demihull a circle of
radius 2 m, axis 5 m deep, at y = +-8 m, with a 1.2 m strut to the
waterline; overall beam B = 20 m; the circle an inscribed 72-gon), 480 m
long (24 overall beams, the length of the beam-sea check of
tests/test_hydro3d.py).  The mesh is structured, made here: the wetted
section contour (the circle's arc and the strut's walls below z = 0)
resampled to n_girth panels by arc length (corners kept), lofted over
n_x uniform stations, and closed at both ends by a fan of triangles from
the circle's centre (the section is star-shaped about it).  The port half
is reflected in y = 0 (Capytaine's ReflectionSymmetricMesh).  No lid: the
first irregular frequency of the 1.2 m wide waterplane is far above these
(omega > 5 rad/s).

Per level, frequency (lambda / B = 8 and 4.25) and heading (30, 45, 60 and
90 deg, Capytaine's wave_direction): the incident (Airy) plus diffraction
pressure on the two rings of panels next to x = 0, integrated with the
normals into the body, (n2, n3, n4 = y n3 - z n2), divided by the slab
length 2 dx and by sinc(kx dx) (the mean of the incident wave's
exp(i kx x) over the slab): the section force per metre at x = 0, N/m,
N/m and N m/m per m of wave amplitude.  Also the diffraction pressure
(Pa per m of wave amplitude) at the centres (y, z) of the port faces of the
ring 0 < x < dx, taken back to x = 0 by exp(-i kx x_centre).

Levels: (n_x, n_girth) = (160, 12), (160, 24) and (160, 48): panels of
3 m along x and 1.5, 0.74 and 0.37 m on the girth (the girth is what the
section forces are sensitive to; 3 m is 28 panels a wavelength along x at
lambda / B = 4.25).  The three levels give the observed order of
convergence and the Richardson extrapolation of the two finest, whose
difference from the finest level is the reference's own discretisation
error estimate; both are written to the JSON and quoted by the test.

Writes oblique_long_twin.json next to this file (about 40 minutes of one
core; configurations can be run separately, e.g. in parallel, and are merged
into the file):

    .venv/bin/python tests/reference/oblique_long_twin.py [L480_160x12 L480_160x24 L480_160x48 L960_320x24]
"""

from __future__ import annotations

import json
import logging
import math
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))

from helpers_geometry import PrismaticTwin  # noqa: E402

LENGTH = 480.0
B = 20.0  # overall beam of PrismaticTwin: 2 (yc + R)
LAM_OVER_B = (8.0, 4.25)
HEADINGS = (30.0, 45.0, 60.0, 90.0)
LEVELS = ((160, 12), (160, 24), (160, 48))
# (name, length m, n_x, n_girth): the three girth levels on 480 m, and the
# middle one on a body twice as long (the end effects' share at mid-length).
CONFIGS = {f"L480_{a}x{b}": (LENGTH, a, b) for a, b in LEVELS}
CONFIGS["L960_320x24"] = (2 * LENGTH, 320, 24)
RHO, G = 1025.0, 9.81


def wetted_contour(pt: PrismaticTwin) -> np.ndarray:
    """(n, 2) open polyline (y, z) of the port demihull's wetted section,
    from the outer waterline point round the keel to the inner one."""
    ring = pt.port_ring()
    # port_ring: arc from the inner strut junction CCW round the keel to the
    # outer junction, then the outer wall up, the top, the inner wall down.
    n_arc = pt.n_arc + 1
    arc = ring[:n_arc]
    yo, yi = pt.yc + pt.width / 2, pt.yc - pt.width / 2
    out = np.vstack([[yo, 0.0], arc[::-1], [yi, 0.0]])
    return out


def resample(poly: np.ndarray, n: int) -> np.ndarray:
    """n + 1 points on the polyline, equally spaced in arc length within each
    of its straight runs and its arc, corners (the strut junctions) kept."""
    seg = np.hypot(*np.diff(poly, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    # corners: the two junctions, i.e. the 2nd and the second-to-last points
    knots = [0.0, s[1], s[-2], s[-1]]
    lens = np.diff(knots)
    counts = np.maximum(1, np.round(n * lens / lens.sum()).astype(int))
    counts[1] += n - counts.sum()
    t = np.concatenate([np.linspace(knots[k], knots[k + 1], counts[k] + 1)[:-1] for k in range(3)] + [[s[-1]]])
    return np.column_stack([np.interp(t, s, poly[:, 0]), np.interp(t, s, poly[:, 1])])


def port_mesh(pt: PrismaticTwin, n_x: int, n_girth: int):
    """Vertices (nv, 3) and faces (list of 3- or 4-lists) of the port half,
    normals (right-hand rule) into the fluid."""
    c = resample(wetted_contour(pt), n_girth)
    ng = c.shape[0]
    x = np.linspace(-pt.length / 2, pt.length / 2, n_x + 1)
    V = np.array([[xi, y, z] for xi in x for (y, z) in c])
    faces = []
    for i in range(n_x):
        for j in range(ng - 1):
            a, b = i * ng + j, i * ng + j + 1
            faces.append([a, b, b + ng, a + ng])
    centre = len(V)
    V = np.vstack([V, [[x[0], pt.yc, pt.zc], [x[-1], pt.yc, pt.zc]]])
    # End caps: fans from the circle's centre, closing the contour with the
    # waterline segment (from the inner to the outer waterline point).
    ring = list(range(ng)) + [0]
    for k in range(ng):
        a, b = ring[k], ring[k + 1]
        faces.append([centre, b, a])
        off = n_x * ng
        faces.append([centre + 1, off + a, off + b])
    return V, faces


def orient(V, faces):
    """Flip every face so that its normal points away from the demihull's axis
    (into the fluid) for the hull faces, and along -x / +x for the end caps."""
    out = []
    axis = np.array([0.0, 8.0, -5.0])
    for f in faces:
        p = V[f]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        if len(f) == 4:
            n = n + np.cross(p[2] - p[0], p[3] - p[0])
        cen = p.mean(axis=0)
        if abs(n[0]) > 0.9 * np.linalg.norm(n):  # a cap
            want = np.sign(cen[0])
            ok = np.sign(n[0]) == want
        else:
            r = cen - axis
            r[0] = 0.0
            ok = np.dot(n, r) > 0
        out.append(list(f) if ok else list(f)[::-1])
    return out


def run(n_x: int, n_girth: int, omegas, headings, length: float = LENGTH):
    import capytaine as cpt

    logging.getLogger("capytaine").setLevel(logging.ERROR)
    pt = PrismaticTwin(length=length, n_arc=72)
    V, F = port_mesh(pt, n_x, n_girth)
    F = orient(V, F)
    half = cpt.Mesh(V, F, name="port", auto_check=False)
    mesh = cpt.ReflectionSymmetricMesh(half, plane="xOz", name="twin")
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(only=("Sway",)), name="twin")
    # The direct (potential) method: the indirect one converges slowly at the
    # re-entrant strut/hull junctions (swath_fe.hydro3d.capytaine_backend).
    solver = cpt.BEMSolver(method="direct")
    m = body.mesh
    cen = np.asarray(m.faces_centers)
    nrm = -np.asarray(m.faces_normals)  # into the body
    area = np.asarray(m.faces_areas)
    dx = length / n_x
    # the two rings next to x = 0 (hull faces only: caps are at the ends)
    ring = np.abs(cen[:, 0]) < dx
    gn = np.column_stack([nrm[:, 1], nrm[:, 2], cen[:, 1] * nrm[:, 2] - cen[:, 2] * nrm[:, 1]]) * area[:, None]
    gn[~ring] = 0.0
    out = np.zeros((len(omegas), len(headings), 3), dtype=complex)
    # The diffraction pressure on the ring of port faces just aft of x = 0
    # (0 < x < dx), taken back to x = 0 with the incident wave's x phase.
    pring = (cen[:, 0] > 0) & (cen[:, 0] < dx) & (cen[:, 1] > 0)
    p_ring = np.zeros((len(omegas), len(headings), int(pring.sum())), dtype=complex)
    t0 = time.time()
    for i, w in enumerate(omegas):
        K = w * w / G
        for j, b in enumerate(headings):
            pb = cpt.DiffractionProblem(body=body, omega=float(w), wave_direction=math.radians(b), rho=RHO, g=G,
                                        water_depth=np.inf)
            res = solver.solve(pb, keep_details=True)
            p = np.asarray(res.pressure) + cpt.bem.airy_waves.airy_waves_pressure(m.faces_centers, pb)
            kx = K * math.cos(math.radians(b))
            a = kx * dx
            sinc = math.sin(a) / a if a != 0 else 1.0
            out[i, j] = (p @ gn) / (2 * dx * sinc)
            p_ring[i, j] = np.asarray(res.pressure)[pring] * np.exp(-1j * kx * cen[pring, 0])
        print(f"  level {n_x} x {n_girth} ({m.nb_faces} faces): omega {w:.4f} done at {time.time() - t0:.0f} s",
              flush=True)
    return out, int(m.nb_faces), cen[pring, 1:3], p_ring


def main(names):
    """Compute the configurations ``names`` (default all) and merge them into
    the JSON (configurations already there are kept), then derive the
    extrapolation and error estimates from whatever is present."""
    omegas = np.sqrt(2 * np.pi * G / (np.array(LAM_OVER_B) * B))
    path = HERE / "oblique_long_twin.json"
    new = {}
    for name in names:
        length, n_x, n_g = CONFIGS[name]
        f, nf, yz, pr = run(n_x, n_g, omegas, HEADINGS, length)
        new[name] = {"length": length, "n_x": n_x, "n_girth": n_g, "faces": nf,
                     "force_re": f.real.tolist(), "force_im": f.imag.tolist(),
                     "ring_yz": yz.tolist(), "ring_diffraction_pressure_re": pr.real.tolist(),
                     "ring_diffraction_pressure_im": pr.imag.tolist()}
    # Read the file only now: other configurations may have been written to it
    # by runs in parallel with this one.
    configs = dict(json.loads(path.read_text()).get("configs", {})) if path.exists() else {}
    configs.update(new)
    data = {
        "source": "tests/reference/oblique_long_twin.py (Capytaine " + __import__("capytaine").__version__
                  + ", direct method, Delhommeau Green function)",
        "body": {"yc": 8.0, "zc": -5.0, "radius": 2.0, "width": 1.2, "n_arc": 72, "overall_beam": B},
        "rho": RHO, "g": G,
        "lambda_over_B": list(LAM_OVER_B), "omega": omegas.tolist(), "headings_deg": list(HEADINGS),
        "ring_note": "per configuration: ring_yz (n, 2) face centres, m; ring_diffraction_pressure (omega, "
                     "heading, n) Pa per m wave amplitude at x = 0",
        "quantity": "section force per metre at x = 0 (incident + diffraction), [sway N/m, heave N/m, roll N m/m] "
                    "per m wave amplitude, normals into the body, roll about the origin; axes "
                    "[omega, heading, mode]",
        "configs": {k: configs[k] for k in CONFIGS if k in configs},
    }

    def force(k):
        c = configs[k]
        return np.array(c["force_re"]) + 1j * np.array(c["force_im"])

    keys = [f"L480_{a}x{b}" for a, b in LEVELS]
    if all(k in configs for k in keys):
        f = [force(k) for k in keys]
        # Observed order from the three girth levels (panel size halved each
        # time), per omega, heading and mode; the median is used.
        p = np.log2(np.abs(f[1] - f[0]) / np.abs(f[2] - f[1]))
        p_used = float(np.clip(np.median(p), 0.5, 2.0))
        extra = f[2] + (f[2] - f[1]) / (2.0**p_used - 1.0)
        data["observed_order"] = p.tolist()
        data["order_used"] = p_used
        data["extrapolated_re"] = extra.real.tolist()
        data["extrapolated_im"] = extra.imag.tolist()
        data["panel_error"] = (np.abs(extra - f[2]) / np.abs(extra)).tolist()
        data["panel_error_note"] = ("|extrapolated - finest| / |extrapolated| per omega, heading, mode: Richardson "
                                    "of the two finest girth levels with the median observed order")
        print(f"observed orders: median {np.median(p):.2f}, used {p_used:.2f}")
    if "L960_320x24" in configs and "L480_160x24" in configs:
        a, b = force("L960_320x24"), force("L480_160x24")
        data["length_effect"] = (np.abs(a - b) / np.abs(a)).tolist()
        data["length_effect_note"] = "|F(960 m) - F(480 m)| / |F(960 m)| at 160 x 24 / 320 x 24 panels"
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(data, indent=1) + "\n")
    os.replace(tmp, path)
    for key in ("panel_error", "length_effect"):
        if key in data:
            e = np.array(data[key])
            print(key)
            for i, lam in enumerate(LAM_OVER_B):
                for j, b in enumerate(HEADINGS):
                    print(f"  lambda/B {lam:5.2f} beta {b:4.0f}: sway {e[i, j, 0]:.4f} heave {e[i, j, 1]:.4f} "
                          f"roll {e[i, j, 2]:.4f}")


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "--probe":
        om = np.sqrt(2 * np.pi * G / (np.array(LAM_OVER_B[:1]) * B))
        t = time.time()
        f, nf, _, _ = run(40, 8, om, (90.0,))
        print(nf, f, time.time() - t)
    else:
        main(sys.argv[1:] or list(CONFIGS))
