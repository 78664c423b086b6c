"""Shared test helpers."""

import importlib
import importlib.util
import os
import shutil
import sys

# Single-threaded BLAS in the test process, as the CLI runs (swath_fe.cli and
# its pool workers, swath_fe.procpool): it must be set before numpy is first
# imported, which no test module has done yet when pytest imports this file.
# Threaded OpenBLAS made the small dense problems of the tests up to 100x
# slower on the 2-core machine: one eigvals of the benchmark twin section's
# 106 x 106 system (swath_fe.hydro.resonance) took 0.21 s of CPU threaded
# against 0.0019 s single-threaded, under load; an explicit
# OPENBLAS_NUM_THREADS (or OMP/MKL) in the environment still wins.
_NUMPY_BEFORE_CONFTEST = "numpy" in sys.modules
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):  # the CLI's own three
    os.environ.setdefault(_var, "1")

import pytest  # noqa: E402


def _in_ci() -> bool:
    return os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}


def _skip_or_fail(msg: str):
    """Skip locally; in CI (``CI=true``, set by ``.ci/run``) a missing tool fails."""
    if _in_ci():
        pytest.fail(f"{msg}; CI must run these tests, refusing to skip", pytrace=False)
    pytest.skip(msg)


def ccx_or_skip() -> str:
    """Path of CalculiX's ``ccx``; skip without it, except in CI, which must run it."""
    exe = shutil.which("ccx")
    if exe is None:
        _skip_or_fail("CalculiX 'ccx' is not on PATH (install it with: apt-get install -y calculix-ccx)")
    return exe


def distributed_or_skip():
    """The ``distributed`` module (Dask); skip without it, except in CI, where the
    test extra (``pip install -e '.[test]'``) must have installed it."""
    if importlib.util.find_spec("distributed") is None:
        _skip_or_fail("dask 'distributed' is not installed (pip install -e '.[test]')")
    import distributed

    return distributed


def module_or_skip(name: str, *, package: str):
    """Import ``name``; skip without it, except in CI, where the test extra
    (``pip install -e '.[test]'``) must have installed ``package``."""
    if importlib.util.find_spec(name) is None:
        _skip_or_fail(f"{package!r} is not installed (pip install -e '.[test]')")
    return importlib.import_module(name)


def mystran_or_skip() -> str:
    """Path of the MYSTRAN binary; skip without it, except in CI, which must run it.

    Looked up as ``$MYSTRAN``, then in ``.venv-mystran`` (what ``.ci/install_mystran.sh``
    and ``make mystran`` create), then ``mystran`` on PATH."""
    from pathlib import Path

    env = os.environ.get("MYSTRAN", "").strip()
    if env:
        if not (os.path.isfile(env) and os.access(env, os.X_OK)):
            pytest.fail(f"MYSTRAN={env!r} is not an executable file", pytrace=False)
        return env
    root = Path(__file__).resolve().parents[1]
    found = sorted(root.glob(".venv-mystran/lib/python3*/site-packages/mystran/_data/bin/mystran"))
    if found:
        return str(found[-1])
    exe = shutil.which("mystran")
    if exe is None:
        _skip_or_fail("MYSTRAN is not installed (run: make mystran, or bash .ci/install_mystran.sh)")
    return exe


@pytest.fixture(scope="module")
def twin_stl(tmp_path_factory):
    """The PrismaticTwin hull (circular cylinders and struts, 40 m long) as an STL
    (tests/helpers_cases.py), one per test module."""
    from helpers_cases import write_twin_stl

    return write_twin_stl(tmp_path_factory.mktemp("hull") / "twin.stl")


def pytest_configure(config):
    # Under pytest-xdist (make test: two workers on the 2-core machine) the other
    # worker has the second core: a run's own pool of two beside it only adds its
    # start-up (spawned processes that import the package; capytaine's alone is
    # 1.7 s) and contention.  One process per run there, unless a test asks for
    # more (workers=2, --workers 2) or the environment says otherwise.
    if hasattr(config, "workerinput"):
        os.environ.setdefault("SWATH_FE_WORKERS", "1")
