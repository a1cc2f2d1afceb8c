"""Synthetic glove performers and the path from their BVH to demonstrations."""

from __future__ import annotations

import numpy as np
import pytest

from performers.glove import generate_corpus, write_corpus
from performers.people import ARM_FRACTION
from performers.signs import SIGN_NAMES, SIGNS, sign_trajectory
from recognizers.hand_track import track_from_bvh
from recognizers.segmentation import bad_reasons, match_segments, segment
from sensors.bvh import read_bvh
from sensors.neuron import JOINT_NAMES

TOLERANCE = 12  # frames (0.2 s at 60 fps): how close a found cut must be to the truth


@pytest.fixture(scope="module")
def sessions():
    return generate_corpus(performers=2, repeats=1, seed=3, variability=0.5)


def test_sixteen_signs_of_every_movement_kind() -> None:
    assert len(SIGNS) == 16 and len(set(SIGN_NAMES)) == 16
    assert {s.category for s in SIGNS} == {"static", "simple", "periodic"}


def test_orange_circles_in_the_horizontal_plane() -> None:
    location, _, flexion = sign_trajectory(next(s for s in SIGNS if s.name == "Orange"),
                                           np.linspace(0, 1, 100))
    assert np.ptp(location[:, 0]) > 0.1 and np.ptp(location[:, 1]) > 0.1
    assert np.ptp(location[:, 2]) < 1e-9
    assert flexion[0, 0] > 0.5 and flexion[0, 1] > 0.5 and flexion[0, 2] < 0.3


def test_bvh_has_the_neuron_skeleton_and_reads_back(sessions, tmp_path) -> None:
    files = write_corpus(sessions[:1], tmp_path, split=True)
    motion = read_bvh(files[0])
    assert tuple(motion.names) == JOINT_NAMES
    assert "RightHandThumb1" in motion.names and "RightInHandIndex" in motion.names
    assert motion.frame_time == pytest.approx(1 / 60, abs=1e-6)
    np.testing.assert_allclose(motion.values, sessions[0].motion.values, atol=1e-4)
    assert (tmp_path / "labels.csv").read_text().count("\n") == 17
    assert len(list((tmp_path / "demos").glob("*.bvh"))) == 16


def test_glove_measures_three_fingers_ring_and_little_follow_middle(sessions) -> None:
    track = track_from_bvh(sessions[0].motion)
    flex = track.flexion
    np.testing.assert_allclose(flex[:, 3], flex[:, 2], atol=1e-5)
    np.testing.assert_allclose(flex[:, 4], flex[:, 2], atol=1e-5)
    assert flex.min() >= 0 and flex.max() <= 1
    assert track.arm_length == pytest.approx(ARM_FRACTION, rel=1e-3)


def test_performers_differ(sessions) -> None:
    a, b = (track_from_bvh(s.motion) for s in sessions[:2])
    assert not np.allclose(a.series[:100], b.series[:100], atol=1e-3)


def test_segmentation_finds_every_demonstration_within_tolerance(sessions) -> None:
    for s in sessions:
        track = track_from_bvh(s.motion)
        found = segment(track)
        truth = [(d.start, d.end) for d in s.demos]
        matches = match_segments(found, truth, TOLERANCE)
        assert all(m is not None for m in matches), (s.name, found, truth)
        assert len(found) == len(truth)


def test_bad_rule_drops_aborted_and_glitched_takes() -> None:
    sessions = generate_corpus(performers=2, repeats=1, seed=1, bad_rate=0.4,
                               variability=0.5)
    flagged = truly_bad = 0
    for s in sessions:
        track = track_from_bvh(s.motion)
        found = segment(track)
        matches = match_segments(found, [(d.start, d.end) for d in s.demos], TOLERANCE)
        reasons = bad_reasons(track, found)
        for demo, k in zip(s.demos, matches, strict=True):
            if k is None:
                continue
            truly_bad += bool(demo.bad)
            flagged += bool(demo.bad) and bool(reasons[k])
            if not demo.bad:
                assert reasons[k] == "", (s.name, demo)
    assert truly_bad >= 5 and flagged >= 0.8 * truly_bad


def test_same_seed_same_sessions() -> None:
    a = generate_corpus(performers=1, repeats=1, seed=7)
    b = generate_corpus(performers=1, repeats=1, seed=7)
    np.testing.assert_array_equal(a[0].motion.values, b[0].motion.values)
    assert a[0].demos == b[0].demos


def test_sessions_read_on_a_pool_are_the_ones_read_here_bit_for_bit() -> None:
    """The draws stay in one process and order; only the deterministic reading moves."""
    from executors import make_executor
    from scenarios.teach_a_sign.data import synthetic_demos

    here = synthetic_demos(performers=2, repeats=1, seed=5, bad_rate=0.3)
    with make_executor("local", workers=2) as executor:
        pooled = synthetic_demos(performers=2, repeats=1, seed=5, bad_rate=0.3,
                                 executor=executor)
    np.testing.assert_array_equal(pooled.images, here.images)
    assert list(pooled.labels) == list(here.labels)
    assert list(pooled.groups) == list(here.groups)
    assert pooled.stats == here.stats and here.stats["bad_rule.recall"] > 0
    for a, b in zip(pooled.series, here.series, strict=True):
        np.testing.assert_array_equal(a, b)
