"""Independent reading of a CalculiX deck's own load cards, and the reaction check.

:func:`deck_loads` parses the ``.inp`` file the calculix exporter wrote (``*NODE``,
``*ELEMENT``, the ``*INCLUDE``d ``*DLOAD``/``*CLOAD`` cards of every ``*STEP``) and
integrates the loads itself, without the exporter's or the container's code: a
``*DLOAD ... P`` value pushes along the element normal of its node order, so its
force is ``P`` times the element's vector area (half the cross product of the
diagonals of a quad, which is exact for a bilinear quad, warped or not).

:func:`check_reactions` runs that against ccx's support reactions, step by step.
"""

from __future__ import annotations

import re
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass
class StepLoads:
    """Loads of one step as the deck states them (N, N m about ``ref``)."""

    pressure_force: np.ndarray
    pressure_moment: np.ndarray
    nodal_force: np.ndarray
    nodal_moment: np.ndarray

    @property
    def force(self) -> np.ndarray:
        return self.pressure_force + self.nodal_force

    @property
    def moment(self) -> np.ndarray:
        return self.pressure_moment + self.nodal_moment


def _cards(path: Path):
    """(keyword line upper-cased, [data lines]) in file order, comments dropped."""
    out = []
    for raw in path.read_text().splitlines():
        line = raw.strip()
        if not line or line.startswith("**"):
            continue
        if line.startswith("*"):
            out.append((line.upper(), []))
        elif out:
            out[-1][1].append(line)
    return out


def deck_loads(inp: str | Path, *, ref=(0.0, 0.0, 0.0)) -> tuple[list[StepLoads], dict]:
    """Integrate the ``*DLOAD`` and ``*CLOAD`` cards of every step of a ccx deck.

    Returns
    -------
    steps : list of StepLoads, in step order
    model : dict with 'nodes' {label: (3,)} and 'elements' {label: node labels}
    """
    inp = Path(inp)
    ref = np.asarray(ref, dtype=float)
    nodes: dict[int, np.ndarray] = {}
    elements: dict[int, list[int]] = {}
    steps: list[dict] = []
    current = None
    for kw, data in _cards(inp):
        if kw.startswith("*NODE") and not kw.startswith(("*NODE PRINT", "*NODE FILE")):
            for d in data:
                v = d.split(",")
                nodes[int(v[0])] = np.array([float(x) for x in v[1:4]])
        elif kw.startswith("*ELEMENT"):
            for d in data:
                v = [int(x) for x in d.split(",") if x.strip()]
                elements[v[0]] = v[1:]
        elif kw.startswith("*STEP"):
            current = {"dload": {}, "cload": {}}
            steps.append(current)
        elif kw.startswith("*INCLUDE") and current is not None:
            name = re.search(r"INPUT\s*=\s*([^,\s]+)", kw, re.I).group(1)
            # keyword lines were upper-cased: find the file case-insensitively
            target = next(p for p in inp.parent.iterdir() if p.name.upper() == name.upper())
            for kw2, data2 in _cards(target):
                if kw2.startswith("*DLOAD"):
                    if "OP=NEW" in kw2.replace(" ", ""):
                        current["dload"] = {}
                    for d in data2:
                        e, lab, val = [x.strip() for x in d.split(",")]
                        assert lab.upper() == "P", d
                        current["dload"][int(e)] = float(val)
                elif kw2.startswith("*CLOAD"):
                    if "OP=NEW" in kw2.replace(" ", ""):
                        current["cload"] = {}
                    for d in data2:
                        n, dof, val = [x.strip() for x in d.split(",")]
                        current["cload"][(int(n), int(dof))] = float(val)
    out = []
    for st in steps:
        fp = np.zeros(3)
        mp = np.zeros(3)
        for e, P in st["dload"].items():
            x = np.array([nodes[n] for n in elements[e]])
            if len(x) == 3:
                va = 0.5 * np.cross(x[1] - x[0], x[2] - x[0])
                c = x.mean(axis=0)
            else:
                va = 0.5 * np.cross(x[2] - x[0], x[3] - x[1])
                c = x.mean(axis=0)  # moment arm: vertex mean (exact for parallelograms)
            f = P * va
            fp += f
            mp += np.cross(c - ref, f)
        fn = np.zeros(3)
        mn = np.zeros(3)
        for (n, dof), v in st["cload"].items():
            f = np.zeros(3)
            f[dof - 1] = v
            fn += f
            mn += np.cross(nodes[n] - ref, f)
        out.append(StepLoads(fp, mp, fn, mn))
    return out, {"nodes": nodes, "elements": elements}


def ccx_step_reactions(ccx: str, deck: Path, *, timeout: float = 900) -> list[tuple[StepLoads, np.ndarray]]:
    """ccx on the deck ``deck`` (a .inp, run in its directory), then per step, in order: the loads
    its own cards state (:func:`deck_loads`) and ccx's total support reaction (3,) N."""
    from swath_fe_plugins.calculix import read_ccx_reactions

    reactions = read_ccx_reactions(run_ccx(ccx, deck.parent, deck.stem, timeout=timeout))
    steps, _ = deck_loads(deck)
    assert len(steps) == len(reactions), (len(steps), len(reactions))
    return [(s, np.asarray(reactions[k], dtype=float)) for k, s in enumerate(steps, start=1)]


def run_ccx(ccx: str, directory: Path, job: str, *, timeout: float = 900) -> Path:
    """Run ``ccx -i job`` in ``directory``; return the .dat path (asserts a clean finish)."""
    proc = subprocess.run([ccx, "-i", job], cwd=directory, capture_output=True, text=True, timeout=timeout,
                          env={"OMP_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"})
    assert proc.returncode == 0 and "Job finished" in proc.stdout, proc.stdout[-3000:] + proc.stderr[-2000:]
    assert "ERROR" not in proc.stdout, proc.stdout[-3000:]
    return directory / f"{job}.dat"
