"""Both engines against the contract, each other, and the pictures they make."""

from __future__ import annotations

import numpy as np
import pytest

import engines
from engines.check import check_engine
from engines.playback import play
from robots import get_robot, names
from robots.trajectory import Trajectory

ENGINES = engines.names()
ROBOTS = names()
# tolerances, stated once: a smooth 1.5 s sweep of every joint (below) is tracked with an
# RMS error under TRACK_RMS_DEG on each engine; the two engines' joint trajectories stay
# within PARITY_MAX_DEG of each other at every sample
TRACK_RMS_DEG = 1.5
TRACK_MAX_DEG = 4.0
PARITY_MAX_DEG = 3.0


def every_joint_sweep(robot, seconds: float = 1.5) -> Trajectory:
    """Every joint moves from neutral to 15 % or 85 % of its range (the farther) and back."""
    t = np.linspace(0.0, seconds, 31)
    neutral = robot.pose("neutral")
    low, high = (robot.lower + f * (robot.upper - robot.lower) for f in (0.15, 0.85))
    mid = np.where(np.abs(high - neutral) > np.abs(low - neutral), high, low)
    s = np.sin(np.pi * t[:, None] / seconds) ** 2
    return Trajectory(t, robot.clamp(neutral + s * (mid - neutral)), robot.joint_names)


@pytest.fixture(scope="module")
def playbacks():
    out = {}
    for robot_name in ROBOTS:
        robot = get_robot(robot_name)
        traj = every_joint_sweep(robot)
        for engine_name in ENGINES:
            with engines.make_engine(engine_name) as engine:
                engine.load(robot)
                out[robot_name, engine_name] = play(engine, traj, rate=60.0)
    return out


@pytest.mark.parametrize("engine_name", ENGINES)
@pytest.mark.parametrize("robot_name", ROBOTS)
def test_engine_conformance(engine_name, robot_name):
    check_engine(engines.make_engine(engine_name), get_robot(robot_name))


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_same_joint_names_in_both_engines(robot_name):
    robot = get_robot(robot_name)
    orders = []
    for engine_name in ENGINES:
        with engines.make_engine(engine_name) as engine:
            engine.load(robot)
            orders.append(engine.joint_names)
    assert all(order == robot.joint_names for order in orders)


@pytest.mark.parametrize("engine_name", ENGINES)
@pytest.mark.parametrize("robot_name", ROBOTS)
def test_every_joint_is_tracked(playbacks, robot_name, engine_name):
    err = np.degrees(playbacks[robot_name, engine_name].tracking_error)
    moved = np.ptp(playbacks[robot_name, engine_name].positions, axis=0)
    assert np.all(moved > 0.05), "every joint must actually move in the sweep"
    assert np.sqrt(np.mean(err**2)) < TRACK_RMS_DEG
    assert err.max() < TRACK_MAX_DEG


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_engines_agree_on_joint_trajectories(playbacks, robot_name):
    a, b = (playbacks[robot_name, e].positions for e in ENGINES)
    assert a.shape == b.shape
    assert np.degrees(np.abs(a - b)).max() < PARITY_MAX_DEG


def test_unknown_engine_lists_choices():
    from common.errors import UserError

    with pytest.raises(UserError, match="mujoco, pybullet"):
        engines.make_engine("webots")
