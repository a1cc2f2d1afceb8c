"""`hri serve` on a thread, `hri record` against it: the file round-trips unchanged."""

from __future__ import annotations

import json
import threading

import numpy as np
import pytest
from live_helpers import free_port

from console.cli import main
from sensors.bvh import read_bvh
from sensors.leap import read_leap
from sensors.myo import read_myo_csv


def _serve(argv: list[str]) -> tuple[threading.Thread, list[int]]:
    codes: list[int] = []
    thread = threading.Thread(target=lambda: codes.append(main(argv)), daemon=True)
    thread.start()
    return thread, codes


@pytest.mark.parametrize("device, flag, suffix", [
    ("myo", "--csv", "csv"), ("glove", "--bvh", "bvh"), ("leap", "--frames", "jsonl")])
def test_serve_then_record_gives_the_same_file(device, flag, suffix, recordings, tmp_path,
                                                capsys):
    port = free_port()
    rate = {"myo": "4000", "glove": "600", "leap": "500"}[device]
    server, codes = _serve(["serve", device, flag, str(recordings[device]), "--port", str(port),
                            "--rate", rate])
    out = tmp_path / f"recorded.{suffix}"
    extra = ["--skeleton", str(recordings["glove"])] if device == "glove" else []
    code = main(["--json", "record", device, "--source", f"live:{device}://127.0.0.1:{port}",
                 "--out", str(out), "--seconds", "1.5", *extra])
    server.join(timeout=10)
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert code == 0 and codes == [0] and summary["malformed"] == 0
    if device == "myo":
        a, b = read_myo_csv(recordings["myo"]), read_myo_csv(out)
        assert np.array_equal(a.timestamps, b.timestamps) and np.array_equal(a.emg, b.emg)
    elif device == "glove":
        assert np.array_equal(read_bvh(out).values, read_bvh(recordings["glove"]).values)
    else:
        assert [f.timestamp for f in read_leap(out)] == \
            [f.timestamp for f in read_leap(recordings["leap"])]


@pytest.mark.parametrize("argv, words", [
    (["serve", "glove", "--bvh", "missing.bvh"], "BVH file 'missing.bvh' does not exist"),
    (["serve", "myo", "--csv", "x.csv", "--rate", "0"], "--rate must be positive"),
    (["serve", "leap", "--frames", "x.jsonl", "--port", "70000"], "not a port number"),
    (["record", "myo", "--out", "x.csv", "--seconds", "1", "--source", "live:nope"],
     "unknown live device 'nope'"),
    (["record", "leap", "--out", "x.jsonl", "--seconds", "1", "--source", "live:myo"],
     "is a myo address, expected live:leap"),
    (["record", "glove", "--out", "x.bvh", "--seconds", "0"], "--seconds must be positive"),
])
def test_mistakes_exit_2_with_one_line(argv, words, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]
