"""Sweeps: many independent runs of a scenario, on this machine or on a Dask cluster.

`executors` run jobs (a picklable function and its arguments) serially, on a local
process pool or on Dask; scenarios use `map_jobs` for their own multi-run protocols
(e.g. leave-one-class-out folds). `grid`, `sweep_dir`, `summary` and `runner` make a
sweep of a scenario's config grid, resumable from its directory.
"""

from scenarios.sweeps.executors import (
    EXECUTORS,
    Executor,
    JobFailed,
    LocalExecutor,
    SerialExecutor,
    make_executor,
    map_jobs,
)
from scenarios.sweeps.jobs import Job, JobEvent, Outcome, job_events

__all__ = [
    "EXECUTORS", "Executor", "Job", "JobEvent", "JobFailed", "LocalExecutor", "Outcome",
    "SerialExecutor", "job_events", "make_executor", "map_jobs",
]
