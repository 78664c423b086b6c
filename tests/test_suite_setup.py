"""The test process runs single-threaded BLAS, as the CLI does (tests/conftest.py).

Threaded OpenBLAS made the suite's small dense problems up to 100x slower on the
2-core machine (conftest.py gives the measurement).  The setting only takes effect
when it precedes numpy's first import: this fails if a plugin or an earlier
conftest imported numpy first, or if the variable was lost.
"""

import os

import conftest


def test_blas_is_single_threaded_unless_the_environment_says_otherwise():
    assert not conftest._NUMPY_BEFORE_CONFTEST, "numpy was imported before tests/conftest.py set the BLAS threads"
    assert os.environ.get("OPENBLAS_NUM_THREADS"), "OPENBLAS_NUM_THREADS is not set in the test process"
