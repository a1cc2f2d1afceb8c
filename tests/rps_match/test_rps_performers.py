"""Synthetic RPS subjects: what differs between people and what the devices add."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from common.errors import UserError
from performers.rps import (
    LEAP_RATE_HZ,
    electrode_activity,
    make_style,
    make_subject,
    make_subjects,
    perform,
    trial_shape,
)
from recognizers.joint_angles import leap_angles
from recognizers.rps_windows import KalmanSettings, fused_windows, split_fused
from sensors.leap import INTERACTION_BOX, read_leap, write_leap


def test_armband_rotation_permutes_channels():
    subject = dataclasses.replace(make_subject(1, np.random.default_rng(0)), rotation=0.0)
    turned = dataclasses.replace(subject, rotation=-1.0)
    for gesture in ("rock", "paper", "scissors"):
        np.testing.assert_allclose(electrode_activity(turned, gesture),
                                   np.roll(electrode_activity(subject, gesture), 1))


def test_streams_are_time_stamped_independently_at_their_rates():
    rng = np.random.default_rng(1)
    rec = perform(make_subject(1, rng), "paper", 4.0, rng)
    leap_t = np.array([f.timestamp for f in rec.leap])
    assert len(rec.myo.emg) == 800 and np.all(np.diff(rec.myo.timestamps) > 0)
    assert np.all(np.diff(leap_t) > 0) and len(rec.leap) <= 4 * LEAP_RATE_HZ
    assert leap_t[0] != rec.myo.timestamps[0]  # no shared sample instants
    assert 4500 < np.median(np.diff(rec.myo.timestamps)) < 5500  # 200 Hz


def _longest_gap(present: np.ndarray) -> int:
    """Longest run of False in a boolean sequence."""
    longest = run = 0
    for p in present:
        run = 0 if p else run + 1
        longest = max(longest, run)
    return longest


def test_without_occlusion_fingers_drop_out_only_briefly():
    rng = np.random.default_rng(2)
    subject = make_subject(1, rng)
    subject = dataclasses.replace(subject, style=dataclasses.replace(subject.style,
                                                                     finger_drop_rate=2.0))
    clear = perform(subject, "rock", 5.0, rng)
    assert all(len(f.hands) == 1 for f in clear.leap)  # the hand is never lost
    present = np.array([[k in f.hands[0].fingers for k in range(5)] for f in clear.leap])
    assert not present.all()  # but fingers do go missing now and then …
    # … for less than the 100 ms the windowing bridges: every window is complete
    assert max(_longest_gap(present[:, k]) for k in range(5)) < 0.1 * LEAP_RATE_HZ
    angles, _ = split_fused(fused_windows(clear.leap, clear.myo, KalmanSettings()))
    assert not np.isnan(angles).any()


def test_occlusion_hides_fingers_and_loses_hands():
    rng = np.random.default_rng(2)
    occluded = perform(make_subject(1, rng, occlusion=3.0), "rock", 5.0, rng)
    assert any(not f.hands for f in occluded.leap)
    present = np.array([[bool(f.hands) and k in f.hands[0].fingers for k in range(5)]
                        for f in occluded.leap])
    assert max(_longest_gap(present[:, k]) for k in range(5)) > 0.3 * LEAP_RATE_HZ


def test_people_differ_in_hand_size_and_emg():
    rng = np.random.default_rng(3)
    a, b = make_subject(1, rng), make_subject(2, rng)
    assert a.hand_scale != b.hand_scale and a.gains != b.gains and a.style != b.style
    ra, rb = perform(a, "rock", 1.0, rng), perform(b, "rock", 1.0, rng)
    span_a = np.linalg.norm(ra.leap[0].hands[0].fingers[2].joints[0]
                            - ra.leap[0].hands[0].fingers[2].joints[1])
    span_b = np.linalg.norm(rb.leap[0].hands[0].fingers[2].joints[0]
                            - rb.leap[0].hands[0].fingers[2].joints[1])
    assert abs(span_a / span_b - a.hand_scale / b.hand_scale) < 0.1


def test_thumb_metacarpal_has_zero_length_through_the_writer(tmp_path):
    rng = np.random.default_rng(4)
    for subject in make_subjects(3, rng):
        for gesture in ("rock", "paper", "scissors"):
            rec = perform(subject, gesture, 0.5, rng)
            write_leap(tmp_path / "r.jsonl", rec.leap)
            for frames in (rec.leap, read_leap(tmp_path / "r.jsonl")):
                fingers = [h.fingers for f in frames for h in f.hands]
                thumbs = np.array([f[0].joints for f in fingers if 0 in f])
                assert len(thumbs) and np.array_equal(thumbs[:, 0], thumbs[:, 1])  # exactly
                index = np.array([f[1].joints for f in fingers if 1 in f])
                assert np.linalg.norm(index[:, 1] - index[:, 0], axis=1).min() > 30.0


def test_thumb_mcp_angle_tells_paper_from_a_closed_hand():
    # it was noise (≈ 91° ± 39° in every class) while joints were jittered one by one
    rng = np.random.default_rng(5)
    thumb = {"rock": [], "paper": [], "scissors": []}
    for subject in make_subjects(6, rng):
        for gesture, values in thumb.items():
            _, angles = leap_angles(perform(subject, gesture, 2.0, rng).leap)
            values.append(angles[:, 0])
    mean = {g: np.nanmean(np.concatenate(v)) for g, v in thumb.items()}
    sd = {g: np.nanstd(np.concatenate(v)) for g, v in thumb.items()}
    assert all(20.0 < m < 60.0 for m in mean.values())  # real hands: 30–46°
    assert mean["paper"] > max(mean["rock"], mean["scissors"]) + 5.0
    assert max(sd.values()) < 12.0


def test_gestures_vary_within_and_between_people():
    rng = np.random.default_rng(6)
    styles = [make_style(rng) for _ in range(12)]
    shapes = {g: [trial_shape(s, g, rng) for s in styles for _ in range(8)]
              for g in ("rock", "paper", "scissors")}
    rock_pip = np.array([flex[1:, 1].mean() for flex, _ in shapes["rock"]])
    assert rock_pip.min() < 75.0 and rock_pip.max() > 95.0  # loose curl … tight fist
    folded = np.array([flex[3:, 0].mean() for flex, _ in shapes["scissors"]])
    assert folded.min() < 45.0 and folded.max() > 75.0  # ring, little: half-open … folded
    spread = np.array([abd[4] - abd[1] for _, abd in shapes["paper"]])
    assert spread.min() < 5.0 and spread.max() > 20.0  # fingers together … spread
    again = [trial_shape(styles[0], "scissors", rng)[0] for _ in range(2)]
    assert not np.allclose(again[0], again[1])  # one person's trials differ too
    with pytest.raises(UserError, match="'lizard': not one of rock, paper, scissors"):
        trial_shape(styles[0], "lizard", rng)


def test_hands_are_tilted_and_held_near_the_edges_of_the_box():
    rng = np.random.default_rng(7)
    centre, half = np.array(INTERACTION_BOX["center"]), np.array(INTERACTION_BOX["size"]) / 2
    reach, tilt = [], []
    for subject in make_subjects(8, rng):
        for gesture in ("rock", "paper", "scissors"):
            hands = [f.hands[0] for f in perform(subject, gesture, 1.0, rng).leap if f.hands]
            palm = np.array([h.palm_position for h in hands])
            reach.append(np.max(np.abs(palm - centre) / half))
            down = np.array([h.palm_normal for h in hands]) @ np.array([0.0, -1.0, 0.0])
            tilt.append(np.degrees(np.arccos(np.clip(down.mean(), -1, 1))))
    assert max(reach) > 0.6 and min(reach) < 0.5
    assert max(tilt) > 15.0


def test_the_same_seed_draws_the_same_hands():
    frames = [perform(make_subject(1, np.random.default_rng(8)), "paper", 0.5,
                      np.random.default_rng(9)).leap for _ in range(2)]
    a, b = (np.array([f.hands[0].fingers[4].joints for f in fr if f.hands
                      and 4 in f.hands[0].fingers]) for fr in frames)
    np.testing.assert_array_equal(a, b)
