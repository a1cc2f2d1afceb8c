"""Synthetic rock-paper-scissors subjects wearing a Myo armband over a Leap Motion.

They stand in for the AdaRL-MDF paper's 10 training and 2 test subjects, whose data is
not public. Each holds rock, paper and scissors for a minute. What makes one subject
differ from another, and what the devices add, is modelled explicitly:

* hand: bone lengths (hand size), per-joint curl offsets, slow drift and tremor;
* how each person makes a gesture (`HandStyle`, drawn per subject, then varied per trial):
  rock from a tight fist to a loose curl, or a curled "O" (thumb against the index);
  scissors with ring and little fingers anywhere from folded to half-open; paper with
  the fingers together or spread; the hand tilted; some trials held near an edge of the
  Leap's interaction box. Real hands do all of these, and a k-NN trained on one fixed
  shape per gesture reads the others wrong (issue 12);
* Leap: millimetre jitter applied along each finger's chain of bones (so the thumb's
  zero-length metacarpal stays zero length, as the service reports it), more of it near
  the edges of the box, brief finger dropouts (shorter than the 100 ms the windowing
  bridges), dropped frames, occluded fingers and lost hands (frames at ~115 Hz on their
  own clock ticks). Coordinates are not clamped: the service reports hands at and beyond
  the box's edges;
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

from common.errors import UserError
from sensors.leap import INTERACTION_BOX, LeapFinger, LeapFrame, LeapHand
from sensors.myo import RATE_HZ, MyoRecording

GESTURES = ("rock", "paper", "scissors")
LEAP_RATE_HZ = 115.0

# flexion (degrees) at MCP, PIP, DIP of index … pinky
_FIST, _LOOSE = (85.0, 100.0, 65.0), (35.0, 55.0, 35.0)
_O_CURL = ((40.0, 70.0, 50.0), (45.0, 70.0, 45.0), (50.0, 75.0, 45.0), (55.0, 75.0, 45.0))
_STRAIGHT, _HALF_OPEN, _RELAXED = (6.0, 6.0, 4.0), (35.0, 45.0, 28.0), (10.0, 8.0, 5.0)
# the thumb: abduction (from the hand's direction, in the palm plane), flexion toward the
# palm, then its two outer joints. Its MCP angle against the hand's direction, what the
# features see, is about 29° in a fist, 33° tucked over a scissors' fingers, 34–54° in
# paper and 41° in an "O" (real hands: 30–46°)
_THUMB_FIST, _THUMB_LOOSE, _THUMB_O = (20.0, 22.0, 45.0, 35.0), (25.0, 18.0, 25.0, 20.0), \
    (30.0, 30.0, 25.0, 20.0)
_THUMB_TOGETHER, _THUMB_SPREAD = (33.0, 10.0, 8.0, 5.0), (53.0, 10.0, 8.0, 5.0)
_THUMB_TUCKED, _THUMB_RELAXED = (18.0, 28.0, 40.0, 30.0), (30.0, 15.0, 15.0, 10.0)
_SPREAD = (-12.0, -3.0, 7.0, 16.0)  # abduction of spread fingers (+ toward the little one)
_THUMB_CURL = np.array([0.5, 0.2, 0.8])  # where the thumb's outer joints bend: palmward
_HAS_METACARPAL = np.array([False, True, True, True, True])  # the thumb's has zero length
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
_BOX_CENTER = np.array(INTERACTION_BOX["center"])
_BOX_HALF = np.array(INTERACTION_BOX["size"]) / 2


@dataclass(frozen=True)
class HandStyle:
    """How one person tends to make the gestures; each trial varies around it."""

    rock_looseness: float  # 0 tight fist … 1 loose curl
    o_rock: float  # probability a rock is a curled "O" instead
    scissors_open: float  # ring and little fingers: 0 folded … 1 half-open
    paper_spread: float  # 0 fingers together … 1 spread
    thumb_abduction: float  # degrees added to the thumb's abduction
    tilt_deg: tuple[float, float, float]  # usual hand orientation (Leap x, y, z rotvec)
    edge_rate: float  # probability a trial is held near an edge of the box
    finger_drop_rate: float  # brief finger dropouts per second (tracking glitches)


def make_style(rng: np.random.Generator) -> HandStyle:
    """One person's habits: where they sit between the extremes of each gesture."""
    return HandStyle(
        rock_looseness=float(rng.uniform(0.0, 0.8)), o_rock=float(rng.uniform(0.0, 0.35)),
        scissors_open=float(rng.uniform(0.0, 0.9)), paper_spread=float(rng.uniform(0.0, 1.0)),
        thumb_abduction=float(rng.normal(0.0, 4.0)),
        tilt_deg=tuple(float(v) for v in rng.normal(0.0, (12.0, 15.0, 15.0))),
        edge_rate=float(rng.uniform(0.0, 0.4)), finger_drop_rate=float(rng.uniform(0.1, 0.6)))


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
    style: HandStyle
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
        style=make_style(rng),
    )


