"""Leap WebSocket v6 and Myo EMG lines: replay → client → the file readers' values."""

from __future__ import annotations

import json

import numpy as np
import pytest
from live_helpers import FAST, same_leap, wait_until

from sensors.leap import SERVICE_VERSION
from sensors.live.address import parse_address
from sensors.live.client import ProtocolMismatch
from sensors.live.leap import LeapClient
from sensors.live.myo import MyoClient
from sensors.replay.devices import leap_messages, leap_server, myo_server
from sensors.replay.server import ReplayServer, WebSocketBroadcast


def _leap(port: int) -> LeapClient:
    return LeapClient(parse_address(f"live:leap://127.0.0.1:{port}/v6.json"), **FAST)


def _myo(port: int, **kw) -> MyoClient:
    return MyoClient(parse_address(f"live:myo://127.0.0.1:{port}"), **FAST, **kw)


def test_leap_frames_arrive_intact_and_in_order(recordings, leap_file):
    with leap_server(leap_messages(recordings["leap"]), rate=500) as server, \
            _leap(server.port).start() as client:
        frames = LeapClient.to_frames(client.take(count=len(leap_file), seconds=10))
    assert len(frames) == len(leap_file)
    assert all(same_leap(a, b) for a, b in zip(frames, leap_file, strict=True))
    assert any(not f.hands for f in frames) and client.status().malformed == 0


def test_leap_garbage_messages_are_counted_and_skipped(recordings, leap_file):
    garbage = {2: "{not json", 5: json.dumps({"id": 1}), 8: "[]",
               12: json.dumps({"id": 3, "timestamp": 1, "hands": [{"id": 1}],
                               "pointables": []})}
    with leap_server(leap_messages(recordings["leap"]), rate=500, inject=garbage) as server, \
            _leap(server.port).start() as client:
        frames = LeapClient.to_frames(client.take(count=len(leap_file), seconds=10))
        status = client.status()
    assert [f.id for f in frames] == [f.id for f in leap_file]
    assert status.malformed == len(garbage) and "missing field" in status.last_error


def test_leap_protocol_version_it_does_not_speak_stops_the_client(leap_file):
    hello = json.dumps({"serviceVersion": SERVICE_VERSION, "version": 7})
    transport = WebSocketBroadcast(path="/v6.json", hello=hello)
    with ReplayServer(transport, lambda i: "{}", 10, rate=100), \
            _leap(transport.port).start() as client:
        with pytest.raises(ProtocolMismatch, match="protocol 7"):
            client.take(seconds=5)
        assert client.status().state == "failed"


def test_myo_samples_arrive_intact_and_in_order(myo_file):
    with myo_server(myo_file, rate=4000) as server, _myo(server.port).start() as client:
        recording = MyoClient.to_recording(client.take(count=len(myo_file.timestamps),
                                                       seconds=10))
    assert np.array_equal(recording.timestamps, myo_file.timestamps)
    assert np.array_equal(recording.emg, myo_file.emg) and recording.emg.dtype == np.int8


def test_myo_garbage_lines_are_counted_and_skipped(myo_file):
    garbage = {1: "1,2,3\n", 4: "x,1,2,3,4,5,6,7,8\n", 7: "99,1,2,3,4,5,6,7,300\n",
               9: "1005000,1,2,3,4,5,6,7,8\n"}  # a timestamp that goes back
    with myo_server(myo_file, rate=4000, inject=garbage) as server, \
            _myo(server.port).start() as client:
        recording = MyoClient.to_recording(client.take(count=len(myo_file.timestamps),
                                                       seconds=10))
        status = client.status()
    assert np.array_equal(recording.timestamps, myo_file.timestamps)
    assert status.malformed == len(garbage)


def test_a_slow_consumer_loses_the_oldest_samples_counted(myo_file):
    n = len(myo_file.timestamps)
    with myo_server(myo_file, rate=4000) as server, \
            _myo(server.port, capacity=50).start() as client:
        assert wait_until(lambda: client.status().frames == n)
        kept = client.ring.drain()
        status = client.status()
    assert len(kept) == 50 and status.overwritten == n - 50
    assert kept[-1].value.timestamp == myo_file.timestamps[-1]  # the newest are kept
