"""A bounded least-recently-used cache and the digest its keys are made of,
shared by the stages that keep work between calls (:mod:`swath_fe.cut_loads`,
:mod:`swath_fe.roll_damping`, :class:`swath_fe.analysis.Analysis`).

The callers choose what goes into a key (every input the value is built
from); this module digests arrays and bounds the memory.

Ground floor: imports numpy and nothing of the project.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict

import numpy as np


def array_digest(values) -> bytes:
    """A 20-byte digest of a sequence of arrays and scalars: their dtypes,
    shapes and bytes (so 1.0 and 1 differ, and so do shapes of equal bytes)."""
    h = hashlib.blake2b(digest_size=20)
    for v in values:
        a = np.ascontiguousarray(v)
        h.update(f"{a.dtype.str}{a.shape}|".encode())
        h.update(a.tobytes())
    return h.digest()


class BoundedCache:
    """A mapping of at most ``size`` entries; the least recently used goes first.

    Parameters
    ----------
    size : int
        Most entries kept (>= 1).
    """

    def __init__(self, size: int):
        if int(size) != size or size < 1:
            raise ValueError(f"BoundedCache: size must be an integer >= 1, got {size!r}")
        self.size = int(size)
        self._data: OrderedDict = OrderedDict()

    def get(self, key):
        """The value stored under ``key`` (now the most recently used), or None."""
        value = self._data.get(key)
        if value is not None:
            self._data.move_to_end(key)
        return value

    def put(self, key, value):
        """Store ``value`` under ``key``, drop the least recently used beyond
        :attr:`size`, and return ``value``."""
        self._data[key] = value
        self._data.move_to_end(key)
        while len(self._data) > self.size:
            self._data.popitem(last=False)
        return value

    def clear(self) -> None:
        self._data.clear()

    def __len__(self) -> int:
        return len(self._data)
