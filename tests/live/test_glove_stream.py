"""Axis Neuron BVH broadcast: TCP and UDP replay → client → the file's `BvhMotion`."""

from __future__ import annotations

import socket

import numpy as np
import pytest
from live_helpers import FAST, free_port, wait_until

from sensors.bvh import BvhJoint, BvhMotion, read_bvh, write_bvh
from sensors.live.address import parse_address
from sensors.live.glove import GloveClient, parse_axis_frame, split_prefix
from sensors.replay.devices import glove_server


def _client(port: int, scheme: str = "glove", query: str = "", **kw) -> GloveClient:
    return GloveClient(parse_address(f"live:{scheme}://127.0.0.1:{port}{query}"), **FAST, **kw)


@pytest.mark.parametrize("avatar", [0, None], ids=["index+name prefix", "bare values"])
def test_tcp_every_frame_arrives_intact_and_in_order(recordings, avatar):
    motion = read_bvh(recordings["glove"])
    with glove_server(motion, rate=600, avatar=avatar) as server, \
            _client(server.port).start() as client:
        samples = client.take(count=motion.n_frames, seconds=10)
    assert [s.seq for s in samples] == list(range(motion.n_frames))
    live = client.to_motion(samples)
    assert np.array_equal(live.values, motion.values)
    assert live.names == motion.names  # rebuilt on the Perception Neuron skeleton
    assert client.status().malformed == 0


def test_udp_datagrams_to_the_bound_port(recordings):
    motion = read_bvh(recordings["glove"])
    port = free_port(socket.SOCK_DGRAM)
    with _client(port, "glove+udp").start() as client:
        assert wait_until(lambda: client.status().state == "connected")
        with glove_server(motion, port=port, rate=400, udp=True):
            samples = client.take(count=motion.n_frames, seconds=10)
    assert np.array_equal(client.to_motion(samples).values, motion.values)


def test_frames_are_rebuilt_against_a_given_bvh_header(tmp_path):
    joints = [BvhJoint("Root", -1, np.zeros(3), ("Xposition", "Yposition", "Zposition",
                                                  "Zrotation", "Xrotation", "Yrotation")),
              BvhJoint("Tip", 0, np.array([0.0, 10, 0]), ("Zrotation", "Xrotation",
                                                          "Yrotation"), np.ones(3))]
    motion = BvhMotion(joints, 0.01, np.round(np.random.default_rng(1).normal(size=(40, 9)), 6))
    header = write_bvh(motion, tmp_path / "header.bvh")
    with glove_server(motion, rate=800) as server, \
            _client(server.port, query=f"?skeleton={header}").start() as client:
        live = client.to_motion(client.take(count=40, seconds=10))
    assert live.names == ["Root", "Tip"] and live.frame_time == pytest.approx(0.01)
    assert np.array_equal(live.values, motion.values)


def test_garbage_frames_are_counted_and_skipped(recordings):
    motion = read_bvh(recordings["glove"])
    garbage = {3: "0 Avatar00 1.0 2.0 3.0 ||\n",               # too few values
               9: "0 Avatar00 " + "x " * 180 + "||\n",         # not numbers
               20: "0 Avatar00 " + "nan " * 180 + "||\n",      # NaN
               30: "\x00\xff||"}                               # binary noise
    with glove_server(motion, rate=600, inject=garbage) as server, \
            _client(server.port).start() as client:
        samples = client.take(count=motion.n_frames, seconds=10)
        status = client.status()
    assert np.array_equal(client.to_motion(samples).values, motion.values)
    assert status.malformed == len(garbage) and status.state == "connected"


def test_a_width_that_fits_no_skeleton_says_how_to_fix_it():
    motion = BvhMotion([BvhJoint("R", -1, np.zeros(3), ("Xrotation",))], 0.01,
                       np.zeros((10, 1)))
    with glove_server(motion, rate=500) as server, _client(server.port).start() as client:
        assert wait_until(lambda: client.status().malformed >= 5)
        assert "?skeleton=FILE.bvh" in client.status().last_error


def test_prefix_forms():
    assert split_prefix("0 Avatar00 1 2") == (0, ["1", "2"])
    assert split_prefix("Avatar00 1 2") == (None, ["1", "2"])
    assert split_prefix("1 2") == (None, ["1", "2"])
    assert parse_axis_frame("3 Avatar03 1.5 -2 ", 2).tolist() == [1.5, -2.0]
    assert parse_axis_frame("0 Avatar00 1.5 -2 ||", 2).tolist() == [1.5, -2.0]
    with pytest.raises(ValueError, match="expected 3 values"):
        parse_axis_frame("0 Avatar00 1 2", 3)


def test_a_udp_port_already_taken_is_reported_not_shared():
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as taken:
        taken.bind(("127.0.0.1", 0))
        with _client(taken.getsockname()[1], "glove+udp").start() as client:
            assert wait_until(lambda: "in use" in client.status().last_error)
            assert client.status().state == "disconnected"
