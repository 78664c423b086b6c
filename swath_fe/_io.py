"""Small file helpers shared by every stage that writes output."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path
from typing import Iterator


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, *, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it onto ``path`` on success.

    A writer that fails half-way leaves no partial file at ``path``: the
    temporary file is removed and the exception propagates.  The temporary
    file lives in the same directory so the final ``os.replace`` is atomic.

    Parameters
    ----------
    path : path-like
        Final destination.  Its parent directory is created if missing.
    suffix : str, optional
        Suffix of the temporary file (some writers pick the format from it).
        Defaults to the suffix of ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=suffix if suffix is not None else path.suffix, dir=path.parent
    )
    os.close(fd)
    tmp_path = Path(tmp)
    # mkstemp creates 0600; give the file the permissions a plain open() would.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp_path, 0o666 & ~umask)
    try:
        yield tmp_path
        os.replace(tmp_path, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        raise


def write_text_atomic(path: str | os.PathLike, text: str) -> Path:
    """Write ``text`` to ``path`` atomically (temporary file, then rename)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def schema_path(name: str) -> Path:
    """Path of one of the project's JSON Schemas (``schemas/<name>``).

    The schemas live in the source tree's top-level ``schemas/`` folder (an
    editable install, or a run from the repository); a regular install puts
    them in ``<prefix>/share/swath-fe/schemas`` (pyproject data-files).
    """
    import sys

    here = Path(__file__).resolve().parent.parent / "schemas" / name
    if here.exists():
        return here
    shared = Path(sys.prefix) / "share" / "swath-fe" / "schemas" / name
    if shared.exists():
        return shared
    raise FileNotFoundError(f"JSON Schema {name!r} not found in {here.parent} or {shared.parent}")


def sha256_file(path: str | os.PathLike) -> str:
    """Hex SHA-256 of a file's bytes, read in 1 MiB chunks."""
    import hashlib

    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            h.update(chunk)
    return h.hexdigest()
