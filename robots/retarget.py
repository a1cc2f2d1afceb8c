"""Retargeting a glove demonstration onto a robot arm and hand.

Input: the demonstration's hand location (wrist relative to the right shoulder, in arm
lengths, body frame x forward, y left, z up), the hand's rotation (hand frame: x along the
fingers, z out of the back of the hand) and five finger flexions (0..1). Output: a joint
trajectory within the robot's limits, and the hand position and orientation error of
every frame.

Arm: damped least squares IK (Δq = Jᵀ(JJᵀ + λ²I)⁻¹e) on the shoulder→wrist chain, warm
started from the previous frame so the motion stays smooth in time, position first and
orientation weighted by `orientation_weight` metres per radian. The chain's kinematics are
evaluated here from the robot description with an analytic Jacobian (the generic
`robots.kinematics.forward` walks the whole robot per call, far too slow inside an IK
loop); a test checks both agree. Fingers: flexion × each joint's upper limit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from common.errors import UserError
from robots.description import Robot
from robots.kinematics import forward
from robots.trajectory import Trajectory

#: the glove's hand frame expressed in the robot's hand-link frame: at zero pose RASA's
#: fingers point down (−z) and the palm faces the body (+y), i.e. the back of the hand −y
HAND_IN_LINK = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])


@dataclass(frozen=True)
class HandMap:
    """Which robot joints make up the arm chain and which ones each finger drives."""

    base: str
    arm_joints: tuple[str, ...]
    shoulder_link: str
    fingers: dict[str, tuple[str, ...]]  # glove finger → robot joints


RASA_RIGHT = HandMap(
    base="torso",
    arm_joints=("r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
                "r_wrist_yaw", "r_wrist_pitch", "r_wrist_roll"),
    shoulder_link="r_upper_arm_r_shoulder_pitch_link",
    fingers={"thumb": ("r_thumb_opposition", "r_thumb_mcp", "r_thumb_ip"),
             "index": ("r_index_mcp", "r_index_pip", "r_index_dip"),
             "middle": ("r_middle_mcp", "r_middle_pip", "r_middle_dip"),
             "ring": ("r_ring_mcp", "r_ring_pip", "r_ring_dip"),
             "little": ("r_little_mcp", "r_little_pip", "r_little_dip")},
)
HAND_MAPS = {"rasa": RASA_RIGHT}


def _origin(xyz: tuple, rpy: tuple) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()  # URDF fixed-axis rpy
    T[:3, 3] = xyz
    return T


class ArmChain:
    """Serial chain base → tip of the arm joints, with base pose at the robot's zero."""

    def __init__(self, robot: Robot, hand_map: HandMap, q_rest: np.ndarray) -> None:
        by_name = {j.name: j for j in robot.joints}
        missing = [n for n in hand_map.arm_joints if n not in by_name]
        if missing:
            raise UserError(f"robot {robot.name} has no joint {missing[0]!r}")
        self.joints = [by_name[n] for n in hand_map.arm_joints]
        self.index = [robot.joint_names.index(n) for n in hand_map.arm_joints]
        self.lower = np.array([j.lower for j in self.joints])
        self.upper = np.array([j.upper for j in self.joints])
        # pose of the first joint's parent link, at the rest pose (the torso does not move)
        self.base = forward(robot, q_rest)[self.joints[0].parent]
        self.origins = [_origin(j.xyz, j.rpy) for j in self.joints]
        self.axes = [np.asarray(j.axis, float) / np.linalg.norm(j.axis) for j in self.joints]

    def tip(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Tip transform (4×4), joint positions and world joint axes for arm values q."""
        T = self.base.copy()
        points, axes = [], []
        for origin, axis, value in zip(self.origins, self.axes, q, strict=True):
            T = T @ origin
            points.append(T[:3, 3].copy())
            axes.append(T[:3, :3] @ axis)
            R = np.eye(4)
            R[:3, :3] = Rotation.from_rotvec(axis * value).as_matrix()
            T = T @ R
        return T, np.array(points), np.array(axes)

    def solve(self, position: np.ndarray, rotation: np.ndarray, q0: np.ndarray,
              orientation_weight: float = 0.05, damping: float = 0.05,
              iterations: int = 40) -> np.ndarray:
        q = q0.copy()
        for _ in range(iterations):
            T, points, axes = self.tip(q)
            e_pos = position - T[:3, 3]
            e_rot = Rotation.from_matrix(rotation @ T[:3, :3].T).as_rotvec()
            e = np.concatenate([e_pos, orientation_weight * e_rot])
            if np.linalg.norm(e_pos) < 1e-4 and np.linalg.norm(e_rot) < 1e-3:
                break
            J = np.vstack([np.cross(axes, T[:3, 3] - points).T, orientation_weight * axes.T])
            dq = J.T @ np.linalg.solve(J @ J.T + damping**2 * np.eye(6), e)
            q = np.clip(q + dq, self.lower, self.upper)
        return q


def _best(chain: ArmChain, target: np.ndarray, goal: np.ndarray, starts: list[np.ndarray],
          incumbent: tuple[np.ndarray, float, float] | None) -> tuple[np.ndarray, float, float]:
    """The solution with the least error (position in m + orientation in rad × 0.05)."""
    best = incumbent
    for start in starts:
        q = chain.solve(target, goal, start)
        T = chain.tip(q)[0]
        pe = float(np.linalg.norm(T[:3, 3] - target))
        re = float(np.degrees(Rotation.from_matrix(goal @ T[:3, :3].T).magnitude()))
        if best is None or pe + 0.05 * np.radians(re) < best[1] + 0.05 * np.radians(best[2]):
            best = (q, pe, re)
    return best


@dataclass(frozen=True)
class Retargeted:
    trajectory: Trajectory
    position_error_m: np.ndarray      # per frame
    orientation_error_deg: np.ndarray  # per frame
    targets: np.ndarray               # wrist targets (frames × 3, robot frame)


def retarget(robot: Robot, location: np.ndarray, hand_rotation: Rotation, flexion: np.ndarray,
             fps: float, hand_map: HandMap | None = None, rest_pose: str = "neutral",
             max_frames: int = 60) -> Retargeted:
    """Joint trajectory that puts the robot's wrist and hand where the demonstration's were.

    `location` is in arm lengths (scaled by the robot's own arm length here), relative to
    the shoulder. Long demonstrations are resampled to at most `max_frames` keyframes.
    """
    hand_map = hand_map or HAND_MAPS.get(robot.name)
    if hand_map is None:
        raise UserError(f"no hand map for robot {robot.name!r} (choices: "
                        f"{', '.join(sorted(HAND_MAPS))})")
    n = len(location)
    if n < 2 or hand_rotation.single or len(hand_rotation) != n or len(flexion) != n:
        raise UserError("retarget: location, rotation and flexion need the same ≥ 2 frames")
    keep = np.unique(np.linspace(0, n - 1, min(n, max_frames)).round().astype(int))
    location, flexion = np.asarray(location, float)[keep], np.asarray(flexion, float)[keep]
    hand_rotation = hand_rotation[keep]
    times = keep / fps
    q_rest = robot.pose(rest_pose)
    chain = ArmChain(robot, hand_map, q_rest)
    poses = forward(robot, q_rest)
    shoulder = poses[hand_map.shoulder_link][:3, 3]
    wrist = chain.tip(np.zeros(len(chain.joints)))[0][:3, 3]
    arm_length = float(np.linalg.norm(wrist - shoulder))
    targets = shoulder + location * arm_length
    goals = hand_rotation.as_matrix() @ HAND_IN_LINK.T
    q_arm = q_rest[chain.index]
    # fallback starts when warm starting gets caught at a joint limit (local minimum)
    seeds = [robot.pose(p)[chain.index] for p in sorted(robot.poses) if p != rest_pose]
    rows, pos_err, rot_err = [], [], []
    for target, goal in zip(targets, goals, strict=True):
        q_arm, pe, re = _best(chain, target, goal, [q_arm], None)
        if pe > 0.01 or re > 20.0:
            q_arm, pe, re = _best(chain, target, goal, seeds, (q_arm, pe, re))
        pos_err.append(pe)
        rot_err.append(re)
        rows.append(q_arm)
    q = np.tile(q_rest, (len(keep), 1))
    q[:, chain.index] = np.array(rows)
    names = robot.joint_names
    upper = robot.upper
    for f, joints in enumerate(hand_map.fingers.values()):
        for joint in joints:
            j = names.index(joint)
            q[:, j] = np.clip(flexion[:, f], 0, 1) * 0.9 * upper[j]
    trajectory = Trajectory(times - times[0], robot.clamp(q), tuple(names))
    return Retargeted(trajectory, np.array(pos_err), np.array(rot_err), targets)
