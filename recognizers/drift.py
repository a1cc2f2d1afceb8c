"""Day-to-day drift of a glove and its tracker, corrected against each session's own data.

Trackers and gloves sit a little differently each day: the tracker's origin moves (an
offset of every position), its axes turn a little (every orientation rotated), the bend
sensors read with another gain. Within one session these are constants, so each
session's own statistics undo them: its mean position is moved to the data set's mean,
its mean orientation turned onto the data set's mean orientation (positions turned with
it), and each finger's mean bend scaled to the data set's. The signs a session holds
differ from another's only by chance, so their means carry little of the signs.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from recognizers.hand_track import continuous_quaternions
from recognizers.state_image import gloves

POSITION, QUATERNION, BENDS = slice(0, 3), slice(3, 7), slice(7, 12)


def normalise_sessions(series: list[np.ndarray], sessions: np.ndarray) -> list[np.ndarray]:
    """Each 12-channel series (position, quaternion, five bends; or a glove's 12 each, side
    by side) with its session's offset, rotation and bend gain replaced by the data set's
    (see module docstring), glove by glove."""
    blocks = [_normalise_glove([s[:, g] for s in series], np.asarray(sessions))
              for g in gloves(series[0].shape[1])]
    return [np.concatenate(parts, axis=1) for parts in zip(*blocks, strict=True)]


def _normalise_glove(series: list[np.ndarray], sessions: np.ndarray) -> list[np.ndarray]:
    frames = np.concatenate(series)
    reference = Rotation.from_quat(frames[:, QUATERNION]).mean()
    centre = frames[:, POSITION].mean(axis=0)
    bends = np.maximum(frames[:, BENDS].mean(axis=0), 1e-3)
    out: list[np.ndarray | None] = [None] * len(series)
    for session in sorted(set(sessions.tolist())):
        idx = np.flatnonzero(sessions == session)
        mine = np.concatenate([series[i] for i in idx])
        turn = reference * Rotation.from_quat(mine[:, QUATERNION]).mean().inv()
        mean = mine[:, POSITION].mean(axis=0)
        gain = bends / np.maximum(mine[:, BENDS].mean(axis=0), 1e-3)
        for i in idx:
            s = series[i].copy()
            s[:, POSITION] = turn.apply(s[:, POSITION] - mean) + centre
            turned = turn * Rotation.from_quat(s[:, QUATERNION])
            s[:, QUATERNION] = continuous_quaternions(turned.as_quat(), reference.as_quat())
            s[:, BENDS] = s[:, BENDS] * gain
            out[i] = s
    return [s for s in out if s is not None]


def augment_images(images: np.ndarray, labels: np.ndarray, copies: int,
                   rng: np.random.Generator, offset: float = 0.03, degrees: float = 8.0,
                   scale: float = 0.08, gain: float = 0.15) -> tuple[np.ndarray, np.ndarray]:
    """The state images plus `copies` drifted versions of each, labels alike: every copy
    gets one tracker offset (σ `offset`, position units), one small rotation of position
    and orientation (σ `degrees`), a position scale (σ `scale`) and a gain per bend sensor
    (σ `gain`), constant over the demonstration as a day's drift is. Training on them
    asks the embedding to ignore what changes from day to day. Two gloves' rows (24) share
    the offset, rotation and scale (one tracker transmitter) and have a bend gain each."""
    if copies <= 0:
        return images, labels
    out = [images]
    for _ in range(copies):
        batch = images.copy()
        n = len(batch)
        turn = Rotation.from_rotvec(np.deg2rad(rng.normal(0, degrees, (n, 3))))
        size = 1 + rng.normal(0, scale, (n, 1, 1))
        shift = rng.normal(0, offset, (n, 3, 1))
        for glove in gloves(images.shape[1]):
            rows = batch[:, glove]  # a view: the writes below land in `batch`
            position = np.einsum("nij,njt->nit", turn.as_matrix(), rows[:, POSITION])
            rows[:, POSITION] = size * position + shift
            for i in range(n):
                quats = Rotation.from_quat(rows[i, QUATERNION].T)
                rows[i, QUATERNION] = continuous_quaternions(
                    (turn[i] * quats).as_quat(), images[i, glove][QUATERNION].mean(axis=1)).T
            rows[:, BENDS] *= 1 + rng.normal(0, gain, (n, 5, 1))
        out.append(batch.astype(images.dtype))
    return np.concatenate(out), np.concatenate([labels] * (copies + 1))


def velocity_series(series: np.ndarray, fps: float, smooth: int = 5) -> np.ndarray:
    """The series with its position channels (every glove's) replaced by the hand's
    velocity (position units per second, a `smooth`-frame moving average first): a tracker
    origin that moved overnight adds nothing to a velocity."""
    out = series.copy()
    kernel = np.ones(smooth) / smooth
    for glove in gloves(series.shape[1]):
        channels = out[:, glove]  # a view: the write below lands in `out`
        padded = np.pad(channels[:, POSITION], ((smooth // 2, smooth - 1 - smooth // 2),
                                                (0, 0)), mode="edge")
        smoothed = np.stack([np.convolve(padded[:, k], kernel, "valid") for k in range(3)],
                            1)
        channels[:, POSITION] = np.gradient(smoothed, axis=0) * fps if len(series) > 1 else 0.0
    return out
