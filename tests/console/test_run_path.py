"""The one run path: every ending of a run becomes a run directory marked with its status."""

from __future__ import annotations

import json

import pytest
import run_scenarios

from console.run_path import (
    INTERRUPTED,
    TRACEBACK,
    KeptEvents,
    record,
    run_and_record,
    run_scenario,
)
from executors import Execution
from scenarios import Cancelled, Recorder

PROBE = run_scenarios.SCENARIO


def config(**values):
    return PROBE.make_config(overrides=values)


def results(run_dir) -> dict:
    return json.loads((run_dir / "results.json").read_text())


def test_a_finished_run_is_ok_timed_and_records_its_execution(tmp_path):
    execution = Execution("local", workers=2)
    recorded = run_and_record(PROBE, config(), Recorder(), tmp_path, execution)
    data = results(recorded.run_dir)
    assert data["status"] == "ok" and data["schema_version"] == 1
    assert data["execution"] == {"executor": "local", "address": "", "workers": 2}
    assert data["tables"]["execution"] == [execution.to_dict()]  # the scenario got it
    assert data["metrics"]["wall_time_s"] > 0 and data["metrics"]["steps"] == 3
    assert not (recorded.run_dir / TRACEBACK).exists() and not recorded.crashed


@pytest.mark.parametrize(("load", "expected"), [
    (0.0, {"executor": "local", "address": "", "workers": 2, "requested": "auto"}),
    (1.5, {"executor": "serial", "address": "", "workers": 1, "requested": "auto"})])
def test_auto_is_recorded_as_the_executor_it_chose_and_the_scenario_ran_on_that(
        tmp_path, monkeypatch, load, expected):
    import executors.auto

    monkeypatch.setattr(executors.auto, "cores", lambda: 2)
    monkeypatch.setattr(executors.auto.os, "getloadavg", lambda: (load, load, load))
    monkeypatch.setattr(executors.auto, "busy_cores", lambda: load)
    data = results(run_and_record(PROBE, config(), Recorder(), tmp_path,
                                  Execution("auto")).run_dir)
    assert data["execution"] == expected
    assert data["tables"]["execution"] == [expected]  # one choice, made before the run


def test_a_pool_of_one_per_core_is_recorded_with_its_size(tmp_path, monkeypatch):
    import executors

    monkeypatch.setattr(executors, "cores", lambda: 3)
    data = results(run_and_record(PROBE, config(), Recorder(), tmp_path,
                                  Execution("local")).run_dir)
    assert data["execution"] == {"executor": "local", "address": "", "workers": 3}


def test_a_bug_is_a_failed_run_with_its_traceback_and_partial_tables(tmp_path):
    events = Recorder()
    recorded = run_and_record(PROBE, config(outcome="crash"), events, tmp_path)
    data = results(recorded.run_dir)
    assert data["status"] == "failed" and recorded.crashed
    assert data["message"] == "ZeroDivisionError: division by zero"
    assert "return 1 / 0" in (recorded.run_dir / TRACEBACK).read_text()
    assert len(data["tables"]["steps"]) == 3 and (recorded.run_dir / "steps.csv").is_file()
    assert (recorded.run_dir / "plots" / "curve.png").is_file()
    assert data["execution"] == Execution().resolved().to_dict()  # serial, workers 1
    assert events.logs[-1] == "step 3 of 3"  # the caller's events saw everything too


def test_a_user_error_mid_run_is_failed_with_its_message_and_no_traceback(tmp_path):
    recorded = run_and_record(PROBE, config(outcome="user-error"), Recorder(), tmp_path)
    data = results(recorded.run_dir)
    assert data["status"] == "failed" and not recorded.crashed
    assert data["message"] == "field 'source': no recordings in '/nowhere'"
    assert not (recorded.run_dir / TRACEBACK).exists()


def test_a_cancelled_run_keeps_what_it_had_reached(tmp_path):
    events = Recorder()
    recorded = run_and_record(PROBE, config(outcome="cancel"), events, tmp_path)
    data = results(recorded.run_dir)
    assert data["status"] == "cancelled" and events.cancelled
    assert [row["step"] for row in data["tables"]["steps"]] == [0, 1, 2]


def test_ctrl_c_passes_the_worker_half_but_is_recorded_as_cancelled(tmp_path):
    with pytest.raises(KeyboardInterrupt):
        run_scenario(PROBE, config(outcome="interrupt"), Recorder())
    recorded = run_and_record(PROBE, config(outcome="interrupt"), Recorder(), tmp_path)
    data = results(recorded.run_dir)
    assert (data["status"], data["message"]) == ("cancelled", INTERRUPTED)
    assert len(data["tables"]["steps"]) == 3


def test_a_run_directory_that_cannot_be_written_is_reported_not_raised(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    recorded = record(run_scenario(PROBE, config(), Recorder()), blocker / "runs")
    assert recorded.run_dir is None and recorded.result.status == "ok"
    assert recorded.error.startswith("could not write the run directory: ")


def test_kept_events_keep_each_table_as_reported_and_cancel_the_wrapped_events():
    inner = Recorder()
    kept = KeptEvents(inner)
    rows = [{"a": 1}]
    kept.table("t", rows)
    rows[0]["a"] = 2  # the scenario goes on mutating its own rows
    assert kept.partial("probe", None, "cancelled", "").tables == {"t": [{"a": 1}]}
    assert inner.tables["t"] is rows
    kept.cancel()
    assert inner.cancelled and kept.cancelled
    with pytest.raises(Cancelled):
        kept.check_cancelled()
