"""The executor loop shared by every backend, and `map_jobs`, the form scenarios use.

All executors share one loop (`Executor.run`): submit every job, wait a little, forward the
workers' start/progress/log events, and yield each `Outcome` as it finishes. A job whose
worker died (a killed process, a lost Dask worker) is submitted again, up to
`max_attempts` starts; any other error is the job's own and is returned, not retried.
`map_jobs` is the ordered, all-or-nothing form a scenario uses for its folds.
"""

from __future__ import annotations

import os
import threading
from abc import ABC, abstractmethod
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from typing import Any

from common.events import Cancelled, Events
from executors.jobs import (
    Job,
    JobEvent,
    Outcome,
)

POLL_S = 0.2


def cores() -> int:
    """Cores this process may use (the affinity mask, which containers narrow)."""
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (
        os.cpu_count() or 1)


class JobFailed(RuntimeError):
    """A job of `map_jobs` failed after its retries; the message holds its traceback."""


class Executor(ABC):
    """Runs `Job`s; subclasses say how to submit, wait for and read one."""

    name = ""

    def __init__(self, workers: int, max_attempts: int = 3) -> None:
        self.workers = workers
        self.max_attempts = max_attempts
        self._should_stop: Callable[[], bool] | None = None
        self._generation = 0
        #: set while `run` is active: forwards the messages sent so far at once (an
        #: in-process executor calls it from its channel, so a job's progress is seen
        #: while the job runs, not after it)
        self._absorb_now: Callable[[], None] | None = None
        self.notes: list[str] = []

    # -- what subclasses provide -----------------------------------------------------------
    @abstractmethod
    def _submit(self, tag: list[int], job: Job) -> Any:
        """Start `job`; its worker's messages carry `tag` (`[run generation, index]`)."""

    @abstractmethod
    def _wait(self, handles: list, timeout: float) -> list:
        """The handles among `handles` that finished within `timeout` seconds."""

    @abstractmethod
    def _collect(self, handle: Any) -> tuple[str, Any]:
        """`("ok", value)`, `("error", text)` or `("lost", why)` for a finished handle."""

    @abstractmethod
    def _drain(self) -> list[tuple]:
        """Messages workers sent since the last call: `(tag, kind, data)`."""

    def _cancel(self, handles: list) -> None:
        """Stop jobs still running or queued (Ctrl-C, cancel, an error in the caller)."""
        return None

    def prestart(self, modules: Sequence[str] = ()) -> None:
        """Start the workers now, each importing `modules` (and calling their
        `warm_up()`, `executors.jobs.preload`), so that start-up overlaps whatever the
        submitter does before its first job. Returns at once; nothing to start here."""
        return None

    def close(self) -> None:
        """Release workers; the executor may not be used afterwards."""
        return None

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- the shared loop -------------------------------------------------------------------
    def run(self, jobs: Sequence[Job], on_event: Callable[[JobEvent], None] | None = None,
            should_stop: Callable[[], bool] | None = None) -> Iterator[Outcome]:
        """Yield one `Outcome` per job as jobs finish (in any order).

        `should_stop()` is polled a few times a second; when it returns true, queued and
        running jobs are cancelled and `Cancelled` is raised. Closing the generator early
        (or Ctrl-C) cancels them too.
        """
        self._should_stop = should_stop
        self._generation += 1
        generation = self._generation
        self._drain()  # late messages of an earlier run's cancelled jobs
        starts = [0] * len(jobs)
        started_now = [False] * len(jobs)
        unstarted_losses = [0] * len(jobs)
        workers = [""] * len(jobs)
        todo = deque(range(len(jobs)))
        inflight: dict[Any, int] = {}

        def absorb() -> None:
            for (gen, index), kind, data in self._drain():
                if gen != generation:
                    continue
                if kind == "start":
                    starts[index] += 1
                    started_now[index] = True
                    workers[index] = data.get("worker", "")
                if on_event is not None:
                    on_event(JobEvent(index, kind, {**data, "attempt": starts[index]}))

        self._absorb_now = absorb
        try:
            while todo or inflight:
                while todo:
                    index = todo.popleft()
                    started_now[index] = False
                    inflight[self._submit([generation, index], jobs[index])] = index
                done = self._wait(list(inflight), POLL_S)
                absorb()
                if should_stop is not None and should_stop():
                    raise Cancelled()
                for handle in done:
                    index = inflight.pop(handle)
                    status, payload = self._collect(handle)
                    common = {"index": index, "attempts": starts[index],
                              "worker": workers[index]}
                    if status == "lost":
                        # a job lost before it started was only queued on a broken pool;
                        # it is charged nothing, unless workers never get to start it
                        unstarted_losses[index] += not started_now[index]
                        if started_now[index] and starts[index] >= self.max_attempts:
                            yield Outcome(**common, lost=True, error=(
                                f"its worker died {starts[index]} times (last: {payload})"))
                        elif unstarted_losses[index] > 2 * self.max_attempts:
                            yield Outcome(**common, lost=True, error=(
                                f"workers died before starting it (last: {payload})"))
                        else:
                            todo.append(index)
                    elif status == "error":
                        yield Outcome(**common, error=payload)
                    else:
                        yield Outcome(**common, value=payload)
        finally:
            self._absorb_now = None
            if inflight:
                self._cancel(list(inflight))


def map_jobs(executor: Executor, fn: Callable[..., Any], arg_tuples: Sequence[tuple],
             events: Events | None = None, label: str = "job", progress_offset: float = 0.0,
             progress_total: float | None = None,
             labels: Sequence[str] | None = None) -> list[Any]:
    """`[fn(*args) for args in arg_tuples]`, run on `executor`, results in input order.

    For a scenario's own protocol (e.g. one job per leave-one-class-out fold). Progress
    is the sum of the jobs' own fractions, reported as `progress_offset + sum` of
    `progress_total` (default: the number of jobs), so it can be one stage of a longer
    run; `events.cancel()` stops the jobs and raises `Cancelled`; a job that fails raises
    `JobFailed` with its traceback. Jobs are named `label i`, or by `labels` (one each).
    """
    total = len(arg_tuples) if progress_total is None else progress_total
    events = events if events is not None else Events()
    names = list(labels) if labels is not None else [f"{label} {i}"
                                                     for i in range(len(arg_tuples))]
    if len(names) != len(arg_tuples):
        raise ValueError(f"{len(names)} labels for {len(arg_tuples)} jobs")
    jobs = [Job(fn, tuple(args), name) for args, name in zip(arg_tuples, names, strict=True)]
    fractions = [0.0] * len(jobs)
    lock = threading.Lock()

    def on_event(event: JobEvent) -> None:
        if event.kind == "progress" and event.data["total"] > 0:
            with lock:
                fractions[event.index] = min(1.0, event.data["done"] / event.data["total"])
                events.progress(progress_offset + sum(fractions), total,
                                f"{jobs[event.index].label}: {event.data['label']}")
        elif event.kind == "log":
            events.log(f"[{jobs[event.index].label}] {event.data['message']}")

    values: list[Any] = [None] * len(jobs)
    outcomes = executor.run(jobs, on_event, should_stop=lambda: events.cancelled)
    try:
        for outcome in outcomes:
            if not outcome.ok:
                raise JobFailed(f"{jobs[outcome.index].label} failed: {outcome.error}")
            values[outcome.index] = outcome.value
            fractions[outcome.index] = 1.0
            events.progress(progress_offset + sum(fractions), total,
                            f"{jobs[outcome.index].label} done")
    finally:
        outcomes.close()  # a failed job stops the others at once
    return values
