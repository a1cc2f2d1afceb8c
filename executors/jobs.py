"""What an executor runs: a job (a picklable function and its arguments) and what comes back.

A job runs in a worker process, maybe on another machine, so everything it needs travels
with it: `fn` must be a module-level function and `args` plain values or dataclasses. The
worker side (`run_job`) tells the submitting process when the job starts, where, and how
it progresses, through a `Channel`; a function that wants to report progress calls
`job_events()` for an `Events` that forwards to it.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import socket
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from threadpoolctl import threadpool_limits

from common.events import Cancelled, Events

THREAD_ENV = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


@dataclass(frozen=True)
class Job:
    """One independent piece of work: `fn(*args)` with a label for progress lines."""

    fn: Callable[..., Any]
    args: tuple = ()
    label: str = ""


@dataclass
class Outcome:
    """A finished job: its value, or the error text; `lost` when its worker died."""

    index: int
    value: Any = None
    error: str = ""
    lost: bool = False
    attempts: int = 0
    worker: str = ""

    @property
    def ok(self) -> bool:
        return not self.error


@dataclass(frozen=True)
class JobEvent:
    """A job started (`data` = worker), progressed (`done`, `total`, `label`) or logged."""

    index: int
    kind: str  # "start" | "progress" | "log"
    data: dict = field(default_factory=dict)


class Channel(Protocol):
    """How a worker reaches the submitting process; must be picklable."""

    def send(self, message: tuple) -> None: ...


class ForwardingEvents(Events):
    """The `Events` a job sees: progress and log lines go back to the submitter.

    Progress is sent at most every `min_interval` seconds (and always at the end), so a
    per-epoch progress call does not flood a cluster's scheduler.
    """

    def __init__(self, channel: Channel | None, tag: Any, min_interval: float = 0.2,
                 stop: Callable[[], bool] | None = None) -> None:
        super().__init__()
        self._channel = channel
        self._stop = stop
        self._tag = tag
        self._min_interval = min_interval
        self._last = 0.0

    def progress(self, done: float, total: float, label: str = "") -> None:
        now = time.monotonic()
        if self._channel is None or (now - self._last < self._min_interval and done < total):
            return
        self._last = now
        self._channel.send((self._tag, "progress",
                            {"done": float(done), "total": float(total), "label": label}))

    def log(self, message: str) -> None:
        if self._channel is not None:
            self._channel.send((self._tag, "log", {"message": str(message)}))

    def check_cancelled(self) -> None:
        """In-process jobs (the serial executor) also see the submitter's cancel."""
        if self._stop is not None and self._stop():
            self.cancel()
        super().check_cancelled()


_current: ForwardingEvents | None = None
_process_channel: Channel | None = None


def job_events() -> Events:
    """The running job's `Events` (progress forwarded to the submitter); a no-op outside."""
    return _current if _current is not None else Events()


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def limit_threads() -> None:
    """One BLAS/OpenMP/torch thread per worker: N workers on N cores, not N² threads.

    The environment variables cover libraries imported later; torch is set directly.
    """
    for name in THREAD_ENV:
        os.environ[name] = "1"
    import torch

    torch.set_num_threads(1)
    if torch.get_num_interop_threads() != 1:
        with contextlib.suppress(RuntimeError):  # inter-op pool already started here
            torch.set_num_interop_threads(1)


@contextlib.contextmanager
def torch_threads(threads: int) -> Iterator[None]:
    """Run the block on `threads` torch threads (at least one) with torch's deterministic
    kernels, then give this process back what it had: a job that must match a pool
    worker's bits runs on one. On two threads, a gather's backward (`index_put_` with
    accumulate: the triplet CNN's batch of distinct images) otherwise adds repeated rows
    in an order that changes run to run, and so do the weights; on one thread the
    kernels give the bits they always gave. Kernels without a deterministic form warn.
    numpy's BLAS gets one thread meanwhile: its idle pool spins on the cores torch's
    threads need."""
    import torch

    before = torch.get_num_threads()
    mode = (torch.are_deterministic_algorithms_enabled(),
            torch.is_deterministic_algorithms_warn_only_enabled())
    torch.set_num_threads(max(1, threads))
    torch.use_deterministic_algorithms(True, warn_only=True)
    try:
        with threadpool_limits(limits=1, user_api="blas"):
            yield
    finally:
        torch.set_num_threads(before)
        torch.use_deterministic_algorithms(mode[0], warn_only=mode[1])


def preload(modules: Sequence[str]) -> None:
    """Import `modules` in this worker and call each one's `warm_up()` if it has one.

    What a worker's first job would otherwise pay before doing any work (imports, and
    whatever a library sets up on first use), done as the worker starts: the submitter is
    usually still preparing its jobs then, so the cost leaves the run's critical path.
    """
    for name in modules:
        warm_up = getattr(importlib.import_module(name), "warm_up", None)
        if callable(warm_up):
            warm_up()


def set_process_channel(channel: Channel | None) -> None:
    """Worker-process initializer hook: the channel every job in this process reports to."""
    global _process_channel
    _process_channel = channel


def run_job(tag: Any, fn: Callable[..., Any], args: tuple, channel: Channel | None = None,
            stop: Callable[[], bool] | None = None) -> tuple[bool, Any]:
    """Run one job in a worker: `(True, value)` or `(False, traceback text)`.

    `tag` goes back with every message, so the submitter knows which job (of which of
    its runs) is talking.

    Errors come back as text because an arbitrary exception may not survive the trip
    between processes, and the submitter only needs to show and record it.
    """
    global _current
    channel = channel if channel is not None else _process_channel
    if channel is not None:
        channel.send((tag, "start", {"worker": worker_name()}))
    _current = ForwardingEvents(channel, tag, stop=stop)
    try:
        return True, fn(*args)
    except Cancelled:
        raise
    except Exception as exc:
        return False, "".join(traceback.format_exception(exc)).strip()
    finally:
        _current = None
        sys.stdout.flush()
