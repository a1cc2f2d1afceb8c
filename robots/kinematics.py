"""Forward kinematics from the robot description alone, in numpy.

Retargeting and inverse kinematics need link poses without a physics engine (and
faster than one): this follows the URDF conventions the engines load, so
`forward(robot, q)` agrees with either engine's link frames.
"""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.spatial.transform import Rotation

from robots.description import Robot


@cache
def _origin(xyz: tuple, rpy: tuple) -> np.ndarray:
    """A joint's fixed origin transform, built once per distinct origin (read-only)."""
    T = np.eye(4)
    # URDF rpy: fixed-axis roll, pitch, yaw (extrinsic x, y, z)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = xyz
    T.setflags(write=False)
    return T


def axis_rotation(axis: tuple, angle: float) -> np.ndarray:
    """4×4 rotation by `angle` about `axis` (Rodrigues' formula).

    Written out because it runs once per joint per pose inside inverse-kinematics solves
    (the isl-act signer's reach table: ~170,000 calls), where scipy's
    `Rotation.from_rotvec(...).as_matrix()` spends ~40 µs a call validating one vector;
    tested against it (`tests/robots`)."""
    x, y, z = np.asarray(axis, float) / np.linalg.norm(axis)
    c, s = np.cos(angle), np.sin(angle)
    k = 1.0 - c
    return np.array([[c + x * x * k, x * y * k - z * s, x * z * k + y * s, 0.0],
                     [y * x * k + z * s, c + y * y * k, y * z * k - x * s, 0.0],
                     [z * x * k - y * s, z * y * k + x * s, c + z * z * k, 0.0],
                     [0.0, 0.0, 0.0, 1.0]])


def forward(robot: Robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """World transform (4×4) of every link for commanded joint values `q`."""
    values = dict(zip(robot.all_joint_names, robot.expand(q), strict=True))
    poses = {robot.root: np.eye(4)}
    pending = list(robot.joints)
    while pending:
        joint = next(j for j in pending if j.parent in poses)
        pending.remove(joint)
        T = poses[joint.parent] @ _origin(tuple(joint.xyz), tuple(joint.rpy))
        poses[joint.child] = T @ axis_rotation(joint.axis, values[joint.name])
    return poses


def point(robot: Robot, q: np.ndarray, link: str, offset=(0.0, 0.0, 0.0)) -> np.ndarray:
    """World position of a point fixed in `link` (e.g. a fingertip offset)."""
    T = forward(robot, q)[link]
    return T[:3, :3] @ np.asarray(offset, float) + T[:3, 3]
