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


def finished_run(d: Path, twin_stl: Path, *, extra: str = "") -> Path:
    """One finished ``swath-fe run`` of the fast case into ``d / "o"`` (config
    ``d / "twin.toml"``, ``extra`` as for :func:`make_case`); returns ``d``.

    Made once per module and copied by :func:`copy_of_run` for each test that
    needs a previous output: the outputs hold no absolute path and no process
    id (tests/test_faults.py checks), so a copy is what a run into the copy's
    own directory writes."""
    import contextlib
    import io

    from swath_fe import cli

    cfg = make_case(d, twin_stl, extra=extra)
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()) as err:
        code = cli.main(["run", str(cfg), "--out", str(d / "o"), "--workers", "1", "--quiet"])
    assert code == 0, err.getvalue()
    return d


def copy_of_run(template: Path, tmp_path: Path) -> tuple[Path, Path]:
    """(config, output directory) of a byte-for-byte copy of :func:`finished_run`'s
    ``template`` in ``tmp_path``; the tests may change the copy freely."""
    import shutil

    shutil.copytree(template, tmp_path, dirs_exist_ok=True)
    return tmp_path / "twin.toml", tmp_path / "o"


#: The smallest valid config around a hull file ``hull.stl`` (the config and long-term tests).
MINIMAL_TOML = """
[hull]
file = "hull.stl"
[mass]
z_g = 0.0
[crossdeck]
neutral_axis_height = 3.0
"""


def run_cli(capsys, *argv):
    """(exit status, stdout, stderr) of ``swath-fe argv`` run in this process."""
    from swath_fe import cli

    code = cli.main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def session_processes(sid: int) -> list[tuple[int, int, str]]:
    """(pid, ppid, command line) of every live process of session ``sid`` (Linux /proc)."""
    out = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            stat = (d / "stat").read_text()
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2:].split()
        state, ppid, session = fields[0], int(fields[1]), int(fields[3])
        if session == sid and state != "Z":
            out.append((int(d.name), ppid, cmd))
    return out


def kill_session(sid: int, proc) -> None:
    """SIGKILL every process of session ``sid`` and reap ``proc`` (a subprocess.Popen):
    a test that starts the CLI in its own session never leaves strays behind, even
    when it fails."""
    import os
    import signal

    for pid, _, _ in session_processes(sid):
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    if proc.poll() is None:
        proc.kill()
        proc.wait()
