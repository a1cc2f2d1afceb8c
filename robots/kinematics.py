"""Forward kinematics from the robot description alone, in numpy.

Retargeting and inverse kinematics need link poses without a physics engine (and
faster than one): this follows the URDF conventions the engines load, so
`forward(robot, q)` agrees with either engine's link frames.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from robots.description import Robot


def _origin(xyz: tuple, rpy: tuple) -> np.ndarray:
    T = np.eye(4)
    # URDF rpy: fixed-axis roll, pitch, yaw (extrinsic x, y, z)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = xyz
    return T


def forward(robot: Robot, q: np.ndarray) -> dict[str, np.ndarray]:
    """World transform (4×4) of every link for commanded joint values `q`."""
    values = dict(zip(robot.all_joint_names, robot.expand(q), strict=True))
    poses = {robot.root: np.eye(4)}
    pending = list(robot.joints)
    while pending:
        joint = next(j for j in pending if j.parent in poses)
        pending.remove(joint)
        T = poses[joint.parent] @ _origin(joint.xyz, joint.rpy)
        R = np.eye(4)
        R[:3, :3] = Rotation.from_rotvec(np.asarray(joint.axis, float)
                                         / np.linalg.norm(joint.axis)
                                         * values[joint.name]).as_matrix()
        poses[joint.child] = T @ R
    return poses


def point(robot: Robot, q: np.ndarray, link: str, offset=(0.0, 0.0, 0.0)) -> np.ndarray:
    """World position of a point fixed in `link` (e.g. a fingertip offset)."""
    T = forward(robot, q)[link]
    return T[:3, :3] @ np.asarray(offset, float) + T[:3, 3]
