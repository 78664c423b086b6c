"""Hydrodynamics of every station of a hull: the strip model's 2D solutions.

Identical sections (a parallel mid-body) are solved once: sections are keyed
by their rounded contour vertices.  Distinct sections can be solved in a
process pool (``workers``), since each section is independent.

May import numpy, :mod:`swath_fe.procpool` and the hydro modules section and solver.
"""

from __future__ import annotations

import contextlib
import hashlib
import logging
import os
from dataclasses import dataclass, field

import numpy as np

from ..procpool import env_workers, local_workers, process_pool
from .section import Section
from .solver import SectionSolution, solve

LOG = logging.getLogger(__name__)


def section_key(section: Section) -> str:
    """Content hash of a section's geometry and panelling controls."""
    h = hashlib.sha1()
    h.update(repr((section.mirror, section.n_panels, section.panel_size, section.grading, section.lid_panels,
                   section.level_multiple, section.edge_counts)).encode())
    for b in section.bodies:
        h.update(np.round(b.vertices, 9).tobytes())
    return h.hexdigest()


@dataclass(frozen=True)
class StripSolution:
    """2D solutions at the wet stations of a hull.

    Attributes
    ----------
    x : (n_st,) float, m
        Station positions.
    dx : (n_st,) float, m
        Strip widths.
    solutions : tuple of SectionSolution
        One per station (the same object for identical sections).
    omega : (n_omega,) float, rad/s
    n_unique : int
        Number of distinct sections actually solved.
    options : dict
        Solver options.
    """

    x: np.ndarray
    dx: np.ndarray
    solutions: tuple
    omega: np.ndarray
    n_unique: int
    options: dict = field(default_factory=dict)

    def merged(self, other: "StripSolution") -> "StripSolution":
        """Union with the same stations solved at other frequencies."""
        from dataclasses import replace

        sols = []
        cache = {}
        for a, b in zip(self.solutions, other.solutions):
            key = (id(a), id(b))
            if key not in cache:  # identical sections stay shared
                cache[key] = a.merged(b)
            sols.append(cache[key])
        return replace(self, solutions=tuple(sols), omega=sols[0].omega)

    def take(self, indices) -> "StripSolution":
        """The same stations at the grid points ``indices`` (an index array
        into :attr:`omega`); identical sections stay shared."""
        from dataclasses import replace

        cache = {}
        for s in self.solutions:
            if id(s) not in cache:
                cache[id(s)] = s.take(indices)
        sols = tuple(cache[id(s)] for s in self.solutions)
        return replace(self, solutions=sols, omega=sols[0].omega)

    @property
    def extrapolated(self) -> bool:
        """The section solutions are Richardson extrapolations of two levels."""
        return all(bool(s.levels) for s in self.solutions)

    def level(self, i: int) -> "StripSolution":
        """The same stations with the single-level solutions of panel level
        ``i`` (0 coarse, 1 fine) of extrapolated solutions."""
        from dataclasses import replace

        if not self.extrapolated:
            raise ValueError("level: the section solutions are single-level")
        return replace(self, solutions=tuple(s.levels[i] for s in self.solutions))

    def stack(self, name: str) -> np.ndarray:
        """Stack a per-section array attribute: (n_st, ...)."""
        return np.stack([getattr(s, name) for s in self.solutions])


def _solve_one(args):
    section, omega, kw = args
    return solve(section, omega, **kw)


def _solve_task(args):
    task, section, omega, kw = args
    return task(section, omega, **kw)


