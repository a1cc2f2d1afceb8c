"""The `dask` executor: jobs on a `dask.distributed` cluster (a lab's, or a LocalCluster).

Workers report start/progress/log through the scheduler's event topics, so no shared
file system is needed; results travel back to the submitting process, which alone writes
files. A worker that dies is Dask's to notice: it reschedules the job elsewhere (each
start is counted as an attempt) and, after too many deaths, reports `KilledWorker`, which
the shared loop treats as a lost worker and retries up to `max_attempts`.

Dask's nanny sets `MALLOC_TRIM_THRESHOLD_` in every worker's environment, which was
measured here to make torch 60–75 % slower; the LocalCluster started here unsets it, and
workers of a remote cluster are checked and a note is added when they still have it.
"""

from __future__ import annotations

import os
import queue
import uuid
from collections.abc import Sequence
from typing import Any

from common.errors import UserError
from executors.base import Executor, cores
from executors.jobs import Job, limit_threads, preload, run_job

TRIM_KEY = "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_"


def _import_distributed():
    try:
        import dask
        import distributed
    except ImportError:
        raise UserError("the dask executor needs Dask: pip install 'hri-console[cluster]'"
                        ) from None
    return dask, distributed


class _TopicChannel:
    """Worker → scheduler → submitting client, as events on one topic per executor."""

    def __init__(self, topic: str) -> None:
        self.topic = topic

    def send(self, message: tuple) -> None:
        from distributed import get_worker

        tag, kind, data = message
        get_worker().log_event(self.topic, [list(tag), kind, data])


def _run_dask_job(tag: list[int], fn: Any, args: tuple, channel: _TopicChannel
                  ) -> tuple[bool, Any]:
    """Runs on a worker thread: one torch thread there too, then the job."""
    limit_threads()
    return run_job(tag, fn, args, channel)


def _trim_threshold() -> str | None:
    return os.environ.get("MALLOC_TRIM_THRESHOLD_")


class DaskExecutor(Executor):
    """Connects to the scheduler at `address`, or starts a LocalCluster on 127.0.0.1."""

    name = "dask"

    def __init__(self, address: str | None = None, workers: int | None = None,
                 max_attempts: int = 3) -> None:
        dask, distributed = _import_distributed()
        self._distributed = distributed
        self._cluster = None
        notes: list[str] = []
        if address:
            try:
                self._client = distributed.Client(address, timeout="10s")
            except OSError as exc:
                raise UserError(f"cannot reach the Dask scheduler at {address!r} ({exc})"
                                ) from None
            if workers is not None:
                notes.append("--workers is ignored with --address (the cluster decides)")
        else:
            with dask.config.set({TRIM_KEY: None}):
                self._cluster = distributed.LocalCluster(
                    n_workers=workers or cores(), threads_per_worker=1,
                    processes=True, host="127.0.0.1", dashboard_address=None)
            self._client = distributed.Client(self._cluster)
        super().__init__(workers=sum(self._client.nthreads().values()) or 1,
                         max_attempts=max_attempts)
        self.notes.extend(notes)
        trimmed = {w for w, v in self._client.run(_trim_threshold).items() if v is not None}
        if trimmed:
            self.notes.append(
                f"{len(trimmed)} Dask worker(s) have MALLOC_TRIM_THRESHOLD_ set (torch runs "
                "slower); start them with DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON__"
                "MALLOC_TRIM_THRESHOLD_=None")
        self._topic = f"hri-jobs-{uuid.uuid4().hex[:12]}"
        self._inbox: queue.Queue = queue.Queue()
        self._client.subscribe_topic(self._topic, self._on_topic)
        self._channel = _TopicChannel(self._topic)

    def prestart(self, modules: Sequence[str] = ()) -> None:
        """The cluster's workers are up already; each preloads `modules`, a task pinned
        to it and not waited for (`Client.run` waits for plain functions)."""
        if not modules:
            return
        for worker in self._client.scheduler_info()["workers"]:
            self._distributed.fire_and_forget(self._client.submit(
                preload, tuple(modules), workers=[worker], allow_other_workers=False,
                pure=False, key=f"hri-preload-{uuid.uuid4().hex[:8]}"))

    @property
    def address(self) -> str:
        return self._client.scheduler.address

    def _on_topic(self, event: tuple) -> None:
        _, (tag, kind, data) = event
        self._inbox.put((tuple(tag), kind, data))

    def _submit(self, tag: list[int], job: Job) -> Any:
        key = f"hri-{(job.label or 'job').replace(' ', '-')}-{uuid.uuid4().hex[:8]}"
        return self._client.submit(_run_dask_job, tag, job.fn, job.args, self._channel,
                                   key=key, pure=False, retries=0)

    def _wait(self, handles: list, timeout: float) -> list:
        try:
            return list(self._distributed.wait(handles, timeout=timeout,
                                               return_when="FIRST_COMPLETED").done)
        except TimeoutError:
            return []

    def _collect(self, handle: Any) -> tuple[str, Any]:
        if handle.status == "cancelled":
            return "lost", "the scheduler cancelled it (worker or connection lost)"
        if handle.status == "error":
            exc = handle.exception()
            if isinstance(exc, self._distributed.KilledWorker):
                return "lost", str(exc)
            return "error", f"{type(exc).__name__}: {exc}"
        ok, payload = handle.result()
        return ("ok" if ok else "error"), payload

    def _drain(self) -> list[tuple]:
        out = []
        while True:
            try:
                out.append(self._inbox.get_nowait())
            except queue.Empty:
                return out

    def _cancel(self, handles: list) -> None:
        self._client.cancel(handles, force=True)

    def close(self) -> None:
        self._client.unsubscribe_topic(self._topic)
        self._client.close()
        if self._cluster is not None:
            self._cluster.close()
