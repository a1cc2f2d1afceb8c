"""Leap + Myo → aligned, windowed samples for the AdaRL-MDF classifiers.

Pipeline per recording: Eq. 5 angles per Leap frame → Kalman filter per angle → resampled
onto the Myo timestamps (the two devices tick independently; linear interpolation on the
shared host clock) → windows of `size` Myo samples every `step` samples.

Window count: `(n − size) // step + 1`. A minute at 200 Hz is 12000 samples, which gives
239 windows of 100 with 50 overlap; the paper's 241 per gesture is `n // step + 1`, what
you get when the stream is padded by half a window at each end (centred framing, as
`librosa.util.frame(center=True)` does), so `centered=True` reproduces it.

One fused sample is a flat row: the window's 15 mean joint angles, then its EMG as
`[8, size]` flattened channel-major (`FUSED_ANGLES` columns first). An angle is NaN when
the Leap did not see that finger for most of the window; consumers decide what to do.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np

from common.errors import UserError
from recognizers.joint_angles import kalman_filter, leap_angles
from sensors.leap import LeapFrame
from sensors.myo import CHANNELS, MyoRecording

FUSED_ANGLES = 15
WINDOW, STEP = 100, 50


def window_count(n: int, size: int = WINDOW, step: int = STEP, centered: bool = False) -> int:
    """How many windows a stream of `n` samples gives."""
    if centered:
        n += 2 * (size // 2)
    return 0 if n < size else (n - size) // step + 1


def window_starts(n: int, size: int = WINDOW, step: int = STEP) -> np.ndarray:
    return np.arange(window_count(n, size, step)) * step


def frame_windows(x: np.ndarray, size: int = WINDOW, step: int = STEP) -> np.ndarray:
    """`x[n, ...]` → `[windows, size, ...]` (a strided view copied)."""
    starts = window_starts(len(x), size, step)
    return np.stack([x[s:s + size] for s in starts]) if len(starts) else \
        np.empty((0, size, *x.shape[1:]), dtype=x.dtype)


def align(src_t: np.ndarray, values: np.ndarray, valid: np.ndarray, dst_t: np.ndarray,
          max_gap_us: int = 100_000) -> np.ndarray:
    """Resample `values[n, d]` from `src_t` onto `dst_t`; NaN far from a valid sample."""
    out = np.full((len(dst_t), values.shape[1]), np.nan)
    for j in range(values.shape[1]):
        ok = valid[:, j] & ~np.isnan(values[:, j])
        if ok.sum() < 2:
            continue
        t, v = src_t[ok], values[ok, j]
        out[:, j] = np.interp(dst_t, t, v)
        idx = np.clip(np.searchsorted(t, dst_t), 1, len(t) - 1)
        nearest = np.minimum(np.abs(dst_t - t[idx - 1]), np.abs(t[idx] - dst_t))
        out[nearest > max_gap_us, j] = np.nan
    return out


@dataclass(frozen=True)
class KalmanSettings:
    q: float = 0.5
    r: float = 4.0


def fused_windows(leap: list[LeapFrame], myo: MyoRecording, kalman: KalmanSettings,
                  size: int = WINDOW, step: int = STEP) -> np.ndarray:
    """One recording → fused rows `[windows, 15 + 8·size]` (see the module doc)."""
    if not leap:
        raise UserError("a Leap recording without frames cannot be aligned")
    leap_t, raw = leap_angles(leap)
    filtered = kalman_filter(raw, kalman.q, kalman.r)
    angles = align(leap_t, filtered, ~np.isnan(raw), myo.timestamps)
    emg = frame_windows(myo.emg.astype(np.float32), size, step)  # [w, size, 8]
    ang = frame_windows(angles, size, step)  # [w, size, 15]
    seen = np.mean(~np.isnan(ang), axis=1)
    with warnings.catch_warnings():  # an all-NaN window is expected (hand lost)
        warnings.simplefilter("ignore", RuntimeWarning)
        mean = np.nanmean(ang, axis=1)
    mean[seen < 0.5] = np.nan
    flat = np.transpose(emg, (0, 2, 1)).reshape(len(emg), CHANNELS * size)
    return np.concatenate([mean, flat], axis=1).astype(np.float32)


def split_fused(X: np.ndarray, size: int = WINDOW) -> tuple[np.ndarray, np.ndarray]:
    """Fused rows → (angles `[n, 15]`, EMG `[n, 8, size]`)."""
    X = np.asarray(X, dtype=np.float32)
    if X.ndim != 2 or X.shape[1] != FUSED_ANGLES + CHANNELS * size:
        raise UserError(f"fused samples must have {FUSED_ANGLES + CHANNELS * size} columns "
                        f"(15 angles + 8×{size} EMG), got shape {X.shape}")
    return X[:, :FUSED_ANGLES], X[:, FUSED_ANGLES:].reshape(len(X), CHANNELS, size)


def roll_channels(X: np.ndarray, shift: int = 1, size: int = WINDOW) -> np.ndarray:
    """Fused rows with the EMG channels rolled by `shift` (an armband turned one electrode)."""
    angles, emg = split_fused(X, size)
    rolled = np.roll(emg, shift, axis=1).reshape(len(X), -1)
    return np.concatenate([angles, rolled], axis=1)
