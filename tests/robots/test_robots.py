"""Robot descriptions: joints, poses, kinematics, trajectories and HOAP-2 motion files."""

from __future__ import annotations

import numpy as np
import pytest

import engines
from common.errors import UserError
from robots import get_robot, motion_csv, names
from robots.kinematics import axis_rotation, forward
from robots.trajectory import Trajectory


def test_robot_joint_counts_match_the_papers():
    assert len(get_robot("hoap2").joint_names) == 25
    assert len(get_robot("rasa").joint_names) >= 29
    assert len(get_robot("uhand").joint_names) == 5


def test_rasa_right_hand_has_five_fingers_with_two_or_more_flexions_and_opposition():
    joints = get_robot("rasa").joint_names
    for finger in ("thumb", "index", "middle", "ring", "little"):
        flex = [j for j in joints if j.startswith(f"r_{finger}_") and "opposition" not in j]
        assert len(flex) >= 2, finger
    assert "r_thumb_opposition" in joints


@pytest.mark.parametrize("name", names())
def test_every_robot_has_poses_cameras_and_limits(name):
    robot = get_robot(name)
    assert "neutral" in robot.poses and "front" in robot.cameras
    assert np.all(robot.lower <= robot.upper)
    for pose, q in robot.poses.items():
        assert np.all((q >= robot.lower - 1e-9) & (q <= robot.upper + 1e-9)), pose


def test_uhand_has_the_rps_poses():
    assert {"rock", "paper", "scissors", "open"} <= set(get_robot("uhand").poses)


@pytest.mark.parametrize("name", ["rasa", "hoap2", "uhand"])
def test_numpy_kinematics_agrees_with_mujoco(name):
    robot = get_robot(name)
    rng = np.random.default_rng(0)
    q = robot.lower + rng.random(len(robot.joint_names)) * (robot.upper - robot.lower)
    ours = forward(robot, q)
    with engines.make_engine("mujoco") as engine:
        engine.load(robot)
        engine.reset(q)
        for link, T in ours.items():
            assert np.allclose(engine.data.body(link).xpos, T[:3, 3], atol=1e-6), link


def test_axis_rotation_is_scipys_rotation_vector():
    from scipy.spatial.transform import Rotation

    rng = np.random.default_rng(0)
    for _ in range(50):
        axis, angle = rng.normal(size=3), rng.uniform(-np.pi, np.pi)
        expected = Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle).as_matrix()
        R = axis_rotation(tuple(axis), angle)
        np.testing.assert_allclose(R[:3, :3], expected, atol=1e-12)
        np.testing.assert_array_equal(R[3], [0, 0, 0, 1])
        np.testing.assert_array_equal(R[:3, 3], 0)


def test_bad_names_list_the_choices():
    robot = get_robot("uhand")
    with pytest.raises(UserError, match=r"choices: .*rock"):
        robot.pose("lizard")
    with pytest.raises(UserError, match=r"choices: .*front"):
        robot.camera("top")
    with pytest.raises(UserError, match="hoap2, rasa, uhand"):
        get_robot("nao")


def test_trajectory_interpolates_clamps_and_validates():
    robot = get_robot("uhand")
    traj = Trajectory.from_keyframes(robot, [(0.0, robot.pose("open")),
                                             (1.0, robot.pose("rock"))])
    half = traj.sample(0.5, smooth=False)
    assert np.allclose(half, (robot.pose("open") + robot.pose("rock")) / 2)
    wild = Trajectory(traj.times, traj.positions * 10, traj.joint_names).for_robot(robot)
    assert np.all(wild.positions <= robot.upper)
    with pytest.raises(UserError, match="strictly increasing"):
        Trajectory(np.array([0.0, 0.0]), traj.positions, traj.joint_names)
    with pytest.raises(UserError, match="NaN"):
        Trajectory(traj.times, traj.positions * np.nan, traj.joint_names)


def test_hoap2_motion_csv_round_trip(tmp_path):
    robot = get_robot("hoap2")
    traj = Trajectory.from_keyframes(robot, [(0.0, robot.pose("neutral")),
                                             (1.0, robot.pose("arms_forward")),
                                             (2.0, robot.pose("crouch"))]).resampled(20)
    path = motion_csv.write(robot, traj, tmp_path / "wave.csv")
    header = path.read_text().splitlines()[0].split(",")
    assert len(header) == 27 and header[:2] == ["frame", "time"]
    back = motion_csv.read(robot, path)
    # pulses quantise angles to 1/209 degree
    assert np.degrees(np.abs(back.positions - traj.positions)).max() < 0.01
    assert np.allclose(back.times, traj.times, atol=1e-4)


def test_hoap2_pulses_follow_sign_and_coefficient():
    robot = get_robot("hoap2")
    q = robot.vector({"RARM_JOINT1": np.radians(10), "LARM_JOINT1": np.radians(10)}, "zero")
    pulses = dict(zip(robot.joint_names, motion_csv.to_pulses(robot, q), strict=True))
    assert pulses["RARM_JOINT1"] == 2090 and pulses["LARM_JOINT1"] == -2090


@pytest.mark.parametrize("text, message", [
    ("", "empty"),
    ("frame,time,NOSE\n0,0,1\n", "unknown joint column"),
    ("frame,time,BODY_JOINT\n0,0\n", ":2: expected 3 values"),
    ("frame,time,BODY_JOINT\n0,0,abc\n", ":2: column 'BODY_JOINT' is not a number"),
    ("frame,time,BODY_JOINT\n0,0,nan\n", "NaN"),
    ("frame,time,BODY_JOINT\n0,1,0\n1,0.5,0\n", "increase strictly"),
    ("frame,time,BODY_JOINT\n0,0,99999999\n", "outside its limits"),
])
def test_malformed_motion_files_name_the_problem(text, message):
    with pytest.raises(UserError, match=message):
        motion_csv.loads(get_robot("hoap2"), text, "bad.csv")
