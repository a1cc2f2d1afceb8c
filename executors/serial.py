"""The serial executor: jobs one after another in this process, the reference."""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from typing import Any

from executors.base import Executor
from executors.jobs import (
    Job,
    run_job,
    torch_threads,
)


class SerialExecutor(Executor):
    """Runs jobs one after another in this process: the reference the others must match.

    A job runs when the shared loop waits for it, one per wait, so each outcome is
    yielded (and a sweep records its cell) as soon as that job ends, and a cancel is seen
    between jobs. Uses one torch thread while a job runs, as every pool worker does, so
    serial and parallel runs of the same seed give the same numbers.
    """

    name = "serial"

    def __init__(self, max_attempts: int = 1) -> None:
        super().__init__(workers=1, max_attempts=max_attempts)
        self._pending: deque[tuple] = deque()
        self._queued: dict[int, tuple[list[int], Job]] = {}
        self._results: dict[int, tuple[bool, Any]] = {}

    def _submit(self, tag: list[int], job: Job) -> int:
        self._queued[tag[1]] = (tag, job)
        return tag[1]

    def _wait(self, handles: list, timeout: float) -> list:
        """Run the oldest job still in flight, if it has not run yet (however long it
        takes); it is done either way."""
        handle = handles[0]
        if handle in self._queued:
            tag, job = self._queued.pop(handle)
            with torch_threads(1):
                self._results[handle] = run_job(tag, job.fn, job.args,
                                                _ListChannel(self._pending, self._absorb_now),
                                                stop=self._should_stop)
        return [handle]

    def _collect(self, handle: int) -> tuple[str, Any]:
        ok, payload = self._results.pop(handle)
        return ("ok" if ok else "error"), payload

    def _drain(self) -> list[tuple]:
        out = list(self._pending)
        self._pending.clear()
        return out

    def _cancel(self, handles: list) -> None:
        for handle in handles:
            self._queued.pop(handle, None)
            self._results.pop(handle, None)


class _ListChannel:
    """In-process channel of the serial executor: a message is forwarded as it is sent
    (the job runs inside `_wait`, before the shared loop would look again)."""

    def __init__(self, sink: deque, forward: Callable[[], None] | None) -> None:
        self._sink = sink
        self._forward = forward

    def send(self, message: tuple) -> None:
        self._sink.append(message)
        if self._forward is not None:
            self._forward()
