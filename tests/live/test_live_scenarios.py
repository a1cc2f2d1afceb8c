"""A live-fed teach → recognise and a live-fed rock-paper-scissors round give exactly the
results the same recordings give when read from files (the scenarios' public functions,
with small budgets)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from sensors import sources
from sensors.bvh import BvhMotion, read_bvh, write_bvh
from sensors.leap import write_leap
from sensors.myo import read_myo_csv, write_myo_csv
from sensors.replay.devices import glove_server, leap_messages, leap_server, myo_server

torch.set_num_threads(1)
pytestmark = pytest.mark.slow


def _live_glove(path, tmp_path) -> str:
    """Stream a BVH file over Axis Neuron's protocol, record what arrives (as
    `hri record glove` does) and return the recording's path."""
    motion = read_bvh(path)
    with glove_server(motion, rate=2000) as server:
        live = sources.glove_motion(f"live:glove://127.0.0.1:{server.port}",
                                    frames=motion.n_frames, seconds=20, skeleton=str(path))
    assert np.array_equal(live.values, motion.values)
    return str(write_bvh(live, tmp_path / f"live-{path.name}"))


def test_live_fed_teach_then_recognise_matches_the_file(tmp_path):
    from performers.glove import generate_corpus
    from recognizers.hand_track import track_from_bvh
    from recognizers.state_image import state_image
    from recognizers.triplet_cnn import TripletCNN
    from scenarios.teach_a_sign.lfd import demonstration_from_file, recognize, teach
    from scenarios.teach_a_sign.library import SignLibrary

    sessions = generate_corpus(performers=1, repeats=2, seed=0)
    tracks = [track_from_bvh(s.motion) for s in sessions]  # two takes of each sign
    X = np.stack([state_image(t.cut(d.start, d.end).series)
                  for t, s in zip(tracks, sessions, strict=True) for d in s.demos])
    y = np.array([d.sign for s in sessions for d in s.demos])
    # a tiny embedder: that both feeds give the same answer is the point, not its accuracy
    model = TripletCNN(width=4, embedding_dim=16, batch_size=32, max_epochs=1, seed=0).fit(
        X, y, X, y)

    def demo_file(session, sign: str, name: str):
        d = next(d for d in session.demos if d.sign == sign and not d.bad)
        m = session.motion
        return write_bvh(BvhMotion(m.joints, m.frame_time, m.values[d.start:d.end]),
                         tmp_path / f"{name}.bvh")

    taught = {s: demo_file(sessions[1], s, f"teach-{s}") for s in ("Pink", "Blue")}
    query = demo_file(sessions[0], "Blue", "query")
    matches = []
    for feed in (str, lambda p: _live_glove(p, tmp_path)):
        with SignLibrary(":memory:") as library:
            for sign, path in taught.items():
                teach(library, model, sign, demonstration_from_file(feed(path)), str(path))
            matches.append(recognize(library, model, demonstration_from_file(feed(query))))
    from_file, live = matches
    assert live == from_file
    assert live.nearest in taught


def test_live_fed_rps_round_matches_the_file(tmp_path):
    from performers.rps import GESTURES, make_subjects, perform
    from recognizers.emg_cnn import EmgCNN
    from recognizers.fusion_ensemble import FusionEnsemble
    from recognizers.rps_windows import KalmanSettings, fused_windows
    from scenarios.rps_match.recognition import subject_windows
    from scenarios.rps_match.rl import winning_answer

    rng = np.random.default_rng(0)
    people = make_subjects(3, rng)
    train = subject_windows(people[:2], 3.0, KalmanSettings(), rng)
    ensemble = FusionEnsemble(emg=EmgCNN(epochs=2, width=4, seed=0), seed=0)
    ensemble.fit(train.X, train.y)
    rec = perform(people[2], "scissors", 2.0, rng)
    leap_path, myo_path = tmp_path / "round.leap.jsonl", tmp_path / "round.myo.csv"
    write_leap(leap_path, rec.leap)
    write_myo_csv(myo_path, rec.myo)

    def play(leap, myo) -> tuple[np.ndarray, str]:
        seen = ensemble.predict(fused_windows(leap, myo, KalmanSettings()))
        labels, counts = np.unique(seen, return_counts=True)
        human = GESTURES.index(str(labels[np.argmax(counts)]))
        return seen, GESTURES[winning_answer(human)]

    file_seen, file_robot = play(sources.leap_frames(str(leap_path)),
                                 sources.myo_recording(str(myo_path)))
    messages, emg = leap_messages(leap_path), read_myo_csv(myo_path)
    with leap_server(messages, rate=1000) as leap, myo_server(emg, rate=4000) as myo:
        live_seen, live_robot = play(
            sources.leap_frames(f"live:leap://127.0.0.1:{leap.port}", frames=len(messages),
                                seconds=20),
            sources.myo_recording(f"live:myo://127.0.0.1:{myo.port}",
                                  samples=len(emg.timestamps), seconds=20))
    assert np.array_equal(live_seen, file_seen) and live_robot == file_robot


