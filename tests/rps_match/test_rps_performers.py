"""Synthetic RPS subjects: what differs between people and what the devices add."""

from __future__ import annotations

import dataclasses

import numpy as np

from performers.rps import LEAP_RATE_HZ, electrode_activity, make_subject, perform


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


def test_occlusion_hides_fingers_and_loses_hands():
    rng = np.random.default_rng(2)
    clear = perform(make_subject(1, rng), "rock", 5.0, rng)
    assert all(len(f.hands) == 1 and len(f.hands[0].fingers) == 5 for f in clear.leap)
    occluded = perform(make_subject(1, rng, occlusion=3.0), "rock", 5.0, rng)
    assert any(not f.hands for f in occluded.leap)
    assert any(f.hands and len(f.hands[0].fingers) < 5 for f in occluded.leap)


def test_people_differ_in_hand_size_and_emg():
    rng = np.random.default_rng(3)
    a, b = make_subject(1, rng), make_subject(2, rng)
    assert a.hand_scale != b.hand_scale and a.gains != b.gains
    ra, rb = perform(a, "rock", 1.0, rng), perform(b, "rock", 1.0, rng)
    span_a = np.linalg.norm(ra.leap[0].hands[0].fingers[2].joints[0]
                            - ra.leap[0].hands[0].fingers[2].joints[1])
    span_b = np.linalg.norm(rb.leap[0].hands[0].fingers[2].joints[0]
                            - rb.leap[0].hands[0].fingers[2].joints[1])
    assert abs(span_a / span_b - a.hand_scale / b.hand_scale) < 0.1
