"""Faults: server killed and restarted, restarted clocks, refused connections, stalls,
oversized messages. Each client keeps going and says what happened."""

from __future__ import annotations

import time

import numpy as np
import pytest
from live_helpers import FAST, free_port, wait_until

from sensors.live.address import parse_address
from sensors.live.leap import LeapClient
from sensors.live.myo import MyoClient
from sensors.replay.devices import leap_messages, leap_server, myo_server


def _stream(kind, recordings, myo_file):
    """(client class, make_server(**kw), timestamps of the recording)."""
    if kind == "myo":
        return MyoClient, lambda **kw: myo_server(myo_file, **kw), myo_file.timestamps
    messages = leap_messages(recordings["leap"])
    return (LeapClient, lambda **kw: leap_server(messages, **kw),
            np.array([m["timestamp"] for m in messages]))


def _address(kind: str, port: int):
    return parse_address(f"live:{kind}://127.0.0.1:{port}")


@pytest.mark.parametrize("kind", ["myo", "leap"])
def test_server_killed_mid_stream_client_reconnects_and_continues(kind, recordings, myo_file):
    cls, make, stamps = _stream(kind, recordings, myo_file)
    n, half = len(stamps), len(stamps) // 2
    first = make(rate=400).start()
    port = first.port
    client = cls(_address(kind, port), **FAST).start()
    try:
        before = client.take(count=half // 2, seconds=10)
        first.stop()  # killed mid-stream
        assert wait_until(lambda: client.status().state == "disconnected")
        with make(port=port, rate=400, start=half):  # back, where the device now is
            after = []  # (what was buffered before the kill, then the resumed stream)
            while not after or after[-1].value.timestamp != stamps[-1]:
                sample = client.get(timeout=10)
                assert sample is not None, "the stream did not resume"
                after.append(sample)
        status = client.status()
    finally:
        client.close()
    got = np.array([s.value.timestamp for s in before + after])
    assert status.reconnects == 1 and status.rebased == 0
    assert np.all(np.diff(got) > 0)  # in order across the reconnect
    assert np.array_equal(got[-(n - half):], stamps[half:])  # continues where it resumed
    assert [s.seq for s in before + after] == list(range(len(got)))


def test_a_restarted_device_clock_is_rebased_to_keep_order(myo_file):
    n = len(myo_file.timestamps)
    server = myo_server(myo_file, rate=4000).start()
    port = server.port
    with MyoClient(_address("myo", port), **FAST).start() as client:
        first = client.take(count=n, seconds=10)
        server.stop()
        with myo_server(myo_file, port=port, rate=4000):  # clock starts again at its origin
            second = client.take(count=n, seconds=10)
        status = client.status()
    stamps = np.array([s.value.timestamp for s in first + second])
    assert status.rebased == 1 and np.all(np.diff(stamps) > 0)
    assert np.array_equal(np.diff(stamps[n:]), np.diff(myo_file.timestamps))
    assert np.array_equal(np.stack([s.value.emg for s in second]), myo_file.emg)


def test_refused_then_available_connects_with_backoff(myo_file):
    port = free_port()
    changes = []
    with MyoClient(_address("myo", port), on_status=changes.append, **FAST).start() as client:
        assert wait_until(lambda: "refused" in client.status().last_error)
        assert client.status().state == "disconnected" and client.status().connects == 0
        with myo_server(myo_file, port=port, rate=2000):
            got = client.take(count=20, seconds=10)
    assert len(got) == 20
    states = [c.state for c in changes]
    assert states[0] == "disconnected" and "connected" in states


def test_a_stalled_stream_is_reported_within_a_second(myo_file):
    changes = []
    with myo_server(myo_file, rate=4000, loop=False) as server, \
            MyoClient(_address("myo", server.port), on_status=changes.append,
                      **FAST).start() as client:
        client.take(count=len(myo_file.timestamps), seconds=10)  # then the server goes quiet
        last = time.perf_counter()
        time.sleep(max(0.0, last + 1.0 - time.perf_counter()))
        status = client.status()
    assert status.state == "stalled" and status.stalls == 1
    assert "stalled" in [c.state for c in changes]


def test_a_connection_silent_too_long_is_dropped_and_reopened(myo_file):
    with myo_server(myo_file, rate=4000) as server:
        client = MyoClient(_address("myo", server.port), **FAST)
        client.stall_after, client.drop_after = 0.1, 0.3
        with client.start():
            client.take(count=len(myo_file.timestamps), seconds=10)
            assert wait_until(lambda: client.status().reconnects >= 1)
            assert "reconnecting" in client.status().last_error or \
                client.status().state in ("connected", "stalled")


def test_an_endless_line_is_discarded_not_buffered(myo_file):
    n = len(myo_file.timestamps)
    huge = {10: "1" * (1 << 20) + "0"}  # over a megabyte without a newline, then samples
    with myo_server(myo_file, rate=4000, inject=huge) as server, \
            MyoClient(_address("myo", server.port), **FAST).start() as client:
        assert server.wait(10)
        assert wait_until(lambda: client.status().frames >= n - 1)
        time.sleep(0.05)
        got = client.ring.drain()
        status = client.status()
    # the discarded run (with the sample glued to its tail, if any) is lost; nothing else
    stamps = [s.value.timestamp for s in got]
    assert status.malformed == 1 and n - 1 <= len(got) <= n
    assert set(stamps) <= set(myo_file.timestamps.tolist()) and stamps == sorted(stamps)
