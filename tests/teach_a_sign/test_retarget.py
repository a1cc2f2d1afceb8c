"""Retargeting a demonstration onto RASA (damped least squares IK, fingers)."""

from __future__ import annotations

import numpy as np
import pytest

from performers.signs import SIGNS, sign_trajectory
from robots import get_robot
from robots.kinematics import forward
from robots.retarget import RASA_RIGHT, ArmChain, retarget


@pytest.fixture(scope="module")
def rasa():
    return get_robot("rasa")


def test_chain_kinematics_agree_with_the_robot_description(rasa) -> None:
    chain = ArmChain(rasa, RASA_RIGHT, rasa.pose("neutral"))
    rng = np.random.default_rng(0)
    for _ in range(5):
        q = rasa.pose("neutral").copy()
        q[chain.index] = rng.uniform(chain.lower, chain.upper)
        np.testing.assert_allclose(chain.tip(q[chain.index])[0], forward(rasa, q)["r_hand"],
                                   atol=1e-9)


@pytest.mark.parametrize("name", ["Orange", "Bye", "Black"])
def test_signs_are_reached_within_limits_and_smoothly(rasa, name) -> None:
    sign = next(s for s in SIGNS if s.name == name)
    location, rotation, flexion = sign_trajectory(sign, np.linspace(0, 1, 40))
    result = retarget(rasa, location, rotation, flexion, fps=30)
    q = result.trajectory.positions
    assert np.all(q >= rasa.lower - 1e-9) and np.all(q <= rasa.upper + 1e-9)
    assert np.mean(result.position_error_m) < 0.01
    assert np.mean(result.orientation_error_deg) < 15
    assert np.max(np.abs(np.diff(q, axis=0))) < 0.6  # no jumps between keyframes
    # the hand really goes where the IK says
    hand = np.array([forward(rasa, row)["r_hand"][:3, 3] for row in q[::10]])
    np.testing.assert_allclose(hand, result.targets[::10], atol=0.05)


def test_finger_flexion_drives_finger_joints(rasa) -> None:
    orange = next(s for s in SIGNS if s.name == "Orange")
    location, rotation, flexion = sign_trajectory(orange, np.linspace(0, 1, 10))
    q = retarget(rasa, location, rotation, flexion, fps=10).trajectory
    names = list(q.joint_names)
    index, middle = q.positions[:, names.index("r_index_pip")], \
        q.positions[:, names.index("r_middle_pip")]
    assert np.all(index > middle + 0.5)   # Orange: index closed, middle open
