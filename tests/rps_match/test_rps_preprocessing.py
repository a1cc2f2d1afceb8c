"""Eq. 5 joint angles, the Kalman filter (Eqs. 1–4), alignment and window counts."""

from __future__ import annotations

import numpy as np
import pytest

from common.errors import UserError
from performers.rps import make_subject, perform
from recognizers.joint_angles import bone_angle, kalman_filter, leap_angles, steady_state_gain
from recognizers.rps_windows import (
    KalmanSettings,
    align,
    fused_windows,
    roll_channels,
    split_fused,
    window_count,
)
from sensors.leap import LeapFinger, LeapFrame, LeapHand


def test_eq5_on_hand_made_bone_vectors():
    v1 = np.array([[1.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0], [0, 2.0, 0], [1.0, 1.0, 0]])
    v2 = np.array([[0, 1.0, 0], [3.0, 0, 0], [-1.0, 0, 0], [0, 1.0, 1.0], [1.0, 0, 0]])
    np.testing.assert_allclose(bone_angle(v1, v2), [90.0, 0.0, 180.0, 45.0, 45.0], atol=1e-6)
    assert np.isnan(bone_angle(np.zeros(3), np.ones(3)))


def _finger(kind, joints):
    return LeapFinger(kind, np.array(joints, dtype=float))


def test_angles_from_a_frame_thumb_uses_hand_direction():
    # index: straight metacarpal and proximal, PIP bent 90°, DIP straight on from there
    index = _finger(1, [[0, 0, 40], [0, 0, 0], [0, 0, -40], [0, -20, -40], [0, -35, -40]])
    # thumb: zero-length metacarpal (carp == mcp); proximal bone 90° from hand direction
    thumb = _finger(0, [[-30, 0, 0], [-30, 0, 0], [-60, 0, 0], [-80, 0, 0], [-95, 0, 0]])
    hand = LeapHand(1, "right", np.zeros(3), np.array([0, -1.0, 0]), np.array([0, 0, -1.0]),
                    {0: thumb, 1: index})
    stamps, angles = leap_angles([LeapFrame(1, 10, (hand,)), LeapFrame(2, 20)])
    np.testing.assert_allclose(angles[0, 0:3], [90.0, 0.0, 0.0], atol=1e-6)
    np.testing.assert_allclose(angles[0, 3:6], [0.0, 90.0, 0.0], atol=1e-6)
    assert np.isnan(angles[0, 6:]).all() and np.isnan(angles[1]).all()
    assert stamps.tolist() == [10, 20]


@pytest.mark.parametrize(("q", "r"), [(0.5, 4.0), (1.0, 1.0), (0.01, 10.0)])
def test_kalman_steady_state_gain_matches_analytic(q, r):
    # at steady state a unit impulse on a zero signal moves the estimate by exactly K
    z = np.zeros(400)
    z[-1] = 1.0
    assert kalman_filter(z, q, r)[-1] == pytest.approx(steady_state_gain(q, r), rel=1e-6)
    # and K solves the Riccati equation P = P - P²/(P + r) + q with P the prior covariance
    k = steady_state_gain(q, r)
    p_prior = k * r / (1 - k)
    assert p_prior * p_prior == pytest.approx(q * p_prior + q * r)


def test_kalman_holds_through_missing_measurements_and_smooths():
    rng = np.random.default_rng(0)
    z = 30.0 + rng.normal(0, 2.0, (500, 2))
    z[200:260, 0] = np.nan
    out = kalman_filter(z, 0.05, 4.0)
    assert np.all(out[200:260, 0] == out[199, 0])
    assert np.std(out[100:, 1]) < 0.5 * np.std(z[100:, 1])
    with pytest.raises(UserError, match="positive"):
        kalman_filter(z, 0.0, 1.0)


def test_window_counts_and_the_papers_241():
    assert window_count(12000) == 239  # a minute at 200 Hz, 100 samples every 50
    assert window_count(12000, centered=True) == 241  # the paper's count: half-window pad
    assert window_count(100) == 1 and window_count(99) == 0 and window_count(150) == 2


def test_align_resamples_and_leaves_gaps_missing():
    src = np.array([0, 10_000, 20_000, 500_000, 510_000])
    vals = np.array([[0.0], [10.0], [20.0], [50.0], [51.0]])
    out = align(src, vals, np.ones_like(vals, dtype=bool), np.array([5_000, 15_000, 250_000]))
    np.testing.assert_allclose(out[:2, 0], [5.0, 15.0])
    assert np.isnan(out[2, 0])


def test_fused_windows_shape_and_channel_roll():
    rng = np.random.default_rng(3)
    rec = perform(make_subject(1, rng), "rock", 2.0, rng)
    X = fused_windows(rec.leap, rec.myo, KalmanSettings())
    assert X.shape == (window_count(400), 15 + 800)
    angles, emg = split_fused(X)
    assert not np.isnan(angles).any()
    np.testing.assert_array_equal(emg[0, :, 0], rec.myo.emg[0])
    _, rolled = split_fused(roll_channels(X, 1))
    np.testing.assert_array_equal(rolled[:, 1], emg[:, 0])
    with pytest.raises(UserError, match="815 columns"):
        split_fused(X[:, :100])
