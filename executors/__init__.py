"""Executors: where independent jobs run — in this process, on a local process pool, or on
a Dask cluster.

A job is a picklable function and its arguments (`executors.jobs.Job`). Scenarios use
`map_jobs` for their own multi-run protocols (e.g. leave-one-class-out folds); the
console's grid sweeps submit one job per cell; `auto` picks the local pool when more
than one core is free and serial otherwise. Executors are picked by name from
`REGISTRY`, and how a run is executed (`Execution`) is kept apart from the experiment's
config: it must not change the metrics.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

from common.errors import UserError
from common.registry import Registry
from executors.base import Executor, JobFailed, cores, map_jobs
from executors.jobs import Job, JobEvent, Outcome, job_events

REGISTRY: Registry[type[Executor]] = Registry("executor")
REGISTRY.register("serial", "executors.serial:SerialExecutor")
REGISTRY.register("local", "executors.local:LocalExecutor")
REGISTRY.register("dask", "executors.dask_cluster:DaskExecutor")
REGISTRY.register("auto", "executors.auto:make_auto")  # local when cores are free, else serial


@dataclass(frozen=True)
class Execution:
    """How a run is executed: recorded beside its config (`execution` in results.json).

    `executor` names a registered executor; `address` is a Dask scheduler (empty: start a
    LocalCluster); `workers` sizes the pool or LocalCluster (0: one per core; a resolved
    serial execution says 1, the process it runs in). `requested` is set only by
    `resolved()`: what was asked for when it chose another executor (`auto`).
    """

    executor: str = "serial"
    address: str = ""
    workers: int = 0
    requested: str = ""

    def __post_init__(self) -> None:
        for name in filter(None, (self.executor, self.requested)):
            REGISTRY.target(name)  # unknown names: one line with the choices
        if self.address and self.executor != "dask":
            raise UserError(f"--address is for the dask executor (executor is "
                            f"{self.executor!r})")
        if self.workers < 0:
            raise UserError(f"--workers must be 0 (one per core) or more, got {self.workers}")

    def resolved(self) -> Execution:
        """The executor a run will actually use and its worker count, decided once (at
        the run's start), so results.json says what ran, not what was asked: `auto`
        becomes `local` with its pool size or `serial`, by the cores free now (see
        `executors.auto`); a pool or LocalCluster of 0 workers gets the core count, serial
        always 1. A resolved execution resolves to itself, and makes the same executor
        every time."""
        if self.executor == "auto":
            from executors.auto import pool_size

            pool = pool_size(self.workers or None)
            return Execution("local", workers=pool, requested="auto") if pool > 1 else (
                Execution("serial", workers=1, requested="auto"))
        if self.executor == "serial" and self.workers != 1:
            return replace(self, workers=1)  # one process, this one
        if self.workers == 0 and (self.executor == "local" or (
                self.executor == "dask" and not self.address)):
            return replace(self, workers=cores())
        return self

    def make(self, max_attempts: int = 3) -> Executor:
        """A new executor of this kind; use it as a context manager."""
        return make_executor(self.executor, self.address or None, self.workers or None,
                             max_attempts)

    def to_dict(self) -> dict:
        """The fields, `requested` only when `resolved()` set it."""
        return {k: v for k, v in asdict(self).items() if k != "requested" or v}


def make_executor(name: str, address: str | None = None, workers: int | None = None,
                  max_attempts: int = 3) -> Executor:
    """`serial`, `local` (process pool) or `dask` (`address` of a scheduler, else a
    LocalCluster of `workers` processes); `workers` defaults to the number of cores."""
    cls = REGISTRY.load(name)
    if address and name != "dask":
        raise UserError(f"--address is for the dask executor (executor is {name!r})")
    if workers is not None and workers < 1:
        raise UserError(f"workers must be at least 1, got {workers}")
    if name == "serial":
        return cls(max_attempts=1)
    if name == "dask":
        return cls(address, workers, max_attempts)
    return cls(workers, max_attempts)


EXECUTORS = tuple(REGISTRY.names())

__all__ = [
    "EXECUTORS", "REGISTRY", "Execution", "Executor", "Job", "JobEvent", "JobFailed",
    "Outcome", "cores", "job_events", "make_executor", "map_jobs",
]
