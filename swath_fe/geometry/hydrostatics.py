"""Hydrostatics of a wetted hull: the Hydrostatics and Particulars records and
the integrals over the mesh clipped at the calm waterline.

Holds :class:`Hydrostatics` (volume, centres of buoyancy and flotation,
waterplane moments, metacentric radii and heights, wetted and side-projected
areas), :class:`Particulars` (the principal dimensions of the report's Table 4)
and :func:`wetted_hydrostatics`, which computes the former from the wetted
triangles (:func:`swath_fe.geometry.slicing.clip_below_waterline`).

May import: numpy only (it works on plain arrays; the hull record is in
:mod:`swath_fe.geometry.hull`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["Hydrostatics", "Particulars", "wetted_hydrostatics"]


@dataclass(frozen=True)
class Hydrostatics:
    """Hydrostatics of the hull mesh clipped at the calm waterline ``z = 0``.

    Volume integrals use the divergence theorem on the clipped surface (the
    waterplane cap contributes nothing to them), waterplane integrals use
    ``int_wp f dA = -int_wet f n_z dA`` for f = f(x, y); both are exact for a
    polyhedral surface (three-point edge-midpoint rule, exact for quadratics).
    All heights are relative to the waterline (theory.md), positive up.

    Attributes
    ----------
    rho : float
        Water density, kg/m^3.
    volume : float
        Displaced volume, m^3.
    displacement : float
        Displaced mass ``rho * volume``, kg.
    lcb, tcb, vcb : float
        Centre of buoyancy (x_B, y_B, z_B), m (z_B < 0).
    waterplane_area : float
        Total waterplane area (both demihulls), m^2.
    waterplane_moment_x, waterplane_moment_y : float
        First moments ``int x dA`` and ``int y dA`` of the waterplane, m^3.
    lcf, tcf : float
        Centre of flotation (x_F, y_F), m (nan when there is no waterplane).
    i_t : float
        Transverse second moment of the waterplane about the x-axis (y = 0),
        ``int y^2 dA``, m^4.
    i_l : float
        Longitudinal second moment about the transverse axis through the centre
        of flotation, ``int (x - x_F)^2 dA``, m^4.
    bm_t, bm_l : float
        Metacentric radii ``i_t / volume`` and ``i_l / volume``, m.
    z_g : float or None
        Height of the centre of gravity above the waterline used for GM, m.
    gm_t, gm_l : float or None
        Metacentric heights ``z_B + BM - z_G``, m (None without z_g).
    wetted_surface : float
        Area of the mesh below the waterline, m^2.
    side_area : float
        Side-projected (x-z plane) submerged area of the whole hull counted per
        body, i.e. the sum over demihulls, m^2.
    side_area_port, side_area_starboard : float
        The same for the parts at y > 0 and y < 0 (twin hull), m^2; for a
        monohull both are half of the hull's projected area.
    side_area_demihull : float
        Projected area of one demihull (port) for a twin hull, of the whole hull
        otherwise, m^2.
    twin : bool
        Whether the hull was treated as a twin hull.
    """

    rho: float
    volume: float
    displacement: float
    lcb: float
    tcb: float
    vcb: float
    waterplane_area: float
    waterplane_moment_x: float
    waterplane_moment_y: float
    lcf: float
    tcf: float
    i_t: float
    i_l: float
    bm_t: float
    bm_l: float
    z_g: float | None
    gm_t: float | None
    gm_l: float | None
    wetted_surface: float
    side_area: float
    side_area_port: float
    side_area_starboard: float
    side_area_demihull: float
    twin: bool


@dataclass(frozen=True)
class Particulars:
    """Principal dimensions of the hull (the quantities of the report's Table 4).

    For a twin hull the demihull values are those of the port demihull; for a
    monohull they describe the whole hull.

    Attributes
    ----------
    length_overall : float
        x-extent of the whole mesh, m.
    length_waterline : float
        x-extent of the waterplane ``z = 0``, m.
    length_submerged : float
        x-extent of the wetted hull, m.
    draft : float
        Depth of the lowest wetted point below the waterline, m.
    beam_waterline_demihull : float
        y-extent of the demihull's waterplane, m.
    beam_max_demihull : float
        y-extent of the wetted demihull, m.
    hull_separation : float
        Twice the y of the middle of the port demihull's wetted y-extent
        (centreline-to-centreline separation), m; 0 for a monohull.
    max_section_area_demihull : float
        Largest wetted sectional area of one demihull over the sample
        stations, m^2.
    x_max_section : float
        Where it occurs, m.
    """

    length_overall: float
    length_waterline: float
    length_submerged: float
    draft: float
    beam_waterline_demihull: float
    beam_max_demihull: float
    hull_separation: float
    max_section_area_demihull: float
    x_max_section: float


def wetted_hydrostatics(
    t: np.ndarray,
    *,
    twin: bool,
    z_g: float | None = None,
    kg: float | None = None,
    rho: float = 1025.0,
    source: str = "<mesh>",
) -> Hydrostatics:
    """Hydrostatics of the wetted triangles of a hull.

    Parameters
    ----------
    t : (k, 3, 3) float
        Triangles of the mesh below ``z = 0`` (cut exactly at the waterline),
        wound counter-clockwise seen from outside, m.
    twin : bool, keyword-only
        A twin hull (``side_area_demihull`` is then the port demihull's).
    z_g : float, optional
        Height of the centre of gravity above the waterline, m (theory.md
        convention, positive up; Table 4's "VCG above waterline").
    kg : float, optional
        Alternatively the height of the centre of gravity above the keel
        (lowest wetted point), m: ``z_g = kg - draft``.  Give one or neither.
    rho : float
        Water density, kg/m^3.
    source : str
        The hull's name, for messages.

    Returns
    -------
    Hydrostatics

    Raises
    ------
    ValueError
        Both ``z_g`` and ``kg`` given, or a non-positive displaced volume.
    """
    if z_g is not None and kg is not None:
        raise ValueError(f"hull {source!r}: give z_g or kg, not both (z_g={z_g}, kg={kg})")
    if kg is not None:
        z_g = float(kg) + float(t[:, :, 2].min())
    n = 0.5 * np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])  # area vectors, m^2
    mid = 0.5 * (t + np.roll(t, -1, axis=1))  # edge midpoints (k, 3, 3)

    def quad(fun) -> np.ndarray:
        # edge-midpoint rule: exact for quadratic integrands on a triangle
        return fun(mid).mean(axis=1)

    nz = n[:, 2]
    vol = float((nz * quad(lambda p: p[..., 2])).sum())
    mx = float((nz * quad(lambda p: p[..., 0] * p[..., 2])).sum())
    my = float((nz * quad(lambda p: p[..., 1] * p[..., 2])).sum())
    mz = float((nz * quad(lambda p: 0.5 * p[..., 2] ** 2)).sum())
    awp = float(-nz.sum())
    wx = float(-(nz * quad(lambda p: p[..., 0])).sum())
    wy = float(-(nz * quad(lambda p: p[..., 1])).sum())
    wxx = float(-(nz * quad(lambda p: p[..., 0] ** 2)).sum())
    wyy = float(-(nz * quad(lambda p: p[..., 1] ** 2)).sum())
    if vol <= 0:
        raise ValueError(f"hull {source!r}: non-positive displaced volume {vol:.6g} m^3")
    lcf = wx / awp if awp > 0 else math.nan
    tcf = wy / awp if awp > 0 else math.nan
    i_l = wxx - awp * lcf**2 if awp > 0 else 0.0
    i_t = wyy
    vcb = mz / vol
    bm_t, bm_l = i_t / vol, i_l / vol
    area = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    cy = t[:, :, 1].mean(axis=1)
    ny = np.abs(n[:, 1])
    # Projected area = half the integral of |n_y|: exact when every
    # transverse line meets each demihull's wetted volume in one interval.
    sp = 0.5 * float(ny[cy > 0].sum())
    ss = 0.5 * float(ny[cy <= 0].sum())
    return Hydrostatics(
        rho=float(rho),
        volume=vol,
        displacement=float(rho) * vol,
        lcb=mx / vol,
        tcb=my / vol,
        vcb=vcb,
        waterplane_area=awp,
        waterplane_moment_x=wx,
        waterplane_moment_y=wy,
        lcf=lcf,
        tcf=tcf,
        i_t=i_t,
        i_l=i_l,
        bm_t=bm_t,
        bm_l=bm_l,
        z_g=None if z_g is None else float(z_g),
        gm_t=None if z_g is None else vcb + bm_t - float(z_g),
        gm_l=None if z_g is None else vcb + bm_l - float(z_g),
        wetted_surface=float(area.sum()),
        side_area=sp + ss,
        side_area_port=sp,
        side_area_starboard=ss,
        side_area_demihull=sp if twin else sp + ss,
        twin=twin,
    )
