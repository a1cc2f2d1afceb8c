"""Executors: the same jobs give the same ordered results on serial, local and Dask;
job errors come back as text; a job whose worker dies is retried, up to a limit."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import sweep_jobs

from common.errors import UserError
from executors import Execution, Job, JobFailed, make_executor, map_jobs
from scenarios.events import Cancelled, Recorder

distributed = pytest.importorskip("distributed")


@pytest.fixture(scope="module")
def local():
    with make_executor("local", workers=2) as executor:
        yield executor


@pytest.fixture(scope="module")
def dask_local_cluster():
    with make_executor("dask", workers=2) as executor:
        yield executor


@pytest.mark.parametrize("name", ["serial", "local", "dask"])
def test_map_jobs_returns_results_in_order_and_forwards_progress(name, request):
    fixture = {"local": "local", "dask": "dask_local_cluster"}.get(name)
    executor = request.getfixturevalue(fixture) if fixture else make_executor("serial")
    assert map_jobs(executor, sweep_jobs.square, [(i,) for i in range(7)]) == [
        i * i for i in range(7)]
    events = Recorder()
    pids = map_jobs(executor, sweep_jobs.report_progress, [(3,), (3,)], events, label="fold")
    assert events.progress_calls[-1][:2] == (2.0, 2)
    assert any(label.startswith("fold 1: step") for _, _, label in events.progress_calls)
    assert events.logs.count("[fold 0] hello from the worker") == 1
    staged = Recorder()
    map_jobs(executor, sweep_jobs.report_progress, [(2,)], staged, progress_offset=3,
             progress_total=10)
    assert staged.progress_calls[-1][:2] == (4.0, 10)
    if name == "serial":
        assert set(pids) == {os.getpid()}
    else:
        assert os.getpid() not in pids


@pytest.mark.parametrize("name", ["local", "dask"])
def test_prestarted_workers_have_warmed_up_before_the_first_job(name):
    with make_executor(name, workers=2) as executor:
        executor.prestart(("sweep_jobs",))
        assert map_jobs(executor, sweep_jobs.warmed_here, [()] * 4) == [True] * 4


def test_serial_jobs_progress_reaches_the_submitter_while_the_job_runs():
    class Seeing(Recorder):
        def progress(self, done, total, label=""):
            sweep_jobs.SEEN_BY_SUBMITTER.append(label)
            super().progress(done, total, label)

    sweep_jobs.SEEN_BY_SUBMITTER.clear()
    seen, = map_jobs(make_executor("serial"), sweep_jobs.progress_seen_while_running, [(3,)],
                     Seeing())
    assert seen >= 2  # its first and last step (progress is throttled), before it returned
    assert len(sweep_jobs.SEEN_BY_SUBMITTER) == seen + 1  # only "done" came after


def test_serial_yields_each_outcome_before_it_starts_the_next_job():
    """A sweep records a serial cell as it ends: Ctrl-C later loses none that finished."""
    sweep_jobs.RAN.clear()
    outcomes = make_executor("serial").run([Job(sweep_jobs.note_run, (i,)) for i in range(3)])
    first = next(outcomes)
    assert (first.value, sweep_jobs.RAN) == (0, [0])
    outcomes.close()  # the others never run
    assert sweep_jobs.RAN == [0]


def test_map_jobs_names_each_job_by_its_label():
    events = Recorder()
    map_jobs(make_executor("serial"), sweep_jobs.report_progress, [(1,), (1,)], events,
             labels=["loco fold 0", "strict fold 0"])
    assert {"[loco fold 0] hello from the worker", "[strict fold 0] hello from the worker"
            } <= set(events.logs)
    with pytest.raises(ValueError, match="1 labels for 2 jobs"):
        map_jobs(make_executor("serial"), sweep_jobs.square, [(1,), (2,)], labels=["one"])


@pytest.mark.slow
def test_folds_as_jobs_give_the_serial_weights_bit_for_bit(local, dask_local_cluster):
    """A scenario's folds on a pool or a cluster: same seed → the serial run's numbers."""
    folds = [(held_out, 3) for held_out in range(3)]
    serial = map_jobs(make_executor("serial"), sweep_jobs.fit_fold, folds)
    for executor in (local, dask_local_cluster):
        parallel = map_jobs(executor, sweep_jobs.fit_fold, folds)
        for a, b in zip(serial, parallel, strict=True):
            assert np.array_equal(a["val_loss"], b["val_loss"])
            assert all(np.array_equal(a["weights"][k], b["weights"][k]) for k in a["weights"])
    assert not np.array_equal(serial[0]["val_loss"], serial[1]["val_loss"])


#: a script that, like a user's, builds its jobs and maps them on the local pool
FORKED_POOL = """
import json, sys
import sweep_jobs
from executors import Job, make_executor, map_jobs
with make_executor("local", workers=2) as executor:
    method = executor.start_method
    folds = map_jobs(executor, sweep_jobs.fit_fold, [(0, 3), (1, 3)])
    retried = list(executor.run([Job(sweep_jobs.die_once, (sys.argv[1], 5)),
                                 Job(sweep_jobs.square, (4,))]))
