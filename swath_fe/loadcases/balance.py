"""Balancing of the load cases: inertia relief and the pre-balance residual.

:func:`balance_acceleration` is the rigid-body acceleration of the nodal masses that
cancels a load (inertia relief); :func:`pre_balance` and :func:`residual_causes` measure
the residual of pressure plus motion inertia before it, the quality figure of the
hydrodynamics-to-mesh chain, and :func:`warn_pre_balance` names its causes.
:func:`pressure_resultant_residual` is the balance test's yardstick.

Imports: numpy.
"""

from __future__ import annotations

import logging
import math

import numpy as np


LOG = logging.getLogger(__name__)


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def pre_balance(Fp, Mp, Fn, Mn) -> dict:
    """Residual of pressure plus motion inertia, absolute and relative to the pressure resultant."""
    rf, rm = Fp + Fn, Mp + Mn
    pf, pm = float(np.linalg.norm(Fp)), float(np.linalg.norm(Mp))
    return {"residual_force": rf.tolist(), "residual_moment": rm.tolist(),
            "pressure_force": Fp.tolist(), "pressure_moment": Mp.tolist(),
            "force_relative": float(np.linalg.norm(rf)) / pf if pf > 0 else 0.0,
            "moment_relative": float(np.linalg.norm(rm)) / pm if pm > 0 else 0.0,
            "surge_relative": abs(float(rf[0])) / pf if pf > 0 else 0.0,
            "yardstick": "|pressure resultant| (force), |pressure moment about the reference point| (moment)"}


#: A pre-balance residual above this fraction of the pressure resultant (force) or of
#: the pressure moment gets a warning that names its causes.
PRE_BALANCE_WARN = 0.05


def residual_causes(pre: dict, fp: np.ndarray, arm: np.ndarray, far_faces: np.ndarray, large: np.ndarray,
                     large_moment: np.ndarray | None) -> dict:
    """What the pre-balance residual of one case is made of, relative to the pressure
    resultant (force) and the pressure moment (moment), as in :func:`pre_balance`.

    * ``surge``: the x force of the residual; strip theory has no surge, so nothing in
      the motions balances it (it is expected where the hull tapers);
    * ``far_points``: the pressure load on faces whose points lay farther than
      DISTANCE_WARN_FRACTION from the analysis' station contours.  Their pressure comes
      from extra mapping sections (or, if still far, the nearest contour), but the
      strip model's motions were solved with the stations only and do not carry that
      load: its size bounds how much of the residual comes from there;
    * ``large_faces``: the pressure load on faces longer than the local section
      spacing (refined integration) and the moment of their nodal moment forces.

    Parameters
    ----------
    pre : dict from :func:`pre_balance`
    fp : (n_faces, 3) float, N: face pressure forces
    arm : (n_faces, 3) float, m: face centres minus the reference point
    far_faces, large : (n_faces,) bool
    large_moment : (3,) float, N m, optional: moment of the large faces' nodal forces
    """
    pf = float(np.linalg.norm(pre["pressure_force"]))
    pm = float(np.linalg.norm(pre["pressure_moment"]))

    def part(mask, extra_moment=None):
        f = fp[mask].sum(axis=0)
        m = np.cross(arm[mask], fp[mask]).sum(axis=0)
        if extra_moment is not None:
            m = m + extra_moment
        return {"n_faces": int(mask.sum()),
                "force_relative": float(np.linalg.norm(f)) / pf if pf > 0 else 0.0,
                "moment_relative": float(np.linalg.norm(m)) / pm if pm > 0 else 0.0}

    return {"surge": {"force_relative": pre["surge_relative"]},
            "far_points": part(far_faces),
            "large_faces": part(large, large_moment)}


def _far_sections(fp: dict, sections: dict) -> str:
    return (f"far points: {fp['n_faces']} faces off the station contours carry "
            f"{100 * fp['force_relative']:.1f}% of the force and {100 * fp['moment_relative']:.1f}% of the "
            f"moment ({len(sections.get('x', []))} extra mapping sections give their pressure, but the "
            "motions were solved at the stations only: raise [stations] n so that stations reach the "
            "hull's ends)")


def _far_panels(fp: dict, sections: dict) -> str:
    return (f"far points: {fp['n_faces']} faces off the 3D panels carry {100 * fp['force_relative']:.1f}% "
            f"of the force and {100 * fp['moment_relative']:.1f}% of the moment (refine the 3D panel mesh "
            "there, or check the FE mesh's units and position)")


#: What a user can do about far points, per kind of pressure source ('sections', 'panels').
FAR_POINT_ADVICE = {"sections": _far_sections, "panels": _far_panels}


