"""Shared fast run config for the CLI reliability and run-lifecycle tests.

8 identical stations (one distinct section), 30 panels, 10 frequencies, no
adaptation, on the PrismaticTwin hull: a whole ``swath-fe run`` in about a second.
"""

from pathlib import Path

import trimesh

from helpers_geometry import PrismaticTwin

FAST_CASE_TOML = """
[hull]
file = "twin.stl"
twin = true
{hull_extra}

[stations]
n = 8
n_panels = 30

[mass]
z_g = {z_g}

[crossdeck]
neutral_axis_height = 3.0

[frequencies]
n = 10
adapt = false

[[sea_states]]
spectrum = "pierson-moskowitz"
hs = 3.0
{extra}
"""


def write_twin_stl(path: Path) -> Path:
    """The PrismaticTwin hull (32 points per arc) as an STL at ``path``."""
    v, f = PrismaticTwin(n_arc=32).mesh()
    trimesh.Trimesh(v, f, process=False).export(path)
    return path


def make_case(tmp_path: Path, twin_stl: Path, *, extra: str = "", hull_extra: str = "",
              name: str = "twin.toml", z_g: float = 0.0) -> Path:
    """A config ``name`` in ``tmp_path`` beside a copy of ``twin_stl``; ``extra`` is
    appended after the sea state, ``hull_extra`` inside ``[hull]``; ``z_g`` in m."""
    (tmp_path / "twin.stl").write_bytes(twin_stl.read_bytes())
    path = tmp_path / name
    path.write_text(FAST_CASE_TOML.format(extra=extra, hull_extra=hull_extra, z_g=z_g), encoding="utf-8")
    return path
