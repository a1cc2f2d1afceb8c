"""Finger joint angles from Leap bone vectors (AdaRL-MDF Eq. 5) and their Kalman filter.

Eq. 5: θ = arccos(V1·V2 / |V1||V2|) for the two bone vectors meeting at a joint. With the
Leap joints carp → mcp → pip → dip → btip, the bones are metacarpal, proximal,
intermediate and distal, and the angles are MCP (metacarpal, proximal), PIP (proximal,
intermediate) and DIP (intermediate, distal) — 15 angles for five fingers. The thumb's
metacarpal has zero length in the Leap model, so its MCP angle uses the hand's
`direction` as V1 (written here, not hidden in the data).

A joint the reader found clamped to the interaction box's surface
(`sensors.leap.LeapFinger.clamped`) is not where the hand is: every angle it takes part in
(the angle at it and at its neighbours) is NaN — missing, as an occluded finger's — rather
than a bend the hand never made (a flat hand clamped at the top of the box looks curled).

The Kalman filter (Eqs. 1–4) is the scalar random-walk case (A = H = 1, B = 0) run for all
angles at once: a missing measurement (finger occluded, hand lost) skips the measurement
update, so the estimate holds and its covariance grows. Hand-written because it is six
lines of numpy and it must handle NaN gaps, which library filters (e.g. filterpy) do not
do without per-step bookkeeping.
"""

from __future__ import annotations

import numpy as np

from common.errors import UserError
from sensors.leap import LeapFrame


def bone_angle(v1: np.ndarray, v2: np.ndarray) -> np.ndarray:
    """Eq. 5 over the last axis, in degrees; a zero-length vector gives NaN."""
    n1 = np.linalg.norm(v1, axis=-1)
    n2 = np.linalg.norm(v2, axis=-1)
    with np.errstate(invalid="ignore", divide="ignore"):
        cos = np.sum(v1 * v2, axis=-1) / (n1 * n2)
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def leap_angles(frames: list[LeapFrame]) -> tuple[np.ndarray, np.ndarray]:
    """Timestamps (µs) and raw angles `[n, 15]` of a recording (first hand of each frame).

    Vectorised over frames: joints are gathered into `[n, 5, 5, 3]` (NaN where a finger
    is missing or a joint clamped) and Eq. 5 runs on all bones at once.
    """
    n = len(frames)
    joints = np.full((n, 5, 5, 3), np.nan)
    clamped = np.zeros((n, 5, 5), dtype=bool)
    direction = np.full((n, 3), np.nan)
    for i, frame in enumerate(frames):
        if frame.hands:
            hand = frame.hands[0]
            direction[i] = hand.direction
            for kind, finger in hand.fingers.items():
                joints[i, kind] = finger.joints
                if finger.clamped is not None:
                    clamped[i, kind] = finger.clamped
    bones = np.diff(joints, axis=2)  # [n, 5, 4, 3]
    no_metacarpal = np.linalg.norm(bones[:, :, 0], axis=-1) < 1e-6  # the thumb
    bones[:, :, 0][no_metacarpal] = np.broadcast_to(
        direction[:, None, :], (n, 5, 3))[no_metacarpal]
    angles = bone_angle(bones[:, :, :-1], bones[:, :, 1:])  # [n, 5, 3]
    # the angle at joint k + 1 spans joints k, k + 1 and k + 2
    angles[clamped[:, :, :3] | clamped[:, :, 1:4] | clamped[:, :, 2:]] = np.nan
    return np.array([f.timestamp for f in frames], dtype=np.int64), angles.reshape(n, 15)


def steady_state_gain(q: float, r: float) -> float:
    """Analytic steady-state Kalman gain of the random walk: P⁻ solves P² − qP − qr = 0."""
    p_prior = (q + np.sqrt(q * q + 4.0 * q * r)) / 2.0
    return float(p_prior / (p_prior + r))


def kalman_filter(z: np.ndarray, q: float = 0.5, r: float = 4.0,
                  p0: float = 100.0) -> np.ndarray:
    """Filter each column of `z[n, d]` (Eqs. 3–4 with A = H = 1); NaN = no measurement.

    `q` is the process-noise variance (deg²/step), `r` the measurement-noise variance.
    A column starts at its first measurement; before it, the output is NaN.
    """
    if q <= 0 or r <= 0:
        raise UserError(f"Kalman variances must be positive, got q={q}, r={r}")
    z = np.asarray(z, dtype=float)
    squeeze = z.ndim == 1
    z = z.reshape(len(z), -1)
    theta = np.full(z.shape[1], np.nan)
    p = np.full(z.shape[1], p0)
    out = np.empty_like(z)
    for t in range(len(z)):
        p_prior = p + q  # time update (Eq. 3): θ⁻ = θ, P⁻ = P + Q
        seen = ~np.isnan(z[t])
        first = seen & np.isnan(theta)
        theta[first] = z[t, first]
        gain = p_prior / (p_prior + r)  # measurement update (Eq. 4)
        upd = seen & ~first
        theta[upd] += gain[upd] * (z[t, upd] - theta[upd])
        p = np.where(seen, (1.0 - gain) * p_prior, p_prior)
        out[t] = theta
    return out[:, 0] if squeeze else out