print(json.dumps({"method": method, "val_loss": [f["val_loss"].tolist() for f in folds],
                  "retried": sorted((o.index, o.value, o.attempts) for o in retried)}))
"""


def test_a_one_thread_process_forks_its_workers_and_gets_the_serial_numbers(tmp_path):
    """Forked workers start with the script's imports; the numbers stay the serial run's,
    and a worker that dies is still replaced."""
    env = {**os.environ, "OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",  # no BLAS pool
           "PYTHONPATH": os.pathsep.join([str(Path(sweep_jobs.__file__).parent), *sys.path])}
    out = subprocess.run([sys.executable, "-c", FORKED_POOL, str(tmp_path / "marker")],
                         env=env, capture_output=True, text=True, timeout=300, check=True)
    forked = json.loads(out.stdout.strip().splitlines()[-1])
    assert forked["method"] == "fork"
    serial = map_jobs(make_executor("serial"), sweep_jobs.fit_fold, [(0, 3), (1, 3)])
    assert forked["val_loss"] == [f["val_loss"].tolist() for f in serial]
    died, square = forked["retried"]
    assert died == [0, 5, 2] and square[:2] == [1, 16]  # the second job's attempts: 1 or 2


def test_workers_are_spawned_while_another_thread_runs_here():
    """A thread may hold a lock when the process forks; the child would wait on it for
    ever. So while one runs, the pool spawns fresh interpreters instead."""
    from executors.local import LocalExecutor, default_start_method

    stop = threading.Event()
    other = threading.Thread(target=stop.wait)
    other.start()
    try:
        assert default_start_method() == "spawn"
        with LocalExecutor(workers=1) as executor:
            assert map_jobs(executor, sweep_jobs.square, [(5,)]) == [25]
            assert executor.start_method == "spawn"
    finally:
        stop.set()
        other.join()
    with pytest.raises(ValueError, match="'fork' or 'spawn'"):
        LocalExecutor(workers=1, start_method="forkserver")


def test_dask_workers_do_not_trim_malloc(dask_local_cluster):
    """MALLOC_TRIM_THRESHOLD_ (set by Dask's nanny) made torch 60-75 % slower here."""
    env = dask_local_cluster._client.run(os.environ.get, "MALLOC_TRIM_THRESHOLD_")
    assert set(env.values()) == {None} and dask_local_cluster.notes == []
    threads = dask_local_cluster._client.run(os.environ.get, "OMP_NUM_THREADS")
    assert set(threads.values()) == {"1"}


@pytest.mark.parametrize("fixture", ["local", "dask_local_cluster"])
def test_job_error_is_returned_as_text_not_retried(fixture, request):
    executor = request.getfixturevalue(fixture)
    jobs = [Job(sweep_jobs.square, (3,)), Job(sweep_jobs.fail, ("bad value 42",))]
    outcomes = {o.index: o for o in executor.run(jobs)}
    assert outcomes[0].ok and outcomes[0].value == 9
    assert not outcomes[1].ok and "ValueError: bad value 42" in outcomes[1].error
    assert outcomes[1].attempts == 1 and not outcomes[1].lost
    with pytest.raises(JobFailed, match="bad value 42"):
        map_jobs(executor, sweep_jobs.fail, [("bad value 42",)])


@pytest.mark.slow
@pytest.mark.parametrize("fixture", ["local", "dask_local_cluster"])
def test_killed_worker_means_that_job_is_retried(fixture, request, tmp_path):
    executor = request.getfixturevalue(fixture)
    jobs = [Job(sweep_jobs.die_once, (str(tmp_path / "marker"), 5)),
            *(Job(sweep_jobs.square, (i,)) for i in range(4))]
    outcomes = {o.index: o for o in executor.run(jobs)}
    assert all(o.ok for o in outcomes.values()) and len(outcomes) == 5
    assert outcomes[0].value == 5 and outcomes[0].attempts == 2
    assert [outcomes[i].value for i in range(1, 5)] == [0, 1, 4, 9]


@pytest.mark.slow
def test_job_that_always_kills_its_worker_fails_alone(local, monkeypatch):
    monkeypatch.setattr(local, "max_attempts", 2)
    jobs = [Job(sweep_jobs.die_always), Job(sweep_jobs.square, (6,))]
    outcomes = {o.index: o for o in local.run(jobs)}
    assert outcomes[1].ok and outcomes[1].value == 36
    assert outcomes[0].lost and outcomes[0].attempts == 2 and "died 2 times" in outcomes[0].error


def test_cancel_stops_map_jobs():
    events = Recorder()
    events.cancel()
    with pytest.raises(Cancelled):
        map_jobs(make_executor("serial"), sweep_jobs.report_progress, [(2,), (2,)], events)


def test_unknown_executor_and_bad_workers_are_user_errors():
    from common.errors import UserError

    with pytest.raises(UserError, match="unknown executor 'slurm'"):
        make_executor("slurm")
    with pytest.raises(UserError, match="workers must be at least 1"):
        make_executor("local", workers=0)
    with pytest.raises(UserError, match="--address is for the dask executor"):
        make_executor("local", address="tcp://127.0.0.1:1")


@pytest.mark.parametrize(("load", "workers", "kind", "size"), [
    (0.0, None, "local", 2), (0.0, 1, "serial", 1), (1.2, None, "serial", 1),
    (3.9, None, "serial", 1)])
def test_auto_picks_the_pool_only_when_more_than_one_core_is_free(monkeypatch, load,
                                                                  workers, kind, size):
    import executors.auto

    monkeypatch.setattr(executors.auto, "cores", lambda: 2)
    monkeypatch.setattr(executors.auto.os, "getloadavg", lambda: (load, load, load))
    monkeypatch.setattr(executors.auto, "busy_cores", lambda: load)
    with make_executor("auto", workers=workers) as executor:
        assert (executor.name, executor.workers) == (kind, size)
        assert map_jobs(executor, sweep_jobs.square, [(3,), (4,)]) == [9, 16]


@pytest.mark.parametrize(("load", "workers", "kind", "size"), [
    (0.0, 0, "local", 2), (0.0, 1, "serial", 1), (1.2, 0, "serial", 1)])
def test_resolved_auto_names_the_executor_auto_makes(monkeypatch, load, workers, kind,
                                                       size):
    import executors.auto

    monkeypatch.setattr(executors.auto, "cores", lambda: 2)
    monkeypatch.setattr(executors.auto.os, "getloadavg", lambda: (load, load, load))
    monkeypatch.setattr(executors.auto, "busy_cores", lambda: None)  # no /proc/stat
    resolved = Execution("auto", workers=workers).resolved()
    assert (resolved.executor, resolved.workers, resolved.requested) == (kind, size, "auto")
    assert resolved.resolved() == resolved  # resolving again changes nothing
    with resolved.make() as made, make_executor("auto", workers=workers or None) as auto:
        assert (made.name, made.workers) == (auto.name, auto.workers)


@pytest.mark.parametrize(("load", "now", "free"), [
    (1.0, 0.05, 2),   # the previous run's weight on the 1-minute average: both are idle
    (1.0, 1.0, 1),    # somebody else is on a core
    (0.1, 1.9, 2),    # a burst now, an idle minute: the average decides
    (1.6, None, 0)])  # nothing but the average to go by
def test_free_cores_trust_the_cpus_now_when_they_are_idler_than_the_load_says(
        monkeypatch, load, now, free):
    import executors.auto

    monkeypatch.setattr(executors.auto, "cores", lambda: 2)
    monkeypatch.setattr(executors.auto.os, "getloadavg", lambda: (load, load, load))
    monkeypatch.setattr(executors.auto, "busy_cores", lambda: now)
    assert executors.auto.free_cores() == free


def test_cpu_times_count_the_cores_this_process_may_use() -> None:
    from executors.auto import busy_cores, cpu_times

    stat = ("cpu  300 0 100 900 50 0 0 0 0 0\n"
            "cpu0 100 0 50 400 25 0 0 0 0 0\n"
            "cpu1 200 0 50 500 25 0 0 0 0 0\n"
            "intr 12345 0 0\n")
    assert cpu_times(stat, {0}) == (150, 575)
    assert cpu_times(stat, {0, 1}) == (400, 1350)
    assert cpu_times(stat, {1, 7}) == (250, 775)  # a core not in the file counts nothing
    busy = busy_cores(0.05)
    assert busy is None or 0.0 <= busy <= len(os.sched_getaffinity(0))


def test_resolved_fills_in_pool_sizes_and_keeps_explicit_executions(monkeypatch):
    import executors

    monkeypatch.setattr(executors, "cores", lambda: 4)
    assert Execution("local").resolved() == Execution("local", workers=4)
    assert Execution("dask").resolved() == Execution("dask", workers=4)
    assert Execution().resolved() == Execution(workers=1)  # serial: this one process
    for kept in (Execution("local", workers=2),
                 Execution("dask", address="tcp://10.0.0.5:8786")):
        assert kept.resolved() == kept and "requested" not in kept.to_dict()
    with pytest.raises(UserError, match="slurm"):
        Execution("local", requested="slurm")
