"""How many processes a local pool gets: ``workers``, else ``SWATH_FE_WORKERS``, else the CPUs.

One rule for every pool (the section solutions, the 3D frequencies, a sweep's
variants), in :func:`swath_fe.procpool.local_workers`; a bad value of the
variable is an error that names it and its value.
"""

from __future__ import annotations

import os

import pytest

from swath_fe.hydro.strips import default_workers
from swath_fe.procpool import WORKERS_ENV, env_workers, local_workers


def test_explicit_workers_win_over_the_environment(monkeypatch):
    monkeypatch.setenv(WORKERS_ENV, "3")
    assert local_workers(2) == 2
    assert local_workers() == 3
    assert default_workers(40, 200, 2) == 2
    assert default_workers(40, 200) == 3
    # the variable also lifts the small-run rule (one process below 400 section solutions)
    assert default_workers(2, 10) == 3


def test_without_the_variable_the_cpus(monkeypatch):
    monkeypatch.delenv(WORKERS_ENV, raising=False)
    assert env_workers() is None
    assert local_workers() == (os.cpu_count() or 1)
    monkeypatch.setenv(WORKERS_ENV, "  ")
    assert env_workers() is None
    assert default_workers(2, 10) == 1  # 20 solutions: in process


@pytest.mark.parametrize("bad", ["0", "-2", "two", "1.5"])
def test_a_bad_value_names_the_variable_and_the_value(monkeypatch, bad):
    monkeypatch.setenv(WORKERS_ENV, bad)
    with pytest.raises(ValueError, match=rf"{WORKERS_ENV} = {bad!r}: must be a whole number"):
        local_workers()
    with pytest.raises(ValueError, match=WORKERS_ENV):
        default_workers(40, 200)
