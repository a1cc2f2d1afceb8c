"""BVH reading, writing and forward kinematics (sensors/bvh.py)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from common.errors import UserError
from sensors.bvh import (
    BvhJoint,
    BvhMotion,
    format_bvh,
    forward_kinematics,
    intrinsic_euler,
    parse_bvh,
    read_bvh,
)

TWO_BONES = """HIERARCHY
ROOT Hips
{
\tOFFSET 0 0 0
\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
\tJOINT Arm
\t{
\t\tOFFSET 10 0 0
\t\tCHANNELS 3 Zrotation Xrotation Yrotation
\t\tEnd Site
\t\t{
\t\t\tOFFSET 5 0 0
\t\t}
\t}
}
MOTION
Frames: 2
Frame Time: 0.0166667
1 2 3 0 0 0 0 0 0
0 0 0 90 0 0 0 90 0
"""


def test_forward_kinematics_matches_hand_computed_values() -> None:
    motion = parse_bvh(TWO_BONES)
    pose = forward_kinematics(motion)
    # frame 0: root translated to (1, 2, 3), no rotation → arm at (11, 2, 3)
    np.testing.assert_allclose(pose.position("Arm")[0], [11, 2, 3], atol=1e-9)
    # frame 1: root turned 90° about z: its +x offset (10, 0, 0) lands on +y
    np.testing.assert_allclose(pose.position("Arm")[1], [0, 10, 0], atol=1e-9)
    # the arm's world rotation: z 90° then its own x 90° (intrinsic ZXY order)
    expected = Rotation.from_euler("z", 90, degrees=True) * Rotation.from_euler(
        "x", 90, degrees=True)
    got = pose.rotation("Arm")[1]
    assert (got * expected.inv()).magnitude() < 1e-9


@pytest.mark.parametrize("order", ["ZXY", "XYZ", "YZX", "ZYX"])
def test_euler_angles_become_the_rotations_scipy_gives(order) -> None:
    angles = np.random.default_rng(0).uniform(-180, 180, (500, 3))
    angles[:3] = [[90, 0, 0], [0, 90, 0], [30, -90, 45]]  # axes alone and gimbal lock
    ours, theirs = intrinsic_euler(order, angles), Rotation.from_euler(order, angles,
                                                                       degrees=True)
    np.testing.assert_allclose(ours.as_matrix(), theirs.as_matrix(), atol=1e-12)


def test_channel_order_is_respected() -> None:
    """ZXY and XYZ orders give different rotations for the same three numbers."""
    zxy = parse_bvh(TWO_BONES)
    xyz = parse_bvh(TWO_BONES.replace("CHANNELS 3 Zrotation Xrotation Yrotation",
                                      "CHANNELS 3 Xrotation Yrotation Zrotation"))
    a = zxy.values.copy()
    a[1, 6:9] = [30, 40, 50]
    za = BvhMotion(zxy.joints, zxy.frame_time, a)
    xa = BvhMotion(xyz.joints, xyz.frame_time, a)
    rz = forward_kinematics(za).rotation("Arm")[1]
    rx = forward_kinematics(xa).rotation("Arm")[1]
    assert (rz * rx.inv()).magnitude() > 0.1


def test_round_trip_keeps_hierarchy_and_values(tmp_path) -> None:
    motion = parse_bvh(TWO_BONES)
    path = tmp_path / "x.bvh"
    path.write_text(format_bvh(motion))
    back = read_bvh(path)
    assert back.names == motion.names
    assert [j.channels for j in back.joints] == [j.channels for j in motion.joints]
    np.testing.assert_allclose(back.values, motion.values, atol=1e-4)
    np.testing.assert_allclose(back.joints[1].end_site, [5, 0, 0])
    assert back.frame_time == pytest.approx(motion.frame_time, abs=1e-6)


def test_position_channels_on_every_joint_replace_offsets() -> None:
    joints = [BvhJoint("Hips", -1, np.zeros(3), ("Xposition", "Yposition", "Zposition",
                                                  "Yrotation", "Xrotation", "Zrotation")),
              BvhJoint("Arm", 0, np.array([10.0, 0, 0]),
                       ("Xposition", "Yposition", "Zposition", "Yrotation", "Xrotation",
                        "Zrotation"))]
    values = np.array([[0, 0, 0, 0, 0, 0, 3, 4, 0, 0, 0, 0]], float)
    motion = parse_bvh(format_bvh(BvhMotion(joints, 0.01, values)))
    np.testing.assert_allclose(forward_kinematics(motion).position("Arm")[0], [3, 4, 0])


@pytest.mark.parametrize(("edit", "line", "words"), [
    (lambda t: t.replace("0 0 0 90 0 0 0 90 0", "0 0 0 90 0 0 0 90"), 20, "expected 9 values"),
    (lambda t: t.replace("0 0 0 90 0 0 0 90 0\n", ""), 19, "truncated"),
    (lambda t: t.replace("1 2 3 0 0 0", "1 2 x 0 0 0"), 19, "'x' is not a number"),
    (lambda t: t.replace("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"), 9, "unknown channel"),
    (lambda t: t.replace("OFFSET 10 0 0", "OFFSET 10 zero 0"), 8, "not a number"),
    (lambda t: t.replace("Frames: 2", "Frames: two"), 17, "frame count"),
    (lambda t: t.replace("1 2 3 0 0 0", "1 2 nan 0 0 0"), 19, "NaN"),
])
def test_malformed_files_name_the_line(tmp_path, edit, line, words) -> None:
    path = tmp_path / "bad.bvh"
    path.write_text(edit(TWO_BONES))
    with pytest.raises(UserError) as err:
        read_bvh(path)
    message = str(err.value)
    assert str(path) in message and f"line {line}:" in message and words in message


def test_missing_file_is_a_user_error(tmp_path) -> None:
    with pytest.raises(UserError, match="does not exist"):
        read_bvh(tmp_path / "nope.bvh")


@pytest.mark.data
def test_reads_the_real_motion_capture_file(data_dir) -> None:
    motion = read_bvh(data_dir / "bvh" / "AV_8Walk_Meredith_HVHA_Rep1.bvh")
    assert motion.n_frames == 1064 and len(motion.joints) == 23
    assert motion.frame_time == pytest.approx(1 / 120, rel=1e-3)
    pose = forward_kinematics(motion)
    head, hips = pose.position("Head"), pose.position("Hips")
    # a walk: the head stays above the hips, which travel
    assert np.all(head[:, 1] > hips[:, 1])
    assert np.linalg.norm(hips[-1] - hips[0]) > 5
    np.testing.assert_allclose(parse_bvh(format_bvh(motion)).values, motion.values, atol=1e-6)