def default_workers(n_sections: int, n_omega: int, workers: int | None = None) -> int:
    """Processes for ``n_sections`` distinct sections at ``n_omega`` frequencies.

    ``workers`` if given; else the ``SWATH_FE_WORKERS`` environment variable;
    else the number of CPUs (one per 8 sections) when there are at least 400
    section-frequency solutions, and 1 below that: a process pool costs about a
    second to start, worth it only for many solutions (a few ms each).
    """
    if workers is None:
        env = env_workers()
        big = n_sections * n_omega >= 400
        workers = env if env else (min(os.cpu_count() or 1, max(1, n_sections // 8)) if big else 1)
    return max(1, int(workers))


def solve_stations(
    sections,
    x,
    dx,
    omega,
    *,
    workers: int | None = None,
    callback=None,
    pool=None,
    task=None,
    **solve_kw,
) -> StripSolution:
    """Solve the section problem at every station.

    Parameters
    ----------
    sections : sequence of Section
        One per wet station.
    x, dx : (n_st,) float, m
        Station positions and strip widths.
    omega : (n_omega,) float, rad/s
    workers : int, optional
        Processes for distinct sections (default: the ``SWATH_FE_WORKERS``
        environment variable, else the number of CPUs (one per 8 sections)
        when there are at least 400 section-frequency solutions, else 1).
        Results do not depend on it.
    callback : callable, optional
        ``callback(done, total)`` in section-frequency solutions, after each
        distinct section (progress bars over stations and frequencies).
    pool : concurrent.futures.Executor, optional
        A running pool (:func:`swath_fe.procpool.process_pool`) to solve the
        distinct sections on, instead of starting one: a caller that solves
        many small batches (the adaptive grid) pays the start-up (about a
        second) once.  Used unless ``workers == 1``.
    **solve_kw
        Passed to :func:`swath_fe.hydro.solve` (rho, g, gap_damping, ...;
        ``error_levels`` defaults to 2 here).
    task : callable, optional
        A module-level function (picklable) used instead of
        :func:`swath_fe.hydro.solve`: ``task(section, omega, **solve_kw)``
        returns ``(SectionSolution, extra)``, e.g. the beam sea and, on the
        same matrices, other problems of the section
        (:func:`swath_fe.hydro.oblique.solve_strip_headings`).

    Returns
    -------
    StripSolution, or with ``task`` (StripSolution, {section_key: extra}).
    """
    sections = list(sections)
    x = np.asarray(x, dtype=float)
    dx = np.asarray(dx, dtype=float)
    if not (len(sections) == x.size == dx.size):
        raise ValueError(f"solve_stations: {len(sections)} sections but {x.size} positions and {dx.size} widths")
    if not sections:
        raise ValueError("solve_stations: no wet station to solve")
    omega = np.asarray(omega, dtype=float)
    # The strip pipeline carries its own estimate from the two levels
    # (swath_fe.accuracy.discretisation_errors): the sections' coarsest
    # level would be unused cost.
    kw = {"error_levels": 2, **solve_kw}
    keys = [section_key(s) for s in sections]
    unique: dict[str, int] = {}
    for i, k in enumerate(keys):
        unique.setdefault(k, i)
    todo = list(unique.items())
    if pool is not None and workers != 1 and len(todo) > 1:
        # the pool is running: any batch goes to it; workers sets only the chunk size
        workers = local_workers(workers)
    else:
        pool = None
        workers = default_workers(len(todo), omega.size, workers)
    results: dict[str, SectionSolution] = {}
    extras: dict = {}

    def keep(k, res):
        if task is None:
            results[k] = res
        else:
            results[k], extras[k] = res

    if workers == 1 or len(todo) == 1:
        for n, (k, i) in enumerate(todo):
            keep(k, solve(sections[i], omega, **kw) if task is None else task(sections[i], omega, **kw))
            if callback:
                callback((n + 1) * omega.size, len(todo) * omega.size)
    else:
        with contextlib.nullcontext(pool) if pool is not None else process_pool(min(workers, len(todo))) as pool:
            if task is None:
                futs = pool.map(_solve_one, [(sections[i], omega, kw) for _, i in todo],
                                chunksize=max(1, len(todo) // (4 * workers)))
            else:
                futs = pool.map(_solve_task, [(task, sections[i], omega, kw) for _, i in todo],
                                chunksize=max(1, len(todo) // (4 * workers)))
            for n, ((k, _), res) in enumerate(zip(todo, futs)):
                keep(k, res)
                if callback:
                    callback((n + 1) * omega.size, len(todo) * omega.size)
    LOG.info("solved %d distinct sections for %d stations", len(todo), len(sections))
    sols = tuple(results[k] for k in keys)
    strips = StripSolution(x=x, dx=dx, solutions=sols, omega=omega, n_unique=len(todo), options=dict(solve_kw))
    return strips if task is None else (strips, extras)
