"""Shared test helpers."""

import os
import shutil

import pytest


def ccx_or_skip() -> str:
    """Path of CalculiX's ``ccx``; skip without it, except in CI, which must run it."""
    exe = shutil.which("ccx")
    if exe is None:
        msg = "CalculiX 'ccx' is not on PATH (install it with: apt-get install -y calculix-ccx)"
        if os.environ.get("CI", "").strip().lower() in {"1", "true", "yes"}:
            pytest.fail(f"{msg}; CI must run the solver tests, refusing to skip", pytrace=False)
        pytest.skip(msg)
    return exe
