"""A bounded, thread-safe FIFO between a stream's reader thread and its consumer.

A live device never waits for us: when the consumer falls behind, the oldest samples are
overwritten and counted (`overwritten`), so memory stays bounded however long a session
runs and the loss is visible rather than silent. `collections.deque(maxlen=…)` does the
bounding; a `Condition` lets the consumer block with a timeout.
"""

from __future__ import annotations

import threading
from collections import deque
from typing import Generic, TypeVar

T = TypeVar("T")


class RingBuffer(Generic[T]):
    """At most `capacity` items; `put` never blocks, `get` waits up to `timeout`."""

    def __init__(self, capacity: int) -> None:
        if capacity < 1:
            raise ValueError("a ring buffer needs a capacity of at least 1")
        self.capacity = capacity
        self._items: deque[T] = deque(maxlen=capacity)
        self._ready = threading.Condition()
        self.overwritten = 0
        self.total = 0

    def put(self, item: T) -> None:
        with self._ready:
            if len(self._items) == self.capacity:
                self.overwritten += 1
            self._items.append(item)
            self.total += 1
            self._ready.notify()

    def get(self, timeout: float | None = None) -> T | None:
        """The oldest item, or None if none arrived within `timeout` seconds."""
        with self._ready:
            if not self._items and not self._ready.wait_for(lambda: bool(self._items),
                                                            timeout):
                return None
            return self._items.popleft()

    def drain(self) -> list[T]:
        """Everything buffered now, oldest first, without waiting."""
        with self._ready:
            out = list(self._items)
            self._items.clear()
            return out

    def __len__(self) -> int:
        with self._ready:
            return len(self._items)
