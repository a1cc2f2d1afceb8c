"""The Perception Neuron skeleton as Axis Neuron writes it to BVH, and its conventions.

Axis Neuron's BVH is Y up with the performer facing +Z (so +X is the performer's left),
centimetres, rotation channels `Yrotation Xrotation Zrotation`, six channels on the root
and, with "displacement" on, on every joint. Both the synthetic glove (which writes such
files) and the feature extractor (which reads them) use the names and axis conventions
here, so they cannot drift apart.

Body frame (used everywhere downstream, like the robots): x forward, y left, z up.
Hand frame: x along the fingers, z out of the back of the hand (palm normal is −z).
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from sensors.bvh import POSITION_CHANNELS, BvhJoint

ROTATION_ORDER = ("Yrotation", "Xrotation", "Zrotation")
#: body-frame vector v → BVH vector `BVH_FROM_BODY @ v` (X = left, Y = up, Z = forward)
BVH_FROM_BODY = np.array([[0.0, 1, 0], [0, 0, 1], [1, 0, 0]])
#: hand frame of the right hand at rest (all rotations zero), in BVH axes: fingers −X,
#: back of the hand +Y (palm down)
RIGHT_HAND_REST = np.array([[-1.0, 0, 0], [0, 0, 1], [0, 1, 0]])

FINGERS = ("Thumb", "Index", "Middle", "Ring", "Pinky")
#: bend (degrees) of each of a finger's three joints at full flexion 1.0
FULL_FLEXION_DEG = {"Thumb": (40.0, 50.0, 60.0), "Index": (80.0, 100.0, 70.0)}
for _f in ("Middle", "Ring", "Pinky"):
    FULL_FLEXION_DEG[_f] = FULL_FLEXION_DEG["Index"]
#: glove-measured fingers (Neuron Lite: thumb, index, middle; ring and little follow middle)
MEASURED_FINGERS = ("Thumb", "Index", "Middle")

_REST_170: list[tuple[str, str, tuple[float, float, float]]] = [
    # (joint, parent, offset in cm for a 170 cm performer)
    ("Hips", "", (0.0, 90.0, 0.0)),
    ("RightUpLeg", "Hips", (-9.5, 0.0, 0.0)),
    ("RightLeg", "RightUpLeg", (0.0, -41.5, 0.0)),
    ("RightFoot", "RightLeg", (0.0, -41.5, 0.0)),
    ("LeftUpLeg", "Hips", (9.5, 0.0, 0.0)),
    ("LeftLeg", "LeftUpLeg", (0.0, -41.5, 0.0)),
    ("LeftFoot", "LeftLeg", (0.0, -41.5, 0.0)),
    ("Spine", "Hips", (0.0, 10.0, 0.0)),
    ("Spine1", "Spine", (0.0, 10.0, 0.0)),
    ("Spine2", "Spine1", (0.0, 10.0, 0.0)),
    ("Spine3", "Spine2", (0.0, 10.0, 0.0)),
    ("Neck", "Spine3", (0.0, 9.5, 0.0)),
    ("Head", "Neck", (0.0, 10.0, 0.0)),
]
_ENDS_170 = {"Head": (0.0, 18.0, 0.0), "RightFoot": (0.0, -7.0, 12.0),
             "LeftFoot": (0.0, -7.0, 12.0)}


def _arm(side: str) -> list[tuple[str, str, tuple[float, float, float]]]:
    s = -1.0 if side == "Right" else 1.0
    joints = [
        (f"{side}Shoulder", "Spine3", (s * 3.5, 8.0, 0.0)),
        (f"{side}Arm", f"{side}Shoulder", (s * 15.0, 0.0, 0.0)),
        (f"{side}ForeArm", f"{side}Arm", (s * 29.0, 0.0, 0.0)),
        (f"{side}Hand", f"{side}ForeArm", (s * 25.0, 0.0, 0.0)),
    ]
    bases = {"Thumb": (s * 2.0, -0.5, 2.5), "Index": (s * 3.0, 0.0, 2.2),
             "Middle": (s * 3.2, 0.0, 0.7), "Ring": (s * 3.0, 0.0, -0.8),
             "Pinky": (s * 2.6, 0.0, -2.2)}
    for finger, base in bases.items():
        parent = f"{side}Hand"
        if finger != "Thumb":
            joints.append((f"{side}InHand{finger}", parent, (0.0, 0.0, 0.0)))
            parent = f"{side}InHand{finger}"
        for k in (1, 2, 3):
            offset = base if k == 1 else (s * 3.0, 0.0, 0.0)
            joints.append((f"{side}Hand{finger}{k}", parent, offset))
            parent = f"{side}Hand{finger}{k}"
    return joints


SKELETON = _REST_170 + _arm("Right") + _arm("Left")
JOINT_NAMES = tuple(name for name, _, _ in SKELETON)


def finger_joints(side: str, finger: str) -> tuple[str, str, str]:
    return tuple(f"{side}Hand{finger}{k}" for k in (1, 2, 3))  # type: ignore[return-value]


def neuron_skeleton(height_cm: float = 170.0, displacement: bool = False) -> list[BvhJoint]:
    """The Perception Neuron hierarchy scaled to a performer of `height_cm`.

    With `displacement`, every joint carries position channels (Axis Neuron's option);
    otherwise only the root does.
    """
    scale = height_cm / 170.0
    index = {name: i for i, name in enumerate(JOINT_NAMES)}
    joints = []
    for name, parent, offset in SKELETON:
        root = not parent
        channels = (POSITION_CHANNELS if root or displacement else ()) + ROTATION_ORDER
        end = _ENDS_170.get(name)
        if end is None and name.endswith("3") and "Hand" in name:
            end = (-2.0 if name.startswith("Right") else 2.0, 0.0, 0.0)
        joints.append(BvhJoint(name, index[parent] if parent else -1,
                               np.asarray(offset) * scale, channels,
                               None if end is None else np.asarray(end) * scale))
    return joints


def rest_height(joints: list[BvhJoint]) -> float:
    """Standing height of a hierarchy at rest (all rotations zero), in file units."""
    positions: list[np.ndarray] = []
    tops = []
    for joint in joints:
        p = joint.offset if joint.parent < 0 else positions[joint.parent] + joint.offset
        positions.append(p)
        tops.append(p[1])
        if joint.end_site is not None:
            tops.append(p[1] + joint.end_site[1])
    return float(max(tops) - min(tops))


def to_body(vectors: np.ndarray) -> np.ndarray:
    """BVH-axis vectors (…, 3) → body frame (x forward, y left, z up)."""
    return np.asarray(vectors) @ BVH_FROM_BODY


def hand_rotation_to_body(world: Rotation) -> Rotation:
    """World rotation of the right-hand joint (BVH axes) → hand frame in the body frame."""
    return Rotation.from_matrix(BVH_FROM_BODY.T @ world.as_matrix() @ RIGHT_HAND_REST)


def hand_rotation_from_body(hand: Rotation) -> Rotation:
    """Inverse of `hand_rotation_to_body`: the BVH world rotation of the right-hand joint."""
    return Rotation.from_matrix(BVH_FROM_BODY @ hand.as_matrix() @ RIGHT_HAND_REST.T)
