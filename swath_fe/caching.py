"""A bounded least-recently-used cache, shared by the stages that keep
frequency-free terms between calls (:mod:`swath_fe.cut_loads`,
:mod:`swath_fe.roll_damping`).

The keys are the callers' own (digests of every input the value is built
from); this module only bounds the memory.

Ground floor: imports nothing of the project.
"""

from __future__ import annotations

from collections import OrderedDict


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
