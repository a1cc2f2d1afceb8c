"""Synthetic rock-paper-scissors subjects wearing a Myo armband over a Leap Motion.

They stand in for the AdaRL-MDF paper's 10 training and 2 test subjects, whose data is
not public. Each holds rock, paper and scissors for a minute. What makes one subject
differ from another, and what the devices add, is modelled explicitly:

* hand: bone lengths (hand size), per-joint curl offsets, slow palm wander and tremor;
* Leap: millimetre jitter on every joint, dropped frames, occluded fingers and lost hands
  (frames at ~115 Hz on their own clock ticks);
* Myo: 8 electrodes around the forearm see muscle sectors through a spatial kernel, so
  an armband rotated by `rotation` electrodes permutes (rolls) the channels; per-channel
  gains, noise floor, slow fatigue drift of amplitude; 200 Hz, int8.

Both streams get their own timestamps on the host clock (µs); nothing pairs them, the
recognizer aligns them. Every draw comes from the `numpy.random.Generator` given.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, sosfilt
from scipy.spatial.transform import Rotation

from sensors.leap import LeapFinger, LeapFrame, LeapHand
from sensors.myo import RATE_HZ, MyoRecording

GESTURES = ("rock", "paper", "scissors")
LEAP_RATE_HZ = 115.0

# flexion (degrees) at MCP, PIP, DIP for thumb, index, middle, ring, pinky
_CURLED, _STRAIGHT = (85.0, 100.0, 65.0), (6.0, 6.0, 4.0)
_THUMB_IN, _THUMB_OUT = (45.0, 45.0, 35.0), (8.0, 8.0, 5.0)
FLEXION = {
    "rock": (_THUMB_IN, _CURLED, _CURLED, _CURLED, _CURLED),
    "paper": (_THUMB_OUT, _STRAIGHT, _STRAIGHT, _STRAIGHT, _STRAIGHT),
    "scissors": (_THUMB_IN, _STRAIGHT, _STRAIGHT, _CURLED, _CURLED),
}
# muscle activity around the forearm (8 sectors, electrode 0 over the wrist flexors)
MUSCLES = {
    "rock": (0.7, 1.0, 0.7, 0.3, 0.15, 0.15, 0.2, 0.35),
    "paper": (0.2, 0.15, 0.2, 0.5, 0.9, 1.0, 0.7, 0.35),
    "scissors": (0.3, 0.6, 1.0, 0.7, 0.3, 0.3, 0.7, 0.5),
}
# right hand, palm down: lateral offset (mm, +x toward the little finger), knuckle offset
_LATERAL = (-38.0, -24.0, -4.0, 15.0, 32.0)
_KNUCKLE = (-5.0, 38.0, 40.0, 36.0, 30.0)
_BONES = ((40.0, 30.0, 22.0), (40.0, 24.0, 18.0), (44.0, 28.0, 19.0),
          (41.0, 27.0, 19.0), (33.0, 19.0, 17.0))


@dataclass(frozen=True)
class RPSSubject:
    """One person and how the devices see them (all fields drawn by `make_subject`)."""

    id: int
    hand_scale: float
    curl_offset: tuple[float, ...]  # 15 joint offsets, degrees
    curl_scale: float
    leap_jitter_mm: float
    leap_drop: float  # probability a frame is dropped
    occlusion_rate: float  # finger-occlusion episodes per second
    hand_lost_rate: float  # hand-lost episodes per second
    muscle_variation: tuple[float, ...]  # 24 multiplicative factors (3 gestures × 8)
    gains: tuple[float, ...]  # 8 channel gains
    noise: float  # EMG noise floor, int8 units
    fatigue_per_min: float  # relative amplitude growth per minute of holding
    rotation: float  # armband rotation in electrodes (integer part permutes channels)
    handedness: str = "right"


def make_subject(subject_id: int, rng: np.random.Generator, variability: float = 1.0,
                 occlusion: float = 0.0) -> RPSSubject:
    """Draw one subject; `variability` scales person-to-person differences of the EMG."""
    return RPSSubject(
        id=subject_id,
        hand_scale=float(rng.normal(1.0, 0.08)),
        curl_offset=tuple(rng.normal(0.0, 5.0, 15).round(3)),
        curl_scale=float(rng.normal(1.0, 0.06)),
        leap_jitter_mm=float(rng.uniform(0.5, 2.0)),
        leap_drop=float(rng.uniform(0.0, 0.05)),
        occlusion_rate=occlusion,
        hand_lost_rate=occlusion / 3.0,
        muscle_variation=tuple(np.exp(rng.normal(0.0, 0.42 * variability, 24)).round(4)),
        gains=tuple(np.exp(rng.normal(0.0, 0.3 * variability, 8)).round(4)),
        noise=float(rng.uniform(2.0, 4.0)),
        fatigue_per_min=float(rng.uniform(0.05, 0.2)),
        rotation=float(rng.normal(0.0, 0.25 * variability)),
    )


def make_subjects(n: int, rng: np.random.Generator, occlusion: float = 0.0) -> list[RPSSubject]:
    return [make_subject(i + 1, rng, occlusion=occlusion) for i in range(n)]


def _episodes(n: int, rate_per_frame: float, mean_len: int,
              rng: np.random.Generator) -> np.ndarray:
    """Boolean mask of `n` frames covered by random episodes (starts ~ Poisson)."""
    mask = np.zeros(n, dtype=bool)
    for start in np.flatnonzero(rng.random(n) < rate_per_frame):
        mask[start:start + int(rng.integers(mean_len // 2, mean_len * 2))] = True
    return mask


def _finger_joints(finger: int, flex_deg: np.ndarray, scale: float) -> np.ndarray:
    """Joints `[n, 5, 3]` of one finger in hand coordinates (lateral, forward, palmward)
    for `n` frames of flexion `flex_deg[n, 3]` (MCP, PIP, DIP)."""
    lateral, knuckle = _LATERAL[finger], _KNUCKLE[finger] * scale
    if finger == 0:  # thumb: zero-length metacarpal, points forward and out
        carp = mcp = np.array([lateral * scale, knuckle, 0.0])
        forward, bend = np.array([-0.6, 0.8, 0.0]), np.array([0.55, 0.25, 0.8])
    else:
        carp = np.array([lateral * 0.6 * scale, -40.0 * scale, 0.0])
        mcp = np.array([lateral * scale, knuckle, 0.0])
        forward, bend = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    bend = bend - forward * (bend @ forward)
    bend /= np.linalg.norm(bend)
    total = np.cumsum(np.radians(flex_deg), axis=1)[..., None]  # [n, 3, 1]
    bones = np.array(_BONES[finger])[None, :, None] * scale * (
        np.cos(total) * forward + np.sin(total) * bend)
    tips = mcp + np.cumsum(bones, axis=1)
    n = len(flex_deg)
    return np.concatenate([np.broadcast_to(carp, (n, 1, 3)), np.broadcast_to(mcp, (n, 1, 3)),
                           tips], axis=1)


def _leap_stream(subject: RPSSubject, gesture: str, seconds: float, start_us: int,
                 rng: np.random.Generator) -> list[LeapFrame]:
    n = int(seconds * LEAP_RATE_HZ)
    period = 1e6 / LEAP_RATE_HZ
    stamps = start_us + (np.arange(n) * period + rng.normal(0, 300, n)).astype(np.int64)
    stamps = np.maximum.accumulate(stamps + np.arange(n))  # strictly increasing
    keep = rng.random(n) >= subject.leap_drop
    per_frame = 1.0 / LEAP_RATE_HZ
    lost = _episodes(n, subject.hand_lost_rate * per_frame, int(0.6 * LEAP_RATE_HZ), rng)
    occluded = np.stack([_episodes(n, subject.occlusion_rate * per_frame / 5,
                                   int(0.8 * LEAP_RATE_HZ), rng) for _ in range(5)], axis=1)
    base_flex = np.array(FLEXION[gesture]) * subject.curl_scale
    base_flex = np.clip(base_flex + np.reshape(subject.curl_offset, (5, 3)), 0.0, 120.0)
    t = np.arange(n) / LEAP_RATE_HZ
    palm = np.array([0.0, 200.0, 0.0]) + np.stack(
        [20 * np.sin(0.3 * t + subject.id), 15 * np.sin(0.21 * t),
         20 * np.sin(0.17 * t + 1.0)], axis=1)
    wobble = Rotation.from_rotvec(np.stack([0.08 * np.sin(0.4 * t), 0.06 * np.sin(0.33 * t),
                                            0.05 * np.sin(0.27 * t)], axis=1)).as_matrix()
    # hand coordinates (lateral, forward, palmward) → Leap (x right, y up, z toward user)
    to_leap = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]]).T
    rot = wobble @ to_leap  # [n, 3, 3]
    flex = base_flex[None] + rng.normal(0.0, 1.5, (n, 5, 3))
    local = np.stack([_finger_joints(f, flex[:, f], subject.hand_scale) for f in range(5)],
                     axis=1)  # [n, 5 fingers, 5 joints, 3]
    joints = palm[:, None, None, :] + np.einsum("nij,nfkj->nfki", rot, local)
    joints += rng.normal(0.0, subject.leap_jitter_mm, joints.shape)
    normals = rot @ np.array([0.0, 0.0, 1.0])
    directions = rot @ np.array([0.0, 1.0, 0.0])
    frames = []
    for k in np.flatnonzero(keep):
        if lost[k]:
            frames.append(LeapFrame(int(k), int(stamps[k])))
            continue
        fingers = {f: LeapFinger(f, joints[k, f]) for f in range(5) if not occluded[k, f]}
        hand = LeapHand(1, subject.handedness, palm[k], normals[k], directions[k], fingers)
        frames.append(LeapFrame(int(k), int(stamps[k]), (hand,)))
    return frames


_EMG_BAND = butter(4, (20.0, 90.0), btype="bandpass", fs=RATE_HZ, output="sos")


def electrode_activity(subject: RPSSubject, gesture: str) -> np.ndarray:
    """Mean activation each of the 8 electrodes sees (before gains), armband rotation in."""
    g = GESTURES.index(gesture)
    sectors = np.array(MUSCLES[gesture]) * np.array(subject.muscle_variation[g * 8:(g + 1) * 8])
    positions = np.arange(8) + subject.rotation
    offsets = (positions[:, None] - np.arange(8)[None, :] + 4.0) % 8.0 - 4.0
    kernel = np.exp(-0.5 * (offsets / 0.7) ** 2)
    return (kernel / kernel.sum(axis=1, keepdims=True)) @ sectors


def _myo_stream(subject: RPSSubject, gesture: str, seconds: float, start_us: int,
                rng: np.random.Generator) -> MyoRecording:
    n = int(seconds * RATE_HZ)
    period = 1e6 / RATE_HZ
    stamps = start_us + (np.arange(n) * period + rng.normal(0, 150, n)).astype(np.int64)
    stamps = np.maximum.accumulate(stamps + np.arange(n))
    t = np.arange(n) / RATE_HZ
    force = 1.0 + 0.12 * np.sin(2 * np.pi * 0.15 * t + rng.uniform(0, 6)) \
        + subject.fatigue_per_min * t / 60.0
    amplitude = 45.0 * electrode_activity(subject, gesture) * np.array(subject.gains)
    carrier = sosfilt(_EMG_BAND, rng.normal(0.0, 1.0, (n + 200, 8)), axis=0)[200:]
    carrier /= carrier.std(axis=0, keepdims=True)
    signal = carrier * amplitude[None, :] * force[:, None]
    signal += rng.normal(0.0, subject.noise, (n, 8))
    return MyoRecording(stamps, np.clip(np.round(signal), -128, 127).astype(np.int8))


@dataclass(frozen=True)
class GestureRecording:
    """One subject holding one gesture: both streams, independently time-stamped."""

    subject: int
    gesture: str
    leap: list[LeapFrame]
    myo: MyoRecording


def perform(subject: RPSSubject, gesture: str, seconds: float,
            rng: np.random.Generator) -> GestureRecording:
    """`subject` holds `gesture` for `seconds`; Leap and Myo start at unrelated instants."""
    leap = _leap_stream(subject, gesture, seconds, int(rng.integers(0, 20_000)), rng)
    myo = _myo_stream(subject, gesture, seconds, int(rng.integers(0, 20_000)), rng)
    return GestureRecording(subject.id, gesture, leap, myo)


def record_session(subject: RPSSubject, seconds: float,
                   rng: np.random.Generator) -> list[GestureRecording]:
    """Rock, paper and scissors, each held for `seconds`."""
    return [perform(subject, g, seconds, rng) for g in GESTURES]