def make_subjects(n: int, rng: np.random.Generator, occlusion: float = 0.0) -> list[RPSSubject]:
    return [make_subject(i + 1, rng, occlusion=occlusion) for i in range(n)]


def _episodes(n: int, rate_per_frame: float | np.ndarray, mean_len: int,
              rng: np.random.Generator) -> np.ndarray:
    """Boolean mask of `n` frames covered by random episodes (starts ~ Poisson; the rate
    may vary frame by frame)."""
    mask = np.zeros(n, dtype=bool)
    for start in np.flatnonzero(rng.random(n) < rate_per_frame):
        mask[start:start + int(rng.integers(mean_len // 2, mean_len * 2))] = True
    return mask


def _around(centre: float, rng: np.random.Generator, spread: float = 0.2) -> float:
    """A trial's value of a 0…1 style trait: the person's usual one, give or take."""
    return float(np.clip(rng.normal(centre, spread), 0.0, 1.0))


def _mix(a: tuple, b: tuple, u: float) -> np.ndarray:
    return (1.0 - u) * np.array(a) + u * np.array(b)


def trial_shape(style: HandStyle, gesture: str,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """One trial's hand shape: flexion `[5, 3]` (thumb: flexion toward the palm, then its
    two outer joints; fingers: MCP, PIP, DIP) and abduction `[5]` (thumb: away from the
    index; fingers: + toward the little finger), degrees."""
    if gesture not in GESTURES:
        raise UserError(f"gesture {gesture!r}: not one of {', '.join(GESTURES)}")
    spread = np.zeros(4)
    if gesture == "rock" and rng.random() < style.o_rock:
        thumb, fingers = np.array(_THUMB_O), np.array(_O_CURL)
    elif gesture == "rock":
        u = _around(style.rock_looseness, rng)
        thumb, fingers = _mix(_THUMB_FIST, _THUMB_LOOSE, u), np.tile(_mix(_FIST, _LOOSE, u),
                                                                     (4, 1))
    elif gesture == "paper":
        u = _around(style.paper_spread, rng)
        thumb = _mix(_THUMB_TOGETHER, _THUMB_SPREAD, u)
        fingers = np.tile(_mix(_STRAIGHT, _RELAXED, rng.random()), (4, 1))
        spread = u * np.array(_SPREAD)
    else:  # scissors: index and middle out in a V, ring and little folded … half-open
        u = _around(style.scissors_open, rng, 0.25)
        thumb = _mix(_THUMB_TUCKED, _THUMB_RELAXED, u)
        fingers = np.array([_STRAIGHT, _STRAIGHT, _mix(_FIST, _HALF_OPEN, u),
                            _mix(_FIST, _HALF_OPEN, u)])
        spread[:2] = -rng.uniform(4.0, 12.0), rng.uniform(3.0, 10.0)
    flex = np.vstack([thumb[1:], fingers])
    abduction = np.concatenate([[thumb[0] + style.thumb_abduction], spread])
    return flex, abduction + rng.normal(0.0, 2.0, 5)


def _finger_joints(finger: int, flex_deg: np.ndarray, abduction_deg: float,
                   scale: float) -> np.ndarray:
    """Joints `[n, 5, 3]` of one finger in hand coordinates (lateral, forward, palmward)
    for `n` frames of flexion `flex_deg[n, 3]` (see `trial_shape`)."""
    lateral, knuckle = _LATERAL[finger], _KNUCKLE[finger] * scale
    mcp = np.array([lateral * scale, knuckle, 0.0])
    # the thumb's metacarpal has zero length: carp is mcp, the same point exactly
    carp = mcp if finger == 0 else np.array([lateral * 0.6 * scale, -40.0 * scale, 0.0])
    a = np.radians(-abduction_deg if finger == 0 else abduction_deg)
    forward, palmward = np.array([np.sin(a), np.cos(a), 0.0]), np.array([0.0, 0.0, 1.0])
    t1 = np.radians(flex_deg[:, :1])
    first = np.cos(t1) * forward + np.sin(t1) * palmward  # [n, 3] the proximal bone
    if finger == 0:  # its outer joints curl across the palm
        bend = _THUMB_CURL - (first @ _THUMB_CURL)[:, None] * first
        bend /= np.linalg.norm(bend, axis=1, keepdims=True)
    else:  # all three joints bend in one plane
        bend = np.cos(t1) * palmward - np.sin(t1) * forward
    later = np.cumsum(np.radians(flex_deg[:, 1:]), axis=1)[..., None]  # [n, 2, 1]
    dirs = np.concatenate([first[:, None], np.cos(later) * first[:, None]
                           + np.sin(later) * bend[:, None]], axis=1)  # [n, 3, 3]
    tips = mcp + np.cumsum(np.array(_BONES[finger])[None, :, None] * scale * dirs, axis=1)
    n = len(flex_deg)
    return np.concatenate([np.broadcast_to(carp, (n, 1, 3)), np.broadcast_to(mcp, (n, 1, 3)),
                           tips], axis=1)


def _placement(style: HandStyle, n: int, subject_id: int,
               rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Palm positions `[n, 3]` and orientations `[n, 3, 3]` (hand → Leap coordinates)
    of one trial: where in the box it is held, its tilt, slow wander and wobble."""
    t = np.arange(n) / LEAP_RATE_HZ
    centre = rng.uniform(-0.25, 0.25, 3)
    if rng.random() < style.edge_rate:  # near one face of the interaction box
        axis = int(rng.integers(3))
        centre[axis] = rng.choice([-1.0, 1.0]) * rng.uniform(0.65, 0.9)
    palm = _BOX_CENTER + centre * _BOX_HALF + np.stack(
        [20 * np.sin(0.3 * t + subject_id), 15 * np.sin(0.21 * t),
         20 * np.sin(0.17 * t + 1.0)], axis=1) * (1.0 - np.abs(centre))
    wobble = Rotation.from_rotvec(np.stack([0.08 * np.sin(0.4 * t), 0.06 * np.sin(0.33 * t),
                                            0.05 * np.sin(0.27 * t)], axis=1)).as_matrix()
    tilt = Rotation.from_rotvec(np.radians(np.array(style.tilt_deg)
                                           + rng.normal(0.0, 8.0, 3))).as_matrix()
    # hand coordinates (lateral, forward, palmward) → Leap (x right, y up, z toward user)
    to_leap = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]]).T
    return palm, wobble @ tilt @ to_leap


def _chain_noise(joints: np.ndarray, sigma: np.ndarray, rng: np.random.Generator
                 ) -> np.ndarray:
    """Tracking jitter along each finger's chain: the base moves, every bone of nonzero
    length gets its own error and carries it to the joints beyond (σ per frame, mm)."""
    bones = np.diff(joints, axis=2)  # [n, 5, 4, 3]
    scale = sigma[:, None, None, None]
    base = joints[:, :, :1] + rng.normal(0.0, 1.0, joints[:, :, :1].shape) * scale
    noise = rng.normal(0.0, 1.0, bones.shape) * scale
    noise[:, ~_HAS_METACARPAL, 0] = 0.0  # the thumb's metacarpal stays exactly zero
    return np.concatenate([base, base + np.cumsum(bones + noise, axis=2)], axis=2)


def _leap_stream(subject: RPSSubject, gesture: str, seconds: float, start_us: int,
                 rng: np.random.Generator) -> list[LeapFrame]:
    n = int(seconds * LEAP_RATE_HZ)
    period = 1e6 / LEAP_RATE_HZ
    stamps = start_us + (np.arange(n) * period + rng.normal(0, 300, n)).astype(np.int64)
    stamps = np.maximum.accumulate(stamps + np.arange(n))  # strictly increasing
    keep = rng.random(n) >= subject.leap_drop
    per_frame = 1.0 / LEAP_RATE_HZ
    palm, rot = _placement(subject.style, n, subject.id, rng)
    # tracking is worse near the edges of the box: more jitter, more finger dropouts
    edge = np.clip((np.max(np.abs(palm - _BOX_CENTER) / _BOX_HALF, axis=1) - 0.6) / 0.3,
                   0.0, 1.0)
    lost = _episodes(n, subject.hand_lost_rate * per_frame, int(0.6 * LEAP_RATE_HZ), rng)
    glitch = subject.style.finger_drop_rate * per_frame / 5 * (1.0 + 3.0 * edge)
    occluded = np.stack([_episodes(n, subject.occlusion_rate * per_frame / 5,
                                   int(0.8 * LEAP_RATE_HZ), rng)
                         | _episodes(n, glitch, 5, rng) for _ in range(5)], axis=1)
    shape, abduction = trial_shape(subject.style, gesture, rng)
    base_flex = np.clip(shape * subject.curl_scale + np.reshape(subject.curl_offset, (5, 3)),
                        0.0, 120.0)
    t = np.arange(n)[:, None, None] / LEAP_RATE_HZ
    drift = 4.0 * np.sin(2 * np.pi * t / rng.uniform(5.0, 15.0, (5, 3))
                         + rng.uniform(0.0, 2 * np.pi, (5, 3)))
    flex = base_flex[None] + drift + rng.normal(0.0, 1.5, (n, 5, 3))
    local = np.stack([_finger_joints(f, flex[:, f], abduction[f], subject.hand_scale)
                      for f in range(5)], axis=1)  # [n, 5 fingers, 5 joints, 3]
    joints = palm[:, None, None, :] + np.einsum("nij,nfkj->nfki", rot, local)
    joints = _chain_noise(joints, subject.leap_jitter_mm * (1.0 + 1.5 * edge), rng)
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