def test_tui_teach_takes_a_live_glove_address(tmp_path):
    """The Teach screen's path field accepts `live:glove://…` and cuts the same
    demonstration from the stream as from the file."""
    from performers.glove import generate_corpus
    from scenarios.teach_a_sign.session import DemoSource, demonstration

    session = generate_corpus(performers=1, repeats=1, seed=0)[0]
    d = next(d for d in session.demos if not d.bad)
    m = session.motion
    path = write_bvh(BvhMotion(m.joints, m.frame_time, m.values[d.start:d.end]),
                     tmp_path / "demo.bvh")
    from_file = demonstration(DemoSource(path=str(path)))
    with glove_server(read_bvh(path), rate=400) as server:
        live = demonstration(DemoSource(path=f"live:glove://127.0.0.1:{server.port}"))
    assert np.allclose(live.series, from_file.series, atol=1e-3)


def test_rps_match_sensor_round_from_files_equals_live(tmp_path):
    """`leap_source`/`myo_source` take files or live addresses: the same round either way."""
    import scenarios
    from performers.rps import make_subjects, perform
    from scenarios import Recorder

    rec = perform(make_subjects(1, np.random.default_rng(5))[0], "paper", 2.0,
                  np.random.default_rng(6))
    leap_path, myo_path = tmp_path / "me.leap.jsonl", tmp_path / "me.myo.csv"
    write_leap(leap_path, rec.leap)
    write_myo_csv(myo_path, rec.myo)
    scenario = scenarios.get("rps-match")
    small = {"train_subjects": 2, "test_subjects": 1, "seconds": 3.0, "cnn_epochs": 2,
             "cnn_width": 4, "rl_epochs": (1000,), "rl_gammas": (0.1,), "league_rounds": 50,
             "rl_eval_rounds": 20, "robot_rounds": 0, "frame_size": 32,
             "source_seconds": 3.0}

    def sensor_round(leap: str, myo: str) -> dict:
        config = scenario.make_config(overrides={**small, "leap_source": leap,
                                                 "myo_source": myo})
        result = scenario.run(config, Recorder())
        assert any(name.startswith("sensor-round-") for name in result.frames)
        return result.tables["sensor_round"][0]

    from_file = sensor_round(str(leap_path), str(myo_path))
    messages, emg = leap_messages(leap_path), read_myo_csv(myo_path)
    with leap_server(messages, rate=1000) as leap, myo_server(emg, rate=4000) as myo:
        live = sensor_round(f"live:leap://127.0.0.1:{leap.port}",
                            f"live:myo://127.0.0.1:{myo.port}")
    assert from_file["windows"] > 0
    assert {k: live[k] for k in ("windows", "recognised", "robot")} == \
        {k: from_file[k] for k in ("windows", "recognised", "robot")}


def test_rps_match_needs_both_sensor_sources():
    import scenarios
    from common.errors import UserError

    with pytest.raises(UserError, match="myo_source"):
        scenarios.get("rps-match").make_config(overrides={"leap_source": "a.jsonl"})
