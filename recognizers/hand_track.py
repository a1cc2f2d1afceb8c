"""The 12 channels the paper reads from a glove, per frame, from any glove recording.

Stokoe's parameters as numbers: hand location (height-normalised vector from the right
shoulder to the hand, body frame: 3 channels), palm orientation (a unit quaternion made
continuous in sign, because q and −q are the same rotation and a sign flip would look like
a jump: 4 channels) and handshape (normalised flexions of thumb, index, middle, ring,
little: 5 channels). `track_from_bvh` reads a Perception Neuron BVH; `track_from_auslan`
reads the real Auslan gloves.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from common.errors import UserError
from sensors.auslan import AuslanRecording
from sensors.bvh import BvhMotion, forward_kinematics
from sensors.neuron import (
    FINGERS,
    FULL_FLEXION_DEG,
    finger_joints,
    hand_rotation_to_body,
    rest_height,
    to_body,
)

CHANNELS = ("x", "y", "z", "qx", "qy", "qz", "qw",
            "thumb", "index", "middle", "ring", "little")
REQUIRED_JOINTS = ("RightArm", "RightHand")


@dataclass(frozen=True)
class HandTrack:
    """`series` is frames × 12 (CHANNELS); `fps` its frame rate; `handedness` 'right'/'left';
    `arm_length` the shoulder→wrist length in the location's units (None if unknown);
    `other` the other glove's frames × 12 when both hands were read (recognised, not
    imitated: the robot imitates one arm)."""

    series: np.ndarray
    fps: float
    handedness: str = "right"
    arm_length: float | None = None
    other: np.ndarray | None = None

    @property
    def channels(self) -> np.ndarray:
        """What a state image is made of: this hand's channels, then the other glove's."""
        return self.series if self.other is None else np.concatenate(
            [self.series, self.other], axis=1)

    @property
    def location(self) -> np.ndarray:
        return self.series[:, 0:3]

    @property
    def quaternion(self) -> np.ndarray:
        return self.series[:, 3:7]

    @property
    def flexion(self) -> np.ndarray:
        return self.series[:, 7:12]

    def __len__(self) -> int:
        return len(self.series)

    def cut(self, start: int, end: int) -> HandTrack:
        return HandTrack(self.series[start:end], self.fps, self.handedness, self.arm_length,
                         None if self.other is None else self.other[start:end])


#: hand rotation (body frame) the hemisphere of every demonstration is chosen against:
#: fingers forward-up, palm facing left — within 130° of every palm orientation signed
_H = 0.5**0.5
PALM_REFERENCE = Rotation.from_matrix(np.array([[_H, -_H, 0.0], [0.0, 0.0, -1.0],
                                                [_H, _H, 0.0]])).as_quat()


def continuous_quaternions(q: np.ndarray, reference: np.ndarray = PALM_REFERENCE
                           ) -> np.ndarray:
    """Pick, for every frame, the sign of q that lies in the hemisphere of `reference`.

    q and −q are the same rotation. Flipping only for continuity between frames leaves one
    sign free per demonstration, and after a large turn (rest → sign) the same palm
    orientation ends up as opposite numbers in different demonstrations. A fixed reference
    within 130° of every orientation the hands take gives one answer everywhere, and the
    series stays continuous because it never crosses the 180° boundary.
    """
    q = np.array(q, dtype=float)
    if len(q) == 0:
        return q
    return np.where((q @ np.asarray(reference, float) < 0)[:, None], -q, q)


def track_from_bvh(motion: BvhMotion) -> HandTrack:
    """The right hand's 12 channels from a Perception Neuron BVH (names as Axis Neuron's)."""
    names = set(motion.names)
    missing = [j for j in REQUIRED_JOINTS if j not in names]
    if missing:
        raise UserError(f"{motion.source}: not a Perception Neuron skeleton "
                        f"(no joint {missing[0]!r})")
    pose = forward_kinematics(motion, REQUIRED_JOINTS)
    height = rest_height(motion.joints)
    location = to_body(pose.position("RightHand") - pose.position("RightArm")) / height
    quaternion = continuous_quaternions(
        hand_rotation_to_body(pose.rotation("RightHand")).as_quat())
    fingers = {f: [j for j in finger_joints("Right", f) if j in names] for f in FINGERS}
    _, local = motion.local_transforms({motion.index(j) for js in fingers.values() for j in js})
    flexion = np.zeros((motion.n_frames, len(FINGERS)))
    for f, finger in enumerate(FINGERS):
        joints = fingers[finger]
        if not joints:
            continue
        bent = sum(local[motion.index(j)].magnitude() for j in joints)
        full = np.deg2rad(sum(FULL_FLEXION_DEG[finger][: len(joints)]))
        flexion[:, f] = np.clip(bent / full, 0, 1)
    arm = sum(float(np.linalg.norm(motion.joints[motion.index(j)].offset))
              for j in ("RightForeArm", "RightHand") if j in names) / height
    return HandTrack(np.concatenate([location, quaternion, flexion], axis=1),
                     1.0 / motion.frame_time, "right", arm or None)


def auslan_rotation(rec: AuslanRecording, hand: str = "right") -> Rotation:
    side = rec.left if hand == "left" else rec.right
    return Rotation.from_euler("ZYX", side.yaw_pitch_roll, degrees=False)


def track_from_auslan(rec: AuslanRecording, hand: str = "right",
                      reference: np.ndarray | None = None,
                      other_reference: np.ndarray | None = None) -> HandTrack:
    """Auslan glove → the same channels: tracker position (metres, not height-normalised:
    one signer), roll/pitch/yaw as a quaternion, the five bends as flexions.

    The tracker's axes are not the body frame, so the quaternion hemisphere is fixed
    against `reference` (pass the data set's mean rotation; identity if None). `hand`
    "both" reads the right glove as the hand and the left as `other`, its hemisphere fixed
    against `other_reference` (the left hand's mean rotation).
    """
    side = "right" if hand == "both" else hand
    series = _auslan_channels(rec, side, reference)
    other = _auslan_channels(rec, "left", other_reference) if hand == "both" else None
    return HandTrack(series, rec.fps, side, other=other)


def _auslan_channels(rec: AuslanRecording, hand: str, reference: np.ndarray | None
                     ) -> np.ndarray:
    glove = rec.left if hand == "left" else rec.right
    ref = np.array([0.0, 0, 0, 1]) if reference is None else reference
    quaternion = continuous_quaternions(auslan_rotation(rec, hand).as_quat(), ref)
    return np.concatenate([glove.position, quaternion, glove.bends], axis=1)
