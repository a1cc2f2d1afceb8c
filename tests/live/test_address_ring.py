"""`live:` address parsing and the ring buffer's bounded memory."""

from __future__ import annotations

import pytest

from common.errors import UserError
from sensors.live.address import is_live, parse_address
from sensors.live.ring import RingBuffer


@pytest.mark.parametrize("text, device, transport, host, port, path", [
    ("live:glove://127.0.0.1:7001", "glove", "tcp", "127.0.0.1", 7001, ""),
    ("live:glove+udp://127.0.0.1:7002", "glove", "udp", "127.0.0.1", 7002, ""),
    ("live:glove", "glove", "tcp", "127.0.0.1", 7001, ""),
    ("live:leap", "leap", "ws", "127.0.0.1", 6437, "/v6.json"),
    ("live:leap://127.0.0.1:9000", "leap", "ws", "127.0.0.1", 9000, "/v6.json"),
    ("live:myo://localhost:7100", "myo", "tcp", "localhost", 7100, ""),
])
def test_addresses_name_device_transport_host_port(text, device, transport, host, port, path):
    a = parse_address(text)
    assert (a.device, a.transport, a.host, a.port, a.path) == (device, transport, host, port,
                                                               path)
    assert parse_address(str(a)) == a  # str() gives back an equivalent address


def test_options_and_cameras():
    a = parse_address("live:glove://127.0.0.1:7001?skeleton=/data/header.bvh&avatar=1")
    assert a.options == {"skeleton": "/data/header.bvh", "avatar": "1"}
    assert parse_address("live:camera://2").target == 2
    assert parse_address("live:camera").target == 0
    assert parse_address("live:camera:rtsp://cam.local/stream").target == "rtsp://cam.local/stream"
    assert parse_address("live:camera:/videos/signer.mp4").target == "/videos/signer.mp4"
    assert is_live("live:myo") and not is_live("recordings/myo.csv")


@pytest.mark.parametrize("text, words", [
    ("live:kinect://127.0.0.1:1", "unknown live device 'kinect'"),
    ("live:leap+udp://127.0.0.1:1", "unknown leap transport 'udp'"),
    ("live:myo://127.0.0.1:99999", "port"),
    ("live:myo://127.0.0.1:0", "port"),
    ("live:myo:127.0.0.1:7100", "live:myo://HOST:PORT"),
    ("myo://127.0.0.1:7100", "must start with 'live:'"),
    ("live:camera://front", "live:camera://INDEX"),
])
def test_bad_addresses_are_user_errors_quoting_them(text, words):
    with pytest.raises(UserError) as err:
        parse_address(text)
    assert words in str(err.value) and text in str(err.value)


def test_ring_overwrites_the_oldest_and_counts_it():
    ring: RingBuffer[int] = RingBuffer(3)
    for i in range(5):
        ring.put(i)
    assert len(ring) == 3 and ring.overwritten == 2 and ring.total == 5
    assert ring.get(timeout=0) == 2
    assert ring.drain() == [3, 4]
    assert ring.get(timeout=0.01) is None
