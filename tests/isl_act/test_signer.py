"""The synthetic signer: 20 gestures, inverse kinematics that follows the paths, and
videos that are the same for the same seed."""

from __future__ import annotations

import numpy as np
import pytest

from common.errors import UserError
from engines import make_engine
from performers.isl_gestures import GESTURES, NAMES, PAPER_GESTURES, gesture, sample_path
from performers.isl_signer import (
    ARM,
    CHEST,
    SIGNER,
    Performer,
    arm_path,
    make_performers,
    perform,
)
from robots import get_robot
from robots.kinematics import forward


def test_twenty_gestures_with_the_papers_eight():
    assert len(NAMES) == len(set(NAMES)) == 20
    assert set(PAPER_GESTURES) == {"shoot", "river", "recover", "quiet_down", "miss", "meet",
                                   "heap", "go"}
    for g in GESTURES:
        assert g.hands(), g.name
        assert g.right is not None  # the right hand signs every gesture
    with pytest.raises(UserError, match="unknown gesture 'wave'"):
        gesture("wave")


def test_performers_differ_and_repeat_for_a_seed():
    people = make_performers(5, seed=0)
    assert people == make_performers(5, seed=0)
    assert len({p.speed for p in people}) == 5 and people != make_performers(5, seed=1)


@pytest.mark.slow
def test_inverse_kinematics_follows_the_hand_path(isl_cache):
    robot = get_robot(SIGNER)
    performer = Performer(0, 1.0, 1.0, 1.0, 0.0, 0.0)
    g = gesture("meet")
    for side in ("right", "left"):
        joints = arm_path(g, side, performer)
        index = [robot.joint_names.index(f"{side[0]}_{j}") for j in ARM]
        start, end = np.asarray(g.hands()[side][0]), np.asarray(g.hands()[side][-1])
        for knot, expected in ((0, start), (-1, end)):
            q = robot.pose("neutral")
            q[index] = joints[knot]
            wrist = forward(robot, q)[f"{side[0]}_hand"][:3, 3]
            # the frontal plane (lateral, up) the camera sees is followed within 2 cm
            assert np.abs(wrist[1:] - (CHEST[1:] + expected)).max() < 0.02
    assert sample_path(g.right, np.array([0.0, 1.0])).tolist() == [list(g.right[0]),
                                                                   list(g.right[-1])]


@pytest.mark.slow
def test_same_seed_same_video(isl_cache):
    performer = make_performers(2, seed=0)[1]
    videos = []
    with make_engine("mujoco") as engine:
        engine.load(get_robot(SIGNER))
        for _ in range(2):
            videos.append(perform(engine, gesture("go"), performer, "dim",
                                  np.random.default_rng(7), 160, 120, fps=8.0, duration=1.0))
    assert videos[0].shape[1:] == (120, 160, 3) and len(videos[0]) >= 8
    np.testing.assert_array_equal(videos[0], videos[1])
    assert videos[0][:, :, :20].mean() < 20  # the dark background the paper asks for
