"""Turns what a glove wearer's right arm does into Perception Neuron joint rotations.

Input per frame: the wrist relative to the right shoulder (body frame, cm), the hand's
rotation (body frame) and five finger flexions. Output: a `BvhMotion` of the whole
skeleton, the way Axis Neuron would export it (the rest of the body stands still, the
left arm hangs). Arm rotations come from closed-form two-bone IK with the elbow hanging
down and slightly out, which is how people hold their elbows when signing.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from sensors.bvh import BvhMotion, encode_rotations
from sensors.neuron import (
    BVH_FROM_BODY,
    FINGERS,
    FULL_FLEXION_DEG,
    finger_joints,
    hand_rotation_from_body,
    neuron_skeleton,
)

#: the elbow swings toward this body-frame direction (down, a little back and outward)
ELBOW_HINT = np.array([-0.25, -0.45, -1.0])


def _min_rotation(a: np.ndarray, b: np.ndarray) -> Rotation:
    """Per-row shortest rotation taking unit vectors `a` onto `b` (frames × 3)."""
    a = np.broadcast_to(a, b.shape)
    axis = np.cross(a, b)
    sin = np.linalg.norm(axis, axis=1)
    cos = np.einsum("ij,ij->i", a, b)
    angle = np.arctan2(sin, cos)
    safe = np.where(sin[:, None] > 1e-9, axis / np.maximum(sin, 1e-12)[:, None], 0.0)
    return Rotation.from_rotvec(safe * angle[:, None])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def arm_motion(height_cm: float, wrist_cm: np.ndarray, hand: Rotation, flexion: np.ndarray,
               frame_time: float, hips_cm: np.ndarray | None = None,
               displacement: bool = False) -> BvhMotion:
    """The full-skeleton motion whose right wrist, hand and fingers do as asked.

    `wrist_cm` (frames × 3) is relative to the right shoulder joint (`RightArm`) in the
    body frame; targets out of reach are pulled in to 98 % of the arm's length.
    """
    joints = neuron_skeleton(height_cm, displacement)
    names = [j.name for j in joints]
    n = len(wrist_cm)
    idx = {name: i for i, name in enumerate(names)}
    upper = float(np.linalg.norm(joints[idx["RightForeArm"]].offset))
    fore = float(np.linalg.norm(joints[idx["RightHand"]].offset))
    target = np.asarray(wrist_cm, float) @ BVH_FROM_BODY.T
    reach = np.linalg.norm(target, axis=1, keepdims=True)
    target = target * np.minimum(1.0, 0.98 * (upper + fore) / np.maximum(reach, 1e-9))
    dist = np.clip(np.linalg.norm(target, axis=1), abs(upper - fore) + 1e-3, upper + fore)
    along = _unit(target)
    hint = BVH_FROM_BODY @ _unit(ELBOW_HINT)
    perp = _unit(hint - np.einsum("ij,j->i", along, hint)[:, None] * along)
    cos_a = np.clip((upper**2 + dist**2 - fore**2) / (2 * upper * dist), -1, 1)
    elbow = upper * (cos_a[:, None] * along + np.sqrt(1 - cos_a**2)[:, None] * perp)
    bone = np.array([-1.0, 0, 0])  # right-arm bones point −X at rest
    r_upper = _min_rotation(bone, _unit(elbow))
    r_fore = _min_rotation(r_upper.apply(bone), _unit(target - elbow)) * r_upper
    r_hand = hand_rotation_from_body(hand)

    local = {name: Rotation.identity(n) for name in names}
    local["RightArm"] = r_upper
    local["RightForeArm"] = r_upper.inv() * r_fore
    local["RightHand"] = r_fore.inv() * r_hand
    local["LeftArm"] = Rotation.from_euler("z", np.full((n, 1), -88.0), degrees=True)
    flexion = np.clip(np.asarray(flexion, float), 0, 1.2)
    for f, finger in enumerate(FINGERS):
        # fingers curl about the hand's +Z in BVH rest axes (toward the palm); the thumb
        # folds across the palm about −Y
        axis = np.array([0.0, -1.0, 0.0]) if finger == "Thumb" else np.array([0.0, 0, 1.0])
        for joint, full in zip(finger_joints("Right", finger), FULL_FLEXION_DEG[finger],
                               strict=True):
            angle = np.deg2rad(full) * flexion[:, f]
            local[joint] = Rotation.from_rotvec(angle[:, None] * axis)

    hips = np.repeat(joints[0].offset[None], n, 0) if hips_cm is None else hips_cm
    columns = []
    for j, joint in enumerate(joints):
        if "Xposition" in joint.channels:
            columns.append(hips if j == 0 else np.repeat(joint.offset[None], n, 0))
        columns.append(encode_rotations(joint, local[joint.name]))
    return BvhMotion(joints, frame_time, np.concatenate(columns, axis=1))