def warn_pre_balance(cases, sections: dict, large_info: dict | None, kind: str) -> None:
    """One warning for the case with the largest pre-balance residual above PRE_BALANCE_WARN,
    naming its causes and what the user can do (``kind``: the pressure source's,
    'sections' or 'panels', see :data:`FAR_POINT_ADVICE`).  A residual that is surge and the usual
    strip-theory remainder (far points and large faces absent, the force residual out of
    x below PRE_BALANCE_WARN) is only logged at INFO level: nothing in the mesh can fix it."""
    worst = None
    for c in cases:
        pre = c.definition["balance"]["pre_balance"]
        r = max(pre["force_relative"], pre["moment_relative"])
        if r > PRE_BALANCE_WARN and (worst is None or r > worst[0]):
            worst = (r, c.name, pre)
    if worst is None:
        return
    _, name, pre = worst
    causes = pre.get("causes", {})
    pf = float(np.linalg.norm(pre["pressure_force"]))
    rf = np.asarray(pre["residual_force"])
    out_of_x = float(np.hypot(rf[1], rf[2])) / pf if pf > 0 else 0.0
    actionable = bool(causes.get("far_points", {}).get("n_faces") or causes.get("large_faces", {}).get("n_faces"))
    log = LOG.warning if (actionable or out_of_x > PRE_BALANCE_WARN) else LOG.info
    parts = [f"surge {100 * pre['surge_relative']:.1f}% of the force (strip theory has no surge: the balance "
             "turns it into a surge acceleration; model='3d' solves surge)"]
    fp = causes.get("far_points")
    if fp and fp["n_faces"]:
        parts.append(FAR_POINT_ADVICE[kind](fp, sections))
    lf = causes.get("large_faces")
    if lf and lf["n_faces"]:
        parts.append(f"large faces: {lf['n_faces']} faces longer than the station spacing carry "
                     f"{100 * lf['force_relative']:.1f}% of the force and {100 * lf['moment_relative']:.1f}% of the "
                     f"moment (integrated with {large_info['divisions_max']}^2 points each at most and given nodal "
                     "moment forces; split them in the FE mesh for usable stresses)")
    log("case %s: the pressure and the motion inertia differ by %.1f%% of the pressure resultant in force "
                "and %.1f%% of the pressure moment before the balance (the worst of %d cases); causes: %s",
                name, 100 * pre["force_relative"], 100 * pre["moment_relative"], len(cases), "; ".join(parts))


def balance_acceleration(points, m, ref, F_other, M_other):
    """The rigid-body acceleration of the nodal masses that cancels a load.

    Parameters
    ----------
    points : (n, 3) float, m
        Node positions.
    m : (n,) float, kg
        Nodal masses.
    ref : (3,) float, m
        Reference point of the moments.
    F_other, M_other : (3,) float or complex, N and N m about ``ref``
        The load to cancel (pressure plus the other inertia).

    Returns
    -------
    a0 : (3,) m/s^2
        Translational acceleration at ``ref``.
    alpha : (3,) rad/s^2
        Angular acceleration; the masses' inertia forces ``-m (a0 + alpha x d)``
        then have resultant ``-F_other`` and moment ``-M_other``.
    """
    d = points - ref
    Mt = float(m.sum())
    S1 = m @ d
    J = np.sum(m * np.sum(d * d, axis=1)) * np.eye(3) - (d * m[:, None]).T @ d
    Amat = np.block([[Mt * np.eye(3), -_skew(S1)], [_skew(S1), J]])
    rhs = np.concatenate([F_other, M_other])
    cond = np.linalg.cond(Amat) if Mt > 0 else np.inf
    if not np.isfinite(cond) or cond > 1e12:
        raise ValueError(f"balance=True: the target's nodal masses ({Mt:.4g} kg) cannot balance a general load "
                         f"(rigid-body mass matrix condition {cond:.3g}); give the mesh a mass distribution "
                         "that is not all on one line")
    sol = np.linalg.solve(Amat, rhs)
    return sol[:3], sol[3:]


def pressure_resultant_residual(case) -> tuple[float, float]:
    """(|residual force| / |pressure force|, |residual moment| / |pressure moment|) of
    a case in a LoadCaseSet: the yardstick the balance test uses."""
    eq = case.equilibrium
    pf = float(np.linalg.norm(eq.pressure_force))
    pm = float(np.linalg.norm(eq.pressure_moment))
    rf = float(np.linalg.norm(eq.residual_force))
    rm = float(np.linalg.norm(eq.residual_moment))
    return (rf / pf if pf > 0 else math.inf if rf > 0 else 0.0,
            rm / pm if pm > 0 else math.inf if rm > 0 else 0.0)
