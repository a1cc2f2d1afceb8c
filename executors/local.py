"""The local executor: a pool of one-thread worker processes on this machine."""

from __future__ import annotations

import multiprocessing
import os
import queue
import signal
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.context import BaseContext
from multiprocessing.managers import SyncManager
from typing import Any

from executors.base import Executor, cores
from executors.jobs import (
    Job,
    limit_threads,
    preload,
    run_job,
    set_process_channel,
)


class _QueueChannel:
    """A manager queue proxy: a killed worker cannot leave it locked (a pipe queue can)."""

    def __init__(self, q: Any) -> None:
        self._q = q

    def send(self, message: tuple) -> None:
        self._q.put(message)


def _ignore_sigint() -> None:
    """Ctrl-C is the submitting process's to handle; it then stops the workers."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def default_start_method() -> str:
    """`"fork"` when this process runs a single thread, `"spawn"` otherwise.

    A forked worker starts with what this process has imported (torch, scikit-learn:
    about 3 s of every spawned worker's start-up), and with one thread nothing can hold
    a lock across the fork; a GL context or a torch thread pool of this process also
    means threads, so neither is ever inherited. The count is the kernel's (every thread,
    not only Python's); where it cannot be read, workers are spawned.
    """
    try:
        threads = len(os.listdir("/proc/self/task"))
    except OSError:
        return "spawn"
    return "fork" if threads == 1 else "spawn"


def _init_local_worker(channel: _QueueChannel, modules: tuple[str, ...]) -> None:
    _ignore_sigint()
    limit_threads()
    set_process_channel(channel)
    preload(modules)


class LocalExecutor(Executor):
    """A `ProcessPoolExecutor` of worker processes, one torch thread each.

    Workers are forked when this process runs one thread (a script under
    `OMP_NUM_THREADS=1`; numpy's BLAS pool is a thread) and spawned otherwise (`hri run`'s
    progress bar, the TUI, a test runner's worker, a GL renderer); `start_method` names
    what the pool in use was given, or forces one ("fork" or "spawn"). A worker that dies breaks
    the whole pool (that is how the standard library's pool reports it); the pool is then
    replaced, its start method chosen again, and its unfinished jobs are submitted again,
    each counted as an attempt only if it had started.
    """

    name = "local"

    def __init__(self, workers: int | None = None, max_attempts: int = 3,
                 start_method: str | None = None) -> None:
        super().__init__(workers or cores(), max_attempts)
        if start_method not in (None, "fork", "spawn"):
            raise ValueError(f"start_method must be 'fork' or 'spawn', got {start_method!r}")
        self._forced = start_method
        self._manager = SyncManager(ctx=self._context())
        self._manager.start(_ignore_sigint)
        self._queue = self._manager.Queue()
        self._pool: ProcessPoolExecutor | None = None
        self._pool_of: dict[Future, ProcessPoolExecutor] = {}
        self._preload: tuple[str, ...] = ()

    def prestart(self, modules: Sequence[str] = ()) -> None:
        """Start every worker now (a pool starts them one per submitted job otherwise);
        each preloads `modules`, and so does every worker of a pool that replaces this
        one after a crash."""
        self._preload = tuple(modules)
        pool = self._ensure_pool()
        for _ in range(self.workers):
            pool.submit(int)  # a no-op that makes the pool start a worker

    def _context(self) -> BaseContext:
        """How the next processes start, chosen now (the threads running change)."""
        self.start_method = self._forced or default_start_method()
        return multiprocessing.get_context(self.start_method)

    def _ensure_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = ProcessPoolExecutor(self.workers, mp_context=self._context(),
                                             initializer=_init_local_worker,
                                             initargs=(_QueueChannel(self._queue),
                                                       self._preload))
        return self._pool

    def _submit(self, tag: list[int], job: Job) -> Future:
        pool = self._ensure_pool()
        future = pool.submit(run_job, tag, job.fn, job.args)
        self._pool_of[future] = pool
        return future

    def _wait(self, handles: list, timeout: float) -> list:
        return list(wait(handles, timeout=timeout, return_when=FIRST_COMPLETED).done)

    def _collect(self, handle: Future) -> tuple[str, Any]:
        pool = self._pool_of.pop(handle, None)
        try:
            ok, payload = handle.result()
        except BrokenProcessPool as exc:
            if pool is self._pool:  # the first news of this pool's break: replace it
                self._stop_pool()
            return "lost", str(exc) or "worker process died"
        return ("ok" if ok else "error"), payload

    def _drain(self) -> list[tuple]:
        out = []
        while True:
            try:
                out.append(self._queue.get_nowait())
            except queue.Empty:
                return out

    def _cancel(self, handles: list) -> None:
        self._pool_of.clear()
        self._stop_pool()

    def _stop_pool(self) -> None:
        """Shut the pool down without waiting for running jobs: terminate its processes.

        `ProcessPoolExecutor` has no public way to stop running work before Python 3.14
        (`terminate_workers`), so its process table is used directly.
        """
        pool, self._pool = self._pool, None
        if pool is None:
            return
        processes = list(getattr(pool, "_processes", {}).values())
        pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            if process.is_alive():
                process.terminate()
        for process in processes:
            process.join(timeout=5)

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None
        self._manager.shutdown()
